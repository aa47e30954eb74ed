// The parameter registry: one definition per parameter, read by the panel, the link and the CLI.
import { describe, expect, it } from 'vitest';
import { checkParam, describeParams, param, paramDefaults, paramGroups, paramList, parseSetting, registerGroup, validateParams } from '../../wasm/js/params.mjs';

describe('parameter registry', () => {
  it('holds the view group with usable definitions', () => {
    expect(paramGroups().map((g) => g.group)).toContain('view');
    expect(paramList().map((d) => d.key)).toEqual(expect.arrayContaining(['view.speed', 'view.showMesh', 'view.showSkeleton', 'view.follow']));
    for (const d of paramList()) {
      expect(d.key).toBe(`${d.group}.${d.name}`);
      expect(d.help.length).toBeGreaterThan(10);
      expect(checkParam(d.key, d.default)).toEqual({ ok: true, value: d.default });
      if (d.type === 'number') expect(d.min).toBeLessThanOrEqual(d.default), expect(d.default).toBeLessThanOrEqual(d.max);
    }
    expect(Object.keys(paramDefaults())).toEqual(paramList().map((d) => d.key));
  });

  it('clamps numbers into range and refuses wrong types', () => {
    const speed = param('view.speed');
    expect(checkParam('view.speed', speed.max * 10)).toMatchObject({ ok: true, value: speed.max });
    expect(checkParam('view.speed', -1)).toMatchObject({ ok: true, value: speed.min });
    expect(checkParam('view.speed', '2').ok).toBe(false);
    expect(checkParam('view.speed', NaN).ok).toBe(false);
    expect(checkParam('view.showMesh', 1).ok).toBe(false);
    expect(checkParam('nope.x', 1).ok).toBe(false);
  });

  it('validates an untrusted object: defaults for missing and bad values, unknown keys dropped', () => {
    const { values, problems } = validateParams({ 'view.speed': 2, 'view.showMesh': 'no', 'zz.top': 3 });
    expect(values).toEqual({ ...paramDefaults(), 'view.speed': 2 });
    expect(problems).toHaveLength(2);
    expect(validateParams([1, 2]).problems).toHaveLength(1);
    expect(validateParams(undefined)).toEqual({ values: paramDefaults(), problems: [] });
  });

  it('parses CLI settings key=value against the definitions', () => {
    expect(parseSetting('view.speed=0.5')).toEqual({ ok: true, key: 'view.speed', value: 0.5 });
    expect(parseSetting('view.follow=true')).toEqual({ ok: true, key: 'view.follow', value: true });
    expect(parseSetting('view.speed=99').ok).toBe(false); // out of range is an error on the command line
    expect(parseSetting('view.speed=').ok).toBe(false);
    expect(parseSetting('view.follow=yes').ok).toBe(false);
    expect(parseSetting('speed').ok).toBe(false);
    expect(parseSetting('view.nope=1').error).toMatch(/unknown parameter/);
  });

  it('lets a job add its own group, and refuses bad or duplicate definitions', () => {
    registerGroup({ group: 'testGroup', params: [{ name: 'mode', default: 'a', options: ['a', 'b'], help: 'a test choice' }] });
    expect(checkParam('testGroup.mode', 'b')).toEqual({ ok: true, value: 'b' });
    expect(checkParam('testGroup.mode', 'c').ok).toBe(false);
    expect(() => registerGroup({ group: 'testGroup', params: [] })).toThrow(/twice/);
    expect(() => registerGroup({ group: 'bad1', params: [{ name: 'x', default: 5, min: 0, max: 1, help: 'out of range' }] })).toThrow(/default/);
    expect(() => registerGroup({ group: 'bad2', params: [{ name: 'x', default: 1, min: 0, max: 1 }] })).toThrow(/help/);
    expect(describeParams().length).toBe(paramList().length);
  });
});
