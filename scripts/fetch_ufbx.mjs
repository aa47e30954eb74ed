#!/usr/bin/env node
// Puts ufbx.c and ufbx.h (ufbx 0.23.1, MIT / public domain, by Samuli Raivio) into
// wasm/build/third_party/ufbx, where the Makefile compiles them into the core. The sources ship in
// the Rust crate `ufbx` 0.11.5: fetched with cargo (a two-line manifest and `cargo fetch`), or,
// where cargo is missing or cannot, downloaded from crates.io. Either way the crate file's SHA-256
// is checked before the two files are unpacked. Idempotent: does nothing when both files exist.
//   node scripts/fetch_ufbx.mjs
import { execFileSync } from 'node:child_process';
import { createHash } from 'node:crypto';
import { existsSync, mkdirSync, readdirSync, readFileSync, renameSync, rmSync, writeFileSync } from 'node:fs';
import { homedir } from 'node:os';
import { dirname, join } from 'node:path';
import { fileURLToPath } from 'node:url';

const CRATE = 'ufbx';
const VERSION = '0.11.5';
const SHA256 = '260522f1eb74139f0e78b29dd82a58e5437d728c5498024a39e5af7282694240';
const FILES = ['ufbx.c', 'ufbx.h'];

const root = join(dirname(fileURLToPath(import.meta.url)), '..');
const thirdParty = join(root, 'wasm', 'build', 'third_party');
const target = join(thirdParty, 'ufbx');

const say = (msg) => process.stderr.write(`rigless setup: ${msg}\n`);
const sha256 = (bytes) => createHash('sha256').update(bytes).digest('hex');

// The crate file through cargo's own cache, or null when cargo is absent or fails.
function crateFromCargo() {
  const work = join(thirdParty, 'ufbx-fetch');
  mkdirSync(join(work, 'src'), { recursive: true });
  writeFileSync(join(work, 'Cargo.toml'), `[package]\nname = "rigless-ufbx-fetch"\nversion = "0.0.0"\nedition = "2021"\n\n[dependencies]\n${CRATE} = "=${VERSION}"\n`);
  writeFileSync(join(work, 'src', 'lib.rs'), '');
  const cargoHome = process.env.CARGO_HOME || join(homedir(), '.cargo');
  const cargo = [process.env.CARGO, 'cargo', join(cargoHome, 'bin', 'cargo')].filter(Boolean);
  for (const exe of cargo) {
    try {
      execFileSync(exe, ['fetch', '--quiet', '--manifest-path', join(work, 'Cargo.toml')], { stdio: ['ignore', 'ignore', 'pipe'] });
    } catch {
      continue;
    }
    const cache = join(cargoHome, 'registry', 'cache');
    for (const registry of existsSync(cache) ? readdirSync(cache) : []) {
      const file = join(cache, registry, `${CRATE}-${VERSION}.crate`);
      if (existsSync(file)) return readFileSync(file);
    }
  }
  return null;
}

// The registry's download service: its static host (what cargo itself uses), then the API's redirect.
async function crateFromCratesIo() {
  const urls = [`https://static.crates.io/crates/${CRATE}/${CRATE}-${VERSION}.crate`, `https://crates.io/api/v1/crates/${CRATE}/${VERSION}/download`];
  const failures = [];
  for (const url of urls) {
    say(`downloading ${url}`);
    try {
      const response = await fetch(url, { headers: { 'User-Agent': 'rigless-setup' } });
      if (response.ok) return Buffer.from(await response.arrayBuffer());
      failures.push(`${url}: HTTP ${response.status}`);
    } catch (e) {
      failures.push(`${url}: ${e.cause?.message ?? e.message}`);
    }
  }
  throw new Error(failures.join('; '));
}

export async function ensureUfbx() {
  if (FILES.every((f) => existsSync(join(target, f)))) return;
  say(`fetching ufbx (crate ${CRATE} ${VERSION})…`);
  let crate = crateFromCargo();
  if (!crate || sha256(crate) !== SHA256) {
    say(`cargo could not fetch ${CRATE} ${VERSION}`);
    crate = await crateFromCratesIo();
  }
  const got = sha256(crate);
  if (got !== SHA256) throw new Error(`${CRATE}-${VERSION}.crate has SHA-256 ${got}, expected ${SHA256}`);
  const unpack = join(thirdParty, 'ufbx-unpack');
  rmSync(unpack, { recursive: true, force: true });
  mkdirSync(unpack, { recursive: true });
  const crateFile = join(unpack, 'crate.tar.gz');
  writeFileSync(crateFile, crate);
  const members = FILES.map((f) => `${CRATE}-${VERSION}/ufbx/${f}`);
  execFileSync('tar', ['-xzf', crateFile, '-C', unpack, ...members]);
  mkdirSync(target, { recursive: true });
  for (const f of FILES) renameSync(join(unpack, `${CRATE}-${VERSION}`, 'ufbx', f), join(target, f));
  rmSync(unpack, { recursive: true, force: true });
}

if (process.argv[1] && fileURLToPath(import.meta.url) === process.argv[1]) {
  ensureUfbx().catch((e) => {
    say(`could not get ufbx: ${e.message}`);
    process.exit(1);
  });
}
