// The legend: one swatch per style actually drawn (layer and variant), in stacking order,
// taken from the same table as the drawing (style.js).
(function (root) {
  'use strict';

  const LINES = new Set(['edge', 'leg', 'trajectory', 'track', 'relocation', 'replayed']);

  /** "#rrggbb" at the map's fill opacity (Leaflet's default 0.2), never fainter than 0.15 so a
   * nearly clear fill still shows in the swatch. */
  function translucent(hex, opacity) {
    const alpha = Math.max(0.15, opacity === undefined ? 0.2 : opacity);
    const rgb = [1, 3, 5].map(function (i) { return parseInt(hex.substr(i, 2), 16); });
    return 'rgba(' + rgb.join(', ') + ', ' + alpha + ')';
  }

  const Legend = L.Control.extend({
    options: { position: 'bottomright' },

    /** `entries`: [{layer, style}] in the order to list them. */
    initialize: function (entries, options) {
      L.setOptions(this, options);
      this._entries = entries;
    },

    onAdd: function () {
      const box = L.DomUtil.create('div', 'rv-legend leaflet-bar');
      L.DomEvent.disableClickPropagation(box);
      this._entries.forEach(function (e) {
        const row = L.DomUtil.create('div', 'rv-legend-row', box);
        const swatch = L.DomUtil.create('span', 'rv-swatch', row);
        if (LINES.has(e.layer)) {
          // A line layer is shown as a line of its colour and width, not as a filled box.
          swatch.classList.add('rv-swatch-line');
          swatch.style.borderTop = Math.max(1, e.style.weight) + 'px ' + (e.style.dashArray ? 'dashed ' : 'solid ') + e.style.color;
        } else {
          swatch.style.background = e.style.fill === false ? 'transparent'
            : translucent(e.style.fillColor || e.style.color, e.style.fillOpacity);
          swatch.style.border = '1px ' + (e.style.dashArray ? 'dashed ' : 'solid ') + e.style.color;
        }
        L.DomUtil.create('span', 'rv-legend-text', row).textContent = e.style.text;
      });
      return box;
    },
  });

  (root.Revisit = root.Revisit || {}).legend = function (entries, options) { return new Legend(entries, options); };
})(window);
