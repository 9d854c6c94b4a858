/**
 * Damped least squares, the enhanced variant (lecture: "Levenberg-Marquardt Damped Least Squares";
 * Buss §6; Wampler 1986, Nakamura & Hanafusa 1986). The lecture's rule, Δθ = Jᵀ(JJᵀ + λ²I)⁻¹e with a
 * constant λ, is ./lecture/dls.ts; `dlsSolver` runs it whenever every DLS layer is off. This file
 * adds the layers:
 *
 * - adaptive damping (`adaptiveDamping`, ./layers/adaptiveDamping.ts): λ = factor·|e| instead of the
 *   constant λ, strongly damped far away and the Gauss–Newton step near the target;
 * - the line search (`lineSearch`), which for DLS retries a rejected step with λ raised, as
 *   Levenberg–Marquardt does (raiseDamping below), rather than halving it: a larger λ turns Δθ from
 *   the Gauss–Newton step toward the gradient Jᵀe and shortens it, so some λ always lowers the error,
 *   where merely shortening the Gauss–Newton step fails near a singular pose, whose direction is the
 *   problem;
 * - the Newton stretch out of reach, the limit blocking and wrap, the step and target clamps and the
 *   saddle escape, shared by the four Jacobian methods (./jacobianCommon.ts, ./layers/);
 * - obstacle avoidance (`obstacleAvoidance`), below.
 *
 * The m×m system J Jᵀ + λ² I (m goal rows: small however many joints there are) is symmetric positive
 * definite for λ > 0: Cholesky solves it (../math/linalg.ts choleskySolve).
 *
 * Obstacle avoidance, a null-space task and a check: ./layers/obstacles.ts.
 *
 * One iteration: one Jacobian, J Jᵀ (m×m), one Cholesky solve (or the O(n) Newton elimination),
 * one forward kinematics (plus one solve and one forward kinematics per retry; with obstacles, one
 * point-Jacobian row per link near a sphere).
 */
import { jjt } from '../math/linalg';
import { dlsDeltaWith, lectureDls } from './lecture/dls';
import { setDamping } from './layers/adaptiveDamping';
import { addObstacleTask, deepestPenetration, linkSegments, obstaclesRespected, type ObstacleTaskWorkspace } from './layers/obstacles';
import { lectureJacobianStep } from './lecture/jacobianStep';
import { lectureStepFor } from './registry';
import {
  beginEnhancedStep,
  beginJacobianStep,
  createJacobianWorkspace,
  finishJacobianStep,
  jacobianDirection,
  setManipulabilityFromGram,
  type JacobianStepTrace,
  type JacobianWorkspace,
} from './jacobianCommon';
import type { IkProblem, Solver, SolverOptions } from './types';

interface DlsWorkspace extends JacobianWorkspace, ObstacleTaskWorkspace {
  /** the λ of the step being tried (raised when a step is rejected) */
  lambdaNow: number;
  /** the λ handed to the lecture's formula (lecture/dls.ts dlsDeltaWith), after the floor */
  readonly damping: { lambda: number };
}

/**
 * Δθ = Jᵀ (J Jᵀ + λ² I)⁻¹ e into ws.dq; leaves J Jᵀ in ws.JJt and the Cholesky factor of
 * J Jᵀ + λ² I in ws.factor (for the null-space projection). For the attempt-th retry of a rejected
 * step (raiseDamping), λ is first raised to max(λ, 1e-3·L)·√(2^attempt), into ws.lambdaNow and the trace.
 */
function dlsDirection(ws: DlsWorkspace, attempt = 0): void {
  // (λ from the workspace, not an argument: V8 boxes a double passed to a function it does not inline)
  const { J, e, dq, m, n, JJt, factor } = ws;
  let lambda = ws.lambdaNow;
  // raised here, not in raiseDamping: a function called as rarely as a retry stays unoptimized, and
  // unoptimized code allocates a heap number for every double it computes, loads or stores
  if (attempt > 0) {
    const floor = 1e-3 * ws.reach;
    if (lambda < floor) lambda = floor;
    for (let k = 0; k < attempt; k++) lambda *= Math.SQRT2;
    ws.lambdaNow = lambda;
    ws.trace.jacobian.lambda = lambda;
  }
  // J Jᵀ + λ² I with a floor of 1e-12 · its largest diagonal entry (Σⱼ J²ᵢⱼ), which keeps it
  // numerically positive definite when λ = 0 is asked for (then this is the pseudo-inverse of a
  // full-rank J)
  let diag = 0;
  for (let i = 0; i < m; i++) {
    let d = 0;
    for (let j = 0; j < n; j++) d += J[i * n + j] * J[i * n + j];
    if (d > diag) diag = d;
  }
  if (lambda * lambda < 1e-12 * diag) lambda = Math.sqrt(1e-12 * diag);
  // the lecture's rule (./lecture/dls.ts): Δθ = Jᵀ(J Jᵀ + λ²I)⁻¹e, leaving J Jᵀ in JJt and the factor
  ws.damping.lambda = lambda;
  dlsDeltaWith(dq, J, e, m, n, ws.damping, JJt, factor, ws.rowScratch);
}

/** This step's DLS Δθ into ws.dq, with the damping of the options. */
function direction(_problem: IkProblem, ws: DlsWorkspace, options: SolverOptions): void {
  setDamping(options, ws);
  dlsDirection(ws);
}

/**
 * Levenberg–Marquardt's answer to a rejected step (Nielsen 1999, "Damping parameter in Marquardt's
 * method", IMM-REP-1999-05; Madsen, Nielsen & Tingleff, "Methods for non-linear least squares
 * problems", 2004, §3.2): raise the damping, μ ← μ·ν with μ = λ² and ν = 2, 4, 8, … on the 1st, 2nd,
 * 3rd, … rejection, and solve again. A larger λ turns Δθ from the Gauss–Newton step toward the
 * gradient Jᵀe and shortens it, so some λ always lowers the error; merely shortening the
 * Gauss–Newton step (halving) fails near a singularity, where its direction is the problem.
 */
function raiseDamping(problem: IkProblem, workspace: JacobianWorkspace, options: SolverOptions, attempt: number): number {
  const ws = workspace as DlsWorkspace;
  // μ·2^attempt, i.e. λ·√(2^attempt), from at least 1e-3·L, so that a λ of 0 (or a tiny adaptive
  // one) grows; dlsDirection raises λ and sets the trace's
  dlsDirection(ws, attempt);
  if (options.obstacleAvoidance && problem.obstacles.length > 0) addObstacleTask(problem, ws);
  return 1;
}

export const dlsSolver: Solver = {
  name: 'dls',
  options: ['lambda', 'adaptiveDamping', 'lineSearch', 'newtonStretch', 'saddleEscape', 'limitBlocking', 'limitWrap', 'maxStep', 'clampDistance', 'obstacleAvoidance'],
  createWorkspace(problem: IkProblem): DlsWorkspace {
    const base = createJacobianWorkspace(problem, 'dls', { svd: false, scalar: 'lambda' });
    const n = base.n;
    // Object.assign, not a spread: copying the workspace's many fields into a new object is slow
    return Object.assign(base, {
      segments: linkSegments(problem.skeleton),
      ends: new Float64Array(6),
      closest: new Float64Array(3),
      pointRow: new Float64Array(n),
      z: new Float64Array(n),
      allowedPenetration: 0,
      lambdaNow: 0.5,
      damping: { lambda: 0.5 },
    });
  },
  step(problem: IkProblem, workspace: unknown, options: SolverOptions): JacobianStepTrace {
    const ws = workspace as DlsWorkspace;
    if (lectureStepFor('dls', options, ws.variantMemo)) {
      lectureJacobianStep(problem, ws, options, lectureDls);
      setManipulabilityFromGram(ws, ws.JJt, ws.spectrum!.work);
      return ws.trace;
    }
    beginEnhancedStep(ws, options);
    beginJacobianStep(problem, ws, options);
    // DLS, or out of reach the Newton step; limit passes (jacobianCommon.ts)
    jacobianDirection(problem, ws, options, direction);
    const obstacles = options.obstacleAvoidance && problem.obstacles.length > 0;
    if (obstacles) {
      ws.trace.layers!.obstacleCuts = addObstacleTask(problem, ws);
      ws.allowedPenetration = Math.max(0, deepestPenetration(problem, ws.segments, ws.ends));
    }
    const newton = ws.newton !== null && ws.newton.taken;
    ws.trace.jacobian.lambda = ws.lambdaNow;
    // J Jᵀ is in ws.JJt from the last dlsDirection (a Newton step has none); ws.factor is still needed
    // by a retry's obstacle term
    if (newton) jjt(ws.JJt, ws.J, ws.m, ws.n);
    setManipulabilityFromGram(ws, ws.JJt, ws.spectrum!.work);
    // the line search retries with λ raised (raiseDamping)
    const trace = finishJacobianStep(problem, ws, options, obstacles ? obstaclesRespected : null, raiseDamping);
    // a Newton step's damping, as a λ: √μ (μ as finally used, after any retry)
    if (trace.jacobian.newton) trace.jacobian.lambda = Math.sqrt(trace.jacobian.mu);
    return trace;
  },
};
