#!/usr/bin/env node
// Puts TinyUSDZ's C++ sources (0.9.4, Apache-2.0, by Syoyo Fujita and Light Transport
// Entertainment) into wasm/build/third_party/tinyusdz, where the Makefile compiles the USD reader
// (USDA, USDC, USDZ) into the core. They ship in the PyPI source distribution `tinyusdz` 0.9.4:
// found through PyPI's simple index, downloaded, its SHA-256 checked, and only `src/` and
// `LICENSE` unpacked. Idempotent: does nothing when the sources are there.
//   node scripts/fetch_tinyusdz.mjs
import { execFileSync } from 'node:child_process';
import { createHash } from 'node:crypto';
import { existsSync, mkdirSync, renameSync, rmSync, writeFileSync } from 'node:fs';
import { dirname, join } from 'node:path';
import { fileURLToPath } from 'node:url';

const PACKAGE = 'tinyusdz';
const VERSION = '0.9.4';
const FILE = `${PACKAGE}-${VERSION}.tar.gz`;
const SHA256 = 'bda8895ae9f53c5b944f9b2feb8df3a602f74223ef2b0a8f1345c2ace8c4d6b8';

const root = join(dirname(fileURLToPath(import.meta.url)), '..');
const thirdParty = join(root, 'wasm', 'build', 'third_party');
const target = join(thirdParty, 'tinyusdz');
const marker = join(target, 'src', 'tinyusdz.hh');

const say = (msg) => process.stderr.write(`rigless setup: ${msg}\n`);
const sha256 = (bytes) => createHash('sha256').update(bytes).digest('hex');

// The sdist's address from PyPI's simple index (JSON form, PEP 691).
async function sdistUrl() {
  const index = `https://pypi.org/simple/${PACKAGE}/`;
  const response = await fetch(index, { headers: { Accept: 'application/vnd.pypi.simple.v1+json', 'User-Agent': 'rigless-setup' } });
  if (!response.ok) throw new Error(`${index}: HTTP ${response.status}`);
  const entry = (await response.json()).files?.find((f) => f.filename === FILE);
  if (!entry) throw new Error(`${index} does not list ${FILE}`);
  if (entry.hashes?.sha256 && entry.hashes.sha256 !== SHA256) throw new Error(`${index} gives ${FILE} SHA-256 ${entry.hashes.sha256}, expected ${SHA256}`);
  return entry.url;
}

export async function ensureTinyusdz() {
  if (existsSync(marker)) return;
  say(`fetching TinyUSDZ (PyPI ${PACKAGE} ${VERSION} source)…`);
  const url = await sdistUrl();
  const response = await fetch(url, { headers: { 'User-Agent': 'rigless-setup' } });
  if (!response.ok) throw new Error(`${url}: HTTP ${response.status}`);
  const bytes = Buffer.from(await response.arrayBuffer());
  const got = sha256(bytes);
  if (got !== SHA256) throw new Error(`${FILE} has SHA-256 ${got}, expected ${SHA256}`);
  const unpack = join(thirdParty, 'tinyusdz-unpack');
  rmSync(unpack, { recursive: true, force: true });
  mkdirSync(unpack, { recursive: true });
  writeFileSync(join(unpack, FILE), bytes);
  const top = `${PACKAGE}-${VERSION}`;
  // Not the bundled Python headers, Blender add-on and old code: nothing here builds them.
  const skip = ['blender', 'python', 'attic', 'next'].map((d) => `--exclude=${top}/src/${d}`);
  execFileSync('tar', ['-xzf', join(unpack, FILE), '-C', unpack, ...skip, `${top}/src`, `${top}/LICENSE`]);
  rmSync(target, { recursive: true, force: true });
  renameSync(join(unpack, top), target);
  rmSync(unpack, { recursive: true, force: true });
}

if (process.argv[1] && fileURLToPath(import.meta.url) === process.argv[1]) {
  ensureTinyusdz().catch((e) => {
    say(`could not get TinyUSDZ: ${e.message}`);
    process.exit(1);
  });
}
