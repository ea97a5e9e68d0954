#include "revisit/core/time_limit.h"

#include <chrono>
#include <cmath>
#include <cstdio>

namespace revisit {
namespace {

thread_local const StopCondition* t_current = nullptr;

std::string seconds_text(double s) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", s);
  return buf;
}

long long now_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

}  // namespace

StopCondition StopCondition::after(double seconds, const std::atomic<bool>* flag) {
  StopCondition c;
  c.flag = flag;
  // Beyond 100 years is no limit (and would overflow the nanosecond count).
  if (std::isfinite(seconds) && seconds > 0 && seconds <= 3.2e9) {
    c.limit_s = seconds;
    c.deadline_ns = now_ns() + static_cast<long long>(seconds * 1e9);
  }
  return c;
}

StopScope::StopScope(const StopCondition& condition) : condition_(condition), previous_(t_current) {
  t_current = &condition_;
}

StopScope::~StopScope() { t_current = previous_; }

const StopCondition* current_stop() { return t_current; }

void check_time_limit() {
  const StopCondition* c = t_current;
  if (!c) return;
  if (c->flag && c->flag->load(std::memory_order_relaxed)) throw Stopped("stopped by the caller");
  if (c->deadline_ns != 0 && now_ns() >= c->deadline_ns)
    throw Stopped("the time limit of " + seconds_text(c->limit_s) + " s was reached");
}

}  // namespace revisit
