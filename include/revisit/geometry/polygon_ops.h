// Exact operations on polygon sets, compiled once (src/geometry/polygon_ops.cpp) so that
// other translation units never instantiate CGAL's boolean or Minkowski machinery.
#pragma once

#include <array>
#include <optional>
#include <string>
#include <vector>

#include "revisit/core/box.h"
#include "revisit/core/certainty.h"
#include "revisit/core/kernel.h"
#include "revisit/core/map.h"
#include "revisit/core/plain_polygon.h"

namespace revisit::geometry {

/// The exact rational value of a double point (every finite double is a rational).
Point exact_point(const Vec2& p);

/// What is wrong with a user polygon (non-finite coordinate, fewer than 3 vertices, a
/// repeated vertex, self-intersecting, zero area), or nothing. Checked exactly on the given
/// doubles. Either orientation is accepted.
std::optional<std::string> polygon_problem(const std::vector<Vec2>& vertices);

/// A simple counter-clockwise polygon from user vertices (a clockwise input is reversed);
/// throws Error if polygon_problem() finds something.
Polygon make_polygon(const std::vector<Vec2>& vertices);

/// Exact area of a polygon set (holes subtracted).
FT area(const PolygonSet& set);
/// The exact area rounded to the nearest double, for choices between sets and reports.
double area_approx(const PolygonSet& set);

/// Exact containment test: a ⊆ b (a \ b is empty; boundaries count as inside).
bool is_subset(const PolygonSet& a, const PolygonSet& b);

/// Exact point location: Inside (interior), Outside, or Unknown when on the boundary.
Certainty locate(const PolygonSet& set, const Point& p);

/// Exact set operations (values in, value out).
PolygonSet join(const PolygonSet& a, const PolygonSet& b);
PolygonSet join_all(const std::vector<PolygonSet>& sets);         ///< bulk union (fast)
PolygonSet join_all(const std::vector<const PolygonSet*>& sets);  ///< the same, without copies
PolygonSet intersection(const PolygonSet& a, const PolygonSet& b);
PolygonSet difference(const PolygonSet& a, const PolygonSet& b);
PolygonSet symmetric_difference(const PolygonSet& a, const PolygonSet& b);

/// Exact translation by v, and point reflection z ↦ −z (a rotation by π: exact).
PolygonSet translated(const PolygonSet& set, const Vector& v);
PolygonSet reflected(const PolygonSet& set);
/// Exact rotation by `quarter_turns` · 90° counter-clockwise about the origin ((x, y) ↦
/// (−y, x) per turn: negations and swaps, no rounding); any integer, taken modulo 4.
PolygonSet rotated_quarter_turns(const PolygonSet& set, int quarter_turns);

/// How minkowski_sum computes: by default the edge merge when both are convex, else reduced
/// convolution (the fastest), or CGAL's small-side
/// angle-bisector decomposition (a second, independent method for tests).
enum class MinkowskiMethod { ReducedConvolution, Decomposition };

/// Exact Minkowski sum a ⊕ b of a set and a simple polygon (union over a's components).
PolygonSet minkowski_sum(const PolygonSet& a, const Polygon& b,
                         MinkowskiMethod method = MinkowskiMethod::ReducedConvolution);
/// The same over polygons with holes (union of their sums; they may overlap).
PolygonSet minkowski_sum(const std::vector<PolygonWithHoles>& parts, const Polygon& b,
                         MinkowskiMethod method = MinkowskiMethod::ReducedConvolution);

/// The grid of on_grid: multiples of 2^-30 m (about a nanometre). The sum of two of its points
/// below 2^22 m (4,000 km) is an exact double, so every vertex of a Minkowski sum of two
/// polygons on it is one: its interval is a single point and the filters decide every
/// comparison (off the grid, the same vertex built at each end of two convolution segments
/// needed exact arithmetic to compare equal: most of a shadow's time).
constexpr double kGridStep_m = 1.0 / (1 << 30);
/// How far from the origin a coordinate may lie on the grid: 2^22 m.
constexpr double kGridRange_m = 1 << 22;
/// How far on_grid may move a vertex, at most: half a step per coordinate from the nearest
/// grid point to the vertex's interval midpoint, plus that interval's width (≤ 1e-10 m).
constexpr double kOnGridMove_m = 1e-9;
/// A coordinate on the grid (nearest to its interval's midpoint), or nothing when it is
/// beyond kGridRange_m or its interval wider than 1e-10 m.
std::optional<double> on_grid(const FT& x);
/// The set's components, each as a polygon with its vertices on the grid when that keeps its
/// outer ring simple and counter-clockwise (a component with holes, or a coordinate on_grid
/// refuses, stays exact): every point of the set lies within kOnGridMove_m of them.
std::vector<PolygonWithHoles> components_on_grid(const PolygonSet& set);
/// The convex hull of the points moved onto the grid (each by at most kOnGridMove_m): it holds
/// everything at least kOnGridMove_m inside the points' own hull. The points must lie within
/// kGridRange_m, known to 1e-10 m (InternalError otherwise).
Polygon hull_on_grid(const std::vector<Point>& points);
/// How much farther than [−m, m]² turned_square reaches, at least: δ/2 of its δ = 0.1 µm.
constexpr double kTurnedSquareClearance_m = 5e-8;
/// [−m, m]² grown by δ = 0.1 µm and turned by about δ/2m (exact vertices, counter-clockwise):
/// it holds the square grown by kTurnedSquareClearance_m, and no side is parallel to an axis
/// (the sides of every margin square, whose parallel edges made sums and overlays exact).
std::array<Point, 4> turned_square(double m);

/// Convex hull of all vertices of the set (a convex counter-clockwise polygon).
Polygon convex_hull(const PolygonSet& set);

/// A pocket of a simple polygon F: a component of hull(F) \ F with its lid (the piece of
/// a hull edge that closes it).
struct Pocket {
  Polygon region;  ///< the pocket, counter-clockwise
  Segment lid;     ///< the segment of the hull boundary closing it
};
/// The pockets of a simple polygon (empty for a convex one).
std::vector<Pocket> pockets(const Polygon& simple);

/// Inner approximation of the erosion X ⊖ disk(r) = {x : disk(x, r) ⊆ X}: removes the
/// dilation of the complement by the *outer* disk polygon, so it never keeps too much.
PolygonSet erode_inner(const PolygonSet& set, double radius_m, double tol_m);
/// Outer approximation of the dilation X ⊕ disk(r) (Minkowski sum with the outer disk).
PolygonSet dilate_outer(const PolygonSet& set, double radius_m, double tol_m);

/// The square [−m, m]²: it holds the disk of radius m, and margins taken with it are exact
/// polygon operations on 4 vertices.
Polygon margin_square(double m);
/// X ⊖ B = {y : y + B ⊆ X} for a convex polygon B, exact: X minus (Dom \ X) ⊕ (−B), a
/// regularized difference. A point y with y + b in the (open) outside of X for some b ∈ B
/// has a neighbourhood in what is removed, so it is not in the result.
PolygonSet erode(const PolygonSet& set, const Polygon& b);
/// X ⊖ [−m, m]²: the points whose whole square (so whose disk of radius m) lies in X. Exact;
/// inner for the erosion by the disk.
PolygonSet erode_square(const PolygonSet& set, double m);
/// X ⊕ [−m, m]²: every point within distance m of X, and more. Exact; outer for the disk.
PolygonSet dilate_square(const PolygonSet& set, double m);

/// Axis-aligned bounding box of a set as (xmin, ymin, xmax, ymax) in doubles rounded
/// outward; nothing for an empty set.
std::optional<Box> bounding_box(const PolygonSet& set);

/// An exact axis-aligned box polygon.
Polygon box_polygon(const FT& xmin, const FT& ymin, const FT& xmax, const FT& ymax);

/// Doubles for writers (nearest rounding; a display copy, never used to certify), from the
/// coordinates' intervals: fast, but an interval narrowed by earlier exact work may move a
/// last bit.
PlainPolygonSet to_plain(const PolygonSet& set);
/// The same rounded from the exact coordinates (evaluated if need be; within an ulp of the
/// nearest): always the same doubles for
/// the same set, whatever was computed before — for plan.json and the numbers derived from it.
PlainPolygonSet to_plain_exact(const PolygonSet& set);

/// The exact region a written polygon with holes stands for (outer minus holes), or nothing
/// if a ring is not simple or a hole leaves the outer ring or meets another hole (then
/// even-odd and union readings of the doubles could differ). Drops repeated consecutive
/// vertices from `p`, and with `drop_bad_holes` its bad holes (which only adds points).
std::optional<PolygonSet> written_region(PlainPolygon& p, bool drop_bad_holes);

/// Doubles for an INNER set that carries a guarantee: every point of the written polygons lies
/// in `set`, checked exactly (the polygons are the exact set eroded by a micrometre and rounded
/// to the nearest doubles; a component whose rounded rings are not simple, or whose holes leave
/// it, is dropped, which only removes points). The polygons are interior-disjoint and each
/// hole lies in its outer ring, so even-odd and union readings agree. Throws
/// InternalError in the unexpected case that no erosion up to a millimetre certifies.
PlainPolygonSet to_plain_inside(const InnerSet& set);
/// Doubles for an OUTER set: the written polygons hold `set`, checked exactly (dilated by a
/// micrometre, then rounded; a hole whose rounded ring is not simple is dropped, which only
/// adds points).
PlainPolygonSet to_plain_around(const OuterSet& set);

}  // namespace revisit::geometry
