#!/usr/bin/env node
// The tests' independent USD reader: Pixar's usd-core (PyPI) in a Python virtual environment at
// wasm/build/pyenv, used by tests/unit/usd.test.mjs through tests/unit/usd/read_stage.py.
// Idempotent: does nothing when the environment already imports pxr.
//   node scripts/usd_oracle.mjs
import { execFileSync } from 'node:child_process';
import { existsSync } from 'node:fs';
import { dirname, join } from 'node:path';
import { fileURLToPath } from 'node:url';

const USD_CORE = 'usd-core==26.11';
const root = join(dirname(fileURLToPath(import.meta.url)), '..');
export const usdPython = join(root, 'wasm', 'build', 'pyenv', 'bin', 'python');

const say = (msg) => process.stderr.write(`rigless setup: ${msg}\n`);
const imports = () => {
  try {
    execFileSync(usdPython, ['-c', 'from pxr import Usd, UsdSkel, UsdValidation'], { stdio: 'ignore' });
    return true;
  } catch {
    return false;
  }
};

export function ensureUsdOracle() {
  if (existsSync(usdPython) && imports()) return;
  say(`installing ${USD_CORE} into wasm/build/pyenv (the tests' USD reader)…`);
  execFileSync('python3', ['-m', 'venv', join(root, 'wasm', 'build', 'pyenv')], { stdio: 'inherit' });
  execFileSync(usdPython, ['-m', 'pip', 'install', '--quiet', '--disable-pip-version-check', USD_CORE], { stdio: 'inherit' });
  if (!imports()) throw new Error(`${USD_CORE} installed but 'from pxr import Usd' fails`);
}

if (process.argv[1] && fileURLToPath(import.meta.url) === process.argv[1]) {
  try {
    ensureUsdOracle();
  } catch (e) {
    say(`could not install the USD reader: ${e.message}`);
    process.exit(1);
  }
}
