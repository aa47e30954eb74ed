// The crowd mode's "Download AGENTS.json" in Chromium: the file the button saves is the shown
// layout in the CLI's format, read back by the CLI's parser to the page's own agents.
import { readFileSync } from 'node:fs';
import { afterAll, beforeAll, describe, expect, inject, it } from 'vitest';
import { parseAgents } from '../../wasm/js/crowd/agents.mjs';
import { defaultState, encodeState } from '../../web/app/state.mjs';
import { defaultCrowd } from '../../web/views/crowd/crowd-state.mjs';
import { launch, openPage } from './browser.mjs';

let browser;
beforeAll(async () => {
  browser = await launch();
});
afterAll(async () => browser?.close());

describe('crowd mode: Download AGENTS.json', () => {
  it('saves the shown agents (position, heading, offset) on sample:walk', async () => {
    const link = '#' + encodeState({ ...defaultState(), mode: 'crowd', crowd: { ...defaultCrowd(), count: 7, seed: 3, headingJitter: 30, offsetMax: 12 } });
    const { page, state, logs } = await openPage(browser, inject('baseUrl') + link);
    expect(state, logs.join('\n')).toBe('ready');
    await expect.poll(() => page.evaluate(() => __rigless.crowd?.agents.length), { timeout: 60_000 }).toBe(7);
    const shown = await page.evaluate(() => __rigless.crowd.agents);
    const [download] = await Promise.all([page.waitForEvent('download'), page.click('[data-crowd="download-agents"] button')]);
    expect(download.suggestedFilename()).toBe('AGENTS.json');
    const parsed = parseAgents(readFileSync(await download.path(), 'utf8'), 'AGENTS.json');
    expect(parsed.ok, parsed.error).toBe(true);
    expect(parsed.agents.map((a) => [a.clip, a.x, a.z, a.heading, a.offset])).toEqual(
      shown.map((a) => ['sample:walk', a.position[0], a.position[1], a.heading, a.offset]),
    );
    expect(await page.locator('#notice li.info').allInnerTexts()).toContainEqual(expect.stringMatching(/AGENTS\.json has 7 agents on sample:walk/));
    await page.close();
  });
});
