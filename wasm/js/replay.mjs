// Reproducible CLI runs: every report holds the tool version, each input's path, size
// and SHA-256, every parameter (defaults written out) and the full argument list, so that
// `rigless <command> --replay REPORT.json` re-runs from the report alone and checks that it wrote
// the same bytes. Node only (the CLI): hashing by node:crypto.
import { createHash } from 'node:crypto';
import { readFileSync } from 'node:fs';
import { resolve } from 'node:path';
import { CliError } from './cli-context.mjs';

/** Lower-case hex SHA-256 of bytes (Uint8Array) or of a string as UTF-8, as written to disk. */
export const sha256 = (data) => createHash('sha256').update(data).digest('hex');

let version = null;
/** { rigless: the package version, core: SHA-256 of rigless_core.wasm (what computes every output) }. */
export function toolVersion() {
  version ??= {
    rigless: JSON.parse(readFileSync(new URL('../../package.json', import.meta.url), 'utf8')).version,
    core: sha256(readFileSync(new URL('./generated/rigless_core.wasm', import.meta.url))),
  };
  return version;
}

/** An input path as the replay reads it: absolute, built-in samples (`sample:NAME`) as they are. */
export const inputPath = (path) => (path.startsWith('sample:') ? path : resolve(path));

/**
 * A CLI context that records what a run reads and writes:
 * ctx.io = { inputs: [{ path, absolute, size, sha256 } or { path, builtin: true }], outputs: [{ path, size, sha256, side? }] }.
 */
export function recording(ctx) {
  const io = { inputs: [], outputs: [] };
  const seen = new Set();
  const rec = {
    ...ctx,
    io,
    readInput(path) {
      const bytes = ctx.readInput(path);
      const absolute = resolve(path);
      if (!seen.has(absolute)) io.inputs.push({ path, absolute, size: bytes.length, sha256: sha256(bytes) });
      seen.add(absolute);
      return bytes;
    },
    loadAsset(path, options) {
      if (path.startsWith('sample:') && !seen.has(path)) {
        io.inputs.push({ path, builtin: true });
        seen.add(path);
      }
      return ctx.loadAsset.call(this, path, options); // this: the outermost recording, so each one sees the read
    },
    /** options.side: a file that is not an output of the run (a report), left out of the replay's check. */
    writeOutput(path, data, options) {
      ctx.writeOutput(path, data, options);
      const size = typeof data === 'string' ? Buffer.byteLength(data) : data.length;
      io.outputs.push({ path, size, sha256: sha256(data), ...(options?.side && { side: true }) });
    },
    /** A file another thread wrote (a crowd worker), { path, size, sha256 }: recorded as if written here. */
    recordOutput(output) {
      ctx.recordOutput?.(output);
      io.outputs.push(output);
    },
  };
  return rec;
}

/**
 * The report section that makes a run repeatable: { tool, command, inputs, parameters, outputs,
 * replay: { argv, out } }. argv: the run's arguments without its outputs (the replay adds --out;
 * no argv: a command without --replay); outputs: the files written so far, `replayed` when
 * --replay writes them again (not in `side`).
 */
export function reproducibility(rec, { command, argv, out, parameters, side = [] }) {
  const section = {
    tool: toolVersion(),
    command,
    inputs: rec.io.inputs,
    parameters,
    outputs: rec.io.outputs.map((o) => ({ ...o, replayed: !!argv && !side.includes(o.path) })),
  };
  if (argv) section.replay = { argv, out: resolve(out) };
  return section;
}

const short = (hash) => `${String(hash).slice(0, 12)}…`;

/**
 * `rigless COMMAND --replay REPORT.json [--out OUT] [--report R2.json] [--force]`: checks every
 * input of the report against its SHA-256 (a missing or changed file is refused, by name, unless
 * --force), runs `run` on the report's arguments and checks that each file it writes has the
 * bytes the report recorded. Returns run's exit code.
 */
export async function replay(ctx, command, { positional, flags }, run) {
  const extra = Object.keys(flags).filter((k) => !['replay', 'out', 'report', 'force'].includes(k));
  if (positional.length || extra.length)
    ctx.fail(`--replay takes the report alone (with --out, --report, --force), not ${positional[0] ?? `--${extra[0]}`}`);
  const path = flags.replay;
  let report;
  try {
    report = JSON.parse(new TextDecoder().decode(ctx.readInput(path)));
  } catch (e) {
    if (e instanceof CliError) throw e;
    ctx.fail(`${path}: not JSON (${e.message})`);
  }
  if (report?.command && report.command !== command)
    ctx.fail(`${path}: a report of rigless ${report.command}, not ${command} (rigless ${report.command} --replay ${path})`);
  if (!Array.isArray(report?.replay?.argv) || !Array.isArray(report.inputs))
    ctx.fail(`${path}: not a report of rigless ${command} with a replay section (reports of older versions have none)`);
  const tool = toolVersion();
  if (report.tool?.core !== tool.core)
    ctx.log(`note: ${path} was written by rigless ${report.tool?.rigless} (core ${short(report.tool?.core)}), this is ` +
      `${tool.rigless} (core ${short(tool.core)}): the output may differ`);
  for (const input of report.inputs) {
    if (input.builtin) continue;
    let problem = null;
    try {
      const sum = sha256(readFileSync(input.absolute));
      if (sum !== input.sha256) problem = `changed since the report (SHA-256 ${short(sum)}, the report has ${short(input.sha256)})`;
    } catch {
      problem = 'is missing';
    }
    if (!problem) continue;
    const what = `input ${input.absolute} ${problem}`;
    if (!flags.force) ctx.fail(`${what}: refusing to replay ${path} (--force replays anyway)`);
    if (!flags.out) ctx.fail(`${what}: --force needs --out, so that the recorded ${report.replay.out} is kept`);
    ctx.log(`warning: ${what}; replaying anyway (--force)`);
  }

  const expected = (report.outputs ?? []).filter((o) => o.replayed);
  const argv = [...report.replay.argv, '--out', flags.out ?? report.replay.out];
  if (flags.report) argv.push('--report', flags.report);
  const rec = recording(ctx);
  const code = await run(argv, rec);
  const made = rec.io.outputs.filter((o) => o.path !== flags.report && !o.side);
  const i = made.findIndex((o, k) => o.sha256 !== expected[k]?.sha256);
  const what = made.length !== expected.length
    ? `wrote ${made.length} file(s), the report has ${expected.length}`
    : i >= 0 ? `${made[i].path} differs from ${expected[i].path} in the report (SHA-256 ${short(made[i].sha256)}, recorded ${short(expected[i].sha256)})` : null;
  if (!what) {
    ctx.log(`replayed ${path}: ${made.length} file(s) identical to the report's, byte for byte` +
      (made.length === 1 ? ` (SHA-256 ${short(made[0].sha256)})` : ''));
    return code;
  }
  if (flags.force) {
    ctx.log(`warning: replay ${what}`);
    return code;
  }
  ctx.fail(`replay ${what}`);
}

/**
 * Flags → argument list, in `spec` order (spec as for parseArgs): a 'string' flag's value, each
 * value of a 'list' flag, a 'boolean' flag when true; undefined leaves a flag out.
 */
export function argvOf(spec, values) {
  const argv = [];
  for (const [name, kind] of Object.entries(spec)) {
    const v = values[name];
    if (v === undefined || v === false) continue;
    if (kind === 'boolean') argv.push(`--${name}`);
    else for (const x of kind === 'list' ? v : [v]) argv.push(`--${name}`, String(x));
  }
  return argv;
}
