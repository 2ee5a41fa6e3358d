#include "monorail/simulation/track_geometry.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <string>

namespace monorail::simulation {

namespace {

constexpr double kTableStep_m = 1.0;

/// Five-point Gauss-Legendre nodes and weights on [-1, 1]: exact for degree 9.
constexpr std::array<double, 5> kNodes{-0.9061798459386640, -0.5384693101056831, 0.0,
                                       0.5384693101056831, 0.9061798459386640};
constexpr std::array<double, 5> kWeights{0.2369268850561891, 0.4786286704993665, 0.5688888888888889,
                                         0.4786286704993665, 0.2369268850561891};

navigation::JetMatrix3 trackFrame(const navigation::Jet& heading, const navigation::Jet& pitch) {
  // Rz(heading) Ry(-pitch): x along the rail, y left, z up, as the body convention.
  const navigation::Jet ch = cos(heading);
  const navigation::Jet sh = sin(heading);
  const navigation::Jet cp = cos(pitch);
  const navigation::Jet sp = sin(pitch);
  navigation::JetMatrix3 c;
  c << ch * cp, -sh, -ch * sp, sh * cp, ch, -sh * sp, sp, navigation::Jet(0.0), cp;
  return c;
}

}  // namespace

navigation::Result<navigation::Success> validate(const TrackGeometryConfig& config) {
  if (config.segments.empty()) {
    return navigation::Error{"segments: expected at least one segment"};
  }
  if (!(std::abs(config.anchor.lat_rad) < 1.5) || !std::isfinite(config.anchor.lon_rad) ||
      !std::isfinite(config.anchor.h_m)) {
    return navigation::Error{
        "anchor: expected a latitude within 86 deg of the equator and a finite "
        "longitude and height"};
  }
  if (!std::isfinite(config.initial_heading_rad)) {
    return navigation::Error{"initial_heading: expected a finite angle"};
  }
  for (std::size_t i = 0; i < config.segments.size(); ++i) {
    const TrackSegment& segment = config.segments[i];
    const std::string where = "segments[" + std::to_string(i) + "].";
    if (!(segment.length_m >= 1.0 && segment.length_m <= 100000.0)) {
      return navigation::Error{where + "length_m: expected 1 to 100000 m, got " +
                               std::to_string(segment.length_m)};
    }
    // A monorail's guide wheels take curves down to 4 m radius (MT/T 883); grades up to 18 deg.
    for (const double kappa : {segment.curvature_start_per_m, segment.curvature_end_per_m}) {
      if (!(std::abs(kappa) <= 0.25)) {
        return navigation::Error{where +
                                 "curvature: expected at most 0.25 1/m (a 4 m radius), got " +
                                 std::to_string(kappa)};
      }
    }
    for (const double grade : {segment.grade_start, segment.grade_end}) {
      if (!(std::abs(grade) <= 0.33)) {
        return navigation::Error{where + "grade: expected at most 0.33 (18 deg), got " +
                                 std::to_string(grade)};
      }
    }
  }
  return navigation::Success{};
}

TrackGeometry::TrackGeometry(const TrackGeometryConfig& config)
    : config_(config), frame_(config.anchor) {
  double heading = config.initial_heading_rad;
  for (const TrackSegment& segment : config.segments) {
    segment_start_m_.push_back(total_length_m_);
    segment_start_heading_rad_.push_back(heading);
    total_length_m_ += segment.length_m;
    heading +=
        0.5 * (segment.curvature_start_per_m + segment.curvature_end_per_m) * segment.length_m;
  }
  // Tabulate the centre line every metre; beyond the ends positions come from the first and
  // last segments carried on (the wheels overhang the ends).
  const auto points = static_cast<std::size_t>(std::ceil(total_length_m_ / kTableStep_m)) + 1;
  table_a_.resize(points);
  table_a_[0] = Eigen::Vector3d::Zero();
  for (std::size_t k = 1; k < points; ++k) {
    const double start = (k - 1) * kTableStep_m;
    Eigen::Vector3d sum = Eigen::Vector3d::Zero();
    for (std::size_t i = 0; i < kNodes.size(); ++i) {
      sum += kWeights[i] * tangent(start + 0.5 * kTableStep_m * (1.0 + kNodes[i]));
    }
    table_a_[k] = table_a_[k - 1] + 0.5 * kTableStep_m * sum;
  }
}

TrackGeometry::Local TrackGeometry::locate(double s_m) const {
  // Before the start and after the end the first and last segments carry on.
  const auto next = std::upper_bound(segment_start_m_.begin(), segment_start_m_.end(), s_m);
  const std::size_t segment = next == segment_start_m_.begin()
                                  ? 0
                                  : static_cast<std::size_t>(next - segment_start_m_.begin()) - 1;
  return {segment, s_m - segment_start_m_[segment]};
}

double TrackGeometry::curvature(const Local& at) const {
  const TrackSegment& seg = config_.segments[at.segment];
  return seg.curvature_start_per_m +
         (seg.curvature_end_per_m - seg.curvature_start_per_m) * at.offset_m / seg.length_m;
}

double TrackGeometry::gradeAt(const Local& at) const {
  const TrackSegment& seg = config_.segments[at.segment];
  return seg.grade_start + (seg.grade_end - seg.grade_start) * at.offset_m / seg.length_m;
}

double TrackGeometry::headingAt(const Local& at) const {
  const TrackSegment& seg = config_.segments[at.segment];
  const double x = at.offset_m;
  return segment_start_heading_rad_[at.segment] + seg.curvature_start_per_m * x +
         0.5 * (seg.curvature_end_per_m - seg.curvature_start_per_m) * x * x / seg.length_m;
}

Eigen::Vector3d TrackGeometry::tangent(double s_m) const {
  const Local at = locate(s_m);
  const double heading = headingAt(at);
  const double pitch = std::atan(gradeAt(at));
  return {std::cos(pitch) * std::cos(heading), std::cos(pitch) * std::sin(heading),
          std::sin(pitch)};
}

Eigen::Vector3d TrackGeometry::position_a(double s_m) const {
  const double clamped =
      std::clamp(s_m, 0.0, static_cast<double>(table_a_.size() - 1) * kTableStep_m);
  const auto k = static_cast<std::size_t>(
      std::min(clamped / kTableStep_m, static_cast<double>(table_a_.size() - 1)));
  const double start = k * kTableStep_m;
  const double span = s_m - start;  // may reach beyond the table at the ends
  Eigen::Vector3d sum = Eigen::Vector3d::Zero();
  for (std::size_t i = 0; i < kNodes.size(); ++i) {
    sum += kWeights[i] * tangent(start + 0.5 * span * (1.0 + kNodes[i]));
  }
  return table_a_[k] + 0.5 * span * sum;
}

double TrackGeometry::integral(int which, double a, double b) const {
  double total = 0.0;
  double from = a;
  while (from < b) {
    const Local at = locate(from);
    const double segment_end = segment_start_m_[at.segment] + config_.segments[at.segment].length_m;
    const bool last = at.segment + 1 == config_.segments.size();
    const double to = last ? b : std::min(b, segment_end);
    // Three Gauss-Legendre points are exact for the quadratic heading.
    constexpr std::array<double, 3> kNodes3{-0.7745966692414834, 0.0, 0.7745966692414834};
    constexpr std::array<double, 3> kWeights3{0.5555555555555556, 0.8888888888888888,
                                              0.5555555555555556};
    const double half = 0.5 * (to - from);
    for (std::size_t i = 0; i < kNodes3.size(); ++i) {
      // Evaluate with this piece's segment, also at its very end.
      const Local in_piece{at.segment,
                           from + half * (1.0 + kNodes3[i]) - segment_start_m_[at.segment]};
      total += kWeights3[i] * half * (which == 0 ? headingAt(in_piece) : gradeAt(in_piece));
    }
    from = to;
  }
  return total;
}

TrackPose TrackGeometry::pose(const navigation::Jet& s_m, double wheelbase_m) const {
  const double s = s_m.value;
  const double w = wheelbase_m;
  const Local front = locate(s + 0.5 * w);
  const Local rear = locate(s - 0.5 * w);
  // The mean of f over [s - w/2, s + w/2] has the derivative (f(front) - f(rear)) / w and the
  // second derivative (f'(front) - f'(rear)) / w.
  const auto segmentRate = [&](const Local& at, bool grade) {
    const TrackSegment& seg = config_.segments[at.segment];
    return grade ? (seg.grade_end - seg.grade_start) / seg.length_m : curvature(at);
  };
  // A unit of no length (w = 0) turns with the rail at its point.
  const bool point = !(w > 1e-9);
  const Local here_for_point = locate(s);
  const double mean_heading =
      point ? headingAt(here_for_point) : integral(0, s - 0.5 * w, s + 0.5 * w) / w;
  const double heading_rate =
      point ? curvature(here_for_point) : (headingAt(front) - headingAt(rear)) / w;
  const double heading_second =
      point ? (config_.segments[here_for_point.segment].curvature_end_per_m -
               config_.segments[here_for_point.segment].curvature_start_per_m) /
                  config_.segments[here_for_point.segment].length_m
            : (segmentRate(front, false) - segmentRate(rear, false)) / w;
  const double mean_grade =
      point ? gradeAt(here_for_point) : integral(1, s - 0.5 * w, s + 0.5 * w) / w;
  const double grade_rate =
      point ? segmentRate(here_for_point, true) : (gradeAt(front) - gradeAt(rear)) / w;
  const double grade_second =
      point ? 0.0 : (segmentRate(front, true) - segmentRate(rear, true)) / w;
  const double q = 1.0 / (1.0 + mean_grade * mean_grade);
  const navigation::Jet heading =
      navigation::compose(s_m, mean_heading, heading_rate, heading_second);
  const navigation::Jet pitch =
      navigation::compose(s_m, std::atan(mean_grade), grade_rate * q,
                          grade_second * q - 2.0 * mean_grade * grade_rate * grade_rate * q * q);
  TrackPose pose;
  pose.c_at = trackFrame(heading, pitch);
  // The centre line's point: dp/ds is the local tangent, d2p/ds2 its rate.
  const Local here = locate(s);
  const double local_heading = headingAt(here);
  const double local_pitch = std::atan(gradeAt(here));
  const double local_pitch_rate = segmentRate(here, true) / (1.0 + gradeAt(here) * gradeAt(here));
  const double kappa = curvature(here);
  const Eigen::Vector3d t(std::cos(local_pitch) * std::cos(local_heading),
                          std::cos(local_pitch) * std::sin(local_heading), std::sin(local_pitch));
  const Eigen::Vector3d t_rate =
      kappa * Eigen::Vector3d(-std::cos(local_pitch) * std::sin(local_heading),
                              std::cos(local_pitch) * std::cos(local_heading), 0.0) +
      local_pitch_rate * Eigen::Vector3d(-std::sin(local_pitch) * std::cos(local_heading),
                                         -std::sin(local_pitch) * std::sin(local_heading),
                                         std::cos(local_pitch));
  const Eigen::Vector3d p = position_a(s);
  for (int axis = 0; axis < 3; ++axis) {
    pose.p_a(axis) = navigation::Jet(p(axis), t(axis) * s_m.first,
                                     t_rate(axis) * s_m.first * s_m.first + t(axis) * s_m.second);
  }
  return pose;
}

navigation::Geodetic TrackGeometry::geodetic(const Eigen::Vector3d& p_a) const {
  return frame_.geodetic(p_a);
}

Eigen::Matrix3d TrackGeometry::ecefFromAnchor() const {
  return frame_.ecefFromLocal();
}

Eigen::Matrix3d TrackGeometry::localFromAnchor(const navigation::Geodetic& position) const {
  return navigation::ecefFromEnu(position).transpose() * frame_.ecefFromLocal();
}

}  // namespace monorail::simulation
