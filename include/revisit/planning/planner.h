// The planner (paper §IV-D-2, DESIGN.md §3): a landmark graph searched with Boost.Graph A*,
// its edges (certified links of revisit::motion) evaluated lazily on worker threads: the
// search's one edge at a time with its headings shared out, or several edges at once.
#pragma once

#include <array>
#include <functional>
#include <memory>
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
  int threads = 0;                ///< worker threads (see the file comment); 0 = all cores
  bool full_graph = false;        ///< evaluate every candidate edge (for the Fig. 8 picture)
  double relocation_error_m = 0;  ///< D = Dep ∩ (BACKF ⊖ disk(r))
  /// A tour visits its targets in the map's order instead of the cheapest order.
  bool in_order = false;
  /// When the start reaches no landmark, also compute the launch region (for the reason's
  /// nearest launch point and the layers): as long as `launch_region`, seconds on small maps.
  bool explain_with_launch = true;
  /// Memory budget of the process, MiB: the Scenes' caches of exact sets (per landmark and
  /// heading cell) evict their least recently used entries to stay within it (evicted sets
  /// are recomputed on demand; the plan does not change).
  std::size_t memory_mb = 2048;
  /// Plan only with miss-robust legs (issue #28, motion::miss_check): an edge is valid only at
  /// a working heading where, should the goal be missed, nothing else may be detected (nor an
  /// obstacle entered) before the leg's timeout.
  bool miss_robust = false;
  /// Called now and then from the searching thread: work done so far, how much of it found
  /// something, the most work there can be (plan: candidate edges; launch: first legs),
  /// seconds.
  std::function<void(int done, int found, int total, double seconds)> progress;
};

/// An evaluated candidate edge. Node −1 is the start; others are Scene landmark indices.
struct EdgeResult {
  int from = -1;
  int to = 0;
  bool valid = false;
  long cell = 0;  ///< grid cell of the kept commanded heading (if valid)
  double departure_area_m2 = 0;
  InnerSet departure;  ///< the link set D at that heading (start: empty)
  /// HeadingChoice::Largest: the departure point and its clearance (see Leg).
  Vec2 departure_point;
  double clearance_m = 0;
  /// With PlanOptions::miss_robust: some heading links but none is miss-robust (`valid` is
  /// then false), and what a miss may detect at the first such heading.
  bool lost_robustness = false;
  std::string miss_risk;
};

/// One leg of a plan.
struct Leg {
  int from = -1;  ///< −1: the start
  int to = 0;
  long cell = 0;           ///< grid cell; commanded heading = its centre
  double heading_deg = 0;  ///< commanded heading, degrees clockwise from North
  InnerSet departure;      ///< where the leg may start (start leg: empty)
  /// `departure` in doubles as plan.json writes it: every written point lies in it (checked
  /// exactly, geometry::to_plain_inside), so a margin inside the exact link set.
  PlainPolygonSet written_departure;
  double departure_area_m2 = 0;
  /// Legs after the first: where the relocation brings the vehicle (DESIGN.md §11) — the
  /// centre of a largest disk certified inside the link set Dep ∩ BACKF less the margin (with
  /// a relocation error, BACKF is not eroded by it here: `departure` is), and that disk's
  /// radius. A vehicle that starts the leg within clearance_m of it flies a certified leg.
  Vec2 departure_point;
  double clearance_m = 0;
  std::array<double, 2> distance_m{};  ///< travel until the goal's detection: bounds
  std::array<double, 2> duration_s{};  ///< the same at the ground speeds [v_min − c, v_max + c]
  /// R_k (issue #28): where the vehicle may be when duration_s[1] has passed with nothing
  /// detected — the leg's start region (the start set; the departure point's clearance disk
  /// when the relocation error is > 0, else the departure set: detail::leg_start_region)
  /// swept along the cone of courses over the ground distances of that time
  /// (motion::timeout_region). Outer.
  OuterSet timeout_region;
  PlainPolygonSet written_timeout_region;  ///< its doubles, around it (to_plain_around)
  /// With the goal missed, nothing else may be detected (nor an obstacle entered) before the
  /// timeout (motion::miss_check); else `miss_risk` names what may be.
  bool miss_robust = false;
  std::string miss_risk;
};

/// One part of the launch region: the points from which a first leg at the commanded heading
/// of `cell` certainly detects `landmark` first, eroded by the margin (so that a point start
/// there passes the planner's start check), and the certified chain cost from the landmark on.
struct LaunchPart {
  int landmark = 0;        ///< Scene index of the first landmark (the target included)
  long cell = 0;           ///< grid cell of the first leg's commanded heading
  double heading_deg = 0;  ///< that heading, degrees clockwise from North
  double cost_m = 0;       ///< centroid-distance cost of the landmark's certified chain to the target
  InnerSet region;
  PlainPolygonSet written;  ///< `region` in doubles, every point inside it (to_plain_inside)
};

/// The launch region's points whose first leg goes to one landmark: the union of that
/// landmark's parts (at the commanded headings in `cells`), written once.
struct LaunchLandmark {
  int landmark = 0;         ///< Scene index (the target included)
  double cost_m = 0;        ///< centroid-distance cost of its certified chain to the target
  std::vector<long> cells;  ///< the commanded headings whose part is not empty, by grid cell
  InnerSet region;          ///< the union of its parts (a union of inner sets is inner)
  PlainPolygonSet written;  ///< `region` in doubles, every point inside it (to_plain_inside)
  double area_m2 = 0;
};

/// Which parts launch_region keeps: the union and each landmark's (enough to say where to
/// launch and towards what), or also every (landmark, heading) part (`launch --parts`: a
/// layer of thousands of overlapping features, each written on its own).
enum class LaunchParts { ByLandmark, Every };

/// The certified launch region (DESIGN.md §10): every point from which a certified plan to
/// the target exists at this resolution, as the union of its parts.
struct LaunchRegion {
  std::vector<LaunchLandmark> landmarks;  ///< by Scene index
  std::vector<LaunchPart> parts;          ///< LaunchParts::Every only: by landmark, then cell
  InnerSet region;                        ///< the union of every part
  PlainPolygonSet written;                ///< `region` in doubles, every point inside it
  double area_m2 = 0;                     ///< area of the union
  int part_count = 0;                     ///< non-empty (landmark, heading) parts
  int reachable_landmarks = 0;  ///< landmarks with a certified chain to the target (target included)
  int evaluated_edges = 0;
};

/// Expected outcomes of a search.
enum class PlanStatus { Found, NoPlan };

/// Why there is no plan at this resolution (a certified answer), with what names it.
struct NoPlan {
  enum class Kind {
    TargetOutOfReach,        ///< no candidate edge into `target` has a heading that may link
    StartReachesNoLandmark,  ///< the start lies in no candidate's BACKF (`count` candidates)
    NoChainToTarget,         ///< no chain to `target`; what `count` counts depends on `side`
    TargetCutOff,            ///< a tour: no chain reaches `target` from the start or another target
    MapOrderFails,           ///< in order: no chain from `from` (empty: the start) to `target`
    NoTourOrder,             ///< no order of the `count` targets is linked
  };
  Kind kind = Kind::NoChainToTarget;
  /// NoChainToTarget: which frontier of the search ran out first, and so certified it.
  enum class Side {
    Start,   ///< the forward search: `count` landmarks are reachable from the start, none links
             ///< to the target; `nearest` the reachable one nearest the target
    Target,  ///< the backward search: `count` landmarks have a chain to the target, the start
             ///< reaches none of them; `nearest` the one of them nearest the start (none: the
             ///< landmark nearest the target)
  };
  Side side = Side::Start;
  std::string target;  ///< the target's id
  std::string from;    ///< MapOrderFails: the failing pair's first target (empty: the start)
  /// MapOrderFails: where a chain into `target` starts outside the map's order ("the start"
  /// or a target's id); TargetCutOff is given instead when there is none.
  std::string reached_from;
  int count = 0;        ///< see Kind
  std::string nearest;  ///< TargetOutOfReach: the landmark nearest the target; NoChainToTarget:
                        ///< see Side (empty: none)
  double nearest_m = 0;
  /// StartReachesNoLandmark: whether the launch region was computed, and its point nearest
  /// the start (distance, compass heading from the start) if it has one.
  bool launch_searched = false;
  std::optional<Vec2> launch_point;
  double launch_distance_m = 0;
  double launch_heading_deg = 0;
  /// With --miss-robust: the evaluated edges that link at some heading but at no miss-robust
  /// one, and one of them (ids and what a miss may detect there).
  bool miss_robust = false;
  int lost_links = 0;
  std::string lost_from, lost_to, lost_risk;
};

/// The one wording of a no-plan reason (plan.json's "reason", the CLI's message).
std::string describe(const NoPlan& why);

/// A plan, or a certified "no plan at this resolution" with its reason.
struct Plan {
  PlanStatus status = PlanStatus::NoPlan;
  std::optional<NoPlan> why;  ///< why there is no plan
  std::string reason;         ///< describe(*why)
  std::vector<Leg> legs;      ///< start → … → target (a tour: through every target in `tour` order)
  std::vector<int> tour;      ///< Scene indices of the targets in visiting order (found plans)
  double cost_m = 0;          ///< sum of centroid distances along the legs
  int candidate_edges = 0;
  int evaluated_edges = 0;
  std::vector<EdgeResult> edges;  ///< every evaluated edge, in a fixed order
  /// When the start reaches no landmark: where the vehicle could be launched instead.
  std::optional<LaunchRegion> launch;
};

/// Which working heading an edge evaluation keeps.
enum class HeadingChoice {
  FirstThatWorks,  ///< the first in order of the area bound: enough to know the edge is valid
  /// The one with the largest link set (branch and bound), unless its departure point's
  /// clearance is below what a relocation wants (the relocation error plus the departure
  /// landmark's position error): then one that has it, or failing that the widest clearance.
  Largest,
};

/// Evaluates one edge over the commanded headings that may work, in decreasing order of a
/// cheap upper bound of their link's area (ties: the lowest cell index, so the result is
/// deterministic), keeping the first that works or the largest (HeadingChoice), with its
/// departure point.
/// From the start, the first heading whose BACKF holds the whole start set is kept.
/// `first_that_works`: this edge's FirstThatWorks result, if it is known (the search's):
/// the largest link then starts from it, since every heading before it has no link.
EdgeResult evaluate_edge(const motion::Scene& scene, int from, int to, const PlanOptions& options,
                         HeadingChoice choice = HeadingChoice::Largest,
                         const EdgeResult* first_that_works = nullptr);

/// Searches the landmark graph from the start to the target. The start's candidate edges go to
/// its K nearest landmarks, the target, and every landmark whose launch box (Bounds::launch_box)
/// holds the start — so a point start in the launch region gets a plan whatever K. When the
/// start reaches no landmark, the plan carries the launch region and its reason names the
/// nearest launch point.
Plan plan(const motion::Scene& scene, const PlanOptions& options);

/// The launch region: a search backward from the target over certified links (the same
/// candidate edges as `plan`: K nearest and the target) gives every landmark with a chain to
/// the target and its cost; then, for each, every commanded heading whose first leg from its
/// launch box certainly detects it first. `options.progress` is called with (first legs
/// computed, non-empty, total, seconds) during the second stage.
LaunchRegion launch_region(const motion::Scene& scene, const PlanOptions& options,
                           LaunchParts parts = LaunchParts::ByLandmark);

/// A recovery from a leg's timeout region (issue #28, item 2): the planner run on the same map
/// and resolution with the start replaced by the convex hull of the written timeout region (a
/// polygon start: its hull holds every position at the timeout), to the same target. A found
/// plan is a certified chain from every point of the timeout region; a no-plan is a certified
/// "no recovery at this resolution", with its reason.
struct Recovery {
  std::vector<Vec2> start;               ///< the hull, counter-clockwise (local metres)
  std::unique_ptr<motion::Scene> scene;  ///< the recovery's Scene: its map's start is `start`
  Plan plan;
};
/// Throws Error for a tour (one target only) or an empty region.
Recovery recover(const motion::Scene& scene, const PlainPolygonSet& timeout_region,
                 const PlanOptions& options);

/// The point of the written launch region nearest to p and its distance (doubles, a report),
/// or nothing for an empty region.
std::optional<std::pair<Vec2, double>> nearest_launch_point(const LaunchRegion& region, const Vec2& p);

}  // namespace revisit::planning
