#include "edge_store.h"

#include <atomic>
#include <cstdio>
#include <exception>
#include <mutex>
#include <queue>

#include <unistd.h>

#include <mpfr.h>

#include "revisit/core/time_limit.h"
#include "revisit/geometry/polygon_ops.h"
#include "revisit/motion/leg.h"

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

namespace {

/// Of the candidate headings (in rank order: decreasing double bound, then cell), the one
/// whose link set has the largest exact area, ties to the lowest rank — by best-first branch
/// and bound over two upper bounds of each heading's area: the double one it came with
/// (inflated a little for rounding), then, when it reaches the top, the exact area of
/// Dep ∩ ⋂_j BACK_j (departure_area_bound: a few overlays). A heading is evaluated in full
/// only when its exact bound is the largest left, and the search stops once the best area
/// found is at least every bound left. Areas compare exactly (CGAL's filtered comparison),
/// so the choice never depends on how far earlier work refined them.
template <class Query>
void largest_link(const motion::Scene& scene, const std::vector<std::pair<double, long>>& candidates,
                  const Query& query, EdgeResult& best) {
  struct Pending {
    FT bound;
    bool exact_bound;
    std::size_t rank;
  };
  auto lower_priority = [](const Pending& a, const Pending& b) {
    return a.bound < b.bound || (a.bound == b.bound && a.rank > b.rank);
  };
  std::priority_queue<Pending, std::vector<Pending>, decltype(lower_priority)> queue(lower_priority);
  for (std::size_t rank = 0; rank < candidates.size(); ++rank)
    queue.push({FT(candidates[rank].first * (1 + 1e-9)), false, rank});
  FT best_area = 0;
  std::size_t best_rank = 0;
  while (!queue.empty()) {
    check_time_limit();
    const Pending top = queue.top();
    queue.pop();
    // Every heading left has an area at most its bound, at most top's: none can win.
    if (best.valid && (best_area > top.bound || (best_area == top.bound && best_rank < top.rank))) break;
    const long k = candidates[top.rank].second;
    if (!top.exact_bound) {
      FT bound = motion::departure_area_bound(scene, query(k));
      if (bound > 0) queue.push({std::move(bound), true, top.rank});
      continue;
    }
    motion::LegLink leg =
        motion::leg_link(scene, query(k), best.valid ? std::optional<FT>(best_area) : std::nullopt);
    if (leg.departure->is_empty()) continue;
    const FT area = geometry::area(leg.departure);
    if (!best.valid || area > best_area || (area == best_area && top.rank < best_rank)) {
      best.valid = true;
      best.cell = k;
      best_area = area;
      best_rank = top.rank;
      best.departure = std::move(leg.departure);
    }
  }
}

}  // namespace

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
  if (!departure || choice == HeadingChoice::FirstThatWorks) {
    for (const auto& [bound, k] : candidates) {
      check_time_limit();
      motion::LegLink leg = motion::leg_link(scene, query(k));
      // From the start the whole start set must lie in BACKF: the first heading (largest
      // room around the start) that certifies it is taken.
      if (departure ? leg.departure->is_empty() : !leg.start_inside) continue;
      best.valid = true;
      best.cell = k;
      best.departure = std::move(leg.departure);
      break;
    }
  } else {
    largest_link(scene, candidates, query, best);
  }
  if (best.valid && departure) best.departure_area_m2 = geometry::area_approx(best.departure);
  return best;
}

}  // namespace revisit::planning
