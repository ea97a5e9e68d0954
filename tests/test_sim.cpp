// sim: the first-detection functions against dense sampling of eq. 3, the plan reader, the
// simulator's ability to fail, and the zero-failure property over generated maps (DESIGN.md §5).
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
#include "revisit/io/map_reader.h"
#include "revisit/io/plan_file.h"
#include "revisit/motion/headings.h"
#include "revisit/motion/leg.h"
#include "revisit/planning/planner.h"
#include "revisit/sim/detection.h"
#include "revisit/sim/simulate.h"
#include "revisit/sim/tightness.h"

namespace revisit::sim {
namespace {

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

const Sonar kSonar{2, 15, 20 * kPi / 180};

/// A random star-shaped simple polygon around c (counter-clockwise).
std::vector<Vec2> random_polygon(Rng& rng, Vec2 c, double radius) {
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
std::vector<Vec2> random_star(Rng& rng, Vec2 c, double radius) {
  const int n = rng.integer(4, 7);
  std::vector<Vec2> p;
  for (int i = 0; i < n; ++i) {
    const double a = 2 * kPi * (i + rng.uniform(-0.3, 0.3)) / n, r = radius * rng.uniform(0.5, 1.0);
    p.push_back({c.x + r * std::cos(a), c.y + r * std::sin(a)});
  }
  return p;
}

/// Points of the shape dilated by e: its boundary every `step` metres, an interior grid, and
/// for e > 0 rings of radius e and e/2 around each of them. All lie in the dilated region.
std::vector<Vec2> region_samples(const std::vector<Vec2>& shape, double e, double step) {
  std::vector<Vec2> base;
  std::size_t boundary = 1;  // base[0 .. boundary) are on the shape's boundary
  if (shape.size() == 1) {
    base = shape;
  } else {
    for (std::size_t i = 0; i < shape.size(); ++i) {
      const Vec2 a = shape[i], b = shape[(i + 1) % shape.size()];
      const int n = std::max(1, static_cast<int>(std::ceil(std::hypot(b.x - a.x, b.y - a.y) / step)));
      for (int k = 0; k < n; ++k) base.push_back({a.x + (b.x - a.x) * k / n, a.y + (b.y - a.y) * k / n});
    }
    boundary = base.size();
    double x0 = HUGE_VAL, y0 = HUGE_VAL, x1 = -HUGE_VAL, y1 = -HUGE_VAL;
    for (const Vec2& v : shape)
      x0 = std::min(x0, v.x), y0 = std::min(y0, v.y), x1 = std::max(x1, v.x), y1 = std::max(y1, v.y);
    for (double x = x0; x <= x1; x += 5 * step)
      for (double y = y0; y <= y1; y += 5 * step)
        if (in_ring(shape, {x, y})) base.push_back({x, y});
  }
  if (e <= 0) return base;
  // The dilated boundary is reached first: a circle of radius e around every boundary sample
  // (and around the point), 5 samples per step of arc.
  std::vector<Vec2> out = base;
  const int n = std::max(16, static_cast<int>(std::ceil(2 * kPi * e / step)));
  for (std::size_t i = 0; i < boundary; ++i)
    for (int k = 0; k < n; ++k)
      out.push_back({base[i].x + e * std::cos(2 * kPi * k / n), base[i].y + e * std::sin(2 * kPi * k / n)});
  return out;
}

/// The first sampled time (step h, up to t_max) at which a sample lies in V: the brute force.
double sampled_first(const Sonar& s, const Course& c, const std::vector<Vec2>& samples, double h,
                     double t_max) {
  // Skip the times at which the samples' bounding circle is out of reach (a speed-up only).
  Vec2 mid{0, 0};
  for (const Vec2& z : samples) mid = {mid.x + z.x / samples.size(), mid.y + z.y / samples.size()};
  double radius = 0;
  for (const Vec2& z : samples) radius = std::max(radius, std::hypot(z.x - mid.x, z.y - mid.y));
  for (double t = 0; t <= t_max; t += h) {
    const Vec2 x = c.at(t);
    if (std::hypot(x.x - mid.x, x.y - mid.y) > s.range_max_m + radius + 1e-9) continue;
    for (const Vec2& z : samples)
      if (sees_point(s, x, c.theta_rad, z)) return t;
  }
  return kNever;
}

/// Smallest distance from the boundary of V(x, θ) (dense samples) to the dilated shape.
double sector_gap(const Sonar& s, const Vec2& x, double theta, const std::vector<Vec2>& shape, double e) {
  double best = HUGE_VAL;
  auto visit = [&](Vec2 z) { best = std::min(best, std::max(0.0, distance_to_polygon(shape, z) - e)); };
  const int arc = 4000, radial = 2000;
  for (int i = 0; i <= arc; ++i) {
    const double a = theta - s.half_aperture_rad + 2 * s.half_aperture_rad * i / arc;
    for (double r : {s.range_min_m, s.range_max_m}) visit({x.x + r * std::cos(a), x.y + r * std::sin(a)});
  }
  for (double side : {-1.0, 1.0})
    for (int i = 0; i <= radial; ++i) {
      const double r = s.range_min_m + (s.range_max_m - s.range_min_m) * i / radial;
      const double a = theta + side * s.half_aperture_rad;
      visit({x.x + r * std::cos(a), x.y + r * std::sin(a)});
    }
  return best;
}

// ---- the raw sensor model ------------------------------------------------------------------

TEST(Sensor, PointVisibilityIsEquationThree) {
  const Vec2 x{10, 10};
  const double theta = kPi / 2;  // looking North
  EXPECT_TRUE(sees_point(kSonar, x, theta, {10, 20}));
  EXPECT_TRUE(sees_point(kSonar, x, theta, {10, 25}));  // Rmax, closed
  EXPECT_TRUE(sees_point(kSonar, x, theta, {10, 12}));  // Rmin, closed
  EXPECT_FALSE(sees_point(kSonar, x, theta, {10, 11.9}));
  EXPECT_FALSE(sees_point(kSonar, x, theta, {10, 25.1}));
  EXPECT_FALSE(sees_point(kSonar, x, theta, {10, 0}));  // behind
  const double edge = theta + 20 * kPi / 180;
  EXPECT_TRUE(
      sees_point(kSonar, x, theta, {x.x + 8 * std::cos(edge - 1e-9), x.y + 8 * std::sin(edge - 1e-9)}));
  EXPECT_FALSE(
      sees_point(kSonar, x, theta, {x.x + 8 * std::cos(edge + 1e-6), x.y + 8 * std::sin(edge + 1e-6)}));
  // Across the ±π cut: looking West, a point just south of West is seen.
  EXPECT_TRUE(sees_point(kSonar, x, kPi, {x.x - 8, x.y - 0.5}));
  EXPECT_TRUE(sees_point(ring_of(kSonar), x, theta, {10, 0}));  // the range-only ring
}

TEST(FirstDetection, PointIntervalsAgreeWithEquationThree) {
  Rng rng(11);
  int detected = 0;
  for (int n = 0; n < 3000; ++n) {
    Sonar s = kSonar;
    if (n % 3 == 1) s.half_aperture_rad = rng.uniform(0.05, kPi);  // wide sonars, up to the ring
    if (n % 5 == 2) s.range_min_m = 0;
    const Course c{{rng.uniform(-20, 20), rng.uniform(-20, 20)}, rng.uniform(-kPi, kPi)};
    const Vec2 b{rng.uniform(-25, 25), rng.uniform(-25, 25)};
    const auto intervals = detection_intervals(s, c, b);
    const double first = first_detection(s, c, b);
    ASSERT_EQ(first, intervals.empty() ? kNever : intervals.front()[0]);
    // Inside each interval the point is seen; between and before them it is not.
    double previous_end = 0;
    for (const auto& iv : intervals) {
      ASSERT_LE(iv[0], iv[1]);
      ASSERT_GE(iv[0], previous_end);
      for (int k = 1; k < 8; ++k) {
        const double t = iv[0] + (iv[1] - iv[0]) * k / 8;
        ASSERT_TRUE(sees_point(s, c.at(t), c.theta_rad, b)) << "n " << n << " t " << t;
      }
      if (iv[0] > previous_end + 1e-6) {
        ASSERT_FALSE(sees_point(s, c.at((previous_end + iv[0]) / 2), c.theta_rad, b)) << "n " << n;
      }
      previous_end = iv[1];
    }
    // Brute force: the exact time is never later than a sampled detection, and a sample falls
    // in every interval longer than the step.
    const double h = 0.01;
    const double sampled = sampled_first(s, c, {b}, h, 60);
    ASSERT_LE(first, sampled + 1e-12) << "n " << n;
    if (!intervals.empty() && intervals.front()[1] - intervals.front()[0] > h && intervals.front()[1] < 59) {
      ASSERT_LE(sampled, first + h + 1e-9) << "n " << n;
    }
    if (intervals.empty()) {
      ASSERT_EQ(sampled, kNever) << "n " << n;
    }
    detected += std::isfinite(first);
  }
  EXPECT_GT(detected, 300);  // the cases are not all misses
}

TEST(FirstDetection, TinyPolygonMatchesItsPoint) {
  // The event solver on a 1e-6 m triangle against the closed form of its vertex.
  Rng rng(12);
  for (int n = 0; n < 2000; ++n) {
    const Course c{{rng.uniform(-20, 20), rng.uniform(-20, 20)}, rng.uniform(-kPi, kPi)};
    const Vec2 b{rng.uniform(-25, 25), rng.uniform(-25, 25)};
    const std::vector<Vec2> tiny{b, {b.x + 1e-6, b.y}, {b.x, b.y + 1e-6}};
    const double point = first_detection(kSonar, c, b), poly = first_detection(kSonar, c, tiny);
    ASSERT_LE(poly, point + 1e-9) << "n " << n;  // the polygon holds the point
    if (std::isfinite(point)) {
      ASSERT_NEAR(poly, point, 1e-4) << "n " << n;
    }
  }
}

struct RegionCase {
  const char* name;
  bool polygon;
  double dilation_m;
};

class RegionDetection : public ::testing::TestWithParam<RegionCase> {};

TEST_P(RegionDetection, AgreesWithDenseSampling) {
  const RegionCase rc = GetParam();
  Rng rng(100 + static_cast<std::uint64_t>(rc.polygon) * 7 + static_cast<std::uint64_t>(rc.dilation_m * 10));
  const double h = 0.01, step = rc.dilation_m > 0 && rc.polygon ? 0.08 : 0.04;
  int finite = 0, close = 0, cases = 0;
  while (cases < (rc.polygon && rc.dilation_m > 0 ? 100 : 150)) {
    const Vec2 centre{rng.uniform(-10, 10), rng.uniform(-10, 10)};
    const std::vector<Vec2> shape =
        rc.polygon ? random_polygon(rng, centre, rng.uniform(0.5, 4)) : std::vector<Vec2>{centre};
    // Courses that pass near the shape, from outside the sensor's reach of it mostly.
    const double heading = rng.uniform(-kPi, kPi);
    const double back = rng.uniform(0, 25), side = rng.uniform(-14, 14);
    const Vec2 u{std::cos(heading), std::sin(heading)}, n{-u.y, u.x};
    const Course c{{centre.x - back * u.x + side * n.x, centre.y - back * u.y + side * n.y}, heading};
    ++cases;
    const double exact = first_detection(kSonar, c, shape, rc.dilation_m);
    const std::vector<Vec2> samples = region_samples(shape, rc.dilation_m, step);
    const double sampled = sampled_first(kSonar, c, samples, h, 45);
    // Never later than a sampled detection (the samples lie in the region).
    ASSERT_LE(exact, sampled + 1e-9) << rc.name << " case " << cases;
    if (!std::isfinite(exact)) continue;
    ++finite;
    // A real contact: at the exact time the sector's boundary touches the region (or, at
    // t = 0, they already meet).
    if (exact > 0) {
      ASSERT_LE(sector_gap(kSonar, c.at(exact), heading, shape, rc.dilation_m), 0.03)
          << rc.name << " case " << cases;
    } else {
      ASSERT_TRUE(sees_region(kSonar, c.origin, heading, shape, rc.dilation_m));
    }
    // Just before it, the sector does not meet the region yet: sampled sees nothing.
    if (exact > 0.02) {
      const double before =
          sampled_first(kSonar, Course{c.origin, heading}, samples, exact - 0.01, exact - 0.01);
      ASSERT_EQ(before, kNever) << rc.name << " case " << cases;
    }
    close += sampled <= exact + h + 2 * step;
  }
  // Sampling converges to the exact time except for grazing contacts (a sliver thinner than
  // the sampling): at least 90 % of the detected cases agree within step and spacing.
  std::printf("%s: %d cases, %d detected, %d within sampling resolution\n", rc.name, cases, finite, close);
  EXPECT_GT(finite, 30);
  EXPECT_GE(close, finite * 9 / 10);
}

INSTANTIATE_TEST_SUITE_P(Shapes, RegionDetection,
                         ::testing::Values(RegionCase{"polygon", true, 0},
                                           RegionCase{"dilated_polygon", true, 0.4},
                                           RegionCase{"disk", false, 0.7}),
                         [](const auto& info) { return std::string(info.param.name); });

TEST(FirstDetection, CShapeIsEnteredThroughItsMouth) {
  // A C-shaped landmark opening East, the course heading West along its axis from far East:
  // the first contact is with the tips of the C at the mouth, 2 m before its back.
  const std::vector<Vec2> c{{0, 0}, {6, 0}, {6, 2}, {2, 2}, {2, 4}, {6, 4}, {6, 6}, {0, 6}};
  const Sonar narrow{2, 15, 1 * kPi / 180};
  const Course course{{40, 3}, kPi};
  // Along the axis y = 3 the narrow beam (±1°) at range 15 spans ±0.26 m: it reaches the back
  // wall x = 2 first (the tips at y = 2 and 4 are outside the beam until closer).
  const double t = first_detection(narrow, course, c);
  EXPECT_NEAR(t, 40 - 15 - 2, 1e-9);
  const Sonar wide{2, 15, 30 * kPi / 180};
  // A wide beam sees the upper tip (6, 4) or the lower (6, 2) before the back wall.
  const double tw = first_detection(wide, course, c);
  EXPECT_LT(tw, 40 - 15 - 2);
  EXPECT_NEAR(tw, first_detection(wide, course, Vec2{6, 4}), 1e-9);
}

TEST(FirstEntry, ObstacleEntryAgreesWithSampling) {
  Rng rng(21);
  for (int n = 0; n < 500; ++n) {
    const std::vector<Vec2> poly =
        random_polygon(rng, {rng.uniform(-5, 5), rng.uniform(-5, 5)}, rng.uniform(0.5, 4));
    const Course c{{rng.uniform(-15, 15), rng.uniform(-15, 15)}, rng.uniform(-kPi, kPi)};
    const double exact = first_entry(c, poly);
    double sampled = kNever;
    for (double t = 0; t <= 40; t += 0.005)
      if (in_ring(poly, c.at(t))) {
        sampled = t;
        break;
      }
    ASSERT_LE(exact, sampled + 1e-12) << n;
    if (std::isfinite(exact)) {
      ASSERT_LE(distance_to_polygon(poly, c.at(exact)), 1e-9) << n;
    }
  }
}

// ---- plans: generated maps, the planner, the simulator -------------------------------------

Map base_map(const std::string& name) {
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
Map generated_map(std::uint64_t seed) {
  Rng rng(seed);
  Map m = base_map("generated-" + std::to_string(seed));
  const std::uint64_t v = seed % 12;
  m.sensor.range_min_m = v % 2 == 0 ? 0 : (v % 4 == 1 ? 2 : 0.5);
  m.sensor.range_max_m = rng.uniform(13, 18);
  m.sensor.half_aperture_deg = rng.uniform(20, 45);
  m.motion.heading_error_deg = rng.uniform(2, 8);
  if (v == 3 || v == 8) m.motion.max_leg_length_m = rng.uniform(35, 50);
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

/// The planner's plan as the simulator reads plan.json (the same conversion as cmd_plan).
io::PlanFile plan_file(const motion::Scene& scene, const planning::Plan& plan, int method) {
  io::PlanFile f;
  f.found = plan.status == planning::PlanStatus::Found;
  f.reason = plan.reason;
  f.method = method;
  f.tour = plan.tour;
  for (const planning::Leg& l : plan.legs) {
    io::PlanLeg leg;
    leg.from = l.from;
    leg.to = l.to;
    leg.heading_deg = l.heading_deg;
    leg.distance_m = l.distance_m;
    if (l.from >= 0)
      leg.departure = l.written_departure;
    else if (!scene.start_outer()->is_empty())
      leg.departure = geometry::to_plain(scene.start_outer());
    else
      leg.departure_point = scene.map().start.shape.front();
    f.legs.push_back(std::move(leg));
  }
  return f;
}

struct Planned {
  io::PlanFile file;
  double seconds = 0;
};

Planned plan_map(const Map& map, int method) {
  const motion::HeadingGrid grid(mpq_class(5), mpq_class(map.motion.heading_error_deg));
  const motion::Scene scene(motion::Problem(map, {grid.cell_deg().get_d(), 0.01}));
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

std::string describe(const Map& map, const io::PlanFile& plan, const SimReport& report) {
  std::ostringstream s;
  for (const LegReport& r : report.legs)
    if (r.first_failure) {
      const Trajectory& t = *r.first_failure;
      char buf[512];
      std::snprintf(buf, sizeof buf,
                    "map %s method %d seed %llu leg %d (%s -> %s, heading %.17g): point (%.17g, %.17g), "
                    "delta_deg %.17g: %s (%ld of %ld fail)\n",
                    map.name.c_str(), plan.method, static_cast<unsigned long long>(report.seed), r.leg,
                    io::node_name(map, r.from).c_str(), io::node_name(map, r.to).c_str(), r.heading_deg,
                    t.departure.x, t.departure.y, t.delta_deg, t.detail.c_str(), r.failures, r.trajectories);
      s << buf;
    }
  return s.str();
}

TEST(Simulation, GeneratedMapsHaveNoFailingTrajectory) {
  constexpr int kMaps = 36;
  int found[3] = {0, 0, 0};
  long trajectories = 0, failures = 0;
  double planning_s = 0, simulating_s = 0;
  std::string failed;
  for (int i = 0; i < kMaps; ++i) {
    const Map map = generated_map(1000 + static_cast<std::uint64_t>(i));
    for (int method : {1, 2}) {
      const Planned p = plan_map(map, method);
      planning_s += p.seconds;
      std::fprintf(stderr, "%s method %d: %s in %.1f s\n", map.name.c_str(), method,
                   p.file.found ? (std::to_string(p.file.legs.size()) + " legs").c_str() : "no plan",
                   p.seconds);
      if (!p.file.found) continue;
      ++found[method];
      SimOptions o;
      o.samples = 2000;
      o.seed = 7;
      const auto started = std::chrono::steady_clock::now();
      const SimReport report = simulate(map, p.file, o);
      simulating_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
      for (const LegReport& r : report.legs) {
        EXPECT_GE(r.trajectories, 2000);
        trajectories += r.trajectories;
        failures += r.failures;
      }
      failed += describe(map, p.file, report);
    }
  }
  std::printf(
      "generated maps: %d; plans found: method 1 %d (%.0f %%), method 2 %d (%.0f %%); %ld trajectories, "
      "%ld failures; planning %.1f s, simulation %.1f s\n",
      kMaps, found[1], 100.0 * found[1] / kMaps, found[2], 100.0 * found[2] / kMaps, trajectories, failures,
      planning_s, simulating_s);
  EXPECT_EQ(failures, 0) << failed;
  // The generator is meant to give the planner work: some plans for each method.
  EXPECT_GT(found[1], 0);
  EXPECT_GT(found[2], 0);
}

// ---- the launch region (issue #14): its definition is the test -----------------------------

TEST(Launch, EveryPointOfTheRegionGetsAPlanThatPassesSimulation) {
  // Generated maps whose start is 45 m beyond the field with legs of at most 30 m: the start
  // reaches nothing. The plan says so and names the nearest launch point; 20 random points of
  // the launch region, each as a point start, get plans that the simulator cannot fault.
  int maps = 0;
  for (std::uint64_t seed : {2001, 2002}) {
    Map map = generated_map(seed);
    map.motion.max_leg_length_m = 30;
    map.start = {{{15, 100}}, 0};
    const int method = seed % 2 == 0 ? 2 : 1;
    const motion::HeadingGrid grid(mpq_class(5), mpq_class(map.motion.heading_error_deg));
    const motion::Scene scene(motion::Problem(map, {grid.cell_deg().get_d(), 0.01}));
    planning::PlanOptions options;
    options.method =
        method == 2 ? motion::DepartureMethod::TurnOnTheSpot : motion::DepartureMethod::SeeWhileLeaving;
    options.threads = 2;
    options.k = 2;  // few candidates: the start's come from the launch boxes, not its 2 nearest
    const planning::Plan none = planning::plan(scene, options);
    ASSERT_EQ(none.status, planning::PlanStatus::NoPlan) << map.name;
    EXPECT_NE(none.reason.find("the start reaches no landmark"), std::string::npos) << none.reason;
    ASSERT_TRUE(none.launch.has_value());
    const planning::LaunchRegion& region = *none.launch;
    if (region.parts.empty()) continue;  // a field whose target no chain reaches: nothing to launch from
    ++maps;
    EXPECT_NE(none.reason.find("the nearest launch point is"), std::string::npos) << none.reason;
    ASSERT_TRUE(none.why && none.why->launch_point);
    EXPECT_TRUE(none.why->launch_searched);
    std::printf("%s method %d: launch region %.1f m2 in %zu parts from %d landmarks\n", map.name.c_str(),
                method, region.area_m2, region.parts.size(), region.reachable_landmarks);
    double x0 = HUGE_VAL, y0 = HUGE_VAL, x1 = -HUGE_VAL, y1 = -HUGE_VAL;
    for (const planning::LaunchPart& part : region.parts)
      for (const PlainPolygon& poly : part.written)
        for (const Vec2& v : poly.outer)
          x0 = std::min(x0, v.x), y0 = std::min(y0, v.y), x1 = std::max(x1, v.x), y1 = std::max(y1, v.y);
    Rng rng(seed);
    int drawn = 0, tries = 0;
    // The first five are written vertices (the region's edge), the others random points.
    std::vector<Vec2> vertices;
    for (int i = 0; i < 5; ++i) {
      const planning::LaunchPart& part =
          region.parts[static_cast<std::size_t>(rng.integer(0, static_cast<int>(region.parts.size()) - 1))];
      vertices.push_back(part.written.front().outer.front());
    }
    while (drawn < 20 && ++tries < 200000) {
      const Vec2 p = drawn < 5 ? vertices[static_cast<std::size_t>(drawn)]
                               : Vec2{rng.uniform(x0, x1), rng.uniform(y0, y1)};
      bool inside = false;
      for (const planning::LaunchPart& part : region.parts)
        if (geometry::locate(part.region, geometry::exact_point(p)) == Certainty::Inside) {
          inside = true;
          break;
        }
      if (!inside) continue;
      ++drawn;
      Map from_there = map;
      from_there.start = {{p}, 0};
      {
        const motion::Scene s(motion::Problem(from_there, {grid.cell_deg().get_d(), 0.01}));
        const planning::Plan plan = planning::plan(s, options);
        ASSERT_EQ(plan.status, planning::PlanStatus::Found)
            << map.name << " from (" << p.x << ", " << p.y << "): " << plan.reason;
        SimOptions so;
        so.samples = 300;
        so.seed = 3;
        const io::PlanFile file = plan_file(s, plan, method);
        const SimReport report = simulate(from_there, file, so);
        EXPECT_EQ(report.failures(), 0) << describe(from_there, file, report);
      }
    }
    EXPECT_EQ(drawn, 20) << map.name;
  }
  EXPECT_GT(maps, 0);
}

// ---- tours (issue #14): several targets in one dive --------------------------------------

TEST(Tour, ThreeTargetsOnTheDefaultFieldAreAllVisitedCheaperThanTheMapOrder) {
  const Map map = io::read_map(REVISIT_SOURCE_DIR "/maps/default-tour.json");
  ASSERT_EQ(map.targets.size(), 3u);
  const motion::HeadingGrid grid(mpq_class(5, 2), mpq_class(map.motion.heading_error_deg));
  const motion::Scene scene(motion::Problem(map, {grid.cell_deg().get_d(), 0.01}));
  planning::PlanOptions options;
  options.threads = 2;
  const planning::Plan chosen = planning::plan(scene, options);
  options.in_order = true;
  const planning::Plan in_order = planning::plan(scene, options);
  ASSERT_EQ(chosen.status, planning::PlanStatus::Found) << chosen.reason;
  ASSERT_EQ(in_order.status, planning::PlanStatus::Found) << in_order.reason;
  EXPECT_LE(chosen.cost_m, in_order.cost_m);
  // The map's order, kept; every target visited once, the legs chaining through them.
  ASSERT_EQ(in_order.tour.size(), 3u);
  for (int t = 0; t < 3; ++t) EXPECT_EQ(in_order.tour[static_cast<std::size_t>(t)], scene.target_index(t));
  for (const planning::Plan* p : {&chosen, &in_order}) {
    std::vector<int> sorted = p->tour;
    std::sort(sorted.begin(), sorted.end());
    EXPECT_EQ(sorted,
              (std::vector<int>{scene.target_index(0), scene.target_index(1), scene.target_index(2)}));
    std::size_t next = 0;
    for (std::size_t i = 0; i < p->legs.size(); ++i) {
      if (i > 0) {
        EXPECT_EQ(p->legs[i].from, p->legs[i - 1].to);
      }
      if (next < p->tour.size() && p->legs[i].to == p->tour[next]) ++next;
    }
    EXPECT_EQ(next, 3u);
    EXPECT_EQ(p->legs.back().to, p->tour.back());
    // The simulator checks every leg (other targets are forbidden landmarks there).
    const io::PlanFile file = plan_file(scene, *p, 1);
    SimOptions so;
    so.samples = 1000;
    const SimReport report = simulate(map, file, so);
    EXPECT_EQ(report.failures(), 0) << describe(map, file, report);
  }
  std::printf("tour: chosen order %.1f m, map order %.1f m\n", chosen.cost_m, in_order.cost_m);
}

TEST(Tightness, DefaultPlanDepartureSetsAreWithinTenPercentOfTheTruth) {
  // Issue #17: at the default resolution every leg's certified departure set is close to the
  // true one (Monte Carlo over the raw model); before the cone-aligned headings and the
  // goal's core the ratios were 0.18–0.65. And no sampled certified point fails.
  const Map map = io::read_map(REVISIT_SOURCE_DIR "/maps/default.json");
  const motion::HeadingGrid grid(mpq_class(5, 2), mpq_class(map.motion.heading_error_deg));
  const motion::Scene scene(motion::Problem(map, {grid.cell_deg().get_d(), 0.01}));
  planning::PlanOptions options;
  options.threads = 2;
  const planning::Plan plan = planning::plan(scene, options);
  ASSERT_EQ(plan.status, planning::PlanStatus::Found) << plan.reason;
  io::PlanFile file = plan_file(scene, plan, 1);
  std::vector<double> ratios;
  for (int leg = 0; leg < static_cast<int>(file.legs.size()); ++leg) {
    if (file.legs[leg].from < 0) continue;
    const Tightness t = departure_tightness(map, file, leg, TightnessOptions{});
    EXPECT_GT(t.certified_samples, 100) << "leg " << leg;
    EXPECT_EQ(t.certified_failing, 0) << "leg " << leg;
    ratios.push_back(t.certified_m2 / t.true_m2);
    std::printf("leg %d: certified %.2f m2, true %.2f +/- %.2f m2\n", leg, t.certified_m2, t.true_m2,
                t.true_se_m2);
  }
  ASSERT_GE(ratios.size(), 4u);
  std::sort(ratios.begin(), ratios.end());
  EXPECT_GE(ratios.front(), 0.9);
  EXPECT_GE(ratios[ratios.size() / 2], 0.95);

  // The measurement can fail: a departure set grown to a box around it holds points whose
  // courses fail, and says so.
  io::PlanLeg& middle = file.legs[2];
  double x0 = 1e300, y0 = 1e300, x1 = -1e300, y1 = -1e300;
  for (const PlainPolygon& p : middle.departure)
    for (const Vec2& v : p.outer)
      x0 = std::min(x0, v.x), y0 = std::min(y0, v.y), x1 = std::max(x1, v.x), y1 = std::max(y1, v.y);
  middle.departure = {
      PlainPolygon{{{x0 - 3, y0 - 3}, {x1 + 3, y0 - 3}, {x1 + 3, y1 + 3}, {x0 - 3, y1 + 3}}, {}}};
  EXPECT_GT(departure_tightness(map, file, 2, TightnessOptions{}).certified_failing, 0);
  EXPECT_THROW(departure_tightness(map, file, 0, TightnessOptions{}), revisit::Error);  // from the start
}

TEST(Tour, AnUnreachableTargetIsNamed) {
  Map map = io::read_map(REVISIT_SOURCE_DIR "/maps/default-tour.json");
  map.targets.push_back({"FAR", {{400, 400}}, 0});
  const motion::HeadingGrid grid(mpq_class(5, 2), mpq_class(map.motion.heading_error_deg));
  const motion::Scene scene(motion::Problem(map, {grid.cell_deg().get_d(), 0.01}));
  planning::PlanOptions options;
  options.threads = 2;
  const planning::Plan p = planning::plan(scene, options);
  EXPECT_EQ(p.status, planning::PlanStatus::NoPlan);
  EXPECT_NE(p.reason.find("the target FAR"), std::string::npos) << p.reason;
}

/// A hand-made map where the plan is short: start → L1 → T straight South.
Map line_map() {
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

class PlannedLine : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    map_ = new Map(line_map());
    for (int method : {1, 2}) plans_[method] = new io::PlanFile(plan_map(*map_, method).file);
  }
  static void TearDownTestSuite() {
    delete map_;
    for (int method : {1, 2}) delete plans_[method];
  }
  static Map* map_;
  static io::PlanFile* plans_[3];
};
Map* PlannedLine::map_ = nullptr;
io::PlanFile* PlannedLine::plans_[3] = {nullptr, nullptr, nullptr};

TEST_F(PlannedLine, RealPlanPasses) {
  for (int method : {1, 2}) {
    const io::PlanFile& p = *plans_[method];
    ASSERT_TRUE(p.found) << "method " << method;
    SimOptions o;
    o.samples = 2000;
    const SimReport r = simulate(*map_, p, o);
    EXPECT_EQ(r.failures(), 0) << describe(*map_, p, r);
  }
}

TEST_F(PlannedLine, DepartureMovedThreeMetresFails) {
  int tested = 0;
  for (int method : {1, 2}) {
    const io::PlanFile& p = *plans_[method];
    ASSERT_TRUE(p.found);
    for (std::size_t li = 0; li < p.legs.size(); ++li) {
      if (p.legs[li].from < 0) continue;  // the start is a point of the map, not of the plan
      ++tested;
      for (Vec2 shift : {Vec2{3, 0}, Vec2{-3, 0}, Vec2{0, 3}, Vec2{0, -3}}) {
        io::PlanFile moved = p;
        for (PlainPolygon& poly : moved.legs[li].departure)
          for (Vec2& v : poly.outer) v = {v.x + shift.x, v.y + shift.y};
        SimOptions o;
        o.samples = 500;
        const SimReport r = simulate(*map_, moved, o);
        EXPECT_GT(r.legs[li].failures, 0)
            << "method " << method << " leg " << li << " moved by (" << shift.x << ", " << shift.y << ")";
      }
    }
  }
  EXPECT_EQ(tested, 2);  // the L1 -> T leg, for each method
}
TEST_F(PlannedLine, HeadingTurnedByTwoAlphaFails) {
  // Every leg with a departure set fails: its vertices were certified for the extreme δ only.
  // (A point start may survive a 2α turn when its goal is dead ahead; the plan still fails.)
  for (int method : {1, 2}) {
    const io::PlanFile& p = *plans_[method];
    ASSERT_TRUE(p.found);
    for (double sign : {-1.0, 1.0}) {
      io::PlanFile all = p;
      for (io::PlanLeg& leg : all.legs) leg.heading_deg += sign * 2 * map_->motion.heading_error_deg;
      SimOptions o;
      o.samples = 500;
      EXPECT_GT(simulate(*map_, all, o).failures(), 0) << "method " << method;
    }
    for (std::size_t li = 0; li < p.legs.size(); ++li)
      for (double sign : {-1.0, 1.0}) {
        if (p.legs[li].from < 0) continue;
        io::PlanFile turned = p;
        turned.legs[li].heading_deg += sign * 2 * map_->motion.heading_error_deg;
        SimOptions o;
        o.samples = 500;
        const SimReport r = simulate(*map_, turned, o);
        EXPECT_GT(r.legs[li].failures, 0)
            << "method " << method << " leg " << li << " turned by " << sign * 10 << " deg";
      }
  }
}

TEST(Simulation, EveryKindOfFailureIsReported) {
  // Hand-made legs on the line map, each wrong in one way.
  Map m = line_map();
  Landmark l2;
  l2.id = "L2";
  l2.shape = {{0, 30}};
  io::PlanFile p;
  p.found = true;
  p.method = 1;
  io::PlanLeg start;
  start.from = -1;
  start.to = 0;
  start.heading_deg = 180;
  start.departure_point = m.start.shape.front();
  p.legs = {start};
  // Nothing in the way: L1 is seen at 40 − 20 − 15 = 5 m.
  Trajectory t = simulate_trajectory(m, p, 0, {0, 40}, 5);
  EXPECT_TRUE(t.ok()) << t.detail;
  EXPECT_NEAR(simulate_trajectory(m, p, 0, {0, 40}, 0).detection_m, 5, 1e-12);
  // Another landmark in front of the goal.
  Map with_l2 = m;
  with_l2.landmarks.push_back(l2);
  EXPECT_EQ(simulate_trajectory(with_l2, p, 0, {0, 40}, 0).outcome, Outcome::ForbiddenFirst);
  // The target is forbidden on a leg that does not end at it.
  Map target_first = m;
  target_first.target().shape = {{0, 30}};
  EXPECT_EQ(simulate_trajectory(target_first, p, 0, {0, 40}, 0).outcome, Outcome::ForbiddenFirst);
  // A tie: a second landmark at the same range as the goal.
  Map tie = m;
  Landmark twin;
  twin.id = "twin";
  twin.shape = {{0.5, 20 - (std::sqrt(225 - 0.25) - 15)}};  // enters the outer arc at the same time
  tie.landmarks.push_back(twin);
  EXPECT_EQ(simulate_trajectory(tie, p, 0, {0, 40}, 0).outcome, Outcome::Tie);
  // A forbidden landmark seen at t = 0.
  Map seen_now = m;
  Landmark near;
  near.id = "near";
  near.shape = {{0, 35}};
  seen_now.landmarks.push_back(near);
  const Trajectory now = simulate_trajectory(seen_now, p, 0, {0, 40}, 0);
  EXPECT_EQ(now.outcome, Outcome::ForbiddenFirst);
  EXPECT_EQ(now.end_m, 0);
  // The goal missed, beyond max_leg_length_m, an obstacle on the way.
  io::PlanFile east = p;
  east.legs[0].heading_deg = 90;
  EXPECT_EQ(simulate_trajectory(m, east, 0, {0, 40}, 0).outcome, Outcome::GoalMissed);
  Map short_legs = m;
  short_legs.motion.max_leg_length_m = 4;
  EXPECT_EQ(simulate_trajectory(short_legs, p, 0, {0, 40}, 0).outcome, Outcome::BeyondMaxLength);
  Map rock = m;
  rock.obstacles.push_back({"rock", {{-1, 37}, {1, 37}, {1, 38}, {-1, 38}}});
  EXPECT_EQ(simulate_trajectory(rock, p, 0, {0, 40}, 0).outcome, Outcome::Obstacle);
  // Method 1: the departure landmark must be seen at departure, for every δ.
  io::PlanFile two = p;
  io::PlanLeg second;
  second.from = 0;
  second.to = 1;
  second.heading_deg = 180;
  second.departure = {PlainPolygon{{{-1, 29}, {1, 29}, {1, 31}, {-1, 31}}, {}}};
  two.legs.push_back(second);
  EXPECT_TRUE(simulate_trajectory(m, two, 1, {0, 30}, 5).ok());  // L1 at 10 m ahead, then T
  EXPECT_EQ(simulate_trajectory(m, two, 1, {0, 17}, 0).outcome, Outcome::DepartureNotSeen);  // L1 behind
  two.method = 2;  // turning on the spot: within range is enough
  EXPECT_NE(simulate_trajectory(m, two, 1, {0, 17}, 0).outcome, Outcome::DepartureNotSeen);
  EXPECT_EQ(simulate_trajectory(m, two, 1, {0, 50}, 0).outcome, Outcome::DepartureNotSeen);  // out of range
}

TEST(Simulation, PositionErrorsAreWorstCase) {
  Map m = line_map();
  io::PlanFile p;
  p.found = true;
  io::PlanLeg start;
  start.to = 0;
  start.heading_deg = 180;
  start.departure_point = m.start.shape.front();
  p.legs = {start};
  // The goal L1 is seen when its farthest possible position is: 0.5 m later.
  m.landmarks[0].position_error_m = 0.5;
  EXPECT_NEAR(simulate_trajectory(m, p, 0, {0, 40}, 0).detection_m, 5.5, 1e-9);
  // A forbidden landmark 0.4 m behind the goal's charted position, with a 0.5 m error,
  // may be in front of it: a failure (exactly, its disk is entered at 40 − 15 − 20.4 − 0.5).
  Map f = line_map();
  Landmark other;
  other.id = "other";
  other.shape = {{0, 19.6}};
  other.position_error_m = 0.5;
  f.landmarks.push_back(other);
  EXPECT_TRUE(simulate_trajectory(line_map(), p, 0, {0, 40}, 0).ok());
  EXPECT_EQ(simulate_trajectory(f, p, 0, {0, 40}, 0).outcome, Outcome::ForbiddenFirst);
  EXPECT_NEAR(earliest_detection(sonar_of(f.sensor), Course{{0, 40}, -kPi / 2}, other), 40 - 15 - 19.6 - 0.5,
              1e-9);
}

// ---- the plan file ---------------------------------------------------------------------------

std::string plan_text(const std::string& legs, const std::string& extra = "") {
  return R"({"status": "found", "method": 1, "map": {"name": "line", "file": "line.json"},)" + extra +
         R"( "legs": )" + legs + "}";
}

const std::string kGoodLegs =
    R"([{"from": "start", "to": "L1", "heading_deg": 180, "departure": {"type": "Point", "coordinates": [0, 40]}, "distance_m": [4, 6]},
        {"from": "L1", "to": "T", "heading_deg": 180, "departure": {"type": "MultiPolygon", "coordinates": [[[[-1, 29], [1, 29], [1, 31], [-1, 31], [-1, 29]]]]}}])";

TEST(PlanFile, ReadsAPlan) {
  const Map m = line_map();
  const io::PlanFile p = io::parse_plan(plan_text(kGoodLegs), "plan.json", m);
  ASSERT_TRUE(p.found);
  ASSERT_EQ(p.legs.size(), 2u);
  EXPECT_EQ(p.legs[0].from, -1);
  EXPECT_EQ(p.legs[0].to, 0);
  EXPECT_EQ(p.legs[1].to, 1);  // the target comes after the landmarks
  ASSERT_TRUE(p.legs[0].departure_point);
  EXPECT_EQ(p.legs[0].distance_m[1], 6);
  ASSERT_EQ(p.legs[1].departure.size(), 1u);
  EXPECT_EQ(p.legs[1].departure[0].outer.size(), 4u);  // the closing position is dropped
}

TEST(PlanFile, RejectsPlansThatDoNotMatchTheMap) {
  const Map m = line_map();
  auto rejects = [&](const std::string& text, const std::string& fragment) {
    try {
      io::parse_plan(text, "plan.json", m);
      ADD_FAILURE() << "accepted: " << text;
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find(fragment), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("plan.json"), std::string::npos) << e.what();
    }
  };
  rejects("{", "not valid JSON");
  rejects(R"({"status": "found", "method": 1})", "legs");
  rejects(
      plan_text(
          R"([{"from": "start", "to": "L9", "heading_deg": 0, "departure": {"type": "Point", "coordinates": [0, 40]}}])"),
      "unknown landmark id \"L9\"");
  rejects(
      plan_text(
          R"([{"from": "start", "to": "L1", "heading_deg": 180, "departure": {"type": "Point", "coordinates": [0, 40]}}])"),
      "the tour's target \"T\" is not reached");
  rejects(
      plan_text(
          R"([{"from": "start", "to": "T", "heading_deg": 180, "departure": {"type": "Point", "coordinates": [1, 40]}}])"),
      "start point differs");
  rejects(
      plan_text(
          R"([{"from": "start", "to": "T", "heading_deg": "south", "departure": {"type": "Point", "coordinates": [0, 40]}}])"),
      "heading_deg");
  rejects(
      plan_text(
          R"([{"from": "start", "to": "L1", "heading_deg": 180, "departure": {"type": "Point", "coordinates": [0, 40]}},
                        {"from": "T", "to": "T", "heading_deg": 180, "departure": {"type": "MultiPolygon", "coordinates": []}}])"),
      "previous leg");
  rejects(
      plan_text(
          R"([{"from": "start", "to": "L1", "heading_deg": 180, "departure": {"type": "Point", "coordinates": [0, 40]}},
                        {"from": "L1", "to": "T", "heading_deg": 180, "departure": {"type": "MultiPolygon", "coordinates": [[[[0, 0], [1, 0], [1, 1], [0, 0.5]]]]}}])"),
      "not closed");
  rejects(
      plan_text(
          kGoodLegs,
          R"( "parameters": {"sensor": {"range_min_m": 2, "range_max_m": 20, "half_aperture_deg": 20}},)"),
      "range_max_m");
  Map renamed = m;
  renamed.name = "other";
  EXPECT_THROW(io::parse_plan(plan_text(kGoodLegs), "plan.json", renamed), Error);
}

// ---- the command line ---------------------------------------------------------------------------

int run(const std::string& command) {
  const int status = std::system((command + " > /dev/null 2>&1").c_str());
  return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
}

std::string slurp(const std::filesystem::path& p) {
  std::ifstream in(p);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

TEST(Cli, SimulatePlanAndTamperedPlans) {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / ("revisit_test_sim_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string map = (dir / "line.json").string();
  std::ofstream(map)
      << R"({"name": "line", "sensor": {"range_min_m": 2, "range_max_m": 15, "half_aperture_deg": 20},
    "motion": {"heading_error_deg": 5, "speed_mps": 1, "speed_error": 0.1},
    "landmarks": [{"id": "L1", "point": [0, 20]}], "target": {"id": "T", "point": [0, 3]}, "start": {"point": [0, 40]}})";
  const std::string bin = REVISIT_BINARY;
  const std::string out = (dir / "plan").string();
  // plan --simulate: plans, then simulates the file it wrote.
  ASSERT_EQ(run(bin + " plan " + map + " --out " + out + " --threads 2 --simulate 300"), 0);
  EXPECT_TRUE(fs::exists(dir / "plan" / "simulate.svg"));
  const std::string layers = slurp(dir / "plan" / "trajectories.local.geojson");
  EXPECT_NE(layers.find("\"trajectory\""), std::string::npos);
  EXPECT_EQ(layers.find("\"failure\""), std::string::npos);
  const std::string plan = out + "/plan.json";
  EXPECT_EQ(
      run(bin + " simulate " + map + " " + plan + " --samples 500 --seed 3 --out " + (dir / "sim").string()),
      0);
  EXPECT_NE(slurp(dir / "sim" / "simulate.svg").find("<svg"), std::string::npos);
  // Tampered: the heading turned by 10° (2α) on every leg fails; an unknown id is bad input.
  std::string text = slurp(plan);
  std::string turned = text;
  for (std::size_t at = turned.find("\"heading_deg\": "); at != std::string::npos;
       at = turned.find("\"heading_deg\": ", at + 1)) {
    const std::size_t start = at + 15, end = turned.find_first_of(",\n}", start);
    const double h = std::stod(turned.substr(start, end - start));
    turned.replace(start, end - start, std::to_string(h + 10));
  }
  std::ofstream(dir / "turned.json") << turned;
  EXPECT_EQ(run(bin + " simulate " + map + " " + (dir / "turned.json").string() + " --samples 200 --out " +
                (dir / "t").string()),
            1);
  std::string unknown = text;
  unknown.replace(unknown.find("\"to\": \"L1\""), 10, "\"to\": \"L7\"");
  std::ofstream(dir / "unknown.json") << unknown;
  EXPECT_EQ(run(bin + " simulate " + map + " " + (dir / "unknown.json").string() + " --out " +
                (dir / "u").string()),
            2);
  EXPECT_FALSE(fs::exists(dir / "u" / "simulate.svg"));  // nothing written on bad input
  EXPECT_EQ(run(bin + " simulate " + map + " " + (dir / "missing.json").string()), 2);
  EXPECT_EQ(run(bin + " simulate " + map + " " + plan + " --samples 0"), 2);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace revisit::sim
