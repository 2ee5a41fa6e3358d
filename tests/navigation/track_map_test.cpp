#include "monorail/navigation/track_map.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "monorail/simulation/imu_error_model.hpp"
#include "monorail/simulation/simulation.hpp"
#include "monorail/simulation/track_geometry.hpp"

namespace monorail::navigation {
namespace {

/// A surveyed map of the simulator's winding track, a vertex every metre.
TrackMap surveyOf(const simulation::TrackGeometry& geometry, std::vector<SurveyedTag> tags = {}) {
  auto map = TrackMap::build(simulation::surveyTrack(geometry), std::move(tags));
  EXPECT_TRUE(map) << map.error().message;
  return std::move(map).value();
}

simulation::TrackGeometryConfig curveAndClimb() {
  simulation::TrackGeometryConfig config;
  config.initial_heading_rad = 0.7;
  config.segments = {
      {100, 0, 0.01, 0, 0.02}, {200, 0.01, 0.01, 0.02, 0.02}, {100, 0.01, 0, 0.02, 0}};
  return config;
}

TEST(TrackMap, ProjectsAPointNearTheRailOntoItsChainageAndOffsets) {
  const simulation::TrackGeometry geometry(curveAndClimb());
  const TrackMap map = surveyOf(geometry);
  // GIVEN points 0.2 m left of and 0.5 m above the rail at chainages along the curve
  for (const double s : {37.25, 150.6, 251.1, 333.3}) {
    const simulation::TrackPose pose = geometry.pose(Jet(s, 0.0, 0.0), 0.0);
    Eigen::Vector3d left, up;
    for (int i = 0; i < 3; ++i) {
      left(i) = pose.c_at(i, 1).value;
      up(i) = pose.c_at(i, 2).value;
    }
    const Eigen::Vector3d point = geometry.position_a(s) + 0.2 * left + 0.5 * up;
    const TrackProjection projection = map.project(geometry.geodetic(point));
    // THEN chainage and offsets come back within the chords' sagitta on the 100 m radius
    // (1 m^2 / (8 * 100 m) = 1.25 mm) and the tilt of the offsets by the grade
    EXPECT_NEAR(projection.chainage_m, s, 0.012) << s;
    EXPECT_NEAR(projection.cross_track_m, 0.2, 2e-3) << s;
    EXPECT_NEAR(projection.vertical_m, 0.5, 2e-3) << s;
  }
}

/// The nearest chord of every chord of the survey, the first of equals: what project() must
/// find, by a test of every segment.
TrackProjection projectOnEveryChord(const std::vector<TrackVertex>& vertices,
                                    const Geodetic& position) {
  const LocalFrame frame(vertices.front().position);
  const Eigen::Vector3d p = frame.enu(position);
  TrackProjection best;
  double best_distance = std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k + 1 < vertices.size(); ++k) {
    const Eigen::Vector3d a = frame.enu(vertices[k].position);
    const Eigen::Vector3d chord = frame.enu(vertices[k + 1].position) - a;
    const double fraction = std::clamp((p - a).dot(chord) / chord.squaredNorm(), 0.0, 1.0);
    const Eigen::Vector3d offset = p - (a + fraction * chord);
    if (offset.norm() >= best_distance) continue;
    best_distance = offset.norm();
    const Eigen::Vector3d along = chord.normalized();
    const Eigen::Vector3d left = Eigen::Vector3d::UnitZ().cross(along).normalized();
    best.chainage_m =
        vertices[k].chainage_m + fraction * (vertices[k + 1].chainage_m - vertices[k].chainage_m);
    best.cross_track_m = offset.dot(left);
    best.vertical_m = offset.dot(along.cross(left));
  }
  return best;
}

TEST(TrackMap, ProjectsOntoTheNearestChordOfAllEvenWhereTheRailComesBackOnItself) {
  // GIVEN a rail that climbs, turns back on a 12 m radius and runs back 24 m beside itself,
  // long enough for several of the search's groups of segments
  simulation::TrackGeometryConfig config;
  config.segments = {
      {300, 0, 0, 0, 0.05}, {37.7, 1.0 / 12.0, 1.0 / 12.0, 0.05, 0.05}, {320, 0, 0, 0.05, 0}};
  const simulation::TrackGeometry geometry(config);
  const std::vector<TrackVertex> vertices = simulation::surveyTrack(geometry);
  const TrackMap map = surveyOf(geometry);
  // WHEN points are taken near and far, between the legs, on the vertices and off both ends
  simulation::GaussianSource gaussian(7);
  std::vector<Eigen::Vector3d> points;
  for (int i = 0; i < 1000; ++i) {
    const double s = 655.0 * (i + 0.5) / 1000.0;
    const double spread = i % 4 == 0 ? 30.0 : 1.0;
    points.push_back(geometry.position_a(s) +
                     spread * Eigen::Vector3d(gaussian.next(), gaussian.next(), gaussian.next()));
  }
  for (const double s : {0.0, 17.0, 256.0, 301.0, 512.0}) {
    points.push_back(geometry.position_a(s) + Eigen::Vector3d(0.0, 0.0, 0.5));
  }
  points.push_back(geometry.position_a(0.0) + Eigen::Vector3d(-300.0, 40.0, 2.0));
  points.push_back(geometry.position_a(657.0) + Eigen::Vector3d(500.0, -20.0, -9.0));
  // THEN each finds what a test of every chord finds, the same chord, so the same numbers,
  // whether looked for near a chainage (here any, off the track too) or not
  for (std::size_t i = 0; i < points.size(); ++i) {
    const Geodetic position = geometry.geodetic(points[i]);
    const TrackProjection expected = projectOnEveryChord(vertices, position);
    const double near_chainage_m = -20.0 + 35.0 * static_cast<double>(i % 21);
    for (const TrackProjection& projection :
         {map.project(position), map.project(position, near_chainage_m)}) {
      EXPECT_DOUBLE_EQ(projection.chainage_m, expected.chainage_m) << points[i].transpose();
      EXPECT_NEAR(projection.cross_track_m, expected.cross_track_m, 1e-12) << points[i].transpose();
      EXPECT_NEAR(projection.vertical_m, expected.vertical_m, 1e-12) << points[i].transpose();
    }
  }
}

TEST(TrackMap, KnowsTheRailsGradeAndCurvature) {
  const simulation::TrackGeometry geometry(curveAndClimb());
  const TrackMap map = surveyOf(geometry);
  EXPECT_NEAR(map.grade(200.0), 0.02, 1e-6);
  EXPECT_NEAR(map.curvature_per_m(200.0).x(), 0.01, 1e-4);
  EXPECT_NEAR(map.curvature_per_m(50.0).x(), 0.005, 1e-4);  // half way through the transition
  EXPECT_NEAR(map.curvature_per_m(200.0).y(), 0.0, 1e-6);   // a steady climb does not bend up
  EXPECT_NEAR(map.curvature_per_m(50.0).y(), 0.02 / 100.0, 1e-5);  // from level to 2 % in 100 m
  const Eigen::Vector3d p = LocalFrame(map.position(0.0)).enu(map.position(120.0));
  EXPECT_NEAR(p.norm(), (geometry.position_a(120.0) - geometry.position_a(0.0)).norm(), 1e-3);
}

TEST(TrackMap, ItsTangentTurnsWithTheRailBetweenTheSurveyedPoints) {
  // GIVEN the survey of a 100 m radius curve, a point every metre
  const simulation::TrackGeometry geometry(curveAndClimb());
  const TrackMap map = surveyOf(geometry);
  // WHEN the tangent is taken at each quarter metre along it, vertices and chords' middles
  // THEN it turns by the curvature times the distance, as the rail does: a chord's own
  // direction stays put over the chord and jumps by 10 mrad at its end (2.5 mrad a quarter)
  for (double s = 150.0; s < 160.0; s += 0.25) {
    const double turned = std::acos(map.tangent(s).dot(map.tangent(s + 0.25)));
    EXPECT_NEAR(turned, 0.01 * 0.25, 1e-5) << "at " << s << " m";
  }
}

TEST(TrackMap, AtItsEndsTheRailTurnsAsItsEndChordsSay) {
  // GIVEN the survey of 60 m of a 100 m radius curve, a point every metre
  simulation::TrackGeometryConfig config;
  config.segments = {{60, 0.01, 0.01, 0, 0}};
  const TrackMap map = surveyOf(simulation::TrackGeometry(config));
  // THEN within 2 m of either end the frame turns by the curvature, as in the middle (a span
  // reaching past an end read half of it there) ...
  for (const double s : {0.0, 0.3, 1.0, 30.0, 59.2, 60.0}) {
    EXPECT_NEAR(map.curvature_per_m(s).x(), 0.01, 1e-4) << "at " << s << " m";
  }
  // ... and beyond the end chords' middles the tangent is the end chord's, beyond the ends too
  EXPECT_NEAR(map.tangent(-1.0).dot(map.tangent(0.5)), 1.0, 1e-12);
  EXPECT_NEAR(map.tangent(61.0).dot(map.tangent(59.5)), 1.0, 1e-12);
  EXPECT_LT(map.tangent(0.5).dot(map.tangent(59.5)), std::cos(0.5));
  EXPECT_EQ(map.railFramePerMetre(70.0), Eigen::Matrix3d::Zero());
}

TEST(TrackMap, FindsTagsByEpcAndKnowsUnknownOnes) {
  const simulation::TrackGeometry geometry(curveAndClimb());
  const TrackMap map = surveyOf(geometry, {{"E28011606000000000000001", 50.0, 0.01}});
  ASSERT_NE(map.findTag("E28011606000000000000001"), nullptr);
  EXPECT_EQ(map.findTag("E28011606000000000000001")->chainage_m, 50.0);
  EXPECT_EQ(map.findTag("E28011606000000000009999"), nullptr);
}

TEST(TrackMap, RejectsABadSurveyNamingTheRecord) {
  const simulation::TrackGeometry geometry(curveAndClimb());
  std::vector<TrackVertex> vertices;
  for (double s = 0.0; s <= 10.0; s += 1.0)
    vertices.push_back({s, geometry.geodetic(geometry.position_a(s))});
  const auto message = [&](std::vector<TrackVertex> v, std::vector<SurveyedTag> t) {
    auto map = TrackMap::build(std::move(v), std::move(t));
    return map ? std::string("accepted") : map.error().message;
  };
  auto backwards = vertices;
  backwards[4].chainage_m = 2.5;
  EXPECT_EQ(message(backwards, {}).rfind("vertex 4: chainage 2.500000 m does not increase", 0), 0u);
  auto gap = vertices;
  gap.erase(gap.begin() + 5);  // the survey skips a metre
  gap[5].chainage_m = 5.0;     // and the chainage does not
  EXPECT_EQ(
      message(gap, {}).rfind("vertex 5: chainage advances 1.000000 m but the vertices are 2.0", 0),
      0u);
  EXPECT_EQ(message({vertices[0]}, {}), "track: expected at least two vertices, got 1");
  EXPECT_EQ(message(vertices, {{"AAAA", 3.0, 0.01}, {"AAAA", 4.0, 0.01}}),
            "tag 1 (AAAA): duplicate EPC, first at tag 0");
  EXPECT_EQ(message(vertices, {{"BBBB", 30.0, 0.01}}).rfind("tag 0 (BBBB): chainage 30", 0), 0u);
  EXPECT_EQ(message(vertices, {{"CCCC", 3.0, 0.0}}).rfind("tag 0 (CCCC): sigma 0", 0), 0u);
}

}  // namespace
}  // namespace monorail::navigation
