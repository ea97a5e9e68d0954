// The launch region (DESIGN.md §10): a backward search from the target over certified links,
// then every first leg's BACKF over each reachable landmark's launch box.
#include <algorithm>
#include <atomic>
#include <deque>
#include <functional>
#include <map>
#include <mutex>
#include <optional>
#include <set>
#include <vector>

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

/// The backward search's visitor: evaluates a reversed split edge's candidate edge when the
/// search settles it, if it may still lower its source's cost (see landmark_costs), and
/// reports each landmark as it is settled, with its final cost.
class LazyBackwardVisitor : public boost::default_dijkstra_visitor {
 public:
  using Evaluate = std::function<void(std::size_t edge)>;
  using Settled = std::function<void(int landmark, double cost_m)>;
  LazyBackwardVisitor(const EdgeStore* store, const Evaluate* evaluate, const Settled* settled,
                      std::vector<double>* split_weight, const std::vector<double>* cost)
      : store_(store), evaluate_(evaluate), settled_(settled), split_weight_(split_weight), cost_(cost) {}
  void examine_vertex(Vertex x, const Graph&) {
    const std::size_t nodes = store_->node_count();
    if (x < nodes) {
      // Boost's search also examines the vertices that it reached over edges of weight +∞.
      const Node u = Node::of_vertex(x);
      if (!u.is_start() && std::isfinite((*cost_)[x])) (*settled_)(u.landmark(), (*cost_)[x]);
      return;
    }
    const std::size_t e = x - nodes;
    // Through e, u's cost would be cost(x_e); once u holds that or less already, e cannot
    // lower it (every vertex settled later costs at least as much): e is not needed.
    if (!((*cost_)[x] < (*cost_)[store_->edge(e).from.vertex()])) return;
    (*evaluate_)(e);
    if (!store_->result(e)->valid) (*split_weight_)[2 * e + 1] = kInfinity;
  }

 private:
  const EdgeStore* store_;
  const Evaluate* evaluate_;
  const Settled* settled_;
  std::vector<double>* split_weight_;
  const std::vector<double>* cost_;
};

/// Every node's certified chain cost to the target (+∞: no chain), by Node::vertex(): Dijkstra
/// from the target over the reversed candidate edges, each split at a vertex of its own,
/// x_e = node_count + e for e = (u, v): v → x_e weighs the centroid distance |uv|, x_e → u
/// nothing while e may link and +∞ once it is known not to. The search settles x_e in the
/// order of cost(v) + |uv| and evaluates e then (with `evaluate`), only if that is below u's
/// cost so far: a landmark's cost is the cheapest of its links, so once it is settled its
/// other out-edges are never evaluated. The costs are those of evaluating every edge. Each
/// landmark with a chain goes to `settled` as soon as its cost is final, cheapest first.
std::vector<double> landmark_costs(const EdgeStore& store, const LazyBackwardVisitor::Evaluate& evaluate,
                                   const LazyBackwardVisitor::Settled& settled) {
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
  boost::dijkstra_shortest_paths(
      reversed, store.targets().front().vertex(),
      boost::visitor(LazyBackwardVisitor(&store, &evaluate, &settled, &split_weight, &cost))
          .weight_map(boost::make_iterator_property_map(split_weight.begin(),
                                                        boost::get(boost::edge_index, reversed)))
          .distance_map(
              boost::make_iterator_property_map(cost.begin(), boost::get(boost::vertex_index, reversed)))
          .distance_inf(kInfinity));
  cost.resize(nodes);
  return cost;
}

/// A first leg's part: BACKF over the landmark's launch box at a commanded heading — the
/// intersection of its cone's cells' G_j (launch_cell_link), given as intersections of some of
/// them (`cells`) — eroded by a square of half-side `erosion_m`, at least the margin, and
/// written. A point start x passes the planner's check when its margin square lies in one
/// heading's BACKF: exactly the points of that BACKF eroded by the margin square, of which a
/// larger erosion keeps some (still inner). Not the union of the BACKFs eroded: a square
/// across two headings' sets has no one heading that holds it, so no plan. The erosion and
/// the writing are one offset of BACKF's rings certified exactly (written_inset): a CGAL
/// erosion of each part was a third of the launch's time.
geometry::WrittenInset first_leg_part(const std::vector<const InnerSet*>& cells, double erosion_m) {
  for (const InnerSet* c : cells)
    if ((*c)->is_empty()) return {};
  PolygonSet backf =
      cells.size() == 1 ? cells[0]->get() : geometry::intersection(cells[0]->get(), cells[1]->get());
  for (std::size_t j = 2; j < cells.size() && !backf.is_empty(); ++j)
    backf = geometry::intersection(backf, cells[j]->get());
  if (backf.is_empty()) return {};
  return geometry::written_inset(InnerSet(std::move(backf)), erosion_m);  // ⋂ of inner sets: inner
}

/// The union of inner sets, written: what is written stands for the returned region, a
/// subset of the union a micrometre inside it (inner, as a union of inner sets is).
geometry::WrittenInset union_of(const std::vector<const InnerSet*>& sets) {
  std::vector<const PolygonSet*> exact;
  for (const InnerSet* s : sets) exact.push_back(&s->get());
  return geometry::written_inset(InnerSet(geometry::join_all(exact)), 0);
}

/// How much further than the margin a part is eroded per heading (see compute_parts),
/// metres: far above the doubles' rounding of a written edge (2e-12 m at 10 km), far below
/// anything that matters (a cone of 10 cells loses 1 µm around its part).
constexpr double kApartStep_m = 1e-7;

/// How many jobs compute one landmark's parts: two, so that both cores stay busy at the end
/// of a map of few landmarks. A cell whose cones fall into both runs is computed by the first
/// to need it and handed to the other (LandmarkWork::handover); four runs measured the same.
constexpr long kRunsPerLandmark = 2;

/// A landmark with a chain to the target: its parts, then their union, filled by its jobs.
struct LandmarkWork {
  LandmarkWork(int landmark, double cost_m, long headings)
      : landmark(landmark), cost_m(cost_m), part(static_cast<std::size_t>(headings)) {}
  int landmark;
  double cost_m;
  std::vector<geometry::WrittenInset> part;  ///< by commanded heading
  std::atomic<int> runs_left{0};             ///< of its part jobs still to end
  LaunchLandmark joined;                     ///< once the last of them has ended
  /// The cells (reduced) whose G_j more than one run needs (set before the runs start): the
  /// first run to compute one leaves a copy in `handover` for the other to take.
  std::set<motion::CourseCell> shared_cells;
  std::mutex handover_mutex;
  std::map<motion::CourseCell, InnerSet> handover;
};

/// The parts of a landmark's commanded headings [begin, end), on one worker's Scene; `done`
/// after each. The headings whose cones hold a cell share its G_j, computed here once, or
/// taken from the landmark's other run. (A copy, made before any overlay reads the set: an
/// overlay marks its operands' faces visited, a mutable flag of CGAL's, so two threads must
/// not overlay one set at once — that crashed.)
void compute_parts(const motion::Scene& s, LandmarkWork& w, long begin, long end,
                   const std::function<void(bool non_empty)>& done) {
  const Box launch_box = s.bounds().launch_box(w.landmark);
  // By reduced cell: the cones of the first headings start below cell 0, on the last cells'
  // courses.
  std::map<motion::CourseCell, InnerSet> cell_link;
  auto link_of = [&](const motion::CourseCell& c) -> const InnerSet& {
    const motion::CourseCell key = s.grid().reduce(c);
    if (auto at = cell_link.find(key); at != cell_link.end()) return at->second;
    if (!w.shared_cells.count(key))
      return cell_link.emplace(key, motion::launch_cell_link(s, w.landmark, key, launch_box)).first->second;
    std::unique_lock<std::mutex> lock(w.handover_mutex);
    if (auto left = w.handover.find(key); left != w.handover.end()) {
      InnerSet taken = std::move(left->second);
      w.handover.erase(left);
      return cell_link.emplace(key, std::move(taken)).first->second;
    }
    lock.unlock();
    InnerSet link = motion::launch_cell_link(s, w.landmark, key, launch_box);
    InnerSet copy = link;
    lock.lock();
    w.handover.emplace(key, std::move(copy));  // unless the other run computed it meanwhile
    lock.unlock();
    return cell_link.emplace(key, std::move(link)).first->second;
  };
  // The cone's cells by pairs, (c0 ∩ c1) ∩ (c2 ∩ c3) ∩ …: heading k + 2 starts with the pair
  // that heading k ends with, so each pair is intersected once and a part of four cells costs
  // two intersections, not three.
  std::map<std::pair<motion::CourseCell, motion::CourseCell>, InnerSet> pair_link;
  for (long k = begin; k < end; ++k) {
    const std::vector<motion::CourseCell> cone = s.grid().course_cells(k);
    std::vector<const InnerSet*> pieces;
    for (std::size_t j = 0; j < cone.size(); j += 2) {
      if (j + 1 == cone.size()) {
        pieces.push_back(&link_of(cone[j]));
        continue;
      }
      const std::pair key{s.grid().reduce(cone[j]), s.grid().reduce(cone[j + 1])};
      auto at = pair_link.find(key);
      if (at == pair_link.end())
        at = pair_link.emplace(key, geometry::intersection(link_of(key.first), link_of(key.second))).first;
      pieces.push_back(&at->second);
    }
    // Headings whose cones share a cell share that cell's G_j edges, and their parts eroded
    // alike would be written a rounding apart there: the union would then meet nearly
    // parallel, overlapping edges at every shared stretch, which only exact arithmetic
    // decides. A part eroded by a step more per heading in the cone's width sets them a
    // clear 0.1 µm apart, which intervals decide (a twelfth of the launch's time on both
    // maps); any erosion beyond the margin is as sound.
    const double apart_m = kApartStep_m * static_cast<double>(k % static_cast<long>(cone.size()));
    geometry::WrittenInset& part = w.part[static_cast<std::size_t>(k)];
    part = first_leg_part(pieces, s.margin_m() + apart_m);
    done(!part.region->is_empty());
  }
}

/// A landmark's union of its parts, written once (not once per part: the certified writing
/// is an erosion and a check of its own).
void join_parts(LandmarkWork& w) {
  LaunchLandmark& joined = w.joined;
  joined.landmark = w.landmark;
  joined.cost_m = w.cost_m;
  std::vector<const InnerSet*> sets;
  for (std::size_t k = 0; k < w.part.size(); ++k)
    if (!w.part[k].region->is_empty())
      sets.push_back(&w.part[k].region), joined.cells.push_back(static_cast<long>(k));
  if (sets.empty()) return;
  geometry::WrittenInset u = union_of(sets);
  joined.region = std::move(u.region);
  joined.written = std::move(u.written);
  joined.area_m2 = geometry::area_approx(joined.region.get());
}

/// The region's union, joined while the landmarks' unions end: a fixed binary tree over the
/// landmarks' Scene indices, each node joined by the job that sets the second of its two
/// children. Joined after the run, as one join of every landmark's union, it was 0.17 s on one
/// core at the end of the default map's launch (5 % of it); the tree gives the same set
/// whatever the timing, and the same arrangement too (each node joins its children in order).
class UnionTree {
 public:
  explicit UnionTree(int leaves) {
    while (width_ < static_cast<std::size_t>(leaves)) width_ *= 2;
    node_.resize(2 * width_);
    for (std::size_t leaf = static_cast<std::size_t>(leaves); leaf < width_; ++leaf) set(leaf, &none_);
  }
  /// Leaf i's set (&none() for none; it must stay in place until the root is read), then the
  /// joins it completes.
  void set(std::size_t leaf, const PolygonSet* set) {
    std::size_t n = width_ + leaf;
    std::unique_lock<std::mutex> lock(mutex_);
    node_[n].set = set;
    while (n > 1 && node_[n ^ 1].set) {
      // Both children are set, and no other job reads them: join them unlocked.
      const PolygonSet &left = *node_[n & ~std::size_t{1}].set, &right = *node_[n | 1].set;
      lock.unlock();
      PolygonSet both = geometry::join(left, right);
      lock.lock();
      node_[n & ~std::size_t{1}] = {};
      node_[n | 1] = {};
      n /= 2;
      node_[n].own = std::move(both);
      node_[n].set = &node_[n].own;
    }
  }
  const PolygonSet* none() const { return &none_; }
  /// The union, once every leaf is set (else nothing).
  const PolygonSet* root() const { return node_[1].set; }

 private:
  struct Node {
    const PolygonSet* set = nullptr;  ///< once set: a leaf's own, or `own`
    PolygonSet own;
  };
  const PolygonSet none_;
  std::size_t width_ = 1;
  std::vector<Node> node_;  ///< 1 the root, 2n and 2n + 1 the children of n, leaves from width_
  std::mutex mutex_;
};

/// Progress of the parts, reported through PlanOptions::progress every half second past the
/// first one; the total grows as the search finds landmarks.
class PartProgress {
 public:
  explicit PartProgress(const PlanOptions& options) : options_(options) {}
  void add(int parts) { total_ += parts; }
  void done(bool non_empty) {
    ++done_;
    if (non_empty) ++non_empty_;
    if (!options_.progress) return;
    const double seconds = std::chrono::duration<double>(Clock::now() - started_).count();
    std::lock_guard<std::mutex> lock(mutex_);
    if (seconds > 1 && seconds - reported_ >= 0.5) {
      reported_ = seconds;
      options_.progress(done_, non_empty_, total_, seconds);
    }
  }
  int non_empty() const { return non_empty_; }

 private:
  const PlanOptions& options_;
  std::atomic<int> done_{0}, non_empty_{0}, total_{0};
  const Clock::time_point started_ = Clock::now();
  std::mutex mutex_;
  double reported_ = 0;
};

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
  backward.progress = nullptr;  // the progress callback reports the parts
  EdgeStore store(scene, backward, EdgeStore::Sources::LandmarksOnly);

  // One pipeline of jobs on the workers' Scenes, so that no worker waits for a stage to end:
  // the backward search, on one worker, queues each landmark's part jobs as soon as it has a
  // chain (its cost is final when it is settled); the last of a landmark's part jobs queues
  // its union ahead of the parts still waiting, so that its parts are joined and freed while
  // the others are computed, not all held until the last part ends (the default map's peak
  // went from 310 to 266 MB). (In stages — the search with its headings shared out, all
  // parts, all unions — the second worker waited out the search and each stage's last job.)
  // Every (landmark, commanded heading) gets its part: every heading adds area to its
  // landmark's union (measured on Key West: 4 to 8 of 144 are covered by the others), so none
  // is skipped.
  const long headings = scene.grid().count();
  JobQueue queue;
  std::deque<LandmarkWork> work;  // appended by the search alone; its jobs hold pointers
  PartProgress progress(options);
  UnionTree all(scene.landmark_count());  // of the landmarks' unions, by Scene index
  std::vector<char> queued(static_cast<std::size_t>(scene.landmark_count()), 0);  // by the search
  auto queue_parts = [&](int landmark, double cost_m) {
    queued[static_cast<std::size_t>(landmark)] = 1;
    LandmarkWork& w = work.emplace_back(landmark, cost_m, headings);
    progress.add(static_cast<int>(headings));
    std::vector<std::pair<long, long>> runs;  // [begin, end) of headings
    for (long r = 0; r < kRunsPerLandmark; ++r)
      if (r * headings / kRunsPerLandmark < (r + 1) * headings / kRunsPerLandmark)
        runs.push_back({r * headings / kRunsPerLandmark, (r + 1) * headings / kRunsPerLandmark});
    w.runs_left = static_cast<int>(runs.size());
    std::map<motion::CourseCell, int> runs_of_cell;
    for (const auto& [begin, end] : runs) {
      std::set<motion::CourseCell> cells;
      for (long k = begin; k < end; ++k)
        for (const motion::CourseCell& c : scene.grid().course_cells(k)) cells.insert(scene.grid().reduce(c));
      for (const motion::CourseCell& c : cells) ++runs_of_cell[c];
    }
    for (const auto& [c, n] : runs_of_cell)
      if (n > 1) w.shared_cells.insert(c);
    for (const auto& [begin, end] : runs)
      queue.push([&, &w = w, begin = begin, end = end](const motion::Scene& s, int) {
        compute_parts(s, w, begin, end, [&](bool non_empty) { progress.done(non_empty); });
        if (--w.runs_left == 0)
          queue.push_first([&w, &all, keep](const motion::Scene&, int) {
            join_parts(w);
            if (keep != LaunchParts::Every) w.part.clear();  // only the union is kept
            all.set(static_cast<std::size_t>(w.landmark),
                    w.joined.cells.empty() ? all.none() : &w.joined.region.get());
          });
      });
  };
  queue.push([&](const motion::Scene&, int worker) {
    landmark_costs(
        store, [&](std::size_t e) { store.evaluate_on(worker, {e}); }, queue_parts);
    for (std::size_t i = 0; i < queued.size(); ++i)
      if (!queued[i]) all.set(i, all.none());  // no chain to the target
  });
  store.run(queue, /*release=*/true);  // a worker with no more jobs empties its Scene's cache
  if (!all.root()) throw InternalError("the launch region's union is missing landmarks");

  LaunchRegion region;
  if (!all.root()->is_empty()) {
    // Before the landmarks' unions move: the root may be one of them (a map of one landmark).
    geometry::WrittenInset joined = geometry::written_inset(InnerSet(*all.root()), 0);
    region.region = std::move(joined.region);
    region.written = std::move(joined.written);
    region.area_m2 = geometry::area_approx(region.region.get());
  }
  region.evaluated_edges = store.evaluated();
  region.reachable_landmarks = static_cast<int>(work.size());
  region.part_count = progress.non_empty();
  std::vector<LandmarkWork*> by_index;  // the results by Scene index, whatever the timing
  for (LandmarkWork& w : work) by_index.push_back(&w);
  std::sort(by_index.begin(), by_index.end(),
            [](const LandmarkWork* a, const LandmarkWork* b) { return a->landmark < b->landmark; });
  for (LandmarkWork* w : by_index) {
    // A landmark with a chain but no first leg into it adds nothing to the region.
    if (!w->joined.cells.empty()) region.landmarks.push_back(std::move(w->joined));
    if (keep == LaunchParts::Every)
      for (std::size_t k = 0; k < w->part.size(); ++k) {
        if (w->part[k].region->is_empty()) continue;
        LaunchPart p;
        p.landmark = w->landmark;
        p.cell = static_cast<long>(k);
        p.heading_deg = scene.problem().heading_deg(p.cell);
        p.cost_m = w->cost_m;
        p.region = std::move(w->part[k].region);
        p.written = std::move(w->part[k].written);
        region.parts.push_back(std::move(p));
      }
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
