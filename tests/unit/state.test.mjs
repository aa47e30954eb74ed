// The page's serialisable state and its share-link codec: a hash is untrusted input.
import LZString from 'lz-string';
import { describe, expect, it } from 'vitest';
import { paramDefaults, paramList } from '../../wasm/js/params.mjs';
import { decodeHash, defaultState, encodeState, MAX_HASH_CHARS, STATE_VERSION, validateState } from '../../web/app/state.mjs';

const hashOf = (raw) => '#s=' + LZString.compressToEncodedURIComponent(JSON.stringify(raw));

/** Valid states that differ in every field. */
function variants() {
  const other = Object.fromEntries(
    paramList().map((d) => [d.key, d.type === 'boolean' ? !d.default : d.type === 'number' ? d.max : d.options.at(-1)]),
  );
  return [
    defaultState(),
    { ...defaultState(), content: { kind: 'url', url: 'https://example.org/a%20b/walk.bvh?x=1' }, clip: 2, frame: 41.25, playing: false, loop: false, camera: { position: [1.5, 2, -3], target: [0, 0.9, 0] }, params: other },
    { ...defaultState(), content: { kind: 'local', name: 'my walk.bvh' }, frame: 0.001 },
    { ...defaultState(), content: { kind: 'url', url: 'data/walk.glb' } },
    { ...defaultState(), mode: 'preroll' },
    { ...defaultState(), mode: 'crowd', crowd: { count: 1000, spacing: 0.75, jitter: 0.5, headingJitter: 180, offsetMax: 600, seed: 2 ** 31 - 1 } },
  ];
}

describe('app state and link codec', () => {
  it('round-trips every valid state exactly, in a short hash', () => {
    for (const s of variants()) {
      const hash = '#' + encodeState(s);
      expect(hash.length).toBeLessThan(1500); // every parameter of every group off its default
      expect(decodeHash(hash)).toEqual({ state: s, problems: [], fromLink: true });
    }
  });

  it('an empty hash is the default state without a problem', () => {
    expect(decodeHash('')).toEqual({ state: defaultState(), problems: [], fromLink: false });
    expect(decodeHash('#')).toEqual({ state: defaultState(), problems: [], fromLink: false });
    expect(defaultState()).toMatchObject({ v: STATE_VERSION, content: { kind: 'sample', name: 'walk' }, params: paramDefaults() });
  });

  it('unreadable links give the default state and say why', () => {
    const cases = {
      '#hello': /does not hold/,
      '#s=%%%': /damaged/,
      '#s=': /damaged/,
      ['#s=' + 'A'.repeat(MAX_HASH_CHARS)]: /too long/,
      ['#s=' + LZString.compressToEncodedURIComponent('{not json')]: /not JSON/,
      [hashOf({ ...defaultState(), v: 2 })]: /version 2 is not supported/,
      [hashOf([1, 2, 3])]: /expected an object/,
      [hashOf(null)]: /expected an object/,
    };
    for (const [hash, why] of Object.entries(cases)) {
      const r = decodeHash(hash);
      expect(r.state, hash.slice(0, 30)).toEqual(defaultState());
      expect(r.problems.join(' ')).toMatch(why);
    }
  });

  it('bad fields fall back one by one; the good ones are kept', () => {
    const raw = {
      v: 1,
      content: { kind: 'url', url: 'javascript:alert(1)' },
      clip: 1.5,
      frame: -4,
      playing: 'yes',
      loop: false,
      camera: { position: [1, 2], target: [0, 0, 0] },
      params: { 'view.speed': 1e9, 'view.showMesh': false, 'view.zap': 1 },
      extra: {},
    };
    const { state, problems } = validateState(raw);
    expect(state).toEqual({ ...defaultState(), loop: false, frame: 0, params: { ...paramDefaults(), 'view.speed': 4, 'view.showMesh': false } });
    expect(problems).toHaveLength(8); // content, clip, frame, playing, camera, speed, zap, extra
  });

  it('refuses non-finite and huge numbers that JSON can carry', () => {
    const s = validateState(JSON.parse('{"v":1,"frame":1e400,"camera":{"position":[1e400,0,0],"target":[0,0,0]},"params":{"view.speed":-1e400}}'));
    expect(s.state.frame).toBe(0);
    expect(s.state.camera).toBe(null);
    expect(s.state.params['view.speed']).toBe(paramDefaults()['view.speed']);
    expect(s.problems).toHaveLength(3);
    expect(validateState({ v: 1, content: { kind: 'sample', name: '../../etc' } }).state.content).toEqual(defaultState().content);
    expect(validateState({ v: 1, content: { kind: 'url', url: 'x'.repeat(5000) } }).problems).toHaveLength(1);
  });
});
