/**
 * The shared shape of every IK solver (one file each in this folder): a `step` that advances the
 * skeleton's joint variables by one iteration and returns a trace of what it did, so the playground
 * can draw it and step through it, and a common `solve` loop (./solve.ts) over `step`.
 *
 * Allocation: a solver preallocates everything in `createWorkspace` (per chain, never per frame);
 * `step` writes into that workspace and returns a trace object owned by the workspace, overwritten by
 * the next step. Whoever wants to keep a trace copies it (./history.ts does).
 */
import type { Skeleton } from '../chain/skeleton';
import type { AnalyticDetail } from './analytic';

export type SolverName = 'analytic' | 'ccd' | 'jacobian-transpose' | 'pseudo-inverse' | 'dls' | 'sdls' | 'fabrik';
export const SOLVER_NAMES: readonly SolverName[] = ['analytic', 'ccd', 'jacobian-transpose', 'pseudo-inverse', 'dls', 'sdls', 'fabrik'];

/** A goal for one effector: a position (metres, world frame) and optionally an orientation. */
export interface Goal {
  effector: number;
  /** world position, 3 numbers */
  position: Float64Array;
  /** world rotation, 3×3 row-major (9 numbers), or null for a position-only goal */
  rotation: Float64Array | null;
  /** weights on the position and orientation rows (default 1 each) */
  positionWeight: number;
  orientationWeight: number;
}

/** A sphere that links must not pass through (lecture: "dealing with obstacles"). */
export interface Obstacle { center: [number, number, number]; radius: number }

export interface IkProblem {
  skeleton: Skeleton;
  goals: Goal[];
  obstacles: Obstacle[];
  /** locked[v] = 1 freezes variable v (the lecture's "restricting DoF") */
  locked: Uint8Array;
}

/** Every option of every solver, with defaults in DEFAULT_OPTIONS; each solver lists which it reads. */
export interface SolverOptions {
  /** iteration cap of solve() */
  maxIterations: number;
  /** convergence: every goal within this distance, metres */
  tolerance: number;
  /** convergence for pose goals: every orientation within this angle, radians */
  orientationTolerance: number;
  /** stall: this many iterations in a row with relative improvement below stallThreshold */
  stallIterations: number;
  stallThreshold: number;
  /** random restarts for pose goals (solve() only): extra starts within limits, spread out (best-candidate sampling, solve.ts RestartPoints) */
  restarts: number;
  /** seed of the restarts' random numbers (deterministic) */
  seed: number;
  /** CCD: maximum turn per joint per step, radians (the lecture's "damping"); Infinity = none */
  damping: number;
  /** CCD: factor on each joint's turn (the lecture's "overshooting"); 1 = none */
  overshoot: number;
  /**
   * CCD: each hinge turns so that the effector ends closest after the next joint's (its parent's) turn
   * too, a one-joint look-ahead (./ccd.ts). Absent: on for chains of up to 32 variables (ccd.ts,
   * LOOKAHEAD_MAX_VARIABLES); true: always; false: the lecture's plain rule. With one goal beyond
   * reach, CCD sweeps root to tip instead (not with false).
   */
  ccdLookahead?: boolean;
  /** Jacobian transpose: 'optimal' uses Buss's α = ⟨e, JJᵀe⟩/⟨JJᵀe, JJᵀe⟩; 'fixed' uses `alpha` */
  alphaMode: 'optimal' | 'fixed';
  alpha: number;
  /** Jacobian methods: clamp on the largest joint change per iteration, radians (or metres) */
  maxStep: number;
  /** pseudo-inverse: singular values below cutoff·σ_max are treated as zero (Buss: 0.01) */
  cutoff: number;
  /** damped least squares: the damping factor (see dls.ts: λ = lambda·|e| in the adaptive mode, lambda·reach when fixed) */
  lambda: number;
  /**
   * damped least squares: how `lambda` sets the damping (./dls.ts). Absent means 'adaptive'.
   * 'fixed': λ·L throughout, L the chain's reach in metres (Buss's constant damping, relative to the
   * chain's size); 'adaptive': λ·|e|, |e| the current error's length (Chan & Lawrence's error-damped
   * pseudo-inverse: strong far away, vanishing at the solution, so the last digits come quickly).
   */
  dampingMode?: 'adaptive' | 'fixed';
  /** DLS/SDLS/transpose: clamp on the error vector's length per iteration (Buss's target clamping), metres; Infinity = none */
  clampDistance: number;
  /** SDLS: the largest joint change γ_max, radians (Buss & Kim: π/4) */
  gammaMax: number;
  /** analytic two-link: which elbow solution, +1 or −1 */
  elbow: 1 | -1;
}

export const DEFAULT_OPTIONS: Readonly<SolverOptions> = {
  maxIterations: 100,
  tolerance: 1e-3,
  orientationTolerance: 1e-3,
  stallIterations: 10,
  stallThreshold: 1e-9,
  restarts: 0,
  seed: 1,
  damping: Infinity,
  overshoot: 1,
  alphaMode: 'optimal',
  alpha: 0.1,
  maxStep: 0.5,
  cutoff: 0.01,
  lambda: 0.3,
  clampDistance: Infinity,
  gammaMax: Math.PI / 4,
  elbow: 1,
};

/** One CCD joint update (lecture: "Cyclic Coordinate Descent"; Lander 1998). */
export interface CcdSubstep {
  /** the joint turned (or slid) */
  joint: number;
  /** world positions: the pivot, the effector before the update, the target */
  pivot: [number, number, number];
  effector: [number, number, number];
  target: [number, number, number];
  /** world axis of the joint, unit */
  axis: [number, number, number];
  /** the change applied: radians for rotations, metres for slides */
  angle: number;
  /** the change the plain CCD rule asked for, before damping, overshoot and limits */
  desired: number;
  clampedByDamping: boolean;
  clampedByLimit: boolean;
  /** the change was cut back so that the links stay out of the obstacles */
  clampedByObstacle?: boolean;
}

/** What one iteration did. Arrays are owned by the solver's workspace unless copied. */
export interface StepTrace {
  solver: SolverName;
  /** largest goal distance before and after the step, metres */
  errorBefore: number;
  errorAfter: number;
  /** largest orientation error after the step, radians (0 for position goals) */
  orientationErrorAfter: number;
  /** CCD: one sub-step per joint update, in the order applied (tip to root) */
  substeps?: CcdSubstep[];
  /** Jacobian methods: J (m×n row-major), e (m), Δθ (n), and the step's scalars */
  jacobian?: {
    m: number; n: number; J: Float64Array; e: Float64Array; dq: Float64Array; alpha?: number; lambda?: number; singularValues?: Float64Array; manipulability?: number;
    /** the factor the step was scaled by (largest joint change clamped to maxStep, obstacle back-off); 1 = none */
    stepScale?: number;
    /** how many variables had a zero column in J this step (locked, or blocked pushing against a limit) */
    blockedCount?: number;
    /** Δθ is a Newton step (H + μI)Δθ = Jᵀe for a target out of reach, not the method's own (./newtonStretch.ts); mu its μ, else 0 */
    newton?: boolean;
    mu?: number;
  };
  /**
   * The iterative solvers: the method's own update made no progress, and the iteration turned the
   * chain along a direction of negative curvature instead, out of a saddle such as the straight start
   * (jacobianCommon.ts escapeSaddle; CCD and FABRIK through leaveSaddleAfter)
   */
  saddle?: boolean;
  /** FABRIK: joint positions (3 per point) after the forward and the backward pass */
  fabrik?: { forward: Float64Array; backward: Float64Array };
  /** analytic two-link: both solutions, the elbow used, reachability (the workspace's record, rewritten every step) */
  analytic?: AnalyticDetail;
}

export interface Solver {
  readonly name: SolverName;
  /** the option keys this solver reads (besides the loop's) */
  readonly options: readonly (keyof SolverOptions)[];
  createWorkspace(problem: IkProblem, options: SolverOptions): unknown;
  /** Advances problem.skeleton.q by one iteration (calls skeleton.forward()); limits hold afterwards. */
  step(problem: IkProblem, workspace: unknown, options: SolverOptions): StepTrace;
}

export type SolveStatus = 'converged' | 'stalled' | 'max-iterations' | 'unreachable';
