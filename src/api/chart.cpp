// The charts of the front door: revisit::import_chart (an S-57 ENC cell, read by GDAL through
// io/import/chart.h, made into a map: `revisit import-chart` is written on it) and the one maker of
// an imported map (revisit/api/import.h, import-csv's too), and the geodesy and viewer pages
// the front door gives.
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>
#include <optional>
#include <set>

#include "revisit/api/import.h"
#include "revisit/core/error.h"
#include "revisit/io/files/user_file.h"
#include "revisit/io/geodesy/geo.h"
#include "revisit/io/import/chart.h"
#include "revisit/io/map/map_reader.h"
#include "revisit/revisit.h"
#include "revisit/viz/html_page.h"

namespace revisit {
namespace {

namespace fs = std::filesystem;

const std::vector<std::string> kPointClasses = {"WRECKS", "OBSTRN", "UWTROC"};
const std::string kAreaClass = "OBSTRN";

/// A zone of confidence's position error (S-57 CATZOC; IHO S-57 Appendix A, M_QUAL): A1 ±5 m,
/// A2 ±20 m, B ±50 m, C ±500 m. D (worse than C), U (unassessed) and an unset CATZOC have none.
std::optional<double> catzoc_error_m(int catzoc) {
  switch (catzoc) {
    case 1:
      return 5.0;
    case 2:
      return 20.0;
    case 3:
      return 50.0;
    case 4:
      return 500.0;
    default:
      return std::nullopt;
  }
}

std::string catzoc_name(int catzoc) {
  static const char* names[] = {"not set", "A1", "A2", "B", "C", "D", "U"};
  return catzoc >= 0 && catzoc <= 6 ? names[catzoc] : "unknown code " + std::to_string(catzoc);
}

std::string number(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.9g", v);
  return buf;
}

struct Window {
  double lon0 = -180, lat0 = -90, lon1 = 180, lat1 = 90;
  bool contains(const io::geodesy::LonLat& p) const {
    return p.lon_deg >= lon0 && p.lon_deg <= lon1 && p.lat_deg >= lat0 && p.lat_deg <= lat1;
  }
  std::string text() const {
    return number(lon0) + " " + number(lat0) + " " + number(lon1) + " " + number(lat1);
  }
};

Window parse_window(const std::vector<double>& w) {
  if (w.size() != 4)
    throw Error("--window: give 4 numbers LON0 LAT0 LON1 LAT1 (degrees), not " + std::to_string(w.size()));
  Window r{w[0], w[1], w[2], w[3]};
  for (double v : w)
    if (!std::isfinite(v))
      throw Error("--window " + r.text() + ": not finite; give LON0 LAT0 LON1 LAT1 in degrees");
  if (r.lon0 < -180 || r.lon1 > 180 || r.lat0 < -90 || r.lat1 > 90)
    throw Error("--window " + r.text() +
                ": outside [-180, 180] x [-90, 90]; give LON0 LAT0 LON1 LAT1 (longitudes first, degrees)");
  if (!(r.lon0 < r.lon1) || !(r.lat0 < r.lat1))
    throw Error(
        "--window " + r.text() +
        ": the south-west corner must come first; give LON0 LAT0 LON1 LAT1 with LON0 < LON1 and LAT0 < LAT1");
  // The origin is the window's south-west corner: a window wider than a local frame covers
  // would make every feature "too far from the origin", one line each.
  const double lat = std::min(std::fabs(r.lat0), std::fabs(r.lat1));
  const double across = (r.lat0 < 0 && r.lat1 > 0) ? 1 : std::cos(lat * M_PI / 180);
  const double km = std::hypot((r.lon1 - r.lon0) * 111.32 * across, (r.lat1 - r.lat0) * 110.57);
  if (!(km * 1000 <= io::geodesy::kMaxGeoDistanceM))
    throw Error("--window " + r.text() + ": spans about " + number(std::round(km)) + " km, more than the " +
                number(io::geodesy::kMaxGeoDistanceM / 1000) +
                " km a map's local frame covers from its origin (the window's south-west corner); give a "
                "window of a few km around the features to plan on");
  return r;
}

/// What happened to the features of one class, for the report.
struct ClassCount {
  int points = 0, areas = 0, outside = 0, lines = 0, other_areas = 0, empty = 0;
};

/// The position error of one point from its zones: the largest over every zone that contains
/// or touches it (a point on a boundary gets the worse zone). Empty with `why` set if a zone
/// has no error (D, U, not set) or there is none.
std::optional<double> point_error(const io::import::ChartFeature& f, std::string& why) {
  if (f.zones.empty()) {
    why = "lies in no zone of confidence (M_QUAL), so its position error is unknown";
    return std::nullopt;
  }
  double worst = 0;
  for (const io::import::ZoneOfConfidence& z : f.zones) {
    const std::optional<double> e = catzoc_error_m(z.catzoc);
    if (!e) {
      why = "lies in the zone of confidence M_QUAL_" + z.lnam + " with CATZOC " + std::to_string(z.catzoc) +
            " (" + catzoc_name(z.catzoc) + "), which gives no position error";
      return std::nullopt;
    }
    worst = std::max(worst, *e);
  }
  return worst;
}

}  // namespace

namespace api {

void check_map_settings(const MapSettings& o) {
  if (o.areas_as != "obstacles" && o.areas_as != "landmarks")
    throw Error("--areas-as: must be obstacles or landmarks (got " + o.areas_as + ")");
  if (o.start_lonlat.empty() == o.start_m.empty())
    throw Error(
        "--start-lonlat / --start-m: give exactly one: the start as LON LAT (degrees) or X Y (local metres)");
  for (const auto* v : {&o.start_lonlat, &o.start_m})
    if (!v->empty() && v->size() != 2)
      throw Error(std::string(v == &o.start_m ? "--start-m" : "--start-lonlat") + ": give 2 numbers, not " +
                  std::to_string(v->size()));
  // The map reader refuses such a name too, but as the field `name` of a map not yet written,
  // and only after the input is read: the flag is named here, before any work.
  if (o.name.find('/') != std::string::npos || o.name == "." || o.name == "..")
    throw Error("--name " + io::files::printable(o.name) +
                ": is not a file name (it holds '/', or is . or ..); give a name without '/', e.g. --name " +
                "mine: the name names the mission files (export writes <name>.bhv)");
}

ChartResult imported_map(const MapSettings& o, const GeoOrigin& origin,
                         std::vector<io::import::Charted> points,
                         const std::vector<io::import::Charted>& areas, const std::string& source,
                         const std::string& what, const std::string& default_name,
                         const std::string& map_file) {
  const auto target_it = std::find_if(points.begin(), points.end(),
                                      [&](const io::import::Charted& c) { return c.id == o.target; });
  if (target_it == points.end())
    throw Error(source + ": --target " + o.target + ": no " + what +
                " has this id; give the id (or name) of a charted feature, e.g. " +
                (points.empty() ? std::string("WRECKS_02261104C63D1CCC") : points.front().id));
  ChartResult result;
  for (const io::import::Charted& c : points) result.points.push_back(c.id);
  std::sort(result.points.begin(), result.points.end());
  const io::import::Charted target = *target_it;
  points.erase(target_it);

  io::import::ImportedMap m;
  m.name = o.name.empty() ? default_name : o.name;
  m.origin = origin;
  if (!o.start_lonlat.empty())
    m.start_lonlat = io::geodesy::LonLat{o.start_lonlat[0], o.start_lonlat[1]};
  else
    m.start_m = Vec2{o.start_m[0], o.start_m[1]};
  m.start_radius_m = o.start_radius_m;
  m.sensor = {o.range_min_m, o.range_max_m, o.half_aperture_deg};
  m.motion = {o.heading_error_deg, o.speed_mps, o.speed_error, o.max_leg_length_m, o.current_mps};
  m.areas_as_landmarks = o.areas_as == "landmarks";
  result.json = io::import::imported_map_text(m, target, points, areas);
  // The map reader is the judge: what it refuses is not written (every problem is listed,
  // named by the output file and the feature).
  io::map::MapDiagnosis diagnosis = io::map::diagnose_map_text(result.json, map_file);
  if (!diagnosis.map) {
    std::string message = "the imported map would not be valid:";
    for (const std::string& p : diagnosis.problems) message += "\n" + p;
    throw Error(message);
  }
  result.map = std::move(*diagnosis.map);
  result.origin = origin;
  return result;
}

}  // namespace api

void check_chart_request(const ChartRequest& o) {
  api::check_map_settings(o.map);
  if (o.position_error_m && !(std::isfinite(*o.position_error_m) && *o.position_error_m >= 0))
    throw Error("--position-error-m " + number(*o.position_error_m) +
                ": must be a finite number >= 0 (metres)");
  if (!o.window.empty()) parse_window(o.window);
}

ChartResult import_chart(const ChartRequest& o) {
  check_chart_request(o);
  const bool windowed = !o.window.empty();
  const Window window = windowed ? parse_window(o.window) : Window{};
  const io::import::Chart chart = io::import::read_s57_chart(o.cell, kPointClasses);

  std::map<std::string, ClassCount> counts;
  std::vector<io::import::Charted> points, areas;
  std::vector<std::string> refused;
  std::map<double, int> errors_used;
  std::set<std::string> ids;
  const auto unique_id = [&ids](const std::string& id) {
    std::string u = id;
    for (int k = 2; !ids.insert(u).second; ++k) u = id + "_" + std::to_string(k);
    return u;
  };
  int holes_filled = 0;
  for (const io::import::ChartFeature& f : chart.features) {
    ClassCount& count = counts[f.object_class];
    if (f.geometry == io::import::ChartGeometry::Line) {
      ++count.lines;
      continue;
    }
    if (f.geometry == io::import::ChartGeometry::None) {
      ++count.empty;
      continue;
    }
    if (f.geometry == io::import::ChartGeometry::Area && f.object_class != kAreaClass) {
      ++count.other_areas;
      continue;
    }
    if (f.geometry == io::import::ChartGeometry::Point) {
      if (!window.contains(f.rings[0][0])) {
        ++count.outside;
        continue;
      }
      ++count.points;
      io::import::Charted c;
      c.id = unique_id(f.id());
      c.shape = f.rings[0];
      c.where = o.cell + ": " + c.id;
      std::string why;
      const std::optional<double> e = o.position_error_m ? o.position_error_m : point_error(f, why);
      if (!e) {
        refused.push_back(
            o.cell + ": " + c.id + ": " + why +
            "; give --position-error-m E (metres) to set every landmark's error, or a --window without it");
        continue;
      }
      c.position_error_m = *e;
      ++errors_used[*e];
      points.push_back(std::move(c));
      continue;
    }
    // An area: kept whole when it reaches into the window (an obstacle cut at the window edge
    // would let a leg cross it), found by intersection: an area may cross the window with no
    // vertex in it.
    const bool inside =
        std::any_of(f.rings.begin(), f.rings.end(), [&](const std::vector<io::geodesy::LonLat>& ring) {
          return io::import::ring_meets_box(ring, {window.lon0, window.lat0}, {window.lon1, window.lat1});
        });
    if (!inside) {
      ++count.outside;
      continue;
    }
    if (f.holes > 0) {
      if (o.map.areas_as == "landmarks")
        throw Error(o.cell + ": " + f.id() + ": the area has " + std::to_string(f.holes) +
                    " hole(s), which a landmark polygon cannot have; use --areas-as obstacles (holes are "
                    "then filled, "
                    "which only forbids more) or a --window without it");
      holes_filled += f.holes;
    }
    ++count.areas;
    for (std::size_t k = 0; k < f.rings.size(); ++k) {
      io::import::Charted c;
      c.id = unique_id(f.rings.size() == 1 ? f.id() : f.id() + "_part" + std::to_string(k + 1));
      c.shape = f.rings[k];
      c.where = o.cell + ": " + c.id;
      areas.push_back(std::move(c));
    }
  }

  // The report, whatever comes next: what was read, kept and left out.
  std::vector<std::string> report;
  const auto say = [&](const std::string& line) {
    report.push_back(line);
    if (o.report) o.report(line);
  };
  for (const std::string& cls : kPointClasses) {
    const ClassCount& c = counts[cls];
    std::string line = cls + ": " + std::to_string(c.points) + " points" +
                       (cls == kAreaClass ? ", " + std::to_string(c.areas) + " areas" : "") + " kept; " +
                       std::to_string(c.outside) + " outside the window left out; " +
                       std::to_string(c.lines) + " lines skipped";
    if (c.other_areas)
      line += "; " + std::to_string(c.other_areas) + " areas skipped (only " + kAreaClass +
              " areas are imported)";
    if (c.empty) line += "; " + std::to_string(c.empty) + " without geometry skipped";
    say(line);
  }
  if (!refused.empty()) {
    std::string message =
        o.cell + ": " + std::to_string(refused.size()) +
        " point(s) of the window have no known position error; set one with --position-error-m E:";
    for (const std::string& r : refused) message += "\n" + r;
    throw Error(message);
  }
  if (points.empty())
    throw Error(o.cell + ": --window " + (windowed ? window.text() : std::string("(whole cell)")) +
                ": no WRECKS, OBSTRN or UWTROC point " + "in the window (" +
                std::to_string(chart.features.size()) + " features of these classes in the cell); " +
                "widen the window, or check that it is LON0 LAT0 LON1 LAT1 in degrees inside the cell");
  if (o.position_error_m) {
    say("position errors: " + number(*o.position_error_m) + " m for every point (--position-error-m)");
  } else {
    std::string line = "position errors from the zones of confidence (" + std::to_string(chart.zone_count) +
                       " M_QUAL zones in the cell):";
    for (const auto& [e, n] : errors_used) {
      int catzoc = 1;
      while (catzoc_error_m(catzoc) != e) ++catzoc;
      line += " " + number(e) + " m (" + catzoc_name(catzoc) + ") " + std::to_string(n) + " points;";
    }
    say(line);
  }
  if (holes_filled > 0)
    say(std::to_string(holes_filled) + " hole(s) of obstruction areas filled (obstacles only forbid more)");

  // In id order (as the chart exports in maps/data/keywest list them), whatever the cell's order.
  const auto by_id = [](const io::import::Charted& a, const io::import::Charted& b) { return a.id < b.id; };
  std::sort(points.begin(), points.end(), by_id);
  std::sort(areas.begin(), areas.end(), by_id);

  // The origin: the window's south-west corner (maps/keywest.json's), or, for the whole cell,
  // that of the features kept.
  GeoOrigin origin{window.lat0, window.lon0};
  if (!windowed) {
    origin = {HUGE_VAL, HUGE_VAL};
    for (const std::vector<io::import::Charted>* list : {&points, &areas})
      for (const io::import::Charted& c : *list)
        for (const io::geodesy::LonLat& p : c.shape) {
          origin.lat_deg = std::min(origin.lat_deg, p.lat_deg);
          origin.lon_deg = std::min(origin.lon_deg, p.lon_deg);
        }
  }
  MapSettings settings = o.map;
  if (settings.target.empty()) settings.target = points.front().id;
  ChartResult result = api::imported_map(settings, origin, std::move(points), areas, o.cell,
                                         "WRECKS, OBSTRN or UWTROC point of the window",
                                         fs::path(o.cell).stem().string(), o.map_file);
  result.report = std::move(report);
  return result;
}

namespace {

/// The map's local frame; throws Error for a map without an origin.
io::geodesy::LocalFrame frame_of(const Map& map) {
  if (!map.origin)
    throw Error(map.source +
                ": the map has no \"origin\", so its local metres have no WGS-84 position; give the "
                "map an \"origin\": {\"lat\": …, \"lon\": …}");
  return io::geodesy::LocalFrame(*map.origin);
}

}  // namespace

Vec2 to_local(const Map& map, double longitude, double latitude) {
  return frame_of(map).to_local({longitude, latitude});
}

std::vector<std::pair<double, double>> to_wgs84(const Map& map, const std::vector<Vec2>& local) {
  const io::geodesy::LocalFrame frame = frame_of(map);
  std::vector<std::pair<double, double>> out;
  out.reserve(local.size());
  for (const Vec2& v : local) {
    const io::geodesy::LonLat p = frame.to_wgs84(v);
    out.emplace_back(p.lon_deg, p.lat_deg);
  }
  return out;
}

bool viewer_available() { return viz::viewer_available(); }

std::string html_page(const std::string& title,
                      const std::vector<std::pair<std::string, std::string>>& layers) {
  std::vector<viz::LayerFile> files;
  for (const auto& [name, text] : layers) files.push_back({name, text});
  return viz::html_page(title, files);
}

}  // namespace revisit
