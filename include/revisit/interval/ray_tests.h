// revisit::interval — box tests of the directional backprojections of DESIGN.md §2.4–§2.5
// (paper eq. 20–35), written from their DEFINITIONS with rays, not from the polygon
// formulas (hulls, pockets, Minkowski sums) they cross-check. No CGAL here.
//
// For a direction cell Θ = [φa, φb] (degrees counter-clockwise from East) and a reach L
// (rays t ∈ [0, L], metres), with u(φ) the unit vector at φ:
//   WBACK(A, Θ) = { x : ∃φ ∈ Θ, ∃t ∈ [0, L], x + t·u(φ) ∈ A }
//   BACK(A, Θ)  = { x : ∀φ ∈ Θ, ∃t ∈ [0, L], x + t·u(φ) ∈ A }
//   G(A, O, Θ)  = { x : ∀φ ∈ Θ, the ray meets A within L, and no point x + s·u(φ) with s ≤ t_A
//                  (t_A its first point of A) lies in O }   ("reach A first", §2.5)
// A box X of positions is decided per sub-direction [φ] of an adaptive bisection of Θ, with
// the image boxes X + [t]·u([φ]) of an ordered bisection of [0, L] (outward-rounded):
//   * a sub-direction is a proven HIT if some image box (or the image at one time t0) is
//     Inside A and (G) every image box before it is Outside O: every x ∈ X and φ ∈ [φ] then
//     meet A at or before t0 with nothing of O on [0, t0];
//   * a proven MISS if every image box over [0, L] is Outside A, or (G) some image box is
//     Inside O while every image box up to it is Outside A (O is met first);
//   * BACK and G are Inside if every sub-direction of the bisection is a hit, Outside if one
//     is a miss; WBACK is Inside if one is a hit, Outside if all are misses. Anything else is
//     Unknown. The goal and the forbidden set are given as box tests (so they compose with
//     point_slice, polygon_slice and obstacle polygons) with a box that contains them.
#pragma once

#include <vector>

#include "revisit/core/map.h"
#include "revisit/interval/box_tests.h"
#include "revisit/interval/paver.h"

namespace revisit::interval {

/// A set for the ray tests: its three-valued box test and a closed box `bounds` (metres)
/// that certainly contains the set; bounds with xmin > xmax means the empty set.
struct BoxSet {
  BoxTest test;
  Box bounds;
};

/// The empty set (test always Outside, empty bounds).
BoxSet empty_set();

/// The union of sets: Inside if a member is Inside, Outside if every member is (members
/// whose bounds miss the box are Outside without calling their test); bounds = hull.
BoxSet union_of(const std::vector<BoxSet>& members);

/// The closed simple polygon (an obstacle, metres) as a BoxSet (polygon_contains, bbox).
/// Throws revisit::Error on fewer than 3 vertices or a non-finite vertex.
BoxSet polygon_set(const std::vector<Vec2>& polygon);

/// A box (metres) that certainly contains every registration slice and A2D of the landmark:
/// bbox(shape) enlarged by Rmax + position_error_m, rounded outward.
Box slice_bounds(const Sensor& sensor, const Landmark& landmark);

/// Enclosure of { u(φ) : φ ∈ [φ1, φ2] }, degrees CCW from East, φ1 ≤ φ2, exact doubles:
/// the hull of the certified endpoint vectors and of the exact axis vectors at the multiples
/// of 90° inside (cos and sin are monotone between them).
IVec2 unit_vector_range_deg(double phi1_deg, double phi2_deg);

/// Resolution of the ray tests. The direction bisection stops when the spread of the image
/// boxes it causes (width of [φ] in radians × the farthest relevant time) is at most the
/// position box's side, or at max_direction_depth; time intervals stop at half the box side
/// (but at least length·2^-40).
struct RayOptions {
  int max_direction_depth = 10;  ///< at most 2^depth sub-directions per cell
};

/// Box test of WBACK(goal, cell) with rays of length `length_m` (metres, > 0).
/// Throws revisit::Error on a bad cell (need φa ≤ φb, φb − φa < 180°) or length.
BoxTest weak_backprojection(const BoxSet& goal, const HeadingCell& cell, double length_m,
                            const RayOptions& options = {});

/// Box test of BACK(goal, cell) with rays of length `length_m` (metres, > 0).
BoxTest strong_backprojection(const BoxSet& goal, const HeadingCell& cell, double length_m,
                              const RayOptions& options = {});

/// Box test of the first-hit set G(goal, forbidden, cell) of DESIGN §2.5: every ray of the
/// cell meets the goal within `length_m` and meets no point of `forbidden` before or at its
/// first point of the goal.
BoxTest first_hit_set(const BoxSet& goal, const BoxSet& forbidden, const HeadingCell& cell, double length_m,
                      const RayOptions& options = {});

/// Box test of the intersection of sets (⋂_j over cells): Outside as soon as one test is.
BoxTest all_of(std::vector<BoxTest> tests);

/// Box test of the union of sets (⋃_j over cells): Inside as soon as one test is.
BoxTest any_of(std::vector<BoxTest> tests);

}  // namespace revisit::interval
