// The core is built for WebAssembly SIMD (wasm/Makefile): a runtime without it cannot even
// compile the module. This asks the runtime first, with the smallest module that uses a SIMD
// instruction, so the page and the CLI can say what is missing instead of failing inside the glue.

// (module (func (result v128) i32.const 0 i8x16.splat i8x16.popcnt drop)): the final SIMD
// opcodes (i8x16.popcnt came last), so a pre-standard SIMD implementation counts as none.
const SIMD_PROBE = new Uint8Array([
  0, 97, 115, 109, 1, 0, 0, 0, 1, 5, 1, 96, 0, 1, 123, 3, 2, 1, 0, 10, 10, 1, 8, 0, 65, 0, 253, 15, 253, 98, 11,
]);

export const SIMD_MISSING =
  'This browser or runtime does not run WebAssembly SIMD, which the Rigless core needs. ' +
  'Use a current Chrome, Edge, Firefox or Safari (16.4 or later), or Node 16.4 or later.';

/** True when this runtime compiles WebAssembly SIMD (fixed-width 128-bit, as standardised). */
export function hasWasmSimd(wasm = globalThis.WebAssembly) {
  try {
    return typeof wasm?.validate === 'function' && wasm.validate(SIMD_PROBE);
  } catch {
    return false;
  }
}
