/**
 * Solver robustness at scale: random chains (every joint type, trees, limits), random targets (near,
 * far, at the root, absurdly far), random starts and locks. For every solver: no exception, no NaN or
 * Infinity, limits hold after every step, and no single iteration takes unboundedly long. Every
 * iterative solver in both variants (the lecture one, the default, and the enhanced one, every layer on).
 * `npm test` runs a small sample; `npm run fuzz` (FUZZ_LONG=1) runs 10⁵ cases per solver.
 */
import { describe, expect, it } from "vitest";
import fc from 'fast-check';
import { Skeleton } from '../../src/core/chain/skeleton';
import { SOLVERS, SOLVER_NAMES, makeProblem, solve, mulberry32, type SolverName, type Variant } from '../../src/core/ik/index';
import { arbChain, serialChain } from '../helpers/chains';
import type { ChainDescription } from '../../src/core/chain/types';

const LONG = !!process.env.FUZZ_LONG;
const RUNS = LONG ? 100_000 : 150;
/** generous: a freeze detector, not a benchmark */
const MAX_STEP_MS = 2000;

/** A random two-link planar arm (the only chains the analytic solver takes). */
const arbTwoLink = fc.record({ l1: fc.double({ min: 0.05, max: 3, noNaN: true }), l2: fc.double({ min: 0.05, max: 3, noNaN: true }), lim: fc.boolean() }).map(({ l1, l2, lim }): ChainDescription => ({
  format: 'kinematics-chain/1', name: 'two-link',
  joints: [
    { name: 'a', parent: null, type: 'revolute', origin: { xyz: [0, 0, 0], rpy: [0, 0, 0] }, axis: [0, 0, 1], ...(lim ? { limits: [[-2, 2]] as [number, number][] } : {}) },
    { name: 'b', parent: 'a', type: 'revolute', origin: { xyz: [l1, 0, 0], rpy: [0, 0, 0] }, axis: [0, 0, 1], ...(lim ? { limits: [[-2.5, 0.5]] as [number, number][] } : {}) },
  ],
  effectors: [{ name: 'tip', parent: 'b', origin: { xyz: [l2, 0, 0], rpy: [0, 0, 0] } }],
}));

const arbCase = (name: SolverName, variant: Variant) => fc.record({
  // lecture FABRIK moves points that keep their distances: hinges, ball and fixed joints (it refuses other chains: ik-fabrik.test.ts)
  chain: name === 'analytic' ? arbTwoLink : arbChain({ maxJoints: 8, limits: true, types: name === 'fabrik' && variant === 'lecture' ? ['revolute', 'spherical', 'fixed'] : undefined }),
  seed: fc.integer({ min: 1, max: 2 ** 30 }),
  scale: fc.constantFrom(0, 0.5, 1, 3, 1e6),
  lockSome: fc.boolean(),
  pose: fc.boolean(),
  obstacles: fc.boolean(),
});

function checkCase(name: SolverName, variant: Variant, c: { chain: ChainDescription; seed: number; scale: number; lockSome: boolean; pose: boolean; obstacles: boolean }) {
  const sk = new Skeleton(c.chain);
  const random = mulberry32(c.seed);
  const r = () => 2 * random() - 1;
  const goals = (name === 'analytic' || name === 'ccd' ? [0] : sk.effectorNames.map((_, k) => k)).map((k) => ({
    effector: k,
    position: [r() * c.scale, r() * c.scale, r() * c.scale],
    rotation: c.pose && name !== 'analytic' && name !== 'fabrik' && name !== 'ccd' ? [[0, -1, 0], [1, 0, 0], [0, 0, 1]] : undefined,
  }));
  const locked = Array.from({ length: sk.dof }, () => (c.lockSome && random() < 0.3 ? 1 : 0));
  const obstacles = c.obstacles ? [{ center: [r(), r(), r()] as [number, number, number], radius: 0.2 + 0.3 * random() }] : [];
  const problem = makeProblem(sk, goals, obstacles, locked);
  for (let v = 0; v < sk.dof; v++) sk.q[v] = Math.max(sk.lower[v], Math.min(sk.upper[v], r() * 2));
  sk.forward();
  let last = performance.now();
  let worst = 0;
  const result = solve(problem, SOLVERS[name], { variant, maxIterations: 20, restarts: c.pose ? 1 : 0 }, {
    onStep: () => {
      const now = performance.now();
      worst = Math.max(worst, now - last);
      last = now;
      for (let v = 0; v < sk.dof; v++) {
        const x = sk.q[v];
        if (!Number.isFinite(x)) throw new Error(`${name}: q[${v}] = ${x}`);
        if (x < sk.lower[v] - 1e-12 || x > sk.upper[v] + 1e-12) throw new Error(`${name}: q[${v}] = ${x} outside [${sk.lower[v]}, ${sk.upper[v]}]`);
      }
    },
  });
  if (!Number.isFinite(result.positionError) || !result.q.every(Number.isFinite)) throw new Error(`${name}: non-finite result`);
  if (worst > MAX_STEP_MS) throw new Error(`${name}: one iteration took ${worst.toFixed(0)} ms`);
}

describe(`solver robustness on random chains and targets (${RUNS} cases per solver)`, () => {
  for (const name of SOLVER_NAMES) {
    // (the analytic solver has one behaviour: it accepts a variant without effect)
    for (const variant of name === 'analytic' ? ['lecture' as const] : (['lecture', 'enhanced'] as const)) {
      it(name === 'analytic' ? name : `${name} (${variant})`, () => {
        fc.assert(fc.property(arbCase(name, variant), (c) => { checkCase(name, variant, c); }), { numRuns: RUNS, seed: 20261213 });
      }, LONG ? 3_600_000 : 60_000);
    }
  }
});

describe('targets: finite but absurd coordinates are refused', () => {
  it('makeProblem refuses a coordinate beyond ±1e9 m (its squared distance overflows from about 1e154 m) with a RangeError, and takes one at the bound', () => {
    const sk = new Skeleton(serialChain([1, 1, 1]));
    for (const t of [[1e308, 0, 0], [0, -1e10, 0], [0, 0, 2e9]]) expect(() => makeProblem(sk, [{ position: t }])).toThrow(/within ±1000000000 m/);
    expect(() => makeProblem(sk, [{ position: [1e9, -1e9, 0] }])).not.toThrow();
    // and a far target within the bound gives finite results
    sk.q.fill(0);
    sk.forward();
    const result = solve(makeProblem(sk, [{ position: [1e9, 0, 0] }]), SOLVERS.dls, {});
    expect(Number.isFinite(result.positionError)).toBe(true);
    expect(result.status).toBe('unreachable');
  });
});
