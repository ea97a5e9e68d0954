// Turns the merged features of a run ({layer: [features]}) into Leaflet overlays: one overlay
// per `layer` value, each in its own pane so that toggling a layer keeps the stacking order of
// style.js. Inside an overlay the features are grouped by style variant (and, for registration
// slices, by heading) into L.geoJSON groups whose SVG paths carry CSS classes naming them:
// `rv-layer-<layer> rv-variant-<side or label> [rv-heading-<deg>]`. Coordinates go through the
// page's frame (frame.js: local metres, or degrees over a basemap); the plan's legs and
// departure points get their arrows, labels, popups and clearance disks from plan-view.js.
(function (root) {
  'use strict';

  const style = root.Revisit.style;

  // The layer whose features are slices of one heading cell each (the heading slider's).
  const SLICE_LAYER = 'regmap';
  // Landmark ids are written beside the points up to this many landmarks; a real chart has
  // more, with long ids that would cover each other, so there they show on hover only.
  const MAX_PERMANENT_LABELS = 30;
  // Layers whose features plan-view.js decorates (arrows, labels, popups, disks).
  const DECORATED = new Set(['leg', 'departure_point']);

  /** A CSS-class-safe token: 178.75 → "178_75". */
  function token(value) {
    return String(value).replace(/[^A-Za-z0-9_-]/g, '_');
  }

  function escapeHtml(text) {
    return String(text).replace(/[&<>"']/g, function (c) {
      return { '&': '&amp;', '<': '&lt;', '>': '&gt;', '"': '&quot;', "'": '&#39;' }[c];
    });
  }

  /** The hover text of a feature: its properties, one per line. */
  function describe(properties) {
    return Object.keys(properties).map(function (k) {
      return '<b>' + escapeHtml(k) + '</b> ' + escapeHtml(properties[k]);
    }).join('<br>');
  }

  /** Outer sets first: an inner set lies inside its outer one and must be drawn over it. */
  function sideRank(f) {
    return f.properties.side === 'outer' ? 0 : 1;
  }

  /** One L.geoJSON for features sharing a style variant (and heading). */
  function makeGroup(layer, variant, heading, features, pane, context) {
    const className = 'rv-layer-' + token(layer) + ' rv-variant-' + token(variant) +
      (heading === undefined ? '' : ' rv-heading-' + token(heading));
    const options = style.styleOf(features[0]);
    const group = L.geoJSON(features, {
      pane: pane,
      className: className,  // used by L.geoJSON for the lines and polygons it makes
      style: function () { return options; },
      coordsToLatLng: function (c) { return context.frame.toLatLng(c); },
      pointToLayer: function (f, latlng) {
        return L.circleMarker(latlng, { pane: pane, className: className, radius: 4 });
      },
      onEachFeature: function (f, l) {
        const id = f.properties.landmark_id;
        if (DECORATED.has(layer)) return;  // below, once the group exists: plan-view.js adds to it
        if (context.permanentLabels && layer === 'landmark' && f.geometry.type === 'Point' && id !== undefined) {
          // Landmark ids are what a user looks for first: shown beside the point.
          l.bindTooltip(escapeHtml(id), { permanent: true, direction: 'right', className: 'rv-landmark-label' });
        } else {
          l.bindTooltip(describe(f.properties), { sticky: true });
        }
      },
    });
    group.getLayers().forEach(function (l) {
      const f = l.feature;
      if (layer === 'leg' && f.geometry.type === 'LineString') context.planView.decorateLeg(f, l, group, pane);
      if (layer === 'departure_point' && f.geometry.type === 'Point') context.planView.decorateDeparturePoint(f, l, group, pane);
    });
    return group;
  }

  /**
   * Builds the overlays on `map` (panes are created there; nothing is added to the map yet),
   * placed by `frame` (frame.js); `planView` (plan-view.js) decorates legs and departure points.
   * Returns {overlays: [{layer, group, count, variants: [{variant, style}]}] in stacking
   * order, headings: the distinct slice headings (sorted), showHeading(h)}.
   */
  function buildOverlays(map, byLayer, frame, planView) {
    const names = Object.keys(byLayer).sort(function (a, b) { return style.rank(a) - style.rank(b); });
    const slices = [];  // {heading, group} of the slice layer
    const context = {
      frame: frame, planView: planView,
      permanentLabels: (byLayer.landmark || []).length <= MAX_PERMANENT_LABELS,
    };
    const overlays = names.map(function (layer, i) {
      const pane = 'rv-pane-' + token(layer);
      map.createPane(pane).style.zIndex = String(400 + i);  // above the tiles (200), below markers (600)
      const features = byLayer[layer].slice().sort(function (a, b) { return sideRank(a) - sideRank(b); });
      const buckets = new Map();  // insertion order keeps outer before inner
      features.forEach(function (f) {
        const variant = style.variantOf(f);
        const heading = layer === SLICE_LAYER && typeof f.properties.heading_deg === 'number'
          ? f.properties.heading_deg : undefined;
        const key = variant + '|' + heading;
        if (!buckets.has(key)) buckets.set(key, { variant: variant, heading: heading, features: [] });
        buckets.get(key).features.push(f);
      });
      const group = L.layerGroup();
      const variants = new Map();
      buckets.forEach(function (b) {
        const g = makeGroup(layer, b.variant, b.heading, b.features, pane, context);
        group.addLayer(g);
        if (b.heading !== undefined) slices.push({ heading: b.heading, group: g, parent: group });
        if (!variants.has(b.variant)) variants.set(b.variant, style.styleOf(b.features[0]));
      });
      return {
        layer: layer, group: group, count: features.length,
        variants: Array.from(variants, function (e) { return { variant: e[0], style: e[1] }; }),
      };
    });
    const headings = Array.from(new Set(slices.map(function (s) { return s.heading; })))
      .sort(function (a, b) { return a - b; });
    return {
      overlays: overlays,
      headings: headings,
      /** Keeps in the slice layer only the groups of heading `h` (the others stay built). */
      showHeading: function (h) {
        slices.forEach(function (s) {
          if (s.heading === h) s.parent.addLayer(s.group);
          else s.parent.removeLayer(s.group);
        });
      },
    };
  }

  root.Revisit.layers = { buildOverlays: buildOverlays, escapeHtml: escapeHtml, token: token, describe: describe };
})(window);
