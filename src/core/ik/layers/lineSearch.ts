/**
 * The line-search layer (`lineSearch`) of the Jacobian methods: a step that does not lower the merit
 * Φ (../jacobianCommon.ts merit; ½|e|² for a single unclamped goal) is retried, by default halved (a
 * backtracking line search: Nocedal & Wright, "Numerical Optimization", §3.1; DLS instead raises λ,
 * as Levenberg–Marquardt does; a Newton step raises its μ), up to BACKTRACKS times, and otherwise not
 * taken. Every method here moves along a descent direction of Φ (Δθ·Jᵀe > 0), so a short enough step
 * always lowers it, unless θ is already a stationary point. This is what keeps the chain from flipping
 * from side to side when it stretches toward a target out of reach: there the large residual makes the
 * linear model's step overshoot, which Buss's methods otherwise answer with a large λ or a tight
 * target clamp. Obstacle avoidance (DLS) adds its own check to the same loop.
 */
import { merit, type JacobianWorkspace } from '../jacobianCommon';
import { applyStepWithinLimits } from './limitWrap';
import { clampStep } from './stepClamp';
import type { IkProblem, SolverOptions } from '../types';

/** How many times a step that did not lower the error is retried (by default: halved) before it is dropped. */
export const BACKTRACKS = 5;

/** Relative to the chain's reach: errors this small are rounding, and the step is skipped. */
export const ROUNDING_FLOOR = 1e-14;

/** An extra acceptance test for a step (after forward kinematics), e.g. DLS's obstacle check. */
export type StepCheck = (problem: IkProblem, ws: JacobianWorkspace) => boolean;

/**
 * What to do when a step is rejected: write a new (shorter or more damped) Δθ into ws.dq and return
 * the factor for the trace's stepScale. `attempt` counts the rejections so far (1, 2, …).
 */
export type StepRetry = (problem: IkProblem, ws: JacobianWorkspace, options: SolverOptions, attempt: number) => number;

/** The default retry: halve Δθ. */
export function halveStep(_problem: IkProblem, ws: JacobianWorkspace): number {
  for (let v = 0; v < ws.n; v++) ws.dq[v] *= 0.5;
  return 0.5;
}

/**
 * Applies ws.dq from ws.qBefore (within the limits, ./limitWrap.ts), runs forward kinematics and the
 * merit. Without the line search and without a check, that is the step. Otherwise it is kept only if
 * it lowered the merit (with the line search) and passes `check`; else q goes back to ws.qBefore and
 * `retry` gives a new Δθ, up to BACKTRACKS times. Returns whether a step was taken; ws.stepFactor
 * ends as the product of the step clamp's and the retries' factors. The trace's layers record the
 * rejections and the error after the first try.
 */
export function tryStep(problem: IkProblem, ws: JacobianWorkspace, options: SolverOptions, check: StepCheck | null, retry: StepRetry): boolean {
  const sk = problem.skeleton, layers = ws.trace.layers!;
  const tries = options.lineSearch || check !== null;
  let scale = ws.stepFactor;
  for (let k = 1; ; k++) {
    layers.wrapped = applyStepWithinLimits(sk, ws.dq, ws.activeWraps);
    sk.forward();
    merit(problem, ws);
    if (!tries || ((!options.lineSearch || ws.meritAfter < ws.meritBefore) && (check === null || check(problem, ws)))) { ws.stepFactor = scale; return true; }
    if (k === 1) layers.firstError = ws.trace.errorAfter;
    layers.rejected = k;
    sk.q.set(ws.qBefore);
    if (k > BACKTRACKS) { ws.stepFactor = scale; return false; }
    scale *= retry(problem, ws, options, k);
    clampStep(ws, options);
    scale *= ws.stepFactor;
  }
}
