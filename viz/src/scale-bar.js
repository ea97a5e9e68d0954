// A scale bar in metres, in both frames of the page. Leaflet's own L.control.scale measures
// distances on the Earth (it assumes latitudes and longitudes), which is meaningless in a
// local metric frame; here the map's own distance is used: in L.CRS.Simple one map unit is one
// metre, and on the Earth (a map with an origin) Leaflet's distance is in metres.
(function (root) {
  'use strict';

  /** The largest 1, 2 or 5 × 10^k not above `x` (x > 0). */
  function niceLength(x) {
    const decade = Math.pow(10, Math.floor(Math.log10(x)));
    const steps = [5, 2, 1];
    for (let i = 0; i < steps.length; ++i) if (steps[i] * decade <= x) return steps[i] * decade;
    return decade;
  }

  /** "20 m", "0.5 m", "2 km": no float noise such as 0.30000000000000004. */
  function formatMetres(m) {
    if (m >= 1000) return +(m / 1000).toPrecision(6) + ' km';
    return +m.toPrecision(6) + ' m';
  }

  const ScaleBar = L.Control.extend({
    options: { position: 'bottomleft', maxWidth: 120 },

    onAdd: function (map) {
      this._box = L.DomUtil.create('div', 'rv-scale');
      this._bar = L.DomUtil.create('div', 'rv-scale-bar', this._box);
      this._label = L.DomUtil.create('div', 'rv-scale-label', this._box);
      map.on('zoomend moveend resize', this._update, this);
      this._update();
      return this._box;
    },

    onRemove: function (map) {
      map.off('zoomend moveend resize', this._update, this);
    },

    /** Metres per screen pixel, measured on the map (so it holds at any zoom, even fractional). */
    metresPerPixel: function () {
      const map = this._map;
      const y = map.getSize().y / 2;
      const a = map.containerPointToLatLng([0, y]);
      const b = map.containerPointToLatLng([100, y]);
      return map.distance(a, b) / 100;
    },

    _update: function () {
      const mpp = this.metresPerPixel();
      const metres = niceLength(mpp * this.options.maxWidth);
      this._bar.style.width = Math.round(metres / mpp) + 'px';
      this._label.textContent = formatMetres(metres);
    },
  });

  (root.Revisit = root.Revisit || {}).scaleBar = function (options) { return new ScaleBar(options); };
})(window);
