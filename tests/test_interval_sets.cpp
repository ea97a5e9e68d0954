// The interval module's sets against the raw sensor model (eq. 3, long double): the paver, the
// visibility area, point and polygon landmark slices, A2D and uncertain landmarks (the arithmetic
// and the bearing ranges are in test_interval).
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

const long double kPiL = 3.141592653589793238462643383279502884L;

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
