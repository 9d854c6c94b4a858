/**
 * The Jacobian transpose, lecture variant (slide "Inverting the Jacobian – Transpose"; Buss 2009 §4):
 *
 *   Δθ = α Jᵀ e,   α = ⟨e, JJᵀe⟩ / ⟨JJᵀe, JJᵀe⟩   (Buss's optimal α), or a fixed α
 *
 * Jᵀe is the direction in which ½|e|² falls fastest (its negative gradient). To first order the step
 * moves the effector by JΔθ = αJJᵀe, leaving e − αJJᵀe; Buss's α minimises the length of that
 * (set d/dα |e − αJJᵀe|² = 0). α = 0 when JJᵀe = 0.
 */
import { mulJ, mulJt } from '../../math/linalg';
import type { JacobianWorkspace } from '../jacobianCommon';
import type { SolverOptions } from '../types';

/**
 * Δθ = αJᵀe into `dq` (length n) for the m×n row-major J; `jjte` (length m) receives JJᵀe. Returns α:
 * `alpha` when given (a fixed α), else Buss's optimal one.
 */
export function transposeDelta(dq: Float64Array, J: Float64Array, e: Float64Array, m: number, n: number, jjte: Float64Array, alpha?: number): number {
  mulJt(dq, J, e, m, n); // Jᵀe
  let a = alpha ?? 0;
  if (alpha === undefined) {
    mulJ(jjte, J, dq, m, n); // JJᵀe = J(Jᵀe)
    let num = 0, den = 0;
    for (let i = 0; i < m; i++) { num += e[i] * jjte[i]; den += jjte[i] * jjte[i]; } // ⟨e, JJᵀe⟩, ⟨JJᵀe, JJᵀe⟩
    a = den > 0 ? num / den : 0;
  }
  for (let v = 0; v < n; v++) dq[v] *= a;
  return a;
}

/** The solver's step: Δθ into ws.dq, α into the trace. */
export function lectureTranspose(ws: JacobianWorkspace, options: SolverOptions): void {
  ws.trace.jacobian.alpha = transposeDelta(ws.dq, ws.J, ws.e, ws.m, ws.n, ws.rowScratch, options.alphaMode === 'fixed' ? options.alpha : undefined);
}
