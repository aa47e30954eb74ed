// One agent of a crowd: a clip moved to a ground position, turned to a heading and started some
// frames late, in the core (src/terrain/place_clip.h says exactly how).
import { Asset, failure, guarded } from '../core.mjs';

/**
 * placement: { x, z (metres), heading (degrees about +Y, 0 = +Z, 90 = +X), offset (frames held on
 * the first pose), frames (output length, -1 = input frames + offset) } →
 * { ok, asset (the input's skeleton and meshes with the one placed clip), report: { startInput,
 * headingInput, firstFrame, inPlace } } or { ok: false, error }.
 */
export function placeClip(core, asset, { clip = 0, x = 0, z = 0, heading = 0, offset = 0, frames = -1 } = {}) {
  return guarded(core, () => {
    const out = new core.module.AssetHandle();
    const r = core.module.terrainPlaceClip(out, asset.handle, clip, { x, z, heading, offset, frames });
    if (!r.ok) {
      out.delete();
      return failure(r.error);
    }
    return { ok: true, asset: new Asset(core, out), report: r };
  });
}
