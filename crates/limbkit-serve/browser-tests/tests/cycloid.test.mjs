// The cycloid page: a finding's suggested fix, applied with one click, makes that finding go;
// applying the fixes until the disc is valid offers its DXF, STL and SVG, which download.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { launch, watchedPage, shot, limbkitJson, URL_BASE } from './helpers.mjs';

let browser;
before(async () => { browser = await launch(); });
after(async () => { await browser.close(); });

const codes = page => page.$$eval('#findings li[data-code]', lis => lis.map(li => li.dataset.code));

test('a one-click fix removes its finding; a valid disc downloads DXF, STL, SVG', async () => {
  const { page, errors } = await watchedPage(browser.context);
  await page.goto(`${URL_BASE}/cycloid`);
  await page.waitForSelector('body[data-ready="1"]');
  // Table 4 as the CLI sees it
  const cli = limbkitJson(['cycloid', 'design']);
  assert.deepEqual(await codes(page), cli.findings.map(f => f.code));
  assert.ok((await codes(page)).includes('output_holes_overlap'));
  await shot(page, 'cycloid-table4');
  // one fix: output_pins = 5 (the finding's suggestion)
  await page.click('button.fix[data-code="output_holes_overlap"]');
  await page.waitForFunction(() => !document.querySelector('#findings li[data-code="output_holes_overlap"]'));
  assert.equal(await page.inputValue('#f-output_pins'), '5');
  const after1 = limbkitJson(['cycloid', 'design', '--output-pins', '5']);
  assert.deepEqual(await codes(page), after1.findings.map(f => f.code));
  // the rest, one click at a time, until no error finding is left
  for (let i = 0; i < 8; i++) {
    const fix = await page.$('#findings li.bad button.fix');
    if (!fix) break;
    const code = await fix.getAttribute('data-code');
    await fix.click();
    await page.waitForFunction(c => !document.querySelector(`#findings li.bad[data-code="${c}"]`) || document.getElementById('status').textContent.startsWith('valid'), code);
  }
  await page.waitForSelector('#dl-disc-dxf');
  assert.match(await page.textContent('#status'), /^valid disc/);
  for (const id of ['#dl-disc-dxf', '#dl-disc-stl', '#dl-disc-svg']) {
    const href = await page.getAttribute(id, 'href');
    const r = await page.request.get(`${URL_BASE}${href}`);
    assert.equal(r.status(), 200, href);
    assert.ok((await r.body()).length > 100, href);
  }
  await page.waitForFunction(() => { const i = document.getElementById('disc-img'); return !i.hidden && i.complete && i.naturalWidth > 0; });
  await shot(page, 'cycloid-fixed');
  assert.deepEqual(errors, []);
  await page.close();
});
