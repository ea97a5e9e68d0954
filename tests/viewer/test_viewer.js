#!/usr/bin/env node
// The browser viewer in headless Chromium, on real runs, offline (every network request is
// refused): plan.html of `revisit plan maps/default.json --full-graph --html` (local metres,
// with 20 dives), of maps/keywest.json (a WGS-84 origin: OpenStreetMap tiles, blocked here)
// and of a map whose start reaches no landmark, and a page made by viz/make-page.js from
// regmap (two headings), simulate and pave outputs. Checks that the pages load without console
// errors or outside requests (but the blocked tiles, which must be asked for, with "basemap
// unavailable" shown), that every layer is drawn (one SVG path per feature), that the layer
// control's toggles remove and restore a layer's paths, that the heading slider swaps the
// registration slices, that the scale bar's label matches the map; that the first view
// contains every leg and is at most 3 times their bounding box, that the page places every
// position where revisit's WGS-84 twin does, that legs have arrows, labels and a popup on
// click, that the replay slider moves the vehicle to the dive's track at three times, that a
// no-plan page opens on revisit's nearest launch point; and writes screenshots into the work
// folder.
//
//   node tests/viewer/test_viewer.js --revisit BIN --source DIR --work DIR
//
// Exit 0 pass, 1 fail, 77 skipped (no Chromium or no viz/node_modules: CTest SKIP_RETURN_CODE).
'use strict';

const assert = require('assert');
const { spawnSync } = require('child_process');
const fs = require('fs');
const path = require('path');

const SKIP = 77;
const started = Date.now();

function option(name) {
  const i = process.argv.indexOf(name);
  if (i < 0 || i + 1 >= process.argv.length) {
    console.error('usage: test_viewer.js --revisit BIN --source DIR --work DIR (missing ' + name + ')');
    process.exit(2);
  }
  return path.resolve(process.argv[i + 1]);
}

const revisit = option('--revisit');
const source = option('--source');
const work = option('--work');
const chromiumPath = process.env.REVISIT_CHROMIUM || '/usr/bin/chromium';

function skip(why) {
  console.log('test_viewer: skipped: ' + why);
  process.exit(SKIP);
}

if (!fs.existsSync(chromiumPath)) skip(chromiumPath + ' not found; `bash scripts/install-deps` installs Debian\'s chromium');
let chromium;
try {
  ({ chromium } = require(require.resolve('playwright-core', { paths: [path.join(source, 'viz')] })));
} catch (e) {
  skip('playwright-core not installed in viz/node_modules; run `npm ci` in viz/ (or `bash scripts/install-deps`)');
}

let checks = 0;
function check(condition, what) {
  assert.ok(condition, what);
  ++checks;
}
function checkEqual(actual, expected, what) {
  assert.deepStrictEqual(actual, expected, what);
  ++checks;
}

/** Runs revisit (or node) from the source folder; returns {status, stdout, stderr}. */
function run(program, args) {
  const r = spawnSync(program, args, { cwd: source, encoding: 'utf8', timeout: 120000 });
  if (r.error) throw r.error;
  return r;
}
function runOk(program, args) {
  const r = run(program, args);
  assert.strictEqual(r.status, 0, program + ' ' + args.join(' ') + ' exited ' + r.status + ':\n' + r.stderr);
  return r;
}

/** Number of features per `layer` in GeoJSON files; a feature that an earlier file already
 * holds is not counted again (the viewer draws the landmarks of several runs once). */
function featureCounts(files) {
  const earlier = new Set();
  const counts = {};
  files.forEach(function (file) {
    const here = JSON.parse(fs.readFileSync(file, 'utf8')).features.map(function (f) {
      return { f: f, key: JSON.stringify([f.geometry, f.properties]) };
    });
    here.forEach(function (x) {
      if (!earlier.has(x.key)) counts[x.f.properties.layer] = (counts[x.f.properties.layer] || 0) + 1;
    });
    here.forEach(function (x) { earlier.add(x.key); });
  });
  return counts;
}

// OpenStreetMap's tiles: the only requests a page may make, and only with a WGS-84 origin.
const TILE_URL = /^https:\/\/tile\.openstreetmap\.org\/\d+\/\d+\/\d+\.png$/;

/** Opens a page offline and records everything that would show a broken page. Requests other
 * than the page itself, data: URIs and files under `allowedDir` count as problems, except
 * tile requests when `tiles` is set: those are aborted (no network in the tests) and listed
 * apart, with the console errors the browser logs for them. */
async function open(browser, file, allowedDir, tiles) {
  const page = await browser.newPage({ viewport: { width: 1280, height: 860 } });
  const problems = [];
  const blockedTiles = [];
  const isTile = function (url) { return tiles === true && TILE_URL.test(url); };
  page.on('console', function (m) {
    if (m.type() !== 'error' && m.type() !== 'warning') return;
    // The browser's own line for a failed tile: "Failed to load resource", at the tile's URL.
    if (m.type() === 'error' && isTile(m.location().url) && /^Failed to load resource/.test(m.text())) return;
    problems.push('console ' + m.type() + ': ' + m.text());
  });
  page.on('pageerror', function (e) { problems.push('page error: ' + e.message); });
  page.on('requestfailed', function (r) {
    if (isTile(r.url())) blockedTiles.push(r.url());
    else problems.push('request failed: ' + r.url());
  });
  // No network: whatever would leave the machine is refused here, before DNS.
  await page.route(/^(https?|wss?|ftp):/, function (route) { return route.abort('internetdisconnected'); });
  // Self-contained: the page itself and data: URIs, nothing else (no CDN, no sibling files).
  const url = 'file://' + file;
  page.on('request', function (r) {
    const inside = allowedDir !== undefined && r.url().startsWith('file://' + allowedDir + '/');
    if (r.url() !== url.split('#')[0] && !r.url().startsWith('data:') && !inside && !isTile(r.url())) problems.push('outside request: ' + r.url());
  });
  await page.goto(url);
  if (allowedDir === undefined) await drawn(page);
  return { page: page, problems: problems, blockedTiles: blockedTiles };
}

/** The layer files inlined in a page: [{name, collection}]. */
function pageFiles(html) {
  const m = /<script type="application\/json" id="revisit-data">([\s\S]*?)<\/script>/.exec(fs.readFileSync(html, 'utf8'));
  return JSON.parse(m[1]).files;
}

/** Features per `layer` of inlined files, counted as featureCounts does. */
function inlinedCounts(files) {
  const earlier = new Set();
  const counts = {};
  files.forEach(function (file) {
    const keys = file.collection.features.map(function (f) { return { f: f, key: JSON.stringify([f.geometry, f.properties]) }; });
    keys.forEach(function (x) { if (!earlier.has(x.key)) counts[x.f.properties.layer] = (counts[x.f.properties.layer] || 0) + 1; });
    keys.forEach(function (x) { earlier.add(x.key); });
  });
  return counts;
}

function featuresOf(files, layer) {
  const out = [];
  files.forEach(function (file) {
    file.collection.features.forEach(function (f) { if (f.properties.layer === layer) out.push(f); });
  });
  return out;
}

/** Waits until the viewer has drawn (a page with layers inlined, or after files are opened). */
async function drawn(page) {
  await page.waitForFunction(function () { return window.revisitViewer !== undefined; }, null, { timeout: 15000 });
}

async function pathCount(page, layer, extraClass) {
  return page.locator('path.rv-layer-' + layer + (extraClass ? '.' + extraClass : '')).count();
}

async function drawnCounts(page, layers) {
  const counts = {};
  for (const layer of layers) counts[layer] = await pathCount(page, layer);
  return counts;
}

async function toggle(page, layer) {
  await page.locator('.leaflet-control-layers label:has(span[data-layer="' + layer + '"]) input').click();
}

/** The scale bar agrees with the map: its length in metres over its width in pixels equals
 * `metresPerPixel`, measured on what is drawn. Returns the label. */
async function checkScaleBar(page, metresPerPixel, what) {
  const label = await page.locator('.rv-scale-label').textContent();
  const m = /^(\d+(?:\.\d+)?) (m|km)$/.exec(label);
  check(m !== null, what + ': scale bar label "' + label + '" reads as metres');
  const metres = Number(m[1]) * (m[2] === 'km' ? 1000 : 1);
  const barPx = (await page.locator('.rv-scale-bar').boundingBox()).width;
  check(barPx > 20 && barPx <= 121, what + ': scale bar width ' + barPx + ' px');
  const expected = await metresPerPixel();
  const shown = metres / barPx;
  check(Math.abs(shown - expected) / expected < 0.03,
    what + ': scale bar ' + label + ' over ' + barPx + ' px is ' + shown.toFixed(4) + ' m/px, the map ' + expected.toFixed(4));
  return label;
}

/** Metres per pixel between the markers of the two landmarks farthest apart on the screen
 * (`points`: [{id, xy}] from the layer file), and a check that North is up. */
function betweenLandmarks(page, points, what) {
  return async function () {
    // Where each landmark's marker is drawn; one out of view has an empty path and no size.
    const boxes = await page.evaluate(function () {
      const out = {};
      window.revisitViewer.map.eachLayer(function (x) {
        const p = x.feature && x.feature.properties;
        if (p && p.layer === 'landmark' && x.feature.geometry.type === 'Point') {
          out[p.landmark_id] = x.getElement().getBoundingClientRect().toJSON();
        }
      });
      return out;
    });
    const seen = points.filter(function (l) { return boxes[l.id] && boxes[l.id].width > 0; })
      .map(function (l) { const b = boxes[l.id]; return { id: l.id, xy: l.xy, px: [b.x + b.width / 2, b.y + b.height / 2] }; });
    check(seen.length >= 2, what + ': two landmarks or more in view (' + seen.length + ')');
    let best = null;
    seen.forEach(function (a) {
      seen.forEach(function (b) {
        const d = Math.hypot(b.px[0] - a.px[0], b.px[1] - a.px[1]);
        if (!best || d > best.d) best = { d: d, a: a, b: b };
      });
    });
    check(best.d > 100, what + ': landmarks ' + best.a.id + ' and ' + best.b.id + ' are ' + best.d.toFixed(0) + ' px apart');
    const up = (best.b.xy[1] - best.a.xy[1]) * (best.a.px[1] - best.b.px[1]);
    check(up > 0, what + ': y (North) points up the screen (' + best.a.id + ', ' + best.b.id + ')');
    return Math.hypot(best.b.xy[0] - best.a.xy[0], best.b.xy[1] - best.a.xy[1]) / best.d;
  };
}

/** Metres per pixel across the drawn width of the first path matching `selector`, whose
 * feature spans `widthM` metres from West to East. */
function acrossPath(page, selector, widthM) {
  return async function () {
    return widthM / (await page.locator(selector).first().boundingBox()).width;
  };
}

/** The West-East extent (metres) of the first feature of `layer` with `side` in a file. */
function featureWidth(file, layer, side) {
  const f = JSON.parse(fs.readFileSync(file, 'utf8')).features
    .find(function (x) { return x.properties.layer === layer && x.properties.side === side; });
  const xs = [];
  (function walk(c) {
    if (typeof c[0] === 'number') xs.push(c[0]);
    else c.forEach(walk);
  })(f.geometry.coordinates);
  return Math.max.apply(null, xs) - Math.min.apply(null, xs);
}

/** The point landmarks of a layer file: [{id, xy}]. */
function landmarkPoints(file) {
  return JSON.parse(fs.readFileSync(file, 'utf8')).features
    .filter(function (f) { return f.properties.layer === 'landmark' && f.geometry.type === 'Point'; })
    .map(function (f) { return { id: f.properties.landmark_id, xy: f.geometry.coordinates }; });
}

/** Every [x, y] of a GeoJSON geometry. */
function positionsOf(geometry) {
  const out = [];
  (function walk(c) {
    if (typeof c[0] === 'number') out.push(c);
    else c.forEach(walk);
  })(geometry.coordinates);
  return out;
}

function boxOf(points) {
  const xs = points.map(function (p) { return p[0]; });
  const ys = points.map(function (p) { return p[1]; });
  return { x0: Math.min.apply(null, xs), y0: Math.min.apply(null, ys), x1: Math.max.apply(null, xs), y1: Math.max.apply(null, ys) };
}

/** The view's box in local metres: the largest box inside its four corners (on the Earth the
 * view is a latitude-longitude rectangle, a little turned in the local frame). */
async function viewBox(page) {
  const corners = await page.evaluate(function () {
    const v = window.revisitViewer;
    const b = v.map.getBounds();
    return [b.getSouthWest(), b.getNorthWest(), b.getNorthEast(), b.getSouthEast()].map(function (c) { return v.frame.toLocal(c); });
  });
  return {
    x0: Math.max(corners[0][0], corners[1][0]), x1: Math.min(corners[2][0], corners[3][0]),
    y0: Math.max(corners[0][1], corners[3][1]), y1: Math.min(corners[1][1], corners[2][1]),
  };
}

/** The view shows every leg, and is zoomed out at most 3 times from the legs' own fit: along
 * one axis or the other, the view spans at most 3 times the legs' bounding box. */
async function checkFramesLegs(page, files, what) {
  const legs = boxOf([].concat.apply([], featuresOf(files, 'leg').map(function (f) { return positionsOf(f.geometry); })));
  const view = await viewBox(page);
  check(view.x0 <= legs.x0 && view.y0 <= legs.y0 && view.x1 >= legs.x1 && view.y1 >= legs.y1,
    what + ': the view ' + JSON.stringify(view) + ' contains every leg ' + JSON.stringify(legs));
  const ratio = Math.min((view.x1 - view.x0) / Math.max(legs.x1 - legs.x0, 1e-9), (view.y1 - view.y0) / Math.max(legs.y1 - legs.y0, 1e-9));
  check(ratio <= 3, what + ': the view is ' + ratio.toFixed(2) + ' times the legs\' bounding box (at most 3)');
}

async function checkInitialView(page, files, what) {
  checkEqual(await page.evaluate(function () { return window.revisitViewer.initialView; }), 'plan', what + ': opens on the plan');
  await checkFramesLegs(page, files, what + ' initially');
}

/** "whole map" fits every landmark; "plan" frames the legs again. */
async function checkFitButtons(page, files, what) {
  await page.locator('.rv-fit-whole').click();
  const whole = await viewBox(page);
  const marks = boxOf([].concat.apply([], featuresOf(files, 'landmark').map(function (f) { return positionsOf(f.geometry); })));
  check(whole.x0 <= marks.x0 && whole.y0 <= marks.y0 && whole.x1 >= marks.x1 && whole.y1 >= marks.y1,
    what + ': "whole map" shows every landmark');
  await page.locator('.rv-fit-first').click();
  await checkFramesLegs(page, files, what + ' after "plan"');
}

/** The screen point (page pixels) of local [x, y]. */
async function screenPoint(page, xy) {
  return page.evaluate(function (xy) {
    const v = window.revisitViewer;
    const p = v.map.latLngToContainerPoint(v.frame.toLatLng(xy));
    const r = v.map.getContainer().getBoundingClientRect();
    return [r.left + p.x, r.top + p.y];
  }, xy);
}

/** Each leg has an arrow along it and its label; a click on a leg after the first opens the
 * popup with its departure area, clearance and departure point. */
async function checkLegs(page, files, what) {
  const legs = featuresOf(files, 'leg');
  const drawnLegs = await page.evaluate(function () {
    return window.revisitViewer.legs.map(function (l) { return { from: l.from, to: l.to, angle: l.angle, label: l.label }; });
  });
  checkEqual(drawnLegs.length, legs.length, what + ': every leg decorated');
  checkEqual(await page.locator('.rv-leg-arrow').count(), legs.length, what + ': one arrow per leg');
  checkEqual(await page.locator('.rv-leg-label').count(), legs.length, what + ': one label per leg');
  const labels = await page.locator('.rv-leg-label').allTextContents();
  legs.forEach(function (f, i) {
    const p = f.properties;
    const c = f.geometry.coordinates;
    // Compass bearing of the drawn line (North up on the screen, in both frames).
    const bearing = (Math.atan2(c[1][0] - c[0][0], c[1][1] - c[0][1]) * 180 / Math.PI + 360) % 360;
    const angle = (drawnLegs[i].angle + 360) % 360;
    check(Math.abs(((angle - bearing + 540) % 360) - 180) < 0.5, what + ': leg ' + i + '\'s arrow points along it (' +
      angle.toFixed(2) + ' vs ' + bearing.toFixed(2) + ')');
    const expected = +p.heading_deg.toFixed(2) + '\u00b0 \u00b7 ' + p.duration_min_s.toFixed(1) + '\u2013' + p.duration_max_s.toFixed(1) + ' s';
    check(labels.includes(expected), what + ': leg ' + i + ' labelled "' + expected + '" (labels: ' + labels.join(' | ') + ')');
  });
  const k = legs.findIndex(function (f) { return f.properties.departure_area_m2 !== undefined; });
  check(k >= 0, what + ': a leg after the first');
  const leg = legs[k];
  const dp = featuresOf(files, 'departure_point').find(function (f) {
    return f.properties.from === leg.properties.from && f.properties.to === leg.properties.to;
  });
  check(dp !== undefined, what + ': the leg\'s departure point is in the layers');
  check(await page.locator('.leaflet-popup').count() === 0, what + ': no popup before the click');
  // A point a third of the way along the leg (its middle holds the arrow and the label).
  const c = leg.geometry.coordinates;
  const at = await screenPoint(page, [c[0][0] + (c[1][0] - c[0][0]) / 3, c[0][1] + (c[1][1] - c[0][1]) / 3]);
  await page.mouse.click(at[0], at[1]);
  await page.locator('.leaflet-popup').waitFor({ timeout: 5000 });
  const rows = await page.locator('.leaflet-popup-content tr').evaluateAll(function (trs) {
    const out = {};
    trs.forEach(function (tr) { out[tr.querySelector('th').textContent] = tr.querySelector('td').textContent; });
    return out;
  });
  const p = leg.properties;
  const d = dp.geometry.coordinates;
  const want = {
    leg: p.from + ' \u2192 ' + p.to,
    'departure area': p.departure_area_m2.toFixed(3) + ' m\u00b2',
    clearance: p.clearance_m.toFixed(3) + ' m',
  };
  Object.keys(want).forEach(function (name) {
    checkEqual(rows[name], want[name], what + ': the popup of leg ' + k + ' gives its ' + name);
  });
  check(typeof rows['departure point'] === 'string' && rows['departure point'].startsWith('(' + d[0].toFixed(2) + ', ' + d[1].toFixed(2) + ') m'),
    what + ': the popup gives the departure point ' + JSON.stringify(d) + ' (' + rows['departure point'] + ')');
  checkEqual(await page.locator('path.rv-clearance').count(), featuresOf(files, 'departure_point').length,
    what + ': a clearance disk per departure point');
  await page.locator('.leaflet-popup-close-button').click();
  await page.locator('.leaflet-popup').waitFor({ state: 'detached', timeout: 5000 });  // it fades out first
}

/** Where a dive's vehicle is at time t, from the layers alone: its legs in order at its speed,
 * each followed by the relocation that starts where that leg ended. */
function expectedDive(files, dive) {
  const tracks = featuresOf(files, 'track').filter(function (f) { return f.properties.dive === dive; })
    .sort(function (a, b) { return a.properties.leg - b.properties.leg; });
  const relocations = featuresOf(files, 'relocation').filter(function (f) { return f.properties.dive === dive; });
  const speed = tracks[0].properties.speed_mps;
  const pieces = [];
  let t = 0;
  const add = function (kind, leg, c) {
    const a = c[0], b = c[c.length - 1];
    check(c.length === 2, 'a dive\'s lines are straight (two positions)');
    const d = Math.hypot(b[0] - a[0], b[1] - a[1]);
    pieces.push({ kind: kind, leg: leg, a: a, b: b, t0: t, t1: t + d / speed });
    t += d / speed;
  };
  tracks.forEach(function (f, k) {
    const c = f.geometry.coordinates;
    add('leg', f.properties.leg, c);
    const end = c[c.length - 1];
    const r = relocations.find(function (x) { return x.geometry.coordinates[0][0] === end[0] && x.geometry.coordinates[0][1] === end[1]; });
    if (r && k + 1 < tracks.length) add('relocation', f.properties.leg, r.geometry.coordinates);
  });
  return {
    pieces: pieces, duration: t,
    at: function (time) {
      const s = pieces.find(function (x) { return time <= x.t1; }) || pieces[pieces.length - 1];
      const u = s.t1 > s.t0 ? Math.min(1, (time - s.t0) / (s.t1 - s.t0)) : 0;
      return { kind: s.kind, leg: s.leg, xy: [s.a[0] + u * (s.b[0] - s.a[0]), s.a[1] + u * (s.b[1] - s.a[1])] };
    },
  };
}

/** The slider moves the vehicle to the dive's positions: at three times (on the first leg, on a
 * relocation and on a later leg), the page's state and the drawn vehicle are where the tracks
 * put them. Returns the dive replayed. */
async function checkReplay(page, files, what) {
  const dives = Array.from(new Set(featuresOf(files, 'track').map(function (f) { return f.properties.dive; })));
  check(dives.length > 0, what + ': the page holds dives');
  // A dive that flies two legs of a second or more and relocates in between (a leg may
  // also end at once: a goal already in the sonar where it starts).
  const moving = function (e, kind, seconds) {
    return e.pieces.filter(function (x) { return x.kind === kind && x.t1 - x.t0 >= seconds; });
  };
  const dive = dives.find(function (d) {
    const e = expectedDive(files, d);
    const legs = moving(e, 'leg', 1);
    return legs.length >= 2 && moving(e, 'relocation', 0.5).some(function (r) { return r.t0 >= legs[0].t1 && r.t1 <= legs[legs.length - 1].t0; });
  });
  check(dive !== undefined, what + ': a dive with two legs and a relocation between them');
  const e = expectedDive(files, dive);
  await page.locator('.rv-replay-dive').selectOption(String(dive));
  const legs = moving(e, 'leg', 1);
  const relocation = moving(e, 'relocation', 0.5).find(function (r) { return r.t0 >= legs[0].t1; });
  const last = legs[legs.length - 1];
  // On a leg, on a relocation, on a later leg; tenths of a second, the slider's step.
  const times = [legs[0].t0 + 0.4 * (legs[0].t1 - legs[0].t0), (relocation.t0 + relocation.t1) / 2,
    last.t0 + 0.7 * (last.t1 - last.t0)].map(function (t) { return Math.round(t * 10) / 10; });
  const duration = await page.evaluate(function () { return window.revisitViewer.replay.state().duration_s; });
  check(Math.abs(duration - e.duration) < 1e-6, what + ': dive ' + dive + ' lasts ' + e.duration.toFixed(3) + ' s (page ' + duration + ')');
  for (const t of times) {
    await page.locator('.rv-replay-time').fill(String(t));
    const s = await page.evaluate(function () { return window.revisitViewer.replay.state(); });
    const x = e.at(t);
    checkEqual([s.dive, s.time_s, s.phase, s.leg], [dive, t, x.kind, x.leg], what + ': dive ' + dive + ' at ' + t + ' s');
    const miss = Math.hypot(s.position[0] - x.xy[0], s.position[1] - x.xy[1]);
    check(miss < 1e-6, what + ': at ' + t + ' s the vehicle is at ' + JSON.stringify(x.xy) + ' (page ' + JSON.stringify(s.position) + ', ' + miss + ' m off)');
    const box = await page.locator('path.rv-vehicle').boundingBox();
    const want = await screenPoint(page, x.xy);
    const px = Math.hypot(box.x + box.width / 2 - want[0], box.y + box.height / 2 - want[1]);
    check(px < 1.5, what + ': at ' + t + ' s the vehicle is drawn there (' + px.toFixed(2) + ' px off)');
    checkEqual(s.detections.length, e.pieces.filter(function (q) { return q.kind === 'leg' && q.t1 <= t; }).length,
      what + ': the detections so far at ' + t + ' s');
    checkEqual(await page.locator('path.rv-detection').count(), s.detections.length, what + ': the detections drawn at ' + t + ' s');
    checkEqual(s.sector_drawn, x.kind === 'leg', what + ': the sonar sector is drawn on the legs only');
    const piece = e.pieces.find(function (q) { return q.t0 <= t && t <= q.t1; });
    const bearing = (Math.atan2(piece.b[0] - piece.a[0], piece.b[1] - piece.a[1]) * 180 / Math.PI + 360) % 360;
    check(Math.abs(((s.course_deg - bearing + 540) % 360) - 180) < 1e-6, what + ': at ' + t + ' s the course ' +
      s.course_deg + ' is the line\'s ' + bearing);
  }
  return dive;
}

async function testPlanPage(browser) {
  const planDir = path.join(work, 'plan');
  const r = runOk(revisit, ['plan', 'maps/default.json', '--full-graph', '--html', '--out', planDir]);
  check(/plan\.html/.test(r.stdout), 'revisit plan --html names plan.html in its report');
  const html = path.join(planDir, 'plan.html');
  const layersFile = path.join(planDir, 'layers.local.geojson');
  check(fs.existsSync(html), 'plan.html written');
  check(!fs.readdirSync(planDir).some(function (f) { return f.startsWith('.'); }), 'no temporary left in the output folder');

  // The page holds the plan's layers as written, and the dives flown on it.
  const files = pageFiles(html);
  checkEqual(files.map(function (f) { return f.name; }), ['layers.local.geojson', 'dives.local.geojson'], 'plan.html: its layer files');
  checkEqual(files[0].collection, JSON.parse(fs.readFileSync(layersFile, 'utf8')), 'plan.html: the layers as written');
  const expected = inlinedCounts(files);
  const layers = ['landmark', 'a2d', 'departure', 'departure_point', 'leg', 'edge', 'start', 'track', 'relocation'];
  layers.forEach(function (l) { check(expected[l] > 0, 'the run has ' + l + ' features'); });

  const { page, problems } = await open(browser, html);
  checkEqual(await page.evaluate(function () { return window.revisitViewer.frame.geographic; }), false,
    'plan.html: a map without an origin is drawn in local metres');
  checkEqual(await page.locator('.rv-basemap').count(), 0, 'plan.html: no basemap without an origin');
  await checkInitialView(page, files, 'plan.html');
  checkEqual(await drawnCounts(page, Object.keys(expected)), expected, 'plan.html: one SVG path per feature of every layer');
  const controlNames = await page.locator('.leaflet-control-layers .rv-control-name').allTextContents();
  checkEqual(controlNames.slice().sort(), Object.keys(expected).sort(), 'plan.html: one layer-control entry per layer');
  checkEqual(await page.locator('.rv-heading').count(), 0, 'plan.html: no heading slider (no registration slices)');

  // Toggling the edges off removes their paths only; on again restores them.
  await toggle(page, 'edge');
  const off = await drawnCounts(page, Object.keys(expected));
  checkEqual(off, Object.assign({}, expected, { edge: 0 }), 'plan.html: edges toggled off');
  await toggle(page, 'edge');
  checkEqual(await drawnCounts(page, Object.keys(expected)), expected, 'plan.html: edges toggled on again');
  await toggle(page, 'a2d');
  checkEqual(await pathCount(page, 'a2d'), 0, 'plan.html: A2D toggled off');
  await toggle(page, 'a2d');
  checkEqual(await pathCount(page, 'a2d'), expected.a2d, 'plan.html: A2D toggled on again');

  // The legend lists the drawn styles with the colours of the paths.
  const legend = await page.locator('.rv-legend .rv-legend-text').allTextContents();
  ['plan leg', 'departure set', 'valid edge (certified link)', 'landmark', 'target', 'A2D outer (range only)', 'A2D inner', 'start']
    .forEach(function (t) { check(legend.includes(t), 'plan.html: legend lists "' + t + '"'); });
  const legColour = await page.locator('path.rv-layer-leg').first().getAttribute('stroke');
  const swatch = await page.locator('.rv-legend-row:has-text("plan leg") .rv-swatch').evaluate(function (e) { return getComputedStyle(e).borderTopColor; });
  checkEqual(swatch, 'rgb(' + [1, 3, 5].map(function (i) { return parseInt(legColour.substr(i, 2), 16); }).join(', ') + ')',
    'plan.html: the legend\'s leg colour is the legs\' colour');

  const measure = betweenLandmarks(page, landmarkPoints(layersFile), 'plan.html');
  const label = await checkScaleBar(page, measure, 'plan.html');
  await page.screenshot({ path: path.join(work, 'viewer-default.png') });
  await checkLegs(page, files, 'plan.html');
  const dive = await checkReplay(page, files, 'plan.html');
  // The sonar sector is the map's sensor, from the layers' "revisit:sensor": maps/default.json's
  // 2-15 m and 20 degrees, not an estimate.
  const sonar = await page.evaluate(function () { return window.revisitViewer.replay.sonar; });
  check(!sonar.estimated && sonar.range_min_m === 2 && sonar.range_max_m === 15 && sonar.half_aperture_deg === 20,
    'plan.html: the sonar of the map ' + JSON.stringify(sonar));
  await page.screenshot({ path: path.join(work, 'viewer-dive-default.png') });
  check(dive !== undefined, 'plan.html: a dive replayed');
  await checkFitButtons(page, files, 'plan.html');
  // Zooming in changes the scale and it stays right.
  // Listening before the click (the page handles the two in order); the scale bar listens first.
  const zoomEnd = page.evaluate(function () {
    return new Promise(function (resolve) { window.revisitViewer.map.once('zoomend', function () { resolve(); }); });
  });
  await page.locator('.leaflet-control-zoom-in').click();
  await zoomEnd;
  const zoomed = await checkScaleBar(page, measure, 'plan.html zoomed in');
  check(zoomed !== label, 'plan.html: the scale bar follows the zoom (' + label + ' then ' + zoomed + ')');
  checkEqual(problems, [], 'plan.html: no console error, page error or outside request');
  await page.close();

  // With the map's sensor in a layer file ("revisit:sensor"), the sector is the sensor's.
  const sensor = JSON.parse(fs.readFileSync(path.join(source, 'maps', 'default.json'), 'utf8')).sensor;
  const divesFile = path.join(work, 'dives-sensor.local.geojson');
  fs.writeFileSync(divesFile, JSON.stringify(Object.assign({}, files[1].collection, { 'revisit:sensor': sensor })));
  const sensorPage = path.join(work, 'dives-sensor.html');
  runOk(process.execPath, [path.join(source, 'viz', 'make-page.js'), '--out', sensorPage, layersFile, divesFile]);
  const withSensor = await open(browser, sensorPage);
  checkEqual(await withSensor.page.evaluate(function () { return window.revisitViewer.replay.sonar; }),
    Object.assign({ estimated: false }, sensor), 'dives-sensor.html: the sonar sector is the map\'s sensor');
  checkEqual(withSensor.problems, [], 'dives-sensor.html: no console error, page error or outside request');
  await withSensor.page.close();
  return path.join(planDir, 'plan.json');
}

/** A map with a WGS-84 origin (maps/keywest.json), offline: drawn on the Earth through the
 * same conversion as revisit's WGS-84 twin, it says "basemap unavailable", credits
 * OpenStreetMap, and logs no error but the blocked tile requests. */
async function testGeoPage(browser) {
  const dir = path.join(work, 'keywest');
  runOk(revisit, ['plan', 'maps/keywest.json', '--html', '--out', dir]);
  const html = path.join(dir, 'plan.html');
  const files = pageFiles(html);
  const origin = JSON.parse(fs.readFileSync(path.join(source, 'maps', 'keywest.json'), 'utf8')).origin;
  checkEqual(files[0].collection['revisit:origin'], origin, 'keywest plan.html: the layers carry the map\'s origin');
  const { page, problems, blockedTiles } = await open(browser, html, undefined, true);
  checkEqual(await page.evaluate(function () { return window.revisitViewer.frame.geographic; }), true,
    'keywest plan.html: a map with an origin is drawn on the Earth');
  // Every position of the layers goes where revisit's own WGS-84 twin (GeographicLib) puts it.
  const local = JSON.parse(fs.readFileSync(path.join(dir, 'layers.local.geojson'), 'utf8'));
  const twin = JSON.parse(fs.readFileSync(path.join(dir, 'layers.geojson'), 'utf8'));
  const xy = [].concat.apply([], local.features.map(function (f) { return positionsOf(f.geometry); }));
  const lonLat = [].concat.apply([], twin.features.map(function (f) { return positionsOf(f.geometry); }));
  checkEqual(xy.length, lonLat.length, 'keywest: the twin has the same positions');
  const drawnAt = await page.evaluate(function (xy) {
    return xy.map(function (p) { const ll = window.revisitViewer.frame.toLatLng(p); return [ll.lng, ll.lat]; });
  }, xy);
  const worst = Math.max.apply(null, drawnAt.map(function (p, i) { return Math.max(Math.abs(p[0] - lonLat[i][0]), Math.abs(p[1] - lonLat[i][1])); }));
  check(worst < 1e-9, 'keywest: the page places ' + xy.length + ' positions within 1e-9 degrees of layers.geojson (worst ' + worst + ')');
  await checkInitialView(page, files, 'keywest plan.html');
  await page.waitForFunction(function () { return window.revisitViewer.basemap.state().state === 'unavailable'; }, null, { timeout: 10000 });
  check(await page.locator('.rv-basemap').isVisible(), 'keywest plan.html: the basemap\'s state is shown');
  check((await page.locator('.rv-basemap').textContent()).startsWith('basemap unavailable'), 'keywest plan.html: it says "basemap unavailable"');
  check(blockedTiles.length > 0 && blockedTiles.every(function (u) { return TILE_URL.test(u); }),
    'keywest plan.html: it asked OpenStreetMap for tiles (' + blockedTiles.length + ' blocked)');
  check((await page.locator('.leaflet-control-attribution').textContent()).includes('OpenStreetMap contributors'),
    'keywest plan.html: the tiles\' attribution is shown');
  await page.screenshot({ path: path.join(work, 'viewer-keywest-offline.png') });
  await checkLegs(page, files, 'keywest plan.html');
  await checkReplay(page, files, 'keywest plan.html');
  await page.screenshot({ path: path.join(work, 'viewer-dive-keywest.png') });
  await checkFitButtons(page, files, 'keywest plan.html');
  checkEqual(problems, [], 'keywest plan.html: no console error, page error or request but the blocked tiles');
  await page.close();
  // #local: the same page in local metres, without tiles.
  const metres = await open(browser, html + '#local', undefined, true);
  checkEqual(await metres.page.evaluate(function () { return [window.revisitViewer.frame.geographic, window.revisitViewer.basemap]; }),
    [false, null], 'keywest plan.html#local: drawn in local metres, no basemap');
  await checkInitialView(metres.page, files, 'keywest plan.html#local');
  checkEqual([metres.problems, metres.blockedTiles], [[], []], 'keywest plan.html#local: no error and no tile request');
  await metres.page.close();
}

/** A start that reaches no landmark: the page opens on the start and the nearest launch point
 * (the one revisit names in its no-plan reason). */
async function testNoPlanPage(browser) {
  const map = JSON.parse(fs.readFileSync(path.join(source, 'maps', 'default.json'), 'utf8'));
  // One landmark and the target, legs of 20 m at most, the start 30 m away; coarse headings
  // keep the launch region quick (under a second).
  map.name = 'no-plan';
  map.landmarks = map.landmarks.filter(function (l) { return l.id === 'L19'; });
  map.start = { point: [30, 50] };
  map.motion.max_leg_length_m = 20;
  const mapFile = path.join(work, 'no-plan.json');
  fs.writeFileSync(mapFile, JSON.stringify(map));
  const dir = path.join(work, 'no-plan');
  const r = run(revisit, ['plan', mapFile, '--heading-cell-deg', '10', '--html', '--out', dir]);
  const m = /nearest launch point is \((-?[\d.]+), (-?[\d.]+)\)/.exec(r.stdout + r.stderr);
  check(m !== null, 'no-plan: revisit names the nearest launch point (' + (r.stdout + r.stderr).trim().slice(-300) + ')');
  const named = [Number(m[1]), Number(m[2])];
  const html = path.join(dir, 'plan.html');
  const files = pageFiles(html);
  check(featuresOf(files, 'leg').length === 0 && featuresOf(files, 'launch').length > 0, 'no-plan: no leg, a launch region');
  const { page, problems } = await open(browser, html);
  const v = await page.evaluate(function () {
    return { kind: window.revisitViewer.initialView, point: window.revisitViewer.launchPoint };
  });
  checkEqual(v.kind, 'start and nearest launch point', 'no-plan: opens on the start and the nearest launch point');
  check(Math.hypot(v.point[0] - named[0], v.point[1] - named[1]) < 0.06,
    'no-plan: the page\'s nearest launch point ' + JSON.stringify(v.point) + ' is revisit\'s (' + named.join(', ') + ')');
  const both = boxOf([map.start.point, v.point]);
  const view = await viewBox(page);
  check(view.x0 <= both.x0 && view.y0 <= both.y0 && view.x1 >= both.x1 && view.y1 >= both.y1, 'no-plan: the view shows both');
  const span = Math.hypot(both.x1 - both.x0, both.y1 - both.y0);
  check(Math.min(view.x1 - view.x0, view.y1 - view.y0) <= 3 * span, 'no-plan: the view is framed on them');
  await page.screenshot({ path: path.join(work, 'viewer-no-plan.png') });
  checkEqual(problems, [], 'no-plan: no console error, page error or outside request');
  await page.close();
}

/** launch --html: a click inside the region says where the point leads, as `launch --at` does
 * (the same first landmark, found; its chain cost), and outside it that there is none. */
async function testLaunchPage(browser) {
  const map = JSON.parse(fs.readFileSync(path.join(source, 'maps', 'default.json'), 'utf8'));
  // Two first landmarks (L19 and the target) and coarse headings: a quick region.
  map.name = 'launch-two';
  map.landmarks = map.landmarks.filter(function (l) { return l.id === 'L19'; });
  map.motion.max_leg_length_m = 20;
  const mapFile = path.join(work, 'launch-two.json');
  fs.writeFileSync(mapFile, JSON.stringify(map));
  const dir = path.join(work, 'launch');
  runOk(revisit, ['launch', mapFile, '--heading-cell-deg', '10', '--html', '--out', dir, '--quiet']);
  const html = path.join(dir, 'launch.html');
  const files = pageFiles(html);
  check(featuresOf(files, 'launch').length === 1 && featuresOf(files, 'launch_landmark').length > 0,
    'launch.html: one union and the first landmarks\' shares');
  const { page, problems } = await open(browser, html);
  // It opens framed on the region: every vertex of the union in view, at most 3 times its box.
  const union = featuresOf(files, 'launch')[0];
  const region = boxOf(positionsOf(union.geometry));
  checkEqual(await page.evaluate(function () { return window.revisitViewer.initialView; }), 'launch region',
    'launch.html: opens on the region');
  const view = await viewBox(page);
  check(view.x0 <= region.x0 && view.y0 <= region.y0 && view.x1 >= region.x1 && view.y1 >= region.y1,
    'launch.html: the first view holds the region');
  check(Math.min(view.x1 - view.x0, view.y1 - view.y0) <= 3 * Math.max(region.x1 - region.x0, region.y1 - region.y0),
    'launch.html: the first view is framed on the region');
  // Points of a grid over the union's box until three fall inside it.
  const ring = union.geometry.coordinates[0][0];
  const box = boxOf(ring);
  const inside = await page.evaluate(function (box) {
    const out = [];
    for (let i = 1; i < 40 && out.length < 3; ++i)
      for (let j = 1; j < 40 && out.length < 3; ++j) {
        const p = [box.x0 + (box.x1 - box.x0) * i / 40, box.y0 + (box.y1 - box.y0) * j / 40];
        const a = window.revisitViewer.launchQuery(p);
        if (a) out.push({ p: p, a: a });
      }
    return out;
  }, box);
  checkEqual(inside.length, 3, 'launch.html: points inside the region get an answer');
  inside.forEach(function (q, i) {
    const r = run(revisit, ['launch', mapFile, '--heading-cell-deg', '10', '--at', String(q.p[0]), String(q.p[1])]);
    checkEqual(r.status, 0, 'launch.html: point ' + i + ' has a plan (' + r.stdout.trim() + ')');
    const m = /first landmark (\S+) at heading ([\d.]+) deg; chain cost ([\d.]+) m/.exec(r.stdout);
    check(m !== null, 'launch --at names the first landmark: ' + r.stdout);
    checkEqual(q.a.landmark, m[1], 'launch.html: point ' + i + ' leads to launch --at\'s first landmark');
    check(Math.abs(q.a.chain_cost_m - Number(m[3])) < 0.06, 'launch.html: point ' + i + ': the same chain cost');
  });
  // A click opens the answer (the point brought into view first); far outside the region,
  // there is none.
  await page.evaluate(function (p) {
    const v = window.revisitViewer;
    v.map.setView(v.frame.toLatLng(p), v.map.getZoom(), { animate: false });
  }, inside[0].p);
  const at = await screenPoint(page, inside[0].p);
  await page.mouse.click(at[0], at[1]);
  await page.locator('.rv-launch-query').waitFor({ timeout: 5000 });
  check((await page.locator('.rv-launch-query').textContent()).includes('first landmark ' + inside[0].a.landmark),
    'launch.html: the click\'s popup names the first landmark');
  checkEqual(await page.evaluate(function (b) { return window.revisitViewer.launchQuery([b.x1 + 500, b.y1 + 500]); }, box),
    null, 'launch.html: no answer outside the region');
  await page.screenshot({ path: path.join(work, 'viewer-launch.png') });
  checkEqual(problems, [], 'launch.html: no console error, page error or outside request');
  await page.close();
}

async function testOtherRuns(browser, planJson) {
  const files = [];
  for (const heading of [90, 180]) {
    const dir = path.join(work, 'regmap-' + heading);
    runOk(revisit, ['regmap', 'maps/default.json', '--landmark', 'L1', '--heading-deg', String(heading), '--out', dir]);
    files.push(path.join(dir, 'regmap.local.geojson'));
  }
  runOk(revisit, ['simulate', 'maps/default.json', planJson, '--samples', '10', '--out', path.join(work, 'simulate')]);
  files.push(path.join(work, 'simulate', 'trajectories.local.geojson'));
  runOk(revisit, ['pave', 'maps/default.json', '--set', 'regmap', '--landmark', 'L1', '--heading-deg', '180',
    '--eps', '0.5', '--out', path.join(work, 'pave')]);
  files.push(path.join(work, 'pave', 'paving.local.geojson'));

  const makePage = path.join(source, 'viz', 'make-page.js');
  // Bad input: a plan.json is no layer file; exit 2 naming it, and no page written.
  const badOut = path.join(work, 'bad.html');
  const bad = run(process.execPath, [makePage, '--out', badOut, planJson]);
  check(bad.status === 2 && bad.stderr.includes(planJson) && bad.stderr.includes('.local.geojson'),
    'make-page.js refuses plan.json with exit 2 naming the file (got ' + bad.status + ': ' + bad.stderr.trim() + ')');
  check(!fs.existsSync(badOut), 'make-page.js wrote no page for bad input');

  // The WGS-84 twin of a layer file has no local frame: refused, naming the file to use.
  const wgs84 = path.join(work, 'regmap.geojson');
  const collection = JSON.parse(fs.readFileSync(files[0], 'utf8'));
  delete collection['revisit:frame'];
  fs.writeFileSync(wgs84, JSON.stringify(collection));
  const bad84 = run(process.execPath, [makePage, wgs84]);
  check(bad84.status === 2 && bad84.stderr.includes(wgs84) && bad84.stderr.includes('.local.geojson file written beside it'),
    'make-page.js refuses a WGS-84 layer file with exit 2 (got ' + bad84.status + ': ' + bad84.stderr.trim() + ')');

  const html = path.join(work, 'runs.html');
  runOk(process.execPath, [makePage, '--title', 'regmap L1, simulate, pave', '--out', html].concat(files));
  const expected = featureCounts(files);
  ['regmap', 'a2d', 'landmark', 'trajectory', 'departure', 'paving'].forEach(function (l) {
    check(expected[l] > 0, 'the runs have ' + l + ' features');
  });
  const legs = JSON.parse(fs.readFileSync(planJson, 'utf8')).legs.length;
  checkEqual(expected.trajectory, 10 * legs, 'every simulated trajectory counted (10 per leg), coinciding ones too');

  const { page, problems } = await open(browser, html);
  checkEqual(await page.evaluate(function () { return window.revisitViewer.headings; }), [90, 180], 'runs.html: the slice headings');
  check(await page.locator('.rv-heading input[type=range]').isVisible(), 'runs.html: the heading slider is shown');
  // One heading at a time: at first the lowest, both sides of its slice.
  const slicesAt = async function () {
    return [await pathCount(page, 'regmap', 'rv-heading-90'), await pathCount(page, 'regmap', 'rv-heading-180')];
  };
  checkEqual(await slicesAt(), [2, 0], 'runs.html: the slices of heading 90 only');
  const others = Object.assign({}, expected);
  delete others.regmap;
  checkEqual(await drawnCounts(page, Object.keys(others)), others, 'runs.html: every other layer fully drawn');
  const d90 = await page.locator('path.rv-layer-regmap').first().getAttribute('d');
  await page.locator('.rv-heading input').fill('1');
  checkEqual(await slicesAt(), [0, 2], 'runs.html: the slider shows the slices of heading 180 only');
  check(await page.locator('path.rv-layer-regmap').first().getAttribute('d') !== d90, 'runs.html: other slices drawn');
  check((await page.locator('.rv-heading-label').textContent()).startsWith('180'), 'runs.html: the slider says 180');
  await page.screenshot({ path: path.join(work, 'viewer-runs.png') });
  // Off, moved, on again: the layer comes back at the slider's heading.
  await toggle(page, 'regmap');
  checkEqual(await slicesAt(), [0, 0], 'runs.html: slices toggled off');
  await page.locator('.rv-heading input').fill('0');
  checkEqual(await slicesAt(), [0, 0], 'runs.html: still off after moving the slider');
  await toggle(page, 'regmap');
  checkEqual(await slicesAt(), [2, 0], 'runs.html: back on at heading 90');
  await toggle(page, 'trajectory');
  checkEqual(await pathCount(page, 'trajectory'), 0, 'runs.html: trajectories toggled off');
  await toggle(page, 'trajectory');
  checkEqual(await pathCount(page, 'trajectory'), expected.trajectory, 'runs.html: trajectories toggled on again');
  const legend = await page.locator('.rv-legend .rv-legend-text').allTextContents();
  ['paving: inside', 'paving: undecided', 'paving: outside', 'simulated trajectory',
    'registration map inner (every heading)', 'registration map outer (some heading)']
    .forEach(function (t) { check(legend.includes(t), 'runs.html: legend lists "' + t + '"'); });
  await checkScaleBar(page, acrossPath(page, 'path.rv-layer-regmap.rv-variant-outer',
    featureWidth(files[0], 'regmap', 'outer')), 'runs.html');
  checkEqual(problems, [], 'runs.html: no console error, page error or outside request');
  await page.close();
  return files;
}

/** viz/index.html as it is, from file://: Leaflet from viz/node_modules, files from the picker. */
async function testPickerPage(browser, files, planJson) {
  const viz = path.join(source, 'viz');
  const { page, problems } = await open(browser, path.join(viz, 'index.html'), viz);
  check((await page.locator('#rv-message').textContent()).includes('Open the layer files'), 'index.html: asks for files');
  await page.locator('#rv-open').setInputFiles([planJson]);
  await page.waitForFunction(function () { return !document.getElementById('rv-message').hidden &&
    document.getElementById('rv-message').textContent.includes('plan.json'); }, null, { timeout: 5000 });
  check((await page.locator('#rv-message').textContent()).includes('not a GeoJSON FeatureCollection'),
    'index.html: a picked plan.json is refused with a message naming it');
  await page.locator('#rv-open').setInputFiles(files);
  await drawn(page);
  const others = featureCounts(files);
  delete others.regmap;
  checkEqual(await drawnCounts(page, Object.keys(others)), others, 'index.html: the picked files drawn');
  checkEqual(await pathCount(page, 'regmap'), 2, 'index.html: the slices of one heading drawn');
  check(await page.locator('#rv-message').isHidden(), 'index.html: the message is gone');
  checkEqual(problems, [], 'index.html: no console error, page error or request outside viz/');
  await page.close();
}

async function main() {
  fs.rmSync(work, { recursive: true, force: true });
  fs.mkdirSync(work, { recursive: true });
  const browser = await chromium.launch({
    executablePath: chromiumPath,
    args: ['--headless', '--no-sandbox', '--disable-gpu', '--disable-background-networking',
      '--disable-dev-shm-usage', '--no-first-run', '--disable-extensions'],
  });
  try {
    const planJson = await testPlanPage(browser);
    await testGeoPage(browser);
    await testNoPlanPage(browser);
    await testLaunchPage(browser);
    const files = await testOtherRuns(browser, planJson);
    await testPickerPage(browser, files, planJson);
  } finally {
    await browser.close();
  }
  console.log('test_viewer: ' + checks + ' checks passed in ' + ((Date.now() - started) / 1000).toFixed(1) +
    ' s; screenshots in ' + work);
}

main().catch(function (e) {
  console.error('test_viewer: FAILED after ' + checks + ' checks: ' + (e && e.message ? e.message : e));
  process.exit(1);
});
