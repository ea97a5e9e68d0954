#include "edge_store.h"

#include <atomic>
#include <cstdio>
#include <exception>
#include <mutex>

#include <unistd.h>

#include <mpfr.h>

#include "revisit/core/time_limit.h"
#include "revisit/geometry/polygon_ops.h"

namespace revisit::planning {
namespace detail {

std::size_t resident_bytes() {
  std::FILE* f = std::fopen("/proc/self/statm", "r");
  if (!f) return 0;
  unsigned long size = 0, resident = 0;
  const bool ok = std::fscanf(f, "%lu %lu", &size, &resident) == 2;
  std::fclose(f);
  return ok ? resident * static_cast<std::size_t>(sysconf(_SC_PAGESIZE)) : 0;
}

void run_parallel(std::size_t n, int workers, const std::function<void(std::size_t, int)>& job) {
  if (n == 0) return;
  workers = std::max(1, std::min<int>(workers, static_cast<int>(n)));
  std::atomic<std::size_t> next{0};
  std::exception_ptr failure;
  std::mutex failure_mutex;
  auto work = [&](int worker) {
    for (std::size_t i; (i = next++) < n;) {
      try {
        check_time_limit();  // --time-limit-s: throws Stopped, rethrown below
        job(i, worker);
      } catch (...) {
        std::lock_guard<std::mutex> lock(failure_mutex);
        if (!failure) failure = std::current_exception();
      }
    }
  };
  std::vector<std::thread> pool;
  // MPFR keeps per-thread caches (of π, for mpfr_cos): freed before each worker ends.
  for (int t = 1; t < workers; ++t)
    pool.emplace_back([&work, t] {
      work(t);
      mpfr_free_cache();
    });
  work(0);
  for (std::thread& t : pool) t.join();
  if (failure) std::rethrow_exception(failure);
}

}  // namespace detail

EdgeResult evaluate_edge(const motion::Scene& scene, int from, int to, const PlanOptions& options,
                         HeadingChoice choice) {
  EdgeResult best;
  best.from = from;
  best.to = to;
  const std::optional<int> departure = from < 0 ? std::nullopt : std::optional<int>(from);
  auto query = [&](long k) {
    motion::LegQuery q;
    q.from = departure;
    q.to = to;
    q.cell = k;
    q.method = options.method;
    q.relocation_error_m = options.relocation_error_m;
    return q;
  };
  // Candidate headings with an upper bound of their link's area (doubles, cheap).
  std::vector<std::pair<double, long>> candidates;
  for (long k = 0; k < scene.grid().count(); ++k) {
    if (!motion::heading_may_link(scene, departure, to, k)) continue;
    const double bound = motion::link_area_bound(scene, query(k));
    if (bound > 0) candidates.push_back({bound, k});
  }
  // Largest bound first (ties: lowest cell), so the result does not depend on anything
  // but the input.
  std::sort(candidates.begin(), candidates.end(), [](const auto& a, const auto& b) {
    return a.first > b.first || (a.first == b.first && a.second < b.second);
  });
  // Areas compare exactly (CGAL's filtered comparison: intervals first, exact values only
  // when they overlap), so the choice never depends on how far earlier work refined them.
  FT best_area = 0;
  for (const auto& [bound, k] : candidates) {
    check_time_limit();
    // Branch and bound: no remaining heading can beat the best exact area found so far
    // (the bound is inflated a little for rounding; it only decides when to stop).
    if (best.valid && departure && best_area >= FT(bound * (1 + 1e-9))) break;
    motion::LegLink leg = motion::leg_link(scene, query(k));
    if (!departure) {
      // From the start the whole start set must lie in BACKF: the first heading (largest
      // room around the start) that certifies it is taken.
      if (!leg.start_inside) continue;
      best.valid = true;
      best.cell = k;
      break;
    }
    if (leg.departure->is_empty()) continue;
    if (choice == HeadingChoice::FirstThatWorks) {
      best.valid = true;
      best.cell = k;
      best.departure = std::move(leg.departure);
      break;
    }
    const FT area = geometry::area(leg.departure);
    if (!best.valid || area > best_area) {
      best.valid = true;
      best.cell = k;
      best_area = area;
      best.departure = std::move(leg.departure);
    }
  }
  if (best.valid && departure) best.departure_area_m2 = geometry::area_approx(best.departure);
  return best;
}

}  // namespace revisit::planning
