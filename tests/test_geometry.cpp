// geometry: certified directions, sectors, rings, disks, hulls and pockets, erosion.
#include <CGAL/convex_hull_2.h>
#include <gtest/gtest.h>
#include <mpfr.h>

#include <array>
#include <cmath>
#include <optional>
#include <random>
#include <type_traits>

#include "disk_check.h"
#include "raw_sensor.h"
#include "revisit/geometry/clearance.h"
#include "revisit/geometry/directions.h"
#include "revisit/geometry/polygon_ops.h"
#include "revisit/geometry/shapes.h"
#include "revisit/geometry/sided_ops.h"

namespace revisit::geometry {
namespace {

constexpr double kPi = 3.14159265358979323846;

/// atan2(v) − angle·π/180 reduced to (−π, π], at 256 bits, rounded to a double.
double angle_error_rad(const RationalDirection& v, const mpq_class& angle_deg) {
  mpfr_t y, x, a, pi, t;
  for (mpfr_t* m : {&y, &x, &a, &pi, &t}) mpfr_init2(*m, 256);
  mpfr_set_q(y, v.y.get_mpq_t(), MPFR_RNDN);
  mpfr_set_q(x, v.x.get_mpq_t(), MPFR_RNDN);
  mpfr_atan2(a, y, x, MPFR_RNDN);
  mpfr_const_pi(pi, MPFR_RNDN);
  mpfr_mul_q(t, pi, angle_deg.get_mpq_t(), MPFR_RNDN);
  mpfr_div_ui(t, t, 180, MPFR_RNDN);
  mpfr_sub(a, a, t, MPFR_RNDN);
  mpfr_mul_ui(t, pi, 2, MPFR_RNDN);
  mpfr_remainder(a, a, t, MPFR_RNDN);  // into [−π, π]
  const double d = mpfr_get_d(a, MPFR_RNDN);
  for (mpfr_t* m : {&y, &x, &a, &pi, &t}) mpfr_clear(*m);
  return d;
}

TEST(CertifiedDirection, BracketsTheAngleAtRandomAnglesAndSpecialOnes) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> angle(-720, 720);
  std::vector<mpq_class> angles = {0, 90, 180, 270, 360, -90, 45, mpq_class(1, 3), mpq_class(-1, 7)};
  for (int i = 0; i < 1000; ++i) angles.emplace_back(angle(rng));
  const double slack = direction_slack_deg() * kPi / 180;
  for (const mpq_class& a : angles) {
    const double below = angle_error_rad(certified_direction(a, AngleBound::Below), a);
    const double above = angle_error_rad(certified_direction(a, AngleBound::Above), a);
    EXPECT_LT(below, 0) << a;
    EXPECT_GE(below, -slack) << a;
    EXPECT_GT(above, 0) << a;
    EXPECT_LE(above, slack) << a;
  }
}

struct SectorCase {
  double rmin, rmax, aperture_deg, start_deg;
};

class SectorTest : public ::testing::TestWithParam<SectorCase> {};

double perimeter(const SectorCase& c) {
  const double arcs = c.aperture_deg * kPi / 180 * (c.rmin + c.rmax);
  return arcs + (c.aperture_deg < 360 ? 2 * (c.rmax - c.rmin) : 0);
}

TEST_P(SectorTest, InnerInsideOuterAndAreasBracketTheTruth) {
  const SectorCase c = GetParam();
  const double exact = (c.rmax * c.rmax - c.rmin * c.rmin) * c.aperture_deg * kPi / 360;
  double previous_gap = 0;
  for (double tol : {0.1, 0.025, 0.00625}) {
    const auto s = annular_sector(c.rmin, c.rmax, mpq_class(c.start_deg),
                                  mpq_class(c.start_deg) + mpq_class(c.aperture_deg), tol);
    ASSERT_TRUE(is_subset(s.inner, s.outer));
    const double in = area_approx(s.inner), out = area_approx(s.outer);
    EXPECT_LE(in, exact);
    EXPECT_GE(out, exact);
    const double gap = out - in;
    EXPECT_LE(gap, 2 * tol * perimeter(c)) << "tol " << tol;
    if (previous_gap > 0) {
      EXPECT_LE(gap, previous_gap / 2) << "tol " << tol;  // about 1/4 expected
    }
    previous_gap = gap;
  }
}

TEST_P(SectorTest, RandomPointsAreClassifiedConsistentlyWithTheDefinition) {
  const SectorCase c = GetParam();
  const auto s = annular_sector(c.rmin, c.rmax, mpq_class(c.start_deg),
                                mpq_class(c.start_deg) + mpq_class(c.aperture_deg), 0.01);
  const Sensor sensor{c.rmin, c.rmax, c.aperture_deg / 2};
  const testing::Real axis = (c.start_deg + c.aperture_deg / 2) * testing::kPiL / 180;
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> coord(-1.1 * c.rmax, 1.1 * c.rmax);
  int inside = 0;
  for (int i = 0; i < 5000; ++i) {
    const Vec2 z{coord(rng), coord(rng)};
    const bool truth = testing::sees_point(sensor, {0, 0}, axis, {z.x, z.y});
    const Point p = exact_point(z);
    if (locate(s.inner, p) == Certainty::Inside) {
      EXPECT_TRUE(truth) << z.x << " " << z.y;
    }
    if (locate(s.outer, p) == Certainty::Outside) {
      EXPECT_FALSE(truth) << z.x << " " << z.y;
    }
    inside += truth;
  }
  EXPECT_GT(inside, 0);
}

INSTANTIATE_TEST_SUITE_P(Apertures, SectorTest,
                         ::testing::Values(SectorCase{2, 15, 10, -5}, SectorCase{4, 20, 40, 70},
                                           SectorCase{2, 15, 180, 200}, SectorCase{2, 15, 300, 10},
                                           SectorCase{2, 15, 360, 0}, SectorCase{0, 15, 40, 25},
                                           SectorCase{0, 15, 300, -100}, SectorCase{0, 10, 360, 0}));

// The side of a certified set is a type: what the comments promised is checked by the
// compiler. A plain set becomes inner or outer only explicitly, never implicitly, and one side
// never becomes the other; writers and forbidding operations take only their side.
static_assert(!std::is_convertible_v<PolygonSet, InnerSet>);
static_assert(!std::is_convertible_v<PolygonSet, OuterSet>);
static_assert(!std::is_constructible_v<OuterSet, InnerSet>);
static_assert(!std::is_constructible_v<InnerSet, OuterSet>);
static_assert(std::is_convertible_v<InnerSet, const PolygonSet&>, "reading a certified set is always fine");
static_assert(!std::is_invocable_v<
              decltype(static_cast<PlainPolygonSet (*)(const InnerSet&)>(&to_plain_inside)), OuterSet>);
static_assert(!std::is_invocable_v<
              decltype(static_cast<PlainPolygonSet (*)(const OuterSet&)>(&to_plain_around)), InnerSet>);
static_assert(
    std::is_same_v<decltype(intersection(std::declval<InnerSet>(), std::declval<InnerSet>())), InnerSet>);
static_assert(
    std::is_same_v<decltype(difference(std::declval<InnerSet>(), std::declval<OuterSet>())), InnerSet>);
static_assert(std::is_same_v<decltype(dilate_square(std::declval<OuterSet>(), 1.0)), OuterSet>);
static_assert(std::is_same_v<decltype(erode_square(std::declval<InnerSet>(), 1.0)), InnerSet>);

TEST(SidedSets, SideKeepingOperationsKeepInnerInsideOuter) {
  // Two certified pairs around two true sectors X, Y: inner ⊆ X ⊆ outer and the same for Y.
  const InOut<PolygonSet> x = annular_sector(2, 15, mpq_class(10), mpq_class(60), 0.01);
  const InOut<PolygonSet> y = annular_sector(2, 15, mpq_class(40), mpq_class(90), 0.01);
  // inner ∩ inner ⊆ outer ∩ outer; inner \ outer ⊆ outer \ inner; erosion ⊆ dilation.
  EXPECT_TRUE(is_subset(intersection(x.inner, y.inner), intersection(x.outer, y.outer)));
  EXPECT_TRUE(is_subset(difference(x.inner, y.outer), difference(x.outer.get(), y.inner.get())));
  EXPECT_TRUE(is_subset(erode_square(x.inner, 0.5), dilate_square(x.outer, 0.5)));
  EXPECT_TRUE(is_subset(erode_square(x.inner, 0.5), x.inner));
  EXPECT_TRUE(is_subset(x.outer, dilate_square(x.outer, 0.5)));
  // The overlap of the two sectors (bearings 40°–60°) is nonempty on both sides.
  EXPECT_FALSE(intersection(x.inner, y.inner)->is_empty());
  EXPECT_GT(area_approx(difference(x.inner, y.outer)), 0);
}

TEST(Sector, EmptyBearingIntervalGivesEmptySets) {
  const auto s = annular_sector(2, 15, 30, 30, 0.01);
  EXPECT_TRUE(s.inner->is_empty());
  EXPECT_TRUE(s.outer->is_empty());
}

TEST(Ring, KeepsItsHoleAndBracketsTheArea) {
  const auto r = ring(2, 15, 0.01);
  const double exact = kPi * (15 * 15 - 2 * 2);
  EXPECT_LE(area_approx(r.inner), exact);
  EXPECT_GE(area_approx(r.outer), exact);
  EXPECT_TRUE(is_subset(r.inner, r.outer));
  EXPECT_EQ(locate(r.outer, Point(0, 0)), Certainty::Outside);
  EXPECT_EQ(locate(r.inner, Point(1.99, 0)), Certainty::Outside);
}

TEST(Disk, BracketsTheDisk) {
  const auto d = disk(Point(3, -2), 5, 0.001);
  const double exact = kPi * 25;
  EXPECT_LE(CGAL::to_double(d.inner->area()), exact);
  EXPECT_GE(CGAL::to_double(d.outer->area()), exact);
  EXPECT_LE(CGAL::to_double(d.outer->area() - d.inner->area()), 2 * 0.001 * 2 * kPi * 5);
  EXPECT_TRUE(is_subset(PolygonSet(d.inner), PolygonSet(d.outer)));
  for (const Point& v : d.inner->vertices()) EXPECT_LE(CGAL::squared_distance(v, Point(3, -2)), FT(25));
}

std::vector<Vec2> c_shape() { return {{0, 0}, {6, 0}, {6, 2}, {2, 2}, {2, 4}, {6, 4}, {6, 6}, {0, 6}}; }

TEST(HullAndPockets, CShapeHasOnePocketClosedByItsLid) {
  const Polygon f = make_polygon(c_shape());
  const auto p = pockets(f);
  ASSERT_EQ(p.size(), 1u);
  EXPECT_EQ(p[0].region.area(), FT(8));  // the 4 × 2 slot
  EXPECT_EQ(convex_hull(PolygonSet(f)).area(), FT(36));
  const Segment lid(Point(6, 2), Point(6, 4));  // the slot's mouth, on the hull edge x = 6
  EXPECT_TRUE(p[0].lid == lid || p[0].lid == lid.opposite());
  EXPECT_TRUE(pockets(make_polygon({{0, 0}, {1, 0}, {0, 1}})).empty());
}

TEST(HullAndPockets, StarPocketsTouchingAtCornersStaySeparate) {
  // Regression: CGAL gives hull \ F as one face when pockets touch at hull vertices.
  const Polygon star = make_polygon({{0, 0}, {3, 1}, {6, 0}, {5, 3}, {6, 6}, {3, 5}, {0, 6}, {1, 3}});
  const auto p = pockets(star);
  ASSERT_EQ(p.size(), 4u);
  FT total = 0;
  for (const Pocket& k : p) {
    EXPECT_EQ(k.region.orientation(), CGAL::COUNTERCLOCKWISE);
    EXPECT_EQ(k.region.area(), FT(3));
    EXPECT_EQ(CGAL::squared_distance(k.lid.source(), k.lid.target()), FT(36));
    total += k.region.area();
  }
  EXPECT_EQ(total + star.area(), convex_hull(PolygonSet(star)).area());
  // A chain vertex lying on a hull edge splits a pocket in two.
  const Polygon w = make_polygon({{0, 0}, {4, 0}, {4, 4}, {3, 2}, {2, 4}, {1, 2}, {0, 4}});
  EXPECT_EQ(pockets(w).size(), 2u);
}

TEST(Erosion, SquareErodesToTheSmallerSquareFromInside) {
  const PolygonSet square(make_polygon({{0, 0}, {10, 0}, {10, 10}, {0, 10}}));
  const PolygonSet eroded = erode_inner(square, 1, 0.01);
  const PolygonSet truth(make_polygon({{1, 1}, {9, 1}, {9, 9}, {1, 9}}));
  EXPECT_TRUE(is_subset(eroded, truth));
  EXPECT_GE(area_approx(eroded), 64 - 2 * 0.01 * 32);
  const PolygonSet dilated = dilate_outer(square, 1, 0.01);
  EXPECT_GE(area_approx(dilated), 100 + 40 + kPi);
  EXPECT_TRUE(is_subset(square, dilated));
}

TEST(Margin, SquareErosionAndDilationAreExact) {
  const PolygonSet square(make_polygon({{0, 0}, {10, 0}, {10, 10}, {0, 10}}));
  const PolygonSet inner(make_polygon({{0.5, 0.5}, {9.5, 0.5}, {9.5, 9.5}, {0.5, 9.5}}));
  EXPECT_TRUE(symmetric_difference(erode_square(square, 0.5), inner).is_empty());
  const PolygonSet outer(make_polygon({{-0.5, -0.5}, {10.5, -0.5}, {10.5, 10.5}, {-0.5, 10.5}}));
  EXPECT_TRUE(symmetric_difference(dilate_square(square, 0.5), outer).is_empty());
  // A hole grows under erosion; a sliver thinner than 2m vanishes.
  PolygonSet holed = square;
  holed.difference(PolygonSet(make_polygon({{4, 4}, {6, 4}, {6, 6}, {4, 6}})));
  const PolygonSet eroded = erode_square(holed, 0.5);
  EXPECT_EQ(locate(eroded, Point(FT(3.6), FT(5))), Certainty::Outside);
  EXPECT_EQ(locate(eroded, Point(FT(3.4), FT(5))), Certainty::Inside);
  EXPECT_TRUE(erode_square(PolygonSet(make_polygon({{0, 0}, {10, 0}, {10, 0.9}, {0, 0.9}})), 0.5).is_empty());
}

// The grid (kGridStep_m) that shadows are summed on: sums of two grid points are exact doubles,
// and every claim of the move's bound below would break if a coordinate were rounded wrongly.
TEST(Grid, ACoordinateMovesToTheNearestStepWithinTheBound) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> u(-5e5, 5e5);
  for (int i = 0; i < 2000; ++i) {
    const FT x = FT(u(rng)) / FT(3) + FT(1) / FT(7);  // not a double
    const std::optional<double> g = on_grid(x);
    ASSERT_TRUE(g);
    EXPECT_EQ(std::nearbyint(*g / kGridStep_m) * kGridStep_m, *g);
    EXPECT_LE(CGAL::abs(FT(*g) - x), FT(kOnGridMove_m / std::sqrt(2.0)));
    EXPECT_LE(CGAL::abs(FT(*g) - x), FT(kGridStep_m / 2 + 1e-10));
  }
  EXPECT_EQ(on_grid(FT(1.5)), 1.5);  // a grid point stays
  EXPECT_FALSE(on_grid(FT(5e6)));    // beyond 2^22 m
  EXPECT_FALSE(on_grid(FT(-5e6)));
}

TEST(Grid, ComponentsOnTheGridLieWithinTheMoveOfTheSet) {
  // Rational vertices: two turned squares and a triangle cut by each other, and a holed square.
  std::mt19937_64 rng(11);
  std::uniform_real_distribution<double> u(-100, 100);
  for (int trial = 0; trial < 20; ++trial) {
    const double cx = u(rng), cy = u(rng);
    PolygonSet set(make_polygon({{cx, cy - 7}, {cx + 7.3, cy}, {cx, cy + 7.1}, {cx - 6.9, cy}}));
    set.intersection(
        PolygonSet(make_polygon({{cx - 5, cy - 5.3}, {cx + 5.1, cy - 4.7}, {cx + 4.9, cy + 5.2}})));
    set.join(PolygonSet(make_polygon({{cx + 20, cy}, {cx + 23, cy}, {cx + 23, cy + 3}, {cx + 20, cy + 3}})));
    ASSERT_FALSE(set.is_empty());
    const std::vector<PolygonWithHoles> parts = components_on_grid(set);
    PolygonSet moved;
    for (const PolygonWithHoles& p : parts) {
      for (auto v = p.outer_boundary().vertices_begin(); v != p.outer_boundary().vertices_end(); ++v) {
        EXPECT_EQ(on_grid(v->x()), CGAL::to_double(v->x()));
        EXPECT_EQ(on_grid(v->y()), CGAL::to_double(v->y()));
      }
      moved.join(p);
    }
    // Within kOnGridMove_m both ways (its square holds the disk).
    EXPECT_TRUE(is_subset(set, dilate_square(moved, kOnGridMove_m)));
    EXPECT_TRUE(is_subset(moved, dilate_square(set, kOnGridMove_m)));
    EXPECT_FALSE(symmetric_difference(set, moved).is_empty()) << "nothing moved: the test tests nothing";
  }
  // A component beyond the grid's range (a map may reach 1e7 m) stays exact.
  const PolygonSet far(make_polygon({{5e6, 0}, {5e6 + 1, 0.5}, {5e6, 1}}));
  const std::vector<PolygonWithHoles> far_parts = components_on_grid(far);
  ASSERT_EQ(far_parts.size(), 1u);
  EXPECT_TRUE(symmetric_difference(PolygonSet(far_parts[0]), far).is_empty());
  // A component with a hole stays exact.
  const FT third = FT(10) / 3;  // not a double
  Polygon outer;
  for (const Point& p : {Point(0, 0), Point(third, 0), Point(third, 10), Point(0, 10)}) outer.push_back(p);
  PolygonSet holed(outer);
  holed.difference(PolygonSet(make_polygon({{1, 1}, {2, 1}, {2, 2}, {1, 2}})));
  const std::vector<PolygonWithHoles> kept = components_on_grid(holed);
  ASSERT_EQ(kept.size(), 1u);
  EXPECT_TRUE(symmetric_difference(PolygonSet(kept[0]), holed).is_empty());
}

TEST(Grid, TheTurnedSquareHoldsTheGrownSquareAndNoSideIsAxisParallel) {
  for (const double m : {0.0, 1e-6, 1e-3, 0.5}) {
    const std::array<Point, 4> q = turned_square(m);
    const Polygon turned(q.begin(), q.end());
    ASSERT_TRUE(turned.is_convex() && turned.is_counterclockwise_oriented());
    for (std::size_t i = 0; i < 4; ++i) {
      EXPECT_NE(q[i].x(), q[(i + 1) % 4].x()) << "m " << m << " side " << i;
      EXPECT_NE(q[i].y(), q[(i + 1) % 4].y()) << "m " << m << " side " << i;
    }
    // Points kTurnedSquareClearance_m (less a hair) from [−m, m]²: around its corners and
    // beside its sides, all strictly inside.
    const double c = kTurnedSquareClearance_m * (1 - 1e-6);
    for (const double sx : {-1.0, 1.0})
      for (const double sy : {-1.0, 1.0})
        for (int k = 0; k <= 32; ++k) {
          const double a = kPi / 2 * k / 32;
          const Point p(FT(sx * m) + FT(sx * c * std::cos(a)), FT(sy * m) + FT(sy * c * std::sin(a)));
          EXPECT_EQ(turned.bounded_side(p), CGAL::ON_BOUNDED_SIDE) << "m " << m << " at " << p;
        }
  }
  // The hull on the grid keeps what lies kOnGridMove_m inside the points' hull.
  const std::array<Point, 4> q = turned_square(1e-3);
  const Polygon on_grid_hull = hull_on_grid({q.begin(), q.end()});
  const Polygon exact(q.begin(), q.end());
  for (std::size_t i = 0; i < 4; ++i) {
    const Point shrunk = q[i] + (Point(0, 0) - q[i]) * FT(2 * kOnGridMove_m / 1e-3);
    EXPECT_EQ(on_grid_hull.bounded_side(shrunk), CGAL::ON_BOUNDED_SIDE);
    EXPECT_EQ(exact.bounded_side(shrunk), CGAL::ON_BOUNDED_SIDE);
  }
}

// Erosion sums the outside (a box with the set as holes) with the square. CGAL 5.5's own
// minkowski_sum_2 first filters out the holes narrower than the square, erasing them from a
// deque through iterators the first erase invalidated (CGAL issue 7304): with several such
// holes it read freed memory, and threw on keywest-imaging (--relocation-error-m 10). Many thin
// slivers and a wide square next to them: the slivers vanish, the square erodes exactly.
TEST(Margin, ErosionOfManySliversNarrowerThanTheSquareIsExact) {
  PolygonSet set(make_polygon({{0, 0}, {10, 0}, {10, 10}, {0, 10}}));
  for (int i = 0; i < 12; ++i) {
    const double x = 12 + 1.5 * i;
    set.join(PolygonSet(make_polygon({{x, 0}, {x + 0.5, 0}, {x + 0.5, 10}, {x, 10}})));
    set.join(PolygonSet(
        make_polygon({{0, 12 + 1.5 * i}, {10, 12 + 1.5 * i}, {10, 12.5 + 1.5 * i}, {0, 12.5 + 1.5 * i}})));
  }
  const PolygonSet inner(make_polygon({{1, 1}, {9, 1}, {9, 9}, {1, 9}}));
  EXPECT_TRUE(symmetric_difference(erode_square(set, 1), inner).is_empty());
}

/// The exact region of written doubles (outer minus holes).
PolygonSet region_of(const PlainPolygonSet& written) {
  PolygonSet r;
  for (const PlainPolygon& p : written) {
    PolygonSet part(make_polygon(p.outer));
    for (const auto& h : p.holes) part.difference(PolygonSet(make_polygon(h)));
    r.join(part);
  }
  return r;
}

TEST(Margin, WrittenInnerSetsLieInsideAndOuterSetsAround) {
  // Sectors with irrational arcs, a ring with its hole, a disk: their exact vertices are not
  // doubles, so nearest rounding would put some written vertices outside an inner set.
  std::vector<InOut<PolygonSet>> pairs;
  for (double rmin : {0.0, 2.0})
    for (int lo : {-170, -20, 35})
      pairs.push_back(annular_sector(rmin, 15, mpq_class(lo), mpq_class(lo + 47), 0.01));
  pairs.push_back(ring(2, 15, 0.01));
  const auto d = disk(Point(FT(123.456), FT(-78.9)), 7.3, 0.01);
  pairs.push_back({InnerSet(PolygonSet(d.inner)), OuterSet(PolygonSet(d.outer))});
  for (const auto& pair : pairs) {
    const PlainPolygonSet in = to_plain_inside(pair.inner), out = to_plain_around(pair.outer);
    ASSERT_FALSE(in.empty());
    EXPECT_TRUE(is_subset(region_of(in), pair.inner));
    EXPECT_TRUE(is_subset(pair.outer, region_of(out)));
    // Every written vertex of the inner copy is inside (not merely on) the exact set.
    for (const PlainPolygon& p : in)
      for (const Vec2& v : p.outer) EXPECT_EQ(locate(pair.inner, exact_point(v)), Certainty::Inside);
    // And nothing visible is lost: a micrometre-scale difference.
    EXPECT_NEAR(area_approx(region_of(in)), area_approx(pair.inner), 1e-3);
  }
}

/// The set's polygons with every vertex mapped, inserted into a new arrangement: a reference
/// for the DCEL-level moves, which never rebuild one.
template <class F>
PolygonSet mapped_by_polygons(const PolygonSet& set, F f) {
  std::vector<PolygonWithHoles> parts;
  set.polygons_with_holes(std::back_inserter(parts));
  auto map_ring = [&](const Polygon& ring) {
    Polygon out;
    for (const Point& v : ring.vertices()) out.push_back(f(v));
    return out;
  };
  PolygonSet r;
  for (const PolygonWithHoles& p : parts) {
    PolygonWithHoles q(map_ring(p.outer_boundary()));
    for (auto h = p.holes_begin(); h != p.holes_end(); ++h) q.add_hole(map_ring(*h));
    r.insert(q);
  }
  return r;
}

TEST(RigidMotion, QuarterTurnsAndTranslationsMoveEveryPointExactly) {
  // A ring with its hole, and a sector cut by it (constructed intersection points, vertical
  // and horizontal edges from a box): every turn changes which end of some edges is the left.
  PolygonSet set = ring(2, 15, 0.01).inner.get();
  set.join(PolygonSet(box_polygon(FT(20), FT(-3), FT(26), FT(4))));
  set.difference(annular_sector(0, 24, mpq_class(-10), mpq_class(7), 0.01).outer.get());
  ASSERT_GT(set.number_of_polygons_with_holes(), 1u);
  const Vector v(FT(0.1), FT(-1) / 3);
  const FT a = area(set);
  for (int turns = -1; turns <= 4; ++turns) {
    const PolygonSet turned = rotated_quarter_turns(set, turns);
    const int q = ((turns % 4) + 4) % 4;
    const PolygonSet expected = mapped_by_polygons(set, [&](const Point& p) {
      Point r = p;
      for (int i = 0; i < q; ++i) r = Point(-r.y(), r.x());
      return r;
    });
    EXPECT_TRUE(symmetric_difference(turned, expected).is_empty()) << turns;
    EXPECT_EQ(area(turned), a) << turns;
    // The moved arrangement is a sound operand: a further move and a boolean with it agree.
    const PolygonSet moved = translated(turned, v);
    EXPECT_TRUE(
        symmetric_difference(moved, mapped_by_polygons(expected, [&](const Point& p) { return p + v; }))
            .is_empty())
        << turns;
    EXPECT_EQ(area(intersection(moved, translated(expected, v))), a) << turns;
  }
  EXPECT_TRUE(symmetric_difference(rotated_quarter_turns(rotated_quarter_turns(set, 1), 3), set).is_empty());
  EXPECT_TRUE(symmetric_difference(reflected(set), rotated_quarter_turns(set, 2)).is_empty());
}

TEST(PolygonProblem, NamesWhatIsWrong) {
  EXPECT_FALSE(polygon_problem(c_shape()));
  EXPECT_TRUE(polygon_problem({{0, 0}, {1, 1}}));
  EXPECT_TRUE(polygon_problem({{0, 0}, {2, 2}, {2, 0}, {0, 2}}));  // bow tie
  EXPECT_TRUE(polygon_problem({{0, 0}, {1, 0}, {2, 0}}));          // zero area
  // Far from the origin the doubles' shoelace cannot tell a thin triangle (area 4) from a
  // flat one: the exact area decides.
  EXPECT_FALSE(polygon_problem({{1e16, 1e16}, {1e16 + 2, 1e16 + 2}, {1e16 + 4, 1e16 + 8}}));
  EXPECT_TRUE(polygon_problem({{1e16, 1e16}, {1e16 + 2, 1e16 + 2}, {1e16 + 4, 1e16 + 4}}));
  EXPECT_TRUE(polygon_problem({{0, 0}, {1, 0}, {1, 1}, {0, 0}}));  // closed ring repeat
  EXPECT_TRUE(polygon_problem({{0, 0}, {NAN, 0}, {1, 1}}));
  // Clockwise is accepted and reversed.
  EXPECT_EQ(make_polygon({{0, 0}, {0, 1}, {1, 0}}).orientation(), CGAL::COUNTERCLOCKWISE);
}

/// The square [x, x + w] × [y, y + w], clockwise (as holes are written).
std::vector<Vec2> square_cw(double x, double y, double w) {
  return {{x, y}, {x, y + w}, {x + w, y + w}, {x + w, y}};
}

bool same_set(const PolygonSet& a, const PolygonSet& b) { return is_subset(a, b) && is_subset(b, a); }

TEST(WrittenRegion, ManyHolesApartAreCutOutAndABadOneIsRefusedOrDropped) {
  PlainPolygon p;
  p.outer = {{0, 0}, {100, 0}, {100, 100}, {0, 100}};
  // 49 holes, two of them touching at a corner (apart: their interiors are disjoint).
  for (int i = 0; i < 7; ++i)
    for (int j = 0; j < 7; ++j) p.holes.push_back(square_cw(5 + 13.0 * i, 5 + 13.0 * j, 3));
  p.holes.push_back(square_cw(8, 8, 2));  // touches the first hole at its corner (8, 8)
  PolygonSet holes;
  for (const auto& h : p.holes) holes.join(PolygonSet(make_polygon(h)));
  const PolygonSet expected = difference(PolygonSet(make_polygon(p.outer)), holes);

  PlainPolygon good = p;
  const std::optional<PolygonSet> r = written_region(good, false);
  ASSERT_TRUE(r);
  EXPECT_TRUE(same_set(*r, expected));
  EXPECT_EQ(area(*r), FT(10000 - 49 * 9 - 4));
  EXPECT_EQ(good.holes.size(), p.holes.size());

  // A bad hole — overlapping another, leaving the outer ring, or not simple — refuses the
  // polygon, or is dropped alone (the others still cut out) with drop_bad_holes.
  for (const std::vector<Vec2>& bad :
       {square_cw(6, 6, 3), square_cw(98, 50, 4), std::vector<Vec2>{{50, 1}, {52, 3}, {52, 1}, {50, 3}}}) {
    PlainPolygon q = p;
    q.holes.insert(q.holes.begin() + 20, bad);
    PlainPolygon refused = q;
    EXPECT_FALSE(written_region(refused, false));
    const std::optional<PolygonSet> dropped = written_region(q, true);
    ASSERT_TRUE(dropped);
    EXPECT_TRUE(same_set(*dropped, expected));
    EXPECT_EQ(q.holes.size(), p.holes.size());
  }
}

TEST(Minkowski, ReducedConvolutionAgreesWithDecomposition) {
  const auto sector = annular_sector(2, 15, 60, 110, 0.01);
  const std::vector<std::vector<Vec2>> shapes = {
      c_shape(), {{0, 0}, {3, 1}, {6, 0}, {5, 3}, {6, 6}, {3, 5}, {0, 6}, {1, 3}}};  // a star
  for (const auto& shape : shapes) {
    const Polygon b = make_polygon(shape);
    const PolygonSet a = reflected(sector.outer);
    const PolygonSet rc = minkowski_sum(a, b, MinkowskiMethod::ReducedConvolution);
    const PolygonSet dec = minkowski_sum(a, b, MinkowskiMethod::Decomposition);
    EXPECT_TRUE(symmetric_difference(rc, dec).is_empty());
    EXPECT_GT(area_approx(rc), 0);
  }
}

TEST(Minkowski, ConvexSumsByEdgeMergeAgreeWithDecomposition) {
  // The default method's merge of two convex boundaries, against CGAL's decomposition: random
  // hulls, parallel and collinear edges (squares, a square with its edges' midpoints as
  // vertices), a clockwise b, a needle, and a set of two convex components (joined).
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-5, 5);
  auto random_hull = [&](int n) {
    std::vector<Point> points;
    for (int i = 0; i < n; ++i) points.push_back(Point(u(rng), u(rng)));
    Polygon hull;
    CGAL::convex_hull_2(points.begin(), points.end(), std::back_inserter(hull.container()));
    return hull;
  };
  std::vector<std::pair<Polygon, Polygon>> cases;
  for (int k = 0; k < 40; ++k) cases.push_back({random_hull(3 + k % 9), random_hull(3 + (k * 5) % 7)});
  const Polygon square = make_polygon({{0, 0}, {1, 0}, {1, 1}, {0, 1}});
  const Polygon with_midpoints =
      make_polygon({{0, 0}, {1, 0}, {2, 0}, {2, 1}, {2, 2}, {1, 2}, {0, 2}, {0, 1}});
  Polygon clockwise = make_polygon({{0, 0}, {3, 1}, {1, 2}});
  clockwise.reverse_orientation();
  const Polygon needle = make_polygon({{0, 0}, {10, 1e-9}, {0, 2e-9}});
  cases.push_back({square, square});
  cases.push_back({with_midpoints, square});
  cases.push_back({square, with_midpoints});
  cases.push_back({random_hull(8), clockwise});
  cases.push_back({needle, square});
  cases.push_back({square, needle});
  for (const auto& [p, b] : cases) {
    ASSERT_TRUE(p.is_convex() && b.is_convex());
    const PolygonSet merged = minkowski_sum(PolygonSet(p), b);
    const PolygonSet decomposed = minkowski_sum(PolygonSet(p), b, MinkowskiMethod::Decomposition);
    EXPECT_TRUE(symmetric_difference(merged, decomposed).is_empty());
  }
  PolygonSet two(square);
  two.join(PolygonSet(translated(PolygonSet(square), Vector(3, 0))));
  const Polygon wide = make_polygon({{0, 0}, {2.5, 0}, {2.5, 0.5}, {0, 0.5}});
  const PolygonSet merged = minkowski_sum(two, wide);
  EXPECT_TRUE(
      symmetric_difference(merged, minkowski_sum(two, wide, MinkowskiMethod::Decomposition)).is_empty());
  EXPECT_EQ(merged.number_of_polygons_with_holes(), 1u);  // the two sums overlap: one polygon
}

// ---- clearance: the departure point's disk (issue #25) --------------------------------------

TEST(Clearance, TheLargestDiskOfKnownShapesIsFoundAndCertified) {
  struct Case {
    const char* name;
    PolygonSet set;
    double optimum;  // the largest inscribed radius
  };
  // A 10 × 4 rectangle (radius 2); a 10 × 10 square with a 2 × 2 hole in its middle and an L
  // of two 6 × 2 arms (see below).
  PolygonSet holed(make_polygon({{0, 0}, {10, 0}, {10, 10}, {0, 10}}));
  holed.difference(make_polygon({{4, 4}, {6, 4}, {6, 6}, {4, 6}}));
  PolygonSet ell(make_polygon({{0, 0}, {6, 0}, {6, 2}, {2, 2}, {2, 6}, {0, 6}}));
  const std::vector<Case> cases{
      {"rectangle", PolygonSet(make_polygon({{0, 0}, {10, 0}, {10, 4}, {0, 4}})), 2},
      {"square with a hole", holed, 0},
      {"L", ell, 0}};
  for (const Case& c : cases) {
    const std::optional<Disk> d = largest_inscribed_disk(InnerSet(c.set));
    ASSERT_TRUE(d) << c.name;
    if (c.optimum > 0) {
      EXPECT_LE(d->radius_m, c.optimum) << c.name;
      EXPECT_GE(d->radius_m, c.optimum * (1 - 2e-3)) << c.name;
    } else {
      // A best disk sits in a corner: centre (x, x), radius x, touching two outer sides and a
      // reflex corner (k, k) — the hole's (4, 4), or the L's inner corner (2, 2): √2·(k − x) = x,
      // x = k√2 / (1 + √2): 2.343 (more than the radius 2 of the strips beside the hole) and
      // 1.172 (more than the arms' half width 1).
      const double k = std::string(c.name) == "L" ? 2 : 4;
      EXPECT_NEAR(d->radius_m, k * std::sqrt(2.0) / (1 + std::sqrt(2.0)), 2e-3 * 10) << c.name;
    }
    EXPECT_TRUE(testing::disk_inside_exactly(c.set, d->centre, d->radius_m)) << c.name;
    EXPECT_EQ(certified_clearance(c.set, d->centre), d->radius_m) << c.name;
    // Moved by its radius towards the boundary, the disk leaves the set.
    const Vec2 moved = testing::moved_towards_boundary(to_plain(c.set), d->centre, d->radius_m);
    EXPECT_FALSE(testing::disk_inside_exactly(c.set, moved, d->radius_m)) << c.name;
    EXPECT_LT(certified_clearance(c.set, moved), d->radius_m * 0.01) << c.name;
  }
}

TEST(Clearance, IsExactOnTheBoundaryAndOutside) {
  const PolygonSet square(make_polygon({{0, 0}, {2, 0}, {2, 2}, {0, 2}}));
  // A vertex, an edge point, an outside point: no disk at all.
  EXPECT_EQ(certified_clearance(square, {0, 0}), 0);
  EXPECT_EQ(certified_clearance(square, {1, 0}), 0);
  EXPECT_EQ(certified_clearance(square, {3, 1}), 0);
  // The centre: the radius stays strictly below 1 (the closed disk off the boundary), by the
  // rounding only.
  const double r = certified_clearance(square, {1, 1});
  EXPECT_LT(r, 1);
  EXPECT_GT(r, 1 - 2e-6);
  // Just inside an edge: as far as the edge, less rounding.
  EXPECT_NEAR(certified_clearance(square, {1, 1e-3}), 1e-3, 2e-6);
  EXPECT_FALSE(largest_inscribed_disk(InnerSet(PolygonSet())));
}

}  // namespace
}  // namespace revisit::geometry
