import { spawnSync } from 'node:child_process';
import { mkdtempSync, writeFileSync, existsSync, readdirSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { join } from 'node:path';
import { describe, expect, it } from 'vitest';

const cli = new URL('../../wasm/js/cli.mjs', import.meta.url).pathname;
export const rigless = (...args) => spawnSync(process.execPath, [cli, ...args], { encoding: 'utf8' });
const tmp = mkdtempSync(join(tmpdir(), 'rigless-cli-'));

describe('rigless CLI', () => {
  it('--help prints usage with every command and exits 0', () => {
    const r = rigless('--help');
    expect(r.status).toBe(0);
    expect(r.stdout).toMatch(/usage: rigless <command>/);
    expect(r.stdout).toMatch(/info/);
    expect(r.stdout).toMatch(/convert/);
    expect(rigless('info', '--help').stdout).toMatch(/usage: rigless info FILE/);
  });

  it.each([
    ['missing file', ['info', join(tmp, 'nope.bvh')], /no such file/],
    ['unknown command', ['frobnicate'], /unknown command 'frobnicate'/],
    ['unknown option', ['info', '--bogus', 'x'], /unknown option --bogus/],
    ['garbage file', ['info', 'GARBAGE'], /unknown format/],
    ['empty file', ['info', 'EMPTY'], /empty/],
    ['truncated BVH', ['info', 'TRUNC'], /trunc\.bvh/],
  ])('%s exits 2 with one error line and no stack trace', (_, args, message) => {
    writeFileSync(join(tmp, 'garbage.bin'), Buffer.from([0, 1, 2, 3, 4, 5]));
    writeFileSync(join(tmp, 'empty.bvh'), '');
    writeFileSync(join(tmp, 'trunc.bvh'), 'HIERARCHY\nROOT Hips\n{\n  OFFSET 0 0');
    const files = { GARBAGE: join(tmp, 'garbage.bin'), EMPTY: join(tmp, 'empty.bvh'), TRUNC: join(tmp, 'trunc.bvh') };
    const r = rigless(...args.map((a) => files[a] ?? a));
    expect(r.status).toBe(2);
    const lines = r.stderr.trim().split('\n');
    expect(lines).toHaveLength(1);
    expect(lines[0]).toMatch(/^rigless: error: /);
    expect(lines[0]).toMatch(message);
  });

  it('convert refuses an unknown output extension and writes nothing', () => {
    writeFileSync(join(tmp, 'x.bvh'), 'HIERARCHY\n');
    const r = rigless('convert', join(tmp, 'x.bvh'), join(tmp, 'out.xyz'));
    expect(r.status).toBe(2);
    expect(r.stderr).toMatch(/cannot write '\.xyz'/);
    expect(readdirSync(tmp).some((f) => f.startsWith('out.'))).toBe(false);
    expect(existsSync(join(tmp, 'out.xyz'))).toBe(false);
  });
});
