// Every page loads from the embedded assets with no console error, draws its first result and
// is saved as a screenshot; nothing is fetched from anywhere but the server.
import { test, before, after } from 'node:test';
import assert from 'node:assert/strict';
import { launch, watchedPage, shot, URL_BASE } from './helpers.mjs';

let browser;
before(async () => { browser = await launch(); });
after(async () => { await browser.close(); });

for (const [path, ready] of [['/', 'main'], ['/fourbar', 'body[data-ready="1"]'], ['/cycloid', 'body[data-ready="1"]'], ['/knee', 'body[data-ready="1"]'], ['/leg', 'body[data-ready="1"]']]) {
  test(`page ${path} loads with no console error`, async () => {
    const { page, errors } = await watchedPage(browser.context);
    const foreign = [];
    page.on('request', r => { if (!r.url().startsWith(URL_BASE) && !r.url().startsWith('data:')) foreign.push(r.url()); });
    await page.goto(`${URL_BASE}${path}`);
    await page.waitForSelector(ready, { timeout: 60_000 });
    await page.waitForLoadState('networkidle');
    await shot(page, `page${path === '/' ? '-index' : path.replace('/', '-')}`);
    assert.deepEqual(foreign, [], 'requests to other origins');
    assert.deepEqual(errors, []);
    await page.close();
  });
}
