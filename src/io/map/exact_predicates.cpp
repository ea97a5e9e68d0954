#include "exact_predicates.h"

#include <gmpxx.h>

#include <algorithm>

namespace revisit::io::map::detail {
namespace {

using Q = mpq_class;

int orientation(const Vec2& a, const Vec2& b, const Vec2& c) {
  const Q v = (Q(b.x) - a.x) * (Q(c.y) - a.y) - (Q(b.y) - a.y) * (Q(c.x) - a.x);
  return sgn(v);
}

bool on_segment(const Vec2& p, const Vec2& a, const Vec2& b) {
  return orientation(a, b, p) == 0 && std::min(a.x, b.x) <= p.x && p.x <= std::max(a.x, b.x) &&
         std::min(a.y, b.y) <= p.y && p.y <= std::max(a.y, b.y);
}

bool segments_meet(const Vec2& a, const Vec2& b, const Vec2& c, const Vec2& d) {
  const int o1 = orientation(a, b, c), o2 = orientation(a, b, d);
  const int o3 = orientation(c, d, a), o4 = orientation(c, d, b);
  if (o1 * o2 < 0 && o3 * o4 < 0) return true;
  return on_segment(c, a, b) || on_segment(d, a, b) || on_segment(a, c, d) || on_segment(b, c, d);
}

Q squared_distance(const Vec2& p, const Vec2& a, const Vec2& b) {
  const Q dx = Q(b.x) - a.x, dy = Q(b.y) - a.y;
  const Q length2 = dx * dx + dy * dy;
  Q t = length2 == 0 ? Q(0) : ((Q(p.x) - a.x) * dx + (Q(p.y) - a.y) * dy) / length2;
  if (t < 0) t = 0;
  if (t > 1) t = 1;
  const Q ex = Q(a.x) + t * dx - p.x, ey = Q(a.y) + t * dy - p.y;
  return ex * ex + ey * ey;
}

}  // namespace

bool all_collinear(const std::vector<Vec2>& v) {
  if (v.size() < 3) return false;
  // The direction comes from the first vertex distinct from v[0] (repeats say nothing).
  std::size_t d = 1;
  while (d < v.size() && v[d].x == v[0].x && v[d].y == v[0].y) ++d;
  for (std::size_t i = d + 1; i < v.size(); ++i) {
    const mpq_class cross = (mpq_class(v[d].x) - v[0].x) * (mpq_class(v[i].y) - v[0].y) -
                            (mpq_class(v[d].y) - v[0].y) * (mpq_class(v[i].x) - v[0].x);
    if (cross != 0) return false;
  }
  return true;
}

bool is_clockwise(const std::vector<Vec2>& ring) {
  mpq_class twice_area = 0;
  for (std::size_t i = 0; i < ring.size(); ++i) {
    const Vec2& a = ring[i];
    const Vec2& b = ring[(i + 1) % ring.size()];
    twice_area += mpq_class(a.x) * mpq_class(b.y) - mpq_class(b.x) * mpq_class(a.y);
  }
  return sgn(twice_area) < 0;
}

bool inside_or_on(const Vec2& p, const std::vector<Vec2>& polygon) {
  bool inside = false;
  for (std::size_t i = 0; i < polygon.size(); ++i) {
    const Vec2& a = polygon[i];
    const Vec2& b = polygon[(i + 1) % polygon.size()];
    if (on_segment(p, a, b)) return true;
    // Crossing number with the half-open rule on y; the side test is an exact orientation.
    if ((a.y > p.y) != (b.y > p.y)) {
      const int side = orientation(a, b, p);
      if ((b.y > a.y && side > 0) || (b.y < a.y && side < 0)) inside = !inside;
    }
  }
  return inside;
}

bool disk_meets(const Vec2& centre, double radius, const std::vector<Vec2>& polygon) {
  if (inside_or_on(centre, polygon)) return true;
  const Q r2 = Q(radius) * Q(radius);
  for (std::size_t i = 0; i < polygon.size(); ++i)
    if (squared_distance(centre, polygon[i], polygon[(i + 1) % polygon.size()]) <= r2) return true;
  return false;
}

bool polygons_meet(const std::vector<Vec2>& a, const std::vector<Vec2>& b) {
  for (std::size_t i = 0; i < a.size(); ++i)
    for (std::size_t j = 0; j < b.size(); ++j)
      if (segments_meet(a[i], a[(i + 1) % a.size()], b[j], b[(j + 1) % b.size()])) return true;
  return inside_or_on(a.front(), b) || inside_or_on(b.front(), a);  // one inside the other
}

}  // namespace revisit::io::map::detail
