#include "revisit/planning/planner.h"

#include <boost/graph/adjacency_list.hpp>
#include <boost/graph/astar_search.hpp>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cmath>
#include <exception>
#include <limits>
#include <memory>
#include <mutex>
#include <thread>

#include <unistd.h>
#ifdef __GLIBC__
#include <malloc.h>
#endif

#include "revisit/core/error.h"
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
        job(i, worker);
      } catch (...) {
        std::lock_guard<std::mutex> lock(failure_mutex);
        if (!failure) failure = std::current_exception();
      }
    }
  };
  std::vector<std::thread> pool;
  for (int t = 1; t < workers; ++t) pool.emplace_back(work, t);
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
      owned_.push_back(std::make_unique<motion::Scene>(scene.map(), scene.grid(), scene.tol_m(), scene.margin_m()));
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
      result[todo[i]] = evaluate_edge(*scenes_[worker], from - 1, to - 1, options_, HeadingChoice::FirstThatWorks);
    });
    for (std::size_t e : todo) {
      valid += result[e]->valid;
      if (!result[e]->valid) weight[e] = kInfinity;
    }
    const double seconds = std::chrono::duration<double>(Clock::now() - started).count();
    if (options_.progress && seconds > 1) options_.progress(evaluated(), valid, seconds);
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
    return static_cast<int>(std::count_if(result.begin(), result.end(), [](const auto& r) { return r.has_value(); }));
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
    std::size_t freed = scene.trim_caches(cache_bytes_per_scene_);
    if (static_cast<double>(resident_bytes()) > kResidentAlarm * budget_bytes_)
      freed += scene.trim_caches(scene.cached_bytes() / 3 * 2);  // down to half of it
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

double segment_point_distance(const Vec2& a, const Vec2& b, const Vec2& p) {
  const double dx = b.x - a.x, dy = b.y - a.y, dd = dx * dx + dy * dy;
  double t = dd > 0 ? ((p.x - a.x) * dx + (p.y - a.y) * dy) / dd : 0;
  t = std::clamp(t, 0.0, 1.0);
  return std::hypot(a.x + t * dx - p.x, a.y + t * dy - p.y);
}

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
std::array<double, 2> distance_bounds(const motion::Scene& scene, const PolygonSet& from_set, int to, long cell) {
  std::vector<PolygonSet> inner, outer;
  for (long j : scene.grid().cone_cells(cell)) {
    inner.push_back(scene.slice(to, j).inner);
    outer.push_back(scene.slice(to, j).outer);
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
  std::sort(candidates.begin(), candidates.end(),
            [](const auto& a, const auto& b) { return a.first > b.first || (a.first == b.first && a.second < b.second); });
  // Areas compare exactly (CGAL's filtered comparison: intervals first, exact values only
  // when they overlap), so the choice never depends on how far earlier work refined them.
  FT best_area = 0;
  for (const auto& [bound, k] : candidates) {
    // Branch and bound: no remaining heading can beat the best exact area found so far
    // (the bound is inflated a little for rounding; it only decides when to stop).
    if (best.valid && departure && best_area >= FT(bound * (1 + 1e-9))) break;
    motion::LegSets leg = motion::compute_leg(scene, query(k));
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

Plan plan(const motion::Scene& scene, const PlanOptions& options) {
  if (options.k < 1) throw Error("--k: must be at least 1");
  const int n = scene.landmark_count();
  const int target = n;  // node of the target (scene index n − 1)
  std::vector<Vec2> points(n + 1);
  points[0] = scene.map().start.shape.size() == 1 ? scene.map().start.shape.front()
                                                  : centroid(Landmark{"start", scene.map().start.shape, 0});
  for (int i = 0; i < n; ++i) points[i + 1] = centroid(scene.landmark(i));

  EdgeStore store(scene, options);
  store.out.resize(n + 1);
  for (int u = 0; u < n + 1; ++u) {
    if (u == target) continue;  // the search ends there
    std::vector<std::pair<double, int>> near;
    for (int v = 1; v <= n; ++v)
      if (v != u) near.push_back({std::hypot(points[u].x - points[v].x, points[u].y - points[v].y), v});
    std::sort(near.begin(), near.end());
    std::vector<int> chosen;
    for (std::size_t i = 0; i < near.size() && static_cast<int>(chosen.size()) < options.k; ++i)
      chosen.push_back(near[i].second);
    if (std::find(chosen.begin(), chosen.end(), target) == chosen.end()) chosen.push_back(target);
    for (int v : chosen) {
      store.out[u].push_back(store.edges.size());
      store.edges.push_back({u, v});
      store.weight.push_back(std::hypot(points[u].x - points[v].x, points[u].y - points[v].y));
    }
  }
  store.result.resize(store.edges.size());

  // A certified quick answer: when no candidate edge into the target has a single heading
  // that may link (a sound geometric necessary condition), no search can reach it.
  bool target_reachable = false;
  for (int u = 0; u < n + 1 && !target_reachable; ++u)
    for (std::size_t e : store.out[u])
      if (store.edges[e].second == target)
        for (long k = 0; k < scene.grid().count() && !target_reachable; ++k) {
          motion::LegQuery q;
          q.from = u == 0 ? std::nullopt : std::optional<int>(u - 1);
          q.to = n - 1;
          q.cell = k;
          q.method = options.method;
          target_reachable = motion::heading_may_link(scene, q.from, q.to, k) && motion::link_area_bound(scene, q) > 0;
        }
  if (!target_reachable) {
    Plan none;
    none.candidate_edges = static_cast<int>(store.edges.size());
    int nearest = -1;
    double nearest_d = kInfinity;
    for (int v = 1; v < n; ++v) {
      const double d = std::hypot(points[v].x - points[target].x, points[v].y - points[target].y);
      if (d < nearest_d) nearest_d = d, nearest = v;
    }
    none.reason = "the target is out of reach: no landmark (nor the start) can see it at any commanded heading" +
                  (nearest > 0 ? " (the nearest landmark, " + scene.landmark(nearest - 1).id + ", is " +
                                     std::to_string(static_cast<int>(std::round(nearest_d))) + " m away)"
                               : std::string());
    return none;
  }

  Graph g(n + 1);
  for (std::size_t e = 0; e < store.edges.size(); ++e)
    boost::add_edge(store.edges[e].first, store.edges[e].second, e, g);
  if (options.full_graph) {
    std::vector<std::size_t> all(store.edges.size());
    for (std::size_t e = 0; e < all.size(); ++e) all[e] = e;
    store.evaluate(all);
  }

  std::vector<Vertex> predecessor(n + 1);
  std::vector<double> distance(n + 1, kInfinity);
  bool reached = false;
  try {
    boost::astar_search(
        g, Vertex(0), DistanceToTarget(&points, target),
        boost::visitor(LazyVisitor(&store, target))
            .weight_map(boost::make_iterator_property_map(store.weight.begin(), boost::get(boost::edge_index, g)))
            .predecessor_map(boost::make_iterator_property_map(predecessor.begin(), boost::get(boost::vertex_index, g)))
            .distance_map(boost::make_iterator_property_map(distance.begin(), boost::get(boost::vertex_index, g)))
            .distance_inf(kInfinity));
  } catch (const TargetReached&) {
    reached = true;
  }

  Plan result;
  result.candidate_edges = static_cast<int>(store.edges.size());
  result.evaluated_edges = store.evaluated();
  for (std::size_t e = 0; e < store.edges.size(); ++e)
    if (store.result[e]) result.edges.push_back(*store.result[e]);

  if (!reached || !std::isfinite(distance[target])) {
    result.status = PlanStatus::NoPlan;
    bool start_links = false;
    for (std::size_t e : store.out[0]) start_links = start_links || (store.result[e] && store.result[e]->valid);
    if (!start_links) {
      result.reason = "the start reaches no landmark: it lies in no candidate landmark's BACKF at any "
                      "commanded heading (" + std::to_string(store.out[0].size()) + " candidates)";
    } else {
      int reachable = 0, closest = -1;
      double closest_d = kInfinity;
      for (int v = 1; v <= n; ++v)
        if (std::isfinite(distance[v])) {
          ++reachable;
          const double d = std::hypot(points[v].x - points[target].x, points[v].y - points[target].y);
          if (d < closest_d) closest_d = d, closest = v;
        }
      result.reason = "no chain of certified links reaches the target: " + std::to_string(reachable) +
                      " landmarks are reachable from the start, none links to the target" +
                      (closest > 0 ? " (the nearest reachable, " + scene.landmark(closest - 1).id + ", is " +
                                         std::to_string(static_cast<int>(std::round(closest_d))) + " m from it)"
                                   : std::string());
    }
    return result;
  }

  std::vector<int> path{target};
  while (path.back() != 0) path.push_back(static_cast<int>(predecessor[path.back()]));
  std::reverse(path.begin(), path.end());
  std::vector<std::size_t> path_edges;
  for (std::size_t i = 0; i + 1 < path.size(); ++i)
    path_edges.push_back(*std::find_if(store.out[path[i]].begin(), store.out[path[i]].end(),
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
    leg.heading_deg = std::fmod(std::fmod(90 - theta, 360) + 360, 360);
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
  result.status = PlanStatus::Found;
  return result;
}

}  // namespace revisit::planning
