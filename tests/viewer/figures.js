#!/usr/bin/env node
// The README's viewer figures, taken in headless Chromium like test_viewer.js (offline: every
// network request is refused, so a map with an origin shows "basemap unavailable"):
//   viewer-default.png       revisit plan maps/default.json --html, as it opens (local metres)
//   viewer-dive-keywest.png  revisit plan maps/keywest.json --html, dive 0 on its last leg
//
//   node tests/viewer/figures.js --revisit BIN --source DIR --out DIR
'use strict';

const { spawnSync } = require('child_process');
const fs = require('fs');
const path = require('path');

function option(name) {
  const i = process.argv.indexOf(name);
  if (i < 0 || i + 1 >= process.argv.length) {
    console.error('usage: figures.js --revisit BIN --source DIR --out DIR (missing ' + name + ')');
    process.exit(2);
  }
  return path.resolve(process.argv[i + 1]);
}

const revisit = option('--revisit');
const source = option('--source');
const out = option('--out');
const { chromium } = require(require.resolve('playwright-core', { paths: [path.join(source, 'viz')] }));

function plan(map, dir) {
  const r = spawnSync(revisit, ['plan', map, '--html', '--out', dir], { cwd: source, encoding: 'utf8' });
  if (r.status !== 0) throw new Error('revisit plan ' + map + ' exited ' + r.status + ': ' + r.stderr);
  return path.join(dir, 'plan.html');
}

/** Opens `html`, replays dive 0 to `fraction` of its leg `leg` (if given) and saves `png`. */
async function shoot(browser, html, png, leg, fraction) {
  const page = await browser.newPage({ viewport: { width: 1400, height: 900 } });
  await page.route(/^(https?|wss?|ftp):/, function (route) { return route.abort('internetdisconnected'); });
  await page.goto('file://' + html);
  await page.waitForFunction(function () { return window.revisitViewer !== undefined; });
  if (leg !== undefined) {
    await page.evaluate(function (a) {
      const r = window.revisitViewer.replay;
      const s = r.dives[0].segments.filter(function (x) { return x.kind === 'leg' && x.leg === a.leg; })[0];
      r.setTime(s.t0 + a.fraction * (s.t1 - s.t0));
    }, { leg: leg, fraction: fraction });
  }
  await page.waitForTimeout(300);  // the basemap's state settles
  await page.screenshot({ path: path.join(out, png) });
  await page.close();
}

async function main() {
  fs.mkdirSync(out, { recursive: true });
  const work = fs.mkdtempSync(path.join(require('os').tmpdir(), 'revisit-figures-'));
  const browser = await chromium.launch({ executablePath: process.env.REVISIT_CHROMIUM || '/usr/bin/chromium',
    args: ['--headless', '--no-sandbox', '--disable-gpu', '--disable-dev-shm-usage'] });
  try {
    await shoot(browser, plan('maps/default.json', path.join(work, 'default')), 'viewer-default.png');
    await shoot(browser, plan('maps/keywest.json', path.join(work, 'keywest')), 'viewer-dive-keywest.png', 3, 0.6);
  } finally {
    await browser.close();
    fs.rmSync(work, { recursive: true, force: true });
  }
}

main().catch(function (e) {
  console.error('figures: ' + e.message);
  process.exit(1);
});
