// Shared helpers of the browser tests (docs/viewer.md, "Tests"): chromium through
// playwright-core, the pages' pixels, the CSVs, the twip binary.
import fs from 'node:fs';
import { spawnSync } from 'node:child_process';
import { chromium } from 'playwright-core';

export const CHROMIUM = '/usr/bin/chromium';

/// Headless chromium, or exit 77 (ctest's skip) with the reason when it cannot start here.
/// WebGL runs on SwiftShader (a CPU renderer): headless chromium has no GPU.
export async function launch() {
  if (!fs.existsSync(CHROMIUM)) {
    console.log(`SKIP: ${CHROMIUM} is not installed (.ci/setup installs Debian's chromium)`);
    process.exit(77);
  }
  try {
    return await chromium.launch({ executablePath: CHROMIUM, headless: true,
      args: ['--no-sandbox', '--enable-unsafe-swiftshader', '--use-angle=swiftshader', '--disable-gpu-sandbox'] });
  } catch (e) {
    console.log(`SKIP: chromium cannot start here: ${String(e.message).split('\n')[0]}`);
    process.exit(77);
  }
}

/// Opens `url` and waits until the page says it is interactive (body[data-ready]); collects
/// console errors, uncaught exceptions and every request other than the page itself.
export async function openPage(browser, url) {
  const page = await browser.newPage({ viewport: { width: 1280, height: 900 } });
  const errors = [], requests = [];
  page.on('console', (m) => { if (m.type() === 'error') errors.push(m.text()); });
  page.on('pageerror', (e) => errors.push(String(e)));
  page.on('request', (r) => { if (r.url() !== url) requests.push(r.url()); });
  await page.goto(url);
  await page.waitForFunction(() => document.body.dataset.ready === '1', null, { timeout: 20000 });
  const interactiveMs = await page.evaluate(() => (window.twipViewer ? window.twipViewer.interactiveMs : performance.now()));
  return { page, errors, requests, interactiveMs };
}

/// The 3-D canvas's pixels (every 4th in each direction) and how many distinct colours.
export async function canvasPixels(page) {
  return page.evaluate(() => {
    const src = document.getElementById('scene');
    const c = document.createElement('canvas');
    c.width = src.width; c.height = src.height;
    const g = c.getContext('2d');
    g.drawImage(src, 0, 0);
    const d = g.getImageData(0, 0, c.width, c.height).data;
    const px = [];
    for (let y = 0; y < c.height; y += 4)
      for (let x = 0; x < c.width; x += 4) {
        const i = 4 * (y * c.width + x);
        px.push((d[i] << 16) | (d[i + 1] << 8) | d[i + 2]);
      }
    return { px, distinct: new Set(px).size };
  });
}

export function differingPixels(a, b) {
  let n = 0;
  for (let i = 0; i < a.px.length; i++) n += a.px[i] !== b.px[i];
  return n;
}

/// A trajectory CSV as rows of numbers by column name (JavaScript's parse of the cell: the
/// same double as the C++ reader's).
export function readCsv(file) {
  const [head, ...lines] = fs.readFileSync(file, 'utf8').trim().split('\n');
  const names = head.split(',');
  return { names, rows: lines.map((l) => Object.fromEntries(l.split(',').map((v, i) => [names[i], Number(v)]))) };
}

/// Runs twip; a status outside `ok` (default [0]) fails with its output.
export function twip(binary, args, ok = [0]) {
  const r = spawnSync(binary, [args[0], '--quiet', ...args.slice(1)], { encoding: 'utf8' });
  if (!ok.includes(r.status)) throw new Error(`twip ${args.join(' ')}: exit ${r.status}\n${r.stdout}${r.stderr}`);
  return r;
}

/// Moves the time slider to step k as a user does (the input event the page listens to).
export async function moveSlider(page, k) {
  await page.locator('#slider').fill(String(k));
}
