// Timeline bar (play/pause, scrub, frame counter, fps, loop) and the playback clock (the keys that
// drive it are keymap.mjs's). Controls only write the state; update() shows it.

/** Last frame index of a clip: frames run 0 … frames-1. */
export const lastFrame = (clip) => Math.max(0, (clip?.frames ?? 1) - 1);

/**
 * The number shown for frame index `frame` (fractional while playing) of a clip: the index, shifted
 * by clip.firstLabel (the label of index 0; the pre-roll before a shot counts −N … −1, the shot 0 …).
 */
export const frameLabel = (clip, frame) => Math.floor(frame) + (clip?.firstLabel ?? 0);

/**
 * The frame after `dt` seconds of playback → { frame, playing }.
 * clip: { fps, frames }; speed: playback speed factor; loop wraps, otherwise stops at the end.
 */
export function advance(frame, dt, clip, speed, loop) {
  const last = lastFrame(clip);
  if (last === 0) return { frame: 0, playing: false };
  let next = frame + dt * clip.fps * speed;
  if (next <= last) return { frame: next, playing: true };
  if (!loop) return { frame: last, playing: false };
  next %= last;
  return { frame: next, playing: true };
}

/** root: the #timeline element; store: the app store; clipOf(): the shown clip info or null. */
export function createTimeline(root, store, clipOf) {
  root.innerHTML = `
    <button type="button" id="play" title="Play / pause (space)">▶</button>
    <input type="range" id="scrub" min="0" max="0" step="1" value="0" aria-label="Frame" />
    <span id="frame-counter" title="Frame / last frame (a pre-roll before a shot counts up to the shot's frame 0)">0 / 0</span>
    <span id="fps" title="Clip frame rate"></span>
    <label title="Loop playback"><input type="checkbox" id="loop" /> loop</label>`;
  const play = root.querySelector('#play');
  const scrub = root.querySelector('#scrub');
  const counter = root.querySelector('#frame-counter');
  const fps = root.querySelector('#fps');
  const loop = root.querySelector('#loop');

  /** Shows frame `frame` (clamped to the clip), paused. */
  const seek = (frame) => {
    const clip = clipOf();
    if (clip) store.set({ frame: Math.min(lastFrame(clip), Math.max(0, frame)), playing: false });
  };
  const togglePlay = () => clipOf() && store.set({ playing: !store.get().playing });

  play.addEventListener('click', togglePlay);
  scrub.addEventListener('input', () => store.set({ frame: Number(scrub.value), playing: false }));
  loop.addEventListener('change', () => store.set({ loop: loop.checked }));

  return {
    seek,
    /** `by` frames on from the shown one (rounded), paused. */
    step: (by) => seek(Math.round(store.get().frame) + by),
    togglePlay,
    /** Shows state (frame, playing, loop) for the shown clip. */
    update(state) {
      const clip = clipOf();
      root.classList.toggle('disabled', !clip);
      for (const el of [play, scrub]) el.disabled = !clip;
      const last = lastFrame(clip);
      scrub.max = String(last);
      scrub.value = String(Math.round(state.frame));
      counter.textContent = clip ? `${frameLabel(clip, state.frame)} / ${frameLabel(clip, last)}` : 'no clip';
      scrub.setAttribute('aria-valuetext', clip ? String(frameLabel(clip, state.frame)) : '');
      fps.textContent = clip ? `${+clip.fps.toFixed(3)} fps` : '';
      play.textContent = state.playing && clip ? '❚❚' : '▶';
      play.setAttribute('aria-pressed', String(state.playing && !!clip));
      loop.checked = state.loop;
    },
  };
}
