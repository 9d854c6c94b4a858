/**
 * The lessons' runtime: every widget type has its module (runtime/widgets.ts finds "joint-types" in
 * widgets/jointTypes.ts), and the chain presets are validated by the core as the playground's are.
 */
import { afterEach, describe, expect, it, vi } from 'vitest';
import { existsSync, readFileSync } from 'node:fs';
import { WIDGETS } from '../../src/lessons/widgetTypes';
import { parseChain, ChainError } from '../../src/core/chain/validate';

describe('widget modules', () => {
  it('each widget type but chain has src/lessons/widgets/<camelCase>.ts with a mount function', () => {
    const types = Object.keys(WIDGETS).filter((t) => t !== 'chain');
    expect(types.length).toBeGreaterThan(15);
    for (const type of types) {
      const file = `src/lessons/widgets/${type.replace(/-(\w)/g, (_m, c: string) => c.toUpperCase())}.ts`;
      expect(existsSync(file), `${type} → ${file}`).toBe(true);
      expect(readFileSync(file, 'utf8')).toMatch(/export (async )?function mount\b|export const mount\b/);
    }
  });

  it('the shared files the loader leaves out are not widget types', () => {
    for (const helper of ['chainBuilders', 'chainControls', 'plot', 'view2d']) {
      expect(existsSync(`src/lessons/widgets/${helper}.ts`)).toBe(true);
      expect(Object.keys(WIDGETS).map((t) => t.replace(/-(\w)/g, (_m, c: string) => c.toUpperCase()))).not.toContain(helper);
    }
  });
});

describe('lesson chain presets', () => {
  afterEach(() => { vi.unstubAllGlobals(); vi.resetModules(); });

  async function loadWith(body: string): Promise<unknown> {
    vi.resetModules(); // a fresh cache of presets
    vi.stubGlobal('document', { baseURI: 'http://localhost/learn/page.html' });
    vi.stubGlobal('fetch', async () => new Response(body, { status: 200 }));
    const { loadChain } = await import('../../src/lessons/runtime/chains');
    return loadChain('planar3');
  }

  function messageOf(text: string): string {
    try { parseChain(text, 'planar3.json'); } catch (e) { return (e as ChainError).message; }
    return '';
  }

  it('a valid preset loads as the core reads it', async () => {
    const text = readFileSync('public/chains/planar3.json', 'utf8');
    expect(await loadWith(text)).toEqual(parseChain(text, 'planar3.json'));
  });

  it('a damaged preset is refused with the core validator\'s message, as in the playground', async () => {
    const text = readFileSync('public/chains/planar3.json', 'utf8').replace('"revolute"', '"revolut"');
    for (const damaged of [text, '{ "name": ']) {
      const expected = messageOf(damaged);
      expect(expected).not.toBe('');
      await expect(loadWith(damaged)).rejects.toThrow(expected);
    }
  });
});
