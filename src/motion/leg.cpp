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

template <class Key, class Value, class Compute>
const Value& Scene::cached(std::map<Key, std::unique_ptr<Value>>& cache, const Key& key,
                           Compute compute) const {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    auto it = cache.find(key);
    if (it != cache.end()) return *it->second;
  }
  // Computed outside the lock; a race computes the same value twice and keeps the first.
  auto value = std::make_unique<Value>(compute());
  std::lock_guard<std::mutex> lock(mutex_);
  return *cache.emplace(key, std::move(value)).first->second;
}

const InOut<PolygonSet>& Scene::slice(int i, long k) const {
  const long cell = grid_.reduce(k);
  return cached(slices_, std::pair<int, long>{i, cell}, [&] {
    return registration::registration_slice(map_.sensor, landmarks_[i], grid_.cell(cell), tol_);
  });
}

const InOut<PolygonSet>& Scene::projection(int i) const {
  return cached(projections_, i, [&] { return registration::projection_2d(map_.sensor, landmarks_[i], tol_); });
}

const PolygonSet& Scene::goal_back(int i, long k) const {
  const long cell = grid_.reduce(k);
  return cached(backs_, std::pair<int, long>{i, cell}, [&] {
    // Clipping to the domain only removes points: still an inner set.
    return geometry::intersection(strong_backprojection(slice(i, cell).inner, grid_.cell(cell), reach_),
                                  box_set(domain_, 0));
  });
}

const PolygonSet& Scene::goal_wback(int i, long k) const {
  const long cell = grid_.reduce(k);
  return cached(wbacks_, std::pair<int, long>{i, cell},
                [&] { return weak_backprojection(slice(i, cell).inner, grid_.cell(cell), reach_); });
}

const PolygonSet& Scene::departure(int i, long k, DepartureMethod method) const {
  if (method == DepartureMethod::TurnOnTheSpot) return projection(i).inner;
  const long cell = grid_.reduce(k);
  return cached(departures_, std::pair<int, long>{i, cell}, [&] {
    // Method 1: the departure landmark is seen at departure whatever the true heading.
    const std::vector<long> cone = grid_.cone_cells(cell);
    PolygonSet dep = slice(i, cone.front()).inner;
    for (std::size_t j = 1; j < cone.size() && !dep.is_empty(); ++j)
      dep = geometry::intersection(dep, slice(i, cone[j]).inner);
    return dep;
  });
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

namespace {

/// Necessary condition for a link: the course at θd itself (δ = 0) goes from a departure
/// point x to a point a of the goal's slice of θd's cell, so θd is the direction of some
/// a − x, a vector of the difference box `to − from`. Doubles with slack (1e-9 rad, and the
/// boxes are rounded outward): it may keep a hopeless heading, never drop a working one.
bool direction_possible(const Box& from, const Box& to, double theta_rad) {
  const double x0 = to[0] - from[2], x1 = to[2] - from[0], y0 = to[1] - from[3], y1 = to[3] - from[1];
  const double slack = 1e-6 * (1 + std::fabs(x0) + std::fabs(x1) + std::fabs(y0) + std::fabs(y1));
  if (x0 <= slack && x1 >= -slack && y0 <= slack && y1 >= -slack) return true;  // contains 0
  const double centre = std::atan2((y0 + y1) / 2, (x0 + x1) / 2);
  double lo = HUGE_VAL, hi = -HUGE_VAL;
  for (double x : {x0, x1})
    for (double y : {y0, y1}) {
      const double off = std::remainder(std::atan2(y, x) - centre, 2 * M_PI);
      lo = std::min(lo, off);
      hi = std::max(hi, off);
    }
  const double off = std::remainder(theta_rad - centre, 2 * M_PI);
  return off >= lo - 1e-9 && off <= hi + 1e-9;
}

/// O_out for cell j: the outer slices of the forbidden landmarks and the obstacles, within
/// `box`. Points of O outside the box are never met by the trajectories that matter (they
/// run inside the box), so leaving them out is sound.
PolygonSet forbidden_in(const Scene& scene, const std::vector<int>& forbidden, long j, const Box& box) {
  std::vector<PolygonSet> parts;
  for (int i : forbidden) {
    if (!overlap(box_of(scene.projection(i).outer), box)) continue;  // A2D_out ⊇ every slice
    const PolygonSet& o = scene.slice(i, j).outer;
    if (overlap(box_of(o), box)) parts.push_back(o);
  }
  if (!scene.obstacles().is_empty()) parts.push_back(scene.obstacles());
  if (parts.empty()) return PolygonSet();
  return geometry::intersection(geometry::join_all(parts), box_set(box, 0));
}

/// The link path: D = region ∩ ⋂_j G_j without materialising the G_j. Since G_j =
/// BACK_j \ WBACK(O_front_j), first intersect with every (cheap, convex-hull based) BACK_j,
/// then remove the shadows WBACK(O_front_j); stop as soon as nothing is left.
PolygonSet link_set(const Scene& scene, const LegQuery& q, const std::vector<long>& cells,
                    const std::vector<int>& forbidden, PolygonSet running) {
  const HeadingGrid& grid = scene.grid();
  for (long j : cells) {
    const PolygonSet& back = scene.goal_back(q.to, j);
    if (!overlap(box_of(running), box_of(back))) return PolygonSet();
    running = geometry::intersection(running, back);
    if (running.is_empty()) return running;
  }
  for (long j : cells) {
    const PolygonSet& goal = scene.slice(q.to, j).inner;
    // The first-hit argument (see first_hit_set) only involves segments from a point of
    // `running` to a point of the goal: they stay in the hull of both, inside this box.
    const Box box = merge(box_of(running), box_of(goal));
    const PolygonSet o_out = forbidden_in(scene, forbidden, j, Box{box[0] - 1, box[1] - 1, box[2] + 1, box[3] + 1});
    if (o_out.is_empty()) continue;
    const registration::HeadingCell cell = grid.cell(j);
    const PolygonSet front = geometry::intersection(o_out, scene.goal_wback(q.to, j));
    if (front.is_empty()) continue;
    running = geometry::difference(running, weak_backprojection(front, cell, scene.reach()));
    if (running.is_empty()) return running;
  }
  return running;
}

}  // namespace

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
  const Point s = scene.start_point();
  const Box start_box = merge(box_of(scene.start_outer()),
                              Box{CGAL::to_double(s.x()), CGAL::to_double(s.y()), CGAL::to_double(s.x()),
                                  CGAL::to_double(s.y())});
  Box leg_box;
  if (q.from) leg_box = merge(box_of(scene.projection(*q.from).outer), to_box);
  else if (q.keep_layers) leg_box = scene.domain();
  else leg_box = merge(start_box, to_box);

  for (int i = 0; i < scene.landmark_count(); ++i) {
    if (i == q.to || (q.from && i == *q.from)) continue;
    if (overlap(box_of(scene.projection(i).outer), leg_box)) out.forbidden_landmarks.push_back(i);
  }
  if (q.from) {
    out.dep = scene.departure(*q.from, q.cell, q.method);
    if (out.dep.is_empty()) return out;
  }

  if (!q.keep_layers) {
    // Only the link is wanted: work inside the departure set (or around the start). With a
    // relocation error, BACKF is needed a little beyond Dep to be eroded (r plus a metre).
    PolygonSet region;
    if (!q.from) region = box_set(start_box, 1);
    else if (r > 0) region = box_set(box_of(out.dep), r + 1);
    else region = out.dep;
    const double theta = grid.commanded_deg(q.cell).get_d() * M_PI / 180;
    if (!direction_possible(box_of(region), box_of(scene.slice(q.to, q.cell).inner), theta)) return out;
    PolygonSet link = link_set(scene, q, cells, out.forbidden_landmarks, std::move(region));
    if (q.from) {
      out.departure = r > 0 ? geometry::intersection(out.dep, geometry::erode_inner(link, r, scene.tol_m())) : link;
    } else {
      out.backf = std::move(link);
    }
  } else {
    // Every layer, for figures: the full G_j within the leg box.
    const PolygonSet region_box = box_set(leg_box, r + 1);
    PolygonSet running = region_box;
    bool first_cell = true;
    for (long j : cells) {
      const registration::HeadingCell cell = grid.cell(j);
      const PolygonSet& goal = scene.slice(q.to, j).inner;
      const PolygonSet o_out = forbidden_in(scene, out.forbidden_landmarks, j, leg_box);
      running = geometry::intersection(running, first_hit_set(goal, o_out, cell, scene.reach()));
      const PolygonSet back = geometry::intersection(strong_backprojection(goal, cell, scene.reach()), region_box);
      out.back = first_cell ? back : geometry::intersection(out.back, back);
      const PolygonSet front = geometry::intersection(o_out, weak_backprojection(goal, cell, scene.reach()));
      out.wback = geometry::join(out.wback, geometry::intersection(weak_backprojection(front, cell, scene.reach()), region_box));
      out.forbidden = geometry::join(out.forbidden, o_out);
      first_cell = false;
    }
    out.backf = running;
    if (q.from) {
      const PolygonSet target = r > 0 ? geometry::erode_inner(out.backf, r, scene.tol_m()) : out.backf;
      out.departure = geometry::intersection(out.dep, target);
    }
  }
  if (!q.from) {
    out.start_inside = scene.start_outer().is_empty()
                           ? geometry::locate(out.backf, scene.start_point()) != Certainty::Outside
                           : geometry::is_subset(scene.start_outer(), out.backf);
  }
  return out;
}

}  // namespace revisit::motion
