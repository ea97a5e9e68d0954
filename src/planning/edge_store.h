// The planner's candidate edges (private to src/planning): the landmark graph's types, the
// worker threads, and the lazy edge store whose edges are evaluated the first time a search
// needs them — shared by the forward search (plan) and the backward one (launch_region).
#pragma once

// g++ 12 reports a maybe-uninitialized boost::optional inside Boost.Graph's edge iterator
// (adj_list_edge_iterator.hpp) when dijkstra_shortest_paths is instantiated: a false positive
// in Boost's code, silenced for these headers only.
#pragma GCC diagnostic push
#pragma GCC diagnostic ignored "-Wmaybe-uninitialized"
#include <boost/graph/adjacency_list.hpp>
#include <boost/graph/astar_search.hpp>
#include <boost/graph/dijkstra_shortest_paths.hpp>
#pragma GCC diagnostic pop

#include <algorithm>
#include <chrono>
#include <cmath>
#include <functional>
#include <limits>
#include <memory>
#include <optional>
#include <thread>
#include <utility>
#include <vector>
#ifdef __GLIBC__
#include <malloc.h>
#endif

#include "revisit/planning/planner.h"

namespace revisit::planning::detail {

using Graph = boost::adjacency_list<boost::vecS, boost::vecS, boost::directedS, boost::no_property,
                                    boost::property<boost::edge_index_t, std::size_t>>;
using Vertex = boost::graph_traits<Graph>::vertex_descriptor;
using Clock = std::chrono::steady_clock;
constexpr double kInfinity = std::numeric_limits<double>::infinity();
// The share of the memory budget (above what the process held when the search began) that
// the Scenes' caches may fill: the rest is for the exact work of the edges being evaluated,
// the evaluated edges' link sets and the allocator's fragmentation (measured: see README,
// "Memory budget").
constexpr double kCacheShareOfBudget = 0.5;
// Past this fraction of the budget in resident memory, a worker evicts half of its cache
// whatever the estimate says.
constexpr double kResidentAlarm = 0.8;

/// Resident memory of this process now, bytes (0 if unknown).
std::size_t resident_bytes();

/// Runs job(i, worker) for i in [0, n) on `workers` threads (worker 0 is the calling
/// thread); rethrows the first exception.
void run_parallel(std::size_t n, int workers, const std::function<void(std::size_t, int)>& job);

/// evaluate_edge(…, HeadingChoice::FirstThatWorks) with the candidate headings shared out
/// among the Scenes of several workers (scenes[w] is used by worker w alone): the same result,
/// whatever the thread count and the timing.
EdgeResult first_heading_that_works(const std::vector<const motion::Scene*>& scenes, int from, int to,
                                    const PlanOptions& options);

/// The lazy edge store: candidate edges with optimistic weights (centroid distances), made
/// exact (the distance, or +∞ for no link) the first time the search reaches them.
///
/// Each worker thread has a Scene of its own: CGAL's polygon sets are not safe to share
/// between threads (an overlay writes into its operands: one reading a cached set from two
/// threads crashed), so no CGAL object is used by two threads at once, except the point
/// landmarks' prototypes, which the workers' Scenes share and only copy (PrototypeSets).
/// Exact results do not depend on which Scene computed them, so the plan is the same whatever
/// the thread count.
class EdgeStore {
 public:
  EdgeStore(const motion::Scene& scene, const PlanOptions& options) : options_(options) {
    scenes_.push_back(&scene);
    for (int t = 1; t < threads(); ++t) {
      owned_.push_back(motion::Scene::worker_of(scene));
      scenes_.push_back(owned_.back().get());
    }
    // The caches' share of what the budget leaves above the memory held now, split evenly
    // between the workers' Scenes (each trims its own, so no lock is shared).
    const double budget = static_cast<double>(options.memory_mb) * 1024 * 1024;
    const double room = std::max(0.0, budget - static_cast<double>(resident_bytes()));
    cache_bytes_per_scene_ = static_cast<std::size_t>(room * kCacheShareOfBudget / threads());
    budget_bytes_ = budget;
  }

  std::vector<std::pair<int, int>> edges;  ///< (from, to) in node numbering: 0 start, i + 1 landmark i
  std::vector<double> weight;
  std::vector<std::optional<EdgeResult>> result;
  std::vector<std::vector<std::size_t>> out;  ///< per node: its candidate edge indices
  int valid = 0;
  Clock::time_point started = Clock::now();

  /// The search only needs to know which edges are valid (their cost is the centroid
  /// distance), so any working heading will do there.
  void evaluate(const std::vector<std::size_t>& which) {
    std::vector<std::size_t> todo;
    for (std::size_t e : which)
      if (!result[e]) todo.push_back(e);
    if (todo.size() == 1 && scenes_.size() > 1) {
      // One edge (as the search asks): its headings are shared out among the workers.
      for (const motion::Scene* scene : scenes_) keep_within_budget(*scene);
      const auto [from, to] = edges[todo.front()];
      result[todo.front()] = first_heading_that_works(scenes_, from - 1, to - 1, options_);
    } else {
      run_parallel(todo.size(), threads(), [&](std::size_t i, int worker) {
        const auto [from, to] = edges[todo[i]];
        // Between two edges no reference into the worker's Scene is held, and no other
        // thread uses it: the one moment its least recently used sets may be evicted.
        keep_within_budget(*scenes_[worker]);
        result[todo[i]] =
            evaluate_edge(*scenes_[worker], from - 1, to - 1, options_, HeadingChoice::FirstThatWorks);
      });
    }
    for (std::size_t e : todo) {
      valid += result[e]->valid;
      if (!result[e]->valid) weight[e] = kInfinity;
    }
    const double seconds = std::chrono::duration<double>(Clock::now() - started).count();
    if (options_.progress && seconds > 1)
      options_.progress(evaluated(), valid, static_cast<int>(edges.size()), seconds);
  }

  /// The plan's legs: the heading with the largest link set, or with the clearance a
  /// relocation wants (the same edges, so the search's result stands).
  std::vector<EdgeResult> best_headings(const std::vector<std::size_t>& which) {
    std::vector<EdgeResult> best(which.size());
    run_parallel(which.size(), threads(), [&](std::size_t i, int worker) {
      const auto [from, to] = edges[which[i]];
      keep_within_budget(*scenes_[worker]);
      // The search's result of the edge saves the headings before it (and its own).
      const EdgeResult* known = result[which[i]] ? &*result[which[i]] : nullptr;
      best[i] = evaluate_edge(*scenes_[worker], from - 1, to - 1, options_, HeadingChoice::Largest, known);
    });
    return best;
  }

  int evaluated() const {
    return static_cast<int>(
        std::count_if(result.begin(), result.end(), [](const auto& r) { return r.has_value(); }));
  }

  /// Runs job(i, scene) for i in [0, n) on the worker threads, each with its own Scene.
  void run(std::size_t n, const std::function<void(std::size_t, const motion::Scene&)>& job) {
    run_parallel(n, threads(), [&](std::size_t i, int worker) {
      keep_within_budget(*scenes_[worker]);
      job(i, *scenes_[worker]);
    });
  }

  /// Adds the candidate edges of node u (0 the start, i + 1 landmark i; `nodes` = n + 1):
  /// its k nearest other nodes (the start excluded), the target, and `extra`; never u itself.
  void add_candidates(int u, const std::vector<Vec2>& points, int k, const std::vector<int>& extra = {}) {
    const int target = static_cast<int>(points.size()) - 1;
    std::vector<std::pair<double, int>> near;
    for (int v = 1; v <= target; ++v)
      if (v != u) near.push_back({std::hypot(points[u].x - points[v].x, points[u].y - points[v].y), v});
    std::sort(near.begin(), near.end());
    std::vector<int> chosen;
    for (std::size_t i = 0; i < near.size() && static_cast<int>(chosen.size()) < k; ++i)
      chosen.push_back(near[i].second);
    for (int v : extra)
      if (v != u) chosen.push_back(v);
    // Never an edge to itself: the last node's own edge (a tour whose last target is u) made
    // the out-of-reach certificate (planner.cpp, may_reach) see a way in to every last target.
    if (target != u) chosen.push_back(target);
    std::sort(chosen.begin(), chosen.end());
    chosen.erase(std::unique(chosen.begin(), chosen.end()), chosen.end());
    for (int v : chosen) {
      out[u].push_back(edges.size());
      edges.push_back({u, v});
      weight.push_back(std::hypot(points[u].x - points[v].x, points[u].y - points[v].y));
    }
  }

 private:
  int threads() const {
    if (options_.threads > 0) return options_.threads;
    return std::max(1u, std::thread::hardware_concurrency());
  }
  /// Evicts a worker's least recently used sets when its cache is over its share, and
  /// harder when the process's resident size nears the budget anyway: the estimate can
  /// be low (lazy-exact construction graphs that outlive an evicted set, the allocator's
  /// per-thread free lists), and the resident size is what the budget promises.
  void keep_within_budget(const motion::Scene& scene) const {
    std::size_t freed = scene.sets().trim(cache_bytes_per_scene_);
    if (static_cast<double>(resident_bytes()) > kResidentAlarm * budget_bytes_)
      freed += scene.sets().trim(scene.sets().cached_bytes() / 3 * 2);  // down to half of it
#ifdef __GLIBC__
    // Hand the freed pages back (glibc keeps them in its arenas otherwise).
    if (freed > 0) malloc_trim(0);
#endif
  }

  const PlanOptions& options_;
  std::vector<const motion::Scene*> scenes_;
  std::vector<std::unique_ptr<motion::Scene>> owned_;
  std::size_t cache_bytes_per_scene_ = 0;
  double budget_bytes_ = 0;
};

}  // namespace revisit::planning::detail
