// revisit::io::mission mission export — a plan (io/plan/plan_file.h) as a whole dive that pHelmIvP flies as
// written (DESIGN.md §11): a dive phase at the start point, then per leg after the first a
// relocation to the leg's departure point (through a lead-in point behind it, so that the
// vehicle arrives on the leg's heading) and the leg itself (constant heading, speed and depth,
// the leg's longest duration as the timeout). Phases are switched by the vehicle's detector
// (SONAR_DETECTION) and navigator (NAV_*); an abort is latched in REVISIT_ABORT. Departure
// points are in the helm's local frame (MOOSGeodesy's UTM grid around LatOrigin/LongOrigin,
// converted with GeographicLib). Also the operator's contract (mission.md). No CGAL.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "revisit/core/map.h"
#include "revisit/io/plan/plan_file.h"

namespace revisit::io::mission {

/// How a leg after the first is reached: the relocation flown on the sonar fix of its
/// departure landmark.
struct MissionRelocation {
  Vec2 point_local;    ///< plan.json departure_point (map-local ENU metres)
  Vec2 point_helm;     ///< the same point in the helm's x/y (metres)
  Vec2 lead_in_helm;   ///< lead_in_m behind point_helm along the leg's heading (helm x/y)
  Vec2 pre_helm;       ///< 3 lead_in_m behind point_helm: where the vehicle turns onto the line
  Vec2 beyond_helm;    ///< lead_in_m / 5 past point_helm: the end of the first pass (the last fix)
  Vec2 approach_helm;  ///< 2/3 lead_in_m behind point_helm: the constant-heading approach starts here
  /// Where the approach ends, crossing the line through it across the leg: the helm's latency
  /// before point_helm (at most a quarter of the clearance), so that the leg starts about on it.
  Vec2 marker_helm;
  double clearance_m = 0;       ///< plan.json clearance_m: the leg is certified from this disk
  double capture_radius_m = 0;  ///< the approach's capture radius: a tenth of the clearance
  double range_m = 0;           ///< plan.json from_landmark.range_m
  double bearing_deg = 0;       ///< plan.json from_landmark.bearing_deg (true, from the landmark)
  std::string reference;        ///< "point" or "first_vertex"
  double timeout_s = 0;         ///< the relocation's time limit (REVISIT_ABORT = relocateK_timeout)
};

/// One leg as the vehicle flies it.
struct MissionLeg {
  int number = 1;               ///< 1, 2, … (the value of REVISIT_LEG while it is flown)
  std::string from, to;         ///< landmark ids ("start" for the first leg)
  double heading_deg = 0;       ///< the plan's heading, degrees clockwise from true North
  double helm_heading_deg = 0;  ///< what the .bhv commands: heading_deg on the course domain's grid
  double distance_max_m = 0;    ///< longest travel until the goal is certainly detected
  /// Earliest detection at the fastest speed (s): an earlier one is certainly not the goal, and
  /// aborts (legK_early_detection). Leg 1's counts from the dive's start.
  double duration_min_s = 0;
  double duration_max_s = 0;  ///< latest detection at the slowest speed: the leg's timeout (s)
  std::optional<MissionRelocation> relocation;  ///< every leg but the first (and a recovery's first)
  /// What follows the goal's detection: the number of the leg relocated to next, or 0 when the
  /// goal is the target (arrived).
  int after_detection = 0;
  /// What follows the timeout: 0 an abort (legK_timeout), else the number of the first leg of
  /// this leg's recovery, flown after the turn onto its heading.
  int after_timeout = 0;
  /// A recovery's leg: the number of the plan's leg whose timeout it follows (0: a plan's leg).
  int recovery_of = 0;
  /// A recovery's first leg: the turn onto its heading lasts this long (s) before the leg's clock
  /// starts: the plan's recovery_turn_m at the fastest speed over the ground, less the helm's
  /// latency (the turn flown, timer and latency, stays within recovery_turn_m).
  double turn_time_s = 0;
};

/// Choices of the export that are not in the plan.
struct MissionOptions {
  double speed_mps = 1;   ///< commanded speed
  double depth_m = 0;     ///< commanded depth of the legs and relocations (metres, positive down)
  double turn_s = 0;      ///< method 2: time allowed for the turn, added to legs 2…N's timeouts
  double lead_in_m = 15;  ///< how far behind a departure point the approach starts (metres)
  /// The dive's time limit (s); 0: leg 1's longest duration.
  double dive_timeout_s = 0;
};

/// A mission: the legs and how they are flown.
struct Mission {
  std::string name;         ///< the map's name
  std::string plan_source;  ///< the plan file it comes from
  int method = 1;           ///< 1 leave while seeing the departure landmark, 2 stop, turn on the spot, leave
  double speed_mps = 1;     ///< commanded speed
  double speed_error = 0;   ///< relative speed error of the map
  double heading_error_deg = 0;  ///< α of the map
  double current_mps = 0;        ///< the current the plan is certified for (plan.json)
  double depth_m = 0;            ///< commanded depth while the legs are flown
  double depth_tolerance_m = 0;  ///< the dive ends when NAV_DEPTH >= depth_m − this
  double turn_s = 0;             ///< method 2: time allowed for the turn on the spot
  double lead_in_m = 15;         ///< approach length behind each departure point
  double dive_timeout_s = 0;     ///< the dive's time limit (REVISIT_ABORT = dive_timeout)
  Sensor sensor;                 ///< the map's sonar (for the operator's sheet)
  /// The helm frame: MOOSGeodesy's UTM grid around origin (true), or the map's own local
  /// metres when the map has no origin (false).
  bool geo = false;
  GeoOrigin origin;                 ///< LatOrigin / LongOrigin of the vehicle's .moos (when geo)
  std::string utm_zone;             ///< e.g. "17N" (when geo)
  double course_step_deg = 1;       ///< the helm's course domain resolution
  double heading_rounding_deg = 0;  ///< largest |helm_heading_deg − heading_deg| over the legs
  /// Largest angle, over the legs' start points, between the plan frame's North (its y axis)
  /// and true North, for the leg's direction: headings are written true, as planned.
  double frame_north_error_deg = 0;
  double meridian_convergence_deg = 0;  ///< grid North from true North at the origin (when geo)
  /// The plan's legs, then the recoveries' (numbered on from them, in the order of the legs whose
  /// timeouts they follow).
  std::vector<MissionLeg> legs;
  int plan_legs = 0;           ///< how many of `legs` are the plan's
  double recovery_turn_m = 0;  ///< plan.json parameters.recovery_turn_m
  /// The plan's recoveries the mission does not fly, and why (one line each).
  std::vector<std::string> recoveries_not_flown;
};

/// The mission of a found plan on `map`. Durations are the plan's duration_s when the speed is
/// the map's; otherwise distance_m over speed·[1 ± speed_error], rounded outward to the
/// millisecond. Throws revisit::Error, naming `source` (the plan file) or the flag, for a plan
/// with no legs (no_plan), a leg after the first without departure_point (a plan.json of a
/// revisit before relocations), a speed <= 0, a depth < 0, a turn time < 0, a lead-in <= 0, a
/// dive timeout < 0, or departure points in another UTM zone than the map's origin.
Mission make_mission(const Map& map, const io::plan::PlanFile& plan, const std::string& source,
                     const MissionOptions& options);

/// The MOOS-IvP behaviour file (.bhv): the phases dive → leg 1 → (relocate → approach → leg k)…
/// → arrived, with the abort latched in REVISIT_ABORT. A header comment says what the vehicle
/// must post.
std::string moos_behaviour_file(const Mission& mission);

/// The helm's domain lines for pHelmIvP's configuration (course, speed and depth), one a line.
std::vector<std::string> helm_domain(const Mission& mission);

/// The operator's contract (Markdown): the helm configuration, what the detector and the
/// navigator post, the legs, the error budget α must cover, what each abort means and how to
/// restart.
std::string operator_sheet(const Mission& mission, const std::string& bhv_name);

}  // namespace revisit::io::mission
