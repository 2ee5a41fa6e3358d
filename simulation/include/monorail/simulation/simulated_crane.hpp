#pragma once
// One simulated crane with its devices, stepped one IMU sample at a time, driven by speed
// commands as crane control would give them: the closed loop of the stop trial and of the
// simulator service. Everything follows from the scenario, the driver and the run's seed.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "monorail/navigation/driver_model.hpp"
#include "monorail/navigation/stop_advisor.hpp"
#include "monorail/navigation/track_map.hpp"
#include "monorail/simulation/simulation.hpp"

namespace monorail::simulation {

class SimulatedCrane {
 public:
  /// `scenario` must be valid; the crane stands at the motion's start chainage.
  SimulatedCrane(const SimulationScenario& scenario, const navigation::DriverModelConfig& driver,
                 std::uint64_t run_seed);
  ~SimulatedCrane();
  SimulatedCrane(const SimulatedCrane&) = delete;
  SimulatedCrane& operator=(const SimulatedCrane&) = delete;

  struct Step {
    navigation::ImuSample imu;  ///< the sample ending now, with the IMU's errors
    std::vector<navigation::RfidRead>
        reads;  ///< of the reader's rounds since the last step, in time order
    std::vector<navigation::DriveReading> drive;  ///< crane control's, since the last step
  };
  /// Advances one IMU period.
  Step step();
  /// Speed command at `t_s` (not before the last), acting after the driver's delay.
  void command(double t_s, double speed_mps);

  std::int64_t now_ns() const { return k_ * period_ns_; }
  std::int64_t period_ns() const { return period_ns_; }
  /// The true chainage and speed of the IMU at t_s, up to the last step.
  navigation::Jet truth(double t_s) const;
  /// Until when the crane has been driven (a little past the last step).
  double drivenUntil_s() const;

  const std::vector<Tag>& tags() const { return tags_; }
  const SimulationScenario& scenario() const { return scenario_; }
  /// The surveyed track, a vertex every metre.
  std::vector<navigation::TrackVertex> surveyedVertices() const;
  /// The tags where the survey put them, with the survey's sigma.
  std::vector<navigation::SurveyedTag> surveyedTags() const;
  /// The surveyed map: those vertices and tags.
  navigation::TrackMap surveyedMap() const;
  double trackLength_m() const;

 private:
  struct Devices;
  SimulationScenario scenario_;
  std::vector<Tag> tags_;
  std::unique_ptr<Devices> devices_;
  std::int64_t period_ns_;
  std::int64_t next_round_ns_;
  std::int64_t next_drive_ns_;
  double commanded_mps_ = 0.0;
  std::int64_t k_ = 0;
};

/// Seeds of the streams of one run, derived from the run's seed.
enum class CraneStream : std::uint64_t {
  kVertical,
  kLateral,
  kImuNoise,
  kSurvey,
  kReader,
  kTarget,
  kImuUnit,
  kDrive,
};

}  // namespace monorail::simulation
