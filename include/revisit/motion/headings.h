// The global heading grid (DESIGN.md §2.3): cells of width w of internal angles, one commanded
// heading per cell, and the cells that cover a commanded heading's error cone.
#pragma once

#include <gmpxx.h>

#include <vector>

#include "revisit/registration/registration.h"

namespace revisit::motion {

/// Cells [k·w, (k+1)·w] of internal angles (degrees counter-clockwise from East),
/// k = 0 … count()−1; w must divide 360. The commanded heading of cell k is k·w + (α mod w):
/// its error cone [θd − α, θd + α] then starts on a cell boundary, so ⌈2α/w⌉ cells cover it —
/// the fewest possible, and exactly the cone when w divides 2α. (Headings at cell centres
/// over-cover the cone by up to a cell, and every over-covered degree shrinks the certified
/// sets, whose courses must all succeed.)
class HeadingGrid {
 public:
  /// Throws Error unless 0 < w ≤ 45, 360/w is an integer and 0 ≤ α < 90.
  HeadingGrid(const mpq_class& cell_deg, const mpq_class& heading_error_deg);

  /// Number of cells in a turn.
  long count() const { return count_; }
  /// Width w of a cell, degrees.
  const mpq_class& cell_deg() const { return cell_; }
  /// Compass error α, degrees.
  const mpq_class& heading_error_deg() const { return alpha_; }
  /// Cell k (any integer; reduced modulo count() for its index, not for its bounds).
  registration::HeadingCell cell(long k) const;
  /// The index in [0, count()) of cell k.
  long reduce(long k) const;
  /// Commanded internal heading of cell k: k·w + (α mod w).
  mpq_class commanded_deg(long k) const;
  /// The cell whose commanded heading is nearest the internal angle θ (ties to the larger).
  long nearest_cell(const mpq_class& theta_deg) const;
  /// The cells (unreduced indices, in order) that meet [θd − α, θd + α] for the commanded
  /// heading of cell k. Over-covering the cone is sound: every true course lies in one.
  std::vector<long> cone_cells(long k) const;

 private:
  mpq_class cell_;
  mpq_class alpha_;
  mpq_class offset_;  ///< α mod w: where in its cell a commanded heading lies
  long count_;
};

}  // namespace revisit::motion
