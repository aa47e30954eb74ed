// The generated grounds of issue 4's quality figures (stairs up and down with 0.17 m risers and
// 0.30 m treads, a 12° slope, bumps, flat), each laid along a clip's walk, and the clip adapted
// over every one of them, used where it stands.
import { adapt, groundFromPreset, placePreset } from '../../wasm/js/terrain.mjs';

export const grounds = {
  flat: { kind: 'flat' },
  'stairs up': { kind: 'stairs', riser: 0.17, tread: 0.3, count: 10 },
  'stairs down': { kind: 'stairs', riser: -0.17, tread: 0.3, count: 10 },
  'slope 12°': { kind: 'slope', slopeDegrees: 12, slopeLength: 10 },
  bumps: { kind: 'bumps', amplitude: 0.05, wavelength: 1 },
};

/** input: an asset of the core → { [ground name]: { asset, report, ground, preset } } (throws on a failed adapt). */
export function adaptOverGrounds(core, input) {
  const runs = {};
  for (const [name, preset] of Object.entries(grounds)) {
    const placed = placePreset(core, input, preset, { ahead: 1 });
    const { ground } = groundFromPreset(core, placed.preset);
    const r = adapt(core, input, ground);
    if (!r.ok) throw new Error(`${name}: ${r.error}`);
    runs[name] = { ...r, ground, preset: placed.preset };
  }
  return runs;
}
