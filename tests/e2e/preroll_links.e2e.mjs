// The pre-roll view's shapes by URL and its OBJ-sequence download (issue 5, page): a neutral and a
// target typed as URLs give the result, the link carries the URLs and reopens the same frames; a
// local file is flagged as not linkable and a link made with one says which shape is missing; bad
// URLs, unreachable servers, broken files and another topology are notices that keep the result; the
// zip holds frames 0..N as OBJ that re-import to the shown sequence.
import { readFileSync } from 'node:fs';
import { unzipSync } from 'fflate';
import { afterAll, beforeAll, describe, expect, inject, it } from 'vitest';
import { defaultState, encodeState } from '../../web/app/state.mjs';
import { paramDefaults } from '../../wasm/js/params.mjs';
import { defaultPreroll } from '../../web/views/preroll/preroll-state.mjs';
import { loadCore } from '../../wasm/js/core.mjs';
import { createPreroll, makeTube, shapeOfAsset } from '../../wasm/js/preroll.mjs';
import { launch, openPage, settled } from './browser.mjs';

const core = await loadCore();
// Small tubes (fast): straight, bent and twisted, a coarser one (another topology), as OBJ bytes.
const SMALL = { segments: 12, rings: 10 };
function objOf(positions, triangles, name) {
  const r = createPreroll(core, { neutral: positions, triangles, target: positions, frames: 1, align: 'none' });
  const bytes = Buffer.from(r.preroll.shapeObj(positions, name).bytes);
  r.preroll.dispose();
  return bytes;
}
const tube = makeTube(core, { ...SMALL, bend: 70, twist: 40 });
const coarse = makeTube(core, { segments: 6, rings: 5, bend: 20 });
const FILES = {
  'neutral.obj': objOf(tube.positions, tube.triangles, 'neutral'),
  'target.obj': objOf(tube.target, tube.triangles, 'target'),
  'coarse.obj': objOf(coarse.target, coarse.triangles, 'coarse'),
  'broken.obj': Buffer.from('v 0 0 0\nv 1 0 0\nf 1 2 7\n'),
};
/** The shapes as the page reads them (the same import of the same bytes). */
function imported(name) {
  const a = core.loadAsset(FILES[name], name);
  const s = shapeOfAsset(a.asset, name);
  a.asset.dispose();
  return s;
}

let browser;
beforeAll(async () => {
  browser = await launch();
});
afterAll(async () => browser?.close());

const OTHER_SITE = 'https://shapes.example.org/';
// Same-origin shapes under /shapes/ and another site's (allowing CORS) under OTHER_SITE.
async function route(page) {
  const serve = async (r) => {
    const name = new URL(r.request().url()).pathname.split('/').pop();
    const headers = { 'access-control-allow-origin': '*' };
    await r.fulfill(FILES[name] ? { status: 200, body: FILES[name], contentType: 'text/plain', headers } : { status: 404, body: 'not found', headers });
  };
  await page.route(`${inject('baseUrl')}shapes/**`, serve);
  await page.route(`${OTHER_SITE}**`, serve);
}
const link = (preroll = {}, params = {}) =>
  '#' + encodeState({ ...defaultState(), mode: 'preroll', playing: false, frame: 0, params: { ...paramDefaults(), ...params }, preroll: { ...defaultPreroll(), ...preroll } });
const open = (hash) => openPage(browser, inject('baseUrl') + hash, { before: route });
const numbers = (page) => page.evaluate(() => window.__rigless.preroll);
const errors = (page) => page.locator('#notice li.error').allInnerTexts();
const clearNotices = (page) => page.evaluate(() => document.querySelector('#notice .notice-close').click());
async function typeUrl(page, which, url) {
  const input = page.locator(`[data-edit="url.${which}"] input`);
  await input.fill(url);
  await input.press('Enter');
}
/** The page's numbers at frames fs (the shown route's positions' centroid and its measures). */
async function framesOf(page, fs) {
  const out = [];
  for (const f of fs) {
    await page.evaluate((frame) => window.rigless.store.set({ frame }), f);
    await expect.poll(async () => (await numbers(page))?.frame).toBe(f);
    const n = await numbers(page);
    out.push({ frame: f, centroid: n.centroid, frameP95: n.frameP95, p95: n.p95, volumeDeviationMax: n.volumeDeviationMax, keyFrames: n.keyFrames });
  }
  return out;
}
/** Waits until the page shows frame N of the pre-roll into target.obj (its centroid). */
async function showsTarget(page, N) {
  await page.evaluate((frame) => window.rigless.store.set({ frame }), N);
  await expect.poll(async () => distance((await numbers(page)).centroid, centroidOf(imported('target.obj').positions))).toBeLessThan(1e-5);
}
const centroidOf = (p) => [0, 1, 2].map((k) => p.reduce((sum, x, i) => (i % 3 === k ? sum + x : sum), 0) / (p.length / 3));
const distance = (a, b) => Math.hypot(...a.map((x, k) => x - b[k]));

describe('OBJ sequence of the rig route', () => {
  it('holds the rig route\'s frames (the shown skinned mesh at each frame)', async () => {
    const { page, state } = await open(link({}, { 'preroll.shape': 'mannequin', 'preroll.method': 'rig', 'preroll.frames': 8 }));
    expect(state).toBe('ready');
    await expect.poll(async () => (await numbers(page))?.method).toBe('rig');
    const [download] = await Promise.all([page.waitForEvent('download'), page.locator('[data-edit="export.objSequence"] button').click()]);
    expect(download.suggestedFilename()).toBe('preroll-rig.obj.zip');
    const files = unzipSync(new Uint8Array(readFileSync(await download.path())));
    expect(Object.keys(files)).toHaveLength(9);
    const shown = await framesOf(page, [0, 4, 8]);
    for (const { frame, centroid } of shown) {
      const back = core.loadAsset(files[`preroll-rig.000${frame}.obj`], 'f.obj');
      expect(distance(centroidOf(back.asset.mesh(0).positions), centroid)).toBeLessThan(1e-5);
      back.asset.dispose();
    }
    expect(distance(shown[0].centroid, shown[2].centroid)).toBeGreaterThan(0.001); // the frames differ
    await page.close();
  });
});

describe('pre-roll shapes by URL', () => {
  it('a neutral and a target by URL give the result; the link reopens it identically; the zip re-imports to the sequence', async () => {
    const { page, state } = await open(link());
    expect(state).toBe('ready');
    const tubeSample = await numbers(page);
    const base = inject('baseUrl');
    await typeUrl(page, 'neutral', `${base}shapes/neutral.obj`);
    await typeUrl(page, 'target', `${OTHER_SITE}target.obj`); // another site that allows CORS
    await expect.poll(async () => (await settled(page)).preroll.urls).toEqual({ neutral: `${base}shapes/neutral.obj`, target: `${OTHER_SITE}target.obj` });
    const s = await settled(page);
    expect(s.params['preroll.shape']).toBe('file');
    expect(s.preroll.files).toEqual({ neutral: '', target: '' });
    expect(await errors(page)).toEqual([]);
    expect(await page.locator('#local-flag').isVisible()).toBe(false);
    const N = s.params['preroll.frames'];
    // Frame N is the target's shape (once the page has drawn the new result); the result is not the built-in tube's.
    const target = imported('target.obj');
    await showsTarget(page, N);
    const fs = [0, Math.round(N / 2), N];
    const shown = await framesOf(page, fs);
    expect(distance(shown[1].centroid, tubeSample.centroid)).toBeGreaterThan(0.01);
    expect(shown[1].frameP95).toBeGreaterThan(0);

    // The OBJ sequence download: N+1 files that the core reads back to the sequence of the same inputs.
    const [download] = await Promise.all([page.waitForEvent('download'), page.locator('[data-edit="export.objSequence"] button').click()]);
    expect(download.suggestedFilename()).toBe('preroll-poisson.obj.zip');
    const files = unzipSync(new Uint8Array(readFileSync(await download.path())));
    const names = Object.keys(files);
    expect(names).toEqual(Array.from({ length: N + 1 }, (_, f) => `preroll-poisson.${String(f).padStart(4, '0')}.obj`));
    const neutral = imported('neutral.obj');
    const same = createPreroll(core, { neutral: neutral.positions, triangles: neutral.triangles, target: target.positions, targetTriangles: target.triangles,
      frames: N, hold: s.params['preroll.hold'], ease: s.params['preroll.ease'], align: s.params['preroll.align'] });
    const seq = same.preroll.sequence('poisson', { crossings: false });
    const V = neutral.positions.length;
    let worst = 0;
    for (const [f, name] of names.entries()) {
      const back = core.loadAsset(files[name], name);
      const p = back.asset.mesh(0).positions;
      back.asset.dispose();
      expect(p.length).toBe(V);
      for (let i = 0; i < V; i++) worst = Math.max(worst, Math.abs(p[i] - seq.positions[f * V + i]));
      if (fs.includes(f)) expect(distance(centroidOf(p), shown[fs.indexOf(f)].centroid)).toBeLessThan(1e-5);
    }
    expect(worst).toBeLessThan(1e-6); // %.9g: a float32 prints exactly
    same.preroll.dispose();

    // The link alone reopens the same frames and measures.
    const hash = await page.evaluate(() => location.hash);
    await page.close();
    const again = await open(hash);
    expect(again.state).toBe('ready');
    expect(await errors(again.page)).toEqual([]);
    expect(await framesOf(again.page, fs)).toEqual(shown);
    expect(await again.page.locator('[data-edit="url.target"] input').inputValue()).toBe(`${OTHER_SITE}target.obj`);
    await again.page.close();
  });

  it('an intermediate shape by URL is a key the sequence passes through, and the link carries it', async () => {
    const base = inject('baseUrl');
    const { page } = await open(link());
    await page.evaluate(() => window.rigless.store.set({ frame: 10 }));
    // A shape of the built-in tube's topology (the page's sample at its defaults), bent less and twisted the other way.
    const sample = makeTube(core, { bend: 20, twist: -30 });
    FILES['sample-mid.obj'] = objOf(sample.target, sample.triangles, 'mid');
    await typeUrl(page, 'via', `${base}shapes/sample-mid.obj`);
    await expect.poll(async () => (await settled(page)).preroll.via).toEqual([{ source: 'url', url: `${base}shapes/sample-mid.obj`, frame: 10 }]);
    await expect.poll(async () => (await numbers(page)).keyFrames).toEqual([0, 10, 24]);
    const through = await numbers(page);
    expect(distance(through.centroid, centroidOf(sample.target))).toBeLessThan(1e-4);
    expect(await page.locator('#local-flag').isVisible()).toBe(false);
    const hash = await page.evaluate(() => location.hash);
    await page.close();
    const again = await open(hash);
    expect(await errors(again.page)).toEqual([]);
    expect((await numbers(again.page)).keyFrames).toEqual([0, 10, 24]);
    expect((await numbers(again.page)).centroid).toEqual(through.centroid);
    await again.page.close();
  });

  it('URLs that make the link longer than a page reads are a notice', async () => {
    const base = inject('baseUrl');
    let seed = 7;
    const noise = () => Array.from({ length: 1990 }, () => 'abcdefghijklmnopqrstuvwxyzABCDEFGHIJKLMNOPQRSTUVWXYZ0123456789'[(seed = (seed * 48271) % 2147483647) % 62]).join('');
    const { page } = await open(link());
    await typeUrl(page, 'neutral', `${base}shapes/neutral.obj?${noise()}`);
    await typeUrl(page, 'target', `${base}shapes/target.obj?${noise()}`);
    await expect.poll(async () => (await settled(page)).preroll.urls.target).toMatch(/target\.obj\?/);
    expect(await errors(page)).toEqual([]);
    FILES['mid.obj'] = objOf(tube.positions.map((x, i) => x + (tube.target[i] - x) / 2), tube.triangles, 'mid');
    // Intermediate shapes by URL until the notice comes (the live state's link is then too long, and only then).
    for (const frame of [6, 12, 18]) {
      await page.evaluate((f) => window.rigless.store.set({ frame: f }), frame);
      await typeUrl(page, 'via', `${base}shapes/mid.obj?${noise()}`);
      await expect.poll(() => page.evaluate(() => window.rigless.store.get().preroll.via.length)).toBe([6, 12, 18].indexOf(frame) + 1);
      const live = await page.evaluate(() => window.rigless.store.get());
      const length = encodeState(live).length + 1;
      const said = await errors(page);
      if (length <= 8192) expect(said).toEqual([]);
      else {
        expect(said).toEqual([`The link is now ${length} characters long, more than the 8192 a page reads: use shorter URLs.`]);
        break;
      }
    }
    expect((await errors(page)).length).toBe(1);
    await page.close();
  });

  it('a local file is flagged as not linkable; its link names the missing shape and falls back to the sample', async () => {
    const { page } = await open(link());
    await page.setInputFiles('#preroll-neutral-input', { name: 'neutral.obj', mimeType: 'text/plain', buffer: FILES['neutral.obj'] });
    await typeUrl(page, 'target', `${inject('baseUrl')}shapes/target.obj`);
    await expect.poll(async () => (await settled(page)).preroll.files).toEqual({ neutral: 'neutral.obj', target: '' });
    expect((await settled(page)).preroll.urls.target).toBe(`${inject('baseUrl')}shapes/target.obj`);
    await expect.poll(() => page.locator('#local-flag').isVisible()).toBe(true);
    expect(await page.locator('#local-flag').getAttribute('title')).toMatch(/neutral neutral\.obj/);
    const N = (await settled(page)).params['preroll.frames'];
    await expect.poll(async () => (await numbers(page)).keyFrames).toEqual([0, N]);
    const hash = await page.evaluate(() => location.hash);
    await page.close();

    const again = await open(hash);
    expect(again.state).toBe('ready');
    const said = await errors(again.page);
    expect(said).toEqual([expect.stringMatching(/^Pre-roll: the neutral was a local file \(neutral\.obj\): a link cannot carry files, load it again .*Using the default pre-roll parameters and edits\.$/)]);
    const s = await settled(again.page);
    expect(s.params['preroll.shape']).toBe(paramDefaults()['preroll.shape']);
    expect((await numbers(again.page)).keyFrames).toEqual([0, paramDefaults()['preroll.frames']]);
    await again.page.close();
  });

  it('bad URLs, unreachable servers, broken files and another topology are notices; the result stays', async () => {
    const base = inject('baseUrl');
    const { page } = await open(link());
    await typeUrl(page, 'neutral', `${base}shapes/neutral.obj`);
    await typeUrl(page, 'target', `${base}shapes/target.obj`);
    await expect.poll(async () => (await settled(page)).preroll.urls.target).toBe(`${base}shapes/target.obj`);
    await showsTarget(page, (await settled(page)).params['preroll.frames']);
    const before = await numbers(page);
    const linked = await settled(page);
    const tries = [
      ['ftp://example.org/t.obj', /^target URL: only http\(s\) URLs can be loaded, not "ftp:"\. The previous result stays\.$/],
      [`${base}shapes/missing.obj`, /^target .*missing\.obj: the server answered 404.*The previous result stays\.$/],
      ['https://unreachable.invalid/target.obj', /^target https:\/\/unreachable\.invalid\/target\.obj: could not be fetched \(.*a server of another site must allow CORS\)\. The previous result stays\.$/],
      [`${base}shapes/broken.obj`, /^target .*broken\.obj: .*line 3.*The previous shapes stay\.$/],
      [`${base}shapes/coarse.obj`, new RegExp(`^target .*coarse\\.obj: ${coarse.positions.length / 3} vertices .*a target must share the neutral's topology\\. The previous shapes stay\\.$`)],
    ];
    for (const [url, message] of tries) {
      await clearNotices(page);
      await typeUrl(page, 'target', url);
      await expect.poll(() => errors(page)).toEqual([expect.stringMatching(message)]);
      expect((await settled(page)).preroll).toEqual(linked.preroll);
      expect(await numbers(page)).toEqual(before);
    }
    await page.close();

    // A link's bad URL: a notice naming it, the rest of the link is read.
    const bad = await open(link({ urls: { neutral: '', target: 'javascript:alert(1)' }, align: { rotate: [0, 0, 10], translate: [0, 0, 0], scale: 1 } }));
    expect(await errors(bad.page)).toContain('Link: preroll.urls.target: only http(s) URLs can be loaded, not "javascript:"; the target is not loaded.');
    expect((await settled(bad.page)).preroll.align.rotate).toEqual([0, 0, 10]);
    await bad.page.close();

    // A link whose shape's server answers 404 now: the notice names the shape and the answer, the sample is shown.
    const gone = await open(link({ urls: { neutral: `${base}shapes/neutral.obj`, target: `${base}shapes/missing.obj` } }, { 'preroll.shape': 'file' }));
    expect(gone.state).toBe('ready');
    expect(await errors(gone.page)).toEqual([expect.stringMatching(/^Pre-roll: the target .*shapes\/missing\.obj: the server answered 404.* Using the default pre-roll parameters and edits\.$/)]);
    expect((await settled(gone.page)).params['preroll.shape']).toBe(paramDefaults()['preroll.shape']);
    expect((await numbers(gone.page)).keyFrames).toEqual([0, paramDefaults()['preroll.frames']]);
    await gone.page.close();
  });
});
