/**
 * The configuration step alone (src/app/configuration.ts checkConfig): a LoadConfig checked against a
 * playground into a plan and messages, without a controller, a page or a frame loop. It changes
 * nothing; each invalid part gets its message and its default while the rest of the plan is as given.
 */
import { describe, expect, it } from 'vitest';
import { checkConfig, type ConfigContext, type LoadConfig } from '../../src/app/configuration';
import { Skeleton } from '../../src/core/chain/skeleton';
import { defaultObstacles, defaultPoses } from '../../src/core/chain/defaults';
import { loadChain } from '../helpers/chains';

const planar3 = loadChain('planar3');
const spatial7 = loadChain('spatial7');

/** A playground with nothing loaded yet (the controller before its first load). */
function empty(): ConfigContext {
  return {
    description: null, solver: 'ccd', race: null, options: {}, targets: new Float64Array(3), rotations: null,
    rpy: new Float64Array(3), obstaclesOn: false, obstacles: [], main: null,
  };
}

/** A playground showing `chain` with DLS, a pose, a target, a lock and the obstacle on. */
function showing(chain = planar3): ConfigContext {
  const obstacles = [{ center: [0.2, 0.3, 0] as [number, number, number], radius: 0.1 }];
  const locked = Uint8Array.of(0, 1, 0);
  return {
    description: chain, solver: 'dls', race: null, options: { variant: 'enhanced', lambda: 0.2 },
    targets: Float64Array.of(0.5, 0.6, 0), rotations: null, rpy: new Float64Array(3), obstaclesOn: true, obstacles,
    main: { q0: Float64Array.of(0.1, 0.2, 0.3), problem: { locked } },
  };
}

const check = (now: ConfigContext, config: LoadConfig, chain = planar3) => checkConfig(now, chain, `imported:${chain.name}`, config);

describe('checkConfig', () => {
  it('a valid configuration becomes the plan as given, with no message', () => {
    const { plan, messages } = check(empty(), { solver: 'dls', mode: 'ik', q: [0.1, 0.2, 0.3], target: [1, 1, 0], variant: 'enhanced', locked: [2], obstacles: true });
    expect(messages).toEqual([]);
    expect(plan.chainChanged).toBe(true);
    expect(plan.solver).toBe('dls');
    expect(plan.mode).toBe('ik');
    expect(plan.options).toEqual({ variant: 'enhanced' });
    expect(Array.from(plan.homeQ)).toEqual([0.1, 0.2, 0.3]);
    expect(Array.from(plan.targets)).toEqual([1, 1, 0]);
    expect(Array.from(plan.locked)).toEqual([0, 0, 1]);
    expect(plan.obstaclesOn).toBe(true);
    // the default sphere, between this start pose and this target
    const sk = new Skeleton(planar3);
    expect(plan.obstacles).toEqual(defaultObstacles(sk, Float64Array.of(0.1, 0.2, 0.3), Float64Array.of(1, 1, 0)));
    expect(plan.planar).toBe(true);
    expect(plan.rotations).toBeNull();
  });

  it('changes nothing in the playground it is checked against', () => {
    const now = showing();
    const before = JSON.stringify({ ...now, targets: Array.from(now.targets), q0: Array.from(now.main!.q0), locked: Array.from(now.main!.problem.locked) });
    check(now, { chain: 'planar3', q: [1, 2, 3], targets: [[9, 9, 9]], locked: [0], obstacles: false, options: { lambda: 0.5 } });
    const after = JSON.stringify({ ...now, targets: Array.from(now.targets), q0: Array.from(now.main!.q0), locked: Array.from(now.main!.problem.locked) });
    expect(after).toBe(before);
  });

  it('a bad field gets its message and its default; the rest of the configuration is applied', () => {
    const { plan, messages } = check(empty(), { solver: 'dls', q: [0.1, 0.2], target: [1, Number.NaN, 0], locked: [7], mode: 'step' });
    const text = messages.join('\n');
    expect(messages).toHaveLength(3);
    expect(text).toMatch(/The pose has 2 values; chain "planar3" has 3 joint variables\. Using its default pose\./);
    expect(text).toMatch(/Target must be three finite numbers within ±\d+ m; got \[1, NaN, 0\]\. Using the default target\./);
    expect(text).toMatch(/Joint variable 7 does not exist in chain "planar3" \(it has 3\); it was not locked\./);
    const defaults = defaultPoses(new Skeleton(planar3));
    expect(Array.from(plan.homeQ)).toEqual(Array.from(defaults.home));
    expect(Array.from(plan.targets)).toEqual(Array.from(defaults.targets));
    expect(Array.from(plan.locked)).toEqual([0, 0, 0]);
    // the valid fields
    expect(plan.solver).toBe('dls');
    expect(plan.mode).toBe('step');
  });

  it('the messages come in the order of the checks: solver, options, pose, targets, rotations, locks, obstacles', () => {
    const { messages } = check(empty(), {
      solver: 'newton' as never, options: { lambda: -1 }, q: [1], target: [1e9, 0, 0], rpy: [[1, 2, Number.NaN]], locked: [-1],
      obstacleList: [{ center: [0, 0, Number.POSITIVE_INFINITY], radius: 1 }],
    });
    const order = [/no solver "newton"/, /λ|lambda/i, /The pose has 1 value;/, /Target must be/, /target rotation/, /Joint variable -1/, /Obstacles must be/];
    const at = order.map((re) => messages.findIndex((m) => re.test(m)));
    expect(at.every((k) => k >= 0)).toBe(true);
    expect([...at].sort((a, b) => a - b)).toEqual(at);
  });

  it('on the same chain, what the configuration does not name stays: solver, options, start pose, target, locks, obstacles', () => {
    const now = showing();
    const { plan, messages } = checkConfig(now, planar3, 'imported:planar3', {});
    expect(messages).toEqual([]);
    expect(plan.chainChanged).toBe(false);
    expect(plan.solver).toBe('dls');
    expect(plan.options).toEqual({ variant: 'enhanced', lambda: 0.2 });
    expect(Array.from(plan.homeQ)).toEqual([0.1, 0.2, 0.3]);
    expect(Array.from(plan.targets)).toEqual([0.5, 0.6, 0]);
    expect(Array.from(plan.locked)).toEqual([0, 1, 0]);
    // the very same obstacle objects (the solvers' problems hold them)
    expect(plan.obstacles).toBe(now.obstacles);
  });

  it('a new chain keeps only the variant: other options, locks, targets and pose goals start afresh', () => {
    const now = { ...showing(), rotations: new Float64Array(9) };
    const { plan, messages } = checkConfig(now, spatial7, 'spatial7', {});
    expect(messages).toEqual([]);
    expect(plan.chainChanged).toBe(true);
    expect(plan.options).toEqual({ variant: 'enhanced' });
    expect(Array.from(plan.locked)).toEqual(new Array(7).fill(0));
    expect(Array.from(plan.targets)).toEqual(Array.from(defaultPoses(new Skeleton(spatial7)).targets));
    expect(plan.rotations).toBeNull();
    expect(plan.planar).toBe(false);
  });

  it('options given keep the page\'s variant unless they name one; a variant given resets the layers to its preset', () => {
    const kept = checkConfig(showing(), planar3, 'imported:planar3', { options: { tolerance: 1e-4 } });
    expect(kept.plan.options).toEqual({ variant: 'enhanced', tolerance: 1e-4 });
    const reset = checkConfig({ ...showing(), options: { variant: 'lecture', lineSearch: true } }, planar3, 'imported:planar3', { variant: 'lecture' });
    expect(reset.plan.options).toEqual({ variant: 'lecture' });
    const perFrame = check(empty(), { options: { iterationsPerFrame: 5 } });
    expect(perFrame.plan.iterationsPerFrame).toBe(5);
    expect(perFrame.plan.options).toEqual({});
  });

  it('pose goals given become rotations, one 3×3 per goal', () => {
    const { plan, messages } = check(empty(), { rpy: [[0, 0, Math.PI / 2]] }, spatial7);
    expect(messages).toEqual([]);
    expect(plan.rotations).not.toBeNull();
    const R = Array.from(plan.rotations!).map((x) => Math.round(x * 1e12) / 1e12 + 0);
    // a quarter turn about z: x → y
    expect(R).toEqual([0, -1, 0, 1, 0, 0, 0, 0, 1]);
  });

  it('a race of unknown entries is refused, with its messages; a valid race sets the solver shown', () => {
    const bad = check(empty(), { race: ['ccd'] as never });
    expect(bad.plan.race).toBeNull();
    expect(bad.messages.join('\n')).toMatch(/A race needs two to four solvers\./);
    const good = check(empty(), { race: ['fabrik', 'ccd:enhanced'] as never });
    expect(good.messages).toEqual([]);
    expect(good.plan.race).toEqual(['fabrik', 'ccd:enhanced']);
    expect(good.plan.solver).toBe('fabrik');
  });
});
