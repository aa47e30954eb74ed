// Reproducible reports (issue 7): `rigless adapt|preroll --report` records the tool version, every
// input's path, size and SHA-256, every parameter with its default, and the arguments;
// `--replay REPORT.json` re-runs from the report alone and writes the same bytes; a changed or
// missing input is refused by name unless --force.
import { spawnSync } from 'node:child_process';
import { createHash } from 'node:crypto';
import { existsSync, mkdirSync, mkdtempSync, readFileSync, unlinkSync, writeFileSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { describe, expect, it } from 'vitest';
import { loadCore } from '../../wasm/js/core.mjs';
import { CliError } from '../../wasm/js/cli-context.mjs';
import * as adaptCommand from '../../wasm/js/commands/adapt.mjs';
import * as prerollCommand from '../../wasm/js/commands/preroll.mjs';
import * as skeletonCommand from '../../wasm/js/commands/skeleton.mjs';
import { terrainDefaults } from '../../wasm/js/terrain.mjs';
import { quietContext, shortWalkBvh, writeTubeObjs } from './run_fixtures.mjs';
import { dataPath, hasData } from './data.mjs';

const core = await loadCore();
const dir = mkdtempSync(join(tmpdir(), 'rigless-replay-'));
const hash = (path) => createHash('sha256').update(readFileSync(path)).digest('hex');
const sameBytes = (a, b) => Buffer.compare(readFileSync(a), readFileSync(b)) === 0;
const readJson = (path) => JSON.parse(readFileSync(path, 'utf8'));
const cli = new URL('../../wasm/js/cli.mjs', import.meta.url).pathname;
const wasm = new URL('../../wasm/js/generated/rigless_core.wasm', import.meta.url).pathname;
const version = JSON.parse(readFileSync(new URL('../../package.json', import.meta.url), 'utf8')).version;

// A run that must fail: the CliError's message.
async function failure(command, argv) {
  const ctx = quietContext(core);
  const e = await command.run(argv, ctx).then(() => null, (err) => err);
  expect(e).toBeInstanceOf(CliError);
  return e.message;
}

describe('rigless adapt --report / --replay', () => {
  const clip = join(dir, 'walk.bvh');
  const tags = join(dir, 'tags.json');
  const out = join(dir, 'adapted.glb');
  const report = join(dir, 'adapted.json');

  it('records the tool, every input checksum and every parameter, and replays to the same bytes', async () => {
    writeFileSync(clip, shortWalkBvh(core, 30));
    writeFileSync(tags, JSON.stringify([{ point: 0, first: 2, last: 6, down: true }]));
    const ctx = quietContext(core);
    await adaptCommand.run([clip, '--terrain', 'stairs:count=3,riser=0.12', '--out', out, '--bvh', join(dir, 'adapted.bvh'),
      '--report', report, '--tags', tags, '--set', 'blendIn=3'], ctx);
    const r = readJson(report);
    expect(r.tool).toEqual({ rigless: version, core: hash(wasm) });
    expect(r.command).toBe('adapt');
    expect(r.inputs).toEqual([clip, tags].map((path) => ({ path, absolute: path, size: readFileSync(path).length, sha256: hash(path) })));
    const defaults = terrainDefaults();
    expect(Object.keys(r.parameters.params).sort()).toEqual(Object.keys(defaults).map((k) => `terrain.${k}`).sort());
    expect(r.parameters.params['terrain.blendIn']).toBe(3);
    expect(r.parameters.params['terrain.speedThreshold']).toBe(defaults.speedThreshold);
    expect(r.parameters.preset).toMatchObject({ kind: 'stairs', count: 3, riser: 0.12 });
    expect(r.parameters.preset.origin).toHaveLength(3);
    expect(r.parameters.tags).toEqual([{ point: 0, first: 2, last: 6, down: true }]);
    expect(r.parameters).toMatchObject({ clip: 0, unitScale: 0, terrain: 'stairs:count=3,riser=0.12' });
    expect(r.outputs.map((o) => [o.path, o.sha256, o.replayed])).toEqual([[out, hash(out), true], [join(dir, 'adapted.bvh'), hash(join(dir, 'adapted.bvh')), false]]);

    const again = join(dir, 'again.glb');
    const rctx = quietContext(core);
    expect(await adaptCommand.run(['--replay', report, '--out', again], rctx)).toBe(0);
    expect(sameBytes(out, again)).toBe(true);
    expect(rctx.lines.at(-1)).toMatch(/identical to the report's, byte for byte/);
  });

  it('replays from the report alone in another directory (a new process, absolute paths)', () => {
    const elsewhere = join(dir, 'elsewhere');
    mkdirSync(elsewhere, { recursive: true });
    const r = spawnSync(process.execPath, [cli, 'adapt', '--replay', report, '--out', 'copy.glb'], { cwd: elsewhere, encoding: 'utf8' });
    expect(r.stderr).toBe('');
    expect(r.status).toBe(0);
    expect(sameBytes(out, join(elsewhere, 'copy.glb'))).toBe(true);
  });

  it('refuses a changed input by name (exit 2 from the CLI), replays it with --force and says the output differs', async () => {
    const text = readFileSync(clip, 'utf8');
    const lines = text.trimEnd().split('\n');
    const row = lines.at(-1).split(' ');
    row[1] = String(Number(row[1]) + 0.05); // the last frame's root 5 cm higher
    writeFileSync(clip, [...lines.slice(0, -1), row.join(' ')].join('\n') + '\n');
    const tampered = join(dir, 'tampered.glb');
    expect(await failure(adaptCommand, ['--replay', report, '--out', tampered])).toMatch(
      new RegExp(`input ${clip} changed since the report .*refusing to replay .*--force`),
    );
    expect(existsSync(tampered)).toBe(false);
    const spawned = spawnSync(process.execPath, [cli, 'adapt', '--replay', report, '--out', tampered], { encoding: 'utf8' });
    expect(spawned.status).toBe(2);
    expect(spawned.stderr.trim().split('\n')).toHaveLength(1);

    expect(await failure(adaptCommand, ['--replay', report, '--force'])).toMatch(/--force needs --out, so that the recorded .*adapted\.glb is kept/);
    const ctx = quietContext(core);
    expect(await adaptCommand.run(['--replay', report, '--out', tampered, '--force'], ctx)).toBe(0);
    expect(ctx.lines[0]).toMatch(/^warning: input .*walk\.bvh changed/);
    expect(ctx.lines.at(-1)).toMatch(/^warning: replay .*tampered\.glb differs from .*adapted\.glb/);
    expect(sameBytes(out, tampered)).toBe(false);

    writeFileSync(clip, text);
    unlinkSync(tags);
    expect(await failure(adaptCommand, ['--replay', report, '--out', tampered])).toMatch(new RegExp(`input ${tags} is missing`));
  });

  it('replays over a ground mesh file and refuses it once changed', async () => {
    writeFileSync(clip, shortWalkBvh(core, 30));
    const ground = join(dir, 'ramp.obj'); // a 4 m square tilted 3 degrees along +Z
    const rise = 4 * Math.tan((3 * Math.PI) / 180);
    writeFileSync(ground, `v -2 0 -1\nv 2 0 -1\nv 2 ${rise} 3\nv -2 ${rise} 3\nf 1 3 2\nf 1 4 3\n`);
    const out = join(dir, 'ramp.glb'), report = join(dir, 'ramp.json');
    await adaptCommand.run([clip, '--terrain', ground, '--out', out, '--report', report], quietContext(core));
    const r = readJson(report);
    expect(r.inputs.map((i) => [i.path, i.sha256])).toEqual([[clip, hash(clip)], [ground, hash(ground)]]);
    expect(r.parameters).toMatchObject({ terrain: ground, preset: null });
    expect(await adaptCommand.run(['--replay', report, '--out', join(dir, 'ramp2.glb')], quietContext(core))).toBe(0);
    expect(sameBytes(out, join(dir, 'ramp2.glb'))).toBe(true);
    writeFileSync(ground, `${readFileSync(ground, 'utf8')}f 1 2 3\n`);
    expect(await failure(adaptCommand, ['--replay', report, '--out', join(dir, 'ramp3.glb')])).toMatch(
      new RegExp(`input ${ground} changed since the report`),
    );
  });

  it('takes the report alone and names a report of another command', async () => {
    expect(await failure(adaptCommand, ['--replay', report, '--set', 'blendIn=4'])).toMatch(/--replay takes the report alone .*--set/);
    writeFileSync(join(dir, 'other.json'), JSON.stringify({ command: 'preroll', replay: { argv: [] }, inputs: [] }));
    expect(await failure(adaptCommand, ['--replay', join(dir, 'other.json')])).toMatch(/a report of rigless preroll, not adapt/);
    writeFileSync(join(dir, 'old.json'), JSON.stringify({ clip: 'x.bvh', params: {} }));
    expect(await failure(adaptCommand, ['--replay', join(dir, 'old.json')])).toMatch(/no replay section|with a replay section/);
  });
});

describe('rigless preroll --report / --replay', () => {
  it('replays an OBJ sequence with an intermediate shape, hold and ease to the same bytes; refuses a changed --via shape', async () => {
    const tube = writeTubeObjs(core, dir, { bend: 90, prefix: 'tube' });
    const mid = writeTubeObjs(core, dir, { bend: 45, twist: 20, prefix: 'mid' }).target;
    const report = join(dir, 'preroll.json');
    const ctx = quietContext(core);
    await prerollCommand.run(['--from', tube.neutral, '--to', tube.target, '--via', `${mid}@3`, '--frames', '5', '--hold', '1',
      '--ease', 'smooth', '--out', join(dir, 'seq', 'p.%02d.obj'), '--report', report], ctx);
    const r = readJson(report);
    expect(r.tool.core).toBe(hash(wasm));
    expect(r.inputs.map((i) => [i.path, i.sha256])).toEqual([tube.neutral, tube.target, mid].map((p) => [p, hash(p)]));
    expect(r.parameters).toMatchObject({ method: 'poisson', frames: 5, hold: 1, ease: 'smooth', path: 'consistent', align: 'auto',
      via: [`${mid}@3`], mesh: null, unitScale: 0, keys: null, fps: 30 });
    expect(r.outputs).toHaveLength(6);
    expect(r.outputs.every((o, f) => o.sha256 === hash(join(dir, 'seq', `p.${String(f).padStart(2, '0')}.obj`)))).toBe(true);

    const rctx = quietContext(core);
    expect(await prerollCommand.run(['--replay', report, '--out', join(dir, 'seq2', 'q.%03d.obj')], rctx)).toBe(0);
    for (let f = 0; f <= 5; f++)
      expect(sameBytes(join(dir, 'seq', `p.0${f}.obj`), join(dir, 'seq2', `q.00${f}.obj`))).toBe(true);
    expect(rctx.lines.at(-1)).toMatch(/6 file\(s\) identical/);

    writeFileSync(mid, readFileSync(mid, 'utf8').replace(/^v (\S+)/m, (_, x) => `v ${Number(x) + 0.01}`));
    expect(await failure(prerollCommand, ['--replay', report])).toMatch(new RegExp(`input ${mid} changed since the report`));
  });

  it('replays a GLB to the same bytes at the recorded output path by default', async () => {
    const tube = writeTubeObjs(core, dir, { bend: 60, prefix: 'glb' });
    const out = join(dir, 'preroll.glb');
    const report = join(dir, 'preroll-glb.json');
    await prerollCommand.run(['--from', tube.neutral, '--to', tube.target, '--frames', '3', '--method', 'linear', '--out', out,
      '--report', report], quietContext(core));
    const first = readFileSync(out);
    unlinkSync(out);
    const ctx = quietContext(core);
    expect(await prerollCommand.run(['--replay', report], ctx)).toBe(0);
    expect(Buffer.compare(first, readFileSync(out))).toBe(0);
    // Defaults are written out, so a replay does not depend on the defaults of the version replaying.
    const argv = readJson(report).replay.argv;
    const pairs = [['--from', tube.neutral], ['--to', tube.target], ['--frames', '3'], ['--method', 'linear'], ['--align', 'auto'],
      ['--path', 'consistent'], ['--ease', 'linear'], ['--hold', '0'], ['--unit-scale', '0']];
    for (const [flag, value] of pairs) expect(argv[argv.indexOf(flag) + 1], flag).toBe(value);
    expect(argv).not.toContain('--out');
    expect(argv).not.toContain('--report');
  });

  it.skipIf(!hasData)('replays the auto-rig route (CesiumMan, --method rig) to the same GLB bytes', async () => {
    const mesh = dataPath('gltf/CesiumMan.glb');
    const out = join(dir, 'rig.glb');
    const report = join(dir, 'rig.json');
    await prerollCommand.run(['--from', mesh, '--to', mesh, '--frames', '4', '--method', 'rig', '--out', out, '--report', report],
      quietContext(core));
    const r = readJson(report);
    expect(r.inputs.map((i) => [i.path, i.sha256])).toEqual([[mesh, hash(mesh)]]);
    expect(r.parameters).toMatchObject({ method: 'rig', frames: 4, hold: 0, keys: 2 });
    expect(await prerollCommand.run(['--replay', report, '--out', join(dir, 'rig2.glb')], quietContext(core))).toBe(0);
    expect(sameBytes(out, join(dir, 'rig2.glb'))).toBe(true);
  });
});

describe('rigless skeleton --report', () => {
  it.skipIf(!hasData)('holds the tool, the input checksums, the parameters and the output checksum', async () => {
    const mesh = dataPath('gltf/CesiumMan.glb');
    const out = join(dir, 'cesium-skeleton.json');
    const report = join(dir, 'cesium-skeleton-report.json');
    await skeletonCommand.run([mesh, '--posed', mesh, '--out', out, '--report', report], quietContext(core));
    const r = readJson(report);
    expect(r.tool).toEqual({ rigless: version, core: hash(wasm) });
    expect(r.inputs).toEqual([{ path: mesh, absolute: mesh, size: readFileSync(mesh).length, sha256: hash(mesh) }]);
    expect(r.parameters).toEqual({ mesh: 'auto', unitScale: 0, posed: mesh });
    expect(r.outputs).toEqual([{ path: out, size: readFileSync(out).length, sha256: hash(out), replayed: false }]);
  });
});
