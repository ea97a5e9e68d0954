// Generated fields of point landmarks for the planner's tests and benchmarks: the paper's
// density (about one per 360 m², a 2–15 m sonar with a ±20° aperture, a ±5° compass), and
// parameterised variants (e.g. an imaging sonar over a sparse field).
#pragma once

#include <algorithm>
#include <cmath>
#include <random>
#include <string>
#include <vector>

#include "revisit/core/map.h"

namespace revisit::testing {

/// What a generated field looks like. The defaults are the paper-density field.
struct FieldSpec {
  int landmarks = 100;
  double area_per_landmark_m2 = 360;  ///< the square's side is sqrt(area · (n + 1))
  double min_spacing_m = 8;           ///< no two points closer than this
  double position_error_m = 0;        ///< every landmark's (and the target's) error radius
  double start_offset_m = 6;          ///< the start is this far beyond the far corner, in x and y
  Sensor sensor{2, 15, 20};
  Motion motion{5, 1, 0.1, std::nullopt};
  std::string name;  ///< default: "generated-<n>"
};

/// spec.landmarks point landmarks in a square field, the target at one corner and the start
/// beyond the opposite one; seeded, so the same map every run.
inline Map field_map(const FieldSpec& spec, unsigned seed) {
  const int n = spec.landmarks;
  Map m;
  m.name = spec.name.empty() ? "generated-" + std::to_string(n) : spec.name;
  m.sensor = spec.sensor;
  m.motion = spec.motion;
  // The side for n points (the density counts the landmarks, not the target: the paper
  // fields have always been sized like this).
  const double side = std::sqrt(spec.area_per_landmark_m2 * n);
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0, side);
  std::vector<Vec2> points;
  while (static_cast<int>(points.size()) < n + 1) {
    const Vec2 p{u(rng), u(rng)};
    bool ok = true;
    for (const Vec2& q : points) ok = ok && std::hypot(p.x - q.x, p.y - q.y) >= spec.min_spacing_m;
    if (ok) points.push_back(p);
  }
  std::sort(points.begin(), points.end(), [](const Vec2& a, const Vec2& b) { return a.x + a.y < b.x + b.y; });
  m.target() = {"T", {points.front()}, spec.position_error_m};
  for (int i = 1; i <= n; ++i)
    m.landmarks.push_back({"L" + std::to_string(i), {points[i]}, spec.position_error_m});
  m.start = {{{points.back().x + spec.start_offset_m, points.back().y + spec.start_offset_m}}, 0};
  return m;
}

/// n point landmarks at the paper's density (at least 8 m apart, no position error).
inline Map field_map(int n, unsigned seed) {
  FieldSpec spec;
  spec.landmarks = n;
  return field_map(spec, seed);
}

/// An imaging-sonar field (issue #11): a 130°-wide, 1–120 m sonar (half aperture 65°), a
/// ±5° compass, n point landmarks with 3 m position errors at least 40 m apart, about one
/// per 0.1 km² (median nearest-neighbour spacing about 150 m for n = 100).
inline FieldSpec imaging_field(int n) {
  FieldSpec spec;
  spec.landmarks = n;
  spec.area_per_landmark_m2 = 100000;
  spec.min_spacing_m = 40;
  spec.position_error_m = 3;
  spec.start_offset_m = 40;
  spec.sensor = {1, 120, 65};
  spec.name = "imaging-" + std::to_string(n);
  return spec;
}

/// The target walled in (issue #32's certified no-plan): `count` landmarks on a circle of
/// `radius_m` around it, with the target's position error. Every course meets a ring
/// landmark before the target or together with it, so no certified link leads to the target,
/// though the cheap bounds of its candidate edges allow one (no TargetOutOfReach quick answer:
/// the search must certify it). The rest of the map is unchanged.
inline Map walled_target(Map m, int count, double radius_m) {
  const Vec2 t = m.target().shape.front();
  for (int i = 0; i < count; ++i) {
    const double a = 2 * M_PI * i / count;
    m.landmarks.push_back({"W" + std::to_string(i + 1),
                           {{t.x + radius_m * std::cos(a), t.y + radius_m * std::sin(a)}},
                           m.target().position_error_m});
  }
  return m;
}

}  // namespace revisit::testing
