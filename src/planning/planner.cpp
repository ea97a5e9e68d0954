#include "revisit/planning/planner.h"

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
#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <exception>
#include <limits>
#include <memory>
#include <mutex>
#include <thread>

#include <unistd.h>
#ifdef __GLIBC__
#include <malloc.h>
#endif

#include <mpfr.h>

#include "revisit/core/error.h"
#include "revisit/core/time_limit.h"
#include "revisit/geometry/polygon_ops.h"

namespace revisit::planning {
namespace {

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
std::size_t resident_bytes() {
  std::FILE* f = std::fopen("/proc/self/statm", "r");
  if (!f) return 0;
  unsigned long size = 0, resident = 0;
  const bool ok = std::fscanf(f, "%lu %lu", &size, &resident) == 2;
  std::fclose(f);
  return ok ? resident * static_cast<std::size_t>(sysconf(_SC_PAGESIZE)) : 0;
}

/// Runs job(i, worker) for i in [0, n) on `workers` threads (worker 0 is the calling
/// thread); rethrows the first exception.
void run_parallel(std::size_t n, int workers, const std::function<void(std::size_t, int)>& job) {
  if (n == 0) return;
  workers = std::max(1, std::min<int>(workers, static_cast<int>(n)));
  std::atomic<std::size_t> next{0};
  std::exception_ptr failure;
  std::mutex failure_mutex;
  auto work = [&](int worker) {
    for (std::size_t i; (i = next++) < n;) {
      try {
        check_time_limit();  // --time-limit-s: throws Stopped, rethrown below
        job(i, worker);
      } catch (...) {
        std::lock_guard<std::mutex> lock(failure_mutex);
        if (!failure) failure = std::current_exception();
      }
    }
  };
  std::vector<std::thread> pool;
  // MPFR keeps per-thread caches (of π, for mpfr_cos): freed before each worker ends.
  for (int t = 1; t < workers; ++t)
    pool.emplace_back([&work, t] {
      work(t);
      mpfr_free_cache();
    });
  work(0);
  for (std::thread& t : pool) t.join();
  if (failure) std::rethrow_exception(failure);
}

/// The lazy edge store: candidate edges with optimistic weights (centroid distances), made
/// exact (the distance, or +∞ for no link) the first time the search leaves their source.
///
/// Each worker thread has a Scene of its own: CGAL's polygon sets are not safe to share
/// between threads (an overlay reading a cached set from two threads crashed), so no CGAL
/// object is ever used by two threads at once. Exact results do not depend on which Scene
/// computed them, so the plan is the same whatever the thread count.
class EdgeStore {
 public:
  EdgeStore(const motion::Scene& scene, const PlanOptions& options) : options_(options) {
    scenes_.push_back(&scene);
    for (int t = 1; t < threads(); ++t) {
      owned_.push_back(std::make_unique<motion::Scene>(scene.problem()));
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
    run_parallel(todo.size(), threads(), [&](std::size_t i, int worker) {
      const auto [from, to] = edges[todo[i]];
      // Between two edges no reference into the worker's Scene is held, and no other
      // thread uses it: the one moment its least recently used sets may be evicted.
      keep_within_budget(*scenes_[worker]);
      result[todo[i]] =
          evaluate_edge(*scenes_[worker], from - 1, to - 1, options_, HeadingChoice::FirstThatWorks);
    });
    for (std::size_t e : todo) {
      valid += result[e]->valid;
      if (!result[e]->valid) weight[e] = kInfinity;
    }
    const double seconds = std::chrono::duration<double>(Clock::now() - started).count();
    if (options_.progress && seconds > 1)
      options_.progress(evaluated(), valid, static_cast<int>(edges.size()), seconds);
  }

  /// The plan's legs: the heading with the largest link set (the same edges, so the
  /// search's result stands).
  std::vector<EdgeResult> best_headings(const std::vector<std::size_t>& which) {
    std::vector<EdgeResult> best(which.size());
    run_parallel(which.size(), threads(), [&](std::size_t i, int worker) {
      const auto [from, to] = edges[which[i]];
      best[i] = evaluate_edge(*scenes_[worker], from - 1, to - 1, options_, HeadingChoice::Largest);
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
  /// its k nearest other nodes (the start excluded), the target, and `extra`.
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
    chosen.push_back(target);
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

struct TargetReached {};

/// Evaluates a vertex's out-edges when the search expands it; stops at the target.
class LazyVisitor : public boost::default_astar_visitor {
 public:
  LazyVisitor(EdgeStore* store, Vertex target) : store_(store), target_(target) {}
  void examine_vertex(Vertex u, const Graph&) {
    if (u == target_) throw TargetReached{};
    store_->evaluate(store_->out[u]);
  }

 private:
  EdgeStore* store_;
  Vertex target_;
};

/// Straight distance to the target's centroid: never more than the remaining cost.
class DistanceToTarget : public boost::astar_heuristic<Graph, double> {
 public:
  DistanceToTarget(const std::vector<Vec2>* points, Vertex target) : points_(points), target_(target) {}
  double operator()(Vertex v) const {
    const Vec2 a = (*points_)[v], b = (*points_)[target_];
    return std::hypot(a.x - b.x, a.y - b.y);
  }

 private:
  const std::vector<Vec2>* points_;
  Vertex target_;
};

std::vector<Vec2> vertices_of(const PlainPolygonSet& set) {
  std::vector<Vec2> v;
  for (const PlainPolygon& p : set) v.insert(v.end(), p.outer.begin(), p.outer.end());
  return v;
}

/// Distance from p to the segment ab, and the segment's point nearest to p.
double segment_point_distance(const Vec2& a, const Vec2& b, const Vec2& p, Vec2* closest = nullptr) {
  const double dx = b.x - a.x, dy = b.y - a.y, dd = dx * dx + dy * dy;
  double t = dd > 0 ? ((p.x - a.x) * dx + (p.y - a.y) * dy) / dd : 0;
  t = std::clamp(t, 0.0, 1.0);
  const Vec2 c{a.x + t * dx, a.y + t * dy};
  if (closest) *closest = c;
  return std::hypot(c.x - p.x, c.y - p.y);
}

/// A compass heading (degrees clockwise from North, [0, 360)) from an internal angle in degrees.
double compass_deg(double theta_deg) { return std::fmod(std::fmod(90 - theta_deg, 360) + 360, 360); }

/// Smallest distance between two sets of polygons (0 if they meet), doubles: a report.
double min_distance(const PolygonSet& a, const PolygonSet& b) {
  if (!geometry::intersection(a, b).is_empty()) return 0;
  const PlainPolygonSet pa = geometry::to_plain(a), pb = geometry::to_plain(b);
  double best = kInfinity;
  auto rings = [](const PlainPolygonSet& s) {
    std::vector<std::vector<Vec2>> r;
    for (const PlainPolygon& p : s) {
      r.push_back(p.outer);
      r.insert(r.end(), p.holes.begin(), p.holes.end());
    }
    return r;
  };
  // Between disjoint polygons the closest pair has a vertex of one of them.
  for (const auto& [x, y] : {std::pair{rings(pa), rings(pb)}, std::pair{rings(pb), rings(pa)}})
    for (const auto& rx : x)
      for (const Vec2& v : rx)
        for (const auto& ry : y)
          for (std::size_t i = 0; i < ry.size(); ++i)
            best = std::min(best, segment_point_distance(ry[i], ry[(i + 1) % ry.size()], v));
  return best;
}

/// Distance bounds from the leg's departure region to the goal's detection.
std::array<double, 2> distance_bounds(const motion::Scene& scene, const PolygonSet& from_set, int to,
                                      long cell) {
  std::vector<PolygonSet> inner, outer;
  for (long j : scene.grid().cone_cells(cell)) {
    inner.push_back(scene.sets().slice(to, j).inner);
    outer.push_back(scene.sets().slice(to, j).outer);
  }
  // At the latest when the course enters the goal's inner slice of its cell: within the
  // farthest pair of vertices of the departure region and of the inner slices' hull.
  const std::vector<Vec2> d = vertices_of(geometry::to_plain(from_set));
  const Polygon hull = geometry::convex_hull(geometry::join_all(inner));
  double far = 0;
  for (const Vec2& p : d)
    for (const Point& q : hull.vertices())
      far = std::max(far, std::hypot(p.x - CGAL::to_double(q.x()), p.y - CGAL::to_double(q.y())));
  if (scene.reach().bounded) far = std::min(far, scene.reach().length_m);
  // Not before it enters an outer slice.
  return {min_distance(from_set, geometry::join_all(outer)), far};
}

}  // namespace

Vec2 centroid(const Landmark& l) {
  if (l.is_point()) return l.shape.front();
  double a = 0, cx = 0, cy = 0;
  for (std::size_t i = 0; i < l.shape.size(); ++i) {
    const Vec2 p = l.shape[i], q = l.shape[(i + 1) % l.shape.size()];
    const double c = p.x * q.y - q.x * p.y;
    a += c;
    cx += (p.x + q.x) * c;
    cy += (p.y + q.y) * c;
  }
  return {cx / (3 * a), cy / (3 * a)};
}

EdgeResult evaluate_edge(const motion::Scene& scene, int from, int to, const PlanOptions& options,
                         HeadingChoice choice) {
  EdgeResult best;
  best.from = from;
  best.to = to;
  const std::optional<int> departure = from < 0 ? std::nullopt : std::optional<int>(from);
  auto query = [&](long k) {
    motion::LegQuery q;
    q.from = departure;
    q.to = to;
    q.cell = k;
    q.method = options.method;
    q.relocation_error_m = options.relocation_error_m;
    return q;
  };
  // Candidate headings with an upper bound of their link's area (doubles, cheap).
  std::vector<std::pair<double, long>> candidates;
  for (long k = 0; k < scene.grid().count(); ++k) {
    if (!motion::heading_may_link(scene, departure, to, k)) continue;
    const double bound = motion::link_area_bound(scene, query(k));
    if (bound > 0) candidates.push_back({bound, k});
  }
  // Largest bound first (ties: lowest cell), so the result does not depend on anything
  // but the input.
  std::sort(candidates.begin(), candidates.end(), [](const auto& a, const auto& b) {
    return a.first > b.first || (a.first == b.first && a.second < b.second);
  });
  // Areas compare exactly (CGAL's filtered comparison: intervals first, exact values only
  // when they overlap), so the choice never depends on how far earlier work refined them.
  FT best_area = 0;
  for (const auto& [bound, k] : candidates) {
    check_time_limit();
    // Branch and bound: no remaining heading can beat the best exact area found so far
    // (the bound is inflated a little for rounding; it only decides when to stop).
    if (best.valid && departure && best_area >= FT(bound * (1 + 1e-9))) break;
    motion::LegLink leg = motion::leg_link(scene, query(k));
    if (!departure) {
      // From the start the whole start set must lie in BACKF: the first heading (largest
      // room around the start) that certifies it is taken.
      if (!leg.start_inside) continue;
      best.valid = true;
      best.cell = k;
      break;
    }
    if (leg.departure.is_empty()) continue;
    if (choice == HeadingChoice::FirstThatWorks) {
      best.valid = true;
      best.cell = k;
      best.departure = std::move(leg.departure);
      break;
    }
    const FT area = geometry::area(leg.departure);
    if (!best.valid || area > best_area) {
      best.valid = true;
      best.cell = k;
      best_area = area;
      best.departure = std::move(leg.departure);
    }
  }
  if (best.valid && departure) best.departure_area_m2 = geometry::area_approx(best.departure);
  return best;
}

namespace {

/// The graph of the candidate edges, the node points (0 the start, i + 1 landmark i) and the
/// lazily evaluated edges they share; every search of a plan (one per pair of a tour) reuses
/// the edges evaluated before it.
struct Search {
  Search(const motion::Scene& scene, const PlanOptions& options)
      : scene(scene), options(options), store(scene, options) {}
  const motion::Scene& scene;
  const PlanOptions& options;
  EdgeStore store;
  std::vector<Vec2> points;
  std::vector<int> targets;  ///< target nodes, in the map's order
  Graph graph;

  /// The node path of the cheapest certified chain from `source` to `goal` (A*), or empty;
  /// `distance` gets the cost of every node settled on the way.
  std::vector<int> chain(int source, int goal, std::vector<double>& distance) {
    const std::size_t nodes = points.size();
    std::vector<Vertex> predecessor(nodes);
    distance.assign(nodes, kInfinity);
    bool reached = false;
    try {
      boost::astar_search(graph, Vertex(source), DistanceToTarget(&points, goal),
                          boost::visitor(LazyVisitor(&store, goal))
                              .weight_map(boost::make_iterator_property_map(
                                  store.weight.begin(), boost::get(boost::edge_index, graph)))
                              .predecessor_map(boost::make_iterator_property_map(
                                  predecessor.begin(), boost::get(boost::vertex_index, graph)))
                              .distance_map(boost::make_iterator_property_map(
                                  distance.begin(), boost::get(boost::vertex_index, graph)))
                              .distance_inf(kInfinity));
    } catch (const TargetReached&) {
      reached = true;
    }
    if (!reached || !std::isfinite(distance[goal])) return {};
    std::vector<int> path{goal};
    while (path.back() != source) path.push_back(static_cast<int>(predecessor[path.back()]));
    std::reverse(path.begin(), path.end());
    return path;
  }

  /// A certified quick answer: the target node cannot be reached by any search when no
  /// candidate edge into it has a single heading that may link (a sound necessary condition).
  bool may_reach(int goal) const {
    for (std::size_t u = 0; u < store.out.size(); ++u)
      for (std::size_t e : store.out[u])
        if (store.edges[e].second == goal)
          for (long k = 0; k < scene.grid().count(); ++k) {
            motion::LegQuery q;
            q.from = u == 0 ? std::nullopt : std::optional<int>(static_cast<int>(u) - 1);
            q.to = goal - 1;
            q.cell = k;
            q.method = options.method;
            if (motion::heading_may_link(scene, q.from, q.to, k) && motion::link_area_bound(scene, q) > 0)
              return true;
          }
    return false;
  }

  /// "the target X is out of reach: …": no landmark can see it at any commanded heading.
  std::string out_of_reach(int goal) const {
    int nearest = -1;
    double nearest_d = kInfinity;
    for (int v = 1; v < static_cast<int>(points.size()); ++v) {
      if (v == goal) continue;
      const double d = std::hypot(points[v].x - points[goal].x, points[v].y - points[goal].y);
      if (d < nearest_d) nearest_d = d, nearest = v;
    }
    return "the target " + scene.landmark(goal - 1).id +
           " is out of reach: no landmark (nor the start) can see it at any commanded heading" +
           (nearest > 0 ? " (the nearest landmark, " + scene.landmark(nearest - 1).id + ", is " +
                              std::to_string(static_cast<int>(std::round(nearest_d))) + " m away)"
                        : std::string());
  }

  /// Why a search from the start to `goal` failed, `distance` being what it settled.
  std::string no_chain_reason(int goal, const std::vector<double>& distance, Plan& result) {
    bool start_links = false;
    for (std::size_t e : store.out[0])
      start_links = start_links || (store.result[e] && store.result[e]->valid);
    if (!start_links) {
      std::string reason =
          "the start reaches no landmark: it lies in no candidate landmark's BACKF at any "
          "commanded heading (" +
          std::to_string(store.out[0].size()) + " candidates)";
      if (!options.explain_with_launch || scene.target_count() > 1) return reason;
      // Where it could start instead.
      result.launch = launch_region(scene, options);
      const Vec2 s0 = points[0];
      if (auto nearest = nearest_launch_point(*result.launch, s0)) {
        const Vec2 q = nearest->first;
        const double heading = compass_deg(std::atan2(q.y - s0.y, q.x - s0.x) * 180 / M_PI);
        char buf[200];
        std::snprintf(buf, sizeof buf,
                      "; the nearest launch point is (%.1f, %.1f), %.1f m from the start at heading %.0f deg",
                      q.x, q.y, nearest->second, heading);
        reason += buf;
      } else {
        reason += "; and there is no launch point at this resolution (`revisit launch` shows the search)";
      }
      return reason;
    }
    int reachable = 0, closest = -1;
    double closest_d = kInfinity;
    for (int v = 1; v < static_cast<int>(points.size()); ++v)
      if (std::isfinite(distance[v])) {
        ++reachable;
        const double d = std::hypot(points[v].x - points[goal].x, points[v].y - points[goal].y);
        if (d < closest_d) closest_d = d, closest = v;
      }
    return "no chain of certified links reaches the target " + scene.landmark(goal - 1).id + ": " +
           std::to_string(reachable) + " landmarks are reachable from the start, none links to the target" +
           (closest > 0 ? " (the nearest reachable, " + scene.landmark(closest - 1).id + ", is " +
                              std::to_string(static_cast<int>(std::round(closest_d))) + " m from it)"
                        : std::string());
  }

  /// The legs of a node path, each at the heading with the largest link set.
  void add_legs(const std::vector<int>& path, Plan& result) {
    std::vector<std::size_t> path_edges;
    for (std::size_t i = 0; i + 1 < path.size(); ++i)
      path_edges.push_back(
          *std::find_if(store.out[path[i]].begin(), store.out[path[i]].end(),
                        [&](std::size_t x) { return store.edges[x].second == path[i + 1]; }));
    const std::vector<EdgeResult> best = store.best_headings(path_edges);
    const double v = scene.map().motion.speed_mps, ev = scene.map().motion.speed_error;
    for (std::size_t i = 0; i + 1 < path.size(); ++i) {
      const int u = path[i], w = path[i + 1];
      const EdgeResult& r = best[i];
      if (!r.valid) throw Error("internal: a valid edge lost its link when re-evaluated");
      Leg leg;
      leg.from = u - 1;
      leg.to = w - 1;
      leg.cell = r.cell;
      const double theta = scene.grid().commanded_deg(r.cell).get_d();
      leg.heading_deg = compass_deg(theta);
      leg.departure = r.departure;
      if (u != 0) leg.written_departure = geometry::to_plain_inside(r.departure);
      leg.departure_area_m2 = u == 0 ? 0 : r.departure_area_m2;
      PolygonSet from_set = u == 0 ? scene.start_outer() : r.departure;
      if (from_set.is_empty()) {
        const Point s = scene.start_point();
        from_set = PolygonSet(geometry::box_polygon(s.x(), s.y(), s.x() + FT(1e-6), s.y() + FT(1e-6)));
      }
      // Bounds rounded outward to a millimetre and a millisecond: still bounds, and the last
      // bits of the doubles they come from (which may depend on earlier exact work) vanish.
      const std::array<double, 2> d = distance_bounds(scene, from_set, leg.to, leg.cell);
      leg.distance_m = {std::floor(d[0] * 1e3) / 1e3, std::ceil(d[1] * 1e3) / 1e3};
      leg.duration_s = {std::floor(leg.distance_m[0] / (v * (1 + ev)) * 1e3) / 1e3,
                        std::ceil(leg.distance_m[1] / (v * (1 - ev)) * 1e3) / 1e3};
      result.cost_m += std::hypot(points[u].x - points[w].x, points[u].y - points[w].y);
      result.legs.push_back(std::move(leg));
    }
  }

  void record_edges(Plan& result) const {
    result.candidate_edges = static_cast<int>(store.edges.size());
    result.evaluated_edges = store.evaluated();
    result.edges.clear();
    for (std::size_t e = 0; e < store.edges.size(); ++e)
      if (store.result[e]) result.edges.push_back(*store.result[e]);
  }
};

/// The visiting order of a tour (indices into the targets) that minimises the total chain
/// cost, cost[0][j + 1] from the start and cost[i + 1][j + 1] between targets: exact over
/// all orders (dynamic programming over subsets) up to 8 targets; beyond, nearest neighbour
/// then 2-opt (a heuristic: not always the cheapest). Empty if no order has a finite cost.
std::vector<int> tour_order(const std::vector<std::vector<double>>& cost) {
  const int m = static_cast<int>(cost.size()) - 1;
  auto total = [&](const std::vector<int>& order) {
    double c = 0;
    int from = 0;
    for (int t : order) c += cost[from][t + 1], from = t + 1;
    return c;
  };
  std::vector<int> order;
  if (m <= 8) {
    const int full = (1 << m) - 1;
    std::vector<std::vector<double>> best(full + 1, std::vector<double>(m, kInfinity));
    std::vector<std::vector<int>> previous(full + 1, std::vector<int>(m, -1));
    for (int j = 0; j < m; ++j) best[1 << j][j] = cost[0][j + 1];
    for (int mask = 1; mask <= full; ++mask)
      for (int j = 0; j < m; ++j) {
        if (!(mask & (1 << j)) || !std::isfinite(best[mask][j])) continue;
        for (int k = 0; k < m; ++k) {
          if (mask & (1 << k)) continue;
          const double c = best[mask][j] + cost[j + 1][k + 1];
          if (c < best[mask | (1 << k)][k]) best[mask | (1 << k)][k] = c, previous[mask | (1 << k)][k] = j;
        }
      }
    int last = -1;
    for (int j = 0; j < m; ++j)
      if (std::isfinite(best[full][j]) && (last < 0 || best[full][j] < best[full][last])) last = j;
    if (last < 0) return {};
    for (int mask = full, j = last; j >= 0;) {
      order.push_back(j);
      const int p = previous[mask][j];
      mask &= ~(1 << j);
      j = p;
    }
    std::reverse(order.begin(), order.end());
    return order;
  }
  std::vector<bool> used(m, false);
  for (int from = 0, step = 0; step < m; ++step) {
    int next = -1;
    for (int j = 0; j < m; ++j)
      if (!used[j] && std::isfinite(cost[from][j + 1]) &&
          (next < 0 || cost[from][j + 1] < cost[from][next + 1]))
        next = j;
    if (next < 0) return {};
    used[next] = true;
    order.push_back(next);
    from = next + 1;
  }
  for (bool better = true; better;) {
    better = false;
    for (int i = 0; i < m; ++i)
      for (int j = i + 1; j < m; ++j) {
        std::vector<int> o = order;
        std::reverse(o.begin() + i, o.begin() + j + 1);
        if (total(o) < total(order) - 1e-9) order = o, better = true;
      }
  }
  return order;
}

}  // namespace

Plan plan(const motion::Scene& scene, const PlanOptions& options) {
  if (options.k < 1) throw Error("--k: must be at least 1");
  const int n = scene.landmark_count();
  Search search(scene, options);
  std::vector<Vec2>& points = search.points;
  points.resize(n + 1);
  points[0] = scene.map().start.shape.size() == 1 ? scene.map().start.shape.front()
                                                  : centroid(Landmark{"start", scene.map().start.shape, 0});
  for (int i = 0; i < n; ++i) points[i + 1] = centroid(scene.landmark(i));
  for (int t = 0; t < scene.target_count(); ++t) search.targets.push_back(scene.target_index(t) + 1);
  const bool tour = scene.target_count() > 1;

  EdgeStore& store = search.store;
  store.out.resize(n + 1);
  // The start also considers every landmark whose launch box holds it: a point of the
  // launch region gets its first leg whatever K.
  const std::array<double, 4> start_box = *geometry::bounding_box(scene.start_guard());
  std::vector<int> launchable;
  for (int i = 0; i < n; ++i) {
    const std::array<double, 4> b = scene.bounds().launch_box(i);
    if (b[0] <= start_box[0] && b[1] <= start_box[1] && start_box[2] <= b[2] && start_box[3] <= b[3])
      launchable.push_back(i + 1);
  }
  for (int u = 0; u < n + 1; ++u) {
    if (!tour && u == n) continue;            // one target: the search ends there
    std::vector<int> extra = search.targets;  // every target is a candidate of every node
    if (u == 0) extra.insert(extra.end(), launchable.begin(), launchable.end());
    store.add_candidates(u, points, options.k, extra);
  }
  store.result.resize(store.edges.size());

  Plan result;
  for (int t : search.targets)
    if (!search.may_reach(t)) {
      result.candidate_edges = static_cast<int>(store.edges.size());
      result.reason = search.out_of_reach(t);
      return result;
    }

  search.graph = Graph(n + 1);
  for (std::size_t e = 0; e < store.edges.size(); ++e)
    boost::add_edge(store.edges[e].first, store.edges[e].second, e, search.graph);
  if (options.full_graph) {
    std::vector<std::size_t> all(store.edges.size());
    for (std::size_t e = 0; e < all.size(); ++e) all[e] = e;
    store.evaluate(all);
  }

  if (!tour) {
    std::vector<double> distance;
    const std::vector<int> path = search.chain(0, n, distance);
    search.record_edges(result);
    if (path.empty()) {
      result.reason = search.no_chain_reason(n, distance, result);
      return result;
    }
    search.add_legs(path, result);
    result.tour = {n - 1};
    search.record_edges(result);
    result.status = PlanStatus::Found;
    return result;
  }

  // A tour: the certified chain between every pair (start → target, target → target), then
  // the order of least total cost (or the map's, with in_order).
  const int m = scene.target_count();
  std::vector<std::vector<double>> cost(m + 1, std::vector<double>(m + 1, kInfinity));
  std::vector<std::vector<std::vector<int>>> paths(m + 1, std::vector<std::vector<int>>(m + 1));
  std::vector<std::vector<double>> settled(m + 1);  // what each search from the start settled
  for (int i = 0; i <= m; ++i) {
    const int source = i == 0 ? 0 : search.targets[i - 1];
    for (int j = 1; j <= m; ++j) {
      if (j == i) continue;
      // With in_order only consecutive pairs matter.
      if (options.in_order && j != i + 1) continue;
      std::vector<double> distance;
      paths[i][j] = search.chain(source, search.targets[j - 1], distance);
      if (!paths[i][j].empty()) cost[i][j] = distance[search.targets[j - 1]];
      if (i == 0) settled[j] = distance;
    }
  }
  std::vector<int> order;
  if (options.in_order) {
    for (int j = 0; j < m; ++j) order.push_back(j);
    double c = 0;
    for (int j = 0, from = 0; j < m; ++j) c += cost[from][j + 1], from = j + 1;
    if (!std::isfinite(c)) order.clear();
  } else {
    order = tour_order(cost);
  }
  search.record_edges(result);
  if (order.empty()) {
    // Name what fails: a target that no chain reaches from the start or any other target.
    for (int j = 1; j <= m; ++j) {
      bool into = false;
      for (int i = 0; i <= m; ++i) into = into || std::isfinite(cost[i][j]);
      if (!into && !options.in_order) {
        result.reason = "no chain of certified links reaches the target " +
                        scene.landmark(search.targets[j - 1] - 1).id +
                        ", from the start or from any other target";
        return result;
      }
    }
    bool from_start = false;
    for (int j = 1; j <= m; ++j) from_start = from_start || std::isfinite(cost[0][j]);
    if (!from_start) {
      result.reason = search.no_chain_reason(search.targets[0], settled[1], result);
      return result;
    }
    if (options.in_order) {
      for (int j = 0, from = 0; j < m; ++j) {
        if (!std::isfinite(cost[from][j + 1])) {
          result.reason =
              "the map's order fails: no chain of certified links from " +
              (from == 0 ? std::string("the start") : scene.landmark(search.targets[from - 1] - 1).id) +
              " to the target " + scene.landmark(search.targets[j] - 1).id +
              " (without --in-order the planner may choose another order)";
          return result;
        }
        from = j + 1;
      }
    }
    result.reason = "no order of the " + std::to_string(m) + " targets is linked by certified chains";
    return result;
  }
  for (int from = 0, idx = 0; idx < m; ++idx) {
    const int j = order[static_cast<std::size_t>(idx)] + 1;
    search.add_legs(paths[from][j], result);
    result.tour.push_back(search.targets[j - 1] - 1);
    from = j;
  }
  search.record_edges(result);
  result.status = PlanStatus::Found;
  return result;
}

namespace {

/// Evaluates a node's in-edges when the backward search reaches it.
class LazyBackwardVisitor : public boost::default_dijkstra_visitor {
 public:
  LazyBackwardVisitor(EdgeStore* store, const std::vector<std::vector<std::size_t>>* in)
      : store_(store), in_(in) {}
  void examine_vertex(Vertex v, const Graph&) { store_->evaluate((*in_)[v]); }

 private:
  EdgeStore* store_;
  const std::vector<std::vector<std::size_t>>* in_;
};

}  // namespace

LaunchRegion launch_region(const motion::Scene& scene, const PlanOptions& options) {
  if (options.k < 1) throw Error("--k: must be at least 1");
  if (scene.target_count() > 1)
    throw Error(scene.map().source +
                ": targets: the launch region is computed for one target, and this map is a tour of " +
                std::to_string(scene.target_count()) +
                " targets; give a map with \"target\" (e.g. the tour's first target)");
  const int n = scene.landmark_count();
  const int target = n;  // node numbering as in plan(): 0 the start (unused here), i + 1 landmark i
  std::vector<Vec2> points(n + 1);
  points[0] = scene.map().start.shape.front();
  for (int i = 0; i < n; ++i) points[i + 1] = centroid(scene.landmark(i));

  // Backward from the target over the same candidate edges as a forward search from any
  // landmark, evaluated lazily: a Dijkstra search on the reversed graph whose vertices
  // evaluate their in-edges when they are examined (before their weights are read).
  PlanOptions backward = options;
  backward.progress = nullptr;  // the progress callback reports the second stage
  EdgeStore store(scene, backward);
  store.out.resize(n + 1);
  for (int u = 1; u < n; ++u) store.add_candidates(u, points, options.k);
  store.result.resize(store.edges.size());
  std::vector<std::vector<std::size_t>> in(n + 1);
  Graph reversed(n + 1);
  for (std::size_t e = 0; e < store.edges.size(); ++e) {
    in[store.edges[e].second].push_back(e);
    boost::add_edge(store.edges[e].second, store.edges[e].first, e, reversed);
  }
  std::vector<double> cost(n + 1, kInfinity);
  boost::dijkstra_shortest_paths(reversed, Vertex(target),
                                 boost::visitor(LazyBackwardVisitor(&store, &in))
                                     .weight_map(boost::make_iterator_property_map(
                                         store.weight.begin(), boost::get(boost::edge_index, reversed)))
                                     .distance_map(boost::make_iterator_property_map(
                                         cost.begin(), boost::get(boost::vertex_index, reversed)))
                                     .distance_inf(kInfinity));

  LaunchRegion region;
  region.evaluated_edges = store.evaluated();
  // Every (reachable landmark, commanded heading): the first leg's BACKF over the landmark's
  // launch box, in parallel on the workers' Scenes.
  std::vector<std::pair<int, long>> jobs;
  for (int v = 1; v <= n; ++v) {
    if (!std::isfinite(cost[v])) continue;
    ++region.reachable_landmarks;
    for (long k = 0; k < scene.grid().count(); ++k) jobs.push_back({v - 1, k});
  }
  std::vector<std::optional<LaunchPart>> found(jobs.size());
  std::atomic<int> done{0}, non_empty{0};
  const Clock::time_point started = Clock::now();
  std::mutex progress_mutex;
  double reported = 0;
  store.run(jobs.size(), [&](std::size_t i, const motion::Scene& s) {
    const auto [landmark, cell] = jobs[i];
    motion::LegQuery q;
    q.to = landmark;
    q.cell = cell;
    q.method = options.method;
    q.launch_box = s.bounds().launch_box(landmark);
    const motion::LegLink leg = motion::leg_link(s, q);
    // A point start x passes the planner's check when its margin square lies in BACKF:
    // exactly the points of BACKF eroded by that square.
    PolygonSet part = leg.backf.is_empty() ? PolygonSet() : geometry::erode_square(leg.backf, s.margin_m());
    if (!part.is_empty()) {
      LaunchPart p;
      p.landmark = landmark;
      p.cell = cell;
      const double theta = s.grid().commanded_deg(cell).get_d();
      p.heading_deg = compass_deg(theta);
      p.cost_m = cost[landmark + 1];
      p.written = geometry::to_plain_inside(part);
      p.region = std::move(part);
      found[i] = std::move(p);
      ++non_empty;
    }
    ++done;
    const double seconds = std::chrono::duration<double>(Clock::now() - started).count();
    std::lock_guard<std::mutex> lock(progress_mutex);
    if (options.progress && seconds > 1 && seconds - reported >= 0.5) {
      reported = seconds;
      options.progress(done, non_empty, static_cast<int>(jobs.size()), seconds);
    }
  });
  std::vector<const PolygonSet*> sets;
  for (std::optional<LaunchPart>& p : found)
    if (p) region.parts.push_back(std::move(*p));
  for (const LaunchPart& p : region.parts) sets.push_back(&p.region);
  if (!sets.empty()) {
    const PolygonSet all = geometry::join_all(sets);
    region.area_m2 = geometry::area_approx(all);
    region.outline = geometry::to_plain(all);
  }
  return region;
}

std::optional<std::pair<Vec2, double>> nearest_launch_point(const LaunchRegion& region, const Vec2& p) {
  std::optional<std::pair<Vec2, double>> best;
  for (const LaunchPart& part : region.parts) {
    // Inside a part: the start itself (distance 0).
    if (geometry::locate(part.region, geometry::exact_point(p)) == Certainty::Inside)
      return std::pair{p, 0.0};
    // Outside every part, the nearest point lies on a ring of one (a hole's when p is in it).
    for (const PlainPolygon& poly : part.written) {
      std::vector<const std::vector<Vec2>*> rings{&poly.outer};
      for (const auto& h : poly.holes) rings.push_back(&h);
      for (const std::vector<Vec2>* ring : rings)
        for (std::size_t i = 0; i < ring->size(); ++i) {
          Vec2 c;
          const double d = segment_point_distance((*ring)[i], (*ring)[(i + 1) % ring->size()], p, &c);
          if (!best || d < best->second) best = std::pair{c, d};
        }
    }
  }
  return best;
}

}  // namespace revisit::planning
