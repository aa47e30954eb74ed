// USD text (.usda) writers for what Rigless makes: a skeleton with its clips and skinned meshes as
// UsdSkel, and a point cache (a pre-roll) as a Mesh with time-sampled points and normals. Stages
// are metres (metersPerUnit 1), +Y up, one time code per frame (timeCodesPerSecond = the clip's
// fps). Numbers are written with the fewest digits that read back as the same float32.

/** Shortest decimal text that parses back to the same float32. */
function num(v) {
  if (v === 0) return '0';
  for (let p = 6; p < 9; p++) {
    const s = v.toPrecision(p);
    if (Math.fround(Number(s)) === Math.fround(v)) return String(Number(s));
  }
  return String(Number(v.toPrecision(9)));
}
const tuple = (values) => `(${Array.from(values, num).join(', ')})`;
const list = (items) => `[${items.join(', ')}]`;
const quote = (s) => `"${String(s).replace(/\\/g, '\\\\').replace(/"/g, '\\"').replace(/\n/g, '\\n')}"`;

/** A USD prim or path element name: letters, digits and _, not starting with a digit; unique in `taken`. */
export function usdName(name, taken) {
  let base = String(name).replace(/[^A-Za-z0-9_]/g, '_') || '_';
  if (/^[0-9]/.test(base)) base = `_${base}`;
  let out = base;
  for (let k = 1; taken.has(out); k++) out = `${base}_${k}`;
  taken.add(out);
  return out;
}

// Column-major 4x4 (ours, column vectors) -> USD matrix4d text (row vectors: our columns are its rows).
function matrix(m, at = 0) {
  const rows = [0, 1, 2, 3].map((c) => `(${[0, 1, 2, 3].map((r) => num(m[at + 4 * c + r])).join(', ')})`);
  return `( ${rows.join(', ')} )`;
}

// TRS (t xyz, q xyzw, s xyz) -> column-major 4x4, as Transform::matrix() in the core.
function trsMatrix(p, at) {
  const [tx, ty, tz, x, y, z, w, sx, sy, sz] = Array.from(p.subarray(at, at + 10));
  const r = [1 - 2 * (y * y + z * z), 2 * (x * y + z * w), 2 * (x * z - y * w),
    2 * (x * y - z * w), 1 - 2 * (x * x + z * z), 2 * (y * z + x * w),
    2 * (x * z + y * w), 2 * (y * z - x * w), 1 - 2 * (x * x + y * y)];
  return new Float64Array([r[0] * sx, r[1] * sx, r[2] * sx, 0, r[3] * sy, r[4] * sy, r[5] * sy, 0, r[6] * sz, r[7] * sz, r[8] * sz, 0, tx, ty, tz, 1]);
}

function multiply(a, b) {
  const out = new Float64Array(16);
  for (let c = 0; c < 4; c++) for (let r = 0; r < 4; r++) {
    let s = 0;
    for (let k = 0; k < 4; k++) s += a[4 * k + r] * b[4 * c + k];
    out[4 * c + r] = s;
  }
  return out;
}

// Inverse of an affine column-major 4x4 (last row 0 0 0 1).
function invertAffine(m) {
  const [a, b, c, d, e, f, g, h, i] = [m[0], m[4], m[8], m[1], m[5], m[9], m[2], m[6], m[10]];
  const det = a * (e * i - f * h) - b * (d * i - f * g) + c * (d * h - e * g);
  const inv = [(e * i - f * h) / det, (c * h - b * i) / det, (b * f - c * e) / det,
    (f * g - d * i) / det, (a * i - c * g) / det, (c * d - a * f) / det,
    (d * h - e * g) / det, (b * g - a * h) / det, (a * e - b * d) / det];
  const out = new Float64Array(16);
  for (let r = 0; r < 3; r++) for (let c = 0; c < 3; c++) out[4 * c + r] = inv[3 * r + c];
  for (let r = 0; r < 3; r++) out[12 + r] = -(out[r] * m[12] + out[4 + r] * m[13] + out[8 + r] * m[14]);
  out[15] = 1;
  return out;
}

const isIdentity = (m, at = 0) => m.subarray(at, at + 16).every((v, k) => Math.abs(v - (k % 5 === 0 ? 1 : 0)) < 1e-7);

function header(lines, { defaultPrim, fps, frames, comment, start = 0 }) {
  lines.push('#usda 1.0', '(', `    defaultPrim = ${quote(defaultPrim)}`, `    doc = ${quote(comment)}`, '    metersPerUnit = 1', '    upAxis = "Y"');
  lines.push(`    timeCodesPerSecond = ${num(fps)}`, `    framesPerSecond = ${num(fps)}`, `    startTimeCode = ${start}`, `    endTimeCode = ${start + Math.max(frames - 1, 0)}`, ')', '');
}

// Vertex normals of a triangle mesh: area-weighted face normals (the GLB writer's convention).
function vertexNormals(positions, indices) {
  const n = new Float64Array(positions.length);
  for (let t = 0; t < indices.length; t += 3) {
    const [a, b, c] = [indices[t] * 3, indices[t + 1] * 3, indices[t + 2] * 3];
    const u = [0, 1, 2].map((k) => positions[b + k] - positions[a + k]), v = [0, 1, 2].map((k) => positions[c + k] - positions[a + k]);
    const f = [u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0]];
    for (const i of [a, b, c]) for (let k = 0; k < 3; k++) n[i + k] += f[k];
  }
  const out = new Float32Array(n.length);
  for (let i = 0; i < n.length; i += 3) {
    const l = Math.hypot(n[i], n[i + 1], n[i + 2]) || 1;
    for (let k = 0; k < 3; k++) out[i + k] = n[i + k] / l;
  }
  return out;
}

const vec3s = (a) => list(Array.from({ length: a.length / 3 }, (_, i) => tuple(a.subarray(3 * i, 3 * i + 3))));

function meshTopology(lines, pad, m, normals) {
  lines.push(`${pad}int[] faceVertexCounts = ${list(Array.from({ length: m.indices.length / 3 }, () => 3))}`);
  lines.push(`${pad}int[] faceVertexIndices = ${list(Array.from(m.indices))}`);
  lines.push(`${pad}uniform token orientation = "rightHanded"`, `${pad}uniform token subdivisionScheme = "none"`);
  if (m.uvs) {
    const st = Array.from({ length: m.uvs.length / 2 }, (_, i) => tuple([m.uvs[2 * i], 1 - m.uvs[2 * i + 1]])); // USD's st origin is bottom-left
    lines.push(`${pad}texCoord2f[] primvars:st = ${list(st)} (`, `${pad}    interpolation = "vertex"`, `${pad})`);
  }
  if (normals) lines.push(`${pad}normal3f[] normals = ${vec3s(normals)} (`, `${pad}    interpolation = "vertex"`, `${pad})`);
}

/**
 * An asset of the core (skeleton, clips, meshes) as a UsdSkel stage: SkelRoot "Root" holding the
 * Skeleton (joint paths, jointNames as in the source, rest and bind transforms), one SkelAnimation
 * per clip (time-sampled translations, rotations, scales; `clip` is the one bound, default 0) and
 * each mesh, skinned meshes bound with jointIndices / jointWeights primvars, morph targets as
 * BlendShape prims whose weights every SkelAnimation carries.
 * → { ok, bytes, notes } or { ok: false, error }.
 */
export function usdaOfAsset(asset, clip = 0) {
  const { info } = asset;
  if (info.jointNames.length === 0 && info.meshes.length === 0) return { ok: false, error: 'the asset has neither a skeleton nor a mesh' };
  const clipIndex = clip < 0 ? 0 : clip;
  if (info.clips.length && clipIndex >= info.clips.length) return { ok: false, error: `clip ${clip} does not exist` };
  const bound = info.clips[clipIndex];
  const notes = [];
  const lines = [];
  header(lines, { defaultPrim: 'Root', fps: bound?.fps ?? 30, frames: bound?.frames ?? 1, comment: `Rigless: ${info.format ?? 'asset'}` });
  lines.push(...skelRootLines(asset, clipIndex, '/Root', notes), '');
  return { ok: true, bytes: new TextEncoder().encode(lines.join('\n')), notes };
}

/**
 * A crowd as one stage: Xform "Crowd" with one SkelRoot per agent (as usdaOfAsset's, its clip 0
 * bound), named by `names`; the stage's time range is the longest agent's. → { ok, bytes, notes }.
 */
export function usdaOfCrowd(assets, names) {
  if (assets.length === 0) return { ok: false, error: 'the crowd has no agent' };
  const clips = assets.map((a) => a.info.clips[0]);
  const fps = clips[0]?.fps ?? 30;
  const notes = [];
  const lines = [];
  header(lines, { defaultPrim: 'Crowd', fps, frames: Math.max(1, ...clips.map((c) => c?.frames ?? 1)), comment: `Rigless crowd: ${assets.length} agents` });
  lines.push('def Xform "Crowd"', '{');
  const taken = new Set();
  assets.forEach((a, i) => {
    if (clips[i] && clips[i].fps !== fps) notes.push(`agent ${names[i]} is at ${clips[i].fps} fps, the stage at ${fps}: its time codes are its frames`);
    const agentNotes = [];
    const body = skelRootLines(a, 0, `/Crowd/${usdName(names[i], taken)}`, agentNotes);
    lines.push(...(i ? [''] : []), ...body.map((l) => (l ? `    ${l}` : l)));
    notes.push(...agentNotes.map((n) => `agent ${names[i]}: ${n}`));
  });
  lines.push('}', '');
  return { ok: true, bytes: new TextEncoder().encode(lines.join('\n')), notes };
}

// The SkelRoot prim at path `root` (/Root or /Crowd/<agent>) of one asset, its clip `clipIndex` bound.
function skelRootLines(asset, clipIndex, root, notes) {
  const { info } = asset;
  const J = info.jointNames.length;
  const bound = info.clips[clipIndex];
  const fps = bound?.fps ?? 30;
  const lines = [];

  // Joint paths from sanitised names under their parents.
  const taken = new Map();
  const paths = [];
  for (let j = 0; j < J; j++) {
    const p = info.parents[j];
    if (!taken.has(p)) taken.set(p, new Set());
    const name = usdName(info.jointNames[j], taken.get(p));
    paths.push(p < 0 ? name : `${paths[p]}/${name}`);
  }
  const rest = asset.restLocal();
  const restModel = [];
  for (let j = 0; j < J; j++) {
    const local = trsMatrix(rest, 10 * j);
    restModel.push(info.parents[j] < 0 ? local : multiply(restModel[info.parents[j]], local));
  }
  const meshes = info.meshes.map((_, i) => asset.mesh(i));
  // Bind transforms (skeleton space) from the first skinned mesh; its joints outside the skin
  // (identity inverse bind) and a skeleton without a skinned mesh take the rest pose.
  const firstSkinned = meshes.find((m) => m.skinJoints && m.inverseBind);
  const bind = restModel.map((r, j) => (firstSkinned && !isIdentity(firstSkinned.inverseBind, 16 * j) ? invertAffine(firstSkinned.inverseBind.subarray(16 * j, 16 * j + 16)) : r));

  // Blend shapes: one token per mesh morph target, unique over the stage, animated by every clip.
  const shapeTaken = new Set();
  const shapeTokens = meshes.map((m) => (m.morphTargets ?? []).map((t) => usdName(`${m.name}_${t.name}`, shapeTaken)));
  const allShapes = shapeTokens.flat();
  const hasSkeleton = J > 0 || allShapes.length > 0; // UsdSkel animates blend shapes through a Skeleton binding

  lines.push(`def SkelRoot ${quote(root.split('/').pop())} (`, '    prepend apiSchemas = ["SkelBindingAPI"]', ')', '{');
  if (hasSkeleton) {
    lines.push('    def Skeleton "Skeleton" (', '        prepend apiSchemas = ["SkelBindingAPI"]', '    )', '    {');
    lines.push(`        uniform token[] joints = ${list(paths.map(quote))}`);
    lines.push(`        uniform token[] jointNames = ${list(info.jointNames.map(quote))}`);
    lines.push(`        uniform matrix4d[] restTransforms = ${list(Array.from({ length: J }, (_, j) => matrix(trsMatrix(rest, 10 * j))))}`);
    lines.push(`        uniform matrix4d[] bindTransforms = ${list(bind.map((m) => matrix(m)))}`);
    const animTaken = new Set();
    const animNames = info.clips.map((c) => usdName(`Anim_${c.name}`, animTaken));
    if (bound) lines.push(`        rel skel:animationSource = <${root}/Skeleton/${animNames[clipIndex]}>`);
    info.clips.forEach((c, k) => {
      const local = asset.clipLocal(k);
      const samples = (offset, width, write) => {
        const out = [];
        for (let f = 0; f < c.frames; f++) {
          const items = [];
          for (let j = 0; j < J; j++) items.push(write(local.subarray((f * J + j) * 10 + offset, (f * J + j) * 10 + offset + width)));
          out.push(`                ${f}: ${list(items)},`);
        }
        return out;
      };
      lines.push('', `        def SkelAnimation ${quote(animNames[k])} (`, `            doc = ${quote(`clip ${c.name}: ${c.frames} frames at ${num(c.fps)} fps`)}`, '        )', '        {');
      lines.push(`            uniform token[] joints = ${list(paths.map(quote))}`);
      lines.push('            float3[] translations.timeSamples = {', ...samples(0, 3, tuple), '            }');
      lines.push('            quatf[] rotations.timeSamples = {', ...samples(3, 4, (q) => tuple([q[3], q[0], q[1], q[2]])), '            }');
      lines.push('            half3[] scales.timeSamples = {', ...samples(7, 3, tuple), '            }');
      if (allShapes.length) {
        const weights = Array.from({ length: c.frames }, () => new Float32Array(allShapes.length));
        for (const w of c.morphWeights ?? []) {
          const first = shapeTokens.slice(0, w.mesh).flat().length;
          for (let f = 0; f < c.frames; f++) for (let t = 0; t < w.targets; t++) weights[f][first + t] = w.weights[f * w.targets + t];
        }
        lines.push(`            uniform token[] blendShapes = ${list(allShapes.map(quote))}`);
        lines.push('            float[] blendShapeWeights.timeSamples = {', ...weights.map((w, f) => `                ${f}: ${list(Array.from(w, num))},`), '            }');
      }
      lines.push('        }');
      if (c.fps !== fps) notes.push(`clip ${c.name} is at ${c.fps} fps, the stage at ${fps}: its time codes are its frames`);
    });
    lines.push('    }');
  }
  const meshTaken = new Set(['Skeleton']);
  meshes.forEach((m, i) => {
    const skinned = J > 0 && m.skinJoints && m.skinWeights;
    const shapes = shapeTokens[i];
    const meshName = usdName(m.name || `mesh_${i}`, meshTaken);
    const meshPath = `${root}/${meshName}`;
    lines.push('', `    def Mesh ${quote(meshName)} (`);
    if (skinned || shapes.length) lines.push('        prepend apiSchemas = ["SkelBindingAPI"]');
    lines.push('    )', '    {');
    lines.push(`        point3f[] points = ${vec3s(m.positions)}`);
    meshTopology(lines, '        ', m, m.normals ?? vertexNormals(m.positions, m.indices));
    if (skinned) {
      // UsdSkel skins with bind^-1 * geomBindTransform; ours with this mesh's inverse bind matrices:
      // equal when geomBind = bind[j] * inverseBind[j] is the same for every joint the mesh uses.
      const used = [...new Set(Array.from(m.skinJoints).filter((_, k) => m.skinWeights[k] > 0))];
      const geomBind = used.length ? multiply(bind[used[0]], m.inverseBind.subarray(16 * used[0], 16 * used[0] + 16)) : new Float64Array([1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1]);
      const worst = Math.max(0, ...used.map((j) => Math.max(...multiply(bind[j], m.inverseBind.subarray(16 * j, 16 * j + 16)).map((v, k) => Math.abs(v - geomBind[k])))));
      if (worst > 1e-4) notes.push(`mesh ${m.name}: its bind pose differs from the skeleton's by up to ${worst.toExponential(2)}; skinned with the skeleton's`);
      lines.push(`        matrix4d primvars:skel:geomBindTransform = ${matrix(geomBind)}`);
      lines.push(`        int[] primvars:skel:jointIndices = ${list(Array.from(m.skinJoints))} (`, '            elementSize = 4', '            interpolation = "vertex"', '        )');
      lines.push(`        float[] primvars:skel:jointWeights = ${list(Array.from(m.skinWeights, num))} (`, '            elementSize = 4', '            interpolation = "vertex"', '        )');
    }
    if (skinned || shapes.length) lines.push(`        rel skel:skeleton = <${root}/Skeleton>`);
    if (shapes.length) {
      lines.push(`        uniform token[] skel:blendShapes = ${list(shapes.map(quote))}`);
      lines.push(`        rel skel:blendShapeTargets = ${list(shapes.map((t) => `<${meshPath}/${t}>`))}`);
      m.morphTargets.forEach((t, k) => {
        lines.push('', `        def BlendShape ${quote(shapes[k])}`, '        {', `            uniform vector3f[] offsets = ${vec3s(t.deltas)}`, '        }');
      });
    }
    lines.push('    }');
  });
  lines.push('}');
  return lines;
}

/**
 * A point cache as a stage: one Mesh "Root/<name>" with the frames' points and vertex normals as
 * time samples (time code = frame), triangles as faces.
 * positions: Float32Array #frames*#V*3; triangles: Uint32Array #F*3.
 */
/** start: the time code of the first frame (a shot's frame numbers, preroll --end-frame). */
export function usdaOfPointCache({ name = 'preroll', positions, triangles, frames, fps, start = 0 }) {
  const V = positions.length / frames / 3;
  if (!(frames >= 1) || !Number.isInteger(V) || V === 0) return { ok: false, error: 'a point cache needs whole frames of vertices' };
  const lines = [];
  header(lines, { defaultPrim: 'Root', fps, frames, start, comment: `Rigless point cache: ${frames} frames` });
  const frame = (f) => positions.subarray(f * V * 3, (f + 1) * V * 3);
  const indices = Uint32Array.from(triangles);
  lines.push('def Xform "Root"', '{', `    def Mesh ${quote(usdName(name, new Set()))}`, '    {');
  lines.push('        point3f[] points.timeSamples = {', ...Array.from({ length: frames }, (_, f) => `            ${start + f}: ${vec3s(frame(f))},`), '        }');
  lines.push('        normal3f[] normals (', '            interpolation = "vertex"', '        )');
  lines.push('        normal3f[] normals.timeSamples = {', ...Array.from({ length: frames }, (_, f) => `            ${start + f}: ${vec3s(vertexNormals(frame(f), indices))},`), '        }');
  meshTopology(lines, '        ', { indices }, null);
  lines.push('    }', '}', '');
  return { ok: true, bytes: new TextEncoder().encode(lines.join('\n')) };
}
