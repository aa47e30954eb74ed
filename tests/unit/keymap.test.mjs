// The page's key table (web/app/keymap.mjs): each key press runs exactly one action, the listed
// keys are the ones that run, and a text field keeps its keys; contact changes for the jump keys.
import { describe, expect, it } from 'vitest';
import { isTyping, keyTable } from '../../web/app/keymap.mjs';
import { contactChanges, nextChange } from '../../web/views/walk/contacts.mjs';

const ACTIONS = ['togglePlay', 'step', 'jump', 'first', 'last', 'original', 'adapted', 'ghost', 'markers', 'trails', 'compare', 'frame', 'undo', 'redo', 'help', 'close'];
const key = (k, mods = {}) => ({ key: k, code: k === ' ' ? 'Space' : `Key${k.toUpperCase()}`, ctrlKey: false, metaKey: false, altKey: false, shiftKey: false, repeat: false, ...mods });

/** The actions (with arguments) a key event runs. */
function run(event) {
  const calls = [];
  const actions = Object.fromEntries(ACTIONS.map((a) => [a, (...args) => calls.push(args.length ? `${a}(${args})` : a)]));
  for (const k of keyTable(actions)) if (k.match(event)) k.run(event);
  return calls;
}

describe('key map', () => {
  it('each key runs one action', () => {
    const cases = [
      [key(' '), 'togglePlay'], [key('ArrowLeft'), 'step(-1)'], [key('ArrowRight'), 'step(1)'],
      [key('ArrowRight', { shiftKey: true }), 'jump(1)'], [key('ArrowLeft', { shiftKey: true }), 'jump(-1)'],
      [key('Home'), 'first'], [key('End'), 'last'], [key('o'), 'original'], [key('a'), 'adapted'], [key('g'), 'ghost'],
      [key('G', { shiftKey: false }), 'ghost'], [key('m'), 'markers'], [key('t'), 'trails'], [key('c'), 'compare'], [key('f'), 'frame'],
      [key('z', { ctrlKey: true }), 'undo'], [key('z', { metaKey: true }), 'undo'],
      [key('Z', { ctrlKey: true, shiftKey: true }), 'redo'], [key('z', { metaKey: true, shiftKey: true }), 'redo'], [key('y', { ctrlKey: true }), 'redo'],
      [key('?', { shiftKey: true }), 'help'], [key('Escape'), 'close'],
    ];
    for (const [event, action] of cases) expect(run(event), JSON.stringify(event)).toEqual([action]);
    // A browser's own shortcuts with other modifiers are left alone.
    for (const event of [key('g', { ctrlKey: true }), key('c', { ctrlKey: true }), key('z', { altKey: true, ctrlKey: true }), key('f', { metaKey: true }), key('q')])
      expect(run(event), JSON.stringify(event)).toEqual([]);
    // A held space does not toggle on every repeat.
    expect(run(key(' ', { repeat: true }))).toEqual([]);
  });

  it('lists every action once, undo and redo among them', () => {
    const table = keyTable(Object.fromEntries(ACTIONS.map((a) => [a, () => {}])));
    const what = table.map((k) => k.what);
    expect(new Set(what).size).toBe(what.length);
    expect(what).toEqual(expect.arrayContaining(['undo', 'redo', 'play / pause', 'this list of keys']));
  });

  it('a text field keeps its keys; checkboxes, sliders and buttons do not', () => {
    expect(isTyping({ tagName: 'INPUT', type: 'text' })).toBe(true);
    expect(isTyping({ tagName: 'INPUT', type: 'number' })).toBe(true);
    expect(isTyping({ tagName: 'TEXTAREA' })).toBe(true);
    expect(isTyping({ tagName: 'DIV', isContentEditable: true })).toBe(true);
    for (const type of ['checkbox', 'range', 'button']) expect(isTyping({ tagName: 'INPUT', type })).toBe(false);
    expect(isTyping({ tagName: 'BUTTON' })).toBe(false);
    expect(isTyping(null)).toBe(false);
  });

  it('contact changes: where a foot point lands or lifts, and the next and previous one', () => {
    const report = { points: [{ ranges: [[0, 10], [30, 40]] }, { ranges: [[15, 25], [50, 59]] }] };
    const changes = contactChanges(report, 60);
    expect(changes).toEqual([0, 11, 15, 26, 30, 41, 50]); // 60 is past the last frame
    expect(nextChange(changes, 0, 1)).toBe(11);
    expect(nextChange(changes, 11.4, 1)).toBe(15);
    expect(nextChange(changes, 15, -1)).toBe(11);
    expect(nextChange(changes, 0, -1)).toBe(null);
    expect(nextChange(changes, 50, 1)).toBe(null);
    expect(contactChanges(null, 60)).toEqual([]);
  });
});
