#include "revisit/motion/leg.h"

#include <algorithm>
#include <cmath>

#include "revisit/core/error.h"
#include "revisit/geometry/polygon_ops.h"
#include "revisit/geometry/shapes.h"
#include "revisit/registration/registration.h"

namespace revisit::motion {
namespace {

using Box = std::array<double, 4>;  // xmin, ymin, xmax, ymax

void extend(Box& b, double x, double y, double margin) {
  b[0] = std::min(b[0], x - margin);
  b[1] = std::min(b[1], y - margin);
  b[2] = std::max(b[2], x + margin);
  b[3] = std::max(b[3], y + margin);
}

Box empty_box() { return {HUGE_VAL, HUGE_VAL, -HUGE_VAL, -HUGE_VAL}; }

Box merge(const Box& a, const Box& b) {
  return {std::min(a[0], b[0]), std::min(a[1], b[1]), std::max(a[2], b[2]), std::max(a[3], b[3])};
}

bool overlap(const Box& a, const Box& b) {
  return a[0] <= b[2] && b[0] <= a[2] && a[1] <= b[3] && b[1] <= a[3];
}

Box box_of(const PolygonSet& set) {
  auto b = geometry::bounding_box(set);
  return b ? *b : empty_box();
}

PolygonSet box_set(const Box& b, double margin) {
  return PolygonSet(geometry::box_polygon(FT(b[0] - margin), FT(b[1] - margin),
                                          FT(b[2] + margin), FT(b[3] + margin)));
}

}  // namespace

Scene::Scene(const Map& map, const HeadingGrid& grid, double tol_m)
    : map_(map), grid_(grid), tol_(tol_m) {
  if (!(tol_m > 0 && std::isfinite(tol_m))) throw Error("--tol-m: must be a positive number of metres");
  landmarks_ = map.landmarks;
  landmarks_.push_back(map.target);

  Box d = empty_box();
  for (const Landmark& l : landmarks_)
    for (const Vec2& v : l.shape) extend(d, v.x, v.y, l.position_error_m);
  for (const Vec2& v : map.start.shape) extend(d, v.x, v.y, map.start.radius_m);
  for (const Obstacle& o : map.obstacles)
    for (const Vec2& v : o.polygon) extend(d, v.x, v.y, 0);
  const double margin = 1.1 * map.sensor.range_max_m;
  domain_ = {d[0] - margin, d[1] - margin, d[2] + margin, d[3] + margin};
  const double diameter = std::hypot(domain_[2] - domain_[0], domain_[3] - domain_[1]);
  reach_ = map.motion.max_leg_length_m ? Reach{*map.motion.max_leg_length_m, true}
                                       : Reach{2 * diameter, false};

  std::vector<PolygonSet> obstacle_sets;
  for (const Obstacle& o : map.obstacles) obstacle_sets.emplace_back(geometry::make_polygon(o.polygon));
  obstacles_ = geometry::join_all(obstacle_sets);

  if (map.start.is_point()) {
    if (map.start.radius_m > 0)
      start_outer_ = PolygonSet(geometry::disk(geometry::exact_point(map.start.shape.front()),
                                               map.start.radius_m, tol_m).outer);
  } else {
    start_outer_ = PolygonSet(geometry::make_polygon(map.start.shape));
  }
}

Scene::~Scene() = default;

int Scene::index_of(const std::string& id) const {
  for (int i = 0; i < landmark_count(); ++i)
    if (landmarks_[i].id == id) return i;
  map_.landmark(id);  // throws the error that lists the known ids
  return -1;
}

bool Scene::start_is_point() const { return map_.start.is_point() && map_.start.radius_m <= 0; }

Point Scene::start_point() const { return geometry::exact_point(map_.start.shape.front()); }

const InOut<PolygonSet>& Scene::slice(int i, long k) const {
  const std::pair<int, long> key{i, grid_.reduce(k)};
  {
    std::lock_guard<std::mutex> lock(mutex_);
    auto it = slices_.find(key);
    if (it != slices_.end()) return *it->second;
  }
  // Computed outside the lock; a race computes the same value twice and keeps the first.
  auto value = std::make_unique<InOut<PolygonSet>>(
      registration::registration_slice(map_.sensor, landmarks_[i], grid_.cell(key.second), tol_));
  std::lock_guard<std::mutex> lock(mutex_);
  auto [it, inserted] = slices_.emplace(key, std::move(value));
  return *it->second;
}

const InOut<PolygonSet>& Scene::projection(int i) const {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    auto it = projections_.find(i);
    if (it != projections_.end()) return *it->second;
  }
  auto value = std::make_unique<InOut<PolygonSet>>(
      registration::projection_2d(map_.sensor, landmarks_[i], tol_));
  std::lock_guard<std::mutex> lock(mutex_);
  auto [it, inserted] = projections_.emplace(i, std::move(value));
  return *it->second;
}

bool heading_may_link(const Scene& scene, std::optional<int> from, int to, long cell) {
  // Enclosing disks (centre, radius) of A2D_out(from) (or the start) and A2D_out(to).
  auto disk_of = [](const Box& b) {
    const double cx = (b[0] + b[2]) / 2, cy = (b[1] + b[3]) / 2;
    return std::array<double, 3>{cx, cy, std::hypot(b[2] - b[0], b[3] - b[1]) / 2};
  };
  const Box from_box = from ? box_of(scene.projection(*from).outer)
                            : merge(box_of(scene.start_outer()),
                                    Box{CGAL::to_double(scene.start_point().x()), CGAL::to_double(scene.start_point().y()),
                                        CGAL::to_double(scene.start_point().x()), CGAL::to_double(scene.start_point().y())});
  const auto f = disk_of(from_box);
  const auto t = disk_of(box_of(scene.projection(to).outer));
  const double dx = t[0] - f[0], dy = t[1] - f[1], dist = std::hypot(dx, dy);
  // 1 mm and 1e-9 rad of slack: a wrongly kept heading costs time, a wrongly pruned one a link.
  const double reach = f[2] + t[2] + 1e-3;
  if (dist <= reach) return true;
  const double spread = std::asin(reach / dist) + 1e-9;
  const double centre = std::atan2(dy, dx);
  const double alpha = scene.grid().heading_error_deg().get_d() * M_PI / 180;
  const double theta = scene.grid().commanded_deg(cell).get_d() * M_PI / 180;
  // Every course θd + δ, |δ| ≤ α, must point from some point of the first disk into the
  // second: in particular both extreme courses lie within `spread` of the centre line.
  for (double course : {theta - alpha, theta + alpha}) {
    const double off = std::remainder(course - centre, 2 * M_PI);
    if (std::fabs(off) > spread) return false;
  }
  return true;
}

LegSets compute_leg(const Scene& scene, const LegQuery& q) {
  LegSets out;
  const HeadingGrid& grid = scene.grid();
  const std::vector<long> cells = grid.cone_cells(q.cell);
  const double r = q.relocation_error_m;

  // The leg box: every trajectory point before the goal's detection lies on a segment
  // from a departure point to a point of the goal's slices, so within the hull of the
  // departure region and the goal's A2D_out — inside this box. Landmarks and obstacles
  // that stay outside it can never be met first.
  const Box to_box = box_of(scene.projection(q.to).outer);
  Box leg_box;
  if (q.from) {
    leg_box = merge(box_of(scene.projection(*q.from).outer), to_box);
  } else if (q.keep_layers) {
    leg_box = scene.domain();
  } else {
    const Point s = scene.start_point();
    const double sx = CGAL::to_double(s.x()), sy = CGAL::to_double(s.y());
    leg_box = merge(merge(box_of(scene.start_outer()), Box{sx, sy, sx, sy}), to_box);
  }
  const PolygonSet region_box = box_set(leg_box, r + 1);

  for (int i = 0; i < scene.landmark_count(); ++i) {
    if (i == q.to || (q.from && i == *q.from)) continue;
    if (overlap(box_of(scene.projection(i).outer), leg_box)) out.forbidden_landmarks.push_back(i);
  }

  if (q.from) {
    if (q.method == DepartureMethod::TurnOnTheSpot) {
      out.dep = scene.projection(*q.from).inner;
    } else {
      // Method 1: the departure landmark is seen at departure whatever the true heading.
      out.dep = scene.slice(*q.from, cells.front()).inner;
      for (std::size_t j = 1; j < cells.size() && !out.dep.is_empty(); ++j)
        out.dep = geometry::intersection(out.dep, scene.slice(*q.from, cells[j]).inner);
    }
    if (out.dep.is_empty()) return out;
  }

  // With a departure set and nothing else to show, intersect as we go and stop at empty.
  const bool full = q.keep_layers || !q.from || r > 0;
  PolygonSet running = full ? region_box : out.dep;
  bool first_cell = true;
  for (long j : cells) {
    const registration::HeadingCell cell = grid.cell(j);
    const PolygonSet& goal = scene.slice(q.to, j).inner;
    std::vector<PolygonSet> forbidden;
    for (int i : out.forbidden_landmarks) forbidden.push_back(scene.slice(i, j).outer);
    forbidden.push_back(scene.obstacles());
    PolygonSet o_out = geometry::intersection(geometry::join_all(forbidden), region_box);
    running = geometry::intersection(running, first_hit_set(goal, o_out, cell, scene.reach()));
    if (q.keep_layers) {
      const PolygonSet back = geometry::intersection(strong_backprojection(goal, cell, scene.reach()), region_box);
      out.back = first_cell ? back : geometry::intersection(out.back, back);
      const PolygonSet front = geometry::intersection(o_out, weak_backprojection(goal, cell, scene.reach()));
      out.wback = geometry::join(out.wback, geometry::intersection(
                                                weak_backprojection(front, cell, scene.reach()), region_box));
      out.forbidden = geometry::join(out.forbidden, o_out);
    }
    first_cell = false;
    if (running.is_empty() && !q.keep_layers) break;
  }

  if (full) {
    out.backf = running;
    if (q.from) {
      const PolygonSet target = r > 0 ? geometry::erode_inner(out.backf, r, scene.tol_m()) : out.backf;
      out.departure = geometry::intersection(out.dep, target);
    }
  } else {
    out.departure = running;
  }
  if (!q.from) {
    out.start_inside = scene.start_outer().is_empty()
                           ? geometry::locate(out.backf, scene.start_point()) != Certainty::Outside
                           : geometry::is_subset(scene.start_outer(), out.backf);
  }
  return out;
}

}  // namespace revisit::motion
