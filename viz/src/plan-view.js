// The plan as a person reads it: each leg with an arrow, a label (compass heading and
// detection-time window) and a popup (departure area, clearance, departure point); each
// departure point with its clearance disk; and the initial view, framed on the plan (or, with
// no plan, on the start and the nearest launch point), with a control that fits the whole map.
(function (root) {
  'use strict';

  const R = root.Revisit;
  const CLEARANCE_VERTICES = 72;  // the disk drawn as a polygon in local metres, exact in both frames

  function fixed(v, digits) {
    return typeof v === 'number' ? v.toFixed(digits) : '?';
  }

  /** "175°" (compass heading, clockwise from North), without float noise. */
  function degrees(v) {
    return +Number(v).toFixed(2) + '\u00b0';
  }

  /** Every [x, y] of a GeoJSON geometry (local metres). */
  function positions(geometry) {
    const out = [];
    (function walk(c) {
      if (typeof c[0] === 'number') out.push(c);
      else c.forEach(walk);
    })(geometry.coordinates);
    return out;
  }

  /** The clearance disk of a departure point as a ring of local [x, y]. */
  function diskRing(centre, radius) {
    const ring = [];
    for (let i = 0; i < CLEARANCE_VERTICES; ++i) {
      const a = 2 * Math.PI * i / CLEARANCE_VERTICES;
      ring.push([centre[0] + radius * Math.cos(a), centre[1] + radius * Math.sin(a)]);
    }
    return ring;
  }

  /** The nearest point of segment [a, b] to p. */
  function nearestOnSegment(p, a, b) {
    const dx = b[0] - a[0], dy = b[1] - a[1];
    const len2 = dx * dx + dy * dy;
    const t = len2 === 0 ? 0 : Math.max(0, Math.min(1, ((p[0] - a[0]) * dx + (p[1] - a[1]) * dy) / len2));
    return [a[0] + t * dx, a[1] + t * dy];
  }

  /** Whether p lies inside a ring (even-odd rule). */
  function inRing(p, ring) {
    let inside = false;
    for (let i = 0, j = ring.length - 1; i < ring.length; j = i++) {
      const a = ring[i], b = ring[j];
      if ((a[1] > p[1]) !== (b[1] > p[1]) && p[0] < (b[0] - a[0]) * (p[1] - a[1]) / (b[1] - a[1]) + a[0]) inside = !inside;
    }
    return inside;
  }

  /** The polygons ([rings]) of a Polygon or MultiPolygon geometry. */
  function polygonsOf(geometry) {
    if (geometry.type === 'Polygon') return [geometry.coordinates];
    if (geometry.type === 'MultiPolygon') return geometry.coordinates;
    return [];
  }

  /**
   * The point of the launch region (features of layer "launch") nearest to `p`, local [x, y]:
   * `p` itself when it lies inside a part; null without launch polygons.
   */
  function nearestLaunchPoint(launchFeatures, p) {
    let best = null;
    let bestD = Infinity;
    (launchFeatures || []).forEach(function (f) {
      polygonsOf(f.geometry).forEach(function (rings) {
        if (rings.length && inRing(p, rings[0]) && !rings.slice(1).some(function (h) { return inRing(p, h); })) {
          best = p.slice();
          bestD = 0;
        }
        rings.forEach(function (ring) {
          for (let i = 0; i < ring.length; ++i) {
            const q = nearestOnSegment(p, ring[i], ring[(i + 1) % ring.length]);
            const d = Math.hypot(q[0] - p[0], q[1] - p[1]);
            if (d < bestD) { bestD = d; best = q; }
          }
        });
      });
    });
    return best;
  }

  /**
   * What the page decorates and frames, from the merged features ({layer: [features]}):
   * departure points by "from|to", so a leg's popup can name its own.
   */
  function makePlanView(byLayer, frame) {
    const departurePoints = new Map();
    (byLayer.departure_point || []).forEach(function (f) {
      departurePoints.set(f.properties.from + '|' + f.properties.to, f);
    });
    const legs = [];  // {feature, line, arrow, label} of every leg drawn

    function where(xy) {
      let text = '(' + fixed(xy[0], 2) + ', ' + fixed(xy[1], 2) + ') m';
      if (frame.geographic) {
        const ll = frame.toLatLng(xy);
        text += ', ' + ll.lat.toFixed(7) + '\u00b0 ' + ll.lng.toFixed(7) + '\u00b0';
      }
      return text;
    }

    /** The leg's popup: what the operator checks before a dive. */
    function popupHtml(p) {
      const esc = R.layers.escapeHtml;
      const rows = [
        ['leg', esc(p.from) + ' \u2192 ' + esc(p.to)],
        ['compass heading', degrees(p.heading_deg) + (p.cell_deg !== undefined ? ' (cell ' + degrees(p.cell_deg) + ')' : '')],
        ['detection after', fixed(p.duration_min_s, 1) + ' \u2013 ' + fixed(p.duration_max_s, 1) + ' s'],
        ['distance', fixed(p.distance_min_m, 1) + ' \u2013 ' + fixed(p.distance_max_m, 1) + ' m'],
      ];
      const dp = departurePoints.get(p.from + '|' + p.to);
      if (p.departure_area_m2 !== undefined || dp) {
        rows.push(['departure area', fixed(p.departure_area_m2, 3) + ' m\u00b2']);
        rows.push(['clearance', fixed(p.clearance_m !== undefined ? p.clearance_m : dp && dp.properties.clearance_m, 3) + ' m']);
        rows.push(['departure point', dp ? where(dp.geometry.coordinates) : 'not in the layers']);
      } else {
        rows.push(['departure', 'from the start']);
      }
      return '<table class="rv-leg-popup">' + rows.map(function (r) {
        return '<tr><th>' + r[0] + '</th><td>' + r[1] + '</td></tr>';
      }).join('') + '</table>';
    }

    /** The leg's arrow (at its middle, pointing from `from` to `to`) and its label. */
    function decorateLeg(f, line, group, pane) {
      const p = f.properties;
      const c = f.geometry.coordinates;
      const a = c[0], b = c[c.length - 1];
      // The screen direction of the drawn line (North up in both frames), clockwise from up.
      const pa = frame.crs.latLngToPoint(frame.toLatLng(a), 0);
      const pb = frame.crs.latLngToPoint(frame.toLatLng(b), 0);
      const angle = Math.atan2(pb.x - pa.x, -(pb.y - pa.y)) * 180 / Math.PI;
      const colour = line.options.color;
      const arrow = L.marker(frame.toLatLng([(a[0] + b[0]) / 2, (a[1] + b[1]) / 2]), {
        pane: pane, interactive: false, keyboard: false,
        icon: L.divIcon({
          className: 'rv-leg-arrow', iconSize: [18, 18], iconAnchor: [9, 9],
          html: '<svg width="18" height="18" viewBox="-9 -9 18 18" style="transform: rotate(' + angle.toFixed(2) +
            'deg)"><path d="M0,-8 L6,6 L0,2 L-6,6 Z" fill="' + colour + '" stroke="#fff" stroke-width="1"/></svg>',
        }),
      });
      group.addLayer(arrow);
      const label = degrees(p.heading_deg) + ' \u00b7 ' + fixed(p.duration_min_s, 1) + '\u2013' + fixed(p.duration_max_s, 1) + ' s';
      line.bindTooltip(R.layers.escapeHtml(label), { permanent: true, direction: 'right', offset: [10, 0], className: 'rv-leg-label' });
      line.bindPopup(popupHtml(p), { className: 'rv-leg-popup-box', maxWidth: 360 });
      legs.push({ from: p.from, to: p.to, line: line, arrow: arrow, angle: angle, label: label });
    }

    /** The clearance disk under a departure point: where the relocation must land. */
    function decorateDeparturePoint(f, marker, group, pane) {
      const p = f.properties;
      marker.bindTooltip(R.layers.describe(p), { sticky: true });
      if (typeof p.clearance_m === 'number' && p.clearance_m > 0) {
        const ring = diskRing(f.geometry.coordinates, p.clearance_m).map(frame.toLatLng);
        const disk = L.polygon(ring, Object.assign({ pane: pane, className: 'rv-clearance', interactive: false },
          R.style.EXTRA.clearance));
        group.addLayer(disk);
        disk.bringToBack();
      }
    }

    /** Local [x, y] of the plan's framing: start, legs, departure sets and points (with
     * their disks) and the target(s). Empty when there is no plan. */
    function planPositions() {
      const out = [];
      if (!(byLayer.leg || []).length) return out;
      ['start', 'leg', 'departure'].forEach(function (layer) {
        (byLayer[layer] || []).forEach(function (f) { Array.prototype.push.apply(out, positions(f.geometry)); });
      });
      (byLayer.departure_point || []).forEach(function (f) {
        const r = f.properties.clearance_m || 0;
        const c = f.geometry.coordinates;
        out.push([c[0] - r, c[1] - r], [c[0] + r, c[1] + r]);
      });
      (byLayer.landmark || []).forEach(function (f) {
        if (f.properties.label === 'target') Array.prototype.push.apply(out, positions(f.geometry));
      });
      return out;
    }

    /** The start's position (its first position: a point, or a polygon's first vertex). */
    function startPoint() {
      const s = (byLayer.start || [])[0];
      return s ? positions(s.geometry)[0] : null;
    }

    /**
     * The initial view: the plan; on a launch page (`revisit launch --html`: the region by first
     * landmark) the region; with no plan, the start and the nearest launch point; with none of
     * them, null (the page then shows the whole map). Returns {kind, bounds, start, launchPoint}.
     */
    function initialView() {
      const plan = planPositions();
      if (plan.length) return { kind: 'plan', bounds: L.latLngBounds(plan.map(frame.toLatLng)) };
      if ((byLayer.launch_landmark || []).length) {
        const region = [].concat.apply([], byLayer.launch.map(function (f) { return positions(f.geometry); }));
        return { kind: 'launch region', bounds: L.latLngBounds(region.map(frame.toLatLng)) };
      }
      const s = startPoint();
      if (s) {
        const q = nearestLaunchPoint(byLayer.launch, s);
        const pts = q ? [s, q] : [s];
        return { kind: q ? 'start and nearest launch point' : 'start', bounds: L.latLngBounds(pts.map(frame.toLatLng)), start: s, launchPoint: q };
      }
      return null;
    }

    return {
      decorateLeg: decorateLeg,
      decorateDeparturePoint: decorateDeparturePoint,
      initialView: initialView,
      legs: legs,
    };
  }

  /** Buttons that fit the view: "plan" (the initial view) and "whole map" (every feature). */
  const FitControl = L.Control.extend({
    options: { position: 'topleft' },

    /** `views`: [{name, title, fit()}]. */
    initialize: function (views, options) {
      L.setOptions(this, options);
      this._views = views;
    },

    onAdd: function () {
      const box = L.DomUtil.create('div', 'rv-fit leaflet-bar');
      L.DomEvent.disableClickPropagation(box);
      this._views.forEach(function (v) {
        const a = L.DomUtil.create('a', 'rv-fit-' + v.name, box);
        a.href = '#';
        a.textContent = v.title;
        a.title = v.tip;
        a.setAttribute('role', 'button');
        L.DomEvent.on(a, 'click', function (e) { L.DomEvent.preventDefault(e); v.fit(); });
      });
      return box;
    },
  });

  R.planView = {
    makePlanView: makePlanView,
    nearestLaunchPoint: nearestLaunchPoint,
    fitControl: function (views, options) { return new FitControl(views, options); },
  };
})(window);
