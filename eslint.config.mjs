// npm run lint: ESLint's recommended rules on our JavaScript (Node, browser and worker code alike).
import js from '@eslint/js';
import globals from 'globals';

export default [
  { ignores: ['dist/', 'node_modules/', 'wasm/build/', 'wasm/js/generated/', 'tests/bench/peers/node_modules/'] },
  js.configs.recommended,
  {
    files: ['**/*.{js,mjs}'],
    languageOptions: { globals: { ...globals.browser, ...globals.node } },
    rules: {
      'no-empty': ['error', { allowEmptyCatch: true }],
      'no-unused-vars': ['error', { ignoreRestSiblings: true, caughtErrors: 'none' }],
    },
  },
  // Browser tests read the page's test hooks inside page.evaluate().
  { files: ['tests/e2e/**'], languageOptions: { globals: { __rigless: 'readonly', __stages: 'writable' } } },
];
