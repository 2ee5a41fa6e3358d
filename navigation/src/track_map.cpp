#include "monorail/navigation/track_map.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>

namespace monorail::navigation {

namespace {
/// Chainage and vertex distance must agree to this fraction plus this much: survey rounding
/// and the chord-to-arc difference on a 4 m curve over 1 m vertices stay well inside.
constexpr double kChainageToleranceFraction = 0.01;
constexpr double kChainageTolerance_m = 0.05;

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
  for (std::size_t i = 0; i < tags_.size(); ++i) tag_index_.emplace(tags_[i].epc, i);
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

TrackProjection TrackMap::project(const Geodetic& position) const {
  const Eigen::Vector3d p = frame_.enu(position);
  // The nearest segment first; its rail frame once, after (the fusion projects twice an update).
  std::size_t best_k = 0;
  double best_fraction = 0.0;
  Eigen::Vector3d best_offset = Eigen::Vector3d::Zero();
  double best_distance = std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k + 1 < points_enu_.size(); ++k) {
    // Every point of the segment is within its radius of its centre, so a segment whose
    // centre is farther than the best distance plus the radius cannot be nearer. The 1 nm
    // margin keeps rounding from ever skipping the segment the full test would take.
    const double reach = best_distance + segment_radii_m_[k] + 1e-9;
    if ((p - segment_centres_enu_[k]).squaredNorm() > reach * reach) continue;
    const Eigen::Vector3d a = points_enu_[k];
    const Eigen::Vector3d chord = points_enu_[k + 1] - a;
    const double fraction = std::clamp((p - a).dot(chord) / chord.squaredNorm(), 0.0, 1.0);
    const Eigen::Vector3d offset = p - (a + fraction * chord);
    const double distance = offset.norm();
    if (distance < best_distance) {
      best_distance = distance;
      best_k = k;
      best_fraction = fraction;
      best_offset = offset;
    }
  }
  const Eigen::Matrix3d rail =
      railFrameOf((points_enu_[best_k + 1] - points_enu_[best_k]).normalized());
  TrackProjection best;
  best.chainage_m =
      vertices_[best_k].chainage_m +
      best_fraction * (vertices_[best_k + 1].chainage_m - vertices_[best_k].chainage_m);
  best.cross_track_m = best_offset.dot(rail.col(1));
  best.vertical_m = best_offset.dot(rail.col(2));
  return best;
}

Eigen::Vector3d TrackMap::tangent(double chainage_m) const {
  const std::size_t k = segmentAt(chainage_m);
  return (points_enu_[k + 1] - points_enu_[k]).normalized();
}

double TrackMap::yaw_rad(double chainage_m) const {
  const Eigen::Vector3d t = tangent(chainage_m);
  return std::atan2(t.y(), t.x());
}

double TrackMap::grade(double chainage_m) const {
  const Eigen::Vector3d t = tangent(chainage_m);
  return t.z() / t.head<2>().norm();
}

double TrackMap::segmentHeading(std::size_t k) const {
  const Eigen::Vector3d chord = points_enu_[k + 1] - points_enu_[k];
  return std::atan2(chord.y(), chord.x());
}

double TrackMap::curvature_per_m(double chainage_m) const {
  // The turn between neighbouring chords over the distance between their midpoints.
  const std::size_t k = segmentAt(chainage_m);
  const std::size_t before = k == 0 ? 0 : k - 1;
  const std::size_t after = std::min(k + 1, points_enu_.size() - 2);
  if (before == after) return 0.0;
  const double turn =
      std::remainder(segmentHeading(after) - segmentHeading(before), 2.0 * std::numbers::pi);
  const double span = 0.5 * (vertices_[after + 1].chainage_m + vertices_[after].chainage_m) -
                      0.5 * (vertices_[before + 1].chainage_m + vertices_[before].chainage_m);
  return turn / span;
}

Eigen::Matrix3d TrackMap::railFrame(double chainage_m) const {
  return railFrameOf(tangent(chainage_m));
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
