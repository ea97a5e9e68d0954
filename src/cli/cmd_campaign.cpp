// revisit campaign: which targets of a chart (or a map) can be revisited, swept over compass
// errors, sonars and departure methods on Dask. The campaign is Python (the package revisit,
// revisit/campaigns.py, on Dask distributed): this command runs `python3 -m revisit.campaigns`
// with every argument, the package found beside this executable (the build tree's python/,
// or the installed prefix's), so that `revisit campaign` and `revisit.campaign(...)` are one.
#include <unistd.h>

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <string>
#include <vector>

#include "commands.h"
#include "revisit/core/error.h"

#ifndef REVISIT_PYTHON
#define REVISIT_PYTHON "/usr/bin/python3"
#endif
#ifndef REVISIT_PYTHON_DIR
#define REVISIT_PYTHON_DIR "lib/python3/dist-packages"
#endif

namespace revisit::cli {
namespace {

namespace fs = std::filesystem;

/// The folder holding the package revisit (its campaign module) beside this executable.
fs::path package_folder() {
  std::error_code ec;
  const fs::path exe = fs::read_symlink("/proc/self/exe", ec);
  if (ec) throw Error("revisit campaign: cannot find this executable (/proc/self/exe): " + ec.message());
  const fs::path dir = exe.parent_path();
  for (const fs::path& candidate : {dir / "python", dir.parent_path() / REVISIT_PYTHON_DIR})
    if (fs::is_regular_file(candidate / "revisit" / "campaigns.py", ec)) return candidate;
  throw Error(
      "revisit campaign: the Python package revisit is not beside " + exe.string() + " (looked in " +
      (dir / "python").string() + " and " + (dir.parent_path() / REVISIT_PYTHON_DIR).string() +
      "); build it (cmake -DREVISIT_BUILD_PYTHON=ON, the default) or install it with cmake --install");
}

int run_campaign(const std::vector<std::string>& args) {
  const fs::path folder = package_folder();
  const char* python_env = std::getenv("REVISIT_PYTHON");
  const std::string python = python_env && *python_env ? python_env : REVISIT_PYTHON;
  const char* old = std::getenv("PYTHONPATH");
  const std::string path = folder.string() + (old && *old ? ":" + std::string(old) : std::string());
  ::setenv("PYTHONPATH", path.c_str(), 1);
  std::vector<std::string> argv_s{python, "-m", "revisit.campaigns"};
  argv_s.insert(argv_s.end(), args.begin(), args.end());
  std::vector<char*> argv;
  for (std::string& a : argv_s) argv.push_back(a.data());
  argv.push_back(nullptr);
  ::execv(python.c_str(), argv.data());
  throw Error("revisit campaign: cannot run " + python + ": " + std::strerror(errno) +
              "; install Debian's python3 with python3-distributed, or set REVISIT_PYTHON to an interpreter "
              "that has dask.distributed");
}

}  // namespace

void add_campaign(CLI::App& app, Runner& run) {
  CLI::App* sub = app.add_subcommand(
      "campaign",
      "Which targets of a chart or map can be revisited, swept over compass errors, sonars and methods on "
      "Dask (python3 -m revisit.campaigns; `revisit campaign --help` for its options)");
  sub->prefix_command();
  sub->set_help_flag();
  sub->callback([&run, sub] {
    const std::vector<std::string> args = sub->remaining();
    run = [args] { return run_campaign(args); };
  });
}

}  // namespace revisit::cli
