// The basemap of a map with a WGS-84 origin: OpenStreetMap's tiles, fetched from the user's
// network, with their attribution. Offline (or when the tile server refuses), the page works
// without them and says "basemap unavailable"; the only errors are the failed tile requests
// themselves, which the browser logs.
(function (root) {
  'use strict';

  const OSM_URL = 'https://tile.openstreetmap.org/{z}/{x}/{y}.png';
  const OSM_ATTRIBUTION = '&copy; <a href="https://www.openstreetmap.org/copyright">OpenStreetMap</a> contributors';

  /** The basemap's state, shown in a small box: loading, shown or unavailable. */
  const Status = L.Control.extend({
    options: { position: 'bottomleft' },

    onAdd: function () {
      this._box = L.DomUtil.create('div', 'rv-basemap');
      this.set('loading', 'basemap: loading OpenStreetMap tiles\u2026');
      return this._box;
    },

    /** `state`: "loading", "shown" or "unavailable". */
    set: function (state, text) {
      if (this.state) this._box.classList.remove('rv-basemap-' + this.state);
      this.state = state;
      this._box.classList.add('rv-basemap-' + state);
      this._box.textContent = text;
      this._box.hidden = state === 'shown';
    },
  });

  /**
   * Adds the tile layer and its status box to `map`. Returns {layer, status, state()}: the
   * state is "unavailable" once a tile failed before any loaded, "shown" once one loaded.
   */
  function addBasemap(map, url) {
    const layer = L.tileLayer(url || OSM_URL, {
      attribution: OSM_ATTRIBUTION,
      maxNativeZoom: 19,  // OpenStreetMap's deepest tiles; deeper zooms scale them up
      maxZoom: map.getMaxZoom(),
      crossOrigin: false,
    });
    const status = new Status().addTo(map);
    let loaded = 0;
    let failed = 0;
    layer.on('tileload', function () {
      ++loaded;
      status.set('shown', '');
    });
    layer.on('tileerror', function () {
      ++failed;
      if (loaded === 0) {
        status.set('unavailable', 'basemap unavailable (no network, or the OpenStreetMap tile server ' +
          'did not answer): the plan is drawn without it');
      }
    });
    layer.addTo(map);
    return {
      layer: layer,
      status: status,
      state: function () { return { state: status.state, loaded: loaded, failed: failed }; },
    };
  }

  (root.Revisit = root.Revisit || {}).basemap = { addBasemap: addBasemap, OSM_URL: OSM_URL };
})(window);
