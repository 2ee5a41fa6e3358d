#include "monorail/navigation/track_map.hpp"

#include <gtest/gtest.h>

#include <cmath>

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

TEST(TrackMap, KnowsTheRailsGradeAndCurvature) {
  const simulation::TrackGeometry geometry(curveAndClimb());
  const TrackMap map = surveyOf(geometry);
  EXPECT_NEAR(map.grade(200.0), 0.02, 1e-6);
  EXPECT_NEAR(map.curvature_per_m(200.0), 0.01, 1e-4);
  EXPECT_NEAR(map.curvature_per_m(50.0), 0.005, 1e-4);  // half way through the transition
  const Eigen::Vector3d p = LocalFrame(map.position(0.0)).enu(map.position(120.0));
  EXPECT_NEAR(p.norm(), (geometry.position_a(120.0) - geometry.position_a(0.0)).norm(), 1e-3);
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
