#include "revisit/geometry/clearance.h"

#include <algorithm>
#include <cmath>
#include <iterator>
#include <queue>
#include <vector>

#include "revisit/core/plain_geometry.h"
#include "revisit/geometry/polygon_ops.h"

namespace revisit::geometry {
namespace {

/// Distance from p to the segment ab (doubles: the search only).
double segment_distance(const Vec2& p, const Vec2& a, const Vec2& b) {
  const double dx = b.x - a.x, dy = b.y - a.y;
  const double len2 = dx * dx + dy * dy;
  double t = len2 > 0 ? ((p.x - a.x) * dx + (p.y - a.y) * dy) / len2 : 0;
  t = std::clamp(t, 0.0, 1.0);
  return std::hypot(p.x - (a.x + t * dx), p.y - (a.y + t * dy));
}

/// Distance from p to the boundary of the set, positive inside and negative outside.
double signed_distance(const PlainPolygonSet& set, const Vec2& p) {
  double d = HUGE_VAL;
  bool inside = false;
  auto ring = [&](const std::vector<Vec2>& r) {
    for (std::size_t i = 0; i < r.size(); ++i) d = std::min(d, segment_distance(p, r[i], r[(i + 1) % r.size()]));
  };
  for (const PlainPolygon& poly : set) {
    ring(poly.outer);
    for (const auto& h : poly.holes) ring(h);
    inside = inside || in_polygon(poly, p);
  }
  return inside ? d : -d;
}

/// A square cell of the search: centre, half side, distance of the centre to the boundary.
struct Cell {
  Vec2 centre;
  double half = 0;
  double distance = 0;
  /// No point of the cell is farther than this from the boundary (inside).
  double potential() const { return distance + half * std::sqrt(2.0); }
};

/// The nearest multiple of a micrometre: a readable centre (it is certified after rounding).
double micrometres(double v) { return std::round(v * 1e6) / 1e6; }

}  // namespace

double certified_clearance(const PolygonSet& set, const Vec2& c) {
  const Point p = exact_point(c);
  if (set.oriented_side(p) != CGAL::ON_POSITIVE_SIDE) return 0;
  std::vector<PolygonWithHoles> parts;
  set.polygons_with_holes(std::back_inserter(parts));
  std::optional<FT> nearest;
  auto ring = [&](const Polygon& r) {
    for (auto e = r.edges_begin(); e != r.edges_end(); ++e) {
      const FT d2 = CGAL::squared_distance(p, *e);
      if (!nearest || d2 < *nearest) nearest = d2;
    }
  };
  for (const PolygonWithHoles& part : parts) {
    if (!part.is_unbounded()) ring(part.outer_boundary());
    for (auto h = part.holes_begin(); h != part.holes_end(); ++h) ring(*h);
  }
  if (!nearest) return 0;  // an unbounded set without edges: no inner set is one
  const auto exact = nearest->exact();
  // The double below the exact root, checked exactly: r² < d² (strict: the closed disk stays
  // off the boundary). Rounded down to a micrometre for the reader; still below.
  double r = std::floor(std::sqrt(CGAL::to_double(exact)) * 1e6) / 1e6;
  while (r > 0 && !(FT(r) * FT(r) < *nearest)) r = std::nextafter(r, 0.0);
  return std::max(r, 0.0);
}

std::optional<Disk> largest_inscribed_disk(const InnerSet& set) {
  if (set->is_empty()) return std::nullopt;
  // The exact coordinates rounded: the same doubles for the same set, so the same disk.
  const PlainPolygonSet plain = to_plain_exact(set.get());
  Box box = Box::empty();
  for (const PlainPolygon& p : plain)
    for (const Vec2& v : p.outer) box.extend(v.x, v.y);
  if (box.is_empty()) return std::nullopt;
  const double size = std::max(box.max_side(), 1e-9);
  // Stop once no cell can beat the best by more than this: 0.1 % of the set's size, at least
  // a micrometre (the centre is rounded to that).
  const double precision = std::max(1e-3 * size, 1e-6);
  auto less_promising = [](const Cell& a, const Cell& b) { return a.potential() < b.potential(); };
  std::priority_queue<Cell, std::vector<Cell>, decltype(less_promising)> queue(less_promising);
  auto push = [&](double x, double y, double half) {
    queue.push(Cell{{x, y}, half, signed_distance(plain, {x, y})});
  };
  // Square cells over the box, as many along the short side as its length allows (at least
  // one): thin sets are covered without a huge first layer.
  const double side = std::max(std::min(box.width(), box.height()), size / 64);
  for (double x = box.xmin; x < box.xmax + side * 1e-9; x += side)
    for (double y = box.ymin; y < box.ymax + side * 1e-9; y += side) push(x + side / 2, y + side / 2, side / 2);
  Cell best{{0, 0}, 0, -HUGE_VAL};
  // Seed with every part's vertex average, often a good start for convex parts.
  for (const PlainPolygon& p : plain) {
    Vec2 m{0, 0};
    for (const Vec2& v : p.outer) m = {m.x + v.x / p.outer.size(), m.y + v.y / p.outer.size()};
    const Cell c{m, 0, signed_distance(plain, m)};
    if (c.distance > best.distance) best = c;
  }
  // Best first; a bounded number of cells (each costs one pass over the edges).
  for (int processed = 0; !queue.empty() && processed < 200000; ++processed) {
    const Cell cell = queue.top();
    queue.pop();
    if (cell.distance > best.distance) best = cell;
    if (cell.potential() - best.distance <= precision) continue;
    const double h = cell.half / 2;
    push(cell.centre.x - h, cell.centre.y - h, h);
    push(cell.centre.x + h, cell.centre.y - h, h);
    push(cell.centre.x - h, cell.centre.y + h, h);
    push(cell.centre.x + h, cell.centre.y + h, h);
  }
  Disk disk;
  disk.centre = {micrometres(best.centre.x), micrometres(best.centre.y)};
  disk.radius_m = certified_clearance(set.get(), disk.centre);
  // A set thinner than a micrometre everywhere (or one the rounded search missed): no disk.
  if (disk.radius_m <= 0) return std::nullopt;
  return disk;
}

}  // namespace revisit::geometry
