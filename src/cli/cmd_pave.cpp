// revisit pave: a SIVIA paving of one set from its definition (interval module), as SVG in
// the paper's colours, GeoJSON and box-list files (DESIGN.md §4).
#include <chrono>
#include <cstdio>
#include <iostream>

#include "commands.h"
#include "common.h"
#include "revisit/check/crosscheck.h"
#include "revisit/check/sets.h"
#include "revisit/core/error.h"
#include "revisit/interval/paver.h"
#include "revisit/io/files/output.h"
#include "revisit/io/map/map_reader.h"
#include "set_options.h"

namespace revisit::cli {
namespace {

int run_pave(SetOptions o, bool quiet) {
  const Map map = io::map::read_map(o.map);
  const double eps = checked_eps(o.eps);
  const check::SetProblem problem = check::build_references(map, to_query(o));
  std::vector<std::string> outputs{"paving.local.geojson"};
  for (const check::Reference& ref : problem.references)
    for (const char* ext : {".txt", ".svg"}) outputs.push_back(paving_stem(problem, ref) + ext);
  io::files::OutputDir out(o.out, outputs);
  std::cout << "pave " << problem.description << "\n  domain [" << fixed(problem.domain.xmin) << ", "
            << fixed(problem.domain.xmax) << "] x [" << fixed(problem.domain.ymin) << ", "
            << fixed(problem.domain.ymax) << "] m, eps " << eps << " m\n";

  io::layers::FeatureCollection layers;
  layers.set_name("paving " + check::set_kind_name(problem.query.kind));
  if (map.origin) layers.set_origin(*map.origin);
  std::vector<std::string> written;
  for (const check::Reference& ref : problem.references) {
    std::cerr << "revisit: paving " << ref.name << " ...\n";
    const auto start = std::chrono::steady_clock::now();
    const std::string name = ref.name;
    Progress progress(quiet);
    const interval::Paving paving =
        interval::pave(problem.domain, eps, ref.test, [&](double settled, long tests, double s) {
          // Depth first, so the settled share grows unevenly: the time left is a rough guess.
          const double left = settled > 0 ? s * (1 - settled) / settled : 0;
          progress.show(
              "revisit: paving %s: %.0f %% of the domain settled, %ld box tests, %.1f s, about %.0f s left",
              name.c_str(), 100 * settled, tests, s, left);
        });
    progress.finish();
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    std::cout << "  " << ref.name << ": "
              << paving.inside.size() + paving.outside.size() + paving.unknown.size() << " boxes (in "
              << paving.inside.size() << ", out " << paving.outside.size() << ", boundary "
              << paving.unknown.size() << "), " << paving.tests << " box tests, " << fixed(seconds, 3)
              << " s\n"
              << "    Inside " << fixed(paving.inside_area_m2) << " m2, Unknown "
              << fixed(paving.unknown_area_m2) << " m2, Inside+Unknown "
              << fixed(paving.inside_area_m2 + paving.unknown_area_m2) << " m2\n";
    const std::string stem = paving_stem(problem, ref);
    out.write(stem + ".txt",
              check::format_paving(paving, "revisit pave: " + problem.description + "\nreference " +
                                               ref.name + ", eps " + fixed(eps, 6) + " m"));
    add_paving_features(layers, paving, check::set_kind_name(problem.query.kind), ref.name, eps);
    const auto& d = problem.domain;
    io::layers::SvgFigure fig(d);
    fig.set_title("Paving of " + ref.name + ": " + problem.description + ", eps " + fixed(eps, 3) + " m");
    draw_paving(fig, paving);
    for (const Landmark& l : map.landmarks) draw_landmark(fig, l, "#d62728", true);
    draw_landmark(fig, map.target(), "#d62728", true);
    add_paving_legend(fig);
    fig.add_scale_bar();
    out.write(stem + ".svg", fig.to_string());
    written.push_back(stem + ".svg");
    written.push_back(stem + ".txt");
  }
  out.write("paving.local.geojson", layers.to_string());
  written.push_back("paving.local.geojson");
  out.commit();
  std::cout << "wrote";
  for (const std::string& name : written) std::cout << " " << out.final_path(name).string();
  std::cout << "\n";
  return 0;
}

}  // namespace

void add_pave(CLI::App& app, Runner& run) {
  auto o = std::make_shared<SetOptions>();
  o->out = "out";
  CLI::App* sub =
      app.add_subcommand("pave", "SIVIA paving of a set from its definition (interval reference)");
  add_set_options(sub, *o);
  sub->add_option("--eps", o->eps, "paving resolution: largest side of an undecided box, metres")->required();
  sub->add_option("--out", o->out, "output folder")->capture_default_str();
  auto limit = std::make_shared<double>(0);
  add_time_limit_option(sub, *limit);
  auto quiet = std::make_shared<bool>(false);
  add_quiet_option(sub, *quiet);
  sub->footer(check::set_help());
  sub->callback([&run, o, limit, quiet] {
    run = [o, limit, quiet] {
      start_time_limit(*limit);
      return run_pave(*o, *quiet);
    };
  });
}

}  // namespace revisit::cli
