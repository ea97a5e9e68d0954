#!/usr/bin/env node
// The browser viewer in headless Chromium, on real runs: plan.html of
// `revisit plan maps/default.json --full-graph --html`, and a page made by viz/make-page.js
// from regmap (two headings), simulate and pave outputs. Checks that the pages load without
// console errors or outside requests, that every layer is drawn (one SVG path per feature),
// that the layer control's toggles remove and restore a layer's paths, that the heading
// slider swaps the registration slices, that the scale bar's label matches the map, and
// writes screenshots into the work folder.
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

/** Opens a page and records everything that would show a broken page. Requests other than
 * the page itself, data: URIs and files under `allowedDir` count as problems. */
async function open(browser, file, allowedDir) {
  const page = await browser.newPage({ viewport: { width: 1280, height: 860 } });
  const problems = [];
  page.on('console', function (m) { if (m.type() === 'error' || m.type() === 'warning') problems.push('console ' + m.type() + ': ' + m.text()); });
  page.on('pageerror', function (e) { problems.push('page error: ' + e.message); });
  page.on('requestfailed', function (r) { problems.push('request failed: ' + r.url()); });
  // Self-contained: the page itself and data: URIs, nothing else (no tiles, no CDN, no sibling files).
  const url = 'file://' + file;
  page.on('request', function (r) {
    const inside = allowedDir !== undefined && r.url().startsWith('file://' + allowedDir + '/');
    if (r.url() !== url && !r.url().startsWith('data:') && !inside) problems.push('outside request: ' + r.url());
  });
  await page.goto(url);
  if (allowedDir === undefined) await drawn(page);
  return { page: page, problems: problems };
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

async function testPlanPage(browser) {
  const planDir = path.join(work, 'plan');
  const r = runOk(revisit, ['plan', 'maps/default.json', '--full-graph', '--html', '--out', planDir]);
  check(/plan\.html/.test(r.stdout), 'revisit plan --html names plan.html in its report');
  const html = path.join(planDir, 'plan.html');
  const layersFile = path.join(planDir, 'layers.local.geojson');
  check(fs.existsSync(html), 'plan.html written');
  check(!fs.readdirSync(planDir).some(function (f) { return f.startsWith('.'); }), 'no temporary left in the output folder');

  const expected = featureCounts([layersFile]);
  const layers = ['landmark', 'a2d', 'departure', 'leg', 'edge', 'start'];
  layers.forEach(function (l) { check(expected[l] > 0, 'the run has ' + l + ' features'); });

  const { page, problems } = await open(browser, html);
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
  return path.join(planDir, 'plan.json');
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
