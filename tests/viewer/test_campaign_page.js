#!/usr/bin/env node
// campaign.html (revisit campaign) in headless Chromium, offline: the page loads without
// console errors or outside requests (but the blocked OpenStreetMap tiles of a map with an
// origin), draws one campaign point per target of campaign.geojson, and is screenshotted.
//
//   node tests/viewer/test_campaign_page.js --page OUT/campaign.html --source DIR --png FILE
//
// Exit 0 pass, 1 fail, 77 skipped (no Chromium or no playwright-core in viz/node_modules).
'use strict';

const assert = require('assert');
const fs = require('fs');
const path = require('path');

function option(name) {
  const i = process.argv.indexOf(name);
  if (i < 0 || i + 1 >= process.argv.length) {
    console.error('usage: test_campaign_page.js --page HTML --source DIR --png FILE (missing ' + name + ')');
    process.exit(2);
  }
  return path.resolve(process.argv[i + 1]);
}

const pageFile = option('--page');
const source = option('--source');
const png = option('--png');
const chromiumPath = process.env.REVISIT_CHROMIUM || '/usr/bin/chromium';
if (!fs.existsSync(chromiumPath)) { console.log('skipped: no ' + chromiumPath); process.exit(77); }
let chromium;
try {
  ({ chromium } = require(require.resolve('playwright-core', { paths: [path.join(source, 'viz')] })));
} catch (e) { console.log('skipped: no playwright-core in viz/node_modules'); process.exit(77); }

const TILE_URL = /tile\.openstreetmap\.org/;

async function main() {
  const html = fs.readFileSync(pageFile, 'utf8');
  const data = JSON.parse(/<script type="application\/json" id="revisit-data">([\s\S]*?)<\/script>/.exec(html)[1]);
  const points = data.files[0].collection.features.filter(function (f) { return f.properties.layer === 'campaign'; });
  const browser = await chromium.launch({
    executablePath: chromiumPath,
    args: ['--headless', '--no-sandbox', '--disable-gpu', '--disable-background-networking',
      '--disable-dev-shm-usage', '--no-first-run', '--disable-extensions'],
  });
  try {
    const page = await browser.newPage({ viewport: { width: 1280, height: 860 } });
    const problems = [];
    page.on('console', function (m) {
      if (m.type() !== 'error' && m.type() !== 'warning') return;
      if (m.type() === 'error' && TILE_URL.test(m.location().url || '') && /^Failed to load resource/.test(m.text())) return;
      problems.push('console ' + m.type() + ': ' + m.text());
    });
    page.on('pageerror', function (e) { problems.push('page error: ' + e.message); });
    await page.route(/^(https?|wss?|ftp):/, function (route) { return route.abort('internetdisconnected'); });
    const url = 'file://' + pageFile;
    page.on('request', function (r) {
      if (r.url() !== url && !r.url().startsWith('data:') && !TILE_URL.test(r.url())) problems.push('outside request: ' + r.url());
    });
    await page.goto(url);
    await page.waitForSelector('path.rv-layer-campaign', { timeout: 30000 });
    const drawn = await page.locator('path.rv-layer-campaign').count();
    assert.strictEqual(drawn, points.length, 'one campaign point drawn per target');
    const variants = new Set(points.map(function (f) { return f.properties.label; }));
    for (const v of variants) {
      assert.ok(await page.locator('path.rv-layer-campaign.rv-variant-' + v).count() > 0, 'variant ' + v + ' drawn');
    }
    await page.screenshot({ path: png });
    assert.deepStrictEqual(problems, [], 'no console error, page error or outside request');
    console.log('test_campaign_page: ' + drawn + ' targets drawn (' + Array.from(variants).sort().join(', ') +
      '); screenshot ' + png);
  } finally {
    await browser.close();
  }
}

main().catch(function (e) { console.error('test_campaign_page: FAILED: ' + (e && e.message ? e.message : e)); process.exit(1); });
