#!/usr/bin/env node
// Installs what `npm start` / `npm test` need and is missing, and nothing else:
// Debian packages (Emscripten, Eigen, tinygltf, nlohmann-json; Chromium for browser tests)
// the npm packages of the lock file, ufbx's sources (scripts/fetch_ufbx.mjs) and TinyUSDZ's
// (scripts/fetch_tinyusdz.mjs). Idempotent and
// quiet when all is present.
//   node scripts/setup.mjs [--no-browser] [--fuzz] [--test-oracles]
// --test-oracles (npm test): also the tests' independent readers (usd-core, scripts/usd_oracle.mjs).
import { execFileSync } from 'node:child_process';
import { createHash } from 'node:crypto';
import { existsSync, readFileSync, writeFileSync } from 'node:fs';
import { dirname, join } from 'node:path';
import { fileURLToPath } from 'node:url';
import { ensureTinyusdz } from './fetch_tinyusdz.mjs';
import { ensureUfbx } from './fetch_ufbx.mjs';
import { ensureUsdOracle } from './usd_oracle.mjs';

const root = join(dirname(fileURLToPath(import.meta.url)), '..');
const wantBrowser = !process.argv.includes('--no-browser');

// [what must exist, Debian package that provides it]
const requirements = [
  ['/usr/bin/em++', 'emscripten'],
  ['/usr/include/eigen3/Eigen/Core', 'libeigen3-dev'],
  ['/usr/include/tiny_gltf.h', 'libtinygltf-dev'],
  ['/usr/include/nlohmann/json.hpp', 'nlohmann-json3-dev'],
  ['/usr/bin/make', 'make'],
  ['/usr/bin/g++', 'g++'],
];
if (wantBrowser) requirements.push(['/usr/bin/chromium', 'chromium']);
if (process.argv.includes('--fuzz')) // npm run fuzz only: libFuzzer needs clang and its runtime
  requirements.push(['/usr/bin/clang++-14', 'clang-14'], ['/usr/lib/llvm-14/lib/clang/14.0.6/lib/linux/libclang_rt.fuzzer-x86_64.a', 'libclang-rt-14-dev']);

function say(msg) {
  process.stderr.write(`rigless setup: ${msg}\n`);
}

function ensureDebianPackages() {
  const missing = [...new Set(requirements.filter(([path]) => !existsSync(path)).map(([, pkg]) => pkg))];
  if (missing.length === 0) return;
  const command = `apt-get update && apt-get install -y ${missing.join(' ')}`;
  if (process.getuid?.() !== 0) {
    say(`missing Debian packages: ${missing.join(', ')}. Install them as root with:\n  sudo sh -c '${command}'`);
    process.exit(1);
  }
  say(`installing ${missing.join(' ')} (apt-get)…`);
  const env = { ...process.env, DEBIAN_FRONTEND: 'noninteractive' };
  try {
    execFileSync('apt-get', ['update', '-qq'], { stdio: 'inherit', env });
    execFileSync('apt-get', ['install', '-y', '-qq', ...missing], { stdio: 'inherit', env });
  } catch {
    say(`apt-get failed. Run by hand: ${command}`);
    process.exit(1);
  }
}

function ensureNpmPackages() {
  const lock = join(root, 'package-lock.json');
  const stamp = join(root, 'node_modules', '.rigless-lock-hash');
  const hash = createHash('sha256').update(readFileSync(lock)).digest('hex');
  if (existsSync(stamp) && readFileSync(stamp, 'utf8') === hash) return;
  say('installing npm packages from package-lock.json (npm ci)…');
  execFileSync('npm', ['ci', '--no-audit', '--no-fund', '--loglevel=error'], { cwd: root, stdio: 'inherit' });
  writeFileSync(stamp, hash);
}

ensureDebianPackages();
ensureNpmPackages();
await ensureUfbx().catch((e) => {
  say(`could not get ufbx (the FBX reader): ${e.message}`);
  process.exit(1);
});
await ensureTinyusdz().catch((e) => {
  say(`could not get TinyUSDZ (the USD reader): ${e.message}`);
  process.exit(1);
});
if (process.argv.includes('--test-oracles')) {
  try {
    ensureUsdOracle();
  } catch (e) {
    say(`could not install the tests' USD reader: ${e.message}`);
    process.exit(1);
  }
}
