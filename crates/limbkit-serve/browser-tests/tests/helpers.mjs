// Shared pieces of the browser tests: Debian's Chromium launched headless through
// playwright-core with a fresh profile, console errors collected, screenshots saved.
//
// Environment (set by tools/test-browser):
//   LIMBKIT_URL        the running server, e.g. http://127.0.0.1:40123
//   LIMBKIT_BIN        the limbkit binary (the tests run it for the reference values)
//   LIMBKIT_ARTIFACTS  where screenshots go (under target/, not committed)
import { chromium } from 'playwright-core';
import { mkdtempSync, mkdirSync, rmSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { execFileSync } from 'node:child_process';

export const URL_BASE = process.env.LIMBKIT_URL ?? 'http://127.0.0.1:8765';
export const BIN = process.env.LIMBKIT_BIN ?? 'limbkit';
export const ARTIFACTS = process.env.LIMBKIT_ARTIFACTS ?? 'artifacts';
mkdirSync(ARTIFACTS, { recursive: true });

export const CHROMIUM_ARGS = [
  '--headless', '--no-sandbox', '--disable-gpu', '--disable-background-networking',
  '--disable-component-update', '--disable-quic', '--no-first-run', '--disable-sync',
];

/** A browser context on a fresh profile; `close()` removes the profile. */
export async function launch() {
  const profile = mkdtempSync(join(tmpdir(), 'limbkit-chromium-'));
  const context = await chromium.launchPersistentContext(profile, {
    executablePath: process.env.CHROMIUM ?? '/usr/bin/chromium',
    headless: true,
    args: CHROMIUM_ARGS,
    viewport: { width: 1280, height: 900 },
  });
  return {
    context,
    async close() { await context.close(); rmSync(profile, { recursive: true, force: true }); },
  };
}

/** A new page that records console errors, page errors and failed requests into `errors`. */
export async function watchedPage(context) {
  const page = await context.newPage();
  const errors = [];
  page.on('console', m => { if (m.type() === 'error') errors.push(`console: ${m.text()}`); });
  page.on('pageerror', e => errors.push(`page error: ${e.message}`));
  page.on('requestfailed', r => {
    // An aborted fetch (a superseded request) is not a failure of the page.
    if (r.failure()?.errorText !== 'net::ERR_ABORTED') errors.push(`request failed: ${r.url()} ${r.failure()?.errorText}`);
  });
  page.on('response', r => { if (r.status() >= 500) errors.push(`HTTP ${r.status()} ${r.url()}`); });
  return { page, errors };
}

/** Saves a full-page screenshot as ARTIFACTS/name.png. */
export async function shot(page, name) {
  const path = join(ARTIFACTS, `${name}.png`);
  await page.screenshot({ path, fullPage: true });
  return path;
}

/** Runs the limbkit binary with `args` and parses its JSON stdout. */
export function limbkitJson(args) {
  const out = execFileSync(BIN, [...args, '--format', 'json'], { encoding: 'utf8', maxBuffer: 64 << 20 });
  return JSON.parse(out);
}

/** Runs the limbkit binary with `args` (for --out runs). */
export function limbkit(args) {
  return execFileSync(BIN, args, { encoding: 'utf8', maxBuffer: 64 << 20 });
}
