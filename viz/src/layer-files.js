// Reads revisit's layer files (`*.local.geojson`): checks that each is a FeatureCollection in
// local metres whose features carry a `layer` property, and merges several files into one
// list of features per layer. Used by the page (window.Revisit.layerFiles) and by
// make-page.js in Node (module.exports), so a bad file gets the same message in both.
(function (root) {
  'use strict';

  const LOCAL_FRAME = 'local-enu-metres';

  /** A message that names the file and says how to fix it. */
  function fail(name, what, fix) {
    return new Error(name + ': ' + what + '; ' + fix);
  }

  /**
   * Checks one parsed file and returns its features. `name` is used in messages only.
   * Throws an Error naming the file, what is wrong and the fix.
   */
  function checkCollection(name, json) {
    if (json === null || typeof json !== 'object' || json.type !== 'FeatureCollection' ||
        !Array.isArray(json.features)) {
      throw fail(name, 'not a GeoJSON FeatureCollection',
        'give a layer file written by revisit (<name>.local.geojson)');
    }
    // The WGS-84 twin (<name>.geojson) has no frame member and degrees for coordinates: drawn
    // in metres it would be a dot, so refuse it rather than show something wrong.
    if (json['revisit:frame'] !== LOCAL_FRAME) {
      throw fail(name, 'not in local metres (no "revisit:frame": "' + LOCAL_FRAME + '")',
        'give the .local.geojson file written beside it');
    }
    json.features.forEach(function (f, i) {
      const where = 'feature ' + i;
      if (!f || f.type !== 'Feature' || !f.geometry || typeof f.geometry.type !== 'string') {
        throw fail(name, where + ' is not a GeoJSON Feature with a geometry',
          'give a layer file written by revisit');
      }
      if (!f.properties || typeof f.properties.layer !== 'string' || f.properties.layer === '') {
        throw fail(name, where + ' has no "layer" property',
          'give a layer file written by revisit (every feature has one, DESIGN.md section 6)');
      }
    });
    return json.features;
  }

  /**
   * Merges checked files ([{name, collection}]) into {layer: [features]}, in order of first
   * appearance. Every command writes the landmarks, so a feature that an earlier file already
   * holds verbatim is dropped (it would be drawn and counted twice); repeats inside one file
   * are kept (two simulated trajectories may coincide and both count).
   */
  function mergeLayers(files) {
    const byLayer = {};
    const earlier = new Set();
    files.forEach(function (file) {
      const here = [];
      checkCollection(file.name, file.collection).forEach(function (f) {
        const key = JSON.stringify([f.geometry, f.properties]);
        here.push(key);
        if (earlier.has(key)) return;
        (byLayer[f.properties.layer] = byLayer[f.properties.layer] || []).push(f);
      });
      here.forEach(function (key) { earlier.add(key); });
    });
    return byLayer;
  }

  const api = { LOCAL_FRAME: LOCAL_FRAME, checkCollection: checkCollection, mergeLayers: mergeLayers };
  if (typeof module !== 'undefined' && module.exports) module.exports = api;
  else (root.Revisit = root.Revisit || {}).layerFiles = api;
})(typeof window !== 'undefined' ? window : globalThis);
