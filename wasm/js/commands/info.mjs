// rigless info FILE [--json]: what a file holds, as the core reads it.
import { parseArgs } from '../cli-context.mjs';

export const summary = 'print joints, clips, fps, duration, figure height, units and meshes of a file';
export const usage = `usage: rigless info FILE [--json] [--unit-scale M]

  FILE            BVH, FBX, GLB, glTF, OBJ or USD (.usda, .usdc, .usdz)
  --json          print the information as JSON
  --unit-scale M  metres per file unit (BVH/OBJ; FBX/USD: replaces the file's); default: detect`;

function tree(names, parents) {
  const children = names.map(() => []);
  const roots = [];
  parents.forEach((p, j) => (p < 0 ? roots : children[p]).push(j));
  const lines = [];
  const walk = (j, depth) => {
    lines.push(`  ${'  '.repeat(depth)}${names[j]}`);
    for (const c of children[j]) walk(c, depth + 1);
  };
  roots.forEach((r) => walk(r, 0));
  return lines;
}

export function describe(file, info) {
  const out = [`file: ${file} (${info.format})`];
  out.push(`units: ${info.unitScale === 1 ? 'metres' : `${+info.unitScale.toPrecision(6)} m per file unit`}`);
  if (info.jointNames.length) {
    out.push(`figure height: ${info.figureHeight.toFixed(3)} m (rest pose)`);
    out.push(`joints: ${info.jointNames.length}`, ...tree(info.jointNames, info.parents));
  }
  out.push(`clips: ${info.clips.length}`);
  for (const c of info.clips)
    out.push(`  ${c.name || '(unnamed)'}: ${c.frames} frames at ${+c.fps.toFixed(3)} fps, ${c.duration.toFixed(3)} s`);
  out.push(`meshes: ${info.meshes.length}`);
  for (const m of info.meshes) {
    const extra = [m.skinned ? 'skinned' : '', m.morphTargets ? `${m.morphTargets} morph targets` : ''].filter(Boolean);
    out.push(`  ${m.name || '(unnamed)'}: ${m.vertices} vertices, ${m.triangles} triangles${extra.length ? `, ${extra.join(', ')}` : ''}`);
  }
  if (info.notes.length) out.push('notes:', ...info.notes.map((n) => `  ${n}`));
  return out.join('\n');
}

export async function run(argv, ctx) {
  const { positional, flags } = parseArgs(argv, { json: 'boolean', 'unit-scale': 'string' });
  if (positional.length !== 1) ctx.fail('info needs exactly one FILE (rigless info --help)');
  const unitScale = flags['unit-scale'] === undefined ? 0 : Number(flags['unit-scale']);
  if (!(unitScale >= 0) || !Number.isFinite(unitScale)) ctx.fail(`--unit-scale must be a positive number, got '${flags['unit-scale']}'`);
  const asset = ctx.loadAsset(positional[0], { unitScale });
  const info = asset.info;
  asset.dispose();
  ctx.log(flags.json ? JSON.stringify({ file: positional[0], ...info }, null, 2) : describe(positional[0], info));
  return 0;
}
