// revisit time limit — a cooperative stop per call: a deadline (`--time-limit-s` of plan,
// launch and pave; `time_limit_s` of the library's calls) and an optional stop flag that
// another thread may raise (the Python module's Ctrl-C). The long loops (edge evaluations,
// the heading candidates of an edge, the paver, the layers) call check_time_limit(), which
// throws revisit::Stopped once either has happened; the command line reports how far the work
// got and exits 4 (stopped: no certificate either way).
//
// The stop belongs to the calling thread (a StopScope), not to the process: two calls on two
// threads each have their own. Worker threads started by a call inherit it
// (current_stop()), so that every thread of one call stops together.
#pragma once

#include <atomic>
#include <stdexcept>
#include <string>

namespace revisit {

/// The time limit was reached, or the caller asked to stop: neither a plan nor a certified
/// no-plan (not bad input, exit 4).
struct Stopped : std::runtime_error {
  using std::runtime_error::runtime_error;
};

/// When a call must stop: `seconds` from its start (non-finite or ≤ 0: no limit), or as soon
/// as `*flag` is true (nullptr: no flag; the flag must outlive the call).
struct StopCondition {
  long long deadline_ns = 0;  ///< steady-clock nanoseconds; 0: no deadline
  double limit_s = 0;         ///< the limit in seconds, for the message (0: none)
  const std::atomic<bool>* flag = nullptr;

  /// A condition starting now.
  static StopCondition after(double seconds, const std::atomic<bool>* flag = nullptr);
};

/// Makes `condition` the calling thread's for the scope's lifetime (the previous one comes
/// back after it: scopes nest).
class StopScope {
 public:
  explicit StopScope(const StopCondition& condition);
  ~StopScope();
  StopScope(const StopScope&) = delete;
  StopScope& operator=(const StopScope&) = delete;

 private:
  StopCondition condition_;
  const StopCondition* previous_;
};

/// The calling thread's condition (nullptr: none), for a worker thread to inherit it.
const StopCondition* current_stop();

/// Throws Stopped if the calling thread's condition has been met (cheap: one clock read and
/// one load).
void check_time_limit();

}  // namespace revisit
