// Runs the revisit executable for the end-to-end tests: exit code and output together.
#pragma once

#include <sys/wait.h>

#include <array>
#include <cstdio>
#include <string>

namespace revisit::testing {

/// What a run of the executable gave.
struct RunResult {
  int code = -1;       ///< exit code (−1 if it did not exit normally)
  std::string output;  ///< stdout and stderr together
};

/// Runs `REVISIT_BINARY args` through the shell (args are not escaped), in folder `cwd` when
/// one is given.
inline RunResult run_revisit(const std::string& args, const std::string& cwd = "") {
  const std::string command =
      (cwd.empty() ? "" : "cd '" + cwd + "' && ") + std::string(REVISIT_BINARY) + " " + args + " 2>&1";
  RunResult r;
  FILE* pipe = popen(command.c_str(), "r");
  if (!pipe) return r;
  std::array<char, 4096> buf{};
  while (fgets(buf.data(), buf.size(), pipe)) r.output += buf.data();
  const int status = pclose(pipe);
  r.code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  return r;
}

}  // namespace revisit::testing
