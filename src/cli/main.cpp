// revisit — certified revisit plans for a compass-and-sonar AUV (the command line).
#include <exception>
#include <iostream>
#include <string>

#include "commands.h"
#include "common.h"
#include "revisit/core/error.h"
#include "revisit/core/time_limit.h"

int main(int argc, char** argv) {
  CLI::App app{"revisit: certified revisit plans for an AUV with a compass and a forward-looking sonar"};
  app.require_subcommand(1);
  revisit::cli::Runner run;
  revisit::cli::add_regmap(app, run);
  revisit::cli::add_backproject(app, run);
  revisit::cli::add_validate(app, run);
  revisit::cli::add_import(app, run);
  revisit::cli::add_import_chart(app, run);
  revisit::cli::add_pave(app, run);
  revisit::cli::add_check(app, run);
  revisit::cli::add_plan(app, run);
  revisit::cli::add_launch(app, run);
  revisit::cli::add_simulate(app, run);
  revisit::cli::add_export(app, run);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // --help prints and exits 0; every usage error exits 2.
    return app.exit(e) == 0 ? 0 : 2;
  }
  try {
    revisit::cli::refuse_non_finite_flags(app);
    return run();
  } catch (const revisit::Error& e) {
    // A bad map lists every problem, one per line: prefix each, so each line reads alone.
    std::string message = revisit::cli::user_message(e);
    const std::string prefix = "\nrevisit: error: ";
    for (auto at = message.find('\n'); at != std::string::npos; at = message.find('\n', at + prefix.size()))
      message.replace(at, 1, prefix);
    std::cerr << "revisit: error: " << message << "\n";
    return 2;
  } catch (const revisit::Stopped& e) {
    // --time-limit-s: not bad input and not a result (exit 4); the output folder is as found.
    std::cerr << "revisit: stopped: " << e.what()
              << "; no certificate either way (nothing was written); give a larger --time-limit-s, or a "
                 "coarser resolution\n";
    return 4;
  } catch (const std::exception& e) {
    // Not the user's fault: a bug. Say so rather than pretend the input was bad.
    std::cerr << "revisit: internal error (please report it with the map): " << e.what() << "\n";
    return 3;
  }
}
