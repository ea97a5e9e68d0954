#include "revisit/sim/tightness.h"

#include <algorithm>
#include <cmath>
#include <random>
#include <vector>

#include "revisit/core/error.h"
#include "revisit/core/plain_geometry.h"
#include "revisit/sim/detection.h"
#include "revisit/sim/simulate.h"

namespace revisit::sim {

Tightness departure_tightness(const Map& map, const io::plan::PlanFile& plan, int leg,
                              const TightnessOptions& options) {
  if (leg < 0 || leg >= static_cast<int>(plan.legs.size()))
    throw Error("tightness: no leg " + std::to_string(leg));
  const io::plan::PlanLeg& l = plan.legs[leg];
  if (l.from < 0)
    throw Error("tightness: leg " + std::to_string(leg) + " departs from the map's start, a given set");
  if (options.samples < 1 || options.headings < 1 || !(options.grow_m >= 0) || options.current_directions < 0)
    throw Error("tightness: samples and headings must be at least 1, the growth and directions non-negative");
  Motion water_motion = map.motion;
  water_motion.current_mps = options.current_mps;
  check_current_mps(water_motion);
  Tightness t;
  double x0 = INFINITY, y0 = INFINITY, x1 = -INFINITY, y1 = -INFINITY;
  for (const PlainPolygon& polygon : l.departure) {
    t.certified_m2 += ring_area(polygon.outer);
    for (const auto& hole : polygon.holes) t.certified_m2 -= ring_area(hole);
    for (const Vec2& p : polygon.outer) {
      x0 = std::min(x0, p.x), y0 = std::min(y0, p.y);
      x1 = std::max(x1, p.x), y1 = std::max(y1, p.y);
    }
  }
  if (l.departure.empty()) return t;
  x0 -= options.grow_m, y0 -= options.grow_m, x1 += options.grow_m, y1 += options.grow_m;
  const double box_m2 = (x1 - x0) * (y1 - y0);
  const double alpha = map.motion.heading_error_deg;
  std::mt19937_64 random(options.seed + static_cast<std::uint64_t>(leg));
  std::uniform_real_distribution<double> ux(x0, x1), uy(y0, y1);
  // The waters of a heading: still, or the current's extreme drifts and evenly spread ones.
  const double c = options.current_mps, v_min = map.motion.slowest_speed_mps();
  const double theta_d = (90 - l.heading_deg) * M_PI / 180;
  auto waters = [&](double delta) {
    if (c <= 0) return std::vector<Water>{Water{map.motion.speed_mps, {0, 0}}};
    const double heading = theta_d + delta * M_PI / 180, extreme = M_PI / 2 + std::asin(c / v_min);
    std::vector<double> directions = {heading - extreme, heading + extreme};
    for (int k = 0; k < options.current_directions; ++k)
      directions.push_back(2 * M_PI * k / options.current_directions);
    std::vector<Water> out;
    for (double d : directions) out.push_back(Water{v_min, {c * std::cos(d), c * std::sin(d)}});
    return out;
  };
  long inside = 0;
  for (int s = 0; s < options.samples; ++s) {
    const Vec2 p{ux(random), uy(random)};
    bool good = true;
    for (int h = 0; h < options.headings && good; ++h) {
      const double delta = options.headings == 1 ? 0 : -alpha + 2 * alpha * h / (options.headings - 1);
      for (const Water& w : waters(delta)) {
        good = simulate_trajectory(map, plan, leg, p, delta, 64, w).ok();
        if (!good) break;
      }
    }
    inside += good;
    if (std::any_of(l.departure.begin(), l.departure.end(),
                    [&](const PlainPolygon& polygon) { return in_polygon(polygon, p); })) {
      ++t.certified_samples;
      t.certified_failing += !good;
    }
  }
  const double fraction = static_cast<double>(inside) / options.samples;
  t.true_m2 = fraction * box_m2;
  t.true_se_m2 = std::sqrt(fraction * (1 - fraction) / options.samples) * box_m2;
  return t;
}

}  // namespace revisit::sim
