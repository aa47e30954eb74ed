// What every CLI command receives: the core, safe file input/output, and clean failures.
import { readFileSync, renameSync, statSync, unlinkSync, writeFileSync, mkdirSync } from 'node:fs';
import { dirname, resolve } from 'node:path';

/** A failure the user caused (bad file, bad flag): printed as one line, exit status 2. */
export class CliError extends Error {}

export const MAX_INPUT_BYTES = 512 * 1024 * 1024;

export function makeContext(core) {
  return {
    core,
    fail(message) {
      throw new CliError(message);
    },
    /** Reads a whole input file; refuses missing, directory and oversized inputs by name. */
    readInput(path) {
      let st;
      try {
        st = statSync(path);
      } catch {
        throw new CliError(`${path}: no such file`);
      }
      if (!st.isFile()) throw new CliError(`${path}: not a file`);
      if (st.size > MAX_INPUT_BYTES) throw new CliError(`${path}: ${st.size} bytes is over the ${MAX_INPUT_BYTES}-byte limit`);
      return new Uint8Array(readFileSync(path));
    },
    /** Writes atomically (temporary file + rename) so a failure never leaves a partial output. */
    writeOutput(path, bytes) {
      const target = resolve(path);
      mkdirSync(dirname(target), { recursive: true });
      const tmp = `${target}.tmp-${process.pid}`;
      try {
        writeFileSync(tmp, bytes);
        renameSync(tmp, target);
      } catch (e) {
        try {
          unlinkSync(tmp);
        } catch {}
        throw new CliError(`${path}: cannot write (${e.code ?? e.message})`);
      }
    },
    /** Imports a file through the core (or a built-in sample named `sample:NAME`). */
    loadAsset(path, { unitScale = 0 } = {}) {
      const r = path.startsWith('sample:')
        ? core.sample(path.slice('sample:'.length))
        : core.loadAsset(this.readInput(path), path, { unitScale });
      if (!r.ok) throw new CliError(r.error);
      return r.asset;
    },
    log(text) {
      process.stdout.write(`${text}\n`);
    },
  };
}

/**
 * Minimal flag parser: returns { positional, flags } where repeated flags collect into arrays.
 * `spec` maps flag name → 'boolean' | 'string' | 'list'.
 */
export function parseArgs(argv, spec) {
  const positional = [];
  const flags = {};
  for (let i = 0; i < argv.length; i++) {
    const a = argv[i];
    if (!a.startsWith('--') || a === '--') {
      positional.push(a);
      continue;
    }
    const eq = a.indexOf('=');
    const name = eq > 0 ? a.slice(2, eq) : a.slice(2);
    const kind = spec[name];
    if (!kind) throw new CliError(`unknown option --${name}`);
    if (kind === 'boolean') {
      flags[name] = true;
      continue;
    }
    const value = eq > 0 ? a.slice(eq + 1) : argv[++i];
    if (value === undefined) throw new CliError(`option --${name} needs a value`);
    if (kind === 'list') (flags[name] ??= []).push(value);
    else flags[name] = value;
  }
  return { positional, flags };
}
