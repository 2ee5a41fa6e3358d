#include "monorail/simulation/simulation.hpp"

#include <cmath>
#include <numbers>
#include <string>

#include "monorail/navigation/validation.hpp"

namespace monorail::simulation {

namespace {

enum Stream : std::uint64_t { kVertical, kLateral, kImuNoise, kSurvey, kReader, kImuUnit, kDrive };

navigation::Result<navigation::Success> prefixed(const char* section,
                                                 navigation::Result<navigation::Success> result) {
  if (result) return result;
  return navigation::Error{std::string(section) + "." + result.error().message};
}

}  // namespace

std::uint64_t streamSeed(std::uint64_t seed, std::uint64_t stream) {
  std::uint64_t z = seed + 0x9E3779B97F4A7C15ULL * (stream + 1);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

std::vector<navigation::TrackVertex> surveyTrack(const TrackGeometry& geometry) {
  std::vector<navigation::TrackVertex> vertices;
  for (double s = 0.0;; s = std::min(s + 1.0, geometry.length_m())) {
    vertices.push_back({s, geometry.geodetic(geometry.position_a(s))});
    if (s >= geometry.length_m()) break;
  }
  return vertices;
}

ImuErrorModel imuUnit(const SimulationScenario& scenario, std::uint64_t unit_seed) {
  if (!scenario.imu) return {};
  GaussianSource gaussian(unit_seed);
  return ImuErrorModel::drawn(*scenario.imu, gaussian);
}

navigation::Result<navigation::Success> validate(const SimulationScenario& s) {
  for (auto check :
       {prefixed("track", validate(s.track)), prefixed("vertical", validate(s.vertical)),
        prefixed("lateral", validate(s.lateral)), prefixed("crane", validate(s.crane)),
        prefixed("motion", validate(s.motion)), prefixed("tags", validate(s.tags)),
        prefixed("reader", validate(s.reader)), validate(s.drive)}) {
    if (!check) return check;
  }
  if (auto rate = navigation::requireInRange("imu.rate_hz", s.imu_rate_hz, 10.0, 1000.0); !rate)
    return rate;
  if (s.imu) {
    if (auto imu = navigation::validate(*s.imu); !imu) return imu;
  }
  if (auto hang = navigation::requireInRange("crane.hang_m", s.hang_m, 0.0, 5.0); !hang)
    return hang;
  if (auto sway = navigation::requireInRange(
          "crane.sway_amplitude_deg", s.sway.amplitude_rad * 180.0 / std::numbers::pi, 0.0, 5.0);
      !sway)
    return sway;
  if (auto period = navigation::requireInRange("crane.sway_period_s", s.sway.period_s, 0.5, 20.0);
      !period)
    return period;
  double track_length = 0.0;
  for (const TrackSegment& segment : s.track.segments) track_length += segment.length_m;
  const double end = SpeedProfile(s.motion).end_chainage_m();
  if (end > track_length) {
    return navigation::Error{"motion: the run ends at chainage " + std::to_string(end) +
                             " m, beyond the track's " + std::to_string(track_length) + " m"};
  }
  return navigation::Success{};
}

void simulate(const SimulationScenario& scenario, std::uint64_t seed, SimulationSink& sink) {
  const TrackGeometry geometry(scenario.track);
  for (const navigation::TrackVertex& vertex : surveyTrack(geometry)) {
    sink.trackVertex(vertex.chainage_m, vertex.position);
  }
  const std::vector<Tag> tags =
      layTags(scenario.tags, geometry.length_m(), streamSeed(seed, kSurvey));
  for (const Tag& tag : tags) sink.tag(tag);

  const SpeedProfile profile(scenario.motion);
  const double duration_s = profile.duration_s();
  // The track reaches a little beyond the rail's ends for the overhanging wheels.
  const double irregular_length = geometry.length_m() + 10.0;
  const TrackIrregularity vertical(scenario.vertical, irregular_length,
                                   streamSeed(seed, kVertical));
  const TrackIrregularity lateral(scenario.lateral, irregular_length, streamSeed(seed, kLateral));
  const CabVibration vibration(scenario.crane, vertical, lateral, profile, duration_s + 1.0);
  const CabTrajectory trajectory(geometry, profile, scenario.vibration ? &vibration : nullptr,
                                 scenario.hang_m, scenario.crane.wheelbase_m, ConingOverlay{},
                                 scenario.sway);
  const ImuSynthesizer synthesizer(trajectory);
  ImuErrorInjector injector(imuUnit(scenario, streamSeed(seed, kImuUnit)),
                            streamSeed(seed, kImuNoise));

  const auto truthAt = [&](std::int64_t t_ns) {
    const double t_s = navigation::secondsFromNanoseconds(t_ns);
    return TruthRow{trajectory.chainage_m(t_s), trajectory.speed_mps(t_s), trajectory.truth(t_ns)};
  };
  const auto period_ns = static_cast<std::int64_t>(std::llround(1e9 / scenario.imu_rate_hz));
  const auto samples =
      static_cast<std::int64_t>(std::floor(duration_s * 1e9 / static_cast<double>(period_ns)));
  sink.truth(truthAt(0));
  for (std::int64_t k = 1; k <= samples; ++k) {
    const navigation::ImuSample exact = synthesizer.sample((k - 1) * period_ns, k * period_ns);
    sink.imu(injector.apply(exact, navigation::secondsFromNanoseconds(period_ns)));
    sink.truth(truthAt(k * period_ns));
  }

  RfidReaderModel reader(scenario.reader, tags, streamSeed(seed, kReader));
  std::vector<navigation::RfidRead> reads;
  for (std::int64_t t_ns = reader.nextRound_ns();
       navigation::secondsFromNanoseconds(t_ns) <= duration_s; t_ns = reader.nextRound_ns()) {
    reads.clear();
    reader.round(t_ns, trajectory.chainage_m(navigation::secondsFromNanoseconds(t_ns)), reads);
    for (const navigation::RfidRead& read : reads) sink.rfid(read);
  }

  if (!scenario.drive.enabled) return;
  DriveUnitModel drive(scenario.drive, streamSeed(seed, kDrive));
  for (std::int64_t t_ns = drive.period_ns();
       navigation::secondsFromNanoseconds(t_ns) <= duration_s; t_ns += drive.period_ns()) {
    const double t_s = navigation::secondsFromNanoseconds(t_ns);
    // The profile is crane control's command: the speed it drives at.
    const auto reading = drive.read(t_ns, profile, geometry, profile.chainage(t_s).first);
    if (reading) sink.drive(*reading);
  }
}

}  // namespace monorail::simulation
