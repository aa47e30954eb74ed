// The page's crowd as AGENTS.json for `rigless adapt --agents` (wasm/js/crowd/agents.mjs reads it),
// so the same crowd can be adapted headless. Pure functions, no DOM: the tests use them as the page does.
// The layout's agents (layout.mjs) already have the CLI's fields; the page's workers place each clip
// at position and heading, and the drawing delays it by offset, as the CLI's hold of the first pose does.
import { baseName } from '../../app/content.mjs';

/**
 * The clip as AGENTS.json names it: `sample:NAME` for a built-in sample, else the loaded file's
 * name (a URL's last path segment), which the supervisor puts beside the AGENTS.json.
 */
export const clipPathOf = (content) =>
  content.kind === 'sample' ? `sample:${content.name}` : content.kind === 'url' ? baseName(content.url) : content.name;

/** agents: layoutCrowd's [{ position: [x, z], heading, offset }]; clip: clipPathOf(content) → AGENTS.json text, one agent a line. */
export function agentsJson(agents, clip) {
  const lines = agents.map(({ position: [x, z], heading, offset }) => JSON.stringify({ clip, position: [x, z], heading, offset }));
  return `[\n${lines.join(',\n')}\n]\n`;
}
