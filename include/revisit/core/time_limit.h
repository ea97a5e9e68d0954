// revisit time limit — a process-wide cooperative deadline (`--time-limit-s` of plan, launch
// and pave). The long loops (edge evaluations, the heading candidates of an edge, the paver)
// call check_time_limit(), which throws revisit::Stopped once the limit has passed; the
// command line reports how far the work got and exits 4 (stopped: no certificate either way).
#pragma once

#include <atomic>
#include <stdexcept>
#include <string>

namespace revisit {

/// The time limit was reached: neither a plan nor a certified no-plan (not bad input, exit 4).
struct Stopped : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// Starts the clock: the limit is `seconds` from now (non-finite or ≤ 0: no limit).
void set_time_limit(double seconds);

/// The limit given to set_time_limit (0: none).
double time_limit_s();

/// Seconds since set_time_limit.
double seconds_since_time_limit_set();

/// Throws Stopped if the limit has passed (thread-safe, cheap: one clock read).
void check_time_limit();

}  // namespace revisit
