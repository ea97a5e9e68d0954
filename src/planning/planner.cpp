#include "revisit/planning/planner.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <optional>
#include <queue>
#include <string>
#include <utility>
#include <vector>

#include "distances.h"
#include "edge_store.h"
#include "revisit/core/error.h"
#include "revisit/core/plain_geometry.h"
#include "revisit/core/units.h"
#include "revisit/geometry/polygon_ops.h"
#include "revisit/motion/sweep.h"
#include "tour.h"

namespace revisit::planning {
namespace {

using namespace detail;

struct TargetReached {};
/// Ends the forward search once the backward one has proved the goal unreachable.
struct GoalUnreachable {};
/// Ends the forward search once nothing it has not settled is reachable from the source.
struct NothingLeftToReach {};

Plan no_plan(Plan result, NoPlan why);

/// The forward half of a chain search: hands every vertex A* examines to `examine` (Search::
/// chain), which stops the search at the goal and evaluates a split vertex's edge.
class LazyVisitor : public boost::default_astar_visitor {
 public:
  explicit LazyVisitor(std::function<void(Vertex)> examine) : examine_(std::move(examine)) {}
  void examine_vertex(Vertex x, const Graph&) { examine_(x); }

 private:
  std::function<void(Vertex)> examine_;
};

/// The backward half of a chain search: a lazy A* from the goal over the reversed candidate
/// graph, toward the source. Its frontier holds candidate edges u → v whose end v is known to
/// reach the goal (settled), keyed by cost(v) + |uv| + |u source| (a consistent heuristic:
/// the node nearest the source first, where the forward search will be); an edge is evaluated
/// when it leaves the frontier, unless its source is settled already (it adds nothing then),
/// and a valid one settles its source.
///
/// It runs out when the frontier is empty: then every node with a chain of certified links to
/// the goal is settled, since every candidate edge into a settled node was either evaluated
/// or came from a settled node. If the source is not among them, no chain exists — the
/// certificate. It meets the forward search when it settles a node the forward one has
/// reached (or the source): a chain exists, and A* alone finds the cheapest one.
class BackwardSearch {
 public:
  enum class State { Running, Met, RanOut };

  BackwardSearch(const EdgeStore& store, const std::vector<std::vector<std::size_t>>& in,
                 std::function<void(std::size_t)> evaluate, Node source, Node goal)
      : store_(store),
        in_(in),
        evaluate_(std::move(evaluate)),
        source_(source),
        cost_(store.node_count(), kInfinity),
        forward_reached_(store.node_count(), false) {
    settle(goal, 0);
  }

  State state() const { return state_; }
  /// Whether u has a chain of certified links to the goal, as far as the search has got.
  bool reaches_goal(Node u) const { return std::isfinite(cost_[u.vertex()]); }

  /// The forward search has reached u (a chain from the source leads there).
  void forward_reached(Node u) {
    forward_reached_[u.vertex()] = true;
    if (state_ == State::Running && reaches_goal(u)) state_ = State::Met;
  }

  /// Advances by one edge evaluated afresh (edges already evaluated, by either side, are
  /// free), then on until the next edge would need one: so running out is known as soon as
  /// it can be.
  State step() {
    bool evaluated_one = false;
    while (state_ == State::Running) {
      if (frontier_.empty()) {
        state_ = State::RanOut;
        break;
      }
      const std::size_t e = frontier_.top().second;
      const CandidateEdge& edge = store_.edge(e);
      if (reaches_goal(edge.from)) {  // an entry left behind: its source is settled already
        frontier_.pop();
        continue;
      }
      if (!store_.result(e)) {
        if (evaluated_one) break;
        evaluated_one = true;
      }
      frontier_.pop();
      evaluate_(e);
      if (store_.result(e)->valid)
        settle(edge.from, cost_[edge.to.vertex()] + store_.distance(edge.from, edge.to));
    }
    return state_;
  }

 private:
  void settle(Node u, double cost) {
    cost_[u.vertex()] = cost;
    if (u == source_ || forward_reached_[u.vertex()]) {
      state_ = State::Met;
      return;
    }
    for (std::size_t e : in_[u.vertex()]) {
      const Node w = store_.edge(e).from;
      if (!reaches_goal(w)) frontier_.push({cost + store_.distance(w, u) + store_.distance(w, source_), e});
    }
  }

  const EdgeStore& store_;
  const std::vector<std::vector<std::size_t>>& in_;
  std::function<void(std::size_t)> evaluate_;
  Node source_;
  std::vector<double> cost_;  ///< per node (Node::vertex()): its chain's cost to the goal, or +∞
  std::vector<bool> forward_reached_;
  /// (key, edge), the least key first; ties by the edge's index, so the order is fixed.
  using Entry = std::pair<double, std::size_t>;
  std::priority_queue<Entry, std::vector<Entry>, std::greater<Entry>> frontier_;
  State state_ = State::Running;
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

/// The searches of a plan (one per pair of a tour) over the candidate graph (EdgeStore),
/// each reusing the edges evaluated before it.
///
/// Every candidate edge e = (u, v) is split at a vertex of its own, x_e = node_count + e:
/// u → x_e weighs the centroid distance |uv|, x_e → v nothing when e links and +∞ when it
/// does not. A* settles x_e in the order of g(u) + |uv| + h(v), and evaluates e then: only
/// when a chain through e may still be the cheapest, so A* never evaluates the edges that
/// lead away from the target; the chain found is the same cheapest one (h(x_e) = h(v) keeps
/// the heuristic consistent: |u t| ≤ |u v| + |v t|). A backward search from the goal runs
/// alongside (BackwardSearch, chain()): when the goal is unreachable, it certifies that as
/// soon as the target's side is exhausted, rather than after all the start's.
struct Search {
  Search(const motion::Scene& scene, const PlanOptions& options)
      : scene(scene), options(options), store(scene, options, EdgeStore::Sources::StartAndLandmarks) {
    const std::size_t nodes = store.node_count();
    in_edges.resize(nodes);
    graph = Graph(nodes + store.edge_count());
    for (std::size_t u = 0; u < nodes; ++u) vertex_points.push_back(store.point(Node::of_vertex(u)));
    split_weight.assign(2 * store.edge_count(), 0);
    for (std::size_t e = 0; e < store.edge_count(); ++e) {
      const CandidateEdge& edge = store.edge(e);
      boost::add_edge(edge.from.vertex(), nodes + e, 2 * e, graph);
      boost::add_edge(nodes + e, edge.to.vertex(), 2 * e + 1, graph);
      split_weight[2 * e] = store.weights()[e];
      vertex_points.push_back(store.point(edge.to));  // h(x_e) = h(v)
      in_edges[edge.to.vertex()].push_back(e);
    }
  }
  const motion::Scene& scene;
  const PlanOptions& options;
  EdgeStore store;
  Graph graph;                       ///< the nodes, then the split vertices
  std::vector<Vec2> vertex_points;   ///< per graph vertex: its point (a split vertex: its edge's end)
  std::vector<double> split_weight;  ///< per graph edge: 2e is u → x_e, 2e + 1 is x_e → v
  std::vector<std::vector<std::size_t>> in_edges;  ///< per node: the candidate edges into it

  /// What a chain search found: the cheapest certified chain, or which side proved there is
  /// none.
  struct ChainResult {
    std::vector<Node> path;                      ///< the chain's nodes, source to goal; empty: no chain
    std::vector<double> distance;                ///< the forward search's cost of every node it settled
    NoPlan::Side ran_out = NoPlan::Side::Start;  ///< no chain: whose frontier ran out first
    std::vector<Node> reach_goal;                ///< ran_out Target: every node with a chain to the goal
  };

  const std::string& id(Node v) const { return scene.landmark(v.landmark()).id; }

  /// Evaluates candidate edge e (if it is not yet): settling x_e → v costs nothing or +∞.
  /// One edge at a time: evaluating a source's other edges alongside, for the second worker,
  /// measured slower (most of them are never needed, and each worker's Scene builds its own
  /// sets).
  void evaluate_split(std::size_t e) {
    store.evaluate({e});
    if (!store.result(e)->valid) split_weight[2 * e + 1] = kInfinity;
  }

  /// The cheapest certified chain from `source` to `goal`, or a certificate that there is
  /// none. A* decides the chain; before each edge A* evaluates afresh, the backward search
  /// gets one fresh evaluation of its own, so whichever side is the smaller runs out first and
  /// settles a no-plan, and the turns depend on counts only, never on timing (the same edges
  /// whatever the thread count). One for one: not knowing which side will run out first, a
  /// ratio r of backward to forward evaluations costs up to (1 + r) times the forward side's
  /// own work or (1 + 1/r) times the backward side's, and r = 1 bounds both by 2 (measured on
  /// the walled-in imaging field of 100 landmarks, BM_ImagingFieldNoPlan: 215 edges one for
  /// one, 299 with one backward evaluation per two of A*'s, 171 with two per one; the plan on
  /// that field, BM_ImagingField: 286, 278 and 286 edges, against A*'s 268 alone). The backward
  /// side only ever adds evaluations (shared through the EdgeStore), and stops once it meets
  /// the forward side: the chain, its ties and its legs are A*'s alone.
  ChainResult chain(Node source, Node goal) {
    const std::size_t nodes = store.node_count();
    ChainResult result;
    result.distance.assign(vertex_points.size(), kInfinity);
    std::vector<Vertex> predecessor(vertex_points.size());
    BackwardSearch backward(
        store, in_edges, [this](std::size_t e) { evaluate_split(e); }, source, goal);
    const auto examine = [&](Vertex x) {
      // Boost's breadth-first skeleton queues every vertex it discovers, also through an edge
      // of weight +∞ (one known not to link), and pops them last: once one is popped, no
      // vertex left is reachable, the start's side has run out (until #32 the search went on
      // evaluating their edges: on a no-plan, the whole candidate graph).
      if (!std::isfinite(result.distance[x])) throw NothingLeftToReach{};
      if (x == goal.vertex()) throw TargetReached{};
      if (x < nodes) {
        backward.forward_reached(Node::of_vertex(x));
        return;
      }
      const std::size_t e = x - nodes;
      if (!store.result(e) && backward.state() == BackwardSearch::State::Running &&
          backward.step() == BackwardSearch::State::RanOut)
        throw GoalUnreachable{};
      evaluate_split(e);
      // A* reached the edge's source, and a valid edge leads on: the source reaches its end.
      if (store.result(e)->valid) backward.forward_reached(store.edge(e).to);
    };
    bool reached = false;
    try {
      boost::astar_search(graph, source.vertex(), DistanceToTarget(&vertex_points, goal.vertex()),
                          boost::visitor(LazyVisitor(examine))
                              .weight_map(boost::make_iterator_property_map(
                                  split_weight.begin(), boost::get(boost::edge_index, graph)))
                              .predecessor_map(boost::make_iterator_property_map(
                                  predecessor.begin(), boost::get(boost::vertex_index, graph)))
                              .distance_map(boost::make_iterator_property_map(
                                  result.distance.begin(), boost::get(boost::vertex_index, graph)))
                              .distance_inf(kInfinity));
    } catch (const TargetReached&) {
      reached = true;
    } catch (const NothingLeftToReach&) {
      result.ran_out = NoPlan::Side::Start;
    } catch (const GoalUnreachable&) {
      result.ran_out = NoPlan::Side::Target;
      for (std::size_t v = 0; v < nodes; ++v)
        if (backward.reaches_goal(Node::of_vertex(v))) result.reach_goal.push_back(Node::of_vertex(v));
    }
    if (reached && std::isfinite(result.distance[goal.vertex()])) {
      for (Vertex x = goal.vertex();; x = predecessor[x]) {
        if (x < nodes) result.path.push_back(Node::of_vertex(x));
        if (x == source.vertex()) break;
      }
      std::reverse(result.path.begin(), result.path.end());
    }
    result.distance.resize(nodes);
    return result;
  }

  /// A certified quick answer: the target node cannot be reached by any search when no
  /// candidate edge into it has a single heading that may link (a sound necessary condition).
  bool may_reach(Node goal) const {
    for (std::size_t e = 0; e < store.edge_count(); ++e) {
      const CandidateEdge& edge = store.edge(e);
      if (edge.to != goal || edge.from == goal) continue;
      for (long k = 0; k < scene.grid().count(); ++k) {
        motion::LegQuery q;
        q.from = edge.from.departure();
        q.to = goal.landmark();
        q.cell = k;
        q.method = options.method;
        if (motion::heading_may_link(scene, q.from, q.to, k) && motion::link_area_bound(scene, q) > 0)
          return true;
      }
    }
    return false;
  }

  /// No landmark (nor the start) can see the goal at any commanded heading.
  NoPlan out_of_reach(Node goal) const {
    NoPlan why;
    why.kind = NoPlan::Kind::TargetOutOfReach;
    why.target = id(goal);
    std::optional<Node> nearest;
    double nearest_d = kInfinity;
    for (int i = 0; i < scene.landmark_count(); ++i) {
      const Node v = Node::landmark(i);
      if (v == goal) continue;
      const double d = store.distance(v, goal);
      if (d < nearest_d) nearest_d = d, nearest = v;
    }
    if (nearest) why.nearest = id(*nearest), why.nearest_m = nearest_d;
    return why;
  }

  /// Why the search from the start to `goal` found no chain.
  NoPlan no_chain(Node goal, const ChainResult& searched) {
    NoPlan why;
    why.target = id(goal);
    // When the target's side ran out first, the start's own edges may not all be evaluated:
    // whether it reaches any landmark at all (and so whether the launch region explains the
    // no-plan) needs them, and they are few. When the start's side ran out they all are.
    store.evaluate(store.out(Node::start()));
    bool start_links = false;
    for (std::size_t e : store.out(Node::start())) start_links = start_links || store.result(e)->valid;
    if (!start_links) {
      why.kind = NoPlan::Kind::StartReachesNoLandmark;
      why.count = static_cast<int>(store.out(Node::start()).size());
      return why;
    }
    why.kind = NoPlan::Kind::NoChainToTarget;
    why.side = searched.ran_out;
    if (why.side == NoPlan::Side::Target) return target_side_ran_out(why, goal, searched.reach_goal);
    std::optional<Node> closest;
    double closest_d = kInfinity;
    for (int i = 0; i < scene.landmark_count(); ++i) {
      const Node v = Node::landmark(i);
      if (!std::isfinite(searched.distance[v.vertex()])) continue;
      ++why.count;
      const double d = store.distance(v, goal);
      if (d < closest_d) closest_d = d, closest = v;
    }
    if (closest) why.nearest = id(*closest), why.nearest_m = closest_d;
    return why;
  }

  /// The target's side ran out: `reach_goal` are all the nodes with a chain to `goal`. Names
  /// the one nearest the start, or with none but the goal itself, the landmark nearest it.
  NoPlan target_side_ran_out(NoPlan why, Node goal, const std::vector<Node>& reach_goal) const {
    std::optional<Node> closest;
    double closest_d = kInfinity;
    for (Node v : reach_goal) {
      if (v == goal || v.is_start()) continue;
      ++why.count;
      const double d = store.distance(v, Node::start());
      if (d < closest_d) closest_d = d, closest = v;
    }
    if (!closest) {
      for (int i = 0; i < scene.landmark_count(); ++i) {
        const Node v = Node::landmark(i);
        const double d = store.distance(v, goal);
        if (v != goal && d < closest_d) closest_d = d, closest = v;
      }
    }
    if (closest) why.nearest = id(*closest), why.nearest_m = closest_d;
    return why;
  }

  /// When the start of a one-target map reaches no landmark: the launch region (as long as
  /// `launch_region`, seconds on small maps), unless the options leave it out, kept in
  /// `result`, and its point nearest the start in `why`. The launch region does not ask for
  /// miss-robust legs: not searched then.
  void add_launch_region(NoPlan& why, Plan& result) const {
    if (!options.explain_with_launch || options.miss_robust) return;
    result.launch = launch_region(scene, options);
    why.launch_searched = true;
    const Vec2 s0 = store.point(Node::start());
    if (auto nearest = nearest_launch_point(*result.launch, s0)) {
      const Vec2 q = nearest->first;
      why.launch_point = q;
      why.launch_distance_m = nearest->second;
      why.launch_heading_deg = heading_deg_from_internal_approx(degrees(std::atan2(q.y - s0.y, q.x - s0.x)));
    }
  }

  /// The legs of a node path, each at the heading with the largest link set, or with the
  /// clearance its relocation wants (HeadingChoice::Largest).
  void add_legs(const std::vector<Node>& path, Plan& result) {
    std::vector<std::size_t> path_edges;
    for (std::size_t i = 0; i + 1 < path.size(); ++i)
      path_edges.push_back(store.edge_between(path[i], path[i + 1]));
    const std::vector<EdgeResult> best = store.best_headings(path_edges);
    for (std::size_t i = 0; i + 1 < path.size(); ++i) {
      const Node u = path[i], w = path[i + 1];
      const EdgeResult& r = best[i];
      if (!r.valid) throw InternalError("a valid edge lost its link when re-evaluated");
      Leg leg;
      leg.from = u.index();
      leg.to = w.landmark();
      leg.cell = r.cell;
      leg.heading_deg = scene.problem().heading_deg(r.cell);
      leg.departure = r.departure;
      if (!u.is_start()) {
        leg.written_departure = geometry::to_plain_inside(r.departure);
        leg.departure_point = r.departure_point;
        leg.clearance_m = r.clearance_m;
        leg.departure_area_m2 = r.departure_area_m2;
      }
      const PolygonSet from_set = leg_start_region(scene, u.departure(), r.departure, r.departure_point,
                                                   r.clearance_m, options.relocation_error_m);
      const LegTimes times = leg_times(scene, from_set, leg.to, leg.cell);
      leg.distance_m = times.distance_m;
      leg.duration_s = times.duration_s;
      // Where a miss leaves the vehicle, and what it may detect instead (issue #28).
      leg.timeout_region = motion::timeout_region(scene, from_set, leg.cell, leg.duration_s[1]);
      leg.written_timeout_region = geometry::to_plain_around(leg.timeout_region);
      const motion::MissCheck miss =
          motion::miss_check(scene, u.departure(), leg.to, from_set, leg.cell, leg.duration_s[1]);
      leg.miss_robust = miss.robust;
      leg.miss_risk = miss.risk;
      if (options.miss_robust && !miss.robust)
        throw InternalError("a leg planned with --miss-robust is not miss-robust");
      result.cost_m += store.distance(u, w);
      result.legs.push_back(std::move(leg));
    }
  }

  /// The no-plan of the search from the start to `goal`: its reason (which may evaluate the
  /// start's own edges), every edge evaluated, and with `launch` (one target) the launch region
  /// when the start reaches no landmark.
  Plan no_chain_plan(Plan result, Node goal, const ChainResult& searched, bool launch) {
    NoPlan why = no_chain(goal, searched);
    record_edges(result);
    if (launch && why.kind == NoPlan::Kind::StartReachesNoLandmark) add_launch_region(why, result);
    return no_plan(std::move(result), why);
  }

  /// One target: the cheapest certified chain from the start, and its legs.
  Plan single(Plan result) {
    const Node target = store.targets().front();
    const ChainResult searched = chain(Node::start(), target);
    if (searched.path.empty()) return no_chain_plan(std::move(result), target, searched, true);
    record_edges(result);
    add_legs(searched.path, result);
    result.tour = {target.landmark()};
    record_edges(result);
    result.status = PlanStatus::Found;
    return result;
  }

  /// A tour: the certified chain between every pair (start → target, target → target), then
  /// the order of least total cost (or the map's, with in_order), and its legs.
  Plan tour(Plan result) {
    const int m = scene.target_count();
    // The stops as tour_order numbers them: 0 the start, j the j-th target of the map.
    const auto stop = [&](int i) { return i == 0 ? Node::start() : store.targets()[i - 1]; };
    std::vector<std::vector<double>> cost(m + 1, std::vector<double>(m + 1, kInfinity));
    std::vector<std::vector<std::vector<Node>>> paths(m + 1, std::vector<std::vector<Node>>(m + 1));
    std::vector<ChainResult> start_searches(m + 1);  // each search from the start
    for (int i = 0; i <= m; ++i) {
      for (int j = 1; j <= m; ++j) {
        if (j == i) continue;
        // With in_order only consecutive pairs matter.
        if (options.in_order && j != i + 1) continue;
        ChainResult searched = chain(stop(i), stop(j));
        paths[i][j] = searched.path;
        if (!paths[i][j].empty()) cost[i][j] = searched.distance[stop(j).vertex()];
        if (i == 0) start_searches[j] = std::move(searched);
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
    record_edges(result);
    if (order.empty()) {
      // Name what fails: a target that no chain reaches from the start or any other target.
      for (int j = 1; j <= m; ++j) {
        bool into = false;
        for (int i = 0; i <= m; ++i) into = into || std::isfinite(cost[i][j]);
        if (!into && !options.in_order) {
          NoPlan why;
          why.kind = NoPlan::Kind::TargetCutOff;
          why.target = id(stop(j));
          return no_plan(std::move(result), why);
        }
      }
      bool from_start = false;
      for (int j = 1; j <= m; ++j) from_start = from_start || std::isfinite(cost[0][j]);
      if (!from_start) return no_chain_plan(std::move(result), stop(1), start_searches[1], false);
      if (options.in_order) {
        for (int j = 1, from = 0; j <= m; ++j) {
          if (!std::isfinite(cost[from][j])) {
            NoPlan why;
            why.kind = NoPlan::Kind::MapOrderFails;
            why.from = from == 0 ? std::string() : id(stop(from));
            why.target = id(stop(j));
            // Whether another order could reach it at all: a chain into it from the start or
            // from any other target (only on this failure, so the searches cost nothing else).
            for (int i = 0; i <= m && why.reached_from.empty(); ++i) {
              if (i == from || i == j) continue;
              if (!chain(stop(i), stop(j)).path.empty())
                why.reached_from = i == 0 ? std::string("the start") : id(stop(i));
            }
            record_edges(result);
            if (why.reached_from.empty()) why.kind = NoPlan::Kind::TargetCutOff;
            return no_plan(std::move(result), why);
          }
          from = j;
        }
      }
      NoPlan why;
      why.kind = NoPlan::Kind::NoTourOrder;
      why.count = m;
      return no_plan(std::move(result), why);
    }
    for (int from = 0, idx = 0; idx < m; ++idx) {
      const int j = order[static_cast<std::size_t>(idx)] + 1;
      add_legs(paths[from][j], result);
      result.tour.push_back(stop(j).landmark());
      from = j;
    }
    record_edges(result);
    result.status = PlanStatus::Found;
    return result;
  }

  void record_edges(Plan& result) const {
    result.candidate_edges = static_cast<int>(store.edge_count());
    result.evaluated_edges = store.evaluated();
    result.edges.clear();
    for (std::size_t e = 0; e < store.edge_count(); ++e)
      if (store.result(e)) result.edges.push_back(*store.result(e));
  }
};

/// A no-plan answer: its reason, and its wording.
Plan no_plan(Plan result, NoPlan why) {
  result.reason = describe(why);
  result.why = std::move(why);
  return result;
}

}  // namespace

namespace {
std::string describe_search(const NoPlan& why);
}  // namespace

std::string describe(const NoPlan& why) {
  std::string reason = describe_search(why);
  if (!why.miss_robust) return reason;
  reason += "; with --miss-robust only miss-robust legs count";
  if (why.lost_links == 0) return reason + " (no evaluated link lost its heading to that)";
  return reason + ": " + std::to_string(why.lost_links) +
         " evaluated links work but are not miss-robust (e.g. " + why.lost_from + " -> " + why.lost_to +
         ": if " + why.lost_to + " is missed, " + why.lost_risk + " may be detected before the timeout)";
}

namespace {
std::string metres(double d) { return std::to_string(static_cast<int>(std::round(d))); }

/// NoChainToTarget: which side of the search ran out first, and what it settled.
std::string describe_side(const NoPlan& why) {
  if (why.side == NoPlan::Side::Start)
    return "the start's side ran out first: " +
           (why.count == 1 ? std::string("1 landmark is") : std::to_string(why.count) + " landmarks are") +
           " reachable from the start, none links to the target" +
           (why.nearest.empty() ? std::string()
                                : " (the nearest reachable, " + why.nearest + ", is " +
                                      metres(why.nearest_m) + " m from it)");
  if (why.count == 0)
    return "the target's side ran out first: no landmark (nor the start) has a certified link to it" +
           (why.nearest.empty()
                ? std::string()
                : " (the nearest landmark, " + why.nearest + ", is " + metres(why.nearest_m) + " m away)");
  return "the target's side ran out first: " +
         (why.count == 1 ? std::string("1 landmark has") : std::to_string(why.count) + " landmarks have") +
         " a chain to the target, the start reaches none of them" +
         (why.nearest.empty() ? std::string()
                              : " (the nearest to the start, " + why.nearest + ", is " +
                                    metres(why.nearest_m) + " m from it)");
}

std::string describe_search(const NoPlan& why) {
  switch (why.kind) {
    case NoPlan::Kind::TargetOutOfReach:
      return "the target " + why.target +
             " is out of reach: no landmark (nor the start) can see it at any commanded heading" +
             (why.nearest.empty()
                  ? std::string()
                  : " (the nearest landmark, " + why.nearest + ", is " + metres(why.nearest_m) + " m away)");
    case NoPlan::Kind::StartReachesNoLandmark: {
      std::string reason =
          "the start reaches no landmark: it lies in no candidate landmark's BACKF at any commanded heading "
          "(" +
          std::to_string(why.count) + " candidates)";
      if (!why.launch_searched) return reason;
      if (!why.launch_point)
        return reason +
               "; and there is no launch point at this resolution (`revisit launch` shows the search)";
      char buf[200];
      std::snprintf(buf, sizeof buf,
                    "; the nearest launch point is (%.1f, %.1f), %.1f m from the start at heading %.0f deg",
                    why.launch_point->x, why.launch_point->y, why.launch_distance_m, why.launch_heading_deg);
      return reason + buf;
    }
    case NoPlan::Kind::NoChainToTarget:
      return "no chain of certified links reaches the target " + why.target + ": " + describe_side(why);
    case NoPlan::Kind::TargetCutOff:
      return "no chain of certified links reaches the target " + why.target +
             ", from the start or from any other target";
    case NoPlan::Kind::MapOrderFails:
      return "the map's order fails: no chain of certified links from " +
             (why.from.empty() ? std::string("the start") : why.from) + " to the target " + why.target +
             (why.reached_from.empty()
                  ? std::string()
                  : " (a chain from " + why.reached_from +
                        " reaches it, so another order may still link the targets: plan without --in-order "
                        "to search them)");
    case NoPlan::Kind::NoTourOrder:
      return "no order of the " + std::to_string(why.count) + " targets is linked by certified chains";
  }
  return "no plan";
}
}  // namespace

Plan plan(const motion::Scene& scene, const PlanOptions& options) {
  if (options.k < 1) throw Error(Parameter{"k"}, "must be at least 1");
  Search search(scene, options);
  // The certificate first: a target that no candidate edge may reach has no plan, whatever
  // the search would evaluate.
  Plan result;
  for (Node t : search.store.targets())
    if (!search.may_reach(t)) {
      result.candidate_edges = static_cast<int>(search.store.edge_count());
      return no_plan(std::move(result), search.out_of_reach(t));
    }
  if (options.full_graph) {
    std::vector<std::size_t> all(search.store.edge_count());
    for (std::size_t e = 0; e < all.size(); ++e) all[e] = e;
    search.store.evaluate(all);
  }

  Plan found = scene.target_count() > 1 ? search.tour(std::move(result)) : search.single(std::move(result));
  if (found.status != PlanStatus::Found && options.miss_robust && found.why) {
    // Say that robustness was asked for, and which links it cost.
    NoPlan& why = *found.why;
    why.miss_robust = true;
    for (const EdgeResult& e : found.edges)
      if (e.lost_robustness) {
        if (why.lost_links++ == 0) {
          why.lost_from = e.from < 0 ? "start" : scene.landmark(e.from).id;
          why.lost_to = scene.landmark(e.to).id;
          why.lost_risk = e.miss_risk;
        }
      }
    found.reason = describe(why);
  }
  return found;
}

Recovery recover(const motion::Scene& scene, const PlainPolygonSet& region, const PlanOptions& options) {
  if (scene.target_count() > 1) throw Error("a recovery is planned for a map with one target");
  // The convex hull of every written vertex (Andrew's monotone chain on exact orientations:
  // the hull's vertices are written doubles, and every written point lies in it).
  std::vector<Vec2> v;
  for (const PlainPolygon& p : region) v.insert(v.end(), p.outer.begin(), p.outer.end());
  if (v.size() < 3) throw Error("a recovery needs a timeout region");
  std::sort(v.begin(), v.end(),
            [](const Vec2& a, const Vec2& b) { return a.x < b.x || (a.x == b.x && a.y < b.y); });
  v.erase(
      std::unique(v.begin(), v.end(), [](const Vec2& a, const Vec2& b) { return a.x == b.x && a.y == b.y; }),
      v.end());
  const auto left = [](const Vec2& a, const Vec2& b, const Vec2& c) {
    return CGAL::orientation(geometry::exact_point(a), geometry::exact_point(b), geometry::exact_point(c)) ==
           CGAL::LEFT_TURN;
  };
  std::vector<Vec2> hull(2 * v.size());
  std::size_t n = 0;
  for (std::size_t i = 0; i < v.size(); ++i) {
    while (n >= 2 && !left(hull[n - 2], hull[n - 1], v[i])) --n;
    hull[n++] = v[i];
  }
  for (std::size_t i = v.size() - 1, lower = n + 1; i-- > 0;) {
    while (n >= lower && !left(hull[n - 2], hull[n - 1], v[i])) --n;
    hull[n++] = v[i];
  }
  hull.resize(n - 1);
  Recovery r;
  r.start = hull;
  Map map = scene.map();
  map.start.shape = hull;
  map.start.radius_m = 0;
  r.scene = std::make_unique<motion::Scene>(motion::Problem(map, scene.problem().resolution()));
  PlanOptions o = options;
  o.explain_with_launch = false;
  o.progress = nullptr;
  r.plan = plan(*r.scene, o);
  return r;
}

}  // namespace revisit::planning
