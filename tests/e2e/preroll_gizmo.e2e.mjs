// The pre-roll view's manual alignment gizmo and intermediate shapes from files (issue 5, page):
// a TransformControls drag on the neutral writes the same alignment state as the numeric controls
// (and so the link) and moves frame 0; a local OBJ of the neutral's topology becomes a key at the
// current frame that the sequence passes through; a mismatched one is refused, the result stays.
import { afterAll, beforeAll, describe, expect, inject, it } from 'vitest';
import { defaultState, encodeState } from '../../web/app/state.mjs';
import { paramDefaults } from '../../wasm/js/params.mjs';
import { defaultPreroll } from '../../web/views/preroll/preroll-state.mjs';
import { loadCore } from '../../wasm/js/core.mjs';
import { createPreroll, makeTube } from '../../wasm/js/preroll.mjs';
import { launch, openPage, settled } from './browser.mjs';

const core = await loadCore();
// The page's tube sample at its defaults, and a shape of its topology as OBJ bytes.
function tubeObj(options, name) {
  const t = makeTube(core, options);
  const r = createPreroll(core, { neutral: t.positions, triangles: t.triangles, target: t.target, frames: 1, align: 'none' });
  const bytes = Buffer.from(r.preroll.shapeObj(t.target, name).bytes);
  r.preroll.dispose();
  return { bytes, target: t.target };
}
const centroidOf = (p) => [0, 1, 2].map((k) => p.reduce((sum, x, i) => (i % 3 === k ? sum + x : sum), 0) / (p.length / 3));

let browser;
beforeAll(async () => {
  browser = await launch();
});
afterAll(async () => browser?.close());

const link = (patch = {}, params = {}) =>
  '#' + encodeState({ ...defaultState(), mode: 'preroll', playing: false, ...patch, params: { ...paramDefaults(), ...params }, preroll: defaultPreroll() });
const open = (hash) => openPage(browser, inject('baseUrl') + hash);
const numbers = (page) => page.evaluate(() => window.__rigless.preroll);
const errors = (page) => page.locator('#notice li.error').allInnerTexts();
const markers = (page, kind) => page.locator(`#preroll-keys button[data-kind="${kind}"]`).evaluateAll((b) => b.map((x) => Number(x.dataset.frame)));
const distance = (a, b) => Math.hypot(...a.map((x, k) => x - b[k]));

// A drag of the gizmo by TransformControls' own pointer code (pointerDown / pointerMove / pointerUp
// in normalised device coordinates, as its DOM handlers call them) on one axis handle.
const drag = (page, mode, axis, dx) => page.evaluate(async ({ mode, axis, dx }) => {
  const { view } = window.rigless;
  const controls = view.scene.getObjectByName('pre-roll alignment gizmo').controls;
  const handle = view.scene.getObjectByName('pre-roll alignment handle');
  await new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(r)));
  controls.setMode(mode);
  view.scene.getObjectByName('pre-roll alignment gizmo').updateMatrixWorld(true);
  const p = handle.position.clone().project(view.camera);
  // Buttons as in pointer events: 0 on down and up, -1 (no change) on a move.
  const at = (x, button) => ({ x, y: p.y + (mode === 'rotate' ? 0.15 : 0), button });
  controls.axis = axis;
  controls.pointerDown(at(p.x + (mode === 'rotate' ? 0.15 : 0), 0));
  controls.pointerMove(at(p.x + dx, -1));
  controls.pointerUp(at(p.x + dx, 0));
  return { enabled: controls.enabled, visible: view.scene.getObjectByName('pre-roll alignment gizmo').visible };
}, { mode, axis, dx });

describe('pre-roll manual alignment gizmo', () => {
  it('a drag moves / turns the neutral through the same state as the numeric controls, and the link carries it', async () => {
    const { page, state } = await open(link({ frame: 0 }, { 'preroll.align': 'manual' }));
    expect(state).toBe('ready');
    const before = await numbers(page);
    const shown = await drag(page, 'translate', 'X', 0.3);
    expect(shown).toEqual({ enabled: true, visible: true });
    await expect.poll(async () => (await settled(page)).preroll.align.translate[0]).toBeGreaterThan(0.1);
    const moved = (await settled(page)).preroll.align;
    expect(moved.translate.slice(1)).toEqual([0, 0]);
    expect(moved.rotate).toEqual([0, 0, 0]);
    // Frame 0 is the neutral moved by exactly that much; the numeric control shows the same number.
    await expect.poll(async () => (await numbers(page)).centroid[0] - before.centroid[0]).toBeCloseTo(moved.translate[0], 3);
    expect(Number(await page.locator('[data-edit="align.tx"] input').first().inputValue())).toBeCloseTo(moved.translate[0], 2);

    // Rotate mode picked in the panel; a drag on the Z ring turns the neutral about the handle.
    await page.selectOption('[data-edit="align.gizmo"] select', 'rotate');
    expect(await page.evaluate(() => window.rigless.view.scene.getObjectByName('pre-roll alignment gizmo').controls.mode)).toBe('rotate');
    await drag(page, 'rotate', 'Z', 0.4);
    await expect.poll(async () => Math.abs((await settled(page)).preroll.align.rotate[2])).toBeGreaterThan(5);
    const turned = (await settled(page)).preroll.align;
    expect(turned.translate).toEqual(moved.translate);
    await expect.poll(async () => distance((await numbers(page)).centroid, before.centroid)).toBeGreaterThan(0.5);
    const hash = await page.evaluate(() => location.hash);
    await page.close();
    const again = await open(hash);
    expect((await settled(again.page)).preroll.align).toEqual(turned);
    await again.page.close();
  });

  it('is hidden when the alignment is automatic', async () => {
    const { page } = await open(link({ frame: 0 }));
    expect(await page.evaluate(() => window.rigless.view.scene.getObjectByName('pre-roll alignment gizmo').visible)).toBe(false);
    await page.close();
  });
});

describe('intermediate shape from a file', () => {
  it('puts a key at the current frame that the sequence passes through; a mismatched mesh is refused', async () => {
    const { page, state } = await open(link({ frame: 12 }));
    expect(state).toBe('ready');
    const before = await numbers(page);
    const mid = tubeObj({ bend: 30, twist: -40 }, 'mid');
    await page.setInputFiles('#preroll-via-input', { name: 'mid.obj', mimeType: 'text/plain', buffer: mid.bytes });
    await expect.poll(() => markers(page, 'via')).toEqual([12]);
    expect(await errors(page)).toEqual([]);
    expect((await settled(page)).preroll.via).toEqual([{ source: 'file', name: 'mid.obj', frame: 12 }]);
    await expect.poll(async () => (await numbers(page)).keyFrames).toEqual([0, 12, 24]);
    const through = await numbers(page);
    // Frame 12 is the file's shape (auto alignment leaves the keys after the neutral as they are).
    expect(distance(through.centroid, centroidOf(mid.target))).toBeLessThan(1e-4);
    expect(distance(through.centroid, before.centroid)).toBeGreaterThan(0.05);
    expect(await page.locator('#local-flag').isVisible()).toBe(true);

    // Another topology at another frame: a clear notice, nothing added, the result stays.
    await page.evaluate(() => window.rigless.store.set({ frame: 6 }));
    const coarse = tubeObj({ bend: 30, segments: 8, rings: 12 }, 'coarse');
    await page.setInputFiles('#preroll-via-input', { name: 'coarse.obj', mimeType: 'text/plain', buffer: coarse.bytes });
    await expect.poll(() => errors(page)).toEqual([expect.stringMatching(/^Intermediate shape coarse\.obj: .*must share the neutral's topology\. The previous result stays\./)]);
    expect(await markers(page, 'via')).toEqual([12]);
    expect((await settled(page)).preroll.via).toHaveLength(1);
    await page.close();
  });
});
