// `rigless adapt --agents`: a small crowd through the real worker pool. Each GLB re-imports with
// the input's joints, starts at its position, walks along its heading, is delayed by its offset
// and validates; bad AGENTS.json is refused naming the agent; a failing agent fails alone.
import { spawnSync } from 'node:child_process';
import { existsSync, mkdtempSync, readFileSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { validateBytes } from 'gltf-validator';
import { beforeAll, describe, expect, it } from 'vitest';
import { loadCore } from '../../wasm/js/core.mjs';
import { analyse } from '../../wasm/js/terrain.mjs';
import { parseAgents } from '../../wasm/js/crowd/agents.mjs';
import { placeClip } from '../../wasm/js/crowd/place.mjs';
import { dataPath, hasData } from './data.mjs';

const cli = new URL('../../wasm/js/cli.mjs', import.meta.url).pathname;
const rigless = (...args) => spawnSync(process.execPath, [cli, ...args], { encoding: 'utf8' });
const tmp = mkdtempSync(join(tmpdir(), 'rigless-crowd-'));
const cmu = dataPath('mocap/cmu_02_01_walk.bvh');
const blob =
  'HIERARCHY\nROOT Body\n{\n OFFSET 0 0 0\n CHANNELS 3 Xposition Yposition Zposition\n End Site\n {\n  OFFSET 0 1 0\n }\n}\nMOTION\nFrames: 3\nFrame Time: 0.033333\n0 0 0\n0 0 0\n0 0 0\n';

const agents = [
  { clip: 'sample:walk', position: [0, 0], heading: 0 },
  { clip: 'sample:walk', position: [3, 1], heading: 90, offset: 12 },
  { clip: 'sample:walk', position: [3, 1], heading: 90 }, // agent 1 without its offset
  { clip: 'sample:walk', position: [-2, 5], heading: -135, offset: 4, frames: 100 },
  ...(hasData ? [{ clip: cmu, position: [1, -3], heading: 30, offset: 7 }] : []),
];

const writeAgents = (name, list) => {
  const path = join(tmp, name);
  writeFileSync(path, typeof list === 'string' ? list : JSON.stringify(list));
  return path;
};

/** Hip (the joint the terrain stages and the placement use) track of an asset's first clip. */
function hipTrack(core, asset) {
  const an = analyse(core, asset);
  expect(an.ok).toBe(true);
  const J = asset.info.jointNames.length, j = asset.info.jointNames.indexOf(an.hip);
  const P = asset.modelPositions(0);
  return { first: an.firstFrame, at: (f) => [0, 1, 2].map((a) => P[(f * J + j) * 3 + a]) };
}
const headingOf = (s, e) => (Math.atan2(e[0] - s[0], e[2] - s[2]) * 180) / Math.PI;
const angleDiff = (a, b) => Math.abs(((a - b + 540) % 360) - 180);

describe('rigless adapt --agents', () => {
  let core, run, outDir, inputs;
  beforeAll(async () => {
    core = await loadCore();
    outDir = join(tmp, 'out');
    run = rigless('adapt', '--agents', writeAgents('agents.json', agents), '--terrain', 'bumps:amplitude=0.04,spacing=0.1,extent=10',
      '--out', outDir, '--workers', '2');
    inputs = {};
    for (const a of agents) {
      const r = a.clip.startsWith('sample:') ? core.sample(a.clip.slice(7)) : core.loadAsset(new Uint8Array(readFileSync(a.clip)), a.clip);
      inputs[a.clip] ??= r.asset;
    }
  });

  it('adapts every agent on 2 workers and reports each one', () => {
    expect(run.stderr).toBe('');
    expect(run.status).toBe(0);
    const report = JSON.parse(readFileSync(join(outDir, 'crowd-report.json'), 'utf8'));
    expect(report.workers).toBe(2);
    expect(report.failed).toBe(0);
    expect(report.agents).toHaveLength(agents.length);
    for (const a of report.agents) {
      expect(a.ok).toBe(true);
      expect(a.metrics.maxSink).toBeLessThan(0.02);
      expect(Number.isFinite(a.metrics.maxDrift)).toBe(true);
    }
    expect(report.agentFrames).toBe(report.agents.reduce((n, a) => n + a.frames, 0));
    expect(report.inputs[0]).toMatchObject({ path: join(tmp, 'agents.json'), sha256: expect.stringMatching(/^[0-9a-f]{64}$/) });
  });

  it('writes GLBs with the input joints and frames, placed at position along heading, that validate', async () => {
    for (const [i, a] of agents.entries()) {
      const path = join(outDir, `agent-000${i}.glb`);
      expect(existsSync(path)).toBe(true);
      const bytes = new Uint8Array(readFileSync(path));
      expect((await validateBytes(bytes)).issues.numErrors).toBe(0);
      const out = core.loadAsset(bytes, path, { unitScale: 1 }).asset;
      const input = inputs[a.clip];
      expect(out.info.jointNames).toEqual(input.info.jointNames);
      const frames = a.frames ?? input.info.clips[0].frames + (a.offset ?? 0);
      expect(out.info.clips[0].frames).toBe(frames);
      expect(out.info.clips[0].fps).toBeCloseTo(input.info.clips[0].fps, 3);
      const hip = hipTrack(core, out);
      const start = hip.at(hip.first);
      // The placement is exact (below); the adaptation then moves the hip by its reach and balance
      // corrections, a centimetre or two, against metres if x and z or the sign were wrong.
      expect(Math.hypot(start[0] - a.position[0], start[2] - a.position[1])).toBeLessThan(0.02);
      if (a.frames === undefined) expect(angleDiff(headingOf(start, hip.at(frames - 1)), a.heading)).toBeLessThan(1);
      out.dispose();
    }
  });

  it('starts the motion exactly offset frames late, holding the first pose meanwhile', () => {
    const load = (i) => core.loadAsset(new Uint8Array(readFileSync(join(outDir, `agent-000${i}.glb`))), 'a.glb', { unitScale: 1 }).asset;
    const late = load(1), now = load(2);
    const a = hipTrack(core, late), b = hipTrack(core, now);
    const n = now.info.clips[0].frames;
    let worst = 0;
    for (let f = 0; f < n; f++) worst = Math.max(worst, Math.hypot(...a.at(f + 12).map((v, k) => v - b.at(f)[k])));
    expect(worst).toBeLessThan(0.005); // after adaptation over the same ground; one frame off is ~4.7 cm
    let held = 0; // the hold is exact in the placement (below); the hip smoothing may move it by mm
    for (let f = 0; f <= 12; f++) held = Math.max(held, Math.hypot(...a.at(f).map((v, k) => v - a.at(0)[k])));
    expect(held).toBeLessThan(0.005);
    late.dispose();
    now.dispose();
  });

  it('placement alone is exact: frame f + offset is input frame f, rotated and moved', () => {
    const input = inputs['sample:walk'];
    const p0 = placeClip(core, input, { x: 0, z: 0, heading: 0 });
    const p = placeClip(core, input, { x: 2, z: -1, heading: 90, offset: 5 });
    expect(p.ok).toBe(true);
    const a = hipTrack(core, p0.asset), b = hipTrack(core, p.asset);
    const n = input.info.clips[0].frames;
    const turn = (q) => [q[2] + 2, q[1], -q[0] - 1]; // +90 degrees about +Y, then to (2, -1)
    let worst = 0;
    for (let f = 0; f < n; f++) worst = Math.max(worst, Math.hypot(...turn(a.at(f)).map((v, k) => v - b.at(f + 5)[k])));
    expect(worst).toBeLessThan(1e-4);
    let held = 0;
    for (let f = 0; f <= 5; f++) held = Math.max(held, Math.hypot(...b.at(f).map((v, k) => v - b.at(0)[k])));
    expect(held).toBe(0);
    expect(p.asset.info.clips[0].frames).toBe(n + 5);
    p0.asset.dispose();
    p.asset.dispose();
  });

  it('a failing agent fails alone: the others are written, it is named, exit 1', () => {
    writeFileSync(join(tmp, 'blob.bvh'), blob);
    const dir = join(tmp, 'partial');
    const r = rigless('adapt', '--agents', writeAgents('partial.json', [agents[0], { clip: 'blob.bvh', position: [0, 0], heading: 0 }]),
      '--terrain', 'flat', '--out', dir, '--workers', '2');
    expect(r.status).toBe(1);
    const lines = r.stderr.trim().split('\n');
    expect(lines[0]).toMatch(/^rigless: agent 1 \(blob\.bvh\): .*found 0 foot/);
    expect(lines[1]).toBe(`rigless: error: 1 of 2 agents failed (see ${join(dir, 'crowd-report.json')})`);
    expect(existsSync(join(dir, 'agent-0000.glb'))).toBe(true);
    expect(existsSync(join(dir, 'agent-0001.glb'))).toBe(false);
    const report = JSON.parse(readFileSync(join(dir, 'crowd-report.json'), 'utf8'));
    expect(report.agents[1]).toMatchObject({ index: 1, ok: false });
    expect(report.agents[1].error).toMatch(/found 0 foot/);
  });

  const walkAgent = { clip: 'sample:walk', position: [0, 0], heading: 0 };
  it.each([
    ['not a list', '{"clip": "sample:walk"}', 'A.json: expected a list of agents [{ "clip", "position": [x, z], "heading", "offset" }]'],
    ['not JSON', '[{', /^A\.json: not JSON \(/],
    ['an empty list', '[]', 'A.json: the list of agents is empty'],
    ['a missing clip', [walkAgent, { position: [0, 0], heading: 0 }], 'A.json: agent 1: "clip" must be a BVH/GLB/glTF path or sample:NAME, got nothing'],
    ['a bad position', [{ ...walkAgent, position: [1] }], 'A.json: agent 0: "position" must be [x, z] in metres, got [1]'],
    ['a position that is not a number', [{ ...walkAgent, position: [0, '2'] }], 'A.json: agent 0: "position" must be [x, z] in metres, got [0,"2"]'],
    ['a heading that is not a number', [walkAgent, walkAgent, { ...walkAgent, heading: 'north' }], 'A.json: agent 2: "heading" must be a number of degrees, got "north"'],
    ['a negative offset', [{ ...walkAgent, offset: -3 }], 'A.json: agent 0: "offset" must be a whole number of frames >= 0, got -3'],
    ['a fractional offset', [{ ...walkAgent, offset: 1.5 }], 'A.json: agent 0: "offset" must be a whole number of frames >= 0, got 1.5'],
    ['too few frames', [{ ...walkAgent, frames: 2 }], 'A.json: agent 0: "frames" must be a whole number >= 3, got 2'],
    ['an unknown field', [{ ...walkAgent, speed: 2 }], 'A.json: agent 0: unknown field "speed" (known: clip, position, heading, offset, frames)'],
    ['an entry that is not an object', [walkAgent, 7], 'A.json: agent 1: expected an object { clip, position, heading, offset }, got 7'],
  ])('AGENTS.json with %s is refused naming the agent', (what, list, message) => {
    const r = parseAgents(typeof list === 'string' ? list : JSON.stringify(list), 'A.json');
    expect(r.ok).toBe(false);
    if (typeof message === 'string') expect(r.error).toBe(message);
    else expect(r.error).toMatch(message);
  });

  it('relative clip paths are relative to AGENTS.json, offset and frames default', () => {
    const r = parseAgents(JSON.stringify([{ clip: 'walks/a.bvh', position: [1, 2], heading: 3 }, walkAgent]), '/crowd/A.json');
    expect(r.agents).toEqual([
      { index: 0, clip: 'walks/a.bvh', path: '/crowd/walks/a.bvh', x: 1, z: 2, heading: 3, offset: 0, frames: -1 },
      { index: 1, clip: 'sample:walk', path: 'sample:walk', x: 0, z: 0, heading: 0, offset: 0, frames: -1 },
    ]);
  });

  it.each([
    ['not a list', '{}', (p) => `${p}: expected a list of agents [{ "clip", "position": [x, z], "heading", "offset" }]`],
    ['an unreadable clip', [walkAgent, { ...walkAgent, clip: 'none.bvh' }], (p) => `${p}: agent 1: clip none.bvh: ${join(tmp, 'none.bvh')}: no such file`],
    ['a clip that does not parse', [{ ...walkAgent, clip: 'bad.bvh' }], (p) => expect.stringMatching(new RegExp(`^${p}: agent 0: clip bad\\.bvh: .*bad\\.bvh`))],
  ])('the CLI refuses %s before any work with one line, exit 2', (what, list, message) => {
    writeFileSync(join(tmp, 'bad.bvh'), 'HIERARCHY\nROOT\n');
    const path = writeAgents('bad-agents.json', list);
    const dir = join(tmp, 'refused');
    const r = rigless('adapt', '--agents', path, '--terrain', 'flat', '--out', dir);
    expect(r.status).toBe(2);
    const lines = r.stderr.trim().split('\n');
    expect(lines).toHaveLength(1);
    expect(lines[0].replace(/^rigless: error: /, '')).toEqual(message(path));
    expect(existsSync(dir)).toBe(false);
  });

  it('refuses flags that do not apply to a crowd', () => {
    const path = writeAgents('one.json', [walkAgent]);
    const r = rigless('adapt', '--agents', path, '--terrain', 'flat', '--out', join(tmp, 'x'), '--workers', '0');
    expect(r.stderr.trim()).toBe("rigless: error: --workers must be a whole number in 1..256, got '0'");
    const c = rigless('adapt', 'sample:walk', '--agents', path, '--terrain', 'flat', '--out', join(tmp, 'x'));
    expect(c.stderr.trim()).toBe(`rigless: error: adapt --agents takes no CLIP (got 'sample:walk'): the clips are in ${path}`);
    const g = rigless('adapt', '--agents', path, '--terrain', 'bumps:spacing=0.001', '--out', join(tmp, 'x'));
    expect(g.stderr.trim()).toBe(
      'rigless: error: --terrain bumps:spacing=0.001: ground preset bumps: need a positive wavelength, a finite amplitude and spacing >= 0.01 m');
    expect([r.status, c.status, g.status]).toEqual([2, 2, 2]);
    expect(existsSync(join(tmp, 'x'))).toBe(false);
  });
});
