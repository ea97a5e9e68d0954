// Deterministic SIVIA paver (see paver.h).
#include "revisit/interval/paver.h"

#include <chrono>
#include <cmath>
#include <string>

#include "revisit/core/error.h"
#include "revisit/core/time_limit.h"

namespace revisit::interval {

bool bisect(const Box& q, Box& first, Box& second) {
  const bool split_x = q.width() >= q.height();
  // The midpoint is rounded to nearest; any double strictly between the ends is a valid
  // cut (both halves are closed and share it), so rounding costs nothing. If the box is
  // too thin to have such a double, it cannot be split.
  const double lo = split_x ? q.xmin : q.ymin;
  const double hi = split_x ? q.xmax : q.ymax;
  const double mid = lo + (hi - lo) / 2;
  if (!(lo < mid && mid < hi)) return false;
  first = q;
  second = q;
  if (split_x) {
    first.xmax = mid;
    second.xmin = mid;
  } else {
    first.ymax = mid;
    second.ymin = mid;
  }
  return true;
}

Paving pave(const Box& domain, double eps, const BoxTest& test, const PaveProgress& progress) {
  if (!(eps > 0) || !std::isfinite(eps)) {
    throw Error("interval::pave: eps must be a positive number of metres (got " + std::to_string(eps) + ")");
  }
  if (!(domain.xmin <= domain.xmax) || !(domain.ymin <= domain.ymax) || !std::isfinite(domain.xmin) ||
      !std::isfinite(domain.xmax) || !std::isfinite(domain.ymin) || !std::isfinite(domain.ymax)) {
    throw Error(
        "interval::pave: the domain must be a finite box with xmin ≤ xmax and "
        "ymin ≤ ymax");
  }
  if (!test) throw Error("interval::pave: no box test given");

  Paving out;
  // An explicit stack (not recursion) keeps deep pavings safe; pushing the upper half first
  // makes the lower half come out first.
  std::vector<Box> stack{domain};
  const auto started = std::chrono::steady_clock::now();
  double reported = 0;
  while (!stack.empty()) {
    if (progress && domain.area() > 0) {  // a clock read costs far less than a box test
      const double seconds =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count();
      if (seconds > 1 && seconds - reported >= 0.5) {
        reported = seconds;
        progress((out.inside_area_m2 + out.outside_area_m2 + out.unknown_area_m2) / domain.area(), out.tests,
                 seconds);
      }
    }
    {  // --time-limit-s (one clock read: a box test costs far more); say how far the paving got
      try {
        check_time_limit();
      } catch (const Stopped& stopped) {
        throw Stopped(std::string(stopped.what()) + " after " + std::to_string(out.tests) + " box tests (" +
                      std::to_string(out.inside.size()) + " boxes in, " + std::to_string(out.outside.size()) +
                      " out, " + std::to_string(out.unknown.size()) + " boundary; " +
                      std::to_string(stack.size()) + " boxes still to test)");
      }
    }
    const Box b = stack.back();
    stack.pop_back();
    ++out.tests;
    const Certainty c = test(b);
    if (c == Certainty::Inside) {
      out.inside.push_back(b);
      out.inside_area_m2 += b.area();
      continue;
    }
    if (c == Certainty::Outside) {
      out.outside.push_back(b);
      out.outside_area_m2 += b.area();
      continue;
    }
    Box first, second;
    if (b.max_side() <= eps || !bisect(b, first, second)) {
      out.unknown.push_back(b);
      out.unknown_area_m2 += b.area();
      continue;
    }
    stack.push_back(second);
    stack.push_back(first);
  }
  return out;
}

}  // namespace revisit::interval
