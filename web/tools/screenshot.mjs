// A screenshot of a viewer page or report.html in headless chromium (the README's docs/ picture):
//   node web/tools/screenshot.mjs PAGE.html OUT.png [WIDTH HEIGHT [SLIDER_STEP]]
// Prints the page's time to interactive (ms after navigation start).
import path from 'node:path';
import { pathToFileURL } from 'node:url';
import { launch, openPage, moveSlider } from '../tests/browser_support.mjs';

const [file, out, width = '1280', height = '900', step] = process.argv.slice(2);
const browser = await launch();
const { page, errors, interactiveMs } = await openPage(browser, pathToFileURL(path.resolve(file)).href);
await page.setViewportSize({ width: Number(width), height: Number(height) });
if (step !== undefined) await moveSlider(page, Number(step));
await page.screenshot({ path: out, fullPage: false });
const start = await page.evaluate(() => (window.twipViewer ? window.twipViewer.scriptStartMs : NaN));
console.log(`interactive at ${interactiveMs.toFixed(0)} ms (viewer script started at ${start.toFixed(0)} ms); console errors: ${errors.length ? errors.join('; ') : 'none'}`);
await browser.close();
