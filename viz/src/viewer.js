// The viewer: draws the layer files of a run on a Leaflet map in local metres (L.CRS.Simple:
// x East → right, y North → up, one map unit = one metre; no tiles, so it works offline).
// The files come inlined in the page (plan.html, make-page.js) or from the file picker.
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
    if (current) current.map.remove();
    const map = L.map('rv-map', {
      crs: L.CRS.Simple,
      minZoom: -12, maxZoom: 12,  // CRS.Simple zoom z is 2^z pixels per metre: km to cm
      zoomSnap: 0.25,
      attributionControl: false,
    });
    const built = R.layers.buildOverlays(map, byLayer);
    const control = {};
    const bounds = L.latLngBounds([]);
    built.overlays.forEach(function (o) {
      o.group.addTo(map);
      control[controlLabel(o)] = o.group;
      o.group.eachLayer(function (g) { bounds.extend(g.getBounds()); });
    });
    map.fitBounds(bounds, { padding: [20, 20] });
    L.control.layers(null, control, { collapsed: false, position: 'topright' }).addTo(map);
    if (built.headings.length > 1) {
      R.headingSlider(built.headings, built.showHeading).addTo(map);
    }
    const entries = [];
    built.overlays.forEach(function (o) {
      o.variants.forEach(function (v) { entries.push({ layer: o.layer, style: v.style }); });
    });
    R.legend(entries).addTo(map);
    const scale = R.scaleBar().addTo(map);
    if (title) document.title = title;
    document.getElementById('rv-title').textContent = title || files.map(function (f) { return f.name; }).join(', ');
    showMessage('');
    // For the browser test and the devtools console: what is drawn, without digging.
    current = root.revisitViewer = { map: map, overlays: built.overlays, headings: built.headings, scale: scale };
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
