// The launch region (DESIGN.md §10): a backward search from the target over certified links,
// then every first leg's BACKF over each reachable landmark's launch box.
#include <atomic>
#include <mutex>

#include "distances.h"
#include "edge_store.h"
#include "revisit/core/error.h"
#include "revisit/core/plain_geometry.h"
#include "revisit/geometry/polygon_ops.h"
#include "revisit/geometry/sided_ops.h"

namespace revisit::planning {
namespace {

using namespace detail;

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
  if (options.k < 1) throw Error(Parameter{"k"}, "must be at least 1");
  if (scene.target_count() > 1)
    throw Error(scene.map().source +
                ": targets: the launch region is computed for one target, and this map is a tour of " +
                std::to_string(scene.target_count()) +
                " targets; give a map with \"target\" (e.g. the tour's first target)");
  // Backward from the target over the same candidate edges as a forward search from any
  // landmark, evaluated lazily: a Dijkstra search on the reversed graph whose vertices
  // evaluate their in-edges when they are examined (before their weights are read).
  PlanOptions backward = options;
  backward.progress = nullptr;  // the progress callback reports the second stage
  EdgeStore store(scene, backward, EdgeStore::Sources::LandmarksOnly);
  std::vector<std::vector<std::size_t>> in(store.node_count());
  Graph reversed(store.node_count());
  for (std::size_t e = 0; e < store.edge_count(); ++e) {
    const CandidateEdge& edge = store.edge(e);
    in[edge.to.vertex()].push_back(e);
    boost::add_edge(edge.to.vertex(), edge.from.vertex(), e, reversed);
  }
  std::vector<double> cost(store.node_count(), kInfinity);  // by Node::vertex()
  boost::dijkstra_shortest_paths(reversed, store.targets().front().vertex(),
                                 boost::visitor(LazyBackwardVisitor(&store, &in))
                                     .weight_map(boost::make_iterator_property_map(
                                         store.weights().begin(), boost::get(boost::edge_index, reversed)))
                                     .distance_map(boost::make_iterator_property_map(
                                         cost.begin(), boost::get(boost::vertex_index, reversed)))
                                     .distance_inf(kInfinity));

  LaunchRegion region;
  region.evaluated_edges = store.evaluated();
  // Every (reachable landmark, commanded heading): the first leg's BACKF over the landmark's
  // launch box, in parallel on the workers' Scenes.
  std::vector<std::pair<int, long>> jobs;
  for (int i = 0; i < scene.landmark_count(); ++i) {
    if (!std::isfinite(cost[Node::landmark(i).vertex()])) continue;
    ++region.reachable_landmarks;
    for (long k = 0; k < scene.grid().count(); ++k) jobs.push_back({i, k});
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
    InnerSet part = leg.backf->is_empty() ? InnerSet() : geometry::erode_square(leg.backf, s.margin_m());
    if (!part->is_empty()) {
      LaunchPart p;
      p.landmark = landmark;
      p.cell = cell;
      p.heading_deg = s.problem().heading_deg(cell);
      p.cost_m = cost[Node::landmark(landmark).vertex()];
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
  for (const LaunchPart& p : region.parts) sets.push_back(&p.region.get());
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
