/**
 * The three ways of inverting the Jacobian that lesson 8 compares side by side, as one-shot functions
 * of a given J (m×n, row-major) and error e (length m): the slide's (JᵀJ)⁻¹Jᵀ taken literally, the
 * right inverse Jᵀ(JJᵀ)⁻¹, and (in the widgets) the SVD pseudo-inverse J†. No solver computes the
 * first two, so they live here, built from the core's linear algebra; the pseudo-inverse, the
 * transpose and DLS steps are the core's own lecture functions (src/core/ik/lecture/: transpose.ts
 * transposeDelta, pseudoInverse.ts pseudoInverseDelta, dls.ts dlsDelta), which the widgets call.
 * Checked in tests/lessons/lecture-formulas.test.ts. No DOM. Allocates (these are for display, once per
 * redraw, not for a solver's inner loop).
 */
import { createSvdWorkspace, luSolve, matTransposeMul, mulJt, svd, type SvdWorkspace } from '../../core/math/linalg';
import { dlsDelta } from '../../core/ik/lecture/dls';

export function svdOf(J: Float64Array, m: number, n: number): SvdWorkspace {
  const ws = createSvdWorkspace(m, n);
  svd(J, m, n, ws);
  return ws;
}

/**
 * The slide's formula taken literally, Δθ = (JᵀJ)⁻¹Jᵀe: the left inverse. It exists only when JᵀJ
 * (n×n) is invertible, i.e. J has full column rank, which needs at least as many rows as joints.
 * Returns null when JᵀJ is singular (for every redundant chain, n > m).
 */
export function slidePseudoInverseStep(J: Float64Array, m: number, n: number, e: Float64Array): Float64Array | null {
  const JtJ = matTransposeMul(new Float64Array(n * n), J, J, n, m, n);
  const Jte = mulJt(new Float64Array(n), J, e, m, n);
  const out = new Float64Array(n);
  // LU with pivoting, so that "singular" is decided by the factorisation, not by a guess; then a
  // relative check, because rounding can leave a tiny non-zero pivot in an exactly singular JᵀJ
  if (!luSolve(out, JtJ, Jte, n, new Float64Array(n * n), new Int32Array(n))) return null;
  const sigma = svdOf(J, m, n).sigma;
  const smallest = n <= m ? sigma[n - 1] : 0;
  if (!(smallest > 1e-10 * Math.max(sigma[0], 1e-300))) return null;
  return out;
}

/** The right inverse, Δθ = Jᵀ(JJᵀ)⁻¹e: the pseudo-inverse when J has full row rank (m ≤ n). Null if JJᵀ is singular. */
export function rightInverseStep(J: Float64Array, m: number, n: number, e: Float64Array): Float64Array | null {
  const sigma = svdOf(J, m, n).sigma;
  const smallest = m <= n ? sigma[m - 1] : 0;
  if (!(smallest > 1e-10 * Math.max(sigma[0], 1e-300))) return null;
  // Jᵀ(JJᵀ)⁻¹e is the DLS formula Jᵀ(JJᵀ + λ²I)⁻¹e with λ = 0 (Buss 2009, §5 and §6)
  const out = new Float64Array(n);
  if (!dlsDelta(out, J, e, m, n, 0, new Float64Array(m * m), new Float64Array(m * m), new Float64Array(m))) return null;
  return out;
}

/** Keeps the given rows of J (e.g. x and y of a planar chain, whose z row is zero). */
export function selectRows(J: Float64Array, n: number, rows: number[]): Float64Array {
  const out = new Float64Array(rows.length * n);
  rows.forEach((r, k) => out.set(J.subarray(r * n, r * n + n), k * n));
  return out;
}

export function vectorNorm(v: ArrayLike<number>): number {
  let s = 0;
  for (let i = 0; i < v.length; i++) s += v[i] * v[i];
  return Math.sqrt(s);
}
