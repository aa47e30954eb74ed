// The page's pre-roll view in Chromium: the tube sample interpolated over N frames, coloured by face
// area deviation, on the shared timeline; Poisson against linear; the link reopens the same frame;
// bad parameters keep the previous result.
import { afterAll, beforeAll, describe, expect, inject, it } from 'vitest';
import { defaultState, encodeState } from '../../web/app/state.mjs';
import { paramDefaults } from '../../wasm/js/params.mjs';
import { canvasStats, launch, openPage, settled } from './browser.mjs';

let browser;
beforeAll(async () => {
  browser = await launch();
});
afterAll(async () => browser?.close());

const open = (hash = '') => openPage(browser, inject('baseUrl') + hash);
const prerollLink = (patch = {}, params = {}) =>
  '#' + encodeState({ ...defaultState(), mode: 'preroll', playing: false, ...patch, params: { ...paramDefaults(), ...params } });
const errors = (page) => page.locator('#notice li.error').allInnerTexts();
const numbers = (page) => page.evaluate(() => window.__rigless.preroll);
const counter = (page) => page.locator('#frame-counter').innerText();
const drawn = (page) => page.evaluate(() => new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(r))));
const middle = { x0: 0.3, y0: 0.08, x1: 0.7, y1: 0.92 };
async function setNumber(page, key, value) {
  const input = page.locator(`[data-param="${key}"] input`).first();
  await input.fill(String(value));
  await input.press('Enter');
}

describe('pre-roll view', () => {
  it('a pre-roll link opens on the tube, coloured, with a legend, and frames change the picture', async () => {
    const { page, state, logs } = await open(prerollLink({ frame: 12 }));
    expect(state, `${(await errors(page)).join('\n')}\n${logs.join('\n')}`).toBe('ready');
    expect(await errors(page)).toEqual([]);
    expect(await counter(page)).toBe('12 / 24');
    expect(await page.locator('#preroll-legend').isVisible()).toBe(true);
    await drawn(page);
    const mid = await canvasStats(page, middle);
    // The tube fills a good part of the view in many shades (lit, per-face colours).
    expect(mid.nonBackground / mid.pixels).toBeGreaterThan(0.05);
    expect(mid.colours).toBeGreaterThan(30);
    const n = await numbers(page);
    expect(n.frame).toBe(12);
    expect(n.method).toBe('poisson');
    expect(n.frameP95).toBeGreaterThan(0);

    await page.locator('#scrub').fill('0');
    expect(await counter(page)).toBe('0 / 24');
    await drawn(page);
    const first = await canvasStats(page, middle);
    expect(first.checksum).not.toBe(mid.checksum);
    // Frame 0 is the aligned neutral: every face keeps its area.
    expect((await numbers(page)).frameP95).toBeLessThan(1e-3);
    await page.close();
  });

  it("shot frame numbers: with endFrame 1001 the timeline counts 977 … 1001, the target last; a settle is accepted", async () => {
    const { page, state } = await open(prerollLink({ frame: 12 }, { 'preroll.endFrame': 1001, 'preroll.settle': 6 }));
    expect(state).toBe('ready');
    expect(await errors(page)).toEqual([]);
    expect(await counter(page)).toBe('989 / 1001');
    await page.locator('#scrub').fill('24');
    expect(await counter(page)).toBe('1001 / 1001');
    await setNumber(page, 'preroll.endFrame', 0);
    expect(await counter(page)).toBe('24 / 24');
    await page.close();
  });

  it('linear blending deviates far more than Poisson, in the readout and on screen', async () => {
    const { page, state } = await open(prerollLink({ frame: 12 }));
    expect(state).toBe('ready');
    await drawn(page);
    const poisson = await numbers(page);
    const poissonPicture = await canvasStats(page, middle);
    await page.selectOption('[data-param="preroll.method"] select', 'linear');
    await expect.poll(async () => (await numbers(page))?.method).toBe('linear');
    await drawn(page);
    const linear = await numbers(page);
    expect(linear.p95).toBeGreaterThan(3 * poisson.p95);
    expect(linear.frameP95).toBeGreaterThan(3 * poisson.frameP95);
    expect((await canvasStats(page, middle)).checksum).not.toBe(poissonPicture.checksum);
    expect(await page.locator('#preroll-readout').innerText()).toContain('linear');
    await page.close();
  });

  it('the mode switch in the panel shows the pre-roll and plays it on the timeline', async () => {
    const { page, state } = await open();
    expect(state).toBe('ready');
    await page.selectOption('[data-control="mode"] select', 'preroll');
    await expect.poll(() => numbers(page)).not.toBeNull();
    expect((await settled(page)).mode).toBe('preroll');
    // Playing: the frame advances through 0..N.
    await expect.poll(async () => (await numbers(page)).frame).toBeGreaterThan(2);
    expect(await counter(page)).toMatch(/^\d+ \/ 24$/);
    await page.close();
  });

  it('a copied link reopens the same pre-roll frame, method and parameters', async () => {
    const { page } = await open(prerollLink({ frame: 3 }));
    await setNumber(page, 'preroll.frames', 30);
    await setNumber(page, 'preroll.bend', 120);
    await page.selectOption('[data-param="preroll.method"] select', 'linear');
    await page.locator('#scrub').fill('17');
    await expect.poll(async () => (await numbers(page))?.frame).toBe(17);
    const saved = await settled(page);
    expect(saved).toMatchObject({ mode: 'preroll', frame: 17 });
    expect(saved.params).toMatchObject({ 'preroll.frames': 30, 'preroll.bend': 120, 'preroll.method': 'linear' });
    const before = await numbers(page);
    await drawn(page);
    const picture = await canvasStats(page, middle);
    const hash = await page.evaluate(() => location.hash);
    await page.close();

    const again = await open(hash);
    expect(again.state).toBe('ready');
    expect(await errors(again.page)).toEqual([]);
    expect(await counter(again.page)).toBe('17 / 30');
    expect(await numbers(again.page)).toEqual(before);
    expect(await settled(again.page)).toEqual(saved);
    await drawn(again.page);
    expect((await canvasStats(again.page, middle)).checksum).toBe(picture.checksum);
    await again.page.close();
  });

  it('parameters the core refuses show a notice and keep the previous result', async () => {
    const { page } = await open(prerollLink({ frame: 5 }));
    const before = await numbers(page);
    await setNumber(page, 'preroll.hold', 60); // hold must stay below N = 24
    await expect.poll(() => errors(page)).toEqual([expect.stringMatching(/Pre-roll: .*previous result stays/)]);
    expect(await counter(page)).toBe('5 / 24');
    expect(await numbers(page)).toEqual(before);
    // A good value again rebuilds.
    await setNumber(page, 'preroll.hold', 4);
    await setNumber(page, 'preroll.frames', 40);
    await expect.poll(() => counter(page)).toBe('5 / 40');
    await page.close();
  });
});
