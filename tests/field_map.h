// A generated field of point landmarks at the paper's density (about one per 360 m², a
// 2–15 m sonar with a ±20° aperture, a ±5° compass): the planner's tests and benchmarks.
#pragma once

#include <algorithm>
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "revisit/core/map.h"

namespace revisit::testing {

/// n point landmarks in a square field (at least 8 m apart), the target at one corner and
/// the start 6 m beyond the opposite one; seeded, so the same map every run.
inline Map field_map(int n, unsigned seed) {
  Map m;
  m.name = "generated-" + std::to_string(n);
  m.sensor = {2, 15, 20};
  m.motion = {5, 1, 0.1, std::nullopt};
  const double side = std::sqrt(360.0 * n);
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0, side);
  std::vector<Vec2> points;
  while (static_cast<int>(points.size()) < n + 1) {
    const Vec2 p{u(rng), u(rng)};
    bool ok = true;
    for (const Vec2& q : points) ok = ok && std::hypot(p.x - q.x, p.y - q.y) >= 8;
    if (ok) points.push_back(p);
  }
  std::sort(points.begin(), points.end(), [](const Vec2& a, const Vec2& b) { return a.x + a.y < b.x + b.y; });
  m.target() = {"T", {points.front()}, 0};
  for (int i = 1; i <= n; ++i) m.landmarks.push_back({"L" + std::to_string(i), {points[i]}, 0});
  m.start = {{{points.back().x + 6, points.back().y + 6}}, 0};
  return m;
}

}  // namespace revisit::testing
