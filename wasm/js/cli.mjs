#!/usr/bin/env node
// `rigless`: the CLI over the same WASM core as the page. Each command lives in
// commands/<name>.mjs and exports { summary, usage, run(argv, ctx) → exit code }.
import { readdirSync } from 'node:fs';
import { CliError, makeContext } from './cli-context.mjs';

const commandsDir = new URL('./commands/', import.meta.url);
const commandNames = () =>
  readdirSync(commandsDir)
    .filter((f) => f.endsWith('.mjs'))
    .map((f) => f.slice(0, -4))
    .sort();

async function usage() {
  const lines = ['usage: rigless <command> [options]', '', 'commands:'];
  for (const name of commandNames()) {
    const { summary } = await import(new URL(`${name}.mjs`, commandsDir));
    lines.push(`  ${name.padEnd(10)} ${summary}`);
  }
  lines.push('', "Run 'rigless <command> --help' for a command's options.");
  return lines.join('\n');
}

async function main(argv) {
  const [name, ...rest] = argv;
  if (!name || name === '--help' || name === '-h' || name === 'help') {
    process.stdout.write(`${await usage()}\n`);
    return 0;
  }
  if (!commandNames().includes(name)) throw new CliError(`unknown command '${name}' (try rigless --help)`);
  const command = await import(new URL(`${name}.mjs`, commandsDir));
  if (rest.includes('--help') || rest.includes('-h')) {
    process.stdout.write(`${command.usage}\n`);
    return 0;
  }
  const { hasWasmSimd, SIMD_MISSING } = await import('./simd.mjs');
  if (!hasWasmSimd()) throw new CliError(SIMD_MISSING);
  const { loadCore } = await import('./core.mjs');
  return command.run(rest, makeContext(await loadCore()));
}

main(process.argv.slice(2)).then(
  (code) => {
    process.exitCode = code ?? 0;
  },
  (e) => {
    if (e instanceof CliError) {
      process.stderr.write(`rigless: error: ${e.message}\n`);
      process.exitCode = 2;
    } else {
      process.stderr.write(`rigless: internal error: ${e?.message ?? e}\n`);
      process.exitCode = 1;
    }
  },
);
