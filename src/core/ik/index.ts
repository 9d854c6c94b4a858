/** The solvers by their CLI and URL names. */
import type { Solver, SolverName } from './types';
import { analyticSolver } from './analytic';
import { ccdSolver } from './ccd';
import { jacobianTransposeSolver } from './jacobianTranspose';
import { pseudoInverseSolver } from './pseudoInverse';
import { dlsSolver } from './dls';
import { sdlsSolver } from './sdls';
import { fabrikSolver } from './fabrik';

export const SOLVERS: Readonly<Record<SolverName, Solver>> = {
  analytic: analyticSolver,
  ccd: ccdSolver,
  'jacobian-transpose': jacobianTransposeSolver,
  'pseudo-inverse': pseudoInverseSolver,
  dls: dlsSolver,
  sdls: sdlsSolver,
  fabrik: fabrikSolver,
};

export * from './types';
export * from './goals';
export * from './solve';
export * from './history';
export * from './registry';
export * from './describeLayers';
