// Adapts many agents over one ground on a pool of Node worker_threads, one WASM core each.
import { Worker } from 'node:worker_threads';
import { availableParallelism } from 'node:os';
import { agentFile } from './agents.mjs';

/** Cores available to this process: the default pool size. */
export const defaultWorkers = () => availableParallelism();

/**
 * agents: from parseAgents; ground: { preset } (GroundPreset fields) or { path } (a mesh file);
 * params: terrain parameters { 'terrain.x': v }; clip: clip index in every agent's file;
 * outDir: where agent-NNNN.glb go (write false: export only, for benchmarks).
 * Resolves { results: [per agent, by index: { ok, file, ... } or { ok: false, error }],
 * workers, wallMs, triangles }; rejects when the ground cannot be built (error.ground) or a worker
 * dies (nothing more is adapted).
 * One agent failing never stops the others.
 */
export function runCrowd({ agents, ground, params = {}, clip = 0, unitScale = 0, outDir = '.', write = true, workers = defaultWorkers(), onResult }) {
  const count = Math.max(1, Math.min(workers, agents.length));
  // Agents sharing a clip go to the same workers back to back, so each worker parses a clip once.
  const queue = agents.map((a) => ({ ...a, file: agentFile(a.index, agents.length) })).sort((a, b) => (a.path < b.path ? -1 : a.path > b.path ? 1 : a.index - b.index));
  const results = new Array(agents.length);
  const t0 = performance.now();
  return new Promise((resolve, reject) => {
    const pool = [];
    let done = 0, triangles = 0, finished = false;
    const finish = (error, ground = false) => {
      if (finished) return;
      finished = true;
      for (const w of pool) w.terminate();
      if (error) reject(Object.assign(new Error(error), { ground }));
      else resolve({ results, workers: count, wallMs: performance.now() - t0, triangles });
    };
    const next = (w) => {
      const agent = queue.shift();
      if (agent) w.postMessage(agent);
    };
    const spawn = (i) => {
      const w = new Worker(new URL('./worker.mjs', import.meta.url), { workerData: { ground, params, clip, unitScale, outDir, write } });
      pool[i] = w;
      w.on('message', (m) => {
        if (m.type === 'failed') return finish(m.error, true);
        if (m.type === 'ready') {
          triangles = m.triangles;
          return next(w);
        }
        const { type, index, broken, ...r } = m;
        results[index] = r;
        onResult?.(index, r);
        if (++done === agents.length) return finish();
        if (broken) {
          w.removeAllListeners();
          spawn(i); // its core aborted: a fresh worker takes over the rest
        } else next(w);
      });
      w.on('error', (e) => finish(`crowd worker ${i} failed: ${e.message}`));
      w.on('exit', (code) => {
        if (code !== 0) finish(`crowd worker ${i} exited with code ${code}`);
      });
    };
    for (let i = 0; i < count; i++) spawn(i);
  });
}
