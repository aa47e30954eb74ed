import { defineConfig } from 'vitest/config';

// Unit tests: the WASM core in Node. Browser tests have their own config (tests/e2e).
export default defineConfig({
  test: {
    include: ['tests/unit/**/*.test.mjs'],
    testTimeout: 120_000,
    hookTimeout: 120_000,
    reporters: ['default'],
  },
});
