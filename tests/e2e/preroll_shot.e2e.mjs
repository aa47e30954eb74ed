// The pre-roll view with the shot's own frames (issue 5, page): the mannequin sample runs from its
// rest pose (frame -N) into its walk (frame 0) and on through the walk; with the velocity match the
// last pre-roll step is the walk's first step, switched off the pre-roll stops; the link carries it;
// a shot from files (an OBJ sequence for the tube), another topology refused with the shot kept; a shot
// by URL (a GLB, an OBJ pattern) in the link, refusals keeping it; the edits' frames as the timeline's.
import { afterAll, beforeAll, describe, expect, inject, it } from 'vitest';
import { defaultState, encodeState } from '../../web/app/state.mjs';
import { defaultPreroll } from '../../web/views/preroll/preroll-state.mjs';
import { paramDefaults } from '../../wasm/js/params.mjs';
import { loadCore } from '../../wasm/js/core.mjs';
import { skinAssetMesh } from '../../wasm/js/autorig.mjs';
import { createPreroll, makeTube } from '../../wasm/js/preroll.mjs';
import { launch, openPage, settled } from './browser.mjs';

const core = await loadCore();
const walk = core.sample('walk');
const walkFrames = walk.asset.info.clips[0].frames;
const centroidOf = (p) => [0, 1, 2].map((k) => p.reduce((sum, x, i) => (i % 3 === k ? sum + x : sum), 0) / (p.length / 3));
const walkCentroid = (f) => centroidOf(skinAssetMesh(core, walk.asset, 0, 0, f).positions);
const distance = (a, b) => Math.hypot(...a.map((x, k) => x - b[k]));
const minus = (a, b) => a.map((x, k) => x - b[k]);

let browser;
beforeAll(async () => {
  browser = await launch();
});
afterAll(async () => browser?.close());

const N = 12; // a short pre-roll keeps the test quick; the walk's foot sets the last step either way
const link = (patch = {}, params = {}) =>
  '#' + encodeState({ ...defaultState(), mode: 'preroll', playing: false, ...patch, params: { ...paramDefaults(), 'preroll.shape': 'mannequin', 'preroll.frames': N, ...params } });
const open = (hash) => openPage(browser, inject('baseUrl') + hash);
const errors = (page) => page.locator('#notice li.error').allInnerTexts();
const numbers = (page) => page.evaluate(() => window.__rigless.preroll);
const counter = (page) => page.locator('#frame-counter').innerText();
async function at(page, frame) {
  await page.locator('#scrub').fill(String(frame));
  await expect.poll(async () => (await numbers(page)).frame, { timeout: 10_000 }).toBe(frame);
  return numbers(page);
}
// The centroid steps into and out of the shot's first frame (timeline index N).
async function steps(page) {
  const [a, b, c] = [await at(page, N - 1), await at(page, N), await at(page, N + 1)];
  return { last: minus(b.centroid, a.centroid), shot: minus(c.centroid, b.centroid), readout: b.shot };
}

describe('pre-roll into the shot\'s own frames', () => {
  it('the mannequin sample runs -N .. the walk\'s end, the walk\'s frames shown as they are', async () => {
    const { page, state, logs } = await open(link({ frame: 0 }));
    expect(state, `${(await errors(page)).join('\n')}\n${logs.join('\n')}`).toBe('ready');
    expect(await errors(page)).toEqual([]);
    expect(await counter(page)).toBe(`-${N} / ${walkFrames - 1}`);
    const first = await numbers(page);
    expect(first.label).toBe(-N);
    expect(first.shot).toMatchObject({ name: 'walk (sample)', frames: walkFrames, fps: 30, first: N, match: true, matchFrames: 8 });
    // Index N is the shot's frame 0 (the target), the last index its last frame.
    expect(distance((await at(page, N)).centroid, walkCentroid(0))).toBeLessThan(1e-4);
    expect(await counter(page)).toBe(`0 / ${walkFrames - 1}`);
    const end = await at(page, N + walkFrames - 1);
    expect(end).toMatchObject({ label: walkFrames - 1, inShot: true, frameP95: null });
    expect(distance(end.centroid, walkCentroid(walkFrames - 1))).toBeLessThan(1e-4);
    expect(await counter(page)).toBe(`${walkFrames - 1} / ${walkFrames - 1}`);
    expect(await page.locator('#preroll-readout').innerText()).toContain(`poisson: frame ${walkFrames - 1}`);
    // The target's key on the timeline says it is the shot's first frame.
    expect(await page.locator('#preroll-keys button[data-kind="key"][data-index="1"]').getAttribute('title')).toBe("frame 0: the shot's first frame (walk (sample))");
    await page.close();
  });

  it('the velocity match makes the last pre-roll step the walk\'s first step; off, the pre-roll stops; the link keeps it', async () => {
    const { page } = await open(link({ frame: N }));
    const matched = await steps(page);
    const early = (await at(page, 2)).centroid;
    const ratio = (s) => distance(s.last, s.shot) / Math.hypot(...s.shot);
    console.log(`mannequin N=${N}: centroid last-step mismatch ${(100 * ratio(matched)).toFixed(2)}%, per-vertex ${(100 * matched.readout.lastStepMismatch).toFixed(2)}%`);
    expect(Math.hypot(...matched.shot)).toBeGreaterThan(5e-3); // the walk moves on
    expect(ratio(matched)).toBeLessThan(0.02);
    expect(matched.readout.lastStepMismatch).toBeLessThan(0.03);
    expect(Number(await page.locator('#preroll-shot').getAttribute('data-mismatch'))).toBe(matched.readout.lastStepMismatch);
    expect(await page.locator('#preroll-shot').innerText()).toMatch(/velocity matched over 8 frames: last step off the shot's by \d+\.\d%/);

    await page.locator('[data-param="preroll.match"] input').uncheck();
    await expect.poll(async () => (await numbers(page)).shot.match).toBe(false);
    const stopped = await steps(page);
    console.log(`… switched off: centroid ${(100 * ratio(stopped)).toFixed(1)}%, per-vertex ${(100 * stopped.readout.lastStepMismatch).toFixed(1)}%`);
    // The smooth ease stops at the target: the last step is far from the walk's.
    expect(ratio(stopped)).toBeGreaterThan(0.5);
    expect(stopped.readout.lastStepMismatch).toBeGreaterThan(0.5);
    expect(await page.locator('#preroll-shot').innerText()).toContain('no velocity match (switched off)');
    // Before the match window the frames are the same either way.
    expect((await at(page, 2)).centroid).toEqual(early);

    // The link carries the shot and the switch.
    const saved = await settled(page);
    expect(saved.params).toMatchObject({ 'preroll.shot': 'sample', 'preroll.match': false, 'preroll.matchFrames': 8 });
    const hash = await page.evaluate(() => location.hash);
    await page.close();
    const again = await open(hash);
    expect(await errors(again.page)).toEqual([]);
    expect(await counter(again.page)).toBe(`${saved.frame - N} / ${walkFrames - 1}`);
    expect((await steps(again.page)).readout.lastStepMismatch).toBeCloseTo(stopped.readout.lastStepMismatch, 6);
    await again.page.close();
  });

  it('a shorter match window and shot "none" (the old timeline 0..N) are in the link too', async () => {
    const { page } = await open(link({ frame: N }, { 'preroll.matchFrames': 3 }));
    const short = await numbers(page);
    expect(short.shot).toMatchObject({ match: true, matchFrames: 3 });
    expect(short.shot.lastStepMismatch).toBeLessThan(0.03);
    await page.selectOption('[data-param="preroll.shot"] select', 'none');
    await expect.poll(async () => (await numbers(page)).shot).toBeNull();
    expect(await counter(page)).toBe(`${N} / ${N}`);
    expect(await page.locator('#preroll-shot').isVisible()).toBe(false);
    expect((await settled(page)).params['preroll.shot']).toBe('none');
    await page.close();
  });
});

describe('a shot from files', () => {
  // The page's tube at its defaults (bend 90, twist 90) bending on: an OBJ sequence of its topology.
  function tubeSequence(count, prefix, rate = 3) {
    return Array.from({ length: count }, (_, k) => {
      const t = makeTube(core, { bend: 90 + rate * k, twist: 90 + 2 * k });
      const r = createPreroll(core, { neutral: t.positions, triangles: t.triangles, target: t.target, frames: 1, align: 'none' });
      const bytes = Buffer.from(r.preroll.shapeObj(t.target, `${prefix}${k}`).bytes);
      r.preroll.dispose();
      return { name: `${prefix}.${k + 1}.obj`, mimeType: 'text/plain', buffer: bytes, centroid: centroidOf(t.target) };
    });
  }

  it('an OBJ sequence continues the tube (its first frame the target, velocity matched); another topology is refused, the shot stays', async () => {
    const { page, state } = await open(link({ frame: 0 }, { 'preroll.shape': 'tube', 'preroll.frames': N }));
    expect(state).toBe('ready');
    expect((await numbers(page)).shot).toBeNull(); // the tube sample has no shot of its own
    expect(await counter(page)).toBe(`0 / ${N}`);
    const files = tubeSequence(11, 'bend'); // bend.1 … bend.11: natural order, not bend.1, bend.10, bend.11, bend.2 …
    await page.setInputFiles('#preroll-shot-input', files.map(({ name, mimeType, buffer }) => ({ name, mimeType, buffer })));
    await expect.poll(async () => (await numbers(page))?.shot?.frames, { timeout: 15_000 }).toBe(11);
    expect(await errors(page)).toEqual([]);
    expect(await counter(page)).toBe(`-${N} / 10`);
    const s = await settled(page);
    expect(s.params['preroll.shot']).toBe('file');
    expect(s.preroll.shotFile).toBe('bend.1.obj … bend.11.obj (11 files)');
    expect(await page.locator('#local-flag').isVisible()).toBe(true);
    const n = await numbers(page);
    expect(n.shot).toMatchObject({ fps: 24, match: true });
    expect(n.shot.lastStepMismatch).toBeLessThan(0.03);
    for (const k of [0, 1, 10]) expect(distance((await at(page, N + k)).centroid, files[k].centroid)).toBeLessThan(1e-4);

    // The walk's mannequin is not the tube: a notice, and the OBJ sequence stays the shot.
    const glb = walk.asset.export('glb');
    await page.setInputFiles('#preroll-shot-input', { name: 'walk.glb', mimeType: 'model/gltf-binary', buffer: Buffer.from(glb.bytes) });
    await expect.poll(() => errors(page), { timeout: 15_000 }).toEqual([expect.stringMatching(/^Shot: the shot walk\.glb has 6002 vertices .*target's topology\. The previous shot stays\./)]);
    expect((await numbers(page)).shot.frames).toBe(11);
    expect((await settled(page)).preroll.shotFile).toBe('bend.1.obj … bend.11.obj (11 files)');

    // The same names loaded again with other frames (the state unchanged): the new frames are shown.
    const faster = tubeSequence(11, 'bend', 6);
    await page.setInputFiles('#preroll-shot-input', faster.map(({ name, mimeType, buffer }) => ({ name, mimeType, buffer })));
    await expect.poll(async () => distance((await at(page, N + 10)).centroid, faster[10].centroid), { timeout: 15_000 }).toBeLessThan(1e-4);
    expect(distance(faster[10].centroid, files[10].centroid)).toBeGreaterThan(0.1);
    expect((await numbers(page)).shot.lastStepMismatch).toBeLessThan(0.03);

    // A link cannot carry the files: whoever opens it is told to load them; the pre-roll stays.
    // Loading the same names again stepped through shot 'none', and the hash is written at most every 250 ms.
    expect((await settled(page)).params['preroll.shot']).toBe('file');
    const hash = await page.evaluate(() => location.hash);
    await page.close();
    const again = await open(hash);
    expect(again.state).toBe('ready');
    await expect.poll(() => errors(again.page), { timeout: 15_000 }).toEqual([expect.stringMatching(/bend\.1\.obj … bend\.11\.obj \(11 files\)\): a link cannot carry files, load it again/)]);
    expect((await numbers(again.page)).shot).toBeNull();
    expect((await settled(again.page)).params['preroll.frames']).toBe(N);
    await again.page.close();
  });
});

describe('a shot by URL, and the frame labels of the edits', () => {
  // The page's tube at its defaults (bend 90, twist 90) bending on to 150: the core's morph-target
  // GLB of that pre-roll is a shot whose frame 0 is the tube's target; its OBJ frames a URL pattern.
  const start = makeTube(core, { bend: 90, twist: 90 });
  const end = makeTube(core, { bend: 150, twist: 120 });
  const made = createPreroll(core, { neutral: start.target, triangles: start.triangles, target: end.target, frames: 10, align: 'none', ease: 'linear' });
  const shotFrames = Array.from({ length: 11 }, (_, f) => made.preroll.frame(f).positions);
  const FILES = {
    'bend.glb': Buffer.from(made.preroll.exportGlb('poisson', 'bend', 24).bytes),
    'walk.glb': Buffer.from(walk.asset.export('glb').bytes), // the mannequin: another topology
    'broken.glb': Buffer.from('glTF not really'),
    ...Object.fromEntries(shotFrames.map((_, f) => [`bend.${String(f).padStart(4, '0')}.obj`, Buffer.from(made.preroll.exportObj(f, 'poisson', `bend${f}`).bytes)])),
  };
  const serve = (page) => page.route(`${inject('baseUrl')}shots/**`, (r) => {
    const name = new URL(r.request().url()).pathname.split('/').pop();
    return r.fulfill(FILES[name] ? { status: 200, body: FILES[name], contentType: 'application/octet-stream' } : { status: 404, body: 'not found' });
  });
  const openServed = (hash) => openPage(browser, inject('baseUrl') + hash, { before: serve });
  const tubeLink = (patch = {}, preroll = {}) => '#' + encodeState({ ...defaultState(), mode: 'preroll', playing: false, ...patch,
    params: { ...paramDefaults(), 'preroll.frames': N, ...(preroll.shotUrl ? { 'preroll.shot': 'file' } : {}) }, preroll: { ...defaultPreroll(), ...preroll } });
  async function typeShot(page, url, frames = 0) {
    const count = page.locator('[data-edit="shot.frames"] input').first();
    await count.fill(String(frames));
    await count.press('Enter');
    const input = page.locator('[data-edit="shot.url"] input');
    await input.fill(url);
    await input.press('Enter');
  }
  const clearNotices = (page) => page.evaluate(() => document.querySelector('#notice .notice-close')?.click());
  /** The centroids and readout at the given timeline indices. */
  async function figures(page, indices) {
    const out = [];
    for (const i of indices) {
      const n = await at(page, i);
      out.push({ label: n.label, centroid: n.centroid, frameP95: n.frameP95 });
    }
    return { frames: out, mismatch: (await numbers(page)).shot.lastStepMismatch };
  }

  it('a GLB by URL continues the tube, the link reopens it to the same numbers; another topology, a broken file and a 404 keep it', async () => {
    const { page, state } = await openServed(tubeLink({ frame: 0 }));
    expect(state).toBe('ready');
    expect((await numbers(page)).shot).toBeNull();
    await typeShot(page, 'shots/bend.glb');
    await expect.poll(async () => (await numbers(page))?.shot?.frames, { timeout: 15_000 }).toBe(11);
    expect(await errors(page)).toEqual([]);
    const s = await settled(page);
    expect(s.params['preroll.shot']).toBe('file');
    expect(s.preroll).toMatchObject({ shotUrl: 'shots/bend.glb', shotFrames: 0, shotFile: '' });
    expect(await page.locator('#local-flag').isVisible()).toBe(false); // by URL: the link carries it
    expect(await counter(page)).toBe(`-${N} / 10`);
    expect((await numbers(page)).shot).toMatchObject({ name: 'bend.glb', fps: 24, match: true });
    for (const k of [0, 1, 10]) expect(distance((await at(page, N + k)).centroid, centroidOf(shotFrames[k]))).toBeLessThan(1e-4);
    const shown = await figures(page, [N - 1, N, N + 1, N + 10]);
    console.log(`tube into bend.glb by URL, N=${N}: last-step mismatch ${(100 * shown.mismatch).toFixed(2)}%`);
    expect(shown.mismatch).toBeLessThan(0.03);

    // Refused: the mannequin's walk (another topology), a broken file, a 404: a notice each, the shot and the state stay.
    for (const [url, why] of [['shots/walk.glb', /the shot walk\.glb has 6002 vertices .*target's topology/], ['shots/broken.glb', /broken\.glb/], ['shots/gone.glb', /gone\.glb: the server answered 404/]]) {
      await clearNotices(page);
      await typeShot(page, url);
      await expect.poll(() => errors(page), { timeout: 15_000 }).toEqual([expect.stringMatching(new RegExp(`^Shot: .*${why.source}.*The previous shot stays\\.$`, 's'))]);
      expect((await settled(page)).preroll.shotUrl).toBe('shots/bend.glb');
      expect((await numbers(page)).shot.name).toBe('bend.glb');
    }
    expect(await figures(page, [N - 1, N, N + 1, N + 10])).toEqual(shown);

    // The link reopens the same numbers.
    const hash = await page.evaluate(() => location.hash);
    await page.close();
    const again = await openServed(hash);
    expect(again.state).toBe('ready');
    expect(await errors(again.page)).toEqual([]);
    expect(await figures(again.page, [N - 1, N, N + 1, N + 10])).toEqual(shown);
    await again.page.close();
  });

  it('an OBJ sequence by a name.%04d.obj pattern is the same shot; a link to a missing shot says so and keeps its state', async () => {
    const { page } = await openServed(tubeLink({ frame: N + 10 }, { shotUrl: 'shots/bend.%04d.obj', shotFrames: 11 }));
    expect(await errors(page)).toEqual([]);
    const n = await numbers(page);
    expect(n.shot).toMatchObject({ name: 'bend.0000.obj … bend.0010.obj (11 files)', frames: 11, fps: 24 });
    expect(distance(n.centroid, centroidOf(shotFrames[10]))).toBeLessThan(1e-4);
    await page.close();

    const gone = await openServed(tubeLink({ frame: 0 }, { shotUrl: 'shots/gone.glb' }));
    expect(gone.state).toBe('ready');
    await expect.poll(() => errors(gone.page), { timeout: 15_000 }).toEqual([expect.stringMatching(/^Shot: .*gone\.glb: the server answered 404.*The pre-roll stops at the target/)]);
    expect((await numbers(gone.page)).shot).toBeNull();
    expect((await settled(gone.page)).preroll.shotUrl).toBe('shots/gone.glb');
    await gone.page.close();
  });

  it('the intermediate shape\'s frame reads as the timeline does (−N …); a new N keeps the shown shot frame', async () => {
    const { page } = await openServed(tubeLink({ frame: N - 3 }, { shotUrl: 'shots/bend.glb' }));
    expect(await counter(page)).toBe(`-3 / 10`);
    await page.setInputFiles('#preroll-via-input', { name: 'mid.obj', mimeType: 'text/plain', buffer: FILES['bend.0000.obj'] });
    await expect.poll(async () => (await settled(page)).preroll.via, { timeout: 15_000 }).toEqual([{ source: 'file', name: 'mid.obj', frame: N - 3 }]);
    const frameInput = page.locator('[data-edit="via.frame"] input').first();
    expect(await frameInput.inputValue()).toBe('-3');
    expect(await page.locator('[data-edit="via.selected"] select option').allInnerTexts()).toEqual(['-', '1: file mid.obj @ -3']);
    expect(await page.locator('#preroll-keys button[data-kind="via"]').getAttribute('title')).toBe('intermediate shape 1 at frame -3 (file mid.obj)');
    await frameInput.fill('-5');
    await frameInput.press('Enter');
    await expect.poll(async () => (await settled(page)).preroll.via[0].frame).toBe(N - 5);
    // The state is written before the pre-roll is rebuilt: wait for the rebuilt result.
    await expect.poll(async () => (await numbers(page)).keyFrames, { timeout: 15_000 }).toEqual([0, N - 5, N]);

    // On shot frame 6, N from 12 to 20 and to 8: shot frame 6 stays shown.
    const six = await at(page, N + 6);
    for (const n of [20, 8]) {
      const input = page.locator('[data-param="preroll.frames"] input').first();
      await input.fill(String(n));
      await input.press('Enter');
      await expect.poll(() => counter(page), { timeout: 15_000 }).toBe('6 / 10');
      expect((await settled(page)).frame).toBe(n + 6);
      expect(distance((await numbers(page)).centroid, six.centroid)).toBeLessThan(1e-6);
    }
    await page.close();
  });
});
