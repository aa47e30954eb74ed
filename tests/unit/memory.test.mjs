// Memory (issue 7): 1,000 `rigless adapt` and 1,000 `rigless preroll` runs (the commands
// themselves: read, import, solve, export, report) in ONE WASM instance leave the heap within 10%
// of the first run's peak. Heap = bytes in live malloc blocks (dlmalloc's mallinfo), the bytes
// malloc took from sbrk, and the whole linear memory; the in-use figure is sampled at every
// output write (all of a run's objects are alive then) and after every run (all disposed).
import { mkdtempSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { describe, expect, it } from 'vitest';
import { loadCore } from '../../wasm/js/core.mjs';
import * as adaptCommand from '../../wasm/js/commands/adapt.mjs';
import * as prerollCommand from '../../wasm/js/commands/preroll.mjs';
import { quietContext, shortWalkBvh, writeTubeObjs } from './run_fixtures.mjs';

const core = await loadCore();
const dir = mkdtempSync(join(tmpdir(), 'rigless-memory-'));
const runs = 1000;

// Runs `command` `runs` times on `argv`, outputs kept in memory → per-run heap figures and outputs.
async function repeat(command, argv) {
  const ctx = quietContext(core);
  let run = null;
  ctx.writeOutput = (path, bytes) => {
    run.outputs.push(bytes);
    run.peak = Math.max(run.peak, core.heap().allocated);
  };
  const history = [];
  for (let i = 0; i < runs; i++) {
    run = { outputs: [], peak: 0 };
    expect(await command.run(argv, ctx)).toBe(0);
    history.push({ ...run, after: core.heap() });
  }
  return history;
}

function expectSteadyHeap(history) {
  const [first] = history;
  const last = history.at(-1);
  const worstPeak = Math.max(...history.map((h) => h.peak));
  const worstFootprint = Math.max(...history.map((h) => h.after.footprint));
  console.log(
    `heap over ${runs} runs: in use at output ${first.peak} B (first) / ${worstPeak} B (worst), after a run ` +
      `${first.after.allocated} B (first) / ${last.after.allocated} B (last); malloc footprint ${first.after.footprint} / ` +
      `${worstFootprint} B; linear memory ${first.after.memoryBytes} / ${last.after.memoryBytes} B`,
  );
  expect(first.peak).toBeGreaterThan(first.after.allocated); // the sample saw the run's objects alive
  expect(worstPeak).toBeLessThanOrEqual(1.1 * first.peak);
  expect(last.after.allocated - first.after.allocated).toBeLessThanOrEqual(0.1 * first.peak);
  expect(worstFootprint).toBeLessThanOrEqual(1.1 * first.after.footprint);
  expect(last.after.memoryBytes).toBeLessThanOrEqual(1.1 * first.after.memoryBytes);
  // The same input in the same (long-lived) instance gives the same GLB bytes every time.
  const glb = Buffer.from(first.outputs[0]);
  expect(history.filter((h) => Buffer.compare(Buffer.from(h.outputs[0]), glb) !== 0)).toHaveLength(0);
}

describe('WASM heap over repeated runs in one instance', () => {
  it(`stays within 10% of the first run's peak over ${runs} adapt runs (8-frame walk over stairs)`, async () => {
    const clip = join(dir, 'walk8.bvh');
    writeFileSync(clip, shortWalkBvh(core, 8));
    const history = await repeat(adaptCommand, [clip, '--terrain', 'stairs:count=3,ahead=0.2', '--out', join(dir, 'a.glb'),
      '--bvh', join(dir, 'a.bvh'), '--report', join(dir, 'a.json'), '--set', 'blendIn=2']);
    expect(history[0].outputs).toHaveLength(3); // GLB, BVH, report
    expectSteadyHeap(history);
  }, 120_000);

  it(`stays within 10% of the first run's peak over ${runs} pre-roll runs (192-triangle tube, 4 frames)`, async () => {
    const tube = writeTubeObjs(core, dir);
    const history = await repeat(prerollCommand, ['--from', tube.neutral, '--to', tube.target, '--frames', '4', '--ease', 'smooth',
      '--out', join(dir, 'p.glb'), '--report', join(dir, 'p.json')]);
    expect(history[0].outputs).toHaveLength(2); // GLB, report
    expectSteadyHeap(history);
  }, 120_000);
});
