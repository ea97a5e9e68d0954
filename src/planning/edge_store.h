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
#include <condition_variable>
#include <deque>
#include <functional>
#include <limits>
#include <memory>
#include <mutex>
#include <optional>
#include <thread>
#include <utility>
#include <vector>
#ifdef __GLIBC__
#include <malloc.h>
#endif

#include "revisit/core/error.h"
#include "revisit/core/plain_geometry.h"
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

/// Jobs that may queue more jobs while they run, each run by one worker on its own Scene
/// (EdgeStore::run): a worker takes the oldest job queued, waits while none is queued but
/// some still run (they may queue more), and stops when none is queued and none runs. Where
/// run_parallel needs every job known at its start, this lets a stage begin on what an
/// earlier one has finished, so that no worker waits at a stage's end.
class JobQueue {
 public:
  using Job = std::function<void(const motion::Scene&, int worker)>;
  void push(Job job);
  /// Queues `job` ahead of every job waiting: for work that ends what is already begun.
  void push_first(Job job);

 private:
  friend class EdgeStore;
  /// A worker's loop until the queue is done (or a job failed), `before_each` job.
  void work(const motion::Scene& scene, int worker, const std::function<void()>& before_each);

  std::mutex mutex_;
  std::condition_variable changed_;
  std::deque<Job> jobs_;
  int running_ = 0;
  bool failed_ = false;
};

/// evaluate_edge(…, HeadingChoice::FirstThatWorks) with the candidate headings shared out
/// among the Scenes of several workers (scenes[w] is used by worker w alone): the same result,
/// whatever the thread count and the timing.
EdgeResult first_heading_that_works(const std::vector<const motion::Scene*>& scenes, int from, int to,
                                    const PlanOptions& options);

/// A vertex of the landmark graph: the start or a landmark. The one place where its
/// numberings meet: Boost.Graph's vertex() (0 the start, i + 1 landmark i, split vertices
/// after them), the public results' index() (EdgeResult, Leg, evaluate_edge: −1 the start)
/// and motion's departure() (LegQuery::from: nothing for the start).
class Node {
 public:
  static Node start() { return Node(0); }
  static Node landmark(int i) { return Node(static_cast<Vertex>(i) + 1); }
  /// The node of a graph vertex below EdgeStore::node_count() (split vertices are no nodes).
  static Node of_vertex(Vertex v) { return Node(v); }

  bool is_start() const { return vertex_ == 0; }
  /// The landmark's Scene index.
  int landmark() const {
    if (is_start()) throw InternalError("the start node has no landmark index");
    return index();
  }
  /// −1 for the start, else the landmark's Scene index.
  int index() const { return static_cast<int>(vertex_) - 1; }
  /// Nothing for the start, else the landmark's Scene index.
  std::optional<int> departure() const { return is_start() ? std::nullopt : std::optional<int>(index()); }
  Vertex vertex() const { return vertex_; }

  bool operator==(const Node& other) const { return vertex_ == other.vertex_; }
  bool operator!=(const Node& other) const { return vertex_ != other.vertex_; }
  /// The graph's order: the start, then the landmarks by index.
  bool operator<(const Node& other) const { return vertex_ < other.vertex_; }

 private:
  explicit Node(Vertex v) : vertex_(v) {}
  Vertex vertex_;
};

/// A candidate edge of the landmark graph.
struct CandidateEdge {
  Node from;
  Node to;
};

/// The candidate graph and its lazily evaluated edges: candidate edges with optimistic
/// weights (centroid distances), made exact (the distance, or +∞ for no link) the first time
/// a search reaches them. The one builder of the candidate graph, for plan (forward, from the
/// start) and launch_region (backward, to the target, from every landmark).
///
/// Each worker thread has a Scene of its own: CGAL's polygon sets are not safe to share
/// between threads (an overlay writes into its operands: one reading a cached set from two
/// threads crashed), so no CGAL object is used by two threads at once, except the point
/// landmarks' prototypes, which the workers' Scenes share and only copy (PrototypeSets).
/// Exact results do not depend on which Scene computed them, so the plan is the same whatever
/// the thread count.
class EdgeStore {
 public:
  /// Which nodes have candidate edges out of them: the landmarks always, the start only for
  /// a search from it (the launch region's backward search never reaches the start).
  enum class Sources { StartAndLandmarks, LandmarksOnly };

  /// The candidate graph of `scene`: every source node's K nearest landmarks and every
  /// target, and for the start also every landmark whose launch box holds it (so a point
  /// start in the launch region gets its first leg whatever K). With one target no edge
  /// leaves it: every search ends there.
  EdgeStore(const motion::Scene& scene, const PlanOptions& options, Sources sources);

  /// The start and the landmarks: graph vertices [0, node_count()).
  std::size_t node_count() const { return points_.size(); }
  /// A node's point: its centroid.
  const Vec2& point(Node u) const { return points_[u.vertex()]; }
  /// The centroid distance of two nodes: a candidate edge's optimistic weight.
  double distance(Node u, Node v) const {
    const Vec2 &a = point(u), &b = point(v);
    return std::hypot(a.x - b.x, a.y - b.y);
  }
  /// The target nodes, in the map's order.
  const std::vector<Node>& targets() const { return targets_; }

  std::size_t edge_count() const { return edges_.size(); }
  const CandidateEdge& edge(std::size_t e) const { return edges_[e]; }
  /// Node u's candidate edges (indices), by increasing index of their end.
  const std::vector<std::size_t>& out(Node u) const { return out_[u.vertex()]; }
  /// The index of the candidate edge u → v (it must be one).
  std::size_t edge_between(Node u, Node v) const {
    for (std::size_t e : out(u))
      if (edges_[e].to == v) return e;
    throw InternalError("a chain uses an edge that is not a candidate");
  }
  /// Per edge: its centroid distance, or +∞ once it is known not to link. A search's weight
  /// map reads it while evaluate() updates it.
  const std::vector<double>& weights() const { return weight_; }
  /// The edge's evaluation (FirstThatWorks), once evaluated.
  const std::optional<EdgeResult>& result(std::size_t e) const { return result_[e]; }
  int evaluated() const {
    return static_cast<int>(
        std::count_if(result_.begin(), result_.end(), [](const auto& r) { return r.has_value(); }));
  }

  /// The search only needs to know which edges are valid (their cost is the centroid
  /// distance), so any working heading will do there.
  void evaluate(const std::vector<std::size_t>& which) { evaluate(which, std::nullopt); }
  /// The same on one worker's Scene alone, from a job that worker runs (run(JobQueue&)).
  void evaluate_on(int worker, const std::vector<std::size_t>& which) { evaluate(which, worker); }

  /// The plan's legs: the heading with the largest link set, or with the clearance a
  /// relocation wants (the same edges, so the search's result stands).
  std::vector<EdgeResult> best_headings(const std::vector<std::size_t>& which) {
    std::vector<EdgeResult> best(which.size());
    run_parallel(which.size(), threads(), [&](std::size_t i, int worker) {
      const CandidateEdge& edge = edges_[which[i]];
      keep_within_budget(*scenes_[worker]);
      // The search's result of the edge saves the headings before it (and its own).
      const EdgeResult* known = result_[which[i]] ? &*result_[which[i]] : nullptr;
      best[i] = evaluate_edge(*scenes_[worker], edge.from.index(), edge.to.landmark(), options_,
                              HeadingChoice::Largest, known);
    });
    return best;
  }

  /// Runs the queue's jobs on the worker threads, each with its worker's Scene. With
  /// `release`, a worker that finds no more work empties its Scene's cache: for a caller that
  /// needs none of the sets afterwards, so that they are freed in parallel, not one after
  /// another when the Scenes end (a tenth of a second after a launch region on the default map).
  void run(JobQueue& queue, bool release) {
    run_parallel(scenes_.size(), threads(), [&](std::size_t, int worker) {
      const motion::Scene& scene = *scenes_[worker];
      queue.work(scene, worker, [&] { keep_within_budget(scene); });
      if (release) scene.sets().trim(0);
    });
  }

 private:
  /// evaluate(), on all the workers or on `alone`'s Scene only.
  void evaluate(const std::vector<std::size_t>& which, std::optional<int> alone) {
    std::vector<std::size_t> todo;
    for (std::size_t e : which)
      if (!result_[e]) todo.push_back(e);
    auto evaluate_one = [&](std::size_t e, int worker) {
      // Between two edges no reference into the worker's Scene is held, and no other
      // thread uses it: the one moment its least recently used sets may be evicted.
      keep_within_budget(*scenes_[worker]);
      const CandidateEdge& edge = edges_[e];
      result_[e] = evaluate_edge(*scenes_[worker], edge.from.index(), edge.to.landmark(), options_,
                                 HeadingChoice::FirstThatWorks);
    };
    if (alone) {
      for (std::size_t e : todo) evaluate_one(e, *alone);
    } else if (todo.size() == 1 && scenes_.size() > 1) {
      // One edge (as the search asks): its headings are shared out among the workers.
      for (const motion::Scene* scene : scenes_) keep_within_budget(*scene);
      const CandidateEdge& edge = edges_[todo.front()];
      result_[todo.front()] =
          first_heading_that_works(scenes_, edge.from.index(), edge.to.landmark(), options_);
    } else {
      run_parallel(todo.size(), threads(), [&](std::size_t i, int worker) { evaluate_one(todo[i], worker); });
    }
    for (std::size_t e : todo) {
      valid_ += result_[e]->valid;
      if (!result_[e]->valid) weight_[e] = kInfinity;
    }
    const double seconds = std::chrono::duration<double>(Clock::now() - started_).count();
    if (options_.progress && seconds > 1)
      options_.progress(evaluated(), valid_, static_cast<int>(edges_.size()), seconds);
  }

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

  /// Adds the candidate edges of node u: its k nearest landmarks and `extra`, never u itself.
  void add_candidates(Node u, int k, const std::vector<Node>& extra);

  const PlanOptions& options_;
  std::vector<Vec2> points_;  ///< per node (Node::vertex())
  std::vector<Node> targets_;
  std::vector<CandidateEdge> edges_;
  std::vector<double> weight_;
  std::vector<std::optional<EdgeResult>> result_;
  std::vector<std::vector<std::size_t>> out_;  ///< per node: its candidate edge indices
  int valid_ = 0;
  Clock::time_point started_ = Clock::now();
  std::vector<const motion::Scene*> scenes_;
  std::vector<std::unique_ptr<motion::Scene>> owned_;
  std::size_t cache_bytes_per_scene_ = 0;
  double budget_bytes_ = 0;
};

}  // namespace revisit::planning::detail
