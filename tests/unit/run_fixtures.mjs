// Small real inputs for repeated CLI runs in one process (memory and replay tests): the built-in
// walk cut to a few frames as BVH, tube shapes as OBJ, and a CLI context that keeps quiet.
import { writeFileSync } from 'node:fs';
import { join } from 'node:path';
import { makeContext } from '../../wasm/js/cli-context.mjs';
import { createPreroll, makeTube } from '../../wasm/js/preroll.mjs';

/** The built-in walk's first `frames` frames as BVH text (exported by the core, MOTION cut). */
export function shortWalkBvh(core, frames) {
  const walk = core.sample('walk').asset;
  const text = new TextDecoder().decode(walk.export('bvh', 0).bytes);
  walk.dispose();
  const [head, motion] = text.split('MOTION\n');
  const [, frameTime, ...rows] = motion.trim().split('\n');
  return `${head}MOTION\nFrames: ${frames}\n${frameTime}\n${rows.slice(0, frames).join('\n')}\n`;
}

/** The generated tube straight (neutral) and bent by `bend` degrees (target) as OBJ files in dir → { neutral, target }. */
export function writeTubeObjs(core, dir, { bend = 90, twist = 0, segments = 8, rings = 12, prefix = 'tube' } = {}) {
  const t = makeTube(core, { bend, twist, segments, rings });
  const p = createPreroll(core, { neutral: t.positions, triangles: t.triangles, target: t.target, frames: 1, align: 'none' });
  const paths = { neutral: join(dir, `${prefix}-neutral.obj`), target: join(dir, `${prefix}-target.obj`) };
  writeFileSync(paths.neutral, p.preroll.exportObj(0, 'poisson', 'neutral').bytes);
  writeFileSync(paths.target, p.preroll.exportObj(1, 'poisson', 'target').bytes);
  p.preroll.dispose();
  return paths;
}

/** A CLI context whose log lines go to ctx.lines instead of stdout. */
export function quietContext(core) {
  const ctx = makeContext(core);
  ctx.lines = [];
  ctx.log = (text) => ctx.lines.push(text);
  return ctx;
}
