// The viewer: draws the layer files of a run on a Leaflet map. A map with a WGS-84 origin is
// drawn on the Earth over OpenStreetMap's tiles (basemap.js; without a network the page still
// works and says so); one without, in local metres (L.CRS.Simple: x East → right, y North → up,
// one map unit = one metre). It opens framed on the plan (plan-view.js) and replays a dive
// when the files hold simulated dives (replay.js); on a launch region a click says where the
// point leads (launch-query.js). The files come inlined in the page
// (plan.html, make-page.js) or from the file picker. `#local` in the page's address draws a
// map with an origin in local metres too.
(function (root) {
  'use strict';

  const R = root.Revisit;
  let current = null;  // the map shown now, replaced when other files are opened

  function showMessage(text) {
    const box = document.getElementById('rv-message');
    box.textContent = text;
    box.hidden = !text;
  }

  /** The layer control's label of an overlay: its name and feature count. */
  function controlLabel(o) {
    return '<span class="rv-control-name" data-layer="' + R.layers.escapeHtml(o.layer) + '">' +
      R.layers.escapeHtml(o.layer) + '</span> <span class="rv-control-count">' + o.count + '</span>';
  }

  /** Draws `files` ([{name, collection}]); throws an Error naming a bad file. */
  function show(files, title) {
    const byLayer = R.layerFiles.mergeLayers(files);  // checks every file before drawing any
    if (Object.keys(byLayer).length === 0) throw new Error(files.map(function (f) { return f.name; }).join(', ') +
      ': no features; give the layer files of a run that wrote some');
    const frame = R.frame.makeFrame(R.frame.originOf(files), root.location.hash === '#local');
    if (current) current.stop();
    const map = L.map('rv-map', frame.geographic ? {
      crs: frame.crs,
      minZoom: 2, maxZoom: 24,  // OpenStreetMap's tiles stop at 19; deeper, they are scaled up
      zoomSnap: 0.25,
    } : {
      crs: frame.crs,
      minZoom: -12, maxZoom: 12,  // CRS.Simple zoom z is 2^z pixels per metre: km to cm
      zoomSnap: 0.25,
      attributionControl: false,
    });
    const planView = R.planView.makePlanView(byLayer, frame);
    const built = R.layers.buildOverlays(map, byLayer, frame, planView);
    const control = {};
    const whole = L.latLngBounds([]);
    built.overlays.forEach(function (o) {
      o.group.addTo(map);
      control[controlLabel(o)] = o.group;
      o.group.eachLayer(function (g) { whole.extend(g.getBounds ? g.getBounds() : g.getLatLng()); });
    });
    L.control.layers(null, control, { collapsed: false, position: 'topright' }).addTo(map);
    const first = planView.initialView();
    /** Fits `bounds` in the part of the map that the controls at its sides leave free. */
    const fitFree = function (bounds) {
      const widest = function (selector) {
        return Math.max.apply(null, [0].concat(Array.from(map.getContainer().querySelectorAll(selector))
          .map(function (e) { return e.offsetWidth + 10; })));
      };
      const left = widest('.leaflet-top.leaflet-left .leaflet-control') + 20;
      const right = widest('.leaflet-right .leaflet-control') + 20;
      // The boxes at the bottom left (basemap, replay; and the scale bar, 30 px, which needs a
      // view to be added) are wide: the view ends above them.
      const bottom = map.getContainer().querySelector('.leaflet-bottom.leaflet-left').offsetHeight + 50;
      const size = map.getSize();
      const free = size.x - left - right > 200 && size.y - bottom - 30 > 200;
      // Not animated: the view is where it is asked at once (the page's state tells it).
      map.fitBounds(bounds, Object.assign({ animate: false },
        free ? { paddingTopLeft: [left, 30], paddingBottomRight: [right, bottom] } : { padding: [30, 30] }));
    };
    const fitFirst = function () {
      // A view of one point (a start inside the launch region) is shown 40 m across.
      const c = frame.toLocal(first.bounds.getCenter());
      fitFree(first.bounds.getNorthEast().equals(first.bounds.getSouthWest())
        ? L.latLngBounds([frame.toLatLng([c[0] - 20, c[1] - 20]), frame.toLatLng([c[0] + 20, c[1] + 20])]) : first.bounds);
    };
    const fitWhole = function () { fitFree(whole); };
    const views = [{ name: 'whole', title: 'whole map', tip: 'fit every feature of the map', fit: fitWhole }];
    if (first) views.unshift({ name: 'first', title: first.kind === 'plan' ? 'plan' : first.kind === 'launch region' ? 'region' : 'start', tip: 'back to the ' + first.kind, fit: fitFirst });
    R.planView.fitControl(views).addTo(map);
    if (built.headings.length > 1) {
      R.headingSlider(built.headings, built.showHeading).addTo(map);
    }
    if (first && first.launchPoint) {
      // Where the vehicle could start instead: the way there, as `plan` names it.
      const s = first.start, q = first.launchPoint;
      const heading = ((90 - Math.atan2(q[1] - s[1], q[0] - s[0]) * 180 / Math.PI) % 360 + 360) % 360;
      L.polyline([s, q].map(frame.toLatLng), { className: 'rv-launch-way', color: '#b35900', weight: 1.5, dashArray: '4 4', interactive: false })
        .addTo(map);
      L.circleMarker(frame.toLatLng(q), Object.assign({ className: 'rv-launch-point', radius: 5 }, R.style.EXTRA.detection,
        { color: '#b35900' })).bindTooltip('nearest launch point: ' + Math.hypot(q[0] - s[0], q[1] - s[1]).toFixed(1) + ' m from the start at ' +
        heading.toFixed(1) + '\u00b0', { permanent: true, direction: 'right', className: 'rv-launch-label' }).addTo(map);
    }
    // A launch region by first landmark: a click asks where that point leads.
    const launchQuery = R.launchQuery.makeLaunchQuery(byLayer);
    if (launchQuery) {
      map.on('click', function (e) {
        const p = frame.toLocal(e.latlng);
        L.popup({ className: 'rv-launch-query' }).setLatLng(e.latlng)
          .setContent(R.launchQuery.describe(launchQuery(p), p)).openOn(map);
      });
    }
    const entries = [];
    built.overlays.forEach(function (o) {
      o.variants.forEach(function (v) { entries.push({ layer: o.layer, style: v.style }); });
    });
    if (byLayer.departure_point) entries.push({ layer: 'clearance', style: R.style.EXTRA.clearance });
    const replay = R.replay.makeReplay(map, byLayer, frame, sensorOf(files));
    if (replay) ['replayed', 'vehicle', 'sonar', 'detection'].forEach(function (k) { entries.push({ layer: k, style: R.style.EXTRA[k] }); });
    R.legend(entries).addTo(map);
    // Tiles are asked for once the map has a view: those of the first view.
    const basemap = frame.geographic ? R.basemap.addBasemap(map) : null;
    // The controls are in place: the first view goes where they leave room.
    if (first) fitFirst();
    else fitWhole();
    const scale = R.scaleBar().addTo(map);
    if (title) document.title = title;
    document.getElementById('rv-title').textContent = title || files.map(function (f) { return f.name; }).join(', ');
    showMessage('');
    // For the browser test and the devtools console: what is drawn, without digging.
    current = root.revisitViewer = {
      map: map, frame: frame, overlays: built.overlays, headings: built.headings, scale: scale,
      initialView: first ? first.kind : 'whole map', launchPoint: first ? first.launchPoint || null : null,
      legs: planView.legs, basemap: basemap, replay: replay,
      // launchQuery([x, y]) (local metres): the click's answer, or null; absent without a region.
      launchQuery: launchQuery,
      stop: function () { if (replay) replay.stop(); map.remove(); },
    };
  }

  /** The map's sonar when a layer file carries it ("revisit:sensor"), else null. */
  function sensorOf(files) {
    const f = files.find(function (x) { return x.collection['revisit:sensor']; });
    return f ? f.collection['revisit:sensor'] : null;
  }

  /** Reads the files chosen in the picker (file:// forbids fetch, FileReader is allowed). */
  function openPicked(fileList) {
    const picked = Array.from(fileList);
    Promise.all(picked.map(function (file) {
      return file.text().then(function (text) {
        try {
          return { name: file.name, collection: JSON.parse(text) };
        } catch (e) {
          throw new Error(file.name + ': not JSON (' + e.message + '); give a .local.geojson file written by revisit');
        }
      });
    })).then(function (files) {
      show(files, null);
    }).catch(function (e) {
      showMessage(e.message);
    });
  }

  function start() {
    if (typeof L === 'undefined') {
      // index.html opened before `npm ci`: say what to run rather than show an empty page.
      showMessage('Leaflet was not found (viz/node_modules/leaflet): run `npm ci` in viz/, then reload.');
      return;
    }
    document.getElementById('rv-open').addEventListener('change', function (e) { openPicked(e.target.files); });
    const data = JSON.parse(document.getElementById('revisit-data').textContent);
    if (data === null) {
      showMessage('Open the layer files of a run (*.local.geojson): several files are drawn together.');
      return;
    }
    try {
      show(data.files, data.title);
    } catch (e) {
      showMessage(e.message);
      throw e;  // also a page error: an inlined page that cannot be drawn is a bug of its maker
    }
  }

  document.addEventListener('DOMContentLoaded', start);
})(window);
