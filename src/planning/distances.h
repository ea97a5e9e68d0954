// Distances of the planner's reports (private to src/planning), in doubles: the travel
// bounds of a leg and the nearest point of the launch region. Reports only: no guarantee is
// read from them.
#pragma once

#include <array>

#include "revisit/core/kernel.h"
#include "revisit/core/plain_polygon.h"
#include "revisit/motion/scene.h"

namespace revisit::planning::detail {

/// Distance from p to the segment ab, and the segment's point nearest to p.
double segment_point_distance(const Vec2& a, const Vec2& b, const Vec2& p, Vec2* closest = nullptr);

/// Smallest distance between two sets of polygons (0 if they meet).
double min_distance(const PolygonSet& a, const PolygonSet& b);

/// Distance bounds from the leg's departure region to the goal's detection.
std::array<double, 2> distance_bounds(const motion::Scene& scene, const PolygonSet& from_set, int to,
                                      long cell);

}  // namespace revisit::planning::detail
