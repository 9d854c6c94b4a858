/**
 * CCD (src/core/ik/ccd.ts): the lecture's three-link example by hand, convergence on the benchmark's
 * shared targets, unreachable targets, the options (damping, overshoot, locks), sub-steps and partial
 * sweeps, obstacles, the O(n) sweep, and property tests on random chains.
 */
import { describe, expect, it, vi } from 'vitest';
import fc from 'fast-check';
import { Skeleton } from '../../src/core/chain/skeleton';
import type { ChainDescription, JointType } from '../../src/core/chain/types';
import { makeProblem, maxOrientationError, positionError, type GoalInput } from '../../src/core/ik/goals';
import { solve, withDefaults, mulberry32 } from '../../src/core/ik/solve';
import type { IkProblem, Obstacle, SolverOptions } from '../../src/core/ik/types';
import { LOOKAHEAD_MAX_VARIABLES, ccdPartialSweep, ccdSolver, ccdUpdateCount, type CcdWorkspace } from '../../src/core/ik/ccd';
import { arbChain, arbQ, loadChain } from '../helpers/chains';
import { allFinite, closestReachable, loadTargets, recordTwiceAlike, withinLimits } from '../helpers/ik';

function fromZero(sk: Skeleton, goals: GoalInput[], obstacles: Obstacle[] = [], locked?: number[]): IkProblem {
  sk.q.fill(0);
  sk.clampToLimits();
  sk.forward();
  return makeProblem(sk, goals, obstacles, locked);
}

// ─────────────────────────────────────────────────────────────────────────────────────────────
// The lecture's example
// ─────────────────────────────────────────────────────────────────────────────────────────────

describe("the lecture's three-link CCD example (planar3: three unit links about +z)", () => {
  it('the first sweep of the plain rule from the straight pose toward (1, 1, 0), angle by angle', () => {
    const sk = new Skeleton(loadChain('planar3'));
    const problem = fromZero(sk, [{ position: [1, 1, 0] }]);
    const opts = withDefaults({ ccdLookahead: false });
    const ws = ccdSolver.createWorkspace(problem, opts);
    const t = ccdSolver.step(problem, ws, opts);
    const [s3, s2, s1] = t.substeps!;
    const h = Math.SQRT1_2;
    // joint 3, pivot (2, 0): r = (1, 0) to the effector (3, 0), d = (−1, 1) to the target;
    // θ₃ = atan2(r × d, r·d) = atan2(1, −1) = 3π/4. The effector moves to (2 − √½, √½).
    expect(s3.joint).toBe(2);
    expect(s3.pivot).toEqual([2, 0, 0]);
    expect(s3.effector).toEqual([3, 0, 0]);
    expect(s3.target).toEqual([1, 1, 0]);
    expect(s3.axis).toEqual([0, 0, 1]);
    expect(s3.desired).toBeCloseTo((3 * Math.PI) / 4, 14);
    expect(s3.angle).toBeCloseTo((3 * Math.PI) / 4, 14);
    // joint 2, pivot (1, 0): r = (1 − √½, √½), d = (0, 1); θ₂ = atan2(1 − √½, √½) = atan(√2 − 1) = π/8.
    // r's angle was 3π/8, so it turns to π/2: the effector is at (1, |r|), |r| = √(2 − √2) = 2 sin(π/8).
    expect(s2.joint).toBe(1);
    expect(s2.pivot[0]).toBeCloseTo(1, 15);
    expect(s2.effector[0]).toBeCloseTo(2 - h, 14);
    expect(s2.effector[1]).toBeCloseTo(h, 14);
    expect(s2.angle).toBeCloseTo(Math.PI / 8, 14);
    // joint 1, pivot (0, 0): r = (1, 2 sin(π/8)), d = (1, 1); θ₁ = π/4 − atan(2 sin(π/8)) ≈ 0.1321.
    const s = 2 * Math.sin(Math.PI / 8);
    expect(s1.joint).toBe(0);
    expect(s1.effector[0]).toBeCloseTo(1, 14);
    expect(s1.effector[1]).toBeCloseTo(s, 14);
    expect(s1.angle).toBeCloseTo(Math.PI / 4 - Math.atan(s), 14);
    for (const x of [s1, s2, s3]) expect([x.clampedByDamping, x.clampedByLimit]).toEqual([false, false]);
    // the joint variables are the three turns, and the effector now points along 45° at |r| = √(1 + s²)
    expect(sk.q[2]).toBeCloseTo((3 * Math.PI) / 4, 14);
    expect(sk.q[1]).toBeCloseTo(Math.PI / 8, 14);
    expect(sk.q[0]).toBeCloseTo(Math.PI / 4 - Math.atan(s), 14);
    expect(t.errorBefore).toBeCloseTo(Math.hypot(2, 1), 14);
    expect(t.errorAfter).toBeCloseTo(Math.SQRT2 - Math.sqrt(3 - Math.SQRT2), 14);
  });

  it('with the look-ahead layer (ccdLookahead) one sweep lands on the target: joint 3 sets |e − p₂| = |t − p₂| = 1 (law of cosines)', () => {
    const sk = new Skeleton(loadChain('planar3'));
    const problem = fromZero(sk, [{ position: [1, 1, 0] }]);
    const opts = withDefaults({ ccdLookahead: true });
    const t = ccdSolver.step(problem, ccdSolver.createWorkspace(problem, opts), opts);
    // two unit links from p₂ = (1, 0) reaching distance 1: cos θ₃ = (1 − 2)/2, θ₃ = ±2π/3
    expect(Math.abs(t.substeps![0].angle)).toBeCloseTo((2 * Math.PI) / 3, 12);
    expect(t.errorAfter).toBeLessThan(1e-12);
  });
});

// ─────────────────────────────────────────────────────────────────────────────────────────────
// The benchmark's targets
// ─────────────────────────────────────────────────────────────────────────────────────────────

describe('the shared benchmark targets, from the straight start (within 100 sweeps, to 1e-3)', () => {
  // The enhanced variant. Measured on the full files: 100 % on all four (500, 500, 500 and 200
  // cases); the plain rule (the lecture variant, no look-ahead) gets 97.0 %, 100 %, 95.6 % and 100 %.
  const enhanced = withDefaults({ variant: 'enhanced' });
  for (const name of ['planar3', 'planar10', 'spatial7', 'snake100']) {
    it(`${name}: at least 99 of the first 100 reachable cases (enhanced)`, () => {
      const sk = new Skeleton(loadChain(name));
      const problem = fromZero(sk, [{ position: [0, 0, 0] }]);
      const ws = ccdSolver.createWorkspace(problem, enhanced);
      let converged = 0;
      for (const c of loadTargets(name).reachable.slice(0, 100)) {
        problem.goals[0].position.set(c.position);
        sk.q.fill(0);
        sk.forward();
        const r = solve(problem, ccdSolver, enhanced, { workspace: ws });
        expect(allFinite(r.q)).toBe(true);
        if (r.positionError <= 1e-3) converged++;
      }
      expect(converged).toBeGreaterThanOrEqual(99);
    });
  }

  // final distance − the closest reachable distance, over the first 20 unreachable targets
  // (measured: ~1e-15 on all four: with the root-to-tip layer (ccdReverseSweep) a goal beyond reach is
  // swept root to tip, which keeps the straight start straight; the lecture's tip-to-root rule left
  // snake100 up to 0.24 m short after 100 sweeps)
  const bound: Record<string, number> = { planar3: 1e-9, planar10: 1e-9, spatial7: 1e-9, snake100: 1e-9 };
  for (const name of Object.keys(bound)) {
    it(`${name}: unreachable targets end stretched toward the target (gap < ${bound[name]}; enhanced)`, () => {
      const sk = new Skeleton(loadChain(name));
      const targets = loadTargets(name);
      const problem = fromZero(sk, [{ position: [0, 0, 0] }]);
      const ws = ccdSolver.createWorkspace(problem, enhanced);
      for (const c of targets.unreachable.slice(0, 20)) {
        problem.goals[0].position.set(c.position);
        sk.q.fill(0);
        sk.forward();
        const r = solve(problem, ccdSolver, enhanced, { workspace: ws });
        expect(r.status).toBe('unreachable');
        const gap = r.positionError - closestReachable(name, c.position, targets.reach_upper_bound, sk);
        expect(gap).toBeGreaterThan(-1e-9);
        expect(gap).toBeLessThan(bound[name]);
      }
    });
  }
});

// ─────────────────────────────────────────────────────────────────────────────────────────────
// Unreachable targets (root-to-tip sweeps) and the look-ahead's closed form
// ─────────────────────────────────────────────────────────────────────────────────────────────

/** A serial chain of hinges along x: link lengths `lengths` (the first joint at the origin), axes as given. */
function hingeChain(lengths: number[], axes: [number, number, number][]): ChainDescription {
  return {
    format: 'kinematics-chain/1', name: 'hinges',
    joints: axes.map((axis, k) => ({ name: `j${k}`, parent: k === 0 ? null : `j${k - 1}`, type: 'revolute' as const, origin: { xyz: [k === 0 ? 0 : lengths[k - 1], 0, 0], rpy: [0, 0, 0] }, axis })),
    effectors: [{ name: 'tip', parent: `j${axes.length - 1}`, origin: { xyz: [lengths[axes.length - 1], 0, 0], rpy: [0, 0, 0] } }],
  };
}

/** A direction from two angles, and a distance: a point |t| = r away from the origin. */
const arbFar = fc.record({ az: fc.double({ min: -Math.PI, max: Math.PI, noNaN: true }), el: fc.double({ min: -1.4, max: 1.4, noNaN: true }), beyond: fc.double({ min: 1.01, max: 3, noNaN: true }) });
const lengthsArb = (min: number, max: number) => fc.array(fc.double({ min: 0.05, max: 1, noNaN: true }), { minLength: min, maxLength: max });

describe('unreachable targets: with the root-to-tip layer (ccdReverseSweep) a single goal beyond reach is swept root to tip', () => {
  const reverse = withDefaults({ ccdReverseSweep: true });
  it('random planar chains (3–30 hinges about z) end stretched at |t| − reach, from the straight start', () => {
    fc.assert(fc.property(lengthsArb(3, 30), arbFar, (lengths, far) => {
      const sk = new Skeleton(hingeChain(lengths, lengths.map(() => [0, 0, 1] as [number, number, number])));
      const reach = lengths.reduce((a, b) => a + b, 0), r = far.beyond * reach;
      const problem = fromZero(sk, [{ position: [r * Math.cos(far.az), r * Math.sin(far.az), 0] }]);
      const result = solve(problem, ccdSolver, reverse);
      expect(result.status).toBe('unreachable');
      expect(result.positionError - (r - reach)).toBeLessThan(1e-9);
      expect(result.positionError - (r - reach)).toBeGreaterThan(-1e-9);
    }), { numRuns: 60 });
  });

  it('random snakes (axes z, y, z, …; 4–60 joints) end within 1e-9 of the closest reachable distance', () => {
    fc.assert(fc.property(lengthsArb(4, 60), arbFar, (lengths, far) => {
      const sk = new Skeleton(hingeChain(lengths, lengths.map((_, k) => (k % 2 === 0 ? [0, 0, 1] : [0, 1, 0]) as [number, number, number])));
      const reach = lengths.reduce((a, b) => a + b, 0), r = far.beyond * reach;
      const t = [r * Math.cos(far.el) * Math.cos(far.az), r * Math.cos(far.el) * Math.sin(far.az), r * Math.sin(far.el)];
      const problem = fromZero(sk, [{ position: t }]);
      const result = solve(problem, ccdSolver, reverse);
      // the first joint (about z at the origin) keeps the second on the circle of radius L1 in the XY plane
      const L1 = lengths[0], rxy = Math.hypot(t[0], t[1]);
      const closest = Math.hypot(t[0] - (t[0] / rxy) * L1, t[1] - (t[1] / rxy) * L1, t[2]) - (reach - L1);
      expect(result.positionError - closest).toBeLessThan(1e-9);
      expect(result.positionError - closest).toBeGreaterThan(-1e-9);
    }), { numRuns: 60 });
  });

  it(`the enhanced variant uses the look-ahead up to ${LOOKAHEAD_MAX_VARIABLES} variables and the plain rule beyond; lookaheadMaxVariables: Infinity forces it; the lecture variant never`, () => {
    const firstSweep = (n: number, options: Partial<SolverOptions>) => {
      const lengths = Array.from({ length: n }, () => 5 / n);
      const sk = new Skeleton(hingeChain(lengths, lengths.map((_, k) => (k % 2 === 0 ? [0, 0, 1] : [0, 1, 0]) as [number, number, number])));
      const problem = fromZero(sk, [{ position: [1.5, 2, 0.7] }]);
      const opts = withDefaults(options);
      ccdSolver.step(problem, ccdSolver.createWorkspace(problem, opts), opts);
      return Array.from(sk.q);
    };
    for (const n of [LOOKAHEAD_MAX_VARIABLES, LOOKAHEAD_MAX_VARIABLES + 1]) {
      const auto = firstSweep(n, { variant: 'enhanced' });
      const on = firstSweep(n, { variant: 'enhanced', lookaheadMaxVariables: Infinity }), off = firstSweep(n, { variant: 'enhanced', ccdLookahead: false });
      expect(on).not.toEqual(off);
      expect(auto).toEqual(n <= LOOKAHEAD_MAX_VARIABLES ? on : off);
      // the lecture variant is the plain rule (tip to root: the target is within reach), to rounding
      const lecture = firstSweep(n, {}), plain = firstSweep(n, { variant: 'enhanced', ccdLookahead: false, ccdReverseSweep: false });
      lecture.forEach((x, v) => expect(Math.abs(x - plain[v])).toBeLessThan(1e-12));
      expect(lecture).not.toEqual(on);
    }
  });

  it('the lecture variant still sweeps tip to root, and curls: the root-to-tip layer gets closer', () => {
    const sk = new Skeleton(loadChain('snake100'));
    const problem = fromZero(sk, [{ position: [4, 4, 1] }]);
    const lecture = withDefaults({});
    const ws = ccdSolver.createWorkspace(problem, lecture);
    const t = ccdSolver.step(problem, ws, lecture);
    expect(t.substeps![0].joint).toBe(99);
    const plain = solve(problem, ccdSolver, lecture, { workspace: ws });
    sk.q.fill(0); sk.forward();
    const ours = solve(problem, ccdSolver, reverse, { workspace: ws });
    expect(ours.positionError).toBeLessThan(plain.positionError - 1e-3);
  });

  it('a root-to-tip sweep records its sub-steps root first, each pivot where that joint is once its ancestors have turned', () => {
    const sk = new Skeleton(loadChain('spatial7'));
    sk.setQ([0.3, -0.5, 0.8, 0.4, -0.7, 0.2, 0.6]);
    const problem = makeProblem(sk, [{ position: [2, -1.5, 1.2] }]);
    const ws = ccdSolver.createWorkspace(problem, reverse) as CcdWorkspace;
    const t = ccdSolver.step(problem, ws, reverse);
    const subs = t.substeps!;
    expect(t.layers!.reverseSweep).toBe(true);
    expect(subs.map((x) => x.joint)).toEqual([0, 1, 2, 3, 4, 5, 6]);
    for (const x of subs) {
      // a hinge's own turn and those after it do not move its origin or axis: compare with the frames after the sweep
      const f = 16 * x.joint;
      for (let r = 0; r < 3; r++) expect(x.pivot[r]).toBeCloseTo(sk.jointFrame[f + 12 + r], 12);
      const a = [0, 1, 2].map((r) => sk.jointFrame[f + r] * sk.axis[3 * x.joint] + sk.jointFrame[f + 4 + r] * sk.axis[3 * x.joint + 1] + sk.jointFrame[f + 8 + r] * sk.axis[3 * x.joint + 2]);
      for (let r = 0; r < 3; r++) expect(x.axis[r]).toBeCloseTo(a[r], 12);
      // and each joint's turn is the plain rule's: afterwards r⊥ points along d⊥ (the effector's tracked position is exact)
    }
    // the last sub-step leaves the effector where forward kinematics puts it
    const last = subs[subs.length - 1], [ax, ay, az] = last.axis, c = Math.cos(last.angle), sn = Math.sin(last.angle);
    const rx = last.effector[0] - last.pivot[0], ry = last.effector[1] - last.pivot[1], rz = last.effector[2] - last.pivot[2], dot = ax * rx + ay * ry + az * rz;
    const moved = [
      last.pivot[0] + rx * c + (ay * rz - az * ry) * sn + ax * dot * (1 - c),
      last.pivot[1] + ry * c + (az * rx - ax * rz) * sn + ay * dot * (1 - c),
      last.pivot[2] + rz * c + (ax * ry - ay * rx) * sn + az * dot * (1 - c),
    ];
    for (let r = 0; r < 3; r++) expect(moved[r]).toBeCloseTo(sk.effectorFrame[12 + r], 12);
    // stepping it joint by joint (restore, count = 1, 2, …) visits the same sub-steps
    const start = [0.3, -0.5, 0.8, 0.4, -0.7, 0.2, 0.6];
    for (let m = 1; m <= 7; m++) {
      sk.setQ(start);
      const part = ccdPartialSweep(problem, ws, reverse, m);
      expect(part.substeps!.map((x) => x.joint)).toEqual([0, 1, 2, 3, 4, 5, 6].slice(0, m));
      expect(part.substeps![m - 1].angle).toBe(subs[m - 1].angle);
    }
  });
});

describe("the look-ahead layer's closed form (ccdLookahead; two parallel hinges, one point goal)", () => {
  const lookahead = withDefaults({ ccdLookahead: true });
  it("spatial7, random poses and targets: the look-ahead's first turn is the best one for the tip joint given the best turn of the joint it counts on (brute force by forward kinematics)", () => {
    // after the tip turns by x, the joint it counts on turns the effector about its axis b through o_p, which keeps its height h along b and its distance ρ from
    // the axis, so the error left is (h − h_t)² + (ρ − ρ_t)²; minimised here over x by a grid of
    // 3600 turns and golden-section search, each from the skeleton's forward kinematics
    const sk = new Skeleton(loadChain('spatial7')), probe = new Skeleton(loadChain('spatial7'));
    const random = mulberry32(7);
    for (let trial = 0; trial < 20; trial++) {
      const q = Array.from({ length: 7 }, () => (random() * 2 - 1) * 1.5);
      const t = [random() * 2 - 1, random() * 2 - 1, random() * 1.2 - 0.2];
      sk.setQ(q);
      const problem = makeProblem(sk, [{ position: t }]);
      if (Math.hypot(t[0], t[1], t[2]) > sk.reachUpperBound(0)) continue; // (beyond reach the sweep runs root to tip)
      const ws = ccdSolver.createWorkspace(problem, lookahead) as CcdWorkspace;
      const turn = ccdPartialSweep(problem, ws, lookahead, 1).substeps![0].desired;
      sk.setQ(q);
      // the joint counted on: the root, unless the tip's axis is (within 10°) parallel to the root's; then the parent
      const F = sk.jointFrame, A = sk.axis;
      const worldAxis = (j: number) => [0, 1, 2].map((r) => F[16 * j + r] * A[3 * j] + F[16 * j + 4 + r] * A[3 * j + 1] + F[16 * j + 8 + r] * A[3 * j + 2]);
      const tip = worldAxis(6), root = worldAxis(0);
      const partner = Math.abs(tip[0] * root[0] + tip[1] * root[1] + tip[2] * root[2]) >= Math.cos(Math.PI / 18) ? 5 : 0;
      const o = [F[16 * partner + 12], F[16 * partner + 13], F[16 * partner + 14]], b = worldAxis(partner);
      const cyl = (x: number[]) => {
        const d = [x[0] - o[0], x[1] - o[1], x[2] - o[2]], h = d[0] * b[0] + d[1] * b[1] + d[2] * b[2];
        return [h, Math.sqrt(Math.max(0, d[0] * d[0] + d[1] * d[1] + d[2] * d[2] - h * h))];
      };
      const [ht, rt] = cyl(t);
      const left = (x: number) => {
        const qx = [...q]; qx[6] += x; probe.setQ(qx);
        const [h, r] = cyl(Array.from(probe.effectorPosition(0, [0, 0, 0])));
        return (h - ht) ** 2 + (r - rt) ** 2;
      };
      let bestX = 0, best = left(0);
      for (let k = -1800; k < 1800; k++) { const x = (k * Math.PI) / 1800, e = left(x); if (e < best) { best = e; bestX = x; } }
      let lo = bestX - Math.PI / 1800, hi = bestX + Math.PI / 1800;
      for (let it = 0; it < 60; it++) {
        const m1 = lo + (hi - lo) * 0.382, m2 = lo + (hi - lo) * 0.618;
        if (left(m1) < left(m2)) hi = m2; else lo = m1;
      }
      best = Math.min(best, left(0.5 * (lo + hi)));
      expect(left(turn), `trial ${trial}`).toBeLessThanOrEqual(best + 1e-12);
    }
  });

  it('a random two-link arm reaches any target inside its annulus in one sweep, from any start (law of cosines)', () => {
    fc.assert(fc.property(lengthsArb(2, 2), arbQ(2), fc.double({ min: 0.02, max: 0.98, noNaN: true }), fc.double({ min: -Math.PI, max: Math.PI, noNaN: true }), (lengths, q, f, az) => {
      const sk = new Skeleton(hingeChain(lengths, [[0, 0, 1], [0, 0, 1]]));
      sk.setQ(q);
      const inner = Math.abs(lengths[0] - lengths[1]), outer = lengths[0] + lengths[1], r = inner + f * (outer - inner);
      const problem = makeProblem(sk, [{ position: [r * Math.cos(az), r * Math.sin(az), 0] }]);
      const t = ccdSolver.step(problem, ccdSolver.createWorkspace(problem, lookahead), lookahead);
      expect(t.errorAfter).toBeLessThan(1e-9 * outer);
    }), { numRuns: 200 });
  });
});

describe('degenerate cases', () => {
  it('everything locked: an empty sweep, nothing moves', () => {
    const sk = new Skeleton(loadChain('planar3'));
    const problem = fromZero(sk, [{ position: [1, 1, 0] }], [], [1, 1, 1]);
    const ws = ccdSolver.createWorkspace(problem, withDefaults()) as CcdWorkspace;
    expect(ccdUpdateCount(problem, ws)).toBe(0);
    const t = ccdSolver.step(problem, ws, withDefaults());
    expect(t.substeps).toEqual([]);
    expect(Array.from(sk.q)).toEqual([0, 0, 0]);
    expect(t.errorAfter).toBe(t.errorBefore);
  });

  it('a target on the effector: every turn is 0, with and without the look-ahead', () => {
    for (const opts of [withDefaults(), withDefaults({ ccdLookahead: false })]) {
      const sk = new Skeleton(loadChain('spatial7'));
      sk.setQ([0.2, 0.4, -0.3, 0.5, 0.1, -0.6, 0.3]);
      const problem = makeProblem(sk, [{ position: sk.effectorPosition(0, [0, 0, 0]) as number[] }]);
      const t = ccdSolver.step(problem, ccdSolver.createWorkspace(problem, opts), opts);
      for (const x of t.substeps!) expect(Math.abs(x.angle)).toBeLessThan(1e-12);
      expect(t.errorAfter).toBeLessThan(1e-12);
    }
  });

  it('zero-length links (pivots on the effector or on the target) and a target on the root: finite, no error growth', () => {
    for (const lengths of [[1, 1, 0], [0, 1, 1], [1, 0, 1]]) {
      for (const target of [[0, 0, 0], [1, 0, 0], [0.5, 0.7, 0]]) {
        for (const opts of [withDefaults(), withDefaults({ ccdLookahead: false })]) {
          const sk = new Skeleton(hingeChain(lengths, [[0, 0, 1], [0, 0, 1], [0, 0, 1]]));
          const problem = fromZero(sk, [{ position: target }]);
          const ws = ccdSolver.createWorkspace(problem, opts);
          for (let k = 0; k < 5; k++) {
            const t = ccdSolver.step(problem, ws, opts);
            expect(allFinite(sk.q)).toBe(true);
            expect(t.errorAfter).toBeLessThanOrEqual(t.errorBefore + 1e-12);
          }
        }
      }
    }
  });
});

describe('pose goals', () => {
  it("the trace's orientation error is goals.ts's maxOrientationError (computed in place, so that a step allocates nothing)", () => {
    const sk = new Skeleton(loadChain('puma560'));
    const random = mulberry32(3);
    for (let c = 0; c < 5; c++) {
      for (let v = 0; v < sk.dof; v++) sk.q[v] = Math.max(sk.lower[v], -1) + (Math.min(sk.upper[v], 1) - Math.max(sk.lower[v], -1)) * random();
      sk.forward();
      const f = sk.effectorFrame;
      const goal = { position: [f[12], f[13], f[14]], rotation: [f[0], f[4], f[8], f[1], f[5], f[9], f[2], f[6], f[10]] };
      const problem = fromZero(sk, [goal]);
      const ws = ccdSolver.createWorkspace(problem, withDefaults());
      for (let k = 0; k < 5; k++) {
        const t = ccdSolver.step(problem, ws, withDefaults());
        expect(t.orientationErrorAfter).toBeCloseTo(maxOrientationError(problem), 13);
        expect(t.orientationErrorAfter).toBeGreaterThan(0);
      }
    }
  });
});

// ─────────────────────────────────────────────────────────────────────────────────────────────
// Options, sub-steps, partial sweeps
// ─────────────────────────────────────────────────────────────────────────────────────────────

describe('options and sub-steps', () => {
  it('damping limits every turn to the damping value and flags it', () => {
    const sk = new Skeleton(loadChain('spatial7'));
    const problem = fromZero(sk, [{ position: [-0.8, 0.6, 0.4] }]);
    const opts = withDefaults({ damping: 0.2 });
    const ws = ccdSolver.createWorkspace(problem, opts);
    let flagged = 0;
    for (let k = 0; k < 30; k++) {
      for (const s of ccdSolver.step(problem, ws, opts).substeps!) {
        expect(Math.abs(s.angle)).toBeLessThanOrEqual(0.2 + 1e-15);
        expect(s.clampedByDamping).toBe(Math.abs(s.desired) > 0.2);
        if (s.clampedByDamping) { flagged++; expect(Math.abs(s.angle)).toBeCloseTo(0.2, 15); }
      }
    }
    expect(flagged).toBeGreaterThan(0);
  });

  it('overshoot multiplies each turn (the plain rule, no limits)', () => {
    const sk = new Skeleton(loadChain('planar10'));
    const problem = fromZero(sk, [{ position: [1.2, 1.5, 0] }]);
    const opts = withDefaults({ overshoot: 1.4 });
    const ws = ccdSolver.createWorkspace(problem, opts);
    for (let k = 0; k < 5; k++) {
      // (the angle recorded is the change actually made to q, (q + turn) − q: equal to rounding)
      for (const s of ccdSolver.step(problem, ws, opts).substeps!) expect(s.angle).toBeCloseTo(1.4 * s.desired, 14);
    }
  });

  it('locked variables never move, and are not swept', () => {
    const sk = new Skeleton(loadChain('spatial7'));
    const problem = fromZero(sk, [{ position: [0.5, 0.9, 0.3] }], [], [0, 1, 0, 0, 1, 0, 0]);
    const ws = ccdSolver.createWorkspace(problem, withDefaults()) as CcdWorkspace;
    expect(ccdUpdateCount(problem, ws)).toBe(5);
    for (let k = 0; k < 20; k++) {
      const t = ccdSolver.step(problem, ws, withDefaults());
      expect(t.substeps!.map((s) => s.joint)).toEqual([6, 5, 3, 2, 0]);
      expect(sk.q[1]).toBe(0);
      expect(sk.q[4]).toBe(0);
    }
    // unlocking rebuilds the sweep
    problem.locked.fill(0);
    expect(ccdUpdateCount(problem, ws)).toBe(7);
  });

  it('limits, with the limit-wrap layer (limitWrap): a hinge takes the other way round when that is allowed, else the better end', () => {
    const wrap = withDefaults({ limitWrap: true });
    // one hinge with limits [−π/2, 3π/2] at 0: the target straight "behind" at −170° is reached by +190°
    const chain: ChainDescription = {
      format: 'kinematics-chain/1', name: 'one',
      joints: [{ name: 'a', parent: null, type: 'revolute', origin: { xyz: [0, 0, 0], rpy: [0, 0, 0] }, axis: [0, 0, 1], limits: [[-Math.PI / 2, 1.5 * Math.PI]] }],
      effectors: [{ name: 'tip', parent: 'a', origin: { xyz: [1, 0, 0], rpy: [0, 0, 0] } }],
    };
    const sk = new Skeleton(chain);
    const goal = (deg: number) => [{ position: [Math.cos((deg * Math.PI) / 180), Math.sin((deg * Math.PI) / 180), 0] }];
    let problem = fromZero(sk, goal(-170));
    let t = ccdSolver.step(problem, ccdSolver.createWorkspace(problem, wrap), wrap);
    expect(t.substeps![0].desired).toBeCloseTo((-170 * Math.PI) / 180, 14);
    expect(t.substeps![0].angle).toBeCloseTo((190 * Math.PI) / 180, 14);
    expect(t.substeps![0].clampedByLimit).toBe(false);
    expect(t.errorAfter).toBeLessThan(1e-14);
    // limits [−π/4, π/4]: target at −150° is nearer the −π/4 end than the +π/4 one
    chain.joints[0].limits = [[-Math.PI / 4, Math.PI / 4]];
    const sk2 = new Skeleton(chain);
    problem = fromZero(sk2, goal(-150));
    t = ccdSolver.step(problem, ccdSolver.createWorkspace(problem, wrap), wrap);
    expect(t.substeps![0].clampedByLimit).toBe(true);
    expect(sk2.q[0]).toBe(-Math.PI / 4);
  });

  it('a sweep costs one forward kinematics (it is O(n): the sweep keeps the effector up to date itself)', () => {
    for (const name of ['snake100', 'humanoid', 'joint-gallery', 'spatial7', 'planar4', 'puma560']) {
      const sk = new Skeleton(loadChain(name));
      const goals = sk.effectorNames.map((_, k) => ({ effector: k, position: [0.3, 0.2 + 0.1 * k, 0.4] }));
      const problem = fromZero(sk, goals);
      const ws = ccdSolver.createWorkspace(problem, withDefaults());
      const forward = vi.spyOn(sk, 'forward');
      let saddles = 0;
      for (let k = 0; k < 5; k++) if (ccdSolver.step(problem, ws, withDefaults()).saddle) saddles++;
      expect(saddles, name).toBe(0);
      expect(forward, name).toHaveBeenCalledTimes(5);
      forward.mockRestore();
    }
  });

  it('each sub-step records its pivot, the effector before it and the world axis; the sub-steps chain up', () => {
    const sk = new Skeleton(loadChain('spatial7'));
    sk.setQ([0.3, -0.2, 0.5, 0.4, -0.3, 0.2, 0.1]);
    const problem = makeProblem(sk, [{ position: [0.4, 0.8, 0.5] }]);
    const frames = Float64Array.from(sk.jointFrame);
    const opts = withDefaults({ ccdLookahead: false });
    const t = ccdSolver.step(problem, ccdSolver.createWorkspace(problem, opts), opts);
    const subs = t.substeps!;
    expect(subs.map((s) => s.joint)).toEqual([6, 5, 4, 3, 2, 1, 0]);
    for (let u = 0; u < subs.length; u++) {
      const s = subs[u], f = 16 * s.joint;
      // the pivot is the joint's origin from the frames before the sweep (its ancestors had not moved yet)
      for (let r = 0; r < 3; r++) expect(s.pivot[r]).toBe(frames[f + 12 + r]);
      expect(Math.hypot(...s.axis)).toBeCloseTo(1, 14);
      expect(s.target).toEqual([0.4, 0.8, 0.5]);
      if (u > 0) {
        // the effector before this sub-step is where the previous one left it: rotated about its pivot
        const p = subs[u - 1];
        const rx = p.effector[0] - p.pivot[0], ry = p.effector[1] - p.pivot[1], rz = p.effector[2] - p.pivot[2];
        const [ax, ay, az] = p.axis, c = Math.cos(p.angle), sn = Math.sin(p.angle), dot = ax * rx + ay * ry + az * rz;
        const moved = [
          p.pivot[0] + rx * c + (ay * rz - az * ry) * sn + ax * dot * (1 - c),
          p.pivot[1] + ry * c + (az * rx - ax * rz) * sn + ay * dot * (1 - c),
          p.pivot[2] + rz * c + (ax * ry - ay * rx) * sn + az * dot * (1 - c),
        ];
        for (let r = 0; r < 3; r++) expect(s.effector[r]).toBeCloseTo(moved[r], 13);
      }
    }
  });

  it('a partial sweep with every update is the whole sweep, bit for bit; shorter ones stop where they should', () => {
    for (const name of ['spatial7', 'joint-gallery', 'humanoid']) {
      const sk = new Skeleton(loadChain(name));
      const goals = sk.effectorNames.map((_, k) => ({ effector: k, position: [0.35, 0.25 - 0.1 * k, 0.45] }));
      const problem = fromZero(sk, goals);
      const ws = ccdSolver.createWorkspace(problem, withDefaults()) as CcdWorkspace;
      const n = ccdUpdateCount(problem, ws);
      for (let k = 0; k < 3; k++) {
        const start = Float64Array.from(sk.q);
        const full = ccdSolver.step(problem, ws, withDefaults());
        const qFull = Float64Array.from(sk.q), subsFull = full.substeps!.map((s) => ({ ...s, pivot: [...s.pivot], effector: [...s.effector] }));
        sk.setQ(start);
        const partial = ccdPartialSweep(problem, ws, withDefaults(), n);
        expect(Array.from(sk.q)).toEqual(Array.from(qFull));
        expect(partial.substeps!.map((s) => s.angle)).toEqual(subsFull.map((s) => s.angle));
        expect(partial.substeps!.map((s) => s.effector)).toEqual(subsFull.map((s) => s.effector));
        // the first m updates only: the joints after them have not moved
        const m = Math.floor(n / 2);
        sk.setQ(start);
        const half = ccdPartialSweep(problem, ws, withDefaults(), m);
        expect(half.substeps!.length).toBe(m);
        const moved = new Set(half.substeps!.map((s) => s.joint));
        for (let i = 0; i < sk.jointCount; i++) {
          if (moved.has(i)) continue;
          for (let d = 0; d < sk.jointDof[i]; d++) expect(sk.q[sk.qOffset[i] + d]).toBe(start[sk.qOffset[i] + d]);
        }
        // and the rest of the sweep from there (from = m) ends where the whole sweep does, to rounding
        const rest = ccdPartialSweep(problem, ws, withDefaults(), n, m);
        expect(rest.substeps!.length).toBe(n - m);
        for (let v = 0; v < sk.dof; v++) expect(sk.q[v]).toBeCloseTo(qFull[v], 9);
        sk.setQ(qFull);
      }
    }
  });
});

// ─────────────────────────────────────────────────────────────────────────────────────────────
// Obstacles
// ─────────────────────────────────────────────────────────────────────────────────────────────

/** The smallest distance from the sphere's centre to any link segment (joint origins, then the effector), minus its radius. */
function clearance(sk: Skeleton, o: Obstacle): number {
  const pts: number[][] = [];
  for (let i = 0; i < sk.jointCount; i++) pts.push([sk.jointFrame[16 * i + 12], sk.jointFrame[16 * i + 13], sk.jointFrame[16 * i + 14]]);
  pts.push([sk.effectorFrame[12], sk.effectorFrame[13], sk.effectorFrame[14]]);
  let best = Infinity;
  for (let k = 0; k + 1 < pts.length; k++) {
    const a = pts[k], b = pts[k + 1], u = b.map((x, i) => x - a[i]), uu = u[0] ** 2 + u[1] ** 2 + u[2] ** 2;
    const tau = Math.min(1, Math.max(0, ((o.center[0] - a[0]) * u[0] + (o.center[1] - a[1]) * u[1] + (o.center[2] - a[2]) * u[2]) / uu));
    best = Math.min(best, Math.hypot(a[0] + tau * u[0] - o.center[0], a[1] + tau * u[1] - o.center[1], a[2] + tau * u[2] - o.center[2]));
  }
  return best - o.radius;
}

describe('obstacles', () => {
  it('with the obstacle-avoidance layer, links never pass through a sphere in the way; the turns cut back are flagged', () => {
    const avoid = withDefaults({ obstacleAvoidance: true });
    for (const name of ['planar3', 'planar10', 'spatial7']) {
      const sk = new Skeleton(loadChain(name));
      const reach = sk.reachUpperBound();
      const obstacle: Obstacle = { center: [0.45 * reach, 0.3 * reach, 0], radius: 0.12 * reach };
      const problem = fromZero(sk, [{ position: [0.3 * reach, 0.6 * reach, 0] }], [obstacle]);
      expect(clearance(sk, obstacle)).toBeGreaterThan(0);
      const ws = ccdSolver.createWorkspace(problem, avoid);
      let cut = 0;
      for (let k = 0; k < 40; k++) {
        const t = ccdSolver.step(problem, ws, avoid);
        cut += t.substeps!.filter((s) => s.clampedByObstacle).length;
        expect(clearance(sk, obstacle)).toBeGreaterThan(-1e-9);
      }
      expect(cut).toBeGreaterThan(0);
    }
  });
});

// ─────────────────────────────────────────────────────────────────────────────────────────────
// Other joints and trees
// ─────────────────────────────────────────────────────────────────────────────────────────────

describe('every joint type, and trees', () => {
  it('the joint gallery (revolute, prismatic, cylindrical, screw, planar, spherical) reaches poses it can reach', () => {
    const sk = new Skeleton(loadChain('joint-gallery'));
    const random = mulberry32(11);
    let converged = 0;
    for (let c = 0; c < 20; c++) {
      for (let v = 0; v < sk.dof; v++) sk.q[v] = sk.lower[v] + (sk.upper[v] - sk.lower[v]) * random();
      sk.forward();
      const target = sk.effectorPosition(0, [0, 0, 0]) as number[];
      const problem = fromZero(sk, [{ position: target }]);
      const r = solve(problem, ccdSolver, {});
      expect(withinLimits(sk)).toBe(true);
      if (r.status === 'converged') converged++;
    }
    expect(converged).toBeGreaterThanOrEqual(19);
  });

  it('the humanoid with five goals: the summed error never grows from one sweep to the next', () => {
    const sk = new Skeleton(loadChain('humanoid'));
    const random = mulberry32(5);
    for (let c = 0; c < 10; c++) {
      for (let v = 0; v < sk.dof; v++) sk.q[v] = Math.max(sk.lower[v], -1) + (Math.min(sk.upper[v], 1) - Math.max(sk.lower[v], -1)) * random();
      sk.forward();
      const goals = sk.effectorNames.map((_, k) => ({ effector: k, position: sk.effectorPosition(k, [0, 0, 0]) as number[] }));
      const problem = fromZero(sk, goals);
      const sum = () => problem.goals.reduce((s, g) => s + positionError(sk, g) ** 2, 0);
      const ws = ccdSolver.createWorkspace(problem, withDefaults());
      const first = sum();
      let previous = first;
      for (let k = 0; k < 60; k++) {
        ccdSolver.step(problem, ws, withDefaults());
        expect(sum()).toBeLessThanOrEqual(previous * (1 + 1e-9) + 1e-15);
        previous = sum();
      }
      expect(previous).toBeLessThan(0.05 * first);
    }
  });
});

// ─────────────────────────────────────────────────────────────────────────────────────────────
// Properties on random chains
// ─────────────────────────────────────────────────────────────────────────────────────────────

const vec3 = fc.tuple(fc.double({ min: -3, max: 3, noNaN: true }), fc.double({ min: -3, max: 3, noNaN: true }), fc.double({ min: -3, max: 3, noNaN: true }));
const arbCase = (types?: JointType[]) => arbChain({ maxJoints: 7, limits: true, types }).chain((chain) => {
  const sk = new Skeleton(chain);
  return fc.record({
    chain: fc.constant(chain),
    q: arbQ(sk.dof, 2),
    targets: fc.array(vec3, { minLength: sk.effectorCount, maxLength: sk.effectorCount }),
    locked: fc.array(fc.constantFrom(0, 0, 0, 1), { minLength: sk.dof, maxLength: sk.dof }),
    // both variants; over the enhanced one the look-ahead on or off
    options: fc.record({ variant: fc.constantFrom('lecture' as const, 'enhanced' as const), damping: fc.constantFrom(Infinity, 0.3), overshoot: fc.constantFrom(1, 1.3), ccdLookahead: fc.boolean() })
      .map((o) => (o.variant === 'lecture' ? { variant: o.variant, damping: o.damping, overshoot: o.overshoot } : o)),
  });
});

function build(s: { chain: ChainDescription; q: number[]; targets: [number, number, number][]; locked: number[] }, goalCount = s.targets.length): IkProblem {
  const sk = new Skeleton(s.chain);
  sk.setQ(s.q);
  sk.clampToLimits();
  sk.forward();
  return makeProblem(sk, s.targets.slice(0, goalCount).map((position, k) => ({ effector: k, position })), [], s.locked);
}

describe('properties on random chains with limits', () => {
  it('no NaN or Infinity, limits hold after every step, locked variables never move', () => {
    fc.assert(fc.property(arbCase(), (s) => {
      const problem = build(s);
      const sk = problem.skeleton;
      const start = Float64Array.from(sk.q);
      const opts = withDefaults(s.options as Partial<SolverOptions>);
      const ws = ccdSolver.createWorkspace(problem, opts);
      for (let k = 0; k < 15; k++) {
        const t = ccdSolver.step(problem, ws, opts);
        expect(allFinite(sk.q)).toBe(true);
        expect(withinLimits(sk)).toBe(true);
        expect(Number.isFinite(t.errorAfter) && Number.isFinite(t.orientationErrorAfter)).toBe(true);
        for (const x of t.substeps!) expect(allFinite([...x.pivot, ...x.effector, ...x.axis, x.angle, x.desired])).toBe(true);
        for (let v = 0; v < sk.dof; v++) if (s.locked[v]) expect(sk.q[v]).toBe(start[v]);
      }
    }), { numRuns: 150 });
  });

  it('the error never grows for one goal (revolute, prismatic, cylindrical, planar joints)', () => {
    fc.assert(fc.property(arbCase(['revolute', 'prismatic', 'cylindrical', 'planar', 'fixed']), (s) => {
      const problem = build(s, 1);
      const opts = withDefaults({ ...s.options, overshoot: 1 } as Partial<SolverOptions>);
      const ws = ccdSolver.createWorkspace(problem, opts);
      for (let k = 0; k < 10; k++) {
        const t = ccdSolver.step(problem, ws, opts);
        expect(t.errorAfter).toBeLessThanOrEqual(t.errorBefore * (1 + 1e-12) + 1e-12);
      }
    }), { numRuns: 150 });
  });

  it('deterministic bit for bit; history replays every iteration exactly; a full partial sweep is the step', () => {
    fc.assert(fc.property(arbCase(), (s) => {
      const opts = withDefaults({ ...s.options, maxIterations: 12, stallIterations: 1000 } as Partial<SolverOptions>);
      const { problem, history } = recordTwiceAlike(() => build(s), ccdSolver, opts);
      const ws = ccdSolver.createWorkspace(problem, opts) as CcdWorkspace;
      for (let i = 0; i + 1 < history.length; i++) {
        history.restore(problem.skeleton, i);
        const t = ccdSolver.step(problem, ws, opts);
        expect(Array.from(problem.skeleton.q)).toEqual(Array.from(history.entries[i + 1].q));
        expect(t.substeps!.map((x) => x.angle)).toEqual(history.entries[i + 1].trace!.substeps!.map((x) => x.angle));
        history.restore(problem.skeleton, i);
        ccdPartialSweep(problem, ws, opts, ccdUpdateCount(problem, ws));
        expect(Array.from(problem.skeleton.q)).toEqual(Array.from(history.entries[i + 1].q));
      }
    }), { numRuns: 40 });
  });
});
