#include "edge_store.h"

#include "distances.h"

#include <atomic>
#include <chrono>
#include <cstdio>
#include <exception>
#include <mutex>
#include <optional>

#include <unistd.h>

#include <mpfr.h>

#include "revisit/core/error.h"
#include "revisit/core/time_limit.h"
#include "revisit/core/units.h"
#include "revisit/geometry/clearance.h"
#include "revisit/geometry/polygon_ops.h"
#include "revisit/motion/leg.h"
#include "revisit/motion/sweep.h"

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
  // Every worker stops with the caller (its time limit or stop flag).
  const StopCondition* stop = current_stop();
  // MPFR keeps per-thread caches (of π, for mpfr_cos): freed before each worker ends.
  for (int t = 1; t < workers; ++t)
    pool.emplace_back([&work, t, stop] {
      std::optional<StopScope> inherited;
      if (stop) inherited.emplace(*stop);
      work(t);
      mpfr_free_cache();
    });
  work(0);
  for (std::thread& t : pool) t.join();
  if (failure) std::rethrow_exception(failure);
}

void JobQueue::push(Job job) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    jobs_.push_back(std::move(job));
  }
  changed_.notify_one();
}

void JobQueue::push_first(Job job) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    jobs_.push_front(std::move(job));
  }
  changed_.notify_one();
}

void JobQueue::work(const motion::Scene& scene, int worker, const std::function<void()>& before_each) {
  std::unique_lock<std::mutex> lock(mutex_);
  for (;;) {
    changed_.wait(lock, [&] { return failed_ || !jobs_.empty() || running_ == 0; });
    if (failed_ || jobs_.empty()) return;  // a failure, or nothing queued and nothing running
    Job job = std::move(jobs_.front());
    jobs_.pop_front();
    ++running_;
    lock.unlock();
    try {
      check_time_limit();  // --time-limit-s: throws Stopped, rethrown by run_parallel
      before_each();
      job(scene, worker);
    } catch (...) {
      lock.lock();
      failed_ = true;
      --running_;
      changed_.notify_all();
      throw;
    }
    lock.lock();
    --running_;
    changed_.notify_all();  // the jobs it queued, or the end, for the waiting workers
  }
}

}  // namespace detail

namespace {

/// Makes `best` the heading of `cell` with this departure set.
void keep(long cell, InnerSet departure, EdgeResult& best) {
  best.valid = true;
  best.cell = cell;
  best.departure = std::move(departure);
}

/// The departure point of a link: a largest disk of its link set. With a relocation error r,
/// `departure` is Dep ∩ (BACKF ⊖ r) and the disk is sought in Dep ∩ BACKF (the same leg with
/// r = 0), so that BACKF is eroded once; a disk of radius ≥ r there has its centre in
/// `departure`.
template <class Query>
geometry::Disk departure_disk(const motion::Scene& scene, const Query& query, long cell,
                              const InnerSet& departure) {
  motion::LegQuery q = query(cell);
  std::optional<geometry::Disk> disk;
  if (q.relocation_error_m > 0) {
    q.relocation_error_m = 0;
    disk = geometry::largest_inscribed_disk(motion::leg_link(scene, q).departure);
  } else {
    disk = geometry::largest_inscribed_disk(departure);
  }
  // A link set is a regularised polygon set with an interior: a disk of a micrometre fits.
  if (!disk) throw InternalError("a link set holds no disk of a micrometre");
  return *disk;
}

/// With --miss-robust: whether the link at `cell` (its departure set `departure`) is
/// miss-robust — the leg's start region (planning/distances.h, with the departure disk when the
/// relocation error is > 0), its timeout (duration_s[1], as the plan writes it) and
/// motion::miss_check, as add_legs computes them. Without the option, true. A link that is not
/// robust is recorded in `record` (the first one's risk) for the no-plan reason.
template <class Query>
bool robust_link(const motion::Scene& scene, const Query& query, long cell, const InnerSet& departure,
                 EdgeResult& record) {
  if (!query.options->miss_robust) return true;
  const motion::LegQuery q = query(cell);
  Vec2 point;
  double clearance = 0;
  if (q.from && q.relocation_error_m > 0) {
    const geometry::Disk disk = departure_disk(scene, query, cell, departure);
    point = disk.centre, clearance = disk.radius_m;
  }
  const PolygonSet from_set =
      detail::leg_start_region(scene, q.from, departure, point, clearance, q.relocation_error_m);
  const detail::LegTimes times = detail::leg_times(scene, from_set, q.to, cell);
  const motion::MissCheck miss = motion::miss_check(scene, q.from, q.to, from_set, cell, times.duration_s[1]);
  if (miss.robust) return true;
  if (!record.lost_robustness) record.miss_risk = miss.risk;
  record.lost_robustness = true;
  return false;
}

/// The rank of `cell` among the candidates.
long rank_of(const std::vector<std::pair<double, long>>& candidates, long cell) {
  const auto it =
      std::find_if(candidates.begin(), candidates.end(), [&](const auto& c) { return c.second == cell; });
  return static_cast<long>(it - candidates.begin());
}

/// Makes `best` the heading of `cell` with this departure set and departure disk.
void keep(long cell, InnerSet departure, const geometry::Disk& disk, EdgeResult& best) {
  keep(cell, std::move(departure), best);
  best.departure_point = disk.centre;
  best.clearance_m = disk.radius_m;
}

/// Of the candidate headings (in rank order: decreasing double bound, then cell), the one
/// whose link set has the largest exact area, ties to the lowest rank — by branch and bound:
/// in rank order, each heading evaluated with the best area so far to beat (it stops once
/// what is left of it cannot beat that), until the best area found is at least the bound of
/// every heading left (its double bound, inflated a little for rounding). Areas compare
/// exactly (CGAL's filtered comparison), so the choice never depends on how far earlier work
/// refined them. A second, exact bound (the area of Dep ∩ ⋂_j BACK_j), taken best-first, was
/// measured slower on every benchmark map: once the forbidden areas are out, the link is far
/// smaller than it, so it pruned next to nothing and cost a few overlays per heading.
/// `first`: the first heading that works, when known — the start, as if the ranks before it
/// (which have no link) and its own (the same set) had been evaluated.
template <class Query>
void largest_link(const motion::Scene& scene, const std::vector<std::pair<double, long>>& candidates,
                  const Query& query, const EdgeResult* first, EdgeResult& best) {
  FT best_area = 0;
  std::size_t start = 0;
  if (first && first->valid) {
    const auto it = std::find_if(candidates.begin(), candidates.end(),
                                 [&](const auto& c) { return c.second == first->cell; });
    if (it == candidates.end()) throw InternalError("a known heading is not among the candidates");
    start = static_cast<std::size_t>(it - candidates.begin()) + 1;
    keep(first->cell, first->departure, best);
    best_area = geometry::area(best.departure);
  }
  for (std::size_t rank = start; rank < candidates.size(); ++rank) {
    const auto& [bound, k] = candidates[rank];
    check_time_limit();
    // Every heading left has an area at most its bound, at most this one's; on a tie the
    // best so far has the lower rank.
    if (best.valid && best_area >= FT(bound * (1 + 1e-9))) break;
    motion::LegLink leg =
        motion::leg_link(scene, query(k), best.valid ? std::optional<FT>(best_area) : std::nullopt);
    if (leg.departure->is_empty()) continue;
    FT area = geometry::area(leg.departure);
    if (!best.valid || area > best_area) {
      if (!robust_link(scene, query, k, leg.departure, best)) continue;
      keep(k, std::move(leg.departure), best);
      best_area = std::move(area);
    }
  }
}

/// Of the candidate headings, one whose departure point has a clearance of at least `wanted`
/// — the first found in decreasing order of a radius bound of each heading's link
/// (motion::link_radius_bound), ties to the lower rank — or, if none has, the one with the
/// largest clearance, by branch and bound on that bound: until the best clearance so far is
/// at least the bound of every heading left. Without a relocation error, a link of area at most
/// πr² holds no disk wider than r, so it is not even finished once that is certain (leg_link's
/// area to beat). Clearances are certified doubles computed from the exact sets alone, so the
/// choice never depends on the order of earlier work. `best` comes in with the largest link
/// and its disk.
template <class Query>
void widest_clearance(const motion::Scene& scene, const std::vector<std::pair<double, long>>& candidates,
                      const Query& query, double wanted, EdgeResult& best) {
  const long known = rank_of(candidates, best.cell);
  // (radius bound, rank) of the headings left, the widest bound first, then the lower rank.
  std::vector<std::pair<double, std::size_t>> order;
  for (std::size_t rank = 0; rank < candidates.size(); ++rank)
    if (static_cast<long>(rank) != known)
      order.push_back({motion::link_radius_bound(scene, query(candidates[rank].second)), rank});
  std::sort(order.begin(), order.end(), [](const auto& a, const auto& b) {
    return a.first > b.first || (a.first == b.first && a.second < b.second);
  });
  const bool eroded = query(0).relocation_error_m > 0;
  for (const auto& [radius_bound, rank] : order) {
    check_time_limit();
    if (best.clearance_m >= wanted || best.clearance_m >= radius_bound) break;
    const long k = candidates[rank].second;
    std::optional<FT> to_beat;
    if (!eroded) to_beat = FT(kPi * best.clearance_m * best.clearance_m);
    motion::LegLink leg = motion::leg_link(scene, query(k), to_beat);
    if (leg.departure->is_empty()) continue;
    const geometry::Disk disk = departure_disk(scene, query, k, leg.departure);
    // Ties to the lower rank: the order above is by bound, not by rank.
    if ((disk.radius_m > best.clearance_m ||
         (disk.radius_m == best.clearance_m && static_cast<long>(rank) < rank_of(candidates, best.cell))) &&
        robust_link(scene, query, k, leg.departure, best))
      keep(k, std::move(leg.departure), disk, best);
  }
}

}  // namespace

namespace {

/// What evaluate_edge needs of an edge: its queries, and its candidate headings with an upper
/// bound of their link's area (doubles, cheap) in rank order — the largest bound first, ties to
/// the lowest cell, so that the result depends on nothing but the input.
struct EdgeHeadings {
  std::optional<int> departure;  ///< nothing: the start
  int to = 0;
  const PlanOptions* options = nullptr;
  std::vector<std::pair<double, long>> candidates;

  EdgeHeadings(const motion::Scene& scene, int from, int to, const PlanOptions& options)
      : departure(from < 0 ? std::nullopt : std::optional<int>(from)), to(to), options(&options) {
    for (long k = 0; k < scene.grid().count(); ++k) {
      if (!motion::heading_may_link(scene, departure, to, k)) continue;
      const double bound = motion::link_area_bound(scene, (*this)(k));
      if (bound > 0) candidates.push_back({bound, k});
    }
    std::sort(candidates.begin(), candidates.end(), [](const auto& a, const auto& b) {
      return a.first > b.first || (a.first == b.first && a.second < b.second);
    });
  }
  motion::LegQuery operator()(long k) const {
    motion::LegQuery q;
    q.from = departure;
    q.to = to;
    q.cell = k;
    q.method = options->method;
    q.relocation_error_m = options->relocation_error_m;
    return q;
  }
  /// Whether a leg's link works: a departure set, or from the start, the whole start set in
  /// BACKF.
  bool works(const motion::LegLink& leg) const {
    return departure ? !leg.departure->is_empty() : leg.start_inside;
  }
};

EdgeResult edge_result(const EdgeHeadings& edge, int from) {
  EdgeResult r;
  r.from = from;
  r.to = edge.to;
  return r;
}

/// Evaluates the candidate of `rank` on `scene`; true (and kept in `best`) if it works.
bool try_heading(const motion::Scene& scene, const EdgeHeadings& edge, std::size_t rank, EdgeResult& best) {
  check_time_limit();
  const long k = edge.candidates[rank].second;
  motion::LegLink leg = motion::leg_link(scene, edge(k));
  if (!edge.works(leg)) return false;
  if (!robust_link(scene, edge, k, leg.departure, best)) return false;
  keep(k, std::move(leg.departure), best);
  return true;
}

void finish(const EdgeHeadings& edge, EdgeResult& best) {
  if (best.valid && edge.departure) best.departure_area_m2 = geometry::area_approx(best.departure);
  if (best.valid) best.lost_robustness = false, best.miss_risk.clear();
}

}  // namespace

EdgeResult evaluate_edge(const motion::Scene& scene, int from, int to, const PlanOptions& options,
                         HeadingChoice choice, const EdgeResult* first_that_works) {
  const EdgeHeadings edge(scene, from, to, options);
  EdgeResult best = edge_result(edge, from);
  if (!edge.departure || choice == HeadingChoice::FirstThatWorks) {
    // From the start, the first heading (the largest room around the start) that certifies
    // the whole start set is taken.
    for (std::size_t rank = 0; rank < edge.candidates.size(); ++rank)
      if (try_heading(scene, edge, rank, best)) break;
  } else {
    largest_link(scene, edge.candidates, edge, first_that_works, best);
    if (best.valid) {
      const geometry::Disk disk = departure_disk(scene, edge, best.cell, best.departure);
      best.departure_point = disk.centre;
      best.clearance_m = disk.radius_m;
      // A relocation lands within the relocation error of the departure point, measured from
      // where the departure landmark truly is: that much clearance is wanted.
      const double wanted = options.relocation_error_m + scene.landmark(from).position_error_m;
      if (best.clearance_m < wanted) widest_clearance(scene, edge.candidates, edge, wanted, best);
    }
  }
  finish(edge, best);
  return best;
}

namespace detail {

// How long one worker tries an edge's headings alone before sharing them out: a paper-sonar
// heading takes milliseconds, an imaging sonar's that fails a tenth of a second.
constexpr double kAloneSeconds = 0.03;

EdgeResult first_heading_that_works(const std::vector<const motion::Scene*>& scenes, int from, int to,
                                    const PlanOptions& options) {
  const EdgeHeadings edge(*scenes.front(), from, to, options);
  EdgeResult best = edge_result(edge, from);
  // The first candidates alone, while they are quick: a heading that works then often comes
  // soon, and a second worker would only have started one that is not needed (and that the
  // first must wait for). Past kAloneSeconds the rest are shared out. When to switch changes
  // how the work is spread, never the result.
  const auto started = std::chrono::steady_clock::now();
  std::size_t first_shared = 0;
  for (; first_shared < edge.candidates.size(); ++first_shared) {
    if (std::chrono::duration<double>(std::chrono::steady_clock::now() - started).count() > kAloneSeconds)
      break;
    if (try_heading(*scenes.front(), edge, first_shared, best)) {
      finish(edge, best);
      return best;
    }
  }
  // Worker w takes the candidates whose cell lies in the w-th block of the circle, so that
  // each Scene builds the sets of its own cells (a cone's neighbours share most of theirs), in
  // rank order, and stops past the best rank found: every rank below the one kept has been
  // tried, by its owner, whatever the timing.
  const long cells = scenes.front()->grid().count();
  const int workers = static_cast<int>(scenes.size());
  std::mutex mutex;
  std::size_t found = edge.candidates.size();  // the lowest working rank so far (under mutex)
  // The lowest rank that lost its robustness (0: one of the first, tried alone).
  std::size_t lost_rank = best.lost_robustness ? 0 : edge.candidates.size();
  run_parallel(scenes.size(), workers, [&](std::size_t w, int worker) {
    const motion::Scene& scene = *scenes[static_cast<std::size_t>(worker)];
    for (std::size_t rank = first_shared; rank < edge.candidates.size(); ++rank) {
      const long k = edge.candidates[rank].second;
      if (k * workers / cells != static_cast<long>(w)) continue;
      {
        std::lock_guard<std::mutex> lock(mutex);
        if (rank > found) return;
      }
      EdgeResult mine;
      if (!try_heading(scene, edge, rank, mine)) {
        if (mine.lost_robustness) {
          std::lock_guard<std::mutex> lock(mutex);
          // The risk of the lowest rank that lost it, whatever the timing.
          if (!best.lost_robustness || rank < lost_rank) best.miss_risk = mine.miss_risk, lost_rank = rank;
          best.lost_robustness = true;
        }
        continue;
      }
      std::lock_guard<std::mutex> lock(mutex);
      if (rank < found) {
        found = rank;
        keep(mine.cell, std::move(mine.departure), best);
      }
      return;
    }
  });
  finish(edge, best);
  return best;
}

EdgeStore::EdgeStore(const motion::Scene& scene, const PlanOptions& options, Sources sources)
    : options_(options) {
  scenes_.push_back(&scene);
  for (int t = 1; t < threads(); ++t) {
    owned_.push_back(motion::Scene::worker_of(scene));
    scenes_.push_back(owned_.back().get());
  }
  // The caches' share of what the budget leaves above the memory held now, split evenly
  // between the workers' Scenes (each trims its own, so no lock is shared).
  const double budget = static_cast<double>(options.memory_mb) * 1024 * 1024;
  const double room = std::max(0.0, budget - static_cast<double>(resident_bytes()));
  cache_bytes_per_scene_ = static_cast<std::size_t>(room * kCacheShareOfBudget / threads());
  budget_bytes_ = budget;

  const int n = scene.landmark_count();
  points_.push_back(centroid(scene.map().start.shape));
  for (int i = 0; i < n; ++i) points_.push_back(centroid(scene.landmark(i).shape));
  for (int t = 0; t < scene.target_count(); ++t) targets_.push_back(Node::landmark(scene.target_index(t)));
  out_.resize(node_count());
  if (sources == Sources::StartAndLandmarks) {
    const Box start_box = *geometry::bounding_box(scene.start_guard());
    std::vector<Node> extra = targets_;
    for (int i = 0; i < n; ++i)
      if (scene.bounds().launch_box(i).contains(start_box)) extra.push_back(Node::landmark(i));
    add_candidates(Node::start(), options.k, extra);
  }
  const bool tour = scene.target_count() > 1;
  for (int i = 0; i < n; ++i)
    if (tour || Node::landmark(i) != targets_.front()) add_candidates(Node::landmark(i), options.k, targets_);
  result_.resize(edges_.size());
}

void EdgeStore::add_candidates(Node u, int k, const std::vector<Node>& extra) {
  std::vector<std::pair<double, Node>> near;
  for (int i = 0; i < static_cast<int>(node_count()) - 1; ++i)
    if (Node::landmark(i) != u) near.push_back({distance(u, Node::landmark(i)), Node::landmark(i)});
  std::sort(near.begin(), near.end());
  std::vector<Node> chosen;
  for (std::size_t i = 0; i < near.size() && static_cast<int>(chosen.size()) < k; ++i)
    chosen.push_back(near[i].second);
  // Never an edge to itself: the last node's own edge (a tour whose last target is u) made
  // the out-of-reach certificate (planner.cpp, may_reach) see a way in to every last target.
  for (Node v : extra)
    if (v != u) chosen.push_back(v);
  std::sort(chosen.begin(), chosen.end());
  chosen.erase(std::unique(chosen.begin(), chosen.end()), chosen.end());
  for (Node v : chosen) {
    out_[u.vertex()].push_back(edges_.size());
    edges_.push_back({u, v});
    weight_.push_back(distance(u, v));
  }
}

}  // namespace detail

}  // namespace revisit::planning
