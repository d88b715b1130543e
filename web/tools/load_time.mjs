// Time to interactive of viewer pages in headless chromium (docs/viewer.md, "Figures"):
//   node web/tools/load_time.mjs VIEW.html [LOADS]
// Each load is a fresh page in one browser; prints the page's own interactive time
// (body[data-ready] after the first frame, from navigation start) per load and their median.
import path from 'node:path';
import { launch, openPage } from '../tests/browser_support.mjs';

const [file, loads = '5'] = process.argv.slice(2);
if (!file) {
  console.error('usage: node web/tools/load_time.mjs VIEW.html [LOADS]');
  process.exit(2);
}
const url = 'file://' + path.resolve(file);
const browser = await launch();
const times = [];
for (let i = 0; i < Number(loads); ++i) {
  const { page, errors, interactiveMs } = await openPage(browser, url);
  if (errors.length) console.error('console errors:', errors);
  times.push(interactiveMs);
  await page.close();
}
await browser.close();
const sorted = [...times].sort((a, b) => a - b);
console.log(`interactive after ${times.map((t) => (t / 1000).toFixed(2)).join(', ')} s; ` +
            `median ${(sorted[Math.floor(sorted.length / 2)] / 1000).toFixed(2)} s`);
