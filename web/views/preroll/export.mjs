// The pre-roll as an OBJ sequence in one zip: every frame through the core's OBJ writer (the one the
// CLI's --out DIR/name.%04d.obj uses, wasm/js/commands/preroll.mjs), packed by fflate.
import { zipSync } from 'fflate';

/** 'preroll-poisson', 3 → 'preroll-poisson.0003.obj' (the CLI's %04d). */
export const objFrameName = (name, f) => `${name}.${String(f).padStart(4, '0')}.obj`;

/**
 * name: the files' stem; frames: N; objOf(f) → { ok, bytes } (OBJ of frame f, 0..N)
 * → { ok, bytes: zip Uint8Array of name.0000.obj … name.NNNN.obj, files: N + 1 } or the first failure.
 */
export function objSequenceZip(name, frames, objOf) {
  const files = {};
  for (let f = 0; f <= frames; f++) {
    const r = objOf(f);
    if (!r.ok) return { ok: false, error: `${objFrameName(name, f)}: ${r.error}` };
    files[objFrameName(name, f)] = r.bytes;
  }
  return { ok: true, bytes: zipSync(files), files: frames + 1 };
}
