#!/usr/bin/env node
// npm run bench [-- --json FILE] [--markdown FILE] [--only CASE]
// Runs every tests/bench/cases/*.mjs in one process and prints one table; each row compares an
// implementation (our WASM, our native build, peers) on the same case. Ratios, all measured in
// this same run: each WASM row against our native build of the same work, and every row
// against the fastest implementation of the case that is not ours (the peer).
import { execFileSync } from 'node:child_process';
import { existsSync, readdirSync, writeFileSync } from 'node:fs';
import { cpus, loadavg, release, totalmem } from 'node:os';
import { fileURLToPath } from 'node:url';
import { join } from 'node:path';
import { loadCore } from '../../wasm/js/core.mjs';

const here = fileURLToPath(new URL('.', import.meta.url));
const root = join(here, '..', '..');
const dataDir = join(root, '..', 'shared', 'data');
const args = process.argv.slice(2);
const jsonOut = args.includes('--json') ? args[args.indexOf('--json') + 1] : null;
const markdownOut = args.includes('--markdown') ? args[args.indexOf('--markdown') + 1] : null;
const only = args.includes('--only') ? args[args.indexOf('--only') + 1] : null;

/** Calls fn repeatedly for at least minMs (after a warm-up) and returns calls per second. */
function timeIt(fn, { minMs = 500 } = {}) {
  fn();
  let calls = 0;
  const start = performance.now();
  let elapsed = 0;
  while (elapsed < minMs) {
    fn();
    calls++;
    elapsed = performance.now() - start;
  }
  return (calls * 1000) / elapsed;
}

const ctx = {
  core: await loadCore(),
  hasData: existsSync(dataDir),
  dataPath: (rel) => join(dataDir, rel),
  nativeBin: (name) => join(root, 'wasm', 'build', 'native', 'bin', name),
  /** Runs a native benchmark program and parses the JSON it prints. */
  runNative: (name, argv) => JSON.parse(execFileSync(ctx.nativeBin(name), argv, { encoding: 'utf8' })),
  timeIt,
};
// The machine may be shared: the load at the start and the end tells a slow run from a slow core.
const load = () => loadavg().map((x) => x.toFixed(2)).join(' ');
const startedAt = new Date();
const loadAtStart = load();
console.log(`${cpus().length} cores; load average (1, 5, 15 min) at the start ${load()}`);
if (!ctx.hasData) console.warn(`*** ${dataDir} is absent: cases on real files are skipped ***`);

// What the cases print besides their rows (e.g. terrain quality) also goes into the Markdown file.
const caseLines = [];
const print = console.log;
console.log = (...parts) => {
  caseLines.push(parts.join(' '));
  print(...parts);
};
const rows = [];
const caseFiles = readdirSync(join(here, 'cases')).filter((f) => f.endsWith('.mjs')).sort();
for (const file of caseFiles) {
  if (only && !file.startsWith(only)) continue;
  const mod = await import(join(here, 'cases', file));
  try {
    rows.push(...(await mod.run(ctx)));
  } catch (e) {
    console.error(`bench case ${file} failed: ${e.stack ?? e}`);
    process.exitCode = 1;
  }
}

console.log = print;

// Ratio of each row's speed to the fastest row of the same case that is not ours (the peer).
const ours = (impl) => impl.startsWith('rigless');
for (const r of rows) {
  const peers = rows.filter((p) => p.case === r.case && !ours(p.impl) && p.ops_per_s > 0);
  const best = peers.sort((a, b) => b.ops_per_s - a.ops_per_s)[0];
  r.vs_peer = best ? r.ops_per_s / best.ops_per_s : null;
  r.peer = best?.impl ?? null;
}
// Each WASM row against the native build of the same work: the native row whose name after
// 'rigless-native' is this row's after 'rigless-wasm', or its start before a parenthesis.
const rest = (impl, prefix) => (impl.startsWith(prefix) ? impl.slice(prefix.length) : null);
for (const r of rows) {
  const w = rest(r.impl, 'rigless-wasm');
  const native = w == null ? null : rows.find((n) => {
    const k = n.case === r.case ? rest(n.impl, 'rigless-native') : null;
    return k != null && n.ops_per_s > 0 && (w === k || w.startsWith(`${k} (`));
  });
  r.vs_native = native ? r.ops_per_s / native.ops_per_s : null;
}

const fmt = (x, d = 3) => (x == null ? '-' : Math.abs(x) >= 1000 ? x.toExponential(3) : x.toPrecision(d + 1));
const header = ['case', 'impl', 'ops/s', 'error', 'vs native', 'vs fastest peer'];
const table = rows.map((r) => [r.case, r.impl, fmt(r.ops_per_s), fmt(r.error), r.vs_native == null ? '-' : `${r.vs_native.toFixed(2)}x`,
  r.vs_peer == null ? '-' : `${r.vs_peer.toFixed(2)}x ${r.peer}`]);
const widths = header.map((h, i) => Math.max(h.length, ...table.map((t) => String(t[i]).length)));
const line = (cells) => cells.map((c, i) => String(c).padEnd(widths[i])).join('  ');
const loadAtEnd = load();
console.log(`\nload average (1, 5, 15 min) at the end ${loadAtEnd}`);
console.log(line(header));
console.log(widths.map((w) => '-'.repeat(w)).join('  '));
for (const t of table) console.log(line(t));
// The speed targets (issue 16), read off this run's ratios and wall times; load average with them,
// as other work on a shared machine slows the WASM and native rows alike but not the wall time.
const targets = [
  { what: 'forward kinematics, WASM / native', row: (r) => r.case.startsWith('fk ') && r.impl === 'rigless-wasm', value: (r) => r.vs_native, ok: (v) => v >= 0.6, goal: '>= 0.60x' },
  { what: 'terrain adaptation, WASM / native', row: (r) => r.case.startsWith('terrain adapt ') && r.impl === 'rigless-wasm', value: (r) => r.vs_native, ok: (v) => v >= 0.8, goal: '>= 0.80x' },
  { what: 'crowd wall time, WASM', row: (r) => r.case.startsWith('crowd ') && r.impl === 'rigless-wasm', value: (r) => r.wall_s, ok: (v) => v <= 6, goal: '<= 6 s', unit: ' s' },
  // CPU time per agent-frame does not grow with the machine's load as the wall time does.
  { what: 'crowd, WASM CPU µs per agent-frame', row: (r) => r.case.startsWith('crowd ') && r.impl === 'rigless-wasm', value: (r) => (1e6 * r.cpu_s) / r.agent_frames },
  { what: 'crowd, native CPU µs per agent-frame', row: (r) => r.case.startsWith('crowd ') && r.impl === 'rigless-native', value: (r) => (1e6 * r.cpu_s) / r.agent_frames },
  { what: 'terrain adaptation, WASM µs per frame', row: (r) => r.case.startsWith('terrain adapt ') && r.impl === 'rigless-wasm', value: (r) => 1e6 / r.ops_per_s },
  { what: 'terrain adaptation, native µs per frame', row: (r) => r.case.startsWith('terrain adapt ') && r.impl === 'rigless-native', value: (r) => 1e6 / r.ops_per_s },
];
const checks = targets.map((t) => ({ ...t, r: rows.find(t.row) })).filter((t) => t.r && t.value(t.r) != null);
if (checks.length) {
  console.log(`\ntargets (load average ${load()}):`);
  for (const t of checks) {
    const v = t.value(t.r);
    const shown = t.unit ? `${v.toFixed(2)}${t.unit}` : t.goal?.endsWith('x') ? `${v.toFixed(2)}x` : v.toFixed(1);
    console.log(`  ${t.what.padEnd(44)} ${shown.padStart(8)}${t.goal ? `  (target ${t.goal}: ${t.ok(v) ? 'met' : 'NOT met'})` : ''}`);
  }
}
if (jsonOut) {
  writeFileSync(jsonOut, JSON.stringify({ results: rows }, null, 2));
  console.log(`\nwrote ${jsonOut}`);
}
if (markdownOut) {
  writeFileSync(markdownOut, markdown());
  console.log(`\nwrote ${markdownOut}`);
}

/** The run as Markdown: machine and load, then one table per case with every row and ratio. */
function markdown() {
  const cell = (x) => String(x).replaceAll('|', '\\|').replaceAll('\n', ' ');
  const mdRow = (cells) => `| ${cells.map(cell).join(' | ')} |`;
  let commit = 'unknown';
  try {
    commit = execFileSync('git', ['rev-parse', '--short', 'HEAD'], { cwd: root, encoding: 'utf8', stdio: ['ignore', 'pipe', 'ignore'] }).trim();
  } catch {
    // not a git checkout
  }
  const known = new Set(['case', 'impl', 'ops_per_s', 'error', 'vs_native', 'vs_peer', 'peer']);
  const extra = (r) => Object.entries(r).filter(([k, v]) => !known.has(k) && v != null)
    .map(([k, v]) => `${k} ${typeof v === 'number' ? fmt(v) : v}`).join(', ');
  const out = [
    '# Measured',
    '',
    'Written by `npm run bench -- --markdown docs/measured.md`; every figure below is from that one run.',
    'ops/s and error are defined per case in `tests/bench/cases/*.mjs`; ratios compare rows of the same run.',
    '',
    mdRow(['', '']),
    mdRow(['---', '---']),
    mdRow(['date (UTC)', startedAt.toISOString().replace('T', ' ').slice(0, 16)]),
    mdRow(['commit', commit]),
    mdRow(['CPU', `${cpus()[0]?.model ?? 'unknown'}, ${cpus().length} cores`]),
    mdRow(['memory', `${(totalmem() / 2 ** 30).toFixed(1)} GiB`]),
    mdRow(['system', `${process.platform} ${release()}`]),
    mdRow(['node', process.version]),
    mdRow(['load average (1, 5, 15 min)', `${loadAtStart} at the start, ${loadAtEnd} at the end`]),
    mdRow(['real data', ctx.hasData ? 'present' : 'absent: cases on real files skipped']),
  ];
  for (const name of [...new Set(rows.map((r) => r.case))]) {
    out.push('', `## ${name}`, '', mdRow(header.slice(1).concat('other')), mdRow(header.slice(1).concat('other').map(() => '---')));
    rows.forEach((r, i) => {
      if (r.case === name) out.push(mdRow(table[i].slice(1).concat(extra(r) || '-')));
    });
  }
  if (caseLines.length) out.push('', '## What the cases printed', '', '```', ...caseLines.map((l) => l.replace(/^\n+/, '')), '```');
  return `${out.join('\n')}\n`;
}
