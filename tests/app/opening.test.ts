/**
 * What the playground opens with (src/app/page/opening.ts): the link's chain when it opens, with the
 * rest of the link; the default chain and only the link's solver otherwise; and the messages left
 * for the student. No page: the URDF fetch is a stub.
 */
import { describe, expect, it } from 'vitest';
import { DEFAULT_CHAIN, openingChain, openingConfig, openingMessages, type FetchUrdf } from '../../src/app/page/opening';
import type { LinkState } from '../../src/ui/urlState';
import { loadChain } from '../helpers/chains';

const planar3 = loadChain('planar3');
const noUrdf: FetchUrdf = () => Promise.reject(new Error('no URDF in this test'));

describe('openingChain: the chain the link asks for', () => {
  it('a preset needs no chain data and leaves no problem', async () => {
    expect(await openingChain({ chain: 'planar4' }, [], noUrdf)).toEqual({ problems: [], urdfNotes: [] });
  });

  it('the chain the link carries is checked and opened', async () => {
    const opened = await openingChain({ chainText: JSON.stringify(planar3) }, [], noUrdf);
    expect(opened.problems).toEqual([]);
    expect(opened.chainData?.name).toBe(planar3.name);
    expect(opened.chainData?.joints.length).toBe(planar3.joints.length);
  });

  it('a chain in the link that is not valid is named as such, and the default chain shown', async () => {
    const opened = await openingChain({ chainText: '{"joints": 3' }, [], noUrdf);
    expect(opened.chainData).toBeUndefined();
    expect(opened.problems).toHaveLength(1);
    expect(opened.problems[0]).toMatch(/^The chain in the link is not valid: .* Showing the default chain\.$/s);
  });

  it('an imported chain is found among the stored ones, else named as not stored', async () => {
    const mine = { ...planar3, name: 'my arm' };
    expect((await openingChain({ chain: 'imported:my arm' }, [mine], noUrdf)).chainData).toBe(mine);
    const missing = await openingChain({ chain: 'imported:other arm' }, [mine], noUrdf);
    expect(missing.chainData).toBeUndefined();
    expect(missing.problems).toEqual(['The link refers to the chain “other arm”, which is not stored in this browser (the link did not carry it); showing the default chain.']);
  });

  it('an unknown preset name is named', async () => {
    expect((await openingChain({ chain: 'planar99' }, [], noUrdf)).problems).toEqual(['The link names a chain “planar99” that does not exist; showing the default chain.']);
  });

  it('a URDF file is fetched, its notes kept; a failed fetch says whether the default chain is shown', async () => {
    const fetched = await openingChain({ urdf: 'urdf/arm.urdf' }, [], (path) => Promise.resolve({ chain: { ...planar3, name: path }, notes: ['a note'] }));
    expect(fetched.chainData?.name).toBe('urdf/arm.urdf');
    expect(fetched.urdfNotes).toEqual(['a note']);
    expect((await openingChain({ urdf: 'x.urdf' }, [], noUrdf)).problems).toEqual(['no URDF in this test Showing the default chain.']);
    // with a preset beside it, that preset is shown instead, so the default chain is not promised
    expect((await openingChain({ urdf: 'x.urdf', chain: 'planar3' }, [], noUrdf)).problems).toEqual(['no URDF in this test']);
  });
});

describe('openingConfig: the first configuration', () => {
  const link: LinkState = {
    chain: 'planar3', solver: 'dls', mode: 'ik', q: [0.1, 0.2, 0.3], targets: [[1, 1, 0]], iteration: 4, sub: 1, variant: 'custom',
    options: { lambda: 0.2 }, locked: [1], obstacles: false, obstacleList: [{ center: [1, 0, 0], radius: 0.2 }],
  };

  it('a preset link opens with everything the link holds; variant=custom opens over the lecture variant', () => {
    const config = openingConfig(link, undefined);
    expect(config.chain).toBe('planar3');
    expect(config.chainData).toBeUndefined();
    expect(config).toMatchObject({ solver: 'dls', mode: 'ik', q: [0.1, 0.2, 0.3], targets: [[1, 1, 0]], iteration: 4, sub: 1, variant: 'lecture', options: { lambda: 0.2 }, locked: [1] });
    // the obstacle list only with the obstacles on
    expect(config.obstacleList).toBeUndefined();
    expect(openingConfig({ ...link, obstacles: true }, undefined).obstacleList).toEqual(link.obstacleList);
  });

  it('chain data opens in place of the chain name', () => {
    const config = openingConfig({ ...link, chain: 'imported:x', variant: 'enhanced' }, planar3);
    expect(config.chainData).toBe(planar3);
    expect('chain' in config).toBe(false);
    expect(config.variant).toBe('enhanced');
    expect(config.q).toEqual([0.1, 0.2, 0.3]);
  });

  it('a link whose chain does not open keeps only its solver, on the default chain, in step-through', () => {
    expect(openingConfig({ ...link, chain: 'planar99' }, undefined)).toEqual({ chain: DEFAULT_CHAIN, solver: 'dls', mode: 'step' });
    expect(openingConfig({}, undefined)).toEqual({ chain: DEFAULT_CHAIN, mode: 'step' });
  });

  it('a preset link without a mode opens in step-through', () => {
    expect(openingConfig({ chain: 'planar4' }, undefined).mode).toBe('step');
  });
});

describe('openingMessages: what the banner says', () => {
  it('up to two problems each on their own, as errors', () => {
    expect(openingMessages(['a', 'b'], undefined, [])).toEqual([{ text: 'a', kind: 'error' }, { text: 'b', kind: 'error' }]);
    expect(openingMessages([], undefined, [])).toEqual([]);
  });

  it('more than two in one message that lists them', () => {
    expect(openingMessages(['a', 'b', 'c'], undefined, [])).toEqual([{ text: 'Opening this page found 3 problems; the rest of the link was used:\na\nb\nc', kind: 'error' }]);
  });

  it('the URDF notes after them, as a note named by the file', () => {
    expect(openingMessages(['a'], 'urdf/robots/ur5.urdf', ['n1', 'n2'])).toEqual([
      { text: 'a', kind: 'error' },
      { text: 'Notes on the URDF “ur5.urdf”:\nn1\nn2', kind: 'info' },
    ]);
  });
});
