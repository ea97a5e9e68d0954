#include "revisit/core/map.h"

#include "revisit/core/error.h"

namespace revisit {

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
