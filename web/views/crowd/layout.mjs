// Where the crowd's agents stand and when they start: a seeded grid behind the clip's start.
// Pure functions, no core, no three.js: the page and the tests use the same numbers.
//
// An agent is { position: [x, z], heading: DEGREES, offset: FRAMES } as in `rigless adapt --agents`
// (wasm/js/crowd/agents.mjs; the core's place_clip.h moves the clip): the clip's start goes to
// `position`, it walks towards `heading` about +Y (0 = +Z, 90 = +X), and it starts `offset` frames late.

/** A uniform number in [0, 1) from (seed, agent, draw): a hash, so agent i never depends on the count. */
export function unitRandom(seed, agent, draw) {
  let h = (Math.imul(seed | 0, 0x9e3779b1) ^ Math.imul(agent + 1, 0x85ebca6b) ^ Math.imul(draw + 1, 0xc2b2ae35)) >>> 0;
  h = Math.imul(h ^ (h >>> 16), 0x7feb352d);
  h = Math.imul(h ^ (h >>> 15), 0x846ca68b);
  return ((h ^ (h >>> 16)) >>> 0) / 2 ** 32;
}

/**
 * crowd: a validated state.crowd (crowd-state.mjs); walk: { start: [x, z], heading: DEGREES } of the
 * clip (where it starts and the way it walks). Returns the agents, row by row: the front row is
 * centred on the start across the walk, the other rows stand behind it (so every agent starts on
 * the ground before the walk view's feature, as the clip does), each agent moved by up to
 * ±jitter·spacing across and up to jitter·spacing back, turned by up to ±headingJitter from the
 * walk's heading and delayed by
 * 0 … offsetMax frames.
 */
export function layoutCrowd(crowd, walk) {
  const { count, spacing, jitter, headingJitter, offsetMax, seed } = crowd;
  const cols = Math.ceil(Math.sqrt(count));
  const h = (walk.heading * Math.PI) / 180;
  const fx = Math.sin(h), fz = Math.cos(h); // forward
  const rx = -fz, rz = fx; // across (the figure's right)
  const agents = [];
  for (let i = 0; i < count; ++i) {
    const r = (k) => unitRandom(seed, i, k) * 2 - 1;
    const across = ((i % cols) - (cols - 1) / 2 + r(0) * jitter) * spacing;
    const ahead = -(Math.floor(i / cols) + unitRandom(seed, i, 1) * jitter) * spacing; // jitter backwards only
    agents.push({
      position: [walk.start[0] + across * rx + ahead * fx, walk.start[1] + across * rz + ahead * fz],
      heading: walk.heading + r(2) * headingJitter,
      offset: Math.min(offsetMax, Math.floor(unitRandom(seed, i, 3) * (offsetMax + 1))),
    });
  }
  return agents;
}

/**
 * Where a point [x, z] of the clip (model space) goes for an agent: turned about the walk's start
 * by the agent's heading minus the walk's, then moved with the start to the agent's position.
 */
export function agentPoint(agent, walk, x, z) {
  const turn = ((agent.heading - walk.heading) * Math.PI) / 180;
  const c = Math.cos(turn), s = Math.sin(turn);
  const dx = x - walk.start[0], dz = z - walk.start[1];
  return [agent.position[0] + c * dx + s * dz, agent.position[1] - s * dx + c * dz];
}

/**
 * The clip frame an agent shows at timeline frame `frame` (fractional): it holds its first frame
 * until its offset has passed; then it plays, wrapping over the clip when `loop`, else stopping at
 * the last frame. frames: the clip's frame count.
 */
export function agentFrame(frame, offset, frames, loop) {
  const last = Math.max(0, frames - 1);
  const local = frame - offset;
  if (last === 0 || local <= 0) return 0;
  if (!loop) return Math.min(local, last);
  return local % last;
}

/** xz bounds { x0, x1, z0, z1 } of points [[x, z], …], padded by `margin`. */
export function boundsOf(points, margin = 0) {
  let x0 = Infinity, x1 = -Infinity, z0 = Infinity, z1 = -Infinity;
  for (const [x, z] of points) {
    x0 = Math.min(x0, x); x1 = Math.max(x1, x);
    z0 = Math.min(z0, z); z1 = Math.max(z1, z);
  }
  return { x0: x0 - margin, x1: x1 + margin, z0: z0 - margin, z1: z1 + margin };
}

/** World xz bounds of every agent's walk: the clip's model-space bounds `walkBounds` moved to each agent. */
export function crowdBounds(agents, walk, walkBounds) {
  const { x0, x1, z0, z1 } = walkBounds;
  const corners = [];
  for (const a of agents) for (const [x, z] of [[x0, z0], [x0, z1], [x1, z0], [x1, z1]]) corners.push(agentPoint(a, walk, x, z));
  return boundsOf(corners);
}
