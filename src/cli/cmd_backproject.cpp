// revisit backproject: BACK, WBACK of the forbidden areas, BACKF and the departure set of
// one leg at one commanded heading (paper Figs. 4–7).
#include <cmath>
#include <iostream>

#include "commands.h"
#include "common.h"
#include "revisit/core/error.h"
#include "revisit/core/units.h"
#include "revisit/geometry/polygon_ops.h"
#include "revisit/io/files/output.h"
#include "revisit/io/map/map_reader.h"
#include "revisit/motion/leg.h"

namespace revisit::cli {
namespace {

struct BackprojectOptions {
  std::string map;
  std::string to;
  std::string from;
  double heading_deg = 0;
  int method = 1;
  double cell_deg = 2.5;
  std::optional<double> tol_m;  // nothing: motion::default_tol_m
  double relocation_error_m = 0;
  double margin_m = kDefaultMargin_m;
  std::string out = "out";
};

/// One leg at one commanded heading, and its outputs: the areas printed, the layers, the figure.
struct Backprojection {
  const Map& map;
  const motion::Scene& scene;
  const BackprojectOptions& o;
  std::optional<int> from;
  int to = 0;
  long k = 0;          ///< the commanded heading's cell
  mpq_class theta;     ///< the commanded heading, internal degrees
  double heading = 0;  ///< the commanded heading, compass degrees
  motion::LegLayers leg;

  void print_areas() const;
  io::layers::FeatureCollection features() const;
  std::string svg() const;
};

void Backprojection::print_areas() const {
  const motion::HeadingGrid& grid = scene.grid();
  std::cout << "leg " << (from ? scene.landmark(*from).id : std::string("start")) << " -> "
            << scene.landmark(to).id << " at commanded heading " << fixed(heading, 2) << " deg (+/- "
            << map.motion.heading_error_deg << " deg, " << grid.course_cells(k).size() << " course cells of "
            << o.cell_deg << " deg), " << leg.forbidden_landmarks.size() << " forbidden landmarks\n"
            << "  BACK  (every course reaches the goal): " << fixed(geometry::area_approx(leg.back))
            << " m2\n"
            << "  WBACK (of the forbidden areas in front): " << fixed(geometry::area_approx(leg.wback))
            << " m2\n"
            << "  BACKF (every course detects the goal first): " << fixed(geometry::area_approx(leg.backf))
            << " m2\n";
  if (from)
    std::cout << "  departure (method " << o.method << "): " << fixed(geometry::area_approx(leg.departure))
              << " m2" << (leg.departure->is_empty() ? "  -- no link at this heading" : "") << "\n";
  else
    std::cout << "  start " << (leg.start_inside ? "lies" : "does NOT lie") << " in BACKF\n";
}

io::layers::FeatureCollection Backprojection::features() const {
  io::layers::FeatureCollection layers;
  layers.set_name("backproject " + scene.landmark(to).id);
  if (map.origin) layers.set_origin(*map.origin);
  for (int i = 0; i < scene.landmark_count(); ++i) {
    const bool forbidden = std::find(leg.forbidden_landmarks.begin(), leg.forbidden_landmarks.end(), i) !=
                           leg.forbidden_landmarks.end();
    add_landmark_feature(layers, scene.landmark(i),
                         i == to                ? "goal"
                         : (from && i == *from) ? "departure"
                         : forbidden            ? "forbidden"
                                                : "other");
  }
  const std::string to_id = scene.landmark(to).id, from_id = from ? scene.landmark(*from).id : "start";
  auto props = [&](const char* layer, const char* side) {
    return io::layers::Properties{{"layer", layer}, {"side", side},           {"from", from_id},
                                  {"to", to_id},    {"heading_deg", heading}, {"cell_deg", o.cell_deg}};
  };
  layers.add_polygon_set(written(leg.back), props("back", "inner"));
  layers.add_polygon_set(written(leg.wback), props("wback", "outer"));
  layers.add_polygon_set(written(leg.backf), props("backf", "inner"));
  if (from) {
    io::layers::Properties p = props("departure", "inner");
    p.push_back({"method", o.method});
    layers.add_polygon_set(written(leg.departure), p);
  }
  return layers;
}

// The figure: forbidden areas and what they remove (red), BACK and BACKF (greys), the
// departure set (green), sampled uncertain trajectories (yellow) up to the goal's slice.
std::string Backprojection::svg() const {
  const motion::HeadingGrid& grid = scene.grid();
  const std::string to_id = scene.landmark(to).id, from_id = from ? scene.landmark(*from).id : "start";
  std::vector<Box> boxes{*geometry::bounding_box(scene.sets().projection(to).outer)};
  if (from)
    boxes.push_back(*geometry::bounding_box(scene.sets().projection(*from).outer));
  else
    boxes.push_back(
        Box::corners(map.start.shape[0].x, map.start.shape[0].y, map.start.shape[0].x, map.start.shape[0].y));
  io::layers::SvgFigure fig(figure_box(boxes, 5));
  fig.set_title("Leg " + from_id + " -> " + to_id + " at heading " + fixed(heading, 2) + " deg (method " +
                std::to_string(o.method) + ")");
  const io::layers::Style wback = paint("#f4b6b0", "none", 0, 0.6);
  const io::layers::Style forbidden = paint("#e8743b", "#b3541e", 0.6, 0.7);
  const io::layers::Style back = paint("#e6e6e6", "#999999", 0.6, 1);
  const io::layers::Style backf = paint("#a9a9a9", "#555555", 0.8, 1);
  const io::layers::Style departure = paint("#2ca02c", "#1a661a", 1, 0.7);
  const io::layers::Style goal = paint("#d62728", "#8c1a1b", 0.6, 0.45);
  const io::layers::Style course = paint("none", "#e6b800", 1, 1);
  fig.add_polygon_set(geometry::to_plain(leg.back), back);
  fig.add_polygon_set(geometry::to_plain(leg.wback), wback);
  fig.add_polygon_set(geometry::to_plain(leg.backf), backf);
  fig.add_polygon_set(geometry::to_plain(leg.forbidden), forbidden);
  fig.add_polygon_set(geometry::to_plain(scene.sets().slice(to, k).inner), goal);
  if (from) fig.add_polygon_set(geometry::to_plain(leg.departure), departure);
  const PolygonSet& starts = from ? leg.departure : leg.backf;
  const double alpha = map.motion.heading_error_deg * M_PI / 180;
  for (const Vec2& p : interior_points(starts, 3)) {
    fig.add_marker(p, io::layers::Marker::Triangle, 8, "#1f5fbf");
    for (int s = -2; s <= 2; ++s) {
      const double phi = theta.get_d() * M_PI / 180 + alpha * s / 2;
      // The goal's slice for the cell this course lies in.
      const long cell = static_cast<long>(std::floor(phi * 180 / M_PI / grid.cell_deg().get_d()));
      const double t = ray_hit(geometry::to_plain(scene.sets().slice(to, cell).inner), p, phi);
      if (t < 0) continue;
      fig.add_polyline({p, {p.x + t * std::cos(phi), p.y + t * std::sin(phi)}}, course);
    }
  }
  for (int i = 0; i < scene.landmark_count(); ++i)
    draw_landmark(fig, scene.landmark(i),
                  i == to                ? "#d62728"
                  : (from && i == *from) ? "#2ca02c"
                                         : "#333333",
                  true);
  fig.add_legend_entry(back, "BACK: every course reaches the goal's slice");
  fig.add_legend_entry(forbidden, "forbidden areas (other landmarks' outer slices, obstacles)");
  fig.add_legend_entry(wback, "WBACK of the forbidden areas in front of the goal");
  fig.add_legend_entry(backf, "BACKF: every course detects the goal first");
  if (from) fig.add_legend_entry(departure, "departure set (method " + std::to_string(o.method) + ")");
  fig.add_legend_entry(goal, "goal's inner registration slice");
  fig.add_legend_entry(course, "sampled courses (heading error within +/- alpha)");
  fig.add_scale_bar();
  return fig.to_string();
}

int run_backproject(const BackprojectOptions& o) {
  const Map map = io::map::read_map(o.map);
  if (o.method != 1 && o.method != 2)
    throw Error("--method: must be 1 (leave while seeing) or 2 (turn on the spot)");
  motion::check_relocation_error_m(o.relocation_error_m);
  const motion::Scene scene(problem_of(map, {o.cell_deg, o.tol_m, o.margin_m}, "--cell-deg"));
  const motion::HeadingGrid& grid = scene.grid();
  const int to = scene.index_of(o.to);
  std::optional<int> from;
  if (!o.from.empty()) from = scene.index_of(o.from);
  if (from && *from == to) throw Error("--from and --to name the same landmark '" + o.to + "'");

  const long k = grid.nearest_cell(internal_angle_deg(o.heading_deg));
  const mpq_class theta = grid.commanded_deg(k);
  const double heading = heading_deg_from_internal(theta);
  if (heading != o.heading_deg)
    std::cerr << "revisit: heading " << o.heading_deg << " deg is not on the heading grid; using the nearest"
              << " commanded heading, " << heading << " deg (cell " << grid.reduce(k) << ")\n";
  io::files::OutputDir out(o.out, {"backproject.local.geojson", "backproject.geojson", "backproject.svg"});

  motion::LegQuery q;
  q.from = from;
  q.to = to;
  q.cell = k;
  q.method =
      o.method == 2 ? motion::DepartureMethod::TurnOnTheSpot : motion::DepartureMethod::SeeWhileLeaving;
  q.relocation_error_m = o.relocation_error_m;
  const Backprojection b{map, scene, o, from, to, k, theta, heading, motion::leg_layers(scene, q)};
  b.print_areas();
  io::layers::write_layers(out, "backproject", b.features(), map.origin);
  out.write("backproject.svg", b.svg());
  out.commit();
  std::cout << "wrote " << out.final_path("backproject.local.geojson").string() << ", "
            << out.final_path("backproject.svg").string() << "\n";
  return 0;
}

}  // namespace

void add_backproject(CLI::App& app, Runner& run) {
  auto o = std::make_shared<BackprojectOptions>();
  CLI::App* sub = app.add_subcommand(
      "backproject", "BACK, WBACK, BACKF and the departure set of one leg at one commanded heading");
  sub->add_option("map", o->map, "map file (JSON)")->required();
  sub->add_option("--to", o->to, "goal landmark id")->required();
  sub->add_option("--heading-deg", o->heading_deg, "commanded heading, degrees clockwise from North")
      ->required();
  sub->add_option("--from", o->from, "departure landmark id (default: the start)");
  sub->add_option("--method", o->method, "departure method: 1 leave while seeing, 2 turn on the spot")
      ->capture_default_str();
  sub->add_option("--cell-deg", o->cell_deg, "heading cell width, degrees (divides 360)")
      ->capture_default_str();
  sub->add_option("--tol-m", o->tol_m, kTolHelp);
  add_margin_option(sub, o->margin_m);
  sub->add_option("--relocation-error-m", o->relocation_error_m, "relocation error radius, metres")
      ->capture_default_str();
  sub->add_option("--out", o->out, "output folder")->capture_default_str();
  sub->callback([&run, o] { run = [o] { return run_backproject(*o); }; });
}

}  // namespace revisit::cli
