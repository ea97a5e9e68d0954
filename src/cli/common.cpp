#include "common.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "revisit/core/error.h"
#include "revisit/core/plain_geometry.h"
#include "revisit/core/time_limit.h"
#include "revisit/geometry/polygon_ops.h"
#include "revisit/sensor/visibility.h"

namespace revisit::cli {

std::string flag_of(const std::string& parameter) {
  // Library parameter (field or argument name) → the flag that sets it, in every command.
  static const std::pair<const char*, const char*> kFlags[] = {
      {"cell_deg", "--cell-deg"},
      {"depth_m", "--depth-m"},
      {"from", "--from"},
      {"heading_deg", "--heading-deg"},
      {"in_order", "--in-order"},
      {"k", "--k"},
      {"kind", "--set"},
      {"landmark", "--landmark"},
      {"margin_m", "--margin-m"},
      {"samples", "--samples"},
      {"speed_mps", "--speed-mps"},
      {"target", "--target"},
      {"to", "--to"},
      {"tol_m", "--tol-m"},
      {"turn_s", "--turn-s"},
  };
  for (const auto& [name, flag] : kFlags)
    if (parameter == name) return flag;
  return parameter;
}

std::string user_message(const Error& e) {
  return e.parameter().empty() ? std::string(e.what()) : flag_of(e.parameter()) + ": " + e.detail();
}

PlainPolygonSet written(const PolygonSet& set, const std::string& side) {
  return side == "outer" ? geometry::to_plain_around(set) : geometry::to_plain_inside(set);
}

void add_margin_option(CLI::App* sub, double& margin_m) {
  sub->add_option(
         "--margin-m", margin_m,
         "how far inside its exact set every guarantee is read, metres (0 < m <= 0.5): the sonar's "
         "apex, forbidden shadows and obstacles are kept this far away, departure sets are eroded by it")
      ->capture_default_str();
}

mpq_class exact_deg(double deg) {
  if (!std::isfinite(deg)) throw Error("an angle is not a finite number of degrees");
  return mpq_class(deg);
}

mpq_class cell_width(double cell_deg, const std::string& flag) {
  if (!std::isfinite(cell_deg) || cell_deg <= 0 || cell_deg > 45)
    throw Error(flag + ": must be a number of degrees in [0.1, 45] (got " + fixed(cell_deg) +
                "); use e.g. 1, 2.5 or 5");
  if (cell_deg < 0.1)
    throw Error(
        flag + ": must be a number of degrees in [0.1, 45] (got " + shortest(cell_deg) +
        "); finer cells only multiply the work (360 / cell slices per landmark) without a better plan "
        "than the compass error allows; use e.g. 1, 2.5 or 5");
  const mpq_class w(cell_deg);
  if (mpq_class(mpq_class(360) / w).get_den() != 1)
    throw Error(flag + ": " + fixed(cell_deg) + " does not divide 360; use e.g. 1, 1.25, 2.5 or 5");
  return w;
}

std::string shortest(double v) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.10g", v);
  return buf;
}

void add_time_limit_option(CLI::App* sub, double& seconds) {
  sub->add_option(
         "--time-limit-s", seconds,
         "stop after this many seconds with exit code 4 (no certificate either way), saying how far the "
         "work got; 0: no limit")
      ->capture_default_str();
}

void start_time_limit(double seconds) {
  if (!(seconds >= 0 && std::isfinite(seconds)))
    throw Error("--time-limit-s: must be a finite number of seconds >= 0 (got " + shortest(seconds) +
                "); give 0 for no limit");
  set_time_limit(seconds);
}

void check_tol_m(double tol_m) {
  if (!(tol_m >= kMinTolM && tol_m < 1))
    throw Error("--tol-m: must be in [0.0001, 1) metres (got " + shortest(tol_m) +
                "); below 0.1 mm the certified arcs need ever more segments (1 / sqrt(tol)) for no "
                "better plan; the default 0.01 is fine for sonars");
}

void check_relocation_error_m(double v) {
  if (!(v >= 0 && v <= kMaxRelocationErrorM))
    throw Error("--relocation-error-m: must be in [0, 1000] metres (got " + shortest(v) +
                "); it is the radius of the position error after a relocation, less than a sonar's range");
  if (v > 0 && v < 1e-6)
    throw Error("--relocation-error-m: " + shortest(v) +
                " is more than 0 but below 1e-6 m; give 0, or at least 1e-6 m (arcs of a smaller radius "
                "cannot be certified)");
}

io::Style paint(const std::string& fill, const std::string& stroke, double width_px, double fill_opacity) {
  io::Style s;
  s.fill = fill;
  s.stroke = stroke;
  s.stroke_width_px = width_px;
  s.fill_opacity = fill_opacity;
  return s;
}

std::string fixed(double v, int decimals) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*f", decimals, v);
  return buf;
}

void add_landmark_feature(io::FeatureCollection& layers, const Landmark& l, const std::string& role) {
  io::Properties p{{"layer", "landmark"}, {"landmark_id", l.id}, {"label", role}};
  if (l.position_error_m > 0) p.push_back({"position_error_m", l.position_error_m});
  if (l.is_point())
    layers.add_point(l.shape.front(), p);
  else
    layers.add_polygon_set({PlainPolygon{l.shape, {}}}, p);
}

void draw_landmark(io::SvgFigure& fig, const Landmark& l, const std::string& colour, bool label) {
  if (l.is_point()) {
    fig.add_marker(l.shape.front(), io::Marker::Dot, 7, colour);
  } else {
    io::Style s;
    s.fill = colour;
    s.fill_opacity = 0.35;
    s.stroke = colour;
    s.stroke_width_px = 1.5;
    fig.add_polygon(l.shape, s);
  }
  if (label) fig.add_text(l.shape.front(), l.id);
}

std::array<double, 4> figure_box(const std::vector<std::array<double, 4>>& boxes, double margin) {
  std::array<double, 4> b{HUGE_VAL, HUGE_VAL, -HUGE_VAL, -HUGE_VAL};
  for (const auto& x : boxes) {
    b[0] = std::min(b[0], x[0]);
    b[1] = std::min(b[1], x[1]);
    b[2] = std::max(b[2], x[2]);
    b[3] = std::max(b[3], x[3]);
  }
  if (!(b[0] <= b[2])) b = {-1, -1, 1, 1};
  return {b[0] - margin, b[1] - margin, b[2] + margin, b[3] + margin};
}

std::vector<Vec2> interior_points(const PolygonSet& set, int n) {
  std::vector<Vec2> points;
  const auto box = geometry::bounding_box(set);
  if (!box) return points;
  // A coarse grid, visited in a fixed scattered order, keeps the points apart.
  constexpr int kGrid = 23;
  for (int k = 0; k < kGrid * kGrid && static_cast<int>(points.size()) < n; ++k) {
    const int cell = (k * 97) % (kGrid * kGrid);
    const double x = (*box)[0] + ((*box)[2] - (*box)[0]) * (cell % kGrid + 0.5) / kGrid;
    const double y = (*box)[1] + ((*box)[3] - (*box)[1]) * (cell / kGrid + 0.5) / kGrid;
    if (geometry::locate(set, geometry::exact_point({x, y})) == Certainty::Inside) points.push_back({x, y});
  }
  return points;
}

PlainPolygonSet sector_at(const Sensor& s, const Vec2& pose, const mpq_class& heading_deg) {
  return geometry::to_plain(sensor::visibility_area(s, geometry::exact_point(pose), heading_deg, 0.05).outer);
}

double ray_hit(const PlainPolygonSet& set, const Vec2& p, double phi) {
  for (const PlainPolygon& poly : set)
    if (in_polygon(poly, p)) return 0;
  const double ux = std::cos(phi), uy = std::sin(phi);
  double best = std::numeric_limits<double>::infinity();
  auto scan = [&](const std::vector<Vec2>& ring) {
    for (std::size_t i = 0; i < ring.size(); ++i) {
      const Vec2 a = ring[i], b = ring[(i + 1) % ring.size()];
      const double ex = b.x - a.x, ey = b.y - a.y, den = ux * ey - uy * ex;
      if (den == 0) continue;
      const double wx = a.x - p.x, wy = a.y - p.y;
      const double t = (wx * ey - wy * ex) / den, s = (wx * uy - wy * ux) / den;
      if (t >= 0 && s >= 0 && s <= 1) best = std::min(best, t);
    }
  };
  for (const PlainPolygon& poly : set) {
    scan(poly.outer);
    for (const auto& h : poly.holes) scan(h);
  }
  return std::isfinite(best) ? best : -1;
}

}  // namespace revisit::cli
