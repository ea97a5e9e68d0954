// revisit::io mission export — a plan (io/plan_file.h) as a mission a vehicle can fly: a
// MOOS-IvP behaviour file for pHelmIvP (one BHV_ConstantHeading per leg, switched by the
// MOOS variable LEG that the vehicle's landmark detector advances, with the leg's longest
// duration as a timeout that aborts to the surface) and an operator's sheet. No CGAL.
#pragma once

#include <string>
#include <vector>

#include "revisit/core/map.h"
#include "revisit/io/plan_file.h"

namespace revisit::io {

/// One leg as the vehicle flies it.
struct MissionLeg {
  int number = 1;             ///< 1, 2, … (the value of LEG while it is flown)
  std::string from, to;       ///< landmark ids ("start" for the first leg)
  double heading_deg = 0;     ///< commanded compass heading, degrees clockwise from true North
  double distance_max_m = 0;  ///< longest travel until the goal is certainly detected
  double duration_min_s = 0;  ///< earliest detection at the fastest speed (s)
  double duration_max_s = 0;  ///< latest detection at the slowest speed: the leg's timeout (s)
};

/// A mission: the legs and how they are flown.
struct Mission {
  std::string name;         ///< the map's name
  std::string plan_source;  ///< the plan file it comes from
  int method = 1;           ///< 1 leave while seeing the departure landmark, 2 stop, turn on the spot, leave
  double speed_mps = 1;     ///< commanded speed
  double speed_error = 0;   ///< relative speed error of the map
  double heading_error_deg = 0;
  double depth_m = 0;  ///< commanded depth while the legs are flown
  double turn_s = 0;   ///< method 2: time allowed for the turn on the spot, added to legs 2…N's timeouts
  std::vector<MissionLeg> legs;
};

/// The mission of a found plan on `map` at `speed_mps` (durations are the plan's duration_s
/// when the speed is the map's; otherwise distance_m over speed·[1 ± speed_error], rounded
/// outward to the millisecond) and `depth_m`; with method 2, `turn_s` (the turn on the spot,
/// which runs under the leg's condition) is added to the timeout of every leg but the first.
/// Throws revisit::Error, naming `source` (the plan file) or the flag, for a plan with no legs
/// (no_plan), a speed <= 0, a depth < 0 or a turn time < 0.
Mission make_mission(const Map& map, const io::PlanFile& plan, const std::string& source, double speed_mps,
                     double depth_m, double turn_s = 0);

/// The MOOS-IvP behaviour file (.bhv) of the mission: `initialize LEG = 1`; per leg k a
/// BHV_ConstantHeading (condition LEG = k, heading, duration = duration_max_s with
/// duration_idle_decay = false, endflag LEG = abort) with a BHV_ConstantSpeed and a
/// BHV_ConstantDepth under the same condition; surfacing behaviours for LEG = abort and for
/// LEG = N+1 (the target detected). A header comment says what the vehicle must post.
std::string moos_behaviour_file(const Mission& mission);

/// The operator's sheet (Markdown): the legs as a table and what to do on a timeout.
std::string operator_sheet(const Mission& mission, const std::string& bhv_name);

}  // namespace revisit::io
