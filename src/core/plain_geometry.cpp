#include "revisit/core/plain_geometry.h"

#include <algorithm>
#include <cmath>

namespace revisit {

double signed_ring_area(const std::vector<Vec2>& r) {
  double a = 0;
  for (std::size_t i = 0; i < r.size(); ++i)
    a += r[i].x * r[(i + 1) % r.size()].y - r[(i + 1) % r.size()].x * r[i].y;
  return a / 2;
}

double ring_area(const std::vector<Vec2>& ring) { return std::abs(signed_ring_area(ring)); }

double polygon_area(const PlainPolygon& polygon) {
  double a = ring_area(polygon.outer);
  for (const auto& h : polygon.holes) a -= ring_area(h);
  return a;
}

double twice_signed_area(const std::vector<Vec2>& ring) {
  double sum = 0;
  if (ring.empty()) return sum;
  const Vec2 o = ring.front();
  for (std::size_t i = 0; i < ring.size(); ++i) {
    const Vec2& a = ring[i];
    const Vec2& b = ring[(i + 1) % ring.size()];
    // Trapezoids: better conditioned than x·y products.
    sum += ((a.x - o.x) - (b.x - o.x)) * ((a.y - o.y) + (b.y - o.y));
  }
  return sum;
}

double segment_point_distance(const Vec2& a, const Vec2& b, const Vec2& p, Vec2* closest) {
  const double dx = b.x - a.x, dy = b.y - a.y, dd = dx * dx + dy * dy;
  double t = dd > 0 ? ((p.x - a.x) * dx + (p.y - a.y) * dy) / dd : 0;
  t = std::clamp(t, 0.0, 1.0);
  const Vec2 c{a.x + t * dx, a.y + t * dy};
  if (closest) *closest = c;
  return std::hypot(c.x - p.x, c.y - p.y);
}

Vec2 centroid(const std::vector<Vec2>& shape) {
  if (shape.size() == 1) return shape.front();
  double a = 0, cx = 0, cy = 0;
  for (std::size_t i = 0; i < shape.size(); ++i) {
    const Vec2 p = shape[i], q = shape[(i + 1) % shape.size()];
    const double c = p.x * q.y - q.x * p.y;
    a += c;
    cx += (p.x + q.x) * c;
    cy += (p.y + q.y) * c;
  }
  return {cx / (3 * a), cy / (3 * a)};
}

bool in_ring(const std::vector<Vec2>& r, const Vec2& p) {
  if (r.size() < 3) return false;
  bool inside = false;
  for (std::size_t i = 0, j = r.size() - 1; i < r.size(); j = i++) {
    const Vec2 a = r[j], b = r[i];
    // On an edge: the polygon is closed.
    const double cross = (b.x - a.x) * (p.y - a.y) - (b.y - a.y) * (p.x - a.x);
    if (cross == 0 && std::min(a.x, b.x) <= p.x && p.x <= std::max(a.x, b.x) && std::min(a.y, b.y) <= p.y &&
        p.y <= std::max(a.y, b.y))
      return true;
    if ((b.y > p.y) != (a.y > p.y) && p.x < (a.x - b.x) * (p.y - b.y) / (a.y - b.y) + b.x) inside = !inside;
  }
  return inside;
}

bool in_polygon(const PlainPolygon& polygon, const Vec2& p) {
  if (!in_ring(polygon.outer, p)) return false;
  for (const auto& h : polygon.holes)
    if (in_ring(h, p)) return false;
  return true;
}

}  // namespace revisit
