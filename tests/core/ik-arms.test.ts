/**
 * The real six- and seven-joint arms (puma560, panda, ur5) on full 6-D poses, to 1e-5 m and 1e-5 rad,
 * with random restarts (issue 3: "≥ 99.9 % with restarts"). The poses are this file's own: forward
 * kinematics of configurations drawn uniformly within the joint limits (seeded), so every one is
 * reachable. Checked here: success counts (the benchmark measures the times), that the result is
 * really at the pose (three.js math, not the solvers' own error code), determinism of the restarts,
 * how the restarts' starts are drawn, and SDLS's iteration counts on poses.
 */
import { describe, expect, it } from 'vitest';
import { Matrix4, Quaternion } from 'three';
import { Skeleton } from '../../src/core/chain/skeleton';
import { makeProblem } from '../../src/core/ik/goals';
import { mulberry32, randomConfiguration, RESTART_CANDIDATES, solve, withDefaults } from '../../src/core/ik/solve';
import type { IkProblem, Solver, StepTrace } from '../../src/core/ik/types';
import { dlsSolver } from '../../src/core/ik/dls';
import { sdlsSolver } from '../../src/core/ik/sdls';
import { pseudoInverseSolver } from '../../src/core/ik/pseudoInverse';
import { loadChain } from '../helpers/chains';

const ARMS = ['puma560', 'panda', 'ur5'];
const TOL = 1e-5;
/** The enhanced variant (every layer on; the measured rates below are its), with 20 restarts. */
const POSE = withDefaults({ variant: 'enhanced', tolerance: TOL, orientationTolerance: TOL, restarts: 20, seed: 1 });

interface Pose { position: number[]; rotation: number[] }

/** `count` poses of the arm: FK of q uniform within the limits (all the arms' joints have both limits). */
function randomPoses(sk: Skeleton, count: number, seed: number): Pose[] {
  const random = mulberry32(seed);
  return Array.from({ length: count }, () => {
    for (let v = 0; v < sk.dof; v++) sk.q[v] = sk.lower[v] + (sk.upper[v] - sk.lower[v]) * random();
    sk.forward();
    const f = sk.effectorFrame;
    return { position: [f[12], f[13], f[14]], rotation: [f[0], f[4], f[8], f[1], f[5], f[9], f[2], f[6], f[10]] };
  });
}

/** The effector's distance and angle (three.js quaternions) from the pose, at the skeleton's q. */
function poseError(sk: Skeleton, pose: Pose): { distance: number; angle: number } {
  const f = sk.effectorFrame;
  const distance = Math.hypot(f[12] - pose.position[0], f[13] - pose.position[1], f[14] - pose.position[2]);
  const r = pose.rotation;
  const target = new Quaternion().setFromRotationMatrix(new Matrix4().set(r[0], r[1], r[2], 0, r[3], r[4], r[5], 0, r[6], r[7], r[8], 0, 0, 0, 0, 1));
  const actual = new Quaternion().setFromRotationMatrix(new Matrix4().fromArray(Array.from(f.subarray(0, 16))));
  return { distance, angle: target.angleTo(actual) };
}

function withinLimits(sk: Skeleton, q: ArrayLike<number>): boolean {
  for (let v = 0; v < sk.dof; v++) if (!(q[v] >= sk.lower[v] && q[v] <= sk.upper[v])) return false;
  return true;
}

/** Solves each pose from the all-zero start (as the benchmark does); counts steps over all attempts. */
function solveAll(sk: Skeleton, poses: Pose[], solver: Solver) {
  return poses.map((pose) => {
    sk.q.fill(0);
    sk.forward();
    const problem = makeProblem(sk, [{ position: pose.position, rotation: pose.rotation }]);
    let steps = 0;
    const result = solve(problem, solver, POSE, { onStep: () => { steps++; } });
    sk.setQ(result.q);
    const { distance, angle } = poseError(sk, pose);
    const ok = result.status === 'converged' && distance <= TOL && angle <= TOL * (1 + 1e-9);
    expect(result.q.every(Number.isFinite)).toBe(true);
    expect(withinLimits(sk, result.q)).toBe(true);
    return { ok, steps, result };
  });
}

function median(a: number[]): number {
  const s = [...a].sort((x, y) => x - y);
  return s.length % 2 ? s[(s.length - 1) / 2] : 0.5 * (s[s.length / 2 - 1] + s[s.length / 2]);
}

describe('full 6-D poses of the real arms with 20 restarts (enhanced)', () => {
  const PER_ARM = 40;
  // measured with 600 such poses per arm (seed 4242): DLS 99.7 / 100 / 100 %, SDLS 99.7 / 99.8 / 100 %
  // (puma560 / panda / ur5; puma560 fails where joints sit near their limits: 2 of these 40),
  // pseudo-inverse 91–96 %
  for (const [solver, least] of [[dlsSolver, 0.98], [sdlsSolver, 0.98], [pseudoInverseSolver, 0.85]] as const) {
    it(`${solver.name} reaches at least ${least * 100} % of ${3 * PER_ARM} random poses, checked with three.js`, () => {
      let ok = 0, total = 0;
      for (const [k, name] of ARMS.entries()) {
        const sk = new Skeleton(loadChain(name));
        for (const r of solveAll(sk, randomPoses(sk, PER_ARM, 2026 + k), solver)) { total++; if (r.ok) ok++; }
      }
      expect(ok).toBeGreaterThanOrEqual(Math.ceil(least * total));
    });
  }

  it('SDLS needs few iterations on poses (its clamps compare lengths with lengths, angles with angles)', () => {
    // Before (orientation rows counted as one more position-like block in Nᵢ and Mᵢ) the median
    // was 40 / 90 / 50 steps a solve on these arms; now 15 / 29 / 20 (600 poses each). Steps, not time.
    for (const [k, name] of ARMS.entries()) {
      const sk = new Skeleton(loadChain(name));
      const steps = solveAll(sk, randomPoses(sk, PER_ARM, 7 + k), sdlsSolver).map((r) => r.steps);
      expect(median(steps), name).toBeLessThanOrEqual(35);
    }
  });
});

describe('restarts', () => {
  it('are deterministic: the same seed gives the same result bit for bit, another seed other starts', () => {
    const sk = new Skeleton(loadChain('puma560'));
    // poses that need restarts from the zero start
    const poses = randomPoses(sk, 30, 11);
    let compared = 0, differed = 0;
    for (const pose of poses) {
      const run = (seed: number) => {
        sk.q.fill(0);
        sk.forward();
        const trail: number[] = [];
        const problem = makeProblem(sk, [{ position: pose.position, rotation: pose.rotation }]);
        const r = solve(problem, dlsSolver, { ...POSE, seed }, { onStep: (t: StepTrace) => { trail.push(t.errorAfter, t.orientationErrorAfter); } });
        return { q: Array.from(r.q), r: [r.iterations, r.status, r.positionError, r.orientationError, r.restartsUsed], trail };
      };
      const a = run(1), b = run(1);
      expect(b).toEqual(a);
      if ((a.r[4] as number) > 0) {
        compared++;
        const c = run(2);
        if (JSON.stringify(c.trail) !== JSON.stringify(a.trail)) differed++;
      }
    }
    expect(compared).toBeGreaterThan(3);
    expect(differed).toBe(compared);
  });

  /** A solver that never moves: solve() then runs every restart, and its first step sees each start. */
  function recordingSolver(starts: number[][]): Solver {
    return {
      name: 'dls',
      options: [],
      createWorkspace: () => ({}),
      step(problem: IkProblem) {
        starts.push(Array.from(problem.skeleton.q));
        return { solver: 'dls', errorBefore: 1, errorAfter: 1, orientationErrorAfter: 1 } as unknown as StepTrace;
      },
    };
  }

  it('start within the whole range of each joint, also beyond ±π (puma560 shoulder: −0.79…3.93 rad)', () => {
    const sk = new Skeleton(loadChain('puma560'));
    const problem = makeProblem(sk, [{ position: [0, 0, 0] }]);
    const random = mulberry32(3);
    let above = 0;
    for (let k = 0; k < 400; k++) {
      randomConfiguration(problem, random);
      expect(withinLimits(sk, sk.q)).toBe(true);
      if (sk.q[1] > Math.PI) above++;
    }
    // (3.93 − π) / 4.71 ≈ 17 % of the draws; ±π sampling gave none
    expect(above).toBeGreaterThan(40);
  });

  it('are spread out: each start is farther from the earlier ones than plain uniform draws', () => {
    const sk = new Skeleton(loadChain('ur5'));
    const problem = makeProblem(sk, [{ position: [5, 5, 5] }]);
    const starts: number[][] = [];
    sk.q.fill(0);
    sk.forward();
    // stalls after 1 step (stallIterations 1), so each attempt records its start once
    solve(problem, recordingSolver(starts), { restarts: 30, maxIterations: 1, seed: 9 });
    const spread = (points: number[][]) => {
      // mean distance (as fractions of each joint's range) from each start to its nearest earlier one
      let sum = 0;
      for (let i = 2; i < points.length; i++) {
        let nearest = Infinity;
        for (let j = 1; j < i; j++) nearest = Math.min(nearest, Math.hypot(...points[i].map((x, v) => (x - points[j][v]) / (sk.upper[v] - sk.lower[v]))));
        sum += nearest;
      }
      return sum / (points.length - 2);
    };
    expect(starts.length).toBe(31);
    const random = mulberry32(9);
    const uniform = [new Array(sk.dof).fill(0)];
    for (let k = 0; k < 30; k++) { randomConfiguration(problem, random); uniform.push(Array.from(sk.q)); }
    expect(RESTART_CANDIDATES).toBeGreaterThan(1);
    expect(spread(starts)).toBeGreaterThan(1.2 * spread(uniform));
    for (const s of starts) expect(withinLimits(sk, s)).toBe(true);
  });
});
