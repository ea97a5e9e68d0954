// Paving (interval reference, DESIGN.md §4) against the certified polygons of the same set:
// times, box counts and both uncertainty bands — area(outer) − area(inner) for the polygons,
// the Unknown area for the pavings — for the visibility area (the paper's Fig. 2 sensor) and
// a point-landmark slice over a 2.5° cell, at eps 0.1 and 0.02 m and tol 0.01 and 0.1 m.
#include <benchmark/benchmark.h>

#include "revisit/geometry/polygon_ops.h"
#include "revisit/interval/box_tests.h"
#include "revisit/interval/paver.h"
#include "revisit/registration/registration.h"
#include "revisit/sensor/visibility.h"

namespace revisit {
namespace {

const Sensor kFig2{4, 20, 20};
const Sensor kDefault{2, 15, 20};
const Vec2 kLandmark{31, 108};
// The cell 30° ± 1.25° of compass heading: internal θ ∈ [58.75°, 61.25°].
const interval::HeadingCell kCell{58.75, 61.25};

void report(benchmark::State& state, const interval::Paving& p) {
  state.counters["boxes"] = static_cast<double>(p.inside.size() + p.outside.size() + p.unknown.size());
  state.counters["tests"] = static_cast<double>(p.tests);
  state.counters["inside_m2"] = p.inside_area_m2;
  state.counters["band_m2"] = p.unknown_area_m2;  // the paving's uncertainty band
}

void report(benchmark::State& state, const InOut<PolygonSet>& s) {
  const double in = geometry::area_approx(s.inner), out = geometry::area_approx(s.outer);
  state.counters["inner_m2"] = in;
  state.counters["band_m2"] = out - in;  // the polygons' uncertainty band
}

double eps_of(const benchmark::State& state) { return state.range(0) == 100 ? 0.1 : 0.02; }
double tol_of(const benchmark::State& state) { return state.range(0) / 1000.0; }

void BM_PaveVisibility(benchmark::State& state) {
  const interval::BoxTest v = interval::visibility(kFig2, {0, 0, 0});
  interval::Paving p;
  for (auto _ : state) {
    p = interval::pave({-2, 22, -8, 8}, eps_of(state), v);
    benchmark::DoNotOptimize(p);
  }
  report(state, p);
}
BENCHMARK(BM_PaveVisibility)->Arg(100)->Arg(20)->Unit(benchmark::kMillisecond);

void BM_PolygonVisibility(benchmark::State& state) {
  InOut<PolygonSet> s;
  for (auto _ : state) {
    s = sensor::visibility_area(kFig2, Point(0, 0), 0, tol_of(state));
    benchmark::DoNotOptimize(s);
  }
  report(state, s);
}
BENCHMARK(BM_PolygonVisibility)->Arg(10)->Arg(100)->Unit(benchmark::kMillisecond);

void BM_PavePointSlice(benchmark::State& state) {
  const interval::BoxTest in =
      interval::point_slice(kDefault, kLandmark, kCell, interval::Quantifier::ForAll);
  const interval::BoxTest out =
      interval::point_slice(kDefault, kLandmark, kCell, interval::Quantifier::Exists);
  // One test for the pair: Inside = proven in P_in, Outside = proven out of P_out; the
  // Unknown layer is then the paving's whole band between the two (like outer − inner).
  const interval::BoxTest pair = [&](const interval::Box& b) {
    if (in(b) == Certainty::Inside) return Certainty::Inside;
    return out(b) == Certainty::Outside ? Certainty::Outside : Certainty::Unknown;
  };
  const interval::Box domain{kLandmark.x - 17, kLandmark.x + 17, kLandmark.y - 17, kLandmark.y + 17};
  interval::Paving p;
  for (auto _ : state) {
    p = interval::pave(domain, eps_of(state), pair);
    benchmark::DoNotOptimize(p);
  }
  report(state, p);
}
BENCHMARK(BM_PavePointSlice)->Arg(100)->Arg(20)->Unit(benchmark::kMillisecond);

void BM_PolygonPointSlice(benchmark::State& state) {
  const Landmark l{"P", {kLandmark}, 0};
  InOut<PolygonSet> s;
  for (auto _ : state) {
    s = registration::registration_slice(kDefault, l, {mpq_class(235, 4), mpq_class(245, 4)}, tol_of(state));
    benchmark::DoNotOptimize(s);
  }
  report(state, s);
}
BENCHMARK(BM_PolygonPointSlice)->Arg(10)->Arg(100)->Unit(benchmark::kMillisecond);

}  // namespace
}  // namespace revisit
