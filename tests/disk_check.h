// An exact check that a closed disk lies in the interior of a polygon set, written apart
// from geometry::certified_clearance: the centre located by CGAL's point location, and each
// boundary edge's nearest point to it found by hand in exact rationals (the projection
// parameter clamped to [0, 1]), farther than the radius.
#pragma once

#include <cmath>
#include <iterator>
#include <vector>

#include "revisit/core/kernel.h"
#include "revisit/geometry/polygon_ops.h"

namespace revisit::testing {

inline bool disk_inside_exactly(const PolygonSet& set, const Vec2& c, double r) {
  const Point p = geometry::exact_point(c);
  if (geometry::locate(set, p) != Certainty::Inside) return false;
  const FT r2 = FT(r) * FT(r);
  std::vector<PolygonWithHoles> parts;
  set.polygons_with_holes(std::back_inserter(parts));
  auto ring_clear = [&](const Polygon& ring) {
    for (auto e = ring.edges_begin(); e != ring.edges_end(); ++e) {
      const FT ax = e->source().x(), ay = e->source().y();
      const FT dx = e->target().x() - ax, dy = e->target().y() - ay;
      const FT len2 = dx * dx + dy * dy;
      FT t = len2 > 0 ? ((p.x() - ax) * dx + (p.y() - ay) * dy) / len2 : FT(0);
      if (t < 0) t = 0;
      if (t > 1) t = 1;
      const FT qx = ax + t * dx - p.x(), qy = ay + t * dy - p.y();
      if (!(qx * qx + qy * qy > r2)) return false;
    }
    return true;
  };
  for (const PolygonWithHoles& part : parts) {
    if (!ring_clear(part.outer_boundary())) return false;
    for (auto h = part.holes_begin(); h != part.holes_end(); ++h)
      if (!ring_clear(*h)) return false;
  }
  return true;
}

/// The point at distance `by` from c towards the set's boundary point nearest to c (doubles).
inline Vec2 moved_towards_boundary(const PlainPolygonSet& set, const Vec2& c, double by) {
  Vec2 best = c;
  double best_d = HUGE_VAL;
  auto ring = [&](const std::vector<Vec2>& r) {
    for (std::size_t i = 0; i < r.size(); ++i) {
      const Vec2 a = r[i], b = r[(i + 1) % r.size()];
      const double dx = b.x - a.x, dy = b.y - a.y, len2 = dx * dx + dy * dy;
      double t = len2 > 0 ? ((c.x - a.x) * dx + (c.y - a.y) * dy) / len2 : 0;
      t = std::fmin(1, std::fmax(0, t));
      const Vec2 q{a.x + t * dx, a.y + t * dy};
      const double d = std::hypot(q.x - c.x, q.y - c.y);
      if (d < best_d) best_d = d, best = q;
    }
  };
  for (const PlainPolygon& p : set) {
    ring(p.outer);
    for (const auto& h : p.holes) ring(h);
  }
  if (!(best_d > 0)) return c;
  return {c.x + (best.x - c.x) / best_d * by, c.y + (best.y - c.y) / best_d * by};
}

}  // namespace revisit::testing
