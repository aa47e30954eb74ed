// Holds the one app state. Views write it with set(); subscribers apply it. No other module keeps
// a copy of anything in the state.

/** initial: a valid state (see state.mjs). */
export function createStore(initial) {
  let state = initial;
  const listeners = [];
  return {
    get: () => state,
    /** Shallow-merges patch (params merge key by key); calls subscribers with the changed keys. */
    set(patch, origin = 'user') {
      const next = { ...state, ...patch };
      if (patch.params) next.params = { ...state.params, ...patch.params };
      const changed = Object.keys(patch).filter((k) => JSON.stringify(next[k]) !== JSON.stringify(state[k]));
      if (!changed.length) return;
      state = next;
      for (const fn of listeners) fn(state, new Set(changed), origin);
    },
    subscribe(fn) {
      listeners.push(fn);
    },
  };
}
