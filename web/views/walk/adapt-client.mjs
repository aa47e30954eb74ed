// The page's side of adapt-worker.mjs: one job in the worker at a time; a job asked for while one
// runs waits, and only the latest waits (latest wins): the running one's result is then dropped.
// A file's bytes (the clip's, the ground's) go to the worker once per key: it keeps them loaded.
/**
 * handlers: { stage(name), done(message, tag), failed(error, tag), dropped(tag), dead(error, tag) }
 * where tag is the caller's value given with the job; dropped: the job was replaced or dropped and
 * its result will not come; dead: the worker could not start or died (tag: the job it had or the
 * one waiting, or null); after dead nothing more is called.
 * A job's message: adapt-worker.mjs's, with source / mesh { key, bytes, name } (bytes sent only
 * while the worker may not have that key).
 * Returns { run(message, tag), drop(), busy } or null when this browser cannot start a module worker.
 */
export function startAdaptWorker(handlers) {
  let worker;
  try {
    worker = new Worker(new URL('./adapt-worker.mjs', import.meta.url), { type: 'module' });
  } catch {
    return null;
  }
  let running = null, waiting = null, nextId = 1, dead = false;
  let sent = {}; // { source, mesh }: the keys whose bytes the worker has been sent
  const once = (file, slot) => {
    if (!file?.bytes || sent[slot] !== file.key) return file;
    const { bytes, ...rest } = file;
    return rest;
  };
  const send = (job) => {
    running = { ...job, id: nextId++ };
    const m = job.message;
    worker.postMessage({ ...m, source: once(m.source, 'source'), mesh: once(m.mesh, 'mesh'), id: running.id });
    sent = { source: m.source?.key, mesh: m.mesh?.key ?? sent.mesh };
  };
  const drop = (job) => job && !job.dropped && handlers.dropped?.(job.tag);
  worker.onmessage = ({ data }) => {
    if (dead || !running || data.id !== running.id) return;
    if (data.type === 'progress') {
      if (!waiting && !running.dropped) handlers.stage(data.stage);
      return;
    }
    const job = running;
    running = null;
    if (data.type === 'failed') sent = {}; // what failed to load is not kept there
    if (waiting) {
      const next = waiting;
      waiting = null;
      drop(job);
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
      if (!running) return send({ message, tag });
      drop(waiting);
      waiting = { message, tag };
    },
    /** Forget the running and waiting jobs (the shown result is what is wanted again). */
    drop() {
      drop(waiting);
      waiting = null;
      drop(running);
      if (running) running.dropped = true;
    },
    get busy() {
      return !dead && !!running && !running.dropped || !!waiting;
    },
  };
}
