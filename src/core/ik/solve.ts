/**
 * The iteration loop of the lecture's pseudo-code ("Iterate"): while the effector is not close enough
 * to the target, take one step of the chosen method. Shared by every solver.
 */
import type { IkProblem, Solver, SolverOptions, SolveStatus, StepTrace } from './types';
import { DEFAULT_OPTIONS } from './types';
import { mapLegacyOptions, presetOptions } from './registry';
import { hasPoseGoals, maxOrientationError, maxPositionError } from './goals';
import { RestartPoints } from './layers/restarts';

export { randomConfiguration, RESTART_CANDIDATES } from './layers/restarts';

export interface SolveResult {
  /** the final joint variables (a copy) */
  q: Float64Array;
  iterations: number;
  status: SolveStatus;
  positionError: number;
  orientationError: number;
  /** how many random restarts were used (0 = the first start succeeded or restarts were off) */
  restartsUsed: number;
  /** which run the result comes from: 0 the first start, r the r-th restart */
  run: number;
}

export interface SolveHooks {
  /** called after every iteration with the step's trace (owned by the workspace: copy to keep) */
  onStep?: (trace: StepTrace, iteration: number) => void;
  /** called as each run starts (0: the first start, r: the r-th restart), before its first step */
  onRun?: (run: number) => void;
  /** a workspace from solver.createWorkspace for this problem, to reuse across solves */
  workspace?: unknown;
  /** where to write the result's q (length skeleton.dof), instead of a new array: then result.q is this array */
  q?: Float64Array;
}

/** The option objects made by withDefaults: complete, so solve() can use them as they are. */
const complete = new WeakSet<object>([DEFAULT_OPTIONS]);

/**
 * The complete options (a new object): the variant's preset (./registry.ts; 'lecture' unless
 * `variant: 'enhanced'` is given), then every option given explicitly over it (undefined ones are
 * skipped), with today's renamed options mapped (registry.ts mapLegacyOptions).
 */
export function withDefaults(options: Partial<SolverOptions> = {}): SolverOptions {
  const given = mapLegacyOptions(options as Record<string, unknown>) as Partial<SolverOptions>;
  const full = presetOptions(given.variant === 'enhanced' ? 'enhanced' : 'lecture') as unknown as Record<string, unknown>;
  for (const key in given) {
    const value = (given as Record<string, unknown>)[key];
    if (value !== undefined && key !== 'variant') full[key] = value;
  }
  complete.add(full);
  return full as unknown as SolverOptions;
}

/**
 * The options solve() runs with: `partial` itself when it came from withDefaults (every key is
 * there; spreading them again on every call costs more than a small solve), else withDefaults(partial).
 */
function resolveOptions(partial: Partial<SolverOptions>): SolverOptions {
  return complete.has(partial) ? (partial as SolverOptions) : withDefaults(partial);
}

const NO_HOOKS: SolveHooks = {};

export function isConverged(problem: IkProblem, options: SolverOptions, positionError: number, orientationError: number, pose = hasPoseGoals(problem)): boolean {
  return positionError <= options.tolerance && (!pose || orientationError <= options.orientationTolerance);
}

/**
 * Runs `solver` from the skeleton's current q until every goal is within tolerance, the iteration cap,
 * or a stall; with `restarts`, tries again from random configurations (seeded, spread out: see
 * RestartPoints) and keeps the best.
 * Deterministic: the same problem, start and options give the same iterations bit for bit.
 */
export function solve(problem: IkProblem, solver: Solver, partial: Partial<SolverOptions> = DEFAULT_OPTIONS, hooks: SolveHooks = NO_HOOKS): SolveResult {
  const options = resolveOptions(partial);
  const sk = problem.skeleton;
  sk.clampToLimits();
  sk.forward();
  const workspace = hooks.workspace ?? solver.createWorkspace(problem, options);
  hooks.onRun?.(0);
  let best = runOnce(problem, solver, options, workspace, hooks);
  let restartsUsed = 0, bestRun = 0;
  if (best.status !== 'converged' && options.restarts > 0) {
    const bestQ = new Float64Array(sk.q);
    const random = mulberry32(options.seed);
    const restarts = new RestartPoints(sk.dof, options.restarts);
    restarts.add(problem, sk.q); // the first attempt's end
    for (let r = 1; r <= options.restarts; r++) {
      restarts.next(problem, random);
      hooks.onRun?.(r);
      const attempt = runOnce(problem, solver, options, workspace, hooks);
      restartsUsed = r;
      if (score(attempt) < score(best)) { best = attempt; bestQ.set(sk.q); bestRun = r; }
      if (attempt.status === 'converged') break;
      restarts.add(problem, sk.q);
    }
    sk.q.set(bestQ);
    sk.forward();
  }
  // written out field by field: on V8 a spread followed by more properties takes a slow path (≈ 3 µs)
  let q: Float64Array;
  if (hooks.q) { q = hooks.q; q.set(sk.q); } else q = new Float64Array(sk.q);
  return { q, iterations: best.iterations, status: best.status, positionError: best.positionError, orientationError: best.orientationError, restartsUsed, run: bestRun };
}

function score(r: { positionError: number; orientationError: number }): number {
  return r.positionError + r.orientationError;
}

function runOnce(problem: IkProblem, solver: Solver, options: SolverOptions, workspace: unknown, hooks: SolveHooks) {
  let positionError = maxPositionError(problem);
  let orientationError = maxOrientationError(problem);
  let iterations = 0;
  let status: SolveStatus = 'max-iterations';
  let slow = 0;
  let previous = positionError + orientationError;
  const pose = hasPoseGoals(problem);
  if (isConverged(problem, options, positionError, orientationError, pose)) status = 'converged';
  else {
    while (iterations < options.maxIterations) {
      const trace = solver.step(problem, workspace, options, hooks.onStep !== undefined);
      iterations++;
      hooks.onStep?.(trace, iterations);
      positionError = trace.errorAfter;
      orientationError = trace.orientationErrorAfter;
      if (isConverged(problem, options, positionError, orientationError, pose)) { status = 'converged'; break; }
      const total = positionError + orientationError;
      // stall: no meaningful improvement for stallIterations iterations in a row
      slow = previous - total <= options.stallThreshold * Math.max(previous, 1e-12) ? slow + 1 : 0;
      previous = Math.min(previous, total);
      if (slow >= options.stallIterations) { status = 'stalled'; break; }
    }
    if (status !== 'converged' && anyGoalOutOfReach(problem)) status = 'unreachable';
  }
  return { iterations, status, positionError, orientationError };
}

/** True when some goal lies beyond the reach bound of its effector, measured from the root joint. */
export function anyGoalOutOfReach(problem: IkProblem): boolean {
  const sk = problem.skeleton;
  for (const g of problem.goals) {
    let root = sk.effectorParent[g.effector];
    while (sk.parent[root] >= 0) root = sk.parent[root];
    const f = sk.jointFrame, b = 16 * root;
    const d = Math.hypot(g.position[0] - f[b + 12], g.position[1] - f[b + 13], g.position[2] - f[b + 14]);
    if (d > sk.reachUpperBound(g.effector) + 1e-12) return true;
  }
  return false;
}

/** A small seeded PRNG (mulberry32): deterministic restarts and tests. */
export function mulberry32(seed: number): () => number {
  let a = seed >>> 0;
  return () => {
    a = (a + 0x6d2b79f5) >>> 0;
    let t = a;
    t = Math.imul(t ^ (t >>> 15), t | 1);
    t ^= t + Math.imul(t ^ (t >>> 7), t | 61);
    return ((t ^ (t >>> 14)) >>> 0) / 4294967296;
  };
}
