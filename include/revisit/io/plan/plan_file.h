// revisit::io::plan plan file — plan.json (DESIGN.md §6) both ways, in plain values: written by
// `revisit plan` (which converts its planning::Plan into a PlanFile), read back for the
// simulator and the mission export and checked against the map it claims to be for: known
// ids, a chain start → … → target, the sensor and motion it was planned with. No CGAL.
#pragma once

#include <array>
#include <optional>
#include <string>
#include <vector>

#include "revisit/core/map.h"
#include "revisit/core/plain_polygon.h"

namespace revisit::io::plan {

/// Where a leg after the first starts (DESIGN.md §11, paper Fig. 9): the vehicle relocates on
/// the sonar fix of the departure landmark to `point`, then takes the leg's heading.
struct Relocation {
  Vec2 point;  ///< plan.json `departure_point`: the centre of a largest disk certified in the link set
  /// plan.json `clearance_m`: the radius of that disk, certified inside the leg's link set
  /// Dep ∩ BACKF less the margin (with --relocation-error-m r, BACKF is not eroded by r here:
  /// the written departure set is, and eroding twice would only shrink the clearance). A vehicle
  /// that starts the leg anywhere within it of `point` flies a certified leg.
  double clearance_m = 0;
  /// plan.json `from_landmark`: `point` from the departure landmark's reference point (its
  /// charted point, or a shape's first vertex: `reference`), as a sonar fix measures it.
  double range_m = 0;
  double bearing_deg = 0;  ///< compass bearing from the reference point to `point`, [0, 360)
  std::string reference;   ///< "point" or "first_vertex"
};

/// One leg of a plan, with landmark indices into the map: 0 … n−1 are map.landmarks, n … are
/// the targets in the map's order (the order of motion::Scene), −1 is the start.
struct PlanLeg {
  int from = -1;                         ///< departure landmark index, −1 for the start
  int to = 0;                            ///< goal landmark index
  double heading_deg = 0;                ///< commanded heading, degrees clockwise from North
  PlainPolygonSet departure;             ///< where the leg may start (local metres); empty for a point start
  std::optional<Vec2> start_point;       ///< a point start (local metres), written as a GeoJSON Point
  std::optional<Relocation> relocation;  ///< legs after the first: where and how the leg starts
  double departure_area_m2 = 0;          ///< the area of the (exact) departure set, square metres
  std::array<double, 2> distance_m{0, 0};  ///< the planner's bounds on the travel to detection
  std::array<double, 2> duration_s{0, 0};  ///< the same in seconds at speed_mps·[1 ± speed_error]
  /// plan.json `timeout_region` (issue #28): where the vehicle may be when duration_s[1] has
  /// passed with nothing detected, an outer set written around (every such position lies in
  /// it); empty in plans written before it existed.
  PlainPolygonSet timeout_region;
  /// plan.json `miss_robust`: with the goal missed, nothing else may be detected (nor an
  /// obstacle entered) before the timeout; nothing in plans written before it existed.
  std::optional<bool> miss_robust;
  std::string miss_risk;  ///< plan.json `miss_risk`: not robust, the id of what may be detected
  /// plan.json `recovery` {legs, resumes_at} (`plan --recovery`): a certified chain from the
  /// convex hull of the timeout region (its first leg's departure, a polygon start) to the
  /// landmark `resumes_at`: the target, or else the departure landmark of a later leg, where the
  /// plan resumes with that leg's relocation. Legs like any other; empty when there is none.
  std::vector<PlanLeg> recovery;
  int resumes_at = -1;      ///< landmark index where the recovery ends (−1: no recovery)
  std::string no_recovery;  ///< plan.json `no_recovery`: why there is none (a certified no-plan)
};

/// The largest `recovery_turn_m`, metres: a turn longer than a sonar's range is a manoeuvre.
constexpr int kMaxRecoveryTurn_m = 1000;

/// The resolution and search options a plan was made with (plan.json's "parameters"; the
/// sensor and motion written beside them are the map's).
struct PlanParameters {
  double heading_cell_deg = 2.5;  ///< heading cell width, degrees
  int k = 8;                      ///< candidate edges per landmark
  double tol_m = 0.01;            ///< arc tolerance, metres
  double margin_m = 0;            ///< margin inside the exact link sets, metres
  double relocation_error_m = 0;  ///< relocation error radius, metres
  long long memory_mb = 2048;     ///< the caches' memory budget, MiB
  bool full_graph = false;        ///< every candidate edge was evaluated
  /// The current the plan is certified for, m/s (parameters.motion.current_mps): `plan
  /// --current-mps` may set it apart from the map's; 0 when absent (plans of still water).
  double current_mps = 0;
  /// `plan --miss-robust` (parameters.miss_robust, written when true): every leg is miss-robust.
  bool miss_robust = false;
  /// `plan --recovery-turn-m` (parameters.recovery_turn_m, written when > 0): how far the vehicle
  /// may move while it turns, at a timeout, onto its recovery's first heading. Each recovery
  /// starts from the timeout region grown by it, so a recovery holds after such a turn.
  double recovery_turn_m = 0;
};

/// A plan as written in plan.json.
struct PlanFile {
  bool found = false;  ///< status "found" (else "no_plan", with `reason`)
  std::string reason;
  int method = 1;             ///< departure method: 1 leave while seeing, 2 turn on the spot
  std::string map_file;       ///< the map file as given to `revisit plan` (empty: not written)
  PlanParameters parameters;  ///< how the plan was made
  std::vector<PlanLeg> legs;  ///< start → … → target (a tour: through every target in `tour` order)
  std::vector<int> tour;      ///< the targets' indices in visiting order (one for a one-target map)
  double cost_m = 0;          ///< sum of centroid distances along the legs (infinite: no plan)
  int candidate_edges = 0;    ///< candidate edges of the search
  int evaluated_edges = 0;    ///< edges evaluated by the search
};

/// The landmark with index i (map.landmarks, then the targets from index map.landmarks.size()).
const Landmark& landmark_at(const Map& map, int i);

/// Number of landmarks including the targets.
int landmark_count(const Map& map);

/// The id of node i (−1: "start").
std::string node_name(const Map& map, int i);

/// Where the recovery of legs[k] resumes the plan: the first later leg that leaves from its
/// `resumes_at`, when that is a landmark (not a target); nothing otherwise, or when no later leg
/// leaves from it (a plan the reader refuses).
std::optional<std::size_t> resumed_leg(const std::vector<PlanLeg>& legs, std::size_t k, const Map& map);

/// plan.json `map.fingerprint`: a digest of the map's start, landmarks, targets, obstacles and
/// origin ("fnv1a64:" and 16 hex digits). A plan read against a map of another fingerprint is
/// refused, so a mission is never exported, nor a plan simulated, on a moved map.
std::string map_fingerprint(const Map& map);

/// The relocation to `point` from the departure landmark (its reference point: the charted
/// point, or a shape's first vertex), with the certified `clearance_m`.
Relocation relocation_at(const Landmark& departure, const Vec2& point, double clearance_m);

/// Parses plan.json text (`source` names it in messages) and checks it against `map`; throws
/// revisit::Error naming the file, the feature and the fix for malformed JSON, unknown ids, a
/// broken chain, a departure that is not a closed MultiPolygon (or the start Point), or a
/// sensor/motion different from the map's.
PlanFile parse_plan(const std::string& json_text, const std::string& source, const Map& map);

/// Reads and checks the plan file at `path` (see parse_plan).
PlanFile read_plan(const std::string& path, const Map& map);

/// The text of plan.json for `plan`, made on `map` (two-space indented JSON, keys sorted, a
/// final newline): ids from the map, the sensor and motion from the map, the rest from the
/// plan; a leg with a departure point writes a GeoJSON Point, else a MultiPolygon of its
/// departure set. parse_plan reads it back to the same values.
std::string plan_json(const PlanFile& plan, const Map& map);

}  // namespace revisit::io::plan
