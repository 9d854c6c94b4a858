/**
 * What the four Jacobian solvers share (./jacobianTranspose.ts, ./pseudoInverse.ts, ./dls.ts,
 * ./sdls.ts): the preallocated workspace, the error vector e and the Jacobian J, joint locks and
 * limits, the step clamp, applying the step and filling the trace.
 *
 * One iteration of every Jacobian method is the lecture's loop body ("Iterate"):
 *   1. J and e at the current pose                       (beginJacobianStep)
 *   2. Δθ from J and e, by the method                    (the solver's own file, through jacobianDirection)
 *      — for one position goal out of reach, a Newton step instead  (./newtonStretch.ts)
 *      — repeated at most LIMIT_PASSES more times when a joint sits on a limit and Δθ pushes it
 *        further out: that joint's column is zeroed and Δθ recomputed (blockLimitPushers)
 *   3. clamp the largest joint change to maxStep, θ ← θ + Δθ within the limits, forward kinematics;
 *      keep the step only if it lowered the error, else retry it shorter (or, for DLS, more damped)
 *                                                        (finishJacobianStep)
 *
 * The error vector e and the Jacobian rows (m rows in all, stacked goal after goal):
 *   position goal: 3 rows,  e = w_p (t − p),                J rows = w_p ∂p/∂θ
 *   pose goal:     6 rows,  the 3 above, then e = w_o ω,    J rows = w_o ∂ω/∂θ
 * with t the target, p the effector's position (metres, world frame), ω the world rotation vector
 * that turns the effector's orientation into the goal's (radians, ./goals.ts orientationErrorVector)
 * and w_p, w_o the goal's weights. A locked variable (problem.locked) gets a zero column, so no method
 * ever moves it.
 *
 * The workspace is built once per problem by createJacobianWorkspace; a step writes into it and
 * allocates nothing. The trace a step returns is the workspace's own object, overwritten by the next
 * step (copy it to keep it: ./history.ts does).
 *
 * References
 * - [Buss] S. R. Buss, "Introduction to Inverse Kinematics with Jacobian Transpose, Pseudoinverse and
 *   Damped Least Squares methods", 2004/2009: §2 (the Jacobian, e = t − s), §4–§6 (the methods).
 * - [Buss & Kim] S. R. Buss, J.-S. Kim, "Selectively damped least squares for inverse kinematics",
 *   J. Graphics Tools 10(3), 2005: clamping the target distance, the largest joint change.
 */
import { analyticJacobian } from '../chain/jacobian';
import { JointKind, type Skeleton } from '../chain/skeleton';
import { choleskyFactor, jjt, manipulability, type SvdWorkspace } from '../math/linalg';
import { orientationAngle, recordDistance, writeOrientationError } from './goals';
import { createVariantMemo, type VariantMemo } from './registry';
import { beyondReach, negativeCurvature, newtonStep, newtonStretchOf, retryNewton, type NewtonStretch } from './newtonStretch';
import { createLayerTrace, resetLayerTrace, stepRadius, type IkProblem, type SolverName, type SolverOptions, type StepTrace } from './types';

/** A StepTrace whose `jacobian` record is always there (a JacobianRecord). */
export interface JacobianStepTrace extends StepTrace {
  jacobian: JacobianRecord;
}

/** How many times Δθ is recomputed after blocking joints that push against a limit. */
export const LIMIT_PASSES = 2;

/**
 * A variable within this distance of a limit (radians or metres) counts as "on" it. Clamping puts a
 * variable exactly on its limit, so this only has to absorb rounding.
 */
export const LIMIT_TOLERANCE = 1e-9;

/** Everything one Jacobian solver needs for one problem, preallocated. */
export interface JacobianWorkspace {
  readonly solver: SolverName;
  /** rows of the goals' Jacobian (3 or 6 per goal) and columns (= skeleton.dof) */
  readonly m: number;
  readonly n: number;
  /** per goal: its first row and its row count (3 or 6) */
  readonly goalRow: Int32Array;
  readonly goalRows: Int32Array;
  /** per goal: the effector index as the one-element list analyticJacobian takes, and the view of J where its rows go */
  readonly goalEffector: Int32Array[];
  readonly goalJ: Float64Array[];
  /**
   * The chain's characteristic length L, metres: the largest reach of a goal's effector (the sum of
   * link lengths from the root, plus finite slide travel). Damping and margins are relative to it.
   */
  readonly reach: number;
  /** J, m×n row-major (weighted rows, zero columns for frozen variables) */
  readonly J: Float64Array;
  /** e, the (weighted, clamped) error vector the step uses, length m */
  readonly e: Float64Array;
  /** Δθ, the step (radians, metres; spherical joints: local angular increments) */
  readonly dq: Float64Array;
  /** 1 for a variable frozen in this step: locked, or blocked on a limit */
  readonly blocked: Uint8Array;
  /** 1 for an angle whose limits span a full turn or more: it wraps around instead of stopping (see wrappingAngles) */
  readonly wraps: Uint8Array;
  /** all 0: no angle wraps (the limit-wrap layer off) */
  readonly noWraps: Uint8Array;
  /** the wrapping angles of this step: `wraps` with the limit-wrap layer on, else `noWraps` */
  activeWraps: Uint8Array;
  /** J·Jᵀ and a second m×m matrix (a Cholesky factor, or scratch) */
  readonly JJt: Float64Array;
  readonly factor: Float64Array;
  /** scratch vectors of length m, m and n */
  readonly rowScratch: Float64Array;
  readonly rowScratch2: Float64Array;
  readonly colScratch: Float64Array;
  /** the joint variables before the step (to undo a step that made things worse) */
  readonly qBefore: Float64Array;
  /** scratch of length n for escapeSaddle (the curvatures H_vv, then the step it replaces) */
  readonly curvature: Float64Array;
  /** scratch of length n for escapeSaddle (the direction it tries) */
  readonly escape: Float64Array;
  /** per goal: the factor its position error was clamped by this step (1 = not clamped) */
  readonly goalClamp: Float64Array;
  /** the merit Φ at the start of the step and after the step tried last (see `merit` and finishJacobianStep) */
  meritBefore: number;
  meritAfter: number;
  /** |e|, the length of this step's (weighted, clamped) error vector */
  errorNorm: number;
  /** SVD of J (m×n) for the methods built on it, else null */
  readonly svd: SvdWorkspace | null;
  /** the trace's singular values (min(m, n) of them, descending), or null when not computed (m > 6 without an SVD) */
  readonly sigma: Float64Array | null;
  /** methods without an SVD of J: scratch for the trace's singular values, computed when first read (see gramSpectrum) */
  readonly spectrum: { readonly gram: Float64Array; readonly work: Float64Array; readonly mu: Float64Array; fresh: boolean } | null;
  /** the returned trace, overwritten by every step */
  readonly trace: JacobianStepTrace;
  /** Newton steps for a target out of reach (./newtonStretch.ts): one position goal, no spherical joint on its path; else null */
  readonly newton: NewtonStretch | null;
  /** whether the last options seen run the lecture step (registry.ts lectureStepFor) */
  readonly variantMemo: VariantMemo;
}

export interface JacobianWorkspaceSpec {
  /** whether the method needs the SVD of J (pseudo-inverse, SDLS) */
  svd: boolean;
  /** which scalar the trace carries */
  scalar: 'alpha' | 'lambda' | 'none';
}

/**
 * The trace's Jacobian record (StepTrace['jacobian']), one per workspace, overwritten by every step.
 *
 * `singularValues` is read through a getter: the transpose and DLS never need them, and computing
 * them (an eigenvalue problem of the m×m J Jᵀ) would cost more than the rest of their step, so they
 * are computed on first read, from this step's J (gramSpectrum), and hold until the next step like
 * every array here. The SVD methods hand over their own σ. history.ts's copy reads the getter, so
 * recorded traces keep them. Everything else is a plain data field.
 */
export class JacobianRecord {
  declare alpha?: number;
  declare lambda?: number;
  /** √det(J Jᵀ), see setManipulabilityFromGram and setManipulabilityFromSigma */
  manipulability = 0;
  stepScale = 1;
  blockedCount = 0;
  /** whether Δθ is a Newton step (H + μI)Δθ = Jᵀe for a target out of reach (./newtonStretch.ts), not the method's own */
  newton = false;
  /** that step's μ (0 when `newton` is false); DLS's `lambda` is then √μ */
  mu = 0;
  #ws: JacobianWorkspace | null = null;

  constructor(
    public m: number,
    public n: number,
    public J: Float64Array,
    public e: Float64Array,
    public dq: Float64Array,
  ) {}

  /** @internal links the record to its workspace (once, in createJacobianWorkspace) */
  attach(ws: JacobianWorkspace): void { this.#ws = ws; }

  /** σ₁ ≥ σ₂ ≥ … of J (min(m, n) of them), or undefined when not computed (m > 6 without an SVD of J) */
  get singularValues(): Float64Array | undefined {
    const ws = this.#ws;
    if (!ws || !ws.sigma) return undefined;
    gramSpectrum(ws);
    return ws.sigma;
  }
}

/** Above this many rows, methods without an SVD of J skip the trace's singular values (they cost O(m³) a step). */
export const TRACE_SVD_MAX_ROWS = 6;

/** Builds the workspace for `problem` (sizes from its goals and skeleton). Call again when the goals' shape changes. */
export function createJacobianWorkspace(problem: IkProblem, solver: SolverName, spec: JacobianWorkspaceSpec): JacobianWorkspace {
  const sk = problem.skeleton;
  const n = sk.dof;
  const G = problem.goals.length;
  const goalRow = new Int32Array(G);
  const goalRows = new Int32Array(G);
  let m = 0;
  for (let g = 0; g < G; g++) {
    goalRow[g] = m;
    goalRows[g] = problem.goals[g].rotation ? 6 : 3;
    m += goalRows[g];
  }
  const r = Math.min(m, n);
  const lazy = !spec.svd;
  const traceSigma = lazy && m <= TRACE_SVD_MAX_ROWS;
  // Every Float64Array below is a view into one buffer: one allocation instead of twenty (a typed
  // array above 64 bytes costs about a microsecond to allocate, which adds up when a workspace is made
  // per solve).
  const svdSize = spec.svd ? m * r + r + n * r + m * n + r * r + r : 0;
  const pool = new Float64Array(m * n + 3 * m + 5 * n + 2 * m * m + G + (traceSigma ? r : 0) + (lazy ? 2 * m * m + m : 0) + svdSize);
  let used = 0;
  const take = (length: number): Float64Array => pool.subarray(used, (used += length));
  const J = take(m * n);
  const e = take(m);
  const dq = take(n);
  const goalEffector = problem.goals.map((goal) => Int32Array.of(goal.effector));
  const goalJ = problem.goals.map((_, g) => J.subarray(goalRow[g] * n));
  const svdWs = spec.svd ? svdWorkspaceFrom(m, n, take) : null;
  const sigma = svdWs ? svdWs.sigma : traceSigma ? take(r) : null;
  const jacobian = new JacobianRecord(m, n, J, e, dq);
  if (spec.scalar === 'alpha') jacobian.alpha = 0;
  if (spec.scalar === 'lambda') jacobian.lambda = 0;
  const trace: JacobianStepTrace = { solver, variant: 'lecture', errorBefore: 0, errorAfter: 0, orientationErrorAfter: 0, saddle: false, jacobian, layers: createLayerTrace() };
  const ws: JacobianWorkspace = {
    solver,
    m,
    n,
    goalRow,
    goalRows,
    goalEffector,
    goalJ,
    reach: characteristicLength(problem),
    J,
    e,
    dq,
    blocked: new Uint8Array(n),
    wraps: wrappingAngles(sk),
    noWraps: new Uint8Array(n),
    activeWraps: new Uint8Array(n),
    JJt: take(m * m),
    factor: take(m * m),
    rowScratch: take(m),
    rowScratch2: take(m),
    colScratch: take(n),
    qBefore: take(n),
    curvature: take(n),
    escape: take(n),
    goalClamp: take(G),
    meritBefore: 0,
    meritAfter: 0,
    errorNorm: 0,
    svd: svdWs,
    sigma,
    spectrum: lazy ? { gram: take(m * m), work: take(m * m), mu: take(m), fresh: false } : null,
    trace,
    newton: newtonStretchOf(problem),
    variantMemo: createVariantMemo(),
  };
  jacobian.attach(ws);
  return ws;
}

/**
 * The same buffers as ../math/linalg.ts createSvdWorkspace(m, n) (see SvdWorkspace), but carved out of
 * the workspace's pool by `take`.
 */
function svdWorkspaceFrom(m: number, n: number, take: (length: number) => Float64Array): SvdWorkspace {
  const r = Math.min(m, n);
  return {
    m, n, r,
    U: take(m * r), sigma: take(r), V: take(n * r),
    sweeps: 0, converged: true, maxSweeps: 60,
    work: take(m * n), rot: take(r * r), perm: new Int32Array(r), done: new Uint8Array(r), coef: take(r),
  };
}

/**
 * The chain's characteristic length L (metres): the largest Skeleton.reachUpperBound over the goals'
 * effectors. Where that bound is infinite (a slide without limits) only the links count; a chain of
 * zero-length links gets L = 1, so L is always finite and positive.
 */
export function characteristicLength(problem: IkProblem): number {
  const sk = problem.skeleton;
  let L = 0;
  for (const goal of problem.goals) {
    let reach = sk.reachUpperBound(goal.effector);
    if (!Number.isFinite(reach)) reach = linkLength(sk, goal.effector);
    if (reach > L) L = reach;
  }
  return L > 1e-9 ? L : 1;
}

/** Sum of the link lengths from the root to effector k (no slide travel). */
function linkLength(sk: Skeleton, k: number): number {
  const eo = sk.effectorOrigin, o = sk.origin;
  let total = Math.hypot(eo[16 * k + 12], eo[16 * k + 13], eo[16 * k + 14]);
  for (let i = sk.effectorParent[k]; i >= 0; i = sk.parent[i]) {
    if (sk.parent[i] >= 0) total += Math.hypot(o[16 * i + 12], o[16 * i + 13], o[16 * i + 14]);
  }
  return total;
}

/**
 * Which variables wrap around: the rotation angle of a revolute, cylindrical or planar joint whose
 * limits span 2π or more (UR5's ±π, Puma's q6 ±266°). θ and θ ± 2π are the same pose, so such a joint
 * has no wall at its limits: a step that would leave [min, max] is brought back by a whole turn
 * instead of clamped, and the joint is never blocked there. Clamping would stop it at +π while the
 * pose it is heading for is just past −π, a local minimum that exists only in the numbers. (Not the
 * screw: its angle also drives a slide, so θ ± 2π is another pose.)
 */
export function wrappingAngles(sk: Skeleton): Uint8Array {
  const wraps = new Uint8Array(sk.dof);
  for (let i = 0; i < sk.jointCount; i++) {
    const k = sk.kind[i];
    const v = k === JointKind.Revolute || k === JointKind.Cylindrical ? sk.qOffset[i] : k === JointKind.Planar ? sk.qOffset[i] + 2 : -1;
    if (v >= 0 && sk.upper[v] - sk.lower[v] >= 2 * Math.PI && Number.isFinite(sk.upper[v] - sk.lower[v])) wraps[v] = 1;
  }
  return wraps;
}

/**
 * θ ← θ ⊕ Δθ, wrapping the `wraps` angles by whole turns into their limits, then clamping everything
 * to the limits. Returns how many angles were wrapped (for the trace's layers.wrapped).
 */
export function applyStepWithinLimits(sk: Skeleton, dq: Float64Array, wraps: Uint8Array): number {
  sk.applyDelta(dq, 1, false);
  const { q, lower, upper } = sk;
  const turn = 2 * Math.PI;
  let wrapped = 0;
  for (let v = 0; v < sk.dof; v++) {
    if (!wraps[v]) continue;
    if (q[v] > upper[v]) { q[v] -= turn * Math.ceil((q[v] - upper[v]) / turn); wrapped++; }
    else if (q[v] < lower[v]) { q[v] += turn * Math.ceil((lower[v] - q[v]) / turn); wrapped++; }
  }
  sk.clampToLimits();
  return wrapped;
}

/**
 * The enhanced variant's set-up of a step, before beginJacobianStep: the trace says 'enhanced' and its
 * layer record starts empty; the full-turn angles wrap this step only with the limit-wrap layer on.
 */
export function beginEnhancedStep(ws: JacobianWorkspace, options: SolverOptions): void {
  ws.trace.variant = 'enhanced';
  resetLayerTrace(ws.trace.layers!);
  ws.activeWraps = options.limitWrap ? ws.wraps : ws.noWraps;
}

/**
 * Step 1: J and e at the skeleton's current frames (forward() must be current, as after any step or
 * solve()), locked columns zeroed, e's position blocks clamped to options.clampDistance (none when
 * options is null). Sets the trace's
 * errorBefore, ws.meritBefore and ws.errorNorm = |e| (after clamping), the length of the error vector
 * the step works on. (Results go into fields, not return values: V8 boxes a returned double.)
 *
 * Target clamping [Buss & Kim, "clamping the target distance"; Buss §6]: each goal's position error
 * t − p is shortened to at most clampDistance metres, so a far target pulls no harder than a near one
 * (orientation rows are bounded by π anyway and are left as they are).
 */
export function beginJacobianStep(problem: IkProblem, ws: JacobianWorkspace, options: SolverOptions | null): void {
  // (options, not the number: V8 boxes a double passed to a function it does not inline; and the
  // value goes through a typed array because `options === null ? Infinity : options.clampDistance`
  // was measured to allocate 16 bytes a call)
  clampFactor[0] = Infinity;
  if (options !== null) clampFactor[0] = options.clampDistance;
  const clampDistance = clampFactor[0];
  const sk = problem.skeleton;
  const { n, J, e, goalRow, goalRows, blocked } = ws;
  const F = sk.effectorFrame;
  let worst = 0;
  let phi = 0; // the merit Φ before the step, see `merit`
  for (let g = 0; g < problem.goals.length; g++) {
    const goal = problem.goals[g];
    const r0 = goalRow[g];
    const rows = goalRows[g] as 3 | 6;
    // J rows of this goal: ∂p/∂θ (and ∂ω/∂θ), the analytic Jacobian of ../chain/jacobian.ts
    analyticJacobian(sk, ws.goalEffector[g], rows, ws.goalJ[g]);
    // e = t − p (metres, world frame)
    const b = 16 * goal.effector;
    const ex = goal.position[0] - F[b + 12], ey = goal.position[1] - F[b + 13], ez = goal.position[2] - F[b + 14];
    const dist = Math.sqrt(ex * ex + ey * ey + ez * ez); // not Math.hypot: V8 allocates in it
    if (dist > worst) worst = dist;
    // clamp: e ← e · min(1, D / |e|)
    const clamp = dist > clampDistance ? clampDistance / dist : 1;
    ws.goalClamp[g] = clamp;
    if (clamp < 1 && dist > ws.trace.layers!.clampedFrom) { ws.trace.layers!.clampedFrom = dist; ws.trace.layers!.clampedTo = clampDistance; }
    const wp = goal.positionWeight;
    e[r0] = wp * clamp * ex; e[r0 + 1] = wp * clamp * ey; e[r0 + 2] = wp * clamp * ez;
    scaleRows(J, r0, 3, n, wp);
    phi += clamp * wp * wp * dist * dist;
    if (rows === 6) {
      // e = ω, the world rotation vector from the effector's orientation to the goal's (radians)
      writeOrientationError(sk, goal, e, r0 + 3);
      const angle = orientationAngle[0];
      const wo = goal.orientationWeight;
      e[r0 + 3] *= wo; e[r0 + 4] *= wo; e[r0 + 5] *= wo;
      scaleRows(J, r0 + 3, 3, n, wo);
      phi += wo * wo * angle * angle;
    }
  }
  // locked variables: zero columns, so Δθ never moves them
  for (let v = 0; v < n; v++) {
    blocked[v] = problem.locked[v];
    if (blocked[v]) zeroColumn(J, ws.m, n, v);
  }
  ws.trace.errorBefore = worst;
  ws.meritBefore = 0.5 * phi;
  if (ws.spectrum) ws.spectrum.fresh = false;
  if (ws.newton !== null) ws.newton.taken = false; // no Newton step yet this iteration
  ws.trace.saddle = false;
  let s = 0;
  for (let i = 0; i < ws.m; i++) s += e[i] * e[i];
  ws.errorNorm = Math.sqrt(s);
}

/**
 * The merit Φ = ½ Σ_g (s_g w_p² |t_g − p_g|² + w_o² |ω_g|²) at the current frames, with s_g this step's
 * clamp factors (ws.goalClamp), into ws.meritAfter. Its gradient is −Jᵀe for the clamped e of the
 * step, so each method's Δθ is a descent direction of Φ (finishJacobianStep). Also writes the trace's
 * errorAfter and orientationErrorAfter (largest distance, metres; largest angle, radians).
 */
export function merit(problem: IkProblem, ws: JacobianWorkspace): void {
  const sk = problem.skeleton;
  const F = sk.effectorFrame;
  const w = ws.rowScratch2;
  let phi = 0, worst = 0, worstAngle = 0;
  for (let g = 0; g < problem.goals.length; g++) {
    const goal = problem.goals[g];
    const b = 16 * goal.effector;
    const dx = goal.position[0] - F[b + 12], dy = goal.position[1] - F[b + 13], dz = goal.position[2] - F[b + 14];
    const d2 = dx * dx + dy * dy + dz * dz;
    phi += ws.goalClamp[g] * goal.positionWeight * goal.positionWeight * d2;
    if (d2 > worst) worst = d2;
    if (goal.rotation) {
      writeOrientationError(sk, goal, w, 0);
      const angle = orientationAngle[0];
      phi += goal.orientationWeight * goal.orientationWeight * angle * angle;
      if (angle > worstAngle) worstAngle = angle;
    }
  }
  ws.trace.errorAfter = Math.sqrt(worst);
  ws.trace.orientationErrorAfter = worstAngle;
  ws.meritAfter = 0.5 * phi;
}

function scaleRows(J: Float64Array, r0: number, rows: number, n: number, w: number): void {
  if (w === 1) return;
  const end = (r0 + rows) * n;
  for (let i = r0 * n; i < end; i++) J[i] *= w;
}

/** Sets column v of the rows×n matrix J to zero. */
export function zeroColumn(J: Float64Array, rows: number, n: number, v: number): void {
  for (let r = 0; r < rows; r++) J[r * n + v] = 0;
}

/**
 * Step 2's limit rule, the "clamping loop" (a simple form of Baerlocher & Boulic's clamping loop,
 * "An inverse kinematics architecture enforcing an arbitrary number of strict priority levels", The
 * Visual Computer 20, 2004): a variable that sits on a limit while Δθ pushes it further out would
 * only be clamped back, and the rest of the chain, which counted on its motion, would fall short. So
 * its column of J is zeroed (it is "blocked" for this step) and the caller recomputes Δθ, which then
 * leaves the work to the other joints. Returns how many variables it newly blocked (0: Δθ is final).
 *
 * Only one-variable-per-axis variables are blocked (revolute, prismatic, cylindrical, planar, screw;
 * not the full-turn angles of wrappingAngles, which have no wall). A spherical joint's limits bound
 * the components of its rotation vector, while Δθ turns it by a local increment that changes all
 * three at once: blocking its three columns whenever one component is on a limit froze whole limbs
 * (measured on the humanoid: 91 % of position targets with 10 restarts, 99 % when spherical joints are
 * only clamped), so they are only clamped, by applyStepWithinLimits.
 */
export function blockLimitPushers(problem: IkProblem, ws: JacobianWorkspace): number {
  const sk = problem.skeleton;
  const { q, lower, upper } = sk;
  const { dq, blocked, J, m, n } = ws;
  const wraps = ws.activeWraps;
  let count = 0;
  for (let i = 0; i < sk.jointCount; i++) {
    if (sk.kind[i] === JointKind.Spherical) continue;
    const v0 = sk.qOffset[i];
    for (let v = v0; v < v0 + sk.jointDof[i]; v++) {
      if (blocked[v] || wraps[v]) continue;
      const pushesOut = (dq[v] < 0 && q[v] <= lower[v] + LIMIT_TOLERANCE) || (dq[v] > 0 && q[v] >= upper[v] - LIMIT_TOLERANCE);
      if (pushesOut) { blocked[v] = 1; zeroColumn(J, m, n, v); count++; }
    }
  }
  return count;
}

/** A method's own Δθ from ws.J and ws.e (step 2), written into ws.dq. */
export type StepDirection<W extends JacobianWorkspace = JacobianWorkspace> = (problem: IkProblem, ws: W, options: SolverOptions) => void;

/**
 * Step 2 for every method: Δθ into ws.dq by the method's own `direction`, except for one position
 * goal out of reach (./newtonStretch.ts beyondReach), where it is the Newton step
 * (H + μI)Δθ = Jᵀe (the method's own direction only if that fails; ws.newton.taken says which).
 * Then the clamping loop: while Δθ pushes a joint that sits on a limit further out, that joint's
 * column is zeroed and Δθ recomputed, at most LIMIT_PASSES more times (blockLimitPushers).
 */
export function jacobianDirection<W extends JacobianWorkspace>(problem: IkProblem, ws: W, options: SolverOptions, direction: StepDirection<W>): void {
  // the Newton-stretch layer: one goal beyond reach
  const stretch = options.newtonStretch && beyondReach(problem, ws);
  const layers = ws.trace.layers!;
  for (let pass = 0; ; pass++) {
    if (!(stretch && newtonStep(problem, ws, options))) direction(problem, ws, options);
    // the limit-blocking layer
    if (!options.limitBlocking || pass >= LIMIT_PASSES) break;
    const blocked = blockLimitPushers(problem, ws);
    if (blocked === 0) break;
    layers.blocked += blocked;
  }
}

/** Number of blocked variables (locks included), for the trace. */
function countBlocked(ws: JacobianWorkspace): number {
  let c = 0;
  for (let v = 0; v < ws.n; v++) c += ws.blocked[v];
  return c;
}

/**
 * The largest joint change, scaled: Δθ ← Δθ · min(1, maxStep / max|Δθᵢ|) [Buss §4–§6 and his code's
 * MaxAngle… constants], so a step near a singularity cannot jump. Returns the factor applied. A
 * non-finite Δθ (never expected) becomes 0, so no NaN can reach the joints.
 */
export function clampLargestChange(dq: Float64Array, maxStep: number): number {
  clampFactor[0] = maxStep;
  clampLargestChangeIn(dq, clampFactor);
  return clampFactor[0];
}

/** The factor of the last clampLargestChangeIn (a scratch, not a return value: see writeOrientationError in ./goals.ts). */
const clampFactor = new Float64Array(1);

/** clampLargestChange without boxed doubles: reads maxStep from box[0], writes the factor applied there. */
function clampLargestChangeIn(dq: Float64Array, box: Float64Array): void {
  const maxStep = box[0];
  let big = 0;
  for (let v = 0; v < dq.length; v++) {
    const a = Math.abs(dq[v]);
    if (!(a <= big)) big = a; // also catches NaN
  }
  if (!(big < Infinity)) { dq.fill(0); box[0] = 0; return; }
  if (big <= maxStep) { box[0] = 1; return; }
  const s = maxStep / big;
  for (let v = 0; v < dq.length; v++) dq[v] *= s;
  box[0] = s;
}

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

/** The default retry: halve Δθ (a backtracking line search). */
export function halveStep(_problem: IkProblem, ws: JacobianWorkspace): number {
  for (let v = 0; v < ws.n; v++) ws.dq[v] *= 0.5;
  return 0.5;
}

/**
 * Step 3: clamps the largest change to options.maxStep, applies θ ← θ ⊕ Δθ within the limits
 * (applyStepWithinLimits: Skeleton.applyDelta, full-turn angles wrapped, the rest clamped), runs
 * forward kinematics and completes the trace.
 *
 * The step must lower the merit Φ (see `merit`; ½|e|² for a single unclamped goal). Every method
 * here moves along a descent direction of Φ (Δθ·Jᵀe > 0: for the transpose it is Jᵀe itself, for the
 * pseudo-inverse eᵀJJ†e ≥ 0, for DLS Jᵀe·(JᵀJ + λ²I)⁻¹Jᵀe > 0, for SDLS a positive sum of
 * pseudo-inverse terms), so a short enough step always does, unless θ is already a stationary point.
 * A step that does not (too long for the curvature the linear model ignores, or bent by a limit) is
 * retried, by default halved (a backtracking line search: Nocedal & Wright, "Numerical
 * Optimization", §3.1; DLS instead raises λ), up to BACKTRACKS times, and otherwise not taken. This
 * is what keeps the chain from flipping from side to side when it stretches toward an unreachable
 * target: there the large residual makes the linear model's step overshoot, which Buss's methods
 * otherwise answer with a large λ or a tight target clamp. A rejected Newton step (out of reach, see
 * jacobianDirection) is retried by ./newtonStretch.ts retryNewton, with μ raised, whatever the
 * method. `check`, if given, must also hold for a step to be taken.
 */
export function finishJacobianStep(
  problem: IkProblem, ws: JacobianWorkspace, options: SolverOptions, check: StepCheck | null = null, retry: StepRetry = halveStep,
): JacobianStepTrace {
  const sk = problem.skeleton;
  const dq = ws.dq;
  const layers = ws.trace.layers!;
  // the step-clamp layer (maxStep = Infinity: off)
  clampFactor[0] = options.maxStep;
  clampLargestChangeIn(dq, clampFactor);
  let scale = clampFactor[0];
  layers.stepScale = scale;
  // Nothing to do: every goal is met exactly or, with the line search (which could not lower the error
  // any further), to rounding (|e| ≤ 1e-14·L).
  const floor = options.lineSearch ? ROUNDING_FLOOR * ws.reach : 0;
  if (ws.meritBefore <= 0.5 * floor * floor) {
    dq.fill(0);
    merit(problem, ws);
    ws.trace.jacobian.stepScale = 0;
    return completeTrace(ws);
  }
  ws.qBefore.set(sk.q);
  const retryStep = ws.newton !== null && ws.newton.taken ? retryNewton : retry;
  const tries = options.lineSearch || check !== null; // the line-search layer, or obstacle avoidance's check
  let taken = false; // a step (that lowered the merit, with the line search) is applied
  const moves = scale !== 0 && !isZero(dq);
  if (moves) {
    for (let k = 1; ; k++) {
      layers.wrapped = applyStepWithinLimits(sk, dq, ws.activeWraps);
      sk.forward();
      merit(problem, ws);
      if (!tries || ((!options.lineSearch || ws.meritAfter < ws.meritBefore) && (check === null || check(problem, ws)))) { taken = true; break; }
      if (k === 1) layers.firstError = ws.trace.errorAfter;
      layers.rejected = k;
      sk.q.set(ws.qBefore);
      if (k > BACKTRACKS) break;
      scale *= retryStep(problem, ws, options, k);
      clampFactor[0] = options.maxStep;
      clampLargestChangeIn(dq, clampFactor);
      scale *= clampFactor[0];
    }
  }
  if (taken && (!options.saddleEscape || ws.meritBefore - ws.meritAfter > SADDLE_PROGRESS * ws.meritBefore)) {
    ws.trace.jacobian.stepScale = scale;
    return completeTrace(ws);
  }
  // (almost) no progress: perhaps a saddle, such as the straight start with the target behind it
  const ordinary = taken ? ws.trace.errorAfter : ws.trace.errorBefore;
  if (options.saddleEscape && check === null && escapeSaddle(problem, ws, options, taken)) {
    layers.saddle = true;
    layers.saddleFrom = ordinary;
    return completeTrace(ws);
  }
  if (!taken) {
    // no retry helped: stay where we are (solve() then sees a stall)
    if (moves) layers.dropped = true;
    layers.wrapped = 0;
    dq.fill(0);
    scale = 0;
    sk.forward();
    merit(problem, ws);
  }
  ws.trace.jacobian.stepScale = scale;
  return completeTrace(ws);
}

/** Scratch for leaveSaddle, kept by the CCD and FABRIK workspaces: a Jacobian workspace and the skeleton it was built for. */
export interface SaddleScratch { ws: JacobianWorkspace | null; skeleton: Skeleton | null }

/**
 * The Jacobian workspace of `scratch` for `problem`: the one there if it was built for this skeleton
 * and goals of the same effectors and kinds, else a new one (built on the first stall, then reused).
 */
export function saddleWorkspace(problem: IkProblem, scratch: SaddleScratch, solver: SolverName): JacobianWorkspace {
  const ws = scratch.ws;
  let same = ws !== null && scratch.skeleton === problem.skeleton && ws.goalRows.length === problem.goals.length;
  for (let g = 0; same && g < problem.goals.length; g++) {
    const goal = problem.goals[g];
    same = ws!.goalEffector[g][0] === goal.effector && ws!.goalRows[g] === (goal.rotation ? 6 : 3);
  }
  if (same) return ws!;
  scratch.skeleton = problem.skeleton;
  return (scratch.ws = createJacobianWorkspace(problem, solver, { svd: false, scalar: 'none' }));
}

/** A step that lowers the merit by less than this fraction counts as no progress (see escapeSaddle). */
export const SADDLE_PROGRESS = 1e-6;

/**
 * The end of a CCD sweep or a FABRIK iteration: where it made (almost) no progress while still short
 * of the tolerance (a converged iteration makes none either, and solve() stops before it), and the
 * problem is one position goal, the way out of a saddle (leaveSaddle), with `scratch`'s workspace.
 * Sets trace.saddle, and trace.errorAfter when the chain was turned.
 */
export function leaveSaddleAfter(problem: IkProblem, trace: StepTrace, scratch: SaddleScratch, options: SolverOptions): void {
  trace.saddle = false;
  if (problem.goals.length !== 1 || problem.goals[0].rotation || !(trace.errorAfter > options.tolerance)) return;
  if (trace.errorAfter < (1 - SADDLE_PROGRESS) * trace.errorBefore) return;
  trace.saddle = leaveSaddle(problem, saddleWorkspace(problem, scratch, trace.solver), options);
  if (trace.saddle) recordDistance(problem, trace, true);
}

/**
 * The way out of a saddle for the methods without a Jacobian (CCD, FABRIK), for when one of their
 * iterations made (almost) no progress: a chain lying on one line with its target on that line (the
 * straight start, or a chain CCD has folded flat onto it) can be such a point. Each joint sees the
 * effector and the target on one line through its pivot, so where no joint has the target behind
 * it, no turn of one joint alone brings them closer, and both FABRIK passes keep the points on the
 * line. From the skeleton's current pose, as escapeSaddle does for the Jacobian
 * methods: a turn along a direction of negative curvature of ½|e|², if one lowers the error. For
 * one position goal without spherical joints on its path (the case of ./newtonStretch.ts), and no
 * obstacles; elsewhere these methods are left as they are. `ws` is a Jacobian workspace for the
 * problem (saddleWorkspace), used as scratch. Returns whether the chain was turned (the frames are
 * those of q either way).
 */
export function leaveSaddle(problem: IkProblem, ws: JacobianWorkspace, options: SolverOptions): boolean {
  // one position goal, no spherical joint on its path, no obstacles (the turn does not look at them)
  if (ws.newton === null || problem.obstacles.length > 0) return false;
  ws.activeWraps = options.limitWrap ? ws.wraps : ws.noWraps;
  beginJacobianStep(problem, ws, null);
  const floor = ROUNDING_FLOOR * ws.reach;
  if (ws.meritBefore <= 0.5 * floor * floor) return false;
  const sk = problem.skeleton;
  ws.qBefore.set(sk.q);
  ws.dq.fill(0);
  if (!saddleDirection(problem, ws, options)) return false;
  saddleTurn[1] = ws.meritBefore;
  if (turnOutOfSaddle(problem, ws)) return true;
  sk.forward(); // (the frames of the last try)
  return false;
}

/**
 * Where the gradient Jᵀe (nearly) vanishes but the chain is not at a minimum, every first-order
 * method stands still: the straight chain with its target straight behind it is the standard case
 * (e lies along the chain, every column of J across it, so Jᵀe = 0). The second-order term that
 * Gauss–Newton drops tells which way is down: for a rotation about the world axis a through o,
 * r = p − o, the merit's curvature is H_vv = (JᵀJ)_vv + S_vv with
 *   S_vv = Σ_g w_g² s_g (t_g − p_g)·(r − a (a·r))      (∂²p/∂θ² = a (a·r) − r)
 * and H_vv < 0 means that turning joint v lowers the error at second order however it turns
 * (Nocedal & Wright, "Numerical Optimization", §4.3 on directions of negative curvature): with the
 * target behind the straight chain's root, every joint; with it on the chain's line short of the tip,
 * every joint beyond the target. So from the start of the step, the variable with the most negative
 * H_vv is turned by options.maxStep (halved up to BACKTRACKS times until the merit falls below what
 * the ordinary step reached, then the other way). Where no single variable curves down (the target
 * between the last joint and the tip: only folding the chain helps) and there is one position goal,
 * the direction is H's eigenvector of its most negative eigenvalue instead (./newtonStretch.ts
 * negativeCurvature). Only tried after a step that made (almost) no progress, so it never changes
 * an ordinary iteration.
 * Returns whether it was taken (then the skeleton, ws.dq and the trace's errors and step scale are
 * set; otherwise the state of the ordinary step is restored).
 */
function escapeSaddle(problem: IkProblem, ws: JacobianWorkspace, options: SolverOptions, taken: boolean): boolean {
  const sk = problem.skeleton;
  const kept = ws.colScratch; // the ordinary step's result, to restore
  kept.set(sk.q);
  const keptMerit = taken ? ws.meritAfter : ws.meritBefore;
  sk.q.set(ws.qBefore);
  sk.forward();
  saddleTurn[1] = keptMerit;
  if (saddleDirection(problem, ws, options) && turnOutOfSaddle(problem, ws)) return true;
  // not taken: back to the ordinary step's result
  sk.q.set(kept);
  sk.forward();
  merit(problem, ws);
  return false;
}

/**
 * escapeSaddle's direction at the current frames (those of ws.qBefore), into ws.escape, with the
 * first turn (±options.maxStep) into saddleTurn[0]. Returns false where none curves down.
 */
function saddleDirection(problem: IkProblem, ws: JacobianWorkspace, options: SolverOptions): boolean {
  const sk = problem.skeleton;
  // S_vv over the goals' position rows (see escapeSaddle), then H_vv and its most negative entry
  const L = sk.linkFrame, E = sk.effectorFrame, axis = sk.axis;
  let best = -1;
  let bestCurvature = 0;
  const S = ws.curvature;
  S.fill(0);
  for (let g = 0; g < problem.goals.length; g++) {
    const goal = problem.goals[g];
    const w2 = goal.positionWeight * goal.positionWeight * ws.goalClamp[g];
    const b = 16 * goal.effector;
    const px = E[b + 12], py = E[b + 13], pz = E[b + 14];
    const ex = w2 * (goal.position[0] - px), ey = w2 * (goal.position[1] - py), ez = w2 * (goal.position[2] - pz);
    for (let i = sk.effectorParent[goal.effector]; i >= 0; i = sk.parent[i]) {
      const kind = sk.kind[i];
      if (kind === JointKind.Prismatic || kind === JointKind.Screw) continue;
      const f = 16 * i;
      const rx = px - L[f + 12], ry = py - L[f + 13], rz = pz - L[f + 14];
      const er = ex * rx + ey * ry + ez * rz;
      const axes = kind === JointKind.Spherical ? 3 : 1;
      for (let c = 0; c < axes; c++) {
        let ax: number, ay: number, az: number;
        if (kind === JointKind.Spherical) { ax = L[f + 4 * c]; ay = L[f + 4 * c + 1]; az = L[f + 4 * c + 2]; }
        else {
          const lx = axis[3 * i], ly = axis[3 * i + 1], lz = axis[3 * i + 2];
          ax = L[f] * lx + L[f + 4] * ly + L[f + 8] * lz;
          ay = L[f + 1] * lx + L[f + 5] * ly + L[f + 9] * lz;
          az = L[f + 2] * lx + L[f + 6] * ly + L[f + 10] * lz;
        }
        const v = kind === JointKind.Planar ? sk.qOffset[i] + 2 : sk.qOffset[i] + c;
        S[v] += er - (ex * ax + ey * ay + ez * az) * (ax * rx + ay * ry + az * rz); // S_vv, summed over the goals
      }
    }
  }
  // the whole curvature: plus (JᵀJ)_vv, the goals' rows of J (the position rows with this step's clamp factors)
  const { J, n } = ws;
  for (let g = 0; g < problem.goals.length; g++) {
    const r0 = ws.goalRow[g], rows = ws.goalRows[g], clamp = ws.goalClamp[g];
    for (let r = r0; r < r0 + rows; r++) {
      const k = r < r0 + 3 ? clamp : 1;
      for (let v = 0; v < n; v++) S[v] += k * J[r * n + v] * J[r * n + v];
    }
  }
  for (let v = 0; v < n; v++) if (!problem.locked[v] && S[v] < bestCurvature) { bestCurvature = S[v]; best = v; }
  // The direction: that variable alone; where none curves down (beyond rounding), for one position
  // goal, H's eigenvector of its most negative eigenvalue (./newtonStretch.ts negativeCurvature)
  const dir = ws.escape;
  let found = false;
  let turn = stepRadius(options);
  if (best >= 0 && bestCurvature < -1e-9 * ws.reach * ws.reach) {
    dir.fill(0);
    dir[best] = 1;
    found = true;
    // turn toward the side with room first (a variable on its upper limit turns down)
    if (!ws.activeWraps[best] && sk.q[best] + 0.5 * turn > sk.upper[best]) turn = -turn;
  } else if (ws.newton !== null && negativeCurvature(problem, ws, dir)) {
    found = true;
    // downhill first, if the gradient Jᵀe tells (dir·Jᵀe < 0: turn the other way)
    let slope = 0;
    for (let v = 0; v < n; v++) {
      let g = 0;
      for (let r = 0; r < ws.m; r++) g += J[r * n + v] * ws.e[r];
      slope += g * dir[v];
    }
    if (slope < 0) turn = -turn;
  }
  saddleTurn[0] = turn;
  return found;
}

/** turnOutOfSaddle's first turn (radians) and the merit to beat (a typed array: V8 boxes doubles passed between functions). */
const saddleTurn = new Float64Array(2);

/**
 * From ws.qBefore, turns by saddleTurn[0] along ws.escape, halved up to BACKTRACKS times until the
 * merit falls below saddleTurn[1], then the other way. Returns whether it was taken (skeleton, ws.dq and
 * the trace's errors and step scale set); otherwise q is ws.qBefore again and ws.dq as it was, the
 * frames those of the last try.
 */
function turnOutOfSaddle(problem: IkProblem, ws: JacobianWorkspace): boolean {
  const sk = problem.skeleton;
  const { dq, n } = ws;
  const dir = ws.escape, S = ws.curvature;
  S.set(dq); // the ordinary step, in case the escape is not taken
  let turn = saddleTurn[0];
  for (let side = 0; side < 2; side++, turn = -turn) {
    let t = turn;
    for (let k = 0; k <= BACKTRACKS; k++, t *= 0.5) {
      for (let v = 0; v < n; v++) dq[v] = t * dir[v];
      const wrapped = applyStepWithinLimits(sk, dq, ws.activeWraps);
      sk.forward();
      merit(problem, ws);
      if (ws.meritAfter < saddleTurn[1]) {
        ws.trace.layers!.wrapped = wrapped;
        ws.trace.jacobian.stepScale = 1;
        ws.trace.saddle = true;
        if (ws.newton !== null) ws.newton.taken = false; // Δθ is this turn, not a Newton step
        return true;
      }
      sk.q.set(ws.qBefore);
    }
  }
  dq.set(S);
  return false;
}

function isZero(a: Float64Array): boolean {
  for (let i = 0; i < a.length; i++) if (a[i] !== 0) return false;
  return true;
}

/**
 * Fills the trace's blocked count and whether Δθ was a Newton step (newton, mu). The caller has set
 * its stepScale (a field, not an argument, since V8 boxes a double passed to a function it does not
 * inline); the errors after the step are filled by `merit`.
 */
function completeTrace(ws: JacobianWorkspace): JacobianStepTrace {
  const t = ws.trace;
  t.jacobian.blockedCount = countBlocked(ws);
  const newton = ws.newton !== null && ws.newton.taken;
  t.jacobian.newton = newton;
  t.jacobian.mu = newton ? (ws.newton as NewtonStretch).scalars[1] : 0;
  t.layers!.newton = newton;
  t.layers!.newtonMu = t.jacobian.mu;
  return t;
}

/**
 * The trace's singular values of this step's J (m goal rows, m ≤ TRACE_SVD_MAX_ROWS), for the methods
 * that have no SVD of J; run by JacobianRecord's getter on first read. σᵢ(J) = √μᵢ with μᵢ the
 * eigenvalues of the small m×m matrix J Jᵀ (symmetricEigenvalues: cheap whatever n is), the first
 * min(m, n) of them. (Squaring costs the small σᵢ their relative accuracy below about 1e-8·σ_max:
 * fine for a display, and the methods themselves never use these values.)
 */
export function gramSpectrum(ws: JacobianWorkspace): void {
  const sp = ws.spectrum;
  if (!sp || sp.fresh || !ws.sigma) return;
  sp.fresh = true;
  jjt(sp.gram, ws.J, ws.m, ws.n);
  symmetricEigenvalues(sp.gram, ws.m, sp.mu);
  for (let i = 0; i < ws.sigma.length; i++) ws.sigma[i] = Math.sqrt(sp.mu[i]);
}

/**
 * The trace's manipulability (../math/linalg.ts manipulability, w = √det(J Jᵀ)) for the methods that
 * have J Jᵀ but no SVD of J, from J Jᵀ in `gram` (m×m): w = Π Lᵢᵢ of its Cholesky factor J Jᵀ = L Lᵀ
 * (det(J Jᵀ) = Π Lᵢᵢ²: the same number as Π σᵢ, without an SVD), and 0 when J Jᵀ is singular (as it
 * always is when m > n). `work` (m×m) is scratch.
 */
export function setManipulabilityFromGram(ws: JacobianWorkspace, gram: Float64Array, work: Float64Array): void {
  const { m, n } = ws;
  const record = ws.trace.jacobian;
  if (m > n || !choleskyFactor(work, gram, m)) { record.manipulability = 0; return; }
  let w = 1;
  for (let i = 0; i < m; i++) w *= work[i * m + i];
  record.manipulability = w;
}

/**
 * Eigenvalues of the symmetric m×m matrix A (row-major; destroyed), written into out[0..m) in
 * descending order, negative rounding residues set to 0. Cyclic Jacobi [Golub & Van Loan, "Matrix
 * Computations", §8.5]: rotate away each off-diagonal entry in turn, a_pq → 0, with
 *   ζ = (a_qq − a_pp) / (2 a_pq),  t = sign(ζ) / (|ζ| + √(1 + ζ²)),  c = 1/√(1 + t²),  s = t c,
 * until the off-diagonal part is negligible (a few sweeps for m ≤ 6). Values only, no vectors.
 */
export function symmetricEigenvalues(A: Float64Array, m: number, out: Float64Array): Float64Array {
  let diag2 = 0;
  for (let i = 0; i < m; i++) diag2 += A[i * m + i] * A[i * m + i];
  for (let sweep = 0; sweep < 30; sweep++) {
    let off2 = 0;
    for (let p = 0; p < m; p++) for (let q = p + 1; q < m; q++) off2 += A[p * m + q] * A[p * m + q];
    if (!(off2 > 1e-30 * diag2)) break;
    for (let p = 0; p < m - 1; p++) {
      for (let q = p + 1; q < m; q++) {
        const apq = A[p * m + q];
        if (apq === 0) continue;
        const zeta = (A[q * m + q] - A[p * m + p]) / (2 * apq);
        const t = (zeta >= 0 ? 1 : -1) / (Math.abs(zeta) + Math.sqrt(1 + zeta * zeta));
        const c = 1 / Math.sqrt(1 + t * t);
        const sn = t * c;
        // A ← Gᵀ A G on rows and columns p, q
        for (let k = 0; k < m; k++) {
          const akp = A[k * m + p], akq = A[k * m + q];
          A[k * m + p] = c * akp - sn * akq;
          A[k * m + q] = sn * akp + c * akq;
        }
        for (let k = 0; k < m; k++) {
          const apk = A[p * m + k], aqk = A[q * m + k];
          A[p * m + k] = c * apk - sn * aqk;
          A[q * m + k] = sn * apk + c * aqk;
        }
        A[p * m + q] = 0;
        A[q * m + p] = 0;
      }
    }
  }
  for (let i = 0; i < m; i++) out[i] = Math.max(0, A[i * m + i]);
  // insertion sort, descending
  for (let i = 1; i < m; i++) {
    const x = out[i];
    let j = i - 1;
    while (j >= 0 && out[j] < x) { out[j + 1] = out[j]; j--; }
    out[j + 1] = x;
  }
  return out;
}

/** The trace's manipulability from the singular values of the m×n J (../math/linalg.ts manipulability: Π σᵢ, 0 when m > n). */
export function setManipulabilityFromSigma(ws: JacobianWorkspace, sigma: Float64Array): void {
  ws.trace.jacobian.manipulability = manipulability(sigma, ws.m, ws.n);
}

// ─────────────────────────────────────────────────────────────────────────────────────────────
// Points on the links (for obstacles)
// ─────────────────────────────────────────────────────────────────────────────────────────────

/**
 * The links as segments, each rigidly attached to one joint's moved frame: for every joint j with a
 * parent p, the segment from p's moved origin to j's origin; for every effector k, from its parent's
 * moved origin to the effector. Index arrays built once per chain.
 */
export interface LinkSegments {
  readonly count: number;
  /** the joint whose moved frame carries segment s */
  readonly link: Int32Array;
  /** the far end: a joint index (its jointFrame origin) or, when ≥ jointCount, effector (end − jointCount) */
  readonly end: Int32Array;
}

export function linkSegments(sk: Skeleton): LinkSegments {
  const links: number[] = [];
  const ends: number[] = [];
  for (let j = 0; j < sk.jointCount; j++) if (sk.parent[j] >= 0) { links.push(sk.parent[j]); ends.push(j); }
  for (let k = 0; k < sk.effectorCount; k++) { links.push(sk.effectorParent[k]); ends.push(sk.jointCount + k); }
  return { count: links.length, link: Int32Array.from(links), end: Int32Array.from(ends) };
}

/** Writes segment s's endpoints (world, metres) into out[0..6): a (the link's moved origin), then b. */
export function segmentEnds(sk: Skeleton, segs: LinkSegments, s: number, out: Float64Array): Float64Array {
  const a = 16 * segs.link[s];
  out[0] = sk.linkFrame[a + 12]; out[1] = sk.linkFrame[a + 13]; out[2] = sk.linkFrame[a + 14];
  const e = segs.end[s];
  const F = e < sk.jointCount ? sk.jointFrame : sk.effectorFrame;
  const b = 16 * (e < sk.jointCount ? e : e - sk.jointCount);
  out[3] = F[b + 12]; out[4] = F[b + 13]; out[5] = F[b + 14];
  return out;
}

/**
 * One row of a point Jacobian: out[v] = d̂ · ∂x/∂θᵥ for a world point x rigidly attached to joint
 * `link`'s moved frame and a world direction d̂ (the same columns as ../chain/jacobian.ts:
 * a × (x − o) for a rotation about a, a for a slide; spherical joints by local angular increments).
 * Columns of joints that do not carry the link are 0.
 */
export function pointJacobianRow(
  sk: Skeleton, link: number, px: number, py: number, pz: number, nx: number, ny: number, nz: number, out: Float64Array,
): Float64Array {
  out.fill(0);
  const L = sk.linkFrame, F = sk.jointFrame, axis = sk.axis;
  for (let i = link; i >= 0; i = sk.parent[i]) {
    const v = sk.qOffset[i];
    const f = 16 * i;
    const lx = axis[3 * i], ly = axis[3 * i + 1], lz = axis[3 * i + 2];
    const ax = L[f] * lx + L[f + 4] * ly + L[f + 8] * lz;
    const ay = L[f + 1] * lx + L[f + 5] * ly + L[f + 9] * lz;
    const az = L[f + 2] * lx + L[f + 6] * ly + L[f + 10] * lz;
    const dx = px - L[f + 12], dy = py - L[f + 13], dz = pz - L[f + 14];
    // d̂ · (a × (x − o)) and d̂ · a
    const rot = nx * (ay * dz - az * dy) + ny * (az * dx - ax * dz) + nz * (ax * dy - ay * dx);
    const slide = nx * ax + ny * ay + nz * az;
    switch (sk.kind[i]) {
      case JointKind.Revolute: out[v] = rot; break;
      case JointKind.Prismatic: out[v] = slide; break;
      case JointKind.Cylindrical: out[v] = rot; out[v + 1] = slide; break;
      case JointKind.Screw: out[v] = rot + sk.pitch[i] * slide; break;
      case JointKind.Planar: {
        for (let c = 0; c < 2; c++) {
          const e = c === 0 ? sk.planeE1 : sk.planeE2;
          const ex = e[3 * i], ey = e[3 * i + 1], ez = e[3 * i + 2];
          out[v + c] = nx * (F[f] * ex + F[f + 4] * ey + F[f + 8] * ez) +
            ny * (F[f + 1] * ex + F[f + 5] * ey + F[f + 9] * ez) +
            nz * (F[f + 2] * ex + F[f + 6] * ey + F[f + 10] * ez);
        }
        out[v + 2] = rot;
        break;
      }
      case JointKind.Spherical:
        for (let c = 0; c < 3; c++) {
          const wx = L[f + 4 * c], wy = L[f + 4 * c + 1], wz = L[f + 4 * c + 2];
          out[v + c] = nx * (wy * dz - wz * dy) + ny * (wz * dx - wx * dz) + nz * (wx * dy - wy * dx);
        }
        break;
      default: break;
    }
  }
  return out;
}

/**
 * The deepest penetration of any link segment into any obstacle sphere, metres (≤ 0 when every
 * segment is clear: then minus the smallest clearance). `ends` is a scratch of 6 numbers.
 */
export function deepestPenetration(problem: IkProblem, segs: LinkSegments, ends: Float64Array): number {
  const sk = problem.skeleton;
  let deepest = -Infinity;
  for (let o = 0; o < problem.obstacles.length; o++) {
    const { center, radius } = problem.obstacles[o];
    for (let s = 0; s < segs.count; s++) {
      segmentEnds(sk, segs, s, ends);
      const d = segmentPointDistance(ends, center[0], center[1], center[2], null);
      if (radius - d > deepest) deepest = radius - d;
    }
  }
  return deepest;
}

/**
 * Distance from the point c to the segment [a, b] (ends = a then b); with `closest`, writes the
 * segment's closest point there. x = a + t (b − a), t = clamp(((c − a)·(b − a)) / |b − a|², 0, 1).
 */
export function segmentPointDistance(ends: Float64Array, cx: number, cy: number, cz: number, closest: Float64Array | null): number {
  const ax = ends[0], ay = ends[1], az = ends[2];
  const ux = ends[3] - ax, uy = ends[4] - ay, uz = ends[5] - az;
  const uu = ux * ux + uy * uy + uz * uz;
  let t = uu > 0 ? ((cx - ax) * ux + (cy - ay) * uy + (cz - az) * uz) / uu : 0;
  t = t < 0 ? 0 : t > 1 ? 1 : t;
  const x = ax + t * ux, y = ay + t * uy, z = az + t * uz;
  if (closest) { closest[0] = x; closest[1] = y; closest[2] = z; }
  const dx = x - cx, dy = y - cy, dz = z - cz;
  return Math.sqrt(dx * dx + dy * dy + dz * dz);
}
