// Shared by the browser tests and the benchmark: the `deconflict` binary, headless Chromium
// (Debian's /usr/bin/chromium, never a downloaded browser), pixels of screenshots.
import { execFileSync } from 'node:child_process';
import { existsSync, mkdtempSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { dirname, join, resolve } from 'node:path';
import { fileURLToPath, pathToFileURL } from 'node:url';

import { chromium } from 'playwright-core';
import { PNG } from 'pngjs';

export const ROOT = resolve(dirname(fileURLToPath(import.meta.url)), '../..');

/** The binary: $DECONFLICT, else the debug build in $CARGO_TARGET_DIR (or target/). */
export function binary() {
  const bin = process.env.DECONFLICT
    || join(process.env.CARGO_TARGET_DIR || join(ROOT, 'target'), 'debug', 'deconflict');
  if (!existsSync(bin)) {
    throw new Error(`${bin} is missing: build it with \`cargo build -p deconflict-cli\` or set DECONFLICT`);
  }
  return bin;
}

/** Runs `deconflict ARGS…` and returns its stdout. */
export function deconflict(args, options = {}) {
  return execFileSync(binary(), args, { encoding: 'utf8', maxBuffer: 1 << 28, ...options });
}

export function tempDir(prefix) {
  return mkdtempSync(join(tmpdir(), prefix));
}

export const CHROMIUM = process.env.CHROMIUM || '/usr/bin/chromium';

/** Headless Chromium with the flags that work on a bare CI machine. */
export async function launch() {
  return chromium.launch({
    executablePath: CHROMIUM,
    headless: true,
    args: [
      '--no-sandbox',
      '--disable-gpu',
      '--disable-quic',
      '--no-first-run',
      '--disable-background-networking',
      '--disable-component-update',
      '--disable-sync',
    ],
  });
}

/**
 * Opens `file` in a new page of `browser` (1280×800 CSS px, device scale 1) and waits for the
 * replay; `page.problems` collects console errors, page errors and any request that is not
 * to a file.
 */
export async function openReplay(browser, file, viewport = { width: 1280, height: 800 }) {
  const context = await browser.newContext({ viewport, deviceScaleFactor: 1 });
  const page = await context.newPage();
  const problems = [];
  page.on('console', (m) => { if (m.type() === 'error') problems.push(`console: ${m.text()}`); });
  page.on('pageerror', (e) => problems.push(`page error: ${e.message}`));
  page.on('request', (r) => {
    const url = r.url();
    if (!url.startsWith('file:') && !url.startsWith('data:') && !url.startsWith('blob:')) {
      problems.push(`network request: ${url}`);
    }
  });
  const failed = new Promise((_, reject) => page.once('pageerror', reject));
  await page.goto(pathToFileURL(file).href);
  // Ready, or the first page error (not a minute's timeout).
  await Promise.race([
    page.waitForFunction(() => window.replay && window.replay.ready, null, { timeout: 60000 }),
    failed,
  ]);
  failed.catch(() => {});
  page.problems = problems;
  return page;
}

/** A decoded screenshot of the viewport: `at(x, y)` gives [r, g, b] at page CSS px. */
export async function shot(page, path) {
  const buffer = await page.screenshot(path ? { path } : {});
  const png = PNG.sync.read(buffer);
  return {
    width: png.width,
    height: png.height,
    at(x, y) {
      const i = (png.width * Math.round(y) + Math.round(x)) * 4;
      return [png.data[i], png.data[i + 1], png.data[i + 2]];
    },
  };
}

export function hexRgb(hex) {
  const v = parseInt(hex.slice(1), 16);
  return [(v >> 16) & 255, (v >> 8) & 255, v & 255];
}

/** `true` when `rgb` is within `tol` of colour `hex` in every channel. */
export function near(rgb, hex, tol = 10) {
  const want = hexRgb(hex);
  return rgb.every((c, i) => Math.abs(c - want[i]) <= tol);
}
