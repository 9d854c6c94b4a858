/**
 * The error landscape of the two-link arm (lessons 8 and 9): the squared distance from the tip to the
 * target, E(θ₁, θ₂) = |f(θ) − t|², over the whole torus of joint angles, its critical points, and the
 * path each solver of the core takes across it. Everything is computed by the core: f is the chain's
 * forward kinematics (Skeleton.forward), the paths are the core's solvers stepped one iteration at a
 * time in the lecture variant. No DOM.
 *
 * Critical points (where the gradient −2Jᵀe vanishes): e = 0, the two solutions (minima, one per
 * elbow), or Jᵀe = 0 with e ≠ 0, which for two links needs a singular J (θ₂ = 0 or π: the arm straight
 * or folded) and e along the arm's line (θ₁ pointing at the target or away from it). So four more,
 * each a minimum, a saddle or a maximum: classified by the signs of the Hessian's eigenvalues.
 */
import type { Skeleton } from '../../core/chain/skeleton';
import { makeProblem } from '../../core/ik/goals';
import { withDefaults } from '../../core/ik/solve';
import { twoLinkIK, wrapAngle } from '../../core/ik/analytic';
import { ccdSolver } from '../../core/ik/ccd';
import { jacobianTransposeSolver } from '../../core/ik/jacobianTranspose';
import { dlsSolver } from '../../core/ik/dls';
import type { Solver, SolverOptions } from '../../core/ik/types';

export type Vec2 = [number, number];

/** E(θ) = |f(θ) − t|² (m²), the tip of the first effector, by the core's forward kinematics. */
export function squaredError(sk: Skeleton, theta: readonly number[], target: readonly number[]): number {
  sk.q[0] = theta[0]; sk.q[1] = theta[1];
  sk.forward();
  const dx = sk.effectorFrame[12] - target[0], dy = sk.effectorFrame[13] - target[1], dz = sk.effectorFrame[14] - (target[2] ?? 0);
  return dx * dx + dy * dy + dz * dz;
}

/**
 * E on an N×N grid over θ₁, θ₂ ∈ [−π, π): cell (i, j) is θ₁ = −π + (i + ½)·2π/N, θ₂ = −π + (j + ½)·2π/N,
 * stored at [j·N + i] (row j is one θ₂). Restores the skeleton's q afterwards.
 */
export function errorGrid(sk: Skeleton, target: readonly number[], N: number, out: Float64Array = new Float64Array(N * N)): Float64Array {
  const saved = Float64Array.from(sk.q);
  const h = (2 * Math.PI) / N;
  for (let j = 0; j < N; j++) for (let i = 0; i < N; i++) out[j * N + i] = squaredError(sk, [-Math.PI + (i + 0.5) * h, -Math.PI + (j + 0.5) * h], target);
  sk.setQ(saved);
  return out;
}

type CriticalKind = 'minimum' | 'saddle' | 'maximum';
export interface CriticalPoint { theta: Vec2; kind: CriticalKind; error: number; what: string }

/** The Hessian of E at θ by central differences of E (the core's FK), h = 1e-4 rad; its eigenvalues. */
export function hessianEigenvalues(sk: Skeleton, theta: Vec2, target: readonly number[], h = 1e-4): [number, number] {
  const E = (a: number, b: number) => squaredError(sk, [theta[0] + a, theta[1] + b], target);
  const e0 = E(0, 0);
  const h11 = (E(h, 0) - 2 * e0 + E(-h, 0)) / (h * h);
  const h22 = (E(0, h) - 2 * e0 + E(0, -h)) / (h * h);
  const h12 = (E(h, h) - E(h, -h) - E(-h, h) + E(-h, -h)) / (4 * h * h);
  const mean = (h11 + h22) / 2, d = Math.sqrt(((h11 - h22) / 2) ** 2 + h12 * h12);
  return [mean - d, mean + d];
}

/**
 * The landscape's critical points for a target in the arm's plane: both solutions (or, out of reach,
 * the stretched or folded pose nearest it), and the four poses with the arm straight or folded along
 * the line through the shoulder and the target. Duplicates (the same pose mod 2π) are dropped.
 * The skeleton must be a two-link arm with links l1, l2; its q is restored.
 */
export function criticalPoints(sk: Skeleton, l1: number, l2: number, target: readonly number[]): CriticalPoint[] {
  const saved = Float64Array.from(sk.q);
  const phi = Math.atan2(target[1], target[0]);
  const ik = twoLinkIK(l1, l2, target[0], target[1]);
  const candidates: [Vec2, string][] = [
    [[ik.elbowPositive.theta1, ik.elbowPositive.theta2], ik.reachable ? 'the solution bent counter-clockwise (θ₂ ≥ 0)' : 'the nearest pose'],
    [[ik.elbowNegative.theta1, ik.elbowNegative.theta2], ik.reachable ? 'the solution bent clockwise (θ₂ < 0)' : 'the nearest pose'],
    [[phi, 0], 'straight, pointing at the target'],
    [[phi + Math.PI, 0], 'straight, pointing away from the target'],
    [[phi, Math.PI], 'folded, link 1 pointing at the target'],
    [[phi + Math.PI, Math.PI], 'folded, link 1 pointing away from the target'],
  ];
  const out: CriticalPoint[] = [];
  for (const [theta, what] of candidates) {
    const t: Vec2 = [wrapAngle(theta[0]), wrapAngle(theta[1])];
    if (out.some((c) => Math.abs(wrapAngle(c.theta[0] - t[0])) < 1e-6 && Math.abs(wrapAngle(c.theta[1] - t[1])) < 1e-6)) continue;
    const [lo, hi] = hessianEigenvalues(sk, t, target);
    const scale = Math.max(Math.abs(lo), Math.abs(hi), 1e-12);
    // a zero eigenvalue (a degenerate point: l1 = l2 with the target at the shoulder) counts as a minimum when E is 0 there
    const error = squaredError(sk, t, target);
    const kind: CriticalKind = lo > 1e-6 * scale || error < 1e-18 ? 'minimum' : hi < -1e-6 * scale ? 'maximum' : lo < 0 && hi > 0 ? 'saddle' : 'minimum';
    out.push({ theta: t, kind, error, what });
  }
  sk.setQ(saved);
  return out;
}

export type PathSolver = 'ccd' | 'jacobian-transpose' | 'dls';

const PATH_SOLVERS: Record<PathSolver, Solver> = { ccd: ccdSolver, 'jacobian-transpose': jacobianTransposeSolver, dls: dlsSolver };

/**
 * The path a solver takes from θ₀ towards the target, in joint space: the start, then the pose after
 * every step, `iterations` iterations of the core's solver in the lecture variant (options on top of
 * it, e.g. { lambda: 0.3 }). CCD also records the pose after each joint update (the tip joint θ₂
 * first, then θ₁), so its path is made of axis-parallel segments. The angles are not wrapped (the
 * path is continuous); the skeleton's q is restored.
 */
export function solverPath(sk: Skeleton, solver: PathSolver, start: Vec2, target: readonly number[], iterations: number, extra: Partial<SolverOptions> = {}): Vec2[] {
  const saved = Float64Array.from(sk.q);
  sk.q[0] = start[0]; sk.q[1] = start[1];
  sk.forward();
  const problem = makeProblem(sk, [{ position: [target[0], target[1], target[2] ?? 0] }]);
  const options = withDefaults(extra);
  const s = PATH_SOLVERS[solver];
  const ws = s.createWorkspace(problem, options);
  const path: Vec2[] = [[start[0], start[1]]];
  for (let k = 0; k < iterations; k++) {
    const before: Vec2 = [sk.q[0], sk.q[1]];
    const trace = s.step(problem, ws, options);
    if (solver === 'ccd' && trace.substeps) {
      // the joint updates in the order applied: each changes one variable by its `angle`
      const at: Vec2 = [before[0], before[1]];
      for (const sub of trace.substeps) {
        at[sk.qOffset[sub.joint]] += sub.angle;
        path.push([at[0], at[1]]);
      }
    } else path.push([sk.q[0], sk.q[1]]);
  }
  sk.setQ(saved);
  return path;
}

/** The points of a path wrapped to (−π, π]², split into pieces wherever it crosses the edge of the map. */
export function wrappedPieces(path: readonly Vec2[]): Vec2[][] {
  const pieces: Vec2[][] = [];
  let piece: Vec2[] = [];
  let last: Vec2 | null = null;
  for (const p of path) {
    const w: Vec2 = [wrapAngle(p[0]), wrapAngle(p[1])];
    if (last && (Math.abs(w[0] - last[0]) > Math.PI || Math.abs(w[1] - last[1]) > Math.PI)) { pieces.push(piece); piece = []; }
    piece.push(w);
    last = w;
  }
  if (piece.length) pieces.push(piece);
  return pieces;
}

/** Length of a path in joint space (radians), against the straight line from its start to its end. */
export function pathStretch(path: readonly Vec2[]): { length: number; chord: number } {
  let length = 0;
  for (let k = 1; k < path.length; k++) length += Math.hypot(path[k][0] - path[k - 1][0], path[k][1] - path[k - 1][1]);
  const a = path[0], b = path[path.length - 1];
  return { length, chord: Math.hypot(b[0] - a[0], b[1] - a[1]) };
}
