// Turns a content descriptor (state.content) into an asset of the core. Failures are values with a
// message for the user; nothing here throws.
const MAX_FILE_BYTES = 512 * 1024 * 1024;

export const baseName = (path) => decodeURIComponent(path.split(/[?#]/)[0].split('/').pop() || 'download');

async function fetchBytes(url) {
  let response;
  try {
    response = await fetch(url);
  } catch (e) {
    return { ok: false, error: `${url}: could not be fetched (${e?.message ?? e}; a server of another site must allow CORS)` };
  }
  if (!response.ok) return { ok: false, error: `${url}: the server answered ${response.status} ${response.statusText}`.trim() };
  const bytes = new Uint8Array(await response.arrayBuffer());
  return { ok: true, bytes };
}

/**
 * core: the Core of wasm/js/core.mjs; content: a validated descriptor; file: the File for 'local'.
 * Returns { ok: true, asset } or { ok: false, error }.
 */
export async function loadContent(core, content, file) {
  if (content.kind === 'sample') {
    if (!core.sampleNames().includes(content.name))
      return { ok: false, error: `there is no built-in sample '${content.name}' (samples: ${core.sampleNames().join(', ')})` };
    const r = core.sample(content.name);
    return r.ok ? r : { ok: false, error: `built-in sample '${content.name}' failed: ${r.error}` };
  }
  let bytes, name;
  if (content.kind === 'url') {
    const r = await fetchBytes(content.url);
    if (!r.ok) return r;
    bytes = r.bytes;
    name = baseName(new URL(content.url, location.href).pathname);
  } else {
    if (!file) return { ok: false, error: `the local file '${content.name}' is not in this browser: a link cannot carry a local file, open it again` };
    if (file.size > MAX_FILE_BYTES) return { ok: false, error: `${file.name}: too large (${file.size} bytes, at most ${MAX_FILE_BYTES})` };
    bytes = new Uint8Array(await file.arrayBuffer());
    name = file.name;
  }
  return core.loadAsset(bytes, name);
}

/** A short label for the page: "sample walk", "cmu.bvh (URL)", "walk.bvh (local file)". */
export function describeContent(content) {
  if (content.kind === 'sample') return `sample: ${content.name}`;
  if (content.kind === 'url') return `${baseName(new URL(content.url, location.href).pathname)} (from URL)`;
  return `${content.name} (local file)`;
}
