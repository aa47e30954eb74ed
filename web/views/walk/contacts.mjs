// Contact tracks under the timeline: one row per foot joint of the adapt report, its contact
// ranges in green, manual tags outlined (down) or red (up), the current frame as a line. A drag on
// a track adds a manual tag: 'up' when it starts inside a contact (removes it), else 'down'.
const ROW_PX = 14;
const LABEL_PX = 110;

/**
 * The frames where a foot point of an adapt report lands (a range's first frame) or lifts (the
 * frame after its last), within 0 … frames-1, sorted, once each.
 */
export function contactChanges(report, frames) {
  const at = new Set();
  for (const p of report?.points ?? []) for (const [a, b] of p.ranges) for (const f of [a, b + 1]) if (f >= 0 && f < frames) at.add(f);
  return [...at].sort((x, y) => x - y);
}

/** The first of `changes` (sorted) after frame (by > 0) or before it (by < 0), or null. */
export function nextChange(changes, frame, by) {
  const f = Math.round(frame);
  return (by > 0 ? changes.find((c) => c > f) : changes.findLast((c) => c < f)) ?? null;
}

/** Frames [first, last] inside ranges [[a, b], …]? */
const inside = (ranges, f) => ranges.some(([a, b]) => f >= a && f <= b);

/**
 * onTag({ point, first, last, down }) is called when a drag ends.
 * Returns { update(report, frames, tags) } to rebuild the rows and setFrame(frame) to move the marker.
 */
export function createContactTracks(onTag) {
  const root = document.createElement('div');
  root.id = 'contacts';
  Object.assign(root.style, { position: 'absolute', left: '0', right: '0', bottom: '40px', background: 'rgba(32,35,40,0.92)',
    borderTop: '1px solid #333', font: '11px sans-serif', color: '#bbc', userSelect: 'none', zIndex: 4 });
  document.body.append(root);
  let markers = [];
  let frames = 1;
  let drag = null;

  const frameAt = (track, x) => {
    const r = track.getBoundingClientRect();
    return Math.max(0, Math.min(frames - 1, Math.round(((x - r.left) / r.width) * (frames - 1))));
  };
  const span = (track, first, last, css) => {
    const s = document.createElement('div');
    const w = Math.max(1, frames - 1);
    Object.assign(s.style, { position: 'absolute', top: '2px', bottom: '2px', left: `${(first / w) * 100}%`, width: `${(Math.max(0.5, last - first) / w) * 100}%`, ...css });
    track.append(s);
    return s;
  };

  function setFrame(frame) {
    const w = Math.max(1, frames - 1);
    for (const m of markers) m.style.left = `${(Math.min(frame, w) / w) * 100}%`;
  }

  function update(report, frameCount, tags) {
    frames = Math.max(1, frameCount);
    const points = report?.points ?? [];
    root.hidden = !points.length;
    root.replaceChildren();
    markers = points.map((p) => {
      const row = document.createElement('div');
      Object.assign(row.style, { display: 'flex', height: `${ROW_PX}px`, alignItems: 'stretch' });
      const label = document.createElement('span');
      label.textContent = p.name;
      Object.assign(label.style, { width: `${LABEL_PX}px`, padding: '0 6px', overflow: 'hidden', whiteSpace: 'nowrap' });
      const track = document.createElement('div');
      track.className = 'contact-track';
      track.dataset.point = p.name;
      track.dataset.ranges = JSON.stringify(p.ranges);
      Object.assign(track.style, { position: 'relative', flex: '1', marginRight: '12px', background: '#2b2f36', cursor: 'crosshair' });
      for (const [a, b] of p.ranges) span(track, a, b, { background: '#3fae5a' });
      for (const t of tags.filter((t) => t.point === p.name))
        span(track, t.first, t.last, t.down ? { outline: '1px solid #dfe', background: 'rgba(255,255,255,0.15)' } : { background: 'rgba(220,60,60,0.7)' });
      const marker = span(track, 0, 0, { width: '1px', background: '#fff', top: '0', bottom: '0' });
      marker.className = 'frame-marker';
      track.addEventListener('pointerdown', (e) => {
        const f = frameAt(track, e.clientX);
        track.setPointerCapture(e.pointerId);
        drag = { point: p.name, start: f, down: !inside(p.ranges, f), track, preview: span(track, f, f, { background: 'rgba(255,220,80,0.6)' }) };
      });
      track.addEventListener('pointermove', (e) => {
        if (!drag || drag.track !== track) return;
        const f = frameAt(track, e.clientX), w = Math.max(1, frames - 1);
        const a = Math.min(drag.start, f), b = Math.max(drag.start, f);
        Object.assign(drag.preview.style, { left: `${(a / w) * 100}%`, width: `${(Math.max(0.5, b - a) / w) * 100}%` });
      });
      track.addEventListener('pointerup', (e) => {
        if (!drag || drag.track !== track) return;
        const f = frameAt(track, e.clientX);
        const tag = { point: drag.point, first: Math.min(drag.start, f), last: Math.max(drag.start, f), down: drag.down };
        drag = null;
        onTag(tag);
      });
      row.append(label, track);
      root.append(row);
      return marker;
    });
  }
  return { update, setFrame, element: root };
}
