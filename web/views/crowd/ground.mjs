// The crowd's ground: the walk view's ground (state.terrain: its preset laid where the walk view
// lays it, or the loaded ground, plus the brush strokes) made large enough for the whole crowd.
// Core calls only, no three.js: the workers build it too. Returns { ok, ground, shared } or
// { ok: false, error }; shared: it is the walk view's loaded ground (the caller must not dispose it).
import { groundFromPreset } from '../../../wasm/js/terrain.mjs';
import { paintedGround } from '../walk/painted-ground.mjs';

export const WORKER_SAMPLES = 600; // per side: the grounds the workers adapt on…
export const DISPLAY_SAMPLES = 250; // … and the one the page draws (it must not stall the page)

/** Farthest distance from [x, z] to a corner of the bounds b. */
const reach = (x, z, b) => Math.max(...[[b.x0, b.z0], [b.x0, b.z1], [b.x1, b.z0], [b.x1, b.z1]].map(([u, v]) => Math.hypot(u - x, v - z)));

/** The placed preset (placePreset's: origin [x, y, z], heading) over the bounds b; bumps at most `samples` a side. */
export function crowdPreset(placed, b, samples) {
  const extent = Math.max(2, reach(placed.origin[0], placed.origin[2], b) + 1);
  const preset = { ...placed, extent };
  if (preset.kind === 'bumps') preset.spacing = Math.max(preset.spacing, (2 * extent) / (samples - 1));
  return preset;
}

/**
 * The crowd's world ground over the bounds b: the preset `placed` (or, for kind 'mesh', the loaded
 * ground `meshGround`), and with brush strokes that ground plus the strokes as a height field.
 * samples: the finest a height field or bumps gets per side.
 */
export function crowdGround(core, terrain, placed, b, meshGround, samples) {
  let base;
  if (terrain.kind === 'mesh') {
    if (!meshGround) return { ok: false, error: `the ground file '${terrain.meshName}' is not in this browser: load it again` };
    base = { ok: true, ground: meshGround, shared: true };
  } else base = groundFromPreset(core, crowdPreset(placed, b, samples));
  if (!base.ok || !terrain.strokes.length) return base;
  const r = paintedGround(core, base.ground, terrain.strokes, b, samples);
  if (!base.shared) base.ground.dispose();
  return r;
}
