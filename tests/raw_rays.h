// Ray tests from the definitions, in long double, for the backprojection tests: where does
// the ray x + t·u(φ), t ≥ 0, first meet a set of polygons (with holes)?
#pragma once

#include <cmath>
#include <limits>

#include "raw_sensor.h"
#include "revisit/core/plain_polygon.h"

namespace revisit::testing {

inline bool in_ring(const std::vector<Vec2>& ring, P2 p) { return in_polygon(ring, p); }

inline bool in_set(const PlainPolygonSet& set, P2 p) {
  for (const PlainPolygon& poly : set) {
    if (!in_ring(poly.outer, p)) continue;
    bool in_hole = false;
    for (const auto& h : poly.holes) in_hole = in_hole || in_ring(h, p);
    if (!in_hole) return true;
  }
  return false;
}

/// Smallest t ≥ 0 with x + t·u(φ) on the closed set (0 inside it); +∞ if the ray misses.
inline Real first_hit(const PlainPolygonSet& set, P2 x, Real phi) {
  if (in_set(set, x)) return 0;
  const Real ux = std::cos(phi), uy = std::sin(phi);
  Real best = std::numeric_limits<Real>::infinity();
  auto edges = [&](const std::vector<Vec2>& ring) {
    for (std::size_t i = 0; i < ring.size(); ++i) {
      const Vec2& p = ring[i];
      const Vec2& q = ring[(i + 1) % ring.size()];
      const Real ex = q.x - p.x, ey = q.y - p.y;
      const Real den = ux * ey - uy * ex;
      if (den == 0) continue;
      const Real wx = p.x - x.x, wy = p.y - x.y;
      const Real t = (wx * ey - wy * ex) / den;
      const Real s = (wx * uy - wy * ux) / den;
      if (t >= 0 && s >= 0 && s <= 1) best = std::min(best, t);
    }
  };
  for (const PlainPolygon& poly : set) {
    edges(poly.outer);
    for (const auto& h : poly.holes) edges(h);
  }
  return best;
}

}  // namespace revisit::testing
