#include "revisit/io/mission/moos.h"

#include <GeographicLib/Geodesic.hpp>
#include <GeographicLib/LocalCartesian.hpp>
#include <GeographicLib/UTMUPS.hpp>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <nlohmann/json.hpp>

#include "revisit/core/error.h"
#include "revisit/io/files/user_file.h"

namespace revisit::io::mission {
namespace {

constexpr double kPi = 3.14159265358979323846;

/// A number as the shortest text that reads back as the same double (nlohmann's dump): the
/// .bhv keeps the plan's precision.
std::string num(double v) { return nlohmann::json(v).dump(); }

std::string fixed(double v, int digits) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  return buf;
}

double wrap360(double d) {
  d = std::fmod(d, 360.0);
  if (d < 0) d += 360;
  return d >= 360 ? 0 : d;
}

/// Signed difference a − b of two angles, in (−180, 180].
double angle_diff(double a, double b) { return std::remainder(a - b, 360.0); }

/// Unit vector of a compass heading (clockwise from the y axis).
Vec2 unit(double heading_deg) {
  const double r = heading_deg * kPi / 180;
  return {std::sin(r), std::cos(r)};
}

/// The helm's local x/y. With an origin: MOOSGeodesy's LatLong2LocalUTM (pHelmIvP's
/// neighbours built with USE_UTM, as the vendored build is): the UTM easting and northing
/// less the origin's, in the origin's zone. Map-local ENU points go there through WGS-84 (the
/// sea-level inverse of io::geodesy::LocalFrame, redone here: revisit_mission links no CGAL and
/// revisit_map does). Without an origin the helm's frame is the map's own.
class HelmProjection {
 public:
  explicit HelmProjection(const std::optional<GeoOrigin>& origin) : geo_(origin.has_value()) {
    if (!geo_) return;
    origin_ = *origin;
    local_ = GeographicLib::LocalCartesian(origin_.lat_deg, origin_.lon_deg, 0.0);
    double gamma = 0, k = 0;
    GeographicLib::UTMUPS::Forward(origin_.lat_deg, origin_.lon_deg, zone_, northp_, e0_, n0_, gamma, k);
    convergence_deg_ = gamma;
  }
  bool geo() const { return geo_; }
  std::string zone() const { return std::to_string(zone_) + (northp_ ? "N" : "S"); }
  double convergence_deg() const { return convergence_deg_; }

  /// Latitude and longitude of a map-local point at sea level.
  std::pair<double, double> wgs84(const Vec2& p) const {
    double z = 0, lat = 0, lon = 0, h = 0;
    for (int i = 0; i < 20; ++i) {
      local_.Reverse(p.x, p.y, z, lat, lon, h);
      if (std::fabs(h) < 1e-9) break;
      z -= h;
    }
    return {lat, lon};
  }

  /// The helm's x/y of a map-local point; throws revisit::Error (naming `what`) for a point
  /// outside the origin's UTM zone, where MOOSGeodesy's grid jumps.
  Vec2 helm(const Vec2& p, const std::string& what) const {
    if (!geo_) return p;
    const auto [lat, lon] = wgs84(p);
    int zone = 0;
    bool northp = false;
    double x = 0, y = 0, gamma = 0, k = 0;
    GeographicLib::UTMUPS::Forward(lat, lon, zone, northp, x, y, gamma, k);
    if (zone != zone_ || northp != northp_)
      throw Error(what + ": lies in UTM zone " + std::to_string(zone) + (northp ? "N" : "S") +
                  ", the map's origin in " + this->zone() +
                  "; MOOSGeodesy's local grid is not continuous across zones: give the map an origin in "
                  "the zone of the dive");
    return {x - e0_, y - n0_};
  }

  /// The direction of the map-local heading `heading_deg` at `p` in the helm's grid (degrees
  /// clockwise from the helm's y axis), from the images of p and a point 10 m along it.
  double helm_heading(const Vec2& p, double heading_deg, const std::string& what) const {
    if (!geo_) return heading_deg;
    const Vec2 u = unit(heading_deg), a = helm(p, what), b = helm({p.x + 10 * u.x, p.y + 10 * u.y}, what);
    return wrap360(std::atan2(b.x - a.x, b.y - a.y) * 180 / kPi);
  }

  /// The true azimuth (degrees) at `p` of the map-local direction `heading_deg`.
  double true_heading(const Vec2& p, double heading_deg) const {
    if (!geo_) return heading_deg;
    const Vec2 u = unit(heading_deg);
    const auto [lat1, lon1] = wgs84(p);
    const auto [lat2, lon2] = wgs84({p.x + 10 * u.x, p.y + 10 * u.y});
    double azi1 = 0, azi2 = 0;
    GeographicLib::Geodesic::WGS84().Inverse(lat1, lon1, lat2, lon2, azi1, azi2);
    return wrap360(azi1);
  }

 private:
  bool geo_ = false;
  GeoOrigin origin_;
  GeographicLib::LocalCartesian local_;
  int zone_ = 0;
  bool northp_ = true;
  double e0_ = 0, n0_ = 0, convergence_deg_ = 0;
};

/// The coarsest course resolution (of these, all dividing 360) on which every heading lies.
double course_step(const std::vector<double>& headings) {
  for (const double step : {1.0, 0.5, 0.25, 0.125, 0.1, 0.05, 0.025, 0.01}) {
    bool all = true;
    for (const double h : headings) {
      const double q = h / step;
      if (std::fabs(q - std::round(q)) > 1e-9) all = false;
    }
    if (all) return step;
  }
  return 0.01;  // finer would make the helm's course domain needlessly large; the rounding is stated
}

using Params = std::vector<std::pair<std::string, std::string>>;

/// One behaviour block; `params` are (name, value) pairs, aligned.
std::string block(const std::string& type, const Params& params) {
  std::size_t width = 0;
  for (const auto& p : params) width = std::max(width, p.first.size());
  std::string s = "Behavior = " + type + "\n{\n";
  for (const auto& [k, v] : params) s += "  " + k + std::string(width - k.size(), ' ') + " = " + v + "\n";
  return s + "}\n\n";
}

/// The conditions of a phase: every mission behaviour also needs REVISIT_ABORT = none, so an
/// abort, once latched, stops the mission whatever is posted later. (pHelmIvP refuses a
/// behaviour name that is a prefix of another: "relocate2" and "relocate2_depth" clash.)
Params phase(const std::string& name, const std::string& phase_value, int leg) {
  Params p{{"name", name}, {"pwt", "100"}, {"condition", "REVISIT_ABORT = none"}};
  if (!phase_value.empty()) p.push_back({"condition", "REVISIT_PHASE = " + phase_value});
  if (leg > 0) p.push_back({"condition", "REVISIT_LEG = " + std::to_string(leg)});
  return p;
}

Params with(Params p, const Params& more) {
  p.insert(p.end(), more.begin(), more.end());
  return p;
}

std::string point(const Vec2& p) { return num(p.x) + "," + num(p.y); }

/// Text for a .bhv comment line: control characters and invalid UTF-8 as escapes, never
/// shortened. A newline in a plan path or a name would end the comment, and the rest of the
/// line would be read as MOOS syntax (a `Behavior = …` block in a path, a live behaviour).
std::string comment(const std::string& s) { return files::printable(s, s.size()); }

/// Text for mission.md prose and table cells: printable, and every character that Markdown or
/// HTML would read as markup escaped (`|` would split a table cell, `<b>` would be a tag). An
/// underscore inside a word stays as it is (CommonMark reads no emphasis there), so that ids
/// like OBSTRN_0226… read and copy as they are.
std::string md(const std::string& s) {
  const std::string t = files::printable(s, s.size());
  const auto word = [&t](std::size_t i) {
    return i < t.size() && std::isalnum(static_cast<unsigned char>(t[i]));
  };
  std::string out;
  for (std::size_t i = 0; i < t.size(); ++i) {
    const char c = t[i];
    if (c == '&')
      out += "&amp;";
    else if (c == '<')
      out += "&lt;";
    else if (c == '>')
      out += "&gt;";
    else if (c == '\\' || c == '`' || c == '|' || c == '*' || c == '[' || c == ']' || c == '~' ||
             (c == '_' && !(i > 0 && word(i - 1) && word(i + 1))))
      out += std::string("\\") + c;
    else
      out += c;
  }
  return out;
}

/// A Markdown code span of `s` (printable): fenced with one backtick more than its longest run
/// of backticks, so that no backtick in a path ends it early (CommonMark; HTML is not read in
/// a code span).
std::string code(const std::string& s) {
  const std::string t = files::printable(s, s.size());
  std::size_t longest = 0, run = 0;
  for (const char c : t) longest = std::max(longest, run = c == '`' ? run + 1 : 0);
  const std::string fence(longest + 1, '`');
  const bool pad = !t.empty() && (t.front() == '`' || t.back() == '`' || t.front() == ' ');
  return fence + (pad ? " " : "") + t + (pad ? " " : "") + fence;
}

/// A round bound as it reads best in a message (1000, 0.001).
std::string fixed_g(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

/// A flag's value within [lo, hi] (finite), else an error naming the flag and its bounds.
void bounded(double v, double lo, double hi, bool lo_open, const std::string& name, const std::string& what) {
  if (!(std::isfinite(v) && (lo_open ? v > lo : v >= lo) && v <= hi))
    throw Error(Parameter{name}, "must be " + what + " in " + (lo_open ? "(" : "[") + fixed_g(lo) + ", " +
                                     fixed_g(hi) + "], got " + num(v));
}

/// How far any leg can travel to its detection on `map`: four times the extent of its
/// features and the start, plus the sonar's range (the planner's rays are twice the domain's
/// diameter), or the map's max_leg_length_m if larger. A bound to refuse nonsense, not a
/// certificate.
double reach_m(const Map& map) {
  double x0 = 0, y0 = 0, x1 = 0, y1 = 0;
  bool any = false;
  const auto add = [&](const Vec2& p) {
    if (!any) x0 = x1 = p.x, y0 = y1 = p.y, any = true;
    x0 = std::min(x0, p.x), x1 = std::max(x1, p.x), y0 = std::min(y0, p.y), y1 = std::max(y1, p.y);
  };
  for (const Vec2& p : map.start.shape) add(p);
  for (const Landmark& l : map.landmarks)
    for (const Vec2& p : l.shape) add(p);
  for (const Landmark& l : map.targets)
    for (const Vec2& p : l.shape) add(p);
  for (const Obstacle& o : map.obstacles)
    for (const Vec2& p : o.polygon) add(p);
  const double r = 4 * (std::hypot(x1 - x0, y1 - y0) + map.start.radius_m + map.sensor.range_max_m);
  return std::max(r, map.motion.max_leg_length_m.value_or(0));
}

/// The legs' timeouts come from plan.json's bounds, checked as the planner writes them
/// (plan.json is the operator's input too): 0 <= min <= max within the map's reach, and
/// durations that are the distances at the map's speed bounds (over the ground, in the plan's
/// `current`), rounded outward to a millisecond. `w` names the leg in messages.
void check_leg_bounds(const Map& map, const io::plan::PlanLeg& l, const std::string& w, double current) {
  const double d0 = l.distance_m[0], d1 = l.distance_m[1], reach = reach_m(map);
  if (!(d0 >= 0 && d0 <= d1 && d1 > 0 && d1 <= reach))
    throw Error(w + ".distance_m: [" + num(d0) + ", " + num(d1) +
                "] is not 0 <= min <= max with 0 < max <= " + fixed_g(std::round(reach)) +
                " m (four times the extent of map " + comment(map.source) +
                " plus the sonar's range); give the plan.json that `revisit plan` wrote for this map");
  if (l.duration_s[1] > 0) {
    // Over the ground, in the plan's current (as the planner writes them).
    Motion ground = map.motion;
    ground.current_mps = current;
    const double t0 = std::floor(d0 / ground.fastest_ground_speed_mps() * 1e3) / 1e3,
                 t1 = std::ceil(d1 / ground.slowest_ground_speed_mps() * 1e3) / 1e3;
    if (!(std::fabs(l.duration_s[0] - t0) <= 1.01e-3 && std::fabs(l.duration_s[1] - t1) <= 1.01e-3))
      throw Error(w + ".duration_s: [" + num(l.duration_s[0]) + ", " + num(l.duration_s[1]) +
                  "] s is not distance_m [" + num(d0) + ", " + num(d1) + "] at the map's speed " +
                  num(map.motion.speed_mps) + " m/s +/- " + num(map.motion.speed_error * 100) + " %" +
                  (current > 0 ? " in a current of " + num(current) + " m/s" : std::string()) +
                  " (expected [" + num(t0) + ", " + num(t1) +
                  "] s); give the plan.json that `revisit plan` wrote for this map");
  }
}

/// The relocation flown to the departure point of leg `l` (after the first), in the helm's
/// frame; `slow` is the slowest speed over the ground.
/// How long after the crossing of the approach's line a leg starts in pHelmIvP at AppTick 4.
constexpr double kHelmLatency_s = 0.3;

MissionRelocation mission_relocation(const Map& map, const io::plan::PlanLeg& l, const std::string& w,
                                     const HelmProjection& frame, const MissionOptions& o, double slow) {
  const io::plan::Relocation& r = *l.relocation;
  // The departure disk lies where the departure landmark is in the sonar's range.
  if (!(r.clearance_m <= map.sensor.range_max_m))
    throw Error(w + ".clearance_m: " + num(r.clearance_m) + " m is more than the sonar's range " +
                num(map.sensor.range_max_m) +
                " m, so no departure disk has it; give the plan.json that `revisit plan` wrote for this map");
  MissionRelocation rel;
  rel.point_local = r.point;
  rel.clearance_m = r.clearance_m;
  // The approach ends where the vehicle crosses the line through the point across the leg
  // (capture_line), so the radius only bounds how early it may end along the leg: a tenth of the
  // clearance, which leaves nine tenths for the navigator's error and the cross-track error.
  rel.capture_radius_m = r.clearance_m / 10;
  rel.range_m = r.range_m;
  rel.bearing_deg = r.bearing_deg;
  rel.reference = r.reference;
  rel.point_helm = frame.helm(r.point, w + ".departure_point");
  const Vec2 u = unit(frame.helm_heading(r.point, l.heading_deg, w + ".departure_point"));
  rel.lead_in_helm = {rel.point_helm.x - o.lead_in_m * u.x, rel.point_helm.y - o.lead_in_m * u.y};
  rel.pre_helm = {rel.point_helm.x - 3 * o.lead_in_m * u.x, rel.point_helm.y - 3 * o.lead_in_m * u.y};
  rel.beyond_helm = {rel.point_helm.x + o.lead_in_m / 5 * u.x, rel.point_helm.y + o.lead_in_m / 5 * u.y};
  // The approach holds the leg's compass heading, so the true course drifts from the line by
  // sin(compass bias) per metre, unseen by the helm; but the heading must settle within it after
  // the track following, which held the line against that drift (a step of up to the bias).
  // Two thirds of a lead-in: in tests/moos a third left up to 1° of heading error at the leg's
  // start, a whole lead-in up to 0.09° but a drift of most of the clearance.
  rel.approach_helm = {rel.point_helm.x - o.lead_in_m * 2 / 3 * u.x,
                       rel.point_helm.y - o.lead_in_m * 2 / 3 * u.y};
  // The helm ends the approach at its first iteration after the crossing, and the leg starts
  // at the next: at AppTick 4 with MOOS's comms, about 0.3 s later (measured in tests/moos:
  // 0.34 m past the point at 1 m/s, at the median). Crossing that much before the point puts the
  // leg's start about on it; a quarter of the clearance at most, so a helm without the latency
  // still starts inside the disk.
  const double early = std::min(kHelmLatency_s * o.speed_mps, r.clearance_m / 4);
  rel.marker_helm = {rel.point_helm.x - early * u.x, rel.point_helm.y - early * u.y};
  // From wherever the goal was detected (within the sonar's range of it) out to 3 lead-ins
  // behind the point and past it, twice, three times over at the slowest speed: a relocation
  // that takes longer is lost, not slow.
  rel.timeout_s = std::ceil(3 * (map.sensor.range_max_m + r.range_m + 13 * o.lead_in_m) / slow * 1e3) / 1e3;
  return rel;
}

/// The mission's own fields (not its legs) from the map, the plan and the flags (checked here).
Mission mission_fields(const Map& map, const io::plan::PlanFile& plan, const std::string& source,
                       const MissionOptions& o, const HelmProjection& frame) {
  // The flags' bounds are the map's where a map has the same field (motion.speed_mps).
  bounded(o.speed_mps, 1e-3, 1e3, false, "speed_mps", "a speed (m/s, as a map's motion.speed_mps)");
  bounded(o.depth_m, 0, 11000, false, "depth_m", "a depth (metres, positive down)");
  bounded(o.turn_s, 0, 86400, false, "turn_s", "a time (seconds)");
  bounded(o.lead_in_m, 0, 10000, true, "lead_in_m", "a distance (metres behind each departure point)");
  bounded(o.dive_timeout_s, 0, 86400, false, "dive_timeout_s",
          "a time (seconds; 0: leg 1's longest duration)");
  Mission m;
  m.turn_s = plan.method == 2 ? o.turn_s : 0;
  m.name = map.name;
  m.plan_source = source;
  m.method = plan.method;
  m.recovery_turn_m = plan.parameters.recovery_turn_m;
  m.speed_mps = o.speed_mps;
  m.speed_error = map.motion.speed_error;
  m.heading_error_deg = map.motion.heading_error_deg;
  m.current_mps = plan.parameters.current_mps;
  m.depth_m = o.depth_m;
  // The dive ends a little above the commanded depth: a depth controller settles from above.
  m.depth_tolerance_m = std::max(0.25, 0.02 * o.depth_m);
  m.lead_in_m = o.lead_in_m;
  m.sensor = map.sensor;
  m.geo = frame.geo();
  if (m.geo) {
    m.origin = *map.origin;
    m.utm_zone = frame.zone();
    m.meridian_convergence_deg = frame.convergence_deg();
  }
  return m;
}

}  // namespace

namespace {

/// The speeds over the ground of a mission, in the current the plan is certified for:
/// [v_min − c, v_max + c] at the commanded speed.
struct GroundSpeeds {
  double slow = 0, fast = 0;
};

/// Plan leg `l` (at `w`) as mission leg `number`. `start` is where it starts (its departure
/// point, or for a first leg a point of its start), for the frame's north.
MissionLeg mission_leg(const Map& map, const io::plan::PlanLeg& l, const std::string& w, int number,
                       const HelmProjection& frame, const MissionOptions& o, const GroundSpeeds& v,
                       double current, Mission& m) {
  MissionLeg leg;
  leg.number = number;
  leg.from = io::plan::node_name(map, l.from);
  leg.to = io::plan::node_name(map, l.to);
  leg.heading_deg = l.heading_deg;
  check_leg_bounds(map, l, w, current);
  leg.distance_max_m = l.distance_m[1];
  if (o.speed_mps == map.motion.speed_mps && l.duration_s[1] > 0) {
    leg.duration_min_s = l.duration_s[0];
    leg.duration_max_s = l.duration_s[1];
  } else {
    // Rounded outward, as the planner does: still bounds.
    leg.duration_min_s = std::floor(l.distance_m[0] / v.fast * 1e3) / 1e3;
    leg.duration_max_s = std::ceil(l.distance_m[1] / v.slow * 1e3) / 1e3;
  }
  if (l.relocation) leg.duration_max_s += m.turn_s;
  if (!(leg.duration_max_s > 0))
    throw Error(w +
                ".distance_m: no positive longest distance, so the leg has no timeout; give a "
                "plan.json written by `revisit plan`");
  Vec2 start = l.departure.empty() ? map.start.shape.front() : l.departure.front().outer.front();
  if (l.relocation) {
    leg.relocation = mission_relocation(map, l, w, frame, o, v.slow);
    start = l.relocation->point;
  }
  m.frame_north_error_deg =
      std::max(m.frame_north_error_deg,
               std::fabs(angle_diff(frame.true_heading(start, l.heading_deg), l.heading_deg)));
  return leg;
}

/// How much longer than its timer a recovery's turn may last in pHelmIvP at AppTick 4 (an
/// iteration, 0.25 s): the turn's behaviours start at the iteration after the timeout's, its
/// timer ends at the first iteration past its duration, and one more iteration for a loaded
/// helm (measured in tests/moos: 0.51 s at warp 20, four dives at once).
constexpr double kTurnLatency_s = 0.75;

/// The turn's timer: the plan's recovery_turn_m at the fastest ground speed, less the helm's
/// latency, so that the whole turn stays within recovery_turn_m; rounded down to the ms.
double recovery_turn_time_s(const Mission& m, double fastest_mps) {
  return std::floor((m.recovery_turn_m / fastest_mps - kTurnLatency_s) * 1e3) / 1e3;
}

/// Why the recovery of plan leg `i` (0-based) is not flown, or nothing when it is.
std::string recovery_not_flown(const Mission& m, std::size_t i, double fastest_mps) {
  if (i == 0)
    return "leg 1: its timeout counts from depth, after a dive whose length the plan does not bound, so "
           "the vehicle may be beyond the timeout region the recovery starts from";
  if (m.method == 2)
    return "leg " + std::to_string(i + 1) + ": method 2's turn on the spot is in its timeout";
  if (m.recovery_turn_m <= 0)
    return "leg " + std::to_string(i + 1) +
           ": the plan allows no turn onto the recovery (plan --recovery-turn-m is 0)";
  if (!(recovery_turn_time_s(m, fastest_mps) > 0))
    return "leg " + std::to_string(i + 1) + ": the plan's turn onto the recovery, " + num(m.recovery_turn_m) +
           " m, is flown at up to " + num(fastest_mps) + " m/s in less than the helm's latency of " +
           num(kTurnLatency_s) + " s; plan with a larger --recovery-turn-m (more than " +
           num(fastest_mps * kTurnLatency_s) + " m)";
  return {};
}

/// The recoveries of the plan's legs as mission legs after the plan's: each one's first leg
/// follows its leg's timeout (after the turn), its last ends at the target or relocates to the
/// plan's leg it resumes.
void add_recoveries(const Map& map, const io::plan::PlanFile& plan, const std::string& where,
                    const HelmProjection& frame, const MissionOptions& o, const GroundSpeeds& v, Mission& m) {
  for (std::size_t i = 0; i < plan.legs.size(); ++i) {
    const io::plan::PlanLeg& l = plan.legs[i];
    if (l.recovery.empty()) continue;
    if (const std::string why = recovery_not_flown(m, i, v.fast); !why.empty()) {
      m.recoveries_not_flown.push_back(why);
      continue;
    }
    // The plan's leg it resumes (1-based), 0: the target.
    const std::optional<std::size_t> resumed = io::plan::resumed_leg(plan.legs, i, map);
    const int resumes = resumed ? static_cast<int>(*resumed) + 1 : 0;
    m.legs[i].after_timeout = static_cast<int>(m.legs.size()) + 1;
    for (std::size_t r = 0; r < l.recovery.size(); ++r) {
      const std::string w = where + "[" + std::to_string(i) + "].recovery.legs[" + std::to_string(r) + "]";
      if (r > 0 && !l.recovery[r].relocation)
        throw Error(w +
                    ".departure_point: missing: a recovery's leg after its first needs the point the "
                    "vehicle relocates to; plan again with this revisit (`revisit plan --recovery`)");
      MissionLeg leg = mission_leg(map, l.recovery[r], w, static_cast<int>(m.legs.size()) + 1, frame, o, v,
                                   plan.parameters.current_mps, m);
      leg.recovery_of = static_cast<int>(i) + 1;
      if (r == 0) leg.turn_time_s = recovery_turn_time_s(m, v.fast);
      leg.after_detection = r + 1 < l.recovery.size() ? leg.number + 1 : resumes;
      m.legs.push_back(std::move(leg));
    }
  }
}

}  // namespace

Mission make_mission(const Map& map, const io::plan::PlanFile& plan, const std::string& source,
                     const MissionOptions& o) {
  if (!plan.found || plan.legs.empty())
    throw Error(source + ": status: the plan file holds no plan (" +
                (plan.reason.empty() ? "no_plan" : plan.reason) +
                "); there is no mission to export: plan again (another map, method or heading cell)");
  const HelmProjection frame(map.origin);
  Mission m = mission_fields(map, plan, source, o, frame);
  // Over the ground, in the current the plan is certified for: [v_min − c, v_max + c].
  const double current = plan.parameters.current_mps;
  const GroundSpeeds v{o.speed_mps * (1 - map.motion.speed_error) - current,
                       o.speed_mps * (1 + map.motion.speed_error) + current};
  if (!(v.slow > 0))
    throw Error(Parameter{"speed_mps"}, "must keep the slowest speed through the water, " +
                                            num(o.speed_mps * (1 - map.motion.speed_error)) +
                                            " m/s, above the plan's current of " + num(current) +
                                            " m/s, or the vehicle may never make way");
  const std::string where = files::printable(source, source.size()) + ": legs";
  for (std::size_t i = 0; i < plan.legs.size(); ++i) {
    const io::plan::PlanLeg& l = plan.legs[i];
    const std::string w = where + "[" + std::to_string(i) + "]";
    if (i > 0 && !l.relocation)
      throw Error(w +
                  ".departure_point: missing: a leg after the first needs the point the vehicle "
                  "relocates to (with clearance_m and from_landmark); plan again with this revisit "
                  "(`revisit plan`), which writes them");
    m.legs.push_back(mission_leg(map, l, w, static_cast<int>(i) + 1, frame, o, v, current, m));
    m.legs.back().after_detection = i + 1 < plan.legs.size() ? static_cast<int>(i) + 2 : 0;
  }
  m.plan_legs = static_cast<int>(m.legs.size());
  add_recoveries(map, plan, where, frame, o, v, m);
  std::vector<double> headings;
  for (const MissionLeg& leg : m.legs) headings.push_back(leg.heading_deg);
  m.course_step_deg = course_step(headings);
  for (MissionLeg& leg : m.legs) {
    leg.helm_heading_deg = wrap360(std::round(leg.heading_deg / m.course_step_deg) * m.course_step_deg);
    m.heading_rounding_deg =
        std::max(m.heading_rounding_deg, std::fabs(angle_diff(leg.helm_heading_deg, leg.heading_deg)));
  }
  m.dive_timeout_s = o.dive_timeout_s > 0 ? o.dive_timeout_s : m.legs.front().duration_max_s;
  return m;
}

std::vector<std::string> helm_domain(const Mission& m) {
  const int course_points = static_cast<int>(std::lround(360 / m.course_step_deg));
  const double depth_max = m.depth_m > 0 ? 2 * m.depth_m : 10;
  return {"domain = course:0:" + num(360 - m.course_step_deg) + ":" + std::to_string(course_points),
          "domain = speed:0:" + num(2 * m.speed_mps) + ":201", "domain = depth:0:" + num(depth_max) + ":201"};
}

namespace {

/// The .bhv's head: what the phases are, what the vehicle must post, the legs; the variables'
/// initial values.
std::string behaviour_header(const Mission& m) {
  const int n = m.plan_legs;
  const std::size_t recovery_legs = m.legs.size() - static_cast<std::size_t>(n);
  std::string s;
  s += "//---------------------------------------------------------------------------------------\n";
  s += "// revisit mission \"" + comment(m.name) + "\": " + std::to_string(n) + " legs" +
       (recovery_legs > 0 ? " and " + std::to_string(recovery_legs) + " recovery legs" : std::string()) +
       ", from " + comment(m.plan_source) + "\n";
  s += "// Written by `revisit export --format moos-ivp` for pHelmIvP; mission.md beside it is the\n";
  s += "// operator's contract (helm domain, what the detector and the navigator post, the error\n";
  s += "// budget). Do not edit: each heading, point and timeout is what the plan was certified for.\n";
  s += "//\n";
  s += "// Phases (REVISIT_PHASE, a string; REVISIT_LEG, a number):\n";
  s += "//   dive       at the start point on leg 1's heading until NAV_DEPTH >= " +
       num(m.depth_m - m.depth_tolerance_m) + "\n";
  s += "//   leg        REVISIT_LEG = k: constant heading, speed and depth; the timeout is the leg's\n";
  s += "//              longest time to detection, counted from the leg's start at depth\n";
  s += "//   relocate   after leg k-1's goal is detected, on the navigator's fix from that landmark:\n";
  s += "//              along leg k's line over its departure point (the landmark in the sonar), then\n";
  s += "//              out and back along the line to the approach point, 2/3 of a lead-in behind\n";
  s += "//   approach   leg k's constant heading from the approach point to its departure point (the\n";
  s += "//              heading settles before the leg; no steering on a late fix)\n";
  s += "//   turn       after leg k's timeout, when it has a recovery: onto the recovery's first\n";
  s += "//              heading, for the time the plan allows the turn (its legs are numbered on\n";
  s += "//              from the plan's, and flown like them)\n";
  s += "//   arrived    the target is detected: stop and surface\n";
  s += "// The detector MUST post SONAR_DETECTION = \"range=R,bearing=B\" (a string) each time a\n";
  s += "// landmark or obstacle enters its beam; the mission writes SONAR_DETECTION = none when a\n";
  s += "// leg starts, and the first detection on leg k ends it (the plan guarantees it is leg k's\n";
  s += "// goal: no identification is needed) once leg k's window is open (REVISIT_WINDOW = k, at its\n";
  s += "// earliest time to detection); one before is certainly not the goal, and aborts. At the\n";
  s += "// start of a recovery (after its turn) the mission posts SONAR_RESET = k (a number): the\n";
  s += "// detector then forgets its contacts and posts whatever is in its beam as entering it.\n";
  s += "// REVISIT_ABORT (a string) is none until a time limit expires; then it names it, every\n";
  s += "// mission behaviour stops for good (a late detection does not resume the dive) and the\n";
  s += "// vehicle stops and surfaces. To fly again, restart pHelmIvP: it re-initializes these.\n";
  s += "// Headings are degrees clockwise from TRUE North (the compass after declination and\n";
  s += "// deviation); points are the helm's x/y (" +
       std::string(m.geo ? "MOOSGeodesy, UTM zone " + m.utm_zone + ", around LatOrigin = " +
                               num(m.origin.lat_deg) + ", LongOrigin = " + num(m.origin.lon_deg)
                         : "the map's own local metres: the map has no origin") +
       ").\n";
  if (m.method == 2)
    s += "// Plan method 2 (stop at the departure landmark, turn on the spot): the relocation flies it,\n"
         "// and legs 2.." +
         std::to_string(n) + " allow " + num(m.turn_s) +
         " s for the turn in their timeouts (export --turn-s).\n";
  s += "// The plan assumes a compass within +/-" + num(m.heading_error_deg) +
       " deg (control error included) and a speed of " + num(m.speed_mps) + " m/s +/- " +
       num(m.speed_error * 100) + " %.\n";
  s += "//\n";
  s += "// leg  heading_deg  timeout_s  from -> to\n";
  for (const MissionLeg& l : m.legs) {
    char line[160];
    std::snprintf(line, sizeof line, "// %3d  %11s  %9s  ", l.number, num(l.helm_heading_deg).c_str(),
                  num(l.duration_max_s).c_str());
    s += line + comment(l.from) + " -> " + comment(l.to) + "\n";
  }
  s += "//---------------------------------------------------------------------------------------\n\n";
  s += "initialize REVISIT_PHASE = dive\n";
  s += "initialize REVISIT_LEG = 1\n";
  s += "initialize REVISIT_ABORT = none\n";
  s += "initialize SONAR_DETECTION = none\n";
  s += "initialize REVISIT_WINDOW = 0\n\n";

  return s;
}

/// A constant depth at the mission's depth in phase `ph` of leg `leg`.
std::string hold_depth(const Mission& m, const std::string& name, const std::string& ph, int leg) {
  return block("BHV_ConstantDepth",
               with(phase(name, ph, leg), {{"depth", num(m.depth_m)}, {"duration", "no-time-limit"}}));
}

/// The weak course and speed held through every phase switch, and the dive.
std::string dive_behaviours(const Mission& m) {
  std::string s;
  const MissionLeg& first = m.legs.front();
  const std::string speed = num(m.speed_mps);
  // A behaviour that completes (a waypoint reached, a timeout) gives no objective in the
  // iteration where it completes, and the next phase's start only in the next one: without
  // these the helm would post MissingDecVars and all-stop at every such switch. Their weight
  // is 1 against 100, and the headings' peaks are sharp (peakwidth 0), so they never move a
  // commanded heading.
  s += "//----- through every phase switch: a weak course and speed, so that the helm always has both\n";
  s += block("BHV_MaintainHeading", {{"name", "hold_heading"},
                                     {"pwt", "1"},
                                     {"condition", "REVISIT_ABORT = none"},
                                     {"condition", "REVISIT_PHASE != arrived"},
                                     {"heading", "on_active"},
                                     {"duration", "no-time-limit"}});
  s += block("BHV_ConstantSpeed", {{"name", "hold_speed"},
                                   {"pwt", "1"},
                                   {"condition", "REVISIT_ABORT = none"},
                                   {"condition", "REVISIT_PHASE != arrived"},
                                   {"speed", speed},
                                   {"duration", "no-time-limit"}});
  s += "//----- dive: at the start point, on leg 1's heading; leg 1's timeout starts at depth\n";
  s += block("BHV_ConstantHeading",
             with(phase("dive_heading", "dive", 1), {{"heading", num(first.helm_heading_deg)},
                                                     {"peakwidth", "0"},
                                                     {"basewidth", "180"},
                                                     {"duration", num(m.dive_timeout_s)},
                                                     {"duration_idle_decay", "false"},
                                                     {"endflag", "REVISIT_ABORT = dive_timeout"}}));
  s += block("BHV_ConstantSpeed",
             with(phase("dive_speed", "dive", 1), {{"speed", speed}, {"duration", "no-time-limit"}}));
  s += hold_depth(m, "dive_depth", "dive", 1);
  s += block("BHV_Timer", with(phase("dive_done", "dive", 1),
                               {{"condition", "NAV_DEPTH >= " + num(m.depth_m - m.depth_tolerance_m)},
                                {"duration", "no-time-limit"},
                                {"runflag", "REVISIT_PHASE = leg"}}));
  return s;
}

/// The relocation to leg `l` (after the first): along its line over the departure point and
/// back to the approach point, then the approach on the leg's heading.
std::string relocation_behaviours(const Mission& m, const MissionLeg& l, const MissionRelocation& r) {
  const int k = l.number;
  const std::string ks = std::to_string(k);
  const std::string speed = num(m.speed_mps), depth = num(m.depth_m);
  std::string s;
  s += "//----- relocate to leg " + ks + " (" + comment(l.from) + " -> " + comment(l.to) +
       "): departure point " + point(r.point_helm) + " (helm x,y), clearance " + num(r.clearance_m) + " m, " +
       num(r.range_m) + " m at " + num(r.bearing_deg) + " deg true from " + comment(l.from) + "'s " +
       (r.reference == "point" ? "point" : "first vertex") + "\n";
  // The relocation, in two parts. First one waypoint behaviour (phase relocate) flies the leg's
  // line twice: out to a point two lead-ins behind the lead-in point (so that the
  // track following has converged on the line when it reaches the lead-in point), along the line (track
  // following, `lead`) over the departure point to a fifth of a lead-in past it, with the
  // departure landmark in the sonar ahead, so that the navigator's last fix before the vehicle
  // turns away is taken there; then out and back along the line, track following on the
  // navigator's fixes, to the approach point two thirds of a lead-in behind the departure point,
  // crossed on the line across the leg (capture_line).
  // Then the approach (phase approach): the leg's own constant heading for the last two thirds
  // of a lead-in, so that the heading has settled when the leg starts and a late position fix no
  // longer makes the vehicle steer on the way in; a weightless marker at the departure point
  // ends it when the vehicle crosses the line through the point across the leg.
  s += block("BHV_Waypoint",
             with(phase("relocate" + ks + "_waypoint", "relocate", k),
                  {{"points", point(r.pre_helm) + ":" + point(r.lead_in_helm) + ":" + point(r.beyond_helm) +
                                  ":" + point(r.pre_helm) + ":" + point(r.approach_helm)},
                   {"speed", speed},
                   {"lead", num(m.lead_in_m / 5)},
                   {"capture_radius", num(m.lead_in_m / 10)},
                   {"slip_radius", num(m.lead_in_m / 4)},
                   {"capture_line", "true"},
                   {"duration", "no-time-limit"},
                   {"endflag", "REVISIT_PHASE = approach"}}));
  s += block("BHV_ConstantHeading",
             with(phase("approach" + ks + "_heading", "approach", k), {{"heading", num(l.helm_heading_deg)},
                                                                       {"peakwidth", "0"},
                                                                       {"basewidth", "180"},
                                                                       {"duration", "no-time-limit"}}));
  s += block("BHV_ConstantSpeed", with(phase("approach" + ks + "_speed", "approach", k),
                                       {{"speed", speed}, {"duration", "no-time-limit"}}));
  Params depth_c = phase("relocate" + ks + "_depth", "", k);
  depth_c.push_back({"condition", "REVISIT_PHASE != leg"});
  depth_c.push_back({"condition", "REVISIT_PHASE != arrived"});
  s += block("BHV_ConstantDepth", with(depth_c, {{"depth", depth}, {"duration", "no-time-limit"}}));
  Params marker = phase("approach" + ks + "_marker", "approach", k);
  marker[1].second = "0";  // pwt 0: it only watches for the crossing
  s += block("BHV_Waypoint", with(marker, {{"points", point(r.marker_helm)},
                                           {"speed", speed},
                                           {"capture_radius", num(r.capture_radius_m)},
                                           {"slip_radius", num(r.capture_radius_m)},
                                           {"capture_line", "true"},
                                           {"duration", "no-time-limit"},
                                           {"endflag", "SONAR_DETECTION = none"},
                                           {"endflag", "REVISIT_PHASE = leg"}}));
  s += block("BHV_Timer", with(phase("relocate" + ks + "_time", "", k),
                               {{"condition", "REVISIT_PHASE != leg"},
                                {"condition", "REVISIT_PHASE != arrived"},
                                {"duration", num(r.timeout_s)},
                                {"duration_idle_decay", "false"},
                                {"endflag", "REVISIT_ABORT = relocate" + ks + "_timeout"}}));
  return s;
}

/// What follows leg `l`'s end: its goal's detection (to the next leg's relocation, or arrived)
/// or its timeout (an abort, or the turn onto its recovery).
Params after_detection(const MissionLeg& l) {
  if (l.after_detection == 0) return {{"runflag", "REVISIT_PHASE = arrived"}};
  return {{"runflag", "REVISIT_LEG = " + std::to_string(l.after_detection)},
          {"runflag", "REVISIT_PHASE = relocate"}};
}
Params after_timeout(const MissionLeg& l) {
  if (l.after_timeout == 0)
    return {{"endflag", "REVISIT_ABORT = leg" + std::to_string(l.number) + "_timeout"}};
  return {{"endflag", "REVISIT_LEG = " + std::to_string(l.after_timeout)},
          {"endflag", "REVISIT_PHASE = turn"}};
}

/// Leg `l`'s detection window: a detection before its earliest time is certainly not its goal.
/// The window opens (REVISIT_WINDOW = k) at the helm's first iteration after duration_min_s,
/// never before, so a detection is taken for the goal only when it may be the goal. Leg 1's
/// counts from the dive's start (the vehicle moves from there, at most at the fastest speed).
std::string window_behaviours(const MissionLeg& l) {
  const int k = l.number;
  const std::string ks = std::to_string(k);
  const std::string in = k == 1 ? "" : "leg";
  std::string s;
  Params window = phase("leg" + ks + "_window", in, k);
  Params early = phase("leg" + ks + "_early", in, k);
  if (k == 1) {
    window.push_back({"condition", "REVISIT_PHASE != arrived"});
    early.push_back({"condition", "REVISIT_PHASE != arrived"});
  }
  s += block("BHV_Timer", with(window, {{"duration", num(l.duration_min_s)},
                                        {"duration_idle_decay", "false"},
                                        {"endflag", "REVISIT_WINDOW = " + ks}}));
  s += block("BHV_Timer", with(early, {{"condition", "SONAR_DETECTION != none"},
                                       {"condition", "REVISIT_WINDOW != " + ks},
                                       {"duration", "no-time-limit"},
                                       {"runflag", "REVISIT_ABORT = leg" + ks + "_early_detection"}}));
  return s;
}

/// Leg `l` itself: constant heading (its timeout), speed and depth, until the first detection
/// inside its window.
std::string leg_behaviours(const Mission& m, const MissionLeg& l) {
  const int k = l.number;
  const std::string ks = std::to_string(k);
  const std::string speed = num(m.speed_mps);
  std::string s;
  s += "//----- leg " + ks + ": " + comment(l.from) + " -> " + comment(l.to) +
       (l.recovery_of > 0 ? " (recovery of leg " + std::to_string(l.recovery_of) + ")" : std::string()) +
       "\n";
  s += block("BHV_ConstantHeading",
             with(with(phase("leg" + ks + "_heading", "leg", k), {{"heading", num(l.helm_heading_deg)},
                                                                  {"peakwidth", "0"},
                                                                  {"basewidth", "180"},
                                                                  {"duration", num(l.duration_max_s)},
                                                                  {"duration_idle_decay", "false"}}),
                  after_timeout(l)));
  s += block("BHV_ConstantSpeed",
             with(phase("leg" + ks + "_speed", "leg", k), {{"speed", speed}, {"duration", "no-time-limit"}}));
  s += hold_depth(m, "leg" + ks + "_depth", "leg", k);
  const bool windowed = l.duration_min_s > 0;
  if (windowed) s += window_behaviours(l);
  // The first detection on the leg (in its window) is its goal. Leg 1's may come during the dive.
  Params detected = phase("leg" + ks + "_detected", k == 1 ? "" : "leg", k);
  if (k == 1) detected.push_back({"condition", "REVISIT_PHASE != arrived"});
  detected.push_back({"condition", "SONAR_DETECTION != none"});
  if (windowed) detected.push_back({"condition", "REVISIT_WINDOW = " + ks});
  detected.push_back({"duration", "no-time-limit"});
  s += block("BHV_Timer", with(detected, after_detection(l)));
  return s;
}

/// The turn onto a recovery's first leg `l`, after its leg's timeout: its heading, for
/// turn_time_s (recovery_turn_time_s), with what the sonar saw meanwhile forgotten; then the
/// leg, with SONAR_RESET: the detector forgets its contacts and posts what is in its beam anew.
/// The turn swept the beam, and the recovery's certificate counts a goal already in the beam
/// at the leg's start as detected (its distance may start at 0); from anywhere in its start
/// nothing else is in the beam then, so whatever is posted is the goal.
std::string turn_behaviours(const Mission& m, const MissionLeg& l) {
  const int k = l.number;
  const std::string ks = std::to_string(k);
  std::string s;
  s += "//----- turn onto leg " + ks + " (the recovery of leg " + std::to_string(l.recovery_of) +
       ", after its timeout): " + num(l.turn_time_s) + " s\n";
  s += block("BHV_ConstantHeading",
             with(phase("turn" + ks + "_heading", "turn", k), {{"heading", num(l.helm_heading_deg)},
                                                               {"peakwidth", "0"},
                                                               {"basewidth", "180"},
                                                               {"duration", "no-time-limit"}}));
  s += block("BHV_ConstantSpeed", with(phase("turn" + ks + "_speed", "turn", k),
                                       {{"speed", num(m.speed_mps)}, {"duration", "no-time-limit"}}));
  s += hold_depth(m, "turn" + ks + "_depth", "turn", k);
  s +=
      block("BHV_Timer", with(phase("turn" + ks + "_time", "turn", k), {{"duration", num(l.turn_time_s)},
                                                                        {"duration_idle_decay", "false"},
                                                                        {"endflag", "SONAR_DETECTION = none"},
                                                                        {"endflag", "SONAR_RESET = " + ks},
                                                                        {"endflag", "REVISIT_PHASE = leg"}}));
  return s;
}

/// Arrival and abort: stop, hold the heading, come to the surface.
std::string surface_behaviours() {
  std::string s;
  const auto surface = [&s](const std::string& tag, const std::string& condition, const std::string& why) {
    s += "//----- " + why + ": stop, hold the heading, come to the surface\n";
    Params c{{"pwt", "100"}, {"condition", condition}, {"duration", "no-time-limit"}};
    if (tag != "abort") c.insert(c.begin() + 1, {"condition", "REVISIT_ABORT = none"});  // an abort wins
    s += block("BHV_ConstantDepth", with({{"name", tag + "_surface"}}, with(c, {{"depth", "0"}})));
    s += block("BHV_ConstantSpeed", with({{"name", tag + "_stop"}}, with(c, {{"speed", "0"}})));
    s +=
        block("BHV_MaintainHeading", with({{"name", tag + "_heading"}}, with(c, {{"heading", "on_active"}})));
  };
  surface("arrived", "REVISIT_PHASE = arrived", "the target is detected: the mission is done");
  surface("abort", "REVISIT_ABORT != none", "a time limit expired (see mission.md)");
  return s;
}

}  // namespace

std::string moos_behaviour_file(const Mission& m) {
  std::string s = behaviour_header(m) + dive_behaviours(m);
  for (const MissionLeg& l : m.legs) {
    if (const auto& r = l.relocation) s += relocation_behaviours(m, l, *r);
    if (l.recovery_of > 0 && !l.relocation) s += turn_behaviours(m, l);
    s += leg_behaviours(m, l);
  }
  return s + surface_behaviours();
}

namespace {

/// mission.md: the helm's domain lines, the start, the helm's frame.
std::string helm_section(const Mission& m, const std::string& bhv_name) {
  std::string s;
  s += "## The helm\n\npHelmIvP's configuration block must have these domain lines (depth included; the "
       "course resolution holds every heading of the plan";
  s += m.heading_rounding_deg > 0 ? ", rounded by at most " + num(m.heading_rounding_deg) + "°" : " exactly";
  s += "):\n\n```\nBehaviors = " + files::printable(bhv_name, bhv_name.size()) + "\n";
  for (const std::string& d : helm_domain(m)) s += d + "\n";
  s += "```\n\n";
  s += "**Start**: with the vehicle at the start point, post `MOOS_MANUAL_OVERRIDE = false` (it engages "
       "pHelmIvP and\npMarinePIDV22). The dive phase begins, on leg 1's heading; leg 1's timeout starts at "
       "depth.\n\n";
  if (m.geo)
    s += "The points of the .bhv are the helm's x/y: MOOSGeodesy's UTM grid (MOOS-IvP built with "
         "`USE_UTM`) around\n`LatOrigin = " +
         num(m.origin.lat_deg) + "`, `LongOrigin = " + num(m.origin.lon_deg) +
         "` (the map's origin; UTM zone " + m.utm_zone +
         "). The navigator's NAV_X/NAV_Y must be in that frame. Grid north is " +
         fixed(m.meridian_convergence_deg, 3) +
         "° from true north there:\nthe points are converted (GeographicLib), the headings are not: they "
         "are true headings.\n\n";
  else
    s += "The map has no origin: the points of the .bhv are the map's own local metres (x East, y North), "
         "and the\nnavigator's NAV_X/NAV_Y must be in that frame (any LatOrigin/LongOrigin).\n\n";

  return s;
}

/// mission.md: what the detector and the navigator must post.
std::string posts_section() {
  std::string s;
  s += "## What the vehicle posts\n\n";
  s +=
      "- **Detector** (the forward-looking sonar): `SONAR_DETECTION = \"range=R,bearing=B\"` (a string), "
      "each time a\n  landmark or obstacle *enters* its beam, from the start on (an object already in the "
      "beam at the start\n  enters it then; one back in the beam within 2 s of leaving it is the same "
      "contact, "
      "not posted again:\n  at the beam's edge a contact flickers as the heading wavers): R the range in "
      "metres, B the bearing in degrees "
      "clockwise\n  from the sonar's axis (the vehicle's heading). No identity: the first detection on leg k "
      "is leg k's\n  goal, which the plan guarantees. The mission writes `SONAR_DETECTION = none` when a leg "
      "starts.\n  When it posts `SONAR_RESET = k` (a number: a recovery's first leg k starts, after its "
      "turn), "
      "the\n  detector forgets its contacts and posts whatever is in its beam as entering it then: the turn "
      "swept\n  the beam, a goal already in it at the leg's start counts as detected, and the recovery's "
      "certificate\n  leaves nothing else in the beam there.\n";
  s += "- **Navigator**: `NAV_X`, `NAV_Y` (helm frame), `NAV_HEADING` (the compass, true), `NAV_SPEED`, "
       "`NAV_DEPTH`.\n  After leg k's goal is detected the relocation to leg k+1 is flown on NAV_X/NAV_Y, "
       "so the navigator\n  must reset its position on the sonar fix of that landmark (leg k+1's departure "
       "landmark) and keep\n  fixing on it while it is in view: the vehicle is at the landmark's reference "
       "point (its charted\n  point, or a shape's first vertex by registering the sonar image on the charted "
       "shape) minus\n  range·(sin, cos)(compass + bearing). plan.json's `from_landmark` gives the departure "
       "point the same\n  way: `range_m` at `bearing_deg` (true) from the reference point.\n\n";

  return s;
}

/// mission.md: which legs' timeouts are followed by a recovery, and which recoveries of the plan
/// are not flown, and why.
std::string recoveries_section(const Mission& m) {
  std::vector<const MissionLeg*> firsts;
  for (const MissionLeg& l : m.legs)
    if (l.recovery_of > 0 && !l.relocation) firsts.push_back(&l);
  if (firsts.empty() && m.recoveries_not_flown.empty()) return {};
  std::string s = "\n## Recoveries\n\n";
  if (!firsts.empty())
    s += "A leg's timeout with a recovery is not an abort: the vehicle turns onto the recovery's first "
         "heading for\nthe time the plan allows the turn (REVISIT_PHASE = turn; its detections are "
         "forgotten, and at its end\nthe detector is reset: `SONAR_RESET`), then flies the recovery's legs "
         "like the plan's, certified from\nanywhere in the leg's timeout region grown by the turn (plan.json "
         "`recovery`, "
         "`recovery_turn_m` " +
         num(m.recovery_turn_m) +
         " m). The vehicle must end any turn up to 180° within it. The turn's time is that\n"
         "distance at the fastest speed over the ground less " +
         num(kTurnLatency_s) +
         " s, the helm's latency at AppTick 4 (its behaviours start an\n"
         "iteration after the timeout, its timer ends at the first iteration past its time, and one "
         "iteration of slack).\n\n";
  for (const MissionLeg* f : firsts) {
    int last = f->number;
    while (static_cast<std::size_t>(last) < m.legs.size() &&
           m.legs[static_cast<std::size_t>(last)].recovery_of == f->recovery_of &&
           m.legs[static_cast<std::size_t>(last)].relocation)
      ++last;
    const MissionLeg& end = m.legs[static_cast<std::size_t>(last) - 1];
    const std::string legs = last == f->number
                                 ? "leg " + std::to_string(last)
                                 : "legs " + std::to_string(f->number) + "–" + std::to_string(last);
    s += "- leg " + std::to_string(f->recovery_of) + "'s timeout: turn for " + num(f->turn_time_s) +
         " s, then " + legs + " to " + md(end.to) +
         (end.after_detection == 0 ? " (the target)"
                                   : ", where the plan resumes with the relocation to leg " +
                                         std::to_string(end.after_detection)) +
         ".\n";
  }
  for (const std::string& why : m.recoveries_not_flown)
    s += "- Not flown (the leg's timeout aborts): " + md(why) + ".\n";
  return s;
}

/// mission.md: the current the plan is certified for, what α covers, the legs.
std::string water_and_legs_section(const Mission& m) {
  std::string s;
  s += "## The water\n\n";
  s += m.current_mps > 0
           ? "The plan is certified for a current of up to " + num(m.current_mps) +
                 " m/s in any direction, constant during a leg: the legs' timeouts are at the slowest "
                 "speed over the ground, " +
                 num(m.speed_mps * (1 - m.speed_error) - m.current_mps) +
                 " m/s. Do not fly it in a stronger current.\n\n"
           : std::string(
                 "The plan is certified for still water (`plan --current-mps 0`): a current turns the "
                 "vehicle's course away from its heading, and no leg is then certified. Plan with "
                 "`--current-mps` for the water you fly in.\n\n");
  s += "## What α = ±" + num(m.heading_error_deg) + "° must cover\n\n";
  s += "The compass error **plus** the heading-control error (how far the vehicle's heading strays from the "
       "commanded\none on a leg, turns included)";
  if (m.heading_rounding_deg > 0)
    s += " plus the course domain's rounding (" + num(m.heading_rounding_deg) + "°)";
  if (m.frame_north_error_deg > 0)
    s += " plus " + fixed(m.frame_north_error_deg, 4) +
         "°, the largest angle between the plan frame's north and true north at a leg's start";
  s += ". A relocation must end within `clearance_m` of the departure point: the approach ends where the "
       "vehicle\ncrosses the line across the leg " +
       num(kHelmLatency_s) +
       " s before the point at the commanded speed (at most a quarter of the clearance:\nthe helm's latency "
       "at AppTick 4, so that the leg starts about on the point), or within the capture radius,\na tenth of "
       "the clearance; the rest is for the navigation error, which is about range_m·sin(compass error)\nfrom "
       "the fix, and the cross-track error.\n\n";

  s += "| leg | from | to | heading (° true) | timeout (s) | time to detection (s) | departure point (helm "
       "x, y) "
       "| clearance (m) | from landmark |\n";
  s += "|---:|---|---|---:|---:|---:|---|---:|---|\n";
  for (const MissionLeg& l : m.legs) {
    s += "| " + std::to_string(l.number) + " | " + md(l.from) + " | " + md(l.to) + " | " +
         num(l.helm_heading_deg) + " | " + num(l.duration_max_s) + " | " + num(l.duration_min_s) + " – " +
         num(l.duration_max_s) + " | ";
    if (const auto& r = l.relocation)
      s += fixed(r->point_helm.x, 3) + ", " + fixed(r->point_helm.y, 3) + " | " + num(r->clearance_m) +
           " | " + fixed(r->range_m, 3) + " m at " + fixed(r->bearing_deg, 3) + "° (" + r->reference +
           ") |\n";
    else if (l.recovery_of > 0)
      s += "where leg " + std::to_string(l.recovery_of) + " timed out, after the turn | | |\n";
    else
      s += "the start point | | |\n";
  }
  s += "\nThe time to detection is the leg's window: a detection before its earliest time is certainly not "
       "the goal\n(`legK_early_detection`). The window opens at the helm's first iteration after that time, "
       "never before;\nleg 1's counts from the dive's start, the others' from the leg's start. A goal that "
       "enters the beam\nbefore its leg starts (during the approach) is not counted: the leg then times "
       "out.\n";
  return s + recoveries_section(m);
}

/// mission.md: aborts, restart, arrival.
std::string aborts_section(const Mission& m) {
  const int n = m.plan_legs;
  std::string s;
  s += "\n## Aborts (REVISIT_ABORT)\n\nAn abort is latched: every mission behaviour requires "
       "`REVISIT_ABORT = none`, so nothing posted later\n(a late detection included) resumes the dive. The "
       "vehicle stops, holds its heading and surfaces.\n\n";
  s += "- `dive_timeout`: the vehicle did not reach " + num(m.depth_m - m.depth_tolerance_m) + " m within " +
       num(m.dive_timeout_s) + " s of the start: check the depth control.\n";
  s += "- `legK_timeout`: leg K's goal was not detected within its timeout. An assumption of the plan "
       "failed\n  (compass worse than ±" +
       num(m.heading_error_deg) + "°, speed below " + num(m.speed_mps * (1 - m.speed_error)) + " m/s, " +
       (m.current_mps > 0 ? "a current above " + num(m.current_mps) + " m/s" : std::string("a current")) +
       ", a missed detection, a landmark\n  not where the chart says, a relocation outside its "
       "clearance). The vehicle no longer knows where it is.\n";
  s += "- `legK_early_detection`: something was detected on leg K before its earliest time to detection, "
       "so it is\n  certainly not leg K's goal; the vehicle does not relocate on it. An assumption of the "
       "plan "
       "failed (as\n  above), or the detector reported something that is not on the chart.\n";
  s += "- `relocateK_timeout`: the relocation to leg K's departure point took longer than its limit (the "
       "fix was lost\n  or the vehicle never crossed the departure point's line across the leg).\n\n";
  s += "After any abort: take a GPS fix and recover the vehicle or bring it back to the start point; report "
       "which\nlimit expired.\n\n";
  s += "## Restart\n\nRestart **pHelmIvP** (with the vehicle at the start point, at the surface): its "
       "`initialize` lines\nreset REVISIT_PHASE = dive, REVISIT_LEG = 1, REVISIT_ABORT = none, "
       "SONAR_DETECTION = none\nand REVISIT_WINDOW = 0, and every behaviour comes back. Do not set the "
       "variables by hand: completed behaviours are "
       "deleted by the\nhelm, so a restarted phase would run without its heading or its timeout.\n\n";
  s += "## Arrival\n\nThe first detection on leg " + std::to_string(n) + " is the target (" +
       md(m.legs[static_cast<std::size_t>(n) - 1].to) +
       ") (as is the last detection of a recovery that ends there): REVISIT_PHASE = arrived, the vehicle "
       "stops and\nsurfaces.\n";
  return s;
}

}  // namespace

std::string operator_sheet(const Mission& m, const std::string& bhv_name) {
  std::string s = "# Mission " + md(m.name) + " — operator's contract\n\n";
  s += "From " + code(m.plan_source) + " (method " + std::to_string(m.method) + "); behaviours in " +
       code(bhv_name) + " for MOOS-IvP's pHelmIvP, flown as written. Speed " + num(m.speed_mps) + " m/s (± " +
       num(m.speed_error * 100) + " %), depth " + num(m.depth_m) + " m, sonar " + num(m.sensor.range_min_m) +
       "–" + num(m.sensor.range_max_m) + " m, ±" + num(m.sensor.half_aperture_deg) + "°.\n\n";

  return s + helm_section(m, bhv_name) + posts_section() + water_and_legs_section(m) + aborts_section(m);
}

}  // namespace revisit::io::mission
