// Turns a content descriptor (state.content) into an asset of the core. Failures are values with a
// message for the user; nothing here throws.
const MAX_FILE_BYTES = 512 * 1024 * 1024;

export const MAX_URL_CHARS = 2048;

export const baseName = (path) => decodeURIComponent(path.split(/[?#]/)[0].split('/').pop() || 'download');

const quote = (v) => {
  const s = typeof v === 'string' ? JSON.stringify(v) : `(${v === null ? 'null' : typeof v})`;
  return s.length > 40 ? s.slice(0, 37) + '...' : s;
};

/** An untrusted URL (absolute or relative to the page) → '' when it may be fetched (http(s)), else the problem. */
export function urlProblem(url) {
  if (typeof url !== 'string' || url.length === 0) return `bad URL ${quote(url)}`;
  if (url.length > MAX_URL_CHARS) return `the URL is too long (${url.length} characters, at most ${MAX_URL_CHARS})`;
  let parsed;
  try {
    parsed = new URL(url, 'http://relative.invalid/');
  } catch {
    return `${quote(url)} is not a URL`;
  }
  if (parsed.protocol !== 'http:' && parsed.protocol !== 'https:') return `only http(s) URLs can be loaded, not ${quote(parsed.protocol)}`;
  return '';
}

/** url → { ok, bytes: Uint8Array } or { ok: false, error } saying why (CORS, HTTP status). */
export async function fetchBytes(url) {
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
 * Returns { ok: true, asset, file } or { ok: false, error }; file: { bytes, name } that were read
 * (absent for a sample), so another core (the adapt worker's) can load the same.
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
  const r = core.loadAsset(bytes, name);
  return r.ok ? { ...r, file: { bytes, name } } : r;
}

/** A short label for the page: "sample walk", "cmu.bvh (URL)", "walk.bvh (local file)". */
export function describeContent(content) {
  if (content.kind === 'sample') return `sample: ${content.name}`;
  if (content.kind === 'url') return `${baseName(new URL(content.url, location.href).pathname)} (from URL)`;
  return `${content.name} (local file)`;
}
