// When a detection is missed (issue #28): the timeout regions hold every position a timeout may
// find the vehicle at, a detection outside the goal's window is rejected, the miss-robust check
// catches a map where a miss leads to a wrong association, and dives with misses end as the
// check says.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "revisit/core/error.h"
#include "revisit/core/plain_geometry.h"
#include "revisit/core/units.h"
#include "revisit/io/map/map_reader.h"
#include "revisit/io/plan/plan_file.h"
#include "revisit/planning/plan_output.h"
#include "revisit/planning/planner.h"
#include "revisit/sim/dive.h"
#include "revisit/sim/simulate.h"

#include <unistd.h>

#include <filesystem>

#include "run_binary.h"
#include "sim_maps.h"

namespace revisit::sim {
namespace {

bool in_set(const PlainPolygonSet& set, const Vec2& p) {
  for (const PlainPolygon& poly : set)
    if (in_polygon(poly, p)) return true;
  return false;
}

struct Made {
  planning::Plan plan;
  io::plan::PlanFile file;
};

Made make_plan(const Map& map, bool miss_robust, double cell_deg = 2.5, int method = 1,
               double relocation_error_m = 0) {
  const motion::Scene scene(motion::Problem(map, {cell_deg, 0.01}));
  planning::PlanOptions options;
  options.threads = 2;
  options.miss_robust = miss_robust;
  options.relocation_error_m = relocation_error_m;
  options.method =
      method == 2 ? motion::DepartureMethod::TurnOnTheSpot : motion::DepartureMethod::SeeWhileLeaving;
  Made m;
  m.plan = planning::plan(scene, options);
  m.file = plan_file(scene, m.plan, method);
  m.file.parameters.miss_robust = miss_robust;
  m.file.parameters.relocation_error_m = relocation_error_m;
  m.file.parameters.current_mps = map.motion.current_mps;
  // Through plan.json, as the simulator reads it.
  m.file = io::plan::parse_plan(io::plan::plan_json(m.file, map), "plan.json", map);
  return m;
}

/// Every position at the timeout, from the vertices and edge points of the departure set and
/// random interior points, at both extreme heading errors and a random one, the slowest and
/// fastest speeds, and (in a current) the current across the heading on both sides, along and
/// against it, and in random directions: each must lie in the written timeout region.
long check_timeout_region(const Map& map, const io::plan::PlanFile& plan, std::size_t k, std::uint64_t seed) {
  const io::plan::PlanLeg& leg = plan.legs[k];
  EXPECT_FALSE(leg.timeout_region.empty()) << "leg " << k;
  Rng rng(seed);
  std::vector<Vec2> points = structured_points(leg, 200);
  if (map.start.radius_m > 0 && leg.from < 0)
    for (int i = 0; i < 16; ++i) {
      const Vec2 s = map.start.shape.front();
      points.push_back({s.x + map.start.radius_m * std::cos(2 * kPi * i / 16),
                        s.y + map.start.radius_m * std::sin(2 * kPi * i / 16)});
    }
  if (leg.relocation) {
    points.push_back(leg.relocation->point);
    for (int i = 0; i < 16; ++i)
      points.push_back({leg.relocation->point.x + leg.relocation->clearance_m * std::cos(2 * kPi * i / 16),
                        leg.relocation->point.y + leg.relocation->clearance_m * std::sin(2 * kPi * i / 16)});
  }
  const double alpha = map.motion.heading_error_deg, c = map.motion.current_mps;
  const double v_min = map.motion.slowest_speed_mps(),
               v_max = map.motion.speed_mps * (1 + map.motion.speed_error);
  long checked = 0;
  for (const Vec2& x : points)
    for (double delta : {-alpha, alpha, rng.uniform(-alpha, alpha)})
      for (double v : {v_min, v_max, rng.uniform(v_min, v_max)}) {
        const double theta = radians(internal_angle_deg_approx(leg.heading_deg) + delta);
        std::vector<double> directions{rng.uniform(-kPi, kPi)};
        if (c > 0)
          for (double turn : {kPi / 2 + std::asin(c / v), -kPi / 2 - std::asin(c / v), 0.0, kPi})
            directions.push_back(theta + turn);
        for (double dir : directions) {
          Water w{v, {0, 0}};
          if (c > 0) w.current_mps = {c * std::cos(dir), c * std::sin(dir)};
          const Vec2 p = timeout_position(map, leg, x, theta, w);
          ++checked;
          EXPECT_TRUE(in_set(leg.timeout_region, p))
              << "leg " << k << ": from (" << x.x << ", " << x.y << ") delta " << delta << " speed " << v
              << " at timeout (" << p.x << ", " << p.y << ") is outside the timeout region";
        }
      }
  // Not the whole domain either: within the fastest ground distance (and a tolerance) of the
  // start region's box.
  Box from = Box::empty();
  for (const Vec2& x : points) from.extend(x.x, x.y);
  const double reach = leg.duration_s[1] * map.motion.fastest_ground_speed_mps() + 0.1;
  for (const PlainPolygon& poly : leg.timeout_region)
    for (const Vec2& v : poly.outer)
      EXPECT_TRUE(from.grown(reach).contains(Box::corners(v.x, v.y, v.x, v.y)))
          << "leg " << k << ": timeout region vertex (" << v.x << ", " << v.y << ") beyond the reach";
  return checked;
}

/// Dives whose goal of leg k is missed: those that time out end inside R_k. Returns how many
/// timed out (on a leg that is not miss-robust, maybe none: another landmark comes first).
long check_timeout_dives(const Map& map, const io::plan::PlanFile& plan, std::size_t k, long dives) {
  long timeouts = 0;
  for (long i = 0; i < dives; ++i) {
    const Dive d = fly_dive(map, plan, 7, i, false, map.motion.current_mps, 0, static_cast<int>(k));
    EXPECT_EQ(d.legs.size(), k + 1) << "dive " << i << ": " << d.legs.back().detail;
    if (d.legs.size() != k + 1) return timeouts;
    const FlownLeg& f = d.legs.back();
    EXPECT_TRUE(f.goal_missed);
    if (f.outcome != Outcome::Timeout) continue;
    ++timeouts;
    const Vec2 p{f.departure.x + f.end_m * std::cos(f.course_rad),
                 f.departure.y + f.end_m * std::sin(f.course_rad)};
    EXPECT_TRUE(in_set(plan.legs[k].timeout_region, p))
        << "dive " << i << " leg " << k << " at (" << p.x << ", " << p.y << ")";
  }
  if (plan.legs[k].miss_robust == std::optional<bool>(true)) {
    EXPECT_EQ(timeouts, dives) << "leg " << k << " is miss-robust: every miss must time out";
  }
  return timeouts;
}

TEST(TimeoutRegion, HoldsEveryPositionAtTheTimeoutOnTheDefaultMap) {
  const Map map = io::map::read_map(REVISIT_SOURCE_DIR "/maps/default.json");
  const Made m = make_plan(map, false);
  ASSERT_EQ(m.plan.status, planning::PlanStatus::Found);
  long checked = 0, timeouts = 0;
  for (std::size_t k = 0; k < m.file.legs.size(); ++k) {
    checked += check_timeout_region(map, m.file, k, 11 + k);
    timeouts += check_timeout_dives(map, m.file, k, 200);
  }
  EXPECT_GT(checked, 1000);
  EXPECT_GT(timeouts, 200);
}

TEST(TimeoutRegion, HoldsEveryPositionAtTheTimeoutInACurrentAndFromAStartDisk) {
  Map map = io::map::read_map(REVISIT_SOURCE_DIR "/maps/default.json");
  map.motion.current_mps = 0.2;
  map.start.radius_m = 1;
  const Made m = make_plan(map, false);
  ASSERT_EQ(m.plan.status, planning::PlanStatus::Found) << m.plan.reason;
  long timeouts = 0;
  for (std::size_t k = 0; k < m.file.legs.size(); ++k) {
    check_timeout_region(map, m.file, k, 31 + k);
    timeouts += check_timeout_dives(map, m.file, k, 200);
  }
  EXPECT_GT(timeouts, 200);
}

// A bounded leg (max_leg_length_m): the dive simulation's vehicle stops at the bound, the
// MOOS-IvP mission's flies on to its timer (it has no odometer). The timeout region, and so the
// recovery from it, must hold both; it held only the first (the fastest distance was capped too).
TEST(TimeoutRegion, HoldsWhereABoundedLegStopsAndWhereItsTimerEndsIt) {
  Map map = io::map::read_map(REVISIT_SOURCE_DIR "/maps/default.json");
  map.motion.max_leg_length_m = 40;
  const Made m = make_plan(map, false);
  ASSERT_EQ(m.plan.status, planning::PlanStatus::Found) << m.plan.reason;
  const double alpha = map.motion.heading_error_deg;
  const double v_max = map.motion.speed_mps * (1 + map.motion.speed_error);
  int beyond = 0;  // legs whose timer ends beyond the bound at the fastest speed
  for (std::size_t k = 0; k < m.file.legs.size(); ++k) {
    const io::plan::PlanLeg& leg = m.file.legs[k];
    beyond += leg.duration_s[1] * v_max > *map.motion.max_leg_length_m;
    for (const Vec2& x : structured_points(leg, 100))
      for (double delta : {-alpha, alpha})
        for (double v : {map.motion.slowest_speed_mps(), v_max}) {
          const double theta = radians(internal_angle_deg_approx(leg.heading_deg) + delta);
          const Vec2 stop = timeout_position(map, leg, x, theta, Water{v, {0, 0}});
          const Vec2 timer{x.x + leg.duration_s[1] * v * std::cos(theta),
                           x.y + leg.duration_s[1] * v * std::sin(theta)};
          EXPECT_TRUE(in_set(leg.timeout_region, stop)) << "leg " << k << ": stopped at the bound";
          EXPECT_TRUE(in_set(leg.timeout_region, timer)) << "leg " << k << ": at its timer";
        }
  }
  EXPECT_GT(beyond, 0) << "no leg's timer outlasts the bound: the case is not exercised";
}

// ---- the goal's detection window ----------------------------------------------------------------

// With a relocation error, a leg after the first starts in its departure point's clearance
// disk, and its window is the disk's: every trajectory from the disk (its centre and boundary,
// at ±α and no error) detects the goal inside distance_m, and the timeout region holds where it
// is at the timer; the whole departure set, which the vehicle never starts from, would need a
// wider window (some of its trajectories fall outside this one: the disk's is tighter).
TEST(Window, ARelocatedLegsWindowAndTimeoutRegionHoldFromItsClearanceDisk) {
  const Map map = io::map::read_map(REVISIT_SOURCE_DIR "/maps/default.json");
  const Made m = make_plan(map, false, 2.5, 1, 1.0);
  ASSERT_EQ(m.plan.status, planning::PlanStatus::Found) << m.plan.reason;
  const double alpha = map.motion.heading_error_deg;
  long outside_from_the_set = 0, checked = 0;
  for (std::size_t k = 1; k < m.file.legs.size(); ++k) {
    const io::plan::PlanLeg& leg = m.file.legs[k];
    ASSERT_TRUE(leg.relocation);
    const Vec2 c = leg.relocation->point;
    const double r = leg.relocation->clearance_m * (1 - 1e-9);
    std::vector<Vec2> disk{c};
    for (int i = 0; i < 32; ++i)
      disk.push_back({c.x + r * std::cos(2 * kPi * i / 32), c.y + r * std::sin(2 * kPi * i / 32)});
    for (const Vec2& x : disk)
      for (double delta : {-alpha, 0.0, alpha}) {
        const Trajectory t = simulate_trajectory(map, m.file, static_cast<int>(k), x, delta);
        ASSERT_TRUE(t.ok()) << "leg " << k << ": " << t.detail;
        ++checked;
        EXPECT_GE(t.detection_m, leg.distance_m[0] - 1e-6) << "leg " << k;
        EXPECT_LE(t.detection_m, leg.distance_m[1] + 1e-6) << "leg " << k;
        for (double v :
             {map.motion.slowest_speed_mps(), map.motion.speed_mps * (1 + map.motion.speed_error)}) {
          const double theta = radians(internal_angle_deg_approx(leg.heading_deg) + delta);
          EXPECT_TRUE(in_set(leg.timeout_region, timeout_position(map, leg, x, theta, Water{v, {0, 0}})))
              << "leg " << k;
        }
      }
    for (const Vec2& x : structured_points(leg, 100)) {
      const Trajectory t = simulate_trajectory(map, m.file, static_cast<int>(k), x, 0);
      outside_from_the_set +=
          t.ok() && (t.detection_m < leg.distance_m[0] - 1e-6 || t.detection_m > leg.distance_m[1] + 1e-6);
    }
  }
  EXPECT_GT(checked, 600);
  EXPECT_GT(outside_from_the_set, 0) << "the disk's window is no tighter than the departure set's";
}

TEST(Window, ADetectionBeforeTheEarliestTimeIsRejectedNotTakenForTheGoal) {
  const Map map = line_map();
  Made m = make_plan(map, false, 5);
  ASSERT_EQ(m.plan.status, planning::PlanStatus::Found);
  DiveOptions o;
  o.dives = 200;
  EXPECT_EQ(simulate_dives(map, m.file, o).failed, 0);
  // The last leg's window starts after every detection of its goal: each is rejected, and the
  // dive ends in a certified abort, never at the target.
  io::plan::PlanFile late = m.file;
  io::plan::PlanLeg& last = late.legs.back();
  last.duration_s = {last.duration_s[1] * 0.999, last.duration_s[1]};
  const DiveReport r = simulate_dives(map, late, o);
  EXPECT_EQ(r.ended(DiveEnd::Reached), 0);
  EXPECT_EQ(r.ended(DiveEnd::CertifiedAbort), 200);
  for (const Dive& d : r.kept)
    EXPECT_EQ(d.legs.back().outcome, Outcome::RejectedDetection) << d.legs.back().detail;
}

// ---- miss-robust legs ---------------------------------------------------------------------------

/// The line map with a landmark B just beyond the target, on the course: if T is missed, the
/// vehicle flies on and may detect B inside the window, and take it for T.
Map beyond_map() {
  Map m = line_map();
  Landmark b;
  b.id = "B";
  b.shape = {{0, -4}};
  m.landmarks.push_back(b);
  return m;
}

TEST(MissRobust, AMissThatLeadsToAWrongAssociationIsCaughtAndFlown) {
  const Map map = beyond_map();
  const Made m = make_plan(map, false, 5);
  ASSERT_EQ(m.plan.status, planning::PlanStatus::Found) << m.plan.reason;
  // The check: the leg into T is not miss-robust, and B is what a miss may detect.
  const io::plan::PlanLeg& last = m.file.legs.back();
  ASSERT_TRUE(last.miss_robust.has_value());
  EXPECT_FALSE(*last.miss_robust);
  EXPECT_EQ(last.miss_risk, "B");
  // The simulation agrees: with T missed, some dives take B for T.
  DiveOptions o;
  o.dives = 500;
  o.missed_leg = static_cast<int>(m.file.legs.size()) - 1;
  const DiveReport r = simulate_dives(map, m.file, o);
  EXPECT_GT(r.ended(DiveEnd::WrongAssociation), 0);
  // Without B the leg into T is robust: a miss ends in a timeout. (The start leg is not: if
  // L1 is missed, T itself may be detected and taken for L1.)
  const Made clean = make_plan(line_map(), false, 5);
  ASSERT_EQ(clean.plan.status, planning::PlanStatus::Found);
  EXPECT_EQ(clean.file.legs.back().miss_robust, std::optional<bool>(true));
  EXPECT_EQ(clean.file.legs.front().miss_risk, "T");
  o.missed_leg = static_cast<int>(clean.file.legs.size()) - 1;
  const DiveReport c = simulate_dives(line_map(), clean.file, o);
  EXPECT_EQ(c.ended(DiveEnd::WrongAssociation), 0);
  EXPECT_EQ(c.ended(DiveEnd::CertifiedAbort), 500);
}

TEST(MissRobust, PlanningWithTheFlagUsesOnlyRobustLegsOrSaysWhyNot) {
  const Map map = beyond_map();
  const Made m = make_plan(map, true, 5);
  if (m.plan.status == planning::PlanStatus::Found) {
    for (const io::plan::PlanLeg& leg : m.file.legs) EXPECT_EQ(leg.miss_robust, std::optional<bool>(true));
    DiveOptions o;
    o.dives = 500;
    o.miss_rate = 0.5;
    EXPECT_EQ(simulate_dives(map, m.file, o).ended(DiveEnd::WrongAssociation), 0);
  } else {
    EXPECT_NE(m.plan.reason.find("miss-robust"), std::string::npos) << m.plan.reason;
    EXPECT_NE(m.plan.reason.find("may be detected before the timeout"), std::string::npos) << m.plan.reason;
  }
}

TEST(MissRate, NoWrongAssociationOnAMissRobustDefaultPlanAndSomeOnANonRobustOne) {
  const Map map = io::map::read_map(REVISIT_SOURCE_DIR "/maps/default.json");
  const Made robust = make_plan(map, true);
  ASSERT_EQ(robust.plan.status, planning::PlanStatus::Found) << robust.plan.reason;
  DiveOptions o;
  o.dives = 2000;
  o.miss_rate = 0.1;
  const DiveReport r = simulate_dives(map, robust.file, o);
  EXPECT_EQ(r.ended(DiveEnd::WrongAssociation), 0);
  EXPECT_EQ(r.ended(DiveEnd::OtherFailure), 0);
  EXPECT_GT(r.misses, 0);
  EXPECT_EQ(r.ended(DiveEnd::Reached) + r.ended(DiveEnd::CertifiedAbort), 2000);
  EXPECT_GT(r.ended(DiveEnd::CertifiedAbort), 0);
  // The constructed non-robust case: wrong associations occur.
  const Map beyond = beyond_map();
  const Made weak = make_plan(beyond, false, 5);
  ASSERT_EQ(weak.plan.status, planning::PlanStatus::Found);
  const DiveReport w = simulate_dives(beyond, weak.file, o);
  EXPECT_GT(w.ended(DiveEnd::WrongAssociation), 0);
}

// ---- plan.json --------------------------------------------------------------------------------

TEST(PlanFile, TheTimeoutRegionAndMissRobustnessReadBackAndAreChecked) {
  const Map map = beyond_map();
  const Made m = make_plan(map, false, 5);
  ASSERT_EQ(m.plan.status, planning::PlanStatus::Found);
  const std::string text = io::plan::plan_json(m.file, map);
  const io::plan::PlanFile back = io::plan::parse_plan(text, "plan.json", map);
  ASSERT_EQ(back.legs.size(), m.file.legs.size());
  for (std::size_t k = 0; k < back.legs.size(); ++k) {
    EXPECT_EQ(back.legs[k].timeout_region.size(), m.file.legs[k].timeout_region.size());
    EXPECT_EQ(back.legs[k].miss_robust, m.file.legs[k].miss_robust);
    EXPECT_EQ(back.legs[k].miss_risk, m.file.legs[k].miss_risk);
  }
  auto refused = [&](const std::string& from, const std::string& to) {
    std::string t = text;
    const std::size_t at = t.find(from);
    if (at == std::string::npos) return false;
    t.replace(at, from.size(), to);
    try {
      io::plan::parse_plan(t, "plan.json", map);
    } catch (const Error&) {
      return true;
    }
    return false;
  };
  EXPECT_TRUE(refused("\"miss_risk\": \"B\"", "\"miss_risk\": \"nowhere\""));
  EXPECT_TRUE(refused("\"miss_robust\": false", "\"miss_robust\": 0"));
  EXPECT_TRUE(refused("\"miss_robust\": false", "\"miss_robust\": true"));  // a risk on a robust leg
  EXPECT_TRUE(refused("\"timeout_region\": {", "\"timeout_region\": {\"x\": 1, "));
  EXPECT_TRUE(refused("\"full_graph\": false", "\"full_graph\": false, \"miss_robust\": true"));
  // A plan written before these keys still reads.
  io::plan::PlanFile old = m.file;
  for (io::plan::PlanLeg& leg : old.legs)
    leg.timeout_region.clear(), leg.miss_robust.reset(), leg.miss_risk.clear();
  EXPECT_NO_THROW(io::plan::parse_plan(io::plan::plan_json(old, map), "plan.json", map));
}

}  // namespace
}  // namespace revisit::sim

namespace revisit::sim {
namespace {

// ---- recovery from the timeout region -------------------------------------------------------------

/// Every found recovery passes the simulator from its start polygon (the timeout region's hull:
/// its vertices first) and from the timeout region's own vertices, and its dives fly.
int check_recoveries(const Map& map, double cell_deg) {
  const motion::Scene scene(motion::Problem(map, {cell_deg, 0.01}));
  planning::PlanOptions options;
  options.threads = 2;
  const planning::Plan plan = planning::plan(scene, options);
  EXPECT_EQ(plan.status, planning::PlanStatus::Found);
  int found = 0;
  io::plan::PlanFile main = plan_file(scene, plan, 1);
  for (std::size_t k = 0; k < plan.legs.size(); ++k) {
    const planning::Recovery r = planning::recover(scene, plan.legs[k].written_timeout_region, options);
    // The start polygon holds the timeout region.
    for (const PlainPolygon& p : plan.legs[k].written_timeout_region)
      for (const Vec2& v : p.outer) {
        const std::vector<Vec2> ring = r.start;
        const PlainPolygon hull{ring, {}};
        bool on = in_polygon(hull, v);
        for (std::size_t i = 0; i < ring.size() && !on; ++i) on = v.x == ring[i].x && v.y == ring[i].y;
        EXPECT_TRUE(on) << "leg " << k << ": timeout region vertex outside the recovery's start";
      }
    if (r.plan.status != planning::PlanStatus::Found) {
      EXPECT_FALSE(r.plan.reason.empty());
      continue;
    }
    ++found;
    const Map& rmap = r.scene->map();
    const io::plan::PlanFile file =
        io::plan::parse_plan(io::plan::plan_json(plan_file(*r.scene, r.plan, 1), rmap), "plan.json", rmap);
    SimOptions o;
    o.samples = 2000;
    const SimReport report = simulate(rmap, file, o);
    EXPECT_EQ(report.failures(), 0) << describe(rmap, file, report);
    const double alpha = map.motion.heading_error_deg;
    for (const PlainPolygon& p : plan.legs[k].written_timeout_region)
      for (const Vec2& v : p.outer)
        for (double delta : {-alpha, alpha}) {
          const Trajectory t = simulate_trajectory(rmap, file, 0, v, delta);
          EXPECT_TRUE(t.ok()) << "leg " << k << " recovery from (" << v.x << ", " << v.y << "): " << t.detail;
        }
    // In plan.json, and flown: every dive whose goal of leg k is missed and times out recovers.
    main.legs[k].recovery = file.legs;
    main.legs[k].resumes_at = r.plan.tour.back();
    const io::plan::PlanFile with = io::plan::parse_plan(io::plan::plan_json(main, map), "plan.json", map);
    EXPECT_EQ(with.legs[k].recovery.size(), file.legs.size());
    EXPECT_EQ(with.legs[k].resumes_at, scene.target_index());
    DiveOptions d;
    d.dives = 300;
    d.missed_leg = static_cast<int>(k);
    const DiveReport dives = simulate_dives(map, with, d);
    long timeouts = 0;
    for (long i = 0; i < d.dives; ++i) {
      const Dive one = fly_dive(map, with, d.seed, i, false, 0, 0, static_cast<int>(k));
      timeouts += one.legs.back().outcome == Outcome::Timeout;
    }
    EXPECT_GT(timeouts, 0);
    EXPECT_EQ(dives.ended(DiveEnd::Recovered), timeouts);
    main.legs[k].recovery.clear();
  }
  return found;
}

TEST(Recovery, EveryRecoveryFromATimeoutRegionPassesTheSimulator) {
  const int line = check_recoveries(line_map(), 5);
  const int def = check_recoveries(io::map::read_map(REVISIT_SOURCE_DIR "/maps/default.json"), 2.5);
  std::printf("recoveries found: line map %d, default map %d\n", line, def);
  EXPECT_GT(line + def, 0);
}

/// The recovery of `leg` (to `rmap`'s target) as a plan of `rmap`: `map` with the landmark where
/// the recovery ends as the target, the target as a landmark, and the hull as the start.
io::plan::PlanFile recovery_plan(const Map& map, const io::plan::PlanLeg& leg, Map& rmap) {
  rmap = map;
  const std::string goal = io::plan::node_name(map, leg.resumes_at);
  const auto g = std::find_if(rmap.landmarks.begin(), rmap.landmarks.end(),
                              [&](const Landmark& l) { return l.id == goal; });
  const Landmark resume = *g;
  rmap.landmarks.erase(g);
  rmap.landmarks.push_back(rmap.target());
  rmap.targets = {resume};
  rmap.start.shape = leg.recovery.front().departure.front().outer;
  rmap.start.radius_m = 0;
  const auto index_in_rmap = [&](int i) {
    const std::string id = io::plan::node_name(map, i);
    for (int j = 0; j < io::plan::landmark_count(rmap); ++j)
      if (io::plan::landmark_at(rmap, j).id == id) return j;
    return -2;
  };
  io::plan::PlanFile f;
  f.found = true;
  f.legs = leg.recovery;
  for (io::plan::PlanLeg& l : f.legs) {  // into rmap's indices, by id
    if (l.from >= 0) l.from = index_in_rmap(l.from);
    l.to = index_in_rmap(l.to);
  }
  f.tour = {static_cast<int>(rmap.landmarks.size())};
  return io::plan::parse_plan(io::plan::plan_json(f, rmap), "recovery.json", rmap);
}

// A recovery may end where a later leg starts (issue #28, item 2's fallback): the plan resumes
// there with that leg's relocation. The planner searches one only where the hull's first legs
// were not tried for the target (a landmark beyond its K nearest), which the maps here never
// need; so the resume is made from a real recovery to the target that passes a later leg's
// departure landmark: its legs up to there are certified (each from its own departure set). It
// reads back, is refused where no later leg starts, passes the simulator from the timeout
// region's vertices, and every dive whose goal is missed there recovers, resumes and reaches
// the target.
TEST(Recovery, ARecoveryToALaterLegsLandmarkResumesThePlanThere) {
  const Map map = io::map::read_map(REVISIT_SOURCE_DIR "/maps/default.json");
  const motion::Scene scene(motion::Problem(map, {2.5, 0.01}));
  planning::PlanOptions options;
  options.threads = 2;
  const planning::Plan plan = planning::plan(scene, options);
  ASSERT_EQ(plan.status, planning::PlanStatus::Found);
  io::plan::PlanFile main = plan_file(scene, plan, 1);
  int resumed_legs = 0;
  for (std::size_t k = 0; k < plan.legs.size() && resumed_legs == 0; ++k) {
    const planning::Recovery r = planning::recover(scene, plan.legs[k].written_timeout_region, options);
    if (r.plan.status != planning::PlanStatus::Found) continue;
    std::vector<io::plan::PlanLeg> legs = plan_file(*r.scene, r.plan, 1).legs;
    // The first recovery leg that ends where a later leg of the plan starts.
    std::size_t cut = legs.size(), resume = 0;
    for (std::size_t i = 0; i + 1 < legs.size() && cut == legs.size(); ++i)
      for (std::size_t j = k + 1; j < main.legs.size() && cut == legs.size(); ++j)
        if (main.legs[j].from == legs[i].to) cut = i, resume = j;
    if (cut == legs.size()) continue;
    ++resumed_legs;
    legs.resize(cut + 1);
    main.legs[k].recovery = legs;
    main.legs[k].resumes_at = legs.back().to;
    const io::plan::PlanFile with = io::plan::parse_plan(io::plan::plan_json(main, map), "plan.json", map);
    ASSERT_EQ(with.legs[k].resumes_at, legs.back().to);
    // Refused where no later leg starts (a landmark none of the later legs leaves from).
    io::plan::PlanFile bad = main;
    int elsewhere = 0;
    const auto later = [&](int id) {
      for (std::size_t j = k + 1; j < main.legs.size(); ++j)
        if (main.legs[j].from == id) return true;
      return false;
    };
    while (later(elsewhere)) ++elsewhere;
    bad.legs[k].recovery.back().to = bad.legs[k].resumes_at = elsewhere;
    try {
      io::plan::parse_plan(io::plan::plan_json(bad, map), "plan.json", map);
      ADD_FAILURE() << "a recovery resuming where no later leg starts was read";
    } catch (const Error& e) {
      EXPECT_NE(std::string(e.what()).find("neither the target nor where a later leg starts"),
                std::string::npos)
          << e.what();
    }
    // The recovery's legs hold from every vertex of the timeout region at ±α (the simulator,
    // on the recovery's map with the landmark it ends at as the target).
    Map rmap;
    const io::plan::PlanFile recovery = recovery_plan(map, with.legs[k], rmap);
    const double alpha = map.motion.heading_error_deg;
    for (const PlainPolygon& p : with.legs[k].timeout_region)
      for (const Vec2& v : p.outer)
        for (double delta : {-alpha, alpha}) {
          const Trajectory t = simulate_trajectory(rmap, recovery, 0, v, delta);
          EXPECT_TRUE(t.ok()) << "leg " << k << " recovery from (" << v.x << ", " << v.y << "): " << t.detail;
        }
    // Every dive whose goal of leg k is missed times out, recovers, resumes at leg `resume`.
    DiveOptions d;
    d.dives = 300;
    d.missed_leg = static_cast<int>(k);
    const DiveReport dives = simulate_dives(map, with, d);
    long timeouts = 0, resumed = 0;
    for (long i = 0; i < d.dives; ++i) {
      const Dive one = fly_dive(map, with, d.seed, i, false, 0, 0, static_cast<int>(k));
      if (one.legs.back().outcome != Outcome::Timeout) continue;
      ++timeouts;
      resumed += one.resumed_from == static_cast<int>(resume) &&
                 one.resumed.size() == main.legs.size() - resume && one.resumed.back().outcome == Outcome::Ok;
    }
    EXPECT_GT(timeouts, 0);
    EXPECT_EQ(resumed, timeouts);
    EXPECT_EQ(dives.ended(DiveEnd::Recovered), timeouts);
    EXPECT_EQ(dives.ended(DiveEnd::WrongAssociation), 0);
  }
  EXPECT_GT(resumed_legs, 0)
      << "no recovery passes a later leg's departure landmark: the test checks nothing";
}

}  // namespace
}  // namespace revisit::sim

namespace revisit::sim {
namespace {

// ---- the command line ----------------------------------------------------------------------------

TEST(MissCli, KeyWestWithAndWithoutMissRobustFliesMisses) {
  const std::string out = ::testing::TempDir() + "revisit-miss-cli-" + std::to_string(::getpid());
  const std::string map = REVISIT_SOURCE_DIR "/maps/keywest.json";
  auto run = [&](const std::string& args) { return revisit::testing::run_revisit(args); };
  const auto robust = run("plan " + map + " --threads 2 --miss-robust --out " + out + "/robust");
  ASSERT_EQ(robust.code, 0) << robust.output;
  EXPECT_NE(robust.output.find("4 of 4 legs are miss-robust"), std::string::npos) << robust.output;
  const Map m = io::map::read_map(map);
  const io::plan::PlanFile file = io::plan::read_plan(out + "/robust/plan.json", m);
  EXPECT_TRUE(file.parameters.miss_robust);
  for (const io::plan::PlanLeg& leg : file.legs) {
    EXPECT_EQ(leg.miss_robust, std::optional<bool>(true));
    EXPECT_FALSE(leg.timeout_region.empty());
  }
  const auto flown = run("simulate " + map + " " + out +
                         "/robust/plan.json --dive 2000 --miss-rate 0.2 --out " + out + "/sim-robust");
  EXPECT_EQ(flown.code, 0) << flown.output;
  EXPECT_NE(flown.output.find(" 0 in a wrong association"), std::string::npos) << flown.output;
  // The default plan of the same map: some misses end on the wrong landmark, and the exit says so.
  const auto plain = run("plan " + map + " --threads 2 --out " + out + "/plain");
  ASSERT_EQ(plain.code, 0) << plain.output;
  EXPECT_NE(plain.output.find("2 of 4 legs are miss-robust"), std::string::npos) << plain.output;
  const auto weak = run("simulate " + map + " " + out +
                        "/plain/plan.json --dive 2000 --miss-rate 0.2 --out " + out + "/sim-plain");
  EXPECT_EQ(weak.code, 1) << weak.output;
  EXPECT_EQ(weak.output.find(" 0 in a wrong association"), std::string::npos) << weak.output;
  // A probability out of range is bad input.
  EXPECT_EQ(
      run("simulate " + map + " " + out + "/plain/plan.json --dive 10 --miss-rate 1.5 --out " + out + "/x")
          .code,
      2);
  std::filesystem::remove_all(out);
}

// The map the in-the-loop recovery scenario flies (tests/moos/run_dives: an imaging sonar, a
// 10 m relocation error): leg 2's goal is missed, and the plan's recovery turns onto the
// target, certified from the timeout region grown by a 5 m turn (the dive simulation moves the
// vehicle anywhere within it). Every dive whose leg 2 goal is missed, and nothing else, times
// out and recovers.
TEST(Recovery, TheRecoveryScenarioMapRecoversEveryMissOfLeg2AfterA5mTurn) {
  const std::string out = ::testing::TempDir() + "revisit-recovery-map-" + std::to_string(::getpid());
  const std::string map_file = REVISIT_SOURCE_DIR "/tests/data/moos/recovery.json";
  const auto planned =
      revisit::testing::run_revisit("plan " + map_file +
                                    " --threads 2 --miss-robust --recovery --recovery-turn-m 5 "
                                    "--relocation-error-m 10 --out " +
                                    out);
  ASSERT_EQ(planned.code, 0) << planned.output;
  const Map map = io::map::read_map(map_file);
  const io::plan::PlanFile plan = io::plan::read_plan(out + "/plan.json", map);
  ASSERT_GE(plan.legs.size(), 3u);
  const std::size_t k = 1;
  ASSERT_FALSE(plan.legs[k].recovery.empty()) << planned.output;
  EXPECT_EQ(plan.legs[k].resumes_at, io::plan::landmark_count(map) - 1) << "the recovery ends at the target";
  for (const io::plan::PlanLeg& leg : plan.legs) {
    EXPECT_EQ(leg.miss_robust, std::optional<bool>(true));
    if (leg.relocation) {
      EXPECT_GE(leg.relocation->clearance_m, plan.parameters.relocation_error_m) << leg.to;
    }
  }
  DiveOptions d;
  d.dives = 500;
  d.missed_leg = static_cast<int>(k);
  const DiveReport dives = simulate_dives(map, plan, d);
  EXPECT_EQ(dives.ended(DiveEnd::Recovered), d.dives);
  std::filesystem::remove_all(out);
}

}  // namespace
}  // namespace revisit::sim
