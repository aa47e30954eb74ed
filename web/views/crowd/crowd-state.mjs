// The crowd mode's layout in the app state: how many agents, how far apart, and the seeded
// randomness of their spread. Pure data: the link codec validates it here (untrusted input, never
// throws); layout.mjs turns it into agents.
//
// crowd  { count          agents, 1 … MAX_AGENTS
//          spacing        metres between neighbours of the grid
//          jitter         random position offset, as a fraction of the spacing (0 = a neat grid)
//          headingJitter  random turn of each agent's clip, ± degrees about +Y
//          offsetMax      each agent starts 0 … offsetMax frames late
//          seed }         the random stream: the same seed is the same crowd
export const MAX_AGENTS = 1000;

// [default, min, max, integer?]
const NUMBERS = {
  count: [100, 1, MAX_AGENTS, true],
  spacing: [1.2, 0.4, 4],
  jitter: [0.3, 0, 0.5],
  headingJitter: [15, 0, 180],
  offsetMax: [30, 0, 600, true],
  seed: [1, 0, 2 ** 31 - 1, true],
};
export const CROWD_RANGES = Object.fromEntries(Object.entries(NUMBERS).map(([k, [, lo, hi, integer]]) => [k, { min: lo, max: hi, integer: !!integer }]));

export const defaultCrowd = () => Object.fromEntries(Object.entries(NUMBERS).map(([k, [d]]) => [k, d]));

const isObject = (v) => typeof v === 'object' && v !== null && !Array.isArray(v);

/**
 * Untrusted value → { crowd, problems }: a bad field takes its default, a number outside its range
 * is clamped, and each problem names the field, the value and what is used instead.
 */
export function validateCrowd(raw) {
  const crowd = defaultCrowd();
  const problems = [];
  if (raw === undefined) return { crowd, problems };
  if (!isObject(raw)) return { crowd, problems: ['crowd: expected an object'] };
  for (const [k, [, lo, hi, integer]] of Object.entries(NUMBERS)) {
    const v = raw[k];
    if (v === undefined) continue;
    if (typeof v !== 'number' || !Number.isFinite(v) || (integer && !Number.isInteger(v))) {
      problems.push(`crowd.${k}: expected ${integer ? 'an integer' : 'a number'}, using ${crowd[k]}`);
      continue;
    }
    crowd[k] = Math.min(hi, Math.max(lo, v));
    if (crowd[k] !== v) problems.push(`crowd.${k}: ${v} is outside [${lo}, ${hi}], using ${crowd[k]}`);
  }
  for (const k of Object.keys(raw)) if (!(k in NUMBERS)) problems.push(`crowd: unknown field '${k.slice(0, 40)}' ignored`);
  return { crowd, problems };
}
