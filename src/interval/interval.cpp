// Outward-rounded interval arithmetic and certified sin/cos (see interval.h).
#include "revisit/interval/interval.h"

#include <mpfr.h>

#include <algorithm>
#include <cmath>
#include <string>

#include "revisit/core/error.h"

namespace revisit::interval {

namespace {

// Working precision of the MPFR evaluations. Each value is computed with a directed rounding
// at this precision and then rounded to double in the SAME direction, so both roundings push
// the bound the safe way.
constexpr mpfr_prec_t kWorkPrec = 128;

// Enough bits to hold the exact sum or difference of up to four doubles (exponents span
// at most 2^-1074 .. 2^1024), so angle sums in BearingRange are never rounded.
constexpr mpfr_prec_t kExactPrec = 2300;

// Beyond this magnitude the quadrant index k of t ≈ kπ/2 no longer fits comfortably in a
// long; sin/cos then return the always-true [−1, 1].
constexpr double kMaxTrigArgument = 4503599627370496.0;  // 2^52

// RAII wrapper so every early return frees its MPFR numbers.
class Mpfr {
 public:
  explicit Mpfr(mpfr_prec_t prec) { mpfr_init2(v_, prec); }
  ~Mpfr() { mpfr_clear(v_); }
  Mpfr(const Mpfr&) = delete;
  Mpfr& operator=(const Mpfr&) = delete;
  mpfr_ptr get() { return v_; }
  mpfr_srcptr get() const { return v_; }

 private:
  mpfr_t v_;
};

// f(x) rounded in direction rnd, for f = mpfr_sin or mpfr_cos, x an exact double.
double mpfr_eval(int (*f)(mpfr_ptr, mpfr_srcptr, mpfr_rnd_t), double x, mpfr_rnd_t rnd) {
  Mpfr arg(64);
  Mpfr res(kWorkPrec);
  mpfr_set_d(arg.get(), x, MPFR_RNDN);  // exact: 64 ≥ 53 bits
  f(res.get(), arg.get(), rnd);
  return mpfr_get_d(res.get(), rnd);  // second rounding, same direction
}

// Certified range [k_lo, k_hi] ⊇ { k ∈ ℤ : kπ/2 ∈ [a, b] }. The quotient 2a/π is rounded
// DOWN (with the π bound that makes it smaller) and 2b/π UP, so the integer range can only
// grow: an extremum is never missed, at worst one is included that is just outside.
void quadrant_range(double a, double b, long& k_lo, long& k_hi) {
  Mpfr pi_lo(kWorkPrec), pi_hi(kWorkPrec), t(kWorkPrec), x(kWorkPrec);
  mpfr_const_pi(pi_lo.get(), MPFR_RNDD);
  mpfr_const_pi(pi_hi.get(), MPFR_RNDU);
  // lower bound of 2a/π: for a ≥ 0 divide by the larger π, for a < 0 by the smaller one.
  mpfr_set_d(x.get(), a, MPFR_RNDN);
  mpfr_mul_2ui(x.get(), x.get(), 1, MPFR_RNDN);  // exact: doubling
  mpfr_div(t.get(), x.get(), a >= 0 ? pi_hi.get() : pi_lo.get(), MPFR_RNDD);
  mpfr_ceil(t.get(), t.get());
  k_lo = mpfr_get_si(t.get(), MPFR_RNDN);  // already an integer
  // upper bound of 2b/π: for b ≥ 0 divide by the smaller π, for b < 0 by the larger one.
  mpfr_set_d(x.get(), b, MPFR_RNDN);
  mpfr_mul_2ui(x.get(), x.get(), 1, MPFR_RNDN);
  mpfr_div(t.get(), x.get(), b >= 0 ? pi_lo.get() : pi_hi.get(), MPFR_RNDU);
  mpfr_floor(t.get(), t.get());
  k_hi = mpfr_get_si(t.get(), MPFR_RNDN);
}

// Shared body of sin_bounds / cos_bounds. `max_residue` / `min_residue` are the residues of
// k mod 4 at which f(kπ/2) = +1 / −1 (sin: 1 and 3; cos: 0 and 2). A continuous function's
// extremes over [a, b] are at the endpoints or at interior critical points, and the critical
// points of sin and cos are exactly those kπ/2.
Interval trig_bounds(const Interval& x, int (*f)(mpfr_ptr, mpfr_srcptr, mpfr_rnd_t), long max_residue,
                     long min_residue) {
  if (boost::numeric::empty(x)) return x;
  const double a = x.lower();
  const double b = x.upper();
  if (!(std::fabs(a) < kMaxTrigArgument) || !(std::fabs(b) < kMaxTrigArgument)) {
    return Interval(-1.0, 1.0);
  }
  long k_lo = 0, k_hi = 0;
  quadrant_range(a, b, k_lo, k_hi);
  // Four consecutive quadrant points cover every residue: width ≳ 3π/2 ⇒ [−1, 1]. (A width
  // ≥ 2π always lands here.)
  if (k_hi - k_lo >= 3) return Interval(-1.0, 1.0);
  double lo = std::min(mpfr_eval(f, a, MPFR_RNDD), mpfr_eval(f, b, MPFR_RNDD));
  double hi = std::max(mpfr_eval(f, a, MPFR_RNDU), mpfr_eval(f, b, MPFR_RNDU));
  for (long k = k_lo; k <= k_hi; ++k) {
    const long r = ((k % 4) + 4) % 4;
    if (r == max_residue) hi = 1.0;
    if (r == min_residue) lo = -1.0;
  }
  return Interval(std::max(lo, -1.0), std::min(hi, 1.0));
}

// u(φ) for φ an MPFR number of degrees: cos/sin with period 360 (exact argument reduction,
// correct rounding), each bound rounded in its own direction twice (work precision, double).
IVec2 unit_vector_mpfr_deg(mpfr_srcptr phi) {
  Mpfr r(kWorkPrec);
  mpfr_cosu(r.get(), phi, 360, MPFR_RNDD);
  const double c_lo = mpfr_get_d(r.get(), MPFR_RNDD);
  mpfr_cosu(r.get(), phi, 360, MPFR_RNDU);
  const double c_hi = mpfr_get_d(r.get(), MPFR_RNDU);
  mpfr_sinu(r.get(), phi, 360, MPFR_RNDD);
  const double s_lo = mpfr_get_d(r.get(), MPFR_RNDD);
  mpfr_sinu(r.get(), phi, 360, MPFR_RNDU);
  const double s_hi = mpfr_get_d(r.get(), MPFR_RNDU);
  return {Interval(c_lo, c_hi), Interval(s_lo, s_hi)};
}

// Sign of an interval as a certainty of "value ≥ 0": Inside if certainly ≥ 0, Outside if
// certainly < 0 (the sets are closed, so 0 itself counts as Inside).
Certainty nonnegative(const Interval& v) {
  if (v.lower() >= 0) return Certainty::Inside;
  if (v.upper() < 0) return Certainty::Outside;
  return Certainty::Unknown;
}

// Exact sum a + b of two doubles into `out` (precision kExactPrec); throws if it was not.
void exact_sum(mpfr_ptr out, double a, double b) {
  if (!std::isfinite(a) || !std::isfinite(b)) {
    throw Error("interval::BearingRange: angles must be finite (got " + std::to_string(a) + ", " +
                std::to_string(b) + ")");
  }
  Mpfr ma(kExactPrec), mb(kExactPrec);
  mpfr_set_d(ma.get(), a, MPFR_RNDN);
  mpfr_set_d(mb.get(), b, MPFR_RNDN);
  if (mpfr_add(out, ma.get(), mb.get(), MPFR_RNDN) != 0) {
    throw Error("interval::BearingRange: internal: angle sum was rounded");
  }
}

}  // namespace

IVec2 to_ivec(const Box& b) { return {Interval(b.xmin, b.xmax), Interval(b.ymin, b.ymax)}; }

IVec2 to_ivec(double x, double y) { return {Interval(x), Interval(y)}; }

IVec2 operator-(const IVec2& a, const IVec2& b) { return {a.x - b.x, a.y - b.y}; }

IVec2 operator+(const IVec2& a, const IVec2& b) { return {a.x + b.x, a.y + b.y}; }

Interval cross(const IVec2& a, const IVec2& b) { return a.x * b.y - a.y * b.x; }

Interval dot(const IVec2& a, const IVec2& b) { return a.x * b.x + a.y * b.y; }

Interval norm2(const IVec2& z) {
  // square(), not z.x * z.x: on an interval that contains 0 the product would give a
  // negative lower bound; square() knows both factors are the same number.
  return boost::numeric::square(z.x) + boost::numeric::square(z.y);
}

Interval pi_bounds() {
  Mpfr p(kWorkPrec);
  mpfr_const_pi(p.get(), MPFR_RNDD);
  const double lo = mpfr_get_d(p.get(), MPFR_RNDD);
  mpfr_const_pi(p.get(), MPFR_RNDU);
  const double hi = mpfr_get_d(p.get(), MPFR_RNDU);
  return Interval(lo, hi);
}

Interval sin_bounds(const Interval& x_rad) { return trig_bounds(x_rad, mpfr_sin, 1, 3); }

Interval cos_bounds(const Interval& x_rad) { return trig_bounds(x_rad, mpfr_cos, 0, 2); }

IVec2 unit_vector_deg(double phi_deg) {
  if (!std::isfinite(phi_deg)) {
    throw Error("interval::unit_vector_deg: angle must be finite");
  }
  Mpfr phi(64);
  mpfr_set_d(phi.get(), phi_deg, MPFR_RNDN);  // exact
  return unit_vector_mpfr_deg(phi.get());
}

Certainty both(Certainty a, Certainty b) {
  if (a == Certainty::Outside || b == Certainty::Outside) return Certainty::Outside;
  if (a == Certainty::Inside && b == Certainty::Inside) return Certainty::Inside;
  return Certainty::Unknown;
}

Certainty either(Certainty a, Certainty b) {
  if (a == Certainty::Inside || b == Certainty::Inside) return Certainty::Inside;
  if (a == Certainty::Outside && b == Certainty::Outside) return Certainty::Outside;
  return Certainty::Unknown;
}

Certainty negate(Certainty c) {
  if (c == Certainty::Inside) return Certainty::Outside;
  if (c == Certainty::Outside) return Certainty::Inside;
  return Certainty::Unknown;
}

Certainty in_range(const IVec2& z, double rmin_m, double rmax_m) {
  const Interval d2 = norm2(z);
  // Squares of the radii as intervals: Inside compares against the bound that makes the
  // ring smaller (rmin² up, rmax² down), Outside against the one that makes it larger.
  const Interval rmin2 = boost::numeric::square(Interval(rmin_m));
  const Interval rmax2 = boost::numeric::square(Interval(rmax_m));
  if (d2.upper() < rmin2.lower() || d2.lower() > rmax2.upper()) return Certainty::Outside;
  if (d2.lower() >= rmin2.upper() && d2.upper() <= rmax2.lower()) return Certainty::Inside;
  return Certainty::Unknown;
}

Certainty in_range(const Box& z, double rmin_m, double rmax_m) {
  return in_range(to_ivec(z), rmin_m, rmax_m);
}

BearingRange::BearingRange(double from_base_deg, double from_offset_deg, double to_base_deg,
                           double to_offset_deg) {
  Mpfr phi1(kExactPrec), phi2(kExactPrec), width(kExactPrec);
  exact_sum(phi1.get(), from_base_deg, from_offset_deg);
  exact_sum(phi2.get(), to_base_deg, to_offset_deg);
  if (mpfr_sub(width.get(), phi2.get(), phi1.get(), MPFR_RNDN) != 0) {
    throw Error("interval::BearingRange: internal: angle width was rounded");
  }
  // The width is exact, so these comparisons decide the cone's shape exactly.
  if (mpfr_cmp_si(width.get(), 0) < 0) {
    kind_ = Kind::Empty;
  } else if (mpfr_cmp_si(width.get(), 360) >= 0) {
    kind_ = Kind::Full;
  } else if (mpfr_cmp_si(width.get(), 90) < 0) {
    kind_ = Kind::Narrow;
  } else if (mpfr_cmp_si(width.get(), 180) <= 0) {
    kind_ = Kind::Convex;
  } else {
    kind_ = Kind::Reflex;
  }
  u1_ = unit_vector_mpfr_deg(phi1.get());
  u2_ = unit_vector_mpfr_deg(phi2.get());
}

BearingRange BearingRange::between(double from_deg, double to_deg) {
  return BearingRange(from_deg, 0.0, to_deg, 0.0);
}

Certainty BearingRange::contains(const IVec2& z) const {
  switch (kind_) {
    case Kind::Empty:
      return Certainty::Outside;
    case Kind::Full:
      return Certainty::Inside;
    default:
      break;
  }
  // left_of_u1: z is on the counter-clockwise side of u(φ1) (or on its line);
  // right_of_u2: z is on the clockwise side of u(φ2). Each is a closed half-plane through
  // the origin; the enclosures of u(φ1), u(φ2) contain the true vectors, so the interval
  // cross product encloses the true one for every z of the box.
  const Certainty left_of_u1 = nonnegative(cross(u1_, z));
  const Certainty right_of_u2 = nonnegative(cross(z, u2_));
  switch (kind_) {
    case Kind::Narrow:
      // Width < 90°: the two half-planes also contain the opposite ray when the width is 0,
      // so also require the forward half-plane of u(φ1) (implied by the cone for width < 90°).
      return both(both(left_of_u1, right_of_u2), nonnegative(dot(u1_, z)));
    case Kind::Convex:
      // 90° ≤ width ≤ 180°: the cone is the intersection of the two half-planes.
      return both(left_of_u1, right_of_u2);
    default:
      // 180° < width < 360°: the complement of a convex open cone, i.e. the union.
      return either(left_of_u1, right_of_u2);
  }
}

Certainty BearingRange::contains(const Box& z) const { return contains(to_ivec(z)); }

}  // namespace revisit::interval
