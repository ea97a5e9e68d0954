#include "world.h"

#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <stdexcept>

#include "MOOS/libMOOSGeodesy/MOOSGeodesy.h"

namespace revisit_moos {

double wrap360(double d) {
  d = std::fmod(d, 360.0);
  if (d < 0) d += 360;
  return d >= 360 ? 0 : d;
}

double angle_diff(double a, double b) { return std::remainder(a - b, 360.0); }

const Object* World::find(const std::string& id) const {
  for (const Object& o : objects)
    if (o.id == id) return &o;
  return nullptr;
}

World read_world(const std::string& map_path, double lat0, double lon0) {
  std::ifstream in(map_path);
  if (!in) throw std::runtime_error(map_path + ": cannot read the map");
  const nlohmann::json j = nlohmann::json::parse(in);
  World w;
  w.geo = j.contains("origin");
  CMOOSGeodesy geodesy;
  geodesy.Initialise(lat0, lon0);
  // The helm's x/y of a WGS-84 position, as MOOSGeodesy (USE_UTM) gives it.
  auto utm = [&](const nlohmann::json& lonlat) {
    double north = 0, east = 0;
    geodesy.LatLong2LocalUTM(lonlat.at(1).get<double>(), lonlat.at(0).get<double>(), north, east);
    return Point{east, north};
  };
  auto place = [&](const nlohmann::json& o, const std::string& what) {
    std::vector<Point> pts;
    if (o.contains("point") && !w.geo)
      pts.push_back({o["point"][0].get<double>(), o["point"][1].get<double>()});
    else if (o.contains("polygon") && !w.geo)
      for (const auto& p : o["polygon"]) pts.push_back({p[0].get<double>(), p[1].get<double>()});
    else if (o.contains("lonlat") && w.geo)
      pts.push_back(utm(o["lonlat"]));
    else if (o.contains("lonlat_polygon") && w.geo)
      for (const auto& p : o["lonlat_polygon"]) pts.push_back(utm(p));
    else
      throw std::runtime_error(map_path + ": " + what +
                               ": the test places local points only in maps without an origin and "
                               "lonlat only in maps with one");
    return pts;
  };
  for (const auto& l : j.at("landmarks")) w.objects.push_back({l.at("id"), "landmark", place(l, l.at("id"))});
  if (j.contains("target"))
    w.objects.push_back({j["target"].at("id"), "target", place(j["target"], "target")});
  if (j.contains("targets"))
    for (const auto& t : j["targets"]) w.objects.push_back({t.at("id"), "target", place(t, t.at("id"))});
  if (j.contains("obstacles"))
    for (const auto& o : j["obstacles"]) w.objects.push_back({o.at("id"), "obstacle", place(o, o.at("id"))});
  w.start = place(j.at("start"), "start").front();
  const auto& s = j.at("sensor");
  w.sonar = {s.at("range_min_m"), s.at("range_max_m"), s.at("half_aperture_deg")};
  const auto& m = j.at("motion");
  w.heading_error_deg = m.at("heading_error_deg");
  w.speed_mps = m.at("speed_mps");
  w.speed_error = m.at("speed_error");
  if (w.geo) {
    // True north on the grid: the image of a short step north from the origin.
    double n1 = 0, e1 = 0, n2 = 0, e2 = 0;
    geodesy.LatLong2LocalUTM(lat0, lon0, n1, e1);
    geodesy.LatLong2LocalUTM(lat0 + 0.01, lon0, n2, e2);
    w.north_grid_deg = std::atan2(e2 - e1, n2 - n1) * 180 / M_PI;
  }
  return w;
}

}  // namespace revisit_moos
