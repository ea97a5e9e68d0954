// The heading slider: registration slices are computed per heading cell, so a run exported at
// several headings would draw them all on top of each other; the slider shows one heading at a
// time. Only shown when the slices come at two headings or more.
(function (root) {
  'use strict';

  const HeadingSlider = L.Control.extend({
    options: { position: 'topleft' },

    /** `headings`: the distinct headings (degrees, sorted); `onChange(heading)` on each move. */
    initialize: function (headings, onChange, options) {
      L.setOptions(this, options);
      this._headings = headings;
      this._onChange = onChange;
    },

    onAdd: function () {
      const box = L.DomUtil.create('div', 'rv-heading leaflet-bar');
      // Dragging the slider must not pan the map.
      L.DomEvent.disableClickPropagation(box);
      L.DomEvent.disableScrollPropagation(box);
      const title = L.DomUtil.create('div', 'rv-heading-title', box);
      title.textContent = 'registration slices: heading';
      this._input = L.DomUtil.create('input', 'rv-heading-input', box);
      this._input.type = 'range';
      this._input.min = '0';
      this._input.max = String(this._headings.length - 1);
      this._input.step = '1';
      this._input.value = '0';
      this._label = L.DomUtil.create('div', 'rv-heading-label', box);
      L.DomEvent.on(this._input, 'input', this._changed, this);
      this._changed();
      return box;
    },

    /** The heading shown now, degrees. */
    heading: function () {
      return this._headings[Number(this._input.value)];
    },

    _changed: function () {
      this._label.textContent = this.heading() + '\u00b0 (' + (Number(this._input.value) + 1) + ' of ' +
        this._headings.length + ')';
      this._onChange(this.heading());
    },
  });

  (root.Revisit = root.Revisit || {}).headingSlider = function (headings, onChange, options) {
    return new HeadingSlider(headings, onChange, options);
  };
})(window);
