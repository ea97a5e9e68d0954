// revisit import-csv: turns a chart export (a CSV of charted point features, optionally a
// GeoJSON of areas) into a map file, so that a user can plan on their own chart.
#include <algorithm>
#include <cctype>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>

#include "commands.h"
#include "import_map.h"
#include "revisit/core/error.h"
#include "revisit/io/geo.h"

namespace revisit::cli {
namespace {

namespace fs = std::filesystem;
using json = nlohmann::ordered_json;

struct ImportOptions {
  std::string csv;
  std::optional<double> origin_lat, origin_lon;
  std::string areas;
  double position_error_m = 0;
  MapOptions map;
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

int run_import(const ImportOptions& o) {
  check_map_options(o.map);
  std::vector<Charted> points = read_csv(o.csv);
  const std::vector<Charted> areas = o.areas.empty() ? std::vector<Charted>{} : read_areas(o.areas);
  for (Charted& c : points) c.position_error_m = o.position_error_m;

  // Default origin: the south-west corner of the charted points, so local metres are positive.
  GeoOrigin origin;
  origin.lat_deg = o.origin_lat.value_or(HUGE_VAL);
  origin.lon_deg = o.origin_lon.value_or(HUGE_VAL);
  for (const Charted& c : points) {
    if (!o.origin_lat) origin.lat_deg = std::min(origin.lat_deg, c.shape[0].lat_deg);
    if (!o.origin_lon) origin.lon_deg = std::min(origin.lon_deg, c.shape[0].lon_deg);
  }
  const io::LocalFrame frame(origin);  // throws for a bad --origin-lat/--origin-lon
  write_imported_map(o.map, origin, std::move(points), areas, o.csv, "row", fs::path(o.csv).stem().string());
  return 0;
}

}  // namespace

void add_import(CLI::App& app, Runner& run) {
  auto o = std::make_shared<ImportOptions>();
  CLI::App* sub = app.add_subcommand(
      "import-csv", "Make a map file from a chart export: a CSV of points (lon,lat,id|name), optional GeoJSON areas");
  sub->add_option("csv", o->csv, "CSV of charted points: header row with lon, lat and id or name columns")->required();
  sub->add_option("--target", o->map.target, "id (or name) of the CSV row that is the target")->required();
  sub->add_option("--origin-lat", o->origin_lat, "origin latitude, degrees (default: southernmost point)");
  sub->add_option("--origin-lon", o->origin_lon, "origin longitude, degrees (default: westernmost point)");
  sub->add_option("--areas", o->areas, "GeoJSON FeatureCollection of Polygon areas (WGS-84)");
  sub->add_option("--name", o->map.name, "map name (default: the CSV file name)");
  sub->add_option("--position-error-m", o->position_error_m, "charted position error radius of every landmark, metres")
      ->capture_default_str();
  add_map_options(*sub, o->map);
  sub->callback([&run, o] { run = [o] { return run_import(*o); }; });
}

}  // namespace revisit::cli
