// The 3D replay page in a real browser: `pavise simulate --throws 20 --export`, build the page
// (host_tools/replay/build.mjs), open it in headless Debian Chromium (WebGL on SwiftShader), and require
//  (1) the page says it rendered (document.title / data-rendered after its first frame, read from --dump-dom), and
//  (2) the screenshot's 3D area is not blank: many distinct colours, a decent share of pixels away from the
//      background colour, and shield-orange pixels present.
// Then the check is shown to fail: a page built from an export with no throws fails (1), a page whose three.js is
// broken fails (1) and (2). Last, a closed-loop export (`pavise simulate --perception stereo --export`): its data
// (estimates, replans, executed chain, true path) and the page's moving landing marker.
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
  return { title, body, rendered: /data-rendered="1"/.test(body), error: (/data-error="([^"]*)"/.exec(body) || [])[1],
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
// p(t) = p0 + v0 t - g/2 t^2 e_z: at the landing time it is the landing point (the arrival time is the crossing of
// the goal's disc plane, a few ms off it for a shield-centre offset), and every sample k lies on it at k dt.
const flight = (t, s) => t.throw.p0.map((p, i) => p + t.throw.v0[i] * s - (i === 2 ? 0.5 * doc.gravity * s * s : 0));
const gap = (a, b) => Math.hypot(a[0] - b[0], a[1] - b[1], a[2] - b[2]);
check(doc.throws.every((t) => t.landing === null || gap(flight(t, t.landing.t), t.landing.p) < 1e-3),
      'export: the flight reaches the landing point at the landing time');
check(doc.throws.every((t) => t.landing === null || (t.offset === 0 ? t.arrival_time === t.landing.t
                                                                    : Math.abs(t.arrival_time - t.landing.t) < 0.05)),
      'export: a centred goal arrives by the landing time, an offset one within 50 ms of it');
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

// ---- a closed-loop (stereo) export: the blocker's replanned throws ----------------------------------------------
// The data the page embeds (read back from the built HTML) is checked against the stereo export and against the
// throw's own physics; then the page, opened at two instants, must draw the predicted landing of the latest update
// (computed here from the estimates, independently of replay.js) and count the replans passed.
const stereoExport = join(work, 'stereo.json');
const ssim = run(args.pavise, ['simulate', '--perception', 'stereo', '--throws', '6', '--detection-range', '30',
                               '--quiet', '--export', stereoExport, '--export-throws', '2']);
if (ssim.status !== 0) die(`pavise simulate --perception stereo failed (${ssim.status}):\n${ssim.stdout}${ssim.stderr}`);
const stereoHtml = join(work, 'stereo.html');
build(stereoExport, stereoHtml);
const embedded = /<script type="application\/json" id="replay-data">([\s\S]*?)<\/script>/.exec(readFileSync(stereoHtml, 'utf8'));
if (!embedded) die('cannot find the replay data in the stereo page');
const sdoc = JSON.parse(embedded[1]);
check(JSON.stringify(sdoc) === JSON.stringify(JSON.parse(readFileSync(stereoExport, 'utf8'))),
      'stereo page: embeds the export unchanged');
check(sdoc.schema === 'pavise-replay' && sdoc.version === 1 && sdoc.throws.length === 2,
      `stereo export: ${sdoc.throws.length} throws (--export-throws 2)`);
const increasing = (a) => a.every((x, k) => k === 0 || x > a[k - 1]);
const near = (a, b, tol) => a.length === b.length && a.every((x, k) => Math.abs(x - b[k]) <= tol);
for (const [n, st] of sdoc.throws.entries()) {
  const tag = `stereo throw ${n} (#${st.index})`;
  const home = sdoc.tables[st.table].home;
  check(st.perception === 'stereo' && st.policy === 'blocker' && st.replans.length >= 1 &&
        st.motions.length === st.replans.length + 1 && st.motions[0].kind === 'plan' &&
        st.motions.slice(1).every((m) => m.kind === 'transition'),
        `${tag}: ${st.replans.length} replans, ${st.motions.length} motions (one plan, then transitions)`);
  const et = st.estimates.map((e) => e.t), rt = st.replans.map((r) => r.t), mt = st.motions.map((m) => m.start);
  check(st.estimates.length > 10 && increasing(et) && increasing(rt) && increasing(mt) &&
        st.replans.every((r, k) => r.k === k + 1 && et.includes(r.t)) && et[0] >= st.detection_time &&
        rt[rt.length - 1] < st.arrival_time,
        `${tag}: ${st.estimates.length} estimates and the replans at increasing update times within the flight`);
  check(st.estimates.every((e) => e.p.length === 3 && e.axes.length === 6 && e.std >= 0 && e.sigma >= e.std - 1e-5 &&
        Math.abs(Math.hypot(e.axes[0], e.axes[1], e.axes[2]) - e.std) < 2e-5),
        `${tag}: each estimate has a point, its ellipse axes, std <= sqrt(trace)`);
  // The predicted landing lies on the surface's sphere and moves over the throw.
  const c = sdoc.tables[st.table].surface.centre, R = sdoc.tables[st.table].surface.radius;
  check(st.estimates.every((e) => Math.abs(gap(e.p, c) - R) < 1e-3), `${tag}: predicted landings on the sphere`);
  const moved = Math.max(...st.estimates.map((e) => gap(e.p, st.estimates[0].p)));
  check(moved > 0.04, `${tag}: the predicted landing moves ${(100 * moved).toFixed(1)} cm over the throw`);
  // The executed chain: home at rest until the first motion, every dt to execution_time, the goal changing course.
  check(st.arm.length === st.joints.length && st.arm.length === st.shield.length && st.joints.every((q) => q.length === 7) &&
        Math.abs((st.arm.length - 1) * st.dt - st.execution_time) <= st.dt + 1e-9,
        `${tag}: ${st.arm.length} executed samples every ${st.dt} s over [0, ${st.execution_time}] s`);
  const atHome = st.joints.filter((q, k) => k * st.dt < mt[0] - 1e-9);
  check(atHome.length > 0 && atHome.every((q) => near(q, home.joints, 1e-6)) &&
        st.arm.slice(0, atHome.length).every((o) => near(o, home.origins, 1e-4)),
        `${tag}: at home for the ${atHome.length} samples before the first motion (t = ${mt[0]} s)`);
  const g = st.motions.map((m) => m.goal.p), course = Math.max(...g.map((p) => gap(p, g[0])));
  check(course > 0.05 && gap(st.shield[st.shield.length - 1], st.goal.p) < 1e-3 &&
        gap(st.motions[st.motions.length - 1].goal.p, st.goal.p) < 1e-3,
        `${tag}: the shield changes course (goals up to ${(100 * course).toFixed(1)} cm apart), ends at the last goal`);
  check(st.object.every((o, k) => gap(o, flight(st, k * st.dt)) < 1e-4) &&
        gap(flight(st, st.arrival_time), st.landing.p) < 1e-3, `${tag}: the true path on the parabola to the true landing`);
}
const st0 = sdoc.throws[0];
const tEarly = st0.estimates[0].t, tLate = st0.replans[st0.replans.length - 1].t + 1e-3;
const expected = (time) => st0.estimates.filter((e) => e.t <= time).pop().p.join(',');
const early = openPage(stereoHtml, `?throw=0&t=${tEarly}`, join(work, 'stereo_early.png'));
const late = openPage(stereoHtml, `?throw=0&t=${tLate}`, join(work, 'stereo_late.png'));
const attr = (p, name) => (new RegExp(`data-${name}="([^"]*)"`).exec(p.body) || [])[1];
check(pageOk(early, sdoc.throws.length) && pageOk(late, sdoc.throws.length),
      `stereo page reports rendering (titles "${early.title}", "${late.title}")`);
check(attr(early, 'predicted') === expected(tEarly) && attr(late, 'predicted') === expected(tLate) &&
      attr(early, 'predicted') !== attr(late, 'predicted'),
      `stereo page: the landing marker moves (${attr(early, 'predicted')} at ${tEarly} s, ` +
      `${attr(late, 'predicted')} at ${tLate.toFixed(3)} s)`);
check(attr(early, 'replans-shown') === String(st0.replans.filter((r) => r.t <= tEarly).length) &&
      attr(late, 'replans-shown') === String(st0.replans.length),
      `stereo page: replans passed ${attr(early, 'replans-shown')} then ${attr(late, 'replans-shown')}`);
const ls = late.png ? screenshotStats(late.png) : null;
check(ls !== null && screenshotOk(ls), `stereo screenshot not blank` +
      (ls ? ` (${ls.distinct} colours, ${ls.orange} shield pixels)` : ''));

// ---- both arms: a two-arm table on the full arc, where some plans are the left arm's -------------------------------
// The export names the arm that moves and the other arm at rest; on a two-arm table the left arm's motion starts at
// the mirror image of the home and the right arm rests at the home, and the right arm's starts at the home with the
// left arm resting at its mirror image (computed here from the table's home, independently of the export's code).
// The page, opened on a left plan, must draw the moving figure on the left and the resting one at the home.
const twoExport = join(work, 'two_arms.json');
const tsim = run(args.pavise, ['simulate', '--table', 'home_opt', '--arc', 'full', '--throws', '20', '--no-baselines',
                               '--quiet', '--export', twoExport, '--export-throws', '20']);
if (tsim.status !== 0) die(`pavise simulate --arc full failed (${tsim.status}):\n${tsim.stdout}${tsim.stderr}`);
const tdoc = JSON.parse(readFileSync(twoExport, 'utf8'));
const optHome = tdoc.tables.home_opt.home.origins;
const mirrorOrigins = (o) => o.map((x, k) => (k % 3 === 1 ? -x : x));
const lefts = tdoc.throws.filter((t) => t.arm_side === 'left'), rights = tdoc.throws.filter((t) => t.arm_side === 'right');
check(lefts.length > 0 && rights.length > 0 && lefts.length + rights.length === tdoc.throws.length,
      `two arms: ${lefts.length} left and ${rights.length} right plans of ${tdoc.throws.length} on home_opt, full arc`);
check(tdoc.tables.home_opt.serves_both_arms === true && tdoc.tables.home_opt.other_arm.kind === 'mirrored_home' &&
      near(tdoc.tables.home_opt.other_arm.origins, mirrorOrigins(optHome), 2e-5) && tdoc.tables.home_opt.other_arm.shield,
      'two arms: the table\'s world holds the left arm at the home\'s mirror image, with its shield');
check(lefts.every((t) => t.resting_arm.side === 'right' && near(t.resting_arm.origins, optHome, 2e-5) &&
                         t.resting_arm.shield && near(t.resting_arm.shield.p, tdoc.tables.home_opt.home.shield.p, 2e-5) &&
                         near(t.arm[0], mirrorOrigins(optHome), 2e-5) && t.arm.every((o) => o[1] > 0) &&
                         t.landing.p[1] > -0.05),
      'two arms: a left plan starts at the mirrored home (shoulder at y > 0), the right arm rests at the home');
check(rights.every((t) => t.resting_arm.side === 'left' && near(t.resting_arm.origins, mirrorOrigins(optHome), 2e-5) &&
                          near(t.arm[0], optHome, 2e-5) && t.arm.every((o) => o[1] < 0)),
      'two arms: a right plan starts at the home, the left arm rests at its mirror image');
const twoHtml = join(work, 'two_arms.html');
build(twoExport, twoHtml);
const li = tdoc.throws.indexOf(lefts[0]), lt = lefts[0];
const tLeft = Math.min(lt.arrival_time, lt.execution_time) * 0.8;
const lp = openPage(twoHtml, `?throw=${li}&t=${tLeft.toFixed(3)}`, join(work, 'two_arms_left.png'));
const nums = (p, name) => (attr(p, name) || '').split(',').filter((x) => x !== '').map(Number);
const drawn = nums(lp, 'arm-origins'), resting = nums(lp, 'resting-origins');
check(pageOk(lp, tdoc.throws.length) && attr(lp, 'arm') === 'left' && attr(lp, 'resting') === 'right+shield',
      `two-arm page on a left plan: data-arm "${attr(lp, 'arm')}", data-resting "${attr(lp, 'resting')}"`);
check(drawn.length === 27 && drawn[1] > 0 && resting.length === 27 && near(resting, optHome, 1e-9),
      `two-arm page: the moving arm's shoulder at y = ${drawn[1]} (left), the resting arm at the home`);
const lps = lp.png ? screenshotStats(lp.png) : null;
check(lps !== null && screenshotOk(lps), `two-arm screenshot not blank` +
      (lps ? ` (${lps.distinct} colours, ${lps.orange} shield pixels)` : ''));

if (failures > 0) die(`${failures} check(s) failed`);
console.log('test_replay_page: all checks passed');
