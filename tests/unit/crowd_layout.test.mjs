// The page's crowd layout (web/views/crowd): a seeded grid of agents behind the clip's start, the
// crowd state of the share link, and the agents' frames. The last test checks the layout's
// placement against the core's (placeClip, which the page's workers use).
import { describe, expect, it } from 'vitest';
import { loadCore } from '../../wasm/js/core.mjs';
import { placeClip } from '../../wasm/js/crowd/place.mjs';
import { placePreset } from '../../wasm/js/terrain.mjs';
import { crowdGround, crowdPreset } from '../../web/views/crowd/ground.mjs';
import { defaultTerrain, presetOf } from '../../web/views/walk/terrain-state.mjs';
import { MAX_AGENTS, defaultCrowd, validateCrowd } from '../../web/views/crowd/crowd-state.mjs';
import { agentFrame, agentPoint, boundsOf, crowdBounds, layoutCrowd, unitRandom } from '../../web/views/crowd/layout.mjs';

const walk = { start: [0.5, -1], heading: 30 };
const crowd = (patch = {}) => ({ ...defaultCrowd(), ...patch });
const forward = (h) => [Math.sin((h * Math.PI) / 180), Math.cos((h * Math.PI) / 180)];
const dot = (a, b) => a[0] * b[0] + a[1] * b[1];
const sub = (a, b) => [a[0] - b[0], a[1] - b[1]];

describe('crowd layout', () => {
  it('is a function of the seed: the same inputs give the same agents, another seed others', () => {
    const a = layoutCrowd(crowd({ count: 200, seed: 7 }), walk);
    expect(layoutCrowd(crowd({ count: 200, seed: 7 }), walk)).toEqual(a);
    const b = layoutCrowd(crowd({ count: 200, seed: 8 }), walk);
    const moved = a.filter((x, i) => Math.hypot(...sub(x.position, b[i].position)) > 1e-6).length;
    expect(moved).toBeGreaterThan(190);
    expect(a.map((x) => x.offset)).not.toEqual(b.map((x) => x.offset));
  });

  it('draws uniform numbers: mean 1/2, each tenth about a tenth', () => {
    const n = 20000, bins = new Array(10).fill(0);
    let sum = 0;
    for (let i = 0; i < n; ++i) {
      const u = unitRandom(3, i, 2);
      expect(u).toBeGreaterThanOrEqual(0);
      expect(u).toBeLessThan(1);
      sum += u;
      bins[Math.floor(u * 10)]++;
    }
    expect(Math.abs(sum / n - 0.5)).toBeLessThan(0.01);
    for (const c of bins) expect(Math.abs(c - n / 10)).toBeLessThan(n / 10 * 0.08);
  });

  it('without jitter is a grid across the walk, its front row centred on the start, the rest behind', () => {
    const spacing = 1.5, count = 30;
    const agents = layoutCrowd(crowd({ count, spacing, jitter: 0, headingJitter: 0, offsetMax: 0 }), walk);
    expect(agents).toHaveLength(count);
    const f = forward(walk.heading), across = [-f[1], f[0]];
    const cols = Math.ceil(Math.sqrt(count));
    for (const [i, a] of agents.entries()) {
      expect(a.heading).toBe(walk.heading);
      expect(a.offset).toBe(0);
      const d = sub(a.position, walk.start);
      expect(dot(d, f)).toBeCloseTo(-Math.floor(i / cols) * spacing, 9); // rows behind the start
      expect(dot(d, across)).toBeCloseTo(((i % cols) - (cols - 1) / 2) * spacing, 9);
    }
    // Nearest neighbours are `spacing` apart.
    for (const a of agents) {
      const nearest = Math.min(...agents.filter((b) => b !== a).map((b) => Math.hypot(...sub(a.position, b.position))));
      expect(nearest).toBeCloseTo(spacing, 9);
    }
  });

  it('keeps jitter, headings and offsets within their bounds, and each agent\'s draws whatever the count', () => {
    const c = crowd({ count: 400, spacing: 2, jitter: 0.25, headingJitter: 20, offsetMax: 12, seed: 99 });
    const agents = layoutCrowd(c, walk);
    const grid = layoutCrowd({ ...c, jitter: 0 }, walk);
    const offsets = new Set();
    for (const [i, a] of agents.entries()) {
      const d = sub(a.position, grid[i].position);
      const f = forward(walk.heading);
      expect(dot(d, f)).toBeLessThanOrEqual(0); // never ahead of its row: no agent starts past the start
      expect(dot(d, f)).toBeGreaterThanOrEqual(-0.25 * 2 - 1e-9);
      expect(Math.abs(dot(d, [-f[1], f[0]]))).toBeLessThanOrEqual(0.25 * 2 + 1e-9);
      expect(Math.abs(a.heading - walk.heading)).toBeLessThanOrEqual(20);
      expect(Number.isInteger(a.offset) && a.offset >= 0 && a.offset <= 12).toBe(true);
      offsets.add(a.offset);
    }
    expect(offsets.size).toBe(13); // every offset 0 … 12 occurs among 400 agents
    const few = layoutCrowd({ ...c, count: 10 }, walk);
    for (const [i, a] of few.entries()) {
      expect(a.heading).toBe(agents[i].heading);
      expect(a.offset).toBe(agents[i].offset);
    }
  });

  it('agentPoint is the rigid motion of the agent: the start goes to its position, the walk turns with it', () => {
    const agent = { position: [4, 2], heading: walk.heading + 90, offset: 0 };
    expect(agentPoint(agent, walk, ...walk.start)).toEqual(agent.position);
    const ahead = agentPoint(agent, walk, walk.start[0] + forward(walk.heading)[0], walk.start[1] + forward(walk.heading)[1]);
    const f = forward(agent.heading);
    expect(ahead[0] - 4).toBeCloseTo(f[0], 12);
    expect(ahead[1] - 2).toBeCloseTo(f[1], 12);
    const p = agentPoint(agent, walk, 3, 7), q = agentPoint(agent, walk, -2, 1);
    expect(Math.hypot(...sub(p, q))).toBeCloseTo(Math.hypot(5, 6), 12);
  });

  it('crowdBounds holds every agent\'s walk', () => {
    const agents = layoutCrowd(crowd({ count: 50 }), walk);
    const walkBounds = { x0: -0.5, x1: 1.5, z0: -2, z1: 5 };
    const b = crowdBounds(agents, walk, walkBounds);
    for (const a of agents)
      for (const [x, z] of [[0, 0], [1.5, 5], [-0.5, -2], [0.5, 1]]) {
        const [u, v] = agentPoint(a, walk, x, z);
        expect(u >= b.x0 && u <= b.x1 && v >= b.z0 && v <= b.z1).toBe(true);
      }
    expect(boundsOf([[1, 2], [-3, 5]], 1)).toEqual({ x0: -4, x1: 2, z0: 1, z1: 6 });
  });

  it('agentFrame holds the first frame for the offset, then plays, wrapping only with loop', () => {
    expect(agentFrame(3, 5, 121, true)).toBe(0);
    expect(agentFrame(5.5, 5, 121, true)).toBe(0.5);
    expect(agentFrame(130, 5, 121, false)).toBe(120);
    expect(agentFrame(130, 5, 121, true)).toBeCloseTo(5, 12);
    expect(agentFrame(50, 0, 1, true)).toBe(0);
  });
});

describe('crowd state in the link', () => {
  it('takes valid values and keeps the defaults for missing ones', () => {
    expect(validateCrowd(undefined)).toEqual({ crowd: defaultCrowd(), problems: [] });
    const c = { count: 1000, spacing: 0.8, jitter: 0, headingJitter: 180, offsetMax: 0, seed: 2 ** 31 - 1 };
    expect(validateCrowd(c)).toEqual({ crowd: c, problems: [] });
    expect(validateCrowd({ seed: 5 }).crowd).toEqual({ ...defaultCrowd(), seed: 5 });
  });

  it('clamps too many agents and absurd spacings, naming the field, the value and what is used', () => {
    const r = validateCrowd({ count: 5000, spacing: 0, jitter: -1 });
    expect(r.crowd).toMatchObject({ count: MAX_AGENTS, spacing: 0.4, jitter: 0 });
    expect(r.problems).toHaveLength(3);
    expect(r.problems[0]).toMatch(/crowd\.count: 5000 is outside \[1, 1000\], using 1000/);
    expect(r.problems[1]).toMatch(/crowd\.spacing: 0 .*using 0\.4/);
    expect(validateCrowd({ spacing: 1e9 }).crowd.spacing).toBe(4);
  });

  it('falls back to the default for a value of the wrong type and names unknown fields', () => {
    const r = validateCrowd({ count: 2.5, spacing: 'wide', seed: NaN, colour: 'red' });
    expect(r.crowd).toEqual(defaultCrowd());
    expect(r.problems.join('\n')).toMatch(/crowd\.count: expected an integer/);
    expect(r.problems.join('\n')).toMatch(/crowd\.spacing: expected a number/);
    expect(r.problems.join('\n')).toMatch(/unknown field 'colour'/);
    expect(validateCrowd([1, 2]).problems).toEqual(['crowd: expected an object']);
  });
});

describe('layout and the core agree on placement', () => {
  it("an agent's clip placed by the core is the layout's rigid motion of the input", async () => {
    const core = await loadCore();
    const input = core.sample('walk').asset;
    const at = placeClip(core, input, { clip: 0 });
    expect(at.ok).toBe(true);
    at.asset.dispose();
    const w = { start: [at.report.startInput[0], at.report.startInput[2]], heading: at.report.headingInput };
    const agent = layoutCrowd(crowd({ count: 9, headingJitter: 40, seed: 3 }), w)[7];
    expect(Math.abs(agent.heading - w.heading)).toBeGreaterThan(1); // a turned agent
    const placed = placeClip(core, input, { clip: 0, x: agent.position[0], z: agent.position[1], heading: agent.heading });
    const J = input.info.parents.length, frames = input.info.clips[0].frames;
    const a = input.modelPositions(0), b = placed.asset.modelPositions(0);
    let worst = 0;
    for (let i = 0; i < frames * J; ++i) {
      const [x, z] = agentPoint(agent, w, a[i * 3], a[i * 3 + 2]);
      worst = Math.max(worst, Math.hypot(x - b[i * 3], z - b[i * 3 + 2]), Math.abs(a[i * 3 + 1] - b[i * 3 + 1]));
    }
    expect(worst).toBeLessThan(1e-4);
    placed.asset.dispose();
    input.dispose();
  });
});

describe("the crowd's ground", () => {
  it('is the walk view preset over the whole crowd, plus the brush strokes where they were painted', async () => {
    const core = await loadCore();
    const input = core.sample('walk').asset;
    const terrain = { ...defaultTerrain(), kind: 'stairsUp' };
    const placed = placePreset(core, input, presetOf(terrain), { clip: 0, ahead: terrain.ahead }).preset;
    const b = { x0: -20, x1: 15, z0: -30, z1: 8 };
    const preset = crowdPreset(placed, b, 600);
    for (const [x, z] of [[b.x0, b.z0], [b.x1, b.z1], [b.x0, b.z1]]) expect(Math.hypot(x - placed.origin[0], z - placed.origin[2])).toBeLessThan(preset.extent);
    const probe = (g, points) => g.project(new Float32Array(points.flatMap(([x, z]) => [x, 0, z])), { above: 50, below: 50 });
    const stairs = crowdGround(core, terrain, placed, b, null, 600);
    expect(stairs.ok).toBe(true);
    // Far corners of the crowd have ground: the flat before the stairs, and the top of the stairs.
    const top = 8 * terrain.riser;
    const far = probe(stairs.ground, [[-19, -29], [14, 7.5]]);
    expect(Array.from(far.hit)).toEqual([1, 1]);
    expect(far.points[1]).toBeCloseTo(0, 3);
    expect(far.points[4]).toBeCloseTo(top, 3);
    // A stroke 3 m behind the start raises the ground by its strength at its centre, nothing 2 m away.
    const stroke = { x: 0, z: -3, radius: 1, strength: 0.25 };
    const painted = crowdGround(core, { ...terrain, strokes: [stroke] }, placed, b, null, 600);
    const h = probe(painted.ground, [[0, -3], [2, -3], [14, 7.5]]);
    expect(h.points[1]).toBeCloseTo(0.25, 2);
    expect(h.points[4]).toBeCloseTo(0, 3);
    expect(h.points[7]).toBeCloseTo(top, 1); // resampled: a cell from the riser at most
    // Wide bumps get coarser, never more than the samples asked for.
    const bumps = crowdPreset({ ...placed, kind: 'bumps', spacing: 0.1 }, { x0: -60, x1: 60, z0: -60, z1: 60 }, 600);
    expect((2 * bumps.extent) / bumps.spacing).toBeLessThanOrEqual(600);
    for (const g of [stairs, painted]) g.ground.dispose();
    input.dispose();
  });
});
