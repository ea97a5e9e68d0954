#include "revisit/core/map.h"

#include "revisit/core/error.h"

namespace revisit {

const Landmark& Map::landmark(const std::string& id) const {
  if (target.id == id) return target;
  for (const Landmark& l : landmarks)
    if (l.id == id) return l;
  std::string known;
  for (const Landmark& l : landmarks) known += (known.empty() ? "" : ", ") + l.id;
  throw Error(source + ": no landmark with id '" + id + "' (the map has: " + known +
              (known.empty() ? "" : ", ") + target.id + " (target))");
}

}  // namespace revisit
