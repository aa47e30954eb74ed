// The share link: the URL hash is the state, encoded. Writes are spaced (browsers throttle
// replaceState, and playback changes the frame every tick); the frame is rounded.
import { encodeState } from './state.mjs';

const HASH_WRITE_MS = 250;
export const round = (x, digits) => Number(x.toFixed(digits));

/** store, notice: the page's. Returns { write(), schedule(), copy() }. */
export function createShareLink(store, notice) {
  let timer = null;
  let lastWrite = -Infinity;
  function write() {
    clearTimeout(timer);
    timer = null;
    lastWrite = performance.now();
    const s = store.get();
    history.replaceState(null, '', '#' + encodeState({ ...s, frame: round(s.frame, 3) }));
  }
  function schedule() {
    if (timer) return;
    const wait = lastWrite + HASH_WRITE_MS - performance.now();
    if (wait <= 0) write();
    else timer = setTimeout(write, wait);
  }
  /** Writes the link now and copies it to the clipboard (else shows it in the notice). */
  async function copy() {
    write();
    const url = location.href;
    let copied;
    try {
      await navigator.clipboard.writeText(url);
      copied = true;
    } catch {
      const area = Object.assign(document.createElement('textarea'), { value: url });
      document.body.append(area);
      area.select();
      copied = document.execCommand('copy');
      area.remove();
    }
    if (!copied) notice.info(`Copy this link: ${url}`);
    else if (store.get().content.kind === 'local') notice.info('Link copied. It cannot carry the local file: whoever opens it sees the sample.');
    else notice.info('Link copied.');
  }
  return { write, schedule, copy };
}
