/**
 * The Jacobian transpose, lecture variant (slide "Inverting the Jacobian – Transpose"; Buss 2009 §4):
 *
 *   Δθ = α Jᵀ e,   α = ⟨e, JJᵀe⟩ / ⟨JJᵀe, JJᵀe⟩   (Buss's optimal α), or a fixed α
 *
 * Jᵀe is the direction in which ½|e|² falls fastest (its negative gradient). To first order the step
 * moves the effector by JΔθ = αJJᵀe, leaving e − αJJᵀe; Buss's α minimises the length of that
 * (set d/dα |e − αJJᵀe|² = 0). α = 0 when JJᵀe = 0, and when Jᵀe = 0 (a stationary point such as a
 * saddle), also to rounding: |Jᵀe| ≤ 1e-12 max(‖J‖, 1 m)|e|. (There Jᵀe is rounding noise, and a joint
 * that cannot move the effector, with a zero column of J, made JJᵀe nearly 0 too: α reached 1e40 and
 * the step 1e19 rad. The 1 m: J's entries are rounded to about 1e-16 of the chain's size, so a J whose
 * every entry is that small, the effector on every axis, is all rounding.)
 */
import { mulJ, mulJt } from '../../math/linalg';
import type { JacobianWorkspace } from '../jacobianCommon';
import type { SolverOptions } from '../types';

/** The α to use: Buss's optimal one, or a fixed one (the solver's options have this shape). */
interface StepLength { alphaMode: 'optimal' | 'fixed'; alpha: number }

/**
 * Δθ = αJᵀe into `dq` (length n) for the m×n row-major J; `jjte` (length m) receives JJᵀe; α goes into
 * out.alpha: `length.alpha` when fixed, else Buss's optimal one. (The numbers go through objects, not
 * arguments and a return value: V8 boxes a double passed to or returned from a function it does not
 * inline, and a solver's step must allocate nothing.)
 */
function transposeDeltaInto(out: { alpha?: number }, dq: Float64Array, J: Float64Array, e: Float64Array, m: number, n: number, jjte: Float64Array, length: StepLength): void {
  mulJt(dq, J, e, m, n); // Jᵀe
  if (length.alphaMode === 'optimal') {
    mulJ(jjte, J, dq, m, n); // JJᵀe = J(Jᵀe)
    let num = 0, den = 0, ee = 0, JJ = 0;
    for (let i = 0; i < m; i++) { num += e[i] * jjte[i]; den += jjte[i] * jjte[i]; ee += e[i] * e[i]; } // ⟨e, JJᵀe⟩, ⟨JJᵀe, JJᵀe⟩, |e|²
    for (let k = 0; k < m * n; k++) JJ += J[k] * J[k]; // ‖J‖² (Frobenius)
    out.alpha = den > 0 && num > 1e-24 * Math.max(JJ, 1) * ee ? num / den : 0; // (⟨e, JJᵀe⟩ = |Jᵀe|²)
  } else out.alpha = length.alpha;
  // α read back from `out`, not kept in a local set in both branches: a local merging the options'
  // α, which may be stored boxed, with the computed one is boxed too, 16 bytes a step
  // (../jacobianCommon.ts, "Allocation")
  const a = out.alpha as number;
  for (let v = 0; v < n; v++) dq[v] *= a;
}

/** transposeDeltaInto for display (the lessons): returns α; `alpha` given means a fixed α. */
export function transposeDelta(dq: Float64Array, J: Float64Array, e: Float64Array, m: number, n: number, jjte: Float64Array, alpha?: number): number {
  const out = { alpha: 0 };
  transposeDeltaInto(out, dq, J, e, m, n, jjte, alpha === undefined ? { alphaMode: 'optimal', alpha: 0 } : { alphaMode: 'fixed', alpha });
  return out.alpha;
}

/** The solver's step: Δθ into ws.dq, α into the trace. */
export function lectureTranspose(ws: JacobianWorkspace, options: SolverOptions): void {
  transposeDeltaInto(ws.trace.jacobian, ws.dq, ws.J, ws.e, ws.m, ws.n, ws.rowScratch, options);
}
