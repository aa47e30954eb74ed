// Auto-rig on meshes of several shells (issue 6, item 4): the body is rigged, small shells (eyes,
// teeth) take the weights of the nearest body vertex and follow it; shells of similar size are
// refused by name.
import { beforeAll, describe, expect, it } from 'vitest';
import { loadCore } from '../../wasm/js/core.mjs';
import { AutoRig, riggableMesh } from '../../wasm/js/autorig.mjs';
import { makeTube } from '../../wasm/js/preroll.mjs';
import { hasData, readData } from './data.mjs';

let core;
beforeAll(async () => {
  core = await loadCore();
});

// Concatenates { positions, indices } meshes into one.
function concat(parts) {
  const nv = parts.reduce((s, m) => s + m.positions.length, 0);
  const ni = parts.reduce((s, m) => s + m.indices.length, 0);
  const positions = new Float32Array(nv);
  const indices = new Uint32Array(ni);
  let [v, f] = [0, 0];
  for (const m of parts) {
    positions.set(m.positions, v);
    for (let k = 0; k < m.indices.length; k++) indices[f + k] = m.indices[k] + v / 3;
    v += m.positions.length;
    f += m.indices.length;
  }
  return { positions, indices };
}

describe('several shells: the MakeHuman body with its eyes and teeth', () => {
  it.skipIf(!hasData)('rigs the body alone; the small shells take the nearest body weights and follow the head', () => {
    const r = core.loadAsset(readData('meshes/makehuman_base.obj'), 'makehuman_base.obj');
    expect(r.ok, r.error).toBe(true);
    const names = ['body', 'helper-l-eye', 'helper-r-eye', 'helper-upper-teeth', 'helper-lower-teeth'];
    const parts = names.map((n) => riggableMesh(r.asset, n));
    r.asset.dispose();
    for (const p of parts) expect(p.ok, p.error).toBe(true);
    const body = parts[0];
    const mesh = concat(parts);
    const nb = body.positions.length / 3;
    const nv = mesh.positions.length / 3;
    expect(nv - nb).toBeGreaterThan(100);

    const a = AutoRig.build(core, body);
    const b = AutoRig.build(core, mesh);
    expect(a.ok && b.ok, a.error ?? b.error).toBe(true);
    const [sa, sb] = [a.rig.skeleton, b.rig.skeleton];
    let worst = 0;
    for (let i = 0; i < sa.positions.length; i++) worst = Math.max(worst, Math.abs(sa.positions[i] - sb.positions[i]));
    expect(worst / sa.height).toBeLessThan(1e-5);
    expect(sb.notes.join('\n')).toMatch(/\d+ separate shells: rigged the largest \(\d+% of the surface\)/);

    const wa = a.rig.weights();
    const wb = b.rig.weights();
    // Body vertices: the same weights as the body rigged alone.
    let differ = 0;
    for (let i = 0; i < 4 * nb; i++) differ += Math.abs(wa.weights[i] - wb.weights[i]) > 1e-5;
    expect(differ).toBe(0);
    // Shell vertices: exactly the weights of the nearest body vertex; for the eyes that is the head.
    const head = sb.names.indexOf('head');
    const P = mesh.positions;
    let headEyes = 0;
    const eyes = parts[1].positions.length / 3 + parts[2].positions.length / 3;
    const nearestBody = new Uint32Array(nv);
    for (let v = nb; v < nv; v++) {
      let best = Infinity;
      for (let u = 0; u < nb; u++) {
        const d = (P[3 * u] - P[3 * v]) ** 2 + (P[3 * u + 1] - P[3 * v + 1]) ** 2 + (P[3 * u + 2] - P[3 * v + 2]) ** 2;
        if (d < best) [best, nearestBody[v]] = [d, u];
      }
      for (let k = 0; k < 4; k++) expect(wb.weights[4 * v + k]).toBeCloseTo(wb.weights[4 * nearestBody[v] + k], 6);
      if (v < nb + eyes && wb.joints[4 * v] === head) headEyes++;
    }
    expect(headEyes / eyes).toBeGreaterThan(0.9);

    // Turn the head 30° about up: the eyes go with it, keeping their place in the head.
    const pose = Float32Array.from(b.rig.restPose());
    const half = (30 * Math.PI) / 360;
    pose.set([0, Math.sin(half), 0, Math.cos(half)], head * 10 + 3);
    const d = b.rig.deform(pose, 'dq');
    expect(d.ok, d.error).toBe(true);
    const Q = d.positions;
    let moved = 0;
    let drift = 0;
    for (let v = nb; v < nb + eyes; v++) {
      const u = nearestBody[v];
      moved = Math.max(moved, Math.hypot(Q[3 * v] - P[3 * v], Q[3 * v + 1] - P[3 * v + 1], Q[3 * v + 2] - P[3 * v + 2]));
      const gap = (X, i, j) => Math.hypot(X[3 * i] - X[3 * j], X[3 * i + 1] - X[3 * j + 1], X[3 * i + 2] - X[3 * j + 2]);
      drift = Math.max(drift, Math.abs(gap(Q, v, u) - gap(P, v, u)));
    }
    expect(moved / sb.height).toBeGreaterThan(0.005);
    expect(drift / sb.height).toBeLessThan(1e-4);
    a.rig.dispose();
    b.rig.dispose();
  });

  it('shells of similar size are refused, naming the problem', () => {
    const t = makeTube(core, { segments: 16, rings: 12 });
    const shift = (dx) => ({ positions: t.positions.map((x, i) => (i % 3 === 0 ? x + dx : x)), indices: t.triangles });
    const r = AutoRig.build(core, concat([shift(0), shift(3), shift(6)]));
    expect(r.ok).toBe(false);
    expect(r.error).toMatch(/3 separate shells and the largest holds only 33% of the surface/);
  });
});
