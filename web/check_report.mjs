// Opens a geoloc report.html in headless Chromium (playwright-core from
// web/package.json driving the system's chromium) and writes what a reader
// would see, for tests/cli/report.sh to judge:
//   node check_report.mjs REPORT.html OUT_DIR
// OUT_DIR/result.json: the page's title, the console errors and uncaught exceptions, every
// request the page made that was not to its own file (all blocked), and per
// figure its id, whether the plot failed, and its SVG marks counted by the
// mark's name (Vega names a mark "NAME_marks" after the Vega-Lite layer's
// "name"; the class of its <g class="mark-TYPE role-mark NAME_marks">).
// OUT_DIR/FIGURE_ID.png: a screenshot of each figure's plot; OUT_DIR/page.png
// the whole page.
import { chromium } from 'playwright-core';
import fs from 'node:fs';
import path from 'node:path';

const [report, outDir] = process.argv.slice(2);
const executablePath = process.env.CHROMIUM || '/usr/bin/chromium';
const browser = await chromium.launch({
  executablePath,
  args: ['--no-sandbox', '--disable-gpu'],
});
const result = { title: '', console_errors: [], page_errors: [], requests: [], figures: [] };
try {
  const page = await browser.newPage({ viewport: { width: 1200, height: 900 } });
  page.on('console', (m) => {
    if (m.type() === 'error') result.console_errors.push(m.text());
  });
  page.on('pageerror', (e) => result.page_errors.push(String(e)));
  const url = 'file://' + path.resolve(report);
  await page.route('**/*', (route) => {
    const u = route.request().url();
    if (u === url) return route.continue();
    result.requests.push(u);
    return route.abort();
  });
  await page.goto(url, { waitUntil: 'load' });
  // Every figure drawn (an <svg> in its plot) or failed (text in its plot).
  await page.waitForFunction(
    () => [...document.querySelectorAll('figure div.plot')].every(
      (p) => p.querySelector('svg') || p.textContent.startsWith('plot failed')),
    null, { timeout: 60000 });
  result.title = await page.title();
  result.figures = await page.evaluate(() => [...document.querySelectorAll('figure')].map((f) => {
    const plot = f.querySelector('div.plot');
    const marks = {};
    for (const g of plot.querySelectorAll('g.role-mark')) {
      const name = [...g.classList].find((c) => c.endsWith('_marks')) || g.classList[0];
      marks[name] = (marks[name] || 0) + g.children.length;
    }
    return { id: f.id, failed: plot.textContent.startsWith('plot failed'),
             text: plot.querySelector('svg') ? '' : plot.textContent, marks };
  }));
  for (const f of result.figures) {
    await page.locator(`figure#${f.id} div.plot`).screenshot({ path: path.join(outDir, f.id + '.png') });
  }
  await page.screenshot({ path: path.join(outDir, 'page.png'), fullPage: true });
} finally {
  await browser.close();
}
fs.writeFileSync(path.join(outDir, 'result.json'), JSON.stringify(result, null, 1));
