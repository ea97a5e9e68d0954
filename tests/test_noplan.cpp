// The certified no-plan of issue #32: a backward search from the target runs alongside A*,
// so whichever side is the smaller runs out first and certifies that no chain exists. The
// reason says which side it was; the plans found are A*'s alone (tests/data/pins pins them).
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <map>
#include <string>
#include <vector>

#include "field_map.h"
#include "revisit/io/map/map_reader.h"
#include "revisit/planning/planner.h"

namespace revisit::planning {
namespace {

const std::string kSource = REVISIT_SOURCE_DIR;

Plan plan_with(const Map& m, int threads, bool full_graph = false) {
  motion::Scene scene(motion::Problem(m, {2.5, 0.01}));
  PlanOptions o;
  o.threads = threads;
  o.full_graph = full_graph;
  o.explain_with_launch = false;
  return plan(scene, o);
}

/// A 40-landmark field at the paper's density whose target is walled in by 16 landmarks
/// 6 m around it (the paper's 2–15 m sonar): no certified link reaches the target, while the
/// start reaches most of the field.
Map walled_field() { return testing::walled_target(testing::field_map(40, 3), 16, 6); }

/// A smaller one, quicker to plan: 20 landmarks, the target walled in by 6 landmarks 0.7 m
/// around it.
Map small_walled_field() { return testing::walled_target(testing::field_map(20, 3), 6, 0.7); }

/// The edges a forward search alone evaluates before it can certify a no-plan: every
/// candidate edge out of every node reachable from the start (the full graph's valid edges
/// tell which those are; node −1 is the start).
int forward_exhaustion(const Plan& full) {
  std::map<int, std::vector<const EdgeResult*>> out;
  for (const EdgeResult& e : full.edges) out[e.from].push_back(&e);
  std::map<int, bool> reached{{-1, true}};
  std::vector<int> todo{-1};
  int edges = 0;
  while (!todo.empty()) {
    const int u = todo.back();
    todo.pop_back();
    for (const EdgeResult* e : out[u]) {
      ++edges;
      if (e->valid && !reached[e->to]) reached[e->to] = true, todo.push_back(e->to);
    }
  }
  return edges;
}

TEST(NoPlanCertificate, TheTargetsSideRunsOutFirstWithFarFewerEdgesThanTheForwardSearchNeeds) {
  const Map m = walled_field();
  const Plan lazy = plan_with(m, 2);
  ASSERT_EQ(lazy.status, PlanStatus::NoPlan);
  ASSERT_TRUE(lazy.why.has_value());
  EXPECT_EQ(lazy.why->kind, NoPlan::Kind::NoChainToTarget) << lazy.reason;
  EXPECT_EQ(lazy.why->side, NoPlan::Side::Target) << lazy.reason;
  EXPECT_EQ(lazy.why->count, 0) << "no landmark links to the walled-in target";
  EXPECT_EQ(lazy.reason, describe(*lazy.why));
  EXPECT_NE(lazy.reason.find("the target's side ran out first"), std::string::npos) << lazy.reason;

  // The full graph confirms the certificate (no chain to the target) and says what a forward
  // search alone would have had to evaluate.
  const Plan full = plan_with(m, 2, true);
  ASSERT_EQ(full.status, PlanStatus::NoPlan);
  EXPECT_EQ(full.evaluated_edges, full.candidate_edges);
  for (const EdgeResult& e : full.edges) {
    if (e.to == static_cast<int>(m.landmarks.size())) {  // the target: Scene::target_index()
      EXPECT_FALSE(e.valid) << e.from << " -> the target";
    }
  }
  const int forward = forward_exhaustion(full);
  std::printf("walled field: %d edges evaluated (forward exhaustion: %d of %d)\n", lazy.evaluated_edges,
              forward, full.candidate_edges);
  EXPECT_LT(3 * lazy.evaluated_edges, forward);
  // Every edge the certificate rests on has the same verdict in the full graph.
  for (const EdgeResult& e : lazy.edges) {
    for (const EdgeResult& f : full.edges) {
      if (f.from == e.from && f.to == e.to) {
        EXPECT_EQ(f.valid, e.valid) << e.from << " -> " << e.to;
      }
    }
  }
}

TEST(NoPlanCertificate, TheReasonSaysTheTargetsSideRanOutAndNamesTheLandmarkNearestTheTarget) {
  const Map m = small_walled_field();
  const Plan p = plan_with(m, 2);
  ASSERT_EQ(p.status, PlanStatus::NoPlan);
  ASSERT_TRUE(p.why.has_value());
  EXPECT_EQ(p.why->kind, NoPlan::Kind::NoChainToTarget) << p.reason;
  EXPECT_EQ(p.why->side, NoPlan::Side::Target) << p.reason;
  EXPECT_EQ(p.why->count, 0);
  EXPECT_EQ(p.why->nearest.substr(0, 1), "W") << "a wall landmark, 0.7 m from the target";
  EXPECT_NEAR(p.why->nearest_m, 0.7, 1e-9);
  EXPECT_EQ(p.reason, describe(*p.why));
  EXPECT_NE(
      p.reason.find("the target's side ran out first: no landmark (nor the start) has a certified link"),
      std::string::npos)
      << p.reason;
}

TEST(NoPlanCertificate, TheTargetsSideCountsTheLandmarksWithAChainToTheTarget) {
  // The default field, with the target moved 155 m south of it onto an island of two
  // landmarks that link to it: nothing in the field links to the island, and the backward
  // side has settled the island long before A* has been through the field.
  Map m = io::map::read_map(kSource + "/maps/default.json");
  m.target().shape = {{30, -150}};
  m.landmarks.push_back({"I1", {{30, -140}}, 0});
  m.landmarks.push_back({"I2", {{40, -135}}, 0});
  const Plan p = plan_with(m, 2);
  ASSERT_EQ(p.status, PlanStatus::NoPlan);
  ASSERT_TRUE(p.why.has_value());
  EXPECT_EQ(p.why->kind, NoPlan::Kind::NoChainToTarget) << p.reason;
  EXPECT_EQ(p.why->side, NoPlan::Side::Target) << p.reason;
  EXPECT_EQ(p.why->count, 2) << p.reason;
  EXPECT_EQ(p.why->nearest, "I2") << "of the two, the one nearest the start";
  EXPECT_NE(
      p.reason.find("the target's side ran out first: 2 landmarks have a chain to the target, the start "
                    "reaches none of them (the nearest to the start, I2, is 253 m from it)"),
      std::string::npos)
      << p.reason;
  // A* alone would have evaluated the out-edges of all 21 field landmarks and the start.
  EXPECT_LT(p.evaluated_edges, p.candidate_edges / 3);
}

TEST(NoPlanCertificate, TheStartsSideRunsOutFirstWhenTheStartsIslandIsSmall) {
  // The default field, with the start far away next to one landmark A of its own: the start
  // reaches A, and A reaches nothing, long before the target's side (every node has a
  // candidate edge into the target) is exhausted.
  Map m = io::map::read_map(kSource + "/maps/default.json");
  m.start.shape = {{-300, 400}};
  m.landmarks.push_back({"A", {{-300, 392}}, 0});
  const Plan p = plan_with(m, 2);
  ASSERT_EQ(p.status, PlanStatus::NoPlan);
  ASSERT_TRUE(p.why.has_value());
  EXPECT_EQ(p.why->kind, NoPlan::Kind::NoChainToTarget) << p.reason;
  EXPECT_EQ(p.why->side, NoPlan::Side::Start) << p.reason;
  EXPECT_EQ(p.why->count, 1) << "the start reaches A alone";
  EXPECT_EQ(p.why->nearest, "A");
  EXPECT_EQ(p.reason, describe(*p.why));
  EXPECT_NE(p.reason.find("the start's side ran out first: 1 landmark is reachable from the start"),
            std::string::npos)
      << p.reason;
}

TEST(NoPlanCertificate, OneThreadGivesTheSameNoPlanAsTwo) {
  // The two sides take turns by counts of evaluations, never by time: the same edges are
  // evaluated and the same side runs out, whatever the thread count.
  const Map m = small_walled_field();
  const Plan one = plan_with(m, 1), two = plan_with(m, 2);
  ASSERT_EQ(one.status, PlanStatus::NoPlan);
  ASSERT_EQ(two.status, PlanStatus::NoPlan);
  ASSERT_TRUE(two.why.has_value());
  EXPECT_EQ(two.why->side, NoPlan::Side::Target) << two.reason;
  std::printf("%s (%d edges evaluated)\n", two.reason.c_str(), two.evaluated_edges);
  EXPECT_EQ(one.reason, two.reason);
  EXPECT_EQ(one.evaluated_edges, two.evaluated_edges);
  ASSERT_EQ(one.edges.size(), two.edges.size());
  for (std::size_t i = 0; i < one.edges.size(); ++i) {
    EXPECT_EQ(one.edges[i].from, two.edges[i].from);
    EXPECT_EQ(one.edges[i].to, two.edges[i].to);
    EXPECT_EQ(one.edges[i].valid, two.edges[i].valid);
  }
}

}  // namespace
}  // namespace revisit::planning
