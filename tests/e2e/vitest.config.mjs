import { defineConfig } from 'vitest/config';

// Browser tests: the built page (dist/) served by `vite preview`, driven by playwright-core in
// Debian's Chromium. globalSetup builds and serves once for all files.
export default defineConfig({
  test: {
    include: ['tests/e2e/**/*.e2e.mjs'],
    globalSetup: ['tests/e2e/global-setup.mjs'],
    testTimeout: 120_000,
    hookTimeout: 180_000,
    fileParallelism: false,
  },
});
