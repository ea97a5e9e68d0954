// Costs of issue #3's sets for one commanded heading (α = 5°, w = 2.5°): BACK and BACKF of a
// point-landmark goal with 0, 5 and 20 nearby forbidden landmarks, and of a 64-vertex shape.
#include <benchmark/benchmark.h>

#include <cmath>
#include <random>

#include "revisit/geometry/polygon_ops.h"
#include "revisit/geometry/shapes.h"
#include "revisit/motion/leg.h"

namespace revisit {
namespace {

/// A goal at the origin, `forbidden` point landmarks scattered 8–25 m around it, and a
/// departure landmark 12 m to the South-West (the vehicle heads North-East).
Map scene_map(int forbidden, bool shape_goal) {
  Map m;
  m.name = "bench";
  m.sensor = {2, 15, 20};
  m.motion = {5, 1, 0.1, std::nullopt};
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> r(8, 25), a(0, 2 * M_PI);
  for (int i = 0; i < forbidden; ++i) {
    const double d = r(rng), t = a(rng);
    m.landmarks.push_back({"F" + std::to_string(i), {{d * std::cos(t), d * std::sin(t)}}, 0});
  }
  m.landmarks.push_back({"A", {{-8.5, -8.5}}, 0});
  if (shape_goal) {
    Landmark star{"T", {}, 0};
    for (int i = 0; i < 64; ++i) {
      const double t = 2 * M_PI * i / 64, rad = i % 2 ? 2 : 3;
      star.shape.push_back(
          {std::round(rad * std::cos(t) * 1024) / 1024, std::round(rad * std::sin(t) * 1024) / 1024});
    }
    m.target() = star;
  } else {
    m.target() = {"T", {{0, 0}}, 0};
  }
  m.start = {{{-30, -30}}, 0};
  return m;
}

void run(benchmark::State& state, int forbidden, bool shape_goal, bool layers) {
  const Map m = scene_map(forbidden, shape_goal);
  const long k = 17;  // commanded 43.75° internal (North-East): from A towards the goal
  double area = 0;
  for (auto _ : state) {
    motion::Scene scene(motion::Problem(m, {2.5, 0.01}));  // fresh caches: the full cost of one heading
    motion::LegQuery q;
    q.from = scene.landmark_count() - 2;  // A
    q.to = scene.target_index();
    q.cell = k;
    area = layers ? geometry::area_approx(motion::leg_layers(scene, q).backf)
                  : geometry::area_approx(motion::leg_link(scene, q).departure);
  }
  state.counters["area_m2"] = area;
}

void BM_BackfPointGoal(benchmark::State& state) { run(state, static_cast<int>(state.range(0)), false, true); }
BENCHMARK(BM_BackfPointGoal)->Arg(0)->Arg(5)->Arg(20)->Unit(benchmark::kMillisecond);

void BM_LinkPointGoal(benchmark::State& state) { run(state, static_cast<int>(state.range(0)), false, false); }
BENCHMARK(BM_LinkPointGoal)->Arg(0)->Arg(5)->Arg(20)->Unit(benchmark::kMillisecond);

void BM_BackfShapeGoal64(benchmark::State& state) { run(state, 5, true, true); }
BENCHMARK(BM_BackfShapeGoal64)->Unit(benchmark::kMillisecond);

void BM_BackPointGoalOneCell(benchmark::State& state) {
  const auto slice = geometry::annular_sector(2, 15, 40, 42.5, 0.01).inner;
  for (auto _ : state) {
    auto back = motion::strong_backprojection(slice, {40, mpq_class(85, 2)}, {400, false});
    benchmark::DoNotOptimize(back);
  }
}
BENCHMARK(BM_BackPointGoalOneCell)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace revisit
