// Builds the static page: copies src/ and plotly (from node_modules, no CDN)
// into the output folder, bundles CodeMirror (vendor-src/codemirror.js) and
// three.js (vendor-src/three.js) into vendor/codemirror.js and vendor/three.js
// with esbuild, and gathers the submit form's examples from the repository's
// examples/ into examples/index.json.
// It also writes report.html, the template of a job's report file (reportTemplate).
//   node build.mjs [--out DIR] [--examples DIR]
import fs from 'node:fs';
import path from 'node:path';
import { fileURLToPath } from 'node:url';

const here = path.dirname(fileURLToPath(import.meta.url));
const arg = (name, def) => {
  const i = process.argv.indexOf(name);
  return i > 0 && process.argv[i + 1] ? path.resolve(process.argv[i + 1]) : def;
};
const out = arg('--out', path.join(here, 'dist'));
const examplesDir = arg('--examples', path.join(here, '..', 'examples'));

const plotly = path.join(here, 'node_modules', 'plotly.js-dist-min', 'plotly.min.js');
for (const need of [plotly, ...['esbuild', 'three'].map((p) => path.join(here, 'node_modules', p, 'package.json'))]) {
  if (!fs.existsSync(need)) {
    console.error(`build.mjs: ${need} is missing: run \`npm ci\` in ${here} first`);
    process.exit(1);
  }
}
const esbuild = await import('esbuild');

// Written next to the final folder, then swapped in: a failed build leaves the old page.
const tmp = `${out}.tmp-${process.pid}`;
fs.rmSync(tmp, { recursive: true, force: true });
fs.cpSync(path.join(here, 'src'), tmp, { recursive: true });
fs.mkdirSync(path.join(tmp, 'vendor'), { recursive: true });
fs.copyFileSync(plotly, path.join(tmp, 'vendor', 'plotly.min.js'));
fs.copyFileSync(path.join(here, 'node_modules', 'plotly.js-dist-min', 'LICENSE'), path.join(tmp, 'vendor', 'plotly.LICENSE'));

// Each vendor-src/NAME.js becomes one minified ES module vendor/NAME.js, with
// the licences of the packages in it in vendor/NAME.LICENSE: CodeMirror and its
// lezer parts (the Submit editor), three.js (the 3-D robot view, loaded only for
// a spatial robot).
for (const name of ['codemirror', 'three']) {
  const built = await esbuild.build({
    entryPoints: [path.join(here, 'vendor-src', `${name}.js`)], outfile: path.join(tmp, 'vendor', `${name}.js`),
    bundle: true, format: 'esm', minify: true, target: 'es2020', metafile: true, logLevel: 'warning', legalComments: 'none',
  });
  const packages = [...new Set(Object.keys(built.metafile.inputs).map((f) => /node_modules\/((?:@[^/]+\/)?[^/]+)\//.exec(f)?.[1]).filter(Boolean))].sort();
  fs.writeFileSync(path.join(tmp, 'vendor', `${name}.LICENSE`), packages.map((p) => {
    const dir = path.join(here, 'node_modules', p);
    const lic = fs.readdirSync(dir).find((f) => /^licen[cs]e/i.test(f));
    const { version } = JSON.parse(fs.readFileSync(path.join(dir, 'package.json'), 'utf8'));
    return `${p} ${version}\n\n${lic ? fs.readFileSync(path.join(dir, lic), 'utf8').trim() : 'MIT (no licence file in the package)'}\n`;
  }).join('\n----\n\n'));
}

// A spec that names a file (scenario_file, campaign_file, urdf_file) gets it inlined:
// the server refuses paths over HTTP.
function inline(doc, dir) {
  if (Array.isArray(doc)) return doc.map((d) => inline(d, dir));
  if (!doc || typeof doc !== 'object') return doc;
  const outDoc = {};
  for (const [k, v] of Object.entries(doc)) {
    const m = /^(.*)_file$/.exec(k);
    if (m && typeof v === 'string') {
      const file = path.resolve(dir, v);
      // urdf_file names XML: the scenario carries its text under "urdf".
      outDoc[m[1]] = m[1] === 'urdf' ? fs.readFileSync(file, 'utf8')
        : inline(JSON.parse(fs.readFileSync(file, 'utf8')), path.dirname(file));
    } else outDoc[k] = inline(v, dir);
  }
  return outDoc;
}

const wanted = [
  { id: 'paper-healthy', title: 'Paper scenario: healthy', kind: 'simulate', files: ['paper/healthy.json'] },
  { id: 'paper-fault1', title: 'Paper scenario: fault 1', kind: 'simulate', files: ['paper/fault1.json'] },
  { id: 'paper-fault2', title: 'Paper scenario: fault 2', kind: 'simulate', files: ['paper/fault2.json'] },
  { id: 'urdf-arm7', title: 'Spatial robot: 7-joint arm on a spacecraft, two faults', kind: 'simulate', files: ['robots/arm7_fault.json'] },
  { id: 'urdf-dual-arm', title: 'Spatial robot: two arms on one spacecraft', kind: 'simulate', files: ['robots/dual_arm_fault.json'] },
  { id: 'mc-paper-robustness', title: 'Campaign: paper robustness', kind: 'montecarlo', files: ['mc/paper-robustness.json'] },
  // The optimizer's own example when it exists; else the page's copy of issue 4's spec.
  { id: 'tune-aftc', title: 'Tuning: AFTC gains', kind: 'tune', files: ['tune/aftc-paper.json', path.join(here, 'examples', 'aftc-tune.json')] },
  { id: 'compare-paper', title: 'Comparison: the four laws tuned on equal budgets', kind: 'compare', files: ['compare/paper-controllers.json'] },
  { id: 'falsify-aftc', title: 'Worst case: AFTC under faults and disturbances', kind: 'falsify', files: ['falsify/aftc-faults.json'] },
  { id: 'tune-aftc-robust', title: 'Tuning: AFTC with adversarial rounds', kind: 'tune', files: ['tune/aftc-robust.json'] },
];
const examples = [];
for (const w of wanted) {
  const file = w.files.map((f) => path.resolve(examplesDir, f)).find((f) => fs.existsSync(f));
  if (!file) {
    console.warn(`build.mjs: no example for ${w.id} (looked for ${w.files.join(', ')})`);
    continue;
  }
  const spec = inline(JSON.parse(fs.readFileSync(file, 'utf8')), path.dirname(file));
  delete spec.$schema;  // a path into the build folder: the page's editor has the server's schema
  examples.push({ id: w.id, title: w.title, kind: w.kind, source: path.relative(path.join(here, '..'), file), spec });
}
fs.mkdirSync(path.join(tmp, 'examples'), { recursive: true });
fs.writeFileSync(path.join(tmp, 'report.html'), await reportTemplate());
fs.writeFileSync(path.join(tmp, 'examples', 'index.json'), JSON.stringify(examples, null, 2) + '\n');

fs.rmSync(out, { recursive: true, force: true });
fs.renameSync(tmp, out);
console.log(`build.mjs: page in ${out} (${examples.length} examples)`);

// The report template (src/report.html): one HTML file with the page's CSS,
// plotly and the page's own view modules inlined, the views bundled from
// js/report-main.js with every './api.js' bound to js/report-api.js (which
// answers from the data the C++ report writer puts in the
// <script id="ftclab-report-data"> element, server/report.hpp). Nothing in it
// is fetched, so the file opens offline.
async function reportTemplate() {
  const js = path.join(here, 'src', 'js');
  const bindings = {
    name: 'report-bindings',
    setup(b) {
      b.onResolve({ filter: /^\.\/api\.js$/ }, (args) => (path.basename(args.importer) === 'report-api.js' ? undefined : { path: path.join(js, 'report-api.js') }));
      // The page's vendor/NAME.js bundles, built from vendor-src/NAME.js (above).
      b.onResolve({ filter: /^\.\.\/vendor\/[a-z0-9-]+\.js$/ }, (args) => ({ path: path.join(here, 'vendor-src', path.basename(args.path)) }));
    },
  };
  const built = await esbuild.build({
    entryPoints: [path.join(js, 'report-main.js')], bundle: true, format: 'iife', minify: true, target: 'es2020',
    write: false, plugins: [bindings], logLevel: 'warning', legalComments: 'none',
  });
  // Inline text must not close its element early.
  const inline = (text, tag, what) => {
    const safe = text.replace(/<\/(script|style)/gi, '<\\/$1');
    if (/<!--/.test(safe)) throw new Error(`build.mjs: ${what} holds "<!--", which a <script> element cannot hold inline`);
    return `<${tag}>${safe}</${tag}>`;
  };
  const parts = {
    'report:style': inline(fs.readFileSync(path.join(here, 'src', 'style.css'), 'utf8'), 'style', 'style.css'),
    'report:plotly': inline(fs.readFileSync(plotly, 'utf8'), 'script', 'plotly.min.js'),
    'report:script': inline(built.outputFiles[0].text, 'script', 'the report bundle'),
  };
  let html = fs.readFileSync(path.join(here, 'src', 'report.html'), 'utf8');
  for (const [marker, text] of Object.entries(parts)) {
    const tag = `<!-- ${marker} -->`;
    if (html.split(tag).length !== 2) throw new Error(`build.mjs: src/report.html must hold ${tag} once`);
    html = html.replace(tag, () => text);
  }
  // The C++ writer fills this element: it must be there exactly once.
  const slot = '<script id="ftclab-report-data" type="application/json">null</script>';
  if (html.split(slot).length !== 2) throw new Error(`build.mjs: the report template must hold ${slot} exactly once`);
  return html;
}
