// The colours of every layer, in one table that both the drawing and the legend read, so
// the legend cannot disagree with the map. Colours follow the SVG figures of the commands
// (plan.svg, regmap.svg, backproject.svg, simulate.svg, paving-*.svg).
(function (root) {
  'use strict';

  // Stacking order, bottom first: big sets under small ones, lines and points on top.
  const ORDER = ['paving', 'launch', 'launch_part', 'launch_landmark', 'timeout_region', 'a2d', 'regmap', 'wback', 'back', 'backf', 'obstacle',
    'departure', 'edge', 'trajectory', 'relocation', 'track', 'recovery_track', 'leg', 'departure_point',
    'landmark', 'campaign', 'start'];

  // Per layer, one style per variant: the feature's `side` (inner/outer) or `label`
  // (target, ok, in, ...); `_` is the layer's default. `text` is the legend's words.
  const STYLES = {
    paving: {
      in: { text: 'paving: inside', color: '#909090', weight: 0.3, fillColor: '#d0d0d0', fillOpacity: 1 },
      boundary: { text: 'paving: undecided', color: '#505050', weight: 0.3, fillColor: '#6e6e6e', fillOpacity: 1 },
      out: { text: 'paving: outside', color: '#c8c8c8', weight: 0.3, fillColor: '#ffffff', fillOpacity: 1 },
      _: { text: 'paving', color: '#909090', weight: 0.3, fillColor: '#d0d0d0', fillOpacity: 1 },
    },
    a2d: {
      outer: { text: 'A2D outer (range only)', color: '#9a9a9a', weight: 0.8, fillColor: '#9a9a9a', fillOpacity: 0.04 },
      inner: { text: 'A2D inner', color: '#6a6a6a', weight: 0.8, dashArray: '3 3', fill: false },
    },
    regmap: {
      outer: { text: 'registration map outer (some heading)', color: '#444444', weight: 0.6, fillColor: '#6e6e6e', fillOpacity: 0.8 },
      inner: { text: 'registration map inner (every heading)', color: '#555555', weight: 0.6, fillColor: '#d0d0d0', fillOpacity: 1 },
    },
    wback: { _: { text: 'WBACK (some course may detect)', color: '#e08a80', weight: 0.5, fillColor: '#f4b6b0', fillOpacity: 0.6 } },
    back: { _: { text: 'BACK (every course reaches)', color: '#999999', weight: 0.6, fillColor: '#e6e6e6', fillOpacity: 0.9 } },
    backf: { _: { text: 'BACKF (goal detected first)', color: '#555555', weight: 0.8, fillColor: '#a9a9a9', fillOpacity: 0.9 } },
    departure: { _: { text: 'departure set', color: '#1a661a', weight: 1, fillColor: '#2ca02c', fillOpacity: 0.5 } },
    launch: { _: { text: 'launch region (a certified plan from every point)', color: '#b35900', weight: 0.4, fillColor: '#ff7f0e', fillOpacity: 0.25 } },
    // Over the union: each first landmark's share (its headings and cost on hover), and with
    // `launch --parts` every (landmark, heading) part.
    launch_landmark: { _: { text: 'launch region by first landmark', color: '#8a4500', weight: 0.8, dashArray: '3 2', fillColor: '#ff7f0e', fillOpacity: 0.02 } },
    launch_part: { _: { text: 'launch part (one first landmark and heading)', color: '#c76d1a', weight: 0.3, fill: false, opacity: 0.5 } },
    edge: { _: { text: 'valid edge (certified link)', color: '#1f77b4', weight: 1, opacity: 0.6 } },
    trajectory: {
      ok: { text: 'simulated trajectory', color: '#e6b800', weight: 1, opacity: 0.8 },
      failure: { text: 'failed trajectory', color: '#d62728', weight: 2, opacity: 1 },
    },
    // A dive's flown legs (simulate --dive), coloured by their outcome, and its relocations.
    track: {
      ok: { text: 'flown leg (dive)', color: '#e6b800', weight: 1, opacity: 0.7 },
      failure: { text: 'failed leg (dive)', color: '#d62728', weight: 2, opacity: 1, dashArray: '4 3' },
    },
    relocation: { _: { text: 'relocation (dive)', color: '#8a6d00', weight: 1, opacity: 0.7, dashArray: '2 2' } },
    // After a timeout (simulate --dive --miss-rate with plan --recovery): the recovery's legs.
    recovery_track: { _: { text: 'recovery leg (dive, after a timeout)', color: '#1f5fbf', weight: 1.5, opacity: 0.8, dashArray: '5 3' } },
    // Where a missed goal leaves the vehicle at the leg's timeout (an outer set).
    timeout_region: { _: { text: 'timeout region (where a miss leaves the vehicle)', color: '#7a4fa3', weight: 0.8, dashArray: '4 3', fillColor: '#b79ad6', fillOpacity: 0.12 } },
    leg: { _: { text: 'plan leg', color: '#d62728', weight: 3, opacity: 0.9 } },
    // plan.svg's magenta: where the relocation brings the vehicle, and its clearance disk.
    departure_point: { _: { text: 'departure point', color: '#b0008c', weight: 1.5, fillColor: '#ffffff', fillOpacity: 1 } },
    obstacle: { _: { text: 'obstacle (never crossed)', color: '#5a3d1e', weight: 1, fillColor: '#8c6d46', fillOpacity: 0.6 } },
    start: { _: { text: 'start', color: '#000000', weight: 1.5, fillColor: '#ffffff', fillOpacity: 0.9 } },
    landmark: {
      target: { text: 'target', color: '#8c1a1b', weight: 1, fillColor: '#d62728', fillOpacity: 0.9 },
      goal: { text: 'goal landmark', color: '#8c1a1b', weight: 1, fillColor: '#d62728', fillOpacity: 0.9 },
      departure: { text: 'departure landmark', color: '#1f5fbf', weight: 1, fillColor: '#1f5fbf', fillOpacity: 0.9 },
      forbidden: { text: 'forbidden landmark', color: '#b3541e', weight: 1, fillColor: '#e8743b', fillOpacity: 0.9 },
      _: { text: 'landmark', color: '#1a661a', weight: 1, fillColor: '#2ca02c', fillOpacity: 0.9 },
    },
  };

  // A campaign's targets (revisit campaign, campaign.html), coloured by the largest swept
  // compass error alpha with a certified plan: `label` is its place in the sweep, in fifths.
  STYLES.campaign = {
    none: { text: 'campaign target: no plan at any swept alpha', color: '#5a0000', weight: 1, fillColor: '#d62728', fillOpacity: 0.9 },
    alpha1: { text: 'campaign target: plan up to the smallest swept alpha', color: '#7a4a00', weight: 1, fillColor: '#ff7f0e', fillOpacity: 0.9 },
    alpha2: { text: 'campaign target: plan up to a low swept alpha', color: '#7a6a00', weight: 1, fillColor: '#ffd21f', fillOpacity: 0.9 },
    alpha3: { text: 'campaign target: plan up to a middle swept alpha', color: '#4a6a00', weight: 1, fillColor: '#bcd630', fillOpacity: 0.9 },
    alpha4: { text: 'campaign target: plan up to a high swept alpha', color: '#1a5a1a', weight: 1, fillColor: '#5bbf3a', fillOpacity: 0.9 },
    alpha5: { text: 'campaign target: plan up to the largest swept alpha', color: '#0a3a0a', weight: 1, fillColor: '#1a8a1a', fillOpacity: 0.9 },
    error: { text: 'campaign target: bad input (see its message)', color: '#000000', weight: 1, fillColor: '#7f7f7f', fillOpacity: 0.9 },
    _: { text: 'campaign target', color: '#000000', weight: 1, fillColor: '#7f7f7f', fillOpacity: 0.9 },
  };

  // What plan-view.js and replay.js draw beside the features (their legend entries too).
  const EXTRA = {
    clearance: { text: 'clearance disk (relocation lands within)', color: '#b0008c', weight: 1, fillColor: '#e052c4', fillOpacity: 0.15 },
    vehicle: { text: 'vehicle (replay)', color: '#000000', weight: 1.5, fillColor: '#00bcd4', fillOpacity: 1 },
    sonar: { text: 'sonar sector (replay)', color: '#0088a3', weight: 1, fillColor: '#00bcd4', fillOpacity: 0.2 },
    detection: { text: 'detection (replay)', color: '#0088a3', weight: 1.5, fillColor: '#ffffff', fillOpacity: 1 },
    replayed: { text: 'replayed dive', color: '#0088a3', weight: 3, opacity: 0.9 },
  };

  // A layer we do not know yet is still drawn, in a neutral colour, rather than hidden.
  const UNKNOWN = { color: '#7f3fbf', weight: 1, fillColor: '#7f3fbf', fillOpacity: 0.2 };

  /** The variant key of a feature in its layer: its side or label if styled, else `_`. */
  function variantOf(feature) {
    const styles = STYLES[feature.properties.layer] || {};
    const p = feature.properties;
    if (p.side !== undefined && styles[p.side]) return String(p.side);
    if (p.label !== undefined && styles[p.label]) return String(p.label);
    return '_';
  }

  /** The Leaflet path options (and legend text) of a feature. */
  function styleOf(feature) {
    const layer = feature.properties.layer;
    const styles = STYLES[layer];
    if (!styles) return Object.assign({ text: layer }, UNKNOWN);
    return styles[variantOf(feature)] || styles._ || Object.assign({ text: layer }, UNKNOWN);
  }

  /** Position of a layer in the stacking order (unknown layers go just under the lines). */
  function rank(layer) {
    const i = ORDER.indexOf(layer);
    return i >= 0 ? i : ORDER.indexOf('edge') - 0.5;
  }

  (root.Revisit = root.Revisit || {}).style = { ORDER: ORDER, EXTRA: EXTRA, styleOf: styleOf, variantOf: variantOf, rank: rank };
})(window);
