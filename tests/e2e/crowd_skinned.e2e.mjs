// The crowd drawn as skinned characters (issue 16): every agent is the content's mesh (or, for a
// bare BVH, a capsule body) skinned on the GPU from one bone texture, a handful of instanced draw
// calls for 1,000 agents. The GPU's pose is checked against the same agent skinned on the CPU:
// the CPU's vertices, projected with the page's camera, must land on the pixels the GPU drew.
import os from 'node:os';
import { afterAll, beforeAll, describe, expect, inject, it } from 'vitest';
import { loadCore } from '../../wasm/js/core.mjs';
import { defaultState, encodeState } from '../../web/app/state.mjs';
import { defaultCrowd } from '../../web/views/crowd/crowd-state.mjs';
import { launch, openPage } from './browser.mjs';

let browser;
beforeAll(async () => {
  browser = await launch();
});
afterAll(async () => browser?.close());

const linkTo = (crowd) => '#' + encodeState({ ...defaultState(), mode: 'crowd', playing: false, crowd: { ...defaultCrowd(), ...crowd } });
const run = (page) => page.evaluate(() => __rigless.crowd);
const finished = (page, timeout) => expect.poll(async () => (await run(page))?.status, { timeout, interval: 250 }).toBe('done');
const errors = (page) => page.locator('#notice li.error').allInnerTexts();
const load = () => os.loadavg().map((x) => x.toFixed(1)).join(' ');

/**
 * Draws agent `agent` (default: the nearest) alone at `frame` and compares with its CPU skinning at
 * `frame` and at `frame + lag` (a close-up: the camera moves): { hit, lagHit, pixels, vertices, boxGap } where hit is the share of
 * projected CPU vertices on (or within 1 px of) the GPU's pixels of the crowd drawn alone and boxGap the largest difference
 * of the two screen bounding boxes' sides, in pixels.
 */
function gpuAgainstCpu(page, frame, lag) {
  return page.evaluate(({ frame, lag }) => {
    const { view, store } = window.rigless;
    const group = view.scene.getObjectByName('crowd');
    const drawing = group.userData.drawing;
    store.set({ frame, playing: false });
    const agent = drawing.near[0] ?? drawing.far[0];
    drawing.solo = agent;
    // A close-up of the agent: it fills a good part of the picture.
    const [x, y, z] = drawing.joint(agent, Math.floor(frame - drawing.offsets[agent]), 0) ?? drawing.joint(agent, 0, 0);
    view.camera.position.set(x + 1.3 * drawing.size, y + 0.8 * drawing.size, z + 2 * drawing.size);
    view.camera.lookAt(x, y, z);
    view.camera.updateMatrixWorld();
    drawing.update(view.camera, frame, store.get().loop);
    const grab = () => {
      view.render();
      const gl = view.renderer.domElement;
      const c = Object.assign(document.createElement('canvas'), { width: gl.width, height: gl.height });
      const ctx = c.getContext('2d');
      ctx.drawImage(gl, 0, 0);
      return ctx.getImageData(0, 0, c.width, c.height);
    };
    // The crowd alone: the ground would hide the feet that sink into it.
    const others = [];
    view.scene.traverse((o) => (o.isMesh || o.isLine || o.isPoints) && o.visible && o.parent !== group && others.push(o));
    for (const o of others) o.visible = false;
    const shown = grab();
    group.visible = false;
    const hidden = grab();
    group.visible = true;
    for (const o of others) o.visible = true;
    drawing.solo = -1;
    const W = shown.width, H = shown.height, mask = new Uint8Array(W * H);
    let pixels = 0, bx0 = W, bx1 = -1, by0 = H, by1 = -1;
    for (let i = 0; i < W * H; ++i) {
      const d = Math.abs(shown.data[i * 4] - hidden.data[i * 4]) + Math.abs(shown.data[i * 4 + 1] - hidden.data[i * 4 + 1]) + Math.abs(shown.data[i * 4 + 2] - hidden.data[i * 4 + 2]);
      if (d > 6) {
        mask[i] = 1;
        pixels++;
        const x = i % W, y = Math.floor(i / W);
        bx0 = Math.min(bx0, x); bx1 = Math.max(bx1, x); by0 = Math.min(by0, y); by1 = Math.max(by1, y);
      }
    }
    const covered = (x, y) => {
      for (let dy = -1; dy <= 1; ++dy) for (let dx = -1; dx <= 1; ++dx) if (mask[(y + dy) * W + x + dx]) return true;
      return false;
    };
    const project = (f) => {
      const cpu = drawing.cpuSkin(agent, f, store.get().loop), v = view.camera.position.clone();
      let on = 0, n = 0, x0 = W, x1 = -1, y0 = H, y1 = -1;
      for (let i = 0; i < cpu.length; i += 3) {
        v.set(cpu[i], cpu[i + 1], cpu[i + 2]).project(view.camera);
        const x = Math.round(((v.x + 1) / 2) * W - 0.5), y = Math.round(((1 - v.y) / 2) * H - 0.5);
        if (x < 1 || y < 1 || x >= W - 1 || y >= H - 1) continue;
        n++;
        if (covered(x, y)) on++;
        x0 = Math.min(x0, x); x1 = Math.max(x1, x); y0 = Math.min(y0, y); y1 = Math.max(y1, y);
      }
      return { hit: on / Math.max(1, n), vertices: n, box: [x0, x1, y0, y1] };
    };
    const now = project(frame), later = project(frame + lag);
    view.render();
    const boxGap = Math.max(...[bx0, bx1, by0, by1].map((b, k) => Math.abs(b - now.box[k])));
    return { agent, hit: now.hit, lagHit: later.hit, pixels, vertices: now.vertices, boxGap };
  }, { frame, lag });
}

describe('crowd drawn as skinned characters', () => {
  it('1,000 agents of sample:walk: a handful of draw calls, no boxes, the GPU pose is the CPU pose', async () => {
    const { page, state, logs } = await openPage(browser, inject('baseUrl') + linkTo({ count: 1000 }));
    expect(state, logs.join('\n')).toBe('ready');
    await finished(page, 600_000);
    expect(await errors(page), logs.join('\n')).toEqual([]);
    const r = await run(page);
    console.log(`crowd: 1000 agents × 121 frames adapted in ${r.seconds.toFixed(1)} s on ${r.workers} workers ` +
      `(the agents' adapt time summed: ${r.workSeconds.toFixed(1)} s; load average ${load()})`);
    expect(r).toMatchObject({ total: 1000, done: 1000, failed: 0, drawn: 1000 });
    // Every agent drawn once, the near ones with the mannequin, the rest with capsule bodies.
    expect(r.instances.near + r.instances.far).toBe(1000);
    expect(r.drawCalls).toBeLessThanOrEqual(3);
    const scene = await page.evaluate(() => {
      const group = window.rigless.view.scene.getObjectByName('crowd');
      const { renderer } = window.rigless.view;
      const calls = () => {
        window.rigless.view.render();
        return renderer.info.render.calls;
      };
      const shown = calls();
      group.visible = false;
      const hidden = calls();
      group.visible = true;
      const meshes = group.children.map((m) => ({ name: m.name, vertices: m.geometry.attributes.position.count, instances: m.geometry.instanceCount }));
      return { calls: shown - hidden, meshes };
    });
    console.log(`crowd: ${scene.calls} draw calls for 1000 agents: ${JSON.stringify(scene.meshes)}`);
    expect(scene.calls).toBe(r.drawCalls);
    const frameMs = await page.evaluate(() => {
      const { view } = window.rigless, gl = view.renderer.getContext(), t0 = performance.now();
      view.render();
      gl.readPixels(0, 0, 1, 1, gl.RGBA, gl.UNSIGNED_BYTE, new Uint8Array(4)); // waits for the GPU
      return performance.now() - t0;
    });
    console.log(`crowd: drawing the whole frame takes ${frameMs.toFixed(1)} ms in this Chromium's GPU (SwiftShader: the CPU)`);
    expect(scene.meshes.find((m) => m.name === 'crowd near').vertices).toBe(6002); // the mannequin
    // Posing cost on the page's thread: the drawing's update (level of detail, frame uniform) per
    // frame, without the GPU's drawing.
    const costs = await page.evaluate(() => {
      const { view, store } = window.rigless, drawing = view.scene.getObjectByName('crowd').userData.drawing, out = [];
      for (let f = 0; f < 60; ++f) {
        const t0 = performance.now();
        drawing.update(view.camera, f + 0.5, store.get().loop);
        out.push(performance.now() - t0);
      }
      return out.sort((a, b) => a - b);
    });
    console.log(`crowd: posing 1000 agents costs the page ${costs[30].toFixed(3)} ms median, ${costs[59].toFixed(3)} ms worst of 60 frames (load average ${load()})`);
    // The agents' pixels: drawn where the CPU skinning of the same agent puts its vertices, and a
    // pose 15 frames later does not fit (the check can tell poses apart).
    if (process.env.CROWD_SHOT) await page.screenshot({ path: process.env.CROWD_SHOT });
    const check = await gpuAgainstCpu(page, 47.5, 15);
    console.log(`crowd: agent ${check.agent} GPU vs CPU skinning: ${(100 * check.hit).toFixed(1)} % of ${check.vertices} vertices on its ${check.pixels} pixels ` +
      `(${(100 * check.lagHit).toFixed(1)} % 15 frames later), boxes ${check.boxGap} px apart`);
    expect(check.pixels).toBeGreaterThan(300);
    expect(check.hit).toBeGreaterThan(0.99);
    expect(check.boxGap).toBeLessThanOrEqual(2);
    expect(check.lagHit).toBeLessThan(0.8);
    await page.close();
  }, 900_000);

  it('a bare BVH: capsule bodies skinned to its skeleton, near and far', async () => {
    const core = await loadCore();
    const walk = core.sample('walk').asset;
    const bvh = walk.export('bvh', 0);
    walk.dispose();
    const { page } = await openPage(browser, inject('baseUrl'));
    await page.setInputFiles('#file-input', { name: 'walk.bvh', mimeType: 'text/plain', buffer: Buffer.from(bvh.bytes) });
    await expect.poll(() => page.locator('#content-label').innerText()).toContain('walk.bvh');
    await page.selectOption('[data-control="mode"] select', 'crowd');
    await page.locator('[data-crowd="count"] input').last().fill('60');
    await page.locator('[data-crowd="count"] input').last().press('Enter');
    await expect.poll(async () => (await run(page))?.total, { timeout: 30_000 }).toBe(60);
    await finished(page, 180_000);
    expect(await errors(page)).toEqual([]);
    const r = await run(page);
    expect(r).toMatchObject({ done: 60, failed: 0, drawn: 60, drawCalls: 2 });
    expect(r.instances.near + r.instances.far).toBe(60);
    const meshes = await page.evaluate(() => window.rigless.view.scene.getObjectByName('crowd').children.map((m) => m.geometry.attributes.position.count));
    expect(meshes[0]).toBeGreaterThan(meshes[1]); // the far body has fewer segments
    const check = await gpuAgainstCpu(page, 30.25, 15);
    console.log(`crowd (BVH): agent ${check.agent} GPU vs CPU: ${(100 * check.hit).toFixed(1)} % of ${check.vertices} vertices on ${check.pixels} pixels, ${(100 * check.lagHit).toFixed(1)} % 15 frames later, boxes ${check.boxGap} px apart`);
    expect(check.pixels).toBeGreaterThan(300);
    expect(check.hit).toBeGreaterThan(0.99);
    expect(check.boxGap).toBeLessThanOrEqual(2);
    expect(check.lagHit).toBeLessThan(0.8);
    await page.close();
  }, 300_000);
});
