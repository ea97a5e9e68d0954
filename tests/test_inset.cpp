// geometry::written_inset: what it writes is certified inside the set eroded by the square,
// checked here by the exact Minkowski sum (region ⊕ Q ⊆ set, what is written ⊆ region), and
// it keeps nearly all of the exact erosion — on convex and reflex corners, holes, sharp
// spikes, edges shorter than the square, necks narrower than it and many components.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "revisit/geometry/inset.h"
#include "revisit/geometry/polygon_ops.h"

namespace revisit::geometry {
namespace {

constexpr double kPi = 3.14159265358979323846;

PolygonSet region_of(PlainPolygonSet written) {
  PolygonSet out;
  for (PlainPolygon& p : written) {
    const std::optional<PolygonSet> r = written_region(p, false);
    EXPECT_TRUE(r) << "a written polygon is not valid";
    if (r) out.join(*r);
  }
  return out;
}

/// Every claim of written_inset, exactly, and its area against the exact erosion's.
void expect_certified(const PolygonSet& set, double d) {
  const WrittenInset inset = written_inset(InnerSet(set), d);
  const PolygonSet exact = erode_square(set, d);
  EXPECT_TRUE(is_subset(dilate_square(inset.region.get(), d), set)) << "region ⊕ Q leaves the set";
  const PolygonSet written = region_of(inset.written);
  EXPECT_TRUE(is_subset(written, inset.region.get())) << "what is written leaves the region";
  EXPECT_TRUE(is_subset(written, exact));
  // Tight: the exact erosion less at most a band along its boundary (2e-6 m, or half the
  // offset more where the rings had to be simplified first: by a quarter of it, then offset a
  // quarter further) and, at each corner where the ring turns right by less than a right angle
  // (the offset takes the moved edges' crossing there, beyond the square's corner), a notch
  // under the offset squared: a ring offset the wrong way or a component dropped wrongly would
  // show here.
  double perimeter = 0;
  std::size_t corners = 0;
  for (const PlainPolygon& p : to_plain(set)) {
    corners += p.outer.size();
    for (const auto& h : p.holes) corners += h.size();
  }
  for (const PlainPolygon& p : to_plain(exact)) {
    std::vector<const std::vector<Vec2>*> rings{&p.outer};
    for (const auto& h : p.holes) rings.push_back(&h);
    for (const auto* r : rings)
      for (std::size_t i = 0; i < r->size(); ++i)
        perimeter +=
            std::hypot((*r)[(i + 1) % r->size()].x - (*r)[i].x, (*r)[(i + 1) % r->size()].y - (*r)[i].y);
  }
  const double lost = area_approx(exact) - area_approx(written);
  EXPECT_GE(lost, -1e-12);
  const double offset = 1.25 * (d + 1e-6);
  EXPECT_LE(lost, (2e-6 + (d + 1e-6) / 2) * perimeter + corners * offset * offset + 1e-9)
      << "square of half-side " << d;
}

PolygonSet ring(const std::vector<Vec2>& v) { return PolygonSet(make_polygon(v)); }

TEST(WrittenInset, ASquareIsErodedByTheMarginAndWrittenInside) {
  const PolygonSet square = ring({{0, 0}, {10, 0}, {10, 10}, {0, 10}});
  expect_certified(square, 0.001);
  expect_certified(square, 0);
  const WrittenInset inset = written_inset(InnerSet(square), 0.5);
  // On the boundary: the eroded square's corner (0.5, 0.5) lies in no written polygon's
  // interior, and a point a micrometre further in does not lie outside it.
  const PolygonSet written = region_of(inset.written);
  EXPECT_NE(locate(written, exact_point({0.5, 0.5})), Certainty::Inside);
  EXPECT_EQ(locate(written, exact_point({0.5 + 2e-6, 0.5 + 2e-6})), Certainty::Inside);
  EXPECT_NEAR(area_approx(written), 81, 1e-4);
}

TEST(WrittenInset, ReflexCornersHolesAndSpikesStayInsideTheErosion) {
  // An L (a reflex corner), a star (sharp convex and reflex corners) and a square with a hole.
  expect_certified(ring({{0, 0}, {6, 0}, {6, 2}, {2, 2}, {2, 6}, {0, 6}}), 0.01);
  std::vector<Vec2> star;
  for (int i = 0; i < 14; ++i) {
    const double r = i % 2 ? 1.0 : 8.0, a = 2 * kPi * i / 14;
    star.push_back({r * std::cos(a), r * std::sin(a)});
  }
  expect_certified(ring(star), 0.001);
  expect_certified(ring(star), 0.1);
  PolygonSet holed = ring({{0, 0}, {10, 0}, {10, 10}, {0, 10}});
  holed.difference(ring({{3, 3}, {7, 4}, {6, 7}, {4, 6}}));
  expect_certified(holed, 0.001);
  expect_certified(holed, 0);
}

TEST(WrittenInset, ShortEdgesNecksAndSliversAreStillCertified) {
  // Edges far shorter than the square (an arc of 1 mm chords), a neck of 1.5 mm under a
  // square of 2 mm (the erosion splits the set: the fast way cannot, the fallback does),
  // and a sliver thinner than the square (its erosion is empty).
  std::vector<Vec2> arc{{0, -1}};
  for (int i = 0; i <= 200; ++i) {
    const double a = -kPi / 2 + kPi * i / 200;
    arc.push_back({std::cos(a) * 0.06, std::sin(a) * 0.06 + 0.5});
  }
  arc.push_back({0, 2});
  arc.push_back({-1, 2});
  arc.push_back({-1, -1});
  expect_certified(ring(arc), 0.001);
  expect_certified(ring(arc), 0);
  expect_certified(ring({{0, 0},
                         {1, 0},
                         {1, 1},
                         {0.5, 1},
                         {0.5, 2.0015},
                         {1, 2.0015},
                         {1, 3},
                         {0, 3},
                         {0, 2},
                         {0.49, 2},
                         {0.49, 1.0015},
                         {0, 1.0015}}),
                   0.001);
  // A sharp corner cut by an edge of 0.14 mm (as in a launch part of the default map).
  expect_certified(ring({{0, 0}, {1, 0.56}, {1.0001, 0.5599}, {1.0001, 0.5621}, {1.0001, 2}, {0, 2}}), 0.001);
  expect_certified(ring({{0, 0}, {2, 0}, {2, 1}, {1.0002, 1}, {1.0001, 0.9999}, {1, 1.0001}, {0, 1.5}}),
                   0.001);
  PolygonSet slivers = ring({{0, 0}, {5, 0}, {5, 0.0015}, {0, 0.0015}});
  slivers.join(ring({{0, 1}, {5, 1}, {5, 3}, {0, 3}}));
  expect_certified(slivers, 0.001);
}

TEST(WrittenInset, RandomPolygonsAreCertified) {
  // Random star-shaped polygons with radii over three orders of magnitude, against squares
  // from a micrometre to a decimetre, some with a hole.
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> radius(0.002, 3.0), unit(0, 1);
  for (int trial = 0; trial < 30; ++trial) {
    std::vector<Vec2> v;
    const int n = 5 + trial % 23;
    for (int i = 0; i < n; ++i) {
      const double a = 2 * kPi * (i + 0.8 * unit(rng)) / n, r = trial % 3 ? radius(rng) : 1 + unit(rng);
      v.push_back({100 + r * std::cos(a), -50 + r * std::sin(a)});
    }
    PolygonSet set = ring(v);
    if (trial % 4 == 0) set.difference(ring({{99.9, -50.1}, {100.1, -50.1}, {100.1, -49.9}, {99.9, -49.9}}));
    for (double d : {0.0, 1e-6, 0.001, 0.1}) expect_certified(set, d);
  }
}

TEST(WrittenInset, AnEmptySetWritesNothing) {
  const WrittenInset inset = written_inset(InnerSet(), 0.001);
  EXPECT_TRUE(inset.region->is_empty());
  EXPECT_TRUE(inset.written.empty());
}

}  // namespace
}  // namespace revisit::geometry
