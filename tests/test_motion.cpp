// motion: heading grid, WBACK/BACK, the first-hit rule (paper Fig. 6), BACKF, departure
// sets (paper Fig. 7), each checked with ray tests from the definitions.
#include <CGAL/convex_hull_2.h>
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "raw_rays.h"
#include "revisit/core/error.h"
#include "revisit/geometry/polygon_ops.h"
#include "revisit/geometry/shapes.h"
#include "revisit/motion/backprojection.h"
#include "revisit/motion/headings.h"
#include "revisit/motion/leg.h"
#include "revisit/registration/registration.h"

namespace revisit::motion {
namespace {

using geometry::area_approx;
using geometry::is_subset;
using geometry::locate;
using registration::HeadingCell;
using testing::P2;
using testing::Real;

const Reach kReach{200, false};
constexpr Real kDeg = testing::kPiL / 180;

PolygonSet polygon(const std::vector<Vec2>& v) { return PolygonSet(geometry::make_polygon(v)); }

PolygonSet disk_goal(double x, double y, double r) {
  return PolygonSet(geometry::disk(Point(x, y), r, 0.01).inner);
}

std::vector<Vec2> c_shape() { return {{0, 0}, {6, 0}, {6, 2}, {2, 2}, {2, 4}, {6, 4}, {6, 6}, {0, 6}}; }

/// Up to n random points of `set` (rejection sampling in its box, fixed seed).
std::vector<Vec2> sample_inside(const PolygonSet& set, int n, unsigned seed) {
  std::vector<Vec2> points;
  const auto b = *geometry::bounding_box(set);
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> ux(b.xmin, b.xmax), uy(b.ymin, b.ymax);
  for (int tries = 0; tries < 50 * n && static_cast<int>(points.size()) < n; ++tries) {
    const Vec2 p{ux(rng), uy(rng)};
    if (locate(set, geometry::exact_point(p)) == Certainty::Inside) points.push_back(p);
  }
  return points;
}

/// Directions sampled over the cell, both ends included (radians).
std::vector<Real> directions(const HeadingCell& cell, int n = 24) {
  std::vector<Real> d;
  const Real lo = cell.lo_deg.get_d() * kDeg, hi = cell.hi_deg.get_d() * kDeg;
  for (int k = 0; k <= n; ++k) d.push_back(lo + (hi - lo) * k / n);
  return d;
}

struct GoalCase {
  const char* name;
  PolygonSet (*make)();
};

class BackprojectionTest : public ::testing::TestWithParam<GoalCase> {};

TEST_P(BackprojectionTest, StrongPointsHitAndPointsOutsideWeakMiss) {
  const PolygonSet goal = GetParam().make();
  const HeadingCell cell{mpq_class(200), mpq_class(205)};
  const PolygonSet back = strong_backprojection(InnerSet(goal), cell, kReach);
  const PolygonSet wback = weak_backprojection(OuterSet(goal), cell, kReach);
  ASSERT_TRUE(is_subset(goal, back));  // t = 0
  ASSERT_TRUE(is_subset(back, wback));
  const PlainPolygonSet raw = geometry::to_plain(goal);
  const auto inside = sample_inside(back, 10000, 1);
  ASSERT_GE(inside.size(), 10000u);
  for (const Vec2& x : inside)
    for (Real phi : directions(cell))
      ASSERT_LE(testing::first_hit(raw, {x.x, x.y}, phi), kReach.length_m)
          << GetParam().name << ": (" << x.x << ", " << x.y << ") misses at " << phi / kDeg;

  // Points outside WBACK_out: no direction of the cell meets the goal.
  const auto b = *geometry::bounding_box(wback);
  std::mt19937_64 rng(2);
  std::uniform_real_distribution<double> ux(b.xmin - 20, b.xmax + 20), uy(b.ymin - 20, b.ymax + 20);
  int outside = 0;
  for (int i = 0; i < 20000 && outside < 5000; ++i) {
    const Vec2 x{ux(rng), uy(rng)};
    if (locate(wback, geometry::exact_point(x)) != Certainty::Outside) continue;
    ++outside;
    for (Real phi : directions(cell))
      ASSERT_GT(testing::first_hit(raw, {x.x, x.y}, phi), kReach.length_m)
          << GetParam().name << ": (" << x.x << ", " << x.y << ") outside WBACK hits at " << phi / kDeg;
  }
  EXPECT_GT(outside, 1000);
}

INSTANTIATE_TEST_SUITE_P(
    Goals, BackprojectionTest,
    ::testing::Values(
        GoalCase{"disk", [] { return disk_goal(0, 0, 3); }},
        GoalCase{"annular sector", [] { return geometry::annular_sector(2, 15, 60, 100, 0.01).inner.get(); }},
        GoalCase{"star",
                 [] {
                   return polygon({{0, 0}, {3, 1}, {6, 0}, {5, 3}, {6, 6}, {3, 5}, {0, 6}, {1, 3}});
                 }},
        GoalCase{"C shape", [] { return polygon(c_shape()); }},
        GoalCase{"square with a hole",
                 [] {
                   return geometry::difference(polygon({{0, 0}, {10, 0}, {10, 10}, {0, 10}}),
                                               polygon({{3, 3}, {7, 3}, {7, 7}, {3, 7}}));
                 }},
        GoalCase{"two components", [] { return geometry::join(disk_goal(0, 0, 2), disk_goal(0, 12, 2)); }}),
    [](const auto& info) {
      std::string n = info.param.name;
      for (char& c : n) c = std::isalnum(static_cast<unsigned char>(c)) ? c : '_';
      return n;
    });

TEST(StrongBackprojection, TwoExtremeDirectionsAreWrongForACShape) {
  // The paper's eq. 28 keeps x when the two extreme rays meet A. Inside the C's slot,
  // facing its mouth, both extreme rays hit the arms while the middle ray leaves.
  const PolygonSet c = polygon(c_shape());
  const PlainPolygonSet raw = geometry::to_plain(c);
  const HeadingCell cell{-30, 30};
  const P2 x{4, 3};
  EXPECT_TRUE(std::isfinite(testing::first_hit(raw, x, -30 * kDeg)));
  EXPECT_TRUE(std::isfinite(testing::first_hit(raw, x, 30 * kDeg)));
  EXPECT_FALSE(std::isfinite(testing::first_hit(raw, x, 0)));
  EXPECT_EQ(locate(strong_backprojection(InnerSet(c), cell, kReach), Point(4, 3)), Certainty::Outside);
  // Facing the slot's back wall instead, the arms and the wall catch every ray: kept.
  EXPECT_EQ(locate(strong_backprojection(InnerSet(c), {150, 210}, kReach), Point(4, 3)), Certainty::Inside);
}

TEST(StrongBackprojection, HolesAreInside) {
  const PolygonSet ring = geometry::difference(polygon({{0, 0}, {10, 0}, {10, 10}, {0, 10}}),
                                               polygon({{3, 3}, {7, 3}, {7, 7}, {3, 7}}));
  EXPECT_EQ(locate(strong_backprojection(InnerSet(ring), {0, 5}, kReach), Point(5, 5)), Certainty::Inside);
}

TEST(StrongBackprojection, BoundedLegsStayWithinTheLength) {
  const PolygonSet goal = disk_goal(0, 0, 2);
  const HeadingCell cell{0, 5};
  const PolygonSet back = strong_backprojection(InnerSet(goal), cell, Reach{30, true});
  const PlainPolygonSet raw = geometry::to_plain(goal);
  for (const Vec2& x : sample_inside(back, 2000, 3))
    for (Real phi : directions(cell)) ASSERT_LE(testing::first_hit(raw, {x.x, x.y}, phi), 30);
  EXPECT_EQ(locate(back, Point(-15, 0)), Certainty::Inside);
  EXPECT_EQ(locate(back, Point(-40, 0)), Certainty::Outside);
}

/// BACKF with a fixed goal and forbidden set for every cell of the cone of `k`.
PolygonSet backf(const PolygonSet& goal, const PolygonSet& forbidden, const HeadingGrid& grid, long k) {
  PolygonSet result;
  bool first = true;
  for (long j : grid.cone_cells(k)) {
    PolygonSet g = first_hit_set(InnerSet(goal), OuterSet(forbidden), grid.cell(j), kReach);
    result = first ? g : geometry::intersection(result, g);
    first = false;
  }
  return result;
}

/// The first-hit ray test: for every direction of the cone, the goal is met, strictly
/// before any forbidden point (a tie is a failure).
void expect_first_hit(const PolygonSet& set, const PolygonSet& goal, const PolygonSet& forbidden,
                      const HeadingGrid& grid, long k, int n) {
  const PlainPolygonSet g = geometry::to_plain(goal), o = geometry::to_plain(forbidden);
  const Real theta = grid.commanded_deg(k).get_d(), alpha = grid.heading_error_deg().get_d();
  const auto points = sample_inside(set, n, 5);
  ASSERT_GE(points.size(), static_cast<std::size_t>(n));
  for (const Vec2& x : points)
    for (int s = 0; s <= 40; ++s) {
      const Real phi = (theta - alpha + 2 * alpha * s / 40) * kDeg;
      const Real ta = testing::first_hit(g, {x.x, x.y}, phi), to = testing::first_hit(o, {x.x, x.y}, phi);
      ASSERT_TRUE(std::isfinite(ta) && ta < to)
          << "(" << x.x << ", " << x.y << ") at " << phi / kDeg << ": goal " << ta << ", forbidden " << to;
    }
}

TEST(ForbiddenAreas, PaperFigure6BehindDoesNotEmptyInFrontRemoves) {
  // Commanded 45° (internal): the vehicle moves North-East towards the goal at the origin.
  const HeadingGrid grid(mpq_class(5, 2), 5);
  const long k = 17;  // commanded 42.5°
  const PolygonSet goal = disk_goal(0, 0, 3);
  const PolygonSet behind = disk_goal(9, 9, 3);       // beyond the goal on the course
  const PolygonSet in_front = disk_goal(-14, -9, 3);  // between some starts and the goal
  const PolygonSet back = backf(goal, PolygonSet(), grid, k);

  // Eq. 35 alone (BACK \ WBACK(O)) loses almost everything to the area behind.
  PolygonSet eq35 = back;
  for (long j : grid.cone_cells(k))
    eq35 = geometry::difference(eq35, weak_backprojection(OuterSet(behind), grid.cell(j), kReach));
  EXPECT_LT(area_approx(eq35), 0.05 * area_approx(back));
  // The first-hit rule keeps it all.
  const PolygonSet with_behind = backf(goal, behind, grid, k);
  EXPECT_TRUE(geometry::symmetric_difference(with_behind, back).is_empty());

  // An area in front removes what it must — and what remains passes the first-hit test.
  const PolygonSet with_front = backf(goal, geometry::join(behind, in_front), grid, k);
  EXPECT_LT(area_approx(with_front), area_approx(back) - 10);
  EXPECT_TRUE(is_subset(with_front, back));
  EXPECT_EQ(locate(with_front, Point(-30, -22)), Certainty::Outside);  // in front's shadow
  expect_first_hit(with_front, goal, geometry::join(behind, in_front), grid, k, 10000);
}

// A shadow is summed on the grid with a kernel grown to cover the move (backprojection.cpp):
// it must hold the exact WBACK ⊕ [−m, m]², and by no more than micrometres.
TEST(ForbiddenAreas, AShadowOnTheGridHoldsTheExactOneAndLittleMore) {
  const double m = 0.01;
  std::mt19937_64 rng(5);
  std::uniform_real_distribution<double> u(-40, 40);
  for (int trial = 0; trial < 12; ++trial) {
    // A front with rational vertices: a disk cut by a turned square.
    const double x = u(rng), y = u(rng);
    PolygonSet front = disk_goal(x, y, 3);
    front.intersection(polygon({{x - 2.9, y - 0.3}, {x + 0.2, y - 3.1}, {x + 3.3, y + 0.1}, {x, y + 2.7}}));
    const HeadingCell cell{mpq_class(trial * 30), mpq_class(trial * 30 + 5)};
    const PolygonSet shadow = weak_backprojection(OuterSet(front), cell, kReach, m);
    // The exact one: front ⊕ (−C ⊕ [−m, m]²), C the certified cone triangle.
    const Polygon cone = cone_triangle(cell, kReach.length_m), square = geometry::margin_square(m);
    std::vector<Point> sums;
    for (const Point& c : cone.vertices())
      for (const Point& q : square.vertices()) sums.push_back(Point(q.x() - c.x(), q.y() - c.y()));
    Polygon kernel;
    CGAL::convex_hull_2(sums.begin(), sums.end(), std::back_inserter(kernel.container()));
    const PolygonSet exact = geometry::minkowski_sum(front, kernel);
    EXPECT_TRUE(is_subset(exact, shadow)) << "trial " << trial;
    // A cone beyond the grid's range (a map of thousands of km) sums exactly.
    if (trial == 0) {
      const Reach long_reach{2e6, false};
      const Polygon long_cone = cone_triangle(cell, long_reach.length_m);
      std::vector<Point> long_sums;
      for (const Point& c : long_cone.vertices())
        for (const Point& q : square.vertices()) long_sums.push_back(Point(q.x() - c.x(), q.y() - c.y()));
      Polygon long_kernel;
      CGAL::convex_hull_2(long_sums.begin(), long_sums.end(), std::back_inserter(long_kernel.container()));
      EXPECT_TRUE(geometry::symmetric_difference(weak_backprojection(OuterSet(front), cell, long_reach, m),
                                                 geometry::minkowski_sum(front, long_kernel))
                      .is_empty());
    }
    // More by at most a few micrometres along a boundary of about 2 · 200 m.
    EXPECT_LT(area_approx(geometry::difference(shadow, exact)), 400 * 5e-6) << "trial " << trial;
  }
}

TEST(ForbiddenAreas, AreaMetOnlyInsideTheGoalCastsNoShadow) {
  // Commanded 0° (East), the cone [−5°, 5°]. A forbidden area over the goal's far half and
  // beyond is met only after the goal (a wide sonar's detection areas overlap like this).
  const HeadingGrid grid(mpq_class(5, 2), 5);
  const PolygonSet goal = polygon({{0, 0}, {4, 0}, {4, 4}, {0, 4}});
  const PolygonSet far_half = polygon({{2, 1}, {7, 1}, {7, 3}, {2, 3}});
  const PolygonSet set = backf(goal, far_half, grid, 0);
  EXPECT_EQ(locate(set, Point(-10, 2)), Certainty::Inside);
  EXPECT_EQ(locate(set, Point(1, 2)), Certainty::Inside);   // starts inside the goal only
  EXPECT_EQ(locate(set, Point(3, 2)), Certainty::Outside);  // inside both at t = 0: a tie
  EXPECT_EQ(locate(set, Point(-1, 2)), Certainty::Inside);  // a metre before the goal
  expect_first_hit(set, goal, far_half, grid, 0, 3000);
  // The rule without the goal's core (O_front = O ∩ WBACK(A)) loses the whole approach.
  PolygonSet coarse = backf(goal, PolygonSet(), grid, 0);
  for (long j : grid.cone_cells(0)) {
    const PolygonSet front =
        geometry::intersection(far_half, weak_backprojection(OuterSet(goal), grid.cell(j), kReach));
    coarse = geometry::difference(coarse, weak_backprojection(OuterSet(front), grid.cell(j), kReach));
  }
  EXPECT_EQ(locate(coarse, Point(-10, 2)), Certainty::Outside);
  EXPECT_GT(area_approx(set), area_approx(coarse) + 20);
  // Over the goal's near edge it is met first: excluded.
  const PolygonSet near_edge = polygon({{-1, 1}, {1, 1}, {1, 3}, {-1, 3}});
  const PolygonSet blocked = backf(goal, near_edge, grid, 0);
  EXPECT_EQ(locate(blocked, Point(-10, 2)), Certainty::Outside);
  expect_first_hit(blocked, goal, near_edge, grid, 0, 3000);
}

TEST(ForbiddenAreas, ForbiddenTouchingTheGoalIsATieAndIsExcluded) {
  const HeadingGrid grid(mpq_class(5, 2), 5);
  const PolygonSet goal = polygon({{0, 0}, {4, 0}, {4, 4}, {0, 4}});
  const PolygonSet touching = polygon({{-3, 1}, {0, 1}, {0, 3}, {-3, 3}});  // shares an edge
  const PolygonSet set = backf(goal, touching, grid, 0);                    // commanded 1.25°: eastwards
  EXPECT_EQ(locate(set, Point(-10, 2)), Certainty::Outside);
  expect_first_hit(set, goal, touching, grid, 0, 3000);
}

TEST(Monotonicity, LargerErrorMoreForbiddenFinerCells) {
  const PolygonSet goal = disk_goal(0, 0, 3);
  const PolygonSet o1 = disk_goal(-14, -9, 2), o2 = disk_goal(-8, -11, 1.5);
  // α = 5° and 7.5° on cells of 2.5°: both put commanded headings on cell boundaries, so
  // cell k has the same commanded heading in both and the larger cone holds the smaller.
  const HeadingGrid a5(mpq_class(5, 2), 5), a75(mpq_class(5, 2), mpq_class(15, 2));
  const long k = 17;
  ASSERT_EQ(a75.commanded_deg(k), a5.commanded_deg(k));
  const PolygonSet base = backf(goal, o1, a5, k);
  EXPECT_TRUE(is_subset(backf(goal, o1, a75, k), base));
  EXPECT_LT(area_approx(backf(goal, o1, a75, k)), area_approx(base));
  EXPECT_TRUE(is_subset(backf(goal, geometry::join(o1, o2), a5, k), base));
  EXPECT_LT(area_approx(backf(goal, geometry::join(o1, o2), a5, k)), area_approx(base));
  // Cells of w/5 share the commanded heading (42.5° is cell 85 of 0.5°).
  const HeadingGrid fine(mpq_class(1, 2), 5);
  const long fine_k = fine.nearest_cell(a5.commanded_deg(k));
  ASSERT_EQ(fine.commanded_deg(fine_k), a5.commanded_deg(k));
  EXPECT_TRUE(is_subset(base, backf(goal, o1, fine, fine_k)));
}

TEST(HeadingGrid, ConeCellsCoverTheConeWithTheFewestCells) {
  const HeadingGrid grid(mpq_class(5, 2), 5);
  EXPECT_EQ(grid.count(), 144);
  // w divides α: commanded headings on cell boundaries, the cone [−5°, 5°] is 4 whole cells.
  EXPECT_EQ(grid.commanded_deg(0), mpq_class(0));
  const auto cells = grid.cone_cells(0);
  ASSERT_EQ(cells.size(), 4u);
  EXPECT_EQ(grid.cell(cells.front()).lo_deg, mpq_class(-5));
  EXPECT_EQ(grid.cell(cells.back()).hi_deg, mpq_class(5));
  EXPECT_EQ(grid.reduce(-2), 142);
  EXPECT_THROW(HeadingGrid(7, 5), revisit::Error);
  // Otherwise the cone starts on a boundary and ⌈2α/w⌉ cells cover it: α = 3° on 2.5° cells
  // commands 0.5° + 2.5°·k, and [−2.5°, 3.5°] takes 3 cells.
  const HeadingGrid odd(mpq_class(5, 2), 3);
  EXPECT_EQ(odd.commanded_deg(0), mpq_class(1, 2));
  EXPECT_EQ(odd.cone_cells(0), (std::vector<long>{-1, 0, 1}));
  for (long k = -3; k <= 3; ++k) {
    const auto c = odd.cone_cells(k);
    EXPECT_LE(odd.cell(c.front()).lo_deg, odd.commanded_deg(k) - 3);
    EXPECT_GE(odd.cell(c.back()).hi_deg, odd.commanded_deg(k) + 3);
    EXPECT_EQ(c.size(), 3u);
  }
  // No compass error: one cell holds the single course, though it lies on a boundary.
  const HeadingGrid exact(mpq_class(5, 2), 0);
  EXPECT_EQ(exact.cone_cells(4), (std::vector<long>{4}));
  // The nearest commanded heading (ties to the larger).
  EXPECT_EQ(grid.nearest_cell(mpq_class(1)), 0);
  EXPECT_EQ(grid.nearest_cell(mpq_class(5, 4)), 1);
  EXPECT_EQ(grid.nearest_cell(mpq_class(-1)), 0);
  EXPECT_EQ(grid.nearest_cell(mpq_class(-2)), -1);
  EXPECT_EQ(odd.nearest_cell(mpq_class(1, 2)), 0);
}

Map two_landmark_map() {
  Map m;
  m.name = "fig7";
  m.sensor = {2, 15, 20};
  m.motion = {5, 1, 0.1, std::nullopt};
  m.landmarks = {{"A", {{0, 0}}, 0}};
  m.target() = {"B", {{12, 14}}, 0};
  m.start = {{{-30, -30}}, 0};
  return m;
}

TEST(Departure, PaperFigure7BothMethodsAndMethod2IsLarger) {
  const Map m = two_landmark_map();
  const HeadingGrid grid(5, 5);  // commanded 50° = 10·5° (the paper's θd): cells 9 and 10
  ASSERT_EQ(grid.commanded_deg(10), mpq_class(50));
  Scene scene(Problem(m, {5, 0.01}));
  LegQuery q{0, 1, 10, DepartureMethod::SeeWhileLeaving, 0, std::nullopt};
  const LegLayers one = leg_layers(scene, q);
  q.method = DepartureMethod::TurnOnTheSpot;
  const LegLayers two = leg_layers(scene, q);
  ASSERT_FALSE(one.departure->is_empty());
  ASSERT_FALSE(two.departure->is_empty());
  EXPECT_GT(area_approx(two.departure), area_approx(one.departure));
  // (Not a containment: the sector's chords and the ring's chords are placed differently.)

  // Method 1: every point sees A at every heading of the cone (raw eq. 3), lies in BACKF,
  // and every course reaches B's inner slice.
  const auto points = sample_inside(one.departure, 2000, 8);
  ASSERT_FALSE(points.empty());
  for (const Vec2& x : points) {
    EXPECT_NE(locate(one.backf, geometry::exact_point(x)), Certainty::Outside);
    for (int s = 0; s <= 20; ++s) {
      const Real theta = (45 + 10.0L * s / 20) * kDeg;
      ASSERT_TRUE(testing::sees_point(m.sensor, {x.x, x.y}, theta, {0, 0}));
    }
  }
}

/// The exact square of half-side m around p.
PolygonSet square_around(const Vec2& p, double m) {
  return PolygonSet(geometry::box_polygon(FT(p.x - m), FT(p.y - m), FT(p.x + m), FT(p.y + m)));
}

TEST(Margin, NoBlindRangeKeepsTheApexOutOfInnerSets) {
  // With range_min_m = 0, the pose ON a landmark "sees" it at distance 0, where there is no
  // bearing and no detection: P_in, A2D_in and every departure set keep the margin away.
  Map m = two_landmark_map();
  m.sensor.range_min_m = 0;
  m.landmarks.push_back({"C", {{-3, -4}}, 0});  // another landmark, behind A on the way to B
  Scene scene(Problem(m, {4, 0.01}));
  const double margin = scene.margin_m();
  const Vec2 a{0, 0};
  EXPECT_TRUE(
      geometry::intersection(scene.sets().slice(0, 12).inner, square_around(a, margin / 2)).is_empty());
  EXPECT_EQ(locate(scene.sets().slice(0, 12).outer, Point(0, 0)),
            Certainty::Unknown);  // the outer keeps the apex
  EXPECT_TRUE(
      geometry::intersection(scene.sets().projection(0).inner, square_around(a, margin / 2)).is_empty());
  EXPECT_NE(locate(scene.sets().projection(0).outer, Point(0, 0)), Certainty::Outside);
  for (DepartureMethod method : {DepartureMethod::SeeWhileLeaving, DepartureMethod::TurnOnTheSpot})
    for (bool layers : {false, true}) {
      const LegQuery q{0, 2, 12, method, 0, std::nullopt};
      const LegLink leg = layers ? LegLink(leg_layers(scene, q)) : leg_link(scene, q);
      ASSERT_FALSE(leg.departure->is_empty());
      // Neither the departure landmark nor the other one, nor anything within the margin.
      for (const Vec2& l : {a, Vec2{-3, -4}})
        EXPECT_TRUE(geometry::intersection(leg.departure, square_around(l, margin * 0.999)).is_empty());
    }
}

TEST(Margin, AStartOnALandmarkIsNeverInsideBackf) {
  // No blind range: from the landmark's own position it is seen at once, before any goal.
  Map m = two_landmark_map();
  m.sensor.range_min_m = 0;
  m.start = {{{0, 0}}, 0};
  Scene scene(Problem(m, {4, 0.01}));
  for (long k = 0; k < scene.grid().count(); ++k) {
    LegQuery q;
    q.to = 1;
    q.cell = k;
    EXPECT_FALSE(leg_link(scene, q).start_inside) << "cell " << k;
  }
  // Away from A, B straight ahead: the start leg to B works.
  m.start = {{{12, 0}}, 0};
  Scene moved(Problem(m, {4, 0.01}));
  bool some = false;
  for (long k = 0; k < moved.grid().count() && !some; ++k) {
    LegQuery q;
    q.to = 1;
    q.cell = k;
    some = leg_link(moved, q).start_inside;
  }
  EXPECT_TRUE(some);
}

TEST(Margin, AStartThatSeesAForbiddenLandmarkHasNoLinkInTheFullComputation) {
  // C stands 7 m from the start, towards B: at the headings that see it at once, the quick
  // point test rejects the start's leg to B, and the full computation (every G_j over the
  // whole leg box) must agree that BACKF does not hold the start.
  Map m = two_landmark_map();
  m.landmarks.push_back({"C", {{-25, -25}}, 0});
  Scene scene(Problem(m, {4, 0.01}));
  int rejected = 0;
  for (long k = 0; k < scene.grid().count(); ++k) {
    LegQuery q;
    q.to = scene.target_index();
    q.cell = k;
    if (!start_sees_a_forbidden_landmark(scene, q)) continue;
    ++rejected;
    EXPECT_FALSE(leg_layers(scene, q).start_inside) << "cell " << k;
    EXPECT_FALSE(leg_link(scene, q).start_inside) << "cell " << k;
  }
  EXPECT_GT(rejected, 0) << "the start must see C at some heading, or this test proves nothing";
  EXPECT_LT(rejected, scene.grid().count());
}

TEST(Departure, LinkSetsEarlyExitAgreesWithTheFullComputation) {
  const Map m = two_landmark_map();
  Scene scene(Problem(m, {4, 0.01}));
  const LegLink fast = leg_link(scene, {0, 1, 12, DepartureMethod::SeeWhileLeaving, 0, std::nullopt});
  const LegLayers full = leg_layers(scene, {0, 1, 12, DepartureMethod::SeeWhileLeaving, 0, std::nullopt});
  EXPECT_TRUE(geometry::symmetric_difference(fast.departure, full.departure).is_empty());
  // A relocation error shrinks the link set.
  const LegLink eroded = leg_link(scene, {0, 1, 12, DepartureMethod::SeeWhileLeaving, 0.5, std::nullopt});
  EXPECT_TRUE(is_subset(eroded.departure, full.departure));
  EXPECT_LT(area_approx(eroded.departure), area_approx(full.departure));
}

TEST(Departure, AnAreaToBeatOnlyStopsHeadingsThatCannotBeatIt) {
  const Map m = two_landmark_map();
  Scene scene(Problem(m, {4, 0.01}));
  const LegQuery q{0, 1, 12, DepartureMethod::SeeWhileLeaving, 0, std::nullopt};
  const LegLink plain = leg_link(scene, q);
  ASSERT_FALSE(plain.departure->is_empty());
  const FT area = geometry::area(plain.departure);
  // The doubles' bound (inflated for its rounding, as the branch and bound takes it) holds
  // the link's area.
  const FT bound(link_area_bound(scene, q) * (1 + 1e-9));
  EXPECT_GT(bound, area);
  // Below the link's area: the same set. At the bound: nothing (it stops at once). In
  // between: the same set or nothing, never another set.
  const LegLink below = leg_link(scene, q, area * FT(0.999));
  EXPECT_TRUE(geometry::symmetric_difference(below.departure, plain.departure).is_empty());
  EXPECT_TRUE(leg_link(scene, q, bound).departure->is_empty());
  for (const FT& to_beat : {area, (area + bound) / 2}) {
    const InnerSet d = leg_link(scene, q, to_beat).departure;
    EXPECT_TRUE(d->is_empty() || geometry::symmetric_difference(d, plain.departure).is_empty());
  }
}

TEST(Problem, TheDefaultToleranceScalesWithTheSonarsRange) {
  Map m = two_landmark_map();
  m.sensor.range_max_m = 15;
  EXPECT_EQ(Problem(m, Resolution{}).tol_m(), kDefaultTol_m);  // the paper's sonar
  m.sensor.range_max_m = 120;
  const Problem imaging(m, Resolution{});
  EXPECT_DOUBLE_EQ(imaging.tol_m(), 120.0 / 1500);
  EXPECT_EQ(*imaging.resolution().tol_m, imaging.tol_m());
  EXPECT_EQ(Problem(m, {2.5, 0.01}).tol_m(), 0.01);  // a given tolerance stays
  // So an arc has about as many vertices whatever the range: a 15 m and a 120 m sector
  // (the same aperture) at their defaults are within a few vertices of each other.
  auto vertices_at_default = [&](double range_m) {
    Map map = two_landmark_map();
    map.sensor.range_max_m = range_m;
    const Problem p(map, Resolution{});
    const auto slice = registration::registration_slice(map.sensor, map.landmarks[0], {0, 5}, p.tol_m());
    return static_cast<double>(slice.outer->arrangement().number_of_vertices());
  };
  const double short_range = vertices_at_default(15), long_range = vertices_at_default(120);
  EXPECT_NEAR(long_range / short_range, 1, 0.25) << short_range << " vs " << long_range;
}

TEST(Departure, PruningNeverRejectsAWorkingHeading) {
  Map m = two_landmark_map();
  m.target().shape = {{30, 35}};  // 46 m away: far enough for the disk test to prune
  const HeadingGrid grid(mpq_class(5, 2), 5);
  Scene scene(Problem(m, {2.5, 0.01}));
  int kept = 0;
  for (long k = 0; k < grid.count(); ++k) {
    const bool may = heading_may_link(scene, 0, 1, k);
    kept += may;
    if (!may) {
      EXPECT_TRUE(
          leg_link(scene, {0, 1, k, DepartureMethod::TurnOnTheSpot, 0, std::nullopt}).departure->is_empty())
          << k;
    }
  }
  EXPECT_LT(kept, grid.count());
}

}  // namespace
}  // namespace revisit::motion

namespace revisit::motion {
namespace {

/// True when p lies in the convex counter-clockwise ring (doubles, boundary included).
bool in_convex(const std::vector<Vec2>& ring, const Vec2& p) {
  if (ring.size() < 3) return false;
  for (std::size_t i = 0; i < ring.size(); ++i) {
    const Vec2 a = ring[i], b = ring[(i + 1) % ring.size()];
    if ((b.x - a.x) * (p.y - a.y) - (b.y - a.y) * (p.x - a.x) < 0) return false;
  }
  return true;
}

Map mixed_map() {
  Map m = two_landmark_map();
  m.landmarks.push_back({"E", {{5, -9}}, 0.7});
  m.landmarks.push_back({"F", {{-17.25, 3.125}}, 0.7});
  m.landmarks.push_back({"P", {{20, 0}, {24, 0}, {24, 3}, {22, 1}, {20, 3}}, 0.3});
  return m;
}

TEST(Scene, PolygonSlicesShareTheirSectorsOnlyAtTheSamePositionError) {
  // The polygons' slices over a span are sums with the span's sectors, kept once per span and
  // position error: two polygons with the same error share them, one with another error must
  // not (its sectors are eroded and dilated by its own). Each slice must be exactly the direct
  // construction, in either order of first use.
  Map m = mixed_map();
  m.landmarks.push_back({"Q", {{-20, 10}, {-16, 10}, {-18, 13}}, 0.3});
  m.landmarks.push_back({"R", {{0, 20}, {3, 20}, {3, 22}, {0, 22}}, 1.5});
  const HeadingGrid grid(mpq_class(5, 2), 5);
  Scene scene(Problem(m, {2.5, 0.01}));
  auto same = [](const PolygonSet& a, const PolygonSet& b) {
    return geometry::symmetric_difference(a, b).is_empty();
  };
  for (long k : {3L, 3L + grid.count() / 2, 40L})
    for (int i = scene.landmark_count() - 1; i >= 0; --i) {
      const Landmark& l = scene.landmark(i);
      if (l.is_point()) continue;
      const auto direct = registration::registration_slice(m.sensor, l, grid.cell(k), 0.01);
      const auto& slice = scene.sets().slice(i, k);
      EXPECT_TRUE(same(slice.inner, direct.inner)) << l.id << " " << k;
      EXPECT_TRUE(same(slice.outer, direct.outer)) << l.id << " " << k;
    }
}

TEST(Scene, PrototypesAreTheDirectConstructionsTranslatedAndTurned) {
  // Point landmarks share their sets up to a translation (per position error), and a cell of
  // the grid's second, third or fourth quarter takes the sets of the first quarter's cell
  // turned by 90°, 180° or 270°. They must be exactly those sets built at the origin, turned
  // and translated, and still inner and outer sets for their own cell: between the direct
  // construction's inner and outer slices of that cell (a turn the wrong way, or by the wrong
  // number of cells, gives another cell's slice and leaves them).
  const Map m = mixed_map();
  const HeadingGrid grid(mpq_class(5, 2), 5);
  const long quarter = grid.count() / 4;
  Scene scene(Problem(m, {2.5, 0.01}));
  for (int i = 0; i < scene.landmark_count(); ++i) {
    const Landmark& l = scene.landmark(i);
    if (!l.is_point()) continue;
    Landmark at_origin = l;
    at_origin.shape = {Vec2{0, 0}};
    const Vector offset = geometry::exact_point(l.shape.front()) - Point(0, 0);
    for (long k : {0L, 17L, 35L, 36L, 71L, 100L, 143L}) {
      const int turns = static_cast<int>(k / quarter);
      const long base = k % quarter;
      auto placed = [&](const PolygonSet& s) {
        return geometry::translated(geometry::rotated_quarter_turns(s, turns), offset);
      };
      auto same = [](const PolygonSet& a, const PolygonSet& b) {
        return geometry::symmetric_difference(a, b).is_empty();
      };
      const auto direct = registration::registration_slice(m.sensor, at_origin, grid.cell(base), 0.01);
      const auto& slice = scene.sets().slice(i, k);
      EXPECT_TRUE(same(slice.inner, placed(direct.inner))) << i << " " << k;
      EXPECT_TRUE(same(slice.outer, placed(direct.outer))) << i << " " << k;
      const auto own = registration::registration_slice(m.sensor, l, grid.cell(k), 0.01);
      EXPECT_TRUE(is_subset(slice.inner, own.outer)) << i << " " << k;
      EXPECT_TRUE(is_subset(own.inner, slice.outer)) << i << " " << k;

      const PolygonSet back = strong_backprojection(direct.inner, grid.cell(base), scene.reach());
      EXPECT_TRUE(same(scene.sets().goal_back(i, k), placed(back))) << i << " " << k;
      const PolygonSet region = front_region(direct.inner, grid.cell(base), scene.reach(), scene.margin_m());
      // Within a box that holds it all, the whole region; within a smaller box, the region
      // clipped to it (moved at the origin: its sides a rounding outward at most).
      const PolygonSet placed_region = placed(region);
      const Box everywhere = scene.domain().grown(2 * scene.reach().length_m);
      EXPECT_TRUE(same(scene.sets().front_region_within(i, k, everywhere), placed_region)) << i << " " << k;
      // Around a vertex of the region, so that the box meets it.
      const Point corner = placed_region.arrangement().vertices_begin()->point();
      const double cx = CGAL::to_double(corner.x()), cy = CGAL::to_double(corner.y());
      const Box near = Box::corners(cx - 2.3, cy - 1.7, cx + 1.9, cy + 2.9);
      const PolygonSet within = scene.sets().front_region_within(i, k, near);
      EXPECT_FALSE(within.is_empty()) << i << " " << k;
      auto box_of = [](const Box& b) {
        return PolygonSet(geometry::box_polygon(FT(b.xmin), FT(b.ymin), FT(b.xmax), FT(b.ymax)));
      };
      EXPECT_TRUE(is_subset(geometry::intersection(placed_region, box_of(near)), within)) << i << " " << k;
      EXPECT_TRUE(is_subset(within, geometry::intersection(placed_region, box_of(near.grown(1e-9)))))
          << i << " " << k;

      // The departure set is the intersection of the (turned) slices over the cone, and
      // inside the intersection of the cell's own outer slices.
      PolygonSet dep = scene.sets().slice(i, k).inner;
      PolygonSet dep_outer = own.outer;
      for (long j : grid.cone_cells(k)) {
        dep = geometry::intersection(dep, scene.sets().slice(i, j).inner);
        dep_outer = geometry::intersection(
            dep_outer, registration::registration_slice(m.sensor, l, grid.cell(j), 0.01).outer);
      }
      const InnerSet& departure = scene.sets().departure(i, k, DepartureMethod::SeeWhileLeaving);
      EXPECT_TRUE(same(departure, dep)) << i << " " << k;
      EXPECT_FALSE(departure->is_empty()) << i << " " << k;
      EXPECT_TRUE(is_subset(departure, dep_outer)) << i << " " << k;
    }
  }
}

TEST(HeadingGrid, InACurrentTheCoursesWidenByTheDriftInWholeCellsAndTheSonarKeepsTheCone) {
  // α = 5° on cells of 2.5°: the cone is cells k0 … k0 + 3. A drift of 3° rounds up to b = 2
  // cells: courses k0 − 2 … k0 + 5, each with the cone cells within 2 of it.
  const HeadingGrid still(mpq_class(5, 2), 5);
  const HeadingGrid drift(mpq_class(5, 2), 5, 3.0);
  EXPECT_EQ(still.drift_cells(), 0);
  EXPECT_EQ(drift.drift_cells(), 2);
  // Exactly one cell's worth rounds to one cell, a hair more to two.
  EXPECT_EQ(HeadingGrid(mpq_class(5, 2), 5, 2.5).drift_cells(), 1);
  EXPECT_EQ(HeadingGrid(mpq_class(5, 2), 5, 2.5000001).drift_cells(), 2);
  for (long k : {0L, 7L, 143L}) {
    const std::vector<long> cone = still.cone_cells(k);
    const std::vector<CourseCell> calm = still.course_cells(k);
    ASSERT_EQ(calm.size(), cone.size());
    for (std::size_t i = 0; i < cone.size(); ++i) {
      EXPECT_EQ(calm[i].cell, cone[i]);
      EXPECT_EQ(calm[i].sensor.first, cone[i]);
      EXPECT_EQ(calm[i].sensor.count, 1);
    }
    const long k0 = cone.front();
    const std::vector<CourseCell> courses = drift.course_cells(k);
    // Cells k0 − 2 … k0 + 5, the two with the whole cone as their span (k0 + 1, k0 + 2) merged.
    ASSERT_EQ(courses.size(), cone.size() + 3);
    EXPECT_EQ(courses.front().cell, k0 - 2);
    EXPECT_EQ(courses.back().cell, cone.back() + 2);
    long covered = 0;
    for (std::size_t i = 0; i < courses.size(); ++i) {
      covered += courses[i].count;
      if (i > 0) EXPECT_EQ(courses[i].cell, courses[i - 1].cell + courses[i - 1].count);
    }
    EXPECT_EQ(covered, static_cast<long>(cone.size()) + 4);
    EXPECT_EQ(courses[3].cell, k0 + 1);
    EXPECT_EQ(courses[3].count, 2);
    EXPECT_EQ(drift.courses(courses[3]).hi_deg, drift.cell(k0 + 2).hi_deg);
    // The widened cone is exactly [θd − α − 3°, θd + α + 3°]: its first and last course cells
    // are clipped to it, the others are whole cells.
    const mpq_class theta = drift.commanded_deg(k);
    EXPECT_EQ(drift.courses(courses.front()).lo_deg, theta - 8);
    EXPECT_EQ(drift.courses(courses.front()).hi_deg, drift.cell(k0 - 2).hi_deg);
    EXPECT_EQ(drift.courses(courses.back()).hi_deg, theta + 8);
    EXPECT_EQ(drift.courses(courses.back()).lo_deg, drift.cell(cone.back() + 2).lo_deg);
    for (std::size_t i = 1; i + 1 < courses.size(); ++i)
      EXPECT_EQ(drift.courses(courses[i]).lo_deg, drift.cell(courses[i].cell).lo_deg);
    for (const CourseCell& c : courses) {
      // Every heading of the cone within b cells of the course cells, and no other.
      const long lo = std::max(c.cell - 2, k0), hi = std::min(c.cell + c.count - 1 + 2, cone.back());
      EXPECT_EQ(c.sensor.first, lo) << c.cell;
      EXPECT_EQ(c.sensor.count, hi - lo + 1) << c.cell;
    }
  }
}

TEST(HeadingGrid, InAStrongCurrentNoCourseCellIsWiderThanTheWidestGridCell) {
  // β = 70° (a current of 0.94·v_min): 36 course cells on each side share the whole cone as
  // their span, but are merged into cells of at most 45°, and together cover the widened cone.
  const HeadingGrid grid(mpq_class(5, 2), 5, 70.0);
  const std::vector<CourseCell> courses = grid.course_cells(0);
  mpq_class covered = 0;
  for (const CourseCell& c : courses) {
    const registration::HeadingCell h = grid.courses(c);
    EXPECT_LE(h.hi_deg - h.lo_deg, 45);
    EXPECT_GT(h.hi_deg - h.lo_deg, 0);
    covered += h.hi_deg - h.lo_deg;
  }
  EXPECT_EQ(covered, 2 * 5 + 2 * 70);
}

TEST(Motion, TheDriftAngleIsNeverBelowTheTruthAndACurrentAtTheSlowestSpeedIsRefused) {
  Motion m;
  m.speed_mps = 1;
  m.speed_error = 0.1;
  EXPECT_EQ(m.drift_deg(), 0);
  m.current_mps = 0.2;
  EXPECT_GE(m.drift_deg(), std::asin(0.2 / 0.9) * 180 / M_PI);
  EXPECT_LT(m.drift_deg(), std::asin(0.2 / 0.9) * 180 / M_PI + 1e-9);
  EXPECT_DOUBLE_EQ(m.slowest_ground_speed_mps(), 0.7);
  EXPECT_DOUBLE_EQ(m.fastest_ground_speed_mps(), 1.3);
  EXPECT_NO_THROW(check_current_mps(m));
  for (double bad : {0.9, 1.5, -0.1, std::nan("")}) {
    m.current_mps = bad;
    EXPECT_THROW(check_current_mps(m), Error) << bad;
  }
}

TEST(Scene, InACurrentTheCourseSetsAreTheDirectConstructionsOverTheSensorSpans) {
  // The prototypes of a course cell (BACK, front region) are built from the slice over its
  // sensor span and the backprojection over its courses, at the origin, and shared by
  // translation and quarter turns: they must be exactly those constructions, placed. The
  // commanded cells are chosen so that every course cell and span lies in one quarter.
  Map m = mixed_map();
  m.motion.speed_error = 0.1;
  m.motion.current_mps = 0.1;  // β = 6.4°: three cells of 2.5°
  Scene scene(Problem(m, {2.5, 0.01}));
  const HeadingGrid& grid = scene.grid();
  ASSERT_EQ(grid.drift_cells(), 3);
  const long quarter = grid.count() / 4;
  auto same = [](const PolygonSet& a, const PolygonSet& b) {
    return geometry::symmetric_difference(a, b).is_empty();
  };
  for (int i = 0; i < scene.landmark_count(); ++i) {
    const Landmark& l = scene.landmark(i);
    if (!l.is_point()) continue;
    Landmark at_origin = l;
    at_origin.shape = {Vec2{0, 0}};
    const Vector offset = geometry::exact_point(l.shape.front()) - Point(0, 0);
    for (long k : {12L, 48L, 120L}) {
      const int turns = static_cast<int>(k / quarter);
      auto placed = [&](const PolygonSet& set) {
        return geometry::translated(geometry::rotated_quarter_turns(set, turns), offset);
      };
      const std::vector<CourseCell> courses = grid.course_cells(k);
      ASSERT_EQ(courses.front().cell / quarter, turns);
      ASSERT_EQ(courses.back().cell / quarter, turns);
      for (const CourseCell& c : courses) {
        const CellSpan base_span{c.sensor.first - turns * quarter, c.sensor.count};
        CourseCell base = c;
        base.cell -= turns * quarter;
        base.sensor.first -= turns * quarter;
        const registration::HeadingCell base_courses = grid.courses(base);
        const auto direct = registration::registration_slice(m.sensor, at_origin, grid.span(base_span), 0.01);
        EXPECT_TRUE(same(scene.sets().slice(i, c.sensor).inner, placed(direct.inner))) << i << " " << c.cell;
        EXPECT_TRUE(same(scene.sets().slice(i, c.sensor).outer, placed(direct.outer))) << i << " " << c.cell;
        EXPECT_TRUE(same(scene.sets().goal_back(i, c),
                         placed(strong_backprojection(direct.inner, base_courses, scene.reach()))))
            << i << " " << c.cell;
        EXPECT_TRUE(
            same(scene.sets().front_region_within(i, c, scene.domain().grown(2 * scene.reach().length_m)),
                 placed(front_region(direct.inner, base_courses, scene.reach(), scene.margin_m()))))
            << i << " " << c.cell;
        EXPECT_TRUE(same(scene.sets().outer_slice(i, c.sensor), placed(direct.outer))) << i << " " << c.cell;
        // And certified for the landmark itself: between its own inner and outer slices.
        const auto own = registration::registration_slice(m.sensor, l, grid.span(c.sensor), 0.01);
        EXPECT_TRUE(is_subset(scene.sets().slice(i, c.sensor).inner, own.outer)) << i << " " << c.cell;
        EXPECT_TRUE(is_subset(own.inner, scene.sets().slice(i, c.sensor).outer)) << i << " " << c.cell;
      }
    }
  }
}

TEST(Departure, InACurrentPruningNeverRejectsAWorkingHeadingAndTheLinksShrink) {
  Map m = two_landmark_map();
  Map wet = m;
  wet.motion.speed_error = 0.1;
  wet.motion.current_mps = 0.1;
  Scene calm(Problem(m, {2.5, 0.01}));
  Scene scene(Problem(wet, {2.5, 0.01}));
  int links = 0;
  for (long k = 0; k < scene.grid().count(); ++k) {
    const LegQuery q{0, 1, k, DepartureMethod::SeeWhileLeaving, 0, std::nullopt};
    const InnerSet d = leg_link(scene, q).departure;
    if (!heading_may_link(scene, 0, 1, k) || link_area_bound(scene, q) <= 0) EXPECT_TRUE(d->is_empty()) << k;
    if (d->is_empty()) continue;
    ++links;
    // More courses, wider sensor spans: every link in a current is a link in still water.
    EXPECT_TRUE(is_subset(d, leg_link(calm, q).departure)) << k;
    // And it is the full computation's.
    EXPECT_TRUE(geometry::symmetric_difference(d.get(), leg_layers(scene, q).departure.get()).is_empty())
        << k;
  }
  EXPECT_GT(links, 0);
}

TEST(Scene, OnAGridOfHalfTurnsTheTurnedSlicesAreCertifiedForTheirCells) {
  // 18 cells of 20°: 90° is not a whole number of cells, so the second half of the turn
  // takes the first half's sets turned by 180°.
  const Map m = mixed_map();
  const HeadingGrid grid(20, 5);
  Scene scene(Problem(m, {20, 0.01}));
  for (int i = 0; i < scene.landmark_count(); ++i) {
    if (!scene.landmark(i).is_point()) continue;
    for (long k = 0; k < grid.count(); k += 4) {
      const auto own = registration::registration_slice(m.sensor, scene.landmark(i), grid.cell(k), 0.01);
      const auto& slice = scene.sets().slice(i, k);
      EXPECT_FALSE(slice.inner->is_empty()) << i << " " << k;
      EXPECT_TRUE(is_subset(slice.inner, own.outer)) << i << " " << k;
      EXPECT_TRUE(is_subset(own.inner, slice.outer)) << i << " " << k;
    }
  }
}

TEST(Bounds, SeenCoresLieInsideTheStartsThatMaySeeTheLandmark) {
  // The cores are counter-clockwise, simple, inside the exact starts-seen sets by far more
  // than a double's rounding (by 1e-4 rad next to the apex: 1 µm with no blind range; a
  // centimetre elsewhere), and cover most of the reversed footprint they stand for
  // (h·(Rmax² − Rmin²)); a beam of 180° has none.
  for (const Sensor& sensor : {Sensor{2, 15, 20}, Sensor{1, 100, 65}, Sensor{0, 15, 30}, Sensor{1, 15, 90}}) {
    Map m = mixed_map();
    m.sensor = sensor;
    Scene scene(Problem(m, {2.5, 0.01}));
    for (int i = 0; i < scene.landmark_count(); ++i)
      for (long k : {0L, 13L, 36L, 77L, 143L}) {
        const std::vector<Vec2>& core = scene.bounds().seen_core(i, k);
        if (sensor.half_aperture_deg >= 90) {
          EXPECT_TRUE(core.empty());
          continue;
        }
        Polygon p;
        for (const Vec2& v : core) p.push_back(geometry::exact_point(v));
        ASSERT_TRUE(p.is_simple()) << i << " " << k;
        ASSERT_EQ(p.orientation(), CGAL::COUNTERCLOCKWISE) << i << " " << k;
        EXPECT_TRUE(is_subset(geometry::dilate_square(PolygonSet(p), 1e-7), scene.sets().seen_at_start(i, k)))
            << scene.landmark(i).id << " " << k << " range " << sensor.range_max_m;
        const double h = sensor.half_aperture_deg * M_PI / 180;
        const double footprint =
            h * (sensor.range_max_m * sensor.range_max_m - sensor.range_min_m * sensor.range_min_m);
        EXPECT_GT(CGAL::to_double(p.area()), 0.8 * footprint) << i << " " << k;
      }
  }
}

TEST(Bounds, ForbiddenLandmarksAreCachedPerLegBoxToo) {
  // The same (from, to) with another box: the cache must not answer with the first box's list.
  Map m = mixed_map();
  Scene scene(Problem(m, {2.5, 0.01}));
  const int to = scene.target_index();
  const Box whole = scene.domain();
  const Box around_start = {-31, -29, -31, -29};  // the start (−30, −30): no landmark reaches it
  const std::vector<int> everything = scene.bounds().leg_forbidden(std::nullopt, to, whole);
  EXPECT_EQ(everything.size(), static_cast<std::size_t>(scene.landmark_count() - 1));
  EXPECT_TRUE(scene.bounds().leg_forbidden(std::nullopt, to, around_start).empty());
  EXPECT_EQ(scene.bounds().leg_forbidden(std::nullopt, to, whole), everything);
}

TEST(Bounds, TheBoundLessStartsHoldsEveryDepartureSetAndRejectsHeadings) {
  // Where the cores cut link_area_bound, the full computation (every G_j over the whole leg
  // box, no bound or filter) must still find a departure set no larger than the cut bound; and
  // with a 130° beam over landmarks 10–25 m apart the cut must matter: some headings are
  // rejected outright and more bounded tighter.
  Map m = mixed_map();
  m.sensor = {1, 40, 65};
  Scene scene(Problem(m, {2.5, 0.01}));
  int compared = 0, cut = 0, rejected = 0;
  for (int from = 0; from < scene.landmark_count(); ++from) {
    if (!scene.landmark(from).is_point() || from == scene.target_index()) continue;
    int compared_here = 0;
    for (long k = 0; k < scene.grid().count(); ++k) {
      const LegQuery q{from, scene.target_index(), k, DepartureMethod::SeeWhileLeaving, 0, std::nullopt};
      const double plain = link_area_bound(scene, q);
      if (plain <= 0) continue;
      const LegLink link = leg_link(scene, q);
      const double bound = link_area_bound_less_starts(scene, q, link.forbidden_landmarks);
      EXPECT_LE(bound, plain);
      if (!(bound < 0.99 * plain)) continue;
      ++cut;
      rejected += bound <= 0;
      if (compared_here >= 12 || k % 3 != 0) continue;
      ++compared_here;
      ++compared;
      const LegLayers full = leg_layers(scene, q);
      EXPECT_LE(geometry::area(full.departure), FT(bound * (1 + 1e-9)))
          << scene.landmark(from).id << " heading cell " << k;
    }
  }
  EXPECT_GT(rejected, 0);
  EXPECT_GT(cut, rejected);
  EXPECT_GT(compared, 10);
}

/// The exact region of written doubles (outer minus holes).
PolygonSet region_of(const PlainPolygonSet& written) {
  PolygonSet r;
  for (const PlainPolygon& p : written) {
    PolygonSet part(geometry::make_polygon(p.outer));
    for (const auto& h : p.holes) part.difference(PolygonSet(geometry::make_polygon(h)));
    r.join(part);
  }
  return r;
}

TEST(WrittenSets, TheCertifiedSnapToDoublesKeepsInnerInsideAndOuterAroundForEveryKind) {
  // What the planner writes (plan.json's departure polygons, every layer) is snapped to
  // doubles — a dyadic grid — inward for inner sets (to_plain_inside) and outward for outer
  // ones (to_plain_around), each checked exactly. For the paper's sonar and an imaging sonar,
  // over sectors, slices, BACK, WBACK and departure sets: written inner ⊆ exact inner ⊆ exact
  // outer ⊆ written outer (empty differences), every written inner vertex strictly inside its
  // exact set, and next to nothing lost (a component dropped would show in the area).
  for (const Sensor& sensor : {Sensor{2, 15, 20}, Sensor{1, 100, 65}}) {
    Map m = mixed_map();
    m.sensor = sensor;
    Scene scene(Problem(m, {2.5, 0.01}));
    int inner_sets = 0, outer_sets = 0;
    auto lost_is_small = [](const PolygonSet& written, const PolygonSet& exact) {
      const double a = area_approx(exact);
      return std::abs(area_approx(written) - a) <= 1e-3 + 1e-6 * a;
    };
    auto check_inner = [&](const InnerSet& s, const std::string& what) {
      if (s->is_empty()) return;
      const PlainPolygonSet written = geometry::to_plain_inside(s);
      const PolygonSet region = region_of(written);
      EXPECT_TRUE(geometry::difference(region, s).is_empty()) << what;
      for (const PlainPolygon& p : written)
        for (const Vec2& v : p.outer)
          EXPECT_EQ(locate(s, geometry::exact_point(v)), Certainty::Inside) << what;
      EXPECT_TRUE(lost_is_small(region, s)) << what;
      ++inner_sets;
    };
    auto check_outer = [&](const OuterSet& s, const std::string& what) {
      if (s->is_empty()) return;
      const PolygonSet region = region_of(geometry::to_plain_around(s));
      EXPECT_TRUE(geometry::difference(s, region).is_empty()) << what;
      EXPECT_TRUE(lost_is_small(region, s)) << what;
      ++outer_sets;
    };
    const double half = sensor.half_aperture_deg;
    for (long k : {0L, 23L, 50L, 101L}) {
      const registration::HeadingCell cell = scene.grid().cell(k);
      const std::string at = " range " + std::to_string(sensor.range_max_m) + " cell " + std::to_string(k);
      const auto sector = geometry::annular_sector(sensor.range_min_m, sensor.range_max_m, cell.lo_deg - half,
                                                   cell.hi_deg + half, 0.01);
      check_inner(sector.inner, "sector" + at);
      check_outer(sector.outer, "sector" + at);
      EXPECT_TRUE(is_subset(sector.inner, sector.outer));
      for (int i = 0; i < scene.landmark_count(); ++i) {
        const std::string of = " of " + scene.landmark(i).id + at;
        const auto& slice = scene.sets().slice(i, k);
        check_inner(slice.inner, "slice" + of);
        check_outer(slice.outer, "slice" + of);
        EXPECT_TRUE(is_subset(slice.inner, slice.outer)) << of;
        check_inner(scene.sets().goal_back(i, k), "BACK" + of);
        check_outer(weak_backprojection(slice.outer, cell, scene.reach(), scene.margin_m()), "WBACK" + of);
        check_inner(scene.sets().departure(i, k, DepartureMethod::SeeWhileLeaving), "departure" + of);
      }
    }
    // Not vacuous: every kind was there to check, for every landmark.
    EXPECT_GE(inner_sets, 4 * (1 + 2 * scene.landmark_count()));
    EXPECT_GE(outer_sets, 4 * (1 + 2 * scene.landmark_count()));
  }
}

TEST(Scene, DoubleHullsHoldTheirSlices) {
  // The quick rejections and selections stand on these convex supersets in doubles.
  const Map m = mixed_map();
  const HeadingGrid grid(mpq_class(5, 2), 5);
  Scene scene(Problem(m, {2.5, 0.01}));
  for (int i = 0; i < scene.landmark_count(); ++i)
    for (long k = 0; k < grid.count(); k += 7) {
      for (const PlainPolygon& p : geometry::to_plain(scene.sets().slice(i, k).inner))
        for (const Vec2& v : p.outer)
          EXPECT_TRUE(in_convex(scene.bounds().slice_hull(i, k), v)) << scene.landmark(i).id << " " << k;
      int beyond_inner_hull = 0;
      for (const PlainPolygon& p : geometry::to_plain(scene.sets().slice(i, k).outer))
        for (const Vec2& v : p.outer) {
          EXPECT_TRUE(in_convex(scene.bounds().outer_slice_hull(i, k), v))
              << scene.landmark(i).id << " " << k;
          beyond_inner_hull += !in_convex(scene.bounds().slice_hull(i, k), v);
        }
      // Not vacuous: the inner slice's hull is tight enough to miss the outer slice.
      EXPECT_GT(beyond_inner_hull, 0) << scene.landmark(i).id << " " << k;
    }
}

TEST(Scene, EmptiedCachesGiveTheSameLinks) {
  Map m = two_landmark_map();
  m.landmarks.push_back({"E", {{5, -9}}, 0.7});  // behind the leg: seen, not in the way
  Scene scene(Problem(m, {4, 0.01}));
  const int b = scene.target_index();
  const LegLink before = leg_link(scene, {0, b, 12, DepartureMethod::SeeWhileLeaving, 0, std::nullopt});
  ASSERT_FALSE(before.departure->is_empty());
  ASSERT_GT(scene.sets().cached_sets(), 0u);
  scene.sets().trim(0);
  EXPECT_EQ(scene.sets().cached_sets(), 0u);
  const LegLink after = leg_link(scene, {0, b, 12, DepartureMethod::SeeWhileLeaving, 0, std::nullopt});
  EXPECT_TRUE(geometry::symmetric_difference(before.departure, after.departure).is_empty());
}

TEST(Scene, TrimmingEvictsTheLeastRecentlyUsedSetsAndKeepsThePrototypes) {
  Map m = two_landmark_map();
  Scene scene(Problem(m, {2.5, 0.01}));
  for (long k = 0; k < 10; ++k) scene.sets().slice(0, k);
  const std::size_t after_prototypes_and_slices = scene.sets().cached_bytes();
  scene.sets().slice(0, 0);  // the most recently used now; cell 1 is the least recently used
  // Over budget by one byte: evicts the oldest down to 3/4 of the budget.
  EXPECT_GT(scene.sets().trim(after_prototypes_and_slices - 1), 0u);
  EXPECT_LE(scene.sets().cached_bytes(), (after_prototypes_and_slices - 1) / 4 * 3);
  EXPECT_TRUE(scene.sets().slice_is_cached(0, 0));
  EXPECT_FALSE(scene.sets().slice_is_cached(0, 1));
  EXPECT_GT(scene.sets().cached_sets(), 0u) << "not everything: only down to 3/4 of the budget";
  // Within budget: nothing happens.
  const std::size_t now = scene.sets().cached_bytes();
  EXPECT_EQ(scene.sets().trim(now), 0u);
  EXPECT_EQ(scene.sets().cached_bytes(), now);
  // A budget below the prototypes' bytes evicts every slice but keeps the prototypes (they
  // are what the slices of point landmarks are translated from).
  scene.sets().trim(1);
  EXPECT_EQ(scene.sets().cached_sets(), 0u);
  EXPECT_GT(scene.sets().cached_bytes(), 0u);
  // Evicted slices come back identical.
  const InOut<PolygonSet> again = scene.sets().slice(0, 1);
  Scene fresh(Problem(m, {2.5, 0.01}));
  EXPECT_TRUE(geometry::symmetric_difference(again.inner, fresh.sets().slice(0, 1).inner).is_empty());
  EXPECT_TRUE(geometry::symmetric_difference(again.outer, fresh.sets().slice(0, 1).outer).is_empty());
}

TEST(Scene, ReachBoxesHoldEverySliceAndProjection) {
  Map m = two_landmark_map();
  m.landmarks.push_back({"E", {{5, -9}}, 0.7});
  m.landmarks.push_back({"P", {{20, 0}, {24, 0}, {24, 3}, {22, 1}, {20, 3}}, 0.3});
  for (double tol : {0.01, 0.3}) {
    Scene scene(Problem(m, {2.5, tol}));
    for (int i = 0; i < scene.landmark_count(); ++i) {
      const auto& b = scene.bounds().reach_box(i);
      const PolygonSet box(geometry::box_polygon(FT(b.xmin), FT(b.ymin), FT(b.xmax), FT(b.ymax)));
      EXPECT_TRUE(is_subset(scene.sets().projection(i).outer, box)) << scene.landmark(i).id;
      for (long k : {0L, 17L, 63L, 100L})
        EXPECT_TRUE(is_subset(scene.sets().slice(i, k).outer, box)) << scene.landmark(i).id;
    }
  }
}

}  // namespace
}  // namespace revisit::motion
