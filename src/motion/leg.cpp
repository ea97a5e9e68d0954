#include "revisit/motion/leg.h"

#include <algorithm>
#include <vector>

#include "plain_bounds.h"
#include "revisit/core/error.h"
#include "revisit/geometry/polygon_ops.h"
#include "revisit/geometry/sided_ops.h"
#include "revisit/registration/registration.h"

namespace revisit::motion {
namespace {

using namespace detail;

/// O_out for course cell c: the outer slices over c's sensor span of the forbidden landmarks,
/// and the obstacles, within `box`. Points of O outside the box are never met by the
/// trajectories that matter (they run inside the box), so leaving them out is sound.
OuterSet forbidden_in(const Scene& scene, const std::vector<int>& forbidden, const CourseCell& c,
                      const Box& box) {
  std::vector<const OuterSet*> parts;
  for (int i : forbidden) {
    if (!overlap(scene.bounds().reach_box(i), box)) continue;  // A2D_out ⊇ every slice
    const OuterSet& o = scene.sets().slice(i, c.sensor).outer;
    if (overlap(box_of(o), box)) parts.push_back(&o);
  }
  if (!scene.obstacles()->is_empty()) parts.push_back(&scene.obstacles());
  if (parts.empty()) return OuterSet();
  return geometry::clipped(geometry::join_all(parts), box_set(box, 0));
}

/// region ∩ ⋂_j BACK_j over the cone's cells (inner, as both are), or empty as soon as it is.
PolygonSet within_backs(const Scene& scene, const LegQuery& q, const std::vector<CourseCell>& cells,
                        const PolygonSet& region) {
  // The region is often a cached departure set: the first intersection reads it in place
  // (an overlay into a new arrangement), so it is never copied.
  PolygonSet running;
  bool first = true;
  for (const CourseCell& c : cells) {
    const PolygonSet& back = scene.sets().goal_back(q.to, c);
    if (!overlap(box_of(first ? region : running), box_of(back))) return PolygonSet();
    if (first)
      running = geometry::intersection(region, back);
    else
      running.intersection(back);
    first = false;
    if (running.is_empty()) return PolygonSet();
  }
  if (first) return region;
  return running;  // moved, where a conditional expression copied it
}

/// The box of `running` and of the goal's slice hull (empty when the slice is).
Box box_with_goal(const PolygonSet& running, const ConvexRing& goal_hull) {
  return goal_hull.empty() ? box_of(running) : merge(box_of(running), box_of(goal_hull));
}

/// The forbidden areas of cell j that may matter for `running` (−1 stands for the obstacles),
/// the shadows most likely to cover running first (the largest overlap of their hulls), so
/// that a heading that fails stops early; the obstacles last. Kept: the landmarks whose outer
/// slice may meet the corridor — hull(running ∪ the goal's slice hull, which holds the goal),
/// grown by a metre for the doubles' rounding: the first-hit argument (see first_hit_set) only
/// involves segments from a point of `running` to a point of the goal — and WBACK(A) ⊕ Q
/// (which holds `running`, inside BACK, and every shadow's source).
struct CellAreas {
  std::vector<int> areas;
  ConvexRing around_running;  ///< hull(running) grown by a metre
};
CellAreas areas_of_cell(const Scene& scene, const LegQuery& q, const std::vector<int>& forbidden,
                        const PolygonSet& running, const CourseCell& c) {
  const ConvexRing& goal = scene.bounds().slice_hull(q.to, c.sensor);  // ⊇ the goal's slice
  const Box box = box_with_goal(running, goal);
  std::vector<Vec2> vertices = plain_vertices(running);
  CellAreas out;
  out.around_running = hull_of_sums({Vec2{0, 0}}, vertices, 1);
  for (const Vec2& v : goal) vertices.push_back(v);
  const ConvexRing corridor = hull_of_sums({Vec2{0, 0}}, vertices, 1);
  const ConvexRing wback_hull = scene.bounds().goal_wback_hull(q.to, c);
  for (int i : forbidden) {
    if (!overlap(scene.bounds().reach_box(i), box)) continue;  // A2D_out ⊇ every slice
    if (clip(corridor, scene.bounds().outer_slice_hull(i, c.sensor)).empty()) continue;
    if (clip(scene.bounds().outer_slice_hull(i, c.sensor), wback_hull).empty()) continue;
    out.areas.push_back(i);
  }
  // The set removed is the same in any order.
  std::vector<double> overlap_area(scene.landmark_count(), 0);
  for (int i : out.areas)
    overlap_area[i] = ring_area(clip(scene.bounds().shadow_hull(i, c), out.around_running));
  std::stable_sort(out.areas.begin(), out.areas.end(),
                   [&](int a, int b) { return overlap_area[a] > overlap_area[b]; });
  if (!scene.obstacles()->is_empty()) out.areas.push_back(-1);
  return out;
}

/// A start inside some O of cell j: met at t = 0 (first_hit_set's case 1). Only O near
/// `running` matters — none whose hull misses running's, grown — and each goes with the
/// margin: O ⊕ Q, built once per landmark and cell (the obstacles near running, dilated here).
/// Every point of `running` in some O ⊕ Q goes, whichever `running` the areas were chosen
/// for, as long as it held this one.
void remove_seen_at_start(const Scene& scene, const CellAreas& cell_areas, const CourseCell& c,
                          PolygonSet& running) {
  for (int i : cell_areas.areas) {
    if (i < 0) {
      const PolygonSet near = geometry::intersection(scene.obstacles().get(), box_set(box_of(running), 1));
      if (!near.is_empty()) running.difference(geometry::dilate_square(near, scene.margin_m()));
    } else if (!clip(scene.bounds().outer_slice_hull(i, c.sensor), cell_areas.around_running).empty()) {
      running.difference(scene.sets().seen_at_start(i, c.sensor).get());
    }
    if (running.is_empty()) return;
  }
}

/// O in front of the goal over cell j (first_hit_set's case 2): its shadow, dilated by the
/// margin, one area at a time (a Minkowski sum distributes over a union), so the work stops
/// once nothing is left. Only the parts of O in a box around `running` and the goal matter
/// (the first-hit segments stay in their hull); a shadow that certainly misses running (hulls
/// apart) would remove nothing.
void remove_shadows(const Scene& scene, const LegQuery& q, const CellAreas& cell_areas, const CourseCell& c,
                    PolygonSet& running) {
  // The goal's slice within its hull, computed in doubles: its exact set is not needed here
  // (a point landmark's would be translated only for its box).
  const ConvexRing& goal = scene.bounds().slice_hull(q.to, c.sensor);
  const Box clip_box = box_with_goal(running, goal).grown(1);
  const registration::HeadingCell cell = scene.grid().courses(c);
  // F ⊕ Q within the box, clipped once for all areas: O ∩ (F ⊕ Q) ∩ box is each front, and
  // F ⊕ Q runs the cone's length behind the goal, far beyond the box (clipping each O to
  // the box first cost a second intersection per shadow). Fetched (and built) when needed.
  std::optional<OuterSet> front_region;
  // running's hull as it shrinks (the areas were chosen for a larger one), grown by a
  // millimetre for its vertices' rounding to doubles (1e-13 m; the shadow's hull holds the
  // margin). Grown by a metre, as the areas' is, it met most shadows that remove nothing:
  // they mostly miss running by about a metre (on the default map's launch region, 2,400 of
  // 4,900 shadows removed nothing; 1,500 now, 1,000 fewer built).
  auto hull_of_running = [&] { return hull_of_sums({Vec2{0, 0}}, plain_vertices(running), 1e-3); };
  ConvexRing around_running = hull_of_running();
  for (int i : cell_areas.areas) {
    if (i >= 0 && clip(scene.bounds().shadow_hull(i, c), around_running).empty()) continue;
    if (!front_region) {
      front_region = scene.sets().front_region_within(q.to, c, clip_box);
      if ((*front_region)->is_empty()) return;  // nothing in front of the goal: no shadow
    }
    const OuterSet front = geometry::intersection(
        i < 0 ? scene.obstacles() : scene.sets().outer_slice(i, c.sensor), *front_region);
    if (front->is_empty()) continue;
    running.difference(weak_backprojection(front, cell, scene.reach(), scene.margin_m()));
    if (running.is_empty()) return;
    around_running = hull_of_running();
  }
}

/// The link path: D = region ∩ ⋂_j G_j without materialising the G_j. Since G_j =
/// BACK_j \ (starts in O_j) \ WBACK(O_front_j), intersect with the BACK_j and remove, cell by
/// cell; stop as soon as nothing is left. The first cell's starts go before the other BACKs:
/// with a wide sonar that empties most headings that fail (a departure point sees other
/// landmarks), and every removal only makes `running` smaller for the steps after it, whose
/// clips and filters then only keep more (all are sound for any `running` that holds the
/// result). Inner: ⋂_j of the inner BACK_j, less outer sets (first_hit_set's claim).
InnerSet link_set(const Scene& scene, const LegQuery& q, const std::vector<CourseCell>& cells,
                  const std::vector<int>& forbidden, const PolygonSet& region,
                  const std::optional<FT>& area_to_beat) {
  PolygonSet running = within_backs(scene, q, {cells.front()}, region);
  // Everything below only removes points from `running`, and the departure set is within
  // it: once its area is at most the one to beat, this heading cannot win.
  auto cannot_win = [&] {
    return running.is_empty() || (area_to_beat && geometry::area(running) <= *area_to_beat);
  };
  if (running.is_empty()) return InnerSet();
  remove_seen_at_start(scene, areas_of_cell(scene, q, forbidden, running, cells.front()), cells.front(),
                       running);
  if (running.is_empty()) return InnerSet();
  if (cells.size() > 1)
    running = within_backs(scene, q, std::vector<CourseCell>(cells.begin() + 1, cells.end()), running);
  if (cannot_win()) return InnerSet();
  for (std::size_t c = 0; c < cells.size(); ++c) {
    const CourseCell& j = cells[c];
    const CellAreas cell_areas = areas_of_cell(scene, q, forbidden, running, j);
    if (c > 0) {
      remove_seen_at_start(scene, cell_areas, j, running);
      if (running.is_empty()) return InnerSet();
    }
    remove_shadows(scene, q, cell_areas, j, running);
    if (cannot_win()) return InnerSet();
  }
  return InnerSet(std::move(running));
}

/// start_sees_a_forbidden_landmark over given cells and forbidden landmarks (see leg.h).
/// Why it is exact: s is interior to the start guard; while the link holds s, link_set
/// removes that O ⊕ Q from it (s lies in box(running), the landmark's reach box holds s by a
/// margin, and O comes within the margin Q ≤ 0.5 m of s, so O's hull meets running's hull
/// grown by a metre and WBACK(goal) ⊕ Q, which holds running ⊕ Q: no filter skips it, unless
/// doubles round hulls that only touch, where keeping O is the caution), and that takes the
/// interior points of O ⊕ Q next to s out of the link; once the link does not hold s, it does
/// not hold the guard.
bool start_sees_a_forbidden_landmark(const Scene& scene, const std::vector<CourseCell>& cells,
                                     const std::vector<int>& forbidden) {
  const Vec2 s = scene.map().start.shape.front();
  const Point p = scene.start_point();
  constexpr double kSlack = 1e-6;  // metres: far above the boxes' rounding
  for (int i : forbidden) {
    const Box& b = scene.bounds().reach_box(i);
    if (!(b.xmin + kSlack < s.x && s.x < b.xmax - kSlack && b.ymin + kSlack < s.y && s.y < b.ymax - kSlack))
      continue;
    for (const CourseCell& c : cells)
      if (scene.sets().seen_at_start(i, c.sensor)->oriented_side(p) != CGAL::ON_NEGATIVE_SIDE) return true;
  }
  return false;
}

/// The leg box: every trajectory point before the goal's detection lies on a segment from a
/// departure point to a point of the goal's slices, so within the hull of the departure
/// region and the goal's A2D_out — inside this box. Landmarks and obstacles that stay outside
/// it can never be met first. `whole_domain`: a leg from the start over the whole domain (for
/// the layers of a figure).
Box leg_box(const Scene& scene, const LegQuery& q, bool whole_domain) {
  const Box to_box = scene.bounds().reach_box(q.to);
  if (q.from) return merge(scene.bounds().reach_box(*q.from), to_box);
  if (q.launch_box) return merge(*q.launch_box, to_box);
  if (whole_domain) return scene.domain();
  return merge(scene.start_box(), to_box);
}

}  // namespace

bool start_sees_a_forbidden_landmark(const Scene& scene, const LegQuery& q) {
  if (q.from || q.launch_box)
    throw InternalError("start_sees_a_forbidden_landmark is for legs from the start");
  return start_sees_a_forbidden_landmark(
      scene, scene.grid().course_cells(q.cell),
      scene.bounds().leg_forbidden(std::nullopt, q.to, leg_box(scene, q, false)));
}

LegLink leg_link(const Scene& scene, const LegQuery& q, const std::optional<FT>& area_to_beat) {
  LegLink out;
  const std::vector<CourseCell> cells = scene.grid().course_cells(q.cell);
  const double r = q.relocation_error_m;
  out.forbidden_landmarks = scene.bounds().leg_forbidden(q.from, q.to, leg_box(scene, q, false));
  // A reference into the SetCache (no trimming happens during a leg).
  const InnerSet* dep = nullptr;
  if (q.from) {
    dep = &scene.sets().departure(*q.from, q.cell, q.method);
    if ((*dep)->is_empty()) return out;
  }
  // Work inside the departure set (or around the start). With a relocation error, BACKF is
  // needed a little beyond Dep to be eroded (r plus a metre).
  // No link, or none larger than the one to beat (the departure set lies in the link).
  const double bound = link_area_bound_less_starts(scene, q, out.forbidden_landmarks);
  if (bound <= 0 || (area_to_beat && *area_to_beat >= FT(bound * (1 + 1e-9)))) return out;
  if (!q.from && !q.launch_box && start_sees_a_forbidden_landmark(scene, cells, out.forbidden_landmarks))
    return out;
  PolygonSet box_region;
  if (q.launch_box)
    box_region = box_set(*q.launch_box, 0);
  else if (!q.from)
    box_region = box_set(scene.start_box(), 1);
  else if (r > 0)
    box_region = box_set(box_of(*dep), r + 1);
  const PolygonSet& region = q.from && r <= 0 ? dep->get() : box_region;
  InnerSet link = link_set(scene, q, cells, out.forbidden_landmarks, region, area_to_beat);
  if (q.from) {
    // erode_inner keeps less than the true erosion by the relocation disk: still inner.
    InnerSet d = r > 0 ? geometry::intersection(*dep, InnerSet(geometry::erode_inner(link, r, scene.tol_m())))
                       : std::move(link);
    // A guarantee is read a margin inside its exact set, never on its boundary.
    out.departure = geometry::erode_square(d, scene.margin_m());
    return out;
  }
  out.backf = std::move(link);
  // Never on BACKF's boundary: the start grown by the margin must lie in it.
  out.start_inside = geometry::is_subset(scene.start_guard(), out.backf);
  return out;
}

InnerSet launch_cell_link(const Scene& scene, int to, const CourseCell& cell, const Box& launch_box) {
  LegQuery q;
  q.to = to;
  q.launch_box = launch_box;
  const std::vector<int>& forbidden =
      scene.bounds().leg_forbidden(std::nullopt, to, leg_box(scene, q, false));
  // The steps of link_set for one cell. Its filters keep every area that may meet `running`,
  // and running here holds what it is for any cone with this cell, so the set is the same.
  PolygonSet running = within_backs(scene, q, {cell}, box_set(launch_box, 0));
  if (running.is_empty()) return InnerSet();
  const CellAreas areas = areas_of_cell(scene, q, forbidden, running, cell);
  // The shadows before the starts seen at t = 0: the same set (what is removed is removed in
  // any order), 2 % faster on the default map's launch (one thread, five runs each way).
  remove_shadows(scene, q, areas, cell, running);
  if (running.is_empty()) return InnerSet();
  remove_seen_at_start(scene, areas, cell, running);
  return InnerSet(std::move(running));
}

LegLayers leg_layers(const Scene& scene, const LegQuery& q) {
  LegLayers out;
  const HeadingGrid& grid = scene.grid();
  const std::vector<CourseCell> cells = grid.course_cells(q.cell);
  const double r = q.relocation_error_m;
  const Box box = leg_box(scene, q, true);
  out.forbidden_landmarks = scene.bounds().leg_forbidden(q.from, q.to, box);
  if (q.from) {
    out.dep = scene.sets().departure(*q.from, q.cell, q.method);
    if (out.dep->is_empty()) return out;
  }
  // The full G_j within the leg box.
  const PolygonSet region_box = box_set(box, r + 1);
  PolygonSet running = region_box;
  bool first_cell = true;
  for (const CourseCell& j : cells) {
    const registration::HeadingCell cell = grid.courses(j);
    const InnerSet& goal = scene.sets().slice(q.to, j.sensor).inner;
    const OuterSet o_out = forbidden_in(scene, out.forbidden_landmarks, j, box);
    running = geometry::intersection(running,
                                     first_hit_set(goal, o_out, cell, scene.reach(), scene.margin_m()).get());
    const InnerSet back = geometry::clipped(strong_backprojection(goal, cell, scene.reach()), region_box);
    out.back = first_cell ? back : geometry::intersection(out.back, back);
    const OuterSet front =
        geometry::intersection(o_out, front_region(goal, cell, scene.reach(), scene.margin_m()));
    out.wback = geometry::join(
        out.wback,
        geometry::clipped(weak_backprojection(front, cell, scene.reach(), scene.margin_m()), region_box));
    out.forbidden = geometry::join(out.forbidden, o_out);
    first_cell = false;
  }
  out.backf = InnerSet(std::move(running));  // ⋂_j of inner G_j within the exact box
  if (q.from) {
    const InnerSet target = r > 0 ? InnerSet(geometry::erode_inner(out.backf, r, scene.tol_m())) : out.backf;
    out.departure = geometry::erode_square(geometry::intersection(out.dep, target), scene.margin_m());
  } else {
    out.start_inside = geometry::is_subset(scene.start_guard(), out.backf);
  }
  return out;
}

}  // namespace revisit::motion
