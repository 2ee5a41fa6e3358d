#include "monorail/simulation/simulated_crane.hpp"

#include <algorithm>
#include <cmath>

namespace monorail::simulation {

namespace {

std::uint64_t seedOf(std::uint64_t run_seed, CraneStream stream) {
  return streamSeed(run_seed, static_cast<std::uint64_t>(stream));
}

/// The vibration model reads the driver's first steps when it is built.
navigation::DriverModel startedDriver(const navigation::DriverModelConfig& config,
                                      double start_chainage_m) {
  navigation::DriverModel driver(config, start_chainage_m);
  driver.advanceTo(0.01);
  return driver;
}

}  // namespace

/// The parts that point at each other: built once, in order, never moved.
struct SimulatedCrane::Devices {
  Devices(const SimulationScenario& s, const navigation::DriverModelConfig& driver_config,
          const std::vector<Tag>& tags, std::uint64_t run_seed)
      : geometry(s.track),
        vertical(s.vertical, geometry.length_m() + 10.0, seedOf(run_seed, CraneStream::kVertical)),
        lateral(s.lateral, geometry.length_m() + 10.0, seedOf(run_seed, CraneStream::kLateral)),
        driver(startedDriver(driver_config, s.motion.start_chainage_m)),
        vibration(s.crane, vertical, lateral, driver, 0.005),
        trajectory(geometry, driver, s.vibration ? &vibration : nullptr, s.hang_m,
                   s.crane.wheelbase_m, ConingOverlay{}, s.sway),
        synthesizer(trajectory),
        imu(imuUnit(s, seedOf(run_seed, CraneStream::kImuUnit)),
            seedOf(run_seed, CraneStream::kImuNoise)),
        reader(s.reader, tags, seedOf(run_seed, CraneStream::kReader)),
        drive(s.drive, seedOf(run_seed, CraneStream::kDrive)) {}

  TrackGeometry geometry;
  TrackIrregularity vertical;
  TrackIrregularity lateral;
  navigation::DriverModel driver;
  CabVibration vibration;
  CabTrajectory trajectory;
  ImuSynthesizer synthesizer;
  ImuErrorInjector imu;
  RfidReaderModel reader;
  DriveUnitModel drive;
};

SimulatedCrane::SimulatedCrane(const SimulationScenario& scenario,
                               const navigation::DriverModelConfig& driver, std::uint64_t run_seed)
    : scenario_(scenario),
      tags_(layTags(scenario.tags, TrackGeometry(scenario.track).length_m(),
                    seedOf(run_seed, CraneStream::kSurvey))),
      devices_(std::make_unique<Devices>(scenario, driver, tags_, run_seed)),
      period_ns_(static_cast<std::int64_t>(std::llround(1e9 / scenario.imu_rate_hz))),
      next_round_ns_(devices_->reader.nextRound_ns()),
      next_drive_ns_(devices_->drive.period_ns()) {}

SimulatedCrane::~SimulatedCrane() = default;

SimulatedCrane::Step SimulatedCrane::step() {
  const std::int64_t t_ns = ++k_ * period_ns_;
  const double t_s = navigation::secondsFromNanoseconds(t_ns);
  // The crane drives on to just past this sample; commands act only after the delay.
  devices_->driver.advanceTo(t_s + 2e-3);
  devices_->vibration.extendTo(t_s + 1e-3);
  Step step;
  for (; next_round_ns_ < t_ns; next_round_ns_ = devices_->reader.nextRound_ns()) {
    const double chainage =
        devices_->trajectory.chainage_m(navigation::secondsFromNanoseconds(next_round_ns_));
    devices_->reader.round(next_round_ns_, chainage, step.reads);
  }
  for (; scenario_.drive.enabled && next_drive_ns_ <= t_ns;
       next_drive_ns_ += devices_->drive.period_ns()) {
    if (auto reading = devices_->drive.read(next_drive_ns_, devices_->driver, devices_->geometry,
                                            commanded_mps_)) {
      step.drive.push_back(*reading);
    }
  }
  const navigation::ImuSample exact = devices_->synthesizer.sample(t_ns - period_ns_, t_ns);
  step.imu = devices_->imu.apply(exact, navigation::secondsFromNanoseconds(period_ns_));
  // The next sample starts where this one ended: nothing reads the cab before that.
  devices_->vibration.forgetBefore(t_s);
  return step;
}

void SimulatedCrane::command(double t_s, double speed_mps) {
  devices_->driver.command(t_s, speed_mps);
  commanded_mps_ = speed_mps;
}

navigation::Jet SimulatedCrane::truth(double t_s) const {
  return devices_->driver.chainage(t_s);
}

double SimulatedCrane::drivenUntil_s() const {
  return devices_->driver.drivenUntil_s();
}

std::vector<navigation::TrackVertex> SimulatedCrane::surveyedVertices() const {
  return surveyTrack(devices_->geometry);
}

std::vector<navigation::SurveyedTag> SimulatedCrane::surveyedTags() const {
  std::vector<navigation::SurveyedTag> surveyed;
  for (const Tag& tag : tags_) {
    surveyed.push_back(
        {tag.epc, tag.surveyed_chainage_m, std::max(scenario_.tags.survey_sigma_m, 1e-3)});
  }
  return surveyed;
}

navigation::TrackMap SimulatedCrane::surveyedMap() const {
  return std::move(navigation::TrackMap::build(surveyedVertices(), surveyedTags())).value();
}

double SimulatedCrane::trackLength_m() const {
  return devices_->geometry.length_m();
}

}  // namespace monorail::simulation
