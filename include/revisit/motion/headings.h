// The global heading grid (DESIGN.md §2.3): cells of width w of internal angles, commanded
// headings at cell centres, and the cells that cover a commanded heading's error cone.
#pragma once

#include <gmpxx.h>

#include <vector>

#include "revisit/registration/registration.h"

namespace revisit::motion {

/// Cells [k·w, (k+1)·w] of internal angles (degrees counter-clockwise from East),
/// k = 0 … count()−1; w must divide 360. Commanded headings are the cell centres.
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
  /// Commanded internal heading of cell k: its centre (k + ½)·w.
  mpq_class commanded_deg(long k) const;
  /// The cells (unreduced indices, in order) that meet [θd − α, θd + α] for the commanded
  /// heading of cell k. Over-covering the cone is sound: every true course lies in one.
  std::vector<long> cone_cells(long k) const;

 private:
  mpq_class cell_;
  mpq_class alpha_;
  long count_;
};

}  // namespace revisit::motion
