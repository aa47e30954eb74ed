// The crowd mode in Chromium (issue 7): copies of the built-in walk adapted onto the walk view's
// stairs in a pool of Web Workers, drawn as skinned characters with level of detail. Numbers come
// from the page's run (window.__rigless.crowd), pictures from the canvas.
import { afterAll, beforeAll, describe, expect, inject, it } from 'vitest';
import { loadCore } from '../../wasm/js/core.mjs';
import { defaultState, encodeState } from '../../web/app/state.mjs';
import { defaultCrowd } from '../../web/views/crowd/crowd-state.mjs';
import { canvasStats, launch, openPage, settled } from './browser.mjs';

let browser;
beforeAll(async () => {
  browser = await launch();
});
afterAll(async () => browser?.close());

const linkTo = (crowd) => '#' + encodeState({ ...defaultState(), mode: 'crowd', crowd: { ...defaultCrowd(), ...crowd } });
const open = (hash = '') => openPage(browser, inject('baseUrl') + hash);
const errors = (page) => page.locator('#notice li.error').allInnerTexts();
const run = (page) => page.evaluate(() => __rigless.crowd);
const finished = (page, timeout = 90_000) =>
  expect.poll(async () => (await run(page))?.status, { timeout, interval: 250 }).toBe('done');
/** Root (joint 0) of every adapted agent at clip frame f. */
const roots = (page, f) => page.evaluate((f) => __rigless.crowd.agents.map((_, i) => __rigless.crowdJoint(i, f, 0)), f);

describe('crowd mode', () => {
  it('50 agents: the bar reaches 100 %, one instance per agent, each on its spot, drawn on the canvas', async () => {
    const { page, state, logs } = await open(linkTo({ count: 50, spacing: 1.2 }));
    expect(state, logs.join('\n')).toBe('ready');
    await finished(page);
    expect(await errors(page), logs.join('\n')).toEqual([]);
    const r = await run(page);
    expect(r).toMatchObject({ total: 50, done: 50, failed: 0, drawn: 50 });
    expect(r.workers).toBeGreaterThanOrEqual(1);
    expect(await page.locator('#crowd-bar').getAttribute('aria-valuenow')).toBe('100');
    expect(await page.locator('#crowd-progress').innerText()).toContain('50 / 50 agents');
    // Level of detail: the nearest agents as the mannequin, the others as capsule bodies, every agent once.
    expect(r.instances.near + r.instances.far).toBe(50);
    expect(r.instances.near).toBeGreaterThan(0);
    expect(r.instances.far).toBeGreaterThan(0);
    // Every agent starts where the layout put it, and stands on the stairs' ground.
    const starts = await roots(page, 0);
    r.agents.forEach((a, i) => {
      expect(Math.hypot(starts[i][0] - a.position[0], starts[i][2] - a.position[1])).toBeLessThan(0.02);
    });
    expect(new Set(starts.map((p) => p[0].toFixed(2) + p[2].toFixed(2))).size).toBe(50);
    // Feet stay on the stairs: the typical agent sinks under 1 cm (the core's adapt, turned walks
    // included; one agent in 50 crossing the risers at a slant may sink more).
    const sinks = [...r.sinks].sort((a, b) => a - b);
    expect(sinks[25]).toBeLessThan(0.01);
    expect(sinks.filter((x) => x > 0.02).length).toBeLessThanOrEqual(2);
    // Up the stairs: some agents' roots end higher than they started.
    const ends = await roots(page, 120);
    expect(Math.max(...ends.map((p, i) => p[1] - starts[i][1]))).toBeGreaterThan(0.5);
    // The agents are on the canvas: hiding them changes many pixels.
    await page.keyboard.press('Space');
    const shown = await canvasStats(page);
    await page.evaluate(() => {
      window.rigless.view.scene.getObjectByName('crowd').visible = false;
      window.rigless.view.render();
    });
    const hidden = await canvasStats(page);
    expect(shown.nonBackground - hidden.nonBackground).toBeGreaterThan(2000);
    expect(shown.checksum).not.toBe(hidden.checksum);
    await page.close();
  });

  it('a link asking for too many agents and an absurd spacing says so; cancel stops a 1,000-agent run at once', async () => {
    const { page, state } = await open(linkTo({ count: 5000, spacing: 1e6 }));
    expect(state).toBe('ready');
    const notes = (await errors(page)).join('\n');
    expect(notes).toMatch(/crowd\.count: 5000 is outside \[1, 1000\], using 1000/);
    expect(notes).toMatch(/crowd\.spacing: 1000000 is outside .*, using 4/);
    await expect.poll(async () => (await run(page))?.done ?? 0, { timeout: 60_000 }).toBeGreaterThanOrEqual(2);
    expect((await run(page)).total).toBe(1000);
    // The page keeps playing while the workers adapt.
    const f0 = await page.evaluate(() => window.rigless.store.get().frame);
    await expect.poll(() => page.evaluate(() => window.rigless.store.get().frame), { timeout: 20_000 }).not.toBe(f0);
    await page.click('#crowd-cancel');
    const cancelled = await run(page);
    expect(cancelled.status).toBe('cancelled');
    expect(cancelled.done).toBeLessThan(1000);
    await page.waitForTimeout(1500); // a worker still adapting would post its agent by now
    const later = await run(page);
    expect(later.done).toBe(cancelled.done);
    expect(later.drawn).toBe(cancelled.done); // what was done stays drawn
    expect(later.instances.near + later.instances.far).toBe(cancelled.done);
    expect(await page.locator('#crowd-resume').isVisible()).toBe(true);
    expect(await page.locator('#crowd-bar').getAttribute('aria-valuenow')).toBe(String(Math.floor(cancelled.done / 10)));
    // The walk view still works: switching to it shows the adapted walk.
    await page.selectOption('[data-control="mode"] select', 'walk');
    await expect.poll(() => page.evaluate(() => __rigless.metrics?.maxDrift ?? null)).not.toBe(null);
    expect(await page.locator('#crowd-progress').isVisible()).toBe(false);
    await page.close();
  });

  it('the link reopens the same crowd: same agents, same adapted joints', async () => {
    const { page } = await open(linkTo({ count: 12, spacing: 1, seed: 5, headingJitter: 30, offsetMax: 20 }));
    await finished(page);
    const first = await run(page);
    const link = await settled(page);
    expect(link.mode).toBe('crowd');
    expect(link.crowd).toEqual({ ...defaultCrowd(), count: 12, spacing: 1, seed: 5, headingJitter: 30, offsetMax: 20 });
    const joints = await roots(page, 40);
    const again = await open(await page.evaluate(() => location.hash));
    await finished(again.page);
    expect(await errors(again.page)).toEqual([]);
    expect((await run(again.page)).agents).toEqual(first.agents);
    expect(await roots(again.page, 40)).toEqual(joints);
    // A new seed from the panel is a new crowd, and the link follows.
    await again.page.locator('[data-crowd="seed"] input').last().fill('6');
    await again.page.locator('[data-crowd="seed"] input').last().press('Enter');
    await expect.poll(async () => (await settled(again.page)).crowd.seed).toBe(6);
    await expect.poll(async () => JSON.stringify((await run(again.page)).agents) !== JSON.stringify(first.agents)).toBe(true);
    await finished(again.page);
    await page.close();
    await again.page.close();
  });

  it('a loaded clip on a loaded ground: the workers get both, and the agents walk on that ground', async () => {
    const core = await loadCore();
    const walk = core.sample('walk').asset;
    const bvh = walk.export('bvh', 0);
    const frames = walk.info.clips[0].frames;
    walk.dispose();
    const { page } = await open();
    await page.setInputFiles('#file-input', { name: 'walk.bvh', mimeType: 'text/plain', buffer: Buffer.from(bvh.bytes) });
    await expect.poll(() => page.locator('#content-label').innerText()).toContain('walk.bvh');
    // A level ground 0.3 m up, as a loaded OBJ (two triangles, 60 m across).
    const obj = 'v -30 0.3 -30\nv 30 0.3 -30\nv 30 0.3 30\nv -30 0.3 30\nf 1 3 2\nf 1 4 3\n';
    await page.setInputFiles('#ground-input', { name: 'raised.obj', mimeType: 'text/plain', buffer: Buffer.from(obj) });
    await expect.poll(async () => (await settled(page)).terrain.kind).toBe('mesh');
    await page.selectOption('[data-control="mode"] select', 'crowd');
    await page.locator('[data-crowd="count"] input').last().fill('6');
    await page.locator('[data-crowd="count"] input').last().press('Enter');
    await expect.poll(async () => (await run(page))?.total, { timeout: 30_000 }).toBe(6);
    await finished(page);
    expect(await errors(page)).toEqual([]);
    const r = await run(page);
    expect(r).toMatchObject({ done: 6, failed: 0, drawn: 6 });
    // Every agent's lowest joint at mid-walk is on the raised ground (the input walks at y = 0).
    const lowest = await page.evaluate((f) => __rigless.crowd.agents.map((_, i) => {
      let y = Infinity;
      for (let j = 0; __rigless.crowdJoint(i, f, j); ++j) y = Math.min(y, __rigless.crowdJoint(i, f, j)[1]);
      return y;
    }), Math.floor(frames / 2));
    for (const y of lowest) expect(Math.abs(y - 0.3)).toBeLessThan(0.05);
    await page.close();
  });
});
