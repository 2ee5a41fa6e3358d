#pragma once
// The track's centre line: a sequence of segments along which curvature and grade change
// linearly (clothoid-like transitions and vertical curves), so heading rate and pitch rate
// never jump. Chainage s is metres along the rail; positions are in the ENU frame of the
// anchor (the survey origin at chainage 0).
#include <Eigen/Core>
#include <numbers>
#include <vector>

#include "monorail/navigation/earth.hpp"
#include "monorail/navigation/jet.hpp"
#include "monorail/navigation/result.hpp"

namespace monorail::simulation {

struct TrackSegment {
  double length_m = 100.0;
  double curvature_start_per_m = 0.0;  ///< left turn positive (1/radius)
  double curvature_end_per_m = 0.0;
  double grade_start = 0.0;  ///< rise over run, up positive
  double grade_end = 0.0;
};

struct TrackGeometryConfig {
  /// The paper's site, 39 deg 56' N 116 deg 20' E.
  navigation::Geodetic anchor{(39.0 + 56.0 / 60.0) * std::numbers::pi / 180.0,
                              (116.0 + 20.0 / 60.0) * std::numbers::pi / 180.0, 0.0};
  double initial_heading_rad = 0.0;  ///< direction of increasing chainage, CCW from East
  std::vector<TrackSegment> segments{TrackSegment{}};
};

navigation::Result<navigation::Success> validate(const TrackGeometryConfig& config);

/// Position and frame of the track at a chainage, with derivatives along time when the
/// chainage is a Jet.
struct TrackPose {
  navigation::JetVector3 p_a;   ///< centre line, anchor ENU, m
  navigation::JetMatrix3 c_at;  ///< track frame (x along, y left, z up) to anchor ENU
};

class TrackGeometry {
 public:
  explicit TrackGeometry(const TrackGeometryConfig& config);  ///< config must be valid

  double length_m() const { return total_length_m_; }
  Eigen::Vector3d position_a(double s_m) const;
  /// Pose of a unit of `wheelbase_m` at a chainage moving in time (value, rate, acceleration).
  TrackPose pose(const navigation::Jet& s_m, double wheelbase_m) const;
  /// Geodetic position of a point given in the anchor's ENU frame (exact, through ECEF).
  navigation::Geodetic geodetic(const Eigen::Vector3d& p_a) const;
  /// Rotation from the anchor's ENU frame to the local ENU frame at `position`.
  Eigen::Matrix3d localFromAnchor(const navigation::Geodetic& position) const;
  const navigation::Geodetic& anchor() const { return config_.anchor; }
  /// Rotation from the anchor's ENU frame to ECEF.
  Eigen::Matrix3d ecefFromAnchor() const;

 private:
  struct Local {
    std::size_t segment;
    double offset_m;
  };
  Local locate(double s_m) const;
  double curvature(const Local& at) const;
  double gradeAt(const Local& at) const;
  double headingAt(const Local& at) const;
  Eigen::Vector3d tangent(double s_m) const;
  /// Integral over [a, b] of heading (which = 0) or grade (which = 1), exact: both are
  /// polynomials of degree <= 2 within a segment and the quadrature splits at segment ends.
  double integral(int which, double a, double b) const;

  TrackGeometryConfig config_;
  navigation::LocalFrame frame_;
  std::vector<double> segment_start_m_;
  std::vector<double> segment_start_heading_rad_;
  double total_length_m_ = 0.0;
  /// Centre line every kTableStep_m, integrated once, so a position costs one short quadrature.
  std::vector<Eigen::Vector3d> table_a_;
};

}  // namespace monorail::simulation
