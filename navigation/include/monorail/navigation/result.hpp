#pragma once
// A value or an error, in the spirit of std::expected (C++23, not in GCC 12): library code
// returns failures instead of printing, exiting or throwing.
#include <string>
#include <utility>
#include <variant>

namespace monorail::navigation {

struct Error {
  std::string message;  ///< says where and what, e.g. "imu.csv:12: column 3 (dtheta_y): ..."
};

template <typename T>
class [[nodiscard]] Result {
 public:
  Result(T value) : storage_(std::move(value)) {}      // NOLINT: implicit by design
  Result(Error error) : storage_(std::move(error)) {}  // NOLINT: implicit by design

  bool ok() const { return std::holds_alternative<T>(storage_); }
  explicit operator bool() const { return ok(); }
  const T& value() const& { return std::get<T>(storage_); }
  T& value() & { return std::get<T>(storage_); }
  T&& value() && { return std::get<T>(std::move(storage_)); }
  const Error& error() const { return std::get<Error>(storage_); }

 private:
  std::variant<T, Error> storage_;
};

/// The value of a Result that has nothing to return but success.
struct Success {};

}  // namespace monorail::navigation
