// geometry::written_inset: the erosion of an inner set by a small square and its certified
// writing in one pass over its rings, certified by exact predicates (no boolean operation on
// the set itself), with the exact erosion as the fallback.
//
// Why the certificate proves region ⊕ Q ⊆ S (S the set, Q = [−d, d]², A = region ⊕ Q, and
// region the union of the written polygons W_k, closed):
//  * A = region ∪ (∂region ⊕ Q): a point x + q of A outside region leaves region along x + tq
//    at a boundary point b, and x + q = b + (1 − t)q with (1 − t)q ∈ Q (Q is convex, 0 ∈ Q).
//  * ∂A ⊆ ∂region ⊕ Q (x + q with x interior to region is interior to A), and ∂region lies on
//    the written edges: ∂A lies in the union of the written edges swept by Q.
//  1. No edge of S meets a swept written edge, so ∂S ∩ ∂A = ∅: each ring of S (connected)
//     lies wholly in A's interior or wholly outside A.
//  2. Each ring of S has its first vertex outside region and (by 1) off every swept edge, so
//     outside A: ∂S ∩ A = ∅.
//  3. Each W_k has its first vertex inside S: W_k ⊕ Q is connected, misses ∂S and meets S's
//     interior, so lies in S. A is the union of the W_k ⊕ Q.
// Nothing here depends on how the rings were built: the offset below only has to be good
// enough to pass, and a wrong one costs the fallback, never soundness.
#include "revisit/geometry/inset.h"

#include <CGAL/Interval_nt.h>
#include <CGAL/Simple_cartesian.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <iterator>
#include <limits>
#include <optional>
#include <vector>

#include "revisit/core/plain_geometry.h"
#include "revisit/geometry/polygon_ops.h"

namespace revisit::geometry {
namespace {

/// How much further in than d the rings are offset, metres: room for the doubles' rounding of
/// the offset vertices (an ulp of a local coordinate is 2e-12 m at 10 km) many times over, as
/// to_plain_inside's first erosion.
constexpr double kSlack_m = 1e-6;

Vec2 plus(const Vec2& a, const Vec2& b) { return {a.x + b.x, a.y + b.y}; }
Vec2 minus(const Vec2& a, const Vec2& b) { return {a.x - b.x, a.y - b.y}; }
Vec2 times(double s, const Vec2& a) { return {s * a.x, s * a.y}; }
double cross(const Vec2& a, const Vec2& b) { return a.x * b.y - a.y * b.x; }
double dot(const Vec2& a, const Vec2& b) { return a.x * b.x + a.y * b.y; }

/// The corners of [−e, e]², clockwise from (e, e).
Vec2 corner(int k, double e) {
  static constexpr int kSx[4] = {1, 1, -1, -1}, kSy[4] = {1, -1, -1, 1};
  return {kSx[k] * e, kSy[k] * e};
}

/// A corner of the square farthest along n (on an axis either of two; both are on the line).
int supporting_corner(const Vec2& n) {
  if (n.x >= 0) return n.y >= 0 ? 0 : 1;
  return n.y >= 0 ? 3 : 2;
}

/// A moved edge of an offset ring: the line through `at` along `along` (an edge of the ring, or
/// a side of the square where the ring turns sharply right).
struct MovedEdge {
  Vec2 at, along;
};

/// Where the lines of two consecutive moved edges cross; on collinear ones, the second's point.
std::optional<Vec2> joint(const MovedEdge& a, const MovedEdge& b) {
  const double turn = cross(a.along, b.along);
  if (turn == 0) {
    if (cross(a.along, minus(b.at, a.at)) != 0) return std::nullopt;  // parallel, apart
    return b.at;
  }
  return plus(a.at, times(cross(minus(b.at, a.at), b.along) / turn, a.along));
}

/// A ring (interior on its left, no repeated vertex) offset inward by the square [−e, e]²:
/// each edge moved by the corner supporting the square along its inward normal, the moved
/// edges cut where their lines cross — where the ring turns left, that is the erosion's
/// vertex; where it turns right by less than a right angle it lies beyond the square's corner,
/// inside the erosion, by less than e — and where it turns right more sharply joined around
/// the square (its sides between the two corners become moved edges too), as the erosion does.
/// A moved edge that comes out reversed (an edge shorter than the offset, collapsed) is left
/// out and its neighbours cut anew, until none is; nothing where that leaves too few.
std::optional<std::vector<Vec2>> offset_ring(const std::vector<Vec2>& ring, double e) {
  const std::size_t n = ring.size();
  std::vector<Vec2> along(n);
  std::vector<int> k(n);
  for (std::size_t i = 0; i < n; ++i) {
    along[i] = minus(ring[(i + 1) % n], ring[i]);
    k[i] = supporting_corner({-along[i].y, along[i].x});  // the left normal's signs
  }
  std::vector<MovedEdge> moved;
  for (std::size_t i = 0; i < n; ++i) {
    moved.push_back({plus(ring[i], corner(k[i], e)), along[i]});
    const std::size_t next = (i + 1) % n;
    const double turn = cross(along[i], along[next]);
    if (turn > 0 || (turn < 0 && dot(along[i], along[next]) > 0) || (turn == 0 && k[i] == k[next])) continue;
    for (int c = k[i]; c != k[next]; c = (c + 1) % 4)
      moved.push_back({plus(ring[next], corner(c, e)), minus(corner((c + 1) % 4, e), corner(c, e))});
  }
  // vertex[j] joins moved[j − 1] and moved[j].
  std::vector<Vec2> vertex(moved.size());
  auto join_at = [&](std::size_t j) {
    const std::optional<Vec2> v = joint(moved[(j + moved.size() - 1) % moved.size()], moved[j]);
    if (v) vertex[j] = *v;
    return v.has_value();
  };
  for (std::size_t j = 0; j < moved.size(); ++j)
    if (!join_at(j)) return std::nullopt;
  for (bool dropped = true; dropped;) {
    dropped = false;
    for (std::size_t j = 0; j < moved.size() && moved.size() >= 3; ++j) {
      const std::size_t m = moved.size(), next = (j + 1) % m;
      if (dot(minus(vertex[next], vertex[j]), moved[j].along) >= 0) continue;
      moved.erase(moved.begin() + static_cast<std::ptrdiff_t>(j));
      vertex.erase(vertex.begin() + static_cast<std::ptrdiff_t>(j));
      if (moved.size() < 3 || !join_at(j % moved.size())) return std::nullopt;
      dropped = true;
      j = j > 0 ? j - 1 : 0;
    }
  }
  if (moved.size() < 3) return std::nullopt;
  return vertex;
}

/// Where segments pq and rs cross properly (in doubles), or nothing.
std::optional<Vec2> crossing(const Vec2& p, const Vec2& q, const Vec2& r, const Vec2& s) {
  const Vec2 pq = minus(q, p), rs = minus(s, r);
  const double denominator = cross(pq, rs);
  if (denominator == 0) return std::nullopt;
  const double t = cross(minus(r, p), rs) / denominator, u = cross(minus(r, p), pq) / denominator;
  if (!(t > 0 && t < 1 && u > 0 && u < 1)) return std::nullopt;
  return plus(p, times(t, pq));
}

/// The offset ring with its small loops cut out, or nothing where a loop is a piece the
/// erosion keeps. Where an edge shorter than the offset collapses, the moved edges around it
/// cross within a few steps and enclose a loop turning against the ring — points the square
/// sweeps from the ring, which the erosion does not keep — and it is replaced by the crossing.
/// A loop turning with the ring is where the erosion splits the ring at a neck (or joins two
/// rings): that is left to the exact erosion. Decided in doubles: the certificate checks the
/// result.
std::optional<std::vector<Vec2>> without_small_loops(std::vector<Vec2> ring) {
  constexpr std::size_t kReach = 8;  // edges ahead that a loop may span
  const bool counter_clockwise = signed_ring_area(ring) > 0;
  for (std::size_t i = 0; ring.size() > kReach + 3 && i < ring.size();) {
    const std::size_t n = ring.size();
    bool cut = false;
    for (std::size_t k = 2; k <= kReach && !cut; ++k) {
      const std::size_t j = (i + k) % n;
      const std::optional<Vec2> x = crossing(ring[i], ring[(i + 1) % n], ring[j], ring[(j + 1) % n]);
      if (!x) continue;
      std::vector<Vec2> loop{*x};
      for (std::size_t m = 1; m <= k; ++m) loop.push_back(ring[(i + m) % n]);
      if ((signed_ring_area(loop) > 0) == counter_clockwise) return std::nullopt;
      // Replace ring[i + 1 .. i + k] by x.
      std::vector<Vec2> next;
      next.reserve(n);
      for (std::size_t m = 0; m < n; ++m) {
        const std::size_t offset = (m + n - i) % n;  // position after i
        if (offset == 1) next.push_back(*x);
        if (offset >= 1 && offset <= k) continue;
        next.push_back(ring[m]);
      }
      ring = std::move(next);
      cut = true;
    }
    if (cut)
      i = i >= kReach ? i - kReach : 0;
    else
      ++i;
  }
  return ring;
}

double perimeter(const std::vector<Vec2>& ring) {
  double p = 0;
  for (std::size_t i = 0; i < ring.size(); ++i) {
    const Vec2 d = minus(ring[(i + 1) % ring.size()], ring[i]);
    p += std::hypot(d.x, d.y);
  }
  return p;
}

/// A coordinate rounded down to the grid of 2^-26 m (15 nm): from its interval where that lies
/// in one grid cell (as it almost always does), from its exact value otherwise. The same double
/// whatever the lazy number's history — an earlier exact evaluation only narrows the interval,
/// which stays in its cell — so what is written does not depend on the thread count, without
/// the exact evaluation of every vertex a nearest rounding needs (each costs a call_once and a
/// futex system call in CGAL's thread-safe lazy kernel: a third of the time when it was done).
double grid_floor(const FT& x) {
  constexpr double kGrid = 0x1p-26;
  const std::pair<double, double> i = CGAL::to_interval(x);
  const double lo = std::floor(i.first / kGrid);
  if (lo == std::floor(i.second / kGrid)) return lo * kGrid;
  double k = std::floor(CGAL::to_double(x.exact()) / kGrid);
  if (FT(k * kGrid) > x) k -= 1;
  if (FT((k + 1) * kGrid) <= x) k += 1;
  return k * kGrid;
}

/// A ring's vertices on the grid, without repeats.
std::vector<Vec2> plain_vertices(const Polygon& ring) {
  std::vector<Vec2> out;
  for (const Point& v : ring.vertices()) {
    const Vec2 p{grid_floor(v.x()), grid_floor(v.y())};
    if (out.empty() || p.x != out.back().x || p.y != out.back().y) out.push_back(p);
  }
  while (out.size() > 1 && out.front().x == out.back().x && out.front().y == out.back().y) out.pop_back();
  return out;
}

/// A closed ring simplified (Douglas–Peucker) so that every vertex left out lies within tau of
/// the ring kept, and so every point of the ring: edges far shorter than an offset, whose
/// collapse the offset's loop cut cannot always mend, are gone.
std::vector<Vec2> simplified(const std::vector<Vec2>& ring, double tau) {
  const std::size_t n = ring.size();
  if (n < 4) return ring;
  std::size_t far = 0;
  for (std::size_t i = 1; i < n; ++i)
    if (std::hypot(ring[i].x - ring[0].x, ring[i].y - ring[0].y) >
        std::hypot(ring[far].x - ring[0].x, ring[far].y - ring[0].y))
      far = i;
  std::vector<bool> keep(n, false);
  keep[0] = keep[far] = true;
  std::vector<std::pair<std::size_t, std::size_t>> todo{{0, far}, {far, n}};  // index n stands for 0
  while (!todo.empty()) {
    const auto [a, b] = todo.back();
    todo.pop_back();
    double worst = tau;
    std::size_t at = 0;
    for (std::size_t i = a + 1; i < b; ++i) {
      const double d = segment_point_distance(ring[a], ring[b % n], ring[i]);
      if (d > worst) worst = d, at = i;
    }
    if (at == 0) continue;
    keep[at] = true;
    todo.push_back({a, at});
    todo.push_back({at, b});
  }
  std::vector<Vec2> out;
  for (std::size_t i = 0; i < n; ++i)
    if (keep[i]) out.push_back(ring[i]);
  return out;
}

/// The offset polygons, or nothing where a ring does not offset into a ring of its own
/// orientation. With tau > 0 the rings are first simplified by tau, and offset by e + tau. A component
/// thinner than the square (area at most e times half its perimeter: a polygon of inradius e at most) is left
/// out: its erosion is empty or a sliver, and leaving it out only removes points.
std::optional<PlainPolygonSet> offset_polygons(const std::vector<PolygonWithHoles>& parts, double e,
                                               double tau) {
  auto offset_of = [&](const std::vector<Vec2>& ring) -> std::optional<std::vector<Vec2>> {
    std::optional<std::vector<Vec2>> offset = offset_ring(tau > 0 ? simplified(ring, tau) : ring, e + tau);
    if (!offset) return std::nullopt;
    return without_small_loops(std::move(*offset));
  };
  PlainPolygonSet out;
  for (const PolygonWithHoles& part : parts) {
    const std::vector<Vec2> outer = plain_vertices(part.outer_boundary());
    if (outer.size() < 3) return std::nullopt;
    if (signed_ring_area(outer) <= e * perimeter(outer) / 2) continue;
    PlainPolygon p;
    std::optional<std::vector<Vec2>> offset = offset_of(outer);
    if (!offset || !(signed_ring_area(*offset) > 0)) return std::nullopt;
    p.outer = std::move(*offset);
    for (auto h = part.holes_begin(); h != part.holes_end(); ++h) {
      const std::vector<Vec2> hole = plain_vertices(*h);
      if (hole.size() < 3) return std::nullopt;
      offset = offset_of(hole);
      if (!offset || !(signed_ring_area(*offset) < 0)) return std::nullopt;  // CGAL's holes are clockwise
      p.holes.push_back(std::move(*offset));
    }
    out.push_back(std::move(p));
  }
  return out;
}

/// A written edge ab swept by the square Q = [−d, d]² (d > 0), held by three convex
/// quadrilaterals (counter-clockwise) with corners in doubles. Exactly, ab ⊕ Q is the union of
/// the squares a + Q, b + Q and the band ab ⊕ [c₋, c₊] between them, c₊ and c₋ the corners of Q
/// farthest to the left and to the right of ab (a point a + t·(b − a) + q lies in the band once
/// q is moved along ab onto the diagonal [c₋, c₊], and in an end's square otherwise, Q being
/// convex). Rounded so that they still hold it: the squares' sides with half-side d + 1e-9 m,
/// each rounded outward; the band's corners each rounded away from the band along both axes —
/// the way its corner of Q points, whose signs are those of the band's outward normal there,
/// so its long sides only move out, and its ends move by an ulp or two, which the end squares'
/// extra nanometre covers. Corners in doubles keep the tests' predicates on doubles (no lazy
/// construction to evaluate), and a known order needs no convex hull, which would meet
/// collinear corners only an exact evaluation decides.
std::array<std::array<Vec2, 4>, 3> swept_edge(const Vec2& a, const Vec2& b, double d) {
  constexpr double kInf = std::numeric_limits<double>::infinity();
  auto outward = [&](double v, int sign, double by) {
    return sign > 0 ? std::nextafter(v + by, kInf) : std::nextafter(v - by, -kInf);
  };
  auto at = [&](const Vec2& v, int corner_index, double by) {
    const Vec2 c = corner(corner_index, 1);
    return Vec2{outward(v.x, c.x > 0 ? 1 : -1, by), outward(v.y, c.y > 0 ? 1 : -1, by)};
  };
  const double grown = d + 1e-9;
  auto square = [&](const Vec2& v) {
    return std::array<Vec2, 4>{at(v, 2, grown), at(v, 1, grown), at(v, 0, grown), at(v, 3, grown)};
  };
  const Vec2 left{-(b.y - a.y), b.x - a.x};
  const int plus = supporting_corner(left), minus_corner = supporting_corner({-left.x, -left.y});
  return {
      square(a), square(b),
      std::array<Vec2, 4>{at(a, minus_corner, d), at(b, minus_corner, d), at(b, plus, d), at(a, plus, d)}};
}

/// Whether a segment s0s1 meets a convex polygon (counter-clockwise, of positive area),
/// closed: they are apart exactly when the segment lies strictly outside one of the polygon's
/// edges, or the polygon strictly on one side of the segment's line (the separating axes of
/// two convex sets are their edges' normals). On any points, with `orient` giving an
/// orientation or nothing where it cannot tell: nothing where one that matters is unknown.
template <class P, class Orient>
std::optional<bool> segment_meets_hull(const P& s0, const P& s1, const std::array<P, 4>& hull,
                                       Orient orient) {
  for (std::size_t i = 0; i < hull.size(); ++i) {
    const P& p = hull[i];
    const P& q = hull[(i + 1) % hull.size()];
    const auto o0 = orient(p, q, s0), o1 = orient(p, q, s1);
    if (!o0 || !o1) return std::nullopt;
    if (*o0 == CGAL::RIGHT_TURN && *o1 == CGAL::RIGHT_TURN) return false;
  }
  const auto side = orient(s0, s1, hull.front());
  if (!side) return std::nullopt;
  if (*side == CGAL::COLLINEAR) return true;
  for (const P& h : hull) {
    const auto o = orient(s0, s1, h);
    if (!o) return std::nullopt;
    if (*o != *side) return true;
  }
  return false;
}

/// Whether the set's edge s meets the convex quadrilateral `hull` (closed, corners in
/// doubles). First on intervals — the lazy points' approximations hold their exact
/// coordinates, and the corners are exact — which decide nearly every pair without making a
/// lazy point of a corner; exactly where an orientation is too close to call.
bool meets_convex(const Segment& s, const std::array<Vec2, 4>& hull) {
  using IntervalPoint = CGAL::Simple_cartesian<CGAL::Interval_nt<false>>::Point_2;
  {
    CGAL::Protect_FPU_rounding<true> upward;  // Interval_nt<false> computes in this mode
    std::array<IntervalPoint, 4> corners;
    for (std::size_t i = 0; i < 4; ++i) corners[i] = IntervalPoint(hull[i].x, hull[i].y);
    const auto on_intervals = [](const IntervalPoint& a, const IntervalPoint& b,
                                 const IntervalPoint& c) -> std::optional<CGAL::Orientation> {
      const CGAL::Uncertain<CGAL::Orientation> o = CGAL::orientation(a, b, c);
      if (!o.is_certain()) return std::nullopt;
      return o.make_certain();
    };
    if (const std::optional<bool> met =
            segment_meets_hull(CGAL::approx(s.source()), CGAL::approx(s.target()), corners, on_intervals))
      return *met;
  }
  std::array<Point, 4> corners;
  for (std::size_t i = 0; i < 4; ++i) corners[i] = exact_point(hull[i]);
  const auto exactly = [](const Point& a, const Point& b,
                          const Point& c) -> std::optional<CGAL::Orientation> {
    return CGAL::orientation(a, b, c);
  };
  return *segment_meets_hull(s.source(), s.target(), corners, exactly);
}

/// A box in doubles around an edge, widened past the rounding of its bounds: a prefilter that
/// only skips pairs whose boxes are apart.
struct EdgeBox {
  double xlo, ylo, xhi, yhi;
};
EdgeBox widened_box(double xlo, double ylo, double xhi, double yhi) {
  auto down = [](double v) { return v - 1e-9 * (1 + std::abs(v)); };
  auto up = [](double v) { return v + 1e-9 * (1 + std::abs(v)); };
  return {down(xlo), down(ylo), up(xhi), up(yhi)};
}

/// Calls meet(i, j) for every pair of boxes a[i], b[j] that overlap (closed), until it returns
/// false: a sweep in x over both lists, each keeping the boxes still open. Returns whether it
/// ran to the end.
template <class Meet>
bool for_overlapping(const std::vector<EdgeBox>& a, const std::vector<EdgeBox>& b, Meet meet) {
  auto by_xlo = [](const std::vector<EdgeBox>& boxes) {
    std::vector<std::size_t> order(boxes.size());
    for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
    std::sort(order.begin(), order.end(),
              [&](std::size_t l, std::size_t r) { return boxes[l].xlo < boxes[r].xlo; });
    return order;
  };
  const std::vector<std::size_t> oa = by_xlo(a), ob = by_xlo(b);
  std::vector<std::size_t> open_a, open_b;
  std::size_t i = 0, j = 0;
  auto close_before = [](std::vector<std::size_t>& open, const std::vector<EdgeBox>& boxes, double x) {
    open.erase(std::remove_if(open.begin(), open.end(), [&](std::size_t k) { return boxes[k].xhi < x; }),
               open.end());
  };
  auto y_overlap = [](const EdgeBox& l, const EdgeBox& r) { return l.ylo <= r.yhi && r.ylo <= l.yhi; };
  while (i < oa.size() || j < ob.size()) {
    if (j == ob.size() || (i < oa.size() && a[oa[i]].xlo <= b[ob[j]].xlo)) {
      const std::size_t k = oa[i++];
      close_before(open_b, b, a[k].xlo);
      for (std::size_t l : open_b)
        if (y_overlap(a[k], b[l]) && !meet(k, l)) return false;
      open_a.push_back(k);
    } else {
      const std::size_t l = ob[j++];
      close_before(open_a, a, b[l].xlo);
      for (std::size_t k : open_a)
        if (y_overlap(a[k], b[l]) && !meet(k, l)) return false;
      open_b.push_back(l);
    }
  }
  return true;
}

/// Step 1 of the proof: no edge of `set` meets a written edge swept by [−d, d]².
bool edges_apart(const std::vector<Segment>& set_edges, const PlainPolygonSet& written, double d) {
  std::vector<std::pair<Vec2, Vec2>> edges;
  for (const PlainPolygon& p : written) {
    std::vector<const std::vector<Vec2>*> rings{&p.outer};
    for (const auto& h : p.holes) rings.push_back(&h);
    for (const std::vector<Vec2>* r : rings)
      for (std::size_t i = 0; i < r->size(); ++i) edges.push_back({(*r)[i], (*r)[(i + 1) % r->size()]});
  }
  std::vector<EdgeBox> set_boxes, written_boxes;
  for (const Segment& e : set_edges) {
    // Intervals that hold the exact coordinates.
    const auto x0 = CGAL::to_interval(e.source().x()), y0 = CGAL::to_interval(e.source().y());
    const auto x1 = CGAL::to_interval(e.target().x()), y1 = CGAL::to_interval(e.target().y());
    set_boxes.push_back(widened_box(std::min(x0.first, x1.first), std::min(y0.first, y1.first),
                                    std::max(x0.second, x1.second), std::max(y0.second, y1.second)));
  }
  for (const auto& [a, b] : edges)
    written_boxes.push_back(widened_box(std::min(a.x, b.x) - d, std::min(a.y, b.y) - d,
                                        std::max(a.x, b.x) + d, std::max(a.y, b.y) + d));
  std::vector<std::optional<std::array<std::array<Vec2, 4>, 3>>> swept(edges.size());
  return for_overlapping(set_boxes, written_boxes, [&](std::size_t s, std::size_t w) {
    const auto& [a, b] = edges[w];
    if (d == 0) return !CGAL::do_intersect(set_edges[s], Segment(exact_point(a), exact_point(b)));
    if (!swept[w]) swept[w] = swept_edge(a, b, d);
    for (const std::array<Vec2, 4>& part : *swept[w])
      if (meets_convex(set_edges[s], part)) return false;
    return true;
  });
}

/// The certificate of the proof above for `written`, whose exact region is `region`.
bool certified(const std::vector<PolygonWithHoles>& parts, const PolygonSet& set,
               const PlainPolygonSet& written, const PolygonSet& region, double d) {
  for (const PlainPolygon& p : written)  // 3
    if (locate(set, exact_point(p.outer.front())) != Certainty::Inside) return false;
  std::vector<Segment> set_edges;
  for (const PolygonWithHoles& part : parts) {
    std::vector<const Polygon*> rings{&part.outer_boundary()};
    for (auto h = part.holes_begin(); h != part.holes_end(); ++h) rings.push_back(&*h);
    for (const Polygon* r : rings) {
      if (locate(region, *r->vertices_begin()) != Certainty::Outside) return false;  // 2
      for (auto e = r->edges_begin(); e != r->edges_end(); ++e) set_edges.push_back(*e);
    }
  }
  return edges_apart(set_edges, written, d);  // 1
}

/// The fast way from rings offset by e (simplified by tau first if tau > 0), or nothing where
/// it does not certify.
std::optional<WrittenInset> offset_inset(const std::vector<PolygonWithHoles>& parts, const PolygonSet& set,
                                         double d, double tau) {
  std::optional<PlainPolygonSet> written = offset_polygons(parts, d + kSlack_m, tau);
  if (!written) return std::nullopt;
  std::vector<PolygonSet> regions;
  for (PlainPolygon& p : *written) {
    std::optional<PolygonSet> r = written_region(p, false);
    if (!r) return std::nullopt;
    regions.push_back(std::move(*r));
  }
  // One join of all of them (joined one by one into the growing region, a set of many
  // components cost quadratic time); a single one as it is (a join into nothing copies).
  PolygonSet region = regions.size() == 1 ? std::move(regions.front()) : join_all(regions);
  // Interior-disjoint polygons, as to_plain_inside writes them: two that overlap would have
  // been joined into one (as would two that touch, which is only left to the fallback).
  if (region.number_of_polygons_with_holes() != written->size()) return std::nullopt;
  if (!certified(parts, set, *written, region, d)) return std::nullopt;
  return WrittenInset{InnerSet(std::move(region)), std::move(*written)};
}

}  // namespace

WrittenInset written_inset(const InnerSet& set, double d) {
  if (set->is_empty()) return {};
  std::vector<PolygonWithHoles> parts;
  set->polygons_with_holes(std::back_inserter(parts));
  bool bounded = true;
  for (const PolygonWithHoles& p : parts) bounded = bounded && !p.is_unbounded();
  // The rings as they are; where that fails (mostly an edge far shorter than the square next
  // to a sharp corner), once more from rings simplified by a quarter of the offset, which
  // costs a band of that width.
  if (bounded)
    for (double tau : {0.0, (d + kSlack_m) / 4})
      if (std::optional<WrittenInset> fast = offset_inset(parts, set.get(), d, tau)) return std::move(*fast);
  WrittenInset exact;
  exact.region = InnerSet(erode_square(set.get(), d));  // an erosion of an inner set is inner
  exact.written = to_plain_inside(exact.region);
  return exact;
}

}  // namespace revisit::geometry
