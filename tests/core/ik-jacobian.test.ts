/**
 * The four Jacobian solvers (src/core/ik/jacobianTranspose.ts, pseudoInverse.ts, dls.ts, sdls.ts):
 * convergence on the benchmark's shared targets, unreachable targets, real arms with full poses, the
 * humanoid's five effectors, each method's formula against its definition, obstacles, and property
 * tests on random chains (no NaN, limits after every step, determinism, history replay).
 */
import { describe, expect, it } from 'vitest';
import fc from 'fast-check';
import { Matrix, SingularValueDecomposition } from 'ml-matrix';
import { Skeleton } from '../../src/core/chain/skeleton';
import { analyticJacobian } from '../../src/core/chain/jacobian';
import { luSolve } from '../../src/core/math/linalg';
import { makeProblem, positionError, orientationErrorVector, type GoalInput } from '../../src/core/ik/goals';
import { solve, withDefaults, mulberry32, randomConfiguration } from '../../src/core/ik/solve';
import { IkHistory } from '../../src/core/ik/history';
import type { IkProblem, Obstacle, Solver, SolverOptions, StepTrace } from '../../src/core/ik/types';
import { jacobianTransposeSolver } from '../../src/core/ik/jacobianTranspose';
import { transposeDelta } from '../../src/core/ik/lecture/transpose';
import { pseudoInverseSolver } from '../../src/core/ik/pseudoInverse';
import { dlsSolver } from '../../src/core/ik/dls';
import { sdlsSolver } from '../../src/core/ik/sdls';
import type { JacobianWorkspace } from '../../src/core/ik/jacobianCommon';
import { deepestPenetration, linkSegments } from '../../src/core/ik/layers/obstacles';
import { symmetricEigenvalues } from '../../src/core/math/linalg';
import { arbChain, arbQ, loadChain, serialChain, snakeAxis } from '../helpers/chains';
import { allFinite, closestReachable, loadTargets, withinLimits } from '../helpers/ik';

const SOLVERS: readonly Solver[] = [jacobianTransposeSolver, pseudoInverseSolver, dlsSolver, sdlsSolver];
/** The enhanced variant: every layer on (the line search, the Newton stretch, the saddle escape, …). */
const ENHANCED = { variant: 'enhanced' } as const;
const VARIANTS = ['lecture', 'enhanced'] as const;

/** Every k-th case, so a sample spreads over the whole file. */
function sample<T>(all: T[], count: number): T[] {
  const k = Math.max(1, Math.floor(all.length / count));
  return all.filter((_, i) => i % k === 0).slice(0, count);
}

/** Solves from the all-zero (straight, singular) start, as the benchmark does. */
function solveFromZero(sk: Skeleton, goals: GoalInput[], solver: Solver, options: Partial<SolverOptions>, obstacles: Obstacle[] = []) {
  sk.q.fill(0);
  sk.forward();
  const problem = makeProblem(sk, goals, obstacles);
  return { problem, result: solve(problem, solver, options) };
}

function rotationOf(sk: Skeleton, k: number): number[] {
  const f = sk.effectorFrame, b = 16 * k;
  return [f[b], f[b + 4], f[b + 8], f[b + 1], f[b + 5], f[b + 9], f[b + 2], f[b + 6], f[b + 10]];
}

// ─────────────────────────────────────────────────────────────────────────────────────────────
// Convergence on the benchmark's targets
// ─────────────────────────────────────────────────────────────────────────────────────────────

describe('convergence from the straight start on the shared position targets (enhanced)', () => {
  // The rates the solvers stand behind in the enhanced variant (to 1e-3 within 100 iterations; the
  // transpose within 1000): measured on the full files, all four are at or above these (see the report).
  const rate: Record<string, number> = { 'jacobian-transpose': 0.9, 'pseudo-inverse': 0.95, dls: 0.99, sdls: 0.99 };
  const chains: [string, number][] = [['planar3', 40], ['planar10', 40], ['spatial7', 40], ['snake100', 12]];
  for (const solver of SOLVERS) {
    for (const [name, count] of chains) {
      it(`${solver.name} on ${name}`, () => {
        const sk = new Skeleton(loadChain(name));
        const cases = sample(loadTargets(name).reachable, count);
        const maxIterations = solver.name === 'jacobian-transpose' ? 1000 : 100;
        let converged = 0;
        for (const c of cases) {
          const { problem, result } = solveFromZero(sk, [{ position: c.position }], solver, { ...ENHANCED, maxIterations });
          expect(allFinite(result.q)).toBe(true);
          if (result.status === 'converged') {
            converged++;
            expect(positionError(sk, problem.goals[0])).toBeLessThanOrEqual(1e-3);
          }
        }
        // at most ⌊(1 − rate)·count⌋ failures in the sample
        expect(cases.length - converged).toBeLessThanOrEqual(Math.floor((1 - rate[solver.name]) * cases.length));
      });
    }
  }
});

describe('unreachable targets: the chain ends stretched straight toward the target (enhanced: the Newton stretch, the line search)', () => {
  // final distance − the closest reachable distance, per solver. Before the Newton steps of
  // newtonStretch.ts (measured on planar10: the transpose ~1e-6 after 1000 iterations, SDLS ~1e-3, the
  // pseudo-inverse stopped slightly bent, once the straightening direction's σ fell below its cut-off)
  // these were 1e-4, 5e-3 and 2e-2; now every method ends straight to rounding, as DLS did.
  const tolerance: Record<string, number> = { 'jacobian-transpose': 1e-6, 'pseudo-inverse': 1e-6, dls: 1e-6, sdls: 1e-6 };
  for (const solver of SOLVERS) {
    for (const name of ['planar3', 'planar10', 'spatial7']) {
      it(`${solver.name} on ${name}: stretched, and the distance never grows (no oscillation)`, () => {
        const sk = new Skeleton(loadChain(name));
        const targets = loadTargets(name);
        const gaps: number[] = [];
        for (const c of sample(targets.unreachable, 12)) {
          sk.q.fill(0);
          sk.forward();
          const problem = makeProblem(sk, [{ position: c.position }]);
          let growing = 0;
          const result = solve(problem, solver, { ...ENHANCED, maxIterations: 100 }, {
            onStep: (t) => { if (t.errorAfter > t.errorBefore) growing++; },
          });
          expect(allFinite(result.q)).toBe(true);
          expect(result.status).toBe('unreachable');
          expect(growing).toBe(0);
          gaps.push(result.positionError - closestReachable(name, c.position, targets.reach_upper_bound, sk));
        }
        gaps.sort((a, b) => a - b);
        // every gap is ≥ 0 up to rounding (nothing beats the closest reachable distance)
        expect(gaps[0]).toBeGreaterThan(-1e-9);
        // the median within the tolerance, the largest within ten times it (before the Newton steps
        // SDLS and the pseudo-inverse left a target behind spatial7's start, a saddle, too slowly for this)
        expect(gaps[Math.floor(gaps.length / 2)]).toBeLessThanOrEqual(tolerance[solver.name]);
        expect(gaps[gaps.length - 1]).toBeLessThanOrEqual(tolerance[solver.name] * 10);
      });
    }
  }

  for (const solver of SOLVERS) {
    it(`${solver.name} on snake100 ends stretched within 100 iterations on every unreachable target (Newton steps out of reach)`, () => {
      const sk = new Skeleton(loadChain('snake100'));
      const targets = loadTargets('snake100');
      const gaps = targets.unreachable.map((c) => {
        const { result } = solveFromZero(sk, [{ position: c.position }], solver, ENHANCED);
        return result.positionError - closestReachable('snake100', c.position, targets.reach_upper_bound, sk);
      }).sort((a, b) => a - b);
      // Gauss–Newton DLS left a bend near the base (median gap 2.5e-3 m, 33 % within 1e-3 m); with
      // Newton steps taking the method's own step where H + μI was not positive definite, 98 (DLS),
      // 99 (transpose), 96 (pseudo-inverse), 94 (SDLS) of the 100; with the shift, all of them
      expect(gaps[0]).toBeGreaterThan(-1e-9);
      expect(gaps[Math.floor(gaps.length / 2)]).toBeLessThan(1e-9);
      expect(gaps[gaps.length - 1]).toBeLessThanOrEqual(1e-3);
    });
  }
});

describe('unreachable targets on generated chains (not the shared targets; enhanced)', () => {
  const arbCase = fc.record({
    lengths: fc.array(fc.double({ min: 0.05, max: 1, noNaN: true }), { minLength: 2, maxLength: 12 }),
    direction: fc.double({ min: -Math.PI, max: Math.PI, noNaN: true }),
    beyond: fc.double({ min: 1.05, max: 2.5, noNaN: true }),
  });

  for (const solver of SOLVERS) {
    it(`${solver.name}: the final distance is never below the closest reachable one, and every chain ends stretched within 100 iterations`, () => {
      // Without the Newton steps (./newtonStretch.ts), measured on 60 chains of 5–12 hinges of another
      // generator after 100 iterations: within 1e-3 m the transpose 17, the pseudo-inverse 21, SDLS
      // 42, Gauss–Newton DLS 55; with them all 60 for each method (and all 80 here).
      const gaps: number[] = [];
      let newtonSteps = 0;
      fc.assert(fc.property(arbCase, ({ lengths, direction, beyond }) => {
        // planar: the closest reachable distance to a target in its plane is exactly |t| − R, R the sum of the lengths
        const sk = new Skeleton(serialChain(lengths));
        const R = lengths.reduce((a, b) => a + b, 0);
        const d = beyond * R;
        sk.q.fill(0);
        sk.forward();
        const problem = makeProblem(sk, [{ position: [d * Math.cos(direction), d * Math.sin(direction), 0] }]);
        const result = solve(problem, solver, { ...ENHANCED, maxIterations: 100 }, { onStep: (t) => { if (t.jacobian!.newton) newtonSteps++; } });
        expect(allFinite(result.q)).toBe(true);
        expect(result.status).toBe('unreachable');
        expect(result.iterations).toBeLessThanOrEqual(100);
        gaps.push(result.positionError - (d - R));
      }), { numRuns: 80, seed: 4242 });
      gaps.sort((a, b) => a - b);
      expect(gaps[0]).toBeGreaterThan(-1e-9);
      expect(gaps[Math.floor(gaps.length / 2)]).toBeLessThan(1e-9);
      expect(gaps[gaps.length - 1]).toBeLessThanOrEqual(1e-3);
      expect(newtonSteps).toBeGreaterThan(80); // the trace says they were Newton steps (more than one a solve)
    });
  }
});

describe('unreachable targets on generated 100-joint snakes (enhanced)', () => {
  const arbCase = fc.record({
    lengths: fc.array(fc.double({ min: 0.02, max: 0.08, noNaN: true }), { minLength: 100, maxLength: 100 }),
    z: fc.double({ min: -1, max: 1, noNaN: true }),
    azimuth: fc.double({ min: -Math.PI, max: Math.PI, noNaN: true }),
    beyond: fc.double({ min: 1.05, max: 2, noNaN: true }),
  });

  for (const solver of SOLVERS) {
    it(`${solver.name} ends within 1e-3 m of the closest reachable distance within 100 iterations`, () => {
      // Gauss–Newton DLS alone stretched about a third (bench/NOTES.md); without the Newton steps the
      // transpose 0 of 20, the pseudo-inverse 0, SDLS 1. With them, all (and the targets behind the
      // start, the hard case, below).
      const gaps: number[] = [];
      fc.assert(fc.property(arbCase, ({ lengths, z, azimuth, beyond }) => {
        const sk = new Skeleton(serialChain(lengths, snakeAxis)); // (the benchmark's snakes have equal lengths)
        const R = lengths.reduce((a, b) => a + b, 0);
        const s = Math.sqrt(1 - z * z), d = beyond * R;
        const t = [d * s * Math.cos(azimuth), d * s * Math.sin(azimuth), d * z];
        const { result } = solveFromZero(sk, [{ position: t }], solver, { ...ENHANCED, maxIterations: 100 });
        expect(allFinite(result.q)).toBe(true);
        expect(result.iterations).toBeLessThanOrEqual(100);
        gaps.push(result.positionError - closestReachable('snake', t, R, sk));
      }), { numRuns: 40, seed: 2026 });
      gaps.sort((a, b) => a - b);
      expect(gaps[0]).toBeGreaterThan(-1e-9);
      expect(gaps[Math.floor(gaps.length / 2)]).toBeLessThan(1e-9);
      expect(gaps[gaps.length - 1]).toBeLessThanOrEqual(1e-3);
    });
  }
});

describe('unreachable targets behind generated 100-joint snakes (enhanced)', () => {
  // The hard case of the benchmark's snake100 misses: a target behind the straight start, near the
  // plane of the second axis, where the first joint has to turn by nearly π and the straight start
  // is close to a saddle. Before newtonStretch.ts shifted μ where H + μI is not positive definite
  // (and took the method's own Gauss–Newton step there instead), some of them ended in a hairpin
  // (two neighbouring joints at ±π, 2× a link short): measured on these 100 with the old code, the
  // transpose missed 2, the pseudo-inverse 5, SDLS 2, DLS none (it missed 2 of the benchmark's 100).
  const arbCase = fc.record({
    lengths: fc.array(fc.double({ min: 0.03, max: 0.07, noNaN: true }), { minLength: 100, maxLength: 100 }),
    elevation: fc.double({ min: -1.2, max: 1.2, noNaN: true }),
    azimuth: fc.double({ min: Math.PI - 0.3, max: Math.PI + 0.3, noNaN: true }),
  });
  for (const solver of SOLVERS) {
    it(`${solver.name} ends within 1e-3 m of the closest reachable distance within 100 iterations, no Newton step longer than maxStep`, () => {
      const gaps: number[] = [];
      let longestNewton = 0;
      fc.assert(fc.property(arbCase, ({ lengths, elevation, azimuth }) => {
        const sk = new Skeleton(serialChain(lengths, snakeAxis));
        const R = lengths.reduce((a, b) => a + b, 0), d = 1.5 * R;
        const t = [d * Math.cos(elevation) * Math.cos(azimuth), d * Math.cos(elevation) * Math.sin(azimuth), d * Math.sin(elevation)];
        sk.q.fill(0);
        sk.forward();
        const result = solve(makeProblem(sk, [{ position: t }]), solver, { ...ENHANCED, maxIterations: 100 }, {
          onStep: (trace) => {
            if (!trace.jacobian!.newton) return;
            // the trust region of newtonStretch.ts newtonStep: |Δθ| ≤ maxStep (0.5), also where H curves down
            let dd = 0;
            for (const x of trace.jacobian!.dq) dd += x * x;
            if (Math.sqrt(dd) > longestNewton) longestNewton = Math.sqrt(dd);
          },
        });
        expect(allFinite(result.q)).toBe(true);
        gaps.push(result.positionError - closestReachable('snake', t, R, sk));
      }), { numRuns: 100, seed: 77 });
      gaps.sort((a, b) => a - b);
      expect(gaps[0]).toBeGreaterThan(-1e-9);
      expect(gaps[gaps.length - 1]).toBeLessThanOrEqual(1e-3);
      expect(longestNewton).toBeGreaterThan(0);
      expect(longestNewton).toBeLessThanOrEqual(0.5 * (1 + 1e-12));
    });
  }
});

describe('saddles: the straight start with the target straight behind it (enhanced)', () => {
  // There Jᵀe = 0 (e lies along the chain, every column of J across it): without the escape along a
  // direction of negative curvature (jacobianCommon.ts escapeSaddle, the saddleEscape layer) every
  // Jacobian method stalled at the start, 6 m short on planar3 (as the lecture variant does).
  for (const solver of SOLVERS) {
    for (const name of ['planar3', 'planar10', 'spatial7']) {
      it(`${solver.name} on ${name}: leaves the start, turns around, ends (nearly) stretched`, () => {
        const sk = new Skeleton(loadChain(name));
        const targets = loadTargets(name);
        const R = targets.reach_upper_bound;
        for (const d of [1.5 * R, 1.05 * R]) {
          const t = [-d, 0, 0];
          const { result } = solveFromZero(sk, [{ position: t }], solver, { ...ENHANCED, maxIterations: 100 });
          expect(allFinite(result.q)).toBe(true);
          const gap = result.positionError - closestReachable(name, t, R, sk);
          // every method ends straight (before the Newton steps of newtonStretch.ts SDLS and the
          // transpose were still straightening the last bends, the pseudo-inverse stopped slightly
          // bent by its cut-off: 5e-3, 2e-2 and 2e-2 here)
          expect(gap).toBeLessThan(1e-3);
          expect(gap).toBeGreaterThan(-1e-9);
        }
      });
    }
  }
});

describe('solve(): options and result', () => {
  it('complete options (withDefaults) and the same partial options give the same solve bit for bit; hooks.q receives q', () => {
    const sk = new Skeleton(loadChain('spatial7'));
    const target = loadTargets('spatial7').reachable[3].position;
    const partial = { lambda: 0.2, maxIterations: 40 };
    const a = solveFromZero(sk, [{ position: target }], dlsSolver, partial).result;
    const out = new Float64Array(sk.dof);
    sk.q.fill(0);
    sk.forward();
    const b = solve(makeProblem(sk, [{ position: target }]), dlsSolver, withDefaults(partial), { q: out });
    expect(b.q).toBe(out);
    expect(Array.from(b.q)).toEqual(Array.from(a.q));
    expect([b.iterations, b.status, b.positionError, b.orientationError, b.restartsUsed]).toEqual([a.iterations, a.status, a.positionError, a.orientationError, a.restartsUsed]);
    // the result's q is a copy, not the skeleton's own array
    expect(a.q).not.toBe(sk.q);
  });
});

describe('real arms, full 6-D poses to 1e-5 m and 1e-5 rad, with random restarts (enhanced)', () => {
  const pose = { ...ENHANCED, tolerance: 1e-5, orientationTolerance: 1e-5, restarts: 50 };
  for (const name of ['puma560', 'panda', 'ur5']) {
    it(`dls reaches every sampled ${name} pose`, () => {
      const sk = new Skeleton(loadChain(name));
      for (const c of sample(loadTargets(name).reachable, 40)) {
        const { problem, result } = solveFromZero(sk, [{ position: c.position, rotation: c.rotation }], dlsSolver, pose);
        expect(result.status).toBe('converged');
        // checked independently of the solver's own bookkeeping
        expect(positionError(sk, problem.goals[0])).toBeLessThanOrEqual(1e-5);
        expect(orientationErrorVector(sk, problem.goals[0], new Float64Array(3), 0)).toBeLessThanOrEqual(1e-5);
        expect(withinLimits(sk)).toBe(true);
      }
    });
  }

  for (const [solver, least] of [[sdlsSolver, 0.95], [pseudoInverseSolver, 0.85]] as const) {
    it(`${solver.name} reaches most sampled poses of the three arms`, () => {
      let converged = 0, total = 0;
      for (const name of ['puma560', 'panda', 'ur5']) {
        const sk = new Skeleton(loadChain(name));
        for (const c of sample(loadTargets(name).reachable, 15)) {
          const { result } = solveFromZero(sk, [{ position: c.position, rotation: c.rotation }], solver, pose);
          total++;
          if (result.status === 'converged') converged++;
          expect(withinLimits(sk)).toBe(true);
        }
      }
      expect(converged).toBeGreaterThanOrEqual(Math.ceil(least * total));
    });
  }
});

describe('the humanoid: five effectors at once', () => {
  /** Targets from forward kinematics of random configurations within the limits (seeded). */
  function humanoidTargets(count: number, pose: boolean): GoalInput[][] {
    const sk = new Skeleton(loadChain('humanoid'));
    const random = mulberry32(5);
    const dummy = makeProblem(sk, [{ position: [0, 0, 0] }]);
    return Array.from({ length: count }, () => {
      randomConfiguration(dummy, random);
      return sk.effectorNames.map((_, k) => ({
        effector: k,
        position: Array.from(sk.effectorPosition(k, new Float64Array(3))),
        rotation: pose ? rotationOf(sk, k) : null,
      }));
    });
  }
  // measured on 100 such targets with 10 restarts: DLS 99 % / 100 % (position / pose), SDLS 100 / 99,
  // pseudo-inverse 99 / 100, transpose (1000 iterations) 88 / 63; transpose with this test's 4 restarts,
  // pose goals: 13 / 40 and 15 / 40 before and after solve.ts's spread-out restarts (seed 99)
  const least: Record<string, number> = { 'jacobian-transpose': 0.3, 'pseudo-inverse': 0.9, dls: 0.9, sdls: 0.9 };
  for (const pose of [false, true]) {
    for (const solver of SOLVERS) {
      it(`${solver.name}, ${pose ? 'pose' : 'position'} goals on all five effectors`, () => {
        const sk = new Skeleton(loadChain('humanoid'));
        const transpose = solver === jacobianTransposeSolver;
        const cases = humanoidTargets(transpose ? 6 : 12, pose);
        let converged = 0;
        for (const goals of cases) {
          const maxIterations = transpose ? 1000 : 100;
          const { problem, result } = solveFromZero(sk, goals, solver, { maxIterations, restarts: transpose ? 4 : 10 });
          expect(withinLimits(sk)).toBe(true);
          if (result.status === 'converged') {
            converged++;
            for (const g of problem.goals) expect(positionError(sk, g)).toBeLessThanOrEqual(1e-3);
          }
        }
        expect(converged).toBeGreaterThanOrEqual(Math.ceil(least[solver.name] * cases.length));
      });
    }
  }
});

// ─────────────────────────────────────────────────────────────────────────────────────────────
// Each method against its definition
// ─────────────────────────────────────────────────────────────────────────────────────────────

/** One step from q toward a target near the effector (a small, unclamped, accepted step). */
function smallStep(sk: Skeleton, q: number[], solver: Solver, options: Partial<SolverOptions>, pose: boolean, offset: number[]) {
  sk.setQ(q);
  const p = sk.effectorPosition(0, new Float64Array(3));
  const goal: GoalInput = { position: [p[0] + offset[0], p[1] + offset[1], p[2] + offset[2]], rotation: pose ? rotationOf(sk, 0) : null };
  const problem = makeProblem(sk, [goal]);
  const opts = withDefaults(options);
  const ws = solver.createWorkspace(problem, opts);
  const trace = solver.step(problem, ws, opts);
  return { trace, jac: trace.jacobian! };
}

/** Joint values within the chain's limits (and within ±range), uniformly. */
function arbQWithin(sk: Skeleton, range: number): fc.Arbitrary<number[]> {
  return fc.array(fc.double({ min: 0, max: 1, noNaN: true }), { minLength: sk.dof, maxLength: sk.dof }).map((u) => u.map((x, v) => {
    const lo = Math.max(sk.lower[v], -range), hi = Math.min(sk.upper[v], range);
    return lo + (hi - lo) * (0.02 + 0.96 * x); // off the limits themselves
  }));
}

const offsetArb = fc.tuple(fc.double({ min: -1, max: 1, noNaN: true }), fc.double({ min: -1, max: 1, noNaN: true }), fc.double({ min: -1, max: 1, noNaN: true }))
  .filter((v) => Math.hypot(...v) > 0.1)
  .map((v) => v.map((x) => (x * 1e-3) / Math.hypot(...v)));

describe('Jacobian transpose: Buss\'s optimal α', () => {
  it('minimises |e − α JJᵀe|² (random J and e)', () => {
    fc.assert(fc.property(
      fc.integer({ min: 1, max: 6 }), fc.integer({ min: 1, max: 8 }), fc.array(fc.double({ min: -2, max: 2, noNaN: true }), { minLength: 54, maxLength: 54 }),
      (m, n, values) => {
        const J = Float64Array.from(values.slice(0, m * n));
        const e = Float64Array.from(values.slice(48, 48 + m));
        const g = new Float64Array(n);
        for (let j = 0; j < n; j++) for (let i = 0; i < m; i++) g[j] += J[i * n + j] * e[i];
        const h = new Float64Array(m);
        const dq = new Float64Array(n);
        const alpha = transposeDelta(dq, J, e, m, n, h); // (the lecture file's rule: JJᵀe into h, αJᵀe into dq)
        for (let j = 0; j < n; j++) expect(dq[j]).toBeCloseTo(alpha * g[j], 12);
        const f = (a: number) => { let s = 0; for (let i = 0; i < m; i++) s += (e[i] - a * h[i]) ** 2; return s; };
        fc.pre(Math.hypot(...h) > 1e-6);
        expect(alpha).toBeGreaterThanOrEqual(0);
        for (const d of [1e-3, 0.1, 1]) {
          expect(f(alpha)).toBeLessThanOrEqual(f(alpha * (1 + d)) + 1e-12);
          expect(f(alpha)).toBeLessThanOrEqual(f(alpha * (1 - d)) + 1e-12);
        }
      },
    ), { numRuns: 200 });
  });

  for (const variant of VARIANTS) {
    it(`the step is α Jᵀe with that α (${variant})`, () => {
      const sk = new Skeleton(loadChain('spatial7'));
      fc.assert(fc.property(arbQ(sk.dof, 1.5), offsetArb, (q, offset) => {
        const { jac, trace } = smallStep(sk, q, jacobianTransposeSolver, { variant }, false, offset);
        // (a target just beyond a straight chain's reach gets a Newton step, one on its line just short
        // of the tip a turn out of the saddle: tested below)
        fc.pre(!jac.newton && !trace.saddle);
        const { m, n, J, e, dq } = jac;
        const g = new Float64Array(n);
        for (let j = 0; j < n; j++) for (let i = 0; i < m; i++) g[j] += J[i * n + j] * e[i];
        // Buss's α = ⟨e, JJᵀe⟩ / ⟨JJᵀe, JJᵀe⟩ = |Jᵀe|² / |J Jᵀe|², written out here (0 where Jᵀe = 0 to
        // rounding, |Jᵀe| ≤ 1e-12 max(‖J‖, 1 m)|e|: the straight chain with the target on its line)
        let gg = 0, hh = 0, JJ = 0, ee = 0;
        for (let j = 0; j < n; j++) gg += g[j] * g[j];
        for (let i = 0; i < m; i++) { let h = 0; for (let j = 0; j < n; j++) h += J[i * n + j] * g[j]; hh += h * h; }
        for (let k = 0; k < m * n; k++) JJ += J[k] * J[k];
        for (let i = 0; i < m; i++) ee += e[i] * e[i];
        const alpha = hh > 0 && gg > 1e-24 * Math.max(JJ, 1) * ee ? gg / hh : 0;
        expect(Math.abs(jac.alpha! - alpha)).toBeLessThanOrEqual(1e-12 * alpha);
        // and bit for bit the lecture file's α
        expect(jac.alpha).toBe(transposeDelta(new Float64Array(n), J, e, m, n, new Float64Array(m)));
        if (variant === 'lecture') expect(jac.stepScale).toBe(1);
        for (let j = 0; j < n; j++) expect(dq[j]).toBeCloseTo(jac.stepScale! * jac.alpha! * g[j], 12);
      }), { numRuns: 100 });
    });
  }
});

describe('pseudo-inverse: Δθ = J†e', () => {
  for (const variant of VARIANTS) {
    for (const [name, pose] of [['spatial7', false], ['puma560', true], ['panda', true]] as const) {
      it(`solves J Δθ = e exactly on full-rank small steps (${name}, ${pose ? '6' : '3'} rows, ${variant})`, () => {
        const sk = new Skeleton(loadChain(name));
        let checked = 0;
        fc.assert(fc.property(arbQWithin(sk, 1.5), offsetArb, (q, offset) => {
          const { jac } = smallStep(sk, q, pseudoInverseSolver, { variant }, pose, offset);
          const s = jac.singularValues!;
          fc.pre(s[s.length - 1] > 0.05 * s[0] && jac.stepScale === 1 && jac.blockedCount === 0 && !jac.newton);
          checked++;
          const { m, n, J, e, dq } = jac;
          for (let i = 0; i < m; i++) {
            let r = 0;
            for (let j = 0; j < n; j++) r += J[i * n + j] * dq[j];
            expect(Math.abs(r - e[i])).toBeLessThan(1e-10 * (1 + Math.hypot(...e)));
          }
        }), { numRuns: 150 });
        expect(checked).toBeGreaterThan(20);
      });
    }

    it(`equals an independent pseudo-inverse (ml-matrix SVD) with the 0.01 cut-off, rank-deficient chains included (${variant})`, () => {
      const sk = new Skeleton(loadChain('planar10')); // 3 rows, z row zero: rank ≤ 2
      fc.assert(fc.property(arbQ(sk.dof, 2), offsetArb, (q, offset) => {
        const { jac, trace } = smallStep(sk, q, pseudoInverseSolver, { variant }, false, [offset[0], offset[1], 0]);
        fc.pre(jac.stepScale === 1 && jac.blockedCount === 0 && !jac.newton && !trace.saddle);
        const { m, n, J, e, dq } = jac;
        const A = new Matrix(Array.from({ length: m }, (_, i) => Array.from(J.subarray(i * n, i * n + n))));
        const svd = new SingularValueDecomposition(A, { autoTranspose: true });
        const { leftSingularVectors: U, rightSingularVectors: V, diagonal: sigma } = svd;
        const ref = new Float64Array(n);
        sigma.forEach((s, c) => {
          if (!(s > 0.01 * sigma[0])) return;
          let ue = 0;
          for (let i = 0; i < m; i++) ue += U.get(i, c) * e[i];
          for (let j = 0; j < n; j++) ref[j] += (V.get(j, c) * ue) / s;
        });
        for (let j = 0; j < n; j++) expect(dq[j]).toBeCloseTo(ref[j], 9);
      }), { numRuns: 100 });
    });
  }
});

describe('damped least squares', () => {
  // λ constant (the lecture's, in metres), adaptive (the adaptiveDamping layer: λ = 0.3·|e|), and the enhanced variant (adaptive, every layer)
  const modes: [string, Partial<SolverOptions>][] = [['constant λ', {}], ['adaptive damping', { adaptiveDamping: 0.3 }], ['enhanced', ENHANCED]];
  for (const [mode, options] of modes) {
    for (const [name, pose] of [['spatial7', false], ['panda', true], ['humanoid', false]] as const) {
      it(`Δθ = Jᵀ(JJᵀ + λ²I)⁻¹e equals the normal equations' (JᵀJ + λ²I)⁻¹Jᵀe (${mode}, ${name})`, () => {
        const sk = new Skeleton(loadChain(name));
        fc.assert(fc.property(arbQWithin(sk, 1.5), offsetArb, (q, offset) => {
          const { jac } = smallStep(sk, q, dlsSolver, options, pose, offset);
          fc.pre(jac.stepScale === 1 && jac.blockedCount === 0 && !jac.newton);
          const { m, n, J, e, dq } = jac;
          const lambda = jac.lambda!;
          expect(lambda).toBeGreaterThan(0);
          // (JᵀJ + λ²I) x = Jᵀe, n×n, by LU
          const A = new Float64Array(n * n);
          const b = new Float64Array(n);
          for (let i = 0; i < n; i++) {
            for (let j = 0; j < n; j++) { let s = 0; for (let r = 0; r < m; r++) s += J[r * n + i] * J[r * n + j]; A[i * n + j] = s; }
            A[i * n + i] += lambda * lambda;
            for (let r = 0; r < m; r++) b[i] += J[r * n + i] * e[r];
          }
          const x = new Float64Array(n);
          expect(luSolve(x, A, b, n, new Float64Array(n * n), new Int32Array(n))).toBe(true);
          const scale = Math.max(1e-12, ...Array.from(x, Math.abs));
          for (let j = 0; j < n; j++) expect(Math.abs(dq[j] - x[j])).toBeLessThan(1e-8 * scale);
        }), { numRuns: 60 });
      });
    }
  }

  it('λ is options.lambda in metres (the lecture), or adaptiveDamping·|e| (the layer); the old dampingMode maps onto them', () => {
    const sk = new Skeleton(loadChain('planar3'));
    const q = [0.3, 0.5, -0.4];
    const adaptive = smallStep(sk, q, dlsSolver, { adaptiveDamping: 0.3 }, false, [1e-3, 0, 0]);
    expect(adaptive.jac.lambda).toBeCloseTo(0.3 * 1e-3, 15);
    expect(adaptive.trace.layers!.adaptiveLambda).toBe(adaptive.jac.lambda);
    const fixed = smallStep(sk, q, dlsSolver, { lambda: 0.3 }, false, [1e-3, 0, 0]);
    expect(fixed.jac.lambda).toBe(0.3);
    expect(fixed.trace.variant).toBe('lecture');
    // today's links: dampingMode 'adaptive' took lambda as the factor; 'fixed' is the constant λ (now metres, no longer × the reach)
    expect(smallStep(sk, q, dlsSolver, { lambda: 0.3, dampingMode: 'adaptive' } as Partial<SolverOptions>, false, [1e-3, 0, 0]).jac.lambda).toBe(adaptive.jac.lambda);
    expect(smallStep(sk, q, dlsSolver, { lambda: 0.3, dampingMode: 'fixed' } as Partial<SolverOptions>, false, [1e-3, 0, 0]).jac.lambda).toBe(0.3);
  });
});

describe('targets out of reach: Newton steps in all four methods (newtonStretch.ts; enhanced)', () => {
  /**
   * One step of `solver` from q toward a target beyond the reach, roughly where the (nearly straight)
   * chain points (there H is mostly positive definite; elsewhere the step is the method's own). For a
   * step the trace calls a Newton step (jacobian.newton, μ = jacobian.mu) checks μ = ‖Jᵀe‖/maxStep (or
   * more, raised after a rejected step: skipped) and (H + μI) Δθ = Jᵀe with H, the Hessian of ½|t − p|², by
   * central differences of the gradient −Jᵀ(t − p), column by column. Returns which step it was.
   */
  function checkNewtonStep(solver: Solver, sk: Skeleton, q: number[], direction: number[], beyond: number): 'newton' | 'own' | 'skipped' {
    const n = sk.dof;
    const J = new Float64Array(3 * n);
    const gradient = (qq: Float64Array, t: number[], out: Float64Array) => {
      sk.setQ(qq);
      analyticJacobian(sk, [0], 3, J);
      const p = sk.effectorPosition(0, new Float64Array(3));
      for (let v = 0; v < n; v++) out[v] = -(J[v] * (t[0] - p[0]) + J[n + v] * (t[1] - p[1]) + J[2 * n + v] * (t[2] - p[2]));
      return out;
    };
    sk.setQ(q);
    const base = sk.jointFrame.slice(12, 15);
    const p = sk.effectorPosition(0, new Float64Array(3));
    const u = [p[0] - base[0], p[1] - base[1], p[2] - base[2]];
    const un = Math.hypot(...u);
    if (!(un > 1e-6)) return 'skipped';
    const dir = u.map((x, i) => x / un + 0.5 * direction[i]);
    const R = sk.reachUpperBound(0);
    const t = dir.map((x, i) => base[i] + (x * beyond * R) / Math.hypot(...dir));
    const problem = makeProblem(sk, [{ position: t }]);
    const opts = withDefaults(ENHANCED);
    const jac = solver.step(problem, solver.createWorkspace(problem, opts), opts).jacobian!;
    const scale = jac.stepScale ?? 0;
    if (!jac.newton) {
      expect(jac.mu).toBe(0);
      return 'own';
    }
    if (!(scale > 0) || jac.blockedCount !== 0) return 'skipped';
    const dq = jac.dq.map((x) => x / scale); // before the clamp to maxStep
    const g = gradient(Float64Array.from(q), t, new Float64Array(n));
    const gnorm = Math.hypot(...g);
    const mu = jac.mu!;
    if (solver === dlsSolver) expect(jac.lambda! * jac.lambda!).toBeCloseTo(mu, 12); // DLS reports λ = √μ
    if (solver === jacobianTransposeSolver) expect(jac.alpha).toBe(0);
    // μ raised after a rejected step: then stepScale also holds the earlier attempts' clamps, and dq
    // cannot be unscaled here
    if (Math.abs(mu - gnorm / opts.maxStep) > 1e-9 * mu) {
      expect(mu).toBeGreaterThan(gnorm / opts.maxStep);
      return 'skipped';
    }
    const h = 1e-6;
    const residual = Float64Array.from(g, (x, v) => x + mu * dq[v]);
    const plus = new Float64Array(n), minus = new Float64Array(n);
    for (let j = 0; j < n; j++) {
      const qp = Float64Array.from(q), qm = Float64Array.from(q);
      qp[j] += h; qm[j] -= h;
      gradient(qp, t, plus);
      gradient(qm, t, minus);
      for (let v = 0; v < n; v++) residual[v] += ((plus[v] - minus[v]) / (2 * h)) * dq[j];
    }
    for (let v = 0; v < n; v++) expect(Math.abs(residual[v])).toBeLessThan(1e-6 * gnorm);
    return 'newton';
  }
  const arbDirection = (planar: boolean) => fc.tuple(fc.double({ min: -1, max: 1, noNaN: true }), fc.double({ min: -1, max: 1, noNaN: true }), fc.double({ min: -1, max: 1, noNaN: true }))
    .map(([x, y, z]) => [x, y, planar ? 0 : z]);

  for (const solver of SOLVERS) {
    for (const name of ['planar10', 'spatial7', 'snake100'] as const) {
      it(`${solver.name}: Δθ = (H + μI)⁻¹Jᵀe with H the Hessian of ½|t − p|² by finite differences, μ = ‖Jᵀe‖/maxStep (${name})`, () => {
        const sk = new Skeleton(loadChain(name));
        const seen = { newton: 0, own: 0, skipped: 0 };
        const runs = name === 'snake100' ? 8 : 40;
        fc.assert(fc.property(arbQWithin(sk, name === 'snake100' ? 0.05 : 0.4), arbDirection(name === 'planar10'), fc.double({ min: 1.2, max: 2, noNaN: true }), (q, direction, beyond) => {
          seen[checkNewtonStep(solver, sk, q, direction, beyond)]++;
        }), { numRuns: runs, seed: 31 });
        // near the straight pose the Hessian is positive definite: most steps are Newton steps
        expect(seen.newton).toBeGreaterThanOrEqual(Math.ceil((seen.newton + seen.own) / 2));
        // and the check above ran on most cases (a run where every case is skipped checks nothing);
        // measured: all 40 on planar10 and spatial7, 7 of 8 on snake100, for all four methods
        expect(seen.newton, `Newton steps checked of ${runs} (${JSON.stringify(seen)})`).toBeGreaterThanOrEqual(Math.ceil(0.75 * runs));
      });
    }
  }

  it('the same on the joint gallery without its ball joint: prismatic, cylindrical, screw and planar joints, with limits', () => {
    const gallery = loadChain('joint-gallery');
    const sk = new Skeleton({
      ...gallery,
      joints: gallery.joints.filter((j) => j.type !== 'spherical'),
      effectors: [{ name: 'tip', parent: 'planar', origin: { xyz: [0.3, 0, 0], rpy: [0, 0, 0] } }],
    });
    for (const solver of SOLVERS) {
      const seen = { newton: 0, own: 0, skipped: 0 };
      fc.assert(fc.property(arbQWithin(sk, 0.4), arbDirection(false), fc.double({ min: 1.2, max: 2, noNaN: true }), (q, direction, beyond) => {
        seen[checkNewtonStep(solver, sk, q, direction, beyond)]++;
      }), { numRuns: 60, seed: 5 });
      expect(seen.newton).toBeGreaterThanOrEqual(30); // measured for DLS: all 60
    }
  });

  for (const solver of SOLVERS) {
    it(`${solver.name}: the trace flags Newton steps out of reach, and never a step toward a reachable target`, () => {
      for (const name of ['planar10', 'spatial7', 'snake100']) {
        const sk = new Skeleton(loadChain(name));
        const targets = loadTargets(name);
        // reachable: every step is the method's own (bit for bit the method without newtonStretch.ts)
        for (const c of sample(targets.reachable, 6)) {
          sk.q.fill(0);
          sk.forward();
          const flags: boolean[] = [];
          solve(makeProblem(sk, [{ position: c.position }]), solver, ENHANCED, { onStep: (t) => { flags.push(t.jacobian!.newton!); expect(t.jacobian!.mu).toBe(0); } });
          expect(flags.length).toBeGreaterThan(0);
          expect(flags.every((f) => f === false)).toBe(true);
        }
        // out of reach: Newton steps, each with its μ > 0, and the solve ends on them
        for (const c of sample(targets.unreachable, 4)) {
          sk.q.fill(0);
          sk.forward();
          const flags: boolean[] = [];
          solve(makeProblem(sk, [{ position: c.position }]), solver, ENHANCED, { onStep: (t) => {
            flags.push(t.jacobian!.newton!);
            expect(t.layers!.newton).toBe(t.jacobian!.newton);
            expect(t.layers!.newtonMu).toBe(t.jacobian!.mu);
            if (t.jacobian!.newton) expect(t.jacobian!.mu).toBeGreaterThan(0);
            else expect(t.jacobian!.mu).toBe(0);
          } });
          expect(flags.filter(Boolean).length).toBeGreaterThan(0);
          expect(flags[flags.length - 1]).toBe(true);
        }
      }
    });
  }

  it('no Newton steps for pose goals, several goals, a spherical joint on the path, or obstacles, even out of reach', () => {
    const planar = new Skeleton(loadChain('planar3'));
    const humanoid = new Skeleton(loadChain('humanoid'));
    const cases: [Skeleton, GoalInput[], Obstacle[]][] = [
      [planar, [{ position: [10, 1, 0], rotation: [[1, 0, 0], [0, 1, 0], [0, 0, 1]] }], []],
      [planar, [{ position: [10, 1, 0] }], [{ center: [0, 3, 0], radius: 0.2 }]],
      [humanoid, [{ effector: 0, position: [10, 10, 10] }], []],
    ];
    for (const solver of SOLVERS) {
      for (const [sk, goals, obstacles] of cases) {
        sk.q.fill(0);
        sk.forward();
        const problem = makeProblem(sk, goals, obstacles);
        const opts = withDefaults({ ...ENHANCED, maxIterations: 10, stallIterations: 1000 });
        const ws = solver.createWorkspace(problem, opts);
        for (let k = 0; k < 10; k++) expect(solver.step(problem, ws, opts).jacobian!.newton).toBe(false);
      }
    }
  });

  it('history copies keep the flag and μ', () => {
    const sk = new Skeleton(loadChain('planar10'));
    for (const solver of SOLVERS) {
      sk.q.fill(0);
      sk.forward();
      const problem = makeProblem(sk, [{ position: [12, 3, 0] }]);
      const history = new IkHistory();
      history.reset(sk, 0, 0);
      const live: [boolean, number][] = [];
      solve(problem, solver, { ...ENHANCED, maxIterations: 30 }, { onStep: (t) => { history.push(sk, t); live.push([t.jacobian!.newton!, t.jacobian!.mu!]); } });
      expect(history.entries.slice(1).map((e) => [e.trace!.jacobian!.newton, e.trace!.jacobian!.mu])).toEqual(live);
      expect(live.some(([f]) => f)).toBe(true);
    }
  });
});

describe('selectively damped least squares', () => {
  /** Buss & Kim 2005 written out plainly, from ml-matrix's SVD: the reference for sdls.ts. */
  function referenceSdls(J: Float64Array, e: Float64Array, m: number, n: number, gammaMax: number, pose = false): Float64Array {
    const A = new Matrix(Array.from({ length: m }, (_, i) => Array.from(J.subarray(i * n, i * n + n))));
    const svd = new SingularValueDecomposition(A, { autoTranspose: true });
    const U = svd.leftSingularVectors, V = svd.rightSingularVectors, sigma = svd.diagonal;
    const blocks = m / 3;
    // one pose goal: block 1 is its orientation; Nᵢ/Mᵢ is taken apart for position and orientation
    // blocks and mixed by uᵢ's squared share in each (sdls.ts header)
    const angle = (l: number) => pose && l === 1;
    const norm3 = (f: (k: number) => number) => Math.hypot(f(0), f(1), f(2));
    const clampMaxAbs = (w: number[], d: number) => { const big = Math.max(...w.map(Math.abs)); return big > d ? w.map((x) => (x * d) / big) : w; };
    const ratio = (N: number, M: number) => (M > N ? N / M : 1);
    let dq = new Array<number>(n).fill(0);
    sigma.forEach((s, i) => {
      if (!(s > 1e-12 * Math.max(sigma[0], 1))) return; // (σ below 1e-12 m/rad is rounding: sdls.ts)
      const N = [0, 0], M = [0, 0];
      let alpha = 0, share = 0;
      for (let l = 0; l < blocks; l++) {
        const u = norm3((k) => U.get(3 * l + k, i));
        N[+angle(l)] += u;
        if (angle(l)) share += u * u;
      }
      for (let r = 0; r < m; r++) alpha += U.get(r, i) * e[r];
      for (let j = 0; j < n; j++) {
        for (let l = 0; l < blocks; l++) M[+angle(l)] += Math.abs(V.get(j, i)) * norm3((k) => J[(3 * l + k) * n + j]) / s;
      }
      const gamma = ((1 - share) * ratio(N[0], M[0]) + share * ratio(N[1], M[1])) * gammaMax;
      const phi = clampMaxAbs(Array.from({ length: n }, (_, j) => (alpha / s) * V.get(j, i)), gamma);
      dq = dq.map((x, j) => x + phi[j]);
    });
    return Float64Array.from(clampMaxAbs(dq, gammaMax));
  }

  for (const variant of VARIANTS) {
    for (const [name, pose] of [['spatial7', false], ['puma560', true], ['planar10', false]] as const) {
      it(`matches the paper's algorithm step for step (${name}, ${variant})`, () => {
        const sk = new Skeleton(loadChain(name));
        fc.assert(fc.property(arbQWithin(sk, 1.5), fc.double({ min: 0.01, max: 1, noNaN: true }), offsetArb, (q, size, offset) => {
          // targets from near to well away, so that some terms are clamped
          const { jac } = smallStep(sk, q, sdlsSolver, { variant }, pose, offset.map((x) => x * size * 1000));
          fc.pre(jac.stepScale === 1 && jac.blockedCount === 0 && !jac.newton);
          const ref = referenceSdls(jac.J, jac.e, jac.m, jac.n, Math.PI / 4, pose);
          for (let j = 0; j < jac.n; j++) expect(jac.dq[j]).toBeCloseTo(ref[j], 9);
        }), { numRuns: 80 });
      });
    }
  }
});

describe('the trace', () => {
  it("singular values and manipulability describe this step's J (both variants)", () => {
    const sk = new Skeleton(loadChain('panda'));
    for (const solver of SOLVERS) for (const variant of VARIANTS) {
      const { jac } = smallStep(sk, [0.3, -0.5, 0.2, -1.5, 0.4, 1.2, 0.1], solver, { variant }, true, [1e-3, 0, 0]);
      const { m, n, J } = jac;
      const G = new Float64Array(m * m);
      for (let i = 0; i < m; i++) for (let j = 0; j < m; j++) for (let k = 0; k < n; k++) G[i * m + j] += J[i * n + k] * J[j * n + k];
      const mu = symmetricEigenvalues(Float64Array.from(G), m, new Float64Array(m));
      const sigma = jac.singularValues!;
      expect(sigma.length).toBe(6);
      for (let i = 0; i < 6; i++) expect(sigma[i]).toBeCloseTo(Math.sqrt(mu[i]), 6);
      expect(jac.manipulability).toBeCloseTo(sigma.reduce((a, b) => a * b, 1), 8);
    }
  });

  it('the symmetric eigenvalue routine agrees with ml-matrix on Gram matrices B Bᵀ', () => {
    // entries below 1e-100 are set to 0: with subnormal numbers in A the reference itself goes wrong
    // (ml-matrix gives σ₁ = 0.1155 for a matrix whose largest eigenvalue is its 0.1033 diagonal entry)
    const entry = fc.double({ min: -3, max: 3, noNaN: true }).map((x) => (Math.abs(x) < 1e-100 ? 0 : x));
    fc.assert(fc.property(fc.integer({ min: 1, max: 6 }), fc.array(entry, { minLength: 36, maxLength: 36 }), (m, b) => {
      // A = B Bᵀ is symmetric positive semi-definite: its eigenvalues are its singular values
      const A = new Float64Array(m * m);
      for (let i = 0; i < m; i++) for (let j = 0; j < m; j++) for (let k = 0; k < m; k++) A[i * m + j] += b[i * 6 + k] * b[j * 6 + k];
      const mine = symmetricEigenvalues(Float64Array.from(A), m, new Float64Array(m));
      const ref = new SingularValueDecomposition(new Matrix(Array.from({ length: m }, (_, i) => Array.from(A.subarray(i * m, i * m + m))))).diagonal;
      const scale = Math.max(1, ...ref);
      ref.sort((x, y) => y - x).forEach((s, i) => expect(Math.abs(mine[i] - s)).toBeLessThan(1e-10 * scale));
    }), { numRuns: 200 });
  });
});

// ─────────────────────────────────────────────────────────────────────────────────────────────
// Joint limits, locks, obstacles
// ─────────────────────────────────────────────────────────────────────────────────────────────

describe('limits and locks', () => {
  it('with limit blocking (enhanced), a joint pushing against its limit is blocked, and the others take over', () => {
    const chain = loadChain('planar3');
    chain.joints[1].limits = [[0, 0.5]]; // the elbow may only bend one way
    const sk = new Skeleton(chain);
    for (const solver of SOLVERS) {
      sk.setQ([0, 0, 0]);
      // a target that the elbow would reach by bending the forbidden way first
      const problem = makeProblem(sk, [{ position: [1.5, -1.2, 0] }]);
      let blockedSteps = 0;
      const result = solve(problem, solver, { ...ENHANCED, maxIterations: solver.name === 'jacobian-transpose' ? 1000 : 100 }, {
        onStep: (t) => {
          expect(withinLimits(sk)).toBe(true);
          if (t.jacobian!.blockedCount! > 0) blockedSteps++;
        },
      });
      expect(blockedSteps).toBeGreaterThan(0);
      expect(result.status).toBe('converged');
    }
  });

  it('with the limit wrap (enhanced), full-turn joints (UR5, limits ±π) wrap around instead of stopping at ±π', () => {
    const sk = new Skeleton(loadChain('ur5'));
    sk.setQ([3.1, 0.5, -1, 0.3, 0.2, 0]);
    const target = new Skeleton(loadChain('ur5'));
    target.setQ([-3.0, 0.5, -1, 0.3, 0.2, 0]); // 0.18 rad past +π
    const problem = makeProblem(sk, [{ position: Array.from(target.effectorPosition(0, new Float64Array(3))), rotation: rotationOf(target, 0) }]);
    const result = solve(problem, dlsSolver, { ...ENHANCED, tolerance: 1e-6, orientationTolerance: 1e-6 });
    expect(result.status).toBe('converged');
    expect(result.iterations).toBeLessThan(10);
    expect(withinLimits(sk)).toBe(true);
    expect(sk.q[0]).toBeCloseTo(-3.0, 5);
  });

  it('locked variables never move (both variants)', () => {
    const sk = new Skeleton(loadChain('spatial7'));
    for (const solver of SOLVERS) for (const variant of VARIANTS) {
      sk.setQ([0.2, 0.3, -0.4, 0.5, 0.1, -0.2, 0.3]);
      const locked = [0, 1, 0, 0, 1, 0, 0];
      const problem = makeProblem(sk, [{ position: [0.6, 0.9, 0.5] }], [], locked);
      solve(problem, solver, { variant });
      expect(sk.q[1]).toBe(0.3);
      expect(sk.q[4]).toBe(0.1);
    }
  });
});

describe('obstacles (DLS, the obstacle-avoidance layer)', () => {
  const jointInside = (sk: Skeleton, o: Obstacle) => {
    for (let i = 0; i < sk.jointCount; i++) {
      const b = 16 * i;
      if (Math.hypot(sk.jointFrame[b + 12] - o.center[0], sk.jointFrame[b + 13] - o.center[1], sk.jointFrame[b + 14] - o.center[2]) < o.radius) return true;
    }
    return false;
  };

  // [chain, target, which joint of the plain solution the sphere is centred on, radius, goes round?]
  const scenarios = [
    ['planar10', [1.0, 1.2, 0], 3, 0.25, true],
    ['planar10', [-1.5, 1.0, 0], 6, 0.2, true],
    ['spatial7', [0.5, 0.8, 0.9], 3, 0.15, true],
    // the sphere hugs the start pose: the local avoidance finds no way round and stops at the sphere
    ['planar10', [1.0, 1.2, 0], 5, 0.12, false],
  ] as const;
  for (const [name, target, joint, radius, goesRound] of scenarios) {
    it(`enhanced: never puts a joint inside a sphere the plain solution goes through (${name}, target ${target}, r = ${radius} at joint ${joint})`, () => {
      const sk = new Skeleton(loadChain(name));
      // the plain solution, and a sphere around one of its joints (clear of the start)
      const plain = solveFromZero(sk, [{ position: [...target] }], dlsSolver, ENHANCED).result;
      expect(plain.status).toBe('converged');
      const b = 16 * joint;
      const obstacle: Obstacle = { center: [sk.jointFrame[b + 12], sk.jointFrame[b + 13], sk.jointFrame[b + 14]], radius };
      expect(jointInside(sk, obstacle)).toBe(true);
      sk.q.fill(0);
      sk.forward();
      expect(jointInside(sk, obstacle)).toBe(false);
      // with the obstacle
      const problem = makeProblem(sk, [{ position: [...target] }], [obstacle]);
      let inside = 0;
      const result = solve(problem, dlsSolver, ENHANCED, { onStep: () => { if (jointInside(sk, obstacle)) inside++; } });
      expect(inside).toBe(0);
      expect(deepestPenetration(problem, linkSegments(sk), new Float64Array(6))).toBeLessThanOrEqual(0); // no link either
      expect(result.status === 'converged').toBe(goesRound);
    });
  }

  it('on random chains, with the layer alone, no link enters a sphere it started clear of (property)', () => {
    fc.assert(fc.property(
      arbChain({ maxJoints: 6, limits: true }),
      fc.tuple(fc.double({ min: -2, max: 2, noNaN: true }), fc.double({ min: -2, max: 2, noNaN: true }), fc.double({ min: -2, max: 2, noNaN: true })),
      fc.double({ min: 0.05, max: 0.6, noNaN: true }),
      fc.tuple(fc.double({ min: -2, max: 2, noNaN: true }), fc.double({ min: -2, max: 2, noNaN: true }), fc.double({ min: -2, max: 2, noNaN: true })),
      (chain, center, radius, target) => {
        const sk = new Skeleton(chain);
        const problem = makeProblem(sk, [{ position: target }], [{ center, radius }]);
        const segments = linkSegments(sk);
        const ends = new Float64Array(6);
        fc.pre(deepestPenetration(problem, segments, ends) < 0);
        const opts = withDefaults({ obstacleAvoidance: true });
        const ws = dlsSolver.createWorkspace(problem, opts);
        for (let k = 0; k < 20; k++) {
          dlsSolver.step(problem, ws, opts);
          expect(deepestPenetration(problem, segments, ends)).toBeLessThanOrEqual(0);
          expect(withinLimits(sk)).toBe(true);
        }
      },
    ), { numRuns: 50 });
  });
});

// ─────────────────────────────────────────────────────────────────────────────────────────────
// Properties on random chains: no NaN, limits, determinism, history, no allocation
// ─────────────────────────────────────────────────────────────────────────────────────────────

/** A random chain with limits, a random start and random goals on every effector (reachable or not, some with orientation). */
const arbProblem = arbChain({ maxJoints: 7, limits: true }).chain((chain) => {
  const sk = new Skeleton(chain);
  return fc.record({
    chain: fc.constant(chain),
    q: arbQ(sk.dof, 2),
    targets: fc.array(fc.tuple(fc.double({ min: -4, max: 4, noNaN: true }), fc.double({ min: -4, max: 4, noNaN: true }), fc.double({ min: -4, max: 4, noNaN: true })), { minLength: sk.effectorCount, maxLength: sk.effectorCount }),
    rotations: fc.array(fc.option(fc.tuple(fc.double({ min: -3, max: 3, noNaN: true }), fc.double({ min: -3, max: 3, noNaN: true }), fc.double({ min: -3, max: 3, noNaN: true }))), { minLength: sk.effectorCount, maxLength: sk.effectorCount }),
    options: fc.record({
      variant: fc.constantFrom('lecture' as const, 'enhanced' as const),
      clampDistance: fc.constantFrom(Infinity, 0.5),
      adaptiveDamping: fc.constantFrom(undefined, 0, 0.3, 2),
      alphaMode: fc.constantFrom('optimal' as const, 'fixed' as const),
      lambda: fc.constantFrom(0, 0.1, 2),
    }),
  });
});

/** Builds the problem of an arbProblem sample on a fresh skeleton, started at its q (clamped). */
function buildProblem(s: { chain: Parameters<typeof makeProblem>[0]['description']; q: number[]; targets: [number, number, number][]; rotations: ([number, number, number] | null)[] }): IkProblem {
  const sk = new Skeleton(s.chain);
  sk.setQ(s.q);
  sk.clampToLimits();
  sk.forward();
  const goals: GoalInput[] = s.targets.map((position, k) => {
    const r = s.rotations[k];
    if (!r) return { effector: k, position };
    // a rotation from a rotation vector (Rodrigues), row-major
    const angle = Math.hypot(...r), c = Math.cos(angle), sn = Math.sin(angle);
    const [x, y, z] = angle > 0 ? r.map((v) => v / angle) : [1, 0, 0];
    const C = 1 - c;
    return { effector: k, position, rotation: [c + x * x * C, x * y * C - z * sn, x * z * C + y * sn, y * x * C + z * sn, c + y * y * C, y * z * C - x * sn, z * x * C - y * sn, z * y * C + x * sn, c + z * z * C] };
  });
  return makeProblem(sk, goals);
}

describe('properties on random chains with limits', () => {
  for (const solver of SOLVERS) {
    it(`${solver.name}: no NaN or Infinity, limits hold after every step, error never grows`, () => {
      fc.assert(fc.property(arbProblem, (s) => {
        const problem = buildProblem(s);
        const sk = problem.skeleton;
        const opts = withDefaults(s.options);
        const ws = solver.createWorkspace(problem, opts);
        for (let k = 0; k < 25; k++) {
          const t: StepTrace = solver.step(problem, ws, opts);
          expect(allFinite(sk.q)).toBe(true);
          expect(withinLimits(sk)).toBe(true);
          const j = t.jacobian!;
          expect(allFinite(j.dq) && allFinite(j.e.subarray(0, j.m)) && allFinite(j.J)).toBe(true);
          expect(Number.isFinite(t.errorAfter) && Number.isFinite(t.orientationErrorAfter) && Number.isFinite(j.manipulability!)).toBe(true);
          if (j.singularValues) expect(allFinite(j.singularValues)).toBe(true);
          expect(t.solver).toBe(solver.name);
        }
      }), { numRuns: 60 });
    });

    it(`${solver.name}: deterministic bit for bit, and history replays every iteration exactly`, () => {
      fc.assert(fc.property(arbProblem, (s) => {
        const run = () => {
          const problem = buildProblem(s);
          const history = new IkHistory();
          history.reset(problem.skeleton, 0, 0);
          solve(problem, solver, { ...s.options, maxIterations: 15, stallIterations: 1000 }, { onStep: (t) => history.push(problem.skeleton, t) });
          return { problem, history };
        };
        const a = run(), b = run();
        expect(a.history.length).toBe(b.history.length);
        for (let i = 0; i < a.history.length; i++) {
          expect(Array.from(a.history.entries[i].q)).toEqual(Array.from(b.history.entries[i].q));
        }
        // stepping from any restored iteration gives the recorded next iteration again
        const { problem, history } = a;
        const opts = withDefaults({ ...s.options, maxIterations: 15, stallIterations: 1000 });
        const ws = solver.createWorkspace(problem, opts);
        for (let i = 0; i + 1 < history.length; i++) {
          history.restore(problem.skeleton, i);
          const t = solver.step(problem, ws, opts);
          expect(Array.from(problem.skeleton.q)).toEqual(Array.from(history.entries[i + 1].q));
          expect(Array.from(t.jacobian!.dq)).toEqual(Array.from(history.entries[i + 1].trace!.jacobian!.dq));
          expect(t.errorAfter).toBe(history.entries[i + 1].positionError);
        }
      }), { numRuns: 25 });
    });
  }

  it('history copies keep the singular values and the manipulability', () => {
    const sk = new Skeleton(loadChain('spatial7'));
    for (const solver of SOLVERS) {
      sk.setQ([0.2, 0.3, -0.4, 0.5, 0.1, -0.2, 0.3]);
      const problem = makeProblem(sk, [{ position: [0.6, 0.9, 0.5] }]);
      const history = new IkHistory();
      history.reset(sk, 0, 0);
      solve(problem, solver, { maxIterations: 3, stallIterations: 1000 }, { onStep: (t) => history.push(sk, t) });
      const first = history.entries[1].trace!.jacobian!;
      const last = history.entries[history.length - 1].trace!.jacobian!;
      expect(first.singularValues).not.toBe(last.singularValues);
      expect(Array.from(first.singularValues!)).not.toEqual(Array.from(last.singularValues!));
      expect(first.manipulability).toBeGreaterThan(0);
      expect(first.manipulability).toBeCloseTo(Array.from(first.singularValues!).reduce((x, y) => x * y, 1), 10);
    }
  });
});

describe('workspaces: preallocated, reused, nothing allocated per iteration', () => {
  for (const solver of SOLVERS) for (const variant of VARIANTS) {
    it(`${solver.name} (${variant}): every step writes into the same arrays and returns the same trace`, () => {
      const sk = new Skeleton(loadChain('humanoid'));
      const problem = makeProblem(sk, [{ effector: 1, position: [0.3, 0.6, 1.2] }, { effector: 3, position: [0.2, 0.1, 0.2], rotation: [1, 0, 0, 0, 1, 0, 0, 0, 1] }], [{ center: [0.5, 0.5, 1.0], radius: 0.1 }]);
      const opts = withDefaults({ variant });
      const ws = solver.createWorkspace(problem, opts) as JacobianWorkspace;
      const arrays = [ws.J, ws.e, ws.dq, ws.JJt, ws.factor, ws.blocked, ws.qBefore, ws.svd?.U, ws.svd?.V, ws.sigma];
      const first = solver.step(problem, ws, opts);
      const record = first.jacobian!;
      const fields = [record.J, record.e, record.dq, record.singularValues];
      for (let k = 0; k < 30; k++) {
        const t = solver.step(problem, ws, opts);
        expect(t).toBe(first);
        expect(t.jacobian).toBe(record);
        expect([record.J, record.e, record.dq, record.singularValues]).toEqual(fields);
        fields.forEach((f, i) => expect([record.J, record.e, record.dq, record.singularValues][i]).toBe(f));
      }
      expect([ws.J, ws.e, ws.dq, ws.JJt, ws.factor, ws.blocked, ws.qBefore, ws.svd?.U, ws.svd?.V, ws.sigma].every((a, i) => a === arrays[i])).toBe(true);
      expect(record.J).toBe(ws.J);
      expect(record.dq).toBe(ws.dq);
    });
  }

  it('the analytic Jacobian rows in the trace are J of the goals, weighted', () => {
    const sk = new Skeleton(loadChain('spatial7'));
    sk.setQ([0.2, 0.3, -0.4, 0.5, 0.1, -0.2, 0.3]);
    const problem = makeProblem(sk, [{ position: [0.6, 0.9, 0.5], positionWeight: 2 }]);
    const opts = withDefaults({});
    const ws = dlsSolver.createWorkspace(problem, opts) as JacobianWorkspace;
    const J = analyticJacobian(sk, [0], 3, new Float64Array(3 * sk.dof));
    const p = sk.effectorPosition(0, new Float64Array(3));
    const t = dlsSolver.step(problem, ws, opts);
    for (let i = 0; i < J.length; i++) expect(t.jacobian!.J[i]).toBe(2 * J[i]);
    expect(t.jacobian!.e[0]).toBe(2 * (0.6 - p[0]));
  });
});
