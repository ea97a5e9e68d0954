// Plans end to end: generated maps, the launch region, tours, the tightness of the certified
// sets and a hand-made line map, each planned and flown in the simulator.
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
#include "revisit/sim/dive.h"
#include "revisit/sim/simulate.h"
#include "revisit/sim/tightness.h"

#include "sim_maps.h"

namespace revisit::sim {
namespace {

TEST(Simulation, GeneratedMapsHaveNoFailingTrajectoryNorDive) {
  constexpr int kMaps = 36;
  int found[3] = {0, 0, 0};
  long trajectories = 0, failures = 0, dives_flown = 0, dives_failed = 0;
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
      o.current_mps = map.motion.current_mps;
      const auto started = std::chrono::steady_clock::now();
      const SimReport report = simulate(map, p.file, o);
      simulating_s += std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
      for (const LegReport& r : report.legs) {
        EXPECT_GE(r.trajectories, 2000);
        trajectories += r.trajectories;
        failures += r.failures;
      }
      failed += describe(map, p.file, report);
      // Whole dives (issue #25): relocating on each departure point, a certified plan fails none.
      DiveOptions d;
      d.dives = 300;
      d.seed = 11;
      d.current_mps = map.motion.current_mps;
      const DiveReport dives = simulate_dives(map, p.file, d);
      dives_flown += dives.dives;
      dives_failed += dives.failed;
      if (dives.first_failure)
        failed += map.name + " method " + std::to_string(method) + ": dive " +
                  std::to_string(dives.first_failure->index) + " fails on leg " +
                  std::to_string(dives.first_failure->failed_leg()) + ": " +
                  dives.first_failure->legs.back().detail + "\n";
    }
  }
  std::printf(
      "generated maps: %d; plans found: method 1 %d (%.0f %%), method 2 %d (%.0f %%); %ld trajectories, "
      "%ld failures; %ld dives, %ld failed; planning %.1f s, simulation %.1f s\n",
      kMaps, found[1], 100.0 * found[1] / kMaps, found[2], 100.0 * found[2] / kMaps, trajectories, failures,
      dives_flown, dives_failed, planning_s, simulating_s);
  EXPECT_EQ(failures, 0) << failed;
  EXPECT_EQ(dives_failed, 0) << failed;
  EXPECT_GT(dives_flown, 0);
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
    const motion::Scene scene(motion::Problem(map, {5, 0.01}));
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
    if (region.landmarks.empty()) continue;  // a field whose target no chain reaches: nothing to launch from
    ++maps;
    EXPECT_NE(none.reason.find("the nearest launch point is"), std::string::npos) << none.reason;
    ASSERT_TRUE(none.why && none.why->launch_point);
    EXPECT_TRUE(none.why->launch_searched);
    std::printf("%s method %d: launch region %.1f m2 in %d parts from %zu first landmarks\n",
                map.name.c_str(), method, region.area_m2, region.part_count, region.landmarks.size());
    double x0 = HUGE_VAL, y0 = HUGE_VAL, x1 = -HUGE_VAL, y1 = -HUGE_VAL;
    for (const PlainPolygon& poly : region.written)
      for (const Vec2& v : poly.outer)
        x0 = std::min(x0, v.x), y0 = std::min(y0, v.y), x1 = std::max(x1, v.x), y1 = std::max(y1, v.y);
    Rng rng(seed);
    int drawn = 0, tries = 0;
    // The first five are written vertices (the region's edge: of the union and of the first
    // landmarks' unions), the others random points.
    std::vector<Vec2> vertices;
    for (int i = 0; i < 5; ++i) {
      const PlainPolygonSet& written = i == 0 ? region.written
                                              : region
                                                    .landmarks[static_cast<std::size_t>(rng.integer(
                                                        0, static_cast<int>(region.landmarks.size()) - 1))]
                                                    .written;
      const std::vector<Vec2>& ring = written.front().outer;
      vertices.push_back(ring[static_cast<std::size_t>(rng.integer(0, static_cast<int>(ring.size()) - 1))]);
    }
    while (drawn < 20 && ++tries < 200000) {
      const Vec2 p = drawn < 5 ? vertices[static_cast<std::size_t>(drawn)]
                               : Vec2{rng.uniform(x0, x1), rng.uniform(y0, y1)};
      // The written vertices lie inside the exact region (written inward); a random point counts
      // when it is strictly inside the exact union.
      if (drawn >= 5 && geometry::locate(region.region, geometry::exact_point(p)) != Certainty::Inside)
        continue;
      ++drawn;
      Map from_there = map;
      from_there.start = {{p}, 0};
      {
        const motion::Scene s(motion::Problem(from_there, {5, 0.01}));
        const planning::Plan plan = planning::plan(s, options);
        ASSERT_EQ(plan.status, planning::PlanStatus::Found)
            << map.name << " from (" << p.x << ", " << p.y << "): " << plan.reason;
        SimOptions so;
        so.samples = 300;
        so.seed = 3;
        const io::plan::PlanFile file = plan_file(s, plan, method);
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
  const Map map = io::map::read_map(REVISIT_SOURCE_DIR "/maps/default-tour.json");
  ASSERT_EQ(map.targets.size(), 3u);
  const motion::Scene scene(motion::Problem(map, {2.5, 0.01}));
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
    const io::plan::PlanFile file = plan_file(scene, *p, 1);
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
  const Map map = io::map::read_map(REVISIT_SOURCE_DIR "/maps/default.json");
  const motion::Scene scene(motion::Problem(map, {2.5, 0.01}));
  planning::PlanOptions options;
  options.threads = 2;
  const planning::Plan plan = planning::plan(scene, options);
  ASSERT_EQ(plan.status, planning::PlanStatus::Found) << plan.reason;
  io::plan::PlanFile file = plan_file(scene, plan, 1);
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
  io::plan::PlanLeg& middle = file.legs[2];
  double x0 = 1e300, y0 = 1e300, x1 = -1e300, y1 = -1e300;
  for (const PlainPolygon& p : middle.departure)
    for (const Vec2& v : p.outer)
      x0 = std::min(x0, v.x), y0 = std::min(y0, v.y), x1 = std::max(x1, v.x), y1 = std::max(y1, v.y);
  middle.departure = {
      PlainPolygon{{{x0 - 3, y0 - 3}, {x1 + 3, y0 - 3}, {x1 + 3, y1 + 3}, {x0 - 3, y1 + 3}}, {}}};
  EXPECT_GT(departure_tightness(map, file, 2, TightnessOptions{}).certified_failing, 0);
  EXPECT_THROW(departure_tightness(map, file, 0, TightnessOptions{}), revisit::Error);  // from the start
}

// ---- real water (issue #27) ------------------------------------------------------------------

planning::Plan default_plan(double current_mps, io::plan::PlanFile& file) {
  Map map = io::map::read_map(REVISIT_SOURCE_DIR "/maps/default.json");
  map.motion.current_mps = current_mps;
  const motion::Scene scene(motion::Problem(map, {2.5, 0.01}));
  planning::PlanOptions options;
  options.threads = 2;
  const planning::Plan plan = planning::plan(scene, options);
  file = plan_file(scene, plan, 1);
  return plan;
}

TEST(RealWater, ADefaultPlanForACurrentFliesInItAndAStillWaterPlanDoesNot) {
  const Map map = io::map::read_map(REVISIT_SOURCE_DIR "/maps/default.json");
  io::plan::PlanFile wet, still;
  ASSERT_EQ(default_plan(0.2, wet).status, planning::PlanStatus::Found);
  ASSERT_EQ(default_plan(0, still).status, planning::PlanStatus::Found);
  EXPECT_EQ(wet.parameters.current_mps, 0.2);
  SimOptions o;
  o.samples = 4000;
  o.seed = 5;
  o.current_mps = 0.2;  // at the bound, the extreme drifts first, then directions over the circle
  const SimReport flown = simulate(map, wet, o);
  EXPECT_EQ(flown.failures(), 0) << describe(map, wet, flown);
  DiveOptions d;
  d.dives = 1000;
  d.current_mps = 0.2;
  const DiveReport dives = simulate_dives(map, wet, d);
  EXPECT_EQ(dives.failed, 0) << (dives.first_failure ? dives.first_failure->legs.back().detail : "");
  // The model matters: the still-water plan fails in that water, legs and whole dives.
  const SimReport naive = simulate(map, still, o);
  long trajectories = 0;
  for (const LegReport& r : naive.legs) trajectories += r.trajectories;
  EXPECT_GT(naive.failures(), 0);
  const DiveReport naive_dives = simulate_dives(map, still, d);
  std::printf("still-water plan in 0.2 m/s: %ld of %ld trajectories fail, %ld of %ld dives\n",
              naive.failures(), trajectories, naive_dives.failed, naive_dives.dives);
  // The durations are over the ground: the slowest ground speed is 0.9 - 0.2 m/s.
  for (const io::plan::PlanLeg& leg : wet.legs)
    EXPECT_NEAR(leg.duration_s[1], std::ceil(leg.distance_m[1] / 0.7 * 1e3) / 1e3, 1e-9);
}

TEST(RealWater, TightnessInACurrentStaysAboveEightTenths) {
  const Map map = io::map::read_map(REVISIT_SOURCE_DIR "/maps/default.json");
  io::plan::PlanFile wet;
  ASSERT_EQ(default_plan(0.2, wet).status, planning::PlanStatus::Found);
  TightnessOptions t;
  t.current_mps = 0.2;
  t.samples = 1500;
  t.headings = 11;
  double worst = 1e300;
  for (int leg = 0; leg < static_cast<int>(wet.legs.size()); ++leg) {
    if (wet.legs[leg].from < 0) continue;
    const Tightness r = departure_tightness(map, wet, leg, t);
    EXPECT_EQ(r.certified_failing, 0) << "leg " << leg;
    std::printf("leg %d in 0.2 m/s: certified %.2f m2, true %.2f +/- %.2f m2\n", leg, r.certified_m2,
                r.true_m2, r.true_se_m2);
    if (r.true_m2 > 0) worst = std::min(worst, r.certified_m2 / r.true_m2);
  }
  EXPECT_GE(worst, 0.8);
}

TEST(Tour, AnUnreachableTargetIsNamed) {
  Map map = io::map::read_map(REVISIT_SOURCE_DIR "/maps/default-tour.json");
  map.targets.push_back({"FAR", {{400, 400}}, 0});
  const motion::Scene scene(motion::Problem(map, {2.5, 0.01}));
  planning::PlanOptions options;
  options.threads = 2;
  const planning::Plan p = planning::plan(scene, options);
  EXPECT_EQ(p.status, planning::PlanStatus::NoPlan);
  EXPECT_NE(p.reason.find("the target FAR"), std::string::npos) << p.reason;
}

TEST(Tour, AnUnreachableTargetIsFoundUpFrontWhateverItsPlaceInTheList) {
  // Issue 33: with FAR last, the whole graph was evaluated (the last node's edge to itself
  // passed the out-of-reach certificate) and the answer was "cut off"; first, it was found
  // before the search. Now the same answer, with few evaluated edges, in every position, and
  // with --in-order too (which said "in another order the targets may still be linked").
  const Map base = io::map::read_map(REVISIT_SOURCE_DIR "/maps/default-tour.json");
  ASSERT_EQ(base.targets.size(), 3u);
  for (bool in_order : {false, true})
    for (std::size_t at = 0; at <= base.targets.size(); ++at) {
      Map map = base;
      map.targets.insert(map.targets.begin() + static_cast<std::ptrdiff_t>(at), {"FAR", {{400, 400}}, 0});
      const motion::Scene scene(motion::Problem(map, {2.5, 0.01}));
      planning::PlanOptions options;
      options.threads = 2;
      options.in_order = in_order;
      const planning::Plan p = planning::plan(scene, options);
      const std::string where = "FAR at " + std::to_string(at) + (in_order ? ", in order" : "");
      EXPECT_EQ(p.status, planning::PlanStatus::NoPlan) << where;
      ASSERT_TRUE(p.why.has_value()) << where;
      EXPECT_EQ(p.why->kind, planning::NoPlan::Kind::TargetOutOfReach) << where << ": " << p.reason;
      EXPECT_EQ(p.why->target, "FAR") << where;
      EXPECT_NE(p.reason.find("the target FAR is out of reach"), std::string::npos)
          << where << ": " << p.reason;
      EXPECT_EQ(p.reason.find("another order"), std::string::npos) << where << ": " << p.reason;
      // Counted, not timed: found out before the search.
      EXPECT_LT(p.evaluated_edges, 5) << where;
    }
}

class PlannedLine : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    map_ = new Map(line_map());
    for (int method : {1, 2}) plans_[method] = new io::plan::PlanFile(plan_map(*map_, method).file);
  }
  static void TearDownTestSuite() {
    delete map_;
    for (int method : {1, 2}) delete plans_[method];
  }
  static Map* map_;
  static io::plan::PlanFile* plans_[3];
};
Map* PlannedLine::map_ = nullptr;
io::plan::PlanFile* PlannedLine::plans_[3] = {nullptr, nullptr, nullptr};

TEST_F(PlannedLine, RealPlanPasses) {
  for (int method : {1, 2}) {
    const io::plan::PlanFile& p = *plans_[method];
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
    const io::plan::PlanFile& p = *plans_[method];
    ASSERT_TRUE(p.found);
    for (std::size_t li = 0; li < p.legs.size(); ++li) {
      if (p.legs[li].from < 0) continue;  // the start is a point of the map, not of the plan
      ++tested;
      for (Vec2 shift : {Vec2{3, 0}, Vec2{-3, 0}, Vec2{0, 3}, Vec2{0, -3}}) {
        io::plan::PlanFile moved = p;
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
    const io::plan::PlanFile& p = *plans_[method];
    ASSERT_TRUE(p.found);
    for (double sign : {-1.0, 1.0}) {
      io::plan::PlanFile all = p;
      for (io::plan::PlanLeg& leg : all.legs) leg.heading_deg += sign * 2 * map_->motion.heading_error_deg;
      SimOptions o;
      o.samples = 500;
      EXPECT_GT(simulate(*map_, all, o).failures(), 0) << "method " << method;
    }
    for (std::size_t li = 0; li < p.legs.size(); ++li)
      for (double sign : {-1.0, 1.0}) {
        if (p.legs[li].from < 0) continue;
        io::plan::PlanFile turned = p;
        turned.legs[li].heading_deg += sign * 2 * map_->motion.heading_error_deg;
        SimOptions o;
        o.samples = 500;
        const SimReport r = simulate(*map_, turned, o);
        EXPECT_GT(r.legs[li].failures, 0)
            << "method " << method << " leg " << li << " turned by " << sign * 10 << " deg";
      }
  }
}

}  // namespace
}  // namespace revisit::sim
