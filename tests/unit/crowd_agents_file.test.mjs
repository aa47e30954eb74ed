// The page's "Download AGENTS.json" (web/views/crowd/agents-file.mjs): the shown crowd layout in the
// format `rigless adapt --agents` reads, read back by the CLI's own parser to the same numbers, and
// placed by the CLI's worker call as the page's workers place and delay it.
import { describe, expect, it } from 'vitest';
import { loadCore } from '../../wasm/js/core.mjs';
import { parseAgents } from '../../wasm/js/crowd/agents.mjs';
import { placeClip } from '../../wasm/js/crowd/place.mjs';
import { agentsJson, clipPathOf } from '../../web/views/crowd/agents-file.mjs';
import { defaultCrowd } from '../../web/views/crowd/crowd-state.mjs';
import { agentFrame, layoutCrowd } from '../../web/views/crowd/layout.mjs';

const core = await loadCore();
const walkAsset = core.sample('walk').asset;
// The clip's start and heading as the page's makePlan reads them (mode.mjs).
const at = placeClip(core, walkAsset, { clip: 0 });
const walk = { start: [at.report.startInput[0], at.report.startInput[2]], heading: at.report.headingInput };
at.asset.dispose();
const layout = layoutCrowd({ ...defaultCrowd(), count: 60, jitter: 0.4, headingJitter: 40, offsetMax: 25, seed: 11 }, walk);

describe('crowd layout → AGENTS.json', () => {
  it('names the clip as the CLI finds it: a sample by sample:NAME, a loaded file by its name', () => {
    expect(clipPathOf({ kind: 'sample', name: 'walk' })).toBe('sample:walk');
    expect(clipPathOf({ kind: 'local', name: 'cmu_02_01.bvh' })).toBe('cmu_02_01.bvh');
    expect(clipPathOf({ kind: 'url', url: 'https://example.org/mocap/cmu%2002.bvh?raw=1#x' })).toBe('cmu 02.bvh');
  });

  it("is read by the CLI's parser to exactly the layout's positions, headings and offsets", () => {
    for (const clip of ['sample:walk', 'walk.bvh']) {
      const text = agentsJson(layout, clip);
      expect(text.trim().split('\n')).toHaveLength(layout.length + 2); // one agent a line
      const parsed = parseAgents(text, '/crowds/AGENTS.json');
      expect(parsed.ok).toBe(true);
      expect(parsed.agents.map((a) => [a.x, a.z, a.heading, a.offset, a.frames])).toEqual(
        layout.map((a) => [a.position[0], a.position[1], a.heading, a.offset, -1]),
      );
      expect(new Set(parsed.agents.map((a) => a.path))).toEqual(new Set([clip === 'walk.bvh' ? '/crowds/walk.bvh' : clip]));
    }
    expect(new Set(layout.map((a) => a.offset)).size).toBeGreaterThan(10); // offsets and headings really vary
    expect(Math.max(...layout.map((a) => Math.abs(a.heading - walk.heading)))).toBeGreaterThan(20);
  });

  it("places each agent as the page does: the CLI's held start is the page's delayed drawing", () => {
    const [cliAgent] = parseAgents(agentsJson(layout, 'sample:walk'), 'AGENTS.json').agents.filter((a) => a.offset >= 5);
    const page = placeClip(core, walkAsset, { clip: 0, x: cliAgent.x, z: cliAgent.z, heading: cliAgent.heading }); // web/views/crowd/worker.mjs
    const cli = placeClip(core, walkAsset, { clip: 0, x: cliAgent.x, z: cliAgent.z, heading: cliAgent.heading, offset: cliAgent.offset, frames: cliAgent.frames }); // wasm/js/crowd/worker.mjs
    const frames = walkAsset.info.clips[0].frames, J = walkAsset.info.jointNames.length;
    expect(cli.asset.info.clips[0].frames).toBe(frames + cliAgent.offset);
    const P = page.asset.modelPositions(0), C = cli.asset.modelPositions(0);
    let worst = 0;
    for (let f = 0; f < frames + cliAgent.offset; ++f) {
      const g = agentFrame(f, cliAgent.offset, frames, false); // what the page draws at timeline frame f
      for (let k = 0; k < J * 3; ++k) worst = Math.max(worst, Math.abs(C[f * J * 3 + k] - P[g * J * 3 + k]));
    }
    expect(worst).toBeLessThan(1e-5);
    page.asset.dispose();
    cli.asset.dispose();
  });
});
