// The walk view in Chromium: the built-in walk adapted onto an editable terrain (issue 4). Numbers
// come from the page's adapt report (window.__rigless), pictures from the canvas.
import { afterAll, beforeAll, describe, expect, inject, it } from 'vitest';
import { decodeHash } from '../../web/app/state.mjs';
import { canvasStats, launch, openPage } from './browser.mjs';

let browser;
beforeAll(async () => {
  browser = await launch();
});
afterAll(async () => browser?.close());

const open = (hash = '') => openPage(browser, inject('baseUrl') + hash);
const errors = (page) => page.locator('#notice li.error').allInnerTexts();
const probe = (page) => page.evaluate(() => ({ adapts: __rigless.adapts, metrics: __rigless.metrics, ranges: __rigless.ranges, rootY: __rigless.rootY(60), vertices: __rigless.groundVertices }));
/** Waits for an adapt after `adapts` and for the debounce to be empty; returns the probe. */
async function adaptedAfter(page, adapts) {
  await expect.poll(() => page.evaluate(() => __rigless.adapts), { timeout: 20_000 }).toBeGreaterThan(adapts);
  await expect.poll(() => page.evaluate(() => __rigless.pending)).toBe(false);
  return probe(page);
}
const terrainOf = async (page) => decodeHash(await page.evaluate(() => location.hash)).state.terrain;

describe('walk view', () => {
  it('opens on the walk adapted onto stairs: ground, figure and metrics drawn', async () => {
    const { page, state, logs } = await open();
    expect(state, logs.join('\n')).toBe('ready');
    expect(await errors(page)).toEqual([]);
    const p = await probe(page);
    expect(p.adapts).toBe(1);
    expect(p.vertices).toBeGreaterThan(8); // stairs, not a single quad
    expect(p.metrics.maxDrift).toBeLessThan(0.01);
    expect(p.rootY).toBeGreaterThan(0.9 + 0.17); // frame 60 is up a few steps
    const stats = await canvasStats(page);
    expect(stats.nonBackground / stats.pixels).toBeGreaterThan(0.05);
    expect(stats.colours).toBeGreaterThan(30);
    const slide = await page.locator('#metrics tr[data-metric="maxDrift"]').innerText();
    expect(Number(slide.match(/-?\d+\.\d+/)[0])).toBeCloseTo(p.metrics.maxDrift * 1000, 2);
    expect(await page.locator('.contact-track').count()).toBe(p && Object.keys(p.ranges).length);
    await page.close();
  });

  it('switching the ground preset changes the adapted root height; the toggle shows the original', async () => {
    const { page } = await open();
    const stairs = await probe(page);
    await page.selectOption('[data-terrain="kind"] select', 'flat');
    const flat = await adaptedAfter(page, stairs.adapts);
    expect(stairs.rootY - flat.rootY).toBeGreaterThan(0.3);
    await page.selectOption('[data-terrain="kind"] select', 'stairsDown');
    const down = await adaptedAfter(page, flat.adapts);
    expect(flat.rootY - down.rootY).toBeGreaterThan(0.3);
    // The hash is written at most every 250 ms (browsers throttle replaceState): poll it.
    await expect.poll(async () => (await terrainOf(page)).kind).toBe('stairsDown');
    await page.locator('[data-terrain="adapted"] input').setChecked(false);
    await expect.poll(async () => (await terrainOf(page)).show).toBe('original');
    expect(await page.evaluate(() => window.rigless.view.character.meshes.visible)).toBe(true);
    await page.close();
  });

  it('a brush stroke raises the ground, re-adapts, and the link reproduces it', async () => {
    const { page } = await open();
    await page.keyboard.press('Space');
    await page.selectOption('[data-terrain="kind"] select', 'flat');
    const flat = await adaptedAfter(page, 1);
    await page.selectOption('[data-terrain="mode"] select', 'raise');
    await page.locator('[data-terrain="strength"] input').last().fill('0.2');
    await page.locator('[data-terrain="strength"] input').last().press('Enter');
    // Screen position of a ground point on the walk's path, 2 m ahead of the start.
    const at = (x, z) => page.evaluate(([x, z]) => {
      const { camera, renderer } = window.rigless.view;
      const v = camera.position.clone().set(x, 0, z).project(camera);
      const r = renderer.domElement.getBoundingClientRect();
      return [r.left + ((v.x + 1) / 2) * r.width, r.top + ((1 - v.y) / 2) * r.height];
    }, [x, z]);
    const [ax, ay] = await at(-0.3, 1.2), [bx, by] = await at(0.3, 2.4);
    await page.mouse.move(ax, ay);
    await page.mouse.down();
    await page.mouse.move(bx, by, { steps: 10 });
    await page.mouse.up();
    const painted = await adaptedAfter(page, flat.adapts);
    const t = await terrainOf(page);
    expect(t.strokes.length).toBeGreaterThan(1);
    for (const s of t.strokes) expect(s.strength).toBe(0.2);
    expect(painted.vertices).toBeGreaterThan(flat.vertices); // now a height field
    expect(painted.metrics).not.toEqual(flat.metrics);
    // Somewhere along the walk the root climbs over the bump (flat is the same walk at 0).
    const rise = await page.evaluate(() => Math.max(...Array.from({ length: 121 }, (_, f) => __rigless.rootY(f))));
    expect(rise).toBeGreaterThan(flat.rootY + 0.05);

    const again = await open(await page.evaluate(() => location.hash));
    expect(again.state).toBe('ready');
    expect(await errors(again.page)).toEqual([]);
    const reopened = await probe(again.page);
    expect(reopened.metrics).toEqual(painted.metrics);
    expect(reopened.rootY).toBe(painted.rootY);
    expect(reopened.vertices).toBe(painted.vertices);
    await page.close();
    await again.page.close();
  });

  it('a drag on a contact track adds a manual contact that wins over detection', async () => {
    const { page } = await open();
    await page.keyboard.press('Space');
    const before = await probe(page);
    const [point, ranges] = Object.entries(before.ranges).find(([, r]) => r.length >= 2);
    // Frames strictly between the first two contacts: the foot is up there.
    const first = ranges[0][1] + 2, last = ranges[1][0] - 2;
    expect(last).toBeGreaterThan(first);
    const box = await page.locator(`.contact-track[data-point="${point}"]`).boundingBox();
    const frames = await page.evaluate(() => window.rigless.view.character.info.clips[0].frames);
    const x = (f) => box.x + (f / (frames - 1)) * box.width;
    await page.mouse.move(x(first + 0.3), box.y + box.height / 2);
    await page.mouse.down();
    await page.mouse.move(x(last - 0.3), box.y + box.height / 2, { steps: 5 });
    await page.mouse.up();
    const after = await adaptedAfter(page, before.adapts);
    await expect.poll(async () => (await terrainOf(page)).tags.length).toBe(1);
    const tag = (await terrainOf(page)).tags[0];
    expect(tag).toMatchObject({ point, down: true });
    expect(after.ranges[point]).not.toEqual(ranges);
    // The tagged frames are now in contact.
    const mid = Math.round((tag.first + tag.last) / 2);
    expect(after.ranges[point].some(([a, b]) => mid >= a && mid <= b)).toBe(true);
    await page.close();
  });

  it('an edit is adapted in the worker with its stage shown; quick edits end on the last one', async () => {
    const { page } = await open();
    expect(await page.evaluate(() => __rigless.worker)).toBe(true);
    const before = await probe(page);
    await page.evaluate(() => {
      window.__stages = [];
      const el = document.getElementById('adapt-status');
      new MutationObserver(() => el.dataset.stage && __stages.push(el.dataset.stage)).observe(el, { attributes: true });
    });
    await page.selectOption('[data-terrain="kind"] select', 'slope');
    const slope = await adaptedAfter(page, before.adapts);
    expect(Math.abs(slope.rootY - before.rootY)).toBeGreaterThan(0.05);
    expect(await page.evaluate(() => __stages)).toEqual(expect.arrayContaining(['waiting', 'ground', 'adapting', 'copying the result']));
    expect(await page.locator('#adapt-status').isHidden()).toBe(true);
    // A second edit while the first one is in the worker: the result shown is the last edit's.
    const seen = await page.evaluate(() => __stages.length);
    await page.selectOption('[data-terrain="kind"] select', 'stairsDown');
    await expect.poll(() => page.evaluate((n) => __stages.slice(n).includes('ground'), seen)).toBe(true);
    await page.selectOption('[data-terrain="kind"] select', 'flat');
    await expect.poll(() => page.evaluate(() => __rigless.pending), { timeout: 20_000 }).toBe(false);
    const last = await probe(page);
    await expect.poll(async () => (await terrainOf(page)).kind).toBe('flat');
    const again = await open(await page.evaluate(() => location.hash));
    const reopened = await probe(again.page); // adapted on the page at load: the same numbers
    expect(reopened.metrics).toEqual(last.metrics);
    expect(reopened.rootY).toBe(last.rootY);
    expect(reopened.vertices).toBe(last.vertices);
    expect(await errors(page)).toEqual([]);
    await page.close();
    await again.page.close();
  });

  it('without the worker (its script cannot load) edits are adapted on the page', async () => {
    const { page: p2, state } = await openPage(browser, inject('baseUrl'), { before: (pg) => pg.route(/adapt-worker[^/]*\.js/, (route) => route.abort()) });
    expect(state).toBe('ready');
    const before = await probe(p2);
    await p2.selectOption('[data-terrain="kind"] select', 'flat');
    const flat = await adaptedAfter(p2, before.adapts);
    expect(await p2.evaluate(() => __rigless.worker)).toBe(false);
    expect(before.rootY - flat.rootY).toBeGreaterThan(0.3);
    expect(await errors(p2)).toEqual([]);
    await p2.close();
  });

  it('a bad ground file gives a notice and keeps the previous result', async () => {
    const { page } = await open();
    const before = await probe(page);
    await page.setInputFiles('#ground-input', { name: 'broken.obj', mimeType: 'text/plain', buffer: Buffer.from('v 0 0\nf 1 2 9\n') });
    await expect.poll(async () => (await errors(page)).length).toBe(1);
    expect((await errors(page))[0]).toContain('broken.obj');
    await page.setInputFiles('#ground-input', { name: 'empty.glb', mimeType: 'model/gltf-binary', buffer: Buffer.from([0x67, 0x6c, 0x54, 0x46, 2, 0, 0, 0]) });
    await expect.poll(async () => (await errors(page)).length).toBe(2);
    expect((await errors(page))[1]).toContain('empty.glb');
    expect(await probe(page)).toEqual(before);
    expect((await terrainOf(page)).kind).toBe('stairsUp');
    await page.close();
  });
});
