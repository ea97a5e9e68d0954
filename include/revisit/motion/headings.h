// The global heading grid (DESIGN.md §2.3): cells of width w of internal angles, one commanded
// heading per cell, and the cells that cover a commanded heading's error cone.
#pragma once

#include <gmpxx.h>

#include <tuple>
#include <vector>

#include "revisit/registration/registration.h"

namespace revisit::motion {

/// The grid cells [first, first + count): a span of headings, [first·w, (first + count)·w].
struct CellSpan {
  long first = 0;
  long count = 1;
};

/// A cell of courses — the directions of the rays a leg's trajectories follow over the ground —
/// and the span of heading cells the sonar may look along on those courses.
///
/// Currents (issue "Real water"). The vehicle holds a heading θ ∈ [θd − α, θd + α] at a speed
/// v ∈ [v_min, v_max] through water moving at w, |w| ≤ c < v_min, constant during the leg. Its
/// ground velocity g = v·u(θ) + w is constant: the trajectory is still a ray, along the course
/// ψ = arg g, at the ground speed |g| ∈ [v − c, v + c]. The angle between v·u(θ) and g is at
/// most asin(|w| / v) (largest when w ⟂ g), so |ψ − θ| ≤ β = asin(c / v_min), and every such
/// course occurs. The sonar looks along θ, not ψ. So a leg's rays have the courses of the cone
/// widened by β (β' ≥ β, to 2^-20 of a degree: the course cells that meet it, the first
/// and last clipped to it), and on a course ψ the sonar's heading is some θ ∈ [ψ − β, ψ + β] ∩
/// cone. With b = ⌈β' / w⌉ whole cells, a course of cell j has its heading in the span S_j of the
/// cone's cells within b of j. Then, per course cell j, the first-hit set G_j of DESIGN §2.5 with
///  * the cone of cell j's courses for every backprojection (the rays' directions);
///  * the goal's INNER slice over S_j: P_in(S_j) ⊆ P_in(θ) for the true heading θ ∈ S_j, so a
///    ray that reaches it has the goal detected, whatever the heading;
///  * the forbidden landmarks' OUTER slices over S_j: P_out(θ) ⊆ P_out(S_j), so every point
///    where the true sonar may see one is avoided — and the same sets, dilated, for the starts
///    that may see one at t = 0;
/// and BACKF = ⋂_j G_j over the widened cone's course cells. The departure sets (method 1) are
/// seen at departure along the heading: ⋂ P_in over the cone's heading cells, as in still water.
/// Rounding β up only adds courses and, to each span, headings: the inner slices and sets shrink
/// and the outer ones grow, so every set keeps its side. In still water (b = 0) S_j is cell j
/// itself, and nothing changes.
struct CourseCell {
  long cell = 0;   ///< the first cell of its courses
  long count = 1;  ///< how many cells of courses, [cell, cell + count)
  CellSpan sensor;
  /// The first and last course cells of a cone in a current end where the widened cone does
  /// (HeadingGrid::courses): their courses are a part of the cell.
  bool clipped_below = false;
  bool clipped_above = false;
};

/// A total order, for cache keys.
inline bool operator<(const CourseCell& a, const CourseCell& b) {
  return std::tie(a.cell, a.count, a.sensor.first, a.sensor.count, a.clipped_below, a.clipped_above) <
         std::tie(b.cell, b.count, b.sensor.first, b.sensor.count, b.clipped_below, b.clipped_above);
}

/// Cells [k·w, (k+1)·w] of internal angles (degrees counter-clockwise from East),
/// k = 0 … count()−1; w must divide 360. The commanded heading of cell k is k·w + (α mod w):
/// its error cone [θd − α, θd + α] then starts on a cell boundary, so ⌈2α/w⌉ cells cover it —
/// the fewest possible, and exactly the cone when w divides 2α. (Headings at cell centres
/// over-cover the cone by up to a cell, and every over-covered degree shrinks the certified
/// sets, whose courses must all succeed.)
class HeadingGrid {
 public:
  /// Throws Error unless 0 < w ≤ 45, 360/w is an integer and 0 ≤ α < 90. `drift_deg` is β, the
  /// largest angle between the course and the heading in a current (0 in still water): it is
  /// rounded up to 2^-20 of a degree, β', and to b whole cells, b·w ≥ β'.
  HeadingGrid(const mpq_class& cell_deg, const mpq_class& heading_error_deg, double drift_deg = 0);

  /// Number of cells in a turn.
  long count() const { return count_; }
  /// Width w of a cell, degrees.
  const mpq_class& cell_deg() const { return cell_; }
  /// Compass error α, degrees.
  const mpq_class& heading_error_deg() const { return alpha_; }
  /// b: the drift angle β in whole cells, rounded up (0 in still water).
  long drift_cells() const { return drift_cells_; }
  /// Cell k (any integer; reduced modulo count() for its index, not for its bounds).
  registration::HeadingCell cell(long k) const;
  /// The headings of a span of cells, [first·w, (first + count)·w].
  registration::HeadingCell span(const CellSpan& s) const;
  /// The courses of a course cell: its cells, less what lies outside the widened cone when
  /// it is clipped.
  registration::HeadingCell courses(const CourseCell& c) const;
  /// `c` turned by a whole number of turns so that its cell lies in [0, count()) (its sensor
  /// span moves with it).
  CourseCell reduce(const CourseCell& c) const;
  /// The index in [0, count()) of cell k.
  long reduce(long k) const;
  /// Commanded internal heading of cell k: k·w + (α mod w).
  mpq_class commanded_deg(long k) const;
  /// The cell whose commanded heading is nearest the internal angle θ (ties to the larger).
  long nearest_cell(const mpq_class& theta_deg) const;
  /// The cells (unreduced indices, in order) that meet [θd − α, θd + α] for the commanded
  /// heading of cell k. Over-covering the cone is sound: every true course lies in one.
  std::vector<long> cone_cells(long k) const;
  /// The course cells of the commanded heading of cell k: the cells that meet the cone
  /// widened by β' on each side, [θd − α − β', θd + α + β'] (every course θ + δ, |δ| ≤ β, of a
  /// heading θ of the cone lies in one), the first and last clipped to it, each with the cone
  /// cells within b of it — the headings whose course may lie in it. Neighbours with the same
  /// span are one course cell (in a strong current most see the whole cone): the first-hit
  /// condition holds for every course of both, with the same slices, so one set over their
  /// union is the intersection of theirs, at half the work. In still water, the cone's cells,
  /// each with itself.
  std::vector<CourseCell> course_cells(long k) const;

 private:
  mpq_class cell_;
  mpq_class alpha_;
  mpq_class offset_;  ///< α mod w: where in its cell a commanded heading lies
  long count_;
  mpq_class drift_;       ///< β', degrees
  long drift_cells_ = 0;  ///< b = ⌈β' / w⌉
  mpq_class clip_below_;  ///< where a clipped first course cell starts, from its cell's start
  mpq_class clip_above_;  ///< where a clipped last course cell ends, from its cell's start
};

}  // namespace revisit::motion
