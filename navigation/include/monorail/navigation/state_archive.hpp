#pragma once
// The whole state of a navigation object as bytes, and back: what a checkpoint holds. Each
// type says what its state is in one function, `archive(A& a)` as a member or `archive(A& a,
// T& value)` beside the type, which names its members once: `a(first_, second_, ...)`. The
// same function writes (StateWriter) and reads (StateReader), so the two cannot disagree.
// Configuration and what is derived from it are not state: an object is built from its
// configuration first, then its state read into it.
//
// The bytes are little-endian on any host, doubles as their IEEE 754 bits, so a checkpoint
// reads back bit for bit. The reader refuses bytes that end early, a container claiming more
// elements than bytes are left, and a state its type's `require` finds impossible (an index
// past its array, say); a container grows an element at a time as its bytes are read, so what
// it allocates stays in proportion to what it was given. The states' signed 64-bit values are
// all sensor times (or periods) in ns: the reader refuses one beyond +-2^61 ns (73 years), so
// that the difference of any two it read fits (found by fuzzing: a time near -2^63 overflowed
// the SINS's alignment clock).
#include <Eigen/Core>
#include <Eigen/Geometry>
#include <array>
#include <bit>
#include <cstdint>
#include <cstring>
#include <deque>
#include <map>
#include <optional>
#include <string>
#include <type_traits>
#include <unordered_map>
#include <utility>
#include <vector>

namespace monorail::navigation {

/// The latest sensor time (and the longest period) a state may hold, in ns: any two such times
/// differ by a value that fits in 64 bits.
inline constexpr std::int64_t kLatestStateTime_ns = std::int64_t{1} << 61;

template <typename Archive>
class StateArchive {
 public:
  /// Visits each value in turn.
  template <typename... Values>
  void operator()(Values&... values) {
    (visit(values), ...);
  }
  /// What a state read must satisfy before its object may run on it; `what` names it. The
  /// writer writes only states that do.
  void require(bool holds, const char* what) {
    if constexpr (Archive::kReads) {
      if (!holds) self().fail(std::string("an impossible state: ") + what);
    }
  }

 private:
  Archive& self() { return static_cast<Archive&>(*this); }

  template <typename T>
  void visit(T& value) {
    if constexpr (std::is_same_v<T, bool>) {
      std::uint8_t byte = value ? 1 : 0;
      self().integer(byte);
      value = byte != 0;
    } else if constexpr (std::is_integral_v<T>) {
      self().integer(value);
    } else if constexpr (std::is_same_v<T, double>) {
      auto bits = std::bit_cast<std::uint64_t>(value);
      self().integer(bits);
      value = std::bit_cast<double>(bits);
    } else if constexpr (std::is_enum_v<T>) {
      auto underlying = static_cast<std::int64_t>(value);
      self().integer(underlying);
      value = static_cast<T>(underlying);
    } else if constexpr (requires { value.archive(self()); }) {
      value.archive(self());
    } else {
      archive(self(), value);  // found beside T's definition
    }
  }
  template <typename Scalar, int kRows, int kCols, int kOptions, int kMaxRows, int kMaxCols>
  void visit(Eigen::Matrix<Scalar, kRows, kCols, kOptions, kMaxRows, kMaxCols>& matrix) {
    static_assert(kRows > 0 && kCols > 0, "fixed-size matrices only");
    for (Eigen::Index i = 0; i < matrix.size(); ++i) visit(matrix.data()[i]);
  }
  void visit(Eigen::Quaterniond& q) { visit(q.coeffs()); }
  template <typename T>
  void visit(std::optional<T>& value) {
    bool present = value.has_value();
    visit(present);
    if (!present) return value.reset();
    if (!value) value.emplace();
    visit(*value);
  }
  template <typename First, typename Second>
  void visit(std::pair<First, Second>& pair) {
    visit(pair.first);
    visit(pair.second);
  }
  template <typename T, std::size_t kSize>
  void visit(std::array<T, kSize>& array) {
    for (T& element : array) visit(element);
  }
  void visit(std::string& text) {
    std::uint64_t size = text.size();
    self().size(size);
    text.resize(size);
    for (char& c : text) visit(c);
  }
  void visit(std::vector<bool>& flags) {
    std::uint64_t size = flags.size();
    self().size(size);
    if constexpr (Archive::kReads) {
      flags.clear();
      for (std::uint64_t i = 0; i < size && self().ok(); ++i) {
        bool flag = false;
        visit(flag);
        flags.push_back(flag);
      }
    } else {
      for (bool flag : flags) visit(flag);
    }
  }
  template <typename T>
  void visit(std::vector<T>& elements) {
    sequence(elements);
  }
  template <typename T>
  void visit(std::deque<T>& elements) {
    sequence(elements);
  }
  template <typename Key, typename Value>
  void visit(std::map<Key, Value>& map) {
    associative(map);
  }
  template <typename Key, typename Value>
  void visit(std::unordered_map<Key, Value>& map) {
    associative(map);
  }

  template <typename Sequence>
  void sequence(Sequence& elements) {
    std::uint64_t size = elements.size();
    self().size(size);
    if constexpr (Archive::kReads) {
      elements.clear();
      for (std::uint64_t i = 0; i < size && self().ok(); ++i) visit(elements.emplace_back());
    } else {
      for (auto& element : elements) visit(element);
    }
  }
  /// Written in the map's order; read back by inserting, whatever order it was written in.
  template <typename Map>
  void associative(Map& map) {
    std::uint64_t size = map.size();
    self().size(size);
    if constexpr (Archive::kReads) {
      map.clear();
      for (std::uint64_t i = 0; i < size && self().ok(); ++i) {
        std::pair<typename Map::key_type, typename Map::mapped_type> entry{};
        visit(entry);
        map.insert(std::move(entry));
      }
    } else {
      for (auto& [key, value] : map) {
        auto written_key = key;
        visit(written_key);
        visit(value);
      }
    }
  }
};

/// Appends the state of what it visits to `bytes`.
class StateWriter : public StateArchive<StateWriter> {
 public:
  static constexpr bool kReads = false;
  explicit StateWriter(std::vector<std::uint8_t>& bytes) : bytes_(bytes) {}

  template <typename T>
  void integer(T value) {
    using Unsigned = std::make_unsigned_t<T>;
    const auto bits = static_cast<Unsigned>(value);
    for (std::size_t i = 0; i < sizeof(T); ++i) {
      bytes_.push_back(static_cast<std::uint8_t>(bits >> (8 * i)));
    }
  }
  void size(std::uint64_t n) { integer(n); }
  bool ok() const { return true; }
  void fail(const std::string&) {}

 private:
  std::vector<std::uint8_t>& bytes_;
};

/// Reads what StateWriter wrote into the objects it visits. Once the bytes run out or a size
/// is impossible it stops (every later value reads as zero) and `error()` says where.
class StateReader : public StateArchive<StateReader> {
 public:
  static constexpr bool kReads = true;
  StateReader(const std::uint8_t* bytes, std::size_t size) : bytes_(bytes), size_(size) {}

  template <typename T>
  void integer(T& value) {
    using Unsigned = std::make_unsigned_t<T>;
    Unsigned bits = 0;
    if (!take(sizeof(T))) {
      value = 0;
      return;
    }
    for (std::size_t i = 0; i < sizeof(T); ++i) {
      bits = static_cast<Unsigned>(bits |
                                   static_cast<Unsigned>(Unsigned{bytes_[offset_ + i]} << (8 * i)));
    }
    offset_ += sizeof(T);
    value = static_cast<T>(bits);
    if constexpr (std::is_same_v<T, std::int64_t>) {
      if (value < -kLatestStateTime_ns || value > kLatestStateTime_ns) {
        offset_ -= sizeof(T);
        fail("a time of " + std::to_string(value) + " ns, beyond +-2^61 ns");
        value = 0;
      }
    }
  }
  /// A container's element count: each element takes at least one byte, so a count beyond
  /// the bytes left is corrupt.
  void size(std::uint64_t& n) {
    integer(n);
    if (n > size_ - offset_) {
      fail("a container claims " + std::to_string(n) + " elements with " +
           std::to_string(size_ - offset_) + " bytes left");
      n = 0;
    }
  }
  bool ok() const { return error_.empty(); }
  const std::string& error() const { return error_; }
  /// Whether every byte was read: a state shorter than its bytes is of another layout.
  bool finished() const { return ok() && offset_ == size_; }
  std::size_t offset() const { return offset_; }
  /// Stops the reader; the first reason is kept, with where it was found.
  void fail(const std::string& why) {
    if (ok()) error_ = why + " (byte " + std::to_string(offset_) + ")";
    offset_ = size_;
  }

 private:
  bool take(std::size_t n) {
    if (!ok()) return false;
    if (n <= size_ - offset_) return true;
    fail("the state ends early");
    return false;
  }

  const std::uint8_t* bytes_;
  std::size_t size_;
  std::size_t offset_ = 0;
  std::string error_;
};

}  // namespace monorail::navigation
