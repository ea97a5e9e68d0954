#include "outputs.h"

#include <cmath>

#include "revisit/core/plain_geometry.h"
#include "revisit/core/time_limit.h"
#include "revisit/core/units.h"
#include "revisit/geometry/polygon_ops.h"
#include "revisit/io/layers/figures.h"

namespace revisit::api {
namespace {

using io::layers::add_landmark_feature;
using io::layers::draw_landmark;
using io::layers::figure_box;
using io::layers::fixed;
using io::layers::paint;

std::string node_id(const motion::Scene& scene, int i) { return i < 0 ? "start" : scene.landmark(i).id; }

Vec2 node_point(const motion::Scene& scene, int i) {
  return i < 0 ? scene.map().start.shape.front() : centroid(scene.landmark(i).shape);
}

/// A landmark's commanded headings as runs of consecutive grid cells, round the compass:
/// "350 to 20, 40 to 55" (degrees clockwise from North), or "every heading".
std::string heading_runs(const motion::Scene& scene, const std::vector<long>& cells) {
  const long n = scene.grid().count();
  if (static_cast<long>(cells.size()) == n) return "every heading";
  std::vector<bool> in(static_cast<std::size_t>(n), false);
  for (long k : cells) in[static_cast<std::size_t>(k)] = true;
  // Start after a cell that is out, so that no run is cut at cell 0.
  long first = 0;
  while (in[static_cast<std::size_t>(first)]) ++first;
  std::string out;
  for (long step = 1; step <= n; ++step) {
    const long k = (first + step) % n;
    if (!in[static_cast<std::size_t>(k)] || in[static_cast<std::size_t>((k + n - 1) % n)]) continue;
    long last = k;
    while (in[static_cast<std::size_t>((last + 1) % n)]) last = (last + 1) % n;
    if (!out.empty()) out += ", ";
    out += io::layers::shortest(scene.problem().heading_deg(k));
    if (last != k) out += " to " + io::layers::shortest(scene.problem().heading_deg(last));
  }
  return out;
}

/// Which launch features a layer file gets: a no-plan's layers the union alone (where to go
/// instead), `revisit launch`'s also each first landmark's share and, when kept, every part.
enum class LaunchDetail { Union, ByLandmark };

/// The launch region as features: the union (layer "launch"), each first landmark's union
/// with its headings and cost ("launch_landmark"), and every part when it was kept
/// ("launch_part", `launch --parts`).
void add_launch_features(io::layers::FeatureCollection& layers, const motion::Scene& scene,
                         const planning::LaunchRegion& r, LaunchDetail detail) {
  const auto rounded = [](double v) { return std::round(v * 1e3) / 1e3; };
  if (!r.landmarks.empty())
    layers.add_polygon_set(r.written, {{"layer", "launch"},
                                       {"side", "inner"},
                                       {"area_m2", rounded(r.area_m2)},
                                       {"landmarks", static_cast<int>(r.landmarks.size())}});
  if (detail == LaunchDetail::Union) return;
  for (const planning::LaunchLandmark& l : r.landmarks)
    layers.add_polygon_set(l.written, {{"layer", "launch_landmark"},
                                       {"side", "inner"},
                                       {"landmark_id", scene.landmark(l.landmark).id},
                                       {"headings_deg", heading_runs(scene, l.cells)},
                                       {"heading_count", static_cast<int>(l.cells.size())},
                                       {"cost_m", rounded(l.cost_m)},
                                       {"area_m2", rounded(l.area_m2)}});
  for (const planning::LaunchPart& p : r.parts)
    layers.add_polygon_set(p.written, {{"layer", "launch_part"},
                                       {"side", "inner"},
                                       {"landmark_id", scene.landmark(p.landmark).id},
                                       {"heading_deg", p.heading_deg},
                                       {"cost_m", rounded(p.cost_m)}});
}

/// Landmarks, obstacles and the start: the background of every map figure and layer file.
void add_map_features(io::layers::FeatureCollection& layers, const motion::Scene& scene) {
  for (int i = 0; i < scene.landmark_count(); ++i)
    add_landmark_feature(layers, scene.landmark(i), scene.is_target(i) ? "target" : "landmark");
  for (const Obstacle& o : scene.map().obstacles)
    layers.add_polygon_set({PlainPolygon{o.polygon, {}}}, {{"layer", "obstacle"}, {"obstacle_id", o.id}});
  const Start& start = scene.map().start;
  if (start.is_point())
    layers.add_point(start.shape.front(), {{"layer", "start"}, {"radius_m", start.radius_m}});
  else
    layers.add_polygon_set({PlainPolygon{start.shape, {}}}, {{"layer", "start"}});
}

}  // namespace

io::layers::FeatureCollection plan_layers(const motion::Scene& scene, const planning::Plan& plan,
                                          double heading_cell_deg, bool full_graph) {
  io::layers::FeatureCollection layers;
  layers.set_name("plan " + scene.map().name);
  if (scene.map().origin) layers.set_origin(*scene.map().origin);
  layers.set_sensor(scene.map().sensor);
  add_map_features(layers, scene);
  for (int i = 0; i < scene.landmark_count(); ++i) {
    check_time_limit();  // an A2D per landmark: thousands of landmarks take seconds
    const Landmark& l = scene.landmark(i);
    const InOut<PolygonSet>& a2d = scene.sets().projection(i);
    for (const auto& [side, set] :
         {std::pair{"inner", &a2d.inner.get()}, std::pair{"outer", &a2d.outer.get()}})
      layers.add_polygon_set(geometry::to_plain(*set),
                             {{"layer", "a2d"}, {"side", side}, {"landmark_id", l.id}});
  }
  if (plan.launch) add_launch_features(layers, scene, *plan.launch, LaunchDetail::Union);
  for (const planning::Leg& leg : plan.legs) {
    const io::layers::Properties p{{"from", node_id(scene, leg.from)},
                                   {"to", node_id(scene, leg.to)},
                                   {"heading_deg", leg.heading_deg},
                                   {"cell_deg", heading_cell_deg}};
    if (leg.from >= 0) {
      io::layers::Properties d{{"layer", "departure"}, {"side", "inner"}};
      d.insert(d.end(), p.begin(), p.end());
      layers.add_polygon_set(leg.written_departure, d);
      // Where the relocation brings the vehicle, and the disk it may land in.
      io::layers::Properties dp{{"layer", "departure_point"}, {"clearance_m", leg.clearance_m}};
      dp.insert(dp.end(), p.begin(), p.end());
      layers.add_point(leg.departure_point, dp);
    }
    // Where the vehicle may be at the leg's timeout (issue #28): an outer set.
    io::layers::Properties tr{{"layer", "timeout_region"},
                              {"side", "outer"},
                              {"duration_max_s", leg.duration_s[1]},
                              {"miss_robust", leg.miss_robust ? "yes" : "no"}};
    tr.insert(tr.end(), p.begin(), p.end());
    layers.add_polygon_set(leg.written_timeout_region, tr);
    io::layers::Properties l{{"layer", "leg"},
                             {"distance_min_m", leg.distance_m[0]},
                             {"distance_max_m", leg.distance_m[1]},
                             {"duration_min_s", leg.duration_s[0]},
                             {"duration_max_s", leg.duration_s[1]}};
    if (leg.from >= 0) {
      l.push_back({"departure_area_m2", leg.departure_area_m2});
      l.push_back({"clearance_m", leg.clearance_m});
    }
    l.insert(l.end(), p.begin(), p.end());
    layers.add_line({node_point(scene, leg.from), node_point(scene, leg.to)}, l);
  }
  if (full_graph)
    for (const planning::EdgeResult& e : plan.edges)
      if (e.valid) {
        const double theta = scene.grid().commanded_deg(e.cell).get_d();
        layers.add_line({node_point(scene, e.from), node_point(scene, e.to)},
                        {{"layer", "edge"},
                         {"from", node_id(scene, e.from)},
                         {"to", node_id(scene, e.to)},
                         {"heading_deg", heading_deg_from_internal_approx(theta)}});
      }
  return layers;
}

std::string plan_svg(const motion::Scene& scene, const planning::Plan& plan, int method, bool full_graph) {
  const Map& m = scene.map();
  std::vector<Box> boxes;
  for (int i = 0; i < scene.landmark_count(); ++i)
    boxes.push_back(*geometry::bounding_box(scene.sets().projection(i).outer));
  const Vec2 s = m.start.shape.front();
  boxes.push_back(Box::corners(s.x, s.y, s.x, s.y));
  io::layers::SvgFigure fig(figure_box(boxes, 2), 900);
  fig.set_title("Plan on " + m.name + " (method " + std::to_string(method) + "): " +
                (plan.status == planning::PlanStatus::Found
                     ? std::to_string(plan.legs.size()) + " legs, " + fixed(plan.cost_m, 1) + " m"
                     : "no plan"));
  const io::layers::Style ring = paint("none", "#9a9a9a", 0.5, 0);
  const io::layers::Style contour = paint("none", "#2ca02c", 1.2, 0);
  const io::layers::Style departure = paint("#2ca02c", "#1a661a", 0.8, 0.45);
  io::layers::Style edge = paint("none", "#1f77b4", 0.8, 0);
  edge.stroke_opacity = 0.6;
  const io::layers::Style leg = paint("none", "#d62728", 2.2, 0);
  const io::layers::Style obstacle = paint("#8c6d46", "#5a3d1e", 0.8, 0.6);
  for (const Obstacle& ob : m.obstacles) fig.add_polygon_set({PlainPolygon{ob.polygon, {}}}, obstacle);
  for (int i = 0; i < scene.landmark_count(); ++i) {
    const Landmark& l = scene.landmark(i);
    if (l.is_point()) {
      fig.add_circle(l.shape.front(), m.sensor.range_min_m, ring);
      fig.add_circle(l.shape.front(), m.sensor.range_max_m, ring);
    } else {
      fig.add_polygon_set(geometry::to_plain(scene.sets().projection(i).outer), contour);
    }
  }
  for (const planning::EdgeResult& e : plan.edges)
    if (e.valid && full_graph) fig.add_arrow(node_point(scene, e.from), node_point(scene, e.to), edge, 6);
  const io::layers::Style launch = paint("#ff7f0e", "#b35900", 0.8, 0.35);
  if (plan.launch) fig.add_polygon_set(plan.launch->written, launch);
  for (const planning::Leg& l : plan.legs)
    if (l.from >= 0) fig.add_polygon_set(geometry::to_plain(l.departure), departure);
  for (const planning::Leg& l : plan.legs)
    fig.add_arrow(node_point(scene, l.from), node_point(scene, l.to), leg, 10);
  const io::layers::Style clearance = paint("none", "#d400d4", 1.0, 0);
  for (const planning::Leg& l : plan.legs)
    if (l.from >= 0) {
      fig.add_circle(l.departure_point, l.clearance_m, clearance);
      fig.add_marker(l.departure_point, io::layers::Marker::Dot, 4, "#d400d4");
    }
  for (int i = 0; i < scene.landmark_count(); ++i)
    draw_landmark(fig, scene.landmark(i), scene.is_target(i) ? "#d62728" : "#2ca02c", true);
  fig.add_marker(s, io::layers::Marker::Triangle, 12, "#1f5fbf");
  fig.add_text(s, "start");
  fig.add_legend_entry(ring, "Rmin and Rmax circles of the point landmarks");
  if (!m.obstacles.empty()) fig.add_legend_entry(obstacle, "obstacles (never crossed)");
  fig.add_legend_entry(contour, "shape landmark's visibility contour (A2D outer)");
  if (full_graph) fig.add_legend_entry(edge, "valid edges (certified links)");
  if (plan.launch) fig.add_legend_entry(launch, "launch region (where a plan would exist)");
  fig.add_legend_entry(departure, "departure sets of the plan's legs");
  if (plan.legs.size() > 1) fig.add_legend_entry(clearance, "departure points and their clearance disks");
  fig.add_legend_entry(leg, "the plan");
  fig.add_scale_bar();
  return fig.to_string();
}

io::layers::FeatureCollection launch_layers(const motion::Scene& scene,
                                            const planning::LaunchRegion& region) {
  io::layers::FeatureCollection layers;
  layers.set_name("launch " + scene.map().name);
  if (scene.map().origin) layers.set_origin(*scene.map().origin);
  add_map_features(layers, scene);
  add_launch_features(layers, scene, region, LaunchDetail::ByLandmark);
  return layers;
}

std::string launch_svg(const motion::Scene& scene, const planning::LaunchRegion& r) {
  const Map& m = scene.map();
  std::vector<Box> boxes;
  for (int i = 0; i < scene.landmark_count(); ++i) boxes.push_back(scene.bounds().launch_box(i));
  io::layers::SvgFigure fig(figure_box(boxes, 2), 900);
  fig.set_title("Launch region on " + m.name + ": " + fixed(r.area_m2, 1) + " m2 from " +
                std::to_string(r.landmarks.size()) + " first landmarks");
  const io::layers::Style launch = paint("#ff7f0e", "#b35900", 0.8, 0.35);
  const io::layers::Style obstacle = paint("#8c6d46", "#5a3d1e", 0.8, 0.6);
  for (const Obstacle& ob : m.obstacles) fig.add_polygon_set({PlainPolygon{ob.polygon, {}}}, obstacle);
  fig.add_polygon_set(r.written, launch);
  for (int i = 0; i < scene.landmark_count(); ++i)
    draw_landmark(fig, scene.landmark(i), scene.is_target(i) ? "#d62728" : "#2ca02c", true);
  const Vec2 s = m.start.shape.front();
  fig.add_marker(s, io::layers::Marker::Triangle, 12, "#1f5fbf");
  fig.add_text(s, "start (of the map)");
  fig.add_legend_entry(launch, "launch region: a certified plan exists from every point");
  if (!m.obstacles.empty()) fig.add_legend_entry(obstacle, "obstacles (never crossed)");
  fig.add_scale_bar();
  return fig.to_string();
}

}  // namespace revisit::api
