#include "revisit/motion/backprojection.h"

#include <array>
#include <cmath>
#include <iterator>
#include <map>
#include <memory>
#include <mutex>
#include <tuple>
#include <vector>

#include <CGAL/convex_hull_2.h>

#include "memo.h"
#include "revisit/core/error.h"
#include "revisit/geometry/directions.h"
#include "revisit/geometry/polygon_ops.h"
#include "revisit/geometry/sided_ops.h"

namespace revisit::motion {
namespace {

using geometry::AngleBound;
using geometry::RationalDirection;
using registration::HeadingCell;

Vector to_vector(const RationalDirection& d) {
  // Certified directions have dyadic coordinates of ≤ 33 bits: exact doubles.
  return Vector(FT(d.x.get_d()), FT(d.y.get_d()));
}

/// The two widened directions of a cell: d_a clockwise of θa, d_b counter-clockwise of θb.
std::pair<Vector, Vector> widened(const HeadingCell& cell) {
  return {to_vector(geometry::certified_direction(cell.lo_deg, AngleBound::Below)),
          to_vector(geometry::certified_direction(cell.hi_deg, AngleBound::Above))};
}

double dyadic_up(double v) { return std::ldexp(std::ceil(std::ldexp(v, 20)), -20); }
double dyadic_down(double v) { return std::ldexp(std::floor(std::ldexp(v, 20)), -20); }

Polygon convex_hull_of(std::vector<Point> points) {
  Polygon hull;
  CGAL::convex_hull_2(points.begin(), points.end(), std::back_inserter(hull.container()));
  return hull;
}

/// A factor K with |K·d| ≤ length (checked exactly): sweeping H by K·d never claims a ray
/// longer than allowed.
FT scale_at_most(const Vector& d, double length) {
  const FT limit2 = FT(length) * FT(length);
  double k = dyadic_down(length / std::sqrt(CGAL::to_double(d.squared_length())) * (1 - 1e-9));
  for (int i = 0; i < 8 && FT(k) * FT(k) * d.squared_length() > limit2; ++i) k = dyadic_down(k * (1 - 1e-6));
  if (FT(k) * FT(k) * d.squared_length() > limit2) throw InternalError("sweep length");
  return FT(k);
}

/// Upper bound of the diameter of a convex polygon (exact squared distances, then a square
/// root rounded up by a relative margin far above double rounding).
double diameter_upper(const Polygon& hull) {
  FT best = 0;
  for (const Point& p : hull.vertices())
    for (const Point& q : hull.vertices()) best = CGAL::max(best, CGAL::squared_distance(p, q));
  return std::sqrt(CGAL::to_interval(best).second) * (1 + 1e-12);
}

/// Sweep(H, −d) = hull(H ∪ (H − K·d)) = {h − s·d : h ∈ H, s ∈ [0, K]} for a convex H.
Polygon backward_sweep(const Polygon& hull, const Vector& d, const FT& k) {
  std::vector<Point> points(hull.vertices_begin(), hull.vertices_end());
  for (const Point& p : hull.vertices()) points.push_back(p - k * d);
  return convex_hull_of(std::move(points));
}

/// Strong backprojection of one connected component (a polygon with holes).
PolygonSet component_back(const PolygonWithHoles& component, const HeadingCell& cell, const Reach& reach) {
  const Polygon& outer = component.outer_boundary();
  const Polygon hull = geometry::convex_hull(PolygonSet(outer));
  // Every point of A reaches A at t = 0.
  PolygonSet own(component);
  // From outside H the ray needs ≤ sweep to reach H, then ≤ diam(H) inside H to meet F:
  // every claimed ray meets A within the reach (so BACK ⊆ WBACK, both truncated at L).
  const double sweep = reach.length_m - diameter_upper(hull);
  if (sweep <= 0) return own;
  const auto [da, db] = widened(cell);
  // For a convex H, the rays from x that meet H form one interval of directions; if the
  // two extreme directions of the (widened) cell meet H, every direction between does.
  PolygonSet back(backward_sweep(hull, da, scale_at_most(da, sweep)));
  back.intersection(backward_sweep(hull, db, scale_at_most(db, sweep)));
  // A ray that meets H from outside meets F, unless it enters a pocket through its lid —
  // impossible: it would have to cross the lid's line twice. A ray starting inside a
  // pocket meets F unless it leaves through the lid: remove those points (a longer lid or
  // a wider cone only removes more).
  std::vector<PolygonSet> leaky;
  const Polygon fan = cone_triangle(cell, reach.length_m);
  for (const geometry::Pocket& pocket : geometry::pockets(outer)) {
    std::vector<Point> corners;
    for (const Point& lid_end : {pocket.lid.source(), pocket.lid.target()})
      for (const Point& c : fan.vertices())
        corners.push_back(Point(lid_end.x() - c.x(), lid_end.y() - c.y()));
    // lid ⊕ (−C): a Minkowski sum of two convex sets is the hull of the pairwise sums.
    PolygonSet through_lid(convex_hull_of(std::move(corners)));
    through_lid.intersection(pocket.region);
    leaky.push_back(std::move(through_lid));
  }
  if (!leaky.empty()) back.difference(geometry::join_all(leaky));
  back.join(own);
  return back;
}

/// A polygon that depends only on a heading cell and two lengths: cone_triangle's, and the
/// kernel of wback_around. A search asks for the same few hundred cells thousands of times, and
/// their certified directions (MPFR enclosures of sin and cos) were 3 % of a launch, the
/// kernel's hull 2 %: each is computed once per process and shared. Reading one Polygon from
/// several threads is safe (atomic counts, call_once exact values; only polygon sets' overlays
/// mark their operands). As many entries as distinct cells and lengths, a few bytes each.
using CellShapeKey = std::tuple<mpq_class, mpq_class, double, double>;
using CellShapeCache = std::map<CellShapeKey, std::unique_ptr<Polygon>>;
template <class Compute>
const Polygon& per_cell(std::mutex& mutex, CellShapeCache& cache, const HeadingCell& cell, double a, double b,
                        Compute compute) {
  return detail::memoized(mutex, cache, CellShapeKey{cell.lo_deg, cell.hi_deg, a, b}, compute);
}

Polygon certified_cone_triangle(const HeadingCell& cell, double length_m);

}  // namespace

Polygon cone_triangle(const HeadingCell& cell, double length_m) {
  static std::mutex mutex;
  static CellShapeCache cache;
  return per_cell(mutex, cache, cell, length_m, 0, [&] { return certified_cone_triangle(cell, length_m); });
}

namespace {

Polygon certified_cone_triangle(const HeadingCell& cell, double length_m) {
  const auto [da, db] = widened(cell);
  const double width = mpq_class(cell.hi_deg - cell.lo_deg).get_d() * M_PI / 180 + 1e-6;
  if (width >= M_PI / 2) throw InternalError("cone cells must be narrower than 90 degrees");
  const FT length2 = FT(length_m) * FT(length_m);
  double k = dyadic_up(length_m / std::cos(width / 2) * (1 + 1e-9));
  for (int i = 0; i < 8; ++i) {
    const Point a = Point(0, 0) + FT(k) * da, b = Point(0, 0) + FT(k) * db;
    // The far edge ab must stay at distance ≥ length from the apex (exact).
    const FT cross = a.x() * b.y() - a.y() * b.x();
    if (cross > 0 && cross * cross >= length2 * CGAL::squared_distance(a, b)) {
      Polygon t;
      t.push_back(Point(0, 0));
      t.push_back(a);
      t.push_back(b);
      return t;
    }
    k = dyadic_up(k * (1 + 1e-6));
  }
  throw InternalError("could not certify a cone triangle");
}

/// The kernel of a shadow: −C ⊕ [−m, m]² grown into a convex polygon on the grid
/// (geometry::kGridStep_m) that holds it grown by geometry::kOnGridMove_m more, so that a set
/// moved onto the grid (by at most that) summed with it holds the set's exact sum with
/// −C ⊕ [−m, m]². None of its edges is parallel to the axes (the margin squares' sides, in the
/// fronts) or to C's sides (in the front regions): parallel edges made the convolution's
/// direction tests exact. The cone's far vertices are moved apart along its far side by 1e-7
/// of it (a larger triangle); with the turned square (kTurnedSquareClearance_m beyond
/// [−m, m]²), their sums' hull on the grid still holds everything within
/// kTurnedSquareClearance_m − kOnGridMove_m of −C ⊕ [−m, m]². A shadow holds at most 4 µm more
/// than the exact one (at the far end of a 2.5° cone of 1 km; 0.2 µm near the front).
Polygon shadow_kernel(const HeadingCell& cell, double length_m, double margin_m) {
  static_assert(geometry::kTurnedSquareClearance_m - geometry::kOnGridMove_m >= geometry::kOnGridMove_m);
  const Polygon cone = cone_triangle(cell, length_m);
  const FT t(1e-7);
  const Point a = cone[1] + t * (cone[1] - cone[2]), b = cone[2] + t * (cone[2] - cone[1]);
  std::vector<Point> sums;
  for (const Point& c : {cone[0], a, b})
    for (const Point& q : geometry::turned_square(margin_m))
      sums.push_back(Point(q.x() - c.x(), q.y() - c.y()));
  return geometry::hull_on_grid(sums);
}

/// A ⊕ (−C(Θ)) (⊕ [−m, m]²) for the given A, widened: ⊇ WBACK(A, Θ) (⊕ the square). With a
/// margin (a shadow), A moved onto the grid and summed with shadow_kernel, which covers the
/// move: every vertex of the convolution is then an exact double, so the interval filters
/// decide its comparisons (off the grid, a vertex built at the ends of two convolution
/// segments compared equal only in exact arithmetic: two thirds of the shadows' time). Without
/// one (a front region's), exact: grown, it would reach around the goal's far side too, where
/// a landmark is met only after the goal, and its sliver of front would cast a whole shadow
/// (1.5 % of the default map's launch region).
PolygonSet wback_around(const PolygonSet& a, const HeadingCell& cell, const Reach& reach, double margin_m) {
  if (a.is_empty()) return a;
  static std::mutex mutex;
  static CellShapeCache cache;
  // On the grid when the cone is shorter than a quarter of its range (a million metres; its
  // far vertices lie within 1.1 of its length): the sums of a front on the grid and the kernel
  // then stay below 2^23 m, exact doubles. A front beyond the range stays exact
  // (components_on_grid); a longer cone (a map of more than 1,000 km) sums exactly.
  if (margin_m > 0 && reach.length_m < geometry::kGridRange_m / 4) {
    const Polygon& kernel = per_cell(mutex, cache, cell, reach.length_m, margin_m,
                                     [&] { return shadow_kernel(cell, reach.length_m, margin_m); });
    return geometry::minkowski_sum(geometry::components_on_grid(a), kernel);
  }
  const Polygon& kernel = per_cell(mutex, cache, cell, reach.length_m, margin_m, [&] {
    // −C, or −C ⊕ [−m, m]²: a Minkowski sum of two convex polygons is the hull of the
    // pairwise sums of their vertices.
    const Polygon cone = cone_triangle(cell, reach.length_m);
    const Polygon square = margin_m > 0 ? geometry::margin_square(margin_m) : Polygon();
    std::vector<Point> reversed;
    for (const Point& c : cone.vertices()) {
      const Point r(-c.x(), -c.y());
      if (square.is_empty()) reversed.push_back(r);
      for (const Point& q : square.vertices()) reversed.push_back(r + (q - Point(0, 0)));
    }
    return convex_hull_of(std::move(reversed));
  });
  return geometry::minkowski_sum(a, kernel);
}

}  // namespace

OuterSet weak_backprojection(const OuterSet& a, const HeadingCell& cell, const Reach& reach,
                             double margin_m) {
  // WBACK is monotone: A ⊇ X gives WBACK(A) ⊇ WBACK(X), and the widened cone only adds.
  return OuterSet(wback_around(a, cell, reach, margin_m));
}

InnerSet strong_backprojection(const InnerSet& a, const HeadingCell& cell, const Reach& reach) {
  std::vector<PolygonWithHoles> components;
  a->polygons_with_holes(std::back_inserter(components));
  std::vector<PolygonSet> backs;
  for (const PolygonWithHoles& c : components) backs.push_back(component_back(c, cell, reach));
  // The union of the components' BACKs is sound (each point reaches its own component), and
  // BACK is monotone: A ⊆ X gives BACK(A) ⊆ BACK(X).
  return InnerSet(geometry::join_all(backs));
}

OuterSet front_region(const InnerSet& goal_inner, const HeadingCell& cell, const Reach& reach,
                      double margin_m) {
  if (!(margin_m > 0)) throw InternalError("front_region needs a positive margin (the core's cone length)");
  if (goal_inner->is_empty()) return OuterSet();
  // K = A ⊖ (−T) for a triangle T ⊇ C_m: the larger T only makes K smaller (sound).
  const Polygon t = cone_triangle(cell, margin_m);
  std::vector<Point> reflected;
  for (const Point& v : t.vertices()) reflected.push_back(Point(-v.x(), -v.y()));
  // F is taken around the goal set A that is used (WBACK of A itself, not of an outer set):
  // it must hold every point met before A's first point, which lies in WBACK(A).
  PolygonSet region = wback_around(goal_inner, cell, reach, 0);
  region.difference(geometry::erode(goal_inner, Polygon(reflected.begin(), reflected.end())));
  return OuterSet(geometry::dilate_square(region, margin_m));
}

InnerSet first_hit_set(const InnerSet& goal_inner, const OuterSet& forbidden_outer, const HeadingCell& cell,
                       const Reach& reach, double margin_m) {
  // Claim: every ray from x ∈ G with a direction φ ∈ Θ meets A (= goal_inner) and meets no
  // point of O (= forbidden_outer) before or at its first point a of A, where Q is the
  // square [−m, m]², F ⊕ Q = front_region(A) and
  //   G = BACK(A, Θ) \ (O ⊕ Q) \ (WBACK(O ∩ (F ⊕ Q), Θ) ⊕ Q).
  // Proof: x ∈ BACK(A, Θ) (an inner set), so the ray meets A at some distance; let a be its
  // first point, at t_a. Suppose it met y ∈ O at t_y ≤ t_a.
  // (1) t_y = 0: x = y ∈ O, interior to O ⊕ Q: removed.
  // (2) t_y > 0: then t_a > 0, so x ∉ A (A is closed), a lies on A's boundary and every
  //     point before it outside A, and y ∉ K (see front_region); y has a neighbourhood
  //     outside the closed K, and y reaches a along φ, so y ∈ W = WBACK(A, Θ). W's interior
  //     points come arbitrarily close to y, so y ∈ F = W \ K (regularized), interior to
  //     F ⊕ Q; O is the closure of its interior, so y survives O ∩ (F ⊕ Q). The ray from x
  //     reaches y: x ∈ WBACK(O ∩ (F ⊕ Q), Θ), interior to its dilation by Q: removed.
  // Either way x ∉ G, a contradiction. (A simultaneous detection y = a is such a y: ties are
  // excluded too.) The margin: what is removed is dilated by Q, so G keeps every point it
  // keeps at least m away from every x whose ray fails.
  // Rounding: BACK is an inner set (narrower by widened sweeps); the WBACKs are outer sets
  // (widened cones, longer than any ray that matters); K shrinks with its widened triangle;
  // the squares are exact. What is removed can only be too large: G only too small. Sound.
  PolygonSet back = strong_backprojection(goal_inner, cell, reach).get();
  if (back.is_empty() || forbidden_outer->is_empty()) return InnerSet(std::move(back));
  // Only O near BACK can hold a start: clip before growing it.
  const auto box = *geometry::bounding_box(back);
  const PolygonSet around_back(
      geometry::box_polygon(FT(box.xmin - 1), FT(box.ymin - 1), FT(box.xmax + 1), FT(box.ymax + 1)));
  const PolygonSet at_start = geometry::intersection(forbidden_outer, around_back);
  if (!at_start.is_empty()) back.difference(geometry::dilate_square(at_start, margin_m));
  const OuterSet front =
      geometry::intersection(forbidden_outer, front_region(goal_inner, cell, reach, margin_m));
  if (!front->is_empty()) back.difference(weak_backprojection(front, cell, reach, margin_m));
  return InnerSet(std::move(back));  // by the claim above
}

}  // namespace revisit::motion
