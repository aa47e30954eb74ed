// A pool of Web Workers (worker.mjs) adapting agents: every worker is set up once, then takes the
// next agent each time it posts one, with one more queued so it never waits for the page. cancel() terminates the workers at once (an adapt in progress
// is synchronous WASM and cannot be interrupted any other way); what was posted before is kept.
const MAX_WORKERS = 8;
const QUEUED = 1; // agents posted to a worker ahead of the one it adapts

/** Workers for `agents` agents: one per logical core (navigator.hardwareConcurrency), at most 8. */
export const poolSize = (agents) => Math.max(1, Math.min(navigator.hardwareConcurrency || 2, MAX_WORKERS, agents));

/**
 * setup: the workers' setup message; agents: the agent list; todo: indices into it to adapt;
 * onResult(message): each agent's 'agent' or 'failed' message, in the order they finish.
 * Returns { size, done: Promise<{ cancelled, error? }>, cancel() }.
 */
export function runPool({ setup, agents, todo, onResult }) {
  const size = poolSize(todo.length);
  const workers = [];
  let next = 0, busy = 0, finished = false, resolve;
  const done = new Promise((r) => (resolve = r));
  const finish = (result) => {
    if (finished) return;
    finished = true;
    for (const w of workers) w.terminate();
    resolve(result);
  };
  const feed = (w) => {
    if (next < todo.length) {
      const index = todo[next++];
      busy++;
      w.postMessage({ type: 'agent', index, agent: agents[index] });
    } else if (busy === 0) finish({ cancelled: false });
  };
  if (!todo.length) finish({ cancelled: false });
  for (let i = 0; i < size && !finished; ++i) {
    const w = new Worker(new URL('./worker.mjs', import.meta.url), { type: 'module' });
    workers.push(w);
    w.onmessage = ({ data }) => {
      if (finished) return;
      if (data.type === 'error') return finish({ cancelled: false, error: data.error });
      if (data.type !== 'ready') {
        busy--;
        onResult(data);
      }
      feed(w);
    };
    w.onerror = (e) => {
      e.preventDefault();
      finish({ cancelled: false, error: `a crowd worker failed: ${e.message || 'it could not start'}` });
    };
    w.postMessage(setup);
    for (let k = 0; k < QUEUED; ++k) feed(w);
  }
  return { size, done, cancel: () => finish({ cancelled: true }) };
}
