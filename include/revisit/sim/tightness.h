// revisit::sim tightness — how much of the true departure set a plan's certified departure
// set covers (issue #17): the certified area of plan.json's polygons against a Monte-Carlo
// estimate of the true set from the raw sensor model (simulate_trajectory), and how many
// sampled points inside the certified set fail (a soundness bug when not 0). No CGAL.
#pragma once

#include <cstdint>

#include "revisit/core/map.h"
#include "revisit/io/plan/plan_file.h"

namespace revisit::sim {

struct TightnessOptions {
  int samples = 3000;      ///< points uniform in the box
  int headings = 21;       ///< courses evenly spread over [θd − α, θd + α], both ends included
  double grow_m = 1.5;     ///< the certified set's bounding box grown by this, metres
  std::uint64_t seed = 1;  ///< leg i draws from (seed + i)
  /// The current, m/s (plan.json's by default: see bench/tightness): per heading, the courses
  /// of a current of this magnitude at the slowest speed — the two farthest from the heading
  /// and `current_directions` more evenly spread over the circle — which reach every course a
  /// current within the bound can give.
  double current_mps = 0;
  int current_directions = 12;
};

struct Tightness {
  double certified_m2 = 0;     ///< area of the written departure polygons
  double true_m2 = 0;          ///< Monte-Carlo estimate of the true departure set within the box
  double true_se_m2 = 0;       ///< one standard error of that estimate
  long certified_samples = 0;  ///< samples inside the certified set
  long certified_failing = 0;  ///< of those, samples with a failing course
};

/// The tightness of leg `leg`, which must depart from a landmark (its set is computed; the
/// start's is given). A point counts as truly a departure point when every sampled heading
/// (and, in a current, every sampled course of it) is good by simulate_trajectory: a lower bound on the truth
/// only up to that sampling (a point failing between two sampled courses still counts) and to the box. Throws
/// revisit::Error for a leg from the start or bad options.
Tightness departure_tightness(const Map& map, const io::plan::PlanFile& plan, int leg,
                              const TightnessOptions& options);

}  // namespace revisit::sim
