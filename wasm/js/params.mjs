// The one parameter registry. The page's panel, the share-link codec, the CLI's --set and the
// reports all read parameter definitions from here, so a parameter is defined exactly once.
//
// A group is { group, label, params: [definition] }; a definition is
//   { name, default, min?, max?, step?, unit?, help, options? }
// Its type follows from its default: boolean, number (needs min and max) or string (needs options).
// A parameter's key is "<group>.<name>", e.g. "view.speed". Each job issue adds one file under
// ./params/ and one line to `builtinGroups` below.
import view from './params/view.mjs';
import terrain from './params/terrain.mjs';
import preroll from './params/preroll.mjs';

const builtinGroups = [view, terrain, preroll];

const groups = new Map(); // group name -> { group, label, params: [full definition] }
const byKey = new Map(); // key -> full definition

function typeOf(def) {
  if (typeof def.default === 'boolean') return 'boolean';
  if (typeof def.default === 'number') return 'number';
  if (typeof def.default === 'string') return 'string';
  return null;
}

/** Checks a definition; returns a message saying what is wrong, or '' when it is usable. */
function definitionProblem(def) {
  if (!/^[A-Za-z][A-Za-z0-9]*$/.test(def.name ?? '')) return `bad parameter name '${def.name}'`;
  if (typeof def.help !== 'string' || !def.help) return `${def.name}: help text is missing`;
  const type = typeOf(def);
  if (!type) return `${def.name}: default must be a boolean, number or string`;
  if (type === 'number') {
    if (!(Number.isFinite(def.min) && Number.isFinite(def.max) && def.min <= def.max)) return `${def.name}: needs finite min <= max`;
    if (!(def.default >= def.min && def.default <= def.max)) return `${def.name}: default outside [min, max]`;
  }
  if (type === 'string' && !(Array.isArray(def.options) && def.options.includes(def.default)))
    return `${def.name}: a string parameter needs options that include its default`;
  return '';
}

/** Adds a group of parameters. Definitions are code, so a bad one is a programmer error: it throws. */
export function registerGroup({ group, label = group, params }) {
  if (!/^[a-z][A-Za-z0-9]*$/.test(group ?? '')) throw new Error(`params: bad group name '${group}'`);
  if (groups.has(group)) throw new Error(`params: group '${group}' is registered twice`);
  const full = params.map((def) => {
    const problem = definitionProblem(def);
    if (problem) throw new Error(`params: group '${group}': ${problem}`);
    return Object.freeze({ step: undefined, unit: '', ...def, key: `${group}.${def.name}`, group, type: typeOf(def) });
  });
  groups.set(group, Object.freeze({ group, label, params: Object.freeze(full) }));
  for (const def of full) byKey.set(def.key, def);
}

for (const g of builtinGroups) registerGroup(g);

/** [{ group, label, params: [definition with key, group, type] }] in registration order. */
export const paramGroups = () => [...groups.values()];

/** Every parameter definition, in registration order. */
export const paramList = () => [...byKey.values()];

/** The definition of one parameter key ("view.speed"), or undefined. */
export const param = (key) => byKey.get(key);

/** { key: default } for every parameter. */
export function paramDefaults() {
  return Object.fromEntries(paramList().map((d) => [d.key, d.default]));
}

/**
 * Validates one untrusted value for a key.
 * Returns { ok: true, value, problem? } (problem set when a number was clamped into range) or
 * { ok: false, problem } (unknown key, wrong type, not an option).
 */
export function checkParam(key, value) {
  const def = byKey.get(key);
  if (!def) return { ok: false, problem: `unknown parameter '${key}'` };
  if (def.type === 'number') {
    if (typeof value !== 'number' || !Number.isFinite(value)) return { ok: false, problem: `${key}: expected a number, got ${show(value)}` };
    const clamped = Math.min(def.max, Math.max(def.min, value));
    if (clamped !== value) return { ok: true, value: clamped, problem: `${key}: ${value} is outside [${def.min}, ${def.max}], using ${clamped}` };
    return { ok: true, value };
  }
  if (def.type === 'boolean') {
    if (typeof value !== 'boolean') return { ok: false, problem: `${key}: expected true or false, got ${show(value)}` };
    return { ok: true, value };
  }
  if (!def.options.includes(value)) return { ok: false, problem: `${key}: expected one of ${def.options.join(', ')}, got ${show(value)}` };
  return { ok: true, value };
}

/**
 * Validates an untrusted { key: value } object against the registry.
 * Returns { values, problems }: values has every key (defaults where missing or invalid);
 * problems lists, in words, what was dropped, replaced or clamped.
 */
export function validateParams(raw) {
  const values = paramDefaults();
  const problems = [];
  if (raw === undefined) return { values, problems };
  if (!isPlainObject(raw)) return { values, problems: [`parameters: expected an object, got ${show(raw)}`] };
  for (const [key, value] of Object.entries(raw)) {
    const r = checkParam(key, value);
    if (r.problem) problems.push(r.problem + (r.ok ? '' : byKey.has(key) ? `, using the default ${byKey.get(key).default}` : ', ignored'));
    if (r.ok) values[key] = r.value;
  }
  return { values, problems };
}

/** Parses a CLI setting "key=value" → { ok, key, value } or { ok: false, error }. */
export function parseSetting(text) {
  const eq = String(text).indexOf('=');
  if (eq <= 0) return { ok: false, error: `--set ${text}: expected key=value` };
  const key = text.slice(0, eq).trim();
  const raw = text.slice(eq + 1).trim();
  const def = byKey.get(key);
  if (!def) return { ok: false, error: `--set ${text}: unknown parameter '${key}' (known: ${[...byKey.keys()].join(', ')})` };
  let value = raw;
  if (def.type === 'number') value = raw === '' ? NaN : Number(raw);
  if (def.type === 'boolean') value = raw === 'true' ? true : raw === 'false' ? false : raw;
  const r = checkParam(key, value);
  if (!r.ok) return { ok: false, error: `--set ${text}: ${r.problem}` };
  // A refused setting names the range and uses nothing in its place.
  if (r.problem) return { ok: false, error: `--set ${text}: ${key}: ${value} is outside [${def.min}, ${def.max}]` };
  return { ok: true, key, value: r.value };
}

/** One line per parameter, for `--help` and reports: "view.speed = 1 ×  [0.05, 4]  Playback speed …". */
export function describeParams(values = paramDefaults()) {
  return paramList().map((d) => {
    const range = d.type === 'number' ? `  [${d.min}, ${d.max}]` : d.type === 'string' ? `  {${d.options.join('|')}}` : '';
    return `${d.key} = ${values[d.key]}${d.unit ? ' ' + d.unit : ''}${range}  ${d.help}`;
  });
}

function isPlainObject(v) {
  return typeof v === 'object' && v !== null && !Array.isArray(v);
}

function show(v) {
  const s = typeof v === 'string' ? JSON.stringify(v) : String(v);
  return s.length > 40 ? s.slice(0, 37) + '...' : s;
}
