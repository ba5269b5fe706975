// Browser check of a graspmap page (tests/browser/run.py, ctest label `browser`): opens PAGE in
// Debian's headless chromium (never a downloaded browser), waits for the 3D view, and prints one
// JSON line: the console errors and page errors, the canvas's non-background pixel count (from a
// screenshot of the canvas), and the scenes shown when cycling through the design selector.
//   node web/test/check_page.mjs PAGE.html SCREENSHOT.png [--chromium /usr/bin/chromium]
import { chromium } from 'playwright-core';
import { mkdtempSync, rmSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join, resolve } from 'node:path';
import { pathToFileURL } from 'node:url';

const args = process.argv.slice(2);
const page_file = args[0], screenshot = args[1];
const executable = args.includes('--chromium') ? args[args.indexOf('--chromium') + 1] : '/usr/bin/chromium';
if (!page_file || !screenshot) {
  console.error('usage: node web/test/check_page.mjs PAGE.html SCREENSHOT.png [--chromium PATH]');
  process.exit(2);
}

const profile = mkdtempSync(join(tmpdir(), 'graspmap-chromium-'));
const context = await chromium.launchPersistentContext(profile, {
  executablePath: executable,
  headless: true,
  viewport: { width: 1100, height: 900 },
  args: ['--no-sandbox', '--disable-gpu', '--no-first-run', '--disable-background-networking',
    '--disable-component-update', '--disable-sync', '--use-angle=swiftshader', '--enable-unsafe-swiftshader'],
});
const result = { console_errors: [], page_errors: [], requests_outside: [] };
try {
  const page = await context.newPage();
  page.on('console', (m) => { if (m.type() === 'error') result.console_errors.push(m.text()); });
  page.on('pageerror', (e) => result.page_errors.push(String(e)));
  // Offline: anything but the page itself is a failure (no CDN, no network at view time).
  const url = pathToFileURL(resolve(page_file)).href;
  await page.route('**/*', (route) => {
    if (route.request().url() === url) return route.continue();
    result.requests_outside.push(route.request().url());
    return route.abort();
  });
  await page.goto(url, { waitUntil: 'load' });
  result.title = await page.title();
  result.no_viewer_note = (await page.locator('#graspmap-no-viewer').count()) > 0;
  result.svg_charts = await page.locator('svg').count();
  if ((await page.locator('#graspmap-view').count()) > 0) {
    await page.waitForSelector('#graspmap-view[data-ready="true"]', { timeout: 20000 });
    await page.waitForTimeout(300);
    const canvas = page.locator('#graspmap-view canvas');
    await canvas.scrollIntoViewIfNeeded();
    await canvas.screenshot({ path: screenshot });
    // Pixels of the canvas that are not the white background, read back from its PNG in the page.
    const png = (await canvas.screenshot()).toString('base64');
    result.non_background_pixels = await page.evaluate(async (data) => {
      const img = new Image();
      img.src = 'data:image/png;base64,' + data;
      await img.decode();
      const c = document.createElement('canvas');
      c.width = img.width, c.height = img.height;
      const g = c.getContext('2d');
      g.drawImage(img, 0, 0);
      const px = g.getImageData(0, 0, c.width, c.height).data;
      let n = 0;
      for (let i = 0; i < px.length; i += 4) if (px[i] < 245 || px[i + 1] < 245 || px[i + 2] < 245) ++n;
      return { count: n, of: c.width * c.height };
    }, png);
    // Every design of the selector shows its scene (report pages: switchable per design).
    const visible = await page.locator('select.gm-design').isVisible();
    const designs = visible ? await page.locator('select.gm-design option').evaluateAll((os) => os.map((o) => o.value)) : [];
    result.scenes_shown = [];
    for (const d of designs) {
      await page.selectOption('select.gm-design', d);
      result.scenes_shown.push(await page.locator('#graspmap-view').getAttribute('data-scene'));
    }
  }
} finally {
  await context.close();
  rmSync(profile, { recursive: true, force: true });
}
console.log(JSON.stringify(result));
