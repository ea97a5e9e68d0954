// tightness MAP PLAN [--samples N] [--headings H] [--seed S] [--grow-m G] [--current-mps C]
// [--current-directions K]
//
// Per leg of a plan, the certified departure area against a Monte-Carlo estimate of the true
// departure set (sim::departure_tightness: N points uniform in the certified set's bounding
// box grown by G metres, default 1.5 as in issue #17's measurement — a larger G checks that
// the truth does not reach further; a point counts when all H courses over the cone are
// good). Legs from the start are skipped: their set is the map's start, given rather than
// computed. Prints a Markdown table; exit 2 on bad input, 3 if a sampled point inside a
// certified set fails (a soundness bug).
#include <cstdio>
#include <cstdlib>
#include <iostream>
#include <optional>
#include <string>

#include "revisit/core/error.h"
#include "revisit/io/map/map_reader.h"
#include "revisit/io/plan/plan_file.h"
#include "revisit/sim/tightness.h"

namespace {

int usage() {
  std::cerr << "usage: tightness MAP PLAN [--samples N] [--headings H] [--seed S] [--grow-m G] "
               "[--current-mps C] [--current-directions K]\n";
  return 2;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 3 || argc % 2 == 0) return usage();
  revisit::sim::TightnessOptions options;
  std::optional<double> current_mps;  // the truth's current: the plan's by default
  for (int i = 3; i + 1 < argc; i += 2) {
    const std::string flag = argv[i];
    if (flag == "--samples")
      options.samples = std::atoi(argv[i + 1]);
    else if (flag == "--headings")
      options.headings = std::atoi(argv[i + 1]);
    else if (flag == "--seed")
      options.seed = std::strtoull(argv[i + 1], nullptr, 10);
    else if (flag == "--grow-m")
      options.grow_m = std::atof(argv[i + 1]);
    else if (flag == "--current-mps")
      current_mps = std::atof(argv[i + 1]);
    else if (flag == "--current-directions")
      options.current_directions = std::atoi(argv[i + 1]);
    else
      return usage();
  }
  try {
    const revisit::Map map = revisit::io::map::read_map(argv[1]);
    const revisit::io::plan::PlanFile plan = revisit::io::plan::read_plan(argv[2], map);
    if (!plan.found) {
      std::cerr << argv[2] << ": no plan (" << plan.reason << ")\n";
      return 1;
    }
    options.current_mps = current_mps.value_or(plan.parameters.current_mps);
    if (options.current_mps > 0) std::cout << "current " << options.current_mps << " m/s\n\n";
    std::cout << "| leg | certified | true (MC) | ratio |\n|---|---|---|---|\n";
    long failing = 0, certified = 0;
    for (int leg = 0; leg < static_cast<int>(plan.legs.size()); ++leg) {
      if (plan.legs[leg].from < 0) continue;
      const revisit::sim::Tightness t = revisit::sim::departure_tightness(map, plan, leg, options);
      failing += t.certified_failing;
      certified += t.certified_samples;
      std::printf("| %s → %s | %.2f m² | %.2f ± %.2f m² | %.2f |\n",
                  revisit::io::plan::node_name(map, plan.legs[leg].from).c_str(),
                  revisit::io::plan::node_name(map, plan.legs[leg].to).c_str(), t.certified_m2, t.true_m2,
                  t.true_se_m2, t.true_m2 > 0 ? t.certified_m2 / t.true_m2 : 0.0);
    }
    std::fflush(stdout);
    std::cout << "\n"
              << certified << " samples inside certified sets, " << failing
              << " of them with a failing course" << (failing ? " (A SOUNDNESS BUG)" : "") << "\n";
    return failing ? 3 : 0;
  } catch (const revisit::Error& e) {
    std::cerr << e.what() << "\n";
    return 2;
  }
}
