// Distances of the planner's reports (private to src/planning), in doubles: the travel
// bounds of a leg and the nearest point of the launch region. Reports only: no guarantee is
// read from them.
#pragma once

#include <array>
#include <optional>

#include "revisit/core/kernel.h"
#include "revisit/core/plain_polygon.h"
#include "revisit/motion/scene.h"

namespace revisit::planning::detail {

/// Smallest distance between two sets of polygons (0 if they meet), in doubles from their
/// vertices rounded to the nearest: either way off by the rounding (leg_times rounds outward).
double min_distance(const PolygonSet& a, const PolygonSet& b);

/// Distance bounds from the leg's departure region to the goal's detection.
std::array<double, 2> distance_bounds(const motion::Scene& scene, const PolygonSet& from_set, int to,
                                      long cell);

/// The region a leg may start from, for its times, its timeout region and its miss check: the
/// start set (a micrometre box at a point start) for the start leg (no departure landmark);
/// with a relocation error > 0, the outer polygon of the departure point's clearance disk: a
/// whole dive relocates before every later leg, and a certified relocation lands in that disk
/// (it lies in Dep ∩ BACKF, so the leg is certified from all of it); else (the plan promises no
/// relocation error, so no disk to land in) the whole departure set, from anywhere in which the
/// leg is certified.
PolygonSet leg_start_region(const motion::Scene& scene, std::optional<int> departure_landmark,
                            const InnerSet& departure, const Vec2& departure_point, double clearance_m,
                            double relocation_error_m);

/// A leg's travel bounds to the goal's detection, rounded outward to a millimetre, and its
/// durations at the ground speeds, rounded outward to a millisecond (plan.json distance_m and
/// duration_s).
struct LegTimes {
  std::array<double, 2> distance_m{};
  std::array<double, 2> duration_s{};
};
LegTimes leg_times(const motion::Scene& scene, const PolygonSet& from_set, int to, long cell);

}  // namespace revisit::planning::detail
