/**
 * Test helpers for the IK solvers' tests (ik-ccd, ik-fabrik, ik-jacobian, layers): the benchmark's
 * shared target files, the closest distance a chain can reach, and checks on a skeleton's state.
 */
import { readFileSync } from 'node:fs';
import { join } from 'node:path';
import { expect } from 'vitest';
import type { Skeleton } from '../../src/core/chain/skeleton';
import { maxPositionError } from '../../src/core/ik/goals';
import { IkHistory } from '../../src/core/ik/history';
import { solve } from '../../src/core/ik/solve';
import type { IkProblem, Solver, SolverOptions } from '../../src/core/ik/types';

/** One case of a target file: the joint variables it was made from, and the pose they reach. */
export interface TargetCase { q: number[]; position: [number, number, number]; rotation?: number[][] }
/** A file of bench/targets: reachable cases and unreachable positions (bench/README.md). */
export interface TargetFile { reach_upper_bound: number; reachable: TargetCase[]; unreachable: { position: [number, number, number] }[] }

/** Reads bench/targets/<name>.json. */
export function loadTargets(name: string): TargetFile {
  return JSON.parse(readFileSync(join(__dirname, '..', '..', 'bench', 'targets', `${name}.json`), 'utf8')) as TargetFile;
}

/**
 * The closest distance the chain can reach to t (bench README): planar chains |t| − reach; spatial7
 * and the snakes (first joint about z at the origin, so the second joint stays on the circle of
 * radius L1 in the XY plane) |t − c| − (reach − L1), c the point of that circle nearest t.
 */
export function closestReachable(name: string, t: number[], reach: number, sk: Skeleton): number {
  if (name.startsWith('planar')) return Math.hypot(t[0], t[1], t[2]) - reach;
  const L1 = Math.hypot(sk.origin[16 + 12], sk.origin[16 + 13], sk.origin[16 + 14]);
  const rxy = Math.hypot(t[0], t[1]);
  return Math.hypot(t[0] - (t[0] / rxy) * L1, t[1] - (t[1] / rxy) * L1, t[2]) - (reach - L1);
}

/** Every joint variable inside its limits. */
export function withinLimits(sk: Skeleton): boolean {
  for (let v = 0; v < sk.dof; v++) if (!(sk.q[v] >= sk.lower[v] && sk.q[v] <= sk.upper[v])) return false;
  return true;
}

/** No NaN or infinity in a. */
export function allFinite(a: ArrayLike<number>): boolean {
  for (let i = 0; i < a.length; i++) if (!Number.isFinite(a[i])) return false;
  return true;
}

/**
 * Solves the problem `build()` makes twice, recording every iteration, and expects both records to be
 * the same bit for bit; returns the first run's problem and record.
 */
export function recordTwiceAlike(build: () => IkProblem, solver: Solver, options: SolverOptions): { problem: IkProblem; history: IkHistory } {
  const run = () => {
    const problem = build();
    const history = new IkHistory();
    history.reset(problem.skeleton, maxPositionError(problem), 0);
    solve(problem, solver, options, { onStep: (t) => history.push(problem.skeleton, t) });
    return { problem, history };
  };
  const a = run(), b = run();
  expect(a.history.length).toBe(b.history.length);
  for (let i = 0; i < a.history.length; i++) expect(Array.from(a.history.entries[i].q)).toEqual(Array.from(b.history.entries[i].q));
  return a;
}
