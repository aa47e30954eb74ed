// The pre-roll view's edits in the app state (state.preroll): what defines the result beyond the
// scalar parameters of wasm/js/params/preroll.mjs. Pure data, no meshes: every shape is rebuilt from
// the built-in sample, so a link stays small. The link codec validates it here (untrusted input,
// never throws); view.mjs turns it into core calls.
//
// preroll  { align: { rotate: [x, y, z] degrees (applied X then Y then Z), translate: [x, y, z] metres,
//                     scale }                the neutral's matrix when preroll.align is 'manual'
//            via: [{ source: 'proposed' | 'rig' | 'file' | 'url', at (rig only), name (file only), url (url only), frame }]
//                 intermediate shapes of the Poisson route, each at `frame`: 'proposed' is the core's
//                 proposal (sign-consistent path) for the pre-roll without intermediates; 'rig' is
//                 frame `at` of the rig route (with its pose fixes); 'file' a local file's mesh of the
//                 neutral's topology (a link only names it, as for preroll.files), 'url' such a mesh
//                 fetched from an http(s) URL (the link carries it)
//            fixes: [{ key, joint, rotate: [x, y, z] }]
//                 Pose Fix of the rig route: key pose `key` turns CMU joint `joint` by the rotation
//                 vector `rotate` (degrees, in the joint's own frame)
//            files: { neutral, target }   names of the local files of preroll.shape 'file': a link
//                 cannot carry the files, only says which they were
//            urls: { neutral, target }    http(s) URLs (absolute or relative to the page) of the shapes of
//                 preroll.shape 'file' fetched from the web, which a link reopens ('' = a local file)
//            shotFile: name of the local shot file(s) of preroll.shot 'file' ('' otherwise), said to
//                 whoever opens the link (web/views/preroll/shot.mjs)
//            shotUrl: http(s) URL of the shot of preroll.shot 'file' fetched from the web ('' = a local
//                 file), which a link reopens: a GLB/glTF, or an OBJ sequence as a printf-style pattern
//                 (name.%04d.obj) of frames 0 .. shotFrames-1
//            shotFrames: the pattern's frame count (0 for a single file) }
import { urlProblem } from '../../app/content.mjs';

export const MAX_VIA = 8;
export const MAX_FIXES = 64;
export const VIA_SOURCES = ['proposed', 'rig', 'file', 'url'];
export const SHAPES = ['neutral', 'target'];
const MAX_FRAME = 240; // preroll.frames' maximum
/** A shot URL's frame number: printf-style %d or %0Nd (name.%04d.obj). */
export const SHOT_PATTERN = /%(0[1-9])?d/;
export const MAX_SHOT_URL_FRAMES = 1000;
const MAX_KEY = 15;
const RANGES = { rotate: [-180, 180], translate: [-100, 100], scale: [0.01, 100] };

export const defaultAlign = () => ({ rotate: [0, 0, 0], translate: [0, 0, 0], scale: 1 });
export const defaultPreroll = () => ({ align: defaultAlign(), via: [], fixes: [], files: { neutral: '', target: '' }, shotFile: '', urls: { neutral: '', target: '' }, shotUrl: '', shotFrames: 0 });

const isObject = (v) => typeof v === 'object' && v !== null && !Array.isArray(v);
const finite = (v) => typeof v === 'number' && Number.isFinite(v);
const vec3In = (v, [lo, hi]) => Array.isArray(v) && v.length === 3 && v.every((x) => finite(x) && x >= lo && x <= hi);
const frameOk = (f) => Number.isInteger(f) && f >= 0 && f <= MAX_FRAME;

/** Untrusted value → { preroll, problems }; bad parts fall back to their defaults, bad list entries are dropped. */
export function validatePreroll(raw) {
  const preroll = defaultPreroll();
  const problems = [];
  if (raw === undefined) return { preroll, problems };
  if (!isObject(raw)) return { preroll, problems: ['preroll: expected an object'] };
  if (raw.align !== undefined) {
    const a = raw.align;
    if (isObject(a) && vec3In(a.rotate, RANGES.rotate) && vec3In(a.translate, RANGES.translate) && finite(a.scale) && a.scale >= RANGES.scale[0] && a.scale <= RANGES.scale[1])
      preroll.align = { rotate: [...a.rotate], translate: [...a.translate], scale: a.scale };
    else problems.push('preroll.align: expected { rotate: 3 degrees in [-180, 180], translate: 3 metres in [-100, 100], scale in [0.01, 100] }, using none');
  }
  if (raw.via !== undefined) {
    const list = Array.isArray(raw.via) ? raw.via : [];
    const named = (v) => typeof v.name === 'string' && v.name.length > 0 && v.name.length <= 256;
    const linked = (v) => typeof v.url === 'string' && !urlProblem(v.url);
    const ok = (v) => isObject(v) && VIA_SOURCES.includes(v.source) && frameOk(v.frame) && (v.source !== 'rig' || frameOk(v.at)) &&
      (v.source !== 'file' || named(v)) && (v.source !== 'url' || linked(v));
    const good = list.slice(0, MAX_VIA).filter(ok);
    const entry = {
      rig: (v) => ({ source: 'rig', at: v.at, frame: v.frame }), file: (v) => ({ source: 'file', name: v.name, frame: v.frame }),
      url: (v) => ({ source: 'url', url: v.url, frame: v.frame }), proposed: (v) => ({ source: 'proposed', frame: v.frame }),
    };
    preroll.via = good.map((v) => entry[v.source](v));
    for (const v of list.slice(0, MAX_VIA)) if (isObject(v) && v.source === 'url' && !linked(v)) problems.push(`preroll.via: intermediate shape dropped: ${urlProblem(v.url)}`);
    if (!Array.isArray(raw.via) || good.length !== list.length) problems.push(`preroll.via: bad or extra intermediate shapes dropped (at most ${MAX_VIA})`);
  }
  if (raw.fixes !== undefined) {
    const list = Array.isArray(raw.fixes) ? raw.fixes : [];
    const ok = (f) => isObject(f) && Number.isInteger(f.key) && f.key >= 0 && f.key <= MAX_KEY &&
      typeof f.joint === 'string' && /^[a-z]{1,32}$/.test(f.joint) && vec3In(f.rotate, RANGES.rotate);
    const good = list.slice(0, MAX_FIXES).filter(ok);
    preroll.fixes = good.map(({ key, joint, rotate }) => ({ key, joint, rotate: [...rotate] }));
    if (!Array.isArray(raw.fixes) || good.length !== list.length) problems.push(`preroll.fixes: bad or extra pose fixes dropped (at most ${MAX_FIXES})`);
  }
  if (raw.files !== undefined) {
    const f = raw.files;
    const name = (v) => typeof v === 'string' && v.length <= 256;
    if (isObject(f) && name(f.neutral) && name(f.target)) preroll.files = { neutral: f.neutral, target: f.target };
    else problems.push('preroll.files: expected { neutral, target } file names');
  }
  if (raw.urls !== undefined) {
    if (!isObject(raw.urls)) problems.push('preroll.urls: expected { neutral, target } URLs');
    else
      for (const which of SHAPES) {
        const url = raw.urls[which] ?? '';
        const problem = url === '' ? '' : urlProblem(url);
        if (problem) problems.push(`preroll.urls.${which}: ${problem}; the ${which} is not loaded`);
        else preroll.urls[which] = url;
      }
  }
  if (raw.shotFile !== undefined) {
    if (typeof raw.shotFile === 'string' && raw.shotFile.length <= 256) preroll.shotFile = raw.shotFile;
    else problems.push('preroll.shotFile: expected a file name');
  }
  if (raw.shotUrl !== undefined || raw.shotFrames !== undefined) {
    const problem = raw.shotUrl === '' || raw.shotUrl === undefined ? (raw.shotFrames ? 'a frame count without a shot URL' : '') : shotUrlProblem(raw.shotUrl, raw.shotFrames ?? 0);
    if (problem) problems.push(`preroll.shotUrl: ${problem}; the shot is not loaded`);
    else if (raw.shotUrl) Object.assign(preroll, { shotUrl: raw.shotUrl, shotFrames: raw.shotFrames ?? 0 });
  }
  for (const key of Object.keys(raw)) if (!(key in preroll)) problems.push(`preroll: unknown field '${key.slice(0, 40)}' ignored`);
  return { preroll, problems };
}

/**
 * Why a shot URL (untrusted) with its frame count cannot be fetched, or '': a URL of one GLB/glTF
 * (frames 0), or one printf-style frame pattern (SHOT_PATTERN) with 2..MAX_SHOT_URL_FRAMES frames.
 */
export function shotUrlProblem(url, frames) {
  const problem = urlProblem(url);
  if (problem) return problem;
  const matches = url.match(new RegExp(SHOT_PATTERN.source, 'g'))?.length ?? 0;
  if (matches > 1) return `${url.slice(0, 80)} has ${matches} frame patterns (%d, %04d): one at most`;
  if (matches === 0) return frames === 0 ? '' : 'a frame count is only for a URL pattern such as name.%04d.obj';
  if (!Number.isInteger(frames) || frames < 2 || frames > MAX_SHOT_URL_FRAMES) return `the URL pattern ${url.slice(0, 80)} needs its frame count, 2..${MAX_SHOT_URL_FRAMES} (frames 0 .. count-1)`;
  return '';
}

/**
 * The state's shapes a link cannot carry (local files) → ['neutral rest.obj', 'intermediate arm.obj', …];
 * [] when the link reopens exactly this result. params: the state's parameters.
 */
export function localShapes(preroll, params) {
  const ends = params['preroll.shape'] === 'file' ? SHAPES.filter((w) => !preroll.urls[w]).map((w) => `${w} ${preroll.files[w] || '(not loaded)'}`) : [];
  const shot = params['preroll.shot'] === 'file' && !preroll.shotUrl ? [`shot ${preroll.shotFile || '(not loaded)'}`] : [];
  return [...ends, ...preroll.via.filter((v) => v.source === 'file').map((v) => `intermediate ${v.name}`), ...shot];
}

/** The fix list with (key, joint) set to `rotate` (an all-zero rotation removes it). */
export function setFix(fixes, key, joint, rotate) {
  const rest = fixes.filter((f) => f.key !== key || f.joint !== joint);
  return rotate.every((x) => x === 0) ? rest : [...rest, { key, joint, rotate: [...rotate] }];
}

/** Column-major 4x4 (16 numbers) of align: x' = T + R (s x), R = Rz Ry Rx (degrees). */
export function alignMatrix({ rotate, translate, scale }) {
  const [a, b, c] = rotate.map((d) => (d * Math.PI) / 180);
  const [ca, sa, cb, sb, cc, sc] = [Math.cos(a), Math.sin(a), Math.cos(b), Math.sin(b), Math.cos(c), Math.sin(c)];
  // Rz(c) Ry(b) Rx(a), row by row.
  const R = [
    [cc * cb, cc * sb * sa - sc * ca, cc * sb * ca + sc * sa],
    [sc * cb, sc * sb * sa + cc * ca, sc * sb * ca - cc * sa],
    [-sb, cb * sa, cb * ca],
  ];
  const m = new Array(16).fill(0);
  for (let col = 0; col < 3; col++) for (let row = 0; row < 3; row++) m[col * 4 + row] = R[row][col] * scale;
  m[12] = translate[0];
  m[13] = translate[1];
  m[14] = translate[2];
  m[15] = 1;
  return m;
}

/** Unit quaternion [x, y, z, w] of a rotation vector in degrees (axis × angle). */
export function rotationQuaternion(rotate) {
  const angle = (Math.hypot(...rotate) * Math.PI) / 180;
  if (angle === 0) return [0, 0, 0, 1];
  const s = Math.sin(angle / 2) / ((angle * 180) / Math.PI);
  return [rotate[0] * s, rotate[1] * s, rotate[2] * s, Math.cos(angle / 2)];
}
