// Readable messages in #notice: errors stay until dismissed, infos fade after a while.
const MAX_LINES = 8;
const INFO_MS = 6000;
const SEEN_LINES = 100;

/**
 * el: the #notice element. Returns { error(text), info(text), clear(), seen }: seen lists the last
 * notices shown, { level, text }, faded or dismissed ones included (for the console and the tests).
 */
export function createNotice(el) {
  const list = document.createElement('ul');
  const close = document.createElement('button');
  close.type = 'button';
  close.className = 'notice-close';
  close.title = 'Dismiss';
  close.textContent = '×';
  close.addEventListener('click', clear);
  el.replaceChildren(close, list);
  const seen = [];

  function add(text, level) {
    const li = document.createElement('li');
    li.className = level;
    li.textContent = text;
    list.append(li);
    seen.push({ level, text });
    if (seen.length > SEEN_LINES) seen.shift();
    while (list.children.length > MAX_LINES) (list.querySelector('li.info') ?? list.firstChild).remove(); // errors outlive infos
    el.hidden = false;
    if (level === 'info') setTimeout(() => remove(li), INFO_MS);
  }
  function remove(li) {
    li.remove();
    if (!list.children.length) el.hidden = true;
  }
  function clear() {
    list.replaceChildren();
    el.hidden = true;
  }
  return { error: (text) => add(text, 'error'), info: (text) => add(text, 'info'), clear, seen };
}
