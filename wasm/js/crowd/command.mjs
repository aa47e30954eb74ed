// `rigless adapt --agents AGENTS.json --terrain GROUND --out DIR`: a crowd, each agent's clip
// placed (place.mjs), adapted over the one ground on a worker pool (pool.mjs), one GLB per agent
// in DIR and a report that `rigless adapt --replay` repeats (replay.mjs): every input's SHA-256 (the
// AGENTS.json, each clip file, a ground mesh), every parameter written out, and each GLB's SHA-256.
// The bytes do not depend on --workers (each agent is adapted alone), so the replay leaves it out.
// Called by commands/adapt.mjs, which owns the flags.
import { readFileSync } from 'node:fs';
import { join, resolve } from 'node:path';
import { inputPath, recording, reproducibility } from '../replay.mjs';
import { terrainParams } from '../terrain.mjs';
import { parseAgents } from './agents.mjs';
import { defaultWorkers, runCrowd } from './pool.mjs';
import { usdaOfCrowd } from '../usd.mjs';

export const usage = `   or: rigless adapt --agents AGENTS.json --terrain GROUND --out DIR [--workers N] [--report R.json]
                    [--usd CROWD.usda] [--set name=value ...] [--clip N] [--unit-scale M]
  --agents A.json a crowd: [{ "clip": PATH, "position": [x, z], "heading": DEG, "offset": F, "frames": N }];
                  each clip's start (its hip over the ground at the first frame) goes to position, its walk
                  turns to heading (0 = +Z, 90 = +X), and it holds its first pose for offset frames before it
                  moves; frames (optional) sets the output length (default: the clip's frames + offset).
                  Clip paths are relative to A.json. DIR gets agent-0000.glb ... and crowd-report.json
                  (or --report; rigless adapt --replay takes it); a preset GROUND lies at the origin along +Z.
                  Exit 1 if any agent failed.
  --workers N     worker threads, one WASM core each (default: the cores available, ${defaultWorkers()} here)
  --usd C.usda    also the whole crowd as one USD stage: a UsdSkel SkelRoot per adapted agent`;

/** flags: as commands/adapt.mjs parsed them; parsePreset, commonOptions: its parsers of --terrain and of --clip/--unit-scale/--set. */
export async function runAgents(positional, flags, ctx, { parsePreset, commonOptions }) {
  ctx = recording(ctx);
  if (positional.length) ctx.fail(`adapt --agents takes no CLIP (got '${positional[0]}'): the clips are in ${flags.agents}`);
  if (!flags.terrain) ctx.fail('adapt needs --terrain GROUND (a mesh file or a preset: flat, stairs, slope, bumps)');
  if (!flags.out) ctx.fail('adapt --agents needs --out DIR');
  for (const f of ['bvh', 'tags']) if (flags[f] !== undefined) ctx.fail(`--${f} is not available with --agents`);
  if (flags.usd !== undefined && !flags.usd.toLowerCase().endsWith('.usda')) ctx.fail(`--usd ${flags.usd}: expected a .usda path`);
  const workers = flags.workers === undefined ? defaultWorkers() : Number(flags.workers);
  if (!Number.isInteger(workers) || workers < 1 || workers > 256) ctx.fail(`--workers must be a whole number in 1..256, got '${flags.workers}'`);
  const { clip, unitScale, params } = commonOptions(flags, ctx);
  const all = Object.fromEntries(Object.entries(terrainParams(params).params).map(([k, v]) => [`terrain.${k}`, v]));

  const agentsBytes = ctx.readInput(flags.agents);
  const parsed = parseAgents(new TextDecoder().decode(agentsBytes), flags.agents);
  if (!parsed.ok) ctx.fail(parsed.error);
  const { agents } = parsed;

  // Every distinct clip is read (and recorded) and parsed here once, so a bad one stops the run before any work.
  const maxFrames = ctx.core.limits().frames;
  const checked = new Set();
  for (const a of agents) {
    if (checked.has(a.path)) continue;
    checked.add(a.path);
    const where = `${flags.agents}: agent ${a.index}: clip ${a.clip}`;
    let asset;
    try {
      asset = ctx.loadAsset(a.path, { unitScale });
    } catch (e) {
      ctx.fail(`${where}: ${e.message}`);
    }
    const clips = asset.info.clips;
    asset.dispose();
    if (clip >= clips.length) ctx.fail(`${where}: has ${clips.length} clip(s); --clip ${clip} does not exist`);
    const frames = clips[clip].frames;
    for (const b of agents)
      if (b.path === a.path && (b.frames < 0 ? frames + b.offset : b.frames) > maxFrames)
        ctx.fail(`${flags.agents}: agent ${b.index}: ${frames + b.offset} frames is over the limit of ${maxFrames}`);
  }

  const preset = parsePreset(flags.terrain, ctx.fail);
  const ground = preset ? { preset: { ...preset.preset, origin: [0, 0, 0], heading: 0 } } : { path: resolve(flags.terrain) };
  if (!preset) ctx.readInput(flags.terrain); // a missing ground fails here, by name
  const outDir = resolve(flags.out);
  let run;
  try {
    run = await runCrowd({ agents, ground, params: all, clip, unitScale, outDir, workers });
  } catch (e) {
    ctx.fail(e.ground ? `--terrain ${flags.terrain}: ${e.message}` : `adapt --agents: ${e.message}`);
  }

  const failed = run.results.map((r, i) => ({ ...r, index: i })).filter((r) => !r.ok);
  const adaptedFrames = run.results.reduce((n, r) => n + (r.ok ? r.frames : 0), 0);
  const perCore = adaptedFrames / (run.wallMs / 1000) / run.workers;
  for (const r of run.results) if (r.ok) ctx.recordOutput({ path: join(outDir, r.file), size: r.bytes, sha256: r.sha256 });
  const argv = ['--agents', inputPath(flags.agents), '--terrain', preset ? flags.terrain : inputPath(flags.terrain), '--clip', String(clip),
    '--unit-scale', String(unitScale), ...Object.entries(all).flatMap(([k, v]) => ['--set', `${k}=${v}`])];
  const parameters = { agents: inputPath(flags.agents), terrain: flags.terrain, ground, clip, unitScale, params: all };
  const report = {
    agentsFile: flags.agents,
    terrain: flags.terrain,
    ground: { ...ground, triangles: run.triangles },
    params: all,
    clip,
    workers: run.workers,
    wallMs: run.wallMs,
    agentFrames: adaptedFrames,
    agentFramesPerSecondPerCore: perCore,
    failed: failed.length,
    agents: agents.map((a, i) => ({ index: i, clip: a.clip, position: [a.x, a.z], heading: a.heading, offset: a.offset, ...run.results[i] })),
    ...reproducibility(ctx, { command: 'adapt', argv, out: flags.out, parameters }),
  };
  if (flags.usd) writeCrowdStage(ctx, flags.usd, outDir, run.results);
  const reportPath = flags.report ?? join(outDir, 'crowd-report.json');
  ctx.writeOutput(reportPath, new TextEncoder().encode(JSON.stringify(report, null, 2) + '\n'), { side: true });
  ctx.log(
    `adapted ${agents.length - failed.length} of ${agents.length} agents (${adaptedFrames} agent-frames) over ${flags.terrain} ` +
      `in ${(run.wallMs / 1000).toFixed(2)} s on ${run.workers} worker(s): ${perCore.toFixed(0)} agent-frames/s per core; ` +
      `wrote ${outDir} and ${reportPath}`,
  );
  for (const f of failed) process.stderr.write(`rigless: agent ${f.index} (${agents[f.index].clip}): ${f.error}\n`);
  if (failed.length) {
    process.stderr.write(`rigless: error: ${failed.length} of ${agents.length} agents failed (see ${reportPath})\n`);
    return 1;
  }
  return 0;
}

// The agents' GLBs just written, read back and written as one stage (a side output: --replay checks the GLBs).
function writeCrowdStage(ctx, path, outDir, results) {
  const assets = [], names = [];
  try {
    for (const r of results) {
      if (!r.ok) continue;
      const a = ctx.core.loadAsset(new Uint8Array(readFileSync(join(outDir, r.file))), r.file, { unitScale: 1 });
      if (!a.ok) ctx.fail(`${r.file}: ${a.error}`);
      assets.push(a.asset);
      names.push(r.file.replace(/\.glb$/, ''));
    }
    const u = usdaOfCrowd(assets, names);
    if (!u.ok) ctx.fail(`--usd ${path}: ${u.error}`);
    for (const note of u.notes) ctx.log(`note: ${note}`);
    ctx.writeOutput(path, u.bytes, { side: true });
    ctx.log(`wrote ${path} (${assets.length} agents)`);
  } finally {
    for (const a of assets) a.dispose();
  }
}
