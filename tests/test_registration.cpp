// sensor and registration: the visibility area, registration slices over heading cells
// (point, polygon and uncertain landmarks) and the 2-D projection A2D, each checked against
// the raw definition of eq. 3 on random poses.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "raw_sensor.h"
#include "revisit/geometry/polygon_ops.h"
#include "revisit/geometry/shapes.h"
#include "revisit/registration/registration.h"
#include "revisit/sensor/visibility.h"

namespace revisit::registration {
namespace {

using geometry::area_approx;
using geometry::is_subset;
using geometry::locate;
using testing::P2;
using testing::Real;

constexpr double kPi = 3.14159265358979323846;
const Sensor kSensor{2, 15, 20};  // the paper's §V sonar

Landmark point_landmark(double x, double y, double error = 0) { return {"P", {{x, y}}, error}; }
Landmark star() { return {"star", {{0, 0}, {3, 1}, {6, 0}, {5, 3}, {6, 6}, {3, 5}, {0, 6}, {1, 3}}, 0}; }
Landmark c_shape() { return {"C", {{0, 0}, {6, 0}, {6, 2}, {2, 2}, {2, 4}, {6, 4}, {6, 6}, {0, 6}}, 0}; }

TEST(Visibility, PaperFigure2AreaIsBracketed) {
  const Sensor s{4, 20, 20};
  const auto v = sensor::visibility_area(s, Point(0, 0), 0, 0.01);
  const double exact = (20.0 * 20 - 4 * 4) * 20 * kPi / 180;  // 134.041
  EXPECT_LE(area_approx(v.inner), exact);
  EXPECT_GE(area_approx(v.outer), exact);
  EXPECT_NEAR(exact, 134.041, 1e-3);
  EXPECT_TRUE(is_subset(v.inner, v.outer));
  // Translated to a pose: the apex region near the pose is not visible (Rmin).
  const auto w = sensor::visibility_area(s, Point(100, 50), 90, 0.01);
  EXPECT_EQ(locate(w.outer, Point(100, 52)), Certainty::Outside);
  EXPECT_EQ(locate(w.inner, Point(100, 60)), Certainty::Inside);
}

TEST(Visibility, RangeRingHasAHole) {
  const auto r = sensor::range_ring(kSensor, Point(5, 5), 0.01);
  EXPECT_EQ(locate(r.outer, Point(5, 5)), Certainty::Outside);
  EXPECT_EQ(locate(r.inner, Point(5, 15)), Certainty::Inside);
}

/// Samples headings over the cell (ends included) and checks, for random poses, that
/// a pose of P_in detects the landmark at every one, and a pose outside P_out at none.
void check_slice_against_definition(const Landmark& l, const HeadingCell& cell, double tol, int poses,
                                    unsigned seed) {
  const auto slice = registration_slice(kSensor, l, cell, tol);
  ASSERT_FALSE(slice.inner->is_empty());
  ASSERT_TRUE(is_subset(slice.inner, slice.outer));
  const auto box = *geometry::bounding_box(slice.outer);
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> ux(box.xmin - 1, box.xmax + 1), uy(box.ymin - 1, box.ymax + 1);
  const Real lo = cell.lo_deg.get_d() * testing::kPiL / 180;
  const Real hi = cell.hi_deg.get_d() * testing::kPiL / 180;
  constexpr int kHeadings = 50;
  int in_count = 0, out_count = 0;
  for (int i = 0; i < poses; ++i) {
    const Vec2 x{ux(rng), uy(rng)};
    const Point p = geometry::exact_point(x);
    const bool in = locate(slice.inner, p) == Certainty::Inside;
    const bool out = locate(slice.outer, p) == Certainty::Outside;
    if (!in && !out) continue;
    in_count += in;
    out_count += out;
    for (int k = 0; k <= kHeadings; ++k) {
      const Real theta = lo + (hi - lo) * k / kHeadings;
      const bool seen = testing::sees_landmark(kSensor, P2{x.x, x.y}, theta, l);
      if (in) {
        ASSERT_TRUE(seen) << "pose (" << x.x << ", " << x.y << ") in P_in misses at k=" << k;
      }
      if (out) {
        ASSERT_FALSE(seen) << "pose (" << x.x << ", " << x.y << ") outside P_out sees at k=" << k;
      }
    }
  }
  EXPECT_GT(in_count, poses / 50);
  EXPECT_GT(out_count, poses / 50);
}

TEST(RegistrationSlice, PointLandmarkMatchesTheDefinitionOn20000Poses) {
  check_slice_against_definition(point_landmark(3, -7), {mpq_class(175, 2), 90}, 0.01, 20000, 1);
}

TEST(RegistrationSlice, PointLandmarkAcrossTheDateLineOfAngles) {
  // A cell straddling ±180° internal (West) and one straddling 0°.
  check_slice_against_definition(point_landmark(0, 0), {mpq_class(1785, 10), mpq_class(1810, 10)}, 0.01, 5000,
                                 2);
  check_slice_against_definition(point_landmark(0, 0), {mpq_class(-5, 4), mpq_class(5, 4)}, 0.01, 5000, 3);
}

TEST(RegistrationSlice, StarLandmarkMatchesTheDefinition) {
  check_slice_against_definition(star(), {30, mpq_class(65, 2)}, 0.01, 5000, 4);
}

TEST(RegistrationSlice, CShapedLandmarkMatchesTheDefinition) {
  check_slice_against_definition(c_shape(), {-90, mpq_class(-175, 2)}, 0.01, 5000, 5);
}

TEST(RegistrationSlice, CellWiderThanTheApertureHasAnEmptyInnerSlice) {
  const auto slice = registration_slice(kSensor, point_landmark(0, 0), {0, 41}, 0.01);
  EXPECT_TRUE(slice.inner->is_empty());
  EXPECT_FALSE(slice.outer->is_empty());
}

TEST(RegistrationSlice, PositionErrorShrinksTheInnerAndGrowsTheOuter) {
  const HeadingCell cell{mpq_class(175, 2), 90};
  const auto exact = registration_slice(kSensor, point_landmark(3, -7), cell, 0.01);
  const auto fuzzy = registration_slice(kSensor, point_landmark(3, -7, 0.5), cell, 0.01);
  EXPECT_TRUE(is_subset(fuzzy.inner, exact.inner));
  EXPECT_TRUE(is_subset(exact.outer, fuzzy.outer));
  EXPECT_LT(area_approx(fuzzy.inner), area_approx(exact.inner));
  EXPECT_FALSE(fuzzy.inner->is_empty());

  // Monte Carlo from the definition: a pose of the fuzzy P_in sees every possible true
  // position of the landmark at every heading of the cell.
  std::mt19937_64 rng(9);
  const auto box = *geometry::bounding_box(fuzzy.inner);
  std::uniform_real_distribution<double> ux(box.xmin, box.xmax), uy(box.ymin, box.ymax), unit(-1, 1);
  int checked = 0;
  for (int i = 0; i < 4000; ++i) {
    const Vec2 x{ux(rng), uy(rng)};
    if (locate(fuzzy.inner, geometry::exact_point(x)) != Certainty::Inside) continue;
    ++checked;
    for (int k = 0; k < 20; ++k) {
      Vec2 d{unit(rng), unit(rng)};
      const double n = std::hypot(d.x, d.y);
      if (k < 8)
        d = {std::cos(k * kPi / 4), std::sin(k * kPi / 4)};  // on the error circle
      else if (n > 1)
        continue;
      const Real theta = (87.5 + 2.5 * (k % 5) / 4) * testing::kPiL / 180;
      ASSERT_TRUE(testing::sees_point(kSensor, {x.x, x.y}, theta, {3 + 0.5 * d.x, -7 + 0.5 * d.y}));
    }
  }
  EXPECT_GT(checked, 100);
}

TEST(Projection2D, PointLandmarkIsTheRing) {
  const auto a = projection_2d(kSensor, point_landmark(10, 10), 0.01);
  const double exact = kPi * (15 * 15 - 2 * 2);
  EXPECT_LE(area_approx(a.inner), exact);
  EXPECT_GE(area_approx(a.outer), exact);
  EXPECT_EQ(locate(a.outer, Point(10, 10)), Certainty::Outside);
}

TEST(Projection2D, PolygonLandmarkKeepsItsHole) {
  // A 1 m triangle with Rmin = 2: positions near its centroid have every point of the
  // landmark closer than Rmin, so A2D has a hole there. Pinned because CGAL has had
  // Minkowski-sum hole bugs.
  const Landmark tri{"T", {{0, 0}, {1, 0}, {0, 1}}, 0};
  const auto a = projection_2d(kSensor, tri, 0.01);
  EXPECT_TRUE(is_subset(a.inner, a.outer));
  const Point centroid(FT(1) / 3, FT(1) / 3);
  EXPECT_EQ(locate(a.outer, centroid), Certainty::Outside);
  EXPECT_EQ(locate(a.inner, centroid), Certainty::Outside);
  std::vector<PolygonWithHoles> parts;
  a.inner->polygons_with_holes(std::back_inserter(parts));
  ASSERT_EQ(parts.size(), 1u);
  EXPECT_EQ(parts[0].number_of_holes(), 1u);

  // CGAL's own Minkowski sum with the holed ring agrees in the containment sense:
  // B ⊕ Ring_in ⊆ A2D_out and A2D_in ⊆ B ⊕ Ring_out, and keeps the hole too.
  const auto r = geometry::ring(2, 15, 0.01);
  const Polygon b = geometry::make_polygon(tri.shape);
  const PolygonSet direct_in = geometry::minkowski_sum(r.inner, b);
  const PolygonSet direct_out = geometry::minkowski_sum(r.outer, b);
  EXPECT_TRUE(is_subset(direct_in, a.outer));
  EXPECT_TRUE(is_subset(a.inner, direct_out));
  EXPECT_EQ(locate(direct_out, centroid), Certainty::Outside);
}

TEST(Projection2D, PolygonLandmarkMatchesTheDefinition) {
  const Landmark l = c_shape();
  const auto a = projection_2d(kSensor, l, 0.01);
  std::mt19937_64 rng(21);
  std::uniform_real_distribution<double> u(-18, 24);
  for (int i = 0; i < 3000; ++i) {
    const Vec2 x{u(rng), u(rng)};
    // Distances from x to B: min over the boundary (or 0 inside), max over the vertices.
    Real dmin = testing::in_polygon(l.shape, {x.x, x.y}) ? 0 : 1e30L, dmax = 0;
    for (std::size_t k = 0; k < l.shape.size(); ++k) {
      const Vec2 p = l.shape[k], q = l.shape[(k + 1) % l.shape.size()];
      const Real dx = q.x - p.x, dy = q.y - p.y;
      Real t = ((x.x - p.x) * dx + (x.y - p.y) * dy) / (dx * dx + dy * dy);
      t = std::clamp<Real>(t, 0, 1);
      dmin = std::min(dmin, std::hypot(p.x + t * dx - x.x, p.y + t * dy - x.y));
      dmax = std::max(dmax, std::hypot(Real(p.x) - x.x, Real(p.y) - x.y));
    }
    const bool truth = dmin <= kSensor.range_max_m && dmax >= kSensor.range_min_m;
    const Point p = geometry::exact_point(x);
    if (locate(a.inner, p) == Certainty::Inside) {
      EXPECT_TRUE(truth);
    }
    if (locate(a.outer, p) == Certainty::Outside) {
      EXPECT_FALSE(truth);
    }
  }
}

}  // namespace
}  // namespace revisit::registration
