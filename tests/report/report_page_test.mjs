// Browser test of report.html (run by ctest: tests/CMakeLists.txt, "report_page_browser").
// Runs the demo, opens its report.html from file:// in Debian's Chromium (headless, driven by
// playwright-core) and checks what a person would see: no console error, no failed request and
// no request at all beyond the page itself, a canvas that is not blank, the step-through's
// label changing at every press of Next, the panel, and a phone-sized layout. Screenshots go
// to the artifacts folder.
//   node report_page_test.mjs --ropenet build/ropenet --artifacts build/test-artifacts
//   node report_page_test.mjs --page some/report.html --artifacts DIR   (an existing page)
import { execFileSync } from 'node:child_process';
import { copyFileSync, existsSync, mkdirSync, mkdtempSync, readFileSync, rmSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { dirname, join, resolve } from 'node:path';
import { fileURLToPath, pathToFileURL } from 'node:url';

const here = dirname(fileURLToPath(import.meta.url));
const viewer = resolve(here, '..', '..', 'viewer');
const { launchChromium, openReport, settle, waitForViewer } = await import(pathToFileURL(join(viewer, 'chromium.mjs')).href);

function option(name, fallback) {
  const i = process.argv.indexOf(name);
  return i >= 0 && i + 1 < process.argv.length ? process.argv[i + 1] : fallback;
}
const artifacts = resolve(option('--artifacts', 'test-artifacts'));
const ropenet = option('--ropenet', null);
let pagePath = option('--page', null);

let passed = 0;
let failed = 0;
function check(ok, what, detail = '') {
  if (detail.length > 600) detail = `${detail.slice(0, 600)}...`;
  if (ok) {
    passed += 1;
    console.log(`ok - ${what}`);
  } else {
    failed += 1;
    console.log(`not ok - ${what}${detail ? `: ${detail}` : ''}`);
  }
  return ok;
}

// Statistics of a PNG's pixels, computed in a separate blank page (so the report page's own
// request log holds nothing but itself): luminance spread, distinct colours, and the share of
// pixels that differ clearly from the background.
async function pixelStats(browser, png) {
  const context = await browser.newContext();
  const probe = await context.newPage();
  try {
    return await probe.evaluate(async (b64) => {
      const img = new Image();
      img.src = `data:image/png;base64,${b64}`;
      await img.decode();
      const canvas = document.createElement('canvas');
      canvas.width = img.width;
      canvas.height = img.height;
      const ctx = canvas.getContext('2d');
      ctx.drawImage(img, 0, 0);
      const d = ctx.getImageData(0, 0, canvas.width, canvas.height).data;
      // The background is the colour in the corner.
      const bg = [d[0], d[1], d[2]];
      let n = 0, sum = 0, sum2 = 0, off = 0;
      const colours = new Set();
      for (let i = 0; i < d.length; i += 4) {
        const l = 0.299 * d[i] + 0.587 * d[i + 1] + 0.114 * d[i + 2];
        sum += l;
        sum2 += l * l;
        n += 1;
        if (Math.abs(d[i] - bg[0]) + Math.abs(d[i + 1] - bg[1]) + Math.abs(d[i + 2] - bg[2]) > 30) off += 1;
        colours.add((d[i] << 16) | (d[i + 1] << 8) | d[i + 2]);
      }
      const mean = sum / n;
      return { width: img.width, height: img.height, stddev: Math.sqrt(Math.max(0, sum2 / n - mean * mean)),
        colours: colours.size, drawn: off / n };
    }, png.toString('base64'));
  } finally {
    await context.close();
  }
}

// The canvas alone, with the HTML drawn over it (legend, button) hidden.
async function canvasShot(page) {
  await page.evaluate(() => {
    for (const id of ['legend', 'reset-view']) document.getElementById(id).style.visibility = 'hidden';
  });
  const png = await page.locator('#scene').screenshot();
  await page.evaluate(() => {
    for (const id of ['legend', 'reset-view']) document.getElementById(id).style.visibility = '';
  });
  return png;
}

/** Opens the page and records everything that would make it broken. */
async function open(browser, url, size) {
  const { context, page, loaded } = await openReport(browser, url, size);
  const problems = { console: [], errors: [], failedRequests: [], outside: [] };
  // Whatever a broken page asks for beyond file://, it is refused here (and counted below):
  // the test never sends anything out.
  await context.route(/^(?!file:)/, (route) => route.abort('blockedbyclient'));
  page.on('console', (m) => { if (m.type() === 'error') problems.console.push(m.text()); });
  page.on('pageerror', (e) => problems.errors.push(String(e.message || e)));
  page.on('requestfailed', (r) => problems.failedRequests.push(`${r.url()} (${r.failure()?.errorText})`));
  page.on('request', (r) => { if (r.url() !== url) problems.outside.push(r.url()); });
  await loaded;
  return { context, page, problems };
}

function checkProblems(problems, where) {
  check(problems.errors.length === 0, `${where}: no script error`, problems.errors.join(' | '));
  check(problems.console.length === 0, `${where}: no console error`, problems.console.join(' | '));
  check(problems.failedRequests.length === 0, `${where}: no failed request`, problems.failedRequests.join(' | '));
  check(problems.outside.length === 0, `${where}: no request beyond the page itself`, problems.outside.join(' | '));
}

const started = Date.now();
// A watchdog below ctest's TIMEOUT, so a hung browser still ends with a reason.
const watchdog = setTimeout(() => {
  console.log('not ok - the test finished within 100 s');
  console.log(`${passed} passed, ${failed + 1} failed`);
  process.exit(1);
}, 100000);
watchdog.unref();
mkdirSync(artifacts, { recursive: true });
let scratch = null;
if (!pagePath) {
  if (!ropenet) throw new Error('give --ropenet BINARY (to run the demo) or --page REPORT.html');
  scratch = mkdtempSync(join(tmpdir(), 'ropenet-report-'));
  // Exit 5 is a written result marked not safe to lift (docs/cli.md): its page is drawn too.
  try {
    execFileSync(ropenet, ['demo', '-q', '-o', join(scratch, 'demo')], { stdio: 'inherit', timeout: 60000 });
  } catch (e) {
    if (e.status !== 5) throw e;
  }
  pagePath = join(scratch, 'demo', 'report.html');
}
check(existsSync(pagePath), `the page exists (${pagePath})`);
copyFileSync(pagePath, join(artifacts, 'report.html'));
const url = pathToFileURL(resolve(pagePath)).href;

const browser = await launchChromium();
try {
  // --- a laptop-sized window -------------------------------------------------------------
  const wide = await open(browser, url, { width: 1280, height: 800 });
  const page = wide.page;
  let ready = true;
  try {
    await waitForViewer(page, 40000);
  } catch (e) {
    ready = false;
  }
  check(ready, 'the viewer starts and draws', [...wide.problems.errors, ...wide.problems.console].join(' | '));
  if (ready) {
    const webgl = await page.evaluate(() => window.ropenetViewer.webgl);
    console.log(`# WebGL: ${webgl}`);

    const stats = await pixelStats(browser, await canvasShot(page));
    console.log(`# canvas ${stats.width}x${stats.height}: luminance spread ${stats.stddev.toFixed(1)}, ` +
      `${stats.colours} colours, ${(stats.drawn * 100).toFixed(1)} % drawn`);
    check(stats.width >= 600 && stats.height >= 500, 'the canvas fills the view', `${stats.width}x${stats.height}`);
    check(stats.stddev > 5 && stats.colours > 200 && stats.drawn > 0.02, 'the canvas is not blank',
      JSON.stringify(stats));

    const label = () => page.locator('#step-label').innerText();
    const labels = [await label()];
    check(/^Overview/.test(labels[0]), 'the page opens on the whole net', labels[0]);
    const overview = await canvasShot(page);
    for (let i = 0; i < 3; ++i) {
      await page.locator('#next').click();
      labels.push(await label());
    }
    check(new Set(labels).size === 4, 'the step label changes at every press of Next', labels.join(' / '));
    check(/^Step 0 of \d+: Start at knot \d+/.test(labels[1]), 'the first step starts at a knot', labels[1]);
    check(/^Step 2 of \d+: From knot \d+, lay [\d.]+ m along edge \d+/.test(labels[3]), 'step 2 lays an edge', labels[3]);
    check(await page.locator('#step-slider').inputValue() === '3', 'the slider follows the buttons');
    const current = await page.locator('#step-list li.current').innerText().catch(() => '');
    check(current.length > 0 && labels[3].endsWith(current), 'the step list marks the current step', current);
    await settle(page);
    const stepped = await canvasShot(page);
    check(!stepped.equals(overview), 'the view highlights the step (the canvas changed)');
    await page.locator('#prev').click();
    check((await label()) === labels[2], 'Previous goes back one step');
    await page.locator('#next').click();

    const metrics = await page.locator('#metrics dt').count();
    check(metrics >= 5, 'the panel lists the metrics', `${metrics} rows`);
    const verdict = await page.locator('#plan-verdict').innerText();
    check(verdict.length > 0, 'the panel gives the hoisting plan', verdict);
    // The repair tries of ropenet.json, one line each, and the section hidden when there were none.
    const resultJson = join(dirname(pagePath), 'ropenet.json');
    if (existsSync(resultJson)) {
      const attempts = JSON.parse(readFileSync(resultJson, 'utf8')).attempts ?? [];
      const shown = await page.locator('#repair-section').isVisible();
      const listed = await page.locator('#repair-list li').count();
      check(shown === attempts.length > 0 && listed === attempts.length, 'the panel lists every repair try',
        `${attempts.length} in the file, ${listed} listed, section ${shown ? 'shown' : 'hidden'}`);
    }
    await page.screenshot({ path: join(artifacts, 'report.png') });
    console.log(`# screenshot: ${join(artifacts, 'report.png')}`);
  }
  checkProblems(wide.problems, '1280x800');
  await wide.context.close();

  // --- a phone-sized window: the panel goes below the view ----------------------------------
  const phone = await open(browser, url, { width: 390, height: 844 });
  let phoneReady = true;
  try {
    await waitForViewer(phone.page, 40000);
  } catch (e) {
    phoneReady = false;
  }
  check(phoneReady, 'phone size: the viewer starts and draws');
  if (phoneReady) {
    const layout = await phone.page.evaluate(() => {
      const box = (id) => document.getElementById(id).getBoundingClientRect();
      return { scrollWidth: document.documentElement.scrollWidth, stage: box('stage'), bar: box('stepbar'),
        panel: box('panel'), next: box('next') };
    });
    check(layout.scrollWidth <= 390, 'phone size: nothing wider than the screen', `${layout.scrollWidth}px`);
    check(layout.stage.height >= 300 && layout.stage.width >= 380, 'phone size: the view keeps most of the screen',
      `${layout.stage.width}x${layout.stage.height}`);
    check(layout.panel.top >= layout.bar.bottom - 1, 'phone size: the panel goes below the view and its controls');
    check(layout.next.bottom <= 844 && layout.next.height >= 40, 'phone size: Next is on screen and easy to tap');
    const stats = await pixelStats(browser, await canvasShot(phone.page));
    check(stats.stddev > 5 && stats.drawn > 0.02, 'phone size: the canvas is not blank', JSON.stringify(stats));
    await phone.page.locator('#next').click();
    check(/^Step 0 of/.test(await phone.page.locator('#step-label').innerText()), 'phone size: Next steps');
    await phone.page.screenshot({ path: join(artifacts, 'report-phone.png') });
  }
  checkProblems(phone.problems, '390x844');
  await phone.context.close();
} finally {
  await browser.close();
  if (scratch) rmSync(scratch, { recursive: true, force: true });
}

console.log(`# ${((Date.now() - started) / 1000).toFixed(1)} s`);
console.log(`${passed} passed, ${failed} failed`);
process.exit(failed === 0 && passed > 0 ? 0 : 1);
