#include "revisit/io/plan/plan_file.h"

#include <algorithm>
#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <limits>
#include <sstream>

#include "revisit/core/error.h"
#include "revisit/core/units.h"
#include "revisit/io/files/user_file.h"

namespace revisit::io::plan {
namespace {

using nlohmann::json;

// plan.json is read against one schema: a table of the fields of each of its objects (key,
// kind, required, range). Every refusal has one form, "<file>: <field>: <what is wrong>; <fix>",
// the field named by its JSON path (legs[2].departure.type) and the fix one of these (or a
// fix of its own where the problem says more).
const std::string kRewrite = "give a plan.json written by `revisit plan`";
const std::string kSameMap = "simulate the plan with the map it was made for";
const std::string kWholePlan = "give the whole plan";

/// What a field holds.
enum class Kind {
  Any,           ///< read by its own reader (a geometry's coordinates)
  Number,        ///< a finite JSON number
  NumberOrNull,  ///< a number, or null for an infinite one (a no-plan's cost_m)
  Whole,         ///< a JSON integer (counts and budgets)
  Boolean,
  Text,      ///< a string
  Id,        ///< a landmark's id: a string without control characters, at most kMaxIdBytes
  Position,  ///< [x, y], local metres
  Bounds,    ///< [min, max]
  Object,
  Array,
};

constexpr bool kRequired = true;
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kMaxInt = std::numeric_limits<int>::max();
constexpr double kMaxBudget = 9007199254740992.0;  // 2^53: every whole number up to it is a double

/// One field of a plan.json object. Numbers (both ends of Bounds) lie in [min, max], or in
/// (min, max] when `above_min`; Bounds are also min <= max when `ordered`.
struct Field {
  const char* key;
  Kind kind;
  bool required = false;
  double min = -kInf;
  double max = kInf;
  bool above_min = false;
  bool ordered = false;
};
using Schema = std::vector<Field>;

const Schema kPlanFields = {
    {"status", Kind::Text, kRequired},
    {"reason", Kind::Text},
    {"method", Kind::Whole, kRequired, 1, 2},
    {"map", Kind::Object},
    {"parameters", Kind::Object},
    {"legs", Kind::Array, kRequired},
    {"tour", Kind::Array},
    {"cost_m", Kind::NumberOrNull, false, 0},
    {"edges", Kind::Object},
};
const Schema kMapFields = {{"name", Kind::Text}, {"file", Kind::Text}, {"fingerprint", Kind::Text}};
const Schema kEdgeFields = {{"candidate", Kind::Whole, false, 0, kMaxInt},
                            {"evaluated", Kind::Whole, false, 0, kMaxInt}};
const Schema kParameterFields = {
    {"heading_cell_deg", Kind::Number},
    {"k", Kind::Whole, false, 0, kMaxInt},
    {"tol_m", Kind::Number},
    {"margin_m", Kind::Number},
    {"relocation_error_m", Kind::Number},
    {"memory_mb", Kind::Whole, false, 0, kMaxBudget},
    {"full_graph", Kind::Boolean},
    {"sensor", Kind::Object},
    {"motion", Kind::Object},
    {"miss_robust", Kind::Boolean},
    {"recovery_turn_m", Kind::Number},
};
const Schema kSensorFields = {
    {"range_min_m", Kind::Number}, {"range_max_m", Kind::Number}, {"half_aperture_deg", Kind::Number}};
const Schema kMotionFields = {{"heading_error_deg", Kind::Number},
                              {"speed_mps", Kind::Number},
                              {"speed_error", Kind::Number},
                              {"max_leg_length_m", Kind::Number},
                              {"current_mps", Kind::Number}};
const Schema kLegFields = {
    {"from", Kind::Id, kRequired},
    {"to", Kind::Id, kRequired},
    {"heading_deg", Kind::Number, kRequired, -360, 360},
    {"departure", Kind::Object, kRequired},
    {"departure_area_m2", Kind::Number, false, 0},
    {"distance_m", Kind::Bounds},
    {"duration_s", Kind::Bounds, false, 0, kInf, false, true},
    {"departure_point", Kind::Position},
    {"clearance_m", Kind::Number, false, 0, kInf, true},
    {"from_landmark", Kind::Object},
    {"timeout_region", Kind::Object},
    {"miss_robust", Kind::Boolean},
    {"miss_risk", Kind::Id},
    {"recovery", Kind::Object},
    {"no_recovery", Kind::Text},
};
/// A leg's departure set and timeout region (GeoJSON geometries in local metres).
const Schema kGeometryFields = {{"type", Kind::Text, kRequired}, {"coordinates", Kind::Any, kRequired}};
const Schema kFromLandmarkFields = {{"range_m", Kind::Number, kRequired},
                                    {"bearing_deg", Kind::Number, kRequired},
                                    {"reference", Kind::Text, kRequired}};
const Schema kRecoveryFields = {{"legs", Kind::Array, kRequired}, {"resumes_at", Kind::Id, kRequired}};

/// The JSON path of `key` in the object at `where` ("" is the top level).
std::string path(const std::string& where, const std::string& key) {
  return where.empty() ? key : where + "." + key;
}

std::string type_of(const json& j) {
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
      return j.dump();  // a number, as written
  }
}

std::string expected(Kind kind) {
  switch (kind) {
    case Kind::Number:
      return "a number";
    case Kind::NumberOrNull:
      return "a number or null";
    case Kind::Whole:
      return "a whole number";
    case Kind::Boolean:
      return "true or false";
    case Kind::Text:
      return "a string";
    case Kind::Id:
      return "an id (a string)";
    case Kind::Position:
      return "a position [x, y] in local metres";
    case Kind::Bounds:
      return "bounds [min, max]";
    case Kind::Object:
      return "an object {…}";
    case Kind::Array:
      return "an array";
    case Kind::Any:
      break;
  }
  return "any value";
}

std::string range_text(const Field& f) {
  const std::string lo = json(f.min).dump(), hi = json(f.max).dump();
  if (f.max == kInf) return (f.above_min ? "> " : ">= ") + lo;
  if (f.min == -kInf) return "<= " + hi;
  return (f.above_min ? "in (" : "in [") + lo + ", " + hi + "]";
}

struct Reader {
  const std::string& source;

  [[noreturn]] void fail(const std::string& where, const std::string& what, const std::string& fix) const {
    throw Error(source + ": " + where + ": " + what + "; " + fix);
  }

  /// Checks the object `j` at `where` against `schema`: no unknown key (plan.json is read as
  /// strictly as a map), every required key present, each value of its kind and in its range.
  const json& check(const json& j, const std::string& where, const Schema& schema) const {
    if (!j.is_object())
      fail(where.empty() ? "plan" : where, "must be an object {…} (got " + type_of(j) + ")", kRewrite);
    for (const auto& item : j.items()) {
      const auto field =
          std::find_if(schema.begin(), schema.end(), [&](const Field& f) { return item.key() == f.key; });
      if (field != schema.end()) {
        value(item.value(), path(where, item.key()), *field);
        continue;
      }
      std::string list;
      for (const Field& f : schema) list += (list.empty() ? "" : ", ") + std::string(f.key);
      fail(path(where, files::printable(item.key())),
           "unknown key \"" + files::printable(item.key()) + "\" (keys allowed " +
               (where.empty() ? std::string("at the top level") : "in " + where) + ": " + list + ")",
           "remove it; " + kRewrite);
    }
    for (const Field& f : schema)
      if (f.required && !j.contains(f.key)) fail(path(where, f.key), "is missing", kRewrite);
    return j;
  }

  /// Checks one value `v` (at `where`) of the field `f`.
  void value(const json& v, const std::string& where, const Field& f) const {
    const auto need = [&](bool ok) {
      if (!ok) fail(where, "must be " + expected(f.kind) + " (got " + type_of(v) + ")", kRewrite);
    };
    const auto number = [&](const json& x, const std::string& at) {
      if (!x.is_number() || !std::isfinite(x.get<double>()))
        fail(at, "must be a finite number (got " + type_of(x) + ")", kRewrite);
      const double d = x.get<double>();
      if (!(f.above_min ? d > f.min : d >= f.min) || !(d <= f.max))
        fail(at, "must be " + range_text(f) + " (got " + x.dump() + ")", kRewrite);
    };
    switch (f.kind) {
      case Kind::Any:
        return;
      case Kind::NumberOrNull:
        if (v.is_null()) return;
        return number(v, where);
      case Kind::Whole:
        need(v.is_number_integer() || v.is_number_unsigned());
        [[fallthrough]];
      case Kind::Number:
        return number(v, where);
      case Kind::Boolean:
        return need(v.is_boolean());
      case Kind::Text:
        return need(v.is_string());
      case Kind::Id:
        need(v.is_string());
        return id(v.get<std::string>(), where);
      case Kind::Position:
        need(v.is_array() && v.size() == 2);
        number(v[0], where + "[0]");
        number(v[1], where + "[1]");
        return;
      case Kind::Bounds:
        need(v.is_array() && v.size() == 2);
        number(v[0], where + "[0]");
        number(v[1], where + "[1]");
        if (f.ordered && !(v[0].get<double>() <= v[1].get<double>()))
          fail(where, "must be [min, max] with min <= max (got " + v.dump() + ")", kRewrite);
        return;
      case Kind::Object:
        return need(v.is_object());
      case Kind::Array:
        return need(v.is_array());
    }
  }

  /// An id of a landmark or target (or "start"): map ids obey the same rules.
  void id(const std::string& v, const std::string& where) const {
    for (const char c : v)
      if (static_cast<unsigned char>(c) < 0x20 || c == 0x7F)
        fail(where, "the id \"" + files::printable(v) + "\" holds a control character (NUL, newline, tab …)",
             kRewrite + " (map ids never hold control characters)");
    if (v.size() > files::kMaxIdBytes)
      fail(where,
           "the id \"" + files::printable(v) + "\" is longer than " + std::to_string(files::kMaxIdBytes) +
               " bytes",
           kRewrite + " (map ids are at most that long)");
  }

  /// Checks that the object `j` has every key of `keys` (fields that come together).
  void together(const json& j, const std::string& where, std::initializer_list<const char*> keys) const {
    for (const char* k : keys)
      if (!j.contains(k)) fail(path(where, k), "is missing", kRewrite);
  }

  Vec2 position(const json& j, const std::string& where) const {
    value(j, where, {"", Kind::Position});
    return {j[0].get<double>(), j[1].get<double>()};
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

  PlainPolygonSet multipolygon(const json& coordinates, const std::string& where) const {
    if (!coordinates.is_array()) fail(where, "is not an array of polygons", "write a GeoJSON MultiPolygon");
    PlainPolygonSet set;
    for (std::size_t p = 0; p < coordinates.size(); ++p) {
      const std::string pw = where + "[" + std::to_string(p) + "]";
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

}  // namespace

std::optional<std::size_t> resumed_leg(const std::vector<PlanLeg>& legs, std::size_t k, const Map& map) {
  const int at = legs[k].resumes_at;
  if (at < 0 || at >= static_cast<int>(map.landmarks.size())) return std::nullopt;
  for (std::size_t j = k + 1; j < legs.size(); ++j)
    if (legs[j].from == at) return j;
  return std::nullopt;
}

std::string map_fingerprint(const Map& map) {
  // FNV-1a, 64 bits, over the places' exact doubles (their bits) and the ids: a change of any
  // coordinate, radius or id changes it (a check that the map is the one planned on, not a
  // secret: nothing here resists a forger).
  std::uint64_t h = 0xcbf29ce484222325ULL;
  const auto bytes = [&h](const void* data, std::size_t n) {
    for (std::size_t i = 0; i < n; ++i) {
      h ^= static_cast<const unsigned char*>(data)[i];
      h *= 0x100000001b3ULL;
    }
  };
  const auto number = [&](double v) { bytes(&v, sizeof v); };
  const auto text = [&](const std::string& t) {
    number(static_cast<double>(t.size()));
    bytes(t.data(), t.size());
  };
  const auto points = [&](const std::vector<Vec2>& v) {
    number(static_cast<double>(v.size()));
    for (const Vec2& p : v) number(p.x), number(p.y);
  };
  number(map.origin ? 1 : 0);
  if (map.origin) number(map.origin->lat_deg), number(map.origin->lon_deg);
  points(map.start.shape);
  number(map.start.radius_m);
  for (const std::vector<Landmark>* list : {&map.landmarks, &map.targets}) {
    number(static_cast<double>(list->size()));
    for (const Landmark& l : *list) text(l.id), points(l.shape), number(l.position_error_m);
  }
  number(static_cast<double>(map.obstacles.size()));
  for (const Obstacle& o : map.obstacles) text(o.id), points(o.polygon);
  char hex[32];
  std::snprintf(hex, sizeof hex, "fnv1a64:%016llx", static_cast<unsigned long long>(h));
  return hex;
}

namespace {

int index_of(const Map& map, const std::string& id) {
  for (std::size_t i = 0; i < map.landmarks.size(); ++i)
    if (map.landmarks[i].id == id) return static_cast<int>(i);
  for (std::size_t t = 0; t < map.targets.size(); ++t)
    if (map.targets[t].id == id) return static_cast<int>(map.landmarks.size() + t);
  return -2;
}

/// Where a plan's legs go: the tour's targets in order, the next one to reach, and the legs
/// read so far.
struct Chain {
  const std::vector<int>& tour;
  std::size_t next_target = 0;
  std::size_t legs = 0;  ///< how many legs there are
};

/// leg.from and leg.to of leg `i` (`l`, at `w`): known nodes, a chain from "start" to the
/// tour's last target, after `previous` (the leg before, if any).
void read_ends(const Reader& r, const json& l, const std::string& w, const Map& map, std::size_t i,
               const PlanLeg* previous, Chain& chain, PlanLeg& leg) {
  const std::string from = l.at("from").get<std::string>(), to = l.at("to").get<std::string>();
  const auto known = [&](const std::string& id, const std::string& where) {
    const int k = index_of(map, id);
    if (k == -2) r.fail(where, "unknown landmark id \"" + id + "\" in map " + map.source, kSameMap);
    return k;
  };
  if (!previous) {
    if (from != "start")
      r.fail(w + ".from", "the first leg must leave from \"start\" (got \"" + from + "\")", kWholePlan);
    leg.from = -1;
  } else {
    leg.from = known(from, w + ".from");
    if (leg.from != previous->to)
      r.fail(w + ".from",
             "\"" + from + "\" is not where the previous leg ends (\"" + node_name(map, previous->to) + "\")",
             "give the legs in order");
  }
  leg.to = known(to, w + ".to");
  if (leg.to == leg.from) r.fail(w + ".to", "a leg must go to another landmark", kRewrite);
  const std::vector<int>& tour = chain.tour;
  // A target is only a goal when it is the tour's next one (others are landmarks there).
  if (chain.next_target < tour.size() && leg.to == tour[chain.next_target]) ++chain.next_target;
  if (chain.next_target == tour.size() && i + 1 != chain.legs)
    r.fail(w + ".to", "the last target is reached before the last leg", kRewrite);
  if (i + 1 == chain.legs && chain.next_target != tour.size())
    r.fail(w + ".to",
           "the last leg ends at \"" + to + "\" but the tour's target \"" +
               node_name(map, tour[std::min(chain.next_target, tour.size() - 1)]) + "\" is not reached",
           kWholePlan);
}

/// leg.start_point or leg.departure: a Point for a point start, else a MultiPolygon.
void read_departure(const Reader& r, const json& l, const std::string& w, const Map& map, PlanLeg& leg) {
  const std::string dw = w + ".departure";
  const json& dep = r.check(l.at("departure"), dw, kGeometryFields);
  const std::string type = dep.at("type").get<std::string>();
  if (type == "Point") {
    if (leg.from >= 0)
      r.fail(dw, "is a Point but only the start leg may leave from a point",
             "write the departure set as a MultiPolygon");
    leg.start_point = r.position(dep.at("coordinates"), dw + ".coordinates");
    const Vec2 s = map.start.shape.front();
    if (!map.start.is_point() || map.start.radius_m > 0 || s.x != leg.start_point->x ||
        s.y != leg.start_point->y)
      r.fail(dw, "the start point differs from the map's start", kSameMap);
  } else if (type == "MultiPolygon") {
    leg.departure = r.multipolygon(dep.at("coordinates"), dw + ".coordinates");
    if (leg.departure.empty()) r.fail(dw, "is empty", "a found plan's legs have non-empty departure sets");
  } else {
    r.fail(
        dw + ".type",
        "must be \"MultiPolygon\" (or \"Point\" for a point start), got \"" + files::printable(type) + "\"",
        "write the departure set as a GeoJSON MultiPolygon in local metres");
  }
}

/// leg.relocation: departure_point, clearance_m and from_landmark, which must agree (to a
/// micrometre: the vehicle flies the fix).
void read_relocation(const Reader& r, const json& l, const std::string& w, const Map& map, PlanLeg& leg) {
  if (!l.contains("departure_point") && !l.contains("clearance_m") && !l.contains("from_landmark")) return;
  if (leg.from < 0)
    r.fail(w + ".departure_point", "the start leg has no relocation (it leaves from the start)", kRewrite);
  r.together(l, w, {"departure_point", "clearance_m", "from_landmark"});
  const Vec2 c = r.position(l.at("departure_point"), w + ".departure_point");
  const double clearance = l.at("clearance_m").get<double>();
  const json& f = r.check(l.at("from_landmark"), w + ".from_landmark", kFromLandmarkFields);
  const Relocation expected = relocation_at(landmark_at(map, leg.from), c, clearance);
  const double range = f.at("range_m").get<double>(), bearing = f.at("bearing_deg").get<double>();
  const double turn = std::remainder(bearing - expected.bearing_deg, 360.0);
  if (f.at("reference").get<std::string>() != expected.reference ||
      !(std::abs(range - expected.range_m) <= 1e-6) ||
      !(std::abs(turn) * kPi / 180 * expected.range_m <= 1e-6))
    r.fail(w + ".from_landmark",
           "does not place departure_point from landmark " + landmark_at(map, leg.from).id + " (expected " +
               expected.reference + ", range_m " + json(expected.range_m).dump() + ", bearing_deg " +
               json(expected.bearing_deg).dump() + ")",
           kRewrite + " with the map it was made for");
  leg.relocation = expected;
}

/// leg.timeout_region: where the leg's timeout may find the vehicle (with the duration it is for).
void read_timeout_region(const Reader& r, const json& l, const std::string& w, PlanLeg& leg) {
  if (!l.contains("timeout_region")) return;
  const std::string tw = w + ".timeout_region";
  const json& t = r.check(l.at("timeout_region"), tw, kGeometryFields);
  if (t.at("type") != "MultiPolygon")
    r.fail(tw + ".type", "must be \"MultiPolygon\"",
           "write the timeout region as a GeoJSON MultiPolygon in local metres");
  leg.timeout_region = r.multipolygon(t.at("coordinates"), tw + ".coordinates");
  if (leg.timeout_region.empty())
    r.fail(tw, "is empty", "a leg's timeout region holds where its timeout may find it");
  for (std::size_t p = 0; p < leg.timeout_region.size(); ++p)
    if (leg.timeout_region[p].outer.size() < 3)
      r.fail(tw + ".coordinates[" + std::to_string(p) + "]",
             "has an outer ring of fewer than 3 distinct positions", kRewrite);
  if (!(leg.duration_s[1] > 0))
    r.fail(tw, "is given without a duration_s [min, max > 0] (the timeout it is for)", kRewrite);
}

/// leg.miss_robust and leg.miss_risk (the landmark or obstacle a missed detection may meet).
void read_miss(const Reader& r, const json& l, const std::string& w, const Map& map, PlanLeg& leg) {
  if (l.contains("miss_robust")) leg.miss_robust = l.at("miss_robust").get<bool>();
  if (!l.contains("miss_risk")) return;
  if (leg.miss_robust.value_or(true))
    r.fail(w + ".miss_risk", "is given but the leg is not marked \"miss_robust\": false", kRewrite);
  leg.miss_risk = l.at("miss_risk").get<std::string>();
  bool obstacle = false;
  for (const Obstacle& o : map.obstacles) obstacle = obstacle || o.id == leg.miss_risk;
  if (!obstacle && index_of(map, leg.miss_risk) == -2)
    r.fail(w + ".miss_risk", "\"" + leg.miss_risk + "\" is no landmark nor obstacle of map " + map.source,
           kSameMap);
}

std::vector<PlanLeg> parse_legs(const Reader& r, const json& legs, const std::string& prefix, const Map& map,
                                const std::vector<int>& tour, const PlanParameters& parameters, int depth);

/// leg.recovery and leg.resumes_at (or leg.no_recovery): the certified legs from the leg's
/// timeout region to the target, or to the departure landmark of a later leg where the plan
/// resumes.
void read_recovery(const Reader& r, const json& l, const std::string& w, const Map& map,
                   const PlanParameters& parameters, int depth, PlanLeg& leg) {
  if (l.contains("no_recovery")) leg.no_recovery = l.at("no_recovery").get<std::string>();
  if (!l.contains("recovery")) return;
  const std::string rw = w + ".recovery";
  if (l.contains("no_recovery")) r.fail(rw, "is given with no_recovery", kRewrite);
  if (depth > 0) r.fail(rw, "a recovery leg has no recovery of its own", kRewrite);
  const json& rec = r.check(l.at("recovery"), rw, kRecoveryFields);
  const std::string at = rec.at("resumes_at").get<std::string>();
  leg.resumes_at = index_of(map, at);
  if (leg.resumes_at == -2)
    r.fail(rw + ".resumes_at", "unknown landmark id \"" + at + "\" in map " + map.source, kSameMap);
  // A landmark (not the target) must be where a later leg starts: parse_legs checks that.
  if (rec.at("legs").empty()) r.fail(rw + ".legs", "is empty (a recovery has legs)", kRewrite);
  PlanParameters none = parameters;
  none.miss_robust = false;  // a recovery is certified; its own misses are not planned for
  leg.recovery = parse_legs(r, rec.at("legs"), rw + ".legs", map, {leg.resumes_at}, none, depth + 1);
  if (leg.recovery.front().start_point)
    r.fail(rw + ".legs[0].departure", "a recovery starts from the timeout region, not a point", kRewrite);
}

/// The legs of a plan (or of a recovery, `depth` 1): a chain from "start" through `tour`'s
/// targets, each leg checked against `map`.
std::vector<PlanLeg> parse_legs(const Reader& r, const json& legs, const std::string& prefix, const Map& map,
                                const std::vector<int>& tour, const PlanParameters& parameters, int depth) {
  std::vector<PlanLeg> out;
  Chain chain{tour, 0, legs.size()};
  for (std::size_t i = 0; i < legs.size(); ++i) {
    const std::string w = prefix + "[" + std::to_string(i) + "]";
    const json& l = r.check(legs[i], w, kLegFields);
    PlanLeg leg;
    read_ends(r, l, w, map, i, out.empty() ? nullptr : &out.back(), chain, leg);
    leg.heading_deg = l.at("heading_deg").get<double>();
    if (l.contains("departure_area_m2")) leg.departure_area_m2 = l.at("departure_area_m2").get<double>();
    read_departure(r, l, w, map, leg);
    read_relocation(r, l, w, map, leg);
    if (l.contains("distance_m"))
      leg.distance_m = {l.at("distance_m")[0].get<double>(), l.at("distance_m")[1].get<double>()};
    if (l.contains("duration_s"))
      leg.duration_s = {l.at("duration_s")[0].get<double>(), l.at("duration_s")[1].get<double>()};
    read_timeout_region(r, l, w, leg);
    read_miss(r, l, w, map, leg);
    read_recovery(r, l, w, map, parameters, depth, leg);
    if (parameters.miss_robust && leg.miss_robust != std::optional<bool>(true))
      r.fail(w + ".miss_robust", "must be true in a plan made with parameters.miss_robust",
             "give a plan.json written by `revisit plan --miss-robust`");
    out.push_back(std::move(leg));
  }
  for (std::size_t i = 0; i < out.size(); ++i) {
    const int at = out[i].resumes_at;
    if (at < 0 || at >= static_cast<int>(map.landmarks.size())) continue;  // none, or a target
    if (!resumed_leg(out, i, map))
      r.fail(prefix + "[" + std::to_string(i) + "].recovery.resumes_at",
             "\"" + node_name(map, at) + "\" is neither the target nor where a later leg starts", kRewrite);
  }
  return out;
}

/// The JSON of plan.json's text, or a refusal with the line and column of what is wrong.
json parse_json(const std::string& text, const std::string& source) {
  // Numbers the JSON parser would read silently wrong (1e-400 as 0, 5e-324 as a subnormal) or
  // throw on without a position (1e999), refused with their line and column.
  const files::BadNumber bad = files::first_bad_json_number(text);
  if (bad.kind != files::BadNumber::None)
    throw Error(source + ": " + files::line_column(text, bad.offset) + ": " + files::bad_number_message(bad));
  try {
    return json::parse(text);
  } catch (const json::exception& e) {
    // e.g. "[json.exception.parse_error.101] parse error at line 3, column 7: syntax error …":
    // the position and the cause, without the library's prefix (invalid UTF-8 is one cause).
    std::string detail = e.what();
    const std::size_t bracket = detail.find("] ");
    if (bracket != std::string::npos) detail = detail.substr(bracket + 2);
    detail = files::printable(detail, 300);  // never a raw invalid byte in a message
    throw Error(source + ": not valid JSON (" + detail + "); " + kRewrite);
  }
}

/// plan.parameters (the map's sensor and motion are checked by check_same_map).
void read_parameters(const Reader& r, const json& p, const Map& map, PlanParameters& q) {
  r.check(p, "parameters", kParameterFields);
  for (const auto& [key, value] :
       {std::pair{"heading_cell_deg", &q.heading_cell_deg}, std::pair{"tol_m", &q.tol_m},
        std::pair{"margin_m", &q.margin_m}, std::pair{"relocation_error_m", &q.relocation_error_m}})
    if (p.contains(key)) *value = p.at(key).get<double>();
  if (p.contains("k")) q.k = p.at("k").get<int>();
  if (p.contains("memory_mb")) q.memory_mb = p.at("memory_mb").get<long long>();
  if (p.contains("full_graph")) q.full_graph = p.at("full_graph").get<bool>();
  if (p.contains("miss_robust")) q.miss_robust = p.at("miss_robust").get<bool>();
  if (p.contains("recovery_turn_m")) {
    q.recovery_turn_m = p.at("recovery_turn_m").get<double>();
    if (!(q.recovery_turn_m >= 0 && q.recovery_turn_m <= kMaxRecoveryTurn_m))
      r.fail("parameters.recovery_turn_m",
             "must be a distance from 0 to " + std::to_string(kMaxRecoveryTurn_m) + " m (got " +
                 std::to_string(q.recovery_turn_m) + ")",
             kRewrite);
  }
  if (p.contains("sensor")) r.check(p.at("sensor"), "parameters.sensor", kSensorFields);
  if (!p.contains("motion")) return;
  const json& motion = r.check(p.at("motion"), "parameters.motion", kMotionFields);
  if (motion.contains("current_mps")) {
    q.current_mps = motion.at("current_mps").get<double>();
    if (!(q.current_mps >= 0 && q.current_mps < map.motion.slowest_speed_mps()))
      r.fail("parameters.motion.current_mps",
             "must be >= 0 and below the map's slowest speed through the water (got " +
                 std::to_string(q.current_mps) + ")",
             kRewrite + " for this map");
  }
}

/// The plan must be for this map: the same name (if written), the same places (the fingerprint,
/// if written) and the same sensor and motion.
void check_same_map(const Reader& r, const json& j, const Map& map) {
  if (j.contains("map") && j.at("map").contains("fingerprint")) {
    const std::string written = j.at("map").at("fingerprint").get<std::string>();
    if (written != map_fingerprint(map))
      r.fail("map.fingerprint",
             "the plan was made for a map whose start, landmarks, targets, obstacles or origin differ from "
             "those of " +
                 map.source + " (fingerprint " + files::printable(written) + ", this map's " +
                 map_fingerprint(map) + ")",
             kSameMap);
  }
  if (j.contains("map") && j.at("map").contains("name")) {
    const std::string name = j.at("map").at("name").get<std::string>();
    if (name != map.name)
      r.fail("map.name",
             "the plan was made for map \"" + files::printable(name) + "\", not \"" + map.name + "\" (" +
                 map.source + ")",
             kSameMap);
  }
  if (!j.contains("parameters")) return;
  const json& p = j.at("parameters");
  const std::string fix = kSameMap + " (or plan again)";
  auto same = [&](const char* block, const char* key, double expected) {
    if (!p.contains(block) || !p.at(block).contains(key)) return;
    const double got = p.at(block).at(key).get<double>();
    if (got != expected)
      r.fail(std::string("parameters.") + block + "." + key,
             "is " + std::to_string(got) + " but the map says " + std::to_string(expected), fix);
  };
  same("sensor", "range_min_m", map.sensor.range_min_m);
  same("sensor", "range_max_m", map.sensor.range_max_m);
  same("sensor", "half_aperture_deg", map.sensor.half_aperture_deg);
  same("motion", "heading_error_deg", map.motion.heading_error_deg);
  same("motion", "speed_mps", map.motion.speed_mps);
  same("motion", "speed_error", map.motion.speed_error);
  if (!p.contains("motion")) return;
  const bool has = p.at("motion").contains("max_leg_length_m");
  if (has != map.motion.max_leg_length_m.has_value())
    r.fail("parameters.motion.max_leg_length_m",
           has ? "is set but the map has none" : "is missing but the map sets one", fix);
  if (has) same("motion", "max_leg_length_m", *map.motion.max_leg_length_m);
}

/// The targets in visiting order: "tour" (required for a found plan of a map with several
/// targets), else the map's one target.
std::vector<int> read_tour(const Reader& r, const json& j, const Map& map, bool found) {
  if (!j.contains("tour")) {
    if (map.is_tour() && found)
      r.fail("tour",
             "is missing but map " + map.source + " has " + std::to_string(map.targets.size()) + " targets",
             kSameMap);
    return {static_cast<int>(map.landmarks.size())};
  }
  const json& t = j.at("tour");
  std::vector<int> tour;
  for (std::size_t i = 0; i < t.size(); ++i) {
    const std::string w = "tour[" + std::to_string(i) + "]";
    r.value(t[i], w, {"", Kind::Id});
    const std::string id = t[i].get<std::string>();
    const int k = index_of(map, id);
    if (k < static_cast<int>(map.landmarks.size()))
      r.fail(w, "\"" + id + "\" is not a target of map " + map.source, kSameMap);
    if (std::find(tour.begin(), tour.end(), k) != tour.end())
      r.fail(w, "\"" + id + "\" is visited twice", kRewrite);
    tour.push_back(k);
  }
  if (found && tour.size() != map.targets.size())
    r.fail("tour",
           "visits " + std::to_string(tour.size()) + " of the map's " + std::to_string(map.targets.size()) +
               " targets",
           kWholePlan + " (or the map it was made for)");
  return tour;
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
  const json j = parse_json(text, source);
  r.check(j, "", kPlanFields);
  PlanFile plan;
  if (j.contains("map")) {
    r.check(j.at("map"), "map", kMapFields);
    if (j.at("map").contains("file")) plan.map_file = j.at("map").at("file").get<std::string>();
  }
  if (j.contains("cost_m"))  // null: no plan (an infinite cost)
    plan.cost_m = j.at("cost_m").is_null() ? kInf : j.at("cost_m").get<double>();
  if (j.contains("edges")) {
    const json& e = r.check(j.at("edges"), "edges", kEdgeFields);
    if (e.contains("candidate")) plan.candidate_edges = e.at("candidate").get<int>();
    if (e.contains("evaluated")) plan.evaluated_edges = e.at("evaluated").get<int>();
  }
  if (j.contains("parameters")) read_parameters(r, j.at("parameters"), map, plan.parameters);
  const std::string status = j.at("status").get<std::string>();
  if (status != "found" && status != "no_plan")
    r.fail("status", "must be \"found\" or \"no_plan\" (got \"" + files::printable(status) + "\")", kRewrite);
  plan.found = status == "found";
  if (j.contains("reason")) plan.reason = j.at("reason").get<std::string>();
  plan.method = j.at("method").get<int>();
  check_same_map(r, j, map);
  const json& legs = j.at("legs");
  if (plan.found && legs.empty()) r.fail("legs", "is empty in a found plan", kRewrite);
  plan.tour = read_tour(r, j, map, plan.found);
  plan.legs = parse_legs(r, legs, "legs", map, plan.tour, plan.parameters, 0);
  if (!plan.found && !plan.legs.empty()) r.fail("legs", "a no_plan file has legs", kRewrite);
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
  j["map"] = {{"name", map.name}, {"file", plan.map_file}, {"fingerprint", map_fingerprint(map)}};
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
  if (p.recovery_turn_m > 0) j["parameters"]["recovery_turn_m"] = p.recovery_turn_m;  // likewise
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
