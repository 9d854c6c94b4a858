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
 * ## Obstacles (problem.obstacles: spheres)
 *
 * A secondary task in the null space of the goals' Jacobian (Liégeois 1977, "Automatic supervisory
 * control of the configuration and behavior of multibody mechanisms", IEEE SMC 7; Maciejewski & Klein
 * 1985, "Obstacle avoidance for kinematically redundant manipulators in dynamically varying
 * environments", IJRR 4(3)):
 *
 *   Δθ = Δθ_goal + (I − J_λ† J) z,   J_λ† = Jᵀ (J Jᵀ + λ² I)⁻¹   (the same factor as the goal step)
 *
 * For every link segment closer than a margin (OBSTACLE_MARGIN · L) to a sphere's surface, x its point
 * nearest the centre c, n̂ = (x − c)/|x − c| and d its depth into the margin: z gets the smallest joint
 * motion that moves x outward by d, z += jᵀ d / |j|², with j = n̂ᵀ ∂x/∂θ (one row of x's Jacobian).
 * Projected, z only uses the freedom the goals leave (a redundant chain bends around the sphere while
 * the effector keeps its course). Where there is no such freedom the goal would still drag a link
 * through, so the step is also checked: if after it some link goes deeper into a sphere than before
 * (or into one at all), it is retried with more damping, like a step that does not lower the error
 * (raiseDamping; a large λ leaves mostly z, which moves the links out), and otherwise not taken. A
 * link that starts clear therefore never enters a sphere; where the goal leaves no way round, the
 * chain stops at the obstacle instead (this avoidance is local: it does not plan a path).
 *
 * One iteration: one Jacobian, J Jᵀ (m×m), one Cholesky solve (or the O(n) Newton elimination),
 * one forward kinematics (plus one solve and one forward kinematics per retry; with obstacles, one
 * point-Jacobian row per link near a sphere).
 */
import { choleskySolve, choleskySubstitute, jjt, mulJ, mulJt } from '../math/linalg';
import { lectureDls } from './lecture/dls';
import { setDamping } from './layers/adaptiveDamping';
import { deepestPenetration, linkSegments, pointJacobianRow, segmentEnds, segmentPointDistance, type LinkSegments } from './layers/obstacles';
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

/** Obstacles are felt within this distance of a sphere's surface, as a fraction of the chain's reach L. */
export const OBSTACLE_MARGIN = 0.05;

export interface DlsWorkspace extends JacobianWorkspace {
  readonly segments: LinkSegments;
  /** scratch: a segment's two ends, the closest point, one point-Jacobian row, the secondary task z */
  readonly ends: Float64Array;
  readonly closest: Float64Array;
  readonly pointRow: Float64Array;
  readonly z: Float64Array;
  /** this step's bound on the deepest penetration (0, or the current depth if a link is already inside) */
  allowedPenetration: number;
  /** the λ of the step being tried (raised when a step is rejected) */
  lambdaNow: number;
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
  jjt(JJt, J, m, n); // J Jᵀ (m×m)
  // J Jᵀ + λ² I. A floor of 1e-12 · the largest diagonal entry keeps it numerically positive definite
  // when λ = 0 is asked for (then this is the pseudo-inverse of a full-rank J).
  let diag = 0;
  for (let i = 0; i < m; i++) if (JJt[i * m + i] > diag) diag = JJt[i * m + i];
  let mu = lambda * lambda;
  if (mu < 1e-12 * diag) mu = 1e-12 * diag;
  factor.set(JJt);
  for (let i = 0; i < m; i++) factor[i * m + i] += mu;
  const y = ws.rowScratch;
  choleskySolve(y, factor, e, m, factor); // y = (J Jᵀ + λ² I)⁻¹ e  (0 if the system is singular: no step)
  mulJt(dq, J, y, m, n); // Δθ = Jᵀ y
}

/** This step's DLS Δθ into ws.dq, with the damping of the options. */
function direction(_problem: IkProblem, ws: DlsWorkspace, options: SolverOptions): void {
  setDamping(options, ws);
  dlsDirection(ws);
}

/**
 * The obstacle term (I − J_λ† J) z added to ws.dq (see the header). Needs the factor left by
 * dlsDirection. Returns how many segment–sphere pairs were within the margin.
 */
function addObstacleTask(problem: IkProblem, ws: DlsWorkspace): number {
  const sk = problem.skeleton;
  const { z, pointRow, ends, closest, segments, blocked, n, m } = ws;
  const margin = OBSTACLE_MARGIN * ws.reach;
  z.fill(0);
  let active = 0;
  for (let o = 0; o < problem.obstacles.length; o++) {
    const { center, radius } = problem.obstacles[o];
    for (let s = 0; s < segments.count; s++) {
      segmentEnds(sk, segments, s, ends);
      const dist = segmentPointDistance(ends, center[0], center[1], center[2], closest);
      const depth = margin - (dist - radius); // how far inside the margin, metres
      if (depth <= 0 || dist < 1e-12) continue;
      active++;
      // n̂ = (x − c) / |x − c|, outward; j = n̂ᵀ ∂x/∂θ
      const nx = (closest[0] - center[0]) / dist, ny = (closest[1] - center[1]) / dist, nz = (closest[2] - center[2]) / dist;
      pointJacobianRow(sk, segments.link[s], closest[0], closest[1], closest[2], nx, ny, nz, pointRow);
      let jj = 0;
      for (let v = 0; v < n; v++) {
        if (blocked[v]) pointRow[v] = 0;
        jj += pointRow[v] * pointRow[v];
      }
      if (jj < 1e-24) continue;
      // z += jᵀ d / |j|²: the least joint motion that moves x out by d
      const k = depth / jj;
      for (let v = 0; v < n; v++) z[v] += k * pointRow[v];
    }
  }
  if (active === 0) return 0;
  // (I − J_λ† J) z = z − Jᵀ (J Jᵀ + λ² I)⁻¹ J z
  const w = ws.rowScratch2;
  mulJ(w, ws.J, z, m, n); // J z
  choleskySubstitute(w, ws.factor, w, m); // (J Jᵀ + λ² I)⁻¹ J z
  mulJt(ws.colScratch, ws.J, w, m, n); // Jᵀ (…)
  for (let v = 0; v < n; v++) ws.dq[v] += z[v] - ws.colScratch[v];
  return active;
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

/**
 * The obstacle test a step must pass (finishJacobianStep halves the step until it does): no link
 * deeper into a sphere than before the step, and none inside one if all were clear.
 */
function obstaclesRespected(problem: IkProblem, workspace: JacobianWorkspace): boolean {
  const ws = workspace as DlsWorkspace;
  return deepestPenetration(problem, ws.segments, ws.ends) <= ws.allowedPenetration;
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
      lambdaNow: 0,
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
