// The page's undo history (web/app/history.mjs): each edit one step, undo gives back exactly the
// earlier state's edit fields, redo the later ones; view fields are never undone.
import { describe, expect, it } from 'vitest';
import { createHistory, describeEdit, editsOf, HISTORY_LIMIT, patchOf } from '../../web/app/history.mjs';
import { defaultState, validateState } from '../../web/app/state.mjs';
import { createStore } from '../../web/app/store.mjs';
import { strokeOf } from '../../web/views/walk/terrain-state.mjs';

const setTerrain = (store, patch, origin) => store.set({ terrain: { ...store.get().terrain, ...patch } }, origin);
const stroke = (x) => strokeOf({ mode: 'raise', radius: 0.4, strength: 0.1 }, x, 1);

describe('undo history', () => {
  it('two undos give back the first state, two redos the edited one', () => {
    const store = createStore(defaultState());
    const history = createHistory(store);
    const s0 = store.get();
    setTerrain(store, { strokes: [stroke(0), stroke(0.2)] });
    const s1 = store.get();
    store.set({ params: { 'terrain.rootHalflife': 0.3 } });
    const s2 = store.get();
    expect(history.size).toEqual({ undo: 2, redo: 0 });
    expect(history.undoName).toBe('parameter terrain.rootHalflife');
    expect(history.undo()).toBe('parameter terrain.rootHalflife');
    expect(store.get()).toEqual(s1);
    expect(history.undo()).toBe('brush stroke');
    expect(store.get()).toEqual(s0);
    expect(history.undo()).toBe(''); // nothing left
    expect(store.get()).toEqual(s0);
    expect(history.redo()).toBe('brush stroke');
    expect(store.get()).toEqual(s1);
    expect(history.redo()).toBe('parameter terrain.rootHalflife');
    expect(store.get()).toEqual(s2);
    expect(history.redo()).toBe('');
    // Every state on the way is a valid state of the link codec.
    for (const s of [s0, s1, s2]) expect(validateState(JSON.parse(JSON.stringify(s))).problems).toEqual([]);
  });

  it('a gesture (a slider drag) is one step; a new edit after an undo drops the redo', () => {
    const store = createStore(defaultState());
    const history = createHistory(store);
    const s0 = store.get();
    history.begin('pointer');
    for (const v of [0.2, 0.25, 0.3, 0.35]) store.set({ params: { 'terrain.rootHalflife': v } });
    history.end('pointer');
    expect(history.size.undo).toBe(1);
    history.undo();
    expect(store.get()).toEqual(s0);
    expect(history.size).toEqual({ undo: 0, redo: 1 });
    setTerrain(store, { kind: 'flat' });
    expect(history.size).toEqual({ undo: 1, redo: 0 });
    expect(history.undoName).toBe('ground');
  });

  it('a drag that passes its start on the way is one step too', () => {
    const store = createStore(defaultState());
    const history = createHistory(store);
    const start = store.get().params['terrain.rootHalflife'];
    history.begin('pointer');
    for (const v of [start + 0.1, start, start + 0.2]) store.set({ params: { 'terrain.rootHalflife': v } });
    history.end('pointer');
    expect(history.size.undo).toBe(1);
    history.undo();
    expect(store.get().params['terrain.rootHalflife']).toBe(start);
  });

  it('the page\'s answers to an edit belong to it; view fields are never steps and never undone', () => {
    const store = createStore(defaultState());
    const history = createHistory(store);
    const s0 = store.get();
    store.set({ content: { kind: 'sample', name: 'mannequin' } });
    store.set({ clip: 0, frame: 0, camera: null, playing: true }, 'loaded');
    store.set({ frame: 12, playing: false, camera: { position: [1, 2, 3], target: [0, 1, 0] } });
    store.set({ params: { 'view.speed': 2, 'view.showMesh': false } });
    setTerrain(store, { show: 'original', brush: { mode: 'raise', radius: 1, strength: 0.2 } });
    expect(history.size.undo).toBe(1);
    expect(history.undoName).toBe('content');
    const view = store.get();
    history.undo();
    expect(store.get()).toEqual({ ...s0, frame: 12, playing: false, camera: view.camera, params: { ...s0.params, 'view.speed': 2, 'view.showMesh': false }, terrain: { ...s0.terrain, show: 'original', brush: view.terrain.brush } });
    // An edit the page takes back (a content that failed to load) leaves no step.
    const h2 = createHistory(store);
    const before = store.get().content;
    store.set({ content: { kind: 'sample', name: 'nothing' } });
    store.set({ content: before }, 'loaded');
    expect(h2.size.undo).toBe(0);
  });

  it(`keeps the last ${HISTORY_LIMIT} steps (at least 100)`, () => {
    expect(HISTORY_LIMIT).toBeGreaterThanOrEqual(100);
    const store = createStore(defaultState());
    let changes = 0;
    const history = createHistory(store, { changed: () => changes++ });
    const tags = [];
    for (let i = 0; i < HISTORY_LIMIT + 20; ++i) {
      tags.push({ point: 'LeftFoot', first: i, last: i + 1, down: true });
      setTerrain(store, { tags: tags.slice(-40) });
    }
    expect(history.size.undo).toBe(HISTORY_LIMIT);
    expect(changes).toBe(HISTORY_LIMIT + 20);
    for (let i = 0; i < HISTORY_LIMIT; ++i) expect(history.undo()).toBe('contact tag');
    expect(history.undo()).toBe('');
    expect(store.get().terrain.tags).toHaveLength(20); // the state after the 20 steps that were dropped
    expect(store.get().terrain.tags[19].first).toBe(19);
  });

  it('names each kind of edit and restores snapshots key for key', () => {
    const s = defaultState();
    const with_ = (patch) => editsOf({ ...s, ...patch });
    const a = editsOf(s);
    expect(describeEdit(a, with_({ crowd: { ...s.crowd, seed: 7 } }))).toBe('crowd layout');
    expect(describeEdit(a, with_({ preroll: { ...s.preroll, align: { ...s.preroll.align, scale: 2 } } }))).toBe('pre-roll alignment');
    expect(describeEdit(a, with_({ preroll: { ...s.preroll, via: [{ source: 'proposed', frame: 10 }] } }))).toBe('intermediate shapes');
    expect(describeEdit(a, with_({ preroll: { ...s.preroll, fixes: [{ key: 1, joint: 'lhumerus', rotate: [0, 0, 10] }] } }))).toBe('pose fix');
    expect(describeEdit(a, with_({ terrain: { ...s.terrain, tags: [{ point: 'x', first: 1, last: 2, down: true }] } }))).toBe('contact tag');
    expect(describeEdit(a, with_({ clip: 1 }))).toBe('clip');
    const edited = { ...s, clip: 2, terrain: { ...s.terrain, riser: 0.2 } };
    expect({ ...s, ...patchOf(s, editsOf(edited)) }).toEqual(edited);
  });
});
