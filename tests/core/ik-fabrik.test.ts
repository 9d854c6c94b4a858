/**
 * FABRIK (src/core/ik/fabrik.ts): convergence on the benchmark's shared targets, unreachable targets
 * stretched, the trace's forward and backward positions, coincident joints, the humanoid's five
 * effectors (sub-bases), and property tests on random chains.
 */
import { describe, expect, it } from 'vitest';
import fc from 'fast-check';
import { Skeleton } from '../../src/core/chain/skeleton';
import type { ChainDescription } from '../../src/core/chain/types';
import { makeProblem, maxPositionError, positionError, type GoalInput } from '../../src/core/ik/goals';
import { solve, withDefaults, mulberry32 } from '../../src/core/ik/solve';
import type { IkProblem } from '../../src/core/ik/types';
import { fabrikPointCount, fabrikSolver } from '../../src/core/ik/fabrik';
import { ccdSolver } from '../../src/core/ik/ccd';
import { arbChain, arbQ, loadChain } from '../helpers/chains';
import { allFinite, closestReachable, loadTargets, recordTwiceAlike, withinLimits } from '../helpers/ik';

function fromZero(sk: Skeleton, goals: GoalInput[], locked?: number[]): IkProblem {
  sk.q.fill(0);
  sk.clampToLimits();
  sk.forward();
  return makeProblem(sk, goals, [], locked);
}

const dist = (a: ArrayLike<number>, i: number, b: ArrayLike<number>, j: number) => Math.hypot(a[3 * i] - b[3 * j], a[3 * i + 1] - b[3 * j + 1], a[3 * i + 2] - b[3 * j + 2]);

// ─────────────────────────────────────────────────────────────────────────────────────────────
// The benchmark's targets
// ─────────────────────────────────────────────────────────────────────────────────────────────

/** The enhanced variant: the joint-constrained passes and every layer on them. */
const enhanced = withDefaults({ variant: 'enhanced' });

describe('the shared benchmark targets, from the straight start (within 100 iterations, to 1e-3; enhanced)', () => {
  // The enhanced variant. Measured on the full files: planar3 100 %, planar10 100 %, spatial7 99.2 %,
  // snake100 100 % (planar2, not a goal: 98.2 %).
  for (const name of ['planar3', 'planar10', 'spatial7', 'snake100']) {
    it(`${name}: at least 99 of the first 100 reachable cases`, () => {
      const sk = new Skeleton(loadChain(name));
      const problem = fromZero(sk, [{ position: [0, 0, 0] }]);
      const ws = fabrikSolver.createWorkspace(problem, enhanced);
      let converged = 0;
      for (const c of loadTargets(name).reachable.slice(0, 100)) {
        problem.goals[0].position.set(c.position);
        sk.q.fill(0);
        sk.forward();
        const r = solve(problem, fabrikSolver, enhanced, { workspace: ws });
        expect(allFinite(r.q)).toBe(true);
        if (r.positionError <= 1e-3) converged++;
      }
      expect(converged).toBeGreaterThanOrEqual(99);
    });

    it(`${name}: unreachable targets end stretched straight toward the target`, () => {
      const sk = new Skeleton(loadChain(name));
      const targets = loadTargets(name);
      const problem = fromZero(sk, [{ position: [0, 0, 0] }]);
      const ws = fabrikSolver.createWorkspace(problem, enhanced);
      for (const c of targets.unreachable.slice(0, 20)) {
        problem.goals[0].position.set(c.position);
        sk.q.fill(0);
        sk.forward();
        const r = solve(problem, fabrikSolver, enhanced, { workspace: ws });
        expect(r.status).toBe('unreachable');
        // measured: below 1e-14 on all four
        const gap = r.positionError - closestReachable(name, c.position, targets.reach_upper_bound, sk);
        expect(Math.abs(gap)).toBeLessThan(1e-9);
      }
    });
  }
});

describe('targets drawn here (not the shared files), from the straight start (enhanced)', () => {
  // The enhanced variant. q uniform within the limits (clipped to ±π), the target its effector position: the benchmark's
  // protocol with other draws. Measured with seed 7, 300 draws: planar3 299, planar10 300, spatial7 298,
  // snake100 298 (without step 4, the longer step where FABRIK crawls: planar3 295).
  for (const [name, draws, atLeast] of [['planar3', 300, 297], ['planar10', 300, 297], ['spatial7', 300, 296], ['snake100', 100, 98]] as const) {
    it(`${name}: at least ${atLeast} of ${draws} random reachable targets, limits and finiteness after every iteration`, () => {
      const sk = new Skeleton(loadChain(name));
      const random = mulberry32(7);
      const problem = fromZero(sk, [{ position: [0, 0, 0] }]);
      const ws = fabrikSolver.createWorkspace(problem, enhanced);
      let converged = 0, bad = 0;
      for (let c = 0; c < draws; c++) {
        for (let v = 0; v < sk.dof; v++) {
          const lo = Math.max(sk.lower[v], -Math.PI), hi = Math.min(sk.upper[v], Math.PI);
          sk.q[v] = lo + (hi - lo) * random();
        }
        sk.forward();
        problem.goals[0].position.set(sk.effectorPosition(0, [0, 0, 0]));
        sk.q.fill(0);
        sk.forward();
        const r = solve(problem, fabrikSolver, enhanced, { workspace: ws, onStep: () => { if (!withinLimits(sk) || !allFinite(sk.q)) bad++; } });
        if (r.positionError <= 1e-3) converged++;
      }
      expect(bad).toBe(0);
      expect(converged).toBeGreaterThanOrEqual(atLeast);
    });
  }
});

/** A chain of n revolute joints with random unit axes and random offsets (±0.5 m), one effector at its tip. */
function randomHingeChain(random: () => number, n: number): ChainDescription {
  const u = (a: number, b: number) => a + (b - a) * random();
  const offset = (): [number, number, number] => [u(-0.5, 0.5), u(-0.5, 0.5), u(-0.5, 0.5)];
  const unit = (): [number, number, number] => {
    for (;;) {
      const a: [number, number, number] = [u(-1, 1), u(-1, 1), u(-1, 1)], l = Math.hypot(...a);
      if (l > 0.2 && l <= 1) return [a[0] / l, a[1] / l, a[2] / l];
    }
  };
  return {
    format: 'kinematics-chain/1',
    name: 'random-hinges',
    joints: Array.from({ length: n }, (_, i) => ({ name: `j${i}`, parent: i ? `j${i - 1}` : null, type: 'revolute' as const, origin: { xyz: i ? offset() : [0, 0, 0] as [number, number, number], rpy: [0, 0, 0] as [number, number, number] }, axis: unit() })),
    effectors: [{ name: 'tip', parent: `j${n - 1}`, origin: { xyz: offset(), rpy: [0, 0, 0] } }],
  };
}

describe('short chains of hinges with random axes (step 5, the gap sweep layer: the effectors\' sweep where the passes stall; enhanced)', () => {
  // 100 chains of 3–8 hinges, each with a target made by forward kinematics of q uniform in ±π, solved
  // from q = 0 (100 iterations, 1e-3), both solvers in the enhanced variant. Measured with seed 11: FABRIK 95, CCD 93; FABRIK without
  // step 5 (two passes and step 4 only) 80: its passes stall a fixed distance short of the target.
  it('FABRIK converges on at least 92 of 100 reachable targets, and on no fewer than CCD minus 3', () => {
    const random = mulberry32(11);
    let fabrik = 0, ccd = 0, bad = 0;
    for (let c = 0; c < 100; c++) {
      const sk = new Skeleton(randomHingeChain(random, 3 + Math.floor(random() * 6)));
      for (let v = 0; v < sk.dof; v++) sk.q[v] = -Math.PI + 2 * Math.PI * random();
      sk.forward();
      const target = sk.effectorPosition(0, [0, 0, 0]) as [number, number, number];
      for (const solver of [fabrikSolver, ccdSolver]) {
        const problem = fromZero(sk, [{ position: target }]);
        const r = solve(problem, solver, enhanced, { onStep: () => { if (!allFinite(sk.q)) bad++; } });
        // the reported error is the real one: forward kinematics of the returned q
        sk.q.set(r.q);
        sk.forward();
        const reached = positionError(sk, problem.goals[0]) <= 1e-3;
        if (solver === fabrikSolver) fabrik += reached ? 1 : 0;
        else ccd += reached ? 1 : 0;
      }
    }
    expect(bad).toBe(0);
    expect(fabrik, `FABRIK ${fabrik}, CCD ${ccd} of 100`).toBeGreaterThanOrEqual(Math.max(92, ccd - 3));
  });
});

describe('where plain FABRIK crawls: a two-link chain nearly stretched or folded flat', () => {
  it('planar2, enhanced (the extrapolation layer): targets with the elbow within 0.25 rad of straight or of folded converge within 100 iterations', () => {
    // Alternating projections onto two sets that meet at a small angle: each plain iteration moves
    // a little of the way. Measured (seed 3, 100 of each): 49 and 44 converged without the longer
    // step, 99 and 87 with it.
    const sk = new Skeleton(loadChain('planar2'));
    const random = mulberry32(3);
    const problem = fromZero(sk, [{ position: [0, 0, 0] }]);
    const converged = [0, 0];
    for (let c = 0; c < 200; c++) {
      const folded = c % 2, bend = 0.05 + 0.2 * random();
      sk.setQ([Math.PI * (2 * random() - 1), (random() < 0.5 ? -1 : 1) * (folded ? Math.PI - bend : bend)]);
      problem.goals[0].position.set(sk.effectorPosition(0, [0, 0, 0]));
      sk.setQ([0, 0]);
      let worse = 0;
      const r = solve(problem, fabrikSolver, enhanced, { onStep: (t) => { if (t.errorAfter > t.errorBefore + 1e-15) worse++; } });
      // with one hinge per link in a plane, FABRIK is the paper's, and no iteration ends farther away
      expect(worse).toBe(0);
      if (r.positionError <= 1e-3) converged[folded]++;
    }
    expect(converged[0]).toBeGreaterThanOrEqual(95);
    expect(converged[1]).toBeGreaterThanOrEqual(80);
  });
});

// ─────────────────────────────────────────────────────────────────────────────────────────────
// The trace
// ─────────────────────────────────────────────────────────────────────────────────────────────

describe('the trace: positions after the forward and the backward pass', () => {
  it('forward: the effector on the target and every link its own length; backward: the real joints (enhanced), the points at their distances (lecture)', () => {
    for (const variant of ['lecture', 'enhanced'] as const) {
      const opts = withDefaults({ variant });
      for (const name of ['planar10', 'spatial7', 'snake100']) {
        const sk = new Skeleton(loadChain(name));
        sk.setQ(Array.from({ length: sk.dof }, (_, v) => 0.3 * Math.sin(v + 1)));
        const target = [0.4 * sk.reachUpperBound(), -0.3 * sk.reachUpperBound(), name === 'planar10' ? 0 : 0.2];
        const problem = makeProblem(sk, [{ position: target }]);
        const ws = fabrikSolver.createWorkspace(problem, opts);
        const n = sk.jointCount;
        // the link lengths: neighbouring joint origins (and the effector) at the start
        const start = new Float64Array(3 * fabrikPointCount(sk));
        for (let i = 0; i < n; i++) for (let r = 0; r < 3; r++) start[3 * i + r] = sk.jointFrame[16 * i + 12 + r];
        for (let r = 0; r < 3; r++) start[3 * n + r] = sk.effectorFrame[12 + r];
        for (let k = 0; k < 5; k++) {
          const t = fabrikSolver.step(problem, ws, opts);
          const { forward, backward } = t.fabrik!;
          expect(t.variant).toBe(variant);
          expect(forward.length).toBe(3 * fabrikPointCount(sk));
          for (let r = 0; r < 3; r++) expect(forward[3 * n + r]).toBeCloseTo(target[r], 12);
          // the forward pass moves rigid links: every distance between neighbours is kept
          for (let i = 0; i < n; i++) expect(dist(forward, i, forward, i + 1)).toBeCloseTo(dist(start, i, start, i + 1), 12);
          expect(backward[0] === 0 && backward[1] === 0 && backward[2] === 0).toBe(true); // the root stays on its base
          if (variant === 'enhanced') {
            // the backward positions are forward kinematics of the new q
            for (let i = 0; i < n; i++) for (let r = 0; r < 3; r++) expect(backward[3 * i + r]).toBe(sk.jointFrame[16 * i + 12 + r]);
            for (let r = 0; r < 3; r++) expect(backward[3 * n + r]).toBe(sk.effectorFrame[12 + r]);
            expect(t.errorAfter).toBeCloseTo(dist(backward, n, target, 0), 14);
          } else {
            // the lecture's backward pass moves the points, rigid links too (the joints follow as they can)
            for (let i = 0; i < n; i++) expect(dist(backward, i, backward, i + 1)).toBeCloseTo(dist(start, i, start, i + 1), 12);
          }
        }
      }
    }
  });

  it('every step returns the same preallocated trace and arrays (both variants)', () => {
    for (const variant of ['lecture', 'enhanced'] as const) {
      const opts = withDefaults({ variant });
      const sk = new Skeleton(loadChain('humanoid'));
      const problem = fromZero(sk, sk.effectorNames.map((_, k) => ({ effector: k, position: [0.2, 0.1 * k, 1.2] })));
      const ws = fabrikSolver.createWorkspace(problem, opts);
      const first = fabrikSolver.step(problem, ws, opts);
      const { forward, backward } = first.fabrik!;
      for (let k = 0; k < 10; k++) {
        const t = fabrikSolver.step(problem, ws, opts);
        expect(t).toBe(first);
        expect(t.fabrik!.forward).toBe(forward);
        expect(t.fabrik!.backward).toBe(backward);
      }
    }
  });
});

// ─────────────────────────────────────────────────────────────────────────────────────────────
// Coincident joints, trees, every joint type
// ─────────────────────────────────────────────────────────────────────────────────────────────

describe('coincident joints, trees and every joint type', () => {
  it('joints at one point (a shoulder and a wrist of three axes each, zero-length links) act as one (enhanced)', () => {
    const j = (name: string, parent: string | null, x: number, axis: [number, number, number]) => ({ name, parent, type: 'revolute' as const, origin: { xyz: [x, 0, 0] as [number, number, number], rpy: [0, 0, 0] as [number, number, number] }, axis });
    const chain: ChainDescription = {
      format: 'kinematics-chain/1', name: 'wrists',
      joints: [j('a', null, 0, [0, 0, 1]), j('b', 'a', 0, [0, 1, 0]), j('c', 'b', 1, [0, 1, 0]), j('d', 'c', 0.8, [0, 0, 1]), j('e', 'd', 0, [0, 1, 0]), j('f', 'e', 0, [1, 0, 0])],
      effectors: [{ name: 'tip', parent: 'f', origin: { xyz: [0.3, 0, 0], rpy: [0, 0, 0] } }],
    };
    const sk = new Skeleton(chain);
    const random = mulberry32(3);
    let converged = 0;
    for (let c = 0; c < 100; c++) {
      for (let v = 0; v < sk.dof; v++) sk.q[v] = (2 * random() - 1) * Math.PI;
      sk.forward();
      const problem = fromZero(sk, [{ position: sk.effectorPosition(0, [0, 0, 0]) as number[] }]);
      if (solve(problem, fabrikSolver, enhanced).positionError <= 1e-3) converged++;
    }
    // measured 98
    expect(converged).toBeGreaterThanOrEqual(97);
  });

  it('the humanoid, five effectors through sub-bases: limits hold (both variants) and the summed error falls by > 95 % (enhanced)', () => {
    for (const variant of ['lecture', 'enhanced'] as const) {
      const opts = withDefaults({ variant });
      const sk = new Skeleton(loadChain('humanoid'));
      const random = mulberry32(5);
      for (let c = 0; c < 10; c++) {
        for (let v = 0; v < sk.dof; v++) sk.q[v] = Math.max(sk.lower[v], -1) + (Math.min(sk.upper[v], 1) - Math.max(sk.lower[v], -1)) * random();
        sk.forward();
        const goals = sk.effectorNames.map((_, k) => ({ effector: k, position: sk.effectorPosition(k, [0, 0, 0]) as number[] }));
        const problem = fromZero(sk, goals);
        const sum = () => problem.goals.reduce((s, g) => s + positionError(sk, g) ** 2, 0);
        const first = sum();
        const ws = fabrikSolver.createWorkspace(problem, opts);
        for (let k = 0; k < 100; k++) {
          fabrikSolver.step(problem, ws, opts);
          expect(withinLimits(sk)).toBe(true);
          expect(allFinite(sk.q)).toBe(true);
        }
        // measured (enhanced): a median of 2e-3 of the start, 3e-2 at worst
        if (variant === 'enhanced') expect(sum()).toBeLessThan(0.05 * first);
      }
    }
  });

  it('the joint gallery (prismatic, cylindrical, screw, planar, spherical joints) reaches poses it can reach (enhanced; the lecture variant refuses it)', () => {
    const sk = new Skeleton(loadChain('joint-gallery'));
    const random = mulberry32(11);
    let converged = 0;
    for (let c = 0; c < 20; c++) {
      for (let v = 0; v < sk.dof; v++) sk.q[v] = sk.lower[v] + (sk.upper[v] - sk.lower[v]) * random();
      sk.forward();
      const problem = fromZero(sk, [{ position: sk.effectorPosition(0, [0, 0, 0]) as number[] }]);
      if (c === 0) expect(() => solve(problem, fabrikSolver, {})).toThrow(/prismatic|cylindrical|screw|planar/);
      const r = solve(problem, fabrikSolver, enhanced);
      expect(withinLimits(sk)).toBe(true);
      if (r.status === 'converged') converged++;
    }
    expect(converged).toBeGreaterThanOrEqual(19);
  });

  it('locked variables never move (both variants); the enhanced variant works round them', () => {
    for (const variant of ['lecture', 'enhanced'] as const) {
      const opts = withDefaults({ variant });
      const sk = new Skeleton(loadChain('spatial7'));
      const problem = fromZero(sk, [{ position: [0.5, 0.9, 0.3] }], [0, 1, 0, 0, 1, 0, 0]);
      const ws = fabrikSolver.createWorkspace(problem, opts);
      for (let k = 0; k < 30; k++) {
        fabrikSolver.step(problem, ws, opts);
        expect(sk.q[1]).toBe(0);
        expect(sk.q[4]).toBe(0);
      }
      // (the lecture's points know nothing of locks: its joints follow them as they can)
      if (variant === 'enhanced') expect(maxPositionError(problem)).toBeLessThan(0.5);
    }
  });
});

// ─────────────────────────────────────────────────────────────────────────────────────────────
// Properties on random chains
// ─────────────────────────────────────────────────────────────────────────────────────────────

const vec3 = fc.tuple(fc.double({ min: -3, max: 3, noNaN: true }), fc.double({ min: -3, max: 3, noNaN: true }), fc.double({ min: -3, max: 3, noNaN: true }));
/** Lecture FABRIK applies to the joints whose points keep their distances (lectureFabrikSupport); the enhanced variant to every joint type. */
const arbCaseOf = (variant: 'lecture' | 'enhanced') => arbChain({ maxJoints: 7, limits: true, types: variant === 'lecture' ? ['revolute', 'spherical', 'fixed'] : undefined }).chain((chain) => {
  const sk = new Skeleton(chain);
  return fc.record({
    chain: fc.constant(chain),
    q: arbQ(sk.dof, 2),
    targets: fc.array(vec3, { minLength: sk.effectorCount, maxLength: sk.effectorCount }),
    locked: fc.array(fc.constantFrom(0, 0, 0, 1), { minLength: sk.dof, maxLength: sk.dof }),
  });
});
const VARIANTS = ['lecture', 'enhanced'] as const;

function build(s: { chain: ChainDescription; q: number[]; targets: [number, number, number][]; locked: number[] }): IkProblem {
  const sk = new Skeleton(s.chain);
  sk.setQ(s.q);
  sk.clampToLimits();
  sk.forward();
  return makeProblem(sk, s.targets.map((position, k) => ({ effector: k, position })), [], s.locked);
}

describe('properties on random chains (trees, every joint type) with limits', () => {
  for (const variant of VARIANTS) {
    const variantOptions = withDefaults({ variant });
    const arbCase = arbCaseOf(variant);
    it(`${variant}: no NaN or Infinity in q or the trace, limits hold after every step, locked variables never move`, () => {
      fc.assert(fc.property(arbCase, (s) => {
        const problem = build(s);
        const sk = problem.skeleton;
        const start = Float64Array.from(sk.q);
        const ws = fabrikSolver.createWorkspace(problem, variantOptions);
        for (let k = 0; k < 15; k++) {
          const t = fabrikSolver.step(problem, ws, variantOptions);
          expect(allFinite(sk.q)).toBe(true);
          expect(withinLimits(sk)).toBe(true);
          expect(allFinite(t.fabrik!.forward) && allFinite(t.fabrik!.backward)).toBe(true);
          expect(Number.isFinite(t.errorAfter)).toBe(true);
          for (let v = 0; v < sk.dof; v++) if (s.locked[v]) expect(sk.q[v]).toBe(start[v]);
        }
      }), { numRuns: 150 });
    });

    it(`${variant}: after every step the skeleton's frames are exactly forward kinematics of the new q`, () => {
      // the backward pass writes the frames as it goes (no forward() at the end of a step); with trees
      // (sub-bases) and limited spherical joints the backward fit's reference pose comes from forward
      // kinematics instead of the forward pass's pose: both paths are exercised here
      fc.assert(fc.property(arbCase, (s) => {
        const problem = build(s);
        const sk = problem.skeleton;
        const check = new Skeleton(s.chain);
        const ws = fabrikSolver.createWorkspace(problem, variantOptions);
        for (let k = 0; k < 8; k++) {
          const t = fabrikSolver.step(problem, ws, variantOptions);
          check.setQ(sk.q);
          expect(Array.from(sk.jointFrame)).toEqual(Array.from(check.jointFrame));
          expect(Array.from(sk.linkFrame)).toEqual(Array.from(check.linkFrame));
          expect(Array.from(sk.effectorFrame)).toEqual(Array.from(check.effectorFrame));
          expect(t.errorAfter).toBe(maxPositionError(problem));
        }
      }), { numRuns: 150 });
    });

    it(`${variant}: deterministic bit for bit, and history replays every iteration exactly (restored in order)`, () => {
      fc.assert(fc.property(arbCase, (s) => {
        const opts = withDefaults({ variant, maxIterations: 12, stallIterations: 1000 });
        const { problem, history } = recordTwiceAlike(() => build(s), fabrikSolver, opts);
        const ws = fabrikSolver.createWorkspace(problem, opts);
        for (let i = 0; i + 1 < history.length; i++) {
          history.restore(problem.skeleton, i);
          const t = fabrikSolver.step(problem, ws, opts);
          expect(Array.from(problem.skeleton.q)).toEqual(Array.from(history.entries[i + 1].q));
          expect(Array.from(t.fabrik!.forward)).toEqual(Array.from(history.entries[i + 1].trace!.fabrik!.forward));
        }
      }), { numRuns: 40 });
    });
  }
});
