// Browser test of `twip view` (docs/viewer.md), run by ctest (label browser): real pages in
// Debian's headless chromium, driven by playwright-core (web/package-lock.json).
//   node viewer_browser_test.mjs TWIP_BINARY OUT_DIR
// Exit 0 all checks passed, 1 a check failed, 77 chromium cannot start here (the reason is
// printed; .ci/setup installs chromium). The screenshot OUT_DIR/viewer.png is kept.
import assert from 'node:assert/strict';
import fs from 'node:fs';
import path from 'node:path';
import { pathToFileURL } from 'node:url';
import { launch, openPage, canvasPixels, differingPixels, readCsv, twip, moveSlider } from './browser_support.mjs';

const [twipBinary, outDir] = process.argv.slice(2);
fs.rmSync(outDir, { recursive: true, force: true });
fs.mkdirSync(outDir, { recursive: true });
const out = (name) => path.join(outDir, name);

// Trajectories: reduced and full turning at 2 rad/s from a 0.2 rad tilt (they differ: full has
// the 3-D pitch-yaw coupling), 2 s at 100 Hz; an exact run whose left wheel lifts (a steady
// 4 rad/s turn at 1.9 m/s, near the closed-form lift-off speed 2.06 m/s, then a +-8 V
// differential offset from 0.5 s tightens the turn; reported at t = 0.51 s).
const turn = ['--controller', 'lqr', '--x0', 'pitch=0.2,heading_rate=2', '--duration', '2'];
twip(twipBinary, ['simulate', '--model', 'reduced', ...turn, '-o', out('reduced.csv')]);
twip(twipBinary, ['simulate', '--model', 'full', ...turn, '-o', out('full.csv')]);
twip(twipBinary, ['simulate', '--model', 'exact', '--controller', 'lqr', '--x0', 'v=1.9,heading_rate=4',
  '--about', 'v=1.9,heading_rate=4', '--voltage-offset', 'R=8,L=-8,from=0.5', '--duration', '1',
  '-o', out('lift.csv')], [3]);
// One page overlays all three (each page costs a WebGL context: seconds on SwiftShader), so
// the lift-off run (1 s) also checks a shorter trajectory on the common time base (2 s).
twip(twipBinary, ['view', out('reduced.csv'), out('full.csv'), out('lift.csv'), '-o', out('overlay.html')]);
const started = Date.now();
const phase = (name) => console.log(`[ measured ] ${name} at ${((Date.now() - started) / 1000).toFixed(1)} s`);

// A study whose report the test opens: 2 runs, every trajectory saved (no sweep).
const STUDY = `name: tiny
description: reduced and full under LQR in a turn (the browser test's study)
robot: ${path.resolve(path.dirname(new URL(import.meta.url).pathname), '../../models/paper.yaml')}
models: [reduced, full]
controllers:
  - {name: lqr, type: lqr}
scenarios:
  - {name: turn, x0: {pitch: 0.1, heading_rate: 2}, duration: 1, reference: [{t: 0, heading_rate: 2}]}
`;

const browser = await launch();
let failed = 0, passed = 0;
async function check(name, body) {
  try {
    await body();
    passed++;
    console.log(`ok: ${name}`);
  } catch (e) {
    failed++;
    console.log(`FAILED: ${name}\n${e.stack || e}`);
  }
}

const overlay = await openPage(browser, pathToFileURL(out('overlay.html')).href);
const { page } = overlay;
console.log(`[ measured ] overlay.html ${fs.statSync(out('overlay.html')).size} bytes, interactive at ${overlay.interactiveMs.toFixed(0)} ms`);

await check('loads from file:// with no console error and no network request', async () => {
  assert.deepEqual(overlay.errors, []);
  assert.deepEqual(overlay.requests, []);
});

await check('the canvas is not blank', async () => {
  const px = await canvasPixels(page);
  // Blank = one colour (the background): the ground, grid and robots give many.
  assert.ok(px.distinct > 50, `only ${px.distinct} distinct colours`);
});

await check('moving the slider to t changes the drawn pose; readouts equal the CSV at t', async () => {
  const before = await canvasPixels(page);
  const pose0 = (await page.evaluate(() => window.twipViewer.poses()))[1];
  const k = 123;  // t = 1.23 s
  await moveSlider(page, k);
  const after = await canvasPixels(page);
  const pose1 = (await page.evaluate(() => window.twipViewer.poses()))[1];
  assert.ok(differingPixels(before, after) > 100, 'the picture did not change');
  const csv = readCsv(out('full.csv'));
  const row = csv.rows[k];
  assert.equal(await page.evaluate(() => window.twipViewer.times[window.twipViewer.index()]), row.t);
  assert.notEqual(pose1.heading, pose0.heading);
  // The drawn pose is the CSV's (three.js keeps doubles: exact).
  assert.equal(pose1.x, row.x); assert.equal(pose1.y, row.y);
  assert.equal(pose1.heading, row.heading); assert.equal(pose1.pitch, row.pitch);
  assert.equal(pose1.wheel_R, row.wheel_angle_R); assert.equal(pose1.wheel_L, row.wheel_angle_L);
  const cells = await page.$$eval('#readout tr[data-traj="1"] td', (tds) => tds.map((td) => [td.dataset.col, td.dataset.value]));
  assert.ok(cells.length >= 10);
  for (const [name, value] of cells) assert.equal(Number(value), row[name], `readout ${name}`);
});

await check('overlaid trajectories all draw', async () => {
  const both = await canvasPixels(page);
  for (const k of [0, 1, 2]) {
    await page.evaluate((k) => window.twipViewer.showRobot(k, false), k);
    const without = await canvasPixels(page);
    await page.evaluate((k) => window.twipViewer.showRobot(k, true), k);
    assert.ok(differingPixels(both, without) > 50, `robot ${k} changes no pixel`);
  }
});

await check('a click on a plot seeks the scene', async () => {
  const plot = page.locator('#plots .plot .u-over').first();
  const box = await plot.boundingBox();
  await page.mouse.click(box.x + box.width * 0.25, box.y + box.height / 2);
  const t = await page.evaluate(() => window.twipViewer.times[window.twipViewer.index()]);
  assert.ok(t > 0.3 && t < 0.7, `seeked to t = ${t} s, expected about a quarter of 2 s`);
});

await check('a screenshot is kept', async () => {
  await moveSlider(page, 150);
  await page.screenshot({ path: out('viewer.png') });
  assert.ok(fs.statSync(out('viewer.png')).size > 10000);
});

await check('the lift-off highlight appears at the sample the run reported', async () => {
  const reason = JSON.parse(fs.readFileSync(out('lift.csv.json'), 'utf8')).reason;
  const m = /left wheel lifted at t = ([0-9.e+-]+) s/.exec(reason);
  assert.ok(m, reason);
  const tLift = Number(m[1]);
  const k = await page.evaluate((t) => Array.from(window.twipViewer.times).indexOf(t), tLift);
  assert.ok(k > 0, `no sample at t = ${tLift}`);
  await moveSlider(page, k - 1);
  assert.equal(await page.locator('#alerts .alert.lift').count(), 0, 'highlighted before the lift-off');
  await moveSlider(page, k);
  assert.match(await page.locator('#alert-lift-2-L').textContent(), /left wheel lifted/);
  assert.equal(await page.locator('#readout tr[data-traj="2"] td.lifted[data-col="normal_force_L_N"]').count(), 1);
  assert.equal(await page.locator('#alerts .alert.lift').count(), 1, 'only the lifted wheel');
});
phase('viewer checks done');

await check('report.html: the report rendered, tables sort, every run with a trajectory links to a viewer that opens', async () => {
  const dir = out('study');
  fs.writeFileSync(out('study.yaml'), STUDY);
  twip(twipBinary, ['run', out('study.yaml'), '-o', dir]);
  const report = await openPage(browser, pathToFileURL(path.join(dir, 'report.html')).href);
  const rp = report.page;
  assert.deepEqual(report.errors, []);
  assert.deepEqual(report.requests.filter((u) => !u.startsWith('file:')), [], 'a network request');
  // The same text as report.md: every heading of the Markdown is a heading of the page.
  const headings = fs.readFileSync(path.join(dir, 'report.md'), 'utf8').split('\n').filter((l) => /^#{1,3} /.test(l)).map((l) => l.replace(/^#+ /, '').replace(/`/g, ''));
  assert.deepEqual(await rp.$$eval('h1, h2, h3', (hs) => hs.map((h) => h.textContent)), headings);
  assert.ok(await rp.evaluate(() => document.documentElement.scrollWidth <= document.documentElement.clientWidth), 'the page scrolls sideways');
  // Sorting: the viewers table by run, descending on the second click.
  const table = rp.locator('table', { has: rp.locator('th', { hasText: 'viewer' }) });
  const runs = () => table.locator('tbody tr td:first-child').allTextContents();
  await table.locator('th', { hasText: 'run' }).first().click();
  await table.locator('th', { hasText: 'run' }).first().click();
  const descending = (await runs()).map(Number);
  assert.deepEqual(descending, [...descending].sort((a, b) => b - a));
  assert.ok(descending.length === 2, `${descending.length} runs listed`);
  const links = await table.locator('a').evaluateAll((as) => as.map((a) => a.href));
  assert.equal(links.length, 2);
  assert.equal(new Set(links).size, 1, 'both models of the group share one view');
  for (const href of new Set(links)) {
    const v = await openPage(browser, href);
    assert.deepEqual(v.errors, [], href);
    assert.equal(await v.page.locator('#legend li').count(), 2, 'reduced and full overlaid');
    assert.ok((await canvasPixels(v.page)).distinct > 50, 'a blank canvas');
    await v.page.close();
  }
  await rp.close();
});

phase('report checks done');
await browser.close();
console.log(`${passed} passed, ${failed} failed`);
process.exit(failed ? 1 : 0);
