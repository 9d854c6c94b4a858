/**
 * Exercise answers that run a solver (build time). The solvers come from the core's registry, and
 * run the lecture variant (the core's default) unless an answer names `variant=enhanced` or a layer:
 * every option of src/core/ik/registry.ts OPTIONS is accepted by its name.
 */
import { SOLVERS } from './solverRegistry';
import { makeProblem } from '../../core/ik/goals';
import { solve, withDefaults } from '../../core/ik/solve';
import { elbowOf } from '../model/twoLink';
import type { IkProblem, Solver, SolverName, SolverOptions } from '../../core/ik/types';
import { parseAttributes } from '../attributes';
import type { ChainLibrary } from './chains';
import { AnswerError, type Args, type Computation } from './answerTypes';
import { num, nums } from './answerArgs';
import { IkLoop, type LoopMethod, type LoopSign } from '../model/ikLoop';
import { isSolverOption, parseOptionValue } from '../solverSettings';

/** The solver options among an answer's arguments (variant, lambda, ccdLookahead, …), checked by the registry. */
function solverOptions(args: Args): Partial<SolverOptions> {
  const options: Record<string, unknown> = {};
  for (const [key, raw] of Object.entries(args)) {
    if (!isSolverOption(key)) continue;
    try { options[key] = parseOptionValue(key, raw); } catch (error) { throw new AnswerError((error as Error).message); }
  }
  return options as Partial<SolverOptions>;
}

function solverNamed(name: string): Solver {
  const solver = SOLVERS[name as SolverName];
  if (!solver) throw new AnswerError(`unknown or unavailable solver ${name} (available: ${Object.keys(SOLVERS).join(', ')})`);
  return solver;
}

/** The problem of an answer: a preset chain at q, one position target. */
function problemOf(args: Args, chains: ChainLibrary): IkProblem {
  const sk = chains.skeleton(args.chain ?? 'planar2');
  if (args.q) sk.setQ(nums(args, 'q'));
  sk.clampToLimits(); sk.forward();
  const target = nums(args, 'target');
  while (target.length < 3) target.push(0);
  return makeProblem(sk, [{ position: target }]);
}

/** Runs a solver from q to target on a preset chain; returns the skeleton afterwards and the result. */
function runSolver(args: Args, chains: ChainLibrary) {
  const problem = problemOf(args, chains);
  const result = solve(problem, solverNamed(args.solver ?? 'ccd'), solverOptions(args));
  return { sk: problem.skeleton, result };
}

/** An answer's problem and its solver (solver=, default CCD) ready to step: options from the arguments, a workspace for them. */
function readySolver(args: Args, chains: ChainLibrary, name = args.solver ?? 'ccd') {
  const problem = problemOf(args, chains);
  const solver = solverNamed(name);
  const options = withDefaults(solverOptions(args));
  const ws = solver.createWorkspace(problem, options);
  return { problem, solver, options, ws };
}

/** A joint moving less than this in an iteration (radians, or metres for a slide) counts as still. */
const STILL = 1e-3;

/**
 * Steps a solver `iterations` times (no stopping rule: a race's view) and returns the last
 * iteration in which some joint variable changed by more than STILL, 0 if none did: after it, the
 * pose stands still. A pose that flips between two mirror images every iteration never stands still,
 * even when its error does not change.
 */
function lastMove(args: Args, chains: ChainLibrary, iterations: number): number {
  const { problem, solver, options, ws } = readySolver(args, chains);
  const sk = problem.skeleton;
  const before = Float64Array.from(sk.q);
  let last = 0;
  for (let i = 1; i <= iterations; i++) {
    solver.step(problem, ws, options);
    let change = 0;
    for (let v = 0; v < sk.dof; v++) change = Math.max(change, Math.abs(sk.q[v] - before[v]));
    before.set(sk.q);
    if (change > STILL) last = i;
  }
  return last;
}

/** The entries a=, b=, c=, d= of a comparison, each "solver key=value …" over the shared arguments (chain, q, target, common options). */
function entriesOf(args: Args): [string, Args][] {
  const keys = ['a', 'b', 'c', 'd'].filter((k) => args[k] !== undefined);
  if (keys.length < 2) throw new AnswerError('compare at least two settings: a="solver key=value" b="solver key=value" (c=, d= optional)');
  return keys.map((k) => {
    const { positional, named } = parseAttributes(args[k]);
    const shared: Args = { ...args };
    for (const other of ['a', 'b', 'c', 'd']) delete shared[other];
    return [k, { ...shared, ...named, solver: positional[0] ?? 'ccd' }];
  });
}

export const SOLVER_COMPUTATIONS: Record<string, Computation> = {
  ikloop: {
    summary: 'the lecture’s pseudo-code loop (../model/ikLoop.ts) run for 5 iterations on a planar chain: chain= q= target= method=pseudo-inverse|jacobian-transpose|dls sign=slide|corrected → "grows" or "shrinks" (the error)',
    run: (args, chains) => {
      const sk = chains.skeleton(args.chain ?? 'planar3');
      if (args.q) sk.setQ(nums(args, 'q'));
      const target = nums(args, 'target');
      while (target.length < 3) target.push(0);
      const loop = new IkLoop(sk, target, { method: (args.method ?? 'pseudo-inverse') as LoopMethod, sign: (args.sign ?? 'slide') as LoopSign, rows: [0, 1], maxIterations: 5 });
      for (let i = 0; i < 5 && !loop.done; i++) loop.stepIteration();
      const errors = loop.errors;
      return errors[errors.length - 1] > errors[0] ? 'grows' : 'shrinks';
    },
  },
  alpha: {
    summary: 'Buss’s optimal α of the first Jacobian-transpose step: chain= q= target=',
    run: (args, chains) => {
      const problem = problemOf(args, chains);
      const solver = solverNamed('jacobian-transpose');
      const options = withDefaults({}); // the lecture variant: Δθ = αJᵀe with Buss's α, nothing else
      const trace = solver.step(problem, solver.createWorkspace(problem, options), options);
      const alpha = trace.jacobian?.alpha;
      if (alpha === undefined) throw new AnswerError('the step reported no α');
      return alpha;
    },
  },
  elbow: {
    summary: 'which way a solver bends a two-link arm: chain=planar2 q="…" target="x,y" solver=ccd → "ccw" (bent counter-clockwise, θ2 ≥ 0) or "cw" (bent clockwise, θ2 < 0)',
    run: (args, chains) => {
      const { sk, result } = runSolver(args, chains);
      if (result.status !== 'converged') throw new AnswerError(`the solver did not converge (${result.status}): pick another start or target`);
      return elbowOf(sk.q[1]);
    },
  },
  iterations: {
    summary: 'iterations a solver needs: chain= q= target= solver= [options, e.g. damping=0.2] (must converge)',
    run: (args, chains) => {
      const { result } = runSolver(args, chains);
      if (result.status !== 'converged') throw new AnswerError(`the solver did not converge (${result.status})`);
      return result.iterations;
    },
  },
  faster: {
    summary: 'which of two to four solver settings gets there first: chain= q= target= a="solver key=value" b="…" [c="…" d="…"] [by=converge|settle iterations=N] → "a", "b", … (by=converge, the default: the fewest iterations to 1 mm; by=settle: the earliest iteration after which no joint moves more than 1 mrad, within N = 100 iterations)',
    run: (args, chains) => {
      const by = args.by ?? 'converge';
      if (by !== 'converge' && by !== 'settle') throw new AnswerError('by is converge or settle');
      const iterations = args.iterations ? num(args, 'iterations') : 100;
      const counts = entriesOf(args).map(([key, entry]) => {
        if (by === 'settle') {
          const last = lastMove(entry, chains, iterations);
          return [key, last < iterations ? last : Infinity] as const;
        }
        const { result } = runSolver(entry, chains);
        return [key, result.status === 'converged' ? result.iterations : Infinity] as const;
      });
      const best = Math.min(...counts.map(([, n]) => n));
      const winners = counts.filter(([, n]) => n === best);
      if (best === Infinity) throw new AnswerError(`none of them ${by === 'settle' ? `stands still within ${iterations} iterations` : 'converges'}: not a good question`);
      if (winners.length > 1) throw new AnswerError(`${winners.map(([k]) => k).join(' and ')} take the same number of iterations: not a good question`);
      return winners[0][0];
    },
  },
  steady: {
    summary: 'whether a solver’s pose comes to rest: chain= q= target= solver= [options] iterations=N (default 40) → "settles" (no joint moves more than 1 mrad in the last half of the N iterations) or "jitters"',
    run: (args, chains) => {
      const iterations = args.iterations ? num(args, 'iterations') : 40;
      return lastMove(args, chains, iterations) <= iterations / 2 ? 'settles' : 'jitters';
    },
  },
  moves: {
    summary: 'whether a solver moves the joints at all: chain= q= target= solver= [options] iterations=N (default 30) → "moves" (some joint changes by more than 1e-9 in N iterations) or "stays"',
    run: (args, chains) => {
      const { problem, solver, options, ws } = readySolver(args, chains);
      const start = Float64Array.from(problem.skeleton.q);
      const iterations = args.iterations ? num(args, 'iterations') : 30;
      for (let i = 0; i < iterations; i++) solver.step(problem, ws, options);
      return problem.skeleton.q.some((x, v) => Math.abs(x - start[v]) > 1e-9) ? 'moves' : 'stays';
    },
  },
  'error-rises': {
    summary: 'whether a solver’s error ever goes up from one iteration to the next: chain= q= target= solver= [options] iterations=N (default 30) → "rises" or "never"',
    run: (args, chains) => {
      const { problem, solver, options, ws } = readySolver(args, chains);
      const iterations = args.iterations ? num(args, 'iterations') : 30;
      for (let i = 0; i < iterations; i++) {
        const trace = solver.step(problem, ws, options);
        if (trace.errorAfter > trace.errorBefore) return 'rises';
      }
      return 'never';
    },
  },
  'first-sweep': {
    summary: 'the joint that turns the most (or the least) in CCD’s first sweep: chain= q= target= [options] out=most|least → that joint’s name',
    run: (args, chains) => {
      const { problem, solver, options, ws } = readySolver(args, chains, 'ccd');
      const trace = solver.step(problem, ws, options);
      const turns = trace.substeps ?? [];
      if (turns.length === 0) throw new AnswerError('the sweep turned no joint');
      const sorted = [...turns].sort((x, y) => Math.abs(y.angle) - Math.abs(x.angle));
      const chosen = (args.out ?? 'most') === 'least' ? sorted[sorted.length - 1] : sorted[0];
      return problem.skeleton.jointNames[chosen.joint];
    },
  },
};
