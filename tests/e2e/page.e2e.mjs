// The built page in Chromium: it opens on the sample, draws it, keeps its view in the link, and
// reports bad links and bad files in the page without losing what it shows.
import { afterAll, beforeAll, describe, expect, inject, it } from 'vitest';
import { decodeHash, defaultState, encodeState } from '../../web/app/state.mjs';
import { hasData, readData } from '../unit/data.mjs';
import { canvasStats, launch, openPage, serveData, settled } from './browser.mjs';

let browser;
beforeAll(async () => {
  browser = await launch();
});
afterAll(async () => browser?.close());

const base = () => inject('baseUrl');
const open = (hash = '') => openPage(browser, base() + hash, { before: (p) => serveData(p, base(), readData) });
const linkTo = (patch) => '#' + encodeState({ ...defaultState(), ...patch });
const urlContent = (rel) => ({ kind: 'url', url: `testdata/${rel}` });
const stateOf = async (page) => decodeHash(await page.evaluate(() => location.hash));
const errors = (page) => page.locator('#notice li.error').allInnerTexts();
const counter = (page) => page.locator('#frame-counter').innerText();
// The character is framed in the middle of the view; the panel sits top right, outside this box.
const middle = { x0: 0.3, y0: 0.08, x1: 0.7, y1: 0.92 };

/** Waits until the page has drawn once more (the pose and the view are applied in the clock). */
const drawn = (page) => page.evaluate(() => new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(r))));

async function setParam(page, key, value) {
  const input = page.locator(`[data-param="${key}"] input`).first();
  if (typeof value === 'boolean') await input.setChecked(value);
  else {
    await input.fill(String(value));
    await input.press('Enter');
  }
}

/** Non-background pixels in the middle with everything shown minus with mesh and skeleton hidden. */
async function characterPixels(page) {
  await drawn(page);
  const shown = await canvasStats(page, middle);
  await setParam(page, 'view.showMesh', false);
  await setParam(page, 'view.showSkeleton', false);
  await drawn(page);
  const hidden = await canvasStats(page, middle);
  await setParam(page, 'view.showMesh', true);
  await setParam(page, 'view.showSkeleton', true);
  await drawn(page);
  return { shown, hidden, character: (shown.nonBackground - hidden.nonBackground) / shown.pixels };
}

describe('page', () => {
  it('opens on the built-in walk sample, draws its mesh and walks', async () => {
    const { page, state, logs } = await open();
    expect(state, `${(await errors(page)).join('\n')}\n${logs.join('\n')}`).toBe('ready');
    expect(await errors(page)).toEqual([]);
    expect(await page.locator('#content-label').innerText()).toBe('sample: walk');
    const s = (await stateOf(page)).state;
    expect(s.content).toEqual({ kind: 'sample', name: 'walk' });
    expect(s.playing).toBe(true);

    await page.keyboard.press('Space');
    expect((await settled(page)).playing).toBe(false);
    await page.locator('#scrub').fill('0');
    const px = await characterPixels(page);
    // A skinned figure, lit: a sizeable area of many shades, gone when mesh and skeleton are hidden.
    expect(px.character).toBeGreaterThan(0.03);
    expect(px.shown.colours).toBeGreaterThan(30);
    const first = await canvasStats(page, middle);
    for (let i = 0; i < 30; ++i) await page.keyboard.press('ArrowRight');
    expect(await counter(page)).toMatch(/^30 \/ \d+$/);
    await drawn(page);
    const later = await canvasStats(page, middle);
    expect(later.checksum).not.toBe(first.checksum); // the pose changed between frame 0 and 30
    await page.close();
  });

  it('the panel switches to another built-in sample, and back', async () => {
    const { page, state } = await open();
    expect(state).toBe('ready');
    await page.selectOption('[data-control="sample"] select', 'mannequin');
    await expect.poll(() => page.locator('#content-label').innerText()).toBe('sample: mannequin');
    expect((await settled(page)).content).toEqual({ kind: 'sample', name: 'mannequin' });
    expect(await counter(page)).toBe('0 / 0'); // the rest pose: one frame
    await page.selectOption('[data-control="sample"] select', 'walk');
    await expect.poll(() => page.locator('#content-label').innerText()).toBe('sample: walk');
    expect((await settled(page)).content).toEqual({ kind: 'sample', name: 'walk' });
    expect(await errors(page)).toEqual([]);
    await page.close();
  });

  it.skipIf(!hasData)('draws a glTF skinned mesh posed by the core (CesiumMan by URL)', async () => {
    const { page, state } = await open(linkTo({ content: urlContent('gltf/CesiumMan.glb'), playing: false, frame: 10 }));
    expect(state, (await errors(page)).join('\n')).toBe('ready');
    expect(await page.locator('#content-label').innerText()).toBe('CesiumMan.glb (from URL)');
    expect(await counter(page)).toBe('10 / 47');
    const px = await characterPixels(page);
    expect(px.character).toBeGreaterThan(0.03);
    expect(px.shown.colours).toBeGreaterThan(30);
    await page.close();
  });

  it.skipIf(!hasData)('a copied link reopens to the same state and the same picture', async () => {
    const { page, state } = await open(linkTo({ content: urlContent('mocap/cmu_02_01_walk.bvh') }));
    expect(state, (await errors(page)).join('\n')).toBe('ready');
    await page.keyboard.press('Space'); // pause
    await page.locator('#scrub').fill('40');
    await page.keyboard.press('ArrowRight');
    await page.keyboard.press('ArrowRight');
    expect(await counter(page)).toBe('42 / 343');
    const before = (await stateOf(page)).state.camera;
    await page.mouse.move(640, 400);
    await page.mouse.down();
    await page.mouse.move(560, 360, { steps: 6 });
    await page.mouse.up();
    await setParam(page, 'view.showSkeleton', false);
    await setParam(page, 'view.speed', 2.5);
    expect(await settled(page)).toMatchObject({ frame: 42, playing: false, params: { 'view.showSkeleton': false, 'view.speed': 2.5 } });
    const first = await stateOf(page);
    expect(first.problems).toEqual([]);
    expect(first.state.camera).not.toEqual(before);
    expect(first.state.content).toEqual(urlContent('mocap/cmu_02_01_walk.bvh'));
    await drawn(page);
    const picture = await canvasStats(page);

    const hash = await page.evaluate(() => location.hash);
    const again = await open(hash);
    expect(again.state).toBe('ready');
    expect(await errors(again.page)).toEqual([]);
    expect(await settled(again.page)).toEqual(first.state);
    expect(await counter(again.page)).toBe('42 / 343');
    expect(await again.page.evaluate(() => window.rigless.view.getCamera())).toEqual(first.state.camera);
    await drawn(again.page);
    expect((await canvasStats(again.page)).checksum).toBe(picture.checksum);
    await page.close();
    await again.page.close();
  });

  it.skipIf(!hasData)('the follow camera moves with the root across the ground', async () => {
    const { page, state } = await open(linkTo({ content: urlContent('mocap/cmu_02_01_walk.bvh'), playing: false, frame: 50 }));
    expect(state).toBe('ready');
    await setParam(page, 'view.follow', true);
    const probe = () => page.evaluate(() => ({ root: window.rigless.view.character.rootPosition().toArray(), camera: window.rigless.view.getCamera() }));
    const a = await probe();
    await page.locator('#scrub').fill('250');
    await drawn(page);
    const b = await probe();
    const moved = (i) => b.root[i] - a.root[i];
    expect(Math.hypot(moved(0), moved(2))).toBeGreaterThan(1); // the walk covers ground
    for (const key of ['target', 'position']) {
      expect(b.camera[key][0] - a.camera[key][0]).toBeCloseTo(moved(0), 3);
      expect(b.camera[key][1]).toBe(a.camera[key][1]); // height is left to the user
      expect(b.camera[key][2] - a.camera[key][2]).toBeCloseTo(moved(2), 3);
    }
    expect((await settled(page)).camera).toEqual(b.camera);
    await page.close();
  });

  it('the Copy link button puts the current view on the clipboard', async () => {
    const { page } = await open();
    await page.context().grantPermissions(['clipboard-read', 'clipboard-write'], { origin: new URL(base()).origin });
    await page.keyboard.press('Space');
    await page.locator('#copy-link').click();
    await expect.poll(() => page.locator('#notice').innerText()).toContain('Link copied');
    const copied = await page.evaluate(() => navigator.clipboard.readText());
    expect(copied).toBe(page.url());
    expect(decodeHash(new URL(copied).hash).state).toEqual((await stateOf(page)).state);
    await page.close();
  });

  const badLinks = {
    'not ours': ['#hello-world', 'does not hold a Rigless view'],
    garbage: ['#s=%%%not-lz-string%%%', 'damaged'],
    'too long': ['#s=' + 'A'.repeat(9000), 'too long'],
    'unknown version': ['#' + encodeState({ ...defaultState(), v: 2 }), 'version 2 is not supported'],
  };
  for (const [what, [hash, message]] of Object.entries(badLinks)) {
    it(`a ${what} link shows a notice and falls back to the default view`, async () => {
      const { page, state } = await open(hash);
      expect(state).toBe('ready');
      expect((await errors(page)).join('\n')).toContain(message);
      const s = (await stateOf(page)).state;
      expect({ ...s, frame: 0, camera: null }).toEqual(defaultState()); // it plays and frames the sample
      expect(await page.locator('#content-label').innerText()).toBe('sample: walk');
      await page.close();
    });
  }

  it('a link with bad fields keeps the good ones and clamps or replaces the rest', async () => {
    const raw = { ...defaultState(), playing: false, frame: 'x', clip: -3, params: { 'view.speed': 99, 'view.showMesh': 'yes', 'view.nope': 1 } };
    const { page, state } = await open('#' + encodeState(raw));
    expect(state).toBe('ready');
    const text = (await errors(page)).join('\n');
    for (const m of ['frame: expected a number', 'clip: expected an integer', 'view.speed: 99 is outside', 'view.showMesh: expected true or false', "unknown parameter 'view.nope'"])
      expect(text).toContain(m);
    const s = (await stateOf(page)).state;
    expect(s).toMatchObject({ playing: false, frame: 0, clip: 0, params: { 'view.speed': 4, 'view.showMesh': true } });
    await page.close();
  });

  it('a corrupt or empty file shows a notice and keeps the previous content', async () => {
    const { page, state } = await open();
    expect(state).toBe('ready');
    await page.keyboard.press('Space');
    await page.locator('#scrub').fill('12');
    await drawn(page);
    const label = await page.locator('#content-label').innerText();
    const before = await settled(page);
    const picture = await canvasStats(page, middle);
    const files = [
      { name: 'broken.bvh', mimeType: 'text/plain', buffer: Buffer.from('HIERARCHY\nROOT Hips\n{\n  OFFSET 0 0\n') },
      { name: 'empty.obj', mimeType: 'text/plain', buffer: Buffer.alloc(0) },
      { name: 'noise.glb', mimeType: 'model/gltf-binary', buffer: Buffer.from([0x67, 0x6c, 0x54, 0x46, 2, 0, 0, 0, 99, 0, 0, 0, 1, 2, 3]) },
    ];
    for (const [i, file] of files.entries()) {
      await page.setInputFiles('#file-input', file);
      await expect.poll(async () => (await errors(page)).length).toBe(i + 1);
      expect((await errors(page))[i]).toContain(file.name);
    }
    // Dropped on the page: the same path as the picker.
    await page.evaluate(() => {
      const data = new DataTransfer();
      data.items.add(new File(['OFFSET 1 2 3\nMOTION\n'], 'dropped.bvh'));
      window.dispatchEvent(new DragEvent('drop', { dataTransfer: data, bubbles: true, cancelable: true }));
    });
    await expect.poll(async () => (await errors(page)).length).toBe(files.length + 1);
    expect((await errors(page)).at(-1)).toContain('dropped.bvh');
    expect(await page.locator('#content-label').innerText()).toBe(label);
    expect(await page.locator('#local-flag').isHidden()).toBe(true);
    expect(await settled(page)).toEqual(before);
    await drawn(page);
    expect((await canvasStats(page, middle)).checksum).toBe(picture.checksum);
    await page.close();
  });

  it.skipIf(!hasData)('a dropped local file is shown and flagged: the link says it cannot carry it', async () => {
    const { page } = await open();
    await page.setInputFiles('#file-input', { name: 'my walk.bvh', mimeType: 'text/plain', buffer: Buffer.from(readData('mocap/cmu_02_01_walk.bvh')) });
    await expect.poll(() => page.locator('#content-label').innerText()).toBe('my walk.bvh (local file)');
    expect(await page.locator('#local-flag').isVisible()).toBe(true);
    expect(await counter(page)).toMatch(/ \/ 343$/);
    expect((await settled(page)).content).toEqual({ kind: 'local', name: 'my walk.bvh' });

    const hash = await page.evaluate(() => location.hash);
    const again = await open(hash);
    expect(again.state).toBe('ready');
    expect((await errors(again.page)).join('\n')).toContain('local file (my walk.bvh)');
    expect(await again.page.locator('#content-label').innerText()).toBe('sample: walk');
    await page.close();
    await again.page.close();
  });

  it.skipIf(!hasData)('an FBX character opens from the file picker and from a URL; a truncated one is a notice', async () => {
    const { page } = await open();
    const fbx = readData('fbx/quaternius_Male_Casual.fbx');
    await page.setInputFiles('#file-input', { name: 'male.fbx', mimeType: 'application/octet-stream', buffer: Buffer.from(fbx) });
    await expect.poll(() => page.locator('#content-label').innerText(), { timeout: 30_000 }).toBe('male.fbx (local file)');
    expect(await counter(page)).toMatch(/ \/ 40$/); // its first stack, Man_Clapping: 41 frames
    expect((await characterPixels(page)).character).toBeGreaterThan(0.01);
    await page.setInputFiles('#file-input', { name: 'cut.fbx', mimeType: 'application/octet-stream', buffer: Buffer.from(fbx.subarray(0, fbx.length >> 1)) });
    await expect.poll(async () => (await errors(page)).join('\n')).toMatch(/cut\.fbx: FBX: /);
    expect(await page.locator('#content-label').innerText()).toBe('male.fbx (local file)');
    await page.close();
    const byUrl = await open(linkTo({ content: urlContent('fbx/ufbx_maya_game_sausage_7500_binary_wiggle.fbx') }));
    expect(byUrl.state).toBe('ready');
    await expect.poll(() => byUrl.page.locator('#content-label').innerText()).toBe('ufbx_maya_game_sausage_7500_binary_wiggle.fbx (from URL)');
    expect(await counter(byUrl.page)).toMatch(/ \/ 19$/);
    await byUrl.page.close();
  });

  it.skipIf(!hasData)('an OBJ opens as a static mesh without a clip', async () => {
    const { page } = await open();
    await page.setInputFiles('#file-input', { name: 'base.obj', mimeType: 'text/plain', buffer: Buffer.from(readData('meshes/makehuman_base.obj')) });
    await expect.poll(() => page.locator('#content-label').innerText(), { timeout: 30_000 }).toBe('base.obj (local file)');
    expect(await counter(page)).toBe('no clip');
    expect(await page.locator('#play').isDisabled()).toBe(true);
    const px = await characterPixels(page);
    expect(px.character).toBeGreaterThan(0.03);
    await page.close();
  });
});
