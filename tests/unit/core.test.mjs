import { describe, expect, it } from 'vitest';
import { loadCore } from '../../wasm/js/core.mjs';

describe('core loading and error values', () => {
  it('loads the same wasm in Node and lists the samples', async () => {
    const core = await loadCore();
    expect(core.sampleNames()).toContain('walk');
  });

  it('empty and unknown files are error values, not aborts', async () => {
    const core = await loadCore();
    const empty = core.loadAsset(new Uint8Array(), 'empty.bvh');
    expect(empty.ok).toBe(false);
    expect(empty.error).toMatch(/empty/);
    const unknown = core.loadAsset(new Uint8Array([1, 2, 3, 4]), 'noise.xyz');
    expect(unknown.ok).toBe(false);
    expect(unknown.error).toMatch(/unknown format/);
    expect(core.broken).toBe(false);
  });
});
