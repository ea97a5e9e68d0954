// The launch region (DESIGN.md §10): a backward search from the target over certified links,
// then every first leg's BACKF over each reachable landmark's launch box.
#include <atomic>
#include <map>
#include <mutex>

#include "distances.h"
#include "edge_store.h"
#include "revisit/core/error.h"
#include "revisit/core/plain_geometry.h"
#include "revisit/geometry/inset.h"
#include "revisit/geometry/polygon_ops.h"
#include "revisit/geometry/sided_ops.h"

namespace revisit::planning {
namespace {

using namespace detail;

/// Evaluates a reversed split edge's candidate edge when the backward search settles it, if
/// it may still lower its source's cost (see landmark_costs).
class LazyBackwardVisitor : public boost::default_dijkstra_visitor {
 public:
  LazyBackwardVisitor(EdgeStore* store, std::vector<double>* split_weight, const std::vector<double>* cost)
      : store_(store), split_weight_(split_weight), cost_(cost) {}
  void examine_vertex(Vertex x, const Graph&) {
    const std::size_t nodes = store_->node_count();
    if (x < nodes) return;
    const std::size_t e = x - nodes;
    // Through e, u's cost would be cost(x_e); once u holds that or less already, e cannot
    // lower it (every vertex settled later costs at least as much): e is not needed.
    if (!((*cost_)[x] < (*cost_)[store_->edge(e).from.vertex()])) return;
    store_->evaluate({e});
    if (!store_->result(e)->valid) (*split_weight_)[2 * e + 1] = kInfinity;
  }

 private:
  EdgeStore* store_;
  std::vector<double>* split_weight_;
  const std::vector<double>* cost_;
};

/// Every node's certified chain cost to the target (+∞: no chain), by Node::vertex(): Dijkstra
/// from the target over the reversed candidate edges, each split at a vertex of its own,
/// x_e = node_count + e for e = (u, v): v → x_e weighs the centroid distance |uv|, x_e → u
/// nothing while e may link and +∞ once it is known not to. The search settles x_e in the
/// order of cost(v) + |uv| and evaluates e then, only if that is below u's cost so far: a
/// landmark's cost is the cheapest of its links, so once it is settled its other out-edges
/// are never evaluated. The costs are those of evaluating every edge.
std::vector<double> landmark_costs(EdgeStore& store) {
  const std::size_t nodes = store.node_count();
  Graph reversed(nodes + store.edge_count());
  std::vector<double> split_weight(2 * store.edge_count(), 0);
  for (std::size_t e = 0; e < store.edge_count(); ++e) {
    const CandidateEdge& edge = store.edge(e);
    boost::add_edge(edge.to.vertex(), nodes + e, 2 * e, reversed);
    boost::add_edge(nodes + e, edge.from.vertex(), 2 * e + 1, reversed);
    split_weight[2 * e] = store.weights()[e];
  }
  std::vector<double> cost(nodes + store.edge_count(), kInfinity);
  boost::dijkstra_shortest_paths(reversed, store.targets().front().vertex(),
                                 boost::visitor(LazyBackwardVisitor(&store, &split_weight, &cost))
                                     .weight_map(boost::make_iterator_property_map(
                                         split_weight.begin(), boost::get(boost::edge_index, reversed)))
                                     .distance_map(boost::make_iterator_property_map(
                                         cost.begin(), boost::get(boost::vertex_index, reversed)))
                                     .distance_inf(kInfinity));
  cost.resize(nodes);
  return cost;
}

/// A first leg's part: BACKF over the landmark's launch box at a commanded heading — the
/// intersection of its cone's cells' G_j (launch_cell_link), given as intersections of some of
/// them (`cells`) — eroded by the margin square and written. A point start x passes the
/// planner's check when its margin square lies in one heading's BACKF: exactly the points of
/// that BACKF eroded by the square. Not the union of the BACKFs eroded: a square across two
/// headings' sets has no one heading that holds it, so no plan. The erosion and the writing
/// are one offset of BACKF's rings certified exactly (written_inset): a CGAL erosion of each
/// part was a third of the launch's time.
geometry::WrittenInset first_leg_part(const std::vector<const InnerSet*>& cells, double margin_m) {
  for (const InnerSet* c : cells)
    if ((*c)->is_empty()) return {};
  PolygonSet backf =
      cells.size() == 1 ? cells[0]->get() : geometry::intersection(cells[0]->get(), cells[1]->get());
  for (std::size_t j = 2; j < cells.size() && !backf.is_empty(); ++j)
    backf = geometry::intersection(backf, cells[j]->get());
  if (backf.is_empty()) return {};
  return geometry::written_inset(InnerSet(std::move(backf)), margin_m);  // ⋂ of inner sets: inner
}

/// The union of inner sets, written: what is written stands for the returned region, a
/// subset of the union a micrometre inside it (inner, as a union of inner sets is).
geometry::WrittenInset union_of(const std::vector<const InnerSet*>& sets) {
  std::vector<const PolygonSet*> exact;
  for (const InnerSet* s : sets) exact.push_back(&s->get());
  return geometry::written_inset(InnerSet(geometry::join_all(exact)), 0);
}

}  // namespace

LaunchRegion launch_region(const motion::Scene& scene, const PlanOptions& options, LaunchParts keep) {
  if (options.k < 1) throw Error(Parameter{"k"}, "must be at least 1");
  if (scene.target_count() > 1)
    throw Error(scene.map().source +
                ": targets: the launch region is computed for one target, and this map is a tour of " +
                std::to_string(scene.target_count()) +
                " targets; give a map with \"target\" (e.g. the tour's first target)");
  // Backward from the target over the same candidate edges as a forward search from any
  // landmark, evaluated lazily.
  PlanOptions backward = options;
  backward.progress = nullptr;  // the progress callback reports the second stage
  EdgeStore store(scene, backward, EdgeStore::Sources::LandmarksOnly);
  const std::vector<double> cost = landmark_costs(store);  // by Node::vertex()

  LaunchRegion region;
  region.evaluated_edges = store.evaluated();
  // Every (reachable landmark, commanded heading): the first leg's part, in parallel on the
  // workers' Scenes. Every heading adds area to its landmark's union (measured on Key West: 4
  // to 8 of 144 are covered by the others), so none is skipped. A part is the intersection of
  // its cone's cells' G_j, and the ⌈2α/w⌉ headings whose cones hold a cell share it: a job
  // takes a run of a landmark's headings and computes each G_j they need once. (Not one G_j
  // for all jobs: an overlay marks its operands' faces visited, a mutable flag of CGAL's, so
  // two threads must not overlay one set at once — that crashed.)
  constexpr long kRunsPerLandmark = 4;  // enough jobs for both cores on a map of few landmarks
  const long headings = scene.grid().count();
  std::vector<std::pair<int, long>> jobs;                 // (landmark, commanded heading), by landmark
  std::vector<std::pair<std::size_t, std::size_t>> runs;  // [begin, end) of jobs
  for (int i = 0; i < scene.landmark_count(); ++i) {
    if (!std::isfinite(cost[Node::landmark(i).vertex()])) continue;
    ++region.reachable_landmarks;
    for (long r = 0; r < kRunsPerLandmark; ++r) {
      const long begin = r * headings / kRunsPerLandmark, end = (r + 1) * headings / kRunsPerLandmark;
      if (begin == end) continue;
      runs.push_back({jobs.size(), jobs.size() + (end - begin)});
      for (long k = begin; k < end; ++k) jobs.push_back({i, k});
    }
  }
  region.first_legs = static_cast<int>(jobs.size());
  std::vector<geometry::WrittenInset> part(jobs.size());
  std::atomic<int> done{0}, non_empty{0};
  const Clock::time_point started = Clock::now();
  std::mutex progress_mutex;
  double reported = 0;
  store.run(runs.size(), [&](std::size_t r, const motion::Scene& s) {
    std::map<motion::CourseCell, InnerSet> cell_link;
    auto link_of = [&](int landmark, const motion::CourseCell& c) -> const InnerSet& {
      auto at = cell_link.find(c);
      if (at == cell_link.end())
        at = cell_link.emplace(c, motion::launch_cell_link(s, landmark, c, s.bounds().launch_box(landmark)))
                 .first;
      return at->second;
    };
    // The cone's cells by pairs, (c0 ∩ c1) ∩ (c2 ∩ c3) ∩ …: heading k + 2 starts with the pair
    // that heading k ends with, so each pair is intersected once and a part of four cells costs
    // two intersections, not three.
    std::map<std::pair<motion::CourseCell, motion::CourseCell>, InnerSet> pair_link;
    for (std::size_t i = runs[r].first; i < runs[r].second; ++i) {
      const int landmark = jobs[i].first;
      const std::vector<motion::CourseCell> cone = s.grid().course_cells(jobs[i].second);
      std::vector<const InnerSet*> pieces;
      for (std::size_t j = 0; j < cone.size(); j += 2) {
        if (j + 1 == cone.size()) {
          pieces.push_back(&link_of(landmark, cone[j]));
          continue;
        }
        auto at = pair_link.find({cone[j], cone[j + 1]});
        if (at == pair_link.end()) {
          const InnerSet &a = link_of(landmark, cone[j]), &b = link_of(landmark, cone[j + 1]);
          at = pair_link.emplace(std::pair{cone[j], cone[j + 1]}, geometry::intersection(a, b)).first;
        }
        pieces.push_back(&at->second);
      }
      part[i] = first_leg_part(pieces, s.margin_m());
      if (!part[i].region->is_empty()) ++non_empty;
      ++done;
      const double seconds = std::chrono::duration<double>(Clock::now() - started).count();
      std::lock_guard<std::mutex> lock(progress_mutex);
      if (options.progress && seconds > 1 && seconds - reported >= 0.5) {
        reported = seconds;
        options.progress(done, non_empty, static_cast<int>(jobs.size()), seconds);
      }
    }
  });
  region.part_count = non_empty;
  store.release_caches();  // the parts hold all that the rest needs

  // Each landmark's union, written once (not once per part: the certified writing is an
  // erosion and a check of its own), in parallel over the landmarks. Every part is read by
  // the one job of its landmark, after the parts' run.
  std::vector<std::size_t> first_job;  // per landmark kept: its first job
  for (std::size_t i = 0; i < jobs.size(); ++i)
    if (i == 0 || jobs[i].first != jobs[i - 1].first) first_job.push_back(i);
  region.landmarks.resize(first_job.size());
  store.run(first_job.size(), [&](std::size_t l, const motion::Scene&) {
    const std::size_t begin = first_job[l], end = l + 1 < first_job.size() ? first_job[l + 1] : jobs.size();
    LaunchLandmark& landmark = region.landmarks[l];
    landmark.landmark = jobs[begin].first;
    landmark.cost_m = cost[Node::landmark(landmark.landmark).vertex()];
    std::vector<const InnerSet*> sets;
    for (std::size_t i = begin; i < end; ++i)
      if (!part[i].region->is_empty())
        sets.push_back(&part[i].region), landmark.cells.push_back(jobs[i].second);
    if (sets.empty()) return;
    geometry::WrittenInset joined = union_of(sets);
    landmark.region = std::move(joined.region);
    landmark.written = std::move(joined.written);
    landmark.area_m2 = geometry::area_approx(landmark.region.get());
  });
  // A landmark with a chain but no first leg into it adds nothing to the region.
  region.landmarks.erase(std::remove_if(region.landmarks.begin(), region.landmarks.end(),
                                        [](const LaunchLandmark& l) { return l.cells.empty(); }),
                         region.landmarks.end());
  if (keep == LaunchParts::Every)
    for (std::size_t i = 0; i < jobs.size(); ++i) {
      if (part[i].region->is_empty()) continue;
      LaunchPart p;
      p.landmark = jobs[i].first;
      p.cell = jobs[i].second;
      p.heading_deg = scene.problem().heading_deg(p.cell);
      p.cost_m = cost[Node::landmark(p.landmark).vertex()];
      p.region = std::move(part[i].region);
      p.written = std::move(part[i].written);
      region.parts.push_back(std::move(p));
    }
  if (!region.landmarks.empty()) {
    std::vector<const InnerSet*> sets;
    for (const LaunchLandmark& l : region.landmarks) sets.push_back(&l.region);
    geometry::WrittenInset joined = union_of(sets);
    region.region = std::move(joined.region);
    region.written = std::move(joined.written);
    region.area_m2 = geometry::area_approx(region.region.get());
  }
  return region;
}

std::optional<std::pair<Vec2, double>> nearest_launch_point(const LaunchRegion& region, const Vec2& p) {
  if (region.landmarks.empty()) return std::nullopt;
  // Inside the region: the start itself (distance 0).
  if (geometry::locate(region.region, geometry::exact_point(p)) == Certainty::Inside)
    return std::pair{p, 0.0};
  // Outside it, the nearest point lies on a ring of the written union (a hole's when p is in it).
  std::optional<std::pair<Vec2, double>> best;
  for (const PlainPolygon& poly : region.written) {
    std::vector<const std::vector<Vec2>*> rings{&poly.outer};
    for (const auto& h : poly.holes) rings.push_back(&h);
    for (const std::vector<Vec2>* ring : rings)
      for (std::size_t i = 0; i < ring->size(); ++i) {
        Vec2 c;
        const double d = segment_point_distance((*ring)[i], (*ring)[(i + 1) % ring->size()], p, &c);
        if (!best || d < best->second) best = std::pair{c, d};
      }
  }
  return best;
}

}  // namespace revisit::planning
