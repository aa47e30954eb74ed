// The core is built for WebAssembly SIMD with Eigen's vector paths on (wasm/Makefile,
// docs/toolchain.md); a runtime without SIMD is told so before the module is compiled.
import { execFileSync } from 'node:child_process';
import { describe, expect, it, vi } from 'vitest';
import { hasWasmSimd, SIMD_MISSING } from '../../wasm/js/simd.mjs';

const cli = new URL('../../wasm/js/cli.mjs', import.meta.url).pathname;
// Preloaded into a CLI process: a WebAssembly without SIMD, as an old browser or Node has.
const noSimd = `data:text/javascript,${encodeURIComponent('WebAssembly.validate = () => false;')}`;

describe('WebAssembly SIMD', () => {
  it('Node 20 runs it, and the probe tells a runtime without it apart', () => {
    expect(hasWasmSimd()).toBe(true);
    expect(hasWasmSimd({ validate: () => false })).toBe(false);
    expect(hasWasmSimd(null)).toBe(false);
    expect(hasWasmSimd({ validate: () => { throw new Error('no'); } })).toBe(false);
  });

  it('the core has Eigen vector code: SSE intrinsics mapped onto WASM SIMD', async () => {
    const { loadCore } = await import('../../wasm/js/core.mjs');
    const core = await loadCore();
    expect(core.simdInstructionSets()).toMatch(/SSE2/);
  });

  it('without SIMD, loading the core fails with the notice, not inside the glue', async () => {
    vi.resetModules();
    const spy = vi.spyOn(WebAssembly, 'validate').mockReturnValue(false);
    try {
      const { loadCore } = await import('../../wasm/js/core.mjs');
      await expect(loadCore()).rejects.toThrow(SIMD_MISSING);
    } finally {
      spy.mockRestore();
      vi.resetModules();
    }
  });

  it('the CLI says what is missing and exits 2', () => {
    let err = null;
    try {
      execFileSync(process.execPath, ['--import', noSimd, cli, 'info', 'x.bvh'], { encoding: 'utf8', stdio: 'pipe' });
    } catch (e) {
      err = e;
    }
    expect(err?.status).toBe(2);
    expect(err.stderr).toContain('does not run WebAssembly SIMD');
  });
});
