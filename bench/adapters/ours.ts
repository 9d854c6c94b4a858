/**
 * The project's solvers behind the benchmark's adapter: `solve` from src/core/ik with one reused
 * workspace, in the variant the configuration names (`withDefaults({ variant, ...options })`: the
 * variant's preset, then any investigation's options over it).
 */
import { Skeleton } from '../../src/core/chain/skeleton';
import type { ChainDescription } from '../../src/core/chain/types';
import { SOLVERS, makeProblem, solve, withDefaults, type IkProblem, type SolverName, type SolverOptions } from '../../src/core/ik/index';
import type { PositionAdapter } from './types';
import type { Variant } from '../lib/config';

/** What one iteration (one `step`) is, per solver (../shared/bench/README.md asks to say it). */
export const OUR_ITERATION: Readonly<Record<SolverName, string>> = {
  analytic: 'one closed-form solve (law of cosines)',
  ccd: 'one CCD sweep over all joints, tip to root',
  'jacobian-transpose': 'one Jacobian-transpose step (Buss α)',
  'pseudo-inverse': 'one pseudo-inverse step (SVD)',
  dls: 'one damped-least-squares step',
  sdls: 'one selectively-damped-least-squares step (SVD)',
  fabrik: 'one FABRIK pass (forward and backward)',
};

/** What the enhanced variant adds to one iteration, where it changes what an iteration is. */
const ENHANCED_ITERATION: Partial<Record<SolverName, string>> = {
  ccd: 'with the one-joint look-ahead on chains of up to 32 variables (a look-ahead sweep that does not lower the error is redone plainly), root to tip toward a target out of reach',
  fabrik: 'on the joints: each joint fitted to the points by its own axis, the rigid inner side moved as one',
};

/** What one iteration is for our solver in that variant (null: the analytic solver, which has none). */
export function ourIteration(name: SolverName, variant: Variant | null): string {
  const extra = variant === 'enhanced' ? ENHANCED_ITERATION[name] : undefined;
  return extra ? `${OUR_ITERATION[name]}, ${extra}` : variant === 'lecture' && name === 'fabrik' ? 'one FABRIK iteration on the joint positions (Aristidou & Lasenby 2011, Algorithm 1), then the joint angles' : OUR_ITERATION[name];
}

export function oursAdapter(name: SolverName, variant: Variant | null, chain: ChainDescription, targets: Float64Array[], options: Partial<SolverOptions> = {}): PositionAdapter & { skeleton: Skeleton; problems: IkProblem[] } {
  const sk = new Skeleton(chain);
  const solver = SOLVERS[name];
  if (!solver) throw new Error(`unknown solver ${name}`);
  const opts = withDefaults(variant ? { variant, ...options } : options);
  const problems = targets.map((t) => makeProblem(sk, [{ position: t }]));
  const workspace = solver.createWorkspace(problems[0] ?? makeProblem(sk, [{ position: [0, 0, 0] }]), opts);
  const zeros = new Float64Array(sk.dof);
  // the workspace and the result's q reused across solves (solve()'s hooks), as a page or a game loop would
  const hooks = { workspace, q: new Float64Array(sk.dof) };
  let lastError = NaN;
  return {
    name,
    label: variant ? `ours: ${name} (${variant})` : `ours: ${name}`,
    iteration: ourIteration(name, variant),
    joints: 'hinges',
    settings: variant ? { variant, ...options } : { ...options },
    skeleton: sk,
    problems,
    solve(i) {
      // the straight start; solve() itself clamps q and runs forward kinematics first (setQ would run them twice)
      sk.q.set(zeros);
      const r = solve(problems[i], solver, opts, hooks);
      lastError = r.positionError;
      return r.iterations;
    },
    setCounting() { /* iterations come with every solve */ },
    final(out) {
      sk.effectorPosition(0, out);
      let finite = Number.isFinite(lastError);
      for (let v = 0; v < sk.dof; v++) if (!Number.isFinite(sk.q[v])) finite = false;
      return finite && Number.isFinite(out[0]) && Number.isFinite(out[1]) && Number.isFinite(out[2]);
    },
    limitViolations() {
      let n = 0;
      for (let v = 0; v < sk.dof; v++) if (!(sk.q[v] >= sk.lower[v] - 1e-12 && sk.q[v] <= sk.upper[v] + 1e-12)) n++;
      return n;
    },
  };
}
