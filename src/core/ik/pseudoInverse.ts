/**
 * The pseudo-inverse method (lecture: "Inverting the Jacobian – Pseudo-inverse"; Buss §5).
 *
 *   Δθ = J† e,   J† = V Σ† Uᵀ  from the singular value decomposition J = U Σ Vᵀ
 *
 * J† e is the smallest joint change whose linear prediction J Δθ comes closest to e: it solves
 * J Δθ = e exactly when e is reachable to first order, and in the least-squares sense otherwise. The
 * slide's J† = (JᵀJ)⁻¹Jᵀ holds only when J has full column rank (as many independent rows as joints:
 * rarely, since a chain usually has more joints than goal rows). The SVD form holds for every J:
 * redundant (n > m), over-determined (n < m) or rank-deficient:
 *
 *   J† e = Σᵢ (uᵢ · e / σᵢ) vᵢ   over the singular values σᵢ > cutoff · σ_max
 *
 * The cut-off (options.cutoff, Buss's 0.01) treats tiny singular values as zero: near a singularity
 * 1/σᵢ explodes, and with the cut-off that direction is simply not used. From the straight start (a
 * singular pose: the chain cannot move along itself) the step still moves the effector sideways,
 * which bends the chain and makes the other directions available. The largest joint change is then
 * clamped (options.maxStep), since just above the cut-off 1/σ can still be large, and a step that
 * does not lower the error is halved (jacobianCommon.ts finishJacobianStep).
 *
 * Two consequences of the cut-off worth seeing in the playground: a chain stretching toward a target
 * out of reach stops slightly bent (the straightening direction's σ drops below the cut-off before
 * it is straight), and a goal whose solution is itself near-singular (a Puma with its wrist straight)
 * is approached only to within what the dropped directions leave over.
 *
 * The first of these no longer shows with the default solver: for one position goal beyond the
 * chain's reach bound the step is the regularized Newton step of ./newtonStretch.ts instead,
 * (H + μI)Δθ = Jᵀe with the full Hessian H, wherever H + μI is positive definite (the trace's
 * `newton` says which step was taken; the SVD is still computed, for the trace's σ).
 *
 * One iteration: one Jacobian, one SVD of the m×n J (../math/linalg.ts, one-sided Jacobi), one
 * forward kinematics.
 */
import { svd, type SvdWorkspace } from '../math/linalg';
import { lectureJacobianStep } from './lecture/jacobianStep';
import { lecturePseudoInverse } from './lecture/pseudoInverse';
import { lectureStepFor } from './registry';
import {
  beginEnhancedStep,
  beginJacobianStep,
  createJacobianWorkspace,
  finishJacobianStep,
  jacobianDirection,
  setManipulabilityFromSigma,
  type JacobianStepTrace,
  type JacobianWorkspace,
} from './jacobianCommon';
import type { IkProblem, Solver, SolverOptions } from './types';

/** Δθ = J† e into ws.dq: the lecture's rule (./lecture/pseudoInverse.ts), as the enhanced loop calls a method. */
function pseudoInverseDirection(_problem: IkProblem, ws: JacobianWorkspace, options: SolverOptions): void {
  lecturePseudoInverse(ws, options);
}

export const pseudoInverseSolver: Solver = {
  name: 'pseudo-inverse',
  options: ['cutoff', 'lineSearch', 'newtonStretch', 'saddleEscape', 'limitBlocking', 'limitWrap', 'maxStep'],
  createWorkspace(problem: IkProblem): JacobianWorkspace {
    return createJacobianWorkspace(problem, 'pseudo-inverse', { svd: true, scalar: 'none' });
  },
  step(problem: IkProblem, workspace: unknown, options: SolverOptions): JacobianStepTrace {
    const ws = workspace as JacobianWorkspace;
    if (lectureStepFor('pseudo-inverse', options, ws.variantMemo)) {
      lectureJacobianStep(problem, ws, options, lecturePseudoInverse);
      if (ws.errorNorm === 0) svd(ws.J, ws.m, ws.n, ws.svd as SvdWorkspace); // (no step: the trace's σ still)
      setManipulabilityFromSigma(ws, ws.sigma as Float64Array);
      return ws.trace;
    }
    beginEnhancedStep(ws, options);
    beginJacobianStep(problem, ws, null);
    // J†e, or out of reach the Newton step; limit passes (jacobianCommon.ts)
    jacobianDirection(problem, ws, options, pseudoInverseDirection);
    // a Newton step needs no SVD; the trace's σ and manipulability still do
    if (ws.newton !== null && ws.newton.taken) svd(ws.J, ws.m, ws.n, ws.svd as SvdWorkspace);
    setManipulabilityFromSigma(ws, ws.sigma as Float64Array);
    return finishJacobianStep(problem, ws, options);
  },
};
