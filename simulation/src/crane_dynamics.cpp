#include "monorail/simulation/crane_dynamics.hpp"

#include <string>

#include "monorail/navigation/earth.hpp"
#include "monorail/simulation/track_irregularity.hpp"

namespace monorail::simulation {

namespace {
using C = CraneState;
}  // namespace

navigation::Result<navigation::Success> validate(const CraneParameters& p) {
  const struct {
    const char* name;
    double value;
  } positive[] = {
      {"cab_mass_kg", p.cab_mass_kg},
      {"driving_unit_mass_kg", p.driving_unit_mass_kg},
      {"cab_pitch_inertia_kgm2", p.cab_pitch_inertia_kgm2},
      {"cab_roll_inertia_kgm2", p.cab_roll_inertia_kgm2},
      {"cab_yaw_inertia_kgm2", p.cab_yaw_inertia_kgm2},
      {"unit_yaw_inertia_kgm2", p.unit_yaw_inertia_kgm2},
      {"wheelbase_m", p.wheelbase_m},
      {"guide_half_base_m", p.guide_half_base_m},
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
      return navigation::Error{std::string(field.name) +
                               ": expected a positive value below 1e9, got " +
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
      {"mount_roll_damping_nmsprad", p.mount_roll_damping_nmsprad},
  };
  for (const auto& field : damping) {
    if (!(field.value >= 0.0 && field.value < 1e9)) {
      return navigation::Error{std::string(field.name) + ": expected a value in [0, 1e9), got " +
                               std::to_string(field.value)};
    }
  }
  if (p.bearing_wheel_pairs < 1 || p.bearing_wheel_pairs > 16) {
    return navigation::Error{"bearing_wheel_pairs: expected 1..16, got " +
                             std::to_string(p.bearing_wheel_pairs)};
  }
  return navigation::Success{};
}

TrackInput trackInput(const CraneParameters& p, const TrackIrregularity& vertical,
                      const TrackIrregularity& lateral, double s_m, double speed_mps) {
  TrackInput input;
  const int pairs = p.bearing_wheel_pairs;
  for (int wheel = 0; wheel < pairs; ++wheel) {
    const double offset =
        pairs == 1 ? 0.0 : p.wheelbase_m * (static_cast<double>(wheel) / (pairs - 1) - 0.5);
    const TrackIrregularity::Profile under = vertical.profile(s_m + offset);
    input.z3_m += under.height_m / pairs;
    input.z3_rate_mps += under.slope * speed_mps / pairs;
  }
  const double g = p.guide_half_base_m;
  const TrackIrregularity::Profile front = lateral.profile(s_m + g);
  const TrackIrregularity::Profile rear = lateral.profile(s_m - g);
  input.y3_front_m = front.height_m;
  input.y3_front_rate_mps = front.slope * speed_mps;
  input.y3_rear_m = rear.height_m;
  input.y3_rear_rate_mps = rear.slope * speed_mps;
  return input;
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

  // Lateral plane. A point of the cab h above its centre of mass and x ahead of it moves
  // y1 - h gamma + x psi1 sideways (small angles; roll positive right side down, y left); a
  // point of the unit x ahead of its centre moves y2 + x psi2.
  const double y1 = s.position(C::kCabSway);
  const double gamma = s.position(C::kCabRoll);
  const double psi1 = s.position(C::kCabYaw);
  const double y2 = s.position(C::kUnitSway);
  const double psi2 = s.position(C::kUnitYaw);
  const double h = p_.mount_height_m;
  const double mount_base = y1 - h * gamma - y2;
  const double mount_base_rate =
      s.rate(C::kCabSway) - h * s.rate(C::kCabRoll) - s.rate(C::kUnitSway);
  const double yaw_difference = psi1 - psi2;
  const double yaw_difference_rate = s.rate(C::kCabYaw) - s.rate(C::kUnitYaw);
  // Two links fore, two aft, acting on the cab (minus) and the unit (plus).
  const double fore_force =
      2.0 * p_.mount_lateral_stiffness_npm * (mount_base + a1 * yaw_difference) +
      2.0 * p_.mount_lateral_damping_nspm * (mount_base_rate + a1 * yaw_difference_rate);
  const double aft_force =
      2.0 * p_.mount_lateral_stiffness_npm * (mount_base - a2 * yaw_difference) +
      2.0 * p_.mount_lateral_damping_nspm * (mount_base_rate - a2 * yaw_difference_rate);
  const double g = p_.guide_half_base_m;
  const double front_guide =
      2.0 * p_.guide_stiffness_npm * (y2 + g * psi2 - in.y3_front_m) +
      2.0 * p_.guide_damping_nspm *
          (s.rate(C::kUnitSway) + g * s.rate(C::kUnitYaw) - in.y3_front_rate_mps);
  const double rear_guide =
      2.0 * p_.guide_stiffness_npm * (y2 - g * psi2 - in.y3_rear_m) +
      2.0 * p_.guide_damping_nspm *
          (s.rate(C::kUnitSway) - g * s.rate(C::kUnitYaw) - in.y3_rear_rate_mps);
  const double lateral_force = fore_force + aft_force;
  a(C::kCabSway) = -lateral_force / p_.cab_mass_kg;
  // Moments about the cab's centre of mass: the lateral mount forces act h above it; the
  // mounts' vertical reaction, the cab's weight m g, acts at the mount point, which the roll
  // has moved h gamma sideways, so it restores the cab like a pendulum.
  a(C::kCabRoll) =
      (h * lateral_force - p_.cab_mass_kg * navigation::kStandardGravity_mps2 * h * gamma) /
      p_.cab_roll_inertia_kgm2;
  a(C::kCabYaw) = -(a1 * fore_force - a2 * aft_force) / p_.cab_yaw_inertia_kgm2;
  a(C::kUnitSway) = (lateral_force - front_guide - rear_guide) / p_.driving_unit_mass_kg;
  a(C::kUnitYaw) = (a1 * fore_force - a2 * aft_force - g * (front_guide - rear_guide)) /
                   p_.unit_yaw_inertia_kgm2;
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

}  // namespace monorail::simulation
