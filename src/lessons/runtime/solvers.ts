/**
 * The core's solvers, for the lesson widgets: every `*Solver` exported by a solver file of
 * src/core/ik (found by Vite at build time, so a solver still being written is simply absent).
 */
import type { Solver, SolverName } from '../../core/ik/types';
import { SOLVER_LABELS } from '../../core/ik/registry';

const modules = import.meta.glob<Record<string, unknown>>(
  ['../../core/ik/ccd.ts', '../../core/ik/fabrik.ts', '../../core/ik/jacobianTranspose.ts', '../../core/ik/pseudoInverse.ts', '../../core/ik/dls.ts', '../../core/ik/sdls.ts', '../../core/ik/analytic.ts'],
  { eager: true },
);

export const SOLVERS: Partial<Record<SolverName, Solver>> = {};
for (const module of Object.values(modules)) {
  for (const value of Object.values(module)) {
    const solver = value as Solver;
    if (solver && typeof solver === 'object' && typeof solver.step === 'function' && typeof solver.name === 'string') SOLVERS[solver.name] = solver;
  }
}

/** The solvers' full names, as the lecture spells them (the core's registry). */
export { SOLVER_LABELS } from '../../core/ik/registry';

export function solverFor(name: SolverName): Solver {
  const solver = SOLVERS[name];
  if (!solver) throw new Error(`the ${SOLVER_LABELS[name] ?? name} solver is not available in this build yet`);
  return solver;
}
