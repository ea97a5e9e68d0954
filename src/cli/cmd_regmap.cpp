// revisit regmap: the registration map of one landmark over a heading cell (paper Fig. 3).
#include <iostream>

#include "commands.h"
#include "common.h"
#include "revisit/core/error.h"
#include "revisit/core/units.h"
#include "revisit/geometry/polygon_ops.h"
#include "revisit/io/files/output.h"
#include "revisit/io/map/map_reader.h"
#include "revisit/registration/registration.h"

namespace revisit::cli {
namespace {

struct RegmapOptions {
  std::string map;
  std::string landmark;
  double heading_deg = 0;
  double cell_deg = 2.5;
  std::optional<double> tol_m;  // nothing: motion::default_tol_m
  double margin_m = kDefaultMargin_m;
  std::string out = "out";
};

int run_regmap(const RegmapOptions& o) {
  const Map map = io::map::read_map(o.map);
  const Landmark& landmark = map.landmark(o.landmark);
  const double tol_m = o.tol_m.value_or(motion::default_tol_m(map.sensor));
  motion::check_tol_m(tol_m);
  if (!(o.margin_m > 0 && o.margin_m <= 0.5))
    throw Error("--margin-m: must be in (0, 0.5] metres (got " + fixed(o.margin_m) + ")");
  const mpq_class theta = internal_angle_deg(o.heading_deg);
  const mpq_class w = cell_width(o.cell_deg, "--cell-deg");
  const registration::HeadingCell cell{theta - w / 2, theta + w / 2};
  io::files::OutputDir out(o.out, {"regmap.local.geojson", "regmap.geojson", "regmap.svg"});

  const auto slice = registration::registration_slice(map.sensor, landmark, cell, tol_m, o.margin_m);
  const auto a2d = registration::projection_2d(map.sensor, landmark, tol_m, o.margin_m);
  const double in = geometry::area_approx(slice.inner), outer = geometry::area_approx(slice.outer);

  std::cout << "registration map of " << landmark.id << " ("
            << (landmark.is_point() ? "point" : std::to_string(landmark.shape.size()) + "-vertex polygon")
            << "), heading " << fixed(o.heading_deg, 2) << " deg +/- " << fixed(o.cell_deg / 2, 3)
            << " deg, tol " << tol_m << " m\n"
            << "  P_in  (sees it at every heading of the cell): " << fixed(in) << " m2\n"
            << "  P_out (may see it at some heading of the cell): " << fixed(outer) << " m2\n"
            << "  band  (outer - inner): " << fixed(outer - in) << " m2\n"
            << "  A2D   (range only, any heading): inner " << fixed(geometry::area_approx(a2d.inner))
            << " m2, outer " << fixed(geometry::area_approx(a2d.outer)) << " m2\n";

  io::layers::FeatureCollection layers;
  layers.set_name("regmap " + landmark.id);
  if (map.origin) layers.set_origin(*map.origin);
  add_landmark_feature(layers, landmark, "landmark");
  const io::layers::Properties common{
      {"landmark_id", landmark.id}, {"heading_deg", o.heading_deg}, {"cell_deg", o.cell_deg}};
  auto add_regmap = [&](const auto& set, const char* side) {
    io::layers::Properties p{{"layer", "regmap"}, {"side", side}};
    p.insert(p.end(), common.begin(), common.end());
    p.push_back({"area_m2", geometry::area_approx(set)});
    layers.add_polygon_set(written(set), p);
  };
  add_regmap(slice.inner, "inner");
  add_regmap(slice.outer, "outer");
  auto add_a2d = [&](const auto& set, const char* side) {
    layers.add_polygon_set(written(set), {{"layer", "a2d"}, {"side", side}, {"landmark_id", landmark.id}});
  };
  add_a2d(a2d.inner, "inner");
  add_a2d(a2d.outer, "outer");
  io::layers::write_layers(out, "regmap", layers, map.origin);

  // The figure, like the paper's Fig. 3: the inner set light grey, the uncertain band dark
  // grey, the landmark red, a few poses of the inner set with their sonar sectors in blue.
  io::layers::SvgFigure fig(figure_box({*geometry::bounding_box(slice.outer)}, 3));
  fig.set_title("Registration map of " + landmark.id + " at heading " + fixed(o.heading_deg, 1) +
                " deg (cell " + fixed(o.cell_deg, 2) + " deg)");
  io::layers::Style band = paint("#6e6e6e", "none", 0, 1);
  io::layers::Style inner = paint("#d0d0d0", "#555555", 0.6, 1);
  fig.add_polygon_set(geometry::to_plain(geometry::difference(slice.outer, slice.inner)), band);
  fig.add_polygon_set(geometry::to_plain(slice.inner), inner);
  io::layers::Style sector = paint("#1f5fbf", "#1f5fbf", 1, 0.12);
  for (const Vec2& pose : interior_points(slice.inner, 4)) {
    fig.add_polygon_set(sector_at(map.sensor, pose, theta), sector);
    fig.add_marker(pose, io::layers::Marker::Triangle, 9, "#f2c500");
  }
  draw_landmark(fig, landmark, "#d62728", true);
  fig.add_legend_entry(inner, "P_in: sees the landmark at every heading of the cell");
  fig.add_legend_entry(band, "P_out \\ P_in: undecided band (arcs, cell width)");
  fig.add_legend_entry(sector, "poses of P_in and their sonar sectors");
  fig.add_legend_entry("#d62728", "landmark");
  fig.add_scale_bar();
  out.write("regmap.svg", fig.to_string());
  out.commit();
  std::cout << "wrote " << out.final_path("regmap.local.geojson").string() << ", "
            << out.final_path("regmap.svg").string() << "\n";
  return 0;
}

}  // namespace

void add_regmap(CLI::App& app, Runner& run) {
  auto options = std::make_shared<RegmapOptions>();
  CLI::App* sub = app.add_subcommand(
      "regmap", "Registration map of a landmark over a heading cell: certified inner and outer polygons");
  sub->add_option("map", options->map, "map file (JSON, DESIGN.md section 6)")->required();
  sub->add_option("--landmark", options->landmark, "landmark id")->required();
  sub->add_option("--heading-deg", options->heading_deg, "heading, degrees clockwise from North")->required();
  sub->add_option("--cell-deg", options->cell_deg, "width of the heading cell, degrees")
      ->capture_default_str();
  sub->add_option("--tol-m", options->tol_m, kTolHelp);
  add_margin_option(sub, options->margin_m);
  sub->add_option("--out", options->out, "output folder")->capture_default_str();
  sub->callback([&run, options] { run = [options] { return run_regmap(*options); }; });
}

}  // namespace revisit::cli
