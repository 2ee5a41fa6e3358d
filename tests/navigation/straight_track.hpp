#pragma once
// A straight, level rail for the tests that need a map but not the simulator's track.
#include <utility>
#include <vector>

#include "monorail/navigation/track_map.hpp"
#include "monorail/simulation/track_geometry.hpp"

namespace monorail::navigation {

/// `length_m` of straight rail from the default anchor, vertices every 10 m, with `tags`.
inline TrackMap straightTrack(double length_m, std::vector<SurveyedTag> tags) {
  simulation::TrackGeometryConfig config;
  config.segments = {{length_m, 0.0, 0.0, 0.0, 0.0}};
  const simulation::TrackGeometry geometry(config);
  std::vector<TrackVertex> vertices;
  for (double s = 0.0; s <= length_m; s += 10.0) {
    vertices.push_back({s, geometry.geodetic(geometry.position_a(s))});
  }
  return TrackMap::build(std::move(vertices), std::move(tags)).value();
}

}  // namespace monorail::navigation
