#pragma once
// A simulated run of the crane: track, vibration, motion, IMU and RFID reader, from one
// scenario and one seed. The same scenario and seed give the same outputs, bit for bit.
#include <cstdint>
#include <optional>
#include <vector>

#include "monorail/navigation/track_map.hpp"
#include "monorail/simulation/cab_trajectory.hpp"
#include "monorail/simulation/drive_unit.hpp"
#include "monorail/simulation/imu_error_model.hpp"
#include "monorail/simulation/rfid_model.hpp"

namespace monorail::simulation {

struct SimulationScenario {
  TrackGeometryConfig track;
  TrackIrregularityConfig vertical = defaultVerticalTrack();
  TrackIrregularityConfig lateral = defaultLateralTrack();
  bool vibration = true;  ///< the crane's multi-body vibration on the irregular track
  CraneParameters crane;
  double hang_m = 1.5;  ///< rail centre line down to the cab's centre of mass (the IMU)
  SwayOverlay sway;     ///< a swing the cab keeps, standing or moving
  SpeedProfileConfig motion;
  double imu_rate_hz = 100.0;
  /// The IMU's datasheet, from which each run draws its unit; none: a perfect IMU.
  std::optional<navigation::ImuSpecification> imu = navigation::ImuSpecification::paperFibreOptic();
  TagLayoutConfig tags;
  ReaderConfig reader;
  DriveUnitConfig drive;
};

/// The survey of a simulated track as `track.csv` holds it: a vertex every metre and one at
/// the end.
std::vector<navigation::TrackVertex> surveyTrack(const TrackGeometry& geometry);

/// The unit of the scenario's IMU that one run's seed of its unit draws.
ImuErrorModel imuUnit(const SimulationScenario& scenario, std::uint64_t unit_seed);
/// Independent random streams from one seed (splitmix64 of seed and stream number).
std::uint64_t streamSeed(std::uint64_t seed, std::uint64_t stream);

/// Every field, named as in the scenario file ("motion.cruise_speed_mps: ...").
navigation::Result<navigation::Success> validate(const SimulationScenario& scenario);

struct TruthRow {
  double chainage_m = 0.0;
  double speed_mps = 0.0;
  navigation::EarthNavState state;
};

/// Receives the outputs as they are made, so a long run needs no memory for them.
class SimulationSink {
 public:
  virtual ~SimulationSink() = default;
  virtual void trackVertex(double chainage_m, const navigation::Geodetic& position) = 0;
  virtual void tag(const Tag& tag) = 0;
  virtual void imu(const navigation::ImuSample& sample) = 0;
  virtual void truth(const TruthRow& row) = 0;
  virtual void rfid(const navigation::RfidRead& read) = 0;
  virtual void drive(const navigation::DriveReading& reading) = 0;
};

/// Runs the scenario (which must be valid) and feeds the sink: track vertices every metre,
/// tags, then the IMU samples with the truth at t = 0 and at every sample's end, then the
/// reader's reads in time order, then the drive's readings (when the scenario has a drive).
void simulate(const SimulationScenario& scenario, std::uint64_t seed, SimulationSink& sink);

}  // namespace monorail::simulation
