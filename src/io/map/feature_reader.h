// The map reader's kit for one feature (revisit::io::map::detail, private to src/io/map): the
// checked readers of keys, numbers, points, WGS-84 positions, polygons, shapes and ids that
// every part of the schema (map_reader.cpp) is read with. A problem is recorded as
// "<file>: <feature path>: <what is wrong>; <how to fix>" and the feature is abandoned
// (Abandon), so that reading goes on with the next one and every problem is found.
#pragma once

#include <map>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <string>
#include <utility>
#include <vector>

#include "revisit/core/map.h"
#include "revisit/io/geodesy/geo.h"

namespace revisit::io::map::detail {

using nlohmann::json;

/// Thrown right after a problem is recorded, to abandon the feature being read; guard()
/// catches it so that reading goes on with the next feature and every problem is found.
struct Abandon {};

/// Reads the features of one map file (`source` names it in every problem).
class FeatureReader {
 public:
  explicit FeatureReader(std::string source) : source_(std::move(source)) {}

  /// Every problem found, in reading order, each "<file>: <feature>: <what>; <fix>".
  const std::vector<std::string>& problems() const { return problems_; }

 protected:
  enum class Origin { Absent, Valid, Invalid };

  void report(const std::string& path, const std::string& what, const std::string& fix);

  [[noreturn]] void fail(const std::string& path, const std::string& what, const std::string& fix);

  /// Runs `read`; false if it abandoned its feature (its problems are recorded).
  template <class F>
  bool guard(F&& read) {
    try {
      read();
      return true;
    } catch (const Abandon&) {
      return false;
    }
  }

  /// Reports keys not in `allowed` (each one, suggesting the closest allowed key); the
  /// known keys are still read.
  void check_keys(const json& object, const std::string& path, const std::vector<std::string>& allowed);

  const json& required(const json& object, const std::string& path, const std::string& key,
                       const std::string& fix);

  void require_object(const json& j, const std::string& path, const std::string& example);

  /// A finite JSON number (never a string holding one: types are part of the format).
  double number(const json& j, const std::string& path, const std::string& unit);

  double field(const json& object, const std::string& path, const std::string& key, const std::string& unit,
               const std::string& fix_if_missing);

  /// A length is 0 or at least 1 µm: the exact arcs of a smaller radius (range_min_m 5e-324, a
  /// start radius of 1e-300) cannot be certified, and no sonar or fix is that precise.
  void check_not_tiny(double v, const std::string& path);

  void check_length(double v, const std::string& path);

  void check_non_negative(double v, const std::string& path, const std::string& fix);

  /// A local point [x, y] in metres.
  Vec2 point(const json& j, const std::string& path);

  /// The local frame for a WGS-84 position; abandons (reporting once at `path`) without an
  /// origin, and silently when the origin itself is wrong (that problem is already listed).
  const geodesy::LocalFrame& frame_for(const std::string& path);

  /// A WGS-84 position [lon, lat] in degrees (GeoJSON order), converted to local metres.
  Vec2 lonlat_point(const json& j, const std::string& path);

  /// A simple polygon, counter-clockwise (a clockwise one is reversed); vertices in local
  /// metres, or WGS-84 [lon, lat] when `geodetic`.
  std::vector<Vec2> polygon(const json& j, const std::string& path, bool geodetic);

  /// Exactly one of "point", "polygon" (local metres), "lonlat", "lonlat_polygon" (WGS-84).
  std::vector<Vec2> shape(const json& j, const std::string& path);

  /// Path of an array element or the target, with its id when it has a readable one, e.g.
  /// landmarks[3] (id "L4"): users think in ids, JSON tools in indices.
  static std::string element_path(const json& j, const std::string& base);

  std::string read_id(const json& j, const std::string& path);

  std::string source_;
  std::map<std::string, std::string> ids_;  ///< id → feature path of its first use
  Origin origin_ = Origin::Absent;
  std::optional<geodesy::LocalFrame> frame_;
  std::vector<std::string> problems_;
  std::set<std::string> suggested_;  ///< feature paths suggested for an unknown key
};

}  // namespace revisit::io::map::detail
