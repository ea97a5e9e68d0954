#include "revisit/motion/sweep.h"

#include <cmath>
#include <iterator>
#include <vector>

#include "revisit/core/error.h"
#include "revisit/geometry/polygon_ops.h"
#include "revisit/geometry/shapes.h"

namespace revisit::motion {

registration::HeadingCell course_cone(const HeadingGrid& grid, long k) {
  const std::vector<CourseCell> cells = grid.course_cells(k);
  return {grid.courses(cells.front()).lo_deg, grid.courses(cells.back()).hi_deg};
}

std::array<double, 2> ground_distances(const Motion& motion, double seconds) {
  if (!(seconds >= 0 && std::isfinite(seconds)))
    throw InternalError("a leg's timeout must be a finite number of seconds >= 0");
  // Rounded outward: the products are doubles within a relative 2^-52 of the true ones, and
  // the simulator's own arithmetic is as close; a relative 1e-9 and a micrometre hold both.
  double lo = motion.slowest_ground_speed_mps() * seconds, hi = motion.fastest_ground_speed_mps() * seconds;
  // A bounded leg may stop at max_leg_length_m (the dive simulation's vehicle does) or fly on to
  // its timer (the MOOS-IvP mission's: it has no odometer): both distances are held.
  if (motion.max_leg_length_m) lo = std::min(lo, *motion.max_leg_length_m);
  lo = std::max(0.0, lo * (1 - 1e-9) - 1e-6);
  hi = hi * (1 + 1e-9) + 1e-6;
  return {lo, hi};
}

OuterSet swept(const Scene& scene, const PolygonSet& from, long k, double rmin_m, double rmax_m) {
  const registration::HeadingCell cone = course_cone(scene.grid(), k);
  // The outer annular sector (geometry/shapes.h): its straight edges on rational directions
  // certified outside the cone, its outer arc by tangents (outside the circle of rmax), its
  // inner arc by chords (inside the circle of rmin): it holds every t·u(ψ) of the cone.
  const OuterSet sector =
      geometry::annular_sector(rmin_m, rmax_m, cone.lo_deg, cone.hi_deg, scene.tol_m()).outer;
  std::vector<PolygonWithHoles> parts;
  sector->polygons_with_holes(std::back_inserter(parts));
  if (parts.size() != 1 || parts.front().has_holes())
    throw InternalError("the sector of a leg's courses is not one polygon without holes");
  // from ⊕ S = {x + s : x ∈ from, s ∈ S} ⊇ {x + t·u(ψ)}: exact (reduced convolution).
  return OuterSet(geometry::minkowski_sum(from, parts.front().outer_boundary()));
}

OuterSet timeout_region(const Scene& scene, const PolygonSet& from, long k, double timeout_s) {
  const std::array<double, 2> d = ground_distances(scene.map().motion, timeout_s);
  return swept(scene, from, k, d[0], std::max(d[1], d[0] + 1e-6));
}

MissCheck miss_check(const Scene& scene, std::optional<int> departure, int goal, const PolygonSet& from,
                     long k, double timeout_s) {
  MissCheck out;
  const std::array<double, 2> d = ground_distances(scene.map().motion, timeout_s);
  const OuterSet w = swept(scene, from, k, 0, std::max(d[1], 1e-6));
  const std::optional<Box> wbox = geometry::bounding_box(w);
  if (!wbox) return out;
  // The sonar looks along the heading, within the compass cone (in a current too: the course
  // differs, the heading does not): the outer slices over the cone's cells hold every pose
  // that may detect the landmark.
  const std::vector<long> cone = scene.grid().cone_cells(k);
  const CellSpan span{cone.front(), static_cast<long>(cone.size())};
  for (int i = 0; i < scene.landmark_count(); ++i) {
    if (i == goal || (departure && i == *departure)) continue;
    // reach_box(i) holds every slice of i; seen_at_start adds the margin square.
    if (!overlap(scene.bounds().reach_box(i).grown(scene.margin_m() + 1e-6), *wbox)) continue;
    if (!geometry::intersection(w, scene.sets().seen_at_start(i, span)).is_empty()) {
      out.robust = false;
      out.risk = scene.landmark(i).id;
      return out;
    }
  }
  if (!scene.obstacles()->is_empty()) {
    const PolygonSet guard = geometry::dilate_square(scene.obstacles(), scene.margin_m());
    if (!geometry::intersection(w, guard).is_empty()) {
      out.robust = false;
      out.risk_is_obstacle = true;
      // Name the first obstacle met.
      for (const Obstacle& o : scene.map().obstacles) {
        const PolygonSet one =
            geometry::dilate_square(PolygonSet(geometry::make_polygon(o.polygon)), scene.margin_m());
        if (!geometry::intersection(w, one).is_empty()) {
          out.risk = o.id;
          break;
        }
      }
    }
  }
  return out;
}

}  // namespace revisit::motion
