// The walk view's terrain in the app state: the ground kind and its preset parameters, the brush
// strokes painted on it, the manual contact tags and the before/after toggle. Pure data: the
// link codec validates it here (untrusted input, never throws), terrain.mjs turns it into a ground.
//
// terrain  { kind, riser, tread, count, slopeDegrees, amplitude, wavelength, ahead, meshName,
//            strokes: [{ x, z, radius, strength, mode? }]   world metres, applied in order (painted-ground.mjs);
//                     no mode: strength = height added at the centre (raise/lower); mode 'smooth' | 'flatten':
//                     strength = fraction in [0, 1] moved toward a local mean | the centre's height
//            tags: [{ point, first, last, down }]      manual contacts, win over detection
//            brush: { mode: BRUSH_MODES, radius, strength }
//            show: 'adapted' | 'original' }
export const TERRAIN_KINDS = ['flat', 'stairsUp', 'stairsDown', 'slope', 'bumps', 'mesh'];
export const MAX_STROKES = 400;
export const MAX_TAGS = 64;
const MAX_FRAME = 1e6;

// [default, min, max, integer?] of the numeric fields.
const NUMBERS = {
  riser: [0.17, 0.01, 0.5],
  tread: [0.3, 0.1, 2],
  count: [8, 1, 40, true],
  slopeDegrees: [12, -30, 30],
  amplitude: [0.06, 0, 0.5],
  wavelength: [1.2, 0.2, 10],
  ahead: [0.8, -5, 10],
};
export const BRUSH_MODES = ['off', 'raise', 'lower', 'smooth', 'flatten'];
const STROKE_MODES = ['smooth', 'flatten']; // a stroke without a mode adds its strength (raise/lower)
const STROKE = { x: [-1e4, 1e4], z: [-1e4, 1e4], radius: [0.05, 3], strength: [-1, 1] };
const BRUSH = { radius: [0.4, 0.05, 3], strength: [0.08, 0.005, 1] };

/** The stroke a brush dab at (x, z) records. */
export function strokeOf(brush, x, z) {
  const { mode, radius, strength } = brush;
  if (STROKE_MODES.includes(mode)) return { x, z, radius, strength, mode };
  return { x, z, radius, strength: mode === 'lower' ? -strength : strength };
}

export function defaultTerrain() {
  const t = { kind: 'stairsUp' };
  for (const [k, [d]] of Object.entries(NUMBERS)) t[k] = d;
  return { ...t, meshName: '', strokes: [], tags: [], brush: { mode: 'off', radius: BRUSH.radius[0], strength: BRUSH.strength[0] }, show: 'adapted' };
}

const isObject = (v) => typeof v === 'object' && v !== null && !Array.isArray(v);
const finite = (v) => typeof v === 'number' && Number.isFinite(v);
const inRange = (v, [lo, hi]) => finite(v) && v >= lo && v <= hi;
const goodStroke = (s) => isObject(s) && Object.entries(STROKE).every(([k, r]) => inRange(s[k], r)) &&
  (s.mode === undefined || (STROKE_MODES.includes(s.mode) && s.strength >= 0));

/** Untrusted value → { terrain, problems }; bad fields fall back to defaults (numbers are clamped). */
export function validateTerrain(raw) {
  const terrain = defaultTerrain();
  const problems = [];
  if (raw === undefined) return { terrain, problems };
  if (!isObject(raw)) return { terrain, problems: ['terrain: expected an object'] };
  if (raw.kind !== undefined) {
    if (TERRAIN_KINDS.includes(raw.kind)) terrain.kind = raw.kind;
    else problems.push(`terrain.kind: expected one of ${TERRAIN_KINDS.join(', ')}`);
  }
  for (const [k, [, lo, hi, integer]] of Object.entries(NUMBERS)) {
    const v = raw[k];
    if (v === undefined) continue;
    if (!finite(v) || (integer && !Number.isInteger(v))) {
      problems.push(`terrain.${k}: expected ${integer ? 'an integer' : 'a number'}, using ${terrain[k]}`);
      continue;
    }
    terrain[k] = Math.min(hi, Math.max(lo, v));
    if (terrain[k] !== v) problems.push(`terrain.${k}: ${v} is outside [${lo}, ${hi}], using ${terrain[k]}`);
  }
  if (raw.meshName !== undefined) {
    if (typeof raw.meshName === 'string' && raw.meshName.length <= 256) terrain.meshName = raw.meshName;
    else problems.push('terrain.meshName: expected a file name');
  }
  if (raw.strokes !== undefined) {
    const list = Array.isArray(raw.strokes) ? raw.strokes : [];
    const good = list.slice(0, MAX_STROKES).filter(goodStroke);
    terrain.strokes = good.map(({ x, z, radius, strength, mode }) => (mode ? { x, z, radius, strength, mode } : { x, z, radius, strength }));
    if (!Array.isArray(raw.strokes) || good.length !== list.length)
      problems.push(`terrain.strokes: ${list.length - good.length || 'the'} bad or extra brush strokes dropped (at most ${MAX_STROKES})`);
  }
  if (raw.tags !== undefined) {
    const list = Array.isArray(raw.tags) ? raw.tags : [];
    const ok = (t) => isObject(t) && typeof t.point === 'string' && t.point.length > 0 && t.point.length <= 64 &&
      Number.isInteger(t.first) && Number.isInteger(t.last) && t.first >= 0 && t.first <= t.last && t.last <= MAX_FRAME && typeof t.down === 'boolean';
    const good = list.slice(0, MAX_TAGS).filter(ok);
    terrain.tags = good.map(({ point, first, last, down }) => ({ point, first, last, down }));
    if (!Array.isArray(raw.tags) || good.length !== list.length) problems.push(`terrain.tags: bad or extra contact tags dropped (at most ${MAX_TAGS})`);
  }
  if (raw.brush !== undefined) {
    const b = isObject(raw.brush) ? raw.brush : {};
    if (BRUSH_MODES.includes(b.mode)) terrain.brush.mode = b.mode;
    for (const [k, [, lo, hi]] of Object.entries(BRUSH)) if (inRange(b[k], [lo, hi])) terrain.brush[k] = b[k];
    if (!isObject(raw.brush) || (b.mode !== undefined && terrain.brush.mode !== b.mode)) problems.push('terrain.brush: bad brush settings, using defaults');
  }
  if (raw.show !== undefined) {
    if (raw.show === 'adapted' || raw.show === 'original') terrain.show = raw.show;
    else problems.push("terrain.show: expected 'adapted' or 'original'");
  }
  const known = new Set(Object.keys(terrain));
  for (const k of Object.keys(raw)) if (!known.has(k)) problems.push(`terrain: unknown field '${k.slice(0, 40)}' ignored`);
  return { terrain, problems };
}

/** The core's preset object (groundFromPreset) for a generated kind; extent in metres each side. */
export function presetOf(terrain, extent = 8) {
  const t = terrain;
  if (t.kind === 'stairsUp' || t.kind === 'stairsDown')
    return { kind: 'stairs', extent, riser: t.kind === 'stairsUp' ? t.riser : -t.riser, tread: t.tread, count: t.count };
  if (t.kind === 'slope') return { kind: 'slope', extent, slopeDegrees: t.slopeDegrees, slopeLength: 4 };
  if (t.kind === 'bumps') return { kind: 'bumps', extent, amplitude: t.amplitude, wavelength: t.wavelength, spacing: 0.1 };
  return { kind: 'flat', extent };
}

/** Height added by one stroke at distance d: a smooth bump, zero beyond the radius. */
export function strokeFalloff(d, radius) {
  if (d >= radius) return 0;
  const u = 1 - (d / radius) ** 2;
  return u * u;
}
