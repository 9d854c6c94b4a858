/**
 * The Jacobian transpose method (lecture: "Inverting the Jacobian – Transpose"; Buss §4).
 *
 *   Δθ = α Jᵀ e
 *
 * Jᵀe is the direction in which the squared error ½|e|² falls fastest (its negative gradient), so
 * this is gradient descent, with no matrix to invert: cheap per step, but slow to close the last
 * millimetres (it needs many more iterations than the other methods).
 *
 * α, the step length (options.alphaMode):
 * - 'optimal' (Buss §4): α = ⟨e, JJᵀe⟩ / ⟨JJᵀe, JJᵀe⟩. To first order a step Δθ moves the effector
 *   by JΔθ = α JJᵀe, leaving the error e − α JJᵀe; this α minimises |e − α JJᵀe|² (set the
 *   derivative −2⟨e − αJJᵀe, JJᵀe⟩ to zero). α = 0 when JJᵀe = 0 (the gradient vanishes).
 * - 'fixed': α = options.alpha.
 * Then, as in Buss's code, the error is clamped beforehand (options.clampDistance) and the largest
 * joint change afterwards (options.maxStep): Δθ ← Δθ · min(1, maxStep / max|Δθᵢ|). As for every
 * Jacobian method here, a step that does not lower the error is halved (jacobianCommon.ts
 * finishJacobianStep): with the optimal α that happens only where the error surface curves more than
 * the linear model J predicts, as when the chain stretches toward a target out of reach.
 *
 * Targets out of reach (one position goal beyond the chain's reach bound): there gradient descent
 * straightens the chain very slowly (the merit is nearly flat along the bends), so the step is the
 * regularized Newton step of ./newtonStretch.ts instead, (H + μI)Δθ = Jᵀe, where H + μI is positive
 * definite (the trace's `newton` says which step was taken; its α is then 0).
 *
 * One iteration: one Jacobian, two products (Jᵀe, then J(Jᵀe) for α), one forward kinematics (out of
 * reach: the O(n) Newton elimination instead of α).
 */
import { jjt } from '../math/linalg';
import { lectureJacobianStep } from './lecture/jacobianStep';
import { lectureTranspose } from './lecture/transpose';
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

/** Δθ = α Jᵀe into ws.dq (the lecture's rule, ./lecture/transpose.ts), α into the trace. */
function transposeDirection(_problem: IkProblem, ws: JacobianWorkspace, options: SolverOptions): void {
  lectureTranspose(ws, options);
}

export const jacobianTransposeSolver: Solver = {
  name: 'jacobian-transpose',
  options: ['alphaMode', 'alpha', 'lineSearch', 'newtonStretch', 'saddleEscape', 'limitBlocking', 'limitWrap', 'maxStep', 'clampDistance'],
  createWorkspace(problem: IkProblem): JacobianWorkspace {
    return createJacobianWorkspace(problem, 'jacobian-transpose', { svd: false, scalar: 'alpha' });
  },
  step(problem: IkProblem, workspace: unknown, options: SolverOptions): JacobianStepTrace {
    const ws = workspace as JacobianWorkspace;
    if (lectureStepFor('jacobian-transpose', options, ws.variantMemo)) {
      lectureJacobianStep(problem, ws, options, lectureTranspose);
      setManipulabilityFromGram(ws, jjt(ws.JJt, ws.J, ws.m, ws.n), ws.factor);
      return ws.trace;
    }
    beginEnhancedStep(ws, options);
    beginJacobianStep(problem, ws, options);
    // α Jᵀe, or out of reach the Newton step (then α = 0); limit passes (jacobianCommon.ts)
    jacobianDirection(problem, ws, options, transposeDirection);
    if (ws.newton !== null && ws.newton.taken) ws.trace.jacobian.alpha = 0;
    setManipulabilityFromGram(ws, jjt(ws.JJt, ws.J, ws.m, ws.n), ws.factor);
    return finishJacobianStep(problem, ws, options);
  },
};
