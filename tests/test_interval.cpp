// Tests of the interval module: outward rounding against MPFR at 256 bits, bearing tests on
// the boxes that break interval atan2 (origin inside, ±180° cut), the paver, and the box
// tests of eq. 3 / eq. 8 against the raw sensor model evaluated in long double.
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

// ---- the raw sensor model (eq. 3) in long double, for the sampled checks ------------------

bool detects(const Sensor& s, long double px, long double py, long double theta_deg, long double zx,
             long double zy) {
  const long double dx = zx - px, dy = zy - py;
  const long double r = std::sqrt(dx * dx + dy * dy);
  if (r < s.range_min_m || r > s.range_max_m) return false;
  if (s.half_aperture_deg >= 180) return true;
  long double d = std::atan2(dy, dx) * 180 / kPiL - theta_deg;
  d = std::fmod(d, 360.0L);
  if (d > 180) d -= 360;
  if (d < -180) d += 360;
  return std::fabs(d) <= s.half_aperture_deg;
}

// The 50 headings sampled over a cell, ends included.
std::vector<long double> cell_headings(const HeadingCell& c) {
  std::vector<long double> h;
  for (int k = 0; k < 50; ++k) {
    h.push_back(k == 49 ? c.theta_b_deg
                        : c.theta_a_deg + (static_cast<long double>(c.theta_b_deg) - c.theta_a_deg) * k / 49);
  }
  return h;
}

const Box* find_box(const std::vector<Box>& boxes, double x, double y) {
  for (const Box& b : boxes) {
    if (b.xmin <= x && x <= b.xmax && b.ymin <= y && y <= b.ymax) return &b;
  }
  return nullptr;
}

const long double kDeg = kPiL / 180;

// ---- paver and visibility area (paper Fig. 2) -------------------------------------------

TEST(Paver, RejectsBadInputAndPavesAHalfPlaneExactly) {
  const BoxTest left = [](const Box& b) {
    // the toy set is the open half-plane x < 0.25 of the unit square
    return b.xmax < 0.25 ? Certainty::Inside : b.xmin >= 0.25 ? Certainty::Outside : Certainty::Unknown;
  };
  EXPECT_THROW(pave({0, 1, 0, 1}, 0, left), revisit::Error);
  EXPECT_THROW(pave({1, 0, 0, 1}, 0.1, left), revisit::Error);
  const Paving p = pave({0, 1, 0, 1}, 0.01, left);
  EXPECT_EQ(p.outside_area_m2, 0.75);  // 0.25 is a dyadic cut: exact
  EXPECT_LE(p.unknown_area_m2, 0.01);  // the column of boxes ending at x = 0.25
  EXPECT_EQ(p.inside_area_m2 + p.unknown_area_m2, 0.25);
}

TEST(Visibility, PaperFig2AreaBracketAndShrinkingBoundary) {
  const Sensor s{4, 20, 20};
  const BoxTest v = visibility(s, Pose{0, 0, 0});
  const long double exact = (20.0L * 20 - 4 * 4) * 20 * kDeg;  // 134.0413
  const Box domain{-2, 22, -8, 8};
  double previous_unknown = 0;
  for (double eps : {0.4, 0.2, 0.1, 0.05}) {
    const Paving p = pave(domain, eps, v);
    std::printf(
        "[ visibility ] eps %.3f: inside %.4f  unknown %.4f  inside+unknown %.4f  "
        "(exact %.4Lf, %zu boxes)\n",
        eps, p.inside_area_m2, p.unknown_area_m2, p.inside_area_m2 + p.unknown_area_m2, exact,
        p.inside.size() + p.outside.size() + p.unknown.size());
    EXPECT_LE(p.inside_area_m2, exact);
    EXPECT_GE(p.inside_area_m2 + p.unknown_area_m2, exact);
    EXPECT_NEAR(p.inside_area_m2 + p.outside_area_m2 + p.unknown_area_m2, domain.area(), 1e-9);
    if (previous_unknown > 0) {
      const double ratio = p.unknown_area_m2 / previous_unknown;
      EXPECT_GT(ratio, 0.35) << "eps " << eps;
      EXPECT_LT(ratio, 0.65) << "eps " << eps;
    }
    previous_unknown = p.unknown_area_m2;
    if (eps == 0.1) {
      EXPECT_LT(p.unknown_area_m2, 10.0);
      // Corners and centres of the decided boxes obey eq. 3 evaluated in long double.
      for (const Box& b : p.inside) {
        for (double x : {b.xmin, b.xmax}) {
          for (double y : {b.ymin, b.ymax}) ASSERT_TRUE(detects(s, 0, 0, 0, x, y));
        }
      }
      for (const Box& b : p.outside) {
        ASSERT_FALSE(detects(s, 0, 0, 0, (b.xmin + b.xmax) / 2, (b.ymin + b.ymax) / 2));
      }
    }
  }
}

TEST(Visibility, RotatedPoseAndApertureOver180) {
  // Half aperture 135° (aperture 270°, a reflex sector), pose (3, −1, 87.5°).
  const Sensor s{4, 20, 135};
  const Pose pose{3, -1, 87.5};
  const Paving p = pave({-19, 25, -23, 21}, 0.2, visibility(s, pose));
  const long double exact = (20.0L * 20 - 16) / 2 * 270 * kDeg;
  std::printf("[ visibility 270 ] inside %.3f unknown %.3f exact %.3Lf\n", p.inside_area_m2,
              p.unknown_area_m2, exact);
  EXPECT_LE(p.inside_area_m2, exact);
  EXPECT_GE(p.inside_area_m2 + p.unknown_area_m2, exact);
  EXPECT_LT(p.unknown_area_m2, 0.1 * exact);
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> ux(-19, 25), uy(-23, 21);
  int in = 0, out = 0;
  for (int i = 0; i < 20000; ++i) {
    const double x = ux(rng), y = uy(rng);
    if (find_box(p.inside, x, y)) {
      ++in;
      ASSERT_TRUE(detects(s, pose.x_m, pose.y_m, pose.theta_deg, x, y)) << x << ", " << y;
    } else if (find_box(p.outside, x, y)) {
      ++out;
      ASSERT_FALSE(detects(s, pose.x_m, pose.y_m, pose.theta_deg, x, y)) << x << ", " << y;
    }
  }
  EXPECT_GT(in, 5000);
  EXPECT_GT(out, 5000);
}

// ---- point landmark slices -------------------------------------------------------------------

struct SliceCase {
  Sensor sensor;
  HeadingCell cell;
};

// Paves the ∀ and ∃ slices of a point landmark and checks 20,000 random positions against
// eq. 3 at 50 headings. Returns {∀ paving, ∃ paving}.
std::pair<Paving, Paving> check_point_slices(const SliceCase& c, const Vec2& b, double eps) {
  const Box domain{b.x - 21, b.x + 21, b.y - 21, b.y + 21};
  const Paving all = pave(domain, eps, point_slice(c.sensor, b, c.cell, Quantifier::ForAll));
  const Paving some = pave(domain, eps, point_slice(c.sensor, b, c.cell, Quantifier::Exists));
  const std::vector<long double> headings = cell_headings(c.cell);
  std::mt19937_64 rng(31337);
  std::uniform_real_distribution<double> ux(domain.xmin, domain.xmax), uy(domain.ymin, domain.ymax);
  int n_all_in = 0, n_some_out = 0, n_all_out = 0, n_some_in = 0;
  for (int i = 0; i < 20000; ++i) {
    const double x = ux(rng), y = uy(rng);
    int seen = 0;
    for (long double th : headings) seen += detects(c.sensor, x, y, th, b.x, b.y);
    if (find_box(all.inside, x, y)) {
      ++n_all_in;
      EXPECT_EQ(seen, 50) << "∀-Inside position (" << x << ", " << y << ")";
    }
    if (find_box(all.outside, x, y)) {  // ends of the cell suffice to refute "every heading"
      ++n_all_out;
      EXPECT_LT(seen, 50) << "∀-Outside position (" << x << ", " << y << ")";
    }
    if (find_box(some.inside, x, y)) {  // sampled headings are 2.5/49° apart ≪ 2θ3
      ++n_some_in;
      EXPECT_GT(seen, 0) << "∃-Inside position (" << x << ", " << y << ")";
    }
    if (find_box(some.outside, x, y)) {
      ++n_some_out;
      EXPECT_EQ(seen, 0) << "∃-Outside position (" << x << ", " << y << ")";
    }
    if (::testing::Test::HasFailure()) break;
  }
  std::printf(
      "[ point slice ] θ3 %g cell [%g, %g]: ∀ inside %.3f unknown %.3f | ∃ inside %.3f "
      "unknown %.3f | samples ∀in %d ∀out %d ∃in %d ∃out %d\n",
      c.sensor.half_aperture_deg, c.cell.theta_a_deg, c.cell.theta_b_deg, all.inside_area_m2,
      all.unknown_area_m2, some.inside_area_m2, some.unknown_area_m2, n_all_in, n_all_out, n_some_in,
      n_some_out);
  return {all, some};
}

// Area of the annular sector of the given aperture (degrees), m².
long double sector_area(const Sensor& s, long double aperture_deg) {
  return (static_cast<long double>(s.range_max_m) * s.range_max_m -
          static_cast<long double>(s.range_min_m) * s.range_min_m) /
         2 * aperture_deg * kDeg;
}

TEST(PointSlice, RandomPositionsAgreeWithEq3AtFiftyHeadings) {
  const SliceCase c{{4, 20, 20}, {80, 82.5}};
  const auto [all, some] = check_point_slices(c, {3.5, -2.25}, 0.2);
  EXPECT_LE(all.inside_area_m2, sector_area(c.sensor, 40 - 2.5));
  EXPECT_GE(all.inside_area_m2 + all.unknown_area_m2, sector_area(c.sensor, 40 - 2.5));
  EXPECT_LE(some.inside_area_m2, sector_area(c.sensor, 40 + 2.5));
  EXPECT_GE(some.inside_area_m2 + some.unknown_area_m2, sector_area(c.sensor, 40 + 2.5));
  EXPECT_GT(all.inside_area_m2, 0.8 * sector_area(c.sensor, 40 - 2.5));
}

TEST(PointSlice, CellAcrossTheCutAndEmptyForAll) {
  // A cell [177.5°, 180°] puts the ∃ bearings across ±180° as seen from the landmark.
  const SliceCase across{{4, 20, 20}, {177.5, 180}};
  check_point_slices(across, {0, 0}, 0.25);
  // θb − θa = 2.5° > 2θ3 = 2°: no heading-independent detection at all.
  const Sensor narrow{4, 20, 1};
  const Paving none =
      pave({-21, 21, -21, 21}, 0.25, point_slice(narrow, {0, 0}, {0, 2.5}, Quantifier::ForAll));
  EXPECT_TRUE(none.inside.empty());
  EXPECT_TRUE(none.unknown.empty());
  EXPECT_EQ(none.outside.size(), 1u);
}

TEST(PointSlice, FullRingIsTheAnnulusWhateverTheCell) {
  const SliceCase ring{{4, 20, 180}, {10, 12.5}};
  const auto [all, some] = check_point_slices(ring, {1, 2}, 0.25);
  const long double annulus = kPiL * (400 - 16);
  for (const Paving* p : {&all, &some}) {
    EXPECT_LE(p->inside_area_m2, annulus);
    EXPECT_GE(p->inside_area_m2 + p->unknown_area_m2, annulus);
  }
  // A2D of a point landmark is the same annulus; the centre (the landmark) is a hole.
  Landmark b;
  b.shape = {{1, 2}};
  const Paving a = pave({-20, 22, -19, 23}, 0.25, a2d(ring.sensor, b));
  EXPECT_LE(a.inside_area_m2, annulus);
  EXPECT_GE(a.inside_area_m2 + a.unknown_area_m2, annulus);
  EXPECT_NE(find_box(a.outside, 1, 2), nullptr);
}

TEST(PointSlice, ApertureOver180) {
  const SliceCase wide{{4, 20, 110}, {30, 32.5}};
  const auto [all, some] = check_point_slices(wide, {0, 0}, 0.25);
  EXPECT_LE(all.inside_area_m2, sector_area(wide.sensor, 220 - 2.5));
  EXPECT_GE(all.inside_area_m2 + all.unknown_area_m2, sector_area(wide.sensor, 220 - 2.5));
  EXPECT_LE(some.inside_area_m2, sector_area(wide.sensor, 220 + 2.5));
  EXPECT_GE(some.inside_area_m2 + some.unknown_area_m2, sector_area(wide.sensor, 220 + 2.5));
}

// ---- polygon landmarks ------------------------------------------------------------------------

std::vector<Vec2> star() {
  std::vector<Vec2> p;
  for (int k = 0; k < 10; ++k) {
    const double r = k % 2 == 0 ? 3.0 : 1.25;
    const double a = k * 36.0 * static_cast<double>(kDeg);
    p.push_back({10 + r * std::cos(a), 5 + r * std::sin(a)});
  }
  return p;
}

std::vector<Vec2> c_shape() {
  return {{0, 0}, {6, 0}, {6, 1.5}, {1.5, 1.5}, {1.5, 4.5}, {6, 4.5}, {6, 6}, {0, 6}};
}

// Long double point-in-polygon (crossing number), for building samples only.
bool inside_polygon(const std::vector<Vec2>& poly, long double x, long double y) {
  bool in = false;
  for (std::size_t i = 0, j = poly.size() - 1; i < poly.size(); j = i++) {
    const Vec2 &a = poly[i], &b = poly[j];
    if ((a.y > y) != (b.y > y) &&
        x < (static_cast<long double>(b.x) - a.x) * (y - a.y) / (static_cast<long double>(b.y) - a.y) + a.x) {
      in = !in;
    }
  }
  return in;
}

// Dense samples of B: vertices, boundary points every h, interior grid points every h.
std::vector<Vec2> sample_polygon(const std::vector<Vec2>& poly, double h) {
  std::vector<Vec2> s(poly);
  for (std::size_t i = 0; i < poly.size(); ++i) {
    const Vec2 &a = poly[i], &b = poly[(i + 1) % poly.size()];
    const int n = static_cast<int>(std::hypot(b.x - a.x, b.y - a.y) / h) + 1;
    for (int k = 1; k < n; ++k) {
      s.push_back({a.x + (b.x - a.x) * k / n, a.y + (b.y - a.y) * k / n});
    }
  }
  double x0 = poly[0].x, x1 = x0, y0 = poly[0].y, y1 = y0;
  for (const Vec2& v : poly) {
    x0 = std::min(x0, v.x), x1 = std::max(x1, v.x), y0 = std::min(y0, v.y), y1 = std::max(y1, v.y);
  }
  for (double x = x0 + h / 2; x < x1; x += h) {
    for (double y = y0 + h / 2; y < y1; y += h) {
      if (inside_polygon(poly, x, y)) s.push_back({x, y});
    }
  }
  return s;
}

// Headings (of the 50) at which position (x, y) sees sample z; ORed as a bit count.
int headings_seen(const Sensor& s, const std::vector<long double>& headings, double x, double y,
                  const Vec2& z) {
  const long double dx = z.x - static_cast<long double>(x), dy = z.y - static_cast<long double>(y);
  const long double r2 = dx * dx + dy * dy;
  const long double lo = s.range_min_m, hi = s.range_max_m;
  if (r2 < lo * lo * (1 - 1e-12L) || r2 > hi * hi * (1 + 1e-12L)) return 0;  // cheap reject
  if (s.half_aperture_deg >= 180) {
    return r2 >= lo * lo && r2 <= hi * hi ? static_cast<int>(headings.size()) : 0;
  }
  const long double r = std::sqrt(r2);
  if (r < lo || r > hi) return 0;
  // eq. 3 at each heading, with the bearing (the costly atan2) computed once
  const long double bearing = std::atan2(dy, dx) * 180 / kPiL;
  int n = 0;
  for (long double th : headings) {
    long double d = std::fmod(bearing - th, 360.0L);
    if (d > 180) d -= 360;
    if (d < -180) d += 360;
    n += std::fabs(d) <= s.half_aperture_deg;
  }
  return n;
}

// Paves both polygon slices and checks random positions against dense samples of B
// (one-sided where stated). Returns {∀ paving, ∃ paving}.
std::pair<Paving, Paving> check_polygon_slices(const Sensor& sensor, const HeadingCell& cell,
                                               const std::vector<Vec2>& poly, double eps, int positions) {
  double x0 = poly[0].x, x1 = x0, y0 = poly[0].y, y1 = y0;
  for (const Vec2& v : poly) {
    x0 = std::min(x0, v.x), x1 = std::max(x1, v.x), y0 = std::min(y0, v.y), y1 = std::max(y1, v.y);
  }
  const Box domain{std::floor(x0) - 21, std::ceil(x1) + 21, std::floor(y0) - 21, std::ceil(y1) + 21};
  const Paving all = pave(domain, eps, polygon_slice(sensor, poly, cell, Quantifier::ForAll));
  const Paving some = pave(domain, eps, polygon_slice(sensor, poly, cell, Quantifier::Exists));
  // Inside proofs use a vertex or a landmark sub-box with sides ≥ eps/8 (it was bisected
  // down to the size of a position box, which is > eps/2): a grid of step eps/10 puts a
  // sample in each such sub-box.
  const std::vector<Vec2> samples = sample_polygon(poly, eps / 10);
  const std::vector<long double> headings = cell_headings(cell);
  std::mt19937_64 rng(4242);
  std::uniform_real_distribution<double> ux(domain.xmin, domain.xmax), uy(domain.ymin, domain.ymax);
  int n[4] = {0, 0, 0, 0};
  for (int i = 0; i < positions && !::testing::Test::HasFailure(); ++i) {
    const double x = ux(rng), y = uy(rng);
    const bool all_in = find_box(all.inside, x, y), all_out = find_box(all.outside, x, y);
    const bool some_in = find_box(some.inside, x, y), some_out = find_box(some.outside, x, y);
    EXPECT_FALSE(all_in && some_out) << "P_in ⊄ P_out at (" << x << ", " << y << ")";
    if (!all_in && !all_out && !some_in && !some_out) continue;
    bool seen_at_all = false, seen_at_some = false;
    for (const Vec2& z : samples) {
      const int k = headings_seen(sensor, headings, x, y, z);
      seen_at_all = seen_at_all || k == 50;
      seen_at_some = seen_at_some || k > 0;
      if (seen_at_all && !all_out && !some_out) break;  // nothing left to learn
    }
    if (all_in) {
      ++n[0];
      EXPECT_TRUE(seen_at_all) << "∀-Inside (" << x << ", " << y << ")";
    }
    if (all_out) {
      ++n[1];
      EXPECT_FALSE(seen_at_all) << "∀-Outside (" << x << ", " << y << ")";
    }
    if (some_in) {
      ++n[2];
      EXPECT_TRUE(seen_at_some) << "∃-Inside (" << x << ", " << y << ")";
    }
    if (some_out) {
      ++n[3];
      EXPECT_FALSE(seen_at_some) << "∃-Outside (" << x << ", " << y << ")";
    }
  }
  std::printf(
      "[ polygon slice ] %zu vertices eps %g: ∀ inside %.3f unknown %.3f | ∃ inside "
      "%.3f unknown %.3f | %zu samples; positions ∀in %d ∀out %d ∃in %d ∃out %d\n",
      poly.size(), eps, all.inside_area_m2, all.unknown_area_m2, some.inside_area_m2, some.unknown_area_m2,
      samples.size(), n[0], n[1], n[2], n[3]);
  EXPECT_GT(n[0], positions / 50);
  EXPECT_GT(n[1], positions / 5);
  EXPECT_GT(n[2], positions / 50);
  EXPECT_GT(n[3], positions / 5);
  return {all, some};
}

TEST(PolygonSlice, StarAgreesWithSampledEq3) {
  check_polygon_slices({4, 20, 20}, {80, 82.5}, star(), 0.4, 1500);
}

TEST(PolygonSlice, CShapeAgreesWithSampledEq3) {
  const auto [all, some] = check_polygon_slices({4, 20, 20}, {-50, -47.5}, c_shape(), 0.4, 1500);
  // Point-landmark slices of a vertex are inside the polygon slices (B ∋ vertex).
  const Paving v =
      pave({-25, 31, -25, 31}, 0.4, point_slice({4, 20, 20}, {0, 0}, {-50, -47.5}, Quantifier::Exists));
  EXPECT_LE(v.inside_area_m2, some.inside_area_m2 + some.unknown_area_m2);
}

TEST(PolygonSlice, PavingIsDeterministic) {
  const BoxTest t = polygon_slice({4, 20, 20}, star(), {80, 82.5}, Quantifier::Exists);
  const Paving a = pave({-12, 34, -17, 27}, 0.5, t);
  const Paving b = pave({-12, 34, -17, 27}, 0.5, t);
  EXPECT_EQ(a.inside, b.inside);
  EXPECT_EQ(a.outside, b.outside);
  EXPECT_EQ(a.unknown, b.unknown);
  EXPECT_EQ(a.inside_area_m2, b.inside_area_m2);
  EXPECT_EQ(a.tests, b.tests);
  EXPECT_FALSE(a.inside.empty());
}

TEST(PolygonSlice, FullRingAndApertureOver180) {
  check_polygon_slices({4, 20, 180}, {0, 2.5}, c_shape(), 0.5, 1500);
  check_polygon_slices({4, 20, 120}, {0, 2.5}, star(), 0.5, 1500);
}

TEST(PolygonContains, CShapeAreaBracketAndSamples) {
  const std::vector<Vec2> c = c_shape();
  const Paving p = pave({-1, 7, -1, 7}, 0.01, [&c](const Box& q) { return polygon_contains(c, q); });
  EXPECT_LE(p.inside_area_m2, 22.5);
  EXPECT_GE(p.inside_area_m2 + p.unknown_area_m2, 22.5);
  EXPECT_LT(p.unknown_area_m2, 1.0);
  for (const Box& b : p.inside) {
    ASSERT_TRUE(inside_polygon(c, (b.xmin + b.xmax) / 2, (b.ymin + b.ymax) / 2));
  }
  for (const Box& b : p.outside) {
    ASSERT_FALSE(inside_polygon(c, (b.xmin + b.xmax) / 2, (b.ymin + b.ymax) / 2));
  }
  // The notch of the C is outside, its arms inside; a box across an edge is undecided.
  EXPECT_EQ(polygon_contains(c, {3, 5, 2, 4}), Certainty::Outside);
  EXPECT_EQ(polygon_contains(c, {0.5, 1, 2, 4}), Certainty::Inside);
  EXPECT_EQ(polygon_contains(c, {5, 7, 0.5, 1}), Certainty::Unknown);
}

// ---- A2D and uncertain landmarks --------------------------------------------------------------

TEST(A2d, PolygonRingKeepsItsHole) {
  const Sensor s{4, 20, 20};  // the aperture is irrelevant to A2D
  Landmark tri;
  tri.id = "tri";
  tri.shape = {{0, 0}, {2, 0}, {1, 1.5}};  // far points < Rmin from its centre: a hole
  const Paving p = pave({-21, 23, -21, 22.5}, 0.25, a2d(s, tri));
  EXPECT_NE(find_box(p.outside, 1, 0.5), nullptr);
  const std::vector<Vec2> samples = sample_polygon(tri.shape, 0.025);
  std::mt19937_64 rng(8);
  std::uniform_real_distribution<double> ux(-21, 23), uy(-21, 22.5);
  int in = 0, out = 0;
  for (int i = 0; i < 3000; ++i) {
    const double x = ux(rng), y = uy(rng);
    const bool is_in = find_box(p.inside, x, y), is_out = find_box(p.outside, x, y);
    if (!is_in && !is_out) continue;
    bool seen = false;
    for (const Vec2& z : samples) {
      const long double r = std::hypot(static_cast<long double>(z.x) - x, static_cast<long double>(z.y) - y);
      seen = seen || (r >= 4 && r <= 20);
    }
    if (is_in) {
      ++in;
      ASSERT_TRUE(seen) << x << ", " << y;
    }
    if (is_out) {
      ++out;
      ASSERT_FALSE(seen) << x << ", " << y;
    }
  }
  EXPECT_GT(in, 1000);
  EXPECT_GT(out, 300);
}

TEST(UncertainLandmark, DiskOfPositionsAgreesWithSampledEq3) {
  const Sensor s{4, 20, 20};
  const HeadingCell cell{80, 82.5};
  const Vec2 b{3.5, -2.25};
  const double e = 1.0;
  const Box domain{-18.5, 25.5, -24.25, 19.75};
  const Paving in = pave(domain, 0.25, uncertain_point_slice(s, b, e, cell, Quantifier::ForAll));
  const Paving out = pave(domain, 0.25, uncertain_point_slice(s, b, e, cell, Quantifier::Exists));
  const Paving exact_in = pave(domain, 0.25, point_slice(s, b, cell, Quantifier::ForAll));
  // Samples of the disk: centre, 64 boundary points (pulled in by 1e-9 m so they are
  // certainly in it), and a polar grid.
  std::vector<Vec2> disk{b};
  for (int k = 0; k < 64; ++k) {
    for (double r : {0.25, 0.5, 0.75, 1.0 - 1e-9}) {
      const double a = static_cast<double>(k * 2 * kPiL / 64);
      disk.push_back({b.x + r * std::cos(a), b.y + r * std::sin(a)});
    }
  }
  const std::vector<long double> headings = cell_headings(cell);
  std::mt19937_64 rng(77);
  std::uniform_real_distribution<double> ux(domain.xmin, domain.xmax), uy(domain.ymin, domain.ymax);
  int n_in = 0, n_out = 0;
  for (int i = 0; i < 5000; ++i) {
    const double x = ux(rng), y = uy(rng);
    if (find_box(in.inside, x, y)) {
      ++n_in;
      for (const Vec2& z : disk) ASSERT_EQ(headings_seen(s, headings, x, y, z), 50) << x << ", " << y;
    }
    if (find_box(out.outside, x, y)) {
      ++n_out;
      for (const Vec2& z : disk) ASSERT_EQ(headings_seen(s, headings, x, y, z), 0) << x << ", " << y;
    }
  }
  std::printf(
      "[ uncertain point ] e %.2f: P_in inside %.3f (exact point %.3f) | P_out inside "
      "%.3f unknown %.3f | positions in %d out %d\n",
      e, in.inside_area_m2, exact_in.inside_area_m2, out.inside_area_m2, out.unknown_area_m2, n_in, n_out);
  EXPECT_GT(n_in, 50);
  EXPECT_GT(n_out, 2000);
  EXPECT_LT(in.inside_area_m2, exact_in.inside_area_m2);   // the error can only cost
  EXPECT_GT(out.inside_area_m2, exact_in.inside_area_m2);  // … or add
  // Map-landmark dispatch: a polygon with a position error is refused, with a message.
  Landmark poly;
  poly.id = "p";
  poly.shape = c_shape();
  poly.position_error_m = 0.5;
  EXPECT_THROW(slice(s, poly, cell, Quantifier::Exists), revisit::Error);
}

}  // namespace
