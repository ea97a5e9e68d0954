// revisit import-csv: turns a chart export (a CSV of charted point features, optionally a
// GeoJSON of areas) into a map file, so that a user can plan on their own chart.
#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>

#include "commands.h"
#include "common.h"
#include "revisit/core/error.h"
#include "revisit/io/geo.h"
#include "revisit/io/map_reader.h"
#include "revisit/io/output.h"

namespace revisit::cli {
namespace {

namespace fs = std::filesystem;
using json = nlohmann::ordered_json;

struct ImportOptions {
  std::string csv;
  std::optional<double> origin_lat, origin_lon;
  std::string areas;
  std::string areas_as = "obstacles";
  std::string target;
  std::vector<double> start_lonlat, start_m;
  double start_radius_m = 0;
  std::string name;
  double range_min_m = 2, range_max_m = 15, half_aperture_deg = 20;
  double heading_error_deg = 5, speed_mps = 1, speed_error = 0.1;
  std::optional<double> max_leg_length_m;
  double position_error_m = 0;
  std::string out;
};

/// One charted feature: its id and WGS-84 position (or ring, for an area).
struct Charted {
  std::string id;
  std::vector<io::LonLat> shape;  ///< one position, or an open ring
  std::string where;              ///< "<file>: line N" or "<file>: features[i]", for messages
};

std::string lower(std::string s) {
  std::transform(s.begin(), s.end(), s.begin(), [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return s;
}

std::string trim(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r");
  if (b == std::string::npos) return "";
  return s.substr(b, s.find_last_not_of(" \t\r") - b + 1);
}

/// Splits one CSV record (RFC 4180 quoting: "a ""quoted"", field"); false on an open quote.
bool split_csv(const std::string& line, std::vector<std::string>& fields) {
  fields.assign(1, "");
  bool quoted = false;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const char c = line[i];
    if (quoted) {
      if (c == '"' && i + 1 < line.size() && line[i + 1] == '"') fields.back() += '"', ++i;
      else if (c == '"') quoted = false;
      else fields.back() += c;
    } else if (c == '"') {
      quoted = true;
    } else if (c == ',') {
      fields.emplace_back();
    } else {
      fields.back() += c;
    }
  }
  for (std::string& f : fields) f = trim(f);
  return !quoted;
}

double parse_degrees(const std::string& text, const std::string& where, const std::string& column) {
  std::size_t used = 0;
  double v = NAN;
  try {
    v = std::stod(text, &used);
  } catch (const std::exception&) {
    used = 0;
  }
  if (used != text.size() || text.empty() || !std::isfinite(v))
    throw Error(where + ": column " + column + ": \"" + text +
                "\" is not a number; give decimal degrees (WGS-84), e.g. -81.7935540");
  return v;
}

/// The charted points of the CSV: a header row naming the columns (lon/longitude,
/// lat/latitude, and optionally id or name), then one feature per row.
std::vector<Charted> read_csv(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(path + ": cannot open the CSV file; check the path and the permissions");
  std::string line;
  std::vector<std::string> fields;
  if (!std::getline(in, line) || !split_csv(line, fields))
    throw Error(path + ": line 1: no header row; the first line must name the columns, e.g. lon,lat,kind,name");
  if (!fields.empty() && fields[0].rfind("\xEF\xBB\xBF", 0) == 0) fields[0].erase(0, 3);  // UTF-8 BOM
  std::optional<std::size_t> lon, lat, id;
  for (std::size_t i = 0; i < fields.size(); ++i) {
    const std::string h = lower(fields[i]);
    if (h == "lon" || h == "longitude" || h == "long") lon = i;
    else if (h == "lat" || h == "latitude") lat = i;
    else if (h == "id" || (h == "name" && !id)) id = i;
  }
  if (!lon || !lat)
    throw Error(path + ": line 1: the header \"" + trim(line) + "\" has no " + (!lon ? "lon" : "lat") +
                " column; name the columns lon and lat (decimal degrees, WGS-84), plus id or name");
  std::vector<Charted> rows;
  std::map<std::string, std::size_t> seen;
  for (std::size_t number = 2; std::getline(in, line); ++number) {
    if (trim(line).empty()) continue;
    const std::string where = path + ": line " + std::to_string(number);
    if (!split_csv(line, fields)) throw Error(where + ": a quoted field is not closed; close the quote");
    const std::size_t needed = std::max({*lon, *lat, id.value_or(0)}) + 1;
    if (fields.size() < needed)
      throw Error(where + ": " + std::to_string(fields.size()) + " fields, the header has at least " +
                  std::to_string(needed) + "; give every column on every row");
    Charted c;
    c.where = where;
    c.id = id && !fields[*id].empty() ? fields[*id] : "P" + std::to_string(number);
    c.shape = {{parse_degrees(fields[*lon], where, "lon"), parse_degrees(fields[*lat], where, "lat")}};
    const auto [it, inserted] = seen.emplace(c.id, number);
    if (!inserted)
      throw Error(where + ": id \"" + c.id + "\" is already used on line " + std::to_string(it->second) +
                  "; every charted feature needs its own id");
    rows.push_back(std::move(c));
  }
  if (rows.empty()) throw Error(path + ": no feature rows after the header; export at least one charted feature");
  return rows;
}

/// The areas of an RFC 7946 FeatureCollection of Polygon features (exterior rings only).
std::vector<Charted> read_areas(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw Error(path + ": cannot open the areas file; check the path and the permissions");
  json doc;
  try {
    doc = json::parse(in);
  } catch (const json::exception& e) {
    throw Error(path + ": invalid JSON (" + std::string(e.what()) + "); give a GeoJSON FeatureCollection");
  }
  if (!doc.is_object() || doc.value("type", "") != "FeatureCollection" || !doc.contains("features") ||
      !doc["features"].is_array())
    throw Error(path + ": not a GeoJSON FeatureCollection; give {\"type\": \"FeatureCollection\", \"features\": [...]}");
  std::vector<Charted> areas;
  for (std::size_t i = 0; i < doc["features"].size(); ++i) {
    const json& f = doc["features"][i];
    Charted c;
    c.where = path + ": features[" + std::to_string(i) + "]";
    const json* properties = f.contains("properties") && f["properties"].is_object() ? &f["properties"] : nullptr;
    if (properties && properties->contains("name") && (*properties)["name"].is_string()) c.id = (*properties)["name"];
    else if (f.contains("id") && f["id"].is_string()) c.id = f["id"];
    else c.id = "area" + std::to_string(i + 1);
    const json& g = f.contains("geometry") ? f["geometry"] : json();
    if (!g.is_object() || g.value("type", "") != "Polygon" || !g.contains("coordinates") || !g["coordinates"].is_array() ||
        g["coordinates"].empty())
      throw Error(c.where + " (" + c.id + "): geometry is not a Polygon; give each area as a GeoJSON Polygon");
    if (g["coordinates"].size() > 1)
      throw Error(c.where + " (" + c.id + "): the polygon has holes, which map polygons cannot have; "
                  "export the exterior ring only, or split the area");
    for (const json& p : g["coordinates"][0]) {
      if (!p.is_array() || p.size() < 2 || !p[0].is_number() || !p[1].is_number())
        throw Error(c.where + " (" + c.id + "): a position is not [lon, lat]; give numbers in degrees");
      c.shape.push_back({p[0].get<double>(), p[1].get<double>()});
    }
    // RFC 7946 rings repeat the first position at the end; map polygons must not.
    if (c.shape.size() >= 2 && c.shape.front().lon_deg == c.shape.back().lon_deg &&
        c.shape.front().lat_deg == c.shape.back().lat_deg)
      c.shape.pop_back();
    areas.push_back(std::move(c));
  }
  return areas;
}

json lonlat(const io::LonLat& g) { return json::array({g.lon_deg, g.lat_deg}); }

/// The map text: top-level members one per line, one landmark or obstacle per line.
std::string map_text(const json& head, const std::vector<json>& landmarks, const json& target, const json& start,
                     const std::vector<json>& obstacles) {
  std::string text = "{\n";
  for (const auto& m : head.items()) text += "  " + json(m.key()).dump() + ": " + m.value().dump() + ",\n";
  const auto list = [&text](const char* key, const std::vector<json>& items) {
    text += std::string("  \"") + key + "\": [";
    for (std::size_t i = 0; i < items.size(); ++i) text += (i == 0 ? "\n    " : ",\n    ") + items[i].dump();
    text += "\n  ],\n";
  };
  list("landmarks", landmarks);
  text += "  \"target\": " + target.dump() + ",\n  \"start\": " + start.dump();
  if (!obstacles.empty()) {
    text += ",\n";
    list("obstacles", obstacles);
    text.erase(text.size() - 2, 1);  // no comma after the last member
  } else {
    text += "\n";
  }
  return text + "}\n";
}

int run_import(const ImportOptions& o) {
  if (o.areas_as != "obstacles" && o.areas_as != "landmarks")
    throw Error("--areas-as: must be obstacles or landmarks (got " + o.areas_as + ")");
  if (o.start_lonlat.empty() == o.start_m.empty())
    throw Error("--start-lonlat / --start-m: give exactly one: the start as LON LAT (degrees) or X Y (local metres)");
  std::vector<Charted> points = read_csv(o.csv);
  const std::vector<Charted> areas = o.areas.empty() ? std::vector<Charted>{} : read_areas(o.areas);

  // Default origin: the south-west corner of the charted points, so local metres are positive.
  GeoOrigin origin;
  origin.lat_deg = o.origin_lat.value_or(HUGE_VAL);
  origin.lon_deg = o.origin_lon.value_or(HUGE_VAL);
  for (const Charted& c : points) {
    if (!o.origin_lat) origin.lat_deg = std::min(origin.lat_deg, c.shape[0].lat_deg);
    if (!o.origin_lon) origin.lon_deg = std::min(origin.lon_deg, c.shape[0].lon_deg);
  }
  const io::LocalFrame frame(origin);  // throws for a bad --origin-lat/--origin-lon

  const auto target_it = std::find_if(points.begin(), points.end(), [&](const Charted& c) { return c.id == o.target; });
  if (target_it == points.end())
    throw Error(o.csv + ": --target " + o.target + ": no row has this id; give the id (or name) of a charted feature, e.g. " +
                points.front().id);
  const Charted target = *target_it;
  points.erase(target_it);

  const auto shape_member = [&](const Charted& c, json& item) {
    if (c.shape.size() == 1) item["lonlat"] = lonlat(c.shape[0]);
    else {
      json ring = json::array();
      for (const io::LonLat& g : c.shape) ring.push_back(lonlat(g));
      item["lonlat_polygon"] = std::move(ring);
    }
  };
  const auto landmark = [&](const Charted& c) {
    json item;
    item["id"] = c.id;
    shape_member(c, item);
    if (o.position_error_m != 0) item["position_error_m"] = o.position_error_m;
    return item;
  };
  std::vector<json> landmarks, obstacles;
  for (const Charted& c : points) landmarks.push_back(landmark(c));
  for (const Charted& a : areas) {
    if (o.areas_as == "landmarks") {
      landmarks.push_back(landmark(a));
    } else {
      json item;
      item["id"] = a.id;
      shape_member(a, item);
      obstacles.push_back(std::move(item));
    }
  }

  json head;
  head["name"] = o.name.empty() ? fs::path(o.csv).stem().string() : o.name;
  head["origin"] = {{"lat", origin.lat_deg}, {"lon", origin.lon_deg}};
  head["sensor"] = {{"range_min_m", o.range_min_m}, {"range_max_m", o.range_max_m}, {"half_aperture_deg", o.half_aperture_deg}};
  head["motion"] = {{"heading_error_deg", o.heading_error_deg}, {"speed_mps", o.speed_mps}, {"speed_error", o.speed_error}};
  if (o.max_leg_length_m) head["motion"]["max_leg_length_m"] = *o.max_leg_length_m;
  json start;
  if (!o.start_lonlat.empty()) start["lonlat"] = json::array({o.start_lonlat[0], o.start_lonlat[1]});
  else start["point"] = json::array({o.start_m[0], o.start_m[1]});
  if (o.start_radius_m != 0) start["radius_m"] = o.start_radius_m;

  const std::string text = map_text(head, landmarks, landmark(target), start, obstacles);
  // The map reader is the judge: what it refuses is not written (every problem is listed,
  // named by the output file and the feature).
  const io::MapDiagnosis diagnosis = io::diagnose_map_text(text, o.out);
  if (!diagnosis.map) {
    std::string message = "the imported map would not be valid:";
    for (const std::string& p : diagnosis.problems) message += "\n" + p;
    throw Error(message);
  }
  const fs::path out_path(o.out);
  if (!out_path.has_filename()) throw Error("--out: " + o.out + " is a folder; give the map file name, e.g. maps/mine.json");
  io::OutputDir dir(out_path.has_parent_path() ? out_path.parent_path().string() : std::string("."));
  dir.write(out_path.filename().string(), text);
  dir.commit();
  const Map& map = *diagnosis.map;
  std::cout << "wrote " << o.out << ": " << map.landmarks.size() << " landmarks, target " << map.target.id << ", "
            << map.obstacles.size() << " obstacles; origin lat " << fixed(origin.lat_deg, 7) << ", lon "
            << fixed(origin.lon_deg, 7) << "; start at [" << fixed(map.start.shape[0].x, 1) << ", "
            << fixed(map.start.shape[0].y, 1) << "] m\n";
  return 0;
}

}  // namespace

void add_import(CLI::App& app, Runner& run) {
  auto o = std::make_shared<ImportOptions>();
  CLI::App* sub = app.add_subcommand(
      "import-csv", "Make a map file from a chart export: a CSV of points (lon,lat,id|name), optional GeoJSON areas");
  sub->add_option("csv", o->csv, "CSV of charted points: header row with lon, lat and id or name columns")->required();
  sub->add_option("--out", o->out, "map file to write (JSON)")->required();
  sub->add_option("--target", o->target, "id (or name) of the CSV row that is the target")->required();
  sub->add_option("--start-lonlat", o->start_lonlat, "start position: LON LAT (degrees, WGS-84)")->expected(2);
  sub->add_option("--start-m", o->start_m, "start position: X Y (local metres, East and North of the origin)")->expected(2);
  sub->add_option("--start-radius-m", o->start_radius_m, "start uncertainty radius, metres")->capture_default_str();
  sub->add_option("--origin-lat", o->origin_lat, "origin latitude, degrees (default: southernmost point)");
  sub->add_option("--origin-lon", o->origin_lon, "origin longitude, degrees (default: westernmost point)");
  sub->add_option("--areas", o->areas, "GeoJSON FeatureCollection of Polygon areas (WGS-84)");
  sub->add_option("--areas-as", o->areas_as, "what the areas become: obstacles or landmarks")->capture_default_str();
  sub->add_option("--name", o->name, "map name (default: the CSV file name)");
  sub->add_option("--range-min-m", o->range_min_m, "sonar blind range, metres")->capture_default_str();
  sub->add_option("--range-max-m", o->range_max_m, "sonar maximum range, metres")->capture_default_str();
  sub->add_option("--half-aperture-deg", o->half_aperture_deg, "HALF the sonar beam width, degrees")->capture_default_str();
  sub->add_option("--heading-error-deg", o->heading_error_deg, "compass error half width, degrees")->capture_default_str();
  sub->add_option("--speed-mps", o->speed_mps, "commanded speed, m/s")->capture_default_str();
  sub->add_option("--speed-error", o->speed_error, "relative speed error (0.1 = +/-10 %)")->capture_default_str();
  sub->add_option("--max-leg-length-m", o->max_leg_length_m, "longest leg, metres (default: unbounded)");
  sub->add_option("--position-error-m", o->position_error_m, "charted position error radius of every landmark, metres")
      ->capture_default_str();
  sub->callback([&run, o] { run = [o] { return run_import(*o); }; });
}

}  // namespace revisit::cli
