#include "set_options.h"

#include <cctype>
#include <cmath>

#include "common.h"
#include "revisit/core/error.h"

namespace revisit::cli {

void add_set_options(CLI::App* sub, SetOptions& o) {
  sub->add_option("map", o.map, "map file (JSON, DESIGN.md section 6)")->required();
  sub->add_option("--set", o.set, "visibility | regmap | a2d | back | wback | backf (see below)")->required();
  sub->add_option("--landmark", o.landmark, "landmark id (regmap, a2d)");
  sub->add_option("--to", o.to, "goal landmark id (back, wback, backf)");
  sub->add_option("--from", o.from, "departure landmark id (backf; default: the start)");
  sub->add_option("--heading-deg", o.heading_deg, "heading, degrees clockwise from North")
      ->capture_default_str();
  sub->add_option("--cell-deg", o.cell_deg, "heading cell width, degrees")->capture_default_str();
}

check::SetQuery to_query(const SetOptions& o) {
  check::SetQuery q;
  q.kind = check::parse_set_kind(o.set);
  const bool leg =
      q.kind == check::SetKind::Back || q.kind == check::SetKind::Wback || q.kind == check::SetKind::Backf;
  const bool landmark = q.kind == check::SetKind::Regmap || q.kind == check::SetKind::A2d;
  // A flag the set does not use is a mistake worth telling, not a silent no-op.
  if (!landmark && !o.landmark.empty())
    throw Error("--landmark: not used by --set " + o.set + (leg ? " (use --to)" : ""));
  if (!leg && !o.to.empty())
    throw Error("--to: not used by --set " + o.set + (landmark ? " (use --landmark)" : ""));
  if (q.kind != check::SetKind::Backf && !o.from.empty()) throw Error("--from: only used by --set backf");
  q.landmark = o.landmark;
  q.to = o.to;
  q.from = o.from;
  q.heading_deg = o.heading_deg;
  q.cell_deg = o.cell_deg;
  if (o.tol_m) motion::check_tol_m(*o.tol_m);
  q.tol_m = o.tol_m;
  return q;
}

double checked_eps(double eps) {
  if (!std::isfinite(eps) || !(eps > 0))
    throw Error("--eps: must be a positive number of metres (got " + fixed(eps) + ")");
  if (eps < 1e-3)
    throw Error("--eps: must be at least 0.001 metres (got " + shortest(eps) +
                "); the boundary boxes of a paving number about perimeter / eps, and below 1 mm a paving "
                "takes hours and gigabytes; pave coarser (0.01 to 0.5 m)");
  return eps;
}

std::string paving_stem(const check::SetProblem& p, const check::Reference& r) {
  std::string stem = "paving-" + check::set_kind_name(p.query.kind);
  if (p.references.size() > 1) {
    stem += "-";
    for (char c : r.name) stem += static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  }
  return stem;
}

namespace {

PlainPolygonSet boxes_as_polygons(const std::vector<interval::Box>& boxes) {
  PlainPolygonSet set;
  set.reserve(boxes.size());
  for (const interval::Box& b : boxes) {
    if (!(b.xmin < b.xmax && b.ymin < b.ymax)) continue;  // no area: nothing to draw
    set.push_back({{{b.xmin, b.ymin}, {b.xmax, b.ymin}, {b.xmax, b.ymax}, {b.xmin, b.ymax}}, {}});
  }
  return set;
}

const io::layers::Style kInside = paint("#d3d3d3", "#9a9a9a", 0.2, 1);
const io::layers::Style kUnknown = paint("#696969", "#4a4a4a", 0.2, 1);
const io::layers::Style kOutside = paint("#ffffff", "#cfcfcf", 0.2, 1);

}  // namespace

void add_paving_features(io::layers::FeatureCollection& layers, const interval::Paving& paving,
                         const std::string& set, const std::string& reference, double eps) {
  for (const auto& [label, boxes] : {std::pair{"in", &paving.inside}, std::pair{"out", &paving.outside},
                                     std::pair{"boundary", &paving.unknown}})
    layers.add_polygon_set(boxes_as_polygons(*boxes), {{"layer", "paving"},
                                                       {"label", label},
                                                       {"set", set},
                                                       {"reference", reference},
                                                       {"eps_m", eps},
                                                       {"boxes", boxes->size()}});
}

void draw_paving(io::layers::SvgFigure& fig, const interval::Paving& paving) {
  // Outside boxes are white on white: only their thin outlines show the bisection.
  fig.add_polygon_set(boxes_as_polygons(paving.outside), kOutside);
  fig.add_polygon_set(boxes_as_polygons(paving.inside), kInside);
  fig.add_polygon_set(boxes_as_polygons(paving.unknown), kUnknown);
}

void add_paving_legend(io::layers::SvgFigure& fig) {
  fig.add_legend_entry(kInside, "Inside: proven in the set");
  fig.add_legend_entry(kUnknown, "Unknown (boundary): undecided at eps");
  fig.add_legend_entry(kOutside, "Outside: proven disjoint from the set");
}

}  // namespace revisit::cli
