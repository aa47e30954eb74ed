// Fuzzing of the share-link decoder (issue 7): the codec is JavaScript (web/app/state.mjs), so it is
// fuzzed here rather than by libFuzzer. A seeded mutation loop over valid links (their hash text,
// their JSON text and their decoded objects) must never throw, and must always give back a state
// that validates without problems and survives its own round trip; a changed state says why.
// LINK_FUZZ_ITERATIONS (default 2000 per strategy) and LINK_FUZZ_SEED make longer runs.
import LZString from 'lz-string';
import { describe, expect, it } from 'vitest';
import { paramList } from '../../wasm/js/params.mjs';
import { decodeHash, defaultState, encodeState, MAX_HASH_CHARS, validateState } from '../../web/app/state.mjs';

const iterations = Number(process.env.LINK_FUZZ_ITERATIONS ?? 2000);
const seed = Number(process.env.LINK_FUZZ_SEED ?? 7);

/** mulberry32: a small deterministic generator, so a failure can be replayed from its seed. */
function rng(s) {
  return () => {
    s = (s + 0x6d2b79f5) | 0;
    let t = Math.imul(s ^ (s >>> 15), 1 | s);
    t = (t + Math.imul(t ^ (t >>> 7), 61 | t)) ^ t;
    return ((t ^ (t >>> 14)) >>> 0) / 4294967296;
  };
}

function seeds() {
  const other = Object.fromEntries(
    paramList().map((d) => [d.key, d.type === 'boolean' ? !d.default : d.type === 'number' ? d.max : d.options.at(-1)]),
  );
  return [
    defaultState(),
    { ...defaultState(), content: { kind: 'url', url: 'https://example.org/walk.bvh?x=1' }, clip: 2, frame: 41.25, playing: false, camera: { position: [1.5, 2, -3], target: [0, 0.9, 0] }, params: other },
    { ...defaultState(), content: { kind: 'local', name: 'my walk.bvh' }, frame: 0.001 },
  ];
}

const weird = [
  0, -1, 1e308, -1e308, 1.5, 2 ** 53, NaN, null, true, false, '', 'x'.repeat(300), '__proto__', 'constructor', [], [1, 2, 3],
  [Infinity, 0, 0], {}, { __proto__: { v: 1 } }, { kind: 'url', url: 'javascript:alert(1)' }, { kind: 'sample', name: '../x' },
];
const pick = (r, a) => a[Math.floor(r() * a.length)];

/** A random edit of a JSON value: replace, delete or add a field somewhere inside it. */
function mutateValue(r, v, depth = 0) {
  if (v === null || typeof v !== 'object' || depth > 4 || r() < 0.2) return r() < 0.5 ? pick(r, weird) : pick(r, weird.concat([v]));
  const out = Array.isArray(v) ? [...v] : { ...v };
  const keys = Object.keys(out);
  const roll = r();
  if (roll < 0.15 || keys.length === 0) out[r() < 0.5 ? pick(r, ['v', 'frame', 'terrain', 'extra', '0']) : String(r())] = pick(r, weird);
  else if (roll < 0.3) delete out[pick(r, keys)];
  else {
    const k = pick(r, keys);
    out[k] = mutateValue(r, out[k], depth + 1);
  }
  return out;
}

/** A random edit of a string: flip, insert, delete, cut or repeat a stretch. */
function mutateText(r, s) {
  const at = Math.floor(r() * (s.length + 1));
  const chars = 'AZaz09-_+$%{}[]":,.\\\u0000\uffff#=';
  switch (Math.floor(r() * 5)) {
    case 0: return s.slice(0, at) + pick(r, [...chars]) + s.slice(at + 1);
    case 1: return s.slice(0, at) + pick(r, [...chars]) + s.slice(at);
    case 2: return s.slice(0, at) + s.slice(at + 1 + Math.floor(r() * 8));
    case 3: return s.slice(0, at);
    default: return s.slice(0, at) + s.slice(at, at + 16).repeat(1 + Math.floor(r() * 50)) + s.slice(at);
  }
}

/** The decoder's contract for any input: no throw, a valid state, problems as strings. */
function checkDecode(hash) {
  let r;
  expect(() => (r = decodeHash(hash)), String(hash).slice(0, 80)).not.toThrow();
  expect(Object.keys(r).sort()).toEqual(['fromLink', 'problems', 'state']);
  expect(r.problems.every((p) => typeof p === 'string' && p.length > 0)).toBe(true);
  const again = validateState(JSON.parse(JSON.stringify(r.state)));
  expect(again.problems, String(hash).slice(0, 80)).toEqual([]);
  expect(again.state).toEqual(r.state);
  expect(decodeHash('#' + encodeState(r.state)).state).toEqual(r.state);
  return r;
}

describe('share-link decoder under fuzzing', () => {
  const base = seeds();

  it(`mutated hash text (${iterations} links) decodes to a valid state or a notice`, () => {
    const r = rng(seed);
    let refused = 0;
    for (let i = 0; i < iterations; ++i) {
      let h = '#' + encodeState(pick(r, base));
      for (let k = 1 + Math.floor(r() * 4); k > 0; --k) h = mutateText(r, h);
      refused += checkDecode(h).problems.length > 0;
    }
    expect(refused).toBeGreaterThan(iterations / 4); // the mutations do reach the checks
  });

  it(`mutated JSON text (${iterations} links) decodes to a valid state or a notice`, () => {
    const r = rng(seed + 1);
    for (let i = 0; i < iterations; ++i) {
      let json = JSON.stringify(pick(r, base));
      for (let k = 1 + Math.floor(r() * 3); k > 0; --k) json = mutateText(r, json);
      checkDecode('#s=' + LZString.compressToEncodedURIComponent(json));
    }
  });

  it(`mutated state objects (${iterations} links) keep their good scalars or say why`, () => {
    const r = rng(seed + 2);
    let kept = 0;
    for (let i = 0; i < iterations; ++i) {
      const raw = mutateValue(r, pick(r, base));
      const d = checkDecode('#s=' + LZString.compressToEncodedURIComponent(JSON.stringify(raw)));
      // without a problem, the top-level scalars keep the link's values (nested objects may fall
      // back to defaults silently: terrain.brush and content drop bad or unknown keys without a notice)
      if (d.problems.length === 0) {
        for (const k of ['v', 'clip', 'frame', 'playing', 'loop']) if (k in raw) expect(d.state[k]).toBe(raw[k]);
        ++kept;
      }
    }
    expect(kept).toBeGreaterThan(0);
  });

  it('links at and over the size limit', () => {
    const near = '#s=' + 'A'.repeat(MAX_HASH_CHARS - 2);
    expect(checkDecode(near).problems).toHaveLength(1);
    expect(checkDecode('#s=' + 'A'.repeat(MAX_HASH_CHARS)).problems[0]).toContain(`at most ${MAX_HASH_CHARS}`);
    const bomb = '#s=' + LZString.compressToEncodedURIComponent(JSON.stringify({ v: 1, pad: 'a'.repeat(1e6) }));
    expect(bomb.length).toBeLessThan(MAX_HASH_CHARS); // compresses small, expands large
    expect(checkDecode(bomb).problems[0]).toMatch(/too large once decompressed/);
  });
});
