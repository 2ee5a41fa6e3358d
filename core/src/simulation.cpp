#include "monorail/core/simulation.hpp"

#include <cmath>
#include <string>

#include "monorail/core/validation.hpp"

namespace monorail::core {

namespace {

enum Stream : std::uint64_t { kVertical, kLateral, kImuNoise, kSurvey, kReader };

Result<Success> prefixed(const char* section, Result<Success> result) {
  if (result) return result;
  return Error{std::string(section) + "." + result.error().message};
}

}  // namespace

std::uint64_t streamSeed(std::uint64_t seed, std::uint64_t stream) {
  std::uint64_t z = seed + 0x9E3779B97F4A7C15ULL * (stream + 1);
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
  return z ^ (z >> 31);
}

std::vector<TrackVertex> surveyTrack(const TrackGeometry& geometry) {
  std::vector<TrackVertex> vertices;
  for (double s = 0.0;; s = std::min(s + 1.0, geometry.length_m())) {
    vertices.push_back({s, geometry.geodetic(geometry.position_a(s))});
    if (s >= geometry.length_m()) break;
  }
  return vertices;
}

ImuErrorModel imuErrorModel(ImuGrade grade) {
  switch (grade) {
    case ImuGrade::kPaperFibreOptic:
      return ImuErrorModel::paperFibreOptic();
    case ImuGrade::kTacticalMems:
      return ImuErrorModel::tacticalMems();
    case ImuGrade::kPerfect:
      break;
  }
  return {};
}

Result<Success> validate(const SimulationScenario& s) {
  for (auto check :
       {prefixed("track", validate(s.track)), prefixed("vertical", validate(s.vertical)),
        prefixed("lateral", validate(s.lateral)), prefixed("crane", validate(s.crane)),
        prefixed("motion", validate(s.motion)), prefixed("tags", validate(s.tags)),
        prefixed("reader", validate(s.reader))}) {
    if (!check) return check;
  }
  if (auto rate = requireInRange("imu.rate_hz", s.imu_rate_hz, 10.0, 1000.0); !rate) return rate;
  if (auto hang = requireInRange("crane.hang_m", s.hang_m, 0.0, 5.0); !hang) return hang;
  double track_length = 0.0;
  for (const TrackSegment& segment : s.track.segments) track_length += segment.length_m;
  const double end = SpeedProfile(s.motion).end_chainage_m();
  if (end > track_length) {
    return Error{"motion: the run ends at chainage " + std::to_string(end) +
                 " m, beyond the track's " + std::to_string(track_length) + " m"};
  }
  return Success{};
}

void simulate(const SimulationScenario& scenario, std::uint64_t seed, SimulationSink& sink) {
  const TrackGeometry geometry(scenario.track);
  for (const TrackVertex& vertex : surveyTrack(geometry)) {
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
                                 scenario.hang_m, scenario.crane.wheelbase_m);
  const ImuSynthesizer synthesizer(trajectory);
  ImuErrorInjector injector(imuErrorModel(scenario.imu_grade), streamSeed(seed, kImuNoise));

  const auto truthAt = [&](std::int64_t t_ns) {
    const double t_s = secondsFromNanoseconds(t_ns);
    return TruthRow{trajectory.chainage_m(t_s), trajectory.speed_mps(t_s), trajectory.truth(t_ns)};
  };
  const auto period_ns = static_cast<std::int64_t>(std::llround(1e9 / scenario.imu_rate_hz));
  const auto samples =
      static_cast<std::int64_t>(std::floor(duration_s * 1e9 / static_cast<double>(period_ns)));
  sink.truth(truthAt(0));
  for (std::int64_t k = 1; k <= samples; ++k) {
    const ImuSample exact = synthesizer.sample((k - 1) * period_ns, k * period_ns);
    sink.imu(injector.apply(exact, secondsFromNanoseconds(period_ns)));
    sink.truth(truthAt(k * period_ns));
  }

  RfidReaderModel reader(scenario.reader, tags, streamSeed(seed, kReader));
  const auto round_ns = static_cast<std::int64_t>(std::llround(1e9 * reader.roundPeriod_s()));
  std::vector<RfidRead> reads;
  for (std::int64_t t_ns = 0; secondsFromNanoseconds(t_ns) <= duration_s; t_ns += round_ns) {
    reads.clear();
    reader.round(t_ns, trajectory.chainage_m(secondsFromNanoseconds(t_ns)), reads);
    for (const RfidRead& read : reads) sink.rfid(read);
  }
}

}  // namespace monorail::core
