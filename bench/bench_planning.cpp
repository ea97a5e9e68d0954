// Plan time and peak memory: the default map (both methods) and generated maps at the
// paper's density (about one point landmark per 360 m², 2–15 m sonar).
#include <benchmark/benchmark.h>
#include <sys/resource.h>

#include <cmath>
#include <random>

#include "revisit/io/map_reader.h"
#include "revisit/planning/planner.h"

namespace revisit {
namespace {

/// n point landmarks in a square field at the paper's density (at least 8 m apart), the
/// start at one corner and the target at the opposite one (seeded: the same map every run).
Map generated_map(int n, unsigned seed) {
  Map m;
  m.name = "generated-" + std::to_string(n);
  m.sensor = {2, 15, 20};
  m.motion = {5, 1, 0.1, std::nullopt};
  const double side = std::sqrt(360.0 * n);
  std::mt19937_64 rng(seed);
  std::uniform_real_distribution<double> u(0, side);
  std::vector<Vec2> points;
  while (static_cast<int>(points.size()) < n + 1) {
    const Vec2 p{u(rng), u(rng)};
    bool ok = true;
    for (const Vec2& q : points) ok = ok && std::hypot(p.x - q.x, p.y - q.y) >= 8;
    if (ok) points.push_back(p);
  }
  std::sort(points.begin(), points.end(), [](const Vec2& a, const Vec2& b) { return a.x + a.y < b.x + b.y; });
  m.target = {"T", {points.front()}, 0};
  for (int i = 1; i <= n; ++i) m.landmarks.push_back({"L" + std::to_string(i), {points[i]}, 0});
  m.start = {{{points.back().x + 6, points.back().y + 6}}, 0};
  return m;
}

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
  run(state, generated_map(static_cast<int>(state.range(0)), 42), motion::DepartureMethod::SeeWhileLeaving);
}
BENCHMARK(BM_GeneratedMap)->Arg(100)->Arg(300)->Arg(1000)->Iterations(1)->Unit(benchmark::kSecond);

}  // namespace
}  // namespace revisit
