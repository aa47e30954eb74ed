// Launches Debian's Chromium through playwright-core (no browser download works here).
import { existsSync } from 'node:fs';
import { chromium } from 'playwright-core';
import { expect } from 'vitest';
import { decodeHash } from '../../web/app/state.mjs';

export const chromiumPath = '/usr/bin/chromium';

export async function launch() {
  if (!existsSync(chromiumPath)) throw new Error(`${chromiumPath} is missing: run npm test as root to install it`);
  return chromium.launch({
    executablePath: chromiumPath,
    headless: true,
    args: [
      '--no-sandbox',
      '--enable-unsafe-swiftshader',
      '--use-angle=swiftshader',
      '--ignore-gpu-blocklist',
      '--disable-background-networking',
      '--disable-component-update',
      '--disable-sync',
      '--no-first-run',
      '--disable-quic',
    ],
  });
}

/**
 * Opens the page and waits until body[data-state] is 'ready' or 'error'; returns the state.
 * before(page), if given, runs before navigation (e.g. to route test data).
 */
export async function openPage(browser, url, { before } = {}) {
  const page = await browser.newPage({ viewport: { width: 1280, height: 800 } });
  const logs = [];
  page.on('console', (m) => logs.push(`${m.type()}: ${m.text()}`));
  page.on('pageerror', (e) => logs.push(`pageerror: ${e.message}`));
  if (before) await before(page);
  await page.goto(url);
  await page.waitForFunction(() => ['ready', 'error'].includes(document.body.dataset.state), null, { timeout: 60_000 });
  const state = await page.evaluate(() => document.body.dataset.state);
  return { page, state, logs };
}

/**
 * Pixel statistics of the page's WebGL canvas (it keeps its drawing buffer) inside a region given
 * as fractions of the canvas { x0, y0, x1, y1 }: { pixels, nonBackground, colours, checksum }.
 * nonBackground counts pixels farther than 30 (sum of |ΔRGB|) from the top-left pixel's colour;
 * colours counts distinct colours at 4 bits per channel.
 */
export async function canvasStats(page, region = { x0: 0, y0: 0, x1: 1, y1: 1 }) {
  return page.evaluate((r) => {
    const gl = document.querySelector('#viewport canvas');
    const c = Object.assign(document.createElement('canvas'), { width: gl.width, height: gl.height });
    const ctx = c.getContext('2d');
    ctx.drawImage(gl, 0, 0);
    const bg = ctx.getImageData(0, 0, 1, 1).data;
    const x0 = Math.floor(r.x0 * c.width), y0 = Math.floor(r.y0 * c.height);
    const w = Math.floor((r.x1 - r.x0) * c.width), h = Math.floor((r.y1 - r.y0) * c.height);
    const d = ctx.getImageData(x0, y0, w, h).data;
    const colours = new Set();
    let nonBackground = 0, checksum = 0;
    for (let i = 0; i < d.length; i += 4) {
      if (Math.abs(d[i] - bg[0]) + Math.abs(d[i + 1] - bg[1]) + Math.abs(d[i + 2] - bg[2]) > 30) nonBackground++;
      colours.add((d[i] >> 4) * 256 + (d[i + 1] >> 4) * 16 + (d[i + 2] >> 4));
      checksum = (checksum * 31 + d[i] * 65536 + d[i + 1] * 256 + d[i + 2]) % 2147483647;
    }
    return { pixels: w * h, nonBackground, colours: colours.size, checksum };
  }, region);
}

/** Serves ../shared/data files to the page under `${baseUrl}testdata/<path>` (never copied into the repo). */
export async function serveData(page, baseUrl, readData) {
  await page.route(`${baseUrl}testdata/**`, async (route) => {
    const rel = decodeURIComponent(new URL(route.request().url()).pathname.replace(/^.*?\/testdata\//, ''));
    try {
      await route.fulfill({ status: 200, body: Buffer.from(readData(rel)), contentType: 'application/octet-stream' });
    } catch {
      await route.fulfill({ status: 404, body: 'not found' });
    }
  });
}

/** The link's state once the page has written its latest state to the hash (writes are throttled). */
export async function settled(page) {
  const read = async () => {
    const [hash, live] = await page.evaluate(() => [location.hash, window.rigless.store.get()]);
    return { link: decodeHash(hash).state, live: { ...live, frame: Number(live.frame.toFixed(3)) } };
  };
  await expect.poll(async () => { const r = await read(); return JSON.stringify(r.link) === JSON.stringify(r.live); }).toBe(true);
  return (await read()).link;
}
