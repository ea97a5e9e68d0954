// The raw sensor model of eq. 3 in long double, written from the definition for tests:
// it shares nothing with the polygon code it checks.
#pragma once

#include <cmath>
#include <vector>

#include "revisit/core/map.h"

namespace revisit::testing {

using Real = long double;
constexpr Real kPiL = 3.14159265358979323846264338327950288L;

struct P2 {
  Real x, y;
};

/// Angle difference a − b reduced to (−π, π].
inline Real angle_diff(Real a, Real b) {
  Real d = std::fmod(a - b, 2 * kPiL);
  if (d > kPiL) d -= 2 * kPiL;
  if (d <= -kPiL) d += 2 * kPiL;
  return d;
}

/// z ∈ V(x, θ): range in [Rmin, Rmax] and bearing within θ3 of θ (θ, θ3 in radians).
inline bool sees_point(const Sensor& s, P2 x, Real theta, P2 z) {
  const Real dx = z.x - x.x, dy = z.y - x.y;
  const Real r = std::hypot(dx, dy);
  if (r < s.range_min_m || r > s.range_max_m) return false;
  if (s.half_aperture_deg >= 180) return true;
  if (r == 0) return false;
  const Real half = s.half_aperture_deg * kPiL / 180;
  return std::fabs(angle_diff(std::atan2(dy, dx), theta)) <= half;
}

inline bool in_polygon(const std::vector<Vec2>& poly, P2 p) {
  bool inside = false;
  for (std::size_t i = 0, j = poly.size() - 1; i < poly.size(); j = i++) {
    const Real xi = poly[i].x, yi = poly[i].y, xj = poly[j].x, yj = poly[j].y;
    if ((yi > p.y) != (yj > p.y) && p.x < (xj - xi) * (p.y - yi) / (yj - yi) + xi) inside = !inside;
  }
  return inside;
}

/// Does the closed segment ab meet V(x, θ)? Checks the end points, the points where the
/// segment crosses the two range circles, and the crossings with the two bearing rays.
inline bool segment_meets(const Sensor& s, P2 x, Real theta, P2 a, P2 b) {
  if (sees_point(s, x, theta, a) || sees_point(s, x, theta, b)) return true;
  const Real dx = b.x - a.x, dy = b.y - a.y;
  const Real fx = a.x - x.x, fy = a.y - x.y;
  auto at = [&](Real t) { return P2{a.x + t * dx, a.y + t * dy}; };
  // Crossings with the circles |p − x| = R (nudged inward of the annulus by a hair).
  for (Real R : {Real(s.range_min_m), Real(s.range_max_m)}) {
    const Real A = dx * dx + dy * dy, B = 2 * (fx * dx + fy * dy), C = fx * fx + fy * fy - R * R;
    const Real disc = B * B - 4 * A * C;
    if (disc < 0 || A == 0) continue;
    for (Real sign : {-1.0L, 1.0L}) {
      const Real t = (-B + sign * std::sqrt(disc)) / (2 * A);
      if (t < 0 || t > 1) continue;
      const P2 p = at(t);
      const Real r = std::hypot(p.x - x.x, p.y - x.y);
      const Real scale = (R == s.range_min_m ? (1 + 1e-15L) : (1 - 1e-15L)) * R / r;
      if (sees_point(s, x, theta, P2{x.x + (p.x - x.x) * scale, x.y + (p.y - x.y) * scale})) return true;
    }
  }
  // Crossings with the rays at θ ± θ3.
  if (s.half_aperture_deg < 180) {
    const Real half = s.half_aperture_deg * kPiL / 180;
    for (Real phi : {theta - half, theta + half}) {
      const Real ux = std::cos(phi), uy = std::sin(phi);
      const Real den = dx * uy - dy * ux;
      if (den == 0) continue;
      const Real t = (fy * ux - fx * uy) / den;  // a + t·d on the ray's line
      if (t < 0 || t > 1) continue;
      const P2 p = at(t);
      const Real along = (p.x - x.x) * ux + (p.y - x.y) * uy;
      if (along >= s.range_min_m && along <= s.range_max_m) return true;
    }
  }
  return false;
}

/// V(x, θ) ∩ B ≠ ∅ for a polygon landmark B (or B ∋ z for a point landmark).
inline bool sees_landmark(const Sensor& s, P2 x, Real theta, const Landmark& l) {
  if (l.is_point()) return sees_point(s, x, theta, {l.shape[0].x, l.shape[0].y});
  const auto& v = l.shape;
  for (std::size_t i = 0; i < v.size(); ++i) {
    const Vec2& a = v[i];
    const Vec2& b = v[(i + 1) % v.size()];
    if (segment_meets(s, x, theta, {a.x, a.y}, {b.x, b.y})) return true;
  }
  // No boundary contact: V is wholly inside B or wholly outside it.
  const Real mid = (s.range_min_m + s.range_max_m) / 2;
  return in_polygon(v, {x.x + mid * std::cos(theta), x.y + mid * std::sin(theta)});
}

}  // namespace revisit::testing
