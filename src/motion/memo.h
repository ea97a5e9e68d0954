// Memoisation under a mutex for the motion module's caches (private to src/motion): SetCache
// and Bounds keep their computed values in maps of unique_ptr, so references stay valid.
#pragma once

#include <map>
#include <memory>
#include <mutex>
#include <utility>

namespace revisit::motion::detail {

/// The value of `key` in `cache`, computed by `compute` the first time. Computed outside the
/// lock; a race computes the same value twice and keeps the first.
template <class Key, class Value, class Compute>
const Value& memoized(std::mutex& mutex, std::map<Key, std::unique_ptr<Value>>& cache, const Key& key,
                      Compute compute) {
  {
    std::lock_guard<std::mutex> lock(mutex);
    auto it = cache.find(key);
    if (it != cache.end()) return *it->second;
  }
  auto value = std::make_unique<Value>(compute());
  std::lock_guard<std::mutex> lock(mutex);
  return *cache.emplace(key, std::move(value)).first->second;
}

}  // namespace revisit::motion::detail
