#pragma once
// The one range check every configuration uses, so that every message reads the same:
// "field: expected a value in [low, high], got value".
#include <string>

#include "monorail/navigation/result.hpp"

namespace monorail::navigation {

inline Result<Success> requireInRange(const char* field, double value, double low, double high) {
  if (!(value >= low && value <= high)) {
    return Error{std::string(field) + ": expected a value in [" + std::to_string(low) + ", " +
                 std::to_string(high) + "], got " + std::to_string(value)};
  }
  return Success{};
}

}  // namespace monorail::navigation
