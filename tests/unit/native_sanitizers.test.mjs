// The native core under AddressSanitizer + UndefinedBehaviorSanitizer (issue 7): builds
// `make -C wasm asan` and runs tests/native/core_selftest (every real file and sample imported,
// exported and re-imported, IK, terrain adaptation). The ASan build of the whole core takes
// several minutes on 2 cores, so this runs from `npm run sanitize` (RIGLESS_SANITIZE=1), and is
// skipped, by name, in `npm test`.
import { execFileSync, spawnSync } from 'node:child_process';
import { join } from 'node:path';
import { describe, expect, it } from 'vitest';
import { dataDir, hasData } from './data.mjs';

const root = join(import.meta.dirname, '..', '..');
const wanted = process.env.RIGLESS_SANITIZE === '1';

describe('native core under ASan + UBSan', () => {
  it.skipIf(!wanted)('core_selftest exits 0 without a sanitizer report (npm run sanitize)', () => {
    execFileSync('make', ['-s', '-j2', '-C', join(root, 'wasm'), 'asan'], { stdio: 'inherit' });
    const r = spawnSync(join(root, 'wasm', 'build', 'asan', 'bin', 'core_selftest'), hasData ? [dataDir] : ['/nonexistent'], {
      encoding: 'utf8',
      env: { ...process.env, ASAN_OPTIONS: 'detect_leaks=1:abort_on_error=0', UBSAN_OPTIONS: 'print_stacktrace=1' },
      maxBuffer: 1 << 26,
    });
    expect(r.stderr).not.toMatch(/ERROR: (AddressSanitizer|LeakSanitizer)|runtime error:/);
    expect(r.status, r.stderr.slice(-4000)).toBe(0);
    const m = r.stdout.match(/core_selftest: ok, (\d+) of (\d+) data files loaded and round-tripped, (\d+) samples/);
    expect(m).not.toBe(null);
    expect(Number(m[3])).toBeGreaterThanOrEqual(2);
    if (hasData) expect(Number(m[1])).toBeGreaterThan(0);
  }, 1_800_000);
});
