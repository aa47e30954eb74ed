// rigless convert IN OUT: from BVH, FBX, GLB/glTF, OBJ and USD, keeping joint names exactly.
import { extname } from 'node:path';
import { parseArgs } from '../cli-context.mjs';
import { usdaOfAsset } from '../usd.mjs';

export const summary = 'convert a clip to GLB or BVH, or a mesh to OBJ or GLB';
export const usage = `usage: rigless convert IN OUT [--clip N] [--unit-scale M]

  IN              BVH, FBX, GLB, glTF, OBJ or USD (.usda, .usdc, .usdz)
  OUT             .glb (skeleton + clips + meshes), .bvh (one clip), .obj (first mesh),
                  .usda (UsdSkel: skeleton, every clip as a SkelAnimation, skinned meshes)
  --clip N        clip to write (BVH: default 0; GLB: default all; USD: the one bound, default 0)
  --unit-scale M  metres per input file unit (BVH/OBJ; FBX/USD: replaces its UnitScaleFactor/metersPerUnit); default: detect`;

const formats = { '.glb': 'glb', '.bvh': 'bvh', '.obj': 'obj', '.usda': 'usda' };

export async function run(argv, ctx) {
  const { positional, flags } = parseArgs(argv, { clip: 'string', 'unit-scale': 'string' });
  if (positional.length !== 2) ctx.fail('convert needs IN and OUT (rigless convert --help)');
  const [input, output] = positional;
  const ext = extname(output).toLowerCase();
  const format = formats[ext];
  if (!format) ctx.fail(`${output}: cannot write '${ext || 'no extension'}' (use .glb, .bvh, .obj or .usda)`);
  const clip = flags.clip === undefined ? -1 : Number(flags.clip);
  if (!Number.isInteger(clip) || clip < -1) ctx.fail(`--clip must be a clip index, got '${flags.clip}'`);
  const unitScale = flags['unit-scale'] === undefined ? 0 : Number(flags['unit-scale']);
  if (!(unitScale >= 0)) ctx.fail(`--unit-scale must be a positive number, got '${flags['unit-scale']}'`);

  const asset = ctx.loadAsset(input, { unitScale });
  try {
    const { clips } = asset.info;
    if (clip >= clips.length) ctx.fail(`${input} has ${clips.length} clip(s); --clip ${clip} does not exist`);
    if (format === 'bvh' && clips.length === 0) ctx.fail(`${input} has no animation to write as BVH`);
    const r = format === 'usda' ? usdaOfAsset(asset, clip) : asset.export(format, clip);
    if (!r.ok) ctx.fail(`${output}: ${r.error}`);
    for (const note of r.notes ?? []) ctx.log(`note: ${note}`);
    ctx.writeOutput(output, r.bytes);
    ctx.log(`wrote ${output} (${r.bytes.length} bytes)`);
  } finally {
    asset.dispose();
  }
  return 0;
}
