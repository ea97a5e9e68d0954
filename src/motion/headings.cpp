#include "revisit/motion/headings.h"

#include <algorithm>

#include "revisit/core/error.h"

namespace revisit::motion {
namespace {

long floor_to_long(const mpq_class& q) {
  mpz_class f;
  mpz_fdiv_q(f.get_mpz_t(), q.get_num_mpz_t(), q.get_den_mpz_t());
  return f.get_si();
}

long ceil_to_long(const mpq_class& q) {
  mpz_class c;
  mpz_cdiv_q(c.get_mpz_t(), q.get_num_mpz_t(), q.get_den_mpz_t());
  return c.get_si();
}

}  // namespace

HeadingGrid::HeadingGrid(const mpq_class& cell_deg, const mpq_class& heading_error_deg, double drift_deg)
    : cell_(cell_deg), alpha_(heading_error_deg), offset_(0), count_(0) {
  if (!(cell_ > 0 && cell_ <= 45))
    throw Error("heading cell: must be in (0, 45] degrees (got " + std::to_string(cell_.get_d()) + ")");
  const mpq_class n = mpq_class(360) / cell_;
  if (n.get_den() != 1)
    throw Error("heading cell: " + std::to_string(cell_.get_d()) +
                " degrees does not divide 360; choose e.g. 1, 2, 2.5 or 5");
  if (!(alpha_ >= 0 && alpha_ < 90)) throw Error("heading error: must be in [0, 90) degrees");
  count_ = n.get_num().get_si();
  offset_ = alpha_ - cell_ * floor_to_long(alpha_ / cell_);
  if (!(drift_deg >= 0 && drift_deg < 90))
    throw InternalError("heading grid: a drift angle of " + std::to_string(drift_deg) + " degrees");
  if (drift_deg > 0) {
    // β' ≥ β (the double, already rounded up by its maker) on a grid of 2^-20 degrees (about a
    // millionth): short rationals, no wider than needed, and every clipped course cell's ends
    // exact doubles, as the interval cross-check wants them.
    constexpr long kSteps = 1L << 20;
    drift_ = mpq_class(ceil_to_long(mpq_class(drift_deg) * kSteps), kSteps);
    drift_.canonicalize();  // GMP's arithmetic and comparisons want lowest terms
    drift_cells_ = ceil_to_long(drift_ / cell_);
    // The cone [θd − α, θd + α] starts on a cell boundary (commanded_deg), so where the
    // widened cone's ends fall in their cells is the same for every commanded heading.
    clip_below_ = cell_ * drift_cells_ - drift_;
    const mpq_class top = 2 * alpha_ + drift_;  // from the cone's first cell's start
    clip_above_ = top - cell_ * (ceil_to_long(top / cell_) - 1);
    // A sliver of a course cell (under 0.01°) stays whole, over-covering by that much (sound):
    // the double-precision bounds step 1e-6 rad inside a cell's ends, and need the room.
    const mpq_class sliver(1, 100);
    if (cell_ - clip_below_ < sliver) clip_below_ = 0;
    if (clip_above_ < sliver) clip_above_ = cell_;
  }
}

registration::HeadingCell HeadingGrid::courses(const CourseCell& c) const {
  registration::HeadingCell h = cell(c.cell);
  if (c.clipped_below) h.lo_deg = h.lo_deg + clip_below_;
  h.hi_deg = cell_ * (c.cell + c.count);
  if (c.clipped_above) h.hi_deg = cell_ * (c.cell + c.count - 1) + clip_above_;
  return h;
}

registration::HeadingCell HeadingGrid::span(const CellSpan& s) const {
  return {cell_ * s.first, cell_ * (s.first + s.count)};
}

CourseCell HeadingGrid::reduce(const CourseCell& c) const {
  const long shift = reduce(c.cell) - c.cell;
  CourseCell r = c;
  r.cell += shift;
  r.sensor.first += shift;
  return r;
}

registration::HeadingCell HeadingGrid::cell(long k) const { return {cell_ * k, cell_ * (k + 1)}; }

long HeadingGrid::reduce(long k) const { return ((k % count_) + count_) % count_; }

mpq_class HeadingGrid::commanded_deg(long k) const { return cell_ * k + offset_; }

long HeadingGrid::nearest_cell(const mpq_class& theta_deg) const {
  return floor_to_long((theta_deg - offset_) / cell_ + mpq_class(1, 2));
}

std::vector<long> HeadingGrid::cone_cells(long k) const {
  const mpq_class theta = commanded_deg(k);
  // The cells j = [j·w, (j+1)·w] with j ∈ [⌊(θd − α)/w⌋, ⌈(θd + α)/w⌉ − 1] cover
  // [θd − α, θd + α]; those with an end on the cone's end meet it in one heading only, and
  // are still covered by their neighbour. With α = 0 on a boundary the range is empty and
  // cell ⌊θd/w⌋ alone holds the course.
  const long first = floor_to_long((theta - alpha_) / cell_);
  const long last = std::max(first, ceil_to_long((theta + alpha_) / cell_) - 1);
  std::vector<long> cells;
  for (long j = first; j <= last; ++j) cells.push_back(j);
  return cells;
}

std::vector<CourseCell> HeadingGrid::course_cells(long k) const {
  const std::vector<long> cone = cone_cells(k);
  const long first = cone.front(), last = cone.back(), b = drift_cells_;
  std::vector<CourseCell> cells;
  if (b == 0) {
    for (long j : cone) {
      CourseCell c;
      c.cell = j;
      c.sensor = {j, 1};
      cells.push_back(c);
    }
    return cells;
  }
  // The widened cone [k0·w − β', k0·w + 2α + β'] (k0 = first: the cone starts on its
  // boundary) meets cells first − b … top. A course ψ of cell j comes from a heading θ of the
  // cone with |ψ − θ| ≤ β' ≤ b·w, so θ lies in a cone cell within b cells of j: cells
  // [max(j − b, first), min(j + b, last)].
  const long top = first + ceil_to_long((2 * alpha_ + drift_) / cell_) - 1;
  for (long j = first - b; j <= top; ++j) {
    const long lo = std::max(j - b, first), hi = std::min(j + b, last);
    const CellSpan span{lo, hi - lo + 1};
    // At most 45° of courses per cell, the widest a grid cell may be: the cone triangles and the
    // double-precision bounds of a cell assume a cone well under 180°.
    if (!cells.empty() && cells.back().sensor.first == span.first &&
        cells.back().sensor.count == span.count && cell_ * (cells.back().count + 1) <= 45) {
      ++cells.back().count;
    } else {
      CourseCell c;
      c.cell = j;
      c.sensor = span;
      c.clipped_below = j == first - b && clip_below_ > 0;
      cells.push_back(c);
    }
    cells.back().clipped_above = j == top && clip_above_ < cell_;
  }
  return cells;
}

}  // namespace revisit::motion
