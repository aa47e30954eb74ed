// Keys on the pre-roll timeline: a strip of markers over the scrub bar at the Poisson route's key
// frames (neutral, target: 'key'; intermediate shapes: 'via') and the rig route's key poses ('pose').
// A click on a marker calls onPick(marker).
import './preroll.css';

/** parent: the element to add the strip to; scrub: the timeline's range input. Returns { update(markers, frames), setVisible(v) }. */
export function createKeyStrip(parent, scrub, onPick) {
  const el = document.createElement('div');
  el.id = 'preroll-keys';
  el.hidden = true;
  parent.append(el);
  let visible = false;
  let shown = '';
  return {
    /** markers: [{ kind: 'key' | 'via' | 'pose', frame, index, label, selected }]; frames: the timeline's last index (N, or on through a shot). */
    update(markers, frames) {
      const box = scrub.getBoundingClientRect();
      const thumb = 8; // a range input's thumb half-width: frame 0 sits that far in
      const key = JSON.stringify([markers, frames, box.left, box.width]);
      if (key === shown) return;
      shown = key;
      Object.assign(el.style, { left: `${box.left + thumb}px`, width: `${Math.max(0, box.width - 2 * thumb)}px` });
      el.replaceChildren(...markers.map((m) => {
        const b = document.createElement('button');
        b.type = 'button';
        b.dataset.kind = m.kind;
        b.dataset.frame = String(m.frame);
        b.dataset.index = String(m.index);
        b.title = m.label;
        b.className = m.selected ? 'selected' : '';
        b.style.left = `${(100 * m.frame) / Math.max(1, frames)}%`;
        b.addEventListener('click', () => onPick(m));
        return b;
      }));
    },
    setVisible(v) {
      visible = v;
      el.hidden = !visible;
    },
  };
}
