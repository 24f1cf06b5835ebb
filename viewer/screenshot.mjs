// A screenshot of a report page: node screenshot.mjs REPORT.html OUT.png [WIDTHxHEIGHT]
// (`make demo` writes out/demo/report.png with it).
import { resolve } from 'node:path';
import { pathToFileURL } from 'node:url';

import { launchChromium, openReport, waitForViewer } from './chromium.mjs';

const [input, output, size = '1280x800'] = process.argv.slice(2);
if (!input || !output || !/^\d+x\d+$/.test(size)) {
  console.error('usage: node screenshot.mjs REPORT.html OUT.png [WIDTHxHEIGHT]');
  process.exit(2);
}
const [width, height] = size.split('x').map(Number);
const browser = await launchChromium();
try {
  const { page, loaded } = await openReport(browser, pathToFileURL(resolve(input)).href, { width, height });
  await loaded;
  await waitForViewer(page);
  await page.screenshot({ path: output });
  console.log(`screenshot: ${output} (${width}x${height})`);
} finally {
  await browser.close();
}
