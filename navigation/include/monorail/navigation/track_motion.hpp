#pragma once
// The crane's motion along the rail, however it is made: planned (SpeedProfile) or driven in a
// closed loop (DriverModel).
#include "monorail/navigation/jet.hpp"

namespace monorail::navigation {

class TrackMotion {
 public:
  virtual ~TrackMotion() = default;
  /// Chainage at t with speed and acceleration as its derivatives, m.
  virtual Jet chainage(double t_s) const = 0;
};

}  // namespace monorail::navigation
