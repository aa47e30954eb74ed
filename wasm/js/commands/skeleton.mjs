// rigless skeleton MESH [--posed POSED] --out SKEL.json|SKEL.glb: the auto-rig's CMU skeleton.
import { parseArgs } from '../cli-context.mjs';
import { AutoRig, riggableMesh } from '../autorig.mjs';
import { recording, reproducibility } from '../replay.mjs';

export const summary = 'build a CMU skeleton from a human mesh (A- or T-pose), optionally posed by a second mesh';
export const usage = `usage: rigless skeleton MESH [--posed POSED] --out SKEL.json|SKEL.glb [--report REPORT.json]
                        [--mesh NAME] [--unit-scale M]

  MESH            OBJ, GLB or glTF of a human in a rest pose (A-pose or T-pose), any up axis
  --posed POSED   a posed mesh of the same topology: the skeleton is given in its pose
  --out FILE      .json: joints with name, parent and world position (metres);
                  .glb: the mesh skinned to the skeleton by bone-heat weights (posed: one frame)
  --report FILE   JSON with the body frame found, the rings and the notes
  --mesh NAME     the mesh (or OBJ group) to rig; default: the largest, or all when none
                  holds half of the triangles
  --unit-scale M  metres per file unit (OBJ); default: detect`;

export async function run(argv, ctx) {
  const { positional, flags } = parseArgs(argv, {
    posed: 'string',
    out: 'string',
    report: 'string',
    mesh: 'string',
    'unit-scale': 'string',
  });
  ctx = recording(ctx);
  if (positional.length !== 1) ctx.fail('skeleton needs exactly one MESH (rigless skeleton --help)');
  if (!flags.out) ctx.fail('skeleton needs --out SKEL.json or SKEL.glb');
  const format = flags.out.toLowerCase().endsWith('.glb') ? 'glb' : flags.out.toLowerCase().endsWith('.json') ? 'json' : '';
  if (!format) ctx.fail(`--out must end in .json or .glb, got '${flags.out}'`);
  const unitScale = flags['unit-scale'] === undefined ? 0 : Number(flags['unit-scale']);
  if (!(unitScale >= 0) || !Number.isFinite(unitScale)) ctx.fail(`--unit-scale must be a positive number, got '${flags['unit-scale']}'`);

  const file = positional[0];
  const asset = ctx.loadAsset(file, { unitScale });
  const mesh = riggableMesh(asset, flags.mesh ?? 'auto');
  asset.dispose();
  if (!mesh.ok) ctx.fail(`${file}: ${mesh.error}`);
  const built = AutoRig.build(ctx.core, mesh);
  if (!built.ok) ctx.fail(`${file}: ${built.error}`);
  const rig = built.rig;
  try {
    let posed = null;
    if (flags.posed) {
      const other = ctx.loadAsset(flags.posed, { unitScale });
      const pm = riggableMesh(other, mesh.meshIndices.length === 1 ? mesh.meshIndices[0] : 'auto');
      other.dispose();
      if (!pm.ok) ctx.fail(`${flags.posed}: ${pm.error}`);
      if (pm.indices.length !== mesh.indices.length || pm.indices.some((v, i) => v !== mesh.indices[i]))
        ctx.fail(`${flags.posed}: its mesh does not have the topology of ${file} (${pm.positions.length / 3} vertices, ${pm.indices.length / 3} triangles against ${mesh.positions.length / 3} and ${mesh.indices.length / 3})`);
      posed = rig.pose(pm.positions);
      if (!posed.ok) ctx.fail(`${flags.posed}: ${posed.error}`);
    }
    if (format === 'json') {
      ctx.writeOutput(flags.out, `${JSON.stringify(rig.toJSON(posed?.positions), null, 2)}\n`);
    } else {
      const glb = rig.exportGlb(posed ? [posed.local] : [], { clipName: posed ? 'posed' : 'rest' });
      if (!glb.ok) ctx.fail(`${flags.out}: ${glb.error}`);
      ctx.writeOutput(flags.out, glb.bytes);
    }
    const sk = rig.skeleton;
    if (flags.report) {
      const rings = rig.rings();
      const report = {
        mesh: { file, name: mesh.name, vertices: mesh.positions.length / 3, triangles: mesh.indices.length / 3 },
        frame: { up: Array.from(sk.up), facing: Array.from(sk.facing), left: Array.from(sk.left), height: sk.height },
        posed: flags.posed ?? null,
        joints: sk.names.length,
        rings: rings.ok === false ? [] : rings.map((r) => ({ joint: r.joint, purpose: r.purpose, closed: r.closed, faces: r.faces.length })),
        notes: sk.notes,
        ...reproducibility(ctx, { command: 'skeleton', parameters: { mesh: flags.mesh ?? 'auto', unitScale, posed: flags.posed ?? null } }),
      };
      ctx.writeOutput(flags.report, `${JSON.stringify(report, null, 2)}\n`);
    }
    ctx.log(`${file}: ${sk.names.length} joints, height ${sk.height.toFixed(3)}, up [${Array.from(sk.up).map((x) => +x.toFixed(3))}], facing [${Array.from(sk.facing).map((x) => +x.toFixed(3))}]${posed ? `, posed by ${flags.posed}` : ''} -> ${flags.out}`);
    for (const n of sk.notes) ctx.log(`note: ${n}`);
    return 0;
  } finally {
    rig.dispose();
  }
}
