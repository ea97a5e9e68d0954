// Plan time and peak memory: the default map (both methods) and generated maps at the
// paper's density (about one point landmark per 360 m², 2–15 m sonar).
#include <benchmark/benchmark.h>
#include <sys/resource.h>


#include "revisit/io/map_reader.h"
#include "revisit/planning/planner.h"
#include "field_map.h"

namespace revisit {
namespace {

double peak_rss_mb() {
  rusage r{};
  getrusage(RUSAGE_SELF, &r);
  return r.ru_maxrss / 1024.0;
}

void run(benchmark::State& state, const Map& m, motion::DepartureMethod method) {
  planning::Plan p;
  std::size_t cached = 0;
  for (auto _ : state) {
    motion::Scene scene(m, motion::HeadingGrid(mpq_class(5, 2), mpq_class(m.motion.heading_error_deg)), 0.01);
    planning::PlanOptions o;
    o.method = method;
    p = planning::plan(scene, o);
    cached = scene.cached_sets();
  }
  state.counters["cached_sets"] = static_cast<double>(cached);
  state.counters["found"] = p.status == planning::PlanStatus::Found;
  state.counters["legs"] = static_cast<double>(p.legs.size());
  state.counters["cost_m"] = p.cost_m;
  state.counters["edges_evaluated"] = p.evaluated_edges;
  state.counters["peak_rss_MB"] = peak_rss_mb();
}

void BM_DefaultMap(benchmark::State& state) {
  run(state, io::read_map(REVISIT_SOURCE_DIR "/maps/default.json"),
      state.range(0) == 2 ? motion::DepartureMethod::TurnOnTheSpot : motion::DepartureMethod::SeeWhileLeaving);
}
BENCHMARK(BM_DefaultMap)->Arg(1)->Arg(2)->Iterations(1)->Unit(benchmark::kSecond);

void BM_GeneratedMap(benchmark::State& state) {
  run(state, testing::field_map(static_cast<int>(state.range(0)), 42), motion::DepartureMethod::SeeWhileLeaving);
}
BENCHMARK(BM_GeneratedMap)->Arg(100)->Arg(300)->Arg(1000)->Iterations(1)->Unit(benchmark::kSecond);

}  // namespace
}  // namespace revisit
