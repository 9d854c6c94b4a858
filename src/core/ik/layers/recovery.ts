/**
 * The live-IK recovery layer (`recovery`, false → true; on in the enhanced variant).
 *
 * Live IK (the playground's Live IK mode) runs a few of the solver's iterations every frame while a
 * teacher drags the target. A run can stall short of a target the chain can reach: pressed on joint
 * limits, near a singular pose, or in a local minimum of the error. The lecture variant then says so
 * (diagnoseStall below) and keeps applying its rule. With this layer the live loop
 * (src/app/session.ts) searches for a way out instead, each search from a saved pose, while the pose
 * shown stays where the run stalled; the first search that reaches the target is shown, and the
 * report names it (describeRecovery):
 *
 * 1. Continuation from the nearest solution: from the last pose that reached its target (the pose
 *    before the drag, or the start pose, whose own effector pose it reaches), the target is moved to
 *    the one asked in small steps, each solved from the solution of the last. This is path following:
 *    a homotopy from a solved problem to the one asked (Allgower & Georg 1990, "Numerical Continuation
 *    Methods", ch. 1). Along a drag it keeps the arm's branch (shoulder, elbow, wrist) wherever the
 *    path stays reachable on it.
 * 2. Null-space motion, where the chain is redundant (more free joint variables than goal rows, as
 *    Panda's 7 joints for a 6-D pose): from the stalled pose, each of the solver's iterations is
 *    followed by a self-motion that leaves the effector where it is to first order,
 *      Δθ = (I − J†J) z,   J† = Jᵀ(JJᵀ + λ²I)⁻¹   (Liégeois 1977, "Automatic supervisory control of
 *    the configuration and behavior of multibody mechanisms", IEEE SMC 7; the same projection as
 *    DLS's obstacle task, ./obstacles.ts), with z = −∇H for the joint-limit cost
 *      H = ½ Σᵥ ((θᵥ − midᵥ) / halfᵥ)²   (midᵥ, halfᵥ: the centre and half-width of variable v's range)
 *    plus, on chains of up to 32 variables, the gradient of log w, w = √det(JJᵀ) the manipulability
 *    (Yoshikawa 1985, "Manipulability of robotic mechanisms", IJRR 4(2)), by finite differences. The
 *    joints move away from their limits and from singular poses, where the solver's step is blocked.
 * 3. Restarts from spread-out starts within the limits (./restarts.ts RestartPoints, the starts of
 *    solve()'s restarts layer), up to RECOVERY_RESTARTS.
 *
 * Each search is a run like solve()'s: the solver's own steps, the same tolerance, the stall rule and
 * at most `maxIterations` iterations (a run per continuation step). The searches run in the time the
 * frame leaves them, so a search may span frames; between frames its pose is kept here. It has its own
 * solver workspace, so the trace of the pose shown (the solver's workspace) is not overwritten.
 * Nothing is allocated per iteration or per frame.
 */
import { analyticJacobian } from '../../chain/jacobian';
import { VariableUnit } from '../../chain/skeleton';
import { choleskyFactor, choleskySubstitute, jjt, mulJ, mulJt, addScaledIdentity, symmetricEigenvalues } from '../../math/linalg';
import { beginJacobianStep, createJacobianWorkspace, type JacobianWorkspace } from '../jacobianCommon';
import { maxOrientationError, maxPositionError } from '../goals';
import { mulberry32 } from '../solve';
import type { IkProblem, Solver, SolverOptions } from '../types';
import { RestartPoints } from './restarts';

/** How many restarts the recovery tries before it gives up (until the target moves). */
export const RECOVERY_RESTARTS = 100;
/** Continuation: the largest step of the target, as a fraction of the chain's reach, and in angle (radians). */
const CONTINUATION_STEP = 0.05;
const CONTINUATION_ANGLE = 0.2;
/** Null-space motion: the largest change of one joint variable per iteration (radians or metres). */
const NULL_SPACE_STEP = 0.05;
/** The manipulability's gradient is taken by finite differences on chains of at most this many variables. */
const MANIPULABILITY_VARIABLES = 32;
/** A stalled pose counts as singular when σmin/σmax of J is below this. */
const SINGULAR_RATIO = 1e-2;

type RecoveryStage = 'continuation' | 'null-space' | 'restart';

/** What the recovery is doing or did, as plain numbers (describeRecovery turns it into a sentence). */
interface RecoveryReport {
  /** 'idle': nothing since the target was set; 'searching': the pose shown is where the run stalled */
  state: 'idle' | 'searching' | 'recovered' | 'exhausted';
  /** the search under way, or the one that reached the target */
  stage: RecoveryStage | null;
  /** continuation: the step of the target being solved (1-based) and their count */
  step: number;
  steps: number;
  /** restarts: the restart under way (1-based) and the most there will be */
  restart: number;
  restarts: number;
  /** iterations the searches took, since the target was set */
  iterations: number;
  /** when a search reached the target: the largest change of one joint variable from the stalled pose to its result (radians or metres) */
  jump: number;
}

/** The page's sentence for a report (empty when idle). */
export function describeRecovery(r: RecoveryReport): string {
  if (r.state === 'idle' || r.stage === null) return '';
  if (r.state === 'exhausted') return `not reached: continuation, ${r.restarts} restarts from spread starts tried`;
  const what = r.stage === 'continuation' ? 'continuing from the nearest solution'
    : r.stage === 'null-space' ? 'moving away from limits and singular poses in the null space'
      : `restart ${r.restart} of ${r.restarts} from a spread start`;
  if (r.state === 'searching') return r.stage === 'continuation' ? `${what} (step ${r.step} of ${r.steps})` : what;
  return `reached by ${what}`;
}

/** Why a run makes no progress (diagnoseStall). */
interface StallDiagnosis {
  reason: 'limits' | 'singular' | 'local-minimum';
  /** variables pressed on a limit that the error's descent direction pushes further out */
  atLimits: number[];
  /** σmin/σmax of the goals' Jacobian over the free variables */
  ratio: number;
}

/** The page's sentence for a diagnosis. */
export function describeStall(d: StallDiagnosis, names: readonly string[]): string {
  if (d.reason === 'limits') {
    const list = d.atLimits.slice(0, 3).map((v) => names[v] ?? `q${v}`).join(', ');
    return `no progress: joints at their limits (${list}${d.atLimits.length > 3 ? `, and ${d.atLimits.length - 3} more` : ''})`;
  }
  if (d.reason === 'singular') return `no progress: a singular pose (σmin/σmax = ${d.ratio < 1e-3 ? d.ratio.toExponential(1) : d.ratio.toPrecision(2)})`;
  return 'no progress: a local minimum of the error (no small motion brings the effector closer)';
}

/** A Jacobian workspace of the goals for diagnoseStall (and the null-space motion). */
export function createDiagnosisWorkspace(problem: IkProblem): JacobianWorkspace {
  return createJacobianWorkspace(problem, 'dls', { svd: false, scalar: 'none' });
}

/**
 * Why the run at the skeleton's pose makes no progress, from the goals' Jacobian J and error e there
 * (ws: createDiagnosisWorkspace's): the descent direction of ½|e|² is g = Jᵀe (Buss 2009 §4).
 * - 'limits': variables on a limit with g pointing out of the range: the limit blocks the descent.
 * - 'singular': J has lost rank at this pose: σmin/σmax below SINGULAR_RATIO, σmin the k-th singular
 *   value for k the rank J has at a nearby generic pose (a planar chain's J has a zero row at every
 *   pose: that is its structure, not a singular pose).
 * - 'local-minimum': neither; the error is as small as small motions make it.
 */
export function diagnoseStall(problem: IkProblem, ws: JacobianWorkspace): StallDiagnosis {
  const sk = problem.skeleton;
  const { J, e, m, n } = ws;
  // the rank J has at a generic pose: q moved by up to 0.1 (deterministic), then back
  const q = ws.qBefore;
  q.set(sk.q);
  for (let v = 0; v < n; v++) if (!problem.locked[v]) sk.q[v] = q[v] + 0.1 * Math.sin(12.9898 * (v + 1));
  sk.forward();
  beginJacobianStep(problem, ws, null);
  jjt(ws.JJt, J, m, n);
  const generic = symmetricEigenvalues(ws.JJt, m, ws.rowScratch);
  let rank = 0;
  for (let i = 0; i < m; i++) if (generic[i] > 1e-12 * generic[0]) rank++;
  sk.q.set(q);
  sk.forward();
  beginJacobianStep(problem, ws, null);
  const g = ws.colScratch;
  mulJt(g, J, e, m, n); // g = Jᵀe
  const atLimits: number[] = [];
  for (let v = 0; v < n; v++) {
    if (problem.locked[v]) continue;
    const lo = sk.lower[v], hi = sk.upper[v], x = sk.q[v];
    const near = (limit: number) => Math.abs(x - limit) <= 1e-9 * Math.max(1, Math.abs(limit));
    if ((near(hi) && g[v] > 0) || (near(lo) && g[v] < 0)) atLimits.push(v);
  }
  // σ² are the eigenvalues of JJᵀ (m×m), in descending order
  jjt(ws.JJt, J, m, n);
  const eig = symmetricEigenvalues(ws.JJt, m, ws.rowScratch);
  const ratio = rank > 0 && eig[0] > 0 ? Math.sqrt(eig[rank - 1] / eig[0]) : 0;
  const reason = atLimits.length > 0 ? 'limits' : ratio < SINGULAR_RATIO ? 'singular' : 'local-minimum';
  return { reason, atLimits, ratio };
}

/**
 * The search of the recovery layer for one live-IK problem (see the header). The live loop calls
 * remember() whenever the pose shown reaches its targets, reset() when the target moves, begin() when
 * the run shown stalls, and then search() every frame until report.state is 'recovered' (the skeleton
 * then holds the result) or 'exhausted'.
 */
export class LiveRecovery {
  readonly report: RecoveryReport = { state: 'idle', stage: null, step: 0, steps: 0, restart: 0, restarts: RECOVERY_RESTARTS, iterations: 0, jump: 0 };
  /** the solver's workspace for the searches (made on the first search) */
  private workspace: unknown = null;
  /** a Jacobian workspace for the null-space motion and the diagnosis */
  readonly jacobian: JacobianWorkspace;
  /** the last pose that reached its targets, and those targets (3 and 9 numbers per goal) */
  private readonly goodQ: Float64Array;
  private readonly goodPosition: Float64Array;
  private readonly goodRotation: Float64Array;
  private hasGood = false;
  /** the pose shown (where the run stalled) and the search's pose between frames */
  private readonly shownQ: Float64Array;
  private readonly searchQ: Float64Array;
  /** the continuation's current targets (the goals point here while it runs), and the goals' own arrays */
  private readonly stepPosition: Float64Array;
  private readonly stepRotation: Float64Array;
  private readonly ownPosition: Float64Array[] = [];
  private readonly ownRotation: (Float64Array | null)[] = [];
  private restartPoints: RestartPoints | null = null;
  private random: () => number = () => 0;
  /** the run of the current search: iterations, iterations without progress, the best error */
  private runIterations = 0;
  private runSlow = 0;
  private runBest = Infinity;
  /** null-space scratch: z, the manipulability's log at the pose, J's rows at a probe */
  private readonly z: Float64Array;
  private readonly redundant: boolean;
  private readonly reach: number;

  constructor(private readonly problem: IkProblem, private readonly solver: Solver, private readonly options: SolverOptions) {
    const sk = problem.skeleton, G = problem.goals.length, n = sk.dof;
    this.jacobian = createDiagnosisWorkspace(problem);
    this.goodQ = new Float64Array(n);
    this.shownQ = new Float64Array(n);
    this.searchQ = new Float64Array(n);
    this.goodPosition = new Float64Array(3 * G);
    this.goodRotation = new Float64Array(9 * G);
    this.stepPosition = new Float64Array(3 * G);
    this.stepRotation = new Float64Array(9 * G);
    this.z = new Float64Array(n);
    let free = 0;
    for (let v = 0; v < n; v++) if (!problem.locked[v]) free++;
    let finiteLimits = false;
    for (let v = 0; v < n; v++) if (Number.isFinite(sk.lower[v]) && Number.isFinite(sk.upper[v])) finiteLimits = true;
    // a self-motion exists, and z can be non-zero (limits to move away from, or the manipulability's gradient)
    this.redundant = free > this.jacobian.m && (finiteLimits || n <= MANIPULABILITY_VARIABLES);
    let reach = 0;
    for (let g = 0; g < G; g++) reach = Math.max(reach, sk.reachUpperBound(problem.goals[g].effector));
    this.reach = reach > 0 && Number.isFinite(reach) ? reach : 1;
  }

  /** Whether the chain has a self-motion for the null-space search (more free variables than goal rows). */
  get isRedundant(): boolean { return this.redundant; }

  /** The pose shown reaches its targets: it is the start of the next continuation. */
  remember(): void {
    const { problem, goodPosition, goodRotation } = this;
    const sk = problem.skeleton;
    this.goodQ.set(sk.q);
    for (let g = 0; g < problem.goals.length; g++) {
      const goal = problem.goals[g];
      for (let i = 0; i < 3; i++) goodPosition[3 * g + i] = goal.position[i];
      if (goal.rotation) for (let i = 0; i < 9; i++) goodRotation[9 * g + i] = goal.rotation[i];
    }
    this.hasGood = true;
  }

  /**
   * The pose shown, with its effectors' own poses as the targets it reaches (the start pose of a
   * run: the first continuation starts from it).
   */
  rememberPose(): void {
    const { problem, goodPosition, goodRotation } = this;
    const sk = problem.skeleton, E = sk.effectorFrame;
    this.goodQ.set(sk.q);
    for (let g = 0; g < problem.goals.length; g++) {
      const b = 16 * problem.goals[g].effector;
      goodPosition[3 * g] = E[b + 12]; goodPosition[3 * g + 1] = E[b + 13]; goodPosition[3 * g + 2] = E[b + 14];
      // the effector's rotation, row-major (the frame is column-major)
      for (let r = 0; r < 3; r++) for (let c = 0; c < 3; c++) goodRotation[9 * g + 3 * r + c] = E[b + 4 * c + r];
    }
    this.hasGood = true;
  }

  /** The target moved: no search under way (the last good pose stays). */
  reset(): void {
    const r = this.report;
    r.state = 'idle'; r.stage = null; r.step = 0; r.steps = 0; r.restart = 0; r.iterations = 0; r.jump = 0;
  }

  /** The run shown stalled at the skeleton's pose: the searches start from here. */
  begin(): void {
    const sk = this.problem.skeleton;
    this.shownQ.set(sk.q);
    this.random = mulberry32(this.options.seed);
    this.report.state = 'searching';
    this.report.iterations = 0;
    this.report.jump = 0;
    // the first search: the continuation if there is a last good pose, else the next
    this.report.stage = null;
    this.startStage(this.hasGood ? 'continuation' : this.redundant ? 'null-space' : 'restart');
    this.useStepTargets(false);
    this.searchQ.set(sk.q);
    sk.q.set(this.shownQ);
    sk.forward();
  }

  /**
   * Searches for at most `budgetMs` (milliseconds, from performance.now() = `t0`). Returns the
   * iterations taken. When a search reaches the target, report.state becomes 'recovered' and the
   * skeleton holds its pose; otherwise the skeleton is back at the pose shown.
   */
  search(budgetMs: number, t0: number): number {
    const r = this.report;
    if (r.state !== 'searching') return 0;
    const { problem } = this;
    const sk = problem.skeleton;
    if (this.workspace === null) this.workspace = this.solver.createWorkspace(problem, this.options);
    sk.q.set(this.searchQ);
    sk.forward();
    this.useStepTargets(r.stage === 'continuation');
    let done = 0;
    while (r.state === 'searching') {
      this.iterate();
      done++;
      if (performance.now() - t0 > budgetMs) break;
    }
    this.useStepTargets(false);
    r.iterations += done;
    if ((r.state as RecoveryReport['state']) === 'recovered') {
      let jump = 0;
      for (let v = 0; v < sk.dof; v++) jump = Math.max(jump, Math.abs(sk.q[v] - this.shownQ[v]));
      r.jump = jump;
      this.remember();
    } else {
      this.searchQ.set(sk.q);
      sk.q.set(this.shownQ);
      sk.forward();
    }
    return done;
  }

  /** One iteration of the current search's run, then the move to the next run or search when it ends. */
  private iterate(): void {
    const { problem, options } = this;
    const r = this.report;
    this.solver.step(problem, this.workspace, options, false);
    if (r.stage === 'null-space') nullSpaceMotion(problem, this.jacobian, this.z);
    this.runIterations++;
    const pe = maxPositionError(problem), oe = maxOrientationError(problem);
    if (pe <= options.tolerance && oe <= options.orientationTolerance) {
      if (r.stage === 'continuation' && r.step < r.steps) { r.step++; this.setStepTargets(); this.startRun(); return; }
      r.state = 'recovered';
      return;
    }
    // the stall rule of solve(): no meaningful improvement for stallIterations iterations in a row
    const total = pe + oe;
    this.runSlow = this.runBest - total <= options.stallThreshold * Math.max(this.runBest, 1e-12) ? this.runSlow + 1 : 0;
    this.runBest = Math.min(this.runBest, total);
    if (this.runSlow >= options.stallIterations || this.runIterations >= options.maxIterations) this.nextSearch();
  }

  /** The current search failed: the next one (continuation → null-space → restarts), or none left. */
  private nextSearch(): void {
    const r = this.report;
    if (r.stage === 'continuation') { this.useStepTargets(false); this.startStage(this.redundant ? 'null-space' : 'restart'); return; }
    if (r.stage === 'null-space' || r.restart < r.restarts) { this.startStage('restart'); return; }
    r.state = 'exhausted';
  }

  private startStage(stage: RecoveryStage): void {
    const { problem } = this;
    const sk = problem.skeleton;
    const r = this.report;
    const first = r.stage !== stage;
    r.stage = stage;
    if (stage === 'continuation') {
      sk.q.set(this.goodQ);
      sk.forward();
      r.steps = this.continuationSteps();
      r.step = 1;
      this.setStepTargets();
      this.useStepTargets(true);
    } else if (stage === 'null-space') {
      sk.q.set(this.shownQ);
      sk.forward();
    } else {
      if (first || this.restartPoints === null) {
        // (made once a search, not per iteration)
        r.restart = 0;
        this.restartPoints = new RestartPoints(sk.dof, RECOVERY_RESTARTS + 1);
        this.restartPoints.add(problem, this.shownQ);
        if (this.hasGood) this.restartPoints.add(problem, this.goodQ);
      }
      r.restart++;
      this.restartPoints.next(problem, this.random);
    }
    this.startRun();
  }

  private startRun(): void {
    this.runIterations = 0;
    this.runSlow = 0;
    this.runBest = Infinity;
  }

  /** How many steps the continuation takes: each moves a target by at most CONTINUATION_STEP·reach and turns it by at most CONTINUATION_ANGLE. */
  private continuationSteps(): number {
    const { problem, goodPosition, goodRotation } = this;
    let steps = 2;
    for (let g = 0; g < problem.goals.length; g++) {
      const goal = problem.goals[g];
      const dx = goal.position[0] - goodPosition[3 * g], dy = goal.position[1] - goodPosition[3 * g + 1], dz = goal.position[2] - goodPosition[3 * g + 2];
      steps = Math.max(steps, Math.ceil(Math.sqrt(dx * dx + dy * dy + dz * dz) / (CONTINUATION_STEP * this.reach)));
      if (goal.rotation) steps = Math.max(steps, Math.ceil(rotationAngleBetween(goodRotation, 9 * g, goal.rotation) / CONTINUATION_ANGLE));
    }
    return Math.min(steps, 1000);
  }

  /**
   * The continuation's targets at step k of K, s = k/K: positions p₀ + s (p₁ − p₀), rotations
   * exp(s [ω]×) R₀ with exp([ω]×) R₀ = R₁ (the rotation's geodesic, as slerp).
   */
  private setStepTargets(): void {
    const { problem, goodPosition, goodRotation, stepPosition, stepRotation } = this;
    const s = this.report.step / this.report.steps;
    const swapped = this.ownPosition.length > 0;
    for (let g = 0; g < problem.goals.length; g++) {
      // the goal's own target (the goals point at the step targets while the continuation runs)
      const position = swapped ? this.ownPosition[g] : problem.goals[g].position;
      const rotation = swapped ? this.ownRotation[g] : problem.goals[g].rotation;
      for (let i = 0; i < 3; i++) stepPosition[3 * g + i] = goodPosition[3 * g + i] + s * (position[i] - goodPosition[3 * g + i]);
      if (rotation) interpolateRotation(goodRotation, 9 * g, rotation, s, stepRotation, 9 * g);
    }
  }

  /** Points the goals at the continuation's targets (on) or back at their own arrays (off). */
  private useStepTargets(on: boolean): void {
    const { problem } = this;
    if (on && this.ownPosition.length === 0) {
      for (let g = 0; g < problem.goals.length; g++) {
        const goal = problem.goals[g];
        this.ownPosition.push(goal.position);
        this.ownRotation.push(goal.rotation);
        goal.position = this.stepPosition.subarray(3 * g, 3 * g + 3);
        if (goal.rotation) goal.rotation = this.stepRotation.subarray(9 * g, 9 * g + 9);
      }
    } else if (!on && this.ownPosition.length > 0) {
      for (let g = 0; g < problem.goals.length; g++) {
        problem.goals[g].position = this.ownPosition[g];
        problem.goals[g].rotation = this.ownRotation[g];
      }
      this.ownPosition.length = 0;
      this.ownRotation.length = 0;
    }
  }
}

/**
 * One null-space motion (see the header): Δθ = (I − J†J) z with J† = Jᵀ(JJᵀ + λ²I)⁻¹, z = −∇H + ∇ log w,
 * scaled so that no variable changes by more than NULL_SPACE_STEP; applied within the limits. `z` is
 * scratch of length dof. Nothing moves on a chain without more free variables than goal rows.
 */
export function nullSpaceMotion(problem: IkProblem, ws: JacobianWorkspace, z: Float64Array): void {
  const sk = problem.skeleton;
  const { m, n } = ws;
  // no self-motion without more free variables than goal rows
  let free = 0;
  for (let v = 0; v < n; v++) if (!problem.locked[v]) free++;
  if (free <= m) return;
  z.fill(0);
  // ∇ log w by forward differences, w = √det(JJᵀ): log w = Σ log Lᵢᵢ for the Cholesky factor L of JJᵀ
  if (n <= MANIPULABILITY_VARIABLES) {
    const h = 1e-6;
    const base = logManipulability(problem, ws);
    let largest = 0;
    for (let v = 0; v < n; v++) {
      if (problem.locked[v]) continue;
      const q = sk.q[v];
      sk.q[v] = q + h;
      sk.forward();
      z[v] = (logManipulability(problem, ws) - base) / h;
      sk.q[v] = q;
      largest = Math.max(largest, Math.abs(z[v]));
    }
    sk.forward();
    // a unit direction: the limits' term below is of size 1 too
    if (largest > 0 && Number.isFinite(largest)) for (let v = 0; v < n; v++) z[v] /= largest;
    else z.fill(0);
  }
  // −∂H/∂θᵥ = −(θᵥ − midᵥ) / halfᵥ² · halfᵥ: the distance from the centre as a fraction of the half-range
  for (let v = 0; v < n; v++) {
    const lo = sk.lower[v], hi = sk.upper[v];
    if (problem.locked[v] || !Number.isFinite(lo) || !Number.isFinite(hi) || !(hi > lo)) continue;
    const mid = 0.5 * (lo + hi), half = 0.5 * (hi - lo);
    z[v] -= (sk.q[v] - mid) / half;
  }
  // J at the pose (locked columns zero), and (I − J†J) z = z − Jᵀ (JJᵀ + λ²I)⁻¹ J z
  beginJacobianStep(problem, ws, null);
  const { J, JJt, factor } = ws;
  jjt(JJt, J, m, n);
  const lambda = 1e-3 * ws.reach;
  addScaledIdentity(JJt, JJt, m, lambda * lambda);
  if (!choleskyFactor(factor, JJt, m)) return;
  const w = ws.rowScratch2;
  mulJ(w, J, z, m, n);
  choleskySubstitute(w, factor, w, m);
  const dq = ws.dq;
  mulJt(dq, J, w, m, n);
  let largest = 0;
  for (let v = 0; v < n; v++) {
    dq[v] = problem.locked[v] ? 0 : z[v] - dq[v];
    const scale = sk.variableUnit[v] === VariableUnit.Length ? ws.reach : 1;
    largest = Math.max(largest, Math.abs(dq[v]) / scale);
  }
  if (!(largest > 0) || !Number.isFinite(largest)) return;
  sk.applyDelta(dq, Math.min(1, NULL_SPACE_STEP / largest), true);
  sk.forward();
}

/** log √det(JJᵀ) of the goals' Jacobian at the skeleton's frames (−Infinity at a singular pose). */
function logManipulability(problem: IkProblem, ws: JacobianWorkspace): number {
  const sk = problem.skeleton;
  const { m, n, J, JJt, factor } = ws;
  for (let g = 0; g < problem.goals.length; g++) analyticJacobian(sk, ws.goalEffector[g], ws.goalRows[g] as 3 | 6, ws.goalJ[g]);
  for (let v = 0; v < n; v++) if (problem.locked[v]) for (let i = 0; i < m; i++) J[i * n + v] = 0;
  jjt(JJt, J, m, n);
  if (!choleskyFactor(factor, JJt, m)) return -Infinity;
  let s = 0;
  for (let i = 0; i < m; i++) s += Math.log(factor[i * m + i]);
  return s;
}

/** The angle of R₀ᵀR₁ (radians), R₀ at a[o..o+9), both row-major. */
function rotationAngleBetween(a: Float64Array, o: number, b: Float64Array): number {
  // trace(R₀ᵀR₁) = Σ R₀[i][j] R₁[i][j] = 1 + 2 cos θ
  let t = 0;
  for (let i = 0; i < 9; i++) t += a[o + i] * b[i];
  return Math.acos(Math.max(-1, Math.min(1, 0.5 * (t - 1))));
}

/**
 * out = exp(s [ω]×) R₀ with exp([ω]×) R₀ = R₁ (row-major 3×3s; R₀ at a[o..], out at out[oo..]):
 * ω from M = R₁R₀ᵀ, θ = atan2(½|vee(M − Mᵀ)|, ½(tr M − 1)), ω = θ n̂; then Rodrigues' formula
 * exp(φ[n̂]×) = I + sin φ [n̂]× + (1 − cos φ)[n̂]×², φ = sθ.
 */
function interpolateRotation(a: Float64Array, o: number, b: Float64Array, s: number, out: Float64Array, oo: number): void {
  // M = R₁ R₀ᵀ: M[r][c] = Σₖ R₁[r][k] R₀[c][k]
  const M = scratchM;
  for (let r = 0; r < 3; r++) for (let c = 0; c < 3; c++) M[3 * r + c] = b[3 * r] * a[o + 3 * c] + b[3 * r + 1] * a[o + 3 * c + 1] + b[3 * r + 2] * a[o + 3 * c + 2];
  let vx = M[7] - M[5], vy = M[2] - M[6], vz = M[3] - M[1];
  const sin = 0.5 * Math.sqrt(vx * vx + vy * vy + vz * vz), cos = 0.5 * (M[0] + M[4] + M[8] - 1);
  const theta = Math.atan2(sin, cos);
  if (sin > 1e-9) { vx /= 2 * sin; vy /= 2 * sin; vz /= 2 * sin; }
  else if (cos < 0) {
    // θ ≈ π: the axis from the diagonal of M = 2n̂n̂ᵀ − I (its largest component positive)
    vx = Math.sqrt(Math.max(0, (M[0] + 1) / 2)); vy = Math.sqrt(Math.max(0, (M[4] + 1) / 2)); vz = Math.sqrt(Math.max(0, (M[8] + 1) / 2));
    if (vx >= vy && vx >= vz) { vy *= Math.sign(M[1] + M[3]) || 1; vz *= Math.sign(M[2] + M[6]) || 1; }
    else if (vy >= vz) { vx *= Math.sign(M[1] + M[3]) || 1; vz *= Math.sign(M[5] + M[7]) || 1; }
    else { vx *= Math.sign(M[2] + M[6]) || 1; vy *= Math.sign(M[5] + M[7]) || 1; }
  } else { vx = 1; vy = 0; vz = 0; } // no turn: any axis
  const phi = s * theta, sp = Math.sin(phi), cp1 = 1 - Math.cos(phi);
  // E = I + sin φ K + (1 − cos φ) K², K = [n̂]×
  const E = scratchE;
  E[0] = 1 - cp1 * (vy * vy + vz * vz); E[1] = -sp * vz + cp1 * vx * vy; E[2] = sp * vy + cp1 * vx * vz;
  E[3] = sp * vz + cp1 * vx * vy; E[4] = 1 - cp1 * (vx * vx + vz * vz); E[5] = -sp * vx + cp1 * vy * vz;
  E[6] = -sp * vy + cp1 * vx * vz; E[7] = sp * vx + cp1 * vy * vz; E[8] = 1 - cp1 * (vx * vx + vy * vy);
  for (let r = 0; r < 3; r++) for (let c = 0; c < 3; c++) out[oo + 3 * r + c] = E[3 * r] * a[o + c] + E[3 * r + 1] * a[o + 3 + c] + E[3 * r + 2] * a[o + 6 + c];
}

const scratchM = /* @__PURE__ */ new Float64Array(9);
const scratchE = /* @__PURE__ */ new Float64Array(9);
