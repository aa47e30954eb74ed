// The page's keys: one table that both runs them and is shown by `?`. No key fires while the user
// types in a field (the browser's own editing keys, its undo included, stay the field's).

/** A text field: keys typed there are text, not shortcuts. */
export const isTyping = (el) => el?.isContentEditable || el?.tagName === 'TEXTAREA' ||
  (el?.tagName === 'INPUT' && !['checkbox', 'range', 'button', 'radio', 'file'].includes(el.type));

/**
 * The key table for actions { togglePlay, step(by), jump(by), first, last, original, adapted, ghost,
 * markers, trails, compare, frame, undo, redo, help, close }: [{ keys (as shown), what, match(e), run(e) }].
 * match reads e.key (the character typed, so a layout's own letters count) and the modifiers.
 */
export function keyTable(a) {
  const plain = (e) => !e.ctrlKey && !e.metaKey && !e.altKey;
  const command = (e) => (e.ctrlKey || e.metaKey) && !e.altKey;
  const letter = (c) => (e) => plain(e) && e.key.toLowerCase() === c && !e.shiftKey;
  return [
    { keys: 'Space', what: 'play / pause', match: (e) => plain(e) && e.code === 'Space', run: (e) => !e.repeat && a.togglePlay() },
    { keys: '← / →', what: 'step one frame back / on', match: (e) => plain(e) && !e.shiftKey && ['ArrowLeft', 'ArrowRight'].includes(e.key), run: (e) => a.step(e.key === 'ArrowLeft' ? -1 : 1) },
    { keys: 'Shift+← / Shift+→', what: 'previous / next contact change (a foot lands or lifts; in the pre-roll, key shape)', match: (e) => plain(e) && e.shiftKey && ['ArrowLeft', 'ArrowRight'].includes(e.key), run: (e) => a.jump(e.key === 'ArrowLeft' ? -1 : 1) },
    { keys: 'Home / End', what: 'first / last frame', match: (e) => plain(e) && ['Home', 'End'].includes(e.key), run: (e) => (e.key === 'Home' ? a.first() : a.last()) },
    { keys: 'O', what: 'show the original clip', match: letter('o'), run: () => a.original() },
    { keys: 'A', what: 'show the adapted clip', match: letter('a'), run: () => a.adapted() },
    { keys: 'G', what: 'ghost of the original on / off', match: letter('g'), run: () => a.ghost() },
    { keys: 'M', what: 'contact markers on / off', match: letter('m'), run: () => a.markers() },
    { keys: 'T', what: 'ankle trails on / off', match: letter('t'), run: () => a.trails() },
    { keys: 'C', what: 'compare: original | adapted side by side on / off', match: letter('c'), run: () => a.compare() },
    { keys: 'F', what: 'frame the character', match: letter('f'), run: () => a.frame() },
    { keys: 'Ctrl+Z (⌘Z)', what: 'undo', match: (e) => command(e) && !e.shiftKey && e.key.toLowerCase() === 'z', run: () => a.undo() },
    { keys: 'Ctrl+Shift+Z (⌘⇧Z), Ctrl+Y', what: 'redo', match: (e) => command(e) && ((e.shiftKey && e.key.toLowerCase() === 'z') || (!e.shiftKey && e.key.toLowerCase() === 'y')), run: () => a.redo() },
    { keys: '?', what: 'this list of keys', match: (e) => !e.ctrlKey && !e.metaKey && e.key === '?', run: () => a.help() },
    { keys: 'Esc', what: 'close this list', match: (e) => e.key === 'Escape', run: () => a.close() },
  ];
}

/**
 * Listens for the keys of keyTable(actions) on win (capture phase: lil-gui stops key events inside
 * its controls). Returns { table, panel, toggle() } (panel: the `?` list's element, appended to document.body).
 */
export function attachKeymap(actions, win = window) {
  const panel = document.createElement('div');
  panel.id = 'keymap';
  panel.hidden = true;
  panel.setAttribute('role', 'dialog');
  panel.setAttribute('aria-label', 'Keys');
  const toggle = () => (panel.hidden = !panel.hidden);
  const table = keyTable({
    ...actions,
    help: toggle,
    close: () => (panel.hidden = true),
  });
  const rows = table.map((k) => `<tr><th><kbd>${k.keys}</kbd></th><td>${k.what}</td></tr>`).join('');
  panel.innerHTML = `<h2>Keys</h2><table>${rows}</table><p>Keys do nothing while you type in a field.</p>`;
  panel.addEventListener('click', () => (panel.hidden = true));
  document.body.append(panel);

  win.addEventListener('keydown', (e) => {
    if (isTyping(e.target)) return;
    const k = table.find((t) => t.match(e));
    if (!k) return;
    e.preventDefault(); // no page scroll, no click on a focused button, no browser shortcut
    k.run(e);
  }, true);
  // A space released over a focused button would click it.
  win.addEventListener('keyup', (e) => e.code === 'Space' && !isTyping(e.target) && e.preventDefault(), true);
  return { table, panel, toggle };
}
