#include "revisit/io/plan/plan_file.h"

#include <algorithm>
#include <nlohmann/json.hpp>

#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>

#include "revisit/core/error.h"
#include "revisit/core/units.h"
#include "revisit/io/files/user_file.h"

namespace revisit::io::plan {
namespace {

using nlohmann::json;

struct Reader {
  const std::string& source;

  [[noreturn]] void fail(const std::string& where, const std::string& what, const std::string& fix) const {
    throw Error(source + ": " + where + ": " + what + "; " + fix);
  }

  const json& member(const json& j, const std::string& where, const std::string& key) const {
    if (!j.is_object())
      fail(where, "is not a JSON object", "check that the file is a plan.json written by `revisit plan`");
    if (!j.contains(key))
      fail(where, "has no \"" + key + "\"", "check that the file is a plan.json written by `revisit plan`");
    return j.at(key);
  }

  double number(const json& j, const std::string& where) const {
    if (!j.is_number()) fail(where, "is not a number", "give a finite number");
    const double v = j.get<double>();
    if (!std::isfinite(v)) fail(where, "is not finite", "give a finite number");
    return v;
  }

  /// A whole number in [0, max] (counts and budgets are written as JSON integers).
  long long whole(const json& j, const std::string& where, long long max) const {
    const double v = number(j, where);
    if (!(v >= 0 && v <= static_cast<double>(max) && v == std::floor(v)))
      fail(where, "must be a whole number from 0 to " + std::to_string(max),
           "give a plan.json written by `revisit plan`");
    return static_cast<long long>(v);
  }

  std::string text(const json& j, const std::string& where) const {
    if (!j.is_string()) fail(where, "is not a string (got " + type_of(j) + ")", "give it as a JSON string");
    return j.get<std::string>();
  }

  /// An id of a landmark or target (or "start"): a string without control characters, at most
  /// kMaxIdBytes long (map ids obey the same rules).
  std::string id(const json& j, const std::string& where) const {
    const std::string v = text(j, where);
    for (const char c : v)
      if (static_cast<unsigned char>(c) < 0x20 || c == 0x7F)
        fail(where, "the id \"" + files::printable(v) + "\" holds a control character (NUL, newline, tab …)",
             "give a plan.json written by `revisit plan` (map ids never hold control characters)");
    if (v.size() > files::kMaxIdBytes)
      fail(where,
           "the id \"" + files::printable(v) + "\" is longer than " + std::to_string(files::kMaxIdBytes) +
               " bytes",
           "give a plan.json written by `revisit plan` (map ids are at most that long)");
    return v;
  }

  static std::string type_of(const json& j) {
    switch (j.type()) {
      case json::value_t::object:
        return "an object";
      case json::value_t::array:
        return "an array";
      case json::value_t::string:
        return "a string";
      case json::value_t::boolean:
        return "a boolean";
      case json::value_t::null:
        return "null";
      default:
        return "a number";
    }
  }

  const json& object(const json& j, const std::string& where) const {
    if (!j.is_object())
      fail(where, "must be an object {…} (got " + type_of(j) + ")",
           "give a plan.json written by `revisit plan`");
    return j;
  }

  /// Refuses every key of `j` not in `allowed` (plan.json is read as strictly as a map).
  void keys(const json& j, const std::string& where, std::initializer_list<const char*> allowed) const {
    object(j, where);
    for (const auto& item : j.items()) {
      bool known = false;
      std::string list;
      for (const char* k : allowed) {
        known = known || item.key() == k;
        list += (list.empty() ? "" : ", ") + std::string(k);
      }
      if (!known)
        fail(where.empty() || where == "plan" ? item.key() : where + "." + files::printable(item.key()),
             "unknown key \"" + files::printable(item.key()) + "\" (keys allowed " +
                 (where == "plan" ? std::string("at the top level") : "in " + where) + ": " + list + ")",
             "remove it; give a plan.json written by `revisit plan`");
    }
  }

  Vec2 position(const json& j, const std::string& where) const {
    if (!j.is_array() || j.size() != 2) fail(where, "is not a position [x, y]", "give local metres [x, y]");
    return {number(j[0], where + "[0]"), number(j[1], where + "[1]")};
  }

  std::vector<Vec2> ring(const json& j, const std::string& where) const {
    if (!j.is_array() || j.size() < 4)
      fail(where, "is not a closed ring of at least 4 positions",
           "close the ring (repeat its first position)");
    std::vector<Vec2> r;
    for (std::size_t i = 0; i < j.size(); ++i)
      r.push_back(position(j[i], where + "[" + std::to_string(i) + "]"));
    if (r.front().x != r.back().x || r.front().y != r.back().y)
      fail(where, "is not closed (its last position differs from its first)",
           "repeat the first position at the end");
    r.pop_back();
    return r;
  }

  PlainPolygonSet multipolygon(const json& j, const std::string& where) const {
    const json& coordinates = member(j, where, "coordinates");
    if (!coordinates.is_array())
      fail(where + ".coordinates", "is not an array of polygons", "write a GeoJSON MultiPolygon");
    PlainPolygonSet set;
    for (std::size_t p = 0; p < coordinates.size(); ++p) {
      const std::string pw = where + ".coordinates[" + std::to_string(p) + "]";
      const json& rings = coordinates[p];
      if (!rings.is_array() || rings.empty())
        fail(pw, "is not a polygon (an array of rings)", "write a GeoJSON MultiPolygon");
      PlainPolygon poly;
      poly.outer = ring(rings[0], pw + "[0]");
      for (std::size_t h = 1; h < rings.size(); ++h)
        poly.holes.push_back(ring(rings[h], pw + "[" + std::to_string(h) + "]"));
      set.push_back(std::move(poly));
    }
    return set;
  }
};

int index_of(const Map& map, const std::string& id) {
  for (std::size_t i = 0; i < map.landmarks.size(); ++i)
    if (map.landmarks[i].id == id) return static_cast<int>(i);
  for (std::size_t t = 0; t < map.targets.size(); ++t)
    if (map.targets[t].id == id) return static_cast<int>(map.landmarks.size() + t);
  return -2;
}

/// The legs of a plan (or of a recovery, `depth` 1): a chain from "start" through `tour`'s
/// targets, each leg checked against `map`.
std::vector<PlanLeg> parse_legs(const Reader& r, const json& legs, const std::string& prefix, const Map& map,
                                const std::vector<int>& tour, const PlanParameters& parameters, int depth) {
  std::vector<PlanLeg> out;
  std::size_t next_target = 0;  // the tour's next target to reach
  for (std::size_t i = 0; i < legs.size(); ++i) {
    const std::string w = prefix + "[" + std::to_string(i) + "]";
    const json& l = legs[i];
    PlanLeg leg;
    r.keys(l, w,
           {"from", "to", "heading_deg", "departure", "departure_area_m2", "distance_m", "duration_s",
            "departure_point", "clearance_m", "from_landmark", "timeout_region", "miss_robust", "miss_risk",
            "recovery", "no_recovery"});
    const std::string from = r.id(r.member(l, w, "from"), w + ".from");
    const std::string to = r.id(r.member(l, w, "to"), w + ".to");
    auto known = [&](const std::string& id, const std::string& where) {
      const int k = index_of(map, id);
      if (k == -2)
        r.fail(where, "unknown landmark id \"" + id + "\" in map " + map.source,
               "simulate the plan with the map it was made for");
      return k;
    };
    if (i == 0) {
      if (from != "start")
        r.fail(w + ".from", "the first leg must leave from \"start\" (got \"" + from + "\")",
               "give the whole plan");
      leg.from = -1;
    } else {
      leg.from = known(from, w + ".from");
      if (leg.from != out.back().to)
        r.fail(
            w + ".from",
            "\"" + from + "\" is not where the previous leg ends (\"" + node_name(map, out.back().to) + "\")",
            "give the legs in order");
    }
    leg.to = known(to, w + ".to");
    if (leg.to == leg.from)
      r.fail(w + ".to", "a leg must go to another landmark", "give a plan.json written by `revisit plan`");
    if (leg.to >= static_cast<int>(map.landmarks.size()) && next_target < tour.size()) {
      // A target is only a goal when it is the tour's next one (others are landmarks there).
      if (leg.to == tour[next_target]) ++next_target;
    }
    if (next_target == tour.size() && i + 1 != legs.size())
      r.fail(w + ".to", "the last target is reached before the last leg",
             "give a plan.json written by `revisit plan`");
    if (i + 1 == legs.size() && next_target != tour.size())
      r.fail(w + ".to",
             "the last leg ends at \"" + to + "\" but the tour's target \"" +
                 node_name(map, tour[std::min(next_target, tour.size() - 1)]) + "\" is not reached",
             "give the whole plan");
    leg.heading_deg = r.number(r.member(l, w, "heading_deg"), w + ".heading_deg");
    if (!(leg.heading_deg >= -360 && leg.heading_deg <= 360))
      r.fail(w + ".heading_deg", "must be a compass heading in degrees, in [-360, 360]",
             "give a plan.json written by `revisit plan`");
    if (l.contains("departure_area_m2")) {
      leg.departure_area_m2 = r.number(l.at("departure_area_m2"), w + ".departure_area_m2");
      if (leg.departure_area_m2 < 0)
        r.fail(w + ".departure_area_m2", "is negative", "give a plan.json written by `revisit plan`");
    }
    const json& dep = r.member(l, w, "departure");
    r.keys(dep, w + ".departure", {"type", "coordinates"});
    const std::string type = r.text(r.member(dep, w + ".departure", "type"), w + ".departure.type");
    if (type == "Point") {
      if (leg.from >= 0)
        r.fail(w + ".departure", "is a Point but only the start leg may leave from a point",
               "write the departure set as a MultiPolygon");
      leg.start_point =
          r.position(r.member(dep, w + ".departure", "coordinates"), w + ".departure.coordinates");
      const Vec2 s = map.start.shape.front();
      if (!map.start.is_point() || map.start.radius_m > 0 || s.x != leg.start_point->x ||
          s.y != leg.start_point->y)
        r.fail(w + ".departure", "the start point differs from the map's start",
               "simulate the plan with the map it was made for");
    } else if (type == "MultiPolygon") {
      leg.departure = r.multipolygon(dep, w + ".departure");
      if (leg.departure.empty())
        r.fail(w + ".departure", "is empty", "a found plan's legs have non-empty departure sets");
    } else {
      r.fail(
          w + ".departure.type",
          "must be \"MultiPolygon\" (or \"Point\" for a point start), got \"" + files::printable(type) + "\"",
          "write the departure set as a GeoJSON MultiPolygon in local metres");
    }
    if (l.contains("departure_point") || l.contains("clearance_m") || l.contains("from_landmark")) {
      if (leg.from < 0)
        r.fail(w + ".departure_point", "the start leg has no relocation (it leaves from the start)",
               "give a plan.json written by `revisit plan`");
      const Vec2 c = r.position(r.member(l, w, "departure_point"), w + ".departure_point");
      const double clearance = r.number(r.member(l, w, "clearance_m"), w + ".clearance_m");
      if (!(clearance > 0))
        r.fail(w + ".clearance_m", "must be a radius > 0 (metres)",
               "give a plan.json written by `revisit plan`");
      const json& f = r.member(l, w, "from_landmark");
      r.keys(f, w + ".from_landmark", {"range_m", "bearing_deg", "reference"});
      const Relocation expected = relocation_at(landmark_at(map, leg.from), c, clearance);
      const double range =
          r.number(r.member(f, w + ".from_landmark", "range_m"), w + ".from_landmark.range_m");
      const double bearing =
          r.number(r.member(f, w + ".from_landmark", "bearing_deg"), w + ".from_landmark.bearing_deg");
      const std::string reference =
          r.text(r.member(f, w + ".from_landmark", "reference"), w + ".from_landmark.reference");
      // The fix and the point must agree (to a micrometre): the vehicle flies the fix.
      const double turn = std::remainder(bearing - expected.bearing_deg, 360.0);
      if (reference != expected.reference || !(std::abs(range - expected.range_m) <= 1e-6) ||
          !(std::abs(turn) * kPi / 180 * expected.range_m <= 1e-6))
        r.fail(w + ".from_landmark",
               "does not place departure_point from landmark " + landmark_at(map, leg.from).id +
                   " (expected " + expected.reference + ", range_m " + json(expected.range_m).dump() +
                   ", bearing_deg " + json(expected.bearing_deg).dump() + ")",
               "give a plan.json written by `revisit plan` with the map it was made for");
      leg.relocation = expected;
    }
    if (l.contains("distance_m")) {
      const json& d = l.at("distance_m");
      if (!d.is_array() || d.size() != 2)
        r.fail(w + ".distance_m", "is not [min, max]", "write the bounds as [min, max]");
      leg.distance_m = {r.number(d[0], w + ".distance_m[0]"), r.number(d[1], w + ".distance_m[1]")};
    }
    if (l.contains("duration_s")) {
      const json& d = l.at("duration_s");
      if (!d.is_array() || d.size() != 2)
        r.fail(w + ".duration_s", "is not [min, max]", "write the bounds as [min, max]");
      leg.duration_s = {r.number(d[0], w + ".duration_s[0]"), r.number(d[1], w + ".duration_s[1]")};
      if (!(leg.duration_s[0] >= 0 && leg.duration_s[0] <= leg.duration_s[1]))
        r.fail(w + ".duration_s", "is not 0 <= min <= max", "give a plan.json written by `revisit plan`");
    }
    if (l.contains("timeout_region")) {
      const json& t = l.at("timeout_region");
      r.keys(t, w + ".timeout_region", {"type", "coordinates"});
      if (r.text(r.member(t, w + ".timeout_region", "type"), w + ".timeout_region.type") != "MultiPolygon")
        r.fail(w + ".timeout_region.type", "must be \"MultiPolygon\"",
               "write the timeout region as a GeoJSON MultiPolygon in local metres");
      leg.timeout_region = r.multipolygon(t, w + ".timeout_region");
      if (leg.timeout_region.empty())
        r.fail(w + ".timeout_region", "is empty",
               "a leg's timeout region holds where its timeout may find it");
      for (std::size_t p = 0; p < leg.timeout_region.size(); ++p)
        if (leg.timeout_region[p].outer.size() < 3)
          r.fail(w + ".timeout_region.coordinates[" + std::to_string(p) + "]",
                 "has an outer ring of fewer than 3 distinct positions",
                 "give a plan.json written by `revisit plan`");
      if (!(leg.duration_s[1] > 0))
        r.fail(w + ".timeout_region", "is given without a duration_s [min, max > 0] (the timeout it is for)",
               "give a plan.json written by `revisit plan`");
    }
    if (l.contains("miss_robust")) {
      const json& m = l.at("miss_robust");
      if (!m.is_boolean())
        r.fail(w + ".miss_robust", "is not true or false (got " + Reader::type_of(m) + ")",
               "give a plan.json written by `revisit plan`");
      leg.miss_robust = m.get<bool>();
    }
    if (l.contains("miss_risk")) {
      if (leg.miss_robust.value_or(true))
        r.fail(w + ".miss_risk", "is given but the leg is not marked \"miss_robust\": false",
               "give a plan.json written by `revisit plan`");
      leg.miss_risk = r.id(l.at("miss_risk"), w + ".miss_risk");
      bool obstacle = false;
      for (const Obstacle& o : map.obstacles) obstacle = obstacle || o.id == leg.miss_risk;
      if (!obstacle && index_of(map, leg.miss_risk) == -2)
        r.fail(w + ".miss_risk", "\"" + leg.miss_risk + "\" is no landmark nor obstacle of map " + map.source,
               "simulate the plan with the map it was made for");
    }
    if (l.contains("recovery") && l.contains("no_recovery"))
      r.fail(w + ".recovery", "is given with no_recovery", "give a plan.json written by `revisit plan`");
    if (l.contains("recovery")) {
      if (depth > 0)
        r.fail(w + ".recovery", "a recovery leg has no recovery of its own",
               "give a plan.json written by `revisit plan`");
      const json& rec = l.at("recovery");
      r.keys(rec, w + ".recovery", {"legs", "resumes_at"});
      const std::string at = r.id(r.member(rec, w + ".recovery", "resumes_at"), w + ".recovery.resumes_at");
      leg.resumes_at = index_of(map, at);
      if (leg.resumes_at < static_cast<int>(map.landmarks.size()))
        r.fail(w + ".recovery.resumes_at", "\"" + at + "\" is not a target of map " + map.source,
               "give a plan.json written by `revisit plan` for this map");
      const json& rl = r.member(rec, w + ".recovery", "legs");
      if (!rl.is_array() || rl.empty())
        r.fail(w + ".recovery.legs", "is not a non-empty array of legs",
               "give a plan.json written by `revisit plan`");
      PlanParameters none = parameters;
      none.miss_robust = false;  // a recovery is certified; its own misses are not planned for
      leg.recovery = parse_legs(r, rl, w + ".recovery.legs", map, {leg.resumes_at}, none, depth + 1);
      if (leg.recovery.front().start_point)
        r.fail(w + ".recovery.legs[0].departure", "a recovery starts from the timeout region, not a point",
               "give a plan.json written by `revisit plan`");
    }
    if (l.contains("no_recovery")) leg.no_recovery = r.text(l.at("no_recovery"), w + ".no_recovery");
    if (parameters.miss_robust && leg.miss_robust != std::optional<bool>(true))
      r.fail(w + ".miss_robust", "must be true in a plan made with parameters.miss_robust",
             "give a plan.json written by `revisit plan --miss-robust`");
    out.push_back(std::move(leg));
  }
  return out;
}

}  // namespace

const Landmark& landmark_at(const Map& map, int i) {
  const auto k = static_cast<std::size_t>(i);
  return k < map.landmarks.size() ? map.landmarks.at(k) : map.targets.at(k - map.landmarks.size());
}

int landmark_count(const Map& map) { return static_cast<int>(map.landmarks.size() + map.targets.size()); }

std::string node_name(const Map& map, int i) { return i < 0 ? "start" : landmark_at(map, i).id; }

PlanFile parse_plan(const std::string& text, const std::string& source, const Map& map) {
  const Reader r{source};
  // Numbers the JSON parser would read silently wrong (1e-400 as 0, 5e-324 as a subnormal) or
  // throw on without a position (1e999), refused with their line and column.
  const files::BadNumber bad = files::first_bad_json_number(text);
  if (bad.kind != files::BadNumber::None)
    throw Error(source + ": " + files::line_column(text, bad.offset) + ": " + files::bad_number_message(bad));
  json j;
  try {
    j = json::parse(text);
  } catch (const json::exception& e) {
    // e.g. "[json.exception.parse_error.101] parse error at line 3, column 7: syntax error …":
    // the position and the cause, without the library's prefix (invalid UTF-8 is one cause).
    std::string detail = e.what();
    const std::size_t bracket = detail.find("] ");
    if (bracket != std::string::npos) detail = detail.substr(bracket + 2);
    detail = files::printable(detail, 300);  // never a raw invalid byte in a message
    throw Error(source + ": not valid JSON (" + detail + "); give a plan.json written by `revisit plan`");
  }
  r.keys(j, "plan", {"status", "reason", "method", "map", "parameters", "legs", "tour", "cost_m", "edges"});
  PlanFile plan;
  if (j.contains("map")) {
    r.keys(j.at("map"), "map", {"name", "file"});
    if (j.at("map").contains("file")) plan.map_file = r.text(j.at("map").at("file"), "map.file");
  }
  if (j.contains("cost_m")) {
    if (j.at("cost_m").is_null()) {  // null: no plan (an infinite cost)
      plan.cost_m = std::numeric_limits<double>::infinity();
    } else {
      plan.cost_m = r.number(j.at("cost_m"), "cost_m");
      if (plan.cost_m < 0) r.fail("cost_m", "is negative", "give a plan.json written by `revisit plan`");
    }
  }
  if (j.contains("edges")) {
    const json& e = j.at("edges");
    r.keys(e, "edges", {"candidate", "evaluated"});
    constexpr long long kMaxInt = std::numeric_limits<int>::max();
    if (e.contains("candidate"))
      plan.candidate_edges = static_cast<int>(r.whole(e.at("candidate"), "edges.candidate", kMaxInt));
    if (e.contains("evaluated"))
      plan.evaluated_edges = static_cast<int>(r.whole(e.at("evaluated"), "edges.evaluated", kMaxInt));
  }
  if (j.contains("parameters")) {
    const json& p = j.at("parameters");
    r.keys(p, "parameters",
           {"heading_cell_deg", "k", "tol_m", "margin_m", "relocation_error_m", "memory_mb", "full_graph",
            "sensor", "motion", "miss_robust"});
    PlanParameters& q = plan.parameters;
    for (const auto& [key, value] :
         {std::pair{"heading_cell_deg", &q.heading_cell_deg}, std::pair{"tol_m", &q.tol_m},
          std::pair{"margin_m", &q.margin_m}, std::pair{"relocation_error_m", &q.relocation_error_m}})
      if (p.contains(key)) *value = r.number(p.at(key), std::string("parameters.") + key);
    if (p.contains("k"))
      q.k = static_cast<int>(r.whole(p.at("k"), "parameters.k", std::numeric_limits<int>::max()));
    // 2^53: every whole number up to it is a double, so the budget reads back exactly.
    if (p.contains("memory_mb")) q.memory_mb = r.whole(p.at("memory_mb"), "parameters.memory_mb", 1LL << 53);
    if (p.contains("full_graph")) {
      if (!p.at("full_graph").is_boolean())
        r.fail("parameters.full_graph", "must be true or false",
               "give a plan.json written by `revisit plan`");
      q.full_graph = p.at("full_graph").get<bool>();
    }
    if (p.contains("miss_robust")) {
      if (!p.at("miss_robust").is_boolean())
        r.fail("parameters.miss_robust", "must be true or false",
               "give a plan.json written by `revisit plan`");
      q.miss_robust = p.at("miss_robust").get<bool>();
    }
    if (p.contains("sensor"))
      r.keys(p.at("sensor"), "parameters.sensor", {"range_min_m", "range_max_m", "half_aperture_deg"});
    if (p.contains("motion"))
      r.keys(p.at("motion"), "parameters.motion",
             {"heading_error_deg", "speed_mps", "speed_error", "max_leg_length_m", "current_mps"});
    if (p.contains("motion") && p.at("motion").contains("current_mps")) {
      q.current_mps = r.number(p.at("motion").at("current_mps"), "parameters.motion.current_mps");
      if (!(q.current_mps >= 0 && q.current_mps < map.motion.slowest_speed_mps()))
        r.fail("parameters.motion.current_mps",
               "must be >= 0 and below the map's slowest speed through the water (got " +
                   std::to_string(q.current_mps) + ")",
               "give a plan.json written by `revisit plan` for this map");
    }
  }
  const std::string status = r.text(r.member(j, "plan", "status"), "status");
  if (status != "found" && status != "no_plan")
    r.fail("status", "must be \"found\" or \"no_plan\" (got \"" + files::printable(status) + "\")",
           "give a plan.json written by `revisit plan`");
  plan.found = status == "found";
  if (j.contains("reason")) plan.reason = r.text(j.at("reason"), "reason");
  const double method = r.number(r.member(j, "plan", "method"), "method");
  if (method != 1 && method != 2)
    r.fail("method", "must be 1 or 2", "give the departure method the plan was made with");
  if (!j.at("method").is_number_integer() && !j.at("method").is_number_unsigned())
    r.fail("method", "must be the integer 1 or 2", "give the departure method the plan was made with");
  plan.method = static_cast<int>(method);

  // The plan must be for this map: same name (if written) and the same sensor and motion.
  if (j.contains("map") && j.at("map").contains("name")) {
    const std::string name = r.text(j.at("map").at("name"), "map.name");
    if (name != map.name)
      r.fail("map.name",
             "the plan was made for map \"" + files::printable(name) + "\", not \"" + map.name + "\" (" +
                 map.source + ")",
             "simulate the plan with the map it was made for");
  }
  if (j.contains("parameters")) {
    const json& p = j.at("parameters");
    auto same = [&](const char* block, const char* key, double expected) {
      if (!p.contains(block) || !p.at(block).contains(key)) return;
      const std::string where = std::string("parameters.") + block + "." + key;
      const double got = r.number(p.at(block).at(key), where);
      if (got != expected)
        r.fail(where, "is " + std::to_string(got) + " but the map says " + std::to_string(expected),
               "simulate the plan with the map it was made for (or plan again)");
    };
    same("sensor", "range_min_m", map.sensor.range_min_m);
    same("sensor", "range_max_m", map.sensor.range_max_m);
    same("sensor", "half_aperture_deg", map.sensor.half_aperture_deg);
    same("motion", "heading_error_deg", map.motion.heading_error_deg);
    same("motion", "speed_mps", map.motion.speed_mps);
    same("motion", "speed_error", map.motion.speed_error);
    if (p.contains("motion")) {
      const bool has = p.at("motion").contains("max_leg_length_m");
      if (has != map.motion.max_leg_length_m.has_value())
        r.fail("parameters.motion.max_leg_length_m",
               has ? "is set but the map has none" : "is missing but the map sets one",
               "simulate the plan with the map it was made for (or plan again)");
      if (has) same("motion", "max_leg_length_m", *map.motion.max_leg_length_m);
    }
  }

  const json& legs = r.member(j, "plan", "legs");
  if (!legs.is_array()) r.fail("legs", "is not an array", "give a plan.json written by `revisit plan`");
  if (plan.found && legs.empty())
    r.fail("legs", "is empty in a found plan", "give a plan.json written by `revisit plan`");
  // The targets in visiting order: "tour" (required for a map with several targets), else the
  // map's one target.
  std::vector<int> tour;
  if (j.contains("tour")) {
    const json& t = j.at("tour");
    if (!t.is_array())
      r.fail("tour", "is not an array of target ids", "give a plan.json written by `revisit plan`");
    for (std::size_t i = 0; i < t.size(); ++i) {
      const std::string id = r.id(t[i], "tour[" + std::to_string(i) + "]");
      const int k = index_of(map, id);
      if (k < static_cast<int>(map.landmarks.size()))
        r.fail("tour[" + std::to_string(i) + "]", "\"" + id + "\" is not a target of map " + map.source,
               "simulate the plan with the map it was made for");
      if (std::find(tour.begin(), tour.end(), k) != tour.end())
        r.fail("tour[" + std::to_string(i) + "]", "\"" + id + "\" is visited twice",
               "give a plan.json written by `revisit plan`");
      tour.push_back(k);
    }
    if (plan.found && tour.size() != map.targets.size())
      r.fail("tour",
             "visits " + std::to_string(tour.size()) + " of the map's " + std::to_string(map.targets.size()) +
                 " targets",
             "give the whole plan (or the map it was made for)");
  } else {
    if (map.is_tour() && plan.found)
      r.fail("tour",
             "is missing but map " + map.source + " has " + std::to_string(map.targets.size()) + " targets",
             "simulate the plan with the map it was made for");
    tour.push_back(static_cast<int>(map.landmarks.size()));
  }
  plan.tour = tour;
  plan.legs = parse_legs(r, legs, "legs", map, tour, plan.parameters, 0);
  if (!plan.found && !plan.legs.empty())
    r.fail("legs", "a no_plan file has legs", "give a plan.json written by `revisit plan`");
  return plan;
}

Relocation relocation_at(const Landmark& departure, const Vec2& point, double clearance_m) {
  Relocation c;
  c.point = point;
  c.clearance_m = clearance_m;
  c.reference = departure.is_point() ? "point" : "first_vertex";
  const Vec2 ref = departure.shape.front();
  const double dx = point.x - ref.x, dy = point.y - ref.y;
  c.range_m = std::hypot(dx, dy);
  // Compass bearing: clockwise from North (y), so atan2(east, north).
  double b = std::atan2(dx, dy) * 180 / kPi;
  if (b < 0) b += 360;
  c.bearing_deg = b >= 360 ? 0 : b;
  return c;
}

PlanFile read_plan(const std::string& path, const Map& map) {
  return parse_plan(files::read_user_file(path, "plan file", files::kMaxPlanBytes), path, map);
}

namespace {

json multipolygon(const PlainPolygonSet& set) {
  json coordinates = json::array();
  auto ring = [](const std::vector<Vec2>& r) {
    json j = json::array();
    for (const Vec2& v : r) j.push_back({v.x, v.y});
    if (!r.empty()) j.push_back({r.front().x, r.front().y});  // GeoJSON rings are closed
    return j;
  };
  for (const PlainPolygon& p : set) {
    json poly = json::array({ring(p.outer)});
    for (const auto& h : p.holes) poly.push_back(ring(h));
    coordinates.push_back(poly);
  }
  return {{"type", "MultiPolygon"}, {"coordinates", coordinates}};
}

json departure(const PlanLeg& leg) {
  if (!leg.start_point) return multipolygon(leg.departure);
  return {{"type", "Point"}, {"coordinates", {leg.start_point->x, leg.start_point->y}}};
}

json leg_json(const PlanLeg& leg, const Map& map) {
  json l = {{"from", node_name(map, leg.from)},
            {"to", node_name(map, leg.to)},
            {"heading_deg", leg.heading_deg},
            {"departure", departure(leg)},
            {"departure_area_m2", leg.departure_area_m2},
            {"distance_m", {leg.distance_m[0], leg.distance_m[1]}},
            {"duration_s", {leg.duration_s[0], leg.duration_s[1]}}};
  if (!leg.timeout_region.empty()) l["timeout_region"] = multipolygon(leg.timeout_region);
  if (leg.miss_robust) l["miss_robust"] = *leg.miss_robust;
  if (!leg.miss_risk.empty()) l["miss_risk"] = leg.miss_risk;
  if (const auto& c = leg.relocation) {
    l["departure_point"] = {c->point.x, c->point.y};
    l["clearance_m"] = c->clearance_m;
    l["from_landmark"] = {
        {"range_m", c->range_m}, {"bearing_deg", c->bearing_deg}, {"reference", c->reference}};
  }
  if (!leg.recovery.empty()) {
    json rl = json::array();
    for (const PlanLeg& x : leg.recovery) rl.push_back(leg_json(x, map));
    l["recovery"] = {{"legs", rl}, {"resumes_at", node_name(map, leg.resumes_at)}};
  }
  if (!leg.no_recovery.empty()) l["no_recovery"] = leg.no_recovery;
  return l;
}

}  // namespace

std::string plan_json(const PlanFile& plan, const Map& map) {
  json j;
  j["status"] = plan.found ? "found" : "no_plan";
  if (!plan.found) j["reason"] = plan.reason;
  j["method"] = plan.method;
  j["map"] = {{"name", map.name}, {"file", plan.map_file}};
  json motion = {{"heading_error_deg", map.motion.heading_error_deg},
                 {"speed_mps", map.motion.speed_mps},
                 {"speed_error", map.motion.speed_error}};
  if (map.motion.max_leg_length_m) motion["max_leg_length_m"] = *map.motion.max_leg_length_m;
  const PlanParameters& p = plan.parameters;
  // The current the plan is certified for (omitted in still water, as plans always were).
  if (p.current_mps > 0) motion["current_mps"] = p.current_mps;
  j["parameters"] = {{"heading_cell_deg", p.heading_cell_deg},
                     {"k", p.k},
                     {"tol_m", p.tol_m},
                     {"margin_m", p.margin_m},
                     {"relocation_error_m", p.relocation_error_m},
                     {"memory_mb", p.memory_mb},
                     {"full_graph", p.full_graph},
                     {"sensor",
                      {{"range_min_m", map.sensor.range_min_m},
                       {"range_max_m", map.sensor.range_max_m},
                       {"half_aperture_deg", map.sensor.half_aperture_deg}}},
                     {"motion", motion}};
  if (p.miss_robust) j["parameters"]["miss_robust"] = true;  // omitted otherwise, as plans always were
  json legs = json::array();
  for (const PlanLeg& leg : plan.legs) legs.push_back(leg_json(leg, map));
  if (plan.found) {
    json tour = json::array();
    for (int t : plan.tour) tour.push_back(landmark_at(map, t).id);
    j["tour"] = tour;
  }
  j["legs"] = legs;
  j["cost_m"] = plan.cost_m;  // infinite (no plan) is written as null
  j["edges"] = {{"candidate", plan.candidate_edges}, {"evaluated", plan.evaluated_edges}};
  return j.dump(2) + "\n";
}

}  // namespace revisit::io::plan
