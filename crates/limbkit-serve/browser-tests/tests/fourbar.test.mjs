// The four-bar page against the binary: after a slider move, the drawn joints and the printed
// knee angle equal what `limbkit fourbar analyze --format json` gives for the same dimensions;
// the redraw takes under 50 ms; an invalid linkage is shown as such; the state is in the URL.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { launch, watchedPage, shot, limbkitJson, URL_BASE } from './helpers.mjs';

let browser;
before(async () => { browser = await launch(); });
after(async () => { await browser.close(); });

/** The CLI flags of a page request body (fields → --flags, the theta1 list as one list). */
function flags(body) {
  const out = ['fourbar', 'analyze'];
  for (const [k, v] of Object.entries(body)) {
    out.push(`--${k.replaceAll('_', '-')}`, Array.isArray(v) ? v.join(', ') : String(v));
  }
  return out;
}

/** Moves slider `id` to `value` and waits for the redraw it causes; returns the request body. */
async function moveSlider(page, id, value) {
  const resp = page.waitForResponse(r => r.url().endsWith('/api/v1/fourbar/analyze'));
  await page.locator(`#${id}`).fill(String(value));
  const r = await resp;
  await page.waitForFunction(() => window.__redrawMs !== undefined);
  // the page draws right after the response; give it one frame
  await page.evaluate(() => new Promise(requestAnimationFrame));
  return JSON.parse(r.request().postData());
}

test('slider move: joints and knee angle match the CLI, redraw under 50 ms', async () => {
  const { page, errors } = await watchedPage(browser.context);
  await page.goto(`${URL_BASE}/fourbar?play=0`);
  await page.waitForSelector('body[data-ready="1"]');
  const times = [];
  let body;
  for (const r1 of [31, 32, 33.5, 34, 32.5]) {
    await page.evaluate(() => { window.__redrawMs = undefined; });
    body = await moveSlider(page, 'r1-range', r1);
    times.push(await page.evaluate(() => window.__redrawMs));
  }
  assert.equal(body.r1, '32.5 mm');
  await page.locator('#cycle').fill('10');
  const cli = limbkitJson(flags(body));
  const pose = cli.poses[10];
  assert.ok(pose.assembled, 'Table 5 with r1 = 32.5 mm assembles at 20 % of the cycle');
  const L = cli.linkage;
  const A = [L.r1_mm * Math.cos(pose.theta1), L.r1_mm * Math.sin(pose.theta1)];
  const B = [A[0] + L.r2_mm * Math.cos(pose.theta2), A[1] + L.r2_mm * Math.sin(pose.theta2)];
  // B once more from the other side of the loop (C + r3·e^{iθ3}): the CLI's pose closes.
  const C = [L.rb_mm * Math.cos(L.theta0_rad), L.rb_mm * Math.sin(L.theta0_rad)];
  const B2 = [C[0] + L.r3_mm * Math.cos(pose.theta3), C[1] + L.r3_mm * Math.sin(pose.theta3)];
  assert.ok(Math.hypot(B[0] - B2[0], B[1] - B2[1]) < 1e-6, 'the CLI pose closes the loop');
  const drawn = await page.evaluate(() => Object.fromEntries(['O', 'A', 'B', 'C'].map(n => {
    const c = document.getElementById(`joint-${n}`);
    return [n, [Number(c.dataset.xMm), Number(c.dataset.yMm), Number(c.getAttribute('cx')), Number(c.getAttribute('cy'))]];
  })));
  for (const [n, P] of Object.entries({ O: [0, 0], A, B, C })) {
    assert.ok(Math.abs(drawn[n][0] - P[0]) < 1e-9 && Math.abs(drawn[n][1] - P[1]) < 1e-9, `joint ${n}: drawn ${drawn[n]} vs CLI ${P}`);
    // the SVG circle sits there (y down on screen)
    assert.ok(Math.abs(drawn[n][2] - P[0]) < 1e-9 && Math.abs(drawn[n][3] + P[1]) < 1e-9, `circle ${n} at its joint`);
  }
  const printed = await page.textContent('#knee-angle');
  const m = printed.match(/^(-?[\d.]+(?:e-?\d+)?) deg$/);
  assert.ok(m, `knee angle printed with its unit: ${printed}`);
  const expected = pose.knee_angle * 180 / Math.PI;
  assert.ok(Math.abs(Number(m[1]) - expected) <= 5e-4 * Math.max(1, Math.abs(expected)), `knee angle ${m[1]} vs CLI ${expected}`);
  console.log(`redraw after slider moves (ms): ${times.map(t => t.toFixed(1)).join(', ')}`);
  const sorted = [...times].sort((a, b) => a - b);
  assert.ok(sorted[2] < 50, `median redraw ${sorted[2]} ms (all: ${times})`);
  // the state is in the URL: a reload keeps r1
  assert.match(page.url(), /r1=32\.5/);
  await page.reload();
  await page.waitForSelector('body[data-ready="1"]');
  assert.equal(await page.inputValue('#r1'), '32.5');
  await shot(page, 'fourbar');
  assert.deepEqual(errors, []);
  await page.close();
});

test('an invalid linkage is shown as such, not as a crash', async () => {
  const { page, errors } = await watchedPage(browser.context);
  await page.goto(`${URL_BASE}/fourbar?play=0`);
  await page.waitForSelector('body[data-ready="1"]');
  // r2 = r3 = 2 mm: A and C stay at least |r1 − rb| = 36 mm apart, more than r2 + r3, so the
  // loop never closes
  let resp = page.waitForResponse(r => r.url().endsWith('/api/v1/fourbar/analyze'));
  await page.locator('#r2-range').fill('2');
  await resp;
  resp = page.waitForResponse(r => r.url().endsWith('/api/v1/fourbar/analyze'));
  await page.locator('#r3-range').fill('2');
  const r = await resp;
  assert.equal(r.status(), 400);
  const msg = (await r.json()).error;
  await page.waitForFunction(() => document.getElementById('status').classList.contains('bad'));
  assert.equal((await page.textContent('#error')).trim(), msg);
  await shot(page, 'fourbar-invalid');
  // partly assembling (r2 = 40 mm, r3 = 2 mm): the poses where it does not close are marked
  await page.locator('#r2-range').fill('40');
  await page.waitForFunction(() => document.getElementById('status').classList.contains('warn'));
  assert.match(await page.textContent('#status'), /does not assemble at \d+ of 50 crank angles/);
  await shot(page, 'fourbar-partly');
  // the browser logs the 400 response itself; nothing else may be logged
  assert.deepEqual(errors.filter(e => !e.includes('status of 400')), []);
  await page.close();
});
