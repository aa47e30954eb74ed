// The crowd re-adapts after a ground edit (issue 16): only the agents whose paths cross the change
// run again, the others keep their poses, and the latest of two quick edits wins. The invariant:
// after the edits, every agent equals a crowd adapted from scratch on the edited ground.
import os from 'node:os';
import { afterAll, beforeAll, describe, expect, inject, it } from 'vitest';
import { defaultState, encodeState } from '../../web/app/state.mjs';
import { defaultCrowd } from '../../web/views/crowd/crowd-state.mjs';
import { defaultTerrain } from '../../web/views/walk/terrain-state.mjs';
import { launch, openPage } from './browser.mjs';

let browser;
beforeAll(async () => {
  browser = await launch();
});
afterAll(async () => browser?.close());

const run = (page) => page.evaluate(() => __rigless.crowd);
const finished = (page) => expect.poll(async () => (await run(page))?.status, { timeout: 240_000, interval: 100 }).toBe('done');
/** Every joint of every agent on every frame: #agents arrays of #frames*#J*3. */
const allJoints = (page) => page.evaluate(() => __rigless.crowd.agents.map((_, i) => {
  const out = [];
  for (let f = 0; __rigless.crowdJoint(i, f, 0); ++f) for (let j = 0; __rigless.crowdJoint(i, f, j); ++j) out.push(...__rigless.crowdJoint(i, f, j));
  return out;
}));
const maxGap = (a, b) => a.reduce((m, v, k) => Math.max(m, Math.abs(v - b[k])), 0);

describe('crowd: a ground edit re-adapts the agents it touches', () => {
  it('two quick brush strokes: the agents off their paths stay, the rest equal a crowd adapted from scratch', async () => {
    // A faint stroke far off makes the ground a painted height field before and after the edits.
    const far = { x: 40, z: 40, radius: 0.2, strength: 0.01 };
    const state = { ...defaultState(), mode: 'crowd', playing: false, crowd: { ...defaultCrowd(), count: 64, spacing: 1.2 }, terrain: { ...defaultTerrain(), strokes: [far] } };
    const { page, state: ready, logs } = await openPage(browser, inject('baseUrl') + '#' + encodeState(state));
    expect(ready, logs.join('\n')).toBe('ready');
    await finished(page);
    const before = await allJoints(page);
    // Two strokes on the paths of two agents at mid-walk, the second before the first is done.
    const at = (i) => page.evaluate((i) => __rigless.crowdJoint(i, 60, 0), i);
    const [ax, , az] = await at(3), [bx, , bz] = await at(40);
    const a = { x: ax, z: az, radius: 0.5, strength: 0.15 }, b = { x: bx, z: bz, radius: 0.5, strength: -0.12 };
    const t0 = Date.now();
    await page.evaluate((strokes) => window.rigless.store.set({ terrain: { ...window.rigless.store.get().terrain, strokes } }), [far, a]);
    await expect.poll(async () => (await run(page)).stale, { timeout: 10_000, interval: 50 }).toBeGreaterThan(0);
    await page.evaluate((strokes) => window.rigless.store.set({ terrain: { ...window.rigless.store.get().terrain, strokes } }), [far, a, b]);
    await expect.poll(async () => (await run(page)).changedCells, { timeout: 10_000, interval: 50 }).toBeGreaterThan(0);
    await finished(page);
    const r = await run(page);
    console.log(`crowd: two strokes re-adapted ${r.todo} of ${r.total} agents (${r.changedCells} changed cells) in ${((Date.now() - t0) / 1000).toFixed(1)} s (load average ${os.loadavg().map((x) => x.toFixed(1)).join(' ')})`);
    expect(r.stale).toBe(0);
    expect(r.todo).toBeGreaterThanOrEqual(2);
    expect(r.todo).toBeLessThan(r.total / 2);
    const after = await allJoints(page);
    const moved = after.map((p, i) => maxGap(p, before[i]) > 0);
    expect(moved[3] && moved[40]).toBe(true);
    expect(moved.filter(Boolean).length).toBeLessThanOrEqual(r.todo);
    // The same link from scratch: every agent, re-adapted or kept, is what a full run gives.
    const link = await page.evaluate(() => location.hash);
    await page.close();
    const fresh = await openPage(browser, inject('baseUrl') + link);
    await finished(fresh.page);
    expect((await run(fresh.page)).todo).toBe(64);
    const scratch = await allJoints(fresh.page);
    const gaps = scratch.map((p, i) => maxGap(p, after[i]));
    expect(Math.max(...gaps)).toBeLessThan(1e-5);
    await fresh.page.close();
  }, 600_000);
});
