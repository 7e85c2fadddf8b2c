// The top of a report page as a PNG (the README's screenshots, docs/REPORTS.md), in Debian's
// headless Chromium through playwright-core, offline like the browser test.
// Usage: node screenshot.mjs PAGE.html OUT.png [WIDTH HEIGHT]
import fs from 'node:fs';
import os from 'node:os';
import path from 'node:path';
import { pathToFileURL } from 'node:url';
import { chromium } from 'playwright-core';

const [page_file, out, width = '1200', height = '1500'] = process.argv.slice(2);
if (!page_file || !out) {
  console.error('usage: node screenshot.mjs PAGE.html OUT.png [WIDTH HEIGHT]');
  process.exit(2);
}
const profile = fs.mkdtempSync(path.join(os.tmpdir(), 'grancal-shot-'));
const browser = await chromium.launchPersistentContext(profile, {
  executablePath: '/usr/bin/chromium',
  headless: true,
  viewport: { width: Number(width), height: Number(height) },
  args: ['--headless', '--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run', '--disable-background-networking',
         '--disable-component-update', '--disable-sync'],
});
const page = await browser.newPage();
await page.route(/^(?!file:|data:|about:|blob:)/, (route) => route.abort());
await page.goto(pathToFileURL(path.resolve(page_file)).href);
await page.waitForFunction(() => document.body.dataset.plots === 'ready', null, { timeout: 30000 });
await page.screenshot({ path: out });
await browser.close();
fs.rmSync(profile, { recursive: true, force: true });
console.log(`wrote ${out}`);
