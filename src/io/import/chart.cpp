#include "revisit/io/import/chart.h"

#include <cpl_conv.h>
#include <cpl_error.h>
#include <cpl_string.h>
#include <gdal.h>
#include <ogr_api.h>
#include <ogr_geometry.h>

#include <sys/stat.h>

#include <algorithm>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <memory>
#include <mutex>

#include "revisit/core/error.h"
#include "revisit/io/files/user_file.h"

namespace revisit::io::import {
namespace {

/// GDAL's errors while one chart is read: kept (not printed) so that the message we throw
/// names the file and the fix. The handler is per thread (CPLPushErrorHandlerEx).
struct ErrorCollector {
  std::string first;
  static void CPL_STDCALL handle(CPLErr level, CPLErrorNum, const char* message) {
    auto* self = static_cast<ErrorCollector*>(CPLGetErrorHandlerUserData());
    // Quoted like every other text from a file: no ESC, newline (a forged "revisit: error:"
    // line) or invalid UTF-8 from the cell reaches the terminal.
    if (level >= CE_Failure && self->first.empty())
      self->first = message ? files::printable(message, 200) : "unknown GDAL error";
  }
  ErrorCollector() { CPLPushErrorHandlerEx(&ErrorCollector::handle, this); }
  ~ErrorCollector() { CPLPopErrorHandler(); }
  ErrorCollector(const ErrorCollector&) = delete;
  ErrorCollector& operator=(const ErrorCollector&) = delete;
};

struct DatasetCloser {
  void operator()(void* ds) const { GDALClose(ds); }
};
struct FeatureDestroyer {
  void operator()(OGRFeatureH f) const { OGR_F_Destroy(f); }
};
struct GeometryDestroyer {
  void operator()(OGRGeometryH g) const { OGR_G_DestroyGeometry(g); }
};
using Feature = std::unique_ptr<std::remove_pointer_t<OGRFeatureH>, FeatureDestroyer>;
using Geometry = std::unique_ptr<std::remove_pointer_t<OGRGeometryH>, GeometryDestroyer>;

std::vector<geodesy::LonLat> ring_positions(OGRGeometryH ring, bool closed) {
  std::vector<geodesy::LonLat> r;
  const int n = OGR_G_GetPointCount(ring);
  for (int i = 0; i < n; ++i) r.push_back({OGR_G_GetX(ring, i), OGR_G_GetY(ring, i)});
  // OGR rings repeat their first position at the end; ours do not.
  if (closed && r.size() >= 2 && r.front().lon_deg == r.back().lon_deg &&
      r.front().lat_deg == r.back().lat_deg)
    r.pop_back();
  return r;
}

/// Fills the geometry members of `f` from an OGR geometry.
void take_geometry(OGRGeometryH g, ChartFeature& f) {
  if (!g) return;
  const OGRwkbGeometryType type = wkbFlatten(OGR_G_GetGeometryType(g));
  if (type == wkbPoint) {
    f.geometry = ChartGeometry::Point;
    f.rings = {{{OGR_G_GetX(g, 0), OGR_G_GetY(g, 0)}}};
  } else if (type == wkbPolygon || type == wkbMultiPolygon) {
    f.geometry = ChartGeometry::Area;
    const auto add_polygon = [&f](OGRGeometryH polygon) {
      const int rings = OGR_G_GetGeometryCount(polygon);
      if (rings == 0) return;
      f.rings.push_back(ring_positions(OGR_G_GetGeometryRef(polygon, 0), true));
      f.holes += rings - 1;
    };
    if (type == wkbPolygon)
      add_polygon(g);
    else
      for (int i = 0; i < OGR_G_GetGeometryCount(g); ++i) add_polygon(OGR_G_GetGeometryRef(g, i));
  } else if (type == wkbLineString || type == wkbMultiLineString) {
    f.geometry = ChartGeometry::Line;
    if (type == wkbLineString)
      f.rings.push_back(ring_positions(g, false));
    else
      for (int i = 0; i < OGR_G_GetGeometryCount(g); ++i)
        f.rings.push_back(ring_positions(OGR_G_GetGeometryRef(g, i), false));
  }
}

std::string field_text(OGRFeatureH f, const char* name) {
  const int i = OGR_F_GetFieldIndex(f, name);
  return i >= 0 && OGR_F_IsFieldSetAndNotNull(f, i) ? OGR_F_GetFieldAsString(f, i) : "";
}

/// The update files GDAL's S-57 driver applies to `path` (it looks for .001, .002, … beside
/// the cell and stops at the first missing one), each checked like the cell: a FIFO named like
/// one would block GDAL, a device would be read without end.
std::vector<std::string> update_files(const std::string& path) {
  std::vector<std::string> updates;
  for (int k = 1; k <= 999; ++k) {
    char extension[8];
    std::snprintf(extension, sizeof extension, "%03d", k);
    const std::string update = CPLResetExtension(path.c_str(), extension);
    struct stat st {};
    if (::lstat(update.c_str(), &st) != 0) break;
    // GDAL skips an update that is no ISO 8211 file without a word: the cell would be read
    // as if it had none. Its leader: the record length in 5 digits, then 'L' at byte 6.
    const std::string text = files::read_user_file(update, "chart update file", files::kMaxChartBytes);
    const bool leader =
        text.size() >= 24 &&
        std::all_of(text.begin(), text.begin() + 5, [](char c) { return c >= '0' && c <= '9'; }) &&
        text[6] == 'L';
    if (!leader)
      throw Error(update + ": not an S-57 update file (no ISO 8211 leader), so GDAL would read " + path +
                  " without it; replace it with the cell's update as issued (download the updates again), or "
                  "move it away to read the cell without updates");
    updates.push_back(update);
  }
  return updates;
}

std::string joined(const std::vector<std::string>& names) {
  std::string r;
  for (const std::string& n : names) r += (r.empty() ? "" : ", ") + n;
  return r;
}

}  // namespace

bool ring_meets_box(const std::vector<geodesy::LonLat>& ring, const geodesy::LonLat& south_west,
                    const geodesy::LonLat& north_east) {
  const auto inside = [&](const geodesy::LonLat& p) {
    return p.lon_deg >= south_west.lon_deg && p.lon_deg <= north_east.lon_deg &&
           p.lat_deg >= south_west.lat_deg && p.lat_deg <= north_east.lat_deg;
  };
  if (std::any_of(ring.begin(), ring.end(), inside)) return true;
  if (ring.size() < 3) return false;
  // A corner of the box inside the ring (even-odd rule): the box lies in the area.
  const geodesy::LonLat corners[4] = {south_west,
                                      {north_east.lon_deg, south_west.lat_deg},
                                      north_east,
                                      {south_west.lon_deg, north_east.lat_deg}};
  const auto in_ring = [&](const geodesy::LonLat& q) {
    bool in = false;
    for (std::size_t i = 0, j = ring.size() - 1; i < ring.size(); j = i++) {
      const geodesy::LonLat& a = ring[i];
      const geodesy::LonLat& b = ring[j];
      if ((a.lat_deg > q.lat_deg) != (b.lat_deg > q.lat_deg) &&
          q.lon_deg < (b.lon_deg - a.lon_deg) * (q.lat_deg - a.lat_deg) / (b.lat_deg - a.lat_deg) + a.lon_deg)
        in = !in;
    }
    return in;
  };
  if (std::any_of(std::begin(corners), std::end(corners), in_ring)) return true;
  // An edge of the ring crossing the box with both ends outside it: clipped to the box
  // (Liang-Barsky), something of it remains.
  for (std::size_t i = 0; i < ring.size(); ++i) {
    const geodesy::LonLat& a = ring[i];
    const geodesy::LonLat& b = ring[(i + 1) % ring.size()];
    double t0 = 0, t1 = 1;
    const double dx = b.lon_deg - a.lon_deg, dy = b.lat_deg - a.lat_deg;
    const double p[4] = {-dx, dx, -dy, dy};
    const double q[4] = {a.lon_deg - south_west.lon_deg, north_east.lon_deg - a.lon_deg,
                         a.lat_deg - south_west.lat_deg, north_east.lat_deg - a.lat_deg};
    bool meets = true;
    for (int k = 0; k < 4 && meets; ++k) {
      if (p[k] == 0) {
        meets = q[k] >= 0;
      } else {
        const double t = q[k] / p[k];
        if (p[k] < 0)
          t0 = std::max(t0, t);
        else
          t1 = std::min(t1, t);
        meets = t0 <= t1;
      }
    }
    if (meets) return true;
  }
  return false;
}

namespace {

using Dataset = std::unique_ptr<void, DatasetCloser>;
using Zones = std::vector<std::pair<Geometry, ZoneOfConfidence>>;

/// The cell at `path` opened with its `updates`, or a refusal that says whether the cell or
/// an update is damaged (`errors` holds GDAL's first complaint).
Dataset open_cell(const std::string& path, const std::vector<std::string>& updates,
                  const ErrorCollector& errors) {
  // Features as whole objects (no primitives), each with its LNAM; a multi-point feature as
  // points; no depth appended to soundings; no linkage fields.
  const char* const open_options[] = {"RETURN_PRIMITIVES=OFF", "SPLIT_MULTIPOINT=ON", "ADD_SOUNDG_DEPTH=OFF",
                                      "LNAM_REFS=ON",          "RETURN_LINKAGES=OFF", nullptr};
  const char* const drivers[] = {"S57", nullptr};
  Dataset ds(GDALOpenEx(path.c_str(), GDAL_OF_VECTOR | GDAL_OF_READONLY, drivers, open_options, nullptr));
  if (!ds && !updates.empty()) {
    // Is it the cell or its updates? Without the updates, a good cell opens.
    const char* const without_updates[] = {"RETURN_PRIMITIVES=OFF", "UPDATES=IGNORE", nullptr};
    ErrorCollector quiet;
    const std::unique_ptr<void, DatasetCloser> base(
        GDALOpenEx(path.c_str(), GDAL_OF_VECTOR | GDAL_OF_READONLY, drivers, without_updates, nullptr));
    if (base)
      throw Error(path + ": the cell opens, but not with its update files " + joined(updates) +
                  (errors.first.empty() ? std::string() : " (GDAL: " + errors.first + ")") +
                  "; replace the damaged update (download the cell's updates again) or move the update files "
                  "away to read the cell without them");
  }
  if (!ds) {
    if (!errors.first.empty())
      throw Error(path + ": not a readable S-57 cell (GDAL: " + errors.first +
                  "); the file is damaged or truncated: download the ENC cell again");
    throw Error(path +
                ": not an S-57 ENC cell; give the cell's .000 file (IHO S-57, e.g. a NOAA ENC US5FL4DR.000)");
  }
  return ds;
}

/// The zones of confidence (M_QUAL), kept as OGR geometries for the containment tests.
Zones read_zones(void* ds, const std::function<void(const std::string&)>& fail_on_error) {
  Zones zones;
  if (OGRLayerH layer = GDALDatasetGetLayerByName(ds, "M_QUAL")) {
    OGR_L_ResetReading(layer);
    while (Feature f{OGR_L_GetNextFeature(layer)}) {
      OGRGeometryH g = OGR_F_GetGeometryRef(f.get());
      if (!g) continue;
      ZoneOfConfidence zone;
      zone.lnam = field_text(f.get(), "LNAM");
      const std::string catzoc = field_text(f.get(), "CATZOC");
      zone.catzoc = catzoc.empty() ? 0 : std::atoi(catzoc.c_str());
      zones.emplace_back(Geometry(OGR_G_Clone(g)), zone);
    }
    fail_on_error("M_QUAL");
  }
  return zones;
}

}  // namespace

Chart read_s57_chart(const std::string& path, const std::vector<std::string>& object_classes) {
  // A regular file within the size limit, or refused at once (a FIFO would block GDAL).
  io::files::check_user_file(path, "chart cell", io::files::kMaxChartBytes);
  static std::once_flag registered;
  std::call_once(registered, [] { GDALAllRegister(); });

  ErrorCollector errors;
  const std::vector<std::string> updates = update_files(path);
  const Dataset ds = open_cell(path, updates, errors);
  const std::string with_updates =
      updates.empty() ? std::string() : " or its update files " + joined(updates);
  const auto fail_on_error = [&](const std::string& where) {
    if (!errors.first.empty())
      throw Error(path + ": " + where + ": GDAL could not read the cell" + with_updates + " (" +
                  errors.first + "); the file is damaged or truncated: download the ENC cell again");
  };
  fail_on_error("opening");

  Chart chart;
  chart.path = path;
  const Zones zones = read_zones(ds.get(), fail_on_error);
  chart.zone_count = static_cast<int>(zones.size());
  // Without GEOS, OGR's Intersects only compares bounding boxes: a point would get the
  // zones whose box holds it, which is not the zone it lies in.
  if (!zones.empty() && !OGRGeometryFactory::haveGEOS())
    throw Error(path +
                ": M_QUAL: this GDAL is built without GEOS, so the zones of confidence cannot be tested; "
                "install a GDAL with GEOS (Debian's libgdal-dev has it)");

  for (const std::string& object_class : object_classes) {
    OGRLayerH layer = GDALDatasetGetLayerByName(ds.get(), object_class.c_str());
    if (!layer) continue;
    OGR_L_ResetReading(layer);
    while (Feature f{OGR_L_GetNextFeature(layer)}) {
      ChartFeature c;
      c.object_class = object_class;
      c.lnam = field_text(f.get(), "LNAM");
      take_geometry(OGR_F_GetGeometryRef(f.get()), c);
      if (c.lnam.empty())
        throw Error(path + ": " + object_class + " feature " + std::to_string(OGR_F_GetFID(f.get())) +
                    ": has no LNAM (feature identifier); the cell is not a valid ENC: use a cell from the "
                    "chart's producer");
      if (c.geometry == ChartGeometry::Point) {
        OGRGeometryH point = OGR_F_GetGeometryRef(f.get());
        for (const auto& [zone_geometry, zone] : zones)
          if (OGR_G_Intersects(zone_geometry.get(), point)) c.zones.push_back(zone);
      }
      chart.features.push_back(std::move(c));
    }
    fail_on_error(object_class);
  }
  return chart;
}

}  // namespace revisit::io::import
