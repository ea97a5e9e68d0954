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
  // Exactly: b = ⌈β / w⌉ for the double β, already rounded up by its maker.
  drift_cells_ = drift_deg > 0 ? ceil_to_long(mpq_class(drift_deg) / cell_) : 0;
}

registration::HeadingCell HeadingGrid::span(const CellSpan& s) const {
  return {cell_ * s.first, cell_ * (s.first + s.count)};
}

CourseCell HeadingGrid::reduce(const CourseCell& c) const {
  const long shift = reduce(c.cell) - c.cell;
  return {c.cell + shift, {c.sensor.first + shift, c.sensor.count}};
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
  // A course ψ of cell j comes from a heading θ of the cone with |ψ − θ| ≤ β ≤ b·w, so θ lies
  // in a cone cell within b cells of j: cells [max(j − b, first), min(j + b, last)].
  std::vector<CourseCell> cells;
  for (long j = first - b; j <= last + b; ++j) {
    const long lo = std::max(j - b, first), hi = std::min(j + b, last);
    cells.push_back({j, {lo, hi - lo + 1}});
  }
  return cells;
}

}  // namespace revisit::motion
