// The files of a plan and of a launch region as `revisit plan` and `revisit launch` write
// them: the layers (GeoJSON features) and the SVG figures, from the exact results.
#pragma once

#include <string>

#include "revisit/io/layers/geojson.h"
#include "revisit/motion/scene.h"
#include "revisit/planning/planner.h"

namespace revisit::api {

/// The plan's layers: the map (landmarks, obstacles, the start), every landmark's A2D inner and
/// outer, the launch region of a start that reaches nothing, per leg its departure set and
/// point, timeout region and line; with `full_graph`, every valid edge.
io::layers::FeatureCollection plan_layers(const motion::Scene& scene, const planning::Plan& plan,
                                          double heading_cell_deg, bool full_graph);

/// plan.svg (`method`: 1 or 2, for the title).
std::string plan_svg(const motion::Scene& scene, const planning::Plan& plan, int method, bool full_graph);

/// The launch region's layers: the map and its parts.
io::layers::FeatureCollection launch_layers(const motion::Scene& scene, const planning::LaunchRegion& region);

/// launch.svg.
std::string launch_svg(const motion::Scene& scene, const planning::LaunchRegion& region);

}  // namespace revisit::api
