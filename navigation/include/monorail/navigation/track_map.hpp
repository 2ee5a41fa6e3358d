#pragma once
// The surveyed track as the navigation knows it: the rail's centre line as vertices with their
// chainage, and the RFID tags with theirs. It answers where a position lies along the rail
// (chainage, cross-track and vertical offsets) and how the rail runs at a chainage.
#include <Eigen/Core>
#include <string>
#include <unordered_map>
#include <vector>

#include "monorail/navigation/earth.hpp"
#include "monorail/navigation/result.hpp"

namespace monorail::navigation {

struct TrackVertex {
  double chainage_m = 0.0;
  Geodetic position;
};

struct SurveyedTag {
  std::string epc;
  double chainage_m = 0.0;
  double sigma_m = 0.01;  ///< 1 sigma of the survey
};

/// Where a position lies against the rail.
struct TrackProjection {
  double chainage_m = 0.0;
  double cross_track_m = 0.0;  ///< left of the rail positive
  double vertical_m = 0.0;     ///< above the rail positive
};

class TrackMap {
 public:
  /// Checks the survey: two vertices at least, chainage strictly increasing, every step of
  /// chainage matching the distance between its vertices (else a gap or a wrong vertex), tags
  /// with distinct EPCs on the track and a positive sigma. The error names the record by index
  /// ("vertex 12: ...", "tag 3: ...").
  static Result<TrackMap> build(std::vector<TrackVertex> vertices, std::vector<SurveyedTag> tags);

  /// The nearest point of the surveyed chords (the first of equals along the rail): chainage
  /// and offsets from it.
  TrackProjection project(const Geodetic& position) const;
  /// The same, looked for first near a chainage, such as the last one of a moving crane: the
  /// result does not depend on it, only the cost does.
  TrackProjection project(const Geodetic& position, double near_chainage_m) const;
  /// Unit tangent of the rail (direction of increasing chainage) in the local ENU frame of the
  /// first vertex, turning linearly from one chord's middle to the next; grade (rise over
  /// run); curvature towards the rail's left and up, 1/m (`curvatureOf`).
  Eigen::Vector3d tangent(double chainage_m) const;
  /// The tangent's yaw, counter-clockwise from East in the same frame.
  double yaw_rad(double chainage_m) const;
  double grade(double chainage_m) const;
  Eigen::Vector2d curvature_per_m(double chainage_m) const;
  /// The point of the rail at a chainage, or a point offset from it across (left positive)
  /// and perpendicular to the rail (up positive).
  Geodetic position(double chainage_m, double left_m = 0.0, double up_m = 0.0) const;
  /// The rail's frame at a chainage, columns along (`tangent`), left and up, in the local ENU
  /// frame of the first vertex.
  Eigen::Matrix3d railFrame(double chainage_m) const;
  /// How the rail frame turns along the rail: its derivative in chainage, 1/m, taken over 2 m
  /// either side (between the end chords' middles, where the tangent turns), two chords of a
  /// survey with a point every metre, so that it is the survey's curvature and change of grade
  /// and not its rounding.
  Eigen::Matrix3d railFramePerMetre(double chainage_m) const;
  /// The frame of the chord a chainage lies on: the offsets of `project` are taken along its
  /// left and up, so a move along the chord leaves them as they are.
  Eigen::Matrix3d chordFrame(double chainage_m) const;

  double startChainage_m() const { return vertices_.front().chainage_m; }
  double endChainage_m() const { return vertices_.back().chainage_m; }
  const std::vector<SurveyedTag>& tags() const { return tags_; }
  /// The tag with this EPC, or null for an unknown one.
  const SurveyedTag* findTag(const std::string& epc) const;

 private:
  TrackMap(std::vector<TrackVertex> vertices, std::vector<SurveyedTag> tags);
  std::size_t segmentAt(double chainage_m) const;
  /// The unit direction of segment k's chord, in the local ENU frame of the first vertex.
  Eigen::Vector3d chordDirection(std::size_t k) const;
  /// The chainage of the middle of segment k's chord, where the tangent is the chord's.
  double chordMiddle_m(std::size_t k) const;
  /// The nearest point of segment k to p: its fraction along the chord, and the offset to p.
  struct Nearest {
    double fraction = 0.0;
    Eigen::Vector3d offset = Eigen::Vector3d::Zero();
    double distance_m = 0.0;
  };
  Nearest nearestOnSegment(std::size_t k, const Eigen::Vector3d& p) const;
  /// Whether no point of the ball (centre, radius) lies within `distance_m` of p, with a 1 nm
  /// margin that keeps rounding from ever excluding what the full test would take.
  static bool beyond(const Eigen::Vector3d& p, const Eigen::Vector3d& centre, double radius_m,
                     double distance_m);
  /// Adds the ball about the vertices first..last to centres and radii.
  void addBall(std::size_t first_vertex, std::size_t last_vertex,
               std::vector<Eigen::Vector3d>& centres, std::vector<double>& radii) const;
  /// A segment near p, whose distance bounds the nearest's: the one with the nearest centre
  /// in the run with the nearest centre.
  std::size_t nearestSegmentCentre(const Eigen::Vector3d& p) const;
  /// The nearest segment of all to p within `bound_m` of it.
  TrackProjection projectWithin(const Eigen::Vector3d& p, double bound_m) const;

  std::vector<TrackVertex> vertices_;
  std::vector<SurveyedTag> tags_;
  std::unordered_map<std::string, std::size_t> tag_index_;
  LocalFrame frame_;
  std::vector<Eigen::Vector3d> points_enu_;  ///< the vertices in the local frame
  /// Per segment, the sphere around it (centre, radius): a bound that spares project() the
  /// segments that cannot be the nearest.
  std::vector<Eigen::Vector3d> segment_centres_enu_;
  std::vector<double> segment_radii_m_;
  /// The same per run of segments and per group of runs, so that a long rail's far runs and
  /// groups cost one test each.
  std::vector<Eigen::Vector3d> run_centres_enu_;
  std::vector<double> run_radii_m_;
  std::vector<Eigen::Vector3d> group_centres_enu_;
  std::vector<double> group_radii_m_;
};

/// The rail's curvature towards its left and its up, 1/m, from its frame and how that turns
/// per metre (`TrackMap::railFrame`, `TrackMap::railFramePerMetre`): the tangent's turn.
Eigen::Vector2d curvatureOf(const Eigen::Matrix3d& rail, const Eigen::Matrix3d& rail_per_m);

}  // namespace monorail::navigation
