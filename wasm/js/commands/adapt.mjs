// rigless adapt CLIP --terrain GROUND --out OUT.glb: terrain adaptation and footstep cleanup.
import { parseArgs } from '../cli-context.mjs';
import { describeParams, paramList, parseSetting } from '../params.mjs';
import { adapt, analyse, groundFromAsset, groundFromPreset, placePreset, terrainParams } from '../terrain.mjs';
import { inputPath, recording, replay, reproducibility } from '../replay.mjs';
import { runAgents, usage as agentsUsage } from '../crowd/command.mjs';
import { usdaOfAsset } from '../usd.mjs';

export const summary = 'adapt a walk to a ground (stairs, slopes, meshes) and clean up its footsteps';
export const usage = `usage: rigless adapt CLIP --terrain GROUND --out OUT.glb [--bvh OUT.bvh] [--report REPORT.json]
                    [--set name=value ...] [--tags TAGS.json] [--clip N] [--unit-scale M]
                    [--terrain-up y|z] [--terrain-unit-scale M]

  CLIP            BVH, FBX, GLB, glTF or USD with a walking clip, used where it stands (metres as rigless info says)
  --terrain G     an OBJ, GLB or glTF ground mesh, or a preset laid along the walk 1 m ahead of its start:
                  flat, stairs, stairs-down, slope, slope-down, bumps; options after a colon, e.g.
                  stairs:riser=0.17,tread=0.3,count=10  slope:slopeDegrees=12  bumps:amplitude=0.05,wavelength=1
                  (also ahead=M, extent=M)
  --terrain-up z  the ground file is Z-up (3ds Max, Maya Z-up): turned to +Y up before adapting
  --terrain-unit-scale M
                  metres per unit of the ground file (0.01 for centimetres), applied after --terrain-up;
                  a ground whose shape looks Z-up or in centimetres is warned about, not converted
  --out OUT.glb   the adapted clip on the input's skeleton (and skinned mesh when it had one);
                  OUT.usda writes it as a UsdSkel stage instead
  --bvh OUT.bvh   also write the adapted clip as BVH
  --report R.json contact ranges per foot joint, every parameter, timings and the quality figures,
                  the inputs' SHA-256 and the arguments, for --replay
  --set k=v       a parameter (terrain.speedThreshold=0.4 or speedThreshold=0.4); see below
  --tags T.json   manual contacts: [{ "point": "LeftToeBase" or index, "first": 10, "last": 40, "down": true }]
  --clip N        clip of CLIP to adapt (default 0)

   or: rigless adapt --replay REPORT.json [--out OUT.glb|DIR] [--report R2.json] [--force]
  --replay R.json re-run the report's adaptation from the report alone (its inputs, checked by SHA-256,
                  and every parameter) and check the GLB has the recorded bytes; --out defaults to the
                  recorded path; a missing or changed input is refused unless --force (which needs a new
                  --out); a crowd's DIR/crowd-report.json re-runs the crowd (the AGENTS.json, every clip
                  and the ground checked) and checks every agent GLB (the same bytes on any --workers)

${agentsUsage}

parameters:
${paramList()
  .filter((d) => d.group === 'terrain')
  .map((d) => `  ${describeParams().find((l) => l.startsWith(d.key + ' '))}`)
  .join('\n')}`;

const presetKinds = { flat: {}, stairs: {}, 'stairs-down': { riser: -0.17 }, slope: {}, 'slope-down': { slopeDegrees: -12 }, bumps: {} };

function parsePreset(text, fail) {
  const [name, options = ''] = text.split(':');
  if (!(name in presetKinds)) return null;
  const preset = { kind: name.split('-')[0], ...presetKinds[name] };
  let ahead = 1;
  for (const pair of options.split(',').filter(Boolean)) {
    const [k, v] = pair.split('=');
    const n = Number(v);
    if (!k || !Number.isFinite(n)) fail(`--terrain ${text}: expected name=number options, got '${pair}'`);
    if (k === 'ahead') ahead = n;
    else preset[k] = n;
  }
  return { preset, ahead };
}

function loadTags(ctx, path, points) {
  let tags;
  try {
    tags = JSON.parse(new TextDecoder().decode(ctx.readInput(path)));
  } catch (e) {
    if (e?.constructor?.name === 'CliError') throw e;
    ctx.fail(`${path}: not JSON (${e.message})`);
  }
  if (!Array.isArray(tags)) ctx.fail(`${path}: expected an array of { point, first, last, down }`);
  return tags.map((t, i) => {
    const point = typeof t?.point === 'string' ? points.findIndex((p) => p.name === t.point) : t?.point;
    if (!Number.isInteger(point) || point < 0 || point >= points.length)
      ctx.fail(`${path}: tag ${i}: unknown foot point ${JSON.stringify(t?.point)} (known: ${points.map((p) => p.name).join(', ')})`);
    if (!Number.isInteger(t.first) || !Number.isInteger(t.last) || t.last < t.first)
      ctx.fail(`${path}: tag ${i}: needs integer frames first <= last`);
    return { point, first: t.first, last: t.last, down: t.down !== false };
  });
}

// The report's replay section: every setting written out (all terrain parameters, the placed
// preset, the tags) and the arguments that repeat the run on the same files.
function adaptReplay(ctx, flags, { clipPath, clip, unitScale, params, tags, preset }) {
  const all = Object.entries(terrainParams(params).params).map(([k, v]) => [`terrain.${k}`, v]);
  const terrain = preset ? flags.terrain : inputPath(flags.terrain);
  const argv = [inputPath(clipPath), '--terrain', terrain, ...groundFrameArgs(flags), '--clip', String(clip), '--unit-scale', String(unitScale),
    ...all.flatMap(([k, v]) => ['--set', `${k}=${v}`]), ...(flags.tags ? ['--tags', inputPath(flags.tags)] : [])];
  const parameters = { clip, unitScale, terrain: flags.terrain, preset, tags, params: Object.fromEntries(all) };
  return reproducibility(ctx, { command: 'adapt', argv, out: flags.out, parameters, side: [flags.bvh] });
}

// The ground file's frame flags as given (replayed as given).
const groundFrameArgs = (flags) => [
  ...(flags['terrain-up'] ? ['--terrain-up', flags['terrain-up']] : []),
  ...(flags['terrain-unit-scale'] ? ['--terrain-unit-scale', flags['terrain-unit-scale']] : []),
];

/** --terrain-up and --terrain-unit-scale → { up, unitScale } for groundFromAsset, or null when neither is given. */
function groundFrame(flags, ctx) {
  const up = flags['terrain-up'];
  const scaleText = flags['terrain-unit-scale'];
  if (up === undefined && scaleText === undefined) return null;
  if (up !== undefined && up !== 'y' && up !== 'z') ctx.fail(`--terrain-up must be y or z, got '${up}'`);
  const unitScale = scaleText === undefined ? 1 : Number(scaleText);
  if (!(unitScale > 0) || !Number.isFinite(unitScale)) ctx.fail(`--terrain-unit-scale must be a positive number, got '${scaleText}'`);
  return { up: up ?? 'y', unitScale };
}

/** The flags a single clip and a crowd share: --clip, --unit-scale and --set (terrain parameters). */
function commonOptions(flags, ctx) {
  const clip = flags.clip === undefined ? 0 : Number(flags.clip);
  if (!Number.isInteger(clip) || clip < 0) ctx.fail(`--clip must be a clip index, got '${flags.clip}'`);
  const unitScale = flags['unit-scale'] === undefined ? 0 : Number(flags['unit-scale']);
  if (!(unitScale >= 0)) ctx.fail(`--unit-scale must be a positive number, got '${flags['unit-scale']}'`);
  const params = {};
  for (const s of flags.set ?? []) {
    const key = s.split('=')[0];
    const text = key.includes('.') || !s.includes('=') ? s : `terrain.${s}`;
    const r = parseSetting(text);
    if (!r.ok) ctx.fail(r.error);
    if (!r.key.startsWith('terrain.')) ctx.fail(`--set ${s}: '${r.key}' is not a terrain parameter`);
    params[r.key] = r.value;
  }
  return { clip, unitScale, params };
}

export async function run(argv, ctx) {
  const { positional, flags } = parseArgs(argv, {
    terrain: 'string', out: 'string', bvh: 'string', report: 'string', set: 'list', tags: 'string', clip: 'string', 'unit-scale': 'string',
    agents: 'string', workers: 'string', usd: 'string', 'terrain-up': 'string', 'terrain-unit-scale': 'string',
    replay: 'string', force: 'boolean',
  });
  if (flags.agents && groundFrameArgs(flags).length) ctx.fail('--terrain-up and --terrain-unit-scale are for a single clip, not --agents: convert the ground file first');
  if (flags.agents) return runAgents(positional, flags, ctx, { parsePreset, commonOptions });
  if (flags.replay) return replay(ctx, 'adapt', { positional, flags }, run);
  ctx = recording(ctx);
  if (positional.length !== 1) ctx.fail('adapt needs one CLIP (rigless adapt --help)');
  if (!flags.terrain) ctx.fail('adapt needs --terrain GROUND (a mesh file or a preset: flat, stairs, slope, bumps)');
  if (!flags.out) ctx.fail('adapt needs --out OUT.glb');
  const usd = flags.out.toLowerCase().endsWith('.usda');
  if (!flags.out.toLowerCase().endsWith('.glb') && !usd) ctx.fail(`--out ${flags.out}: the adapted clip is written as .glb or .usda`);
  if (flags.bvh && !flags.bvh.toLowerCase().endsWith('.bvh')) ctx.fail(`--bvh ${flags.bvh}: expected a .bvh path`);
  const { clip, unitScale, params } = commonOptions(flags, ctx);
  const frame = groundFrame(flags, ctx);
  if (frame && parsePreset(flags.terrain, ctx.fail)) ctx.fail(`--terrain-up and --terrain-unit-scale convert a ground file, not the preset '${flags.terrain}'`);

  const { core } = ctx;
  const [clipPath] = positional;
  const input = ctx.loadAsset(clipPath, { unitScale });
  let ground = null;
  let result = null;
  try {
    const clips = input.info.clips;
    if (clips.length === 0) ctx.fail(`${clipPath}: has no animation to adapt`);
    if (clip >= clips.length) ctx.fail(`${clipPath} has ${clips.length} clip(s); --clip ${clip} does not exist`);
    const t0 = performance.now();
    const an = analyse(core, input, { clip, params });
    if (!an.ok) ctx.fail(`${clipPath}: ${an.error}`);
    const preset = parsePreset(flags.terrain, ctx.fail);
    let g;
    let placed = null;
    if (preset) {
      placed = placePreset(core, input, preset.preset, { clip, ahead: preset.ahead, params });
      if (!placed.ok) ctx.fail(`--terrain ${flags.terrain}: ${placed.error}`);
      g = groundFromPreset(core, placed.preset);
    } else {
      const mesh = ctx.loadAsset(flags.terrain);
      try {
        g = groundFromAsset(core, mesh, flags.terrain, frame);
        if (g.ok && g.conversion) ctx.log(`note: ground ${flags.terrain} ${g.conversion}`);
      } finally {
        mesh.dispose();
      }
    }
    if (!g.ok) ctx.fail(g.error);
    ground = g.ground;
    const tags = flags.tags ? loadTags(ctx, flags.tags, an.points) : [];
    result = adapt(core, input, ground, { clip, params, tags });
    if (!result.ok) ctx.fail(`${clipPath}: ${result.error}`);
    const glb = usd ? usdaOfAsset(result.asset, 0) : result.asset.export('glb', 0);
    if (!glb.ok) ctx.fail(`${flags.out}: ${glb.error}`);
    for (const note of glb.notes ?? []) ctx.log(`note: ${note}`);
    ctx.writeOutput(flags.out, glb.bytes);
    ctx.log(`wrote ${flags.out} (${glb.bytes.length} bytes)`);
    if (flags.bvh) {
      const bvh = result.asset.export('bvh', 0);
      if (!bvh.ok) ctx.fail(`${flags.bvh}: ${bvh.error}`);
      ctx.writeOutput(flags.bvh, bvh.bytes);
      ctx.log(`wrote ${flags.bvh} (${bvh.bytes.length} bytes)`);
    }
    const r = result.report;
    for (const p of r.problems) ctx.log(`note: ${p}`);
    const m = r.metrics;
    ctx.log(
      `adapted ${clips[clip].frames} frames over ${flags.terrain} (${ground.triangleCount} triangles): ` +
        `sink ${(m.maxSink * 100).toFixed(2)} cm, contact error ${(m.maxContactError * 100).toFixed(2)} cm, ` +
        `drift ${(m.maxDrift * 1000).toFixed(1)} mm, root accel ${(m.rootAccelOutput * 100).toFixed(2)} cm/frame² ` +
        `(input ${(m.rootAccelInput * 100).toFixed(2)}), crouch ${(m.crouchMedian * 100).toFixed(1)} cm median / ` +
        `${(m.crouchP95 * 100).toFixed(1)} cm p95, knee flexion ${m.kneeFlexionInputMedian.toFixed(0)}° -> ` +
        `${m.kneeFlexionOutputMedian.toFixed(0)}° median (max ${m.kneeFlexionOutputMax.toFixed(0)}°)`,
    );
    for (const n of r.notes.filter((n) => n.startsWith('warning:'))) ctx.log(n);
    if (flags.report) {
      const report = {
        clip: clipPath,
        terrain: flags.terrain,
        frames: clips[clip].frames,
        fps: clips[clip].fps,
        firstFrame: r.firstFrame,
        captureFloor: r.floor,
        hip: r.hip,
        forwardVelocity: r.forwardVelocity,
        legs: r.legs,
        contacts: r.points.map((p) => ({ joint: p.name, role: p.role, derived: p.derived, clearance: p.clearance, ranges: p.ranges })),
        params: Object.fromEntries(Object.entries(r.params).map(([k, v]) => [`terrain.${k}`, v])),
        timingsMs: { ...r.timings, totalMs: performance.now() - t0 },
        quality: m,
        notes: [...(g.conversion ? [`ground ${flags.terrain} ${g.conversion}`] : []), ...r.notes, ...r.problems],
        ...adaptReplay(ctx, flags, { clipPath, clip, unitScale, params, tags, preset: placed?.preset ?? null }),
      };
      ctx.writeOutput(flags.report, new TextEncoder().encode(JSON.stringify(report, null, 2) + '\n'));
      ctx.log(`wrote ${flags.report}`);
    }
  } finally {
    result?.asset?.dispose();
    ground?.dispose();
    input.dispose();
  }
  return 0;
}
