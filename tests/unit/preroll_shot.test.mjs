// The pre-roll view's shot (web/views/preroll/shot.mjs) and the timeline's frame labels: the
// mannequin's walk as the sample's shot, shots from a skinned GLB, a morph-target GLB and an OBJ
// sequence (natural name order), and every refusal (another topology, one OBJ, mixed files) keeping
// the loaded shot; a shot URL's files (one, or a name.%04d.obj pattern's) and which state takes a shot
// by URL; the frame a new N keeps on the timeline.
import { describe, expect, it } from 'vitest';
import { loadCore } from '../../wasm/js/core.mjs';
import { skinAssetMesh } from '../../wasm/js/autorig.mjs';
import { createPreroll, lastStepMismatch, makeTube } from '../../wasm/js/preroll.mjs';
import { frameLabel } from '../../web/app/timeline.mjs';
import { keptFrame, loadShot, loadedShot, shotKey, shotOf, shotUrls, topologyProblem, velocityMatch } from '../../web/views/preroll/shot.mjs';
import { bboxDiagonal, maxDistance } from './geometry.mjs';

const core = await loadCore();
const params = (shot, shape) => ({ 'preroll.shot': shot, 'preroll.shape': shape });

const walk = core.sample('walk');
const walkClip = walk.asset.info.clips[0];
const walkMesh = walk.asset.mesh(0);
const walkFrame = (f) => skinAssetMesh(core, walk.asset, 0, 0, f).positions;
const mannequin = { neutral: walkMesh.positions, triangles: walkMesh.indices };

const tube = makeTube(core, { bend: 60 });
const tubeShapes = { neutral: tube.positions, triangles: tube.triangles };
const N = 6;
const made = createPreroll(core, { neutral: tube.positions, triangles: tube.triangles, target: tube.target, frames: N, align: 'none' });
if (!made.ok) throw new Error(made.error);
const tubePreroll = made.preroll;
const tubeFrames = Array.from({ length: N + 1 }, (_, f) => tubePreroll.frame(f).positions);
const obj = (f, name) => ({ name, bytes: tubePreroll.exportObj(f, 'poisson', `f${f}`).bytes });

describe('timeline frame labels', () => {
  it('count from the clip\'s firstLabel: a pre-roll of N before a shot runs -N .. -1, 0 at the shot\'s first frame', () => {
    const clip = { fps: 30, frames: 24 + 121, firstLabel: -24 };
    expect(frameLabel(clip, 0)).toBe(-24);
    expect(frameLabel(clip, 23)).toBe(-1);
    expect(frameLabel(clip, 24)).toBe(0);
    expect(frameLabel(clip, 30.7)).toBe(6); // playing: the frame on screen
    expect(frameLabel(clip, 144)).toBe(120);
    // A clip without one (the walk view's, a pre-roll without a shot) shows its index.
    expect(frameLabel({ fps: 30, frames: 121 }, 40.2)).toBe(40);
    expect(frameLabel(null, 3)).toBe(3);
  });
});

describe('changing N before a shot', () => {
  it('a shot frame keeps its label (the same shot frame stays shown), a pre-roll frame its index up to the target', () => {
    const clip = (n) => ({ fps: 30, frames: n + 121, firstLabel: -n });
    for (const [from, to] of [[24, 12], [12, 40], [2, 240]])
      for (let frame = from; frame <= from + 120; frame += 7) {
        const kept = keptFrame(frame, from, to);
        expect(frameLabel(clip(to), kept)).toBe(frameLabel(clip(from), frame));
        expect(kept).toBeLessThanOrEqual(to + 120); // still on the timeline
      }
    expect(keptFrame(24, 24, 12)).toBe(12); // the target (the shot's frame 0) stays the target
    expect(keptFrame(30.5, 24, 12)).toBe(18.5); // playing: the frame on screen
    expect(keptFrame(5, 24, 12)).toBe(5); // the pre-roll's own frames keep their index …
    expect(keptFrame(20, 24, 12)).toBe(12); // … at most the new target
  });
});

describe('the sample\'s shot', () => {
  it('the mannequin\'s is its walk: every clip frame skinned, frame 0 the mannequin sample\'s target', () => {
    const r = shotOf(core, params('sample', 'mannequin'), '');
    expect(r.ok).toBe(true);
    expect(r.shot.frames.length).toBe(walkClip.frames);
    expect(r.shot.fps).toBe(walkClip.fps);
    expect(topologyProblem(r.shot, mannequin)).toBe('');
    for (const f of [0, 1, 60, walkClip.frames - 1]) expect(maxDistance(r.shot.frames[f], walkFrame(f))).toBe(0);
    // The walk moves: its first step is not still.
    expect(maxDistance(r.shot.frames[1], r.shot.frames[0])).toBeGreaterThan(1e-3);
  });
  it('the tube and "none" have no shot; a file shot a link names but this page has not loaded is an error naming it', () => {
    expect(shotOf(core, params('sample', 'tube'), '')).toEqual({ ok: true, shot: null });
    expect(shotOf(core, params('none', 'mannequin'), '')).toEqual({ ok: true, shot: null });
    if (!loadedShot.shot) {
      const r = shotOf(core, params('file', 'tube'), 'run.glb');
      expect(r.ok).toBe(false);
      expect(r.error).toMatch(/run\.glb.*load it again/);
    }
    expect(shotKey(params('sample', 'tube'))).not.toBe(shotKey(params('sample', 'mannequin')));
  });
});

describe('a shot from files', () => {
  it('a skinned GLB (the walk exported) gives the walk\'s frames', () => {
    const glb = walk.asset.export('glb');
    expect(glb.ok).toBe(true);
    const r = loadShot(core, [{ name: 'walk.glb', bytes: glb.bytes }], mannequin);
    expect(r.ok, r.error).toBe(true);
    expect(r.shot.frames.length).toBe(walkClip.frames);
    expect(r.shot.fps).toBeCloseTo(walkClip.fps, 4);
    const diag = bboxDiagonal(walkFrame(0));
    for (const f of [0, 1, 77]) expect(maxDistance(r.shot.frames[f], walkFrame(f))).toBeLessThan(1e-5 * diag);
    expect(loadedShot.shot).toBe(r.shot);
  });

  it('a morph-target GLB (the pre-roll\'s own export) gives its frames, base + weighted targets', () => {
    const glb = tubePreroll.exportGlb('poisson', 'preroll', 24);
    const r = loadShot(core, [{ name: 'tube.glb', bytes: glb.bytes }], tubeShapes);
    expect(r.ok, r.error).toBe(true);
    expect(r.shot.frames.length).toBe(N + 1);
    expect(r.shot.fps).toBeCloseTo(24, 4);
    const diag = bboxDiagonal(tube.target);
    for (let f = 0; f <= N; f++) expect(maxDistance(r.shot.frames[f], tubeFrames[f])).toBeLessThan(1e-5 * diag);
  });

  it('an OBJ sequence, in natural name order (s.2 before s.10), with no rate of its own', () => {
    const names = ['s.1.obj', 's.2.obj', 's.10.obj']; // frames 0, 1, 2 of the tube pre-roll
    const files = [obj(2, names[2]), obj(0, names[0]), obj(1, names[1])];
    const r = loadShot(core, files, tubeShapes);
    expect(r.ok, r.error).toBe(true);
    expect(r.shot.fps).toBeNull();
    expect(r.shot.name).toBe('s.1.obj … s.10.obj (3 files)');
    const diag = bboxDiagonal(tube.target);
    r.shot.frames.forEach((p, f) => expect(maxDistance(p, tubeFrames[f])).toBeLessThan(1e-5 * diag));
  });

  it('refuses another topology, one OBJ alone, GLB and OBJ mixed, a sequence frame of another mesh: the loaded shot stays', () => {
    const before = { shot: loadedShot.shot, version: loadedShot.version };
    const glb = walk.asset.export('glb');
    const other = loadShot(core, [{ name: 'walk.glb', bytes: glb.bytes }], tubeShapes);
    expect(other.ok).toBe(false);
    expect(other.error).toMatch(/walk\.glb has 6002 vertices and 12000 triangles.*have 1538 and 3072.*target's topology/);
    expect(loadShot(core, [obj(0, 'one.obj')], tubeShapes).error).toMatch(/one\.obj is one frame/);
    expect(loadShot(core, [obj(0, 'a.obj'), { name: 'b.glb', bytes: glb.bytes }], tubeShapes).error).toMatch(/OBJ sequence/);
    const small = makeTube(core, { segments: 8, rings: 8 });
    const odd = { name: 'b.obj', bytes: createPreroll(core, { neutral: small.positions, triangles: small.triangles, target: small.target, frames: 2 }).preroll.exportObj(0).bytes };
    expect(loadShot(core, [obj(0, 'a.obj'), odd], tubeShapes).error).toMatch(/b\.obj \(frame 1 of the sequence\).*shares one topology/);
    const still = core.loadAsset(tubePreroll.exportObj(0).bytes, 'still.obj').asset.export('glb');
    expect(loadShot(core, [{ name: 'still.glb', bytes: still.bytes }], tubeShapes).error).toMatch(/still\.glb: no animation/);
    expect(loadedShot).toEqual(before);
  });
});

describe('a shot by URL', () => {
  it('a URL is one file; a printf-style pattern gives frames 0 .. count-1', () => {
    expect(shotUrls('https://example.org/run.glb?v=1', 0)).toEqual(['https://example.org/run.glb?v=1']);
    expect(shotUrls('/shots/bend.%04d.obj', 3)).toEqual(['/shots/bend.0000.obj', '/shots/bend.0001.obj', '/shots/bend.0002.obj']);
    expect(shotUrls('b%d.obj?x=%25', 11).slice(9)).toEqual(['b9.obj?x=%25', 'b10.obj?x=%25']);
  });
  it('a state by URL takes only the shot fetched from there; a local file\'s state no URL shot', () => {
    const glb = walk.asset.export('glb');
    const url = 'https://example.org/walk.glb';
    const before = shotOf(core, params('file', 'mannequin'), '', url);
    expect(before).toEqual({ ok: false, error: `${url} is not loaded yet` });
    const key = shotKey(params('file', 'mannequin'), url);
    const r = loadShot(core, [{ name: 'walk.glb', bytes: glb.bytes }], mannequin, url);
    expect(r.ok, r.error).toBe(true);
    expect(r.shot.url).toBe(url);
    expect(shotKey(params('file', 'mannequin'), url)).not.toBe(key); // loaded: a rebuild
    expect(shotKey(params('file', 'mannequin'), url)).not.toBe(shotKey(params('file', 'mannequin'), ''));
    expect(shotOf(core, params('file', 'mannequin'), '', url).shot).toBe(r.shot);
    expect(shotOf(core, params('file', 'mannequin'), '', 'https://example.org/other.glb').ok).toBe(false);
    expect(shotOf(core, params('file', 'mannequin'), 'walk.glb', '').error).toMatch(/walk\.glb.*a link cannot carry files, load it again/);
  });
});

describe('the last-step mismatch figure', () => {
  it('is 0 for a sequence whose last step is the shot\'s first, 1 for a stop', () => {
    const target = Float32Array.from([0, 0, 0, 1, 0, 0]);
    const next = Float32Array.from([0.1, 0, 0, 1, 0.2, 0]);
    const moving = Float32Array.from([-0.1, 0, 0, 1, -0.2, 0, ...target]); // frames N-1, N
    const stopped = Float32Array.from([...target, ...target]);
    expect(lastStepMismatch(moving, target, next, 1)).toBeCloseTo(0, 6);
    expect(lastStepMismatch(stopped, target, next, 1)).toBeCloseTo(1, 6);
    // At half the shot's rate a pre-roll step is two shot steps.
    expect(lastStepMismatch(moving, target, next, 2)).toBeCloseTo(0.5, 6);
  });
});

describe('the velocity match the page asks for', () => {
  const p = (extra) => ({ 'preroll.frames': 24, 'preroll.hold': 0, 'preroll.match': true, 'preroll.matchFrames': 8, ...extra });
  const shot = { frames: [tube.target, makeTube(core, { bend: 64 }).target] };
  // The core's own window for the same inputs (it shortens matchFrames the same way).
  function coreWindow(params, via) {
    const r = createPreroll(core, {
      neutral: tube.positions, triangles: tube.triangles, target: tube.target, frames: params['preroll.frames'], hold: params['preroll.hold'], align: 'none',
      via: via.map((v) => ({ name: 'mid', positions: makeTube(core, { bend: 30 }).target, frame: v.frame })),
      shotNext: shot.frames[1], matchFrames: velocityMatch(params, via, shot).frames,
    });
    if (!r.ok) throw new Error(r.error);
    const w = r.preroll.info.matchFrames;
    r.preroll.dispose();
    return w;
  }

  it('is the matchFrames window, shortened after a hold or a late intermediate shape as the core does', () => {
    expect(velocityMatch(p(), [], null)).toBeNull();
    expect(velocityMatch(p(), [], shot)).toMatchObject({ on: true, frames: 8, why: '', next: shot.frames[1] });
    for (const [params, via, frames] of [[p({ 'preroll.hold': 20 }), [], 4], [p(), [{ frame: 19 }], 5], [p({ 'preroll.matchFrames': 3 }), [{ frame: 10 }], 3]]) {
      expect(velocityMatch(params, via, shot).frames).toBe(frames);
      expect(coreWindow(params, via)).toBe(frames);
    }
  });
  it('is off when switched off or when fewer than 2 frames are left before the target, saying why', () => {
    expect(velocityMatch(p({ 'preroll.match': false }), [], shot)).toMatchObject({ on: false, frames: 0, why: 'switched off' });
    expect(velocityMatch(p({ 'preroll.hold': 23 }), [], shot)).toMatchObject({ on: false, why: 'only 1 frame between the last key (frame 23) and the target' });
    expect(velocityMatch(p(), [{ frame: 23 }], shot).on).toBe(false);
  });
});
