// What the page exposes for the console and the browser tests: window.rigless (the store and the
// scene) and window.__rigless (the results in numbers, kept to what the tests read). The page
// itself never reads them.

/** store, view, core, notice: the page's; walk, preroll, crowd: its views; undo: createUndo's. */
export function exposeTestHooks({ store, view, core, notice, walk, preroll, crowd, undo }) {
  window.rigless = { store, view };
  const hooks = {
    get pending() { return walk.pending; },
    /** Files the page's own core has read (a clip file once, for its view; adapted results none). */
    get filesRead() { return core.filesRead; },
    /** The undo history's depth: { undo, redo } steps. */
    get history() { return undo.history.size; },
    /** Every notice shown so far, { level, text }: infos fade from the page after a few seconds. */
    get notices() { return notice.seen.slice(); },
    /** The shown pre-roll frame's deviation numbers (see web/views/preroll/view.mjs), or null. */
    get preroll() { return preroll.numbers; },
    /** The crowd run (web/views/crowd/mode.mjs: progress, agents, instances), or null. */
    get crowd() { return crowd.numbers; },
    /** World joint j of crowd agent i at clip frame f, or null. */
    crowdJoint: (i, f, j) => crowd.joint(i, f, j),
  };
  // The walk view's: adapts, adaptedIn, worker, metrics, ranges, groundVertices, display, rootY(frame).
  window.__rigless = Object.defineProperties(hooks, Object.getOwnPropertyDescriptors(walk.probe));
}
