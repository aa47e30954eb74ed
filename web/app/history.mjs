// Undo and redo of the edits that change a result, as snapshots of the state's edit fields (kept in
// memory, never in the link). An edit is a change the user made (store origin 'user', or 'edit' for
// one the page carries out once a file the user chose is read); what the page sets in answer to it
// (origin 'loaded': a content's first clip, a corrected value) belongs to the same step. While a gesture is open (a pointer drag, typing in a field) every edit is one step.
// Undo puts the earlier snapshot back (origin 'history'), so the state afterwards is the earlier
// state with only the view fields (frame, camera, playback, brush, view parameters) as they are now.
export const HISTORY_LIMIT = 200;
const STEP_ORIGINS = new Set(['user', 'edit']);

/** The fields of a state an edit changes, as a JSON string (compared as text, never mutated). */
export function editsOf(state) {
  const params = Object.fromEntries(Object.entries(state.params).filter(([k]) => !k.startsWith('view.')));
  const { brush, show, ...terrain } = state.terrain; // the tool and the before/after toggle are the view's
  return JSON.stringify({ content: state.content, clip: state.clip, params, terrain, preroll: state.preroll, crowd: state.crowd });
}

/** The store patch that gives `state` the edit fields of snapshot `edits`; view fields stay the state's. */
export function patchOf(state, edits) {
  const e = JSON.parse(edits);
  return { ...e, params: { ...state.params, ...e.params }, terrain: { ...e.terrain, brush: state.terrain.brush, show: state.terrain.show } };
}

const PRE_ROLL = { align: 'pre-roll alignment', via: 'intermediate shapes', fixes: 'pose fix' };

/** What an edit from snapshot a to snapshot b changed, in a few words ("brush stroke", "parameter terrain.stiffness"). */
export function describeEdit(a, b) {
  const x = JSON.parse(a), y = JSON.parse(b);
  const same = (k, o = x, p = y) => JSON.stringify(o[k]) === JSON.stringify(p[k]);
  if (!same('content')) return 'content';
  if (!same('clip')) return 'clip';
  const params = Object.keys(y.params).filter((k) => x.params[k] !== y.params[k]);
  if (params.length) return params.length === 1 ? `parameter ${params[0]}` : `${params.length} parameters`;
  if (!same('strokes', x.terrain, y.terrain)) return y.terrain.strokes.length > x.terrain.strokes.length ? 'brush stroke' : 'brush strokes cleared';
  if (!same('tags', x.terrain, y.terrain)) return y.terrain.tags.length >= x.terrain.tags.length ? 'contact tag' : 'contact tags cleared';
  if (!same('terrain')) return 'ground';
  if (!same('crowd')) return 'crowd layout';
  for (const [k, name] of Object.entries(PRE_ROLL)) if (!same(k, x.preroll, y.preroll)) return name;
  return 'pre-roll files';
}

/**
 * Keeps the undo and redo stacks of store's edits. limit: steps kept (the oldest are dropped);
 * changed(): called when what undo() / redo() would do changes (the toolbar's buttons).
 * Returns { undo(), redo() → the name of the step undone / redone, or '' when there is none;
 *   begin(reason), end(reason): a gesture (steps inside are one); undoName, redoName, size }.
 */
export function createHistory(store, { limit = HISTORY_LIMIT, changed = () => {} } = {}) {
  let current = editsOf(store.get());
  const undos = []; // [{ edits (before the step), name }]
  const redos = [];
  const gesture = new Set(); // open reasons
  let stepInGesture = false;

  store.subscribe((s, keys, origin) => {
    const next = editsOf(s);
    if (next === current) return;
    if (STEP_ORIGINS.has(origin) && !(gesture.size && stepInGesture)) {
      undos.push({ edits: current, name: '' });
      if (undos.length > limit) undos.shift();
      redos.length = 0;
      stepInGesture = gesture.size > 0;
    }
    current = next;
    const top = undos.at(-1);
    if (origin !== 'history' && top) {
      if (top.edits === current) {
        undos.pop(); // an edit taken back (a content that failed to load, a slider dragged back): no step
        stepInGesture = false; // … and the gesture's next edit is a step again
      }
      else top.name = describeEdit(top.edits, current);
    }
    changed();
  });

  /** Moves one step from `from` to `to`, putting its snapshot into the store. */
  function move(from, to) {
    const step = from.pop();
    if (!step) return '';
    to.push({ edits: current, name: step.name });
    store.set(patchOf(store.get(), step.edits), 'history');
    current = step.edits; // also when the store found nothing to change
    changed();
    return step.name;
  }

  return {
    undo: () => move(undos, redos),
    redo: () => move(redos, undos),
    begin(reason) {
      if (!gesture.size) stepInGesture = false;
      gesture.add(reason);
    },
    end(reason) {
      gesture.delete(reason);
    },
    get undoName() {
      return undos.at(-1)?.name ?? '';
    },
    get redoName() {
      return redos.at(-1)?.name ?? '';
    },
    get size() {
      return { undo: undos.length, redo: redos.length };
    },
  };
}

const isField = (el) => el?.tagName === 'TEXTAREA' || (el?.tagName === 'INPUT' && !['checkbox', 'button', 'range', 'file'].includes(el.type));

/**
 * Opens a gesture for history while a pointer is down in the page and while a text field has the
 * focus (Enter ends what was typed so far). A pointer's gesture ends after its pointerup has run,
 * so a brush stroke or a contact tag set on pointerup belongs to it.
 */
export function attachGestures(history, win = window) {
  win.addEventListener('pointerdown', () => history.begin('pointer'), true);
  const up = () => setTimeout(() => history.end('pointer'));
  win.addEventListener('pointerup', up, true);
  win.addEventListener('pointercancel', up, true);
  win.addEventListener('focusin', (e) => isField(e.target) && history.begin('typing'));
  win.addEventListener('focusout', (e) => isField(e.target) && history.end('typing'));
  win.addEventListener('keydown', (e) => {
    if (e.key !== 'Enter' || !isField(e.target)) return;
    setTimeout(() => {
      history.end('typing');
      if (document.activeElement === e.target) history.begin('typing');
    });
  }, true);
}
