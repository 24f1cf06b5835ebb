// Builds the report page's template: three.js and src/ bundled by esbuild into one script,
// inlined with the style sheet into index.html. The result is one HTML file that loads nothing
// else; ropenet (src/report/viewer.cpp) replaces its data placeholder with a run's JSON.
//   node build.mjs [OUT.html]     (default: dist/report-template.html)
import { build } from 'esbuild';
import { mkdir, readFile, writeFile } from 'node:fs/promises';
import { dirname, join } from 'node:path';
import { fileURLToPath } from 'node:url';

const here = dirname(fileURLToPath(import.meta.url));
const out = process.argv[2] ?? join(here, 'dist', 'report-template.html');
export const DATA_PLACEHOLDER = '/*ROPENET_DATA*/';

function fail(message) {
  console.error(`viewer/build.mjs: ${message}`);
  process.exit(1);
}

const common = { bundle: true, minify: true, write: false, logLevel: 'warning', absWorkingDir: here };
const js = (await build({
  ...common,
  entryPoints: [join(here, 'src', 'main.js')],
  format: 'iife',
  target: ['es2020'],
  legalComments: 'eof',  // three.js's MIT notice stays in the page
})).outputFiles[0].text;
const css = (await build({ ...common, entryPoints: [join(here, 'src', 'style.css')] })).outputFiles[0].text;

// The script is inlined in <script>: it must not hold a sequence that ends or escapes the
// element, and the data placeholder must appear once, in the data element only.
if (/<\/script/i.test(js) || js.includes('<!--')) fail('the bundle holds "</script" or "<!--"');
if (js.includes(DATA_PLACEHOLDER) || css.includes(DATA_PLACEHOLDER)) fail('the bundle holds the data placeholder');
if (/<\/style/i.test(css)) fail('the style sheet holds "</style"');

const template = await readFile(join(here, 'index.html'), 'utf8');
const parts = template.split(/\/\*ROPENET_(CSS|JS)\*\//);
if (parts.length !== 5) fail('index.html must hold /*ROPENET_CSS*/ and /*ROPENET_JS*/ once each');
// split() keeps the captured names at odd indices: text, name, text, name, text.
const fill = { CSS: css.trim(), JS: js.trim() };
const html = parts.map((p, i) => (i % 2 ? fill[p] : p)).join('');
if (html.split(DATA_PLACEHOLDER).length !== 2) fail('the page must hold the data placeholder exactly once');

await mkdir(dirname(out), { recursive: true });
await writeFile(out, html);
console.log(`viewer: ${out} (${html.length} bytes)`);
