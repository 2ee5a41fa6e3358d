#include "monorail/navigation/track_map.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "monorail/navigation/rotation.hpp"

namespace monorail::navigation {

namespace {
/// Chainage and vertex distance must agree to this fraction plus this much: survey rounding
/// and the chord-to-arc difference on a 4 m curve over 1 m vertices stay well inside.
constexpr double kChainageToleranceFraction = 0.01;
constexpr double kChainageTolerance_m = 0.05;
/// Segments per run, and runs per group, of project()'s coarse tests: on 1 m vertices 16 m
/// runs in 256 m groups; a test for each group, for the runs of the few groups near the point,
/// and for the segments of the few runs near it.
constexpr std::size_t kRunSegments = 16;
constexpr std::size_t kGroupRuns = 16;

/// Columns along, left and up: left is horizontal (up x along), up is along x left.
Eigen::Matrix3d railFrameOf(const Eigen::Vector3d& along) {
  Eigen::Matrix3d rail;
  rail.col(0) = along;
  rail.col(1) = Eigen::Vector3d::UnitZ().cross(along).normalized();
  rail.col(2) = along.cross(rail.col(1));
  return rail;
}
}  // namespace

Result<TrackMap> TrackMap::build(std::vector<TrackVertex> vertices, std::vector<SurveyedTag> tags) {
  if (vertices.size() < 2) {
    return Error{"track: expected at least two vertices, got " + std::to_string(vertices.size())};
  }
  const LocalFrame frame(vertices.front().position);
  for (std::size_t k = 1; k < vertices.size(); ++k) {
    const double step = vertices[k].chainage_m - vertices[k - 1].chainage_m;
    if (!(step > 0.0)) {
      return Error{"vertex " + std::to_string(k) + ": chainage " +
                   std::to_string(vertices[k].chainage_m) + " m does not increase on " +
                   std::to_string(vertices[k - 1].chainage_m) + " m"};
    }
    const double distance =
        (frame.enu(vertices[k].position) - frame.enu(vertices[k - 1].position)).norm();
    if (std::abs(distance - step) > kChainageToleranceFraction * step + kChainageTolerance_m) {
      return Error{"vertex " + std::to_string(k) + ": chainage advances " + std::to_string(step) +
                   " m but the vertices are " + std::to_string(distance) +
                   " m apart (a gap or a wrong vertex)"};
    }
  }
  std::unordered_map<std::string, std::size_t> seen;
  for (std::size_t i = 0; i < tags.size(); ++i) {
    const SurveyedTag& tag = tags[i];
    const std::string where = "tag " + std::to_string(i) + " (" + tag.epc + "): ";
    if (!seen.emplace(tag.epc, i).second) {
      return Error{where + "duplicate EPC, first at tag " + std::to_string(seen[tag.epc])};
    }
    if (!(tag.chainage_m >= vertices.front().chainage_m &&
          tag.chainage_m <= vertices.back().chainage_m)) {
      return Error{where + "chainage " + std::to_string(tag.chainage_m) + " m is off the track [" +
                   std::to_string(vertices.front().chainage_m) + ", " +
                   std::to_string(vertices.back().chainage_m) + "] m"};
    }
    if (!(tag.sigma_m > 0.0 && tag.sigma_m < 10.0)) {
      return Error{where + "sigma " + std::to_string(tag.sigma_m) + " m: expected (0, 10) m"};
    }
  }
  return TrackMap(std::move(vertices), std::move(tags));
}

TrackMap::TrackMap(std::vector<TrackVertex> vertices, std::vector<SurveyedTag> tags)
    : vertices_(std::move(vertices)), tags_(std::move(tags)), frame_(vertices_.front().position) {
  for (const TrackVertex& vertex : vertices_) points_enu_.push_back(frame_.enu(vertex.position));
  for (std::size_t k = 0; k + 1 < points_enu_.size(); ++k) {
    segment_centres_enu_.push_back(0.5 * (points_enu_[k] + points_enu_[k + 1]));
    segment_radii_m_.push_back(0.5 * (points_enu_[k + 1] - points_enu_[k]).norm());
  }
  // Per run and per group of runs, the ball about its vertices, which holds its segments.
  const std::size_t segments = points_enu_.size() - 1;
  for (std::size_t first = 0; first < segments; first += kRunSegments) {
    addBall(first, std::min(first + kRunSegments, segments), run_centres_enu_, run_radii_m_);
  }
  const std::size_t group_segments = kGroupRuns * kRunSegments;
  for (std::size_t first = 0; first < segments; first += group_segments) {
    addBall(first, std::min(first + group_segments, segments), group_centres_enu_, group_radii_m_);
  }
  for (std::size_t i = 0; i < tags_.size(); ++i) tag_index_.emplace(tags_[i].epc, i);
}

void TrackMap::addBall(std::size_t first_vertex, std::size_t last_vertex,
                       std::vector<Eigen::Vector3d>& centres, std::vector<double>& radii) const {
  // Every chord between two of the vertices lies in a ball that holds them.
  const Eigen::Vector3d centre = 0.5 * (points_enu_[first_vertex] + points_enu_[last_vertex]);
  double radius = 0.0;
  for (std::size_t k = first_vertex; k <= last_vertex; ++k) {
    radius = std::max(radius, (points_enu_[k] - centre).norm());
  }
  centres.push_back(centre);
  radii.push_back(radius);
}

const SurveyedTag* TrackMap::findTag(const std::string& epc) const {
  const auto found = tag_index_.find(epc);
  return found == tag_index_.end() ? nullptr : &tags_[found->second];
}

std::size_t TrackMap::segmentAt(double chainage_m) const {
  const auto next =
      std::upper_bound(vertices_.begin(), vertices_.end(), chainage_m,
                       [](double s, const TrackVertex& v) { return s < v.chainage_m; });
  const auto index = static_cast<std::size_t>(next - vertices_.begin());
  return std::clamp<std::size_t>(index, 1, vertices_.size() - 1) - 1;
}

bool TrackMap::beyond(const Eigen::Vector3d& p, const Eigen::Vector3d& centre, double radius_m,
                      double distance_m) {
  const double reach = distance_m + radius_m + 1e-9;
  return (p - centre).squaredNorm() > reach * reach;
}

TrackMap::Nearest TrackMap::nearestOnSegment(std::size_t k, const Eigen::Vector3d& p) const {
  const Eigen::Vector3d a = points_enu_[k];
  const Eigen::Vector3d chord = points_enu_[k + 1] - a;
  Nearest nearest;
  nearest.fraction = std::clamp((p - a).dot(chord) / chord.squaredNorm(), 0.0, 1.0);
  nearest.offset = p - (a + nearest.fraction * chord);
  nearest.distance_m = nearest.offset.norm();
  return nearest;
}

std::size_t TrackMap::nearestSegmentCentre(const Eigen::Vector3d& p) const {
  std::size_t nearest_run = 0;
  for (std::size_t r = 1; r < run_centres_enu_.size(); ++r) {
    if ((p - run_centres_enu_[r]).squaredNorm() <
        (p - run_centres_enu_[nearest_run]).squaredNorm()) {
      nearest_run = r;
    }
  }
  const std::size_t end = std::min((nearest_run + 1) * kRunSegments, points_enu_.size() - 1);
  std::size_t nearest = nearest_run * kRunSegments;
  for (std::size_t k = nearest + 1; k < end; ++k) {
    if ((p - segment_centres_enu_[k]).squaredNorm() <
        (p - segment_centres_enu_[nearest]).squaredNorm()) {
      nearest = k;
    }
  }
  return nearest;
}

TrackProjection TrackMap::project(const Geodetic& position) const {
  const Eigen::Vector3d p = frame_.enu(position);
  return projectWithin(p, nearestOnSegment(nearestSegmentCentre(p), p).distance_m);
}

TrackProjection TrackMap::project(const Geodetic& position, double near_chainage_m) const {
  const Eigen::Vector3d p = frame_.enu(position);
  return projectWithin(p, nearestOnSegment(segmentAt(near_chainage_m), p).distance_m);
}

TrackProjection TrackMap::projectWithin(const Eigen::Vector3d& p, double bound_m) const {
  // The runs and segments that cannot come within the bound are spared, the rest taken in
  // order as a test of every segment would. Its rail frame once, after (the fusion projects
  // twice an update).
  std::size_t best_k = 0;
  Nearest best;
  best.distance_m = std::numeric_limits<double>::infinity();
  for (std::size_t g = 0; g < group_centres_enu_.size(); ++g) {
    if (beyond(p, group_centres_enu_[g], group_radii_m_[g], bound_m)) continue;
    const std::size_t runs_end = std::min((g + 1) * kGroupRuns, run_centres_enu_.size());
    for (std::size_t r = g * kGroupRuns; r < runs_end; ++r) {
      if (beyond(p, run_centres_enu_[r], run_radii_m_[r], bound_m)) continue;
      const std::size_t end = std::min((r + 1) * kRunSegments, points_enu_.size() - 1);
      for (std::size_t k = r * kRunSegments; k < end; ++k) {
        if (beyond(p, segment_centres_enu_[k], segment_radii_m_[k],
                   std::min(best.distance_m, bound_m))) {
          continue;
        }
        const Nearest nearest = nearestOnSegment(k, p);
        if (nearest.distance_m < best.distance_m) {
          best = nearest;
          best_k = k;
        }
      }
    }
  }
  const Eigen::Matrix3d rail = railFrameOf(chordDirection(best_k));
  TrackProjection projection;
  projection.chainage_m =
      vertices_[best_k].chainage_m +
      best.fraction * (vertices_[best_k + 1].chainage_m - vertices_[best_k].chainage_m);
  projection.cross_track_m = best.offset.dot(rail.col(1));
  projection.vertical_m = best.offset.dot(rail.col(2));
  return projection;
}

Eigen::Vector3d TrackMap::tangent(double chainage_m) const {
  // A chord's direction is the rail's at its middle only: between middles the rail turns on,
  // and a chord's direction would be off by half a chord's turn at its ends (5 mrad on 1 m
  // chords of a 100 m curve, 1 cm/s across at 2 m/s, the same at every constraint when the
  // crane covers whole chords between them). The tangent turns linearly between middles.
  const std::size_t k = segmentAt(chainage_m);
  const std::size_t last = points_enu_.size() - 2;
  const std::size_t first = chainage_m < chordMiddle_m(k) ? (k == 0 ? 0 : k - 1) : k;
  const std::size_t second = std::min(first + 1, last);
  if (first == second) return chordDirection(first);
  const double weight = std::clamp(
      (chainage_m - chordMiddle_m(first)) / (chordMiddle_m(second) - chordMiddle_m(first)), 0.0,
      1.0);
  return ((1.0 - weight) * chordDirection(first) + weight * chordDirection(second)).normalized();
}

Eigen::Vector3d TrackMap::chordDirection(std::size_t k) const {
  return (points_enu_[k + 1] - points_enu_[k]).normalized();
}

double TrackMap::chordMiddle_m(std::size_t k) const {
  return 0.5 * (vertices_[k].chainage_m + vertices_[k + 1].chainage_m);
}

double TrackMap::yaw_rad(double chainage_m) const {
  const Eigen::Vector3d t = tangent(chainage_m);
  return std::atan2(t.y(), t.x());
}

double TrackMap::grade(double chainage_m) const {
  const Eigen::Vector3d t = tangent(chainage_m);
  return t.z() / t.head<2>().norm();
}

Eigen::Vector2d TrackMap::curvature_per_m(double chainage_m) const {
  return curvatureOf(railFrame(chainage_m), railFramePerMetre(chainage_m));
}

Eigen::Vector2d curvatureOf(const Eigen::Matrix3d& rail, const Eigen::Matrix3d& rail_per_m) {
  return {rail.col(1).dot(rail_per_m.col(0)), rail.col(2).dot(rail_per_m.col(0))};
}

Eigen::Matrix3d TrackMap::railFrame(double chainage_m) const {
  return railFrameOf(tangent(chainage_m));
}

Eigen::Matrix3d TrackMap::chordFrame(double chainage_m) const {
  return railFrameOf(chordDirection(segmentAt(chainage_m)));
}

Eigen::Matrix3d TrackMap::railFramePerMetre(double chainage_m) const {
  // Between the end chords' middles only: beyond them the tangent stays the end chord's, and
  // a span that reached past one would halve the turn near an end.
  constexpr double kHalfSpan_m = 2.0;
  const double first_middle = chordMiddle_m(0);
  const double last_middle = chordMiddle_m(vertices_.size() - 2);
  const double behind = std::clamp(chainage_m - kHalfSpan_m, first_middle, last_middle);
  const double ahead = std::clamp(chainage_m + kHalfSpan_m, first_middle, last_middle);
  if (ahead <= behind) return Eigen::Matrix3d::Zero();
  return (railFrame(ahead) - railFrame(behind)) / (ahead - behind);
}

Geodetic TrackMap::position(double chainage_m, double left_m, double up_m) const {
  const std::size_t k = segmentAt(chainage_m);
  const double fraction = (chainage_m - vertices_[k].chainage_m) /
                          (vertices_[k + 1].chainage_m - vertices_[k].chainage_m);
  const Eigen::Matrix3d rail = railFrame(chainage_m);
  return frame_.geodetic(points_enu_[k] + fraction * (points_enu_[k + 1] - points_enu_[k]) +
                         left_m * rail.col(1) + up_m * rail.col(2));
}

}  // namespace monorail::navigation
