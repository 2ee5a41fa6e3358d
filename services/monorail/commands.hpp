#pragma once
// The subcommands of the offline `monorail` tool: options as plain structs, filled and range-
// checked by main.cpp, each run by a function that returns the process exit code.
#include <array>
#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace monorail::tool {

inline constexpr int kExitOk = 0;
/// Bad input, bad option or unwritable output: the message names the place.
inline constexpr int kExitBadInput = 2;

struct SinsOptions {
  std::string imu_path;
  std::string out_path;
  int subsamples = 4;
  std::string frame;                               ///< "earth" or "inertial"
  std::optional<std::array<double, 4>> init_quat;  ///< q_nb, w,x,y,z
  std::optional<std::array<double, 3>> init_lla;   ///< lat_deg, lon_deg, h_m
  std::array<double, 3> init_vel{};                ///< m/s, ENU or inertial axes
  std::optional<double> align_s;                   ///< stationary alignment window, s
};
int runSins(const SinsOptions& options);

struct SynthOptions {
  std::string motion;  ///< stationary, eastward or coning
  double seconds = 450.0;
  double rate_hz = 100.0;
  std::array<double, 3> lla{39.0 + 56.0 / 60.0, 116.0 + 20.0 / 60.0, 0.0};  ///< deg, deg, m
  std::array<double, 3> attitude_deg{0.0, 0.0, 0.0};  ///< roll, pitch, yaw (CCW from East)
  double speed_mps = 2.0;                             ///< eastward
  double cone_half_angle_deg = 0.5;                   ///< coning
  double cone_frequency_hz = 0.05;                    ///< coning: pi/10 rad/s as in the paper
  std::string errors = "none";                        ///< none or paper-fog
  std::uint64_t seed = 1;
  std::string imu_path;
  std::string truth_path;
};
int runSynth(const SynthOptions& options);

struct SimulateOptions {
  std::string scenario_path;
  std::uint64_t seed = 1;
  std::string out_dir;
};
int runSimulate(const SimulateOptions& options);

struct PaperOptions {
  std::string out_dir;
  double uniform_s = 150.0;
  double align_s = 300.0;
  std::uint64_t seed = 1;
};
int runPaper(const PaperOptions& options);

struct CompareOptions {
  std::string nav_path;
  std::string truth_path;
};
int runCompare(const CompareOptions& options);

struct FuseOptions {
  std::string imu_path;
  std::string rfid_path;
  std::optional<std::string> drive_path;  ///< crane control's drive (CSV); none: IMU and tags
  /// A crane's configuration: the navigation as its services run it ([navigation]). Each of
  /// the options below, when given, takes the place of its key; without a file they are the
  /// template's defaults, and the track, tags and stand must be given.
  std::optional<std::string> config_path;
  std::optional<std::string> track_path;
  std::optional<std::string> tags_path;
  std::optional<double> init_chainage_m;
  std::optional<double> align_s;
  std::optional<std::string> compensation;  ///< interpolated or paper
  std::optional<int> subsamples;            ///< of the paper's algorithm
  std::string out_path;
  std::optional<std::string> events_path;  ///< fixes and tag events (CSV)
};
int runFuse(const FuseOptions& options);

struct StopTrialOptions {
  std::string scenario_path;
  /// What the crane's commissioning knows, as its services read it: [navigation] for the
  /// filter, [advisor] for crane control's answer; without it the template's defaults. Never
  /// the scenario's crane, which is the simulator's hidden truth.
  std::optional<std::string> config_path;
  int runs = 50;
  std::uint64_t seed = 1;
  double tolerance_m = 0.1;
  double parked_s = 0.0;                    ///< after each stop, parked this long
  std::optional<std::string> compensation;  ///< interpolated or paper, instead of the file's
  bool without_drive = false;               ///< the IMU and the tags alone, whatever the file says
  int threads = 2;
  /// Each target this far past a tag the crane passes, m: MIN MAX (default 10 150).
  std::vector<double> past_tag_m;
  std::string summary_path;
};
int runStopTrial(const StopTrialOptions& options);

/// Reprocessing found outputs other than the recorded ones (with --check).
inline constexpr int kExitDifferent = 1;

struct ReprocessOptions {
  std::string capture_path;
  std::string config_path;  ///< the crane's configuration; empty: the capture's attachment
  std::string crane_id;     ///< empty: the configuration's
  std::string out_path;     ///< empty: compare only
  bool check = false;       ///< exit kExitDifferent unless identical
};
int runReprocess(const ReprocessOptions& options);

struct ReportOptions {
  std::string capture_path;
  std::string out_dir;
  std::string crane_id;  ///< empty: every crane of the capture
};
int runReport(const ReportOptions& options);

}  // namespace monorail::tool
