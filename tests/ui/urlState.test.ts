// The link reader never throws, whatever the text; what it writes it reads back; an imported chain
// travels after "#". The packed chain is checked against Node's own zlib (an independent inflater).
import fc from 'fast-check';
import { inflateRawSync } from 'node:zlib';
import { describe, expect, it } from 'vitest';
import { decodeState, encodeState, LINK_VERSION, MAX_COORDINATE, packChain } from '../../src/ui/urlState';
import type { ChainDescription } from '../../src/core/chain/types';

const chain: ChainDescription = {
  format: 'kinematics-chain/1',
  name: 'two',
  joints: [
    { name: 'a', parent: null, type: 'revolute', origin: { xyz: [0, 0, 0], rpy: [0, 0, 0] }, axis: [0, 0, 1] },
    { name: 'b', parent: 'a', type: 'revolute', origin: { xyz: [1, 0, 0], rpy: [0, 0, 0] }, axis: [0, 0, 1] },
  ],
  effectors: [{ name: 'tip', parent: 'b', origin: { xyz: [1, 0, 0], rpy: [0, 0, 0] } }],
};

describe('link state', () => {
  it('never throws and keeps every number it accepts finite and in range, whatever the text', async () => {
    const keys = fc.constantFrom('v', 'chain', 'cd', 'solver', 'mode', 'q', 't', 'rpy', 'it', 'sub', 'lambda', 'tolerance', 'lock', 'cam', 'view', 'obs', 'race', 'x');
    const values = fc.oneof(fc.string(), fc.constantFrom('1e308', 'NaN', '-0', 'Infinity', '1,2', '1,2,3;4,5,6', 'z', 'j', 'zAAAA', '0x10', ''));
    await fc.assert(
      fc.asyncProperty(fc.array(fc.tuple(keys, values), { maxLength: 8 }), fc.string(), async (pairs, hash) => {
        const query = pairs.map(([k, v]) => `${k}=${encodeURIComponent(v)}`).join('&');
        const { state, messages } = await decodeState(query, `#${hash}`);
        for (const list of [state.q ?? [], ...(state.targets ?? []), ...(state.rpy ?? [])]) {
          for (const x of list) expect(Number.isFinite(x) && Math.abs(x) <= MAX_COORDINATE).toBe(true);
        }
        for (const m of messages) expect(typeof m).toBe('string');
      }),
      { numRuns: 400 },
    );
  });

  it('reads back what it writes, with v=1 first and the chain after "#"', async () => {
    await fc.assert(
      fc.asyncProperty(
        fc.array(fc.double({ min: -100, max: 100, noNaN: true }), { minLength: 1, maxLength: 12 }),
        fc.tuple(fc.double({ min: -10, max: 10, noNaN: true }), fc.double({ min: -10, max: 10, noNaN: true }), fc.double({ min: -10, max: 10, noNaN: true })),
        fc.integer({ min: 0, max: 5000 }),
        async (q, t, it) => {
          const text = await encodeState({ chain: 'imported:two', chainData: chain, solver: 'dls', mode: 'step', q, targets: [t], iteration: it });
          expect(text.startsWith(`v=${LINK_VERSION}&`)).toBe(true);
          const [search, hash] = text.split('#');
          expect(search).not.toContain('cd=');
          const { state, messages } = await decodeState(search, `#${hash}`);
          expect(messages).toEqual([]);
          // -0 is written "0" (String(-0)), so it reads back as 0
          const plain = (x: number) => (x === 0 ? 0 : x);
          expect(state.q).toEqual(q.map(plain));
          expect(state.targets).toEqual([t.map(plain)]);
          expect(state.iteration).toBe(it || undefined);
          expect(JSON.parse(state.chainText!)).toEqual(chain);
        },
      ),
      { numRuns: 60 },
    );
  });

  it('packs a chain as deflate-raw that zlib inflates to the same JSON', async () => {
    const packed = await packChain(chain);
    expect(packed[0]).toBe('z');
    expect(JSON.parse(inflateRawSync(Buffer.from(packed.slice(1), 'base64url')).toString('utf8'))).toEqual(chain);
  });

  it('names a link from another version, and unknown settings, without failing', async () => {
    expect((await decodeState('v=0&chain=planar2&speed=3')).messages).toEqual([expect.stringContaining('version 0')]);
    expect((await decodeState('chain=planar2&speed=3&old=1')).messages).toEqual([expect.stringContaining('2 unknown settings "speed", "old"')]);
    expect((await decodeState('chain=planar2', '#cd=z!!!')).messages).toEqual([expect.stringContaining('damaged')]);
  });

  it('reads and writes the variant, layers (true/false, inf) and race entries with a variant; older dampingMode is kept for the page to map', async () => {
    const text = await encodeState({ chain: 'planar3', solver: 'ccd', variant: 'custom', options: { ccdLookahead: true, maxStep: Infinity, lambda: 0.2 }, race: ['ccd', 'ccd:enhanced'] });
    expect(text).toContain('variant=custom');
    expect(text).toContain('ccdLookahead=true');
    expect(text).toContain('maxStep=inf');
    const { state, messages } = await decodeState(text);
    expect(messages).toEqual([]);
    expect(state.variant).toBe('custom');
    expect(state.options).toEqual({ ccdLookahead: true, maxStep: Infinity, lambda: 0.2 });
    expect(state.race).toEqual(['ccd', 'ccd:enhanced']);
    const old = await decodeState('chain=planar3&solver=dls&dampingMode=adaptive&lambda=0.3');
    expect(old.messages).toEqual([]);
    expect(old.state.options).toEqual({ lambda: 0.3, dampingMode: 'adaptive' });
    expect(old.state.variant).toBeUndefined();
  });

  it('names a bad variant, layer value or race entry, and leaves it out', async () => {
    const { state, messages } = await decodeState('chain=planar3&variant=best&ccdLookahead=maybe&race=ccd,ccd:nonsense&dampingMode=odd');
    expect(state.variant).toBeUndefined();
    expect(state.options).toBeUndefined();
    expect(state.race).toBeUndefined();
    expect(messages.join('\n')).toContain('variant "best"');
    expect(messages.join('\n')).toContain('Look-ahead "maybe" is not true or false');
    expect(messages.join('\n')).toContain('ccd:nonsense');
    expect(messages.join('\n')).toContain('damping mode "odd"');
  });
});
