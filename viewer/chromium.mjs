// Debian's Chromium, driven headless by playwright-core: the report page's browser test
// (tests/report/report_page_test.mjs) and its screenshots (screenshot.mjs). Playwright never
// downloads a browser here (npm runs with PLAYWRIGHT_SKIP_BROWSER_DOWNLOAD=1; we name the binary).
import { existsSync } from 'node:fs';
import { createRequire } from 'node:module';

const require = createRequire(import.meta.url);

export const CHROMIUM = process.env.ROPENET_CHROMIUM || '/usr/bin/chromium';

// --headless: no window (playwright adds it too). --no-sandbox: the tests run as root, where
// Chromium's sandbox refuses to start. --disable-gpu: there is no GPU. WebGL then runs on
// SwiftShader, Chromium's software renderer: headless Chromium 156 falls back to it by itself
// (checked: the page's renderer reports "SwiftShader driver" with these flags alone), so
// neither --use-gl=swiftshader nor --enable-unsafe-swiftshader is passed; should a later
// Chromium stop falling back, the browser test fails on the page's WebGL error and says so.
// The last three keep the browser from calling out.
export const CHROMIUM_ARGS = [
  '--headless',
  '--no-sandbox',
  '--disable-gpu',
  '--disable-background-networking',
  '--disable-component-update',
  '--disable-sync',
];

export async function launchChromium() {
  if (!existsSync(CHROMIUM)) {
    throw new Error(`${CHROMIUM} not found: install Debian's chromium (make deps, or apt-get install chromium)`);
  }
  const { chromium } = require('playwright-core');
  return chromium.launch({ executablePath: CHROMIUM, headless: true, args: CHROMIUM_ARGS });
}

/** Opens `url` in a page of `width`×`height` and waits until the viewer has drawn. */
export async function openReport(browser, url, { width = 1280, height = 800, deviceScaleFactor = 1 } = {}) {
  const context = await browser.newContext({ viewport: { width, height }, deviceScaleFactor });
  const page = await context.newPage();
  return { context, page, loaded: page.goto(url, { waitUntil: 'load' }) };
}

/** Waits until the viewer has rendered frames (window.ropenetViewer.ready). */
export async function waitForViewer(page, timeout = 30000) {
  // Polled on a timer, not on animation frames: a page whose frames stop must still time out.
  await page.waitForFunction(() => window.ropenetViewer && window.ropenetViewer.ready, null,
    { timeout, polling: 100 });
  await settle(page);
}

/** Waits for two animation frames (at most a second): the last change is on the canvas. */
export async function settle(page) {
  await page.evaluate(() => new Promise((done) => {
    setTimeout(done, 1000);
    requestAnimationFrame(() => requestAnimationFrame(done));
  }));
}
