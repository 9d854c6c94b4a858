/**
 * Damped least squares (lecture: "Levenberg-Marquardt Damped Least Squares"; Buss §6; Wampler 1986,
 * Nakamura & Hanafusa 1986).
 *
 *   Δθ = Jᵀ (J Jᵀ + λ² I)⁻¹ e
 *
 * Δθ minimises |J Δθ − e|² + λ² |Δθ|²: follow e as well as possible, but pay λ² for every unit of
 * joint motion. Equivalently Δθ = (JᵀJ + λ²I)⁻¹ Jᵀ e (the two forms are equal for every λ > 0; the
 * first solves an m×m system, m = goal rows, which is small however many joints there are). In the
 * singular directions (σᵢ → 0) the response σᵢ / (σᵢ² + λ²) stays bounded by 1/(2λ), where the
 * pseudo-inverse's 1/σᵢ explodes; in well-conditioned directions (σᵢ ≫ λ) it is nearly 1/σᵢ.
 *
 * The m×m system J Jᵀ + λ² I is symmetric positive definite for λ > 0: Cholesky solves it
 * (../math/linalg.ts choleskySolve).
 *
 * ## The damping λ
 *
 * λ has the units of J's entries (metres per radian for position rows), so one number cannot suit a
 * chain of 5 cm links and one of 1 m links. Two ways of choosing it (options.dampingMode):
 *
 * - 'fixed':     λ = options.lambda · L      L the chain's reach, metres (the largest reach of a goal's
 *                                           effector: jacobianCommon.ts characteristicLength)
 * - 'adaptive':  λ = options.lambda · |e|    |e| the length of this step's error vector (the default)
 *
 * 'fixed' is Buss's DLS, made relative to the chain's size: the default options.lambda = 0.3 gives
 * λ = 0.9 on planar3 (three 1 m links), inside the 0.6–1.1 of Buss's demo for his trees of unit
 * links. A constant λ converges linearly near the solution, at rate λ² / (σᵢ² + λ²) per step in each
 * singular direction: fine to 1e-3 in a demo, but not to the 1e-5 that real arms are held to (measured,
 * full poses with 50 restarts of 100 iterations: Puma 43 %, Panda 70 %, UR5 62 %).
 *
 * 'adaptive' is Chan & Lawrence's error-damped pseudo-inverse ("General inverse kinematics with the
 * error damped pseudoinverse", ICRA 1988; the "chan" method of Robotics Toolbox's ikine_LM): λ² grows
 * with the squared error, so the step is strongly damped far away and becomes the Gauss–Newton step
 * J†e as the effector closes in: quadratic convergence at the end. It scales with the chain by itself
 * (|e| is a length) and needs no memory from one step to the next (λ comes from the current e), so
 * every step can still be replayed on its own. With options.lambda = 0.3, measured with this file's
 * line search on the benchmark's chains (planar3, planar10, spatial7, snake100; 100 iterations from
 * the straight start): every reachable target converges, the unreachable ones end stretched toward
 * the target (on planar3, planar10 and spatial7 within 1e-9 m of the closest reachable distance), and
 * the three real arms reach full 6-D poses to 1e-5 in 10–17 iterations (median; 100 % of the
 * benchmark's 500 poses per arm with restarts).
 * 0.1–0.3 all work; above 0.5 the far-away steps get slow.
 *
 * A step may still be too long where the linear model is poor: for a target out of reach, the large
 * residual bends the error surface in a way J alone does not see (Gauss–Newton ignores the
 * second-order term e·∂²p/∂θ²), and the chain would flip from side to side instead of stretching
 * (Buss's "jitter" for too small a λ). So a step is taken only if it lowers the error; otherwise λ is
 * raised and the step solved again, as Levenberg–Marquardt does (see raiseDamping and
 * jacobianCommon.ts finishJacobianStep).
 *
 * Buss's other two safeguards apply as well: the target distance is clamped (options.clampDistance,
 * off by default) and the largest joint change is clamped to options.maxStep.
 *
 * ## Targets out of reach: Newton steps
 *
 * Where the target lies farther from the root than the chain's reach bound (one position goal, no
 * obstacles, no spherical joint on its path), the residual cannot vanish, Gauss–Newton's premise
 * fails, and the step is instead the regularized Newton step (H + μI)Δθ = Jᵀe with the full Hessian
 * H, μ = ‖Jᵀe‖/maxStep, shared by all four Jacobian methods: see ./newtonStretch.ts (measured on
 * snake100 before it: Gauss–Newton DLS left 67 % of the unreachable targets more than 1e-3 m from
 * stretched after 100 iterations). A rejected Newton step is retried with μ raised, like λ² here
 * (newtonStretch.ts retryNewton); the trace's λ is then √μ.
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
import { lectureJacobianStep } from './lecture/jacobianStep';
import { lectureStepFor } from './registry';
import {
  beginEnhancedStep,
  beginJacobianStep,
  createJacobianWorkspace,
  deepestPenetration,
  finishJacobianStep,
  jacobianDirection,
  setManipulabilityFromGram,
  linkSegments,
  pointJacobianRow,
  segmentEnds,
  segmentPointDistance,
  type JacobianStepTrace,
  type JacobianWorkspace,
  type LinkSegments,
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
 * The damping for this step, λ in metres (see the header), into ws.lambdaNow: options.lambda·L
 * ('fixed') or options.lambda·|e| ('adaptive', the default), |e| = ws.errorNorm.
 */
export function setDamping(options: SolverOptions, ws: DlsWorkspace): void {
  // the adaptive-damping layer: λ = factor·|e|; else the lecture's constant λ
  if (options.adaptiveDamping > 0) {
    ws.lambdaNow = options.adaptiveDamping * ws.errorNorm;
    ws.trace.layers!.adaptiveLambda = ws.lambdaNow;
  } else ws.lambdaNow = options.lambda;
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
