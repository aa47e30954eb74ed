// The page's playback clock: frames advance by fps × speed, wrap when looping, stop at the end.
import { describe, expect, it } from 'vitest';
import { advance, lastFrame } from '../../web/app/timeline.mjs';

const clip = { fps: 30, frames: 121 }; // frames 0 … 120, 4 s

describe('playback clock', () => {
  it('advances by fps × speed × dt', () => {
    expect(advance(10, 0.5, clip, 1, true)).toEqual({ frame: 25, playing: true });
    expect(advance(10, 0.5, clip, 2, true)).toEqual({ frame: 40, playing: true });
    expect(advance(10, 0, clip, 1, true)).toEqual({ frame: 10, playing: true });
  });

  it('wraps past the last frame when looping and stops there otherwise', () => {
    expect(lastFrame(clip)).toBe(120);
    expect(advance(115, 0.5, clip, 1, true).frame).toBeCloseTo(10, 9); // 130 wraps to 10
    expect(advance(115, 0.5, clip, 1, false)).toEqual({ frame: 120, playing: false });
    expect(advance(120, 0, clip, 1, false)).toEqual({ frame: 120, playing: true });
  });

  it('a one-frame clip does not play', () => {
    expect(advance(0, 0.1, { fps: 30, frames: 1 }, 1, true)).toEqual({ frame: 0, playing: false });
    expect(lastFrame(null)).toBe(0);
  });
});
