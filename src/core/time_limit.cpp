#include "revisit/core/time_limit.h"

#include <chrono>
#include <cmath>
#include <cstdio>

namespace revisit {
namespace {

using Clock = std::chrono::steady_clock;
std::atomic<long long> g_deadline_ns{0};  // 0: no limit
std::atomic<long long> g_started_ns{0};
double g_limit_s = 0;

std::string seconds_text(double s) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", s);
  return buf;
}

long long now_ns() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(Clock::now().time_since_epoch()).count();
}

}  // namespace

void set_time_limit(double seconds) {
  const long long now = now_ns();
  g_started_ns = now;
  // Beyond 100 years is no limit (and would overflow the nanosecond count).
  const bool none = !std::isfinite(seconds) || seconds <= 0 || seconds > 3.2e9;
  g_limit_s = none ? 0 : seconds;
  g_deadline_ns = none ? 0 : now + static_cast<long long>(seconds * 1e9);
}

double time_limit_s() { return g_limit_s; }

double seconds_since_time_limit_set() { return static_cast<double>(now_ns() - g_started_ns) * 1e-9; }

void check_time_limit() {
  const long long deadline = g_deadline_ns.load(std::memory_order_relaxed);
  if (deadline != 0 && now_ns() >= deadline)
    throw Stopped("the time limit of " + seconds_text(g_limit_s) + " s was reached");
}

}  // namespace revisit
