// Plan time and peak memory: the default map (both methods), Key West with the paper's
// sonar and with an imaging sonar, generated maps at the paper's density (about one point
// landmark per 360 m², 2–15 m sonar) and an imaging-sonar field (issue #11); the launch
// region on the default map and Key West (issue #32).
//
// peak_rss_MB is the process's peak (getrusage), so it is cumulative over the benchmarks
// of one process: scripts/bench-planning runs each benchmark in a process of its own.
#include <benchmark/benchmark.h>
#include <sys/resource.h>

#include "field_map.h"
#include "revisit/io/map/map_reader.h"
#include "revisit/planning/planner.h"

namespace revisit {
namespace {

double peak_rss_mb() {
  rusage r{};
  getrusage(RUSAGE_SELF, &r);
  return r.ru_maxrss / 1024.0;
}

void run(benchmark::State& state, const Map& m, motion::DepartureMethod method) {
  planning::Plan p;
  std::size_t cached = 0, cached_bytes = 0;
  for (auto _ : state) {
    motion::Scene scene(motion::Problem(m, motion::Resolution{}));  // the default resolution
    planning::PlanOptions o;
    o.method = method;
    o.threads = 2;
    p = planning::plan(scene, o);
    cached = scene.sets().cached_sets();
    cached_bytes = scene.sets().cached_bytes();
  }
  state.counters["cached_sets"] = static_cast<double>(cached);
  state.counters["cached_MB"] = static_cast<double>(cached_bytes) / (1024 * 1024);
  state.counters["found"] = p.status == planning::PlanStatus::Found;
  state.counters["legs"] = static_cast<double>(p.legs.size());
  state.counters["cost_m"] = p.cost_m;
  state.counters["edges_evaluated"] = p.evaluated_edges;
  state.counters["peak_rss_MB"] = peak_rss_mb();
  // Which side of the search certified a no-plan (issue #32).
  if (p.why && p.why->kind == planning::NoPlan::Kind::NoChainToTarget)
    state.SetLabel(p.why->side == planning::NoPlan::Side::Target ? "the target's side ran out"
                                                                 : "the start's side ran out");
}

void BM_DefaultMap(benchmark::State& state) {
  run(state, io::map::read_map(REVISIT_SOURCE_DIR "/maps/default.json"),
      state.range(0) == 2 ? motion::DepartureMethod::TurnOnTheSpot
                          : motion::DepartureMethod::SeeWhileLeaving);
}
BENCHMARK(BM_DefaultMap)->Arg(1)->Arg(2)->Iterations(1)->Unit(benchmark::kSecond);

void BM_KeyWest(benchmark::State& state) {
  run(state, io::map::read_map(REVISIT_SOURCE_DIR "/maps/keywest.json"),
      motion::DepartureMethod::SeeWhileLeaving);
}
BENCHMARK(BM_KeyWest)->Iterations(1)->Unit(benchmark::kSecond);

// The same chart with a 130°-wide, 1–100 m imaging sonar.
void BM_KeyWestImaging(benchmark::State& state) {
  run(state, io::map::read_map(REVISIT_SOURCE_DIR "/maps/keywest-imaging.json"),
      motion::DepartureMethod::SeeWhileLeaving);
}
BENCHMARK(BM_KeyWestImaging)->Iterations(1)->Unit(benchmark::kSecond);

// 100 point landmarks with 3 m position errors, median spacing ~150 m, a 130°/120 m sonar.
void BM_ImagingField(benchmark::State& state) {
  run(state, testing::field_map(testing::imaging_field(static_cast<int>(state.range(0))), 42),
      motion::DepartureMethod::SeeWhileLeaving);
}
BENCHMARK(BM_ImagingField)->Arg(100)->Iterations(1)->Unit(benchmark::kSecond);

// Issue #32: the same field with its target walled in by 16 landmarks 8 m around it, so that no
// certified link reaches it: a certified no-plan, to be compared with BM_ImagingField (the
// plan on the field with a reachable target). Forward alone, A* has to evaluate every edge
// reachable from the start to prove it.
void BM_ImagingFieldNoPlan(benchmark::State& state) {
  run(state,
      testing::walled_target(testing::field_map(testing::imaging_field(static_cast<int>(state.range(0))), 42),
                             16, 8),
      motion::DepartureMethod::SeeWhileLeaving);
}
BENCHMARK(BM_ImagingFieldNoPlan)->Arg(100)->Iterations(1)->Unit(benchmark::kSecond);

// The launch region (issue #32): where a plan exists from, against the plans above.
void run_launch(benchmark::State& state, const Map& m) {
  planning::LaunchRegion r;
  for (auto _ : state) {
    motion::Scene scene(motion::Problem(m, motion::Resolution{}));
    planning::PlanOptions o;
    o.threads = 2;
    r = planning::launch_region(scene, o);
  }
  state.counters["area_m2"] = r.area_m2;
  state.counters["first_landmarks"] = static_cast<double>(r.landmarks.size());
  state.counters["parts"] = r.part_count;
  state.counters["edges_evaluated"] = r.evaluated_edges;
  state.counters["peak_rss_MB"] = peak_rss_mb();
}

void BM_LaunchDefaultMap(benchmark::State& state) {
  run_launch(state, io::map::read_map(REVISIT_SOURCE_DIR "/maps/default.json"));
}
BENCHMARK(BM_LaunchDefaultMap)->Iterations(1)->Unit(benchmark::kSecond);

void BM_LaunchKeyWest(benchmark::State& state) {
  run_launch(state, io::map::read_map(REVISIT_SOURCE_DIR "/maps/keywest.json"));
}
BENCHMARK(BM_LaunchKeyWest)->Iterations(1)->Unit(benchmark::kSecond);

void BM_LaunchKeyWestImaging(benchmark::State& state) {
  run_launch(state, io::map::read_map(REVISIT_SOURCE_DIR "/maps/keywest-imaging.json"));
}
BENCHMARK(BM_LaunchKeyWestImaging)->Iterations(1)->Unit(benchmark::kSecond);

void BM_GeneratedMap(benchmark::State& state) {
  run(state, testing::field_map(static_cast<int>(state.range(0)), 42),
      motion::DepartureMethod::SeeWhileLeaving);
}
BENCHMARK(BM_GeneratedMap)->Arg(100)->Arg(300)->Arg(1000)->Iterations(1)->Unit(benchmark::kSecond);

}  // namespace
}  // namespace revisit
