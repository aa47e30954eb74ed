// The pre-roll view's editing in Chromium (issues 5 and 6, page parts): the rig route on the
// mannequin with its skeleton and key poses, Pose Fix, Poisson vs rig figures, a rig-route frame and a
// proposed shape as intermediate shapes, manual alignment, the link carrying all of it, a non-human
// shape refused by the rig route, and the downloads (GLB through gltf-validator, OBJ).
import { readFileSync } from 'node:fs';
import { validateBytes } from 'gltf-validator';
import { afterAll, beforeAll, describe, expect, inject, it } from 'vitest';
import { defaultState, encodeState } from '../../web/app/state.mjs';
import { paramDefaults } from '../../wasm/js/params.mjs';
import { defaultPreroll } from '../../web/views/preroll/preroll-state.mjs';
import { loadCore } from '../../wasm/js/core.mjs';
import { createPreroll, makeTube } from '../../wasm/js/preroll.mjs';
import { canvasStats, launch, openPage, settled } from './browser.mjs';

const coreFlagsCrossings = await (async () => {
  const core = await loadCore();
  const tube = makeTube(core, { segments: 8, rings: 8 });
  const r = createPreroll(core, { neutral: tube.positions, triangles: tube.triangles, target: tube.target, frames: 2 });
  const flags = r.ok && r.preroll.sequence('linear').selfIntersections !== undefined;
  r.preroll?.dispose();
  return flags;
})();

let browser;
beforeAll(async () => {
  browser = await launch();
});
afterAll(async () => browser?.close());

const open = (hash = '') => openPage(browser, inject('baseUrl') + hash);
const link = (patch = {}, params = {}, preroll = {}) =>
  '#' + encodeState({ ...defaultState(), mode: 'preroll', playing: false, ...patch, params: { ...paramDefaults(), ...params }, preroll: { ...defaultPreroll(), ...preroll } });
const mannequin = (params = {}) => ({ 'preroll.shape': 'mannequin', ...params });
const errors = (page) => page.locator('#notice li.error').allInnerTexts();
const numbers = (page) => page.evaluate(() => window.__rigless.preroll);
const drawn = (page) => page.evaluate(() => new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(r))));
const picture = async (page) => (await drawn(page), canvasStats(page, { x0: 0.25, y0: 0.05, x1: 0.75, y1: 0.95 }));
const edit = (page, name) => page.locator(`[data-edit="${name}"]`);
async function setEdit(page, name, value) {
  const input = edit(page, name).locator('input').first();
  await input.fill(String(value));
  await input.press('Enter');
}
const click = (page, name) => edit(page, name).locator('button').click();
const markers = (page, kind) => page.locator(`#preroll-keys button[data-kind="${kind}"]`).evaluateAll((b) => b.map((x) => Number(x.dataset.frame)));
const distance = (a, b) => Math.hypot(...a.map((x, k) => x - b[k]));

describe('pre-roll rig route and edits', () => {
  it('switching the mannequin to the rig route shows its skeleton, key poses on the timeline and both routes\' figures', async () => {
    const { page, state, logs } = await open(link({ frame: 12 }, mannequin()));
    expect(state, `${(await errors(page)).join('\n')}\n${logs.join('\n')}`).toBe('ready');
    expect(await page.locator('#content-label').innerText()).toBe('pre-roll: mannequin sample');
    const poisson = await numbers(page);
    expect(poisson.method).toBe('poisson');
    expect(poisson.routes.rig).toBeNull();
    const before = await picture(page);
    expect(before.nonBackground / before.pixels).toBeGreaterThan(0.02);

    await page.selectOption('[data-param="preroll.method"] select', 'rig');
    await expect.poll(async () => (await numbers(page))?.method).toBe('rig');
    const rig = await numbers(page);
    expect(await errors(page)).toEqual([]);
    expect(rig.rig.joints).toBe(27); // CMU without fingers
    expect(rig.rig.targetError).toBeLessThan(0.02); // the last frame within 2% of the bbox diagonal of the target
    expect(rig.rig.keyFrames).toEqual([0, 12, 24]);
    expect(await markers(page, 'pose')).toEqual([0, 12, 24]);
    // Both routes' figures are on screen; the rig route has its own.
    for (const r of ['poisson', 'linear', 'rig']) expect(Number.isFinite(rig.routes[r].p95)).toBe(true);
    expect(rig.routes.poisson).toEqual(poisson.routes.poisson);
    expect(rig.routes.rig.p95).not.toBe(rig.routes.poisson.p95);
    const compare = await page.locator('#preroll-compare').innerText();
    expect(compare).toMatch(/poisson [\d.]+ \/ ±[\d.]+% · linear [\d.]+ \/ ±[\d.]+% · rig [\d.]+ \/ ±[\d.]+%/);
    expect(await page.locator('#preroll-readout').innerText()).toContain('rig: frame -12'); // 12 frames before the walk (the mannequin's shot)
    // The mesh is another one (skinned, not interpolated) and the skeleton is drawn over it.
    expect(distance(rig.centroid, poisson.centroid)).toBeGreaterThan(1e-4);
    expect((await picture(page)).checksum).not.toBe(before.checksum);
    expect(await page.evaluate(() => window.rigless.view.scene.getObjectByName('rig skeleton').visible)).toBe(true);
    // Back to Poisson: its picture again, no skeleton.
    await page.selectOption('[data-param="preroll.method"] select', 'poisson');
    await expect.poll(async () => (await numbers(page)).method).toBe('poisson');
    expect((await picture(page)).checksum).toBe(before.checksum);
    expect(await page.evaluate(() => window.rigless.view.scene.getObjectByName('rig skeleton').visible)).toBe(false);
    await page.close();
  });

  it('side by side: the rig route beside the Poisson route (compare in the link), and off again', async () => {
    const alone = await open(link({ frame: 12 }, mannequin()));
    const alonePicture = await picture(alone.page);
    await alone.page.close();
    const { page, state } = await open(link({ frame: 12 }, mannequin({ 'preroll.compare': 'rig' })));
    expect(state).toBe('ready');
    expect(await errors(page)).toEqual([]);
    const n = await numbers(page);
    expect(n).toMatchObject({ method: 'poisson', compared: 'rig' });
    expect((await settled(page)).params['preroll.compare']).toBe('rig');
    const meshes = await page.evaluate(() => ['pre-roll mesh', 'pre-roll compared mesh'].map((name) => {
      const o = window.rigless.view.scene.getObjectByName(name);
      o.geometry.computeBoundingBox();
      return { visible: o.visible, x: o.position.x, box: [o.geometry.boundingBox.min.x, o.geometry.boundingBox.max.x] };
    }));
    expect(meshes.map((m) => m.visible)).toEqual([true, true]);
    // The compared mesh stands to the right of the shown one, not over it.
    expect(meshes[1].box[0] + meshes[1].x).toBeGreaterThan(meshes[0].box[1]);
    const both = await picture(page);
    expect(both.checksum).not.toBe(alonePicture.checksum);
    await page.selectOption('[data-param="preroll.compare"] select', 'none');
    await expect.poll(async () => (await numbers(page)).compared).toBeNull();
    expect(await page.evaluate(() => window.rigless.view.scene.getObjectByName('pre-roll compared mesh').visible)).toBe(false);
    await page.close();
  });

  it('Pose Fix: turning a joint of a key pose moves the mesh there, the fix is in the link, reset undoes it', async () => {
    const { page, state } = await open(link({ frame: 12 }, mannequin({ 'preroll.method': 'rig' })));
    expect(state).toBe('ready');
    const before = await numbers(page);
    const beforePicture = await picture(page);
    await page.locator('#preroll-keys button[data-kind="pose"][data-index="1"]').click();
    // A click on a drawn joint picks it for Pose Fix.
    const wrist = await page.evaluate(() => {
      const { view } = window.rigless;
      const points = view.scene.getObjectByName('rig skeleton').children[1].geometry.attributes.position;
      const names = [...document.querySelectorAll('[data-edit="pose.joint"] option')].map((o) => o.value);
      const j = names.indexOf('lwrist');
      const v = new (view.camera.position.constructor)().fromBufferAttribute(points, j).project(view.camera);
      const rect = view.renderer.domElement.getBoundingClientRect();
      return { x: rect.left + ((v.x + 1) / 2) * rect.width, y: rect.top + ((1 - v.y) / 2) * rect.height };
    });
    await page.mouse.click(wrist.x, wrist.y);
    await expect.poll(() => page.locator('[data-edit="pose.joint"] select').inputValue()).toBe('lwrist');
    await page.selectOption('[data-edit="pose.joint"] select', 'lhumerus');
    await setEdit(page, 'pose.rz', 70);
    await expect.poll(async () => (await settled(page)).preroll.fixes).toEqual([{ key: 1, joint: 'lhumerus', rotate: [0, 0, 70] }]);
    await expect.poll(async () => distance((await numbers(page)).centroid, before.centroid)).toBeGreaterThan(1e-3);
    expect((await picture(page)).checksum).not.toBe(beforePicture.checksum);
    // The key poses either side are untouched: frame 0 is still the rest mesh.
    await page.locator('#scrub').fill('0');
    await expect.poll(async () => (await numbers(page)).frame).toBe(0);
    const rest = (await numbers(page)).centroid;
    await click(page, 'pose.reset');
    await expect.poll(async () => (await settled(page)).preroll.fixes).toEqual([]);
    expect((await numbers(page)).centroid).toEqual(rest);
    await page.locator('#scrub').fill('12');
    await expect.poll(async () => (await numbers(page)).centroid).toEqual(before.centroid);
    expect(await errors(page)).toEqual([]);
    await page.close();
  });

  it('a rig-route frame becomes an intermediate shape of the Poisson route, a key on its timeline', async () => {
    const { page } = await open(link({ frame: 8 }, mannequin({ 'preroll.method': 'rig' })));
    const rigFrame = (await numbers(page)).centroid;
    await click(page, 'via.fromRig');
    await expect.poll(async () => (await numbers(page))?.method).toBe('poisson');
    const s = await settled(page);
    expect(s.preroll.via).toEqual([{ source: 'rig', at: 8, frame: 8 }]);
    expect(s.params['preroll.method']).toBe('poisson');
    const n = await numbers(page);
    // The given keys; faces near pi after it may add a proposed shape (intermediates: auto).
    expect(n.givenKeyFrames).toEqual([0, 8, 24]);
    expect(n.keyFrames).toEqual(expect.arrayContaining([0, 8, 24]));
    expect(await markers(page, 'via')).toEqual([8]);
    // The Poisson route passes through that shape at its frame.
    expect(distance(n.centroid, rigFrame)).toBeLessThan(1e-4);
    // Move it to frame 14, then remove it (the slider reads as the timeline: 14 - N before the walk).
    await setEdit(page, 'via.frame', 14 - 24);
    await expect.poll(async () => (await numbers(page)).givenKeyFrames).toEqual([0, 14, 24]);
    await click(page, 'via.remove');
    await expect.poll(async () => (await numbers(page)).givenKeyFrames).toEqual([0, 24]);
    expect(await errors(page)).toEqual([]);
    await page.close();
  });

  it('the near-pi warning and a proposed intermediate shape; the proposal lowers the deviation', async () => {
    // By default the proposal is passed through at once (intermediates: auto), a key marker on the timeline.
    const auto = await open(link({ frame: 12 }, { 'preroll.bend': 170, 'preroll.twist': 170 }));
    await expect.poll(() => auto.page.locator('#preroll-warning').innerText()).toMatch(/rotate near π.*passing through the proposed intermediate shape at frame \d+/);
    const added = await numbers(auto.page);
    expect(added.givenKeyFrames).toEqual([0, 24]);
    expect(added.keyFrames).toHaveLength(3);
    await auto.page.close();
    // Left to the user (intermediates: none), Propose adds it at the frame of the largest deviation.
    const { page } = await open(link({ frame: 12 }, { 'preroll.bend': 170, 'preroll.twist': 170, 'preroll.intermediates': 'none' }));
    const before = await numbers(page);
    await expect.poll(() => page.locator('#preroll-warning').innerText()).toMatch(/rotate near π.*\(Propose\)/);
    await click(page, 'via.propose');
    const frame = added.keyFrames[1];
    await expect.poll(async () => (await numbers(page)).keyFrames).toEqual([0, frame, 24]);
    expect((await settled(page)).preroll.via).toEqual([{ source: 'proposed', frame }]);
    expect(await page.locator('#notice').innerText()).toMatch(/Proposed intermediate shape at frame -?\d+, .*p95 [\d.]+ as interpolated, [\d.]+ fitted/);
    const after = await numbers(page);
    expect(after.via).toBe(1);
    expect(after.routes.poisson.p95).toBeLessThanOrEqual(before.routes.poisson.p95);
    expect(await errors(page)).toEqual([]);
    await page.close();
  });

  // The core's self-intersection check (Preroll.sequence().selfIntersections) is newer than this view.
  it.skipIf(!coreFlagsCrossings)('frames where the mesh crosses itself are flagged (linear blending of a 170° bend and twist)', async () => {
    const { page } = await open(link({ frame: 12 }, { 'preroll.bend': 170, 'preroll.twist': 170, 'preroll.method': 'linear' }));
    await expect.poll(async () => (await numbers(page)).crossingFrames?.length ?? 0).toBeGreaterThan(0);
    const crossing = (await numbers(page)).crossingFrames;
    expect(crossing.every((f) => f > 0 && f < 24)).toBe(true);
    expect(await page.locator('#preroll-warning').innerText()).toMatch(/linear: the mesh crosses itself in frames \d+/);
    await page.close();
  });

  it('manual alignment turns the neutral (frame 0) and a link reopens route, alignment, shapes and fixes exactly', async () => {
    const { page } = await open(link({ frame: 0 }, { 'preroll.align': 'manual' }));
    const straight = await numbers(page);
    await setEdit(page, 'align.rz', 30);
    await setEdit(page, 'align.tx', 1.5);
    await expect.poll(async () => (await settled(page)).preroll.align).toEqual({ rotate: [0, 0, 30], translate: [1.5, 0, 0], scale: 1 });
    await expect.poll(async () => distance((await numbers(page)).centroid, straight.centroid)).toBeGreaterThan(1);
    await page.close();

    const state = link({ frame: 10 }, mannequin({ 'preroll.method': 'rig', 'preroll.keys': 4, 'preroll.align': 'manual' }), {
      align: { rotate: [0, 20, 0], translate: [0, 0, 0.2], scale: 1 },
      via: [{ source: 'rig', at: 6, frame: 7 }],
      fixes: [{ key: 2, joint: 'rradius', rotate: [40, 0, 0] }],
    });
    const first = await open(state);
    expect(first.state).toBe('ready');
    expect(await errors(first.page)).toEqual([]);
    const saved = await settled(first.page);
    const shown = await numbers(first.page);
    const shownPicture = await picture(first.page);
    const hash = await first.page.evaluate(() => location.hash);
    await first.page.close();
    expect(hash.length).toBeLessThan(2000);
    const again = await open(hash);
    expect(await errors(again.page)).toEqual([]);
    expect(await settled(again.page)).toEqual(saved);
    expect(await numbers(again.page)).toEqual(shown);
    expect((await picture(again.page)).checksum).toBe(shownPicture.checksum);
    await again.page.close();
  });

  it('the rig route refuses the tube with a clear notice; the Poisson route stays shown and available', async () => {
    const { page } = await open(link({ frame: 12 }));
    const poisson = await numbers(page);
    await page.selectOption('[data-param="preroll.method"] select', 'rig');
    await expect.poll(() => errors(page)).toEqual([expect.stringMatching(/^Rig route: neutral: .+ The Poisson route stays available/)]);
    await expect.poll(async () => (await numbers(page)).rig?.error).toMatch(/\w+/);
    const n = await numbers(page);
    expect(n.method).toBe('poisson');
    expect(n.centroid).toEqual(poisson.centroid);
    expect(await page.locator('#preroll-readout').innerText()).toContain('poisson');
    await page.selectOption('[data-param="preroll.method"] select', 'linear');
    await expect.poll(async () => (await numbers(page)).method).toBe('linear');
    expect(await errors(page)).toHaveLength(1); // not repeated
    await page.close();
  });

  it('a neutral and a target from local files: shown, flagged as not linkable, and a link made from them says so', async () => {
    // A closed box-like tube of 8 x 6 quads, and the same mesh bent by 80 degrees about z.
    const seg = 8, rings = 6;
    const ring = (r, bend) => Array.from({ length: seg }, (_, s) => {
      const a = (2 * Math.PI * s) / seg, y = r * 0.5, t = (bend * Math.PI / 180) * (r / (rings - 1));
      const x = 0.3 * Math.cos(a);
      return [x * Math.cos(t) - y * Math.sin(t), x * Math.sin(t) + y * Math.cos(t), 0.3 * Math.sin(a)];
    });
    const obj = (bend) => {
      const v = [];
      for (let r = 0; r < rings; r++) v.push(...ring(r, bend));
      const f = [];
      for (let r = 0; r + 1 < rings; r++)
        for (let s = 0; s < seg; s++) {
          const a = r * seg + s + 1, b = r * seg + ((s + 1) % seg) + 1;
          f.push([a, b, b + seg], [a, b + seg, a + seg]);
        }
      for (let s = 1; s + 1 < seg; s++) f.push([1, s + 2, s + 1], [(rings - 1) * seg + 1, (rings - 1) * seg + s + 1, (rings - 1) * seg + s + 2]);
      return Buffer.from(v.map((p) => `v ${p.join(' ')}`).concat(f.map((t) => `f ${t.join(' ')}`)).join('\n') + '\n');
    };
    const { page } = await open(link({ frame: 6 }));
    await page.setInputFiles('#preroll-neutral-input', { name: 'straight.obj', mimeType: 'text/plain', buffer: obj(0) });
    await page.setInputFiles('#preroll-target-input', { name: 'bent.obj', mimeType: 'text/plain', buffer: obj(80) });
    await expect.poll(async () => (await settled(page)).params['preroll.shape']).toBe('file');
    expect(await errors(page)).toEqual([]);
    const saved = await settled(page);
    expect(saved.preroll.files).toEqual({ neutral: 'straight.obj', target: 'bent.obj' });
    await expect.poll(() => page.locator('#content-label').innerText()).toBe('pre-roll: file sample');
    expect(await page.locator('#local-flag').isVisible()).toBe(true);
    const shown = await numbers(page);
    const count = await page.evaluate(() => window.rigless.view.scene.getObjectByName('pre-roll mesh').geometry.attributes.position.count);
    expect(count).toBe(3 * (2 * seg * (rings - 1) + 2 * (seg - 2)));
    expect(shown.routes.poisson.p95).toBeLessThan(shown.routes.linear.p95);
    const hash = await page.evaluate(() => location.hash);
    await page.close();

    const again = await open(hash);
    expect(again.state).toBe('ready');
    await expect.poll(() => errors(again.page)).toEqual([expect.stringMatching(/neutral was a local file \(straight\.obj\): a link cannot carry files.*target was a local file \(bent\.obj\).*default pre-roll/)]);
    expect((await settled(again.page)).params['preroll.shape']).toBe('tube');
    await again.page.close();
  });

  for (const [name, params] of [['Poisson', {}], ['rig', mannequin({ 'preroll.method': 'rig', 'preroll.frames': 6 })]])
    it(`downloads: the ${name} route's GLB passes gltf-validator; the frame's OBJ has every vertex`, async () => {
      const { page } = await open(link({ frame: 3 }, params));
      const [glb] = await Promise.all([page.waitForEvent('download'), click(page, 'export.glb')]);
      const bytes = new Uint8Array(readFileSync(await glb.path()));
      expect(glb.suggestedFilename()).toMatch(/^preroll-(poisson|rig)\.glb$/);
      const report = await validateBytes(bytes);
      expect(report.issues.numErrors, JSON.stringify(report.issues.messages.slice(0, 5))).toBe(0);
      expect(report.info.animationCount).toBe(1);
      const [obj] = await Promise.all([page.waitForEvent('download'), click(page, 'export.obj')]);
      expect(obj.suggestedFilename()).toMatch(/\.0003\.obj$/);
      const text = readFileSync(await obj.path(), 'utf8');
      const vertices = text.split('\n').filter((l) => l.startsWith('v ')).length;
      const expected = await page.evaluate(() => window.rigless.view.scene.getObjectByName('pre-roll mesh').geometry.attributes.position.count);
      expect(vertices).toBeGreaterThan(100);
      expect(text.split('\n').filter((l) => l.startsWith('f ')).length * 3).toBe(expected); // one drawn vertex per face corner
      await page.close();
    });
});
