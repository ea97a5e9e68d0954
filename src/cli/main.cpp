// revisit — certified revisit plans for a compass-and-sonar AUV (the command line).
#include <cstdlib>
#include <exception>
#include <iostream>
#include <string>

#include "commands.h"
#include "common.h"
#include "revisit/core/error.h"
#include "revisit/core/time_limit.h"
#include "revisit/core/version.h"

int main(int argc, char** argv) {
  CLI::App app{"revisit: certified revisit plans for an AUV with a compass and a forward-looking sonar"};
  app.set_version_flag("--version", std::string("revisit ") + revisit::kVersion);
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
  revisit::cli::add_campaign(app, run);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // --help prints and exits 0; every usage error exits 2.
    return app.exit(e) == 0 ? 0 : 2;
  }
  try {
    // For the exit-code test only: a broken invariant on demand, to see it reported as ours.
    if (std::getenv("REVISIT_TEST_INTERNAL_ERROR"))
      throw revisit::InternalError("REVISIT_TEST_INTERNAL_ERROR is set");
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
    // Not the user's fault: a bug (an InternalError, or anything else unexpected). Say so
    // rather than pretend the input was bad.
    std::cerr
        << "revisit: internal error in revisit " << revisit::kVersion << ": " << e.what()
        << "\nrevisit: this is a bug, not your input: please report it with the command line and the map\n";
    return 3;
  }
}
