// Certified rational directions (MPFR directed rounding; no CGAL here).
#include "revisit/geometry/directions.h"

#include <mpfr.h>

#include <cmath>

#include "revisit/core/error.h"

namespace revisit::geometry {
namespace {

constexpr int kPrecisionBits = 160;     // MPFR working precision of the enclosures
constexpr int kGridBits = 32;           // coordinates are integers / 2^32 (exact doubles)
constexpr double kOffsetRad = 0x1p-28;  // first try: aim this far on the requested side
constexpr int kTries = 3;               // offsets 2^-28, 2^-27, 2^-26 rad
constexpr double kPi = 3.14159265358979323846;

/// RAII MPFR number at the working precision.
struct Real {
  mpfr_t v;
  Real() { mpfr_init2(v, kPrecisionBits); }
  ~Real() { mpfr_clear(v); }
  Real(const Real&) = delete;
  Real& operator=(const Real&) = delete;
};

/// Enclosure [lo, hi] of a real number.
struct Enclosure {
  Real lo, hi;
};

/// Encloses angle_deg·π/180 (radians). π is taken rounded down and up; the products are
/// rounded outward, so the true value is inside [lo, hi].
void enclose_radians(const mpq_class& angle_deg, Enclosure& x) {
  Real pi_lo, pi_hi;
  mpfr_const_pi(pi_lo.v, MPFR_RNDD);
  mpfr_const_pi(pi_hi.v, MPFR_RNDU);
  const bool negative = sgn(angle_deg) < 0;
  // For a negative angle the smaller product comes from the larger π.
  mpfr_mul_q(x.lo.v, negative ? pi_hi.v : pi_lo.v, angle_deg.get_mpq_t(), MPFR_RNDD);
  mpfr_mul_q(x.hi.v, negative ? pi_lo.v : pi_hi.v, angle_deg.get_mpq_t(), MPFR_RNDU);
  mpfr_div_ui(x.lo.v, x.lo.v, 180, MPFR_RNDD);
  mpfr_div_ui(x.hi.v, x.hi.v, 180, MPFR_RNDU);
}

using TrigFunction = int (*)(mpfr_ptr, mpfr_srcptr, mpfr_rnd_t);

/// Encloses f(x) for every x in [x.lo, x.hi] (f = sin or cos, 1-Lipschitz): the values at
/// the two ends rounded outward, widened by the width of the interval (mean value
/// theorem), so an extremum inside the (tiny) interval cannot escape.
void enclose_trig(TrigFunction f, const Enclosure& x, Enclosure& y) {
  Real width, a, b;
  mpfr_sub(width.v, x.hi.v, x.lo.v, MPFR_RNDU);
  f(a.v, x.lo.v, MPFR_RNDD);
  f(b.v, x.hi.v, MPFR_RNDD);
  mpfr_min(y.lo.v, a.v, b.v, MPFR_RNDD);
  mpfr_sub(y.lo.v, y.lo.v, width.v, MPFR_RNDD);
  f(a.v, x.lo.v, MPFR_RNDU);
  f(b.v, x.hi.v, MPFR_RNDU);
  mpfr_max(y.hi.v, a.v, b.v, MPFR_RNDU);
  mpfr_add(y.hi.v, y.hi.v, width.v, MPFR_RNDU);
}

/// Lower bound of q·[e.lo, e.hi] for an exact rational q, rounded down.
void lower_product(const mpq_class& q, const Enclosure& e, Real& out) {
  mpfr_mul_q(out.v, sgn(q) >= 0 ? e.lo.v : e.hi.v, q.get_mpq_t(), MPFR_RNDD);
}
/// Upper bound of q·[e.lo, e.hi], rounded up.
void upper_product(const mpq_class& q, const Enclosure& e, Real& out) {
  mpfr_mul_q(out.v, sgn(q) >= 0 ? e.hi.v : e.lo.v, q.get_mpq_t(), MPFR_RNDU);
}

/// True if a·u_y − b·u_x > 0 is proven for every u in the enclosure (c = cos, s = sin).
bool cross_positive(const mpq_class& a, const mpq_class& b, const Enclosure& c, const Enclosure& s) {
  Real first, second, diff;
  lower_product(a, s, first);
  upper_product(b, c, second);
  mpfr_sub(diff.v, first.v, second.v, MPFR_RNDD);
  return mpfr_sgn(diff.v) > 0;
}

/// True if v·u > 0 is proven (v and u within a quarter turn).
bool dot_positive(const RationalDirection& v, const Enclosure& c, const Enclosure& s) {
  Real first, second, sum;
  lower_product(v.x, c, first);
  lower_product(v.y, s, second);
  mpfr_add(sum.v, first.v, second.v, MPFR_RNDD);
  return mpfr_sgn(sum.v) > 0;
}

mpq_class on_grid(double v) {
  // |v| ≤ 1.01, so v·2^32 rounds to an integer below 2^33: exact in a double.
  return mpq_class(std::nearbyint(std::ldexp(v, kGridBits))) / (mpq_class(1) << kGridBits);
}

}  // namespace

double direction_slack_deg() {
  // Largest offset tried plus the grid rounding (√2·2^-32 rad), in degrees, rounded up.
  return (kOffsetRad * (1 << (kTries - 1)) + 0x1p-31) * 180 / kPi * 1.001;
}

RationalDirection certified_direction(const mpq_class& angle_deg, AngleBound bound) {
  // Reduce to [0, 360) exactly so that the double-precision guess below is accurate.
  mpq_class turns = angle_deg / 360;
  mpz_class whole;
  mpz_fdiv_q(whole.get_mpz_t(), turns.get_num_mpz_t(), turns.get_den_mpz_t());
  const mpq_class reduced = angle_deg - mpq_class(whole) * 360;

  Enclosure x, c, s;
  enclose_radians(reduced, x);
  enclose_trig(mpfr_cos, x, c);
  enclose_trig(mpfr_sin, x, s);

  const double theta = reduced.get_d() * kPi / 180;
  const double side = bound == AngleBound::Below ? -1.0 : 1.0;
  for (int attempt = 0; attempt < kTries; ++attempt) {
    const double aim = theta + side * kOffsetRad * (1 << attempt);
    RationalDirection v{on_grid(std::cos(aim)), on_grid(std::sin(aim))};
    // Below: v is clockwise of u ⟺ cross(v, u) = v.x·u.y − v.y·u.x > 0.
    // Above: v is counter-clockwise of u ⟺ cross(u, v) = u.x·v.y − u.y·v.x > 0, i.e.
    //        v.y·u.x − v.x·u.y > 0. Both with v·u > 0 (same half-turn).
    const bool side_ok =
        bound == AngleBound::Below ? cross_positive(v.x, v.y, c, s) : cross_positive(-v.x, -v.y, c, s);
    if (side_ok && dot_positive(v, c, s)) return v;
  }
  throw InternalError("could not certify a rational direction for angle " +
                      std::to_string(angle_deg.get_d()) + " deg");
}

}  // namespace revisit::geometry
