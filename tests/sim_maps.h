// Generated and hand-made maps for the simulator's tests (test_sim, test_sim_plans): random
// shapes from a seeded engine, the planned corridor maps of issue #12, the line map, and the
// planner's plan as the simulator reads it.
#pragma once

#include <gtest/gtest.h>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>
#include "revisit/core/error.h"
#include "revisit/core/plain_geometry.h"
#include "revisit/geometry/polygon_ops.h"
#include "revisit/io/map/map_reader.h"
#include "revisit/io/plan/plan_file.h"
#include "revisit/motion/headings.h"
#include "revisit/motion/leg.h"
#include "revisit/planning/plan_output.h"
#include "revisit/planning/planner.h"
#include "revisit/sim/detection.h"
#include "revisit/sim/simulate.h"
#include "revisit/sim/tightness.h"

namespace revisit::sim {

constexpr double kPi = 3.14159265358979323846;

/// Uniform doubles from a standard engine (its output is fixed by the standard, the
/// distributions are not): same cases on every platform.
struct Rng {
  std::mt19937_64 engine;
  explicit Rng(std::uint64_t seed) : engine(seed) {}
  double uniform(double lo, double hi) {
    return lo + (hi - lo) * (static_cast<double>(engine() >> 11) * 0x1.0p-53);
  }
  int integer(int lo, int hi) {
    return lo + static_cast<int>(engine() % static_cast<std::uint64_t>(hi - lo + 1));
  }
};

/// A random star-shaped simple polygon around c (counter-clockwise).
inline std::vector<Vec2> random_polygon(Rng& rng, Vec2 c, double radius) {
  const int n = rng.integer(3, 9);
  std::vector<double> angles;
  for (int i = 0; i < n; ++i) angles.push_back(rng.uniform(0, 2 * kPi));
  std::sort(angles.begin(), angles.end());
  std::vector<Vec2> p;
  for (double a : angles) {
    const double r = radius * rng.uniform(0.3, 1.0);
    p.push_back({c.x + r * std::cos(a), c.y + r * std::sin(a)});
  }
  return p;
}

/// A random simple polygon around c whose every angular gap is below π (4–7 vertices).
inline std::vector<Vec2> random_star(Rng& rng, Vec2 c, double radius) {
  const int n = rng.integer(4, 7);
  std::vector<Vec2> p;
  for (int i = 0; i < n; ++i) {
    const double a = 2 * kPi * (i + rng.uniform(-0.3, 0.3)) / n, r = radius * rng.uniform(0.5, 1.0);
    p.push_back({c.x + r * std::cos(a), c.y + r * std::sin(a)});
  }
  return p;
}

// ---- plans: generated maps, the planner, the simulator -------------------------------------

inline Map base_map(const std::string& name) {
  Map m;
  m.name = name;
  m.source = name + ".json";
  m.sensor = {2, 15, 20};
  m.motion.heading_error_deg = 5;
  m.motion.speed_mps = 1;
  m.motion.speed_error = 0.1;
  return m;
}

/// A small map at the paper's density (about one landmark per 360 m²): a 30 × 80 m corridor,
/// the start at its top, the target at its bottom, 5–7 point landmarks at least 3 m apart.
/// The seed also chooses everything that puts a guarantee on a closed boundary (issue #12):
/// a sonar with no blind range (half of the maps), half apertures 20–45°, compass errors
/// 2–8°, position errors, a shape landmark or target, an obstacle, bounded legs, a disk or
/// polygon start, and the start on a landmark.
inline Map generated_map(std::uint64_t seed) {
  Rng rng(seed);
  Map m = base_map("generated-" + std::to_string(seed));
  const std::uint64_t v = seed % 12;
  m.sensor.range_min_m = v % 2 == 0 ? 0 : (v % 4 == 1 ? 2 : 0.5);
  m.sensor.range_max_m = rng.uniform(13, 18);
  m.sensor.half_aperture_deg = rng.uniform(20, 45);
  m.motion.heading_error_deg = rng.uniform(2, 8);
  if (v == 3 || v == 8) m.motion.max_leg_length_m = rng.uniform(35, 50);
  // Real water (issue #27): some maps are planned for a current (the simulation meets it at
  // the bound, the sonar looking along the heading).
  if (v == 2 || v == 11) m.motion.current_mps = v == 2 ? 0.1 : 0.2;
  m.start.shape = {{rng.uniform(12, 18), 58}};
  if (v == 4 || v == 9) m.start.radius_m = rng.uniform(0.5, 1.5);
  if (v == 5) m.start.shape = random_star(rng, m.start.shape.front(), 1.2);
  m.target().id = "T";
  m.target().shape = {{rng.uniform(10, 20), 4}};
  if (v == 7) m.target().shape = random_star(rng, m.target().shape.front(), rng.uniform(1, 2.5));
  const int n = rng.integer(5, 7);
  std::vector<Vec2> taken{m.start.shape.front(), m.target().shape.front()};
  auto far_enough = [&](Vec2 p) {
    for (const Vec2& q : taken)
      if (std::hypot(p.x - q.x, p.y - q.y) < 3) return false;
    return true;
  };
  for (int i = 0; i < n; ++i) {
    Vec2 p;
    do p = {rng.uniform(2, 28), rng.uniform(10, 52)};
    while (!far_enough(p));
    taken.push_back(p);
    Landmark l;
    l.id = "L" + std::to_string(i + 1);
    l.shape = {p};
    m.landmarks.push_back(l);
  }
  if (seed % 3 == 0) {  // a shape landmark replaces one point
    Landmark& l = m.landmarks[static_cast<std::size_t>(rng.integer(0, n - 1))];
    l.id = "S" + l.id.substr(1);
    l.shape = random_polygon(rng, l.shape.front(), rng.uniform(1.5, 3));
  }
  if (seed % 4 == 1)
    m.landmarks[static_cast<std::size_t>(rng.integer(0, n - 1))].position_error_m = rng.uniform(0.2, 0.5);
  if (v == 6 || v == 11) {  // an obstacle between two landmarks, away from the others
    const Vec2 c{rng.uniform(6, 24), rng.uniform(20, 45)};
    if (far_enough(c))
      m.obstacles.push_back(
          {"O1", {{c.x - 1, c.y - 0.6}, {c.x + 1, c.y - 0.6}, {c.x + 1, c.y + 0.6}, {c.x - 1, c.y + 0.6}}});
  }
  if (v == 10 && m.start.is_point() && m.start.radius_m == 0) {
    // The vehicle starts on a landmark: with no blind range it is "seen" at distance 0.
    Landmark l;
    l.id = "L0";
    l.shape = m.start.shape;
    m.landmarks.push_back(l);
  }
  return m;
}

using planning::plan_file;  // the planner's plan as the simulator reads plan.json

struct Planned {
  io::plan::PlanFile file;
  double seconds = 0;
};

inline Planned plan_map(const Map& map, int method) {
  const motion::Scene scene(motion::Problem(map, {5, 0.01}));
  planning::PlanOptions options;
  options.method =
      method == 2 ? motion::DepartureMethod::TurnOnTheSpot : motion::DepartureMethod::SeeWhileLeaving;
  options.threads = 2;
  options.k = 4;
  options.explain_with_launch = false;  // a no-plan's launch region is the Launch test's
  const auto started = std::chrono::steady_clock::now();
  const planning::Plan plan = planning::plan(scene, options);
  Planned p{plan_file(scene, plan, method), 0};
  p.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
  return p;
}

inline std::string describe(const Map& map, const io::plan::PlanFile& plan, const SimReport& report) {
  std::ostringstream s;
  for (const LegReport& r : report.legs)
    if (r.first_failure) {
      const Trajectory& t = *r.first_failure;
      char buf[512];
      std::snprintf(buf, sizeof buf,
                    "map %s method %d seed %llu leg %d (%s -> %s, heading %.17g): point (%.17g, %.17g), "
                    "delta_deg %.17g: %s (%ld of %ld fail)\n",
                    map.name.c_str(), plan.method, static_cast<unsigned long long>(report.seed), r.leg,
                    io::plan::node_name(map, r.from).c_str(), io::plan::node_name(map, r.to).c_str(),
                    r.heading_deg, t.departure.x, t.departure.y, t.delta_deg, t.detail.c_str(), r.failures,
                    r.trajectories);
      s << buf;
    }
  return s.str();
}

/// A hand-made map where the plan is short: start → L1 → T straight South.
inline Map line_map() {
  Map m = base_map("line");
  m.start.shape = {{0, 40}};
  Landmark l1;
  l1.id = "L1";
  l1.shape = {{0, 20}};
  m.landmarks = {l1};
  m.target().id = "T";
  m.target().shape = {{0, 3}};
  return m;
}

}  // namespace revisit::sim
