// revisit::sim plan file — reads a plan.json (DESIGN.md §6, written by `revisit plan`) into
// plain values for the simulator, and checks it against the map it claims to be for: known
// ids, a chain start → … → target, the sensor and motion it was planned with. No CGAL.
#pragma once

#include <array>
#include <optional>
#include <string>
#include <vector>

#include "revisit/core/map.h"
#include "revisit/core/plain_polygon.h"

namespace revisit::sim {

/// One leg of a plan, with landmark indices into the map: 0 … n−1 are map.landmarks, n … are
/// the targets in the map's order (the order of motion::Scene), −1 is the start.
struct PlanLeg {
  int from = -1;                        ///< departure landmark index, −1 for the start
  int to = 0;                           ///< goal landmark index
  double heading_deg = 0;               ///< commanded heading, degrees clockwise from North
  PlainPolygonSet departure;            ///< where the leg may start (local metres); empty for a point start
  std::optional<Vec2> departure_point;  ///< a point start (local metres)
  std::array<double, 2> distance_m{0, 0};  ///< the planner's bounds on the travel to detection
  std::array<double, 2> duration_s{0, 0};  ///< the same in seconds at speed_mps·[1 ± speed_error]
};

/// A plan as written in plan.json.
struct PlanFile {
  bool found = false;  ///< status "found" (else "no_plan", with `reason`)
  std::string reason;
  int method = 1;             ///< departure method: 1 leave while seeing, 2 turn on the spot
  std::vector<PlanLeg> legs;  ///< start → … → target (a tour: through every target in `tour` order)
  std::vector<int> tour;      ///< the targets' indices in visiting order (one for a one-target map)
};

/// The landmark with index i (map.landmarks, then the targets from index map.landmarks.size()).
const Landmark& landmark_at(const Map& map, int i);

/// Number of landmarks including the targets.
int landmark_count(const Map& map);

/// The id of node i (−1: "start").
std::string node_name(const Map& map, int i);

/// Parses plan.json text (`source` names it in messages) and checks it against `map`; throws
/// revisit::Error naming the file, the feature and the fix for malformed JSON, unknown ids, a
/// broken chain, a departure that is not a closed MultiPolygon (or the start Point), or a
/// sensor/motion different from the map's.
PlanFile parse_plan(const std::string& json_text, const std::string& source, const Map& map);

/// Reads and checks the plan file at `path` (see parse_plan).
PlanFile read_plan(const std::string& path, const Map& map);

}  // namespace revisit::sim
