// replay.html in headless Chromium: vehicles drawn where trajectory.csv puts them, the cone
// overlay on click and its bands against `deconflict bands`, the controls, no console errors
// and no network. `npm run screenshot` also rewrites docs/img/replay.png (README).
import assert from 'node:assert/strict';
import { copyFileSync, readFileSync, writeFileSync } from 'node:fs';
import { join } from 'node:path';
import { after, before, describe, test } from 'node:test';

import { deconflict, launch, near, openReplay, ROOT, shot, tempDir } from './common.mjs';

const TOL = 1e-9; // rad: JS bands against `deconflict bands` on the same states

let browser;
let dir;
before(async () => {
  dir = tempDir('deconflict-replay-');
  browser = await launch();
});
after(async () => {
  if (browser) await browser.close();
});

function readCsv(path) {
  const [header, ...lines] = readFileSync(path, 'utf8').trim().split('\n');
  const cols = header.split(',');
  return lines.map((line) => {
    const v = line.split(',');
    const row = {};
    cols.forEach((c, i) => { row[c] = c === 'in_conflict' ? v[i] === 'true' : Number(v[i]); });
    return row;
  });
}

/** `deconflict run SCENARIO --out DIR/name EXTRA…`; returns the output directory. */
function run(scenario, name, extra = []) {
  const out = join(dir, name);
  deconflict(['run', join(ROOT, 'scenarios', scenario), '--out', out, ...extra]);
  return out;
}

/** The page pixel of world point (x, y). */
async function pixelOf(page, x, y) {
  return page.evaluate(([px, py]) => {
    const [cx, cy] = window.replay.toCanvas(px, py);
    const r = window.replay.canvasRect();
    return [r.x + cx, r.y + cy];
  }, [x, y]);
}

/**
 * Compares the page's bands of every vehicle at frame `f` with `deconflict bands` run on the
 * same states (the replay's recorded numbers, written back as a snapshot).
 */
async function checkBands(page, f, flags) {
  const snapshot = await page.evaluate((frame) => window.replay.snapshot(frame), f);
  const file = join(dir, `snapshot-${f}-${Math.random().toString(36).slice(2)}.csv`);
  writeFileSync(file, 'id,x,y,heading,speed\n' + snapshot.map((r) => r.join(',')).join('\n') + '\n');
  const printed = deconflict(['bands', file, ...flags]).trim().split('\n').slice(1);
  let compared = 0;
  for (const line of printed) {
    const cols = line.split(',');
    const id = Number(cols[0]);
    const rust = cols[5] === '' ? [] : cols[5].split(';').map((p) => p.split(':').map(Number));
    const js = await page.evaluate(([frame, v]) => window.replay.bands(frame, v), [f, id]);
    assert.equal(js.bands.length, rust.length, `frame ${f} vehicle ${id}: ${JSON.stringify(js.bands)} vs ${cols[5]}`);
    js.bands.forEach(([lo, hi], k) => {
      assert.ok(Math.abs(lo - rust[k][0]) <= TOL && Math.abs(hi - rust[k][1]) <= TOL,
        `frame ${f} vehicle ${id} band ${k}: JS ${lo}:${hi}, deconflict bands ${rust[k][0]}:${rust[k][1]}`);
      compared += 1;
    });
    // γ± follow from the same union.
    assert.ok(Math.abs(js.gammaPlus - Number(cols[2])) <= TOL, `frame ${f} vehicle ${id}: gamma_plus ${js.gammaPlus} vs ${cols[2]}`);
    assert.ok(Math.abs(js.gammaMinus - Number(cols[3])) <= TOL, `frame ${f} vehicle ${id}: gamma_minus ${js.gammaMinus} vs ${cols[3]}`);
    assert.equal(js.situation.startsWith('conflict') || js.situation === 'surrounded', cols[1] === 'true', `frame ${f} vehicle ${id}: in_conflict`);
  }
  return compared;
}

describe('the paper\'s random scenario', () => {
  let out;
  let page;
  let csv;
  before(async () => {
    out = run('paper_random.toml', 'random');
    csv = readCsv(join(out, 'trajectory.csv'));
    page = await openReplay(browser, join(out, 'replay.html'));
  });
  after(async () => {
    if (page) await page.context().close();
  });

  test('each disc is drawn in its mode colour where trajectory.csv puts the vehicle', async () => {
    const { t, radius } = await page.evaluate(() => window.replay.data);
    const colors = await page.evaluate(() => window.replay.colors.modes);
    const frames = [0, 50, 150, 400, 1000, t.length - 1];
    let checked = 0;
    for (const f of frames) {
      await page.evaluate((time) => window.replay.setTime(time), t[f]);
      const img = await shot(page);
      const rows = csv.filter((r) => Math.abs(r.t - t[f]) < 1e-6);
      assert.equal(rows.length, 6, `frame ${f} (t = ${t[f]}): csv rows`);
      const scale = (await page.evaluate(() => window.replay.view())).scale;
      for (const [k, row] of rows.entries()) {
        const mode = (await page.evaluate(([frame, slot]) => window.replay.stateAt(frame, slot), [f, k]))[3];
        if (row.in_conflict) assert.ok(mode >= 2, `t = ${t[f]} vehicle ${row.id}: in conflict in the csv, mode ${mode}`);
        // Half a radius off the centre, across the heading marker.
        const [px, py] = await pixelOf(page, row.x, row.y);
        const off = 0.5 * radius[k] * scale;
        const at = [px + off * Math.sin(row.heading), py + off * Math.cos(row.heading)];
        const rgb = img.at(...at);
        assert.ok(near(rgb, colors[mode]), `t = ${t[f]} vehicle ${row.id} at (${row.x}, ${row.y}) → px ${at}: ${rgb}, want ${colors[mode]}`);
        checked += 1;
      }
    }
    assert.equal(checked, 6 * frames.length);
  });

  test('where no vehicle is, no disc is drawn', async () => {
    const { t } = await page.evaluate(() => window.replay.data);
    const colors = await page.evaluate(() => window.replay.colors.modes);
    // A point some vehicle passed early on, seen later when every vehicle is far from it.
    const at = (time) => csv.filter((r) => Math.abs(r.t - time) < 1e-6);
    let then = null;
    let f = null;
    search: for (const early of [2, 3, 4]) {
      for (const late of [12, 16, 20]) {
        for (const p of at(early)) {
          if (at(late).every((r) => Math.hypot(r.x - p.x, r.y - p.y) > 4)) { then = p; f = late * 100; break search; }
        }
      }
    }
    assert.ok(then, 'a point clear of every vehicle');
    await page.evaluate((time) => window.replay.setTime(time), t[f]);
    const img = await shot(page);
    const rgb = img.at(...await pixelOf(page, then.x, then.y));
    for (const c of colors) assert.ok(!near(rgb, c, 30), `${rgb} looks like a disc (${c})`);
  });

  test('clicking a vehicle draws its cones and bands, which match deconflict bands', async () => {
    const { t, ids } = await page.evaluate(() => window.replay.data);
    const f = 30; // t = 0.3 s: everyone converges on the centre
    let id = null;
    for (const v of ids) {
      const b = await page.evaluate(([frame, vid]) => window.replay.bands(frame, vid), [f, v]);
      if (b.bands.length) { id = v; break; }
    }
    assert.notEqual(id, null, 'some vehicle has bands at t = 0.3 s');
    await page.evaluate((time) => { window.replay.select(null); window.replay.setTime(time); }, t[f]);
    const slot = ids.indexOf(id);
    const [x, y] = await page.evaluate(([frame, k]) => window.replay.stateAt(frame, k), [f, slot]);
    const [px, py] = await pixelOf(page, x, y);
    const before = await shot(page);
    await page.mouse.click(px, py);
    assert.equal(await page.evaluate(() => window.replay.selected()), id);
    const overlay = await page.evaluate(() => window.replay.overlay());
    assert.equal(overlay.id, id);
    assert.ok(overlay.bands.length > 0);
    const band = await page.evaluate(() => window.replay.colors.band);
    const after = await shot(page);
    let drawn = 0;
    let before_ = 0;
    for (const b of overlay.bands) {
      for (const frac of [0.25, 0.5, 0.75]) {
        const a = b.lo + frac * (b.hi - b.lo);
        const q = [px + overlay.ring * Math.cos(a), py - overlay.ring * Math.sin(a)];
        if (near(after.at(...q), band, 24)) drawn += 1;
        if (near(before.at(...q), band, 24)) before_ += 1;
      }
    }
    assert.ok(drawn >= 2 * overlay.bands.length, `band arcs on the ring: ${drawn} of ${3 * overlay.bands.length} points`);
    assert.equal(before_, 0, 'no band before the click');
    const panel = await page.locator('#sel-bands').innerText();
    assert.match(panel, new RegExp(`\\b${overlay.bands[0].loBy}\\b`));
    assert.ok(await page.locator('#plot').isVisible(), 'the live plot is shown');
    // The JS bands against the Rust ones, every vehicle, a few frames.
    let compared = 0;
    for (const frame of [0, 30, 100, 160, 500]) compared += await checkBands(page, frame, ['--dsep', '2']);
    assert.ok(compared >= 10, `${compared} band edges compared`);
  });

  test('play, pause, step, speed, scrub, pan, zoom and fit work from keys and mouse', async () => {
    await page.evaluate(() => { window.replay.select(null); window.replay.setTime(0); });
    await page.keyboard.press('Space');
    assert.equal(await page.evaluate(() => window.replay.playing()), true);
    await page.waitForFunction(() => window.replay.time() > 0.3);
    await page.keyboard.press('Space');
    assert.equal(await page.evaluate(() => window.replay.playing()), false);
    const paused = await page.evaluate(() => window.replay.time());
    await page.waitForTimeout(200);
    assert.equal(await page.evaluate(() => window.replay.time()), paused);
    const f0 = await page.evaluate(() => window.replay.frameAt(window.replay.time()));
    await page.keyboard.press('ArrowRight');
    await page.keyboard.press('ArrowRight');
    assert.equal(await page.evaluate(() => window.replay.frameAt(window.replay.time())), f0 + 2);
    await page.keyboard.press('ArrowLeft');
    assert.equal(await page.evaluate(() => window.replay.frameAt(window.replay.time())), f0 + 1);
    await page.keyboard.press('+');
    await page.evaluate(() => new Promise(requestAnimationFrame));
    assert.match(await page.locator('#time').innerText(), / 2×$/);
    await page.keyboard.press('-');
    await page.locator('#scrub').fill('500');
    assert.ok(Math.abs(await page.evaluate(() => window.replay.time()) - 10) < 1e-9);
    await page.evaluate(() => new Promise(requestAnimationFrame));
    assert.match(await page.locator('#time').innerText(), /^t = 10\.00 s of 20\.00 s/);
    // Pan by dragging empty space, zoom with the wheel, fit with 0.
    const v0 = await page.evaluate(() => window.replay.view());
    await page.mouse.move(40, 40);
    await page.mouse.down();
    await page.mouse.move(140, 90, { steps: 5 });
    await page.mouse.up();
    const v1 = await page.evaluate(() => window.replay.view());
    assert.ok(Math.abs(v1.cx - (v0.cx - 100 / v0.scale)) < 1e-6 && Math.abs(v1.cy - (v0.cy + 50 / v0.scale)) < 1e-6, JSON.stringify([v0, v1]));
    assert.equal(await page.evaluate(() => window.replay.selected()), null, 'a drag selects nothing');
    await page.mouse.wheel(0, -300);
    await page.waitForFunction((s) => window.replay.view().scale > s, v0.scale);
    await page.keyboard.press('0');
    const v2 = await page.evaluate(() => window.replay.view());
    assert.ok(Math.abs(v2.scale - v0.scale) < 1e-9 && Math.abs(v2.cx - v0.cx) < 1e-9);
    // The play button and the end of the run.
    await page.evaluate(() => window.replay.setTime(19.9));
    await page.locator('#play').click();
    await page.waitForFunction(() => !window.replay.playing());
    assert.equal(await page.evaluate(() => window.replay.time()), 20);
  });

  test('the page made no request and logged no error', () => {
    assert.deepEqual(page.problems, []);
  });

  test('screenshot for the README', async () => {
    // t = 1.2 s: a vehicle's cones while the others close in (trails behind them).
    const { t, ids } = await page.evaluate(() => window.replay.data);
    const f = 120;
    await page.evaluate((time) => window.replay.setTime(time), t[f]);
    let id = ids[0];
    let most = -1;
    for (const v of ids) {
      const b = await page.evaluate(([frame, vid]) => window.replay.bands(frame, vid), [f, v]);
      if (b.bands.length > most) { id = v; most = b.bands.length; }
    }
    await page.evaluate((v) => window.replay.select(v), id);
    const path = join(out, 'replay.png');
    await shot(page, path);
    if (process.env.UPDATE_SCREENSHOT) copyFileSync(path, join(ROOT, 'docs', 'img', 'replay.png'));
    assert.deepEqual(page.problems, []);
  });
});

describe('bands of other geometries against deconflict bands', () => {
  test('unequal speeds (overtaking)', async () => {
    const out = run('overtaking.toml', 'overtaking', ['--no-plots']);
    const page = await openReplay(browser, join(out, 'replay.html'));
    const frames = await page.evaluate(() => window.replay.frames);
    let compared = 0;
    for (const f of [0, Math.floor(frames / 4), Math.floor(frames / 2)]) compared += await checkBands(page, f, ['--dsep', '2']);
    assert.ok(compared > 0, 'some band compared');
    assert.deepEqual(page.problems, []);
    await page.context().close();
  });

  test('a sensing range (random disc, R = 8)', async () => {
    const out = run('random_disc.toml', 'range', ['--no-plots', '--sensing-range', '8']);
    const page = await openReplay(browser, join(out, 'replay.html'));
    const data = await page.evaluate(() => window.replay.data);
    assert.equal(data.sensing_range, 8);
    let compared = 0;
    for (const f of [0, 40, 120]) compared += await checkBands(page, f, ['--dsep', String(data.d_sep), '--sensing-range', '8']);
    assert.ok(compared > 0, 'some band compared');
    assert.deepEqual(page.problems, []);
    await page.context().close();
  });
});
