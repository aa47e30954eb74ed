// The page's side of adapt-worker.mjs: one job in the worker at a time; a job asked for while one
// runs waits, and only the latest waits (latest wins): the running one's result is then dropped.
/**
 * handlers: { stage(name), done(message, tag), failed(error, tag), dead(error, tag) } where tag is
 * the caller's value given with the job; dead: the worker could not start or died (tag: the job it
 * had or the one waiting, or null); after dead nothing more is called.
 * Returns { run(message, tag), prepare(source), drop(), busy } or null when this browser cannot start a module worker.
 */
export function startAdaptWorker(handlers) {
  let worker;
  try {
    worker = new Worker(new URL('./adapt-worker.mjs', import.meta.url), { type: 'module' });
  } catch {
    return null;
  }
  let running = null, waiting = null, nextId = 1, dead = false;
  const send = (job) => {
    running = { ...job, id: nextId++ };
    worker.postMessage({ ...job.message, id: running.id });
  };
  worker.onmessage = ({ data }) => {
    if (dead || !running || data.id !== running.id) return;
    if (data.type === 'progress') {
      if (!waiting && !running.dropped) handlers.stage(data.stage);
      return;
    }
    const job = running;
    running = null;
    if (waiting) {
      const next = waiting;
      waiting = null;
      return send(next);
    }
    if (job.dropped) return;
    if (data.type === 'done') handlers.done(data, job.tag);
    else handlers.failed(data.error, job.tag);
  };
  worker.onerror = (e) => {
    e.preventDefault();
    if (dead) return;
    dead = true;
    const job = waiting ?? (running?.dropped ? null : running);
    running = waiting = null;
    worker.terminate();
    handlers.dead(e.message || 'the adapt worker could not start', job?.tag ?? null);
  };
  return {
    run(message, tag) {
      if (dead) return;
      if (running) waiting = { message, tag };
      else send({ message, tag });
    },
    /** Has the worker load the clip `source` (adapt-worker.mjs) ahead of the first job. */
    prepare(source) {
      if (!dead) worker.postMessage({ prepare: true, source });
    },
    /** Forget the running and waiting jobs (the shown result is what is wanted again). */
    drop() {
      waiting = null;
      if (running) running.dropped = true;
    },
    get busy() {
      return !dead && !!running && !running.dropped || !!waiting;
    },
  };
}
