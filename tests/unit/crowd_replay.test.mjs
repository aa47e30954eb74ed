// `rigless adapt --replay DIR/crowd-report.json` (issue 7): a crowd's report holds every input's
// SHA-256 (AGENTS.json, each clip file, the ground mesh), every parameter and each agent GLB's
// SHA-256; the replay writes the same bytes, whatever the number of workers, and refuses a changed
// or missing input by name before any work.
import { createHash } from 'node:crypto';
import { existsSync, mkdtempSync, readFileSync, unlinkSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { beforeAll, describe, expect, it } from 'vitest';
import { loadCore } from '../../wasm/js/core.mjs';
import { CliError } from '../../wasm/js/cli-context.mjs';
import * as adaptCommand from '../../wasm/js/commands/adapt.mjs';
import { terrainDefaults } from '../../wasm/js/terrain.mjs';
import { quietContext, shortWalkBvh } from './run_fixtures.mjs';

const core = await loadCore();
const dir = mkdtempSync(join(tmpdir(), 'rigless-crowd-replay-'));
const hash = (path) => createHash('sha256').update(readFileSync(path)).digest('hex');
const readJson = (path) => JSON.parse(readFileSync(path, 'utf8'));
const files = ['agent-0000.glb', 'agent-0001.glb', 'agent-0002.glb'];
const bytesOf = (out) => files.map((f) => readFileSync(join(out, f)));
const identical = (a, b) => bytesOf(a).every((x, i) => Buffer.compare(x, bytesOf(b)[i]) === 0);

async function failure(argv) {
  const e = await adaptCommand.run(argv, quietContext(core)).then(() => null, (err) => err);
  expect(e).toBeInstanceOf(CliError);
  return e.message;
}

const agentsPath = join(dir, 'agents.json');
const clipPath = join(dir, 'walk.bvh');
const groundPath = join(dir, 'ground.obj');
const agents = [
  { clip: 'sample:walk', position: [0, 0], heading: 0 },
  { clip: 'walk.bvh', position: [2, 1], heading: 90, offset: 5 }, // relative to agents.json
  { clip: 'sample:walk', position: [-1, 2], heading: -30, offset: 3 },
];
const out1 = join(dir, 'one-worker');
const report = join(out1, 'crowd-report.json');

describe('rigless adapt --replay of a crowd report', () => {
  beforeAll(async () => {
    writeFileSync(agentsPath, JSON.stringify(agents));
    writeFileSync(clipPath, shortWalkBvh(core, 40));
    const rise = 20 * Math.tan((2 * Math.PI) / 180); // a 20 m square tilted 2 degrees along +Z
    writeFileSync(groundPath, `v -10 0 -10\nv 10 0 -10\nv 10 ${rise} 10\nv -10 ${rise} 10\nf 1 3 2\nf 1 4 3\n`);
    expect(await adaptCommand.run(['--agents', agentsPath, '--terrain', groundPath, '--out', out1, '--workers', '1', '--set', 'blendIn=6'],
      quietContext(core))).toBe(0);
  });

  it('records every input, every parameter and each GLB, and no worker count in the replay arguments', () => {
    const r = readJson(report);
    expect(r.command).toBe('adapt');
    expect(r.inputs).toEqual([
      { path: agentsPath, absolute: agentsPath, size: readFileSync(agentsPath).length, sha256: hash(agentsPath) },
      { path: 'sample:walk', builtin: true },
      { path: clipPath, absolute: clipPath, size: readFileSync(clipPath).length, sha256: hash(clipPath) },
      { path: groundPath, absolute: groundPath, size: readFileSync(groundPath).length, sha256: hash(groundPath) },
    ]);
    const defaults = terrainDefaults();
    expect(Object.keys(r.parameters.params).sort()).toEqual(Object.keys(defaults).map((k) => `terrain.${k}`).sort());
    expect(r.parameters.params['terrain.blendIn']).toBe(6);
    expect(r.parameters.params['terrain.speedThreshold']).toBe(defaults.speedThreshold);
    expect(r.parameters).toMatchObject({ agents: agentsPath, terrain: groundPath, ground: { path: groundPath }, clip: 0, unitScale: 0 });
    expect(r.outputs).toEqual(files.map((f) => {
      const path = join(out1, f);
      return { path, size: readFileSync(path).length, sha256: hash(path), replayed: true };
    }));
    expect(r.replay.out).toBe(out1);
    expect(r.replay.argv).not.toContain('--workers');
    expect(r.agents.map((a) => [a.position, a.heading, a.offset])).toEqual(agents.map((a) => [a.position, a.heading, a.offset ?? 0]));
  });

  it('writes the same bytes on 2 workers as on 1', async () => {
    const out2 = join(dir, 'two-workers');
    expect(await adaptCommand.run(['--agents', agentsPath, '--terrain', groundPath, '--out', out2, '--workers', '2', '--set', 'blendIn=6'],
      quietContext(core))).toBe(0);
    expect(readJson(join(out2, 'crowd-report.json')).workers).toBe(2);
    expect(identical(out1, out2)).toBe(true);
    // the agents differ from each other (the comparison is not trivially true)
    const [a, b] = bytesOf(out1);
    expect(Buffer.compare(a, b)).not.toBe(0);
  });

  it('replays from the report alone to identical GLBs, and its own report has the same inputs and GLB checksums', async () => {
    const again = join(dir, 'again');
    const ctx = quietContext(core);
    expect(await adaptCommand.run(['--replay', report, '--out', again], ctx)).toBe(0);
    expect(identical(out1, again)).toBe(true);
    expect(ctx.lines.at(-1)).toMatch(/3 file\(s\) identical to the report's, byte for byte/);
    const second = readJson(join(again, 'crowd-report.json'));
    expect(second.inputs).toEqual(readJson(report).inputs);
    expect(second.outputs.map((o) => o.sha256)).toEqual(readJson(report).outputs.map((o) => o.sha256));
  });

  it('refuses a changed clip, a changed AGENTS.json and a missing ground by name, before writing anything', async () => {
    const refused = join(dir, 'refused');
    const clipText = readFileSync(clipPath, 'utf8');
    writeFileSync(clipPath, clipText.replace(/\n([-\d.]+) /, (m, x) => `\n${Number(x) + 0.05} `)); // first frame's root 5 cm over
    expect(await failure(['--replay', report, '--out', refused])).toMatch(new RegExp(`input ${clipPath} changed since the report .*refusing to replay`));
    writeFileSync(clipPath, clipText);

    const agentsText = readFileSync(agentsPath, 'utf8');
    writeFileSync(agentsPath, JSON.stringify(agents.map((a, i) => (i === 2 ? { ...a, heading: -31 } : a))));
    expect(await failure(['--replay', report, '--out', refused])).toMatch(new RegExp(`input ${agentsPath} changed since the report`));
    expect(await failure(['--replay', report, '--force'])).toMatch(new RegExp(`--force needs --out, so that the recorded ${out1} is kept`));

    const groundText = readFileSync(groundPath, 'utf8');
    unlinkSync(groundPath);
    writeFileSync(agentsPath, agentsText);
    expect(await failure(['--replay', report, '--out', refused])).toMatch(new RegExp(`input ${groundPath} is missing`));
    writeFileSync(groundPath, groundText);
    expect(existsSync(refused)).toBe(false);
  });

  it('--force replays a changed AGENTS.json to a new --out and says which GLB differs', async () => {
    const agentsText = readFileSync(agentsPath, 'utf8');
    writeFileSync(agentsPath, JSON.stringify(agents.map((a, i) => (i === 2 ? { ...a, heading: -31 } : a))));
    const forced = join(dir, 'forced');
    const ctx = quietContext(core);
    expect(await adaptCommand.run(['--replay', report, '--out', forced, '--force'], ctx)).toBe(0);
    writeFileSync(agentsPath, agentsText);
    expect(ctx.lines[0]).toMatch(new RegExp(`^warning: input ${agentsPath} changed`));
    expect(ctx.lines.at(-1)).toMatch(/^warning: replay .*forced\/agent-0002\.glb differs from .*one-worker\/agent-0002\.glb/);
    const [a, b, c] = bytesOf(forced), [a1, b1, c1] = bytesOf(out1);
    expect([Buffer.compare(a, a1), Buffer.compare(b, b1)]).toEqual([0, 0]); // agents 0 and 1 as before
    expect(Buffer.compare(c, c1)).not.toBe(0);
  });
});
