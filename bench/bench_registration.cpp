// Costs of the certified sets of issue #2: sectors, point- and polygon-landmark slices.
#include <benchmark/benchmark.h>

#include <cmath>

#include "revisit/geometry/polygon_ops.h"
#include "revisit/geometry/shapes.h"
#include "revisit/registration/registration.h"

namespace revisit {
namespace {

const Sensor kSensor{2, 15, 20};

/// A star-shaped simple polygon with n vertices, radii alternating 3 m and 5 m.
Landmark star_landmark(int n) {
  Landmark l{"star", {}, 0};
  for (int i = 0; i < n; ++i) {
    const double a = 2 * M_PI * i / n, r = i % 2 ? 3 : 5;
    l.shape.push_back({std::round(r * std::cos(a) * 1024) / 1024, std::round(r * std::sin(a) * 1024) / 1024});
  }
  return l;
}

void BM_SectorTol1cm(benchmark::State& state) {
  for (auto _ : state) {
    auto s = geometry::annular_sector(2, 15, 70, 110, 0.01);
    benchmark::DoNotOptimize(s);
  }
}
BENCHMARK(BM_SectorTol1cm)->Unit(benchmark::kMillisecond);

void BM_PointSlice(benchmark::State& state) {
  const Landmark l{"P", {{3, -7}}, 0};
  for (auto _ : state) {
    auto s = registration::registration_slice(kSensor, l, {mpq_class(175, 2), 90}, 0.01);
    benchmark::DoNotOptimize(s);
  }
}
BENCHMARK(BM_PointSlice)->Unit(benchmark::kMillisecond);

void BM_PolygonSlice(benchmark::State& state) {
  const Landmark l = star_landmark(static_cast<int>(state.range(0)));
  for (auto _ : state) {
    auto s = registration::registration_slice(kSensor, l, {mpq_class(175, 2), 90}, 0.01);
    benchmark::DoNotOptimize(s);
  }
}
BENCHMARK(BM_PolygonSlice)->Arg(16)->Arg(64)->Arg(256)->Unit(benchmark::kMillisecond);

void BM_PolygonA2D(benchmark::State& state) {
  const Landmark l = star_landmark(static_cast<int>(state.range(0)));
  for (auto _ : state) {
    auto s = registration::projection_2d(kSensor, l, 0.01);
    benchmark::DoNotOptimize(s);
  }
}
BENCHMARK(BM_PolygonA2D)->Arg(16)->Arg(64)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace revisit
