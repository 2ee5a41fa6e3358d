#include "monorail/core/crane_dynamics.hpp"

#include <string>

namespace monorail::core {

namespace {
constexpr double kGravity_mps2 = 9.80665;
using C = CraneState;
}  // namespace

Result<Success> validate(const CraneParameters& p) {
  const struct {
    const char* name;
    double value;
  } positive[] = {
      {"cab_mass_kg", p.cab_mass_kg},
      {"driving_unit_mass_kg", p.driving_unit_mass_kg},
      {"cab_pitch_inertia_kgm2", p.cab_pitch_inertia_kgm2},
      {"cab_roll_inertia_kgm2", p.cab_roll_inertia_kgm2},
      {"fore_mount_arm_m", p.fore_mount_arm_m},
      {"aft_mount_arm_m", p.aft_mount_arm_m},
      {"mount_height_m", p.mount_height_m},
      {"wheel_stiffness_npm", p.wheel_stiffness_npm},
      {"guide_stiffness_npm", p.guide_stiffness_npm},
      {"mount_stiffness_npm", p.mount_stiffness_npm},
      {"mount_lateral_stiffness_npm", p.mount_lateral_stiffness_npm},
  };
  for (const auto& field : positive) {
    if (!(field.value > 0.0 && field.value < 1e9)) {
      return Error{std::string(field.name) + ": expected a positive value below 1e9, got " +
                   std::to_string(field.value)};
    }
  }
  const struct {
    const char* name;
    double value;
  } damping[] = {
      {"wheel_damping_nspm", p.wheel_damping_nspm},
      {"guide_damping_nspm", p.guide_damping_nspm},
      {"mount_damping_nspm", p.mount_damping_nspm},
      {"mount_lateral_damping_nspm", p.mount_lateral_damping_nspm},
  };
  for (const auto& field : damping) {
    if (!(field.value >= 0.0 && field.value < 1e9)) {
      return Error{std::string(field.name) + ": expected a value in [0, 1e9), got " +
                   std::to_string(field.value)};
    }
  }
  return Success{};
}

CraneDynamics::CraneDynamics(const CraneParameters& parameters) : p_(parameters) {}

Eigen::Matrix<double, C::kCoordinates, 1> CraneDynamics::accelerations(const CraneState& s,
                                                                       const TrackInput& in) const {
  Eigen::Matrix<double, C::kCoordinates, 1> a;
  // Pitch plane (eq. 7): the two hanger pairs, fore (A) and aft (B).
  const double z1 = s.position(C::kCabHeave);
  const double theta = s.position(C::kCabPitch);
  const double z2 = s.position(C::kUnitHeave);
  const double z1_rate = s.rate(C::kCabHeave);
  const double theta_rate = s.rate(C::kCabPitch);
  const double z2_rate = s.rate(C::kUnitHeave);
  const double a1 = p_.fore_mount_arm_m;
  const double a2 = p_.aft_mount_arm_m;
  const double stretch_a = z1 + a1 * theta - z2;
  const double stretch_b = z1 - a2 * theta - z2;
  const double stretch_a_rate = z1_rate + a1 * theta_rate - z2_rate;
  const double stretch_b_rate = z1_rate - a2 * theta_rate - z2_rate;
  const double force_a =
      2.0 * p_.mount_stiffness_npm * stretch_a + 0.5 * p_.mount_damping_nspm * stretch_a_rate;
  const double force_b =
      2.0 * p_.mount_stiffness_npm * stretch_b + 0.5 * p_.mount_damping_nspm * stretch_b_rate;
  const double wheel_force = 4.0 * p_.wheel_stiffness_npm * (z2 - in.z3_m) +
                             4.0 * p_.wheel_damping_nspm * (z2_rate - in.z3_rate_mps);
  a(C::kCabHeave) = -(force_a + force_b) / p_.cab_mass_kg;
  a(C::kCabPitch) = -(a1 * force_a - a2 * force_b) / p_.cab_pitch_inertia_kgm2;
  a(C::kUnitHeave) = (force_a + force_b - wheel_force) / p_.driving_unit_mass_kg;

  // Lateral/roll plane: the mounts are h above the cab's centre of mass, so the mount point
  // moves y1 - h gamma (small angles; roll positive right side down, y left).
  const double y1 = s.position(C::kCabSway);
  const double gamma = s.position(C::kCabRoll);
  const double y2 = s.position(C::kUnitSway);
  const double h = p_.mount_height_m;
  const double lateral_stretch = y1 - h * gamma - y2;
  const double lateral_stretch_rate =
      s.rate(C::kCabSway) - h * s.rate(C::kCabRoll) - s.rate(C::kUnitSway);
  // Four hanger links act laterally.
  const double lateral_force = 4.0 * p_.mount_lateral_stiffness_npm * lateral_stretch +
                               4.0 * p_.mount_lateral_damping_nspm * lateral_stretch_rate;
  const double guide_force = 4.0 * p_.guide_stiffness_npm * (y2 - in.y3_m) +
                             4.0 * p_.guide_damping_nspm * (s.rate(C::kUnitSway) - in.y3_rate_mps);
  // Moments about the cab's centre of mass: the lateral mount force acts h above it; the
  // mounts' vertical reaction, the cab's weight m g, acts at the mount point, which the roll
  // has moved h gamma sideways, so it restores the cab like a pendulum.
  a(C::kCabSway) = -lateral_force / p_.cab_mass_kg;
  a(C::kCabRoll) =
      (h * lateral_force - p_.cab_mass_kg * kGravity_mps2 * h * gamma) / p_.cab_roll_inertia_kgm2;
  a(C::kUnitSway) = (lateral_force - guide_force) / p_.driving_unit_mass_kg;
  return a;
}

CraneState::Vector CraneDynamics::derivative(const CraneState::Vector& x,
                                             const TrackInput& input) const {
  CraneState state{x};
  CraneState::Vector dx;
  dx.head<C::kCoordinates>() = x.tail<C::kCoordinates>();
  dx.tail<C::kCoordinates>() = accelerations(state, input);
  return dx;
}

CraneState CraneDynamics::step(const CraneState& state, const TrackInput& start,
                               const TrackInput& middle, const TrackInput& end, double dt_s) const {
  const CraneState::Vector k1 = derivative(state.x, start);
  const CraneState::Vector k2 = derivative(state.x + 0.5 * dt_s * k1, middle);
  const CraneState::Vector k3 = derivative(state.x + 0.5 * dt_s * k2, middle);
  const CraneState::Vector k4 = derivative(state.x + dt_s * k3, end);
  return CraneState{state.x + dt_s / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4)};
}

}  // namespace monorail::core
