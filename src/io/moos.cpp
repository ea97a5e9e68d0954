#include "revisit/io/moos.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>

#include "revisit/core/error.h"

namespace revisit::io {
namespace {

/// A number as the shortest text that reads back as the same double (nlohmann's dump).
std::string num(double v) { return nlohmann::json(v).dump(); }

std::string fixed3(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.3f", v);
  return buf;
}

/// One behaviour block; `params` are (name, value) pairs, aligned.
std::string block(const std::string& type, const std::vector<std::pair<std::string, std::string>>& params) {
  std::size_t width = 0;
  for (const auto& p : params) width = std::max(width, p.first.size());
  std::string s = "Behavior = " + type + "\n{\n";
  for (const auto& [k, v] : params) s += "  " + k + std::string(width - k.size(), ' ') + " = " + v + "\n";
  return s + "}\n\n";
}

std::string entry(int method, bool first) {
  if (first) return "from the start point: dive there, then take the heading";
  return method == 1
             ? "method 1: leave while the sonar still sees the departure landmark (turn to the heading at "
               "once)"
             : "method 2: stop at the departure landmark, turn on the spot to the heading, then leave";
}

}  // namespace

Mission make_mission(const Map& map, const io::PlanFile& plan, const std::string& source, double speed_mps,
                     double depth_m, double turn_s) {
  if (!plan.found || plan.legs.empty())
    throw Error(source + ": status: the plan file holds no plan (" +
                (plan.reason.empty() ? "no_plan" : plan.reason) +
                "); there is no mission to export: plan again (another map, method or heading cell)");
  if (!(std::isfinite(speed_mps) && speed_mps > 0))
    throw Error(Parameter{"speed_mps"}, "must be a finite speed > 0 (m/s), got " + num(speed_mps));
  if (!(std::isfinite(depth_m) && depth_m >= 0))
    throw Error(Parameter{"depth_m"},
                "must be a finite depth >= 0 (metres, positive down), got " + num(depth_m));
  if (!(std::isfinite(turn_s) && turn_s >= 0))
    throw Error(Parameter{"turn_s"}, "must be a finite time >= 0 (seconds), got " + num(turn_s));
  Mission m;
  m.turn_s = plan.method == 2 ? turn_s : 0;
  m.name = map.name;
  m.plan_source = source;
  m.method = plan.method;
  m.speed_mps = speed_mps;
  m.speed_error = map.motion.speed_error;
  m.heading_error_deg = map.motion.heading_error_deg;
  m.depth_m = depth_m;
  const double slow = speed_mps * (1 - map.motion.speed_error),
               fast = speed_mps * (1 + map.motion.speed_error);
  for (std::size_t i = 0; i < plan.legs.size(); ++i) {
    const io::PlanLeg& l = plan.legs[i];
    MissionLeg leg;
    leg.number = static_cast<int>(i) + 1;
    leg.from = io::node_name(map, l.from);
    leg.to = io::node_name(map, l.to);
    leg.heading_deg = l.heading_deg;
    leg.distance_max_m = l.distance_m[1];
    if (speed_mps == map.motion.speed_mps && l.duration_s[1] > 0) {
      leg.duration_min_s = l.duration_s[0];
      leg.duration_max_s = l.duration_s[1];
    } else {
      // Rounded outward, as the planner does: still bounds.
      leg.duration_min_s = std::floor(l.distance_m[0] / fast * 1e3) / 1e3;
      leg.duration_max_s = std::ceil(l.distance_m[1] / slow * 1e3) / 1e3;
    }
    if (i > 0) leg.duration_max_s += m.turn_s;
    if (!(leg.duration_max_s > 0))
      throw Error(source + ": legs[" + std::to_string(i) +
                  "].distance_m: no positive longest distance, so the leg has no "
                  "timeout; give a plan.json written by `revisit plan`");
    m.legs.push_back(std::move(leg));
  }
  return m;
}

std::string moos_behaviour_file(const Mission& m) {
  const int n = static_cast<int>(m.legs.size());
  std::string s;
  s += "//---------------------------------------------------------------------------------------\n";
  s += "// revisit mission \"" + m.name + "\": " + std::to_string(n) + " legs, from " + m.plan_source + "\n";
  s += "// Written by `revisit export --format moos-ivp` for pHelmIvP. Do not edit the legs: each\n";
  s += "// heading and timeout is what the certified plan was computed for.\n";
  s += "//\n";
  s += "// The vehicle's landmark detector (its forward-looking sonar) MUST post\n";
  s += "//     LEG = k+1    as soon as it detects leg k's goal landmark\n";
  s += "// (LEG = " + std::to_string(n + 1) + " when the target, the goal of leg " + std::to_string(n) +
       ", is detected).\n";
  s += "// Leg k is flown while LEG = k. The first landmark detected on a leg IS its goal (the plan\n";
  s += "// guarantees it): the detector needs no identification, only a detection.\n";
  s += "// Headings are degrees clockwise from TRUE North; the magnetic declination (and the\n";
  s += "// compass deviation) is the vehicle's to apply. The plan assumes a compass within +/-" +
       num(m.heading_error_deg) + " deg\n";
  s += "// and a speed of " + num(m.speed_mps) + " m/s +/- " + num(m.speed_error * 100) + " %.\n";
  s += "// How a leg is entered: the first from the start point; the others by " +
       std::string(m.method == 1 ? "method 1: leave while\n// seeing the departure landmark (turn to the "
                                   "next heading at once, without stopping)."
                                 : "method 2: on detecting\n// the departure landmark, stop, turn on the "
                                   "spot to the next heading, then leave.") +
       "\n";
  if (m.method == 2)
    s += "// The turn on the spot runs under the next leg's condition, so its time counts in that leg's\n"
         "// duration: legs 2.." +
         std::to_string(n) + " allow " + num(m.turn_s) + " s for it (export --turn-s).\n";
  s += "// Timeout: each heading behaviour's duration is the leg's LONGEST time to detection (at the\n";
  s += "// slowest speed); if the goal is not detected by then, its endflag posts LEG = abort and the\n";
  s += "// vehicle comes to the surface (depth 0, speed 0). Durations count only while the leg runs\n";
  s += "// (duration_idle_decay = false).\n";
  s += "//\n";
  s += "// leg  heading_deg  duration_s  from -> to\n";
  for (const MissionLeg& l : m.legs) {
    char line[160];
    std::snprintf(line, sizeof line, "// %3d  %11s  %10s  ", l.number, num(l.heading_deg).c_str(),
                  fixed3(l.duration_max_s).c_str());
    s += line + l.from + " -> " + l.to + "\n";
  }
  s += "//---------------------------------------------------------------------------------------\n\n";
  s += "initialize LEG = 1\n\n";
  for (const MissionLeg& l : m.legs) {
    const std::string k = std::to_string(l.number), condition = "LEG = " + k;
    s += "//----- leg " + k + ": " + l.from + " -> " + l.to + " (" + entry(m.method, l.number == 1) + ")\n";
    s += block("BHV_ConstantHeading", {{"name", "leg" + k + "_heading"},
                                       {"pwt", "100"},
                                       {"condition", condition},
                                       {"heading", num(l.heading_deg)},
                                       {"duration", fixed3(l.duration_max_s)},
                                       {"duration_idle_decay", "false"},
                                       {"endflag", "LEG = abort"}});
    s += block("BHV_ConstantSpeed", {{"name", "leg" + k + "_speed"},
                                     {"pwt", "100"},
                                     {"condition", condition},
                                     {"speed", num(m.speed_mps)}});
    s += block("BHV_ConstantDepth", {{"name", "leg" + k + "_depth"},
                                     {"pwt", "100"},
                                     {"condition", condition},
                                     {"depth", num(m.depth_m)}});
  }
  const auto surface = [&s](const std::string& tag, const std::string& condition, const std::string& why) {
    s += "//----- " + why + ": come to the surface\n";
    s += block("BHV_ConstantDepth",
               {{"name", tag + "_surface"}, {"pwt", "100"}, {"condition", condition}, {"depth", "0"}});
    s += block("BHV_ConstantSpeed",
               {{"name", tag + "_stop"}, {"pwt", "100"}, {"condition", condition}, {"speed", "0"}});
  };
  surface("abort", "LEG = abort", "a leg timed out (its goal was not detected in time)");
  surface("arrived", "LEG = " + std::to_string(n + 1), "the target is detected: the mission is done");
  return s;
}

std::string operator_sheet(const Mission& m, const std::string& bhv_name) {
  std::string s = "# Mission " + m.name + " — operator's sheet\n\n";
  s += "From `" + m.plan_source + "` (method " + std::to_string(m.method) + "); behaviours in `" + bhv_name +
       "` (MOOS-IvP, pHelmIvP). Speed " + num(m.speed_mps) + " m/s (± " + num(m.speed_error * 100) +
       " %), depth " + num(m.depth_m) + " m, compass within ±" + num(m.heading_error_deg) + "°.\n\n";
  s += "Headings are degrees clockwise from **true** North: the vehicle applies the magnetic declination.\n";
  s += "The vehicle's detector posts `LEG = k+1` when it detects leg k's goal; the first landmark detected "
       "on\n";
  s += "a leg is its goal (certified by the plan).\n";
  s += m.method == 1 ? "Legs after the first are entered by **method 1**: leave while the sonar still sees "
                       "the departure landmark.\n"
                     : "Legs after the first are entered by **method 2**: stop at the departure landmark, "
                       "turn on the spot, leave.\n";
  s += "\n| leg | from | to | heading (° true) | longest distance (m) | time to detection (s) | timeout (s) "
       "|\n";
  s += "|---:|---|---|---:|---:|---:|---:|\n";
  for (const MissionLeg& l : m.legs)
    s += "| " + std::to_string(l.number) + " | " + l.from + " | " + l.to + " | " + num(l.heading_deg) +
         " | " + fixed3(l.distance_max_m) + " | " + fixed3(l.duration_min_s) + " – " +
         fixed3(l.duration_max_s) + " | " + fixed3(l.duration_max_s) + " |\n";
  s += "\n## On a timeout\n\n";
  s += "A leg whose goal is not detected within its timeout posts `LEG = abort`: the vehicle stops and comes "
       "to the\n";
  s += "surface. That only happens if an assumption of the plan failed (compass worse than ±" +
       num(m.heading_error_deg) + "°, speed slower\n";
  s += "than " + num(m.speed_mps * (1 - m.speed_error)) +
       " m/s, a current, a missed detection, a landmark that moved or is not where the chart says).\n";
  s += "The vehicle no longer knows where it is relative to the landmarks: do **not** resume the mission "
       "from where it\n";
  s += "surfaced. Take a GPS fix, recover it or bring it back to the start point and restart from leg 1 "
       "(`LEG = 1`),\n";
  s +=
      "and report which leg timed out (check the compass calibration and the detector on that leg's goal).\n";
  s += "\n## On arrival\n\n";
  s += "When the target (" + m.legs.back().to +
       ") is detected the vehicle posts `LEG = " + std::to_string(m.legs.size() + 1) +
       "`, stops and surfaces.\n";
  return s;
}

}  // namespace revisit::io
