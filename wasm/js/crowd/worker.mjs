// One worker of the crowd pool (pool.mjs): its own WASM core, the one ground built once, and
// each clip file read and parsed once (kept for the agents after it that share it).
import { parentPort, workerData } from 'node:worker_threads';
import { join } from 'node:path';
import { makeContext } from '../cli-context.mjs';
import { loadCore } from '../core.mjs';
import { sha256 } from '../replay.mjs';
import { adapt, groundFromAsset, groundFromPreset } from '../terrain.mjs';
import { placeClip } from './place.mjs';

const MAX_CACHED_CLIPS = 32; // distinct clips kept per worker; the pool hands out agents sorted by clip

const { ground: groundSpec, params, clip, unitScale, outDir, write } = workerData;
const core = await loadCore();
const ctx = makeContext(core);
const clips = new Map(); // path → Asset

function buildGround() {
  if (groundSpec.preset) return groundFromPreset(core, groundSpec.preset);
  const mesh = ctx.loadAsset(groundSpec.path);
  try {
    return groundFromAsset(core, mesh, groundSpec.path);
  } finally {
    mesh.dispose();
  }
}

function clipAsset(path) {
  let asset = clips.get(path);
  if (!asset) {
    if (clips.size >= MAX_CACHED_CLIPS) {
      const [oldest, old] = clips.entries().next().value;
      old.dispose();
      clips.delete(oldest);
    }
    asset = ctx.loadAsset(path, { unitScale });
    clips.set(path, asset);
  }
  return asset;
}

/** One agent → { ok, file, bytes, sha256 (of the GLB written), frames, fps, placement, metrics, notes, ms } or { ok: false, error }. */
function runAgent(agent, ground) {
  const t0 = performance.now();
  const input = clipAsset(agent.path);
  const placed = placeClip(core, input, { clip, x: agent.x, z: agent.z, heading: agent.heading, offset: agent.offset, frames: agent.frames });
  if (!placed.ok) return placed;
  let result = null;
  try {
    result = adapt(core, placed.asset, ground, { params });
    if (!result.ok) return result;
    const glb = result.asset.export('glb', 0);
    if (!glb.ok) return glb;
    if (write) ctx.writeOutput(join(outDir, agent.file), glb.bytes);
    const info = result.asset.info.clips[0];
    const { ok, ...placement } = placed.report;
    return {
      ok: true,
      file: agent.file,
      bytes: glb.bytes.length,
      ...(write && { sha256: sha256(glb.bytes) }), // for the report; a benchmark (no write) does not pay for it
      frames: info.frames,
      fps: info.fps,
      placement,
      metrics: result.report.metrics,
      notes: [...result.report.notes, ...result.report.problems],
      ms: performance.now() - t0,
    };
  } finally {
    result?.asset?.dispose();
    placed.asset.dispose();
  }
}

const g = (() => {
  try {
    return buildGround();
  } catch (e) {
    return { ok: false, error: e.message };
  }
})();
if (!g.ok) {
  parentPort.postMessage({ type: 'failed', error: g.error });
} else {
  parentPort.on('message', (agent) => {
    let r;
    try {
      r = runAgent(agent, g.ground);
    } catch (e) {
      r = { ok: false, error: e.message }; // a CliError from reading or writing a file
    }
    // An aborted core cannot be trusted again: report, and let the pool start a fresh worker.
    parentPort.postMessage({ type: 'done', index: agent.index, broken: core.broken, ...r });
    if (core.broken) process.exit(0);
  });
  parentPort.postMessage({ type: 'ready', triangles: g.ground.triangleCount });
}
