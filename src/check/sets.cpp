// The sets of `revisit pave` / `revisit check`, as references and as polygon pairs (see sets.h).
#include "revisit/check/sets.h"

#include <gmpxx.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <memory>

#include "revisit/core/error.h"
#include "revisit/core/units.h"
#include "revisit/geometry/polygon_ops.h"
#include "revisit/geometry/sided_ops.h"
#include "revisit/interval/box_tests.h"
#include "revisit/interval/ray_tests.h"
#include "revisit/motion/backprojection.h"
#include "revisit/motion/headings.h"
#include "revisit/motion/leg.h"
#include "revisit/registration/registration.h"
#include "revisit/sensor/visibility.h"

namespace revisit::check {

namespace {

using interval::Box;
using interval::BoxSet;
using interval::BoxTest;
using interval::Quantifier;

// Margin (metres) around the sets' bounds in the paving domain, so the paving shows a ring
// of Outside boxes; for back/wback/backf it also covers the leg region's 1 m margin.
constexpr double kMargin = 2;

const char* const kFewDecimals = "give a heading and a cell width with few decimals (e.g. 30, 148.75, 2.5)";

// The double equal to the rational q; throws when there is none (the box tests take exact
// doubles, and rounding an angle would make the reference check a different set).
double exact_double(const mpq_class& q, const std::string& what) {
  const double d = q.get_d();
  if (mpq_class(d) != q)
    throw Error(what + " (" + std::to_string(d) + " deg) is not an exact double; " + kFewDecimals);
  return d;
}

// The internal angle of the query's heading as an exact double (see exact_double).
double exact_internal_deg(const mpq_class& theta) {
  const double d = theta.get_d();
  if (mpq_class(d) != theta)
    throw Error(Parameter{"heading_deg"}, "as an internal angle (" + std::to_string(d) +
                                              " deg) is not an exact double; " + kFewDecimals);
  return d;
}

Box enlarged(const Box& b, double m) { return {b.xmin - m, b.xmax + m, b.ymin - m, b.ymax + m}; }

interval::HeadingCell to_interval_cell(const registration::HeadingCell& c) {
  return {exact_double(c.lo_deg, "heading cell start"), exact_double(c.hi_deg, "heading cell end")};
}

// The grid and the commanded cell of a motion set (like revisit backproject: the cell whose
// commanded heading is nearest the given heading).
struct Leg {
  motion::Problem problem;
  long k;
};

Leg leg_of(const Map& map, const SetQuery& q) {
  motion::Problem problem(map, {q.cell_deg, q.tol_m});
  const long k = problem.nearest_cell(q.heading_deg);
  return {std::move(problem), k};
}

// A number for descriptions: up to 10 significant digits, no trailing zeros.
std::string num(double v) {
  char buf[48];
  std::snprintf(buf, sizeof buf, "%.10g", v);
  return buf;
}

void require(const std::string& value, const char* parameter, SetKind kind) {
  if (value.empty()) throw Error(Parameter{parameter}, "required for the set " + set_kind_name(kind));
}

}  // namespace

SetKind parse_set_kind(const std::string& name) {
  for (SetKind k :
       {SetKind::Visibility, SetKind::Regmap, SetKind::A2d, SetKind::Back, SetKind::Wback, SetKind::Backf})
    if (set_kind_name(k) == name) return k;
  throw Error(Parameter{"kind"},
              "unknown set '" + name + "'; use visibility, regmap, a2d, back, wback or backf");
}

std::string set_kind_name(SetKind kind) {
  switch (kind) {
    case SetKind::Visibility:
      return "visibility";
    case SetKind::Regmap:
      return "regmap";
    case SetKind::A2d:
      return "a2d";
    case SetKind::Back:
      return "back";
    case SetKind::Wback:
      return "wback";
    case SetKind::Backf:
      return "backf";
  }
  return "?";
}

SetProblem build_references(const Map& map, const SetQuery& q) {
  SetProblem p;
  p.query = q;
  const Sensor& s = map.sensor;
  switch (q.kind) {
    case SetKind::Visibility: {
      // V of eq. 3 at the pose (0, 0, θ): the paper's Fig. 2 at the local origin.
      const mpq_class theta = internal_angle_deg(q.heading_deg);
      p.theta_deg = exact_internal_deg(theta);
      p.heading_deg = q.heading_deg;
      p.description = "visibility area V at pose (0, 0), heading " + num(q.heading_deg) + " deg";
      p.references.push_back({"V", interval::visibility(s, {0, 0, p.theta_deg})});
      const double r = s.range_max_m + kMargin;
      p.domain = {-r, r, -r, r};
      return p;
    }
    case SetKind::Regmap: {
      require(q.landmark, "landmark", q.kind);
      const Landmark& l = map.landmark(q.landmark);
      const mpq_class theta = internal_angle_deg(q.heading_deg);
      const mpq_class w = motion::exact_cell_width(q.cell_deg, false);
      p.theta_deg = exact_internal_deg(theta);
      p.heading_deg = q.heading_deg;
      const interval::HeadingCell cell{exact_double(theta - w / 2, "heading cell start"),
                                       exact_double(theta + w / 2, "heading cell end")};
      p.cells = {cell};
      p.description = "registration slice of " + l.id + " over the heading cell " + num(q.heading_deg) +
                      " +/- " + num(q.cell_deg / 2) + " deg";
      // Two references, both between the polygons: P_in (seen at every heading of the cell)
      // tests the inner polygon tightly, P_out (at some heading) the outer one.
      p.references.push_back({"P_in", interval::slice(s, l, cell, Quantifier::ForAll)});
      p.references.push_back({"P_out", interval::slice(s, l, cell, Quantifier::Exists)});
      p.domain = enlarged(interval::slice_bounds(s, l), kMargin);
      return p;
    }
    case SetKind::A2d: {
      require(q.landmark, "landmark", q.kind);
      const Landmark& l = map.landmark(q.landmark);
      p.description = "A2D (range-only registration map) of " + l.id;
      p.references.push_back({"A2D", interval::a2d(s, l)});
      p.domain = enlarged(interval::slice_bounds(s, l), kMargin);
      return p;
    }
    case SetKind::Back:
    case SetKind::Wback:
    case SetKind::Backf:
      break;
  }

  require(q.to, "to", q.kind);
  const Leg leg = leg_of(map, q);
  const motion::Scene scene(leg.problem);
  const int to = scene.index_of(q.to);
  int from = -1;
  if (q.kind == SetKind::Backf && !q.from.empty()) {
    from = scene.index_of(q.from);
    if (from == to)
      throw Error(Parameter{"from"}, "names the goal landmark '" + q.to + "' itself; give another one");
  }
  const mpq_class commanded = leg.problem.grid().commanded_deg(leg.k);
  p.theta_deg = exact_double(commanded, "commanded heading");
  p.heading_deg = heading_deg_from_internal(commanded);
  p.reach_m = scene.reach().length_m;
  p.domain = enlarged(scene.domain(), kMargin);

  const Landmark& goal = scene.landmark(to);
  const Box goal_bounds = interval::slice_bounds(s, goal);
  std::vector<BoxTest> per_cell;
  // The definition the polygons approximate, per course cell of the grid: its courses, and the
  // headings the sonar may have on them (in a current, the cell widened by the drift angle in
  // whole cells, within the cone: motion::HeadingGrid::course_cells).
  for (const motion::CourseCell& c : leg.problem.grid().course_cells(leg.k)) {
    const interval::HeadingCell cell = to_interval_cell(leg.problem.grid().courses(c));
    const interval::HeadingCell headings = to_interval_cell(leg.problem.grid().span(c.sensor));
    p.cells.push_back(cell);
    if (q.kind == SetKind::Wback) {
      // Positions from which some course of the cell may detect the goal: WBACK of P_out.
      const BoxSet may_see{interval::slice(s, goal, headings, Quantifier::Exists), goal_bounds};
      per_cell.push_back(interval::weak_backprojection(may_see, cell, p.reach_m));
      continue;
    }
    // The goal A_j = P_in(goal, H_j): positions that see it at every heading the sonar may have
    // on a course of the cell.
    const BoxSet sees{interval::slice(s, goal, headings, Quantifier::ForAll), goal_bounds};
    if (q.kind == SetKind::Back) {
      per_cell.push_back(interval::strong_backprojection(sees, cell, p.reach_m));
      continue;
    }
    // O_j: every other landmark's P_out over the cell (all of them, not only the nearby
    // ones the polygon code keeps: the definition has no "nearby") and the obstacles.
    std::vector<BoxSet> forbidden;
    for (int i = 0; i < scene.landmark_count(); ++i) {
      if (i == to || i == from) continue;
      const Landmark& l = scene.landmark(i);
      forbidden.push_back(
          {interval::slice(s, l, headings, Quantifier::Exists), interval::slice_bounds(s, l)});
    }
    for (const Obstacle& o : map.obstacles) forbidden.push_back(interval::polygon_set(o.polygon));
    per_cell.push_back(interval::first_hit_set(sees, interval::union_of(forbidden), cell, p.reach_m));
  }
  const std::string cone =
      std::to_string(p.cells.size()) + " course cells of " + num(q.cell_deg) + " deg, rays of " +
      num(std::round(p.reach_m * 10) / 10) + " m" +
      (map.motion.current_mps > 0 ? ", a current of " + num(map.motion.current_mps) + " m/s" : "");
  const std::string heading = " at commanded heading " + num(p.heading_deg) + " deg (" + cone + ")";
  switch (q.kind) {
    case SetKind::Back:
      p.description = "BACK of " + goal.id + heading;
      p.references.push_back({"BACK", interval::all_of(per_cell)});
      break;
    case SetKind::Wback:
      p.description = "WBACK of " + goal.id + "'s outer slices" + heading;
      p.references.push_back({"WBACK", interval::any_of(per_cell)});
      break;
    default:
      p.description =
          "BACKF of " + goal.id + " from " + (from >= 0 ? scene.landmark(from).id : "the start") + heading;
      p.references.push_back({"BACKF", interval::all_of(per_cell)});
      break;
  }
  return p;
}

InOut<PolygonSet> build_polygons(const Map& map, const SetProblem& p) {
  const SetQuery& q = p.query;
  const Sensor& s = map.sensor;
  const double tol_m = q.tol_m.value_or(motion::default_tol_m(s));
  switch (q.kind) {
    case SetKind::Visibility:
      return sensor::visibility_area(s, Point(0, 0), mpq_class(p.theta_deg), tol_m);
    case SetKind::Regmap: {
      const registration::HeadingCell cell{mpq_class(p.cells[0].theta_a_deg),
                                           mpq_class(p.cells[0].theta_b_deg)};
      return registration::registration_slice(s, map.landmark(q.landmark), cell, tol_m);
    }
    case SetKind::A2d:
      return registration::projection_2d(s, map.landmark(q.landmark), tol_m);
    default:
      break;
  }
  const Leg leg = leg_of(map, q);
  const motion::Scene scene(leg.problem);
  const int to = scene.index_of(q.to);
  const std::vector<motion::CourseCell> cells = leg.problem.grid().course_cells(leg.k);
  // Both sides are clipped to the paving domain: inner ∩ D ⊆ X ∩ D ⊆ outer ∩ D is what a
  // paving of D can check, and the areas then compare like with like (a WBACK or BACK with
  // rays of 2·diam(D) reaches far outside D).
  const PolygonSet domain(
      geometry::box_polygon(FT(p.domain.xmin), FT(p.domain.ymin), FT(p.domain.xmax), FT(p.domain.ymax)));
  InOut<PolygonSet> pair;
  if (q.kind == SetKind::Wback) {
    // Outer: WBACK of the goal's outer slices (widened cones). Inner: BACK of its inner
    // slices — every point of BACK(A_in) reaches A_in ⊆ P_in ⊆ P_out in every direction.
    std::vector<PolygonSet> outer, inner;
    for (const motion::CourseCell& c : cells) {
      const registration::HeadingCell cell = leg.problem.grid().courses(c);
      const InOut<PolygonSet>& slice = scene.sets().slice(to, c.sensor);
      outer.push_back(motion::weak_backprojection(slice.outer, cell, scene.reach()));
      inner.push_back(motion::strong_backprojection(slice.inner, cell, scene.reach()));
    }
    pair.outer = OuterSet(geometry::intersection(geometry::join_all(outer), domain));
    pair.inner = InnerSet(geometry::intersection(geometry::join_all(inner), domain));
    return pair;
  }
  // Back / backf: the inner side is leg_layers' (the sets revisit backproject shows); the
  // polygon code certifies them only from inside, so the outer side is the loose but
  // certified ⋂_j WBACK(A_out_j, Θ_j): a point of BACK reaches A_j ⊆ A_out_j in direction φa.
  motion::LegQuery lq;
  lq.to = to;
  lq.cell = leg.k;
  if (q.kind == SetKind::Backf && !q.from.empty()) lq.from = scene.index_of(q.from);
  const motion::LegLayers sets = motion::leg_layers(scene, lq);
  pair.inner = geometry::clipped(q.kind == SetKind::Back ? sets.back : sets.backf, domain);
  PolygonSet outer = domain;
  for (const motion::CourseCell& c : cells)
    outer.intersection(motion::weak_backprojection(scene.sets().slice(to, c.sensor).outer,
                                                   leg.problem.grid().courses(c), scene.reach()));
  pair.outer = OuterSet(std::move(outer));
  return pair;
}

std::string set_help() {
  return "Sets (--set), each both as certified polygons (inner, outer) and as a paving from its definition:\n"
         "  visibility  V of eq. 3 at the pose (0, 0) with heading --heading-deg (the paper's Fig. 2).\n"
         "  regmap      registration slice of --landmark over the cell --heading-deg +/- --cell-deg/2 (as\n"
         "              `revisit regmap`). Two references: P_in (seen at EVERY heading of the cell) and\n"
         "              P_out (at SOME heading); inner <= P_in <= P_out <= outer.\n"
         "  a2d         A2D of --landmark: positions within [Rmin, Rmax] of it (range only, any heading).\n"
         "  back        BACK of --to at the commanded heading of the --cell-deg grid nearest --heading-deg\n"
         "              (as `revisit backproject`): positions from which every course of every\n"
         "              cone cell reaches the goal's P_in of that cell within the reach.\n"
         "  wback       union over the cone cells of WBACK(P_out(--to, cell), cell): positions from which "
         "some\n"
         "              course may detect the goal. Polygons: outer = WBACK of the outer slices, inner = "
         "BACK of\n"
         "              the inner slices.\n"
         "  backf       BACKF of --to (from --from, default the start): every course reaches the goal's "
         "P_in\n"
         "              and detects no other landmark (P_out, all of them) nor obstacle before it.\n"
         "              back/backf polygons: inner from motion::leg_layers; outer = intersection of the\n"
         "              cells' WBACK of the goal's outer slices (loose: the polygon side is inner-only).\n"
         "  Paving domain: bounds of the slices + 2 m (visibility: Rmax + 2 m around the origin; back,\n"
         "  wback, backf: the map's working domain + 2 m).\n";
}

}  // namespace revisit::check
