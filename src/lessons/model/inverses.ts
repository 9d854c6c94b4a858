/**
 * The lecture's ways of "inverting" the Jacobian, as one-shot functions of a given J (m×n,
 * row-major) and error e (length m), for the lesson widgets that show them side by side. Built only
 * from the core's linear algebra (src/core/math/linalg.ts) and its transpose step length; checked
 * against each other and against the core's solvers in tests/core/lecture-formulas.test.ts.
 * No DOM. Allocates (these are for display, once per redraw, not for a solver's inner loop).
 */
import { addScaledIdentity, choleskySolve, createSvdWorkspace, jjt, luSolve, matTransposeMul, mulJt, pseudoInverseApply, svd, type SvdWorkspace } from '../../core/math/linalg';
import { transposeDelta } from '../../core/ik/lecture/transpose';

export function svdOf(J: Float64Array, m: number, n: number): SvdWorkspace {
  const ws = createSvdWorkspace(m, n);
  svd(J, m, n, ws);
  return ws;
}

/** Jacobian transpose with Buss's optimal α (slide "Inverting the Jacobian – Transpose"): Δθ = αJᵀe. */
export function transposeStep(J: Float64Array, m: number, n: number, e: Float64Array): { dq: Float64Array; alpha: number } {
  const dq = new Float64Array(n);
  const alpha = transposeDelta(dq, J, e, m, n, new Float64Array(m));
  return { dq, alpha };
}

/** The pseudo-inverse through the SVD, J†e = Σ (uᵢ·e/σᵢ) vᵢ over σᵢ > cutoff·σ_max (Buss §5). */
export function pseudoInverseStep(J: Float64Array, m: number, n: number, e: Float64Array, cutoff = 1e-12): Float64Array {
  return pseudoInverseApply(new Float64Array(n), svdOf(J, m, n), e, cutoff);
}

/** Damped least squares (Buss §6): Δθ = Jᵀ(JJᵀ + λ²I)⁻¹e. */
export function dampedLeastSquaresStep(J: Float64Array, m: number, n: number, e: Float64Array, lambda: number): Float64Array {
  const A = addScaledIdentity(new Float64Array(m * m), jjt(new Float64Array(m * m), J, m, n), m, lambda * lambda);
  const y = new Float64Array(m);
  if (!choleskySolve(y, A, e, m, new Float64Array(m * m))) y.fill(0);
  return mulJt(new Float64Array(n), J, y, m, n);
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
  return dampedLeastSquaresStep(J, m, n, e, 0);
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
