// The viewer as a person uses it: plan two suite scenarios (one with a Monte Carlo), write their
// pages with `corridor view`, open each from disk in headless Chromium (Debian's, driven by
// playwright-core; never a downloaded browser) with the network off, and check that
//  - nothing goes wrong: no console error, no page error, no failed request, no request that is
//    not the page itself (file:, data:, blob:);
//  - the picture is not blank (variance of the canvas's pixels);
//  - switching a layer off in the layer panel changes the picture, and back restores it;
//  - moving the time slider moves the vehicle (by the plan's own positions) and the picture;
//  - the numbers panel shows the plan's cost.
// Screenshots go to --out. Exit 0 passed, 1 failed, 77 skipped (no chromium: ctest SKIP).
//
//   node browser_test.mjs --corridor BIN --modules DIR --source REPO --out DIR [--chromium PATH]
import { execFileSync } from 'node:child_process';
import { existsSync, mkdirSync, mkdtempSync, readFileSync, rmSync } from 'node:fs';
import { createRequire } from 'node:module';
import { tmpdir } from 'node:os';
import { join, resolve } from 'node:path';
import { pathToFileURL } from 'node:url';

const args = process.argv.slice(2);
const option = (name, fallback) => {
  const at = args.indexOf(name);
  if (at >= 0 && at + 1 < args.length) return args[at + 1];
  if (fallback !== undefined) return fallback;
  console.error(`browser_test: missing ${name}`);
  process.exit(2);
};
const corridor = option('--corridor');
const modules = option('--modules');
const source = option('--source');
const out = option('--out');
const chromiumPath = option('--chromium', process.env.CORRIDOR_CHROMIUM || '/usr/bin/chromium');

if (Number(process.versions.node.split('.')[0]) < 20) {
  console.log(`view_browser: skipped: playwright-core needs Node >= 20, this is ${process.version}`);
  process.exit(77);
}
if (!existsSync(chromiumPath)) {
  console.log(`view_browser: skipped: no Chromium at ${chromiumPath} (Debian package chromium; ` +
    'scripts/install-deps.sh installs it)');
  process.exit(77);
}
const require = createRequire(join(resolve(modules), 'noop.js'));
const { chromium } = require('playwright-core');

mkdirSync(out, { recursive: true });
const work = mkdtempSync(join(tmpdir(), 'corridor-view-'));
const failures = [];
const check = (ok, what) => {
  console.log(`${ok ? 'ok  ' : 'FAIL'} ${what}`);
  if (!ok) failures.push(what);
};

function run(...argv) {
  return execFileSync(corridor, argv, { encoding: 'utf8', stdio: ['ignore', 'pipe', 'pipe'] });
}

// Pages from two suite scenarios: the wall (wall following along a building) with a Monte Carlo
// of its plan, and the canyon (GPS denied between two buildings).
const pages = [];
for (const name of ['wall', 'canyon']) {
  const scenario = join(source, 'scenarios', `${name}.yaml`);
  const plan = join(work, `${name}.json`);
  run('plan', scenario, '--modes', 'TEST4', '-o', plan, '--quiet');
  const viewArgs = ['view', plan, '--scenario', scenario, '-o', join(work, `${name}.html`)];
  if (name === 'wall') {
    const report = join(work, `${name}-sim`);
    run('simulate', plan, '--scenario', scenario, '--runs', '40', '--trajectories', '12',
      '--json-trajectories', '12', '--no-baseline', '--threads', '1', '-o', report, '--quiet');
    viewArgs.push('--simulation', `${report}.json`);
  }
  run(...viewArgs);
  pages.push({ name, file: join(work, `${name}.html`), plan: JSON.parse(readFileSync(plan, 'utf8')),
    simulated: name === 'wall' });
}

// Headless Chromium without GPU: WebGL through SwiftShader (ANGLE's software Vulkan backend).
const userDataDir = mkdtempSync(join(tmpdir(), 'corridor-chromium-'));
const context = await chromium.launchPersistentContext(userDataDir, {
  executablePath: chromiumPath,
  headless: true,
  offline: true,
  viewport: { width: 1100, height: 700 },
  args: ['--headless', '--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run',
    '--disable-background-networking', '--disable-component-update', '--disable-sync',
    '--use-angle=swiftshader', '--enable-unsafe-swiftshader'],
});

// The canvas as grey levels at full size, kept in the page under `key`; the WebGL canvas keeps
// its drawing buffer, so it can be drawn into a 2D canvas. Returns the variance of the pixels.
async function picture(page, key) {
  // Two animation frames: the viewer renders on the next frame after a change.
  await page.evaluate(() => new Promise((done) => requestAnimationFrame(() =>
    requestAnimationFrame(done))));
  return page.evaluate((key) => {
    const source = document.querySelector('#view canvas');
    const copy = document.createElement('canvas');
    copy.width = source.width;
    copy.height = source.height;
    const g = copy.getContext('2d');
    g.drawImage(source, 0, 0);
    const rgba = g.getImageData(0, 0, copy.width, copy.height).data;
    const grey = new Float32Array(rgba.length / 4);
    let sum = 0, squares = 0;
    for (let i = 0; i < grey.length; ++i) {
      grey[i] = 0.299 * rgba[4 * i] + 0.587 * rgba[4 * i + 1] + 0.114 * rgba[4 * i + 2];
      sum += grey[i];
      squares += grey[i] * grey[i];
    }
    (window.pictures = window.pictures || {})[key] = grey;
    const mean = sum / grey.length;
    return squares / grey.length - mean * mean;
  }, key);
}
// Pixels whose grey level differs by more than 8 between two pictures.
const changed = (page, a, b) => page.evaluate(([a, b]) => {
  const x = window.pictures[a], y = window.pictures[b];
  let count = 0;
  for (let i = 0; i < x.length; ++i) if (Math.abs(x[i] - y[i]) > 8) ++count;
  return count;
}, [a, b]);

for (const { name, file, plan, simulated } of pages) {
  const page = await context.newPage();
  const problems = [];
  page.on('console', (m) => { if (m.type() === 'error') problems.push(`console error: ${m.text()}`); });
  page.on('pageerror', (e) => problems.push(`page error: ${e.message}`));
  page.on('requestfailed', (r) => problems.push(`failed request: ${r.url()}`));
  page.on('request', (r) => {
    if (!/^(file|data|blob):/.test(r.url())) problems.push(`network request: ${r.url()}`);
  });
  await page.goto(pathToFileURL(file).href);
  await page.waitForSelector('body[data-ready="1"]', { timeout: 60000 });
  const gl = await page.evaluate(() => {
    const c = document.createElement('canvas').getContext('webgl2');
    const info = c && c.getExtension('WEBGL_debug_renderer_info');
    return info ? c.getParameter(info.UNMASKED_RENDERER_WEBGL) : String(Boolean(c));
  });
  console.log(`${name}: WebGL renderer ${gl}`);

  const spread = await picture(page, 'first');
  check(spread > 50, `${name}: the canvas is not blank (pixel variance ${spread.toFixed(1)})`);
  await page.screenshot({ path: join(out, `${name}.png`) });

  const layers = await page.evaluate(() => window.corridorViewer.layers());
  const names = layers.map((l) => l.name);
  for (const expected of ['buildings', 'smoothed', 'raw', 'corridor', 'augmented', 'gps_denied',
    'availability', 'vehicle']) {
    check(names.includes(expected), `${name}: layer '${expected}' in the panel`);
  }
  if (simulated) {
    check(names.includes('trajectories'), `${name}: Monte Carlo trajectories layer`);
  }

  // Buildings off by their checkbox, as a person would: the picture changes; on again: back.
  await page.click('input[data-layer="buildings"]');
  await picture(page, 'without');
  const hidden = await changed(page, 'first', 'without');
  check(hidden > 5000, `${name}: hiding the buildings changes the picture (${hidden} pixels)`);
  await page.click('input[data-layer="buildings"]');
  await picture(page, 'back');
  const restored = await changed(page, 'first', 'back');
  check(restored === 0, `${name}: showing them again restores it (${restored} pixels differ)`);

  // GPS-denied space on, where the scenario has any (the wall scenario has GPS everywhere).
  const deniedBoxes = await page.evaluate(() =>
    JSON.parse(document.getElementById('corridor-data').textContent).boxes.gps_denied.length / 6);
  if (deniedBoxes > 0) {
    await page.click('input[data-layer="gps_denied"]');
    await picture(page, 'denied');
    const denied = await changed(page, 'first', 'denied');
    check(denied > 500, `${name}: the GPS-denied layer (${deniedBoxes} boxes) changes the picture (${denied} pixels)`);
    await page.screenshot({ path: join(out, `${name}-gps-denied.png`) });
    // The small one docs/viewer.md shows (docs/viewer_canyon.jpg).
    await page.screenshot({ path: join(out, `${name}-gps-denied.jpg`), type: 'jpeg', quality: 70 });
    await page.click('input[data-layer="gps_denied"]');
  }
  // The availability slice: choosing a mode shows it; the layer slider moves it.
  await page.selectOption('#slice-mode', 'wall');
  await picture(page, 'slice');
  const slice = await changed(page, 'first', 'slice');
  check(slice > 2000, `${name}: the wall-availability slice changes the picture (${slice} pixels)`);
  await page.locator('#slice-layer').fill('1');
  await picture(page, 'slice-low');
  const lowered = await changed(page, 'slice', 'slice-low');
  check(lowered > 500, `${name}: moving the slice to layer 1 changes the picture (${lowered} pixels)`);
  await page.screenshot({ path: join(out, `${name}-availability.png`) });
  await page.click('input[data-layer="availability"]');
  await picture(page, 'slice-off');
  check(await changed(page, 'first', 'slice-off') === 0, `${name}: the slice off restores the picture`);

  // The time slider: half way along, the vehicle is where the plan's nodes put it.
  const nodes = plan.smoothed.nodes;
  const end = nodes[nodes.length - 1].t_s;
  const before = await page.evaluate(() => window.corridorViewer.vehiclePosition());
  const startDistance = Math.hypot(...before.map((v, i) => v - nodes[0].position[i]));
  check(startDistance < 0.01, `${name}: the vehicle starts at the plan's start`);
  await page.locator('#time-slider').fill(String(end / 2));
  const after = await page.evaluate(() => window.corridorViewer.vehiclePosition());
  const time = await page.evaluate(() => window.corridorViewer.time());
  const moved = Math.hypot(...after.map((v, i) => v - before[i]));
  check(Math.abs(time - end / 2) <= end / 1000 + 1e-9, `${name}: the slider sets t = ${time.toFixed(2)} s`);
  // Independent of the page: the position on the plan's polyline at that time.
  let expected = nodes[nodes.length - 1].position;
  for (let n = 1; n < nodes.length; ++n) {
    if (time <= nodes[n].t_s) {
      const s = (time - nodes[n - 1].t_s) / (nodes[n].t_s - nodes[n - 1].t_s);
      expected = nodes[n].position.map((b, i) => nodes[n - 1].position[i] + s * (b - nodes[n - 1].position[i]));
      break;
    }
  }
  const error = Math.hypot(...after.map((v, i) => v - expected[i]));
  check(moved > 5 && error < 0.05,
    `${name}: the slider moves the vehicle ${moved.toFixed(1)} m, onto the plan (off by ${error.toFixed(3)} m)`);
  await picture(page, 'later');
  const movedPixels = await changed(page, 'first', 'later');
  check(movedPixels > 100, `${name}: the vehicle moves in the picture (${movedPixels} pixels)`);
  await page.screenshot({ path: join(out, `${name}-half-way.png`) });

  const info = await page.textContent('#info');
  const cost = Math.round(plan.cost_m3).toLocaleString('en-US');
  check(info.includes(cost), `${name}: the panel shows the cost ${cost} m³`);

  for (const p of problems) check(false, `${name}: ${p}`);
  if (problems.length === 0) check(true, `${name}: no console error, failed or network request`);
  await page.close();
}
await context.close();
rmSync(userDataDir, { recursive: true, force: true });
rmSync(work, { recursive: true, force: true });
console.log(failures.length ? `${failures.length} check(s) failed` : 'all checks passed');
process.exit(failures.length ? 1 : 0);
