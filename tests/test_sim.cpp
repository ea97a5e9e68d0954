// sim: the first-detection functions against dense sampling of eq. 3, the plan reader and the
// simulator's ability to fail (DESIGN.md §5); plans flown end to end are in test_sim_plans.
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
#include "revisit/planning/planner.h"
#include "revisit/sim/detection.h"
#include "revisit/sim/simulate.h"
#include "revisit/sim/tightness.h"

#include "sim_maps.h"

namespace revisit::sim {
namespace {

const Sonar kSonar{2, 15, 20 * kPi / 180};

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

TEST(Simulation, EveryKindOfFailureIsReported) {
  // Hand-made legs on the line map, each wrong in one way.
  Map m = line_map();
  Landmark l2;
  l2.id = "L2";
  l2.shape = {{0, 30}};
  io::plan::PlanFile p;
  p.found = true;
  p.method = 1;
  io::plan::PlanLeg start;
  start.from = -1;
  start.to = 0;
  start.heading_deg = 180;
  start.start_point = m.start.shape.front();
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
  io::plan::PlanFile east = p;
  east.legs[0].heading_deg = 90;
  EXPECT_EQ(simulate_trajectory(m, east, 0, {0, 40}, 0).outcome, Outcome::GoalMissed);
  Map short_legs = m;
  short_legs.motion.max_leg_length_m = 4;
  EXPECT_EQ(simulate_trajectory(short_legs, p, 0, {0, 40}, 0).outcome, Outcome::BeyondMaxLength);
  Map rock = m;
  rock.obstacles.push_back({"rock", {{-1, 37}, {1, 37}, {1, 38}, {-1, 38}}});
  EXPECT_EQ(simulate_trajectory(rock, p, 0, {0, 40}, 0).outcome, Outcome::Obstacle);
  // Method 1: the departure landmark must be seen at departure, for every δ.
  io::plan::PlanFile two = p;
  io::plan::PlanLeg second;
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
  io::plan::PlanFile p;
  p.found = true;
  io::plan::PlanLeg start;
  start.to = 0;
  start.heading_deg = 180;
  start.start_point = m.start.shape.front();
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
  const io::plan::PlanFile p = io::plan::parse_plan(plan_text(kGoodLegs), "plan.json", m);
  ASSERT_TRUE(p.found);
  ASSERT_EQ(p.legs.size(), 2u);
  EXPECT_EQ(p.legs[0].from, -1);
  EXPECT_EQ(p.legs[0].to, 0);
  EXPECT_EQ(p.legs[1].to, 1);  // the target comes after the landmarks
  ASSERT_TRUE(p.legs[0].start_point);
  EXPECT_EQ(p.legs[0].distance_m[1], 6);
  ASSERT_EQ(p.legs[1].departure.size(), 1u);
  EXPECT_EQ(p.legs[1].departure[0].outer.size(), 4u);  // the closing position is dropped
}

TEST(PlanFile, RejectsPlansThatDoNotMatchTheMap) {
  const Map m = line_map();
  auto rejects = [&](const std::string& text, const std::string& fragment) {
    try {
      io::plan::parse_plan(text, "plan.json", m);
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
  EXPECT_THROW(io::plan::parse_plan(plan_text(kGoodLegs), "plan.json", renamed), Error);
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
