#include "revisit/motion/scene.h"

#include <cmath>
#include <vector>

#include "plain_bounds.h"
#include "revisit/geometry/polygon_ops.h"
#include "revisit/geometry/shapes.h"
#include "revisit/geometry/sided_ops.h"

namespace revisit::motion {

Scene::Scene(const Problem& problem) : Scene(problem, nullptr) {}

std::unique_ptr<Scene> Scene::worker_of(const Scene& sibling) {
  return std::unique_ptr<Scene>(new Scene(sibling.problem(), sibling.sets().prototypes()));
}

Scene::Scene(const Problem& problem, std::shared_ptr<const PrototypeSets> prototypes) : problem_(problem) {
  const Map& map = problem_.map();
  landmarks_ = map.landmarks;
  landmarks_.insert(landmarks_.end(), map.targets.begin(), map.targets.end());

  Box d = Box::empty();
  for (const Landmark& l : landmarks_)
    for (const Vec2& v : l.shape) d.extend(v.x, v.y, l.position_error_m);
  for (const Vec2& v : map.start.shape) d.extend(v.x, v.y, map.start.radius_m);
  for (const Obstacle& o : map.obstacles)
    for (const Vec2& v : o.polygon) d.extend(v.x, v.y, 0);
  const double margin = 1.1 * map.sensor.range_max_m;
  domain_ = d.grown(margin);
  const double diameter = std::hypot(domain_.xmax - domain_.xmin, domain_.ymax - domain_.ymin);
  reach_ =
      map.motion.max_leg_length_m ? Reach{*map.motion.max_leg_length_m, true} : Reach{2 * diameter, false};

  std::vector<PolygonSet> obstacle_sets;
  for (const Obstacle& o : map.obstacles) obstacle_sets.emplace_back(geometry::make_polygon(o.polygon));
  obstacles_ = OuterSet(geometry::join_all(obstacle_sets));  // exact

  const double tol_m = problem_.tol_m(), margin_m = problem_.margin_m();
  if (map.start.is_point()) {
    if (map.start.radius_m > 0)
      start_outer_ = OuterSet(
          PolygonSet(geometry::disk(geometry::exact_point(map.start.shape.front()), map.start.radius_m, tol_m)
                         .outer.get()));
  } else {
    start_outer_ = OuterSet(PolygonSet(geometry::make_polygon(map.start.shape)));  // exact
  }
  const Point s = start_point();
  if (start_outer_->is_empty()) {
    start_guard_ = OuterSet(PolygonSet(
        geometry::box_polygon(s.x() - margin_m, s.y() - margin_m, s.x() + margin_m, s.y() + margin_m)));
  } else {
    start_guard_ = geometry::dilate_square(start_outer_, margin_m);
  }
  start_box_ =
      merge(detail::box_of(start_outer_), Box::corners(CGAL::to_double(s.x()), CGAL::to_double(s.y()),
                                                       CGAL::to_double(s.x()), CGAL::to_double(s.y())));

  sets_ = std::make_unique<SetCache>(*this, std::move(prototypes));
  bounds_ = std::make_unique<Bounds>(*this);
}

Scene::~Scene() = default;

int Scene::index_of(const std::string& id) const {
  for (int i = 0; i < landmark_count(); ++i)
    if (landmarks_[i].id == id) return i;
  map().landmark(id);  // throws the error that lists the known ids
  return -1;
}

bool Scene::start_is_point() const { return map().start.is_point() && map().start.radius_m <= 0; }

Point Scene::start_point() const { return geometry::exact_point(map().start.shape.front()); }

}  // namespace revisit::motion
