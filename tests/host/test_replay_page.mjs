// The 3D replay page in a real browser: `pavise simulate --throws 20 --export`, build the page
// (host_tools/replay/build.mjs), open it in headless Debian Chromium (WebGL on SwiftShader), and require
//  (1) the page says it rendered (document.title / data-rendered after its first frame, read from --dump-dom), and
//  (2) the screenshot's 3D area is not blank: many distinct colours, a decent share of pixels away from the
//      background colour, and shield-orange pixels present.
// Then the check is shown to fail: a page built from an export with no throws fails (1), a page whose three.js is
// broken fails (1) and (2).
//
// node tests/host/test_replay_page.mjs --pavise BIN --replay host_tools/replay --work DIR [--chromium /usr/bin/chromium]
import { spawnSync } from 'node:child_process';
import { existsSync, mkdirSync, readFileSync, writeFileSync, rmSync, statSync } from 'node:fs';
import { join, resolve } from 'node:path';
import { inflateSync } from 'node:zlib';

const args = Object.fromEntries(
  process.argv.slice(2).reduce((acc, a, i, all) => (a.startsWith('--') ? [...acc, [a.slice(2), all[i + 1]]] : acc), []));
const chromium = args.chromium || '/usr/bin/chromium';
const replayDir = resolve(args.replay || 'host_tools/replay');
const work = resolve(args.work || 'replay_page_test');
let failures = 0;

function die(message) {
  console.error(`test_replay_page: ${message}`);
  process.exit(1);
}
function check(ok, what) {
  console.log(`${ok ? 'PASS' : 'FAIL'}: ${what}`);
  if (!ok) ++failures;
}

if (!args.pavise || !existsSync(args.pavise)) die(`pavise binary not found (--pavise ${args.pavise})`);
if (!existsSync(join(replayDir, 'node_modules', 'three', 'build', 'three.module.js'))) {
  die(`three.js is not installed in ${join(replayDir, 'node_modules')}: run  (cd ${replayDir} && npm ci)`);
}
if (!existsSync(chromium)) die(`${chromium} not found: apt-get install -y chromium`);
rmSync(work, { recursive: true, force: true });
mkdirSync(work, { recursive: true });

function run(cmd, argv, opts = {}) {
  const r = spawnSync(cmd, argv, { encoding: 'utf8', maxBuffer: 64 << 20, timeout: 120000, ...opts });
  if (r.error) die(`${cmd}: ${r.error.message}`);
  return r;
}

// ---- PNG (8-bit RGB/RGBA, non-interlaced: what Chromium writes) ---------------------------------------------------
function decodePng(path) {
  const buf = readFileSync(path);
  if (buf.readUInt32BE(0) !== 0x89504e47) throw new Error(`${path}: not a PNG`);
  let off = 8, width = 0, height = 0, depth = 0, type = 0, interlace = 0;
  const idat = [];
  while (off < buf.length) {
    const len = buf.readUInt32BE(off), kind = buf.toString('ascii', off + 4, off + 8), body = buf.subarray(off + 8, off + 8 + len);
    if (kind === 'IHDR') {
      width = body.readUInt32BE(0); height = body.readUInt32BE(4); depth = body[8]; type = body[9]; interlace = body[12];
    } else if (kind === 'IDAT') idat.push(body);
    else if (kind === 'IEND') break;
    off += 12 + len;
  }
  if (depth !== 8 || (type !== 2 && type !== 6) || interlace !== 0) throw new Error(`${path}: unsupported PNG (depth ${depth}, type ${type})`);
  const bpp = type === 6 ? 4 : 3, stride = width * bpp, raw = inflateSync(Buffer.concat(idat));
  const px = Buffer.alloc(height * stride);
  for (let y = 0; y < height; ++y) {
    const f = raw[y * (stride + 1)], src = raw.subarray(y * (stride + 1) + 1, (y + 1) * (stride + 1));
    for (let x = 0; x < stride; ++x) {
      const a = x >= bpp ? px[y * stride + x - bpp] : 0, b = y > 0 ? px[(y - 1) * stride + x] : 0;
      const c = x >= bpp && y > 0 ? px[(y - 1) * stride + x - bpp] : 0;
      let v = src[x];
      if (f === 1) v += a;
      else if (f === 2) v += b;
      else if (f === 3) v += (a + b) >> 1;
      else if (f === 4) { const p = a + b - c, pa = Math.abs(p - a), pb = Math.abs(p - b), pc = Math.abs(p - c); v += pa <= pb && pa <= pc ? a : pb <= pc ? b : c; }
      px[y * stride + x] = v & 255;
    }
  }
  return { width, height, bpp, px };
}

// The 3D area without the DOM overlays (text boxes on top, control bar at the bottom): rows 15 % .. 92 %.
function screenshotStats(path) {
  const { width, height, bpp, px } = decodePng(path);
  const y0 = Math.floor(height * 0.15), y1 = Math.floor(height * 0.92);
  const counts = new Map();
  let total = 0, orange = 0;
  for (let y = y0; y < y1; ++y) {
    for (let x = 0; x < width; ++x) {
      const i = (y * width + x) * bpp, r = px[i], g = px[i + 1], b = px[i + 2];
      const key = ((r >> 3) << 10) | ((g >> 3) << 5) | (b >> 3);
      counts.set(key, (counts.get(key) || 0) + 1);
      ++total;
      // The shield (#ff9f1c): lit directly, or seen through the translucent cap, it stays a warm hue (red over
      // green over blue, well apart); the cap, body, grid and background are blue-grey or grey, the object red.
      if (r > 120 && r > g && g > b && r - b > 60) ++orange;
    }
  }
  let bgKey = 0, bgCount = -1;
  for (const [k, n] of counts) if (n > bgCount) { bgKey = k; bgCount = n; }
  const br = (bgKey >> 10) << 3, bg = ((bgKey >> 5) & 31) << 3, bb = (bgKey & 31) << 3;
  let away = 0;
  for (let y = y0; y < y1; ++y) {
    for (let x = 0; x < width; ++x) {
      const i = (y * width + x) * bpp;
      if (Math.max(Math.abs(px[i] - br), Math.abs(px[i + 1] - bg), Math.abs(px[i + 2] - bb)) > 32) ++away;
    }
  }
  return { width, height, distinct: counts.size, away: away / total, orange, background: [br, bg, bb] };
}
const screenshotOk = (s) => s.distinct >= 200 && s.away >= 0.05 && s.orange >= 50;

let profile = 0;
function openPage(html, query, png) {
  const r = run(chromium, [
    '--headless=new', '--no-sandbox', '--disable-gpu', '--use-gl=angle', '--use-angle=swiftshader',
    '--enable-unsafe-swiftshader', '--no-first-run', '--mute-audio', `--user-data-dir=${join(work, `profile${profile++}`)}`,
    '--window-size=1280,800', '--virtual-time-budget=5000', `--screenshot=${png}`, '--dump-dom',
    `file://${html}${query}`]);
  const title = (/<title>([^<]*)<\/title>/.exec(r.stdout) || [])[1] || '';
  const body = (/<body([^>]*)>/.exec(r.stdout) || [])[1] || '';
  return { title, rendered: /data-rendered="1"/.test(body), error: (/data-error="([^"]*)"/.exec(body) || [])[1],
           png: existsSync(png) ? png : null, status: r.status, stderr: r.stderr };
}
const pageOk = (p, throws) => p.rendered && !p.error && p.title === `pavise replay: rendered ${throws} throws`;

function build(exportPath, html) {
  const r = run(process.execPath, [join(replayDir, 'build.mjs'), exportPath, html]);
  if (r.status !== 0) die(`build.mjs failed:\n${r.stdout}${r.stderr}`);
  process.stdout.write(r.stdout);
}

// ---- the export ---------------------------------------------------------------------------------------------------
const exportPath = join(work, 'replay.json');
const sim = run(args.pavise, ['simulate', '--throws', '20', '--export', exportPath]);
if (sim.status !== 0) die(`pavise simulate failed (${sim.status}):\n${sim.stdout}${sim.stderr}`);
const doc = JSON.parse(readFileSync(exportPath, 'utf8'));
check(doc.schema === 'pavise-replay' && doc.version === 1, 'export: schema pavise-replay, version 1');
check(Array.isArray(doc.throws) && doc.throws.length > 0, `export: ${doc.throws.length} throws`);
check(doc.robot && doc.robot.shield_radius > 0 && doc.robot.body.length > 0 && doc.surface && doc.surface.radius > 0,
      'export: robot body, shield radius, surface');
const t0 = doc.throws[0];
check(doc.throws.every((t) => t.object.length > 1 && t.arm.length > 1 && t.arm.length === t.shield.length &&
                                t.arm.every((s) => s.length === 27)), 'export: object and arm samples in every throw');
check(doc.throws.every((t) => Math.abs((t.arm.length - 1) * t.dt - t.execution_time) <= t.dt + 1e-9 &&
                                t.object.length * t.dt >= Math.max(t.arrival_time, t.execution_time)),
      'export: arm samples span [0, execution_time], the flight past max(arrival, execution)');
// The last arm sample is the goal pose, the object sample at the arrival time is the landing point.
const last = t0.shield[t0.shield.length - 1];
check(Math.hypot(last[0] - t0.goal.p[0], last[1] - t0.goal.p[1], last[2] - t0.goal.p[2]) < 1e-3,
      'export: the shield ends at the goal pose');
// p(t) = p0 + v0 t - g/2 t^2 e_z: at the arrival time it is the landing point, and every sample k lies on it at k dt.
const flight = (t, s) => t.throw.p0.map((p, i) => p + t.throw.v0[i] * s - (i === 2 ? 0.5 * doc.gravity * s * s : 0));
const gap = (a, b) => Math.hypot(a[0] - b[0], a[1] - b[1], a[2] - b[2]);
check(doc.throws.every((t) => gap(flight(t, t.arrival_time), t.landing.p) < 1e-3),
      'export: the flight reaches the landing point at the arrival time');
check(doc.throws.every((t) => t.object.every((o, k) => gap(o, flight(t, k * t.dt)) < 1e-4)),
      'export: object samples on the parabola every dt');
const perThrow = statSync(exportPath).size / doc.throws.length;
check(3 * perThrow < 2e6, `export: ${(perThrow / 1e3).toFixed(0)} kB per throw (3 throws < 2 MB)`);

// ---- the page -------------------------------------------------------------------------------------------------------
const html = join(work, 'replay.html');
build(exportPath, html);
const tShot = Math.min(t0.arrival_time, t0.execution_time) * 0.8;
const good = openPage(html, `?throw=0&t=${tShot.toFixed(3)}`, join(work, 'replay.png'));
check(pageOk(good, doc.throws.length), `page reports rendering: title "${good.title}", rendered ${good.rendered}` +
      (good.error ? `, error ${good.error}` : ''));
if (!good.png) die(`no screenshot (chromium exit ${good.status}):\n${good.stderr}`);
const gs = screenshotStats(good.png);
check(screenshotOk(gs), `screenshot ${good.png} (${gs.width}x${gs.height}) not blank: ${gs.distinct} colours, ` +
      `${(100 * gs.away).toFixed(1)} % off the background ${gs.background}, ${gs.orange} shield pixels`);

// ---- the check fails where it must ------------------------------------------------------------------------------
const emptyExport = join(work, 'empty.json');
writeFileSync(emptyExport, JSON.stringify({ ...doc, throws: [] }));
const emptyHtml = join(work, 'empty.html');
build(emptyExport, emptyHtml);
const empty = openPage(emptyHtml, '', join(work, 'empty.png'));
check(!pageOk(empty, 0) && !pageOk(empty, doc.throws.length), `negative: no throws is rejected (title "${empty.title}")`);

const brokenHtml = join(work, 'broken.html');
const broken3 = `data:text/javascript;base64,${Buffer.from("throw new Error('three.js missing');").toString('base64')}`;
const pageText = readFileSync(html, 'utf8');
const mapStart = pageText.indexOf('{"imports":{"three":"') + '{"imports":{"three":"'.length;
if (mapStart < 30) die('cannot find the import map in the built page');
writeFileSync(brokenHtml, pageText.slice(0, mapStart) + broken3 + pageText.slice(pageText.indexOf('"', mapStart)));
const broken = openPage(brokenHtml, `?throw=0&t=${tShot.toFixed(3)}`, join(work, 'broken.png'));
const bs = broken.png ? screenshotStats(broken.png) : null;
check(!pageOk(broken, doc.throws.length), `negative: broken script is rejected by the page check (title "${broken.title}")`);
check(bs !== null && !screenshotOk(bs), `negative: broken script is rejected by the screenshot check` +
      (bs ? ` (${bs.distinct} colours, ${(100 * bs.away).toFixed(1)} % off the background, ${bs.orange} shield pixels)` : ''));

if (failures > 0) die(`${failures} check(s) failed`);
console.log('test_replay_page: all checks passed');
