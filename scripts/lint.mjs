#!/usr/bin/env node
// npm run lint: ESLint on our JavaScript, clang-format (check only) on our C++.
// npm run format (--fix): eslint --fix, and clang-format rewrites the files in place.
// Our C++ is every .cpp/.h under the folders below; third-party sources live in wasm/build/.
import { execFileSync } from 'node:child_process';
import { existsSync, readdirSync } from 'node:fs';
import { dirname, join, relative } from 'node:path';
import { fileURLToPath } from 'node:url';

const root = join(dirname(fileURLToPath(import.meta.url)), '..');
const fix = process.argv.includes('--fix');
const cppDirs = ['wasm/src', 'wasm/bindings', 'tests/native', 'tests/fuzz'];

function cppFiles(dir) {
  if (!existsSync(dir)) return [];
  return readdirSync(dir, { withFileTypes: true }).flatMap((e) => {
    const path = join(dir, e.name);
    if (e.isDirectory()) return cppFiles(path);
    return /\.(cpp|cc|h|hpp)$/.test(e.name) ? [path] : [];
  });
}

function run(what, bin, args) {
  try {
    execFileSync(join(root, 'node_modules', '.bin', bin), args, { cwd: root, stdio: 'inherit' });
    return true;
  } catch {
    process.stderr.write(`lint: ${what} ${fix ? 'could not fix everything' : 'found problems'} (npm run format fixes layout)\n`);
    return false;
  }
}

const files = cppDirs.flatMap((d) => cppFiles(join(root, d))).map((f) => relative(root, f)).sort();
const eslintOk = run('eslint', 'eslint', fix ? ['--fix', '.'] : ['.']);
const clangOk = run('clang-format', 'clang-format', fix ? ['-i', ...files] : ['--dry-run', '-Werror', ...files]);
if (!eslintOk || !clangOk) process.exit(1);
console.log(`lint: ${fix ? 'formatted' : 'clean'}: eslint on the JavaScript, clang-format on ${files.length} C++ files`);
