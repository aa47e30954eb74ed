// The page as an editor (issue 18) in Chromium: undo and redo give back exactly the earlier link
// and result, `?` lists every key, keys never fire while typing, and the ghost of the original,
// the contact discs, the ankle trails and the side-by-side compare each change the picture.
import { afterAll, beforeAll, describe, expect, inject, it } from 'vitest';
import { defaultState, encodeState } from '../../web/app/state.mjs';
import { paramDefaults } from '../../wasm/js/params.mjs';
import { defaultCrowd } from '../../web/views/crowd/crowd-state.mjs';
import { defaultPreroll } from '../../web/views/preroll/preroll-state.mjs';
import { canvasStats, launch, openPage, settled } from './browser.mjs';

let browser;
beforeAll(async () => {
  browser = await launch();
});
afterAll(async () => browser?.close());

const open = (hash = '') => openPage(browser, inject('baseUrl') + hash);
const errors = (page) => page.locator('#notice li.error').allInnerTexts();
const consoleErrors = (logs) => logs.filter((l) => l.startsWith('error') || l.startsWith('pageerror'));
/** The adapted result in numbers: what the page's adapt report and pose say. */
const result = (page) => page.evaluate(() => ({ metrics: __rigless.metrics, ranges: __rigless.ranges, rootY: __rigless.rootY(60), vertices: __rigless.groundVertices }));
const adapts = (page) => page.evaluate(() => __rigless.adapts);
/** Waits for an adapt after `n` and for nothing to be pending; returns the result. */
async function adaptedAfter(page, n) {
  await expect.poll(() => adapts(page), { timeout: 20_000 }).toBeGreaterThan(n);
  await expect.poll(() => page.evaluate(() => __rigless.pending)).toBe(false);
  return result(page);
}
/** Waits until the page has drawn once more. */
const drawn = (page) => page.evaluate(() => new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(r))));
const picture = async (page) => {
  await drawn(page);
  return canvasStats(page);
};
const frame = (page) => page.evaluate(() => window.rigless.store.get().frame);

/** A paused page on flat ground with the raise brush at 0.2 m. */
async function flatWithBrush() {
  const opened = await open();
  const { page } = opened;
  expect(opened.state, opened.logs.join('\n')).toBe('ready');
  await page.keyboard.press('Space');
  const n = await adapts(page);
  await page.selectOption('[data-terrain="kind"] select', 'flat');
  await adaptedAfter(page, n);
  await page.selectOption('[data-terrain="mode"] select', 'raise');
  await page.locator('[data-terrain="strength"] input').last().fill('0.2');
  await page.locator('[data-terrain="strength"] input').last().press('Enter');
  return opened;
}

/** Screen position of ground point (x, 0, z). */
const screenAt = (page, x, z) => page.evaluate(([x, z]) => {
  const { camera, renderer } = window.rigless.view;
  const v = camera.position.clone().set(x, 0, z).project(camera);
  const r = renderer.domElement.getBoundingClientRect();
  return [r.left + ((v.x + 1) / 2) * r.width, r.top + ((1 - v.y) / 2) * r.height];
}, [x, z]);

describe('the page as an editor', () => {
  it('two undos give back the first link and result after a brush stroke and a parameter change; redo the edited ones', async () => {
    const { page, logs } = await flatWithBrush();
    const link0 = await settled(page);
    const result0 = await result(page);
    expect(await page.locator('#undo').isEnabled()).toBe(true); // the ground choice is a step

    const [ax, ay] = await screenAt(page, -0.3, 1.2), [bx, by] = await screenAt(page, 0.3, 2.4);
    let n = await adapts(page);
    await page.mouse.move(ax, ay);
    await page.mouse.down();
    await page.mouse.move(bx, by, { steps: 10 });
    await page.mouse.up();
    const result1 = await adaptedAfter(page, n);
    const link1 = await settled(page);
    expect(link1.terrain.strokes.length).toBeGreaterThan(1);
    expect(result1.vertices).toBeGreaterThan(result0.vertices); // the painted height field
    expect(result1.rootY).not.toBe(result0.rootY);
    expect(await page.getAttribute('#undo', 'title')).toContain('brush stroke');

    n = await adapts(page);
    await page.locator('.lil-title', { hasText: 'Terrain adaptation' }).click(); // its folder opens closed
    const input = page.locator('[data-param="terrain.rootHalflife"] input').first();
    await input.fill('0.6');
    await input.press('Enter');
    const result2 = await adaptedAfter(page, n);
    const link2 = await settled(page);
    expect(link2.params['terrain.rootHalflife']).toBe(0.6);
    expect(result2.rootY).not.toBe(result1.rootY);
    expect(await page.evaluate(() => __rigless.history)).toEqual({ undo: 3, redo: 0 }); // ground, stroke, parameter

    // Undo with the toolbar button, then with the key (the focus is off the field).
    n = await adapts(page);
    await page.click('#undo');
    expect(await adaptedAfter(page, n)).toEqual(result1);
    expect(await settled(page)).toEqual(link1);
    n = await adapts(page);
    await page.keyboard.press('Control+z');
    expect(await adaptedAfter(page, n)).toEqual(result0);
    expect(await settled(page)).toEqual(link0);
    expect(await page.evaluate(() => __rigless.history)).toEqual({ undo: 1, redo: 2 });

    n = await adapts(page);
    await page.keyboard.press('Control+Shift+z');
    expect(await adaptedAfter(page, n)).toEqual(result1);
    expect(await settled(page)).toEqual(link1);
    n = await adapts(page);
    await page.keyboard.press('Control+y');
    expect(await adaptedAfter(page, n)).toEqual(result2);
    expect(await settled(page)).toEqual(link2);
    expect(await page.evaluate(() => __rigless.history)).toEqual({ undo: 3, redo: 0 });
    expect(await page.locator('#redo').isDisabled()).toBe(true);

    expect(await errors(page)).toEqual([]);
    expect(consoleErrors(logs), logs.join("\n")).toEqual([]);
    await page.close();
  });

  it('one slider drag is one step', async () => {
    const { page, logs } = await open();
    await page.keyboard.press('Space');
    const slider = page.locator('[data-terrain="riser"] .lil-slider');
    const box = await slider.boundingBox();
    const riser0 = (await settled(page)).terrain.riser;
    await page.mouse.move(box.x + box.width * 0.3, box.y + box.height / 2);
    await page.mouse.down();
    for (const f of [0.35, 0.4, 0.5, 0.6]) await page.mouse.move(box.x + box.width * f, box.y + box.height / 2, { steps: 3 });
    await page.mouse.up();
    const riser1 = (await settled(page)).terrain.riser;
    expect(riser1).not.toBe(riser0);
    await expect.poll(() => page.evaluate(() => __rigless.history)).toEqual({ undo: 1, redo: 0 });
    await page.keyboard.press('Control+z');
    expect((await settled(page)).terrain.riser).toBe(riser0);
    await expect.poll(() => page.evaluate(() => __rigless.pending), { timeout: 20_000 }).toBe(false);
    expect(consoleErrors(logs), logs.join("\n")).toEqual([]);
    await page.close();
  });

  it('? lists every key, undo among them; no key fires while typing in a field', async () => {
    const { page, logs } = await open();
    await page.keyboard.press('Space');
    expect(await page.locator('#keymap').isHidden()).toBe(true);
    await page.keyboard.press('?');
    expect(await page.locator('#keymap').isVisible()).toBe(true);
    const text = await page.locator('#keymap').innerText();
    for (const what of ['play / pause', 'step one frame', 'contact change', 'original', 'adapted', 'ghost', 'frame the character', 'undo', 'redo'])
      expect(text).toContain(what);
    await page.keyboard.press('Escape');
    expect(await page.locator('#keymap').isHidden()).toBe(true);
    await page.click('#keys');
    expect(await page.locator('#keymap').isVisible()).toBe(true);
    await page.click('#keymap');
    expect(await page.locator('#keymap').isHidden()).toBe(true);

    // Typing in a number field: its letters and ? are text, the ghost and the key list stay off.
    const speed = page.locator('[data-param="view.speed"] input').first();
    await speed.click();
    await page.keyboard.type('g?c ');
    expect(await page.locator('#keymap').isHidden()).toBe(true);
    const s = await settled(page);
    expect(s.params['view.ghost']).toBe(false);
    expect(s.params['view.compare']).toBe(false);
    expect(s.playing).toBe(false);

    // Jump to the next contact change from frame 0: a frame where a foot point lands or lifts.
    await page.locator('#scrub').focus();
    await page.keyboard.press('Home');
    expect(await frame(page)).toBe(0);
    await page.keyboard.press('Shift+ArrowRight');
    const ranges = Object.values(await page.evaluate(() => __rigless.ranges)).flat();
    const changes = ranges.flatMap(([a, b]) => [a, b + 1]).filter((f) => f > 0).sort((a, b) => a - b);
    expect(await frame(page)).toBe(changes[0]);
    await page.keyboard.press('Shift+ArrowRight');
    expect(await frame(page)).toBe(changes.find((f) => f > changes[0]));
    await page.keyboard.press('Shift+ArrowLeft');
    expect(await frame(page)).toBe(changes[0]);
    expect(consoleErrors(logs), logs.join("\n")).toEqual([]);
    await page.close();
  });

  it('the ghost of the original draws over the adapted walk (toggle and opacity in the link)', async () => {
    const { page, logs } = await open();
    await page.keyboard.press('Space');
    await page.locator('#scrub').fill('60');
    const plain = await picture(page);
    await page.keyboard.press('g');
    expect((await settled(page)).params['view.ghost']).toBe(true);
    expect(await page.evaluate(() => __rigless.display.ghost)).toBe(true);
    const ghost = await picture(page);
    expect(ghost.checksum).not.toBe(plain.checksum);
    expect(ghost.nonBackground).toBeGreaterThan(plain.nonBackground); // the original walks below the adapted, on the flat
    const input = page.locator('[data-param="view.ghostOpacity"] input').first();
    await input.fill('0.9');
    await input.press('Enter');
    expect((await settled(page)).params['view.ghostOpacity']).toBe(0.9);
    expect((await picture(page)).checksum).not.toBe(ghost.checksum);
    await page.keyboard.press('g');
    expect((await picture(page)).checksum).toBe(plain.checksum);
    expect(await page.evaluate(() => __rigless.history)).toEqual({ undo: 0, redo: 0 }); // a view choice, not an edit
    expect(consoleErrors(logs), logs.join("\n")).toEqual([]);
    await page.close();
  });

  it('contact discs sit where the feet are locked, the ankle trails draw, each toggled', async () => {
    const { page, logs } = await open();
    await page.keyboard.press('Space');
    const ranges = await page.evaluate(() => __rigless.ranges);
    const [a, b] = Object.values(ranges).find((r) => r.length)[0];
    await page.locator('#scrub').fill(String(Math.round((a + b) / 2)));
    const plain = await picture(page);
    await page.keyboard.press('m');
    await drawn(page);
    expect((await page.evaluate(() => __rigless.display)).discs.adapted).toBeGreaterThan(0);
    const marked = await picture(page);
    expect(marked.checksum).not.toBe(plain.checksum);
    await page.keyboard.press('m');
    expect((await picture(page)).checksum).toBe(plain.checksum);
    await page.keyboard.press('t');
    const trails = await picture(page);
    expect(trails.checksum).not.toBe(plain.checksum);
    expect(trails.nonBackground).toBeGreaterThan(plain.nonBackground);
    const s = await settled(page);
    expect([s.params['view.markers'], s.params['view.trails']]).toEqual([false, true]);
    // The original's discs show with the original.
    await page.keyboard.press('m');
    await page.keyboard.press('o');
    await drawn(page);
    const d = await page.evaluate(() => __rigless.display.discs);
    expect(d.original).toBeGreaterThan(0);
    expect(d.adapted).toBe(0);
    expect(consoleErrors(logs), logs.join("\n")).toEqual([]);
    await page.close();
  });

  it('compare shows original | adapted side by side with one camera and frame', async () => {
    const { page, logs } = await open();
    await page.keyboard.press('Space');
    await page.locator('#scrub').fill('10'); // both figures in the framed view
    const plain = await picture(page);
    await page.keyboard.press('c');
    await drawn(page);
    expect(await page.evaluate(() => __rigless.display.compare)).toBe(true);
    const both = await picture(page);
    expect(both.checksum).not.toBe(plain.checksum);
    const left = await canvasStats(page, { x0: 0, y0: 0.1, x1: 0.5, y1: 0.9 });
    const right = await canvasStats(page, { x0: 0.5, y0: 0.1, x1: 1, y1: 0.9 });
    expect(left.checksum).not.toBe(right.checksum);
    // One frame for both: a step changes each half.
    await page.keyboard.press('ArrowRight');
    await drawn(page);
    expect((await canvasStats(page, { x0: 0, y0: 0.1, x1: 0.5, y1: 0.9 })).checksum).not.toBe(left.checksum);
    expect((await canvasStats(page, { x0: 0.5, y0: 0.1, x1: 1, y1: 0.9 })).checksum).not.toBe(right.checksum);
    await page.keyboard.press('c');
    await page.keyboard.press('ArrowLeft');
    expect((await picture(page)).checksum).toBe(plain.checksum);
    expect(consoleErrors(logs), logs.join("\n")).toEqual([]);
    await page.close();
  });

  it('in compare the brush paints where the pointer is in either half', async () => {
    const { page, logs } = await flatWithBrush();
    await settled(page);
    await page.keyboard.press('c');
    await drawn(page);
    expect(await page.evaluate(() => __rigless.display.compare)).toBe(true);
    // Screen position of ground point (x, 0, z) in one half: each half is drawn at half the aspect.
    const halfAt = (x, z, side) => page.evaluate(([x, z, side]) => {
      const { camera, renderer } = window.rigless.view;
      const r = renderer.domElement.getBoundingClientRect();
      const c = camera.clone();
      c.aspect = r.width / 2 / r.height;
      c.updateProjectionMatrix();
      const v = c.position.clone().set(x, 0, z).project(c);
      return [r.left + (side + (v.x + 1) / 2) * (r.width / 2), r.top + ((1 - v.y) / 2) * r.height];
    }, [x, z, side]);
    // The flat ground point (y = 0) under screen point (sx, sy) of one half, by the page's own camera.
    const groundUnder = (sx, sy, side) => page.evaluate(([sx, sy, side]) => {
      const { camera, renderer } = window.rigless.view;
      const r = renderer.domElement.getBoundingClientRect();
      const c = camera.clone();
      c.aspect = r.width / 2 / r.height;
      c.updateProjectionMatrix();
      const ndc = [((sx - r.left) / (r.width / 2) - side) * 2 - 1, -((sy - r.top) / r.height) * 2 + 1];
      const p = c.position.clone().set(ndc[0], ndc[1], 0.5).unproject(c).sub(c.position);
      const t = -c.position.y / p.y;
      return [c.position.x + t * p.x, c.position.z + t * p.z];
    }, [sx, sy, side]);
    const [lx, ly] = await halfAt(-0.3, 1.2, 0);
    // Left: a ground point's own screen position; right: the same place in that half moved a
    // quarter of the half to the right (off the left half's dab, which raised the ground there).
    const half = (await page.evaluate(() => window.rigless.view.renderer.domElement.getBoundingClientRect().width)) / 2;
    for (const [side, sx, sy] of [[0, lx, ly], [1, lx + 1.25 * half, ly]]) {
      expect(await page.evaluate(([a, b]) => document.elementFromPoint(a, b) === window.rigless.view.renderer.domElement, [sx, sy])).toBe(true);
      const [x, z] = await groundUnder(sx, sy, side);
      const n = await adapts(page);
      await page.mouse.move(sx, sy);
      await page.mouse.down();
      await page.mouse.move(sx + 1, sy, { steps: 2 });
      await page.mouse.up();
      await adaptedAfter(page, n);
      const dab = (await settled(page)).terrain.strokes.at(-1);
      expect(Math.hypot(dab.x - x, dab.z - z)).toBeLessThan(0.02);
    }
    expect(consoleErrors(logs), logs.join("\n")).toEqual([]);
    await page.close();
  });

  it('the ghost of the original draws over the crowd\'s nearest agents', async () => {
    const link = '#' + encodeState({ ...defaultState(), mode: 'crowd', frame: 60, playing: false, crowd: { ...defaultCrowd(), count: 9, spacing: 1.2 } });
    const { page, state, logs } = await open(link);
    expect(state, logs.join('\n')).toBe('ready');
    await expect.poll(async () => (await page.evaluate(() => __rigless.crowd))?.status, { timeout: 90_000, interval: 250 }).toBe('done');
    const plain = await picture(page);
    expect((await page.evaluate(() => __rigless.crowd)).ghosts).toBe(0);
    await page.keyboard.press('g');
    await expect.poll(async () => (await page.evaluate(() => __rigless.crowd)).ghosts).toBeGreaterThan(0);
    const ghost = await picture(page);
    expect(ghost.checksum).not.toBe(plain.checksum);
    await page.keyboard.press('g');
    await expect.poll(async () => (await page.evaluate(() => __rigless.crowd)).ghosts).toBe(0);
    expect((await picture(page)).checksum).toBe(plain.checksum);
    expect(await errors(page)).toEqual([]);
    expect(consoleErrors(logs), logs.join("\n")).toEqual([]);
    await page.close();
  });

  it('pre-roll: undo takes back a proposed intermediate shape, then the manual alignment; redo does them again', async () => {
    const link = '#' + encodeState({ ...defaultState(), mode: 'preroll', playing: false, frame: 12,
      params: { ...paramDefaults(), 'preroll.bend': 170, 'preroll.twist': 170, 'preroll.align': 'manual' }, preroll: defaultPreroll() });
    const { page, state, logs } = await open(link);
    expect(state, logs.join('\n')).toBe('ready');
    const numbers = () => page.evaluate(() => window.__rigless.preroll);
    const edit = (name) => page.locator(`[data-edit="${name}"]`);
    const link0 = await settled(page), numbers0 = await numbers();
    await edit('align.rz').locator('input').first().fill('30');
    await edit('align.rz').locator('input').first().press('Enter');
    await expect.poll(async () => (await numbers()).centroid).not.toEqual(numbers0.centroid);
    const link1 = await settled(page), numbers1 = await numbers();
    expect(link1.preroll.align.rotate).toEqual([0, 0, 30]);
    await edit('via.propose').locator('button').click();
    await expect.poll(async () => (await numbers()).keyFrames).toEqual([0, 12, 24]);
    const link2 = await settled(page), numbers2 = await numbers();
    expect(await page.getAttribute('#undo', 'title')).toContain('intermediate shapes');

    await page.click('#undo');
    await expect.poll(numbers).toEqual(numbers1);
    expect(await settled(page)).toEqual(link1);
    await page.keyboard.press('Control+z');
    await expect.poll(numbers).toEqual(numbers0);
    expect(await settled(page)).toEqual(link0);
    await page.keyboard.press('Control+Shift+z');
    await expect.poll(numbers).toEqual(numbers1);
    await page.click('#redo');
    await expect.poll(numbers).toEqual(numbers2);
    expect(await settled(page)).toEqual(link2);
    // Shift+arrows step through the key shapes here.
    await page.keyboard.press('Home');
    await page.keyboard.press('Shift+ArrowRight');
    expect((await settled(page)).frame).toBe(12);
    await page.keyboard.press('Shift+ArrowRight');
    expect((await settled(page)).frame).toBe(24);
    expect(await errors(page)).toEqual([]);
    expect(consoleErrors(logs), logs.join('\n')).toEqual([]);
    await page.close();
  });

  it('a content choice and a crowd layout are steps: undo shows the walk again, then the earlier crowd', async () => {
    const { page, logs } = await open();
    await page.keyboard.press('Space');
    const link0 = await settled(page), result0 = await result(page);
    await page.selectOption('[data-control="sample"] select', 'mannequin');
    await expect.poll(() => page.locator('#content-label').innerText()).toBe('sample: mannequin');
    expect(await page.getAttribute('#undo', 'title')).toContain('content');
    const n = await adapts(page);
    await page.click('#undo');
    await expect.poll(() => page.locator('#content-label').innerText()).toBe('sample: walk');
    expect(await adaptedAfter(page, n)).toEqual(result0);
    expect({ ...(await settled(page)), frame: 0, camera: null, playing: false }).toEqual({ ...link0, frame: 0, camera: null, playing: false });

    await page.selectOption('[data-control="mode"] select', 'crowd');
    const count = page.locator('[data-crowd="count"] input').last();
    await count.fill('4');
    await count.press('Enter');
    await expect.poll(async () => (await page.evaluate(() => __rigless.crowd))?.agents.length, { timeout: 60_000 }).toBe(4);
    await page.click('#undo');
    await expect.poll(async () => (await settled(page)).crowd.count).toBe(defaultCrowd().count);
    await expect.poll(async () => (await page.evaluate(() => __rigless.crowd))?.agents.length, { timeout: 60_000 }).toBe(defaultCrowd().count);
    expect(await errors(page)).toEqual([]);
    expect(consoleErrors(logs), logs.join('\n')).toEqual([]);
    await page.close();
  });
});
