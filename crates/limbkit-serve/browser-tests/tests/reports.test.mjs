// Every report.html limbkit writes (`--out DIR` of each command) opens in Chromium with no
// console error and no missing image.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { existsSync, readdirSync, statSync } from 'node:fs';
import { join, resolve } from 'node:path';
import { pathToFileURL } from 'node:url';
import { launch, watchedPage, shot, limbkit, ARTIFACTS } from './helpers.mjs';

const REPO = resolve(import.meta.dirname, '../../../..');
const OUT = join(resolve(ARTIFACTS), 'reports');

// One run per command that writes a report (the cheap settings where a command has them).
const RUNS = [
  ['battery', ['battery']],
  ['gait', ['gait', 'summarize', join(REPO, 'data/gait/schwartz2008_normative/schwartz2008_sagittal_mean_sd.csv')]],
  ['cycloid', ['cycloid', 'design', '--eccentricity', '1.4mm']],
  ['optimize', ['optimize', 'bench', '--function', 'sphere', '--dim', '2', '--seeds', '2']],
  ['fourbar-analyze', ['fourbar', 'analyze']],
  ['fourbar-synthesize', ['fourbar', 'synthesize']],
  ['knee', ['knee', 'study']],
  ['leg-simulate', ['leg', 'simulate']],
  // `leg optimize` in its default drive space writes CSVs and summary.json but no report.html;
  // the paper space writes one.
  ['leg-optimize-paper', ['leg', 'optimize', '--space', 'paper']],
];

let browser;
before(async () => { browser = await launch(); });
after(async () => { await browser.close(); });

/** Every report.html under `dir`. */
function reports(dir) {
  const found = [];
  for (const name of readdirSync(dir)) {
    const p = join(dir, name);
    if (statSync(p).isDirectory()) found.push(...reports(p));
    else if (name === 'report.html') found.push(p);
  }
  return found;
}

for (const [name, args] of RUNS) {
  test(`${name}: report.html opens with no console error and no missing image`, async () => {
    const dir = join(OUT, name);
    limbkit(['--quiet', ...args, '--out', dir, '--force']);
    const files = reports(dir);
    assert.ok(files.length >= 1, `${name} wrote a report.html`);
    for (const file of files) {
      const { page, errors } = await watchedPage(browser.context);
      await page.goto(pathToFileURL(file).href, { waitUntil: 'load' });
      const images = await page.evaluate(() => [...document.images].map(i => ({ src: i.src.slice(0, 80), ok: i.complete && i.naturalWidth > 0 })));
      const missing = images.filter(i => !i.ok);
      assert.deepEqual(missing, [], `${file}: images that did not load`);
      // links to files of the same directory (CSV, SVG, CAD) exist
      const links = await page.evaluate(() => [...document.querySelectorAll('a[href]')].map(a => a.getAttribute('href')).filter(h => !/^(https?:|#|mailto:|data:)/.test(h)));
      for (const l of links) assert.ok(existsSync(join(file, '..', decodeURIComponent(l.split('#')[0]))), `${file}: link ${l} has no file`);
      assert.deepEqual(errors, [], `${file}: console errors`);
      if (file === files[0]) await shot(page, `report-${name}`);
      await page.close();
    }
  });
}
