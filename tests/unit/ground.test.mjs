// Stage 1: grounds and ray casts through the bounding-volume tree.
import { describe, expect, it } from 'vitest';
import { loadCore } from '../../wasm/js/core.mjs';
import { groundFromAsset, groundFromHeightField, groundFromPreset } from '../../wasm/js/terrain.mjs';

const enc = (s) => new TextEncoder().encode(s);

// Brute force: first hit of a downward ray from (x, top, z) over all triangles (two-sided).
function bruteDown(positions, indices, x, z) {
  let best = -Infinity;
  for (let t = 0; t < indices.length; t += 3) {
    const [a, b, c] = [indices[t], indices[t + 1], indices[t + 2]].map((i) => [positions[3 * i], positions[3 * i + 1], positions[3 * i + 2]]);
    const d = (b[0] - a[0]) * (c[2] - a[2]) - (c[0] - a[0]) * (b[2] - a[2]);
    if (Math.abs(d) < 1e-12) continue;
    const u = ((x - a[0]) * (c[2] - a[2]) - (c[0] - a[0]) * (z - a[2])) / d;
    const v = ((b[0] - a[0]) * (z - a[2]) - (x - a[0]) * (b[2] - a[2])) / d;
    if (u < -1e-6 || v < -1e-6 || u + v > 1 + 1e-6) continue;
    best = Math.max(best, a[1] + u * (b[1] - a[1]) + v * (c[1] - a[1]));
  }
  return best;
}

describe('ground: meshes, height fields and presets', () => {
  it('stairs: every tread at its step height, the riser where the step starts', async () => {
    const core = await loadCore();
    const r = groundFromPreset(core, { kind: 'stairs', origin: [0, 0, 1], riser: 0.17, tread: 0.3, count: 5 });
    expect(r.ok).toBe(true);
    const g = r.ground;
    const zs = [0.5, 1.1, 1.45, 1.75, 2.05, 2.35, 4];
    const pts = zs.flatMap((z) => [0.3, 1.5, z]);
    const hit = g.project(pts, { above: 0.5, below: 3 });
    const expected = [0, 0.17, 0.34, 0.51, 0.68, 0.85, 0.85];
    zs.forEach((z, i) => {
      expect(hit.hit[i]).toBe(1);
      expect(hit.points[3 * i + 1]).toBeCloseTo(expected[i], 5);
      expect(hit.normals[3 * i + 1]).toBeCloseTo(1, 5); // treads face up
    });
    // A horizontal ray along +Z from in front of the first riser hits it at z = 1.
    const side = g.project([0, 0.1, 0.5], { direction: [0, 0, 1], above: 0, below: 2 });
    expect(side.hit[0]).toBe(1);
    expect(side.points[2]).toBeCloseTo(1, 5);
    expect(side.normals[2]).toBeCloseTo(-1, 5);
    g.dispose();
  });

  it('slope: height = tan(angle) * distance, normal tilted by the angle', async () => {
    const core = await loadCore();
    const { ground } = groundFromPreset(core, { kind: 'slope', origin: [0, 0.2, 0], slopeDegrees: 12, slopeLength: 10 });
    const hit = ground.project([0, 2, 3], { above: 0.5, below: 5 });
    expect(hit.points[1]).toBeCloseTo(0.2 + 3 * Math.tan((12 * Math.PI) / 180), 4);
    expect(Math.acos(hit.normals[1]) * (180 / Math.PI)).toBeCloseTo(12, 3);
    ground.dispose();
  });

  it('multi-level: the first hit inside the window picks the path under a bridge and the bridge over it', async () => {
    const core = await loadCore();
    const obj = 'v -5 0 -5\nv 5 0 -5\nv 5 0 5\nv -5 0 5\nv -1 3 -5\nv 1 3 -5\nv 1 3 5\nv -1 3 5\nf 1 2 3 4\nf 5 6 7 8\n';
    const a = core.loadAsset(enc(obj), 'bridge.obj', { unitScale: 1 });
    expect(a.ok).toBe(true);
    const { ground } = groundFromAsset(core, a.asset, 'bridge.obj');
    a.asset.dispose();
    const hit = ground.project([0, 0.9, 0, 0, 3.1, 0, 3, 0.9, 0], { above: 0.5, below: 3 });
    expect(hit.points[1]).toBeCloseTo(0, 5); // under the bridge: the path
    expect(hit.points[4]).toBeCloseTo(3, 5); // on the bridge
    expect(hit.points[7]).toBeCloseTo(0, 5); // beside it
    const none = ground.project([8, 1, 0]);
    expect(none.hit[0]).toBe(0);
    ground.dispose();
  });

  it('the tree answers like a scan of all triangles and visits O(log #F) nodes', async () => {
    const core = await loadCore();
    const nx = 301, nz = 301;
    let seed = 7;
    const rand = () => ((seed = (seed * 1103515245 + 12345) % 2147483648) / 2147483648);
    const heights = Array.from({ length: nx * nz }, () => rand() * 0.3);
    const { ground } = groundFromHeightField(core, heights, nx, nz, -15, -15, 0.1, 0.1);
    expect(ground.triangleCount).toBe(2 * 300 * 300);
    const { positions, indices } = ground.mesh();
    const pts = [];
    for (let i = 0; i < 40; i++) pts.push(-14 + 28 * rand(), 1, -14 + 28 * rand());
    const hit = ground.project(pts, { above: 0.5, below: 3 });
    let visited = 0;
    for (let i = 0; i < 40; i++) {
      expect(hit.hit[i]).toBe(1);
      expect(hit.points[3 * i + 1]).toBeCloseTo(bruteDown(positions, indices, pts[3 * i], pts[3 * i + 2]), 4);
      visited += hit.nodesVisited[i];
    }
    const mean = visited / 40;
    // 180,000 triangles: a scan touches all of them; the tree's depth is ~log2(180000 / 4) ≈ 16.
    expect(mean).toBeLessThan(20 * Math.log2(ground.triangleCount));
    expect(mean).toBeLessThan(ground.nodeCount / 100);
    ground.dispose();
  });

  it('bad grounds are error values naming the problem', async () => {
    const core = await loadCore();
    expect(groundFromHeightField(core, [0], 1, 1, 0, 0, 1, 1).error).toMatch(/at least 2x2/);
    expect(groundFromPreset(core, { kind: 'volcano' }).error).toMatch(/unknown kind 'volcano'/);
    expect(groundFromPreset(core, { kind: 'stairs', tread: 0 }).error).toMatch(/tread > 0/);
    const bvh = 'HIERARCHY\nROOT Hips\n{\n OFFSET 0 0 0\n CHANNELS 3 Xposition Yposition Zposition\n End Site\n {\n  OFFSET 0 1 0\n }\n}\nMOTION\nFrames: 1\nFrame Time: 0.033333\n0 0 0\n';
    const a = core.loadAsset(enc(bvh), 'point.bvh', { unitScale: 1 });
    expect(a.ok).toBe(true);
    expect(groundFromAsset(core, a.asset, 'point.bvh').error).toMatch(/point.bvh: the ground has no triangles/);
    a.asset.dispose();
    expect(core.broken).toBe(false);
  });
});
