// revisit::sim random numbers: one small portable generator, so that a seed gives the same
// points, heading errors and dives on every machine and standard library.
#pragma once

#include <cmath>
#include <cstdint>

#include "revisit/core/map.h"
#include "revisit/core/units.h"

namespace revisit::sim::detail {

/// SplitMix64.
struct Random {
  std::uint64_t state;
  std::uint64_t next() {
    std::uint64_t z = (state += 0x9E3779B97F4A7C15ULL);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ULL;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBULL;
    return z ^ (z >> 31);
  }
  /// Uniform in [0, 1).
  double uniform() { return static_cast<double>(next() >> 11) * 0x1.0p-53; }
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  /// Uniform in the closed disk of radius r around the origin (its boundary included: the
  /// radius is drawn from [0, 1] by the square root, and 1 itself is drawn now and then).
  Vec2 in_disk(double r) {
    if (r <= 0) return {0, 0};
    const double u = (next() % 64 == 0) ? 1.0 : uniform();
    const double rho = r * std::sqrt(u), phi = uniform(0, 2 * kPi);
    return {rho * std::cos(phi), rho * std::sin(phi)};
  }
};

}  // namespace revisit::sim::detail
