// planning: plans on the default map for both methods, certified no-plans, laziness and
// determinism across thread counts.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>
#include <sstream>

#include "disk_check.h"
#include "field_map.h"
#include "revisit/core/plain_geometry.h"
#include "revisit/core/units.h"
#include "revisit/geometry/clearance.h"
#include "revisit/geometry/polygon_ops.h"
#include "revisit/io/map/map_reader.h"
#include "revisit/motion/bounds.h"
#include "revisit/motion/leg.h"
#include "revisit/planning/planner.h"

namespace revisit::planning {
namespace {

using motion::DepartureMethod;

const std::string kSource = REVISIT_SOURCE_DIR;

Map default_map() { return io::map::read_map(kSource + "/maps/default.json"); }

Plan plan_with(const Map& m, DepartureMethod method, int threads = 2, bool full = false, int k = 8) {
  motion::Scene scene(motion::Problem(m, {2.5, 0.01}));
  PlanOptions o;
  o.method = method;
  o.threads = threads;
  o.full_graph = full;
  o.k = k;
  o.explain_with_launch = false;  // the Launch test (test_sim) covers the no-plan's launch region
  return plan(scene, o);
}

/// The properties every found plan must have.
void expect_sound_plan(const Map& m, const Plan& p, DepartureMethod method) {
  ASSERT_EQ(p.status, PlanStatus::Found) << p.reason;
  ASSERT_FALSE(p.legs.empty());
  motion::Scene scene(motion::Problem(m, {2.5, 0.01}));
  EXPECT_EQ(p.legs.front().from, -1);
  EXPECT_EQ(p.legs.back().to, scene.target_index());
  for (std::size_t i = 0; i + 1 < p.legs.size(); ++i) EXPECT_EQ(p.legs[i].to, p.legs[i + 1].from);
  // The first leg: the start lies in BACKF of its goal at its heading.
  const Leg& first = p.legs.front();
  EXPECT_TRUE(
      motion::leg_link(scene, {std::nullopt, first.to, first.cell, method, 0, std::nullopt}).start_inside);
  for (const Leg& leg : p.legs) {
    EXPECT_LE(leg.distance_m[0], leg.distance_m[1]);
    EXPECT_LE(leg.duration_s[0], leg.duration_s[1]);
    if (leg.from < 0) continue;
    EXPECT_FALSE(leg.departure->is_empty());
    EXPECT_GT(leg.departure_area_m2, 0);
    if (method == DepartureMethod::SeeWhileLeaving) {
      // It lies in the departure landmark's inner registration slices over the whole cone.
      for (long j : scene.grid().cone_cells(leg.cell))
        EXPECT_TRUE(geometry::is_subset(leg.departure, scene.sets().slice(leg.from, j).inner));
    } else {
      EXPECT_TRUE(geometry::is_subset(leg.departure, scene.sets().projection(leg.from).inner));
    }
    // And it is a certified link: recomputing it gives the same set.
    const auto again = motion::leg_link(scene, {leg.from, leg.to, leg.cell, method, 0, std::nullopt});
    EXPECT_TRUE(geometry::symmetric_difference(again.departure, leg.departure).is_empty());
  }
}

TEST(Planner, DefaultMapBothMethodsFindSoundPlansAndMethod2CostsNoMore) {
  const Map m = default_map();
  const Plan one = plan_with(m, DepartureMethod::SeeWhileLeaving);
  expect_sound_plan(m, one, DepartureMethod::SeeWhileLeaving);
  const Plan two = plan_with(m, DepartureMethod::TurnOnTheSpot);
  expect_sound_plan(m, two, DepartureMethod::TurnOnTheSpot);
  EXPECT_LE(two.cost_m, one.cost_m + 1e-9);
  EXPECT_LT(one.evaluated_edges, one.candidate_edges);
  std::printf(
      "default map: method 1 cost %.1f m (%zu legs, %d/%d edges), method 2 cost %.1f m (%zu legs, %d/%d "
      "edges)\n",
      one.cost_m, one.legs.size(), one.evaluated_edges, one.candidate_edges, two.cost_m, two.legs.size(),
      two.evaluated_edges, two.candidate_edges);
}

/// The heading of the largest link by brute force: every cell, exact areas, ties to the
/// cell whose link_area_bound is larger (then the lower cell), as evaluate_edge orders them.
std::pair<long, FT> largest_by_brute_force(const motion::Scene& scene, int from, int to) {
  long best_cell = -1;
  FT best_area = 0;
  double best_bound = 0;
  for (long k = 0; k < scene.grid().count(); ++k) {
    const motion::LegQuery q{from, to, k, DepartureMethod::SeeWhileLeaving, 0, std::nullopt};
    const InnerSet d = motion::leg_link(scene, q).departure;
    if (d->is_empty()) continue;
    const FT area = geometry::area(d);
    const double bound = motion::link_area_bound(scene, q);
    if (best_cell < 0 || area > best_area || (area == best_area && bound > best_bound)) {
      best_cell = k;
      best_area = area;
      best_bound = bound;
    }
  }
  return {best_cell, best_area};
}

TEST(Planner, TheLargestLinkIsTheExhaustiveMaximum) {
  // The paper's sonar (the default map) and a wide one (130°, 25 m) on the same landmarks,
  // whose departure sets the forbidden areas cut the most: branch and bound must agree with
  // evaluating every heading.
  Map wide = default_map();
  wide.sensor.half_aperture_deg = 65;
  wide.sensor.range_max_m = 25;
  int compared = 0;
  for (const Map& m : {default_map(), wide}) {
    motion::Scene scene(motion::Problem(m, {2.5, 0.01}));
    for (int from = 0; from < 2; ++from)
      for (int to = 0; to < std::min(6, scene.landmark_count()); ++to) {
        if (to == from) continue;
        PlanOptions o;
        const EdgeResult e = evaluate_edge(scene, from, to, o, HeadingChoice::Largest);
        const auto [cell, area] = largest_by_brute_force(scene, from, to);
        ASSERT_EQ(e.valid, cell >= 0) << from << " -> " << to;
        if (!e.valid) continue;
        EXPECT_EQ(e.cell, cell) << from << " -> " << to;
        EXPECT_EQ(geometry::area(e.departure), area) << from << " -> " << to;
        // Started from the first heading that works (as the plan's legs are, from the
        // search's result): the same maximum.
        const EdgeResult first = evaluate_edge(scene, from, to, o, HeadingChoice::FirstThatWorks);
        const EdgeResult started = evaluate_edge(scene, from, to, o, HeadingChoice::Largest, &first);
        EXPECT_EQ(started.cell, cell) << from << " -> " << to;
        EXPECT_EQ(geometry::area(started.departure), area) << from << " -> " << to;
        ++compared;
      }
  }
  EXPECT_GE(compared, 4);  // enough valid edges to mean something
}

/// The clearances of every working heading by brute force, with a relocation error r: the
/// departure set Dep ∩ (BACKF ⊖ r) must be non-empty, and the disk is sought in Dep ∩ BACKF.
std::vector<std::pair<long, double>> clearances_by_brute_force(const motion::Scene& scene, int from, int to,
                                                               double r) {
  std::vector<std::pair<long, double>> out;
  for (long k = 0; k < scene.grid().count(); ++k) {
    const motion::LegQuery q{from, to, k, DepartureMethod::SeeWhileLeaving, r, std::nullopt};
    if (motion::leg_link(scene, q).departure->is_empty()) continue;
    motion::LegQuery link = q;
    link.relocation_error_m = 0;
    out.push_back({k, geometry::largest_inscribed_disk(motion::leg_link(scene, link).departure)->radius_m});
  }
  return out;
}

TEST(Planner, ALegWhoseLargestLinkIsTooNarrowForTheRelocationTakesOneThatIsWideEnough) {
  // The default map's edges from L1 and L2 with a relocation error of 0.5 m: where the
  // largest link's departure point has less clearance than that, the edge takes a heading
  // that has it when one exists, and otherwise the widest of all (brute force).
  const Map m = default_map();
  motion::Scene scene(motion::Problem(m, {2.5, 0.01}));
  PlanOptions o;
  o.relocation_error_m = 0.5;
  int compared = 0;
  for (int from = 0; from < 2; ++from)
    for (int to = 0; to < std::min(8, scene.landmark_count()); ++to) {
      if (to == from) continue;
      const EdgeResult e = evaluate_edge(scene, from, to, o, HeadingChoice::Largest);
      const auto all = clearances_by_brute_force(scene, from, to, o.relocation_error_m);
      ASSERT_EQ(e.valid, !all.empty()) << from << " -> " << to;
      if (!e.valid) continue;
      double widest = 0;
      for (const auto& [k, r] : all) widest = std::max(widest, r);
      const auto mine =
          std::find_if(all.begin(), all.end(), [&](const auto& c) { return c.first == e.cell; });
      ASSERT_NE(mine, all.end()) << from << " -> " << to;
      EXPECT_EQ(e.clearance_m, mine->second) << from << " -> " << to;
      if (widest >= o.relocation_error_m)
        EXPECT_GE(e.clearance_m, o.relocation_error_m) << from << " -> " << to;
      else
        EXPECT_EQ(e.clearance_m, widest) << from << " -> " << to;
      ++compared;
    }
  EXPECT_GE(compared, 4);
}

TEST(Planner, TargetFarFromEveryLandmarkIsACertifiedNoPlanQuickly) {
  Map m = default_map();
  m.target().shape = {{400, -300}};
  const Plan p = plan_with(m, DepartureMethod::TurnOnTheSpot);
  EXPECT_EQ(p.status, PlanStatus::NoPlan);
  ASSERT_TRUE(p.why.has_value());
  EXPECT_EQ(p.why->kind, NoPlan::Kind::TargetOutOfReach) << p.reason;
  EXPECT_EQ(p.why->target, m.target().id);
  EXPECT_EQ(p.reason, describe(*p.why));
  EXPECT_NE(p.reason.find("the target " + m.target().id + " is out of reach"), std::string::npos) << p.reason;
  // Quickly: found out before the search, not by a timed assertion (bench/ measures time).
  EXPECT_LT(p.evaluated_edges, 5) << "a hopeless target must be found out before the search";
}

TEST(Planner, StartReachingNoLandmarkIsACertifiedNoPlan) {
  Map m = default_map();
  m.start.shape = {{-300, 400}};
  const Plan p = plan_with(m, DepartureMethod::SeeWhileLeaving);
  EXPECT_EQ(p.status, PlanStatus::NoPlan);
  ASSERT_TRUE(p.why.has_value());
  EXPECT_EQ(p.why->kind, NoPlan::Kind::StartReachesNoLandmark) << p.reason;
  EXPECT_GT(p.why->count, 0) << "the start had candidates";
  EXPECT_NE(p.reason.find("start reaches no landmark"), std::string::npos) << p.reason;
}

TEST(Planner, TargetBehindAWallOfIndistinguishableLandmarksHasNoPlan) {
  // The target sits in the middle of a tight ring of point landmarks: whatever the heading,
  // a ring landmark is met before the target (or together with it).
  Map m;
  m.name = "walled";
  m.sensor = {2, 15, 20};
  m.motion = {5, 1, 0.1, std::nullopt};
  for (int i = 0; i < 16; ++i) {
    const double a = 2 * M_PI * i / 16;
    m.landmarks.push_back({"W" + std::to_string(i), {{6 * std::cos(a), 6 * std::sin(a)}}, 0});
  }
  m.landmarks.push_back({"A", {{0, 30}}, 0});
  m.target() = {"T", {{0, 0}}, 0};
  m.start = {{{0, 40}}, 0};
  const Plan p = plan_with(m, DepartureMethod::TurnOnTheSpot, 2, false, 4);
  EXPECT_EQ(p.status, PlanStatus::NoPlan) << "cost " << p.cost_m;
  ASSERT_TRUE(p.why.has_value());
  EXPECT_EQ(p.reason, describe(*p.why));
  EXPECT_FALSE(p.reason.empty());
}

/// Cost of the cheapest chain from the start (node 0; landmark i is node i + 1) to every node,
/// over the valid edges of a full graph, each weighing its centroid distance (Dijkstra).
std::vector<double> cheapest_from_start(const std::vector<Vec2>& points,
                                        const std::vector<EdgeResult>& edges) {
  std::vector<double> g(points.size(), std::numeric_limits<double>::infinity());
  std::vector<bool> done(points.size(), false);
  g[0] = 0;
  for (std::size_t round = 0; round < points.size(); ++round) {
    std::size_t u = points.size();
    for (std::size_t v = 0; v < points.size(); ++v)
      if (!done[v] && std::isfinite(g[v]) && (u == points.size() || g[v] < g[u])) u = v;
    if (u == points.size()) break;
    done[u] = true;
    for (const EdgeResult& e : edges)
      if (e.valid && static_cast<std::size_t>(e.from + 1) == u) {
        const Vec2 a = points[u], b = points[e.to + 1];
        g[e.to + 1] = std::min(g[e.to + 1], g[u] + std::hypot(a.x - b.x, a.y - b.y));
      }
  }
  return g;
}

/// Per node (the start 0, landmark i at i + 1): whether a chain of valid edges of a full graph
/// leads from it to the target (the last node).
std::vector<bool> reaches_target(std::size_t nodes, const std::vector<EdgeResult>& edges) {
  std::vector<bool> reaches(nodes, false);
  reaches.back() = true;
  for (bool grew = true; grew;) {
    grew = false;
    for (const EdgeResult& e : edges)
      if (e.valid && reaches[e.to + 1] && !reaches[e.from + 1]) reaches[e.from + 1] = grew = true;
  }
  return reaches;
}

TEST(Planner, AnImagingSonarsEdgesAreTheSameOnOneAndTwoThreads) {
  // With a 130° / 100 m sonar an edge that fails takes a tenth of a second or more, so the
  // search shares its headings out between the two workers' Scenes (and their shared
  // prototypes): every evaluated edge must come out as on one thread.
  const Map m = io::map::read_map(kSource + "/maps/keywest-imaging.json");
  const Plan a = plan_with(m, DepartureMethod::SeeWhileLeaving, 1);
  const Plan b = plan_with(m, DepartureMethod::SeeWhileLeaving, 2);
  ASSERT_EQ(a.status, PlanStatus::Found) << a.reason;
  ASSERT_EQ(b.status, PlanStatus::Found) << b.reason;
  EXPECT_EQ(a.cost_m, b.cost_m);
  ASSERT_EQ(a.edges.size(), b.edges.size());
  for (std::size_t i = 0; i < a.edges.size(); ++i) {
    EXPECT_EQ(a.edges[i].from, b.edges[i].from);
    EXPECT_EQ(a.edges[i].to, b.edges[i].to);
    EXPECT_EQ(a.edges[i].valid, b.edges[i].valid);
    EXPECT_EQ(a.edges[i].cell, b.edges[i].cell) << a.edges[i].from << " -> " << a.edges[i].to;
    EXPECT_TRUE(geometry::symmetric_difference(a.edges[i].departure, b.edges[i].departure).is_empty());
  }
  ASSERT_EQ(a.legs.size(), b.legs.size());
  for (std::size_t i = 0; i < a.legs.size(); ++i) {
    EXPECT_EQ(a.legs[i].cell, b.legs[i].cell);
    EXPECT_TRUE(geometry::symmetric_difference(a.legs[i].departure, b.legs[i].departure).is_empty());
  }
}

TEST(Launch, TheRegionIsTheSameOnOneAndThreeThreads) {
  // The launch runs as one queue of jobs (the backward search queues each landmark's part
  // jobs as it settles it, the last part job its union, which joins the region's union tree)
  // whose order on the workers depends on the timing: every landmark, part and written ring
  // must come out as on one thread, and in the order of the landmarks' indices, then of the
  // headings.
  const Map m = io::map::read_map(kSource + "/maps/keywest.json");
  auto launch = [&](int threads) {
    const motion::Scene scene(motion::Problem(m, motion::Resolution{}));
    PlanOptions o;
    o.threads = threads;
    return launch_region(scene, o, LaunchParts::Every);
  };
  const LaunchRegion a = launch(1), b = launch(3);
  ASSERT_FALSE(a.landmarks.empty());
  EXPECT_EQ(a.area_m2, b.area_m2);
  EXPECT_EQ(a.part_count, b.part_count);
  EXPECT_EQ(a.reachable_landmarks, b.reachable_landmarks);
  EXPECT_EQ(a.evaluated_edges, b.evaluated_edges);
  auto same_doubles = [](const PlainPolygonSet& x, const PlainPolygonSet& y) {
    if (x.size() != y.size()) return false;
    for (std::size_t i = 0; i < x.size(); ++i) {
      if (x[i].outer.size() != y[i].outer.size() || x[i].holes.size() != y[i].holes.size()) return false;
      for (std::size_t j = 0; j < x[i].outer.size(); ++j)
        if (x[i].outer[j].x != y[i].outer[j].x || x[i].outer[j].y != y[i].outer[j].y) return false;
    }
    return true;
  };
  EXPECT_TRUE(same_doubles(a.written, b.written));
  // The region is the union of every landmark's, written a micrometre inside it.
  std::vector<const PolygonSet*> unions;
  for (const LaunchLandmark& l : b.landmarks) unions.push_back(&l.region.get());
  const PolygonSet every = geometry::join_all(unions);
  EXPECT_TRUE(geometry::is_subset(b.region.get(), every));
  EXPECT_NEAR(b.area_m2, geometry::area_approx(every), 1e-3);
  ASSERT_EQ(a.landmarks.size(), b.landmarks.size());
  for (std::size_t i = 0; i < a.landmarks.size(); ++i) {
    if (i > 0) EXPECT_LT(a.landmarks[i - 1].landmark, a.landmarks[i].landmark);
    EXPECT_EQ(a.landmarks[i].landmark, b.landmarks[i].landmark);
    EXPECT_EQ(a.landmarks[i].cost_m, b.landmarks[i].cost_m);
    EXPECT_EQ(a.landmarks[i].cells, b.landmarks[i].cells);
    EXPECT_TRUE(same_doubles(a.landmarks[i].written, b.landmarks[i].written)) << a.landmarks[i].landmark;
  }
  ASSERT_EQ(a.parts.size(), b.parts.size());
  EXPECT_EQ(static_cast<int>(a.parts.size()), a.part_count);
  for (std::size_t i = 0; i < a.parts.size(); ++i) {
    if (i > 0)
      EXPECT_LT(std::pair(a.parts[i - 1].landmark, a.parts[i - 1].cell),
                std::pair(a.parts[i].landmark, a.parts[i].cell));
    EXPECT_EQ(a.parts[i].landmark, b.parts[i].landmark);
    EXPECT_EQ(a.parts[i].cell, b.parts[i].cell);
    EXPECT_TRUE(same_doubles(a.parts[i].written, b.parts[i].written))
        << a.parts[i].landmark << " " << a.parts[i].cell;
  }
}

TEST(Planner, LazySearchEvaluatesOnlyEdgesOneOfItsSidesNeedsForTheSameCost) {
  // 200 point landmarks at the paper's density; one Scene, so the full graph reuses the
  // slices the lazy search computed (the edges themselves are evaluated again).
  const Map m = testing::field_map(200, 7);
  motion::Scene scene(motion::Problem(m, {2.5, 0.01}));
  PlanOptions o;
  o.threads = 2;
  const Plan lazy = plan(scene, o);
  o.full_graph = true;
  const Plan full = plan(scene, o);
  ASSERT_EQ(lazy.status, PlanStatus::Found) << lazy.reason;
  ASSERT_EQ(full.status, PlanStatus::Found) << full.reason;
  EXPECT_EQ(full.evaluated_edges, full.candidate_edges);
  EXPECT_EQ(lazy.candidate_edges, full.candidate_edges);
  EXPECT_LT(3 * lazy.evaluated_edges, full.evaluated_edges);
  EXPECT_NEAR(lazy.cost_m, full.cost_m, 1e-9 * full.cost_m);
  // A* evaluates an edge only when it reaches it: g(u) + |uv| + |vt| (the cheapest chain to
  // its source, the edge, the straight line on to the target) is at most the plan's cost.
  // Nothing A* evaluates could be left out without the risk of a dearer plan. The backward
  // search (issue #32) adds at most one evaluation per A* evaluation, each of an edge into a
  // node with a chain to the target, until it meets A*.
  std::vector<Vec2> points{centroid(m.start.shape)};
  for (int i = 0; i < scene.landmark_count(); ++i) points.push_back(centroid(scene.landmark(i).shape));
  const std::vector<double> g = cheapest_from_start(points, full.edges);
  const std::vector<bool> to_target = reaches_target(points.size(), full.edges);
  const Vec2 t = points.back();
  EXPECT_NEAR(g.back(), full.cost_m, 1e-9 * full.cost_m);
  int within_bound = 0, backward_only = 0;
  for (const EdgeResult& e : lazy.edges) {
    const Vec2 u = points[e.from + 1], v = points[e.to + 1];
    const double f = g[e.from + 1] + std::hypot(u.x - v.x, u.y - v.y) + std::hypot(v.x - t.x, v.y - t.y);
    if (f <= full.cost_m * (1 + 1e-9)) {
      ++within_bound;
      continue;
    }
    ++backward_only;
    EXPECT_TRUE(to_target[e.to + 1]) << e.from << " -> " << e.to << " was evaluated";
  }
  EXPECT_LE(backward_only, within_bound);
  // Every edge the lazy search evaluated has the same verdict in the full graph.
  for (const EdgeResult& e : lazy.edges) {
    const auto same = std::find_if(full.edges.begin(), full.edges.end(),
                                   [&](const EdgeResult& f) { return f.from == e.from && f.to == e.to; });
    ASSERT_NE(same, full.edges.end());
    EXPECT_EQ(same->valid, e.valid) << e.from << " -> " << e.to;
  }
  std::printf(
      "200 landmarks: lazy %d (%d outside A*'s bound), full graph %d of %d edges evaluated; cost %.1f m over "
      "%zu "
      "legs\n",
      lazy.evaluated_edges, backward_only, full.evaluated_edges, full.candidate_edges, lazy.cost_m,
      lazy.legs.size());
}

/// A map file for the revisit executable: the generated field, positions to the last bit.
std::string map_json(const Map& m) {
  nlohmann::json j;
  j["name"] = m.name;
  j["sensor"] = {{"range_min_m", m.sensor.range_min_m},
                 {"range_max_m", m.sensor.range_max_m},
                 {"half_aperture_deg", m.sensor.half_aperture_deg}};
  j["motion"] = {{"heading_error_deg", m.motion.heading_error_deg},
                 {"speed_mps", m.motion.speed_mps},
                 {"speed_error", m.motion.speed_error}};
  auto point = [](const Landmark& l) {
    nlohmann::json p = {{"id", l.id}, {"point", {l.shape[0].x, l.shape[0].y}}};
    if (l.position_error_m > 0) p["position_error_m"] = l.position_error_m;
    return p;
  };
  for (const Landmark& l : m.landmarks) j["landmarks"].push_back(point(l));
  j["target"] = point(m.target());
  j["start"] = {{"point", {m.start.shape[0].x, m.start.shape[0].y}}};
  return j.dump();
}

/// Runs the revisit executable in a child process: exit code and the child's peak resident
/// memory in MiB as it reports it ("peak memory N MiB": VmHWM of its own image). Not the
/// child's rusage from wait4: a forked child starts with this (large) process's resident
/// pages, and the kernel carries that high-water mark across exec into ru_maxrss (a
/// 300 MiB plan read as 536 MiB after the 200-landmark test above had run in this process).
std::pair<int, double> run_child(const std::vector<std::string>& args) {
  std::string command = REVISIT_BINARY;
  for (const std::string& a : args) command += " " + a;
  FILE* pipe = popen((command + " 2>/dev/null").c_str(), "r");
  if (!pipe) return {-1, 0};
  double peak = -1;
  char line[512];
  while (std::fgets(line, sizeof line, pipe)) std::sscanf(line, "peak memory %lf MiB", &peak);
  const int status = pclose(pipe);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, peak};
}

/// plan.json without its parameters block (which echoes --memory-mb).
std::string plan_without_parameters(const std::filesystem::path& file) {
  std::ifstream in(file);
  std::stringstream text;
  text << in.rdbuf();
  nlohmann::json j = nlohmann::json::parse(text.str());
  j.erase("parameters");
  return j.dump(2);
}

TEST(Planner, MemoryBudgetHoldsThePeakAndGivesTheSamePlan) {
  // 300 landmarks at the paper's density: about 290 MB without a budget (README), so 200 MB
  // makes the caches evict (and recompute) while the search runs.
  const int budget_mb = 200;
  const std::filesystem::path dir =
      std::filesystem::temp_directory_path() / ("revisit-budget-" + std::to_string(getpid()));
  std::filesystem::create_directories(dir);
  const std::string map = (dir / "field300.json").string();
  std::ofstream(map) << map_json(testing::field_map(300, 42));
  const auto [free_code, free_mb] =
      run_child({"plan", map, "--threads", "2", "--out", (dir / "free").string()});
  const auto [held_code, held_mb] = run_child({"plan", map, "--threads", "2", "--memory-mb",
                                               std::to_string(budget_mb), "--out", (dir / "held").string()});
  ASSERT_EQ(free_code, 0);
  ASSERT_EQ(held_code, 0);
  std::printf("300 landmarks: peak %.0f MB without a budget, %.0f MB with --memory-mb %d\n", free_mb, held_mb,
              budget_mb);
  EXPECT_GT(free_mb, budget_mb) << "the budget must have something to do, or this test proves nothing";
  EXPECT_GT(held_mb, 0) << "revisit plan reports its peak memory";
  EXPECT_LT(held_mb, budget_mb);
  EXPECT_EQ(plan_without_parameters(dir / "free" / "plan.json"),
            plan_without_parameters(dir / "held" / "plan.json"));
  std::filesystem::remove_all(dir);
}

// ---- departure points (issue #25) ------------------------------------------------------------

TEST(Planner, EveryDeparturePointsClearanceDiskLiesInsideTheExactDepartureSet) {
  // Both sonars: the paper's (default map, both methods) and a 130° / 100 m imaging sonar.
  struct Case {
    std::string map;
    DepartureMethod method;
  };
  const std::vector<Case> cases{{"default.json", DepartureMethod::SeeWhileLeaving},
                                {"default.json", DepartureMethod::TurnOnTheSpot},
                                {"keywest-imaging.json", DepartureMethod::SeeWhileLeaving}};
  for (const Case& c : cases) {
    const Map m = io::map::read_map(kSource + "/maps/" + c.map);
    const Plan p = plan_with(m, c.method);
    ASSERT_EQ(p.status, PlanStatus::Found) << c.map << ": " << p.reason;
    ASSERT_GE(p.legs.size(), 2u) << c.map;
    for (const Leg& leg : p.legs) {
      if (leg.from < 0) continue;
      const std::string name = c.map + " leg " + std::to_string(leg.from) + " -> " + std::to_string(leg.to);
      EXPECT_GT(leg.clearance_m, 0) << name;
      EXPECT_TRUE(testing::disk_inside_exactly(leg.departure, leg.departure_point, leg.clearance_m)) << name;
      // It fails when the point is moved by the clearance towards the set's boundary.
      const Vec2 moved = testing::moved_towards_boundary(geometry::to_plain(leg.departure),
                                                         leg.departure_point, leg.clearance_m);
      EXPECT_FALSE(testing::disk_inside_exactly(leg.departure, moved, leg.clearance_m)) << name;
      // A disk inside the set is no larger than the set.
      EXPECT_LE(kPi * leg.clearance_m * leg.clearance_m, leg.departure_area_m2 * (1 + 1e-9)) << name;
    }
  }
}

TEST(Planner, WithARelocationErrorTheDeparturePointIsInTheErodedSetAndTheDiskInTheLink) {
  // D = Dep ∩ (BACKF ⊖ r) is written; the disk is sought in Dep ∩ BACKF (BACKF eroded once).
  // A clearance of at least r puts the centre in D.
  const Map m = default_map();
  motion::Scene scene(motion::Problem(m, {2.5, 0.01}));
  PlanOptions o;
  o.relocation_error_m = 0.2;
  o.explain_with_launch = false;
  const Plan p = plan(scene, o);
  ASSERT_EQ(p.status, PlanStatus::Found) << p.reason;
  int relocatable = 0;
  for (const Leg& leg : p.legs) {
    if (leg.from < 0) continue;
    motion::LegQuery q;
    q.from = leg.from;
    q.to = leg.to;
    q.cell = leg.cell;
    const InnerSet link = motion::leg_link(scene, q).departure;
    EXPECT_TRUE(testing::disk_inside_exactly(link, leg.departure_point, leg.clearance_m));
    if (leg.clearance_m >= o.relocation_error_m) {
      ++relocatable;
      EXPECT_EQ(geometry::locate(leg.departure, geometry::exact_point(leg.departure_point)),
                Certainty::Inside);
    }
  }
  EXPECT_GT(relocatable, 0);
}

}  // namespace
}  // namespace revisit::planning
