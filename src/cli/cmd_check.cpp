// revisit check: the certified polygons of a set against a paving of it — ours, from the
// definitions (interval module), or a box-list file from another tool (DESIGN.md §4).
// Exit 0 when they agree, 1 on any contradiction (listed), 2 on bad input.
#include <algorithm>
#include <chrono>
#include <iostream>

#include "commands.h"
#include "common.h"
#include "revisit/check/crosscheck.h"
#include "revisit/check/sets.h"
#include "revisit/core/error.h"
#include "revisit/geometry/polygon_ops.h"
#include "revisit/interval/paver.h"
#include "revisit/io/files/output.h"
#include "revisit/io/map/map_reader.h"
#include "set_options.h"

namespace revisit::cli {
namespace {

struct CheckOptions {
  SetOptions set;
  std::string paving;
};

double seconds_since(std::chrono::steady_clock::time_point start) {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
}

std::string box_text(const interval::Box& b) {
  return "[" + fixed(b.xmin, 4) + ", " + fixed(b.xmax, 4) + "] x [" + fixed(b.ymin, 4) + ", " +
         fixed(b.ymax, 4) + "]";
}

// Does the paving cover X_in? (bounding boxes in doubles: a warning only)
bool covers(const std::vector<interval::Box>& all, const PolygonSet& inner) {
  const auto b = geometry::bounding_box(inner);
  if (!b || all.empty()) return true;
  interval::Box hull = all.front();
  for (const interval::Box& x : all) {
    hull.xmin = std::min(hull.xmin, x.xmin);
    hull.xmax = std::max(hull.xmax, x.xmax);
    hull.ymin = std::min(hull.ymin, x.ymin);
    hull.ymax = std::max(hull.ymax, x.ymax);
  }
  return hull.xmin <= (*b).xmin && (*b).xmax <= hull.xmax && hull.ymin <= (*b).ymin && (*b).ymax <= hull.ymax;
}

using Pavings = std::vector<std::pair<std::string, interval::Paving>>;

/// The polygons against each paving, printed: the number of contradictions (X_in not in X_out
/// counts one), each also added to `shown`.
std::size_t cross_check_all(const InOut<PolygonSet>& pair, const Pavings& pavings,
                            std::vector<check::Contradiction>& shown) {
  std::size_t problems = 0;
  for (const auto& [name, paving] : pavings) {
    const check::CrossCheck c = check::cross_check(pair, paving);
    std::cout << "  against " << name << ": " << paving.inside.size() << " in, " << paving.outside.size()
              << " out, " << paving.unknown.size() << " boundary boxes\n"
              << "    area X_in " << fixed(c.inner_area_m2) << " m2, X_out " << fixed(c.outer_area_m2)
              << " m2, paving Inside " << fixed(c.inside_area_m2) << " m2, Inside+Unknown "
              << fixed(c.inside_or_unknown_area_m2) << " m2\n"
              << "    bands: polygons (X_out - X_in) " << fixed(c.outer_area_m2 - c.inner_area_m2)
              << " m2, paving Unknown " << fixed(c.inside_or_unknown_area_m2 - c.inside_area_m2) << " m2\n";
    std::vector<interval::Box> all = paving.inside;
    all.insert(all.end(), paving.outside.begin(), paving.outside.end());
    all.insert(all.end(), paving.unknown.begin(), paving.unknown.end());
    if (!covers(all, pair.inner))
      std::cout << "    warning: X_in reaches beyond the paved boxes (not checked there)\n";
    if (!c.inner_in_outer) {
      std::cout << "    CONTRADICTION: X_in is not contained in X_out\n";
      ++problems;
    }
    for (std::size_t i = 0; i < c.contradictions.size(); ++i) {
      const check::Contradiction& k = c.contradictions[i];
      if (i < 50)
        std::cout << "    CONTRADICTION: " << check::describe(k.violation) << ": " << box_text(k.box)
                  << " (area " << fixed(k.area_m2, 6) << " m2)\n";
      shown.push_back(k);
    }
    if (c.contradictions.size() > 50)
      std::cout << "    ... " << c.contradictions.size() - 50 << " more contradictions\n";
    problems += c.contradictions.size();
  }
  return problems;
}

/// check.local.geojson, check.svg and (with our pavings) each paving as a box list.
void write_check(io::files::OutputDir& out, const Map& map, const check::SetProblem& problem,
                 const InOut<PolygonSet>& pair, const Pavings& pavings,
                 const std::vector<check::Contradiction>& shown, double eps, bool external) {
  const std::string kind = check::set_kind_name(problem.query.kind);
  io::layers::FeatureCollection layers;
  layers.set_name("check " + kind);
  if (map.origin) layers.set_origin(*map.origin);
  layers.add_polygon_set(geometry::to_plain(pair.inner), {{"layer", kind}, {"side", "inner"}});
  layers.add_polygon_set(geometry::to_plain(pair.outer), {{"layer", kind}, {"side", "outer"}});
  for (const auto& [name, paving] : pavings) add_paving_features(layers, paving, kind, name, eps);
  PlainPolygonSet bad;
  for (const check::Contradiction& k : shown)
    bad.push_back({{{k.box.xmin, k.box.ymin},
                    {k.box.xmax, k.box.ymin},
                    {k.box.xmax, k.box.ymax},
                    {k.box.xmin, k.box.ymax}},
                   {}});
  layers.add_polygon_set(bad, {{"layer", "paving"}, {"label", "contradiction"}});
  out.write("check.local.geojson", layers.to_string());
  const auto& d = problem.domain;
  io::layers::SvgFigure fig(d);
  fig.set_title("Check of " + problem.description + " against " + pavings.front().first);
  draw_paving(fig, pavings.front().second);
  const io::layers::Style inner = paint("none", "#1f5fbf", 1.2, 1), outer = paint("none", "#2ca02c", 1.2, 1);
  const io::layers::Style red = paint("#d62728", "#8c1a1b", 1, 0.8);
  fig.add_polygon_set(geometry::to_plain(pair.outer), outer);
  fig.add_polygon_set(geometry::to_plain(pair.inner), inner);
  fig.add_polygon_set(bad, red);
  for (const Landmark& l : map.landmarks) draw_landmark(fig, l, "#d62728", true);
  draw_landmark(fig, map.target(), "#d62728", true);
  add_paving_legend(fig);
  fig.add_legend_entry(inner, "X_in (inner polygon)");
  fig.add_legend_entry(outer, "X_out (outer polygon)");
  fig.add_legend_entry(red, "contradictions");
  fig.add_scale_bar();
  out.write("check.svg", fig.to_string());
  if (!external)
    for (std::size_t i = 0; i < problem.references.size(); ++i)
      out.write(paving_stem(problem, problem.references[i]) + ".txt",
                check::format_paving(pavings[i].second, "revisit check: " + problem.description +
                                                            "\nreference " + problem.references[i].name +
                                                            ", eps " + fixed(eps, 6) + " m"));
}

int run_check(const CheckOptions& o) {
  const Map map = io::map::read_map(o.set.map);
  const bool external = !o.paving.empty();
  const double eps = external ? 0 : checked_eps(o.set.eps);
  const check::SetProblem problem = check::build_references(map, to_query(o.set));
  // Read the file before the slow polygons: a malformed file fails fast.
  Pavings pavings;
  if (external) pavings.emplace_back("file " + o.paving, check::read_paving(o.paving));

  // The output folder is probed before the work, like every command's.
  std::optional<io::files::OutputDir> out;
  if (!o.set.out.empty())
    out.emplace(o.set.out, std::vector<std::string>{"check.local.geojson", "check.svg"});

  std::cout << "check " << problem.description << " (tol "
            << o.set.tol_m.value_or(motion::default_tol_m(map.sensor)) << " m)\n";
  auto start = std::chrono::steady_clock::now();
  std::cerr << "revisit: computing the polygons ...\n";
  const InOut<PolygonSet> pair = check::build_polygons(map, problem);
  std::cout << "  polygons: " << fixed(seconds_since(start), 3) << " s\n";
  if (!external) {
    for (const check::Reference& ref : problem.references) {
      std::cerr << "revisit: paving " << ref.name << " ...\n";
      start = std::chrono::steady_clock::now();
      pavings.emplace_back(ref.name, interval::pave(problem.domain, eps, ref.test));
      std::cout << "  paving " << ref.name << " (eps " << eps << " m): " << fixed(seconds_since(start), 3)
                << " s\n";
    }
  }

  std::vector<check::Contradiction> shown;
  const std::size_t problems = cross_check_all(pair, pavings, shown);
  if (out) {
    write_check(*out, map, problem, pair, pavings, shown, eps, external);
    out->commit();
    std::cout << "wrote " << out->final_path("check.svg").string() << ", "
              << out->final_path("check.local.geojson").string() << "\n";
  }
  std::cout << (problems == 0 ? "agreement: no contradiction\n"
                              : "FAILED: " + std::to_string(problems) + " contradiction(s)\n");
  return problems == 0 ? 0 : 1;
}

}  // namespace

void add_check(CLI::App& app, Runner& run) {
  auto o = std::make_shared<CheckOptions>();
  CLI::App* sub = app.add_subcommand(
      "check", "Cross-check a set's certified polygons against a paving (ours, or --paving FILE)");
  add_set_options(sub, o->set);
  sub->add_option("--eps", o->set.eps, "paving resolution, metres (required without --paving)");
  sub->add_option("--paving", o->paving,
                  "box-list file `xmin xmax ymin ymax in|out|boundary` to check instead");
  sub->add_option("--tol-m", o->set.tol_m, kTolHelp);
  sub->add_option("--out", o->set.out, "also write check.svg, check.local.geojson and our pavings here");
  sub->footer(check::set_help() +
              "Exit status: 0 agreement, 1 contradiction (each listed with its box), 2 bad input.\n");
  sub->callback([&run, o] { run = [o] { return run_check(*o); }; });
}

}  // namespace revisit::cli
