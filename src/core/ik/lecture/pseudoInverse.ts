/**
 * The pseudo-inverse, lecture variant (slide "Inverting the Jacobian – Pseudo-inverse"; Buss 2009 §5):
 *
 *   Δθ = J† e,   J† = V Σ† Uᵀ from the singular value decomposition J = U Σ Vᵀ
 *   J† e = Σᵢ (uᵢ · e / σᵢ) vᵢ   over the σᵢ > cutoff · σ_max (a σ at or below it, or σ = 0, counts as 0)
 *
 * A σ at or below 1e-12 m/rad counts as 0 too: J's entries are rounded to about 1e-16 of the chain's
 * size, so where every entry is that small (the effector on every joint's axis) σ_max itself is
 * rounding, and its 1/σ sent a joint to its limit (a step of 1e16 rad).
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
  const sMax = svdWs.r > 0 ? svdWs.sigma[0] : 0;
  return pseudoInverseApply(dq, svdWs, e, sMax > 0 ? Math.max(cutoff, ROUNDING / sMax) : cutoff); // Σᵢ (uᵢ·e/σᵢ) vᵢ over σᵢ > max(cutoff·σ_max, 1e-12)
}

/** Singular values at or below this (metres per radian) are rounding (see the top). */
const ROUNDING = 1e-12;

/** The solver's step: Δθ into ws.dq (the SVD's σ stay in the workspace for the trace). */
export function lecturePseudoInverse(ws: JacobianWorkspace, options: SolverOptions): void {
  pseudoInverseDelta(ws.dq, ws.J, ws.e, ws.m, ws.n, ws.svd as SvdWorkspace, options.cutoff);
}
