import { afterAll, beforeAll, describe, expect, inject, it } from 'vitest';
import { launch, openPage } from './browser.mjs';

let browser;
beforeAll(async () => {
  browser = await launch();
});
afterAll(async () => browser?.close());

describe('page', () => {
  it('loads the WASM core in Chromium and reaches ready', async () => {
    const { page, state, logs } = await openPage(browser, inject('baseUrl'));
    expect(state, logs.join('\n')).toBe('ready');
    await page.close();
  });
});
