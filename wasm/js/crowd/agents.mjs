// AGENTS.json for `rigless adapt --agents`: a list of
//   { "clip": PATH or sample:NAME, "position": [x, z], "heading": DEGREES, "offset": FRAMES, "frames": N }
// (offset and frames optional). Relative clip paths are relative to the AGENTS.json file.
import { dirname, isAbsolute, join } from 'node:path';

const fields = ['clip', 'position', 'heading', 'offset', 'frames'];
const show = (v) => (v === undefined ? 'nothing' : JSON.stringify(v));
const wholeAtLeast = (v, min) => Number.isInteger(v) && v >= min;

/**
 * text: the file's contents; where: its path (for messages and relative clips).
 * Returns { ok, agents: [{ index, clip (as written), path (resolved), x, z, heading, offset, frames }] }
 * or { ok: false, error } naming the agent index and the field.
 */
export function parseAgents(text, where) {
  let list;
  try {
    list = JSON.parse(text);
  } catch (e) {
    return { ok: false, error: `${where}: not JSON (${e.message})` };
  }
  if (!Array.isArray(list)) return { ok: false, error: `${where}: expected a list of agents [{ "clip", "position": [x, z], "heading", "offset" }]` };
  if (list.length === 0) return { ok: false, error: `${where}: the list of agents is empty` };
  const agents = [];
  for (const [index, a] of list.entries()) {
    const bad = (what) => ({ ok: false, error: `${where}: agent ${index}: ${what}` });
    if (a === null || typeof a !== 'object' || Array.isArray(a)) return bad(`expected an object { clip, position, heading, offset }, got ${show(a)}`);
    const unknown = Object.keys(a).find((k) => !fields.includes(k));
    if (unknown) return bad(`unknown field "${unknown}" (known: ${fields.join(', ')})`);
    if (typeof a.clip !== 'string' || a.clip === '') return bad(`"clip" must be a BVH/GLB/glTF path or sample:NAME, got ${show(a.clip)}`);
    const p = a.position;
    if (!Array.isArray(p) || p.length !== 2 || !p.every(Number.isFinite)) return bad(`"position" must be [x, z] in metres, got ${show(p)}`);
    if (!Number.isFinite(a.heading)) return bad(`"heading" must be a number of degrees, got ${show(a.heading)}`);
    const offset = a.offset ?? 0;
    if (!wholeAtLeast(offset, 0)) return bad(`"offset" must be a whole number of frames >= 0, got ${show(a.offset)}`);
    const frames = a.frames ?? -1;
    if (a.frames !== undefined && !wholeAtLeast(frames, 3)) return bad(`"frames" must be a whole number >= 3, got ${show(a.frames)}`);
    const path = a.clip.startsWith('sample:') || isAbsolute(a.clip) ? a.clip : join(dirname(where), a.clip);
    agents.push({ index, clip: a.clip, path, x: p[0], z: p[1], heading: a.heading, offset, frames });
  }
  return { ok: true, agents };
}

/** Output file of an agent in DIR: agent-0007.glb (indices padded to the longest). */
export const agentFile = (index, count) => `agent-${String(index).padStart(Math.max(4, String(count - 1).length), '0')}.glb`;
