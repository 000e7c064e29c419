// The knee study page on an uploaded recording (the CSU-HMC treadmill markers, the README's
// example): the verdict shown is the CLI's for the same study, the report and CAD files of the
// run download.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { mkdtempSync, writeFileSync, copyFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join, resolve } from 'node:path';
import { launch, watchedPage, shot, limbkitJson, URL_BASE } from './helpers.mjs';

const REPO = resolve(import.meta.dirname, '../../../..');
const RAW = join(REPO, 'data/gait/csu_hmc_treadmill_2d/rawdata.txt');
const OPTIONS = 'markers = "leg2d,unit=m"; heel_strike = "force:FP2.ForY>20N"; lowpass = "6 Hz"';

let browser;
before(async () => { browser = await launch(); });
after(async () => { await browser.close(); });

test('knee study on an uploaded recording: the CLI verdict, report and CAD downloads', { timeout: 300_000 }, async () => {
  const { page, errors } = await watchedPage(browser.context);
  await page.goto(`${URL_BASE}/knee`);
  await page.waitForSelector('body[data-ready="1"]');
  await page.setInputFiles('#file', RAW);
  assert.equal(await page.inputValue('#builtin'), 'upload');
  await page.fill('#gait-extra', OPTIONS);
  await page.fill('#body_mass', '80 kg');
  const sent = page.waitForRequest(r => r.url().includes('/api/v1/knee/study'));
  await page.click('#run');
  const body = JSON.parse((await sent).postData());
  assert.ok(body.$files['rawdata.txt'].length > 1000, 'the recording travels as base64');
  await page.waitForSelector('body[data-done="1"]', { timeout: 240_000 });
  // the same study through the CLI: the default study with this [gait] and body mass
  const dir = mkdtempSync(join(tmpdir(), 'limbkit-knee-'));
  copyFileSync(RAW, join(dir, 'rawdata.txt'));
  const study = { ...body };
  delete study.$files;
  writeFileSync(join(dir, 'study.json'), JSON.stringify(study));
  const toml = tomlOf(study);
  writeFileSync(join(dir, 'knee.toml'), toml);
  const cli = limbkitJson(['--quiet', 'knee', 'study', join(dir, 'knee.toml')]);
  assert.equal((await page.textContent('#status')).trim(), cli.design.verdict.summary);
  const links = await page.$$eval('#downloads a', as => as.map(a => [a.dataset.name, a.getAttribute('href')]));
  const names = links.map(l => l[0]);
  assert.ok(names.includes('report.html'), `downloads: ${names}`);
  for (const [, href] of links.filter(([n]) => /report\.html$|\.stl$|\.dxf$/.test(n))) {
    const r = await page.request.get(`${URL_BASE}${href}`);
    assert.equal(r.status(), 200, href);
  }
  await page.waitForFunction(() => [...document.images].every(i => i.complete));
  assert.deepEqual(await page.$$eval('#plots img', is => is.filter(i => !(i.naturalWidth > 0)).map(i => i.src)), []);
  await shot(page, 'knee-upload');
  assert.deepEqual(errors, []);
  await page.close();
});

/** A study's tables as TOML (strings, numbers, arrays, tables and arrays of tables). */
function tomlOf(obj) {
  const val = v => Array.isArray(v) ? `[${v.map(val).join(', ')}]` : typeof v === 'string' ? JSON.stringify(v) : String(v);
  const lines = [];
  const table = (prefix, o) => {
    const scalars = Object.entries(o).filter(([, v]) => typeof v !== 'object' || (Array.isArray(v) && !v.every(x => x && typeof x === 'object' && !Array.isArray(x))));
    for (const [k, v] of scalars) lines.push(`${k} = ${val(v)}`);
    for (const [k, v] of Object.entries(o)) {
      const name = prefix ? `${prefix}.${k}` : k;
      if (v && typeof v === 'object' && !Array.isArray(v)) { lines.push(`[${name}]`); table(name, v); }
      else if (Array.isArray(v) && v.length && v.every(x => x && typeof x === 'object' && !Array.isArray(x))) {
        for (const item of v) { lines.push(`[[${name}]]`); table(name, item); }
      }
    }
  };
  table('', obj);
  return lines.join('\n') + '\n';
}
