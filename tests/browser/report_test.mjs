// Opens the report pages in headless Chromium (Debian's /usr/bin/chromium, driven by
// playwright-core) and checks them: no console errors, no network requests, every plot
// rendered with the expected number of marks (points = runs, lines = series, cells = grid),
// the runs table sorts, every link resolves; writes a full-page screenshot of each page.
// Usage: node report_test.mjs <work folder of report.sh> <screenshot folder>
import { chromium } from 'playwright-core';
import fs from 'node:fs';
import path from 'node:path';
import { fileURLToPath, pathToFileURL } from 'node:url';

const [work, shots] = process.argv.slice(2);
const failures = [];
const check = (ok, what) => { if (!ok) failures.push(what); };

function readCsv(file) {
  const [head, ...rows] = fs.readFileSync(file, 'utf8').trim().split('\n');
  const names = head.split(',');
  return rows.map((r) => Object.fromEntries(r.split(',').map((v, i) => [names[i], v])));
}

// a fresh profile (--user-data-dir) for every test run
const userData = fs.mkdtempSync(path.join(work, 'chromium-'));
const browser = await chromium.launchPersistentContext(userData, {
  executablePath: '/usr/bin/chromium',
  headless: true,
  viewport: { width: 1280, height: 900 },
  args: ['--headless', '--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run', '--disable-background-networking',
         '--disable-component-update', '--disable-sync'],
});

// Opens a page; returns it with the console errors and network requests it made.
async function open(file) {
  const page = await browser.newPage();
  const log = { errors: [], requests: [] };
  page.on('console', (m) => { if (m.type() === 'error') log.errors.push(m.text()); });
  page.on('pageerror', (e) => log.errors.push(String(e)));
  page.on('request', (r) => { if (!/^(file|data|about|blob):/.test(r.url())) log.requests.push(r.url()); });
  await page.route(/^(?!file:|data:|about:|blob:)/, (route) => route.abort());
  await page.goto(pathToFileURL(file).href);
  await page.waitForFunction(() => document.body.dataset.plots !== undefined, null, { timeout: 30000 });
  return { page, log };
}

async function marks(page, plot, layer) {
  return page.$$eval(`#plot-${plot} g.${layer}_marks > *`, (els) => els.length);
}

async function commonChecks(name, page, log) {
  check(log.errors.length === 0, `${name}: console errors: ${log.errors.join(' | ')}`);
  check(log.requests.length === 0, `${name}: network requests: ${log.requests.join(' ')}`);
  const state = await page.evaluate(() => document.body.dataset.plots);
  check(state === 'ready', `${name}: plots ${state}`);
  const plots = await page.$$eval('div.vega', (els) => els.map((e) => [e.dataset.plot, e.querySelectorAll('svg').length]));
  for (const [id, svgs] of plots) check(svgs === 1, `${name}: plot ${id} has ${svgs} svg elements`);
  // every link resolves to a file that exists
  const base = page.url();
  const hrefs = await page.$$eval('a[href]', (as) => as.map((a) => a.getAttribute('href')));
  for (const h of hrefs) {
    if (h.startsWith('#')) continue;
    const u = new URL(h, base);
    check(u.protocol === 'file:' && fs.existsSync(fileURLToPath(u)), `${name}: link ${h} does not resolve`);
  }
  return plots.length;
}

async function screenshot(page, file) {
  await page.screenshot({ path: path.join(shots, file), fullPage: true });
}

// --- the run's page
{
  const { page, log } = await open(path.join(work, 'run', 'report.html'));
  const n = await commonChecks('run', page, log);
  check(n === 3, `run: ${n} plots, expected 3 (angle, energy, torque)`);
  check(await marks(page, 'angle', 'angle') === 1, 'run: angle plot: expected 1 line');
  check(await marks(page, 'angle', 'band') === 1, 'run: angle plot: expected the mean +- s.e. band');
  check(await marks(page, 'energy', 'series') === 2, 'run: energy plot: expected 2 lines');
  check(await marks(page, 'torque', 'torque') === 1, 'run: torque plot: expected 1 line');
  // one hover point per angle sample: angle.csv's rows (schema 2), else series.csv's rows with an angle
  const angleCsv = path.join(work, 'run', fs.existsSync(path.join(work, 'run', 'angle.csv')) ? 'angle.csv' : 'series.csv');
  const rows = readCsv(angleCsv).filter((r) => r.angle_deg !== '' && r.angle_deg !== 'nan').length;
  check(rows > 5, `run: only ${rows} angle samples in ${angleCsv}`);
  check(await marks(page, 'angle', 'hover') === rows, `run: angle plot: expected ${rows} hover points (${path.basename(angleCsv)})`);
  const status = await page.textContent('#status');
  check(/^Finished/.test(status), `run: status "${status}"`);
  check(await page.$$eval('figure.image img', (is) => is.every((i) => i.complete && i.naturalWidth > 0)), 'run: an image did not load');
  await screenshot(page, 'report-run.png');
  await page.close();
}

// --- the campaign's page
{
  const runs = readCsv(path.join(work, 'campaign', 'runs.csv'));
  const ok = runs.filter((r) => r.status === 'ok');
  const failed = runs.length - ok.length;
  const { page, log } = await open(path.join(work, 'campaign', 'report.html'));
  const n = await commonChecks('campaign', page, log);
  check(n === 6, `campaign: ${n} plots, expected 6 (angle-speed, region, 2 maps per speed)`);
  check(await marks(page, 'angle_speed', 'runs') === ok.length, `campaign: angle-speed plot: expected ${ok.length} run points`);
  check(await marks(page, 'angle_speed', 'measured') === 2, 'campaign: expected 2 measurements');
  check(await marks(page, 'angle_speed', 'measured_error') === 2, 'campaign: expected 2 error bars');
  check(await marks(page, 'angle_speed', 'best_fit') === 1, 'campaign: expected 1 best-fit line');
  const samples = await marks(page, 'angle_speed', 'posterior');
  check(samples === 20, `campaign: expected 20 posterior-sample curves, found ${samples}`);
  check(await marks(page, 'angle_speed', 'table7') === 2, 'campaign: expected 2 Table 7 runs');
  for (const [k, rpm] of [[0, '10'], [1, '30']]) {
    const at = ok.filter((r) => r.rpm === rpm).length;
    for (const kind of ['angle', 'misfit']) {
      check(await marks(page, `map_${kind}_${k}`, 'grid') === 625, `campaign: map_${kind}_${k}: expected 25 x 25 cells`);
      check(await marks(page, `map_${kind}_${k}`, 'runs') === at, `campaign: map_${kind}_${k}: expected ${at} runs`);
    }
  }
  check(await marks(page, 'region', 'region_0') > 0, 'campaign: empty acceptable region');
  check(await page.$$eval('#runs tbody tr', (r) => r.length) === runs.length, 'campaign: runs table rows');
  check(await page.$$eval('#runs td.failed', (r) => r.length) === failed, `campaign: expected ${failed} failed runs in the table`);
  // the table sorts by angle, both ways (failed runs, without an angle, last)
  const col = await page.$$eval('#runs th', (ths) => ths.findIndex((th) => th.textContent.startsWith('angle')));
  const angles = async () => page.$$eval(`#runs tbody tr td:nth-child(${col + 1})`,
    (tds) => tds.map((td) => td.dataset.sort).filter((v) => v !== undefined).map(Number));
  await page.click(`#runs th:nth-child(${col + 1}) button`);
  const up = await angles();
  check(up.length === ok.length && up.every((v, i) => i === 0 || up[i - 1] <= v), 'campaign: table not sorted ascending');
  await page.click(`#runs th:nth-child(${col + 1}) button`);
  const down = await angles();
  check(down.every((v, i) => i === 0 || down[i - 1] >= v) && down[0] === up[up.length - 1], 'campaign: table not sorted descending');
  await page.click('#runs th:nth-child(1) button');  // back to run order for the screenshot
  // a run's link opens its page, which links back
  const first = await page.getAttribute('#runs tbody tr a', 'href');
  await screenshot(page, 'report-campaign.png');
  await page.close();
  const run = await open(path.join(work, 'campaign', first));
  await commonChecks('campaign run page', run.page, run.log);
  check((await run.page.$('#back')) !== null, 'campaign run page: no link back to the campaign');
  await run.page.close();
}

// --- bad input: pages that say what happened
for (const [dir, pattern] of [['interrupted', /^Interrupted/], ['failed', /^No summary\.json/], ['nothing', /^No run of this campaign/]]) {
  const { page, log } = await open(path.join(work, dir, 'report.html'));
  await commonChecks(dir, page, log);
  const status = await page.textContent('#status');
  check(pattern.test(status), `${dir}: status "${status}"`);
  if (dir === 'failed') check((await page.content()).includes('cells, expected'), 'failed: the broken series.csv row is not reported');
  await screenshot(page, `report-${dir}.png`);
  await page.close();
}

await browser.close();
if (failures.length > 0) {
  for (const f of failures) console.log('FAIL: ' + f);
  process.exit(1);
}
console.log(`report pages: all checks passed; screenshots in ${shots}`);
