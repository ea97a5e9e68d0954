// revisit::io::import chart — reads an S-57 Electronic Navigational Chart cell (IHO S-57 ed. 3.1, a
// NOAA ENC `.000` file) through GDAL/OGR's S-57 driver into plain values: the charted point
// and area features of the object classes asked for, and the zones of confidence (M_QUAL,
// attribute CATZOC) that contain each point. No chart parsing of our own and no geodesy:
// positions are the cell's WGS-84 longitudes and latitudes as GDAL gives them. No CGAL.
#pragma once

#include <string>
#include <vector>

#include "revisit/io/geodesy/geo.h"

namespace revisit::io::import {

/// The geometry of a charted feature.
enum class ChartGeometry { Point, Area, Line, None };

/// A zone of confidence (S-57 M_QUAL) touching a point: its LNAM and CATZOC (1 A1, 2 A2,
/// 3 B, 4 C, 5 D, 6 U; 0 when the attribute is not set).
struct ZoneOfConfidence {
  std::string lnam;
  int catzoc = 0;
};

/// One feature of the cell.
struct ChartFeature {
  std::string object_class;  ///< S-57 object class acronym, e.g. "WRECKS"
  std::string lnam;          ///< the feature's long name (AGEN, FIDN, FIDS as 16 hex digits)
  ChartGeometry geometry = ChartGeometry::None;
  /// Point: one position; Area: the exterior ring of each part, without the closing
  /// repetition (several rings for a multi-part area); Line: every vertex; None: empty.
  std::vector<std::vector<geodesy::LonLat>> rings;
  int holes = 0;                        ///< interior rings of an area (not in `rings`)
  std::vector<ZoneOfConfidence> zones;  ///< for a point: every M_QUAL zone containing or touching it
  /// The id revisit gives it: "<class>_<LNAM>", e.g. "WRECKS_02261104C63D1CCC".
  std::string id() const { return object_class + "_" + lnam; }
};

/// What a cell holds of the classes asked for.
struct Chart {
  std::string path;
  std::vector<ChartFeature> features;  ///< in class order, then in the cell's order
  int zone_count = 0;                  ///< M_QUAL zones in the cell
};

/// Reads the features of `object_classes` from the S-57 cell at `path` (options
/// RETURN_PRIMITIVES=OFF, SPLIT_MULTIPOINT=ON, ADD_SOUNDG_DEPTH=OFF, LNAM_REFS=ON,
/// RETURN_LINKAGES=OFF; update files `.001`… beside it are applied, each checked like the cell
/// first: a regular file within the size limit, or refused before GDAL opens anything), and
/// the M_QUAL zones of each point. GDAL's messages are quoted printable (io::files::printable).
/// Throws revisit::Error naming the file (or the update) and the fix if it cannot be opened, is no
/// S-57 cell (or is truncated), GDAL reports an error while reading, or a feature has no LNAM.
/// A class the cell does not have gives no features.
Chart read_s57_chart(const std::string& path, const std::vector<std::string>& object_classes);

/// Whether the ring (an area's exterior, degrees) and the box from `south_west` to
/// `north_east` have a point in common: a vertex in the box, a corner of the box in the ring,
/// or an edge crossing the box (an area can reach into a window with no vertex in it).
bool ring_meets_box(const std::vector<geodesy::LonLat>& ring, const geodesy::LonLat& south_west,
                    const geodesy::LonLat& north_east);

}  // namespace revisit::io::import
