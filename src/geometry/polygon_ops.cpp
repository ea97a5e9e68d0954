// Exact polygon-set operations: the one translation unit that instantiates CGAL's booleans
// and Minkowski sums (they take about a minute to compile).
#include "revisit/geometry/polygon_ops.h"

#include <CGAL/Polygon_triangulation_decomposition_2.h>
#include <CGAL/Small_side_angle_bisector_decomposition_2.h>
#include <CGAL/convex_hull_2.h>
#include <CGAL/minkowski_sum_2.h>

#include <algorithm>
#include <cmath>
#include <iterator>
#include <list>

#include "revisit/core/error.h"
#include "revisit/geometry/shapes.h"

namespace revisit::geometry {

Point exact_point(const Vec2& p) {
  // FT(double) is exact: every finite double is a dyadic rational.
  return Point(FT(p.x), FT(p.y));
}

namespace {

/// The polygon of vertices that polygon_problem accepts, counter-clockwise.
Polygon checked_polygon(const std::vector<Vec2>& vertices) {
  Polygon polygon;
  for (const Vec2& v : vertices) polygon.push_back(exact_point(v));
  if (polygon.is_clockwise_oriented()) polygon.reverse_orientation();
  return polygon;
}

}  // namespace

Polygon make_polygon(const std::vector<Vec2>& vertices) {
  if (auto problem = polygon_problem(vertices)) throw Error(*problem);
  return checked_polygon(vertices);
}

FT area(const PolygonSet& set) {
  std::vector<PolygonWithHoles> parts;
  set.polygons_with_holes(std::back_inserter(parts));
  FT total = 0;
  for (const PolygonWithHoles& p : parts) {
    total += p.outer_boundary().area();
    for (auto h = p.holes_begin(); h != p.holes_end(); ++h) total += h->area();  // holes are CW
  }
  return total;
}

double area_approx(const PolygonSet& set) {
  // From the exact value: a lazy number's interval may have been narrowed by an earlier
  // exact evaluation, so rounding the interval would depend on the cache's history (and
  // so on the thread count); the exact value's nearest double does not.
  return CGAL::to_double(area(set).exact());
}

// The two-argument booleans overlay a and b straight into the result: the one-argument
// (in-place) forms overlay into a new arrangement too, so copying an operand first was a
// whole arrangement copy for nothing (Arr_dcel_base::assign, 9 % of a keywest-imaging
// plan). The two-argument forms skip CGAL's empty/plane shortcuts: those are taken here.

// As CGAL's own type: with the derived PolygonSet, a two-set call would pick CGAL's
// iterator-range template instead.
namespace {
const PolygonSetBase& base(const PolygonSet& set) { return set; }
}  // namespace

bool is_subset(const PolygonSet& a, const PolygonSet& b) {
  if (a.is_empty()) return true;
  if (b.is_empty()) return false;
  PolygonSet rest;
  rest.difference(base(a), base(b));
  return rest.is_empty();
}

Certainty locate(const PolygonSet& set, const Point& p) {
  switch (set.oriented_side(p)) {
    case CGAL::ON_POSITIVE_SIDE:
      return Certainty::Inside;
    case CGAL::ON_NEGATIVE_SIDE:
      return Certainty::Outside;
    default:
      return Certainty::Unknown;
  }
}

PolygonSet join(const PolygonSet& a, const PolygonSet& b) {
  if (a.is_empty()) return b;
  if (b.is_empty()) return a;
  PolygonSet r;
  r.join(base(a), base(b));
  return r;
}

PolygonSet join_all(const std::vector<PolygonSet>& sets) {
  std::vector<PolygonWithHoles> parts;
  for (const PolygonSet& s : sets) s.polygons_with_holes(std::back_inserter(parts));
  PolygonSet r;
  if (!parts.empty()) r.join(parts.begin(), parts.end());
  return r;
}

PolygonSet join_all(const std::vector<const PolygonSet*>& sets) {
  std::vector<PolygonWithHoles> parts;
  for (const PolygonSet* s : sets) s->polygons_with_holes(std::back_inserter(parts));
  PolygonSet r;
  if (!parts.empty()) r.join(parts.begin(), parts.end());
  return r;
}

PolygonSet intersection(const PolygonSet& a, const PolygonSet& b) {
  PolygonSet r;
  if (!a.is_empty() && !b.is_empty()) r.intersection(base(a), base(b));
  return r;
}

PolygonSet difference(const PolygonSet& a, const PolygonSet& b) {
  if (a.is_empty() || b.is_empty()) return a;
  PolygonSet r;
  r.difference(base(a), base(b));
  return r;
}

PolygonSet symmetric_difference(const PolygonSet& a, const PolygonSet& b) {
  if (a.is_empty()) return b;
  if (b.is_empty()) return a;
  PolygonSet r;
  r.symmetric_difference(base(a), base(b));
  return r;
}

namespace {

/// The same point as a leaf of plain doubles when its coordinates are doubles exactly (their
/// intervals are single points — an interval always holds the exact value). Such points
/// compare by their intervals alone, where a chain of lazy constructions would make every
/// equality test of a boolean operation fall back to exact rational arithmetic.
Point as_leaf(const Point& p) {
  const auto x = CGAL::to_interval(p.x()), y = CGAL::to_interval(p.y());
  if (x.first == x.second && y.first == y.second) return Point(FT(x.first), FT(y.first));
  return p;
}

/// The set moved by the rigid motion z ↦ R(z) + v, R a rotation by quarter_turns · 90°
/// (exact). A rotation followed by a translation keeps the arrangement's combinatorics (which
/// faces, edges and vertices meet, the cyclic order around each vertex, which faces are in the
/// set): copy the DCEL and move its geometry, rather than extract the polygons and sweep them
/// into a new arrangement. Only each edge's left-to-right direction can change (not under a
/// translation): it is read from the old points, whose order decides the new one, so no
/// predicate is evaluated on the moved points. Each moved point is the lazy R(p) + v: an
/// interval sum now, the exact sum only if a predicate ever needs it (it shares p's exact
/// value, which the prototypes this moves keep anyway). Building the exact sums at once was two
/// thirds of the time of keywest-imaging's translations, and their rationals a quarter of its
/// peak memory. Each curve is rebuilt on its own vertices' new points, so a curve's end and its
/// vertex share their representation (SegmentTraits' equality shortcut), as in an arrangement
/// built by a sweep.
PolygonSet moved(const PolygonSet& set, int quarter_turns, const Vector* v) {
  const int turns = ((quarter_turns % 4) + 4) % 4;
  PolygonSet r(set);
  auto& arr = r.arrangement();
  // Whether each edge (its halfedge in edges order) runs left to right after the motion:
  // R's xy order of two points is their xy order seen with the axes turned.
  std::vector<char> rightward;
  rightward.reserve(arr.number_of_edges());
  for (auto edge = arr.edges_begin(); edge != arr.edges_end(); ++edge) {
    const Point& a = edge->source()->point();
    const Point& b = edge->target()->point();
    const bool was = edge->direction() == CGAL::ARR_LEFT_TO_RIGHT;
    bool is = was;
    if (turns == 2) {
      is = !was;
    } else if (turns != 0) {
      // One turn: (x, y) ↦ (−y, x), so a is left of b iff a.y > b.y, or equal y and a.x < b.x.
      // Three turns: (x, y) ↦ (y, −x), so iff a.y < b.y, or equal y and a.x > b.x.
      const CGAL::Comparison_result y = CGAL::compare_y(a, b);
      if (y == CGAL::EQUAL)
        is = (CGAL::compare_x(a, b) == CGAL::SMALLER) == (turns == 1);
      else
        is = (y == CGAL::LARGER) == (turns == 1);
    }
    rightward.push_back(is);
  }
  for (auto vertex = arr.vertices_begin(); vertex != arr.vertices_end(); ++vertex) {
    const Point& p = vertex->point();
    Point q = turns == 0   ? p
              : turns == 1 ? Point(-p.y(), p.x())
              : turns == 2 ? Point(-p.x(), -p.y())
                           : Point(p.y(), -p.x());
    vertex->point() = as_leaf(v ? q + *v : q);
  }
  using Curve = PolygonSet::Traits_2::X_monotone_curve_2;
  std::size_t e = 0;
  for (auto edge = arr.edges_begin(); edge != arr.edges_end(); ++edge, ++e) {
    // The curve keeps its orientation along the halfedge (which end is its source).
    const bool along = (edge->direction() == CGAL::ARR_LEFT_TO_RIGHT) == edge->curve().is_directed_right();
    // The arrangement's handle hides the DCEL's setter, which sets the twin's too.
    using DcelHalfedge = PolygonSet::Arrangement_on_surface_2::Dcel::Halfedge;
    static_cast<DcelHalfedge&>(*edge).set_direction(rightward[e] ? CGAL::ARR_LEFT_TO_RIGHT
                                                                 : CGAL::ARR_RIGHT_TO_LEFT);
    const Point& a = edge->source()->point();
    const Point& b = edge->target()->point();
    edge->curve() = along ? Curve(a, b) : Curve(b, a);
  }
  return r;
}

}  // namespace

PolygonSet translated(const PolygonSet& set, const Vector& v) { return moved(set, 0, &v); }

PolygonSet reflected(const PolygonSet& set) { return rotated_quarter_turns(set, 2); }

PolygonSet rotated_quarter_turns(const PolygonSet& set, int quarter_turns) {
  return moved(set, quarter_turns, nullptr);
}

namespace {

/// p ⊕ b by reduced convolution, without the hole filter CGAL::minkowski_sum_2 runs first: in
/// CGAL 5.5 Hole_filter_2 erases from a deque of holes through stale iterators (CGAL issue
/// 7304, fixed in 5.6 by PR 7339) and threw std::bad_array_new_length eroding a part of
/// keywest-imaging with --relocation-error-m 10. The filter only drops holes too small to
/// survive the sum, so the sum is the same without it.
PolygonWithHoles reduced_convolution_sum(const PolygonWithHoles& p, const Polygon& b) {
  Polygon ccw = b;
  if (ccw.is_clockwise_oriented()) ccw.reverse_orientation();
  const CGAL::Minkowski_sum_by_reduced_convolution_2<Kernel, std::vector<Point>> sum;
  Polygon outer;
  std::list<Polygon> holes;
  sum(ccw, p, outer, std::back_inserter(holes));
  return PolygonWithHoles(outer, holes.begin(), holes.end());
}

/// The vertex where a counter-clockwise convex polygon's edge directions start their turn:
/// the lowest (then leftmost), whose outgoing edge points at an angle in [0, π).
std::size_t lowest_vertex(const Polygon& p) {
  std::size_t best = 0;
  for (std::size_t i = 1; i < p.size(); ++i)
    if (CGAL::compare_yx(p[i], p[best]) == CGAL::SMALLER) best = i;
  return best;
}

/// p ⊕ b for two counter-clockwise convex polygons: the sums of their vertices along both
/// boundaries, each step taking the edge that turns least (its direction comes first from the
/// lowest vertices on), both when they are parallel. Two current edges are always less than a
/// half turn apart (each boundary turns by less than π per vertex), so the sign of their cross
/// product orders them. No arrangement: in `revisit launch` about 40 % of the Minkowski
/// sums (most of them the shadows' fronts) have two convex operands.
Polygon convex_sum(const Polygon& p, const Polygon& b) {
  const std::size_t n = p.size(), m = b.size(), i0 = lowest_vertex(p), j0 = lowest_vertex(b);
  auto pv = [&](std::size_t i) -> const Point& { return p[(i0 + i) % n]; };
  auto bv = [&](std::size_t j) -> const Point& { return b[(j0 + j) % m]; };
  Polygon sum;
  for (std::size_t i = 0, j = 0; i < n || j < m;) {
    sum.push_back(pv(i) + (bv(j) - CGAL::ORIGIN));
    const CGAL::Sign turn = i == n   ? CGAL::NEGATIVE
                            : j == m ? CGAL::POSITIVE
                                     : CGAL::sign(CGAL::determinant(pv(i + 1) - pv(i), bv(j + 1) - bv(j)));
    if (turn != CGAL::NEGATIVE) ++i;
    if (turn != CGAL::POSITIVE) ++j;
  }
  return sum;
}

}  // namespace

PolygonSet minkowski_sum(const PolygonSet& a, const Polygon& b, MinkowskiMethod method) {
  std::vector<PolygonWithHoles> parts;
  a.polygons_with_holes(std::back_inserter(parts));
  return minkowski_sum(parts, b, method);
}

std::optional<double> on_grid(const FT& x) {
  const std::pair<double, double> i = CGAL::to_interval(x);
  if (!(i.second - i.first <= 1e-10) ||
      !(std::abs(i.first) < kGridRange_m && std::abs(i.second) < kGridRange_m))
    return std::nullopt;
  // Scaling by a power of two and rounding to an integer are exact, so is the way back.
  return std::nearbyint((i.first + (i.second - i.first) / 2) / kGridStep_m) * kGridStep_m;
}

std::vector<PolygonWithHoles> components_on_grid(const PolygonSet& set) {
  std::vector<PolygonWithHoles> parts;
  set.polygons_with_holes(std::back_inserter(parts));
  for (PolygonWithHoles& p : parts) {
    if (p.has_holes()) continue;
    Polygon ring;
    bool ok = true;
    for (auto v = p.outer_boundary().vertices_begin(); v != p.outer_boundary().vertices_end() && ok; ++v) {
      const std::optional<double> x = on_grid(v->x()), y = on_grid(v->y());
      ok = x && y;
      if (ok && (ring.is_empty() || ring[ring.size() - 1] != Point(*x, *y))) ring.push_back(Point(*x, *y));
    }
    if (ok && ring.size() > 1 && ring[0] == ring[ring.size() - 1]) ring.container().pop_back();
    // A move of a nanometre keeps the ring simple unless two of its vertices or edges were
    // that close: then the component stays exact.
    if (ok && ring.size() >= 3 && ring.is_simple() && ring.is_counterclockwise_oriented())
      p = PolygonWithHoles(std::move(ring));
  }
  return parts;
}

Polygon hull_on_grid(const std::vector<Point>& points) {
  std::vector<Point> moved;
  for (const Point& p : points) {
    const std::optional<double> x = on_grid(p.x()), y = on_grid(p.y());
    if (!x || !y) throw InternalError("a point beyond the grid's range (4,000 km) or not known to 1e-10 m");
    moved.push_back(Point(*x, *y));
  }
  Polygon hull;
  CGAL::convex_hull_2(moved.begin(), moved.end(), std::back_inserter(hull.container()));
  return hull;
}

std::array<Point, 4> turned_square(double m) {
  // A side from (m + 2δ, −m − δ) to (m + δ, m + 2δ) passes (2mδ + 5δ²)/(2m + 3δ) ≥ δ/2 from the
  // square's nearest corner; the others are its quarter turns.
  const FT h(m), d(2 * kTurnedSquareClearance_m);
  return {Point(h + 2 * d, -h - d), Point(h + d, h + 2 * d), Point(-h - 2 * d, h + d),
          Point(-h - d, -h - 2 * d)};
}

PolygonSet minkowski_sum(const std::vector<PolygonWithHoles>& parts, const Polygon& b,
                         MinkowskiMethod method) {
  std::vector<PolygonWithHoles> sums;
  sums.reserve(parts.size());
  Polygon ccw_b = b;
  if (ccw_b.is_clockwise_oriented()) ccw_b.reverse_orientation();
  const bool b_convex = ccw_b.is_convex();
  bool all_convex = true;
  for (const PolygonWithHoles& p : parts) {
    const bool convex = method == MinkowskiMethod::ReducedConvolution && b_convex && !p.has_holes() &&
                        p.outer_boundary().is_convex();
    all_convex = all_convex && convex;
    if (convex) {
      sums.emplace_back(convex_sum(p.outer_boundary(), ccw_b));
    } else if (method == MinkowskiMethod::ReducedConvolution) {
      sums.push_back(reduced_convolution_sum(p, b));
    } else if (p.has_holes()) {
      sums.push_back(CGAL::minkowski_sum_2(p, b, CGAL::Polygon_triangulation_decomposition_2<Kernel>()));
    } else {
      sums.push_back(CGAL::minkowski_sum_2(p.outer_boundary(), b,
                                           CGAL::Small_side_angle_bisector_decomposition_2<Kernel>()));
    }
  }
  // One convex polygon is a valid set as it is; the other sums may overlap or touch: joined.
  if (sums.size() == 1 && all_convex) return PolygonSet(sums.front());
  PolygonSet r;
  if (!sums.empty()) r.join(sums.begin(), sums.end());
  return r;
}

Polygon convex_hull(const PolygonSet& set) {
  std::vector<PolygonWithHoles> parts;
  set.polygons_with_holes(std::back_inserter(parts));
  std::vector<Point> points;
  for (const PolygonWithHoles& p : parts)
    points.insert(points.end(), p.outer_boundary().vertices_begin(), p.outer_boundary().vertices_end());
  Polygon hull;
  CGAL::convex_hull_2(points.begin(), points.end(), std::back_inserter(hull.container()));
  return hull;
}

std::vector<Pocket> pockets(const Polygon& simple) {
  // Walk F's boundary: the vertices on the hull's boundary split it into chains; a chain
  // with vertices strictly inside the hull, closed by the segment between its two ends
  // (which lies on one hull edge: no hull vertex can sit between two consecutive on-hull
  // vertices of F), is a pocket. Built from F itself rather than from hull \ F, because
  // CGAL returns pockets that touch at a vertex as one face (a hull with F as a hole).
  Polygon f = simple;
  if (f.is_clockwise_oriented()) f.reverse_orientation();
  const Polygon hull = convex_hull(PolygonSet(f));
  const std::size_t n = f.size();
  std::vector<bool> on_hull(n, false);
  for (std::size_t i = 0; i < n; ++i)
    for (auto e = hull.edges_begin(); e != hull.edges_end() && !on_hull[i]; ++e) on_hull[i] = e->has_on(f[i]);
  std::size_t start = 0;
  while (!on_hull[start]) ++start;  // a hull vertex is a vertex of F
  std::vector<Pocket> result;
  for (std::size_t done = 0; done < n;) {
    const std::size_t from = (start + done) % n;
    std::size_t steps = 1;
    while (!on_hull[(from + steps) % n]) ++steps;
    if (steps > 1) {
      // F is counter-clockwise, so the pocket lies to the right of the chain: reverse it.
      Polygon region;
      for (std::size_t k = steps + 1; k-- > 0;) region.push_back(f[(from + k) % n]);
      result.push_back({region, Segment(f[from], f[(from + steps) % n])});
    }
    done += steps;
  }
  return result;
}

namespace {

PolygonSet domain_around(const PolygonSet& set, double margin) {
  auto box = bounding_box(set);
  return PolygonSet(box_polygon(FT((*box).xmin - margin), FT((*box).ymin - margin), FT((*box).xmax + margin),
                                FT((*box).ymax + margin)));
}

}  // namespace

PolygonSet erode_inner(const PolygonSet& set, double radius_m, double tol_m) {
  if (set.is_empty() || radius_m <= 0) return set;
  // X ⊖ D = X \ ((Dom \ X) ⊕ D), with a domain box wide enough that the outside of X near
  // every boundary point is in Dom \ X. The outer disk makes the removed band wider: inner.
  PolygonSet outside = domain_around(set, 2 * radius_m + 1);
  outside.difference(set);
  const Polygon d = disk(Point(0, 0), radius_m, tol_m).outer;
  return difference(set, minkowski_sum(outside, d));
}

PolygonSet dilate_outer(const PolygonSet& set, double radius_m, double tol_m) {
  if (set.is_empty() || radius_m <= 0) return set;
  return minkowski_sum(set, disk(Point(0, 0), radius_m, tol_m).outer);
}

std::optional<Box> bounding_box(const PolygonSet& set) {
  // The arrangement's vertices are those of every boundary: no need to extract polygons.
  const auto& arr = set.arrangement();
  if (set.is_empty() || arr.number_of_vertices() == 0) return std::nullopt;
  Box b = Box::empty();
  for (auto v = arr.vertices_begin(); v != arr.vertices_end(); ++v) {
    // The lazy point's interval approximation encloses the exact value: taking its ends
    // rounds the box outward (and reading it allocates nothing).
    const auto& a = CGAL::approx(v->point());
    b.xmin = std::min(b.xmin, a.x().inf());
    b.ymin = std::min(b.ymin, a.y().inf());
    b.xmax = std::max(b.xmax, a.x().sup());
    b.ymax = std::max(b.ymax, a.y().sup());
  }
  return b;
}

Polygon box_polygon(const FT& xmin, const FT& ymin, const FT& xmax, const FT& ymax) {
  Polygon p;
  p.push_back(Point(xmin, ymin));
  p.push_back(Point(xmax, ymin));
  p.push_back(Point(xmax, ymax));
  p.push_back(Point(xmin, ymax));
  return p;
}

namespace {

std::vector<Vec2> plain_ring(const Polygon& p, bool from_exact) {
  std::vector<Vec2> ring;
  ring.reserve(p.size());
  for (const Point& v : p.vertices()) {
    if (from_exact)
      ring.push_back({CGAL::to_double(v.x().exact()), CGAL::to_double(v.y().exact())});
    else
      ring.push_back({CGAL::to_double(v.x()), CGAL::to_double(v.y())});
  }
  return ring;
}

PlainPolygonSet plain_set(const PolygonSet& set, bool from_exact) {
  std::vector<PolygonWithHoles> parts;
  set.polygons_with_holes(std::back_inserter(parts));
  PlainPolygonSet out;
  for (const PolygonWithHoles& p : parts) {
    PlainPolygon q;
    q.outer = plain_ring(p.outer_boundary(), from_exact);  // CGAL keeps outer boundaries CCW
    for (auto h = p.holes_begin(); h != p.holes_end(); ++h) q.holes.push_back(plain_ring(*h, from_exact));
    out.push_back(std::move(q));
  }
  return out;
}

}  // namespace

PlainPolygonSet to_plain(const PolygonSet& set) { return plain_set(set, false); }

PlainPolygonSet to_plain_exact(const PolygonSet& set) { return plain_set(set, true); }

Polygon margin_square(double m) { return box_polygon(FT(-m), FT(-m), FT(m), FT(m)); }

PolygonSet erode(const PolygonSet& set, const Polygon& b) {
  if (set.is_empty()) return set;
  // y ∉ X ⊖ B iff y + b ∉ X for some b ∈ B iff y ∈ X^c ⊕ (−B); Dom \ X stands for X^c
  // near X when Dom reaches beyond X by more than B's extent.
  double extent = 0;
  std::vector<Point> reflected;
  for (const Point& v : b.vertices()) {
    extent = std::max({extent, std::abs(CGAL::to_double(v.x())), std::abs(CGAL::to_double(v.y()))});
    reflected.push_back(Point(-v.x(), -v.y()));
  }
  const Polygon minus_b(reflected.begin(), reflected.end());  // a half-turn: orientation kept
  PolygonSet outside = domain_around(set, 2 * extent + 1);
  outside.difference(set);
  return difference(set, minkowski_sum(outside, minus_b));
}

PolygonSet erode_square(const PolygonSet& set, double m) {
  if (set.is_empty() || m <= 0) return set;
  return erode(set, margin_square(m));
}

PolygonSet dilate_square(const PolygonSet& set, double m) {
  if (set.is_empty() || m <= 0) return set;
  return minkowski_sum(set, margin_square(m));
}

namespace {

/// A ring without consecutive repeats (rounding may merge two vertices).
std::vector<Vec2> without_repeats(const std::vector<Vec2>& ring) {
  std::vector<Vec2> out;
  for (const Vec2& v : ring)
    if (out.empty() || v.x != out.back().x || v.y != out.back().y) out.push_back(v);
  while (out.size() > 1 && out.front().x == out.back().x && out.front().y == out.back().y) out.pop_back();
  return out;
}

/// The union of `holes` (their repeats dropped) when every one is simple, inside `outer` and
/// apart from the others (their interiors disjoint: the union's area is the sum of theirs),
/// else nothing. One join and one subset test for all of them: tested one at a time against
/// the holes joined so far, a set of many holes cost quadratic time (4.3 s on one core for the
/// launch region of Key West with the imaging sonar, of about 400 holes).
std::optional<PolygonSet> holes_apart_within(std::vector<std::vector<Vec2>>& holes, const PolygonSet& outer) {
  std::vector<PolygonSet> each;
  FT sum = 0;
  for (std::vector<Vec2>& h : holes) {
    h = without_repeats(h);
    if (polygon_problem(h)) return std::nullopt;
    Polygon ring = checked_polygon(h);
    sum += CGAL::abs(ring.area());
    each.emplace_back(std::move(ring));
  }
  PolygonSet all = join_all(each);
  if (area(all) != sum || !is_subset(all, outer)) return std::nullopt;
  return all;
}

}  // namespace

std::optional<PolygonSet> written_region(PlainPolygon& p, bool drop_bad_holes) {
  p.outer = without_repeats(p.outer);
  if (polygon_problem(p.outer)) return std::nullopt;
  PolygonSet outer(checked_polygon(p.outer));
  if (p.holes.empty()) return outer;  // not a copy of it (a difference with nothing copies)
  if (std::optional<PolygonSet> holes = holes_apart_within(p.holes, outer)) return difference(outer, *holes);
  // One at a time: which holes are bad (dropped, or nothing).
  std::vector<std::vector<Vec2>> kept;
  PolygonSet holes;
  for (std::vector<Vec2>& h : p.holes) {
    h = without_repeats(h);
    bool good = !polygon_problem(h);
    PolygonSet hole;
    if (good) {
      hole = PolygonSet(checked_polygon(h));
      good = is_subset(hole, outer) && intersection(hole, holes).is_empty();
    }
    if (!good) {
      if (drop_bad_holes) continue;
      return std::nullopt;
    }
    holes.join(hole);
    kept.push_back(std::move(h));
  }
  p.holes = std::move(kept);
  return difference(outer, holes);
}

namespace {

/// Doubles for a certified set, rounded toward its side: an inner set is eroded by eps before
/// rounding (a bad component is dropped: it only removes points) and must hold what is written;
/// an outer set is dilated (a bad hole is dropped: it only adds points) and must be held by it.
/// The written components must not overlap (union area = sum of areas). Tries growing eps.
PlainPolygonSet certified_plain(const PolygonSet& set, bool inner) {
  for (double eps : {1e-6, 1e-5, 1e-4, 1e-3}) {
    PlainPolygonSet kept;
    std::vector<PolygonSet> regions;
    FT claimed_area = 0;
    bool whole = true;
    for (PlainPolygon& p : to_plain_exact(inner ? erode_square(set, eps) : dilate_square(set, eps))) {
      std::optional<PolygonSet> region = written_region(p, !inner);
      if (!region) {
        if (inner) continue;
        whole = false;
        break;
      }
      claimed_area += area(*region);
      regions.push_back(std::move(*region));
      kept.push_back(std::move(p));
    }
    const PolygonSet claimed = join_all(regions);  // one join (one by one: quadratic time)
    const bool holds = inner ? is_subset(claimed, set) : is_subset(set, claimed);
    if (whole && holds && area(claimed) == claimed_area) return kept;
  }
  throw InternalError(std::string("could not write ") +
                      (inner ? "an inner set certified inside" : "an outer set certified around") +
                      " its exact set");
}

}  // namespace

PlainPolygonSet to_plain_inside(const InnerSet& set) { return certified_plain(set, true); }

PlainPolygonSet to_plain_around(const OuterSet& set) { return certified_plain(set, false); }

}  // namespace revisit::geometry
