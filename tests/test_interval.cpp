// Tests of the interval module's arithmetic: outward rounding against MPFR at 256 bits, and
// bearing tests on the boxes that break interval atan2 (origin inside, ±180° cut); the sets
// against the raw sensor model are in test_interval_sets.
#include <gtest/gtest.h>
#include <mpfr.h>

#include <cfenv>
#include <cmath>
#include <cstdio>
#include <random>
#include <vector>

#include "revisit/core/error.h"
#include "revisit/interval/box_tests.h"
#include "revisit/interval/interval.h"
#include "revisit/interval/paver.h"

namespace {

using revisit::Certainty;
using revisit::Landmark;
using revisit::Sensor;
using revisit::Vec2;
using namespace revisit::interval;

constexpr mpfr_prec_t kRefPrec = 256;
const long double kPiL = 3.141592653589793238462643383279502884L;

// A 256-bit MPFR number with RAII.
class Ref {
 public:
  Ref() { mpfr_init2(v_, kRefPrec); }
  explicit Ref(double d) : Ref() { mpfr_set_d(v_, d, MPFR_RNDN); }
  ~Ref() { mpfr_clear(v_); }
  Ref(const Ref&) = delete;
  Ref& operator=(const Ref&) = delete;
  mpfr_ptr get() { return v_; }
  mpfr_srcptr get() const { return v_; }

 private:
  mpfr_t v_;
};

// Is the 256-bit value v inside the double interval [lo, hi]? (Exact comparisons.)
bool contains(const Interval& x, const Ref& v) {
  return mpfr_cmp_d(v.get(), x.lower()) >= 0 && mpfr_cmp_d(v.get(), x.upper()) <= 0;
}

// Same, for a reference that is itself off by up to 1e-70 (a 256-bit evaluation at a
// rounded argument): at exact values such as cos 600° = −0.5 the enclosure is the exact
// point, and the reference may sit 1e-77 beside it.
bool contains_near(const Interval& x, const Ref& v) {
  Ref lo, hi;
  mpfr_set_d(hi.get(), 1e-70, MPFR_RNDN);
  mpfr_sub(lo.get(), v.get(), hi.get(), MPFR_RNDN);
  mpfr_add(hi.get(), v.get(), hi.get(), MPFR_RNDN);
  return mpfr_cmp_d(hi.get(), x.lower()) >= 0 && mpfr_cmp_d(lo.get(), x.upper()) <= 0;
}

// ---- outward rounding of + − × ÷ √ -------------------------------------------------------

TEST(IntervalArithmetic, RoundingIsReallyOutward) {
  // 0.1 + 0.2 is inexact in doubles: a real outward rounding gives a non-degenerate interval.
  const Interval s = Interval(0.1) + Interval(0.2);
  EXPECT_LT(s.lower(), s.upper());
  const Interval q = Interval(1.0) / Interval(3.0);
  EXPECT_EQ(std::nextafter(q.lower(), 2.0), q.upper());
  EXPECT_EQ(q.lower(), 0.33333333333333331);
  // Exact operations stay exact (no gratuitous ulp).
  const Interval e = Interval(0.25) + Interval(0.5) * Interval(3.0);
  EXPECT_EQ(e.lower(), 1.75);
  EXPECT_EQ(e.upper(), 1.75);
  EXPECT_EQ(boost::numeric::sqrt(Interval(2.25)).lower(), 1.5);
  EXPECT_EQ(boost::numeric::sqrt(Interval(2.25)).upper(), 1.5);
  // The policy never switches the FPU mode.
  EXPECT_EQ(std::fegetround(), FE_TONEAREST);
}

TEST(IntervalArithmetic, ContainsMpfr256AtRandomOperands) {
  std::mt19937_64 rng(12345);
  std::uniform_real_distribution<double> mant(-1.0, 1.0);
  std::uniform_int_distribution<int> expo(-30, 30);
  auto draw = [&] { return std::ldexp(mant(rng), expo(rng)); };
  for (int i = 0; i < 10000; ++i) {
    const double a = draw(), b = draw();
    const Interval ia(a), ib(b);
    Ref ra(a), rb(b), r;
    // The reference: the exact result rounded down / up to 256 bits, then to double in the
    // same direction, is the tightest safe double bound; the interval must equal it.
    auto check = [&](const Interval& got, int (*op)(mpfr_ptr, mpfr_srcptr, mpfr_srcptr, mpfr_rnd_t),
                     const char* name) {
      op(r.get(), ra.get(), rb.get(), MPFR_RNDD);
      EXPECT_EQ(got.lower(), mpfr_get_d(r.get(), MPFR_RNDD)) << a << name << b;
      op(r.get(), ra.get(), rb.get(), MPFR_RNDU);
      EXPECT_EQ(got.upper(), mpfr_get_d(r.get(), MPFR_RNDU)) << a << name << b;
    };
    check(ia + ib, mpfr_add, " + ");
    check(ia - ib, mpfr_sub, " - ");
    check(ia * ib, mpfr_mul, " * ");
    if (b != 0) check(ia / ib, mpfr_div, " / ");
    if (HasFailure()) return;
    mpfr_sqr(r.get(), ra.get(), MPFR_RNDN);
    ASSERT_TRUE(contains(boost::numeric::square(ia), r)) << a << "^2";
    const double m = std::fabs(a);
    mpfr_sqrt(r.get(), Ref(m).get(), MPFR_RNDN);
    const Interval sq = boost::numeric::sqrt(Interval(m));
    ASSERT_TRUE(contains(sq, r)) << "sqrt " << m;
    mpfr_sqrt(r.get(), Ref(m).get(), MPFR_RNDD);
    ASSERT_EQ(sq.lower(), mpfr_get_d(r.get(), MPFR_RNDD)) << "sqrt " << m;
    mpfr_sqrt(r.get(), Ref(m).get(), MPFR_RNDU);
    ASSERT_EQ(sq.upper(), mpfr_get_d(r.get(), MPFR_RNDU)) << "sqrt " << m;
  }
}

// ---- sin / cos / unit vectors ----------------------------------------------------------------

// 256-bit extremum check: every t = kπ/2 inside [a, b] must have f(t) inside the enclosure.
void check_quadrant_points(const Interval& x, const Interval& fx, bool is_sin) {
  Ref half_pi, t, v, a(x.lower()), b(x.upper());
  mpfr_const_pi(half_pi.get(), MPFR_RNDN);
  mpfr_div_2ui(half_pi.get(), half_pi.get(), 1, MPFR_RNDN);
  mpfr_div(t.get(), a.get(), half_pi.get(), MPFR_RNDN);
  mpfr_ceil(t.get(), t.get());
  const long k0 = mpfr_get_si(t.get(), MPFR_RNDN);
  for (long k = k0; k < k0 + 8; ++k) {
    mpfr_mul_si(t.get(), half_pi.get(), k, MPFR_RNDN);
    if (mpfr_cmp(t.get(), b.get()) > 0) break;
    if (mpfr_cmp(t.get(), a.get()) < 0) continue;
    if (is_sin) {
      mpfr_sin(v.get(), t.get(), MPFR_RNDN);
    } else {
      mpfr_cos(v.get(), t.get(), MPFR_RNDN);
    }
    ASSERT_TRUE(contains(fx, v)) << "extremum k=" << k << " in [" << x.lower() << ", " << x.upper() << "]";
  }
}

TEST(Trig, SinCosContainMpfr256AtRandomPointsAndIntervals) {
  std::mt19937_64 rng(2024);
  std::uniform_real_distribution<double> centre(-60.0, 60.0);
  std::uniform_real_distribution<double> big(-1e6, 1e6);
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  int tight_points = 0;
  for (int i = 0; i < 10000; ++i) {
    const double a = (i % 10 == 0) ? big(rng) : centre(rng);
    // widths from 0 (points) to ~8 rad, log-spread
    const double w = (i % 4 == 0) ? 0.0 : std::ldexp(unit(rng), -(i % 30)) * 8.0;
    const double b = a + w;  // rounded to nearest: any double ≥ a is a fine interval end
    const Interval x(a, b);
    const Interval s = sin_bounds(x), c = cos_bounds(x);
    for (int j = 0; j < 5; ++j) {
      const double t = j == 0 ? a : j == 1 ? b : a + (b - a) * unit(rng);
      if (t < a || t > b) continue;
      Ref rt(t), v;
      mpfr_sin(v.get(), rt.get(), MPFR_RNDN);
      ASSERT_TRUE(contains(s, v)) << "sin(" << t << ") in [" << a << ", " << b << "]";
      mpfr_cos(v.get(), rt.get(), MPFR_RNDN);
      ASSERT_TRUE(contains(c, v)) << "cos(" << t << ") in [" << a << ", " << b << "]";
    }
    check_quadrant_points(x, s, true);
    check_quadrant_points(x, c, false);
    if (w == 0) {
      // A point: the enclosure is the correctly rounded value's 1-ulp bracket.
      ASSERT_LE(s.upper(), std::nextafter(s.lower(), INFINITY));
      ASSERT_LE(c.upper(), std::nextafter(c.lower(), INFINITY));
      ++tight_points;
    }
  }
  EXPECT_GT(tight_points, 2000);
  // Wide intervals are the whole [−1, 1]; an interval across π/2 reaches exactly 1.
  EXPECT_EQ(sin_bounds(Interval(0.0, 7.0)).lower(), -1.0);
  EXPECT_EQ(sin_bounds(Interval(0.0, 7.0)).upper(), 1.0);
  EXPECT_EQ(sin_bounds(Interval(1.5, 1.6)).upper(), 1.0);
  EXPECT_LT(sin_bounds(Interval(1.5, 1.6)).lower(), 0.9975);
  EXPECT_EQ(cos_bounds(Interval(3.0, 3.2)).lower(), -1.0);
  EXPECT_GT(cos_bounds(Interval(0.1, 0.2)).lower(), 0.98);
  EXPECT_LT(cos_bounds(Interval(0.1, 0.2)).upper(), 0.9951);
  Ref pi;
  mpfr_const_pi(pi.get(), MPFR_RNDN);
  EXPECT_TRUE(contains(pi_bounds(), pi));
  EXPECT_LT(pi_bounds().lower(), pi_bounds().upper());
}

TEST(Trig, UnitVectorDegContainsMpfr256) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> ang(-720.0, 720.0);
  for (int i = 0; i < 10000; ++i) {
    // Every 10th angle is a multiple of 2.5° (the heading grid), including multiples of 90°.
    const double phi = (i % 10 == 0) ? 2.5 * std::round(ang(rng) / 2.5) : ang(rng);
    const IVec2 u = unit_vector_deg(phi);
    Ref t(phi), pi, v;
    mpfr_const_pi(pi.get(), MPFR_RNDN);
    mpfr_mul(t.get(), t.get(), pi.get(), MPFR_RNDN);
    mpfr_div_ui(t.get(), t.get(), 180, MPFR_RNDN);  // φ in radians, independent of cosu
    mpfr_cos(v.get(), t.get(), MPFR_RNDN);
    ASSERT_TRUE(contains_near(u.x, v)) << "cos " << phi;
    mpfr_sin(v.get(), t.get(), MPFR_RNDN);
    ASSERT_TRUE(contains_near(u.y, v)) << "sin " << phi;
    ASSERT_LE(u.x.upper(), std::nextafter(u.x.lower(), INFINITY));
  }
  EXPECT_EQ(unit_vector_deg(90).x.lower(), 0.0);  // exact zero: cosu reduces exactly
  EXPECT_EQ(unit_vector_deg(90).x.upper(), 0.0);
  EXPECT_EQ(unit_vector_deg(-180).y.upper(), 0.0);
}

// ---- bearing ranges -----------------------------------------------------------------------

// 256-bit reference: is the point z in { bearing ∈ [φ1, φ1 + width] } ∪ {0}? Returns +1 in,
// −1 out, 0 when within 1e-60° of a bounding ray (the reference cannot decide a point that
// is exactly on the boundary, e.g. a corner on the axis).
int ref_in_bearing(double zx, double zy, double phi1, double width) {
  if (zx == 0 && zy == 0) return width >= 0 ? 1 : -1;
  if (width < 0) return -1;
  if (width >= 360) return 1;
  Ref b, pi, d, y(zy), x(zx);
  mpfr_atan2(b.get(), y.get(), x.get(), MPFR_RNDN);
  mpfr_const_pi(pi.get(), MPFR_RNDN);
  mpfr_mul_ui(b.get(), b.get(), 180, MPFR_RNDN);
  mpfr_div(b.get(), b.get(), pi.get(), MPFR_RNDN);  // degrees, (−180, 180]
  mpfr_sub_d(d.get(), b.get(), phi1, MPFR_RNDN);
  mpfr_fmod_ui(d.get(), d.get(), 360, MPFR_RNDN);
  if (mpfr_sgn(d.get()) < 0) mpfr_add_ui(d.get(), d.get(), 360, MPFR_RNDN);  // [0, 360)
  const double dd = mpfr_get_d(d.get(), MPFR_RNDN);
  const double tol = 1e-60;
  if (std::fabs(dd - width) < tol || dd < tol || std::fabs(dd - 360) < tol) return 0;
  return dd <= width ? 1 : -1;
}

// Checks every claim of range.contains(box) against the 256-bit reference at the corners and
// random points of the box. Returns the claim.
Certainty check_bearing_claim(const BearingRange& range, double phi1, double width, const Box& box,
                              std::mt19937_64& rng) {
  const Certainty c = range.contains(box);
  if (c == Certainty::Unknown) return c;
  std::uniform_real_distribution<double> ux(box.xmin, box.xmax), uy(box.ymin, box.ymax);
  for (int k = 0; k < 36; ++k) {
    const double x = k < 4 ? (k & 1 ? box.xmax : box.xmin) : ux(rng);
    const double y = k < 4 ? (k & 2 ? box.ymax : box.ymin) : uy(rng);
    const int r = ref_in_bearing(x, y, phi1, width);
    if (c == Certainty::Inside) {
      EXPECT_NE(r, -1) << "Inside claim, point (" << x << ", " << y << ") outside [" << phi1 << ", +" << width
                       << "]";
    } else {
      EXPECT_NE(r, 1) << "Outside claim, point (" << x << ", " << y << ") inside [" << phi1 << ", +" << width
                      << "]";
    }
    if (::testing::Test::HasFailure()) return c;
  }
  return c;
}

TEST(Bearing, ClaimsHoldOnRandomBoxesIncludingOriginAndCut) {
  std::mt19937_64 rng(99);
  std::uniform_real_distribution<double> coord(-10.0, 10.0), size(0.0, 3.0), ang(-400, 400);
  const double widths[] = {0.0, 5.0, 40.0, 89.5, 90.0, 135.0, 180.0, 200.0, 270.0, 359.0, 360.0, 400.0, -1.0};
  int decided = 0, origin_boxes = 0, cut_boxes = 0;
  for (int i = 0; i < 10000; ++i) {
    const double phi1 = (i % 3 == 0) ? 2.5 * std::round(ang(rng) / 2.5) : ang(rng);
    const double width = widths[i % 13];
    const BearingRange range(phi1, 0.0, phi1, width);
    Box box;
    if (i % 5 == 0) {  // contains the origin
      box = {-size(rng), size(rng), -size(rng), size(rng)};
      ++origin_boxes;
    } else if (i % 5 == 1) {  // crosses the ±180° cut (the negative x axis)
      const double x = -std::fabs(coord(rng)) - 0.01;
      box = {x - size(rng), x, -size(rng) - 1e-3, size(rng)};
      ++cut_boxes;
    } else {
      const double x = coord(rng), y = coord(rng);
      box = {x, x + size(rng), y, y + size(rng)};
    }
    const Certainty c = check_bearing_claim(range, phi1, width, box, rng);
    if (HasFailure()) return;
    if (c != Certainty::Unknown) ++decided;
    if (i % 5 == 0 && width >= 0 && width < 360 && box.xmin < 0 && box.xmax > 0 && box.ymin < 0 &&
        box.ymax > 0) {
      // A box around the origin has points of every bearing: never Inside, never Outside.
      EXPECT_EQ(c, Certainty::Unknown) << "origin box, phi1 " << phi1 << " width " << width;
    }
  }
  EXPECT_GT(decided, 3000);  // the test must not be vacuous
  EXPECT_EQ(origin_boxes, 2000);
  EXPECT_EQ(cut_boxes, 2000);
}

TEST(Bearing, KnownAnswersAcrossTheCut) {
  // Bearings of the box [−10, −5] × [−1, 1]: (168.69°, 180°] ∪ [−180°, −168.69°).
  const Box cut{-10, -5, -1, 1};
  EXPECT_EQ(BearingRange::between(160, 200).contains(cut), Certainty::Inside);
  EXPECT_EQ(BearingRange::between(-200, -160).contains(cut), Certainty::Inside);
  EXPECT_EQ(BearingRange::between(520, 560).contains(cut), Certainty::Inside);
  EXPECT_EQ(BearingRange::between(-150, 150).contains(cut), Certainty::Outside);
  EXPECT_EQ(BearingRange::between(170, 190).contains(cut), Certainty::Unknown);
  EXPECT_EQ(BearingRange::between(0, 170).contains(cut), Certainty::Unknown);
  // Reflex range (300° wide) that excludes only bearings in (150°, 210°).
  EXPECT_EQ(BearingRange::between(210, 510).contains(cut), Certainty::Outside);
  EXPECT_EQ(BearingRange::between(190, 490).contains(cut), Certainty::Unknown);
  // A zero-width range is a ray, not a line: the opposite ray is Outside.
  EXPECT_EQ(BearingRange::between(0, 0).contains(Box{-3, -2, -1e-9, 1e-9}), Certainty::Outside);
  // Origin boxes.
  const Box origin{-1, 1, -1, 1};
  EXPECT_EQ(BearingRange::between(-20, 20).contains(origin), Certainty::Unknown);
  EXPECT_EQ(BearingRange::between(-180, 180).contains(origin), Certainty::Inside);
  EXPECT_EQ(BearingRange::between(10, 5).contains(origin), Certainty::Outside);
  EXPECT_TRUE(BearingRange::between(10, 5).is_empty());
  EXPECT_TRUE(BearingRange(87.5, -180.0, 87.5, 180.0).is_full());
}

}  // namespace
