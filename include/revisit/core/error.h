// revisit::Error — the one exception type, for bad input and misuse.
#pragma once

#include <stdexcept>
#include <string>

namespace revisit {

/// Thrown for bad input and misuse. The message names the file (if any), the feature and the
/// fix, e.g. "maps/a.json: sensor.range_min_m: must be < range_max_m (got 20 ≥ 15)".
class Error : public std::runtime_error {
 public:
  explicit Error(const std::string& message) : std::runtime_error(message) {}
};

}  // namespace revisit
