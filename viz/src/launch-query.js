// "Where does this point lead?" on a launch page: a click inside the launch region answers
// like `revisit launch --at X Y` from the layers alone — among the first landmarks whose
// share of the region (layer launch_landmark) holds the point, the one whose chain is
// cheapest from there (the planner's cost: the centroid distance to the landmark plus the
// landmark's chain cost), its headings (the exact heading of the point's part with
// `launch --parts`), and the chain's cost. `launch --at` plans the point itself and may also
// find first legs to landmarks whose launch box does not hold it: it is the certified answer,
// this one the instant one.
(function (root) {
  'use strict';

  const R = root.Revisit;

  /** Even-odd test of a point in one GeoJSON polygon (outer ring and holes), local metres. */
  function inPolygon(rings, p) {
    let inside = false;
    rings.forEach(function (ring) {
      for (let i = 0, j = ring.length - 1; i < ring.length; j = i++) {
        const a = ring[i], b = ring[j];
        if ((a[1] > p[1]) !== (b[1] > p[1]) && p[0] < (b[0] - a[0]) * (p[1] - a[1]) / (b[1] - a[1]) + a[0]) inside = !inside;
      }
    });
    return inside;
  }

  function inFeature(f, p) {
    const g = f.geometry;
    if (!g) return false;
    if (g.type === 'Polygon') return inPolygon(g.coordinates, p);
    if (g.type === 'MultiPolygon') return g.coordinates.some(function (poly) { return inPolygon(poly, p); });
    return false;
  }

  /** A landmark feature's centre: its point, or its outer ring's vertex mean. */
  function centreOf(f) {
    const g = f.geometry;
    if (g.type === 'Point') return g.coordinates;
    const ring = g.type === 'Polygon' ? g.coordinates[0] : g.coordinates[0][0];
    const n = ring.length - 1;  // GeoJSON rings repeat their first vertex
    let x = 0, y = 0;
    for (let i = 0; i < n; ++i) { x += ring[i][0]; y += ring[i][1]; }
    return [x / n, y / n];
  }

  /**
   * The query of a page's layers (byLayer: layer name → features, local metres), or null when
   * they hold no launch region by landmark. query([x, y]) → {landmark, headings, heading_deg,
   * chain_cost_m, cost_m} or null outside the region.
   */
  function makeLaunchQuery(byLayer) {
    const shares = byLayer.launch_landmark || [];
    if (shares.length === 0) return null;
    const centres = {};
    (byLayer.landmark || []).forEach(function (f) { centres[f.properties.landmark_id] = centreOf(f); });
    const parts = byLayer.launch_part || [];
    return function (p) {
      let best = null;
      shares.forEach(function (f) {
        if (!inFeature(f, p)) return;
        const id = f.properties.landmark_id, c = centres[id];
        const first = c ? Math.hypot(c[0] - p[0], c[1] - p[1]) : 0;
        const cost = first + f.properties.cost_m;
        if (best === null || cost < best.cost_m) {
          best = { landmark: id, headings: f.properties.headings_deg, heading_deg: null,
            chain_cost_m: f.properties.cost_m, cost_m: cost };
        }
      });
      if (best === null) return null;
      // With every part in the layers: the first heading whose part holds the point.
      const part = parts.find(function (f) { return f.properties.landmark_id === best.landmark && inFeature(f, p); });
      if (part) best.heading_deg = part.properties.heading_deg;
      return best;
    };
  }

  /** The popup text of an answer (null: outside the region). */
  function describe(answer, p) {
    const at = '(' + p[0].toFixed(1) + ', ' + p[1].toFixed(1) + ')';
    if (answer === null) return 'no launch point at ' + at + ': outside the certified launch region';
    const heading = answer.heading_deg !== null ? 'heading ' + answer.heading_deg.toFixed(1) + '\u00b0'
      : answer.headings === 'every heading' ? 'any heading' : 'headings ' + answer.headings;
    return 'from ' + at + ': first landmark <b>' + R.layers.escapeHtml(answer.landmark) + '</b> at ' +
      R.layers.escapeHtml(heading) + '; chain cost ' + answer.chain_cost_m.toFixed(1) + ' m from it on (' +
      answer.cost_m.toFixed(1) + ' m with the first leg)';
  }

  R.launchQuery = { makeLaunchQuery: makeLaunchQuery, describe: describe };
})(window);
