// The frame the page draws in. Layer files are in local metres (x East, y North) of the map;
// a map with a WGS-84 origin ("revisit:origin" in its layer files) is drawn on the Earth
// (Leaflet's Web Mercator, under a tile basemap), one without in local metres (L.CRS.Simple,
// one map unit = one metre). Local metres become degrees exactly as revisit writes its WGS-84
// twins (io/geo.cpp, LocalFrame::to_wgs84): the point of the origin's East-North-Up tangent
// plane at (x, y) is moved along Up onto the WGS-84 ellipsoid. Used by the page
// (window.Revisit.frame) and by Node (module.exports).
(function (root) {
  'use strict';

  const A = 6378137;                 // WGS-84 semi-major axis, metres
  const F = 1 / 298.257223563;       // WGS-84 flattening
  const E2 = F * (2 - F);            // first eccentricity squared
  const RAD = Math.PI / 180;

  /** Earth-centred coordinates of a geodetic point (degrees, metres). */
  function toEcef(latDeg, lonDeg, h) {
    const phi = latDeg * RAD;
    const lam = lonDeg * RAD;
    const n = A / Math.sqrt(1 - E2 * Math.sin(phi) * Math.sin(phi));
    return [(n + h) * Math.cos(phi) * Math.cos(lam), (n + h) * Math.cos(phi) * Math.sin(lam),
      (n * (1 - E2) + h) * Math.sin(phi)];
  }

  /** Geodetic latitude, longitude (degrees) and height (metres) of an Earth-centred point
   * away from the poles (a local frame covers 1000 km at most): fixed-point iteration on the
   * latitude, which converges by a factor e² per step. */
  function fromEcef(p) {
    const r = Math.hypot(p[0], p[1]);
    let phi = Math.atan2(p[2], r * (1 - E2));
    let n = A;
    for (let i = 0; i < 10; ++i) {
      n = A / Math.sqrt(1 - E2 * Math.sin(phi) * Math.sin(phi));
      phi = Math.atan2(p[2] + E2 * n * Math.sin(phi), r);
    }
    n = A / Math.sqrt(1 - E2 * Math.sin(phi) * Math.sin(phi));
    return { lat: phi / RAD, lon: Math.atan2(p[1], p[0]) / RAD, h: r / Math.cos(phi) - n };
  }

  /** Converts between local metres and WGS-84 degrees around `origin` ({lat, lon}). */
  function geoConverter(origin) {
    if (!(Number.isFinite(origin.lat) && Math.abs(origin.lat) <= 90 && Number.isFinite(origin.lon) &&
          Math.abs(origin.lon) <= 180)) {
      throw new Error('"revisit:origin" ' + JSON.stringify(origin) + ' is not a WGS-84 position {lat, lon}');
    }
    const phi = origin.lat * RAD;
    const lam = origin.lon * RAD;
    const sp = Math.sin(phi), cp = Math.cos(phi), sl = Math.sin(lam), cl = Math.cos(lam);
    const o = toEcef(origin.lat, origin.lon, 0);
    function enuToEcef(e, n, u) {
      return [o[0] - sl * e - sp * cl * n + cp * cl * u, o[1] + cl * e - sp * sl * n + cp * sl * u,
        o[2] + cp * n + sp * u];
    }
    return {
      /** [lon, lat] of local [x, y] (metres), on the ellipsoid. */
      toWgs84: function (xy) {
        // Newton on the height of the tangent-plane point, as LocalFrame::to_wgs84 does.
        let u = 0;
        let g = fromEcef(enuToEcef(xy[0], xy[1], u));
        for (let i = 0; i < 20 && Math.abs(g.h) >= 1e-9; ++i) {
          u -= g.h;
          g = fromEcef(enuToEcef(xy[0], xy[1], u));
        }
        return [g.lon, g.lat];
      },
      /** Local [x, y] (metres) of [lon, lat]: the East and North components of its offset. */
      toLocal: function (lonLat) {
        const p = toEcef(lonLat[1], lonLat[0], 0);
        const d = [p[0] - o[0], p[1] - o[1], p[2] - o[2]];
        return [-sl * d[0] + cl * d[1], -sp * cl * d[0] - sp * sl * d[1] + cp * d[2]];
      },
    };
  }

  /**
   * The origin shared by layer files ([{name, collection}]): null when none has one. Files
   * with different origins cannot be drawn together (their metres are of different frames).
   */
  function originOf(files) {
    let origin = null;
    let from = null;
    files.forEach(function (file) {
      const o = file.collection['revisit:origin'];
      if (o === undefined || o === null) return;
      if (typeof o !== 'object' || typeof o.lat !== 'number' || typeof o.lon !== 'number') {
        throw new Error(file.name + ': "revisit:origin" is not {"lat": degrees, "lon": degrees}; ' +
          'give a layer file written by revisit');
      }
      if (origin === null) {
        origin = { lat: o.lat, lon: o.lon };
        from = file.name;
      } else if (o.lat !== origin.lat || o.lon !== origin.lon) {
        throw new Error(file.name + ': its origin (' + o.lat + ', ' + o.lon + ') is not that of ' + from + ' (' +
          origin.lat + ', ' + origin.lon + '); open together only the files of runs on one map');
      }
    });
    return origin;
  }

  /**
   * The page's frame: {geographic, origin, crs, toLatLng([x, y]), toLocal(latLng)}; with
   * `origin` null (or `forceLocal`), local metres. Needs Leaflet (L) in the page only.
   */
  function makeFrame(origin, forceLocal) {
    if (origin === null || forceLocal) {
      return {
        geographic: false,
        origin: origin,
        crs: L.CRS.Simple,
        toLatLng: function (xy) { return L.latLng(xy[1], xy[0]); },
        toLocal: function (ll) { return [ll.lng, ll.lat]; },
      };
    }
    const c = geoConverter(origin);
    return {
      geographic: true,
      origin: origin,
      crs: L.CRS.EPSG3857,
      toLatLng: function (xy) { const g = c.toWgs84(xy); return L.latLng(g[1], g[0]); },
      toLocal: function (ll) { return c.toLocal([ll.lng, ll.lat]); },
    };
  }

  const api = { geoConverter: geoConverter, originOf: originOf, makeFrame: makeFrame };
  if (typeof module !== 'undefined' && module.exports) module.exports = api;
  else (root.Revisit = root.Revisit || {}).frame = api;
})(typeof window !== 'undefined' ? window : globalThis);
