// Where the vehicle may be while it flies a leg (issue #28, "When a detection is missed"): the
// departure region swept along the cone of courses over an interval of ground distances — the
// timeout region R_k (the positions at the leg's timeout when nothing was detected) and the
// region swept up to the timeout (every position the vehicle may pass through before it) — and
// the miss-robustness of a leg: whether, with the goal missed, anything else may be detected
// (or an obstacle entered) before the timeout. Outer sets, exact (CGAL Epeck).
#pragma once

#include <optional>
#include <string>

#include "revisit/core/kernel.h"
#include "revisit/motion/scene.h"

namespace revisit::motion {

/// The courses over the ground of the commanded heading of cell k: from the first course
/// cell's start to the last one's end (HeadingGrid::course_cells: the cone [θd − α, θd + α],
/// widened in a current by β' ≥ β = asin(c / v_min) on each side, covered by whole cells or
/// clipped to it). Every course of the leg lies in it.
registration::HeadingCell course_cone(const HeadingGrid& grid, long k);

/// The ground distances of a leg flown for `seconds`: [v_min,ground·t, v_max,ground·t] (the
/// ground speeds of "Real water", Motion::slowest/fastest_ground_speed_mps), the lower one
/// capped at max_leg_length_m (a bounded leg may stop there; the upper one is not: a mission
/// without an odometer flies on to its timer), rounded outward (down by a relative 1e-9 and a
/// micrometre, up by the same): every distance flown lies in it.
std::array<double, 2> ground_distances(const Motion& motion, double seconds);

/// `from` ⊕ S, S the outer annular sector of course_cone(k) between the ground distances
/// [rmin, rmax] (tangent outer arc, chord inner arc, widened rational directions: S holds every
/// t·u(ψ) for ψ in the cone and t ∈ [rmin, rmax]). Every point x + t·u(ψ), x ∈ from, lies in
/// it: an outer set of those positions. rmin = 0 gives the whole sweep from the departure.
OuterSet swept(const Scene& scene, const PolygonSet& from, long k, double rmin_m, double rmax_m);

/// R_k: where a vehicle that left from a point of `from` at the commanded heading of cell k
/// may be when `timeout_s` has passed (nothing detected): swept over ground_distances(timeout_s).
OuterSet timeout_region(const Scene& scene, const PolygonSet& from, long k, double timeout_s);

/// What a miss may lead to on a leg.
struct MissCheck {
  bool robust = true;  ///< nothing but the goal may be detected (or entered) before the timeout
  std::string risk;    ///< not robust: the id of a landmark (or obstacle) that may be
  bool risk_is_obstacle = false;
};

/// Whether a leg is miss-robust (issue #28 item 4): with its goal missed, along every trajectory
/// from a point of `from` at the commanded heading of cell k, up to `timeout_s`, no landmark but
/// the departure one (`departure`, never a new detection, as on every leg) and the goal can be
/// detected and no obstacle entered. W = swept(from, k, 0, ground_distances(timeout_s)[1]) holds
/// every position up to the timeout (outer); the sonar looks along a heading of the cone
/// [θd − α, θd + α], so a detection of landmark i at x needs x in i's outer slice over the cone's
/// cells, and seen_at_start(i, span) is that slice dilated by the margin square (outer). The leg
/// is robust when W meets none of these, nor the obstacles dilated by the margin: exact overlays,
/// so a positive answer is certain (a margin away); a negative one names what may be detected.
/// Landmarks whose reach box (around every slice of theirs) misses W's box are skipped.
MissCheck miss_check(const Scene& scene, std::optional<int> departure, int goal, const PolygonSet& from,
                     long k, double timeout_s);

}  // namespace revisit::motion
