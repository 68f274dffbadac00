// Builds the self-contained replay page: node host_tools/replay/build.mjs EXPORT.json OUT.html
// EXPORT.json comes from `pavise simulate --export EXPORT.json`. The page inlines three.js (the module build from
// node_modules, as data: URLs behind an import map) and the export, so it opens from disk with no network.
import { readFileSync, writeFileSync, existsSync } from 'node:fs';
import { dirname, join } from 'node:path';
import { fileURLToPath } from 'node:url';

const here = dirname(fileURLToPath(import.meta.url));

function fail(message) {
  console.error(`replay build: ${message}`);
  process.exit(1);
}

const [exportPath, outPath] = process.argv.slice(2);
if (!exportPath || !outPath) fail('usage: node build.mjs EXPORT.json OUT.html');

const threeDir = join(here, 'node_modules', 'three', 'build');
const threeModulePath = join(threeDir, 'three.module.js');
const threeCorePath = join(threeDir, 'three.core.js');
if (!existsSync(threeModulePath) || !existsSync(threeCorePath)) {
  fail(`three.js not found in ${join(here, 'node_modules')}; run: (cd ${here} && npm ci)`);
}

let doc;
try {
  doc = JSON.parse(readFileSync(exportPath, 'utf8'));
} catch (e) {
  fail(`cannot read ${exportPath}: ${e.message}`);
}
if (doc.schema !== 'pavise-replay' || doc.version !== 1) {
  fail(`${exportPath} is not a pavise-replay version 1 file (schema ${doc.schema}, version ${doc.version})`);
}

// three.module.js imports its core by a relative path, which cannot resolve against a data: URL: name it "three/core"
// and map that too.
const threeModule = readFileSync(threeModulePath, 'utf8');
const relImport = /(['"])\.\/three\.core\.js\1/g;
if (!relImport.test(threeModule)) fail('three.module.js no longer imports ./three.core.js: update build.mjs');
const patchedModule = threeModule.replace(relImport, "'three/core'");
const dataUrl = (text) => `data:text/javascript;base64,${Buffer.from(text, 'utf8').toString('base64')}`;
const importMap = {
  imports: {
    three: dataUrl(patchedModule),
    'three/core': dataUrl(readFileSync(threeCorePath, 'utf8')),
  },
};

// JSON inside <script type="application/json">: only "</" (or "<!--") could end or confuse the element.
const safeJson = (value) => JSON.stringify(value).replace(/</g, '\\u003c');

const template = readFileSync(join(here, 'page.html'), 'utf8');
const app = readFileSync(join(here, 'replay.js'), 'utf8');
if (/<\/script/i.test(app)) fail('replay.js must not contain "</script"');
const threeVersion = JSON.parse(readFileSync(join(here, 'node_modules', 'three', 'package.json'), 'utf8')).version;

const parts = { IMPORTMAP: safeJson(importMap), REPLAY_DATA: safeJson(doc), APP: app, THREE_VERSION: threeVersion };
let html = template;
for (const [key, value] of Object.entries(parts)) {
  const marker = `/*@${key}@*/`;
  if (!html.includes(marker)) fail(`page.html lacks the marker ${marker}`);
  html = html.replace(marker, () => value);  // a function: no $-patterns in the replacement
}
writeFileSync(outPath, html);
const throws = Array.isArray(doc.throws) ? doc.throws.length : 0;
console.log(`replay page: ${outPath} (${(html.length / 1e6).toFixed(2)} MB, ${throws} throws, three ${threeVersion})`);
