// The walk view's adapts in its Web Worker (issue 4): a loaded clip file, a loaded ground file and
// their failures go through the worker like edits do, the page's thread runs meanwhile (it shows
// each stage), and the page's own thread (a browser without module workers) computes the same numbers.
import { afterAll, beforeAll, describe, expect, inject, it } from 'vitest';
import { loadCore } from '../../wasm/js/core.mjs';
import { usdaOfAsset } from '../../wasm/js/usd.mjs';
import { hasData, readData } from '../unit/data.mjs';
import { launch, openPage, settled } from './browser.mjs';

let browser, walkBvh, walkUsda;
beforeAll(async () => {
  browser = await launch();
  const core = await loadCore();
  const walk = core.sample('walk').asset;
  walkBvh = Buffer.from(walk.export('bvh', 0).bytes);
  walkUsda = Buffer.from(usdaOfAsset(walk, 0).bytes);
  walk.dispose();
});
afterAll(async () => browser?.close());

const open = (hash = '') => openPage(browser, inject('baseUrl') + hash);
/** The page with the worker's script refused: it adapts on its own thread. */
const openWithoutWorker = (hash = '') => openPage(browser, inject('baseUrl') + hash, { before: (pg) => pg.route(/adapt-worker[^/]*\.js/, (route) => route.abort()) });
const notices = (page, level) => page.locator(`#notice li.${level}`).allInnerTexts();
/** Every notice of that level shown so far, faded infos included. */
const noticesSeen = (page, level) => page.evaluate((level) => __rigless.notices.filter((n) => n.level === level).map((n) => n.text), level);
const probe = (page) => page.evaluate(() => ({ adapts: __rigless.adapts, adaptedIn: __rigless.adaptedIn, metrics: __rigless.metrics, rootY: __rigless.rootY(40), vertices: __rigless.groundVertices }));
async function adaptedAfter(page, adapts) {
  await expect.poll(() => page.evaluate(() => __rigless.adapts), { timeout: 30_000 }).toBeGreaterThan(adapts);
  await expect.poll(() => page.evaluate(() => __rigless.pending), { timeout: 30_000 }).toBe(false);
  return probe(page);
}
/**
 * From now on: the stages #adapt-status shows. The worker posts each stage as its own message, so a
 * stage seen here is a task the page's thread ran while the worker was at that stage (an adapt on
 * the page's thread hides the indicator and shows no stage).
 */
const watch = (page) => page.evaluate(() => {
  const w = (window.__watch = { stages: [] });
  const el = document.getElementById('adapt-status');
  new MutationObserver(() => el.dataset.stage && w.stages.at(-1) !== el.dataset.stage && w.stages.push(el.dataset.stage)).observe(el, { attributes: true });
});
const watched = (page) => page.evaluate(() => window.__watch);
/** Files the page's own core has read so far (the worker's core reads its own). */
const filesRead = (page) => page.evaluate(() => __rigless.filesRead);
const editClearance = (page, v) => page.evaluate((v) => window.rigless.store.set({ params: { ...window.rigless.store.get().params, 'terrain.clearance': v } }, 'user'), v);
// A level ground 0.3 m up (two triangles, 60 m across) and a ground file without triangles.
const RAISED_OBJ = 'v -30 0.3 -30\nv 30 0.3 -30\nv 30 0.3 30\nv -30 0.3 30\nf 1 3 2\nf 1 4 3\n';
const POINTS_OBJ = 'v 0 0 0\nv 1 0 0\nv 0 0 1\n';
// RAISED_OBJ as a Z-up file (a 3ds Max export): (x, y, z) written as (x, -z, y).
const RAISED_ZUP_OBJ = 'v -30 30 0.3\nv 30 30 0.3\nv 30 -30 0.3\nv -30 -30 0.3\nf 1 3 2\nf 1 4 3\n';

describe('walk view worker', () => {
  it('a loaded clip file is adapted in the worker while the page thread runs, with the numbers of the page thread', async () => {
    const { page } = await open();
    await page.selectOption('[data-terrain="kind"] select', 'slope');
    const before = await adaptedAfter(page, 1);
    await settled(page);
    const slopeLink = await page.evaluate(() => location.hash);
    await watch(page);
    const read = await filesRead(page);
    await page.setInputFiles('#file-input', { name: 'walk.bvh', mimeType: 'text/plain', buffer: walkBvh });
    const loaded = await adaptedAfter(page, before.adapts);
    expect(await page.locator('#content-label').innerText()).toContain('walk.bvh');
    expect(loaded.adaptedIn).toBe('worker');
    // The page read the file once, for its own view; the adapted clip came as the worker's arrays.
    expect(await filesRead(page)).toBe(read + 1);
    const w = await watched(page);
    expect(w.stages).toEqual(['waiting', 'loading', 'ground', 'adapting', 'copying the result']);
    expect(await page.locator('#adapt-status').isHidden()).toBe(true);
    expect(await notices(page, 'error')).toEqual([]);

    // The same file on the page's thread (no worker): the same result.
    const fallback = await openWithoutWorker(slopeLink);
    // The log line and the notice follow the worker's failed load, which a loaded machine may deliver late.
    await expect.poll(() => fallback.logs.join('\n'), { timeout: 30_000 }).toContain('adapting on the page instead of a worker');
    await expect.poll(async () => (await noticesSeen(fallback.page, 'info')).join('\n'), { timeout: 30_000 }).toContain('cannot adapt in a Web Worker');
    const n = await fallback.page.evaluate(() => __rigless.adapts);
    const readOnPage = await filesRead(fallback.page);
    await fallback.page.setInputFiles('#file-input', { name: 'walk.bvh', mimeType: 'text/plain', buffer: walkBvh });
    const onPage = await adaptedAfter(fallback.page, n);
    expect(onPage.adaptedIn).toBe('page');
    expect(onPage.metrics).toEqual(loaded.metrics);
    expect(onPage.rootY).toBe(loaded.rootY);
    expect(onPage.vertices).toBe(loaded.vertices);
    expect(await filesRead(fallback.page)).toBe(readOnPage + 1); // nor does the page's own adapt read its result back

    // An edit reads no file on the page, in the worker or without it: the same numbers.
    await editClearance(page, 0.05);
    await editClearance(fallback.page, 0.05);
    const edited = await adaptedAfter(page, loaded.adapts);
    const editedOnPage = await adaptedAfter(fallback.page, onPage.adapts);
    expect(edited.adaptedIn).toBe('worker');
    expect(editedOnPage.adaptedIn).toBe('page');
    expect(editedOnPage.rootY).toBe(edited.rootY);
    expect(editedOnPage.metrics).toEqual(edited.metrics);
    expect(await filesRead(page)).toBe(read + 1);
    expect(await filesRead(fallback.page)).toBe(readOnPage + 1);
    await page.close();
    await fallback.page.close();
  });

  it.skipIf(!hasData)('the real CMU walk from the file input is adapted in the worker', async () => {
    const { page } = await open();
    await watch(page);
    const read = await filesRead(page);
    await page.setInputFiles('#file-input', { name: 'cmu_02_01_walk.bvh', mimeType: 'text/plain', buffer: Buffer.from(readData('mocap/cmu_02_01_walk.bvh')) });
    const r = await adaptedAfter(page, 1);
    expect(r.adaptedIn).toBe('worker');
    expect(await filesRead(page)).toBe(read + 1);
    expect(r.metrics.maxDrift).toBeLessThan(0.01);
    expect((await watched(page)).stages).toEqual(['waiting', 'loading', 'ground', 'adapting', 'copying the result']);
    await page.close();
  });

  it('a USD stage of the built-in walk from the file input is adapted in the worker like the walk itself', async () => {
    const { page } = await open();
    const sample = await adaptedAfter(page, 0);
    await page.setInputFiles('#file-input', { name: 'walk.usda', mimeType: 'text/plain', buffer: walkUsda });
    const r = await adaptedAfter(page, sample.adapts);
    expect(await page.locator('#content-label').innerText()).toContain('walk.usda');
    expect(r.adaptedIn).toBe('worker');
    expect(await notices(page, 'error')).toEqual([]);
    expect(r.metrics.maxDrift).toBeLessThan(0.01);
    expect(r.rootY).toBeCloseTo(sample.rootY, 3); // the stage holds the same skeleton and clip
    await page.close();
  });

  it('a loaded ground file is adapted onto in the worker; edits and a new clip file after it keep using it', async () => {
    const { page } = await open();
    await page.selectOption('[data-terrain="kind"] select', 'flat');
    const flat = await adaptedAfter(page, 1);
    await watch(page);
    const read = await filesRead(page);
    await page.setInputFiles('#ground-input', { name: 'raised.obj', mimeType: 'text/plain', buffer: Buffer.from(RAISED_OBJ) });
    const raised = await adaptedAfter(page, flat.adapts);
    expect(raised.adaptedIn).toBe('worker');
    expect(await filesRead(page)).toBe(read); // the ground file is read in the worker only
    expect((await watched(page)).stages).toEqual(expect.arrayContaining(['loading', 'adapting']));
    expect(raised.rootY - flat.rootY).toBeCloseTo(0.3, 2); // the walk is lifted onto the plane
    expect(await page.evaluate(() => window.rigless.store.get().terrain)).toMatchObject({ kind: 'mesh', meshName: 'raised.obj' });
    // An edit (a terrain parameter) on the loaded ground: the worker still has it.
    await page.evaluate(() => window.__watch.stages.length = 0);
    await editClearance(page, 0.05);
    const edited = await adaptedAfter(page, raised.adapts);
    expect(edited.adaptedIn).toBe('worker');
    expect((await watched(page)).stages).not.toContain('loading'); // neither file read again
    expect(edited.rootY - flat.rootY).toBeCloseTo(0.3, 1);
    // A new clip file on the loaded ground: the ground stays (the worker keeps it).
    await page.setInputFiles('#file-input', { name: 'walk.bvh', mimeType: 'text/plain', buffer: walkBvh });
    const clip = await adaptedAfter(page, edited.adapts);
    expect(clip.adaptedIn).toBe('worker');
    expect(await page.evaluate(() => window.rigless.store.get().terrain.kind)).toBe('mesh');
    expect(clip.rootY - flat.rootY).toBeCloseTo(0.3, 1);
    expect(await notices(page, 'error')).toEqual([]);
    await page.close();
  });

  it('a Z-up ground file is turned to Y-up, with a notice, and adapted onto like the Y-up one', async () => {
    const { page } = await open();
    await page.selectOption('[data-terrain="kind"] select', 'flat');
    const flat = await adaptedAfter(page, 1);
    await page.setInputFiles('#ground-input', { name: 'raised-zup.obj', mimeType: 'text/plain', buffer: Buffer.from(RAISED_ZUP_OBJ) });
    const raised = await adaptedAfter(page, flat.adapts);
    expect(raised.rootY - flat.rootY).toBeCloseTo(0.3, 2);
    expect((await noticesSeen(page, 'info')).join('\n')).toContain('The ground file raised-zup.obj was turned from Z-up to Y-up: its area mostly faces ±Z.');
    expect(await notices(page, 'error')).toEqual([]);
    await page.close();
  });

  it('a malformed ground or one without triangles: a clear notice, the previous result and state stay', async () => {
    const { page } = await open();
    await page.keyboard.press('Space'); // paused: the state holds still
    await page.setInputFiles('#ground-input', { name: 'raised.obj', mimeType: 'text/plain', buffer: Buffer.from(RAISED_OBJ) });
    const before = await adaptedAfter(page, 1);
    const state = await settled(page);
    await page.setInputFiles('#ground-input', { name: 'broken.obj', mimeType: 'text/plain', buffer: Buffer.from('v 0 0\nf 1 2 9\n') });
    await expect.poll(async () => (await notices(page, 'error')).length, { timeout: 30_000 }).toBe(1);
    expect((await notices(page, 'error'))[0]).toMatch(/broken\.obj: line 1: .*previous ground stays/);
    await page.setInputFiles('#ground-input', { name: 'points.obj', mimeType: 'text/plain', buffer: Buffer.from(POINTS_OBJ) });
    await expect.poll(async () => (await notices(page, 'error')).length, { timeout: 30_000 }).toBe(2);
    expect((await notices(page, 'error'))[1]).toMatch(/points\.obj: the ground has no triangles.*previous ground stays/);
    await expect.poll(() => page.evaluate(() => __rigless.pending)).toBe(false);
    expect(await probe(page)).toEqual(before);
    expect(await settled(page)).toEqual(state);
    // The good ground is still the worker's: an edit on it adapts with no file sent again.
    await editClearance(page, 0.05);
    const edited = await adaptedAfter(page, before.adapts);
    expect(edited.adaptedIn).toBe('worker');
    expect(edited.rootY).toBeCloseTo(before.rootY, 1);
    await page.close();
  });

  it('a clip by URL on painted ground: adapted in the worker; its link reopens to the same numbers on the page thread', async () => {
    const url = inject('baseUrl') + 'clips/walk.bvh';
    const serve = (pg) => pg.route(url, (route) => route.fulfill({ status: 200, body: walkBvh, contentType: 'text/plain' }));
    const { page } = await openPage(browser, inject('baseUrl'), { before: serve });
    await page.keyboard.press('Space');
    await page.evaluate((url) => window.rigless.store.set({ content: { kind: 'url', url } }, 'user'), url);
    const loaded = await adaptedAfter(page, 1);
    expect(await page.locator('#content-label').innerText()).toBe('walk.bvh (from URL)');
    expect(loaded.adaptedIn).toBe('worker');
    await page.evaluate(() => {
      const { store } = window.rigless;
      const strokes = [{ x: 0, z: 1.5, radius: 0.6, strength: 0.15 }, { x: 0.1, z: 2, radius: 0.5, strength: 0.5, mode: 'smooth' }];
      store.set({ terrain: { ...store.get().terrain, kind: 'flat', strokes } }, 'user');
    });
    const edited = await adaptedAfter(page, loaded.adapts);
    expect(edited.adaptedIn).toBe('worker');
    expect(edited.metrics).not.toEqual(loaded.metrics);
    expect((await settled(page)).terrain.strokes.length).toBe(2);
    const hash = await page.evaluate(() => location.hash);
    // The link in a page without the worker (walk.e2e.mjs reopens brush links with it): the same result.
    const again = await openPage(browser, inject('baseUrl') + hash, { before: async (pg) => {
      await serve(pg);
      await pg.route(/adapt-worker[^/]*\.js/, (route) => route.abort());
    } });
    expect(again.state).toBe('ready');
    expect(await notices(again.page, 'error')).toEqual([]);
    const p = await probe(again.page); // 'ready' comes with the link's adapted result
    expect(p.adaptedIn).toBe('page');
    expect(p.metrics).toEqual(edited.metrics);
    expect(p.rootY).toBe(edited.rootY);
    expect(p.vertices).toBe(edited.vertices);
    await again.page.close();
    await page.close();
  });

  it('a corrupt clip file after a good one: its notice; the good one stays, adapted in the worker with no file read again', async () => {
    const { page } = await open();
    await page.keyboard.press('Space');
    await page.setInputFiles('#file-input', { name: 'walk.bvh', mimeType: 'text/plain', buffer: walkBvh });
    const loaded = await adaptedAfter(page, 1);
    const read = await filesRead(page);
    await page.setInputFiles('#file-input', { name: 'broken.bvh', mimeType: 'text/plain', buffer: Buffer.from('HIERARCHY\nROOT Hips\n{\n  OFFSET 0 0\n') });
    await expect.poll(async () => (await notices(page, 'error')).length, { timeout: 30_000 }).toBe(1);
    expect((await notices(page, 'error'))[0]).toContain('broken.bvh');
    expect(await page.locator('#content-label').innerText()).toContain('walk.bvh');
    expect(await filesRead(page)).toBe(read + 1);
    // Only the page read broken.bvh: the worker still has walk.bvh.
    await watch(page);
    await editClearance(page, 0.05);
    const edited = await adaptedAfter(page, loaded.adapts);
    expect(edited.adaptedIn).toBe('worker');
    expect((await watched(page)).stages).not.toContain('loading');
    expect(await notices(page, 'error')).toHaveLength(1);
    expect(await filesRead(page)).toBe(read + 1);
    await page.close();
  });

  it('a clip without recognisable feet: the worker says why in the notice, the clip is shown as it is', async () => {
    const frames = Array.from({ length: 30 }, (_, i) => `${(i * 0.03).toFixed(3)} 0.9 0 0 0 0 0 0 0`).join('\n');
    const bvh = `HIERARCHY\nROOT Hips\n{\n  OFFSET 0 0 0\n  CHANNELS 6 Xposition Yposition Zposition Zrotation Xrotation Yrotation\n  JOINT Chest\n  {\n    OFFSET 0 0.3 0\n    CHANNELS 3 Zrotation Xrotation Yrotation\n    End Site\n    {\n      OFFSET 0 0.2 0\n    }\n  }\n}\nMOTION\nFrames: 30\nFrame Time: 0.033333\n${frames}\n`;
    const { page } = await open();
    await page.setInputFiles('#file-input', { name: 'nofeet.bvh', mimeType: 'text/plain', buffer: Buffer.from(bvh) });
    await expect.poll(async () => (await noticesSeen(page, 'info')).join('\n'), { timeout: 30_000 }).toMatch(/found 0 foot.*shown as it is/);
    await expect.poll(() => page.evaluate(() => __rigless.pending)).toBe(false);
    expect(await page.locator('#content-label').innerText()).toContain('nofeet.bvh');
    expect(await probe(page)).toMatchObject({ adaptedIn: null, metrics: null });
    expect(await page.evaluate(() => __rigless.worker)).toBe(true);
    await page.close();
  });
});
