#pragma once
// The reference paper's section 4 case, reproduced: the DC280-class crane at a uniform 2 m/s on
// a straight track at 39 deg 56' N 116 deg 20' E, the paper's fibre-optic IMU at 100 Hz, a
// coning motion of angular frequency pi/10 laid over the cab's vibration, compensated with
// N = 2, 3 and 4 sub-samples.
//
// What is compared with what (the paper does not say):
// - coning error of an update: the exact rotation vector of b(k) relative to b(k-1) in inertial
//   space, from the true attitudes, minus the algorithm's phi from perfect increments, rad;
// - sculling error of an update: the exact specific-force velocity increment resolved in
//   b(k-1), int C_b(k-1)b(t) f_b dt by fine quadrature, minus the algorithm's
//   sum dv + rotation + sculling terms from perfect increments, m/s;
// both over the updates of the uniform-speed window, per body axis. Perfect increments keep the
// sensor errors, which are the same for every N, out of the comparison.
// - navigation error: the strapdown on the fibre-optic IMU's increments, aligned while the crane
//   stands (the paper starts aligned), at the end of the uniform-speed window against the truth.
#include <array>
#include <vector>

#include "monorail/simulation/simulation.hpp"

namespace monorail::experiments {

struct PaperCaseConfig {
  double align_s = 300.0;    ///< the crane stands while the SINS aligns
  double uniform_s = 150.0;  ///< the paper's 150 s at 2 m/s
  double rate_hz = 100.0;
  double cone_rate_radps = 0.3141592653589793;  ///< pi / 10
  /// The paper gives no cone angle; we take the cab's pitch amplitude of its Figure 13.
  double cone_half_angle_rad = 1.35 * 0.017453292519943295;
  std::uint64_t seed = 1;
};

struct AxisStatistics {
  std::array<double, 3> mean{};
  std::array<double, 3> standard_deviation{};
  std::array<double, 3> max{};  ///< the value of largest magnitude, with its sign
};

struct PaperErrorSample {
  double t_s;
  Eigen::Vector3d coning_rad;
  Eigen::Vector3d sculling_mps;
};

struct PaperCaseResult {
  int subsamples = 0;
  AxisStatistics coning_rad;
  AxisStatistics sculling_mps;
  std::vector<PaperErrorSample> series;   ///< every update of the uniform window
  double final_horizontal_error_m = 0.0;  ///< fibre-optic IMU, after alignment
  double final_vertical_error_m = 0.0;
  double final_attitude_error_rad = 0.0;
  double perfect_horizontal_error_m = 0.0;  ///< the same with perfect increments: algorithm only
  double perfect_attitude_error_rad = 0.0;
};

struct PaperVibrationSample {
  double t_s;
  double heave_m;
  double pitch_rad;
};

/// Compensation errors only, for the other reading of "N sub-samples at 100 Hz": a fixed
/// update interval (40 ms), the sample rate N / T (50, 75 and 100 Hz).
struct PaperIntervalResult {
  int subsamples = 0;
  double rate_hz = 0.0;
  AxisStatistics coning_rad;
  AxisStatistics sculling_mps;
};

struct PaperCase {
  std::vector<PaperCaseResult> results;             ///< N = 2, 3, 4 at the configured rate
  std::vector<PaperIntervalResult> fixed_interval;  ///< N = 2, 3, 4 in four samples' interval
  std::vector<PaperVibrationSample> vibration;      ///< the cab over the uniform window, 100 Hz
};

/// The scenario of the case (for the record and for reuse).
simulation::SimulationScenario paperScenario(const PaperCaseConfig& config);
navigation::Result<PaperCase> runPaperCase(const PaperCaseConfig& config);

}  // namespace monorail::experiments
