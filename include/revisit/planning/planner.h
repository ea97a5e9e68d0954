// The planner (paper §IV-D-2, DESIGN.md §3): a landmark graph searched with Boost.Graph A*,
// its edges (certified links of revisit::motion) evaluated lazily and in parallel.
#pragma once

#include <array>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "revisit/core/plain_polygon.h"
#include "revisit/motion/leg.h"

namespace revisit::planning {

/// Search options (the `revisit plan` flags).
struct PlanOptions {
  motion::DepartureMethod method = motion::DepartureMethod::SeeWhileLeaving;
  int k = 8;                      ///< candidate edges: the K nearest landmarks, plus the target
  int threads = 0;                ///< edge evaluations in parallel; 0 = all cores
  bool full_graph = false;        ///< evaluate every candidate edge (for the Fig. 8 picture)
  double relocation_error_m = 0;  ///< D = Dep ∩ (BACKF ⊖ disk(r))
  /// Memory budget of the process, MiB: the Scenes' caches of exact sets (per landmark and
  /// heading cell) evict their least recently used entries to stay within it (evicted sets
  /// are recomputed on demand; the plan does not change).
  std::size_t memory_mb = 2048;
  /// Called now and then from the searching thread (edges evaluated so far, seconds).
  std::function<void(int evaluated, int valid, double seconds)> progress;
};

/// An evaluated candidate edge. Node −1 is the start; others are Scene landmark indices.
struct EdgeResult {
  int from = -1;
  int to = 0;
  bool valid = false;
  long cell = 0;              ///< grid cell of the kept commanded heading (if valid)
  double departure_area_m2 = 0;
  PolygonSet departure;       ///< the link set D at that heading (inner; start: empty)
};

/// One leg of a plan.
struct Leg {
  int from = -1;                         ///< −1: the start
  int to = 0;
  long cell = 0;                         ///< grid cell; commanded heading = its centre
  double heading_deg = 0;                ///< commanded heading, degrees clockwise from North
  PolygonSet departure;                  ///< where the leg may start (inner; start leg: empty)
  /// `departure` in doubles as plan.json writes it: every written point lies in it (checked
  /// exactly, geometry::to_plain_inside), so a margin inside the exact link set.
  PlainPolygonSet written_departure;
  double departure_area_m2 = 0;
  std::array<double, 2> distance_m{};    ///< travel until the goal's detection: bounds
  std::array<double, 2> duration_s{};    ///< the same at speed v·[1 ± speed_error]
};

/// Expected outcomes of a search.
enum class PlanStatus { Found, NoPlan };

/// A plan, or a certified "no plan at this resolution" with its reason.
struct Plan {
  PlanStatus status = PlanStatus::NoPlan;
  std::string reason;                  ///< why there is no plan
  std::vector<Leg> legs;               ///< start → … → target
  double cost_m = 0;                   ///< sum of centroid distances along the legs
  int candidate_edges = 0;
  int evaluated_edges = 0;
  std::vector<EdgeResult> edges;       ///< every evaluated edge, in a fixed order
};

/// Centroid of a landmark (area-weighted for polygons), metres.
Vec2 centroid(const Landmark& landmark);

/// Which working heading an edge evaluation keeps.
enum class HeadingChoice {
  FirstThatWorks,  ///< the first in order of the area bound: enough to know the edge is valid
  Largest,         ///< the one with the largest link set (branch and bound)
};

/// Evaluates one edge over the commanded headings that may work, in decreasing order of a
/// cheap upper bound of their link's area (ties: the lowest cell index, so the result is
/// deterministic), keeping the first that works or the one with the largest link set.
/// From the start, the first heading whose BACKF holds the whole start set is kept.
EdgeResult evaluate_edge(const motion::Scene& scene, int from, int to, const PlanOptions& options,
                         HeadingChoice choice = HeadingChoice::Largest);

/// Searches the landmark graph from the start to the target.
Plan plan(const motion::Scene& scene, const PlanOptions& options);

}  // namespace revisit::planning
