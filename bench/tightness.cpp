// tightness MAP PLAN [--samples N] [--headings H] [--seed S] [--grow-m G]
//
// How much of the true departure set a plan's certified departure set covers, per leg. The
// certified area is that of the written departure polygons (plan.json); the true area is a
// Monte-Carlo estimate from the simulator's raw model (sim/detection.h, no CGAL): N points
// uniform in the certified set's bounding box grown by G metres (default 1.5, as in issue
// #17's measurement; a larger G checks that the truth does not reach further), a point counting as truly a
// departure point when, for each of H courses evenly spread over the cone [θd − α, θd + α]
// (both ends included), sim::simulate_trajectory finds the leg good (the departure landmark
// seen at departure, the goal detected first, no obstacle, within the leg length). The
// estimate is a lower bound on the truth only up to the heading sampling: a point failing
// between two sampled courses still counts. Legs from the start are skipped: their
// departure set is the map's start, given rather than computed. Prints a Markdown table; exit 2 on bad input.
#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <iostream>
#include <random>
#include <string>
#include <vector>

#include "revisit/core/error.h"
#include "revisit/io/map_reader.h"
#include "revisit/sim/plan_file.h"
#include "revisit/sim/simulate.h"

namespace {

using revisit::Vec2;

double ring_area(const std::vector<Vec2>& ring) {
  double twice = 0;
  for (std::size_t i = 0; i < ring.size(); ++i) {
    const Vec2& a = ring[i];
    const Vec2& b = ring[(i + 1) % ring.size()];
    twice += a.x * b.y - b.x * a.y;
  }
  return std::abs(twice) / 2;
}

struct Tightness {
  double certified_m2 = 0;
  double true_m2 = 0;
  double true_se_m2 = 0;  ///< one standard error of the estimate
  long certified_samples = 0;  ///< samples inside the certified set
  long certified_failing = 0;  ///< of those, samples with a failing course: a soundness bug
};

bool in_departure(const revisit::PlainPolygonSet& set, const Vec2& p) {
  for (const auto& polygon : set) {
    if (!revisit::sim::in_polygon(polygon.outer, p)) continue;
    bool in_hole = false;
    for (const auto& hole : polygon.holes) in_hole = in_hole || revisit::sim::in_polygon(hole, p);
    if (!in_hole) return true;
  }
  return false;
}

Tightness measure(const revisit::Map& map, const revisit::sim::PlanFile& plan, int leg, int samples,
                  int headings, std::uint64_t seed, double grow) {
  const revisit::sim::PlanLeg& l = plan.legs[leg];
  Tightness t;
  double x0 = INFINITY, y0 = INFINITY, x1 = -INFINITY, y1 = -INFINITY;
  for (const auto& polygon : l.departure) {
    t.certified_m2 += ring_area(polygon.outer);
    for (const auto& hole : polygon.holes) t.certified_m2 -= ring_area(hole);
    for (const Vec2& p : polygon.outer) {
      x0 = std::min(x0, p.x), y0 = std::min(y0, p.y);
      x1 = std::max(x1, p.x), y1 = std::max(y1, p.y);
    }
  }
  x0 -= grow, y0 -= grow, x1 += grow, y1 += grow;
  const double box_m2 = (x1 - x0) * (y1 - y0);
  const double alpha = map.motion.heading_error_deg;
  std::mt19937_64 random(seed + static_cast<std::uint64_t>(leg));
  std::uniform_real_distribution<double> ux(x0, x1), uy(y0, y1);
  long inside = 0;
  for (int s = 0; s < samples; ++s) {
    const Vec2 p{ux(random), uy(random)};
    bool good = true;
    for (int h = 0; h < headings && good; ++h) {
      const double delta = headings == 1 ? 0 : -alpha + 2 * alpha * h / (headings - 1);
      good = revisit::sim::simulate_trajectory(map, plan, leg, p, delta).ok();
    }
    inside += good;
    const bool certified = in_departure(l.departure, p);
    if (certified) {
      ++t.certified_samples;
      t.certified_failing += !good;
    }
  }
  const double fraction = static_cast<double>(inside) / samples;
  t.true_m2 = fraction * box_m2;
  t.true_se_m2 = std::sqrt(fraction * (1 - fraction) / samples) * box_m2;
  return t;
}

int usage() {
  std::cerr << "usage: tightness MAP PLAN [--samples N] [--headings H] [--seed S] [--grow-m G]\n";
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 3) return usage();
  int samples = 3000, headings = 21;
  std::uint64_t seed = 1;
  double grow = 1.5;
  for (int i = 3; i + 1 < argc; i += 2) {
    const std::string flag = argv[i];
    if (flag == "--samples") samples = std::atoi(argv[i + 1]);
    else if (flag == "--headings") headings = std::atoi(argv[i + 1]);
    else if (flag == "--seed") seed = std::strtoull(argv[i + 1], nullptr, 10);
    else if (flag == "--grow-m") grow = std::atof(argv[i + 1]);
    else return usage();
  }
  if (samples < 1 || headings < 1 || !(grow >= 0)) return usage();
  try {
    const revisit::Map map = revisit::io::read_map(argv[1]);
    const revisit::sim::PlanFile plan = revisit::sim::read_plan(argv[2], map);
    if (!plan.found) {
      std::cerr << argv[2] << ": no plan (" << plan.reason << ")\n";
      return 1;
    }
    std::cout << "| leg | certified | true (MC) | ratio |\n|---|---|---|---|\n";
    long failing = 0, certified = 0;
    for (int leg = 0; leg < static_cast<int>(plan.legs.size()); ++leg) {
      // The first leg departs from the map's start set, which is given, not computed.
      if (plan.legs[leg].from < 0) continue;
      const Tightness t = measure(map, plan, leg, samples, headings, seed, grow);
      const double ratio = t.true_m2 > 0 ? t.certified_m2 / t.true_m2 : NAN;
      failing += t.certified_failing;
      certified += t.certified_samples;
      std::printf("| %s → %s | %.2f m² | %.2f ± %.2f m² | %.2f |\n",
                  revisit::sim::node_name(map, plan.legs[leg].from).c_str(),
                  revisit::sim::node_name(map, plan.legs[leg].to).c_str(), t.certified_m2, t.true_m2,
                  t.true_se_m2, ratio);
    }
    std::fflush(stdout);
    std::cout << "\n" << certified << " samples inside certified sets, " << failing
              << " of them with a failing course" << (failing ? " (A SOUNDNESS BUG)" : "") << "\n";
    return failing ? 3 : 0;
  } catch (const revisit::Error& e) {
    std::cerr << e.what() << "\n";
    return 2;
  }
}
