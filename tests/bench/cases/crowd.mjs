// Crowd throughput (issue 7): 1,000 agents x 240 frames of a CMU walk over one bumpy ground,
// on a 40 x 25 grid with mixed headings and offsets, placed, adapted and exported as GLB (not
// written) on the worker pool of `rigless adapt --agents` (one WASM core per worker, one worker
// per core), against the native build of the same sources on as many threads. ops/s = agent-
// frames per second per core over the wall time, which counts starting the workers, parsing the
// clip and building the ground; error = the worst foot drift over a contact (m). Target: <= 6 s
// on 2 workers (issue 16).
// The machine is shared: each row also keeps the CPU seconds of all threads (cpu_s) and the console
// line the load average at the start, so a slow wall time under load can be told apart.
import { mkdtempSync, rmSync, writeFileSync } from 'node:fs';
import { loadavg, tmpdir } from 'node:os';
import { join } from 'node:path';
import { defaultWorkers, runCrowd } from '../../../wasm/js/crowd/pool.mjs';

const file = 'mocap/cmu_02_01_walk.bvh';
const frames = 240;
const ground = { kind: 'bumps', origin: [0, 0, 0], heading: 0, extent: 28, amplitude: 0.05, wavelength: 1, spacing: 0.1 };

/** 1,000 agents on a grid over the bumps (z > 0), headings and offsets spread deterministically. */
function crowdAgents(path) {
  const agents = [];
  for (let j = 0; j < 25; j++)
    for (let i = 0; i < 40; i++)
      agents.push({ index: agents.length, clip: path, path, x: -22 + 1.1 * i, z: 3 + 0.9 * j, heading: (i * 37 + j * 101) % 360, offset: (i * 7 + j * 13) % 24, frames });
  return agents;
}

export async function run({ hasData, dataPath, runNative }) {
  if (!hasData) {
    console.warn('crowd: the CMU walk in ../shared/data is absent: case skipped');
    return [];
  }
  const agents = crowdAgents(dataPath(file));
  const workers = defaultWorkers();
  const load = loadavg()[0];
  const cpu0 = process.cpuUsage();
  const crowd = await runCrowd({ agents, ground: { preset: ground }, write: false, workers });
  const failed = crowd.results.filter((r) => !r.ok);
  if (failed.length) throw new Error(`crowd: ${failed.length} agents failed, first: ${failed[0].error}`);
  const { user, system } = process.cpuUsage(cpu0); // every thread of this process: main and workers
  const agentFrames = crowd.results.reduce((n, r) => n + r.frames, 0);
  const drifts = crowd.results.map((r) => r.metrics.maxDrift);
  const wasm = { wall_s: crowd.wallMs / 1000, perCore: agentFrames / (crowd.wallMs / 1000) / workers, drift: Math.max(...drifts), driftAgent: drifts.indexOf(Math.max(...drifts)), cpu_s: (user + system) / 1e6 };

  const tmp = mkdtempSync(join(tmpdir(), 'rigless-crowd-bench-'));
  const list = join(tmp, 'agents.txt');
  writeFileSync(list, agents.map((a) => `${a.x} ${a.z} ${a.heading} ${a.offset} ${a.frames}`).join('\n') + '\n');
  const native = runNative('crowd_bench', [dataPath(file), list, String(workers), ...[ground.extent, ground.amplitude, ground.wavelength, ground.spacing].map(String)]);
  rmSync(tmp, { recursive: true });
  if (native.failed) throw new Error(`crowd: ${native.failed} agents failed natively`);

  const name = `crowd ${agents.length} agents x ${frames} frames, ${file.split('/').pop()} over bumps (${crowd.triangles} triangles), agent-frames/s per core, ${workers} cores`;
  console.log(`${name}: wall ${wasm.wall_s.toFixed(2)} s WASM (target <= 6 s; CPU ${wasm.cpu_s.toFixed(1)} s), ${native.wall_s.toFixed(2)} s native (CPU ${native.cpu_s.toFixed(1)} s); load average at start ${load.toFixed(2)}; worst drift ${(1000 * wasm.drift).toFixed(1)} mm (agent ${wasm.driftAgent}) WASM, ${(1000 * native.max_drift).toFixed(1)} mm (agent ${native.max_drift_agent}) native`);
  return [
    { case: name, impl: 'rigless-wasm', ops_per_s: wasm.perCore, error: wasm.drift, wall_s: wasm.wall_s, cpu_s: wasm.cpu_s, agent_frames: agentFrames },
    { case: name, impl: 'rigless-native', ops_per_s: native.agent_frames_per_s_per_core, error: native.max_drift, wall_s: native.wall_s, cpu_s: native.cpu_s, agent_frames: native.agent_frames },
  ];
}
