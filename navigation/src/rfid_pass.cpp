#include "monorail/navigation/rfid_pass.hpp"

#include <Eigen/Cholesky>
#include <algorithm>
#include <cmath>
#include <utility>

#include "monorail/navigation/imu_sample.hpp"
#include "monorail/navigation/validation.hpp"

namespace monorail::navigation {

namespace {
/// Below this read spacing the edges are no sharper: the zone's own edge is not a knife's.
constexpr double kMinimumSpacing_m = 0.02;
/// Before a burst's own rounds say how often the reader misses, it is taken to miss a quarter
/// of them (the family's readers miss 5 to 30 %), as much as 20 rounds would say.
constexpr double kPriorRounds = 20.0;
constexpr double kPriorMissedRounds = 5.0;
}  // namespace

Result<Success> validate(const RfidPassConfig& c) {
  for (auto check : {requireInRange("burst_gap_s", c.burst_gap_s, 0.01, 10.0),
                     requireInRange("antenna_offset_m", c.antenna_offset_m, -50.0, 50.0),
                     requireInRange("read_zone_m", c.read_zone_m, 0.05, 20.0),
                     requireInRange("min_reads_for_peak", c.min_reads_for_peak, 3.0, 1000.0)}) {
    if (!check) return check;
  }
  return Success{};
}

RfidPassDetector::RfidPassDetector(const TrackMap& map, const RfidPassConfig& config)
    : map_(map),
      config_(config),
      read_this_pass_(map.tags().size(), false),
      passed_(map.tags().size(), false) {}

void RfidPassDetector::restart(double navigation_chainage_m) {
  open_.clear();
  const double antenna_m = navigation_chainage_m + config_.antenna_offset_m;
  for (std::size_t i = 0; i < map_.tags().size(); ++i) {
    passed_[i] = antenna_m > map_.tags()[i].chainage_m;
    read_this_pass_[i] = false;
  }
}

void RfidPassDetector::addRead(const RfidRead& read, double navigation_chainage_m) {
  const SurveyedTag* tag = map_.findTag(read.epc);
  if (tag == nullptr) {
    // Reported once per burst of the unknown tag, then ignored.
    auto [it, fresh] = unknown_reported_.try_emplace(read.epc, read.t_ns);
    if (fresh || read.t_ns - it->second > config_.burst_gap_s * kNanosecondsPerSecond) {
      events_.push_back({RfidEvent::Kind::kUnknownTag, read.epc, read.t_ns, navigation_chainage_m});
    }
    it->second = read.t_ns;
    return;
  }
  read_this_pass_[static_cast<std::size_t>(tag - map_.tags().data())] = true;
  open_[read.epc].samples.push_back({read.t_ns, navigation_chainage_m, read.rssi_dbm});
}

void RfidPassDetector::advance(std::int64_t t_ns, double navigation_chainage_m) {
  const auto gap_ns = static_cast<std::int64_t>(config_.burst_gap_s * kNanosecondsPerSecond);
  for (auto it = open_.begin(); it != open_.end();) {
    if (t_ns - it->second.samples.back().t_ns > gap_ns) {
      fixes_.push_back(fixOf(*map_.findTag(it->first), it->second));
      it = open_.erase(it);
    } else {
      ++it;
    }
  }
  // A tag is behind the antenna once it is half a read zone back; passed unread, it is missed.
  const double antenna_m = navigation_chainage_m + config_.antenna_offset_m;
  for (std::size_t i = 0; i < map_.tags().size(); ++i) {
    const SurveyedTag& tag = map_.tags()[i];
    const bool behind = antenna_m > tag.chainage_m + 0.5 * config_.read_zone_m + 3.0 * tag.sigma_m;
    const bool ahead = antenna_m < tag.chainage_m - 0.5 * config_.read_zone_m;
    if (behind && !passed_[i]) {
      passed_[i] = true;
      if (!read_this_pass_[i]) {
        events_.push_back({RfidEvent::Kind::kMissedTag, tag.epc, t_ns, navigation_chainage_m});
      }
    }
    // Back before a tag it had passed: a new pass may come. Before it passes, a read counts
    // wherever the navigation puts the antenna: one lagging over half a zone behind reads the
    // tag while still short of it.
    if (ahead && passed_[i]) {
      passed_[i] = false;
      read_this_pass_[i] = false;
    }
  }
}

std::optional<RfidPassDetector::Estimate> RfidPassDetector::rssiPeak(
    const std::vector<Sample>& samples, double middle) {
  // Least-squares parabola of RSSI in chainage about the burst's middle; its vertex is abreast.
  Eigen::Matrix3d normal = Eigen::Matrix3d::Zero();
  Eigen::Vector3d right = Eigen::Vector3d::Zero();
  for (const Sample& s : samples) {
    const double x = s.chainage_m - middle;
    const Eigen::Vector3d row(1.0, x, x * x);
    normal += row * row.transpose();
    right += row * s.rssi_dbm;
  }
  const Eigen::LDLT<Eigen::Matrix3d> solver(normal);
  const Eigen::Vector3d p = solver.solve(right);
  const double vertex = -p(1) / (2.0 * p(2));
  const double half_span = 0.5 * (samples.back().chainage_m - samples.front().chainage_m);
  if (!(p(2) < 0.0 && std::abs(vertex) < half_span)) return std::nullopt;
  double residual = 0.0;
  for (const Sample& s : samples) {
    const double x = s.chainage_m - middle;
    residual += std::pow(s.rssi_dbm - (p(0) + p(1) * x + p(2) * x * x), 2);
  }
  const double variance = residual / static_cast<double>(samples.size() - 3);
  const Eigen::Matrix3d covariance = variance * solver.solve(Eigen::Matrix3d::Identity());
  // Vertex -b/2c: gradient (-1/2c, b/2c^2) against (b, c).
  const Eigen::Vector2d gradient(-1.0 / (2.0 * p(2)), p(1) / (2.0 * p(2) * p(2)));
  return Estimate{middle + vertex,
                  std::sqrt(gradient.dot(covariance.bottomRightCorner<2, 2>() * gradient))};
}

double RfidPassDetector::readSpacing(const std::vector<Sample>& samples) {
  // The median step: a round missed inside the burst doubles one step, not the median.
  std::vector<double> steps;
  for (std::size_t i = 1; i < samples.size(); ++i) {
    steps.push_back(samples[i].chainage_m - samples[i - 1].chainage_m);
  }
  if (steps.empty()) return 0.0;
  const auto middle = steps.begin() + static_cast<std::ptrdiff_t>(steps.size() / 2);
  std::nth_element(steps.begin(), middle, steps.end());
  return *middle;
}

double RfidPassDetector::missProbability(const std::vector<Sample>& samples, double spacing) {
  // A step of k spacings between reads is k rounds, k - 1 of them missed.
  double rounds = kPriorRounds;
  double missed = kPriorMissedRounds;
  for (std::size_t i = 1; i < samples.size(); ++i) {
    const double step = samples[i].chainage_m - samples[i - 1].chainage_m;
    const double k = std::max(1.0, std::round(step / spacing));
    rounds += k;
    missed += k - 1.0;
  }
  return missed / rounds;
}

double RfidPassDetector::edgesVariance(double shortfall_m, double spacing_m,
                                       double miss_probability) {
  // The first read comes a phase a1 in [0, s) inside the zone, the last a2 inside the other
  // edge, and K rounds missed at the edges shorten the burst by K s more: the shortfall is
  // g = a1 + a2 + K s, the middle is off by (a1 - a2) / 2 plus half the split of the K misses.
  // Given a1 + a2, (a1 - a2) / 2 is uniform over min(a1 + a2, 2 s - (a1 + a2)) whatever the
  // rounds' jitter. Writing g = n s + r, either K = n (phase sum r, density r / s^2) or
  // K = n - 1 (phase sum s + r, density (s - r) / s^2); K misses at two edges have probability
  // (K + 1) q^K (1 - q)^2, and each of their K + 1 splits is alike, variance ((K + 1)^2 - 1)
  // s^2 / 12.
  const double s = spacing_m;
  const double g = std::max(shortfall_m, 0.0);
  const double n = std::floor(g / s);
  const double r = g - n * s;
  const auto variance = [s](double phase_width, double misses) {
    const double width = std::max(phase_width, kMinimumSpacing_m);
    return (width * width + ((misses + 1.0) * (misses + 1.0) - 1.0) * s * s) / 12.0;
  };
  const double with_n = variance(r, n);
  if (n < 1.0) return with_n;
  const double with_fewer = variance(s - r, n - 1.0);
  // The hypotheses' odds, K = n against K = n - 1.
  const double odds = r * miss_probability * (n + 1.0) / ((s - r) * n);
  return (odds * with_n + with_fewer) / (odds + 1.0);
}

RfidFix RfidPassDetector::fixOf(const SurveyedTag& tag, const Burst& burst) const {
  const std::vector<Sample>& samples = burst.samples;
  RfidFix fix;
  fix.epc = tag.epc;
  fix.reads = static_cast<int>(samples.size());
  fix.imu_chainage_m = tag.chainage_m - config_.antenna_offset_m;
  const double first = samples.front().chainage_m;
  const double last = samples.back().chainage_m;
  // Edges: the middle of the first and last reads, its variance from how far the burst falls
  // short of the zone.
  const double spacing = std::max(readSpacing(samples), kMinimumSpacing_m);
  const double edges = 0.5 * (first + last);
  const double edges_sigma = std::sqrt(edgesVariance(config_.read_zone_m - (last - first), spacing,
                                                     missProbability(samples, spacing)));
  double abreast = edges;
  double timing_sigma = edges_sigma;
  if (fix.reads >= config_.min_reads_for_peak && last - first > 0.05) {
    if (const auto peak = rssiPeak(samples, edges)) {
      // Two independent estimates (read timing against RSSI noise): weigh them by their
      // variances.
      const double w_edges = 1.0 / (edges_sigma * edges_sigma);
      const double w_peak = 1.0 / (peak->sigma_m * peak->sigma_m);
      abreast = (w_edges * edges + w_peak * peak->chainage_m) / (w_edges + w_peak);
      timing_sigma = 1.0 / std::sqrt(w_edges + w_peak);
      fix.from_rssi_peak = true;
    }
  }
  // The time the navigation's chainage was abreast, between the reads that bracket it.
  fix.t_ns = samples.front().t_ns;
  for (std::size_t i = 1; i < samples.size(); ++i) {
    if (samples[i].chainage_m >= abreast) {
      const double span = samples[i].chainage_m - samples[i - 1].chainage_m;
      const double fraction = span > 0.0 ? (abreast - samples[i - 1].chainage_m) / span : 0.0;
      fix.t_ns =
          samples[i - 1].t_ns +
          std::llround(fraction * static_cast<double>(samples[i].t_ns - samples[i - 1].t_ns));
      break;
    }
    fix.t_ns = samples[i].t_ns;
  }
  fix.navigation_chainage_m = abreast;
  fix.sigma_m = std::hypot(timing_sigma, tag.sigma_m);
  return fix;
}

std::vector<RfidFix> RfidPassDetector::takeFixes() {
  return std::exchange(fixes_, {});
}
std::vector<RfidEvent> RfidPassDetector::takeEvents() {
  return std::exchange(events_, {});
}

}  // namespace monorail::navigation
