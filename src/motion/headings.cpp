#include "revisit/motion/headings.h"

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

HeadingGrid::HeadingGrid(const mpq_class& cell_deg, const mpq_class& heading_error_deg)
    : cell_(cell_deg), alpha_(heading_error_deg), count_(0) {
  if (!(cell_ > 0 && cell_ <= 45))
    throw Error("heading cell: must be in (0, 45] degrees (got " + std::to_string(cell_.get_d()) + ")");
  const mpq_class n = mpq_class(360) / cell_;
  if (n.get_den() != 1)
    throw Error("heading cell: " + std::to_string(cell_.get_d()) +
                " degrees does not divide 360; choose e.g. 1, 2, 2.5 or 5");
  if (!(alpha_ >= 0 && alpha_ < 90))
    throw Error("heading error: must be in [0, 90) degrees");
  count_ = n.get_num().get_si();
}

registration::HeadingCell HeadingGrid::cell(long k) const {
  return {cell_ * k, cell_ * (k + 1)};
}

long HeadingGrid::reduce(long k) const { return ((k % count_) + count_) % count_; }

mpq_class HeadingGrid::commanded_deg(long k) const { return cell_ * k + cell_ / 2; }

std::vector<long> HeadingGrid::cone_cells(long k) const {
  const mpq_class centre = commanded_deg(k);
  // Cell j = [j·w, (j+1)·w] meets [θd − α, θd + α] iff j ∈ [⌊(θd − α)/w⌋, ⌈(θd + α)/w⌉ − 1].
  const long first = floor_to_long((centre - alpha_) / cell_);
  const long last = ceil_to_long((centre + alpha_) / cell_) - 1;
  std::vector<long> cells;
  for (long j = first; j <= last; ++j) cells.push_back(j);
  return cells;
}

}  // namespace revisit::motion
