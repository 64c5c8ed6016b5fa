// Benchmark, not a test: frames per second of replay.html for 10^4 vehicles in headless
// Chromium, from requestAnimationFrame timestamps over a few seconds of play.
//   npm run bench            (DECONFLICT=path/to/release/deconflict is faster to simulate)
//   VEHICLES=2000 SECONDS=5 npm run bench
import { statSync, writeFileSync } from 'node:fs';
import { join } from 'node:path';

import { deconflict, launch, openReplay, tempDir } from './common.mjs';

const vehicles = Number(process.env.VEHICLES || 10000);
const seconds = Number(process.env.SECONDS || 5);
const dir = tempDir('deconflict-replay-bench-');
const scenario = join(dir, 'crowd.toml');
writeFileSync(scenario, `name = "crowd_${vehicles}"\nduration = 20.0\nsensing_range = 10.0\nseed = 3\n`
  + `[[generate]]\nkind = "density"\ncount = ${vehicles}\n`);
const out = join(dir, 'out');
const started = Date.now();
deconflict(['run', scenario, '--out', out, '--no-plots', '--dt', '0.05'], { stdio: ['ignore', 'pipe', 'ignore'] });
const simulated = (Date.now() - started) / 1000;
const file = join(out, 'replay.html');
const bytes = statSync(file).size;

const browser = await launch();
const t0 = Date.now();
const page = await openReplay(browser, file);
const load = (Date.now() - t0) / 1000;
const info = await page.evaluate(() => ({ frames: window.replay.frames, vehicles: window.replay.vehicles }));
const whole = await page.evaluate((s) => window.replay.measureFps(s), seconds);
// With a vehicle selected: its cones against every sensed vehicle, every frame.
await page.evaluate(() => window.replay.select(window.replay.data.ids[Math.floor(window.replay.vehicles / 2)]));
const selected = await page.evaluate((s) => window.replay.measureFps(s), seconds);
await page.evaluate(() => window.replay.select(null));
const layerCost = {};
for (const off of ['paths', 'trails', 'vehicles']) {
  await page.evaluate((name) => { window.replay.layers[name] = false; }, off);
  layerCost[`fps_without_${off}`] = +(await page.evaluate((s) => window.replay.measureFps(s), seconds)).fps.toFixed(1);
  await page.evaluate((name) => { window.replay.layers[name] = true; }, off);
}
await page.evaluate(() => window.replay.pause());
await browser.close();
console.log(JSON.stringify({
  vehicles: info.vehicles,
  replay_frames: info.frames,
  replay_mb: +(bytes / 1e6).toFixed(1),
  simulate_s: simulated,
  load_s: load,
  fps: +whole.fps.toFixed(1),
  mean_draw_ms: +whole.meanDrawMs.toFixed(1),
  fps_with_selection: +selected.fps.toFixed(1),
  mean_draw_ms_with_selection: +selected.meanDrawMs.toFixed(1),
  ...layerCost,
  problems: page.problems,
}, null, 1));
