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
import { pseudoInverseApplyIn, svd, type SvdWorkspace } from '../../math/linalg';
import type { JacobianWorkspace } from '../jacobianCommon';
import type { SolverOptions } from '../types';

/**
 * Δθ = J†e into `dq` (length n), from the SVD of J in `svdWs` (filled here), with the cut-off ratio
 * ratio[0] (a one-element array: V8 boxes a double passed to a function it does not inline); it is
 * raised to 1e-12/σ_max where that is larger (see the top).
 */
function pseudoInverseDeltaIn(dq: Float64Array, J: Float64Array, e: Float64Array, m: number, n: number, svdWs: SvdWorkspace, ratio: Float64Array): Float64Array {
  svd(J, m, n, svdWs); // J = U Σ Vᵀ
  const sMax = svdWs.r > 0 ? svdWs.sigma[0] : 0;
  if (sMax > 0 && ROUNDING / sMax > ratio[0]) ratio[0] = ROUNDING / sMax;
  return pseudoInverseApplyIn(dq, svdWs, e, ratio); // Σᵢ (uᵢ·e/σᵢ) vᵢ over σᵢ > max(cutoff·σ_max, 1e-12)
}

/** pseudoInverseDeltaIn for display (the lessons), with the cut-off ratio as a number. */
export function pseudoInverseDelta(dq: Float64Array, J: Float64Array, e: Float64Array, m: number, n: number, svdWs: SvdWorkspace, cutoff: number): Float64Array {
  return pseudoInverseDeltaIn(dq, J, e, m, n, svdWs, Float64Array.of(cutoff));
}

/** Singular values at or below this (metres per radian) are rounding (see the top). */
const ROUNDING = 1e-12;

/** The solver's step: Δθ into ws.dq (the SVD's σ stay in the workspace for the trace). */
export function lecturePseudoInverse(ws: JacobianWorkspace, options: SolverOptions): void {
  ws.cutoffRatio[0] = options.cutoff;
  pseudoInverseDeltaIn(ws.dq, ws.J, ws.e, ws.m, ws.n, ws.svd as SvdWorkspace, ws.cutoffRatio);
}
