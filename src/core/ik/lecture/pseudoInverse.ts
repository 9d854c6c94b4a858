/**
 * The pseudo-inverse, lecture variant (slide "Inverting the Jacobian – Pseudo-inverse"; Buss 2009 §5):
 *
 *   Δθ = J† e,   J† = V Σ† Uᵀ from the singular value decomposition J = U Σ Vᵀ
 *   J† e = Σᵢ (uᵢ · e / σᵢ) vᵢ   over the σᵢ > cutoff · σ_max (a σ at or below it, or σ = 0, counts as 0)
 *
 * J†e is the smallest joint change whose linear prediction JΔθ comes closest to e. Near a singular
 * pose a small σᵢ gives a large 1/σᵢ: the steps jump and the chain jitters, which is what DLS is for.
 */
import { pseudoInverseApply, svd, type SvdWorkspace } from '../../math/linalg';
import type { JacobianWorkspace } from '../jacobianCommon';
import type { SolverOptions } from '../types';

/** Δθ = J†e into `dq` (length n), from the SVD of J in `svdWs` (filled here), with the cut-off ratio. */
export function pseudoInverseDelta(dq: Float64Array, J: Float64Array, e: Float64Array, m: number, n: number, svdWs: SvdWorkspace, cutoff: number): Float64Array {
  svd(J, m, n, svdWs); // J = U Σ Vᵀ
  return pseudoInverseApply(dq, svdWs, e, cutoff); // Σᵢ (uᵢ·e/σᵢ) vᵢ
}

/** The solver's step: Δθ into ws.dq (the SVD's σ stay in the workspace for the trace). */
export function lecturePseudoInverse(ws: JacobianWorkspace, options: SolverOptions): void {
  pseudoInverseDelta(ws.dq, ws.J, ws.e, ws.m, ws.n, ws.svd as SvdWorkspace, options.cutoff);
}
