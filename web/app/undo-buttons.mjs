// The toolbar's Undo and Redo buttons over the page's history (history.mjs): each names the step
// it would take back or do again, and is disabled when there is none.
import { attachGestures, createHistory } from './history.mjs';

/** store, notice: the page's; undoButton, redoButton: the toolbar's. Returns { undo(), redo(), history }. */
export function createUndo(store, notice, undoButton, redoButton) {
  const history = createHistory(store, { changed: show });
  attachGestures(history);
  function show() {
    undoButton.disabled = !history.undoName;
    redoButton.disabled = !history.redoName;
    undoButton.title = history.undoName ? `Undo: ${history.undoName} (Ctrl+Z)` : 'Nothing to undo (Ctrl+Z)';
    redoButton.title = history.redoName ? `Redo: ${history.redoName} (Ctrl+Shift+Z or Ctrl+Y)` : 'Nothing to redo (Ctrl+Shift+Z or Ctrl+Y)';
  }
  const run = (name, done) => name && notice.info(`${done}: ${name}.`);
  const undo = () => run(history.undo(), 'Undone');
  const redo = () => run(history.redo(), 'Redone');
  undoButton.addEventListener('click', undo);
  redoButton.addEventListener('click', redo);
  show();
  return { undo, redo, history };
}
