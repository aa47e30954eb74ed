// rigless preroll: a CFX pre-roll from the neutral shape into the shot's first frame by Poisson
// shape interpolation (seed section 5.3), written as an OBJ sequence or one GLB.
import { parseArgs } from '../cli-context.mjs';
import { param } from '../params.mjs';
import { createPreroll, lastStepMismatch, shapeOfAsset } from '../preroll.mjs';
import { rigPreroll } from '../autorig.mjs';
import { argvOf, inputPath, recording, replay, reproducibility } from '../replay.mjs';
import { usdaOfPointCache } from '../usd.mjs';

export const summary = 'pre-roll from a neutral shape into a target by Poisson shape interpolation';
export const usage = `usage: rigless preroll --from NEUTRAL --to TARGET --frames N --out OUT [options]
   or: rigless preroll --replay REPORT.json [--out OUT] [--report R2.json] [--force]

  --from NEUTRAL     the neutral (rest) shape: OBJ, GLB, glTF, FBX or USD (a point cache: its first frame)
  --to TARGET        the shot's first frame, same topology
  --via SHAPE@FRAME  an intermediate shape the sequence passes through at FRAME (repeatable)
  --frames N         pre-roll length: frames 0..N, frame 0 the aligned neutral, N the target
  --out OUT          OUT.glb (frame 0 + one morph target per frame, played by a morph-weight
                     animation at --fps), OUT.usda (a Mesh with time-sampled points and normals,
                     one time code per frame at --fps) or DIR/name.%04d.obj
  --fps F            frames per second of the GLB animation (default 30)
  --method M         poisson (default), linear (blendshape baseline) or rig (auto-rig: skeleton
                     from the neutral, posed by the target, interpolated, skinned; GLB only)
  --keys K           rig: key poses from neutral to target (default 2)
  --align A          auto (rigid Procrustes, default), similarity (with uniform scale), none,
                     or 16 comma-separated numbers: a column-major 4x4 matrix for the neutral
  --path P           consistent (default: rotation paths agree across neighbouring faces)
                     or shortest (each face its own shortest arc, as in the paper)
  --intermediates I  auto (default: a segment whose faces turn near pi gets a proposed
                     intermediate shape, the frame of its largest area deviation fitted rigidly,
                     which the Poisson route then passes through) or none
  --volume V         keep (default: each closed shell's enclosed volume follows the linear
                     interpolation of the keys' volumes) or free (the paper's unconstrained solve)
  --ease E           linear (default) or smooth (ease in and out)
  --hold H           frames held on the neutral at the start (default 0)
  --settle S         the last S frames slow down into the target, which is reached at rest
                     (default 0; not with --shot, which meets the shot moving)
  --end-frame F      number the written frames so that the last one, the target (the shot's
                     first frame), is F: --frames 24 --end-frame 1001 writes name.0977.obj ..
                     name.1001.obj (default: frames 0..N)
  --shot NEXT        the shot's frame after the target (same topology; a USD point cache: its
                     second frame, so --to and --shot may name the same stage): the last frames take on
                     the shot's per-vertex velocity instead of stopping at the target
  --shot-fps F       frames per second of the shot (default --fps)
  --match-frames W   frames before the target over which the velocity is blended in (default ${param('preroll.matchFrames').default})
  --mesh NAME        the mesh to use in each file (default: the first)
  --unit-scale M     metres per file unit for OBJ (default: keep)
  --propose FILE     write the proposed intermediate shape (OBJ) for the first segment with
                     faces rotating near pi
  --report FILE      JSON: per-frame area and volume deviation, the linear baseline, timings, and
                     the inputs' SHA-256, every parameter and the arguments, for --replay
  --replay R.json    re-run the report's pre-roll from the report alone and check every file written
                     has the recorded bytes (--out defaults to the recorded path; with --report and
                     --force only); a missing or changed input is refused unless --force`;

const spec = {
  from: 'string',
  to: 'string',
  via: 'list',
  frames: 'string',
  out: 'string',
  method: 'string',
  align: 'string',
  path: 'string',
  volume: 'string',
  intermediates: 'string',
  fps: 'string',
  ease: 'string',
  hold: 'string',
  settle: 'string',
  'end-frame': 'string',
  mesh: 'string',
  'unit-scale': 'string',
  propose: 'string',
  report: 'string',
  keys: 'string',
  shot: 'string',
  'shot-fps': 'string',
  'match-frames': 'string',
  replay: 'string',
  force: 'boolean',
};

function wholeNumber(ctx, flag, text) {
  const n = Number(text);
  if (text === undefined || text === '' || !Number.isInteger(n)) ctx.fail(`--${flag} must be a whole number, got '${text}'`);
  return n;
}

// The positions and triangles of one mesh of a file, picked by --mesh name or the first; of a
// point cache (a USD mesh with time-sampled points), its first frame, or with `next` its second.
function loadShape(ctx, path, meshName, unitScale, next = false) {
  const asset = ctx.loadAsset(path, { unitScale });
  try {
    const meshes = asset.info.meshes;
    if (meshes.length === 0) ctx.fail(`${path}: the file has no mesh`);
    const index = meshName === undefined ? 0 : meshes.findIndex((m) => m.name === meshName);
    if (index < 0) ctx.fail(`${path}: no mesh named '${meshName}' (has ${meshes.map((m) => `'${m.name}'`).join(', ')})`);
    const s = shapeOfAsset(asset, path, index);
    if (!s.ok) ctx.fail(s.error);
    const cache = asset.info.clips.some((c) => c.name === meshes[index].name) && asset.mesh(index).morphTargets[0]?.name.startsWith('frame_');
    if (next && cache) s.positions = s.positions.map((p, i) => p + asset.mesh(index).morphTargets[0].deltas[i]);
    return s;
  } finally {
    asset.dispose();
  }
}

function parseAlign(ctx, text) {
  if (text === undefined || text === 'auto') return { align: 'auto' };
  if (text === 'none' || text === 'similarity') return { align: text };
  const m = text.split(',').map(Number);
  if (m.length !== 16 || !m.every(Number.isFinite))
    ctx.fail(`--align must be auto, similarity, none or 16 comma-separated numbers, got '${text}'`);
  return { align: 'matrix', matrix: m };
}

// DIR/name.%04d.obj → frame → path.
function framePattern(ctx, out) {
  const m = /%0?(\d*)d/.exec(out);
  if (!m) ctx.fail(`--out ${out}: an OBJ sequence needs a frame pattern such as name.%04d.obj`);
  const width = Number(m[1] || 1);
  return (f) => out.replace(m[0], String(f).padStart(width, '0'));
}

export async function run(argv, ctx) {
  const { positional, flags } = parseArgs(argv, spec);
  if (flags.replay) return replay(ctx, 'preroll', { positional, flags }, run);
  ctx = recording(ctx);
  if (positional.length) ctx.fail(`unexpected argument '${positional[0]}' (rigless preroll --help)`);
  for (const need of ['from', 'to', 'frames', 'out']) if (flags[need] === undefined) ctx.fail(`preroll needs --${need} (rigless preroll --help)`);
  const frames = wholeNumber(ctx, 'frames', flags.frames);
  const hold = flags.hold === undefined ? 0 : wholeNumber(ctx, 'hold', flags.hold);
  const settle = flags.settle === undefined ? 0 : wholeNumber(ctx, 'settle', flags.settle);
  const endFrame = flags['end-frame'] === undefined ? frames : wholeNumber(ctx, 'end-frame', flags['end-frame']);
  if (endFrame < frames) ctx.fail(`--end-frame ${endFrame}: the first of the ${frames + 1} frames would be numbered ${endFrame - frames}; give at least --frames (${frames})`);
  if (settle && flags.shot !== undefined) ctx.fail('--settle brings the pre-roll to rest at the target; --shot meets the shot moving: give one of them');
  const firstNumber = endFrame - frames;
  const method = flags.method ?? 'poisson';
  if (method !== 'poisson' && method !== 'linear' && method !== 'rig') ctx.fail(`--method must be poisson, linear or rig, got '${method}'`);
  const out = flags.out;
  const lower = out.toLowerCase();
  if (!lower.endsWith('.glb') && !lower.endsWith('.obj') && !lower.endsWith('.usda')) ctx.fail(`--out ${out}: write .glb, .usda or DIR/name.%04d.obj`);
  const objFrame = lower.endsWith('.obj') ? framePattern(ctx, out) : null;
  const unitScale = flags['unit-scale'] === undefined ? 0 : Number(flags['unit-scale']);
  const fps = flags.fps === undefined ? 30 : Number(flags.fps);
  if (!(fps > 0 && fps <= 1000)) ctx.fail(`--fps must be a number in (0, 1000], got '${flags.fps}'`);
  if (!(unitScale >= 0)) ctx.fail(`--unit-scale must be a positive number, got '${flags['unit-scale']}'`);

  const neutral = loadShape(ctx, flags.from, flags.mesh, unitScale);
  const target = loadShape(ctx, flags.to, flags.mesh, unitScale);
  if (method === 'rig') {
    if (settle) ctx.fail('--settle is for the Poisson and linear routes; the rig route times its key poses itself');
    return runRig(ctx, flags, neutral, target, frames, hold);
  }
  const via = (flags.via ?? []).map((v) => {
    const at = v.lastIndexOf('@');
    if (at <= 0) ctx.fail(`--via ${v}: expected SHAPE@FRAME`);
    const frame = wholeNumber(ctx, 'via frame', v.slice(at + 1));
    const s = loadShape(ctx, v.slice(0, at), flags.mesh, unitScale);
    return { name: v.slice(0, at), positions: s.positions, triangles: s.triangles, frame };
  });
  const shot = flags.shot === undefined ? null : loadShape(ctx, flags.shot, flags.mesh, unitScale, true);
  const shotFps = flags['shot-fps'] === undefined ? fps : Number(flags['shot-fps']);
  if (!(shotFps > 0 && shotFps <= 1000)) ctx.fail(`--shot-fps must be a number in (0, 1000], got '${flags['shot-fps']}'`);
  const matchFrames = flags['match-frames'] === undefined ? param('preroll.matchFrames').default : wholeNumber(ctx, 'match-frames', flags['match-frames']);

  const options = {
    neutral: neutral.positions,
    triangles: neutral.triangles,
    target: target.positions,
    targetTriangles: target.triangles,
    via,
    frames,
    hold,
    settle,
    ease: flags.ease ?? 'linear',
    path: flags.path ?? 'consistent',
    volume: flags.volume ?? 'keep',
    intermediates: flags.intermediates ?? 'auto',
    ...parseAlign(ctx, flags.align),
    ...(shot && { shotNext: shot.positions, shotNextTriangles: shot.triangles, shotStep: fps / shotFps, matchFrames }),
  };
  const r = createPreroll(ctx.core, options);
  if (!r.ok) ctx.fail(r.error);
  const { preroll } = r;
  try {
    const { info } = preroll;
    ctx.log(`${info.vertices} vertices, ${info.triangles} triangles; factorised in ${(info.factorSeconds * 1000).toFixed(1)} ms`);
    if (shot) ctx.log(`the last ${info.matchFrames} frames take on the velocity of ${flags.shot} (shot at ${shotFps} fps)`);
    for (const n of info.nearPi) {
      const where = Array.from(n.centre, (x) => x.toFixed(3)).join(', ');
      ctx.log(
        `warning: frames ${n.fromFrame}..${n.toFrame}: ${n.nearPiFaces} faces rotate near pi (up to ${n.maxAngleDegrees.toFixed(1)}°)` +
          `${n.longWayFaces ? `, ${n.longWayFaces} carried past pi` : ''} around (${where}); pre-align (--align) or add an ` +
          `intermediate shape (--via SHAPE@FRAME${flags.propose ? '' : ', --propose FILE makes one'})`,
      );
    }
    for (const p of info.proposals)
      ctx.log(
        `frames ${info.givenKeyFrames[p.segment]}..${info.givenKeyFrames[p.segment + 1]}: passing through a proposed intermediate shape ` +
          `at frame ${p.frame} (its area deviation p95 ${p.areaP95Before.toFixed(3)} as interpolated, ${p.areaP95After.toFixed(3)} fitted; --intermediates none leaves it out)`,
      );
    if (flags.propose) {
      if (info.nearPi.length === 0) ctx.log('no faces rotate near pi: no intermediate shape proposed');
      else {
        const segment = info.nearPi[0].segment;
        const p = preroll.propose(segment);
        if (!p.ok) ctx.fail(p.error);
        const bytes = preroll.shapeObj(p.positions, 'proposed');
        if (!bytes.ok) ctx.fail(bytes.error);
        ctx.writeOutput(flags.propose, bytes.bytes);
        ctx.log(
          `wrote ${flags.propose}: a proposed intermediate shape for frame ${p.frame}, area deviation p95 ${p.areaP95Before.toFixed(3)} -> ` +
            `${p.areaP95After.toFixed(3)} by rigid fitting (use --via ${flags.propose}@${p.frame})`,
        );
      }
    }

    const seq = preroll.sequence(method);
    if (!seq.ok) ctx.fail(seq.error);
    for (const c of seq.selfIntersections)
      ctx.log(
        `warning: frame ${c.frame}: ${c.pairs} triangle pairs cross (${c.faces.length} faces around ` +
          `(${Array.from(c.centre, (x) => x.toFixed(3)).join(', ')})); add an intermediate shape (--via) there`,
      );
    if (objFrame) {
      for (let f = 0; f <= frames; f++) {
        const o = preroll.exportObj(f, method, 'preroll');
        if (!o.ok) ctx.fail(`${objFrame(firstNumber + f)}: ${o.error}`);
        ctx.writeOutput(objFrame(firstNumber + f), o.bytes);
      }
      ctx.log(`wrote ${frames + 1} frames ${objFrame(firstNumber)} .. ${objFrame(endFrame)}`);
    } else if (lower.endsWith('.usda')) {
      const u = usdaOfPointCache({ name: 'preroll', positions: seq.positions, triangles: neutral.triangles, frames: frames + 1, fps, start: firstNumber });
      if (!u.ok) ctx.fail(`${out}: ${u.error}`);
      ctx.writeOutput(out, u.bytes);
      ctx.log(`wrote ${out} (${u.bytes.length} bytes, ${frames + 1} time-sampled frames at ${fps} fps, time codes ${firstNumber} .. ${endFrame})`);
    } else {
      const g = preroll.exportGlb(method, 'preroll', fps);
      if (!g.ok) ctx.fail(`${out}: ${g.error}`);
      ctx.writeOutput(out, g.bytes);
      ctx.log(`wrote ${out} (${g.bytes.length} bytes, ${frames} morph targets, animated at ${fps} fps)`);
    }
    ctx.log(
      `${method}: area deviation p95 ${seq.areaP95.toFixed(3)}, volume deviation max ${(seq.volumeDeviationMax * 100).toFixed(1)}%` +
        `, ${(seq.secondsPerFrame * 1000).toFixed(2)} ms per frame`,
    );

    if (flags.report) {
      const baseline = method === 'linear' ? seq : preroll.sequence('linear', { crossings: false });
      const withoutProposals = method === 'poisson' && info.proposals.length ? sequenceWithout(ctx.core, options) : null;
      const summaryOf = (s) => ({ areaP95: s.areaP95, volumeDeviationMax: s.volumeDeviationMax, stepRatio: s.stepRatio });
      const report = {
        method,
        frames,
        hold,
        settle,
        // The numbers the frames 0..N carry (--end-frame): the target, the shot's first frame, is last.
        frameNumbers: { first: firstNumber, last: endFrame },
        keyFrames: info.keyFrames, // the given keys' frames and the proposals'
        givenKeyFrames: info.givenKeyFrames,
        // The intermediate shapes --intermediates auto added: the deviation of that frame as
        // interpolated and as fitted, and the sequence's without them (the gain).
        proposals: info.proposals.map(({ segment, frame, areaP95Before, areaP95After }) => ({ segment, frame, areaP95Before, areaP95After })),
        alignment: Array.from(info.alignment),
        closed: info.closed,
        timings: { factorSeconds: info.factorSeconds, secondsPerFrame: seq.secondsPerFrame },
        summary: summaryOf(seq),
        linearBaseline: summaryOf(baseline),
        ...(withoutProposals && { withoutProposals: { ...summaryOf(withoutProposals), crossingFrames: withoutProposals.selfIntersections.length } }),
        perFrame: seq.measures.map((m, frame) => ({ frame, number: firstNumber + frame, ...m })),
        nearPi: info.nearPi.map((n) => ({ ...n, centre: Array.from(n.centre), faces: Array.from(n.faces) })),
        selfIntersections: seq.selfIntersections.map((c) => ({ ...c, centre: Array.from(c.centre), faces: Array.from(c.faces) })),
        ...(shot && { velocityMatch: { shot: flags.shot, shotFps, frames: info.matchFrames, lastStepMismatch: lastStepMismatch(seq.positions, target.positions, shot.positions, fps / shotFps) } }),
        ...prerollReplay(ctx, flags, method),
      };
      ctx.writeOutput(flags.report, new TextEncoder().encode(`${JSON.stringify(report, null, 2)}\n`));
      ctx.log(`wrote ${flags.report}`);
    }
  } finally {
    preroll.dispose();
  }
  return 0;
}

// The Poisson sequence of the same options without proposed intermediate shapes (the report's gain).
function sequenceWithout(core, options) {
  const r = createPreroll(core, { ...options, intermediates: 'none' });
  if (!r.ok) return null;
  try {
    const s = r.preroll.sequence('poisson', { crossings: true });
    return s.ok ? s : null;
  } finally {
    r.preroll.dispose();
  }
}

// The report's replay section: every flag that shapes the output with its default written out,
// input paths absolute; outputs (--out, --report, --propose) left to the replay.
function prerollReplay(ctx, flags, method) {
  const withPath = (v) => `${inputPath(v.slice(0, v.lastIndexOf('@')))}${v.slice(v.lastIndexOf('@'))}`;
  const values = {
    ...flags,
    from: inputPath(flags.from),
    to: inputPath(flags.to),
    via: flags.via?.map(withPath),
    method,
    hold: flags.hold ?? '0',
    settle: method === 'rig' ? undefined : flags.settle ?? '0',
    align: flags.align ?? 'auto',
    path: flags.path ?? 'consistent',
    volume: method === 'rig' ? undefined : flags.volume ?? 'keep',
    intermediates: method === 'rig' ? undefined : flags.intermediates ?? 'auto',
    fps: flags.fps ?? '30',
    ease: flags.ease ?? 'linear',
    keys: method === 'rig' ? flags.keys ?? '2' : undefined,
    shot: flags.shot === undefined ? undefined : inputPath(flags.shot),
    'shot-fps': flags.shot === undefined ? undefined : flags['shot-fps'] ?? flags.fps ?? '30',
    'match-frames': flags.shot === undefined ? undefined : flags['match-frames'] ?? String(param('preroll.matchFrames').default),
    'unit-scale': flags['unit-scale'] ?? '0',
    out: undefined, report: undefined, propose: undefined, replay: undefined, force: undefined,
  };
  const parameters = {
    method, frames: Number(flags.frames), hold: Number(values.hold), settle: values.settle === undefined ? null : Number(values.settle),
    endFrame: flags['end-frame'] === undefined ? null : Number(flags['end-frame']), ease: values.ease, path: values.path, volume: values.volume ?? null,
    intermediates: values.intermediates ?? null,
    ...parseAlign(ctx, values.align), via: flags.via ?? [], mesh: flags.mesh ?? null, unitScale: Number(values['unit-scale']),
    keys: values.keys === undefined ? null : Number(values.keys), fps: Number(flags.fps ?? 30),
    shot: flags.shot ?? null, shotFps: values.shot ? Number(values['shot-fps']) : null,
    matchFrames: values.shot ? Number(values['match-frames']) : null,
  };
  return reproducibility(ctx, { command: 'preroll', argv: argvOf(spec, values), out: flags.out, parameters, side: [flags.propose] });
}

// --method rig: the auto-rig route, written as a skinned GLB with the pre-roll as its clip.
function runRig(ctx, flags, neutral, target, frames, hold) {
  if (!flags.out.toLowerCase().endsWith('.glb')) ctx.fail(`--out ${flags.out}: --method rig writes a .glb`);
  if (flags.via) ctx.fail('--via is for the Poisson route; the rig route interpolates key poses (--keys)');
  const keys = flags.keys === undefined ? 2 : wholeNumber(ctx, 'keys', flags.keys);
  const r = rigPreroll(ctx.core, { neutral: neutral.positions, triangles: neutral.triangles, target: target.positions, frames, hold, keys });
  if (!r.ok) ctx.fail(r.error);
  try {
    const glb = r.rig.exportGlb(r.poses, { clipName: 'preroll' });
    if (!glb.ok) ctx.fail(`${flags.out}: ${glb.error}`);
    ctx.writeOutput(flags.out, glb.bytes);
    ctx.log(`rig: ${r.rig.jointCount} joints, ${keys} key poses; last frame within ${(r.targetError * 100).toFixed(2)}% of the target's bbox diagonal`);
    ctx.log(`wrote ${flags.out} (${glb.bytes.length} bytes, ${frames + 1} frames)`);
    if (flags.report)
      ctx.writeOutput(flags.report, new TextEncoder().encode(`${JSON.stringify({ method: 'rig', frames, hold, keys, targetError: r.targetError, skeleton: r.rig.toJSON(), ...prerollReplay(ctx, flags, 'rig') }, null, 2)}\n`));
  } finally {
    r.rig.dispose();
  }
  return 0;
}
