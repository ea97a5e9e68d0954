#include "revisit/core/map.h"

#include <algorithm>
#include <cmath>
#include <sstream>

#include "revisit/core/error.h"

namespace revisit {

double Motion::drift_deg() const {
  if (current_mps <= 0) return 0;
  // asin is correctly rounded to within an ulp or two in glibc; the slack covers that many times.
  const double beta = std::asin(std::min(1.0, current_mps / slowest_speed_mps())) * 180 / M_PI;
  return beta * (1 + 1e-12) + 1e-12;
}

void check_current_mps(const Motion& motion) {
  const double c = motion.current_mps, v_min = motion.slowest_speed_mps();
  std::ostringstream s;
  s.precision(12);
  if (!(std::isfinite(c) && c >= 0)) {
    s << "must be a finite current magnitude >= 0 m/s (got " << c
      << "); give the largest current a leg may meet, 0 for still water";
    throw Error(Parameter{"current_mps"}, s.str());
  }
  if (!(c < v_min)) {
    s << c << " m/s is not below the slowest speed through the water, " << v_min
      << " m/s (speed_mps x (1 - speed_error)): a current against the heading could stop the vehicle, so "
         "no leg can be certified; give a current below that speed, or a faster or steadier vehicle";
    throw Error(Parameter{"current_mps"}, s.str());
  }
}

const Landmark& Map::landmark(const std::string& id) const {
  for (const Landmark& t : targets)
    if (t.id == id) return t;
  for (const Landmark& l : landmarks)
    if (l.id == id) return l;
  std::string known;
  for (const Landmark& l : landmarks) known += (known.empty() ? "" : ", ") + l.id;
  for (const Landmark& t : targets) known += (known.empty() ? "" : ", ") + t.id + " (target)";
  throw Error(source + ": no landmark with id '" + id + "' (the map has: " + known + ")");
}

}  // namespace revisit
