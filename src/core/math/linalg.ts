/**
 * Small dense linear algebra for the IK core.
 *
 * Conventions (the same for every function in this file):
 * - A matrix is a row-major `Float64Array` with explicit dimensions: entry (i, j) of an m×n matrix
 *   `A` is `A[i * n + j]`. A vector of length n is a `Float64Array` of (at least) n entries.
 * - The result is written into the first parameter, `out`, which is also returned
 *   (gl-matrix style, `matMul(out, a, b, ...)`). The solvers return a success flag instead.
 * - Nothing here allocates: scratch space is passed in (`work`, `pivots`) or preallocated once by
 *   `createSvdWorkspace(m, n)` when the chain changes, never per frame.
 * - Aliasing (may `out` be the same array as an input?) is documented on each function. Where it
 *   says "must not alias", sharing an array gives wrong results, silently.
 *
 * References
 * - [GVL] G. H. Golub, C. F. Van Loan, "Matrix Computations", 4th ed., Johns Hopkins, 2013:
 *   §3.4 (Gaussian elimination with partial pivoting), §4.2 (Cholesky), §8.5 (Jacobi methods,
 *   the 2×2 symmetric Schur decomposition), §8.6 (SVD; one-sided Jacobi).
 * - [Hestenes] M. R. Hestenes, "Inversion of matrices by biorthogonalization and related
 *   results", J. SIAM 6(1), 1958: the one-sided Jacobi SVD.
 * - [DV] J. Demmel, K. Veselić, "Jacobi's method is more accurate than QR", SIAM J. Matrix Anal.
 *   Appl. 13(4), 1992: the relative convergence test |aᵢ·aⱼ| ≤ tol·‖aᵢ‖‖aⱼ‖.
 * - [de Rijk] P. P. M. de Rijk, "A one-sided Jacobi algorithm for computing the singular value
 *   decomposition on a vector computer", SIAM J. Sci. Stat. Comput. 10(2), 1989: visiting the
 *   columns in order of decreasing norm speeds up convergence.
 * - [Buss] S. R. Buss, "Introduction to Inverse Kinematics with Jacobian Transpose, Pseudoinverse
 *   and Damped Least Squares methods", 2004/2009, §5; his IK code (Jacobian.cpp) treats singular
 *   values below 0.01·σmax as zero (`PseudoInverseThresholdFactor = 0.01`).
 * - [Yoshikawa] T. Yoshikawa, "Manipulability of robotic mechanisms", IJRR 4(2), 1985.
 *
 * This file is part of `src/core`: no DOM, no three.js.
 */

/** Machine epsilon for doubles, 2⁻⁵². */
const EPS = Number.EPSILON;

// ─────────────────────────────────────────────────────────────────────────────────────────────
// Vectors
// ─────────────────────────────────────────────────────────────────────────────────────────────

/** a·b = Σᵢ aᵢ bᵢ over the first `n` entries (default: all of `a`). */
export function dot(a: Float64Array, b: Float64Array, n: number = a.length): number {
  let s = 0;
  for (let i = 0; i < n; i++) s += a[i] * b[i];
  return s;
}

/** Euclidean norm ‖a‖ = √(a·a) over the first `n` entries (default: all of `a`). */
export function norm(a: Float64Array, n: number = a.length): number {
  return Math.sqrt(dot(a, a, n));
}

// ─────────────────────────────────────────────────────────────────────────────────────────────
// Products
// ─────────────────────────────────────────────────────────────────────────────────────────────

/**
 * out = A·B, with A m×k, B k×n, out m×n.
 * `out` must not alias `a` or `b`.
 */
export function matMul(out: Float64Array, a: Float64Array, b: Float64Array, m: number, k: number, n: number): Float64Array {
  // i-p-j order: row i of out accumulates a_ip · (row p of B); every inner loop walks memory
  // contiguously in row-major storage.
  for (let i = 0; i < m; i++) {
    const oi = i * n;
    for (let j = 0; j < n; j++) out[oi + j] = 0;
    for (let p = 0; p < k; p++) {
      const aip = a[i * k + p];
      const bp = p * n;
      for (let j = 0; j < n; j++) out[oi + j] += aip * b[bp + j];
    }
  }
  return out;
}

/**
 * out = Aᵀ·B, with A k×m (so Aᵀ is m×k), B k×n, out m×n.
 * `out` must not alias `a` or `b`.
 */
export function matTransposeMul(out: Float64Array, a: Float64Array, b: Float64Array,
  m: number, k: number, n: number): Float64Array {
  const size = m * n;
  for (let i = 0; i < size; i++) out[i] = 0;
  // out_ij = Σ_p a_pi b_pj: for each row p of A and B, add the outer product (row p of A)ᵀ(row p of B).
  for (let p = 0; p < k; p++) {
    const ap = p * m;
    const bp = p * n;
    for (let i = 0; i < m; i++) {
      const api = a[ap + i];
      const oi = i * n;
      for (let j = 0; j < n; j++) out[oi + j] += api * b[bp + j];
    }
  }
  return out;
}

/**
 * out = A·Bᵀ, with A m×k, B n×k (so Bᵀ is k×n), out m×n.
 * `out` must not alias `a` or `b`.
 */
export function matMulTranspose(out: Float64Array, a: Float64Array, b: Float64Array,
  m: number, k: number, n: number): Float64Array {
  // out_ij = (row i of A)·(row j of B): two contiguous rows per entry.
  for (let i = 0; i < m; i++) {
    const ai = i * k;
    for (let j = 0; j < n; j++) {
      const bj = j * k;
      let s = 0;
      for (let p = 0; p < k; p++) s += a[ai + p] * b[bj + p];
      out[i * n + j] = s;
    }
  }
  return out;
}

/**
 * out = J·Jᵀ (m×m, symmetric), with J m×n. Used by damped least squares:
 * Δθ = Jᵀ (J Jᵀ + λ² I)⁻¹ e [Buss §6].
 * `out` must not alias `J`.
 */
export function jjt(out: Float64Array, J: Float64Array, m: number, n: number): Float64Array {
  for (let i = 0; i < m; i++) {
    const ri = i * n;
    // Only the upper triangle is computed; the lower one is its mirror image (JJᵀ is symmetric),
    // so the result is exactly symmetric.
    for (let j = i; j < m; j++) {
      const rj = j * n;
      let s = 0;
      for (let p = 0; p < n; p++) s += J[ri + p] * J[rj + p];
      out[i * m + j] = s;
      out[j * m + i] = s;
    }
  }
  return out;
}

/**
 * out = Jᵀ·v (length n), with J m×n and v of length m. The Jacobian-transpose step, Δθ = α Jᵀ e
 * [Buss §4].
 * `out` must not alias `v`.
 */
export function mulJt(out: Float64Array, J: Float64Array, v: Float64Array, m: number, n: number): Float64Array {
  for (let j = 0; j < n; j++) out[j] = 0;
  // Σᵢ vᵢ · (row i of J): contiguous rows.
  for (let i = 0; i < m; i++) {
    const vi = v[i];
    const ri = i * n;
    for (let j = 0; j < n; j++) out[j] += vi * J[ri + j];
  }
  return out;
}

/**
 * out = J·x (length m), with J m×n and x of length n.
 * `out` must not alias `x`.
 */
export function mulJ(out: Float64Array, J: Float64Array, x: Float64Array, m: number, n: number): Float64Array {
  for (let i = 0; i < m; i++) {
    const ri = i * n;
    let s = 0;
    for (let j = 0; j < n; j++) s += J[ri + j] * x[j];
    out[i] = s;
  }
  return out;
}

/**
 * out = A + s·I, with A m×m. With s = λ² this builds the damped matrix J Jᵀ + λ² I [Buss §6].
 * `out` may alias `a` (in place).
 */
export function addScaledIdentity(out: Float64Array, a: Float64Array, m: number, s: number): Float64Array {
  const size = m * m;
  if (out !== a) for (let i = 0; i < size; i++) out[i] = a[i];
  for (let i = 0; i < m; i++) out[i * m + i] += s;
  return out;
}

/**
 * out = Aᵀ (n×m), with A m×n.
 * `out` must not alias `a` (even when square).
 */
export function transpose(out: Float64Array, a: Float64Array, m: number, n: number): Float64Array {
  for (let i = 0; i < m; i++) {
    for (let j = 0; j < n; j++) out[j * m + i] = a[i * n + j];
  }
  return out;
}

// ─────────────────────────────────────────────────────────────────────────────────────────────
// Cholesky: A = L Lᵀ for symmetric positive definite A [GVL §4.2]
// ─────────────────────────────────────────────────────────────────────────────────────────────

/**
 * Factors a symmetric positive definite m×m matrix A = L·Lᵀ, writing the lower-triangular L into
 * the lower triangle of `L` (row-major m×m; the strict upper triangle is set to 0).
 * Only the lower triangle of `A` is read (symmetry is assumed, not checked).
 * Returns false if A is not (numerically) positive definite: a pivot was ≤ 0 or not finite. L is
 * then zero-filled, so a caller that ignores the flag still never sees NaN.
 * `L` may alias `A` (A is then overwritten by its factor).
 */
export function choleskyFactor(L: Float64Array, A: Float64Array, m: number): boolean {
  // Row by row (Cholesky–Banachiewicz):
  //   L_ij = (A_ij − Σ_{p<j} L_ip L_jp) / L_jj   for j < i
  //   L_ii = √(A_ii − Σ_{p<i} L_ip²)
  // Each A_ij (j ≤ i) is read just before L_ij is written to the same place, so L may alias A.
  for (let i = 0; i < m; i++) {
    const ri = i * m;
    for (let j = 0; j <= i; j++) {
      const rj = j * m;
      let s = A[ri + j];
      for (let p = 0; p < j; p++) s -= L[ri + p] * L[rj + p];
      if (j < i) {
        L[ri + j] = s / L[rj + j];
      } else {
        // s is the pivot: positive for an SPD matrix. `!(s > 0)` also catches NaN.
        if (!(s > 0) || s === Infinity) {
          L.fill(0, 0, m * m);
          return false;
        }
        L[ri + i] = Math.sqrt(s);
      }
    }
    for (let j = i + 1; j < m; j++) L[ri + j] = 0;
  }
  return true;
}

/**
 * Solves L·Lᵀ·x = b given the factor L from `choleskyFactor`: forward substitution L y = b, then
 * back substitution Lᵀ x = y. Writes x into `out` (length m).
 * `out` may alias `b`.
 */
export function choleskySubstitute(out: Float64Array, L: Float64Array, b: Float64Array, m: number): Float64Array {
  // L y = b:  y_i = (b_i − Σ_{p<i} L_ip y_p) / L_ii. Reads b_i before writing out_i, so out may be b.
  for (let i = 0; i < m; i++) {
    const ri = i * m;
    let s = b[i];
    for (let p = 0; p < i; p++) s -= L[ri + p] * out[p];
    out[i] = s / L[ri + i];
  }
  // Lᵀ x = y:  x_i = (y_i − Σ_{p>i} L_pi x_p) / L_ii, in place.
  for (let i = m - 1; i >= 0; i--) {
    let s = out[i];
    for (let p = i + 1; p < m; p++) s -= L[p * m + i] * out[p];
    out[i] = s / L[i * m + i];
  }
  return out;
}

/**
 * Solves A·x = b for a symmetric positive definite m×m A; x goes into `out` (length m).
 * `work` (m×m) receives the Cholesky factor L, which can be reused with `choleskySubstitute`.
 * Returns false if A is not positive definite; `out` is then zero-filled (never NaN).
 * Aliasing: `out` may alias `b`; `work` may alias `A` (A is then destroyed).
 */
export function choleskySolve(out: Float64Array, A: Float64Array, b: Float64Array, m: number, work: Float64Array): boolean {
  if (!choleskyFactor(work, A, m)) {
    out.fill(0, 0, m);
    return false;
  }
  choleskySubstitute(out, work, b, m);
  return true;
}

// ─────────────────────────────────────────────────────────────────────────────────────────────
// LU with partial pivoting: P A = L U [GVL §3.4]
// ─────────────────────────────────────────────────────────────────────────────────────────────

/**
 * Factors a general m×m matrix, P·A = L·U, into `LU` (row-major m×m): U on and above the diagonal,
 * the multipliers of the unit lower-triangular L below it. `pivots[k]` is the row swapped with row
 * k at step k (LAPACK's convention), so P is the product of those swaps in order.
 * Returns false if A is singular to working precision: some pivot |u_kk| ≤ m·ε·max|A_ij| (this
 * includes the zero matrix). The factor is then incomplete; do not use it.
 * `LU` may alias `A` (in-place factorization).
 */
export function luFactor(LU: Float64Array, pivots: Int32Array, A: Float64Array, m: number): boolean {
  const size = m * m;
  let maxAbs = 0;
  for (let i = 0; i < size; i++) {
    const v = A[i];
    if (LU !== A) LU[i] = v;
    const av = Math.abs(v);
    if (av > maxAbs) maxAbs = av;
  }
  if (!(maxAbs < Infinity)) return false; // non-finite input (NaN or ±∞)
  const tiny = m * EPS * maxAbs;
  let ok = true;
  for (let k = 0; k < m; k++) {
    // Partial pivoting: bring the row with the largest |entry| in column k (on or below the
    // diagonal) up to row k. Ties keep the first such row, so the result is deterministic.
    let p = k;
    let best = Math.abs(LU[k * m + k]);
    for (let i = k + 1; i < m; i++) {
      const v = Math.abs(LU[i * m + k]);
      if (v > best) {
        best = v;
        p = i;
      }
    }
    pivots[k] = p;
    if (p !== k) {
      const rk = k * m;
      const rp = p * m;
      for (let j = 0; j < m; j++) {
        const t = LU[rk + j];
        LU[rk + j] = LU[rp + j];
        LU[rp + j] = t;
      }
    }
    if (best <= tiny) {
      ok = false; // singular: keep recording pivots so `pivots` is fully defined, but skip the division
      continue;
    }
    // Eliminate below the pivot: row_i ← row_i − l_ik · row_k, with l_ik = a_ik / a_kk stored in place.
    const rk = k * m;
    const pivot = LU[rk + k];
    for (let i = k + 1; i < m; i++) {
      const ri = i * m;
      const l = LU[ri + k] / pivot;
      LU[ri + k] = l;
      if (l !== 0) for (let j = k + 1; j < m; j++) LU[ri + j] -= l * LU[rk + j];
    }
  }
  return ok;
}

/**
 * Solves A·x = b given `LU` and `pivots` from a successful `luFactor`: x = U⁻¹ L⁻¹ P b.
 * `out` may alias `b`.
 */
function luSubstitute(out: Float64Array, LU: Float64Array, pivots: Int32Array, b: Float64Array, m: number): Float64Array {
  if (out !== b) for (let i = 0; i < m; i++) out[i] = b[i];
  // P b: apply the recorded row swaps in order.
  for (let k = 0; k < m; k++) {
    const p = pivots[k];
    if (p !== k) {
      const t = out[k];
      out[k] = out[p];
      out[p] = t;
    }
  }
  // L y = P b (unit diagonal): y_i = (Pb)_i − Σ_{j<i} l_ij y_j.
  for (let i = 0; i < m; i++) {
    const ri = i * m;
    let s = out[i];
    for (let j = 0; j < i; j++) s -= LU[ri + j] * out[j];
    out[i] = s;
  }
  // U x = y: x_i = (y_i − Σ_{j>i} u_ij x_j) / u_ii.
  for (let i = m - 1; i >= 0; i--) {
    const ri = i * m;
    let s = out[i];
    for (let j = i + 1; j < m; j++) s -= LU[ri + j] * out[j];
    out[i] = s / LU[ri + i];
  }
  return out;
}

/**
 * Solves A·x = b for a general m×m A by LU with partial pivoting; x goes into `out` (length m).
 * Scratch: `work` (m×m, receives the LU factor) and `pivots` (m). Returns false if A is singular
 * to working precision (see `luFactor`); `out` is then zero-filled (never NaN).
 * Aliasing: `out` may alias `b`; `work` may alias `A` (A is then destroyed).
 */
export function luSolve(out: Float64Array, A: Float64Array, b: Float64Array,
  m: number, work: Float64Array, pivots: Int32Array): boolean {
  if (!luFactor(work, pivots, A, m)) {
    out.fill(0, 0, m);
    return false;
  }
  luSubstitute(out, work, pivots, b, m);
  return true;
}

// ─────────────────────────────────────────────────────────────────────────────────────────────
// SVD by one-sided Jacobi [Hestenes 1958; GVL §8.6; DV 1992]
// ─────────────────────────────────────────────────────────────────────────────────────────────

/** The thin SVD J = U·diag(σ)·Vᵀ of an m×n matrix, r = min(m, n). */
export interface SvdResult {
  readonly m: number;
  readonly n: number;
  /** r = min(m, n), the number of singular triples. */
  readonly r: number;
  /** Left singular vectors, m×r row-major: column c is uᶜ. Orthonormal columns. */
  readonly U: Float64Array;
  /** Singular values, length r, descending, ≥ 0. Values ≤ max(m,n)·ε·σmax are exactly 0. */
  readonly sigma: Float64Array;
  /** Right singular vectors, n×r row-major: column c is vᶜ. Orthonormal columns. */
  readonly V: Float64Array;
  /** Jacobi sweeps used by the last `svd` call. */
  readonly sweeps: number;
  /** False if the last `svd` call stopped at `maxSweeps` before every column pair was orthogonal. */
  readonly converged: boolean;
}

/** The SVD's output buffers plus its scratch space, allocated once per matrix shape. */
export interface SvdWorkspace extends SvdResult {
  sweeps: number;
  converged: boolean;
  /** Upper bound on Jacobi sweeps per call (one sweep visits every column pair once). */
  maxSweeps: number;
  /** The q working columns, each of length p, stored one after another (see `svd`). */
  readonly work: Float64Array;
  /** The accumulated rotations, q×q, stored column after column. */
  readonly rot: Float64Array;
  /** Sorting permutation: output column c is working column perm[c]. */
  readonly perm: Int32Array;
  /** Per working column: 1 once it holds a unit vector orthogonal to the others. */
  readonly done: Uint8Array;
  /** Scratch of length r for `pseudoInverseApply` (the coefficients uᶜ·e / σ_c). */
  readonly coef: Float64Array;
}

/**
 * Allocates the output and scratch buffers for `svd` of an m×n matrix. Do this when the chain
 * changes, not per frame. Memory: about (m·n + m·r + n·r + r²) doubles. `maxSweeps` bounds the
 * work per call (random 6×3000 Jacobians need about 6 sweeps; 60 is a safety net).
 */
export function createSvdWorkspace(m: number, n: number, maxSweeps = 60): SvdWorkspace {
  if (!(Number.isInteger(m) && Number.isInteger(n) && m >= 0 && n >= 0)) {
    throw new RangeError(`createSvdWorkspace: bad shape ${m}×${n}`);
  }
  const r = Math.min(m, n);
  return {
    m,
    n,
    r,
    U: new Float64Array(m * r),
    sigma: new Float64Array(r),
    V: new Float64Array(n * r),
    sweeps: 0,
    converged: true,
    maxSweeps,
    work: new Float64Array(m * n),
    rot: new Float64Array(r * r),
    perm: new Int32Array(r),
    done: new Uint8Array(r),
    coef: new Float64Array(r),
  };
}

/**
 * A plane (Jacobi) rotation of two stored columns x = A[xo..xo+len), y = A[yo..yo+len):
 * [x y] ← [x y]·[c s; −s c], i.e. x ← c·x − s·y, y ← s·x + c·y [GVL §8.5]. For the sweeps of svd.
 */
function rotatePair(A: Float64Array, xo: number, yo: number, len: number, c: number, s: number): void {
  for (let k = 0; k < len; k++) {
    const x = A[xo + k];
    const y = A[yo + k];
    A[xo + k] = c * x - s * y;
    A[yo + k] = s * x + c * y;
  }
}

/**
 * Thin SVD J = U·diag(σ)·Vᵀ of the m×n row-major matrix J, written into `ws` (made by
 * `createSvdWorkspace(m, n)`) and returned. `J` is not modified. No allocation.
 *
 * Method: one-sided Jacobi (Hestenes). Take A = whichever of J or Jᵀ has fewer columns: A is p×q
 * with q = r = min(m, n) and p = max(m, n). Starting from W = A·P (the columns by decreasing
 * norm) and R = P, rotate pairs of columns of W (W ← W·G, accumulating R ← R·G) until all columns
 * are mutually orthogonal. Then A·R = W has orthogonal columns wᶜ, so
 *   A = W Rᵀ = Ũ Σ Rᵀ,  with σ_c = ‖wᶜ‖ and ũᶜ = wᶜ / σ_c.
 * - m ≥ n: A = J, so U = Ũ (m×n) and V = R (n×n).
 * - m < n: A = Jᵀ, whose columns are the rows of J; Jᵀ = Ũ Σ Rᵀ gives J = R Σ Ũᵀ, so U = R (m×m)
 *   and V = Ũ (n×m). This is the case of a 3×1000 Jacobian: each sweep costs O(m²·n), never O(n²).
 * The columns of A are stored contiguously (`ws.work`), so the inner loops walk memory in order.
 *
 * Robustness:
 * - J is first scaled by a power of two (exact) so that its largest |entry| is in [1, 2): no
 *   overflow or underflow in the squared norms; σ is scaled back at the end.
 * - Singular values ≤ max(m,n)·ε·σmax are set to exactly 0 (like LAPACK's rank tolerance) and their
 *   singular vectors are replaced by an orthonormal completion of the others (Gram–Schmidt on the
 *   coordinate axis least covered by them), so U and V always have orthonormal columns, even for the
 *   zero matrix. No NaN for finite input. (Non-finite input gives unspecified, possibly NaN, output.)
 * - Deterministic: a fixed cyclic pair order, no randomness, a stable sort; the same input gives
 *   bit-identical output.
 */
export function svd(J: Float64Array, m: number, n: number, ws: SvdWorkspace): SvdWorkspace {
  if (ws.m !== m || ws.n !== n) {
    throw new RangeError(`svd: workspace is ${ws.m}×${ws.n}, matrix is ${m}×${n}`);
  }
  const transposed = m < n; // A = Jᵀ when J is wide
  const p = transposed ? n : m; // length of a column of A
  const q = ws.r; // number of columns of A
  const W = ws.work; // column c of A is W[c*p .. c*p + p)
  const R = ws.rot; // column c of R is R[c*q .. c*q + q)
  const sigma = ws.sigma;
  const done = ws.done;

  // ── 1. Copy J into W as the columns of A, scaled by a power of two, by decreasing norm. ──
  let maxAbs = 0;
  const size = m * n;
  for (let i = 0; i < size; i++) {
    const v = Math.abs(J[i]);
    if (v > maxAbs) maxAbs = v;
  }
  // scale = 2^-e with maxAbs·scale in [1, 2); clamped so that 2^±e stays a normal double.
  let e = maxAbs > 0 && maxAbs < Infinity ? Math.floor(Math.log2(maxAbs)) : 0;
  if (e > 1000) e = 1000;
  if (e < -1000) e = -1000;
  const scale = Math.pow(2, -e);
  const unscale = Math.pow(2, e);
  // Column k of A is row k of J (transposed) or column k of J, read with stride `step` from `first`.
  const step = transposed ? 1 : n;
  const first = transposed ? n : 1;
  // The columns go into W in order of decreasing norm, W = A·P, and R starts as that permutation P:
  // the large columns are then rotated against the others first, which saves about a sweep on the
  // panda's Jacobians (5.0 instead of 6.0 on average, 53 rotations instead of 61; the idea of
  // de Rijk's column ordering [de Rijk], applied once before the first sweep). ‖aᵏ‖² goes into sigma
  // and the order into perm for now; both are overwritten in steps 3 and 5.
  const order = ws.perm;
  for (let k = 0; k < q; k++) {
    let s = 0;
    for (let i = 0; i < p; i++) {
      const v = J[k * first + i * step] * scale;
      s += v * v;
    }
    sigma[k] = s;
  }
  orderByDecreasing(order, sigma, q);
  R.fill(0);
  for (let c = 0; c < q; c++) {
    const k = order[c];
    const oc = c * p;
    for (let i = 0; i < p; i++) W[oc + i] = J[k * first + i * step] * scale;
    R[c * q + k] = 1; // column c of R is e_k, so that A·R = W
  }

  // ── 2. Sweeps: rotate each column pair (i, j) until |wᵢ·wⱼ| ≤ tol·‖wᵢ‖‖wⱼ‖ for all pairs. ──
  // tol = p·ε [DV]: the relative test makes small singular values as accurate as large ones.
  const tol = Math.max(p, 4) * EPS;
  // Columns with ‖w‖ ≤ ½·p·ε·max_c ‖aᶜ‖ (the norms at the start) are negligible: skip them. Where J is
  // rank-deficient, one column becomes rounding noise, and the relative test never passes for noise:
  // each sweep rotates it again and only shrinks it by about ε, so the sweeps went on until it fell
  // below an absolute 1e-145 (measured on the rank-5 panda Jacobians that SDLS factors when two
  // joints are blocked at a limit: 12–15 sweeps instead of 6). Such a column is flushed to σ = 0 in
  // step 3 anyway: a column's norm never exceeds σmax, so max_c ‖aᶜ‖ ≤ σmax and the bound is half the
  // flush threshold; skipping its rotations moves the other columns by at most its norm. The floor
  // 1e-290 keeps α, β out of underflow (the zero matrix).
  const maxColumn2 = q > 0 ? sigma[order[0]] : 0; // the largest ‖aᶜ‖², from step 1
  const negligible2 = Math.max(1e-290, 0.25 * p * p * EPS * EPS * maxColumn2);
  let sweeps = 0;
  let converged = q <= 1;
  while (!converged && sweeps < ws.maxSweeps) {
    sweeps++;
    let rotations = 0;
    for (let i = 0; i < q - 1; i++) {
      const oi = i * p;
      for (let j = i + 1; j < q; j++) {
        const oj = j * p;
        // The 2×2 Gram matrix of the pair: [α γ; γ β] = [wᵢ·wᵢ  wᵢ·wⱼ; wᵢ·wⱼ  wⱼ·wⱼ] (one pass).
        let alpha = 0;
        let beta = 0;
        let gamma = 0;
        for (let k = 0; k < p; k++) {
          const x = W[oi + k];
          const y = W[oj + k];
          alpha += x * x;
          beta += y * y;
          gamma += x * y;
        }
        if (alpha < negligible2 || beta < negligible2) continue;
        if (Math.abs(gamma) <= tol * Math.sqrt(alpha) * Math.sqrt(beta)) continue;
        rotations++;
        // The rotation that diagonalizes the Gram matrix [GVL §8.5, 2×2 symmetric Schur]: with
        // ζ = (β − α) / 2γ, t = tan θ = sign(ζ) / (|ζ| + √(1 + ζ²)), the smaller root of
        // t² + 2ζt − 1 = 0 (|θ| ≤ π/4), c = 1/√(1 + t²), s = c·t. The same numbers, with d = β − α and
        // ρ = √(d² + 4γ²) = |2γ|·√(1 + ζ²) (multiply through by |2γ|):
        //   t = sign(d) · 2γ / (|d| + ρ),   c = √((ρ + |d|) / 2ρ)   (= cos θ, as cos 2θ = |d|/ρ),   s = c·t.
        // No cancellation (only sums of non-negative terms), and a chain of two square roots and one
        // division (t is computed beside it) instead of three divisions and two square roots: that
        // chain, more than the vector loops, is what a rotation of short columns waits for (6×7 panda
        // Jacobians: 3.1 µs an SVD instead of 3.9).
        // ρ > 0: ρ ≥ |d|, and for d = 0 ρ = 2|γ| > 2·tol·α, where α ≥ negligible2 ≥ 1e-76 (after the
        // scaling max|entry| ≥ 2⁻⁷⁴, see step 1), so 4γ² does not underflow.
        const d = beta - alpha;
        const ad = Math.abs(d);
        const rho = Math.sqrt(d * d + 4 * gamma * gamma);
        let t = (2 * gamma) / (ad + rho);
        if (d < 0) t = -t;
        const cs = Math.sqrt((rho + ad) / (2 * rho));
        const sn = cs * t;
        // [wᵢ wⱼ] ← [wᵢ wⱼ]·[c s; −s c], then the same rotation on the columns of R (so A·R = W stays true).
        rotatePair(W, oi, oj, p, cs, sn);
        rotatePair(R, i * q, j * q, q, cs, sn);
      }
    }
    if (rotations === 0) converged = true;
  }
  ws.sweeps = sweeps;
  ws.converged = converged;

  // ── 3. σ_c = ‖wᶜ‖ and ũᶜ = wᶜ / σ_c; flush negligible σ to 0. ──
  let sigmaMax = 0;
  for (let c = 0; c < q; c++) {
    const oc = c * p;
    let s = 0;
    for (let k = 0; k < p; k++) s += W[oc + k] * W[oc + k];
    sigma[c] = Math.sqrt(s);
    if (sigma[c] > sigmaMax) sigmaMax = sigma[c];
  }
  const flush = Math.max(m, n) * EPS * sigmaMax;
  for (let c = 0; c < q; c++) {
    const oc = c * p;
    const s = sigma[c];
    if (s > flush && s > 0) {
      const inv = 1 / s;
      for (let k = 0; k < p; k++) W[oc + k] *= inv;
      done[c] = 1;
    } else {
      sigma[c] = 0;
      done[c] = 0;
    }
  }

  // ── 4. Orthonormal completion for the zero singular values. ──
  // For each column with σ = 0 (in index order), start from the coordinate axis e_k least covered
  // by the finished columns, i.e. the k maximizing ‖e_k − Σ_d (e_k·ũᵈ) ũᵈ‖² = 1 − Σ_d (ũᵈ_k)²
  // (at least (p − q + 1)/p > 0), then Gram–Schmidt it against them twice ("twice is enough").
  for (let c = 0; c < q; c++) {
    if (done[c]) continue;
    const oc = c * p;
    let bestK = 0;
    let bestResidual = -Infinity;
    for (let k = 0; k < p; k++) {
      let covered = 0;
      for (let d = 0; d < q; d++) {
        if (done[d]) {
          const v = W[d * p + k];
          covered += v * v;
        }
      }
      const residual = 1 - covered;
      if (residual > bestResidual) {
        bestResidual = residual;
        bestK = k;
      }
    }
    for (let k = 0; k < p; k++) W[oc + k] = 0;
    W[oc + bestK] = 1;
    for (let pass = 0; pass < 2; pass++) {
      for (let d = 0; d < q; d++) {
        if (!done[d]) continue;
        const od = d * p;
        let proj = 0;
        for (let k = 0; k < p; k++) proj += W[od + k] * W[oc + k];
        for (let k = 0; k < p; k++) W[oc + k] -= proj * W[od + k];
      }
    }
    let s = 0;
    for (let k = 0; k < p; k++) s += W[oc + k] * W[oc + k];
    const inv = 1 / Math.sqrt(s); // s ≥ (p − q + 1)/p up to rounding: never 0
    for (let k = 0; k < p; k++) W[oc + k] *= inv;
    done[c] = 1;
  }

  // ── 5. Sort σ descending. ──
  const perm = ws.perm;
  orderByDecreasing(perm, sigma, q);

  // ── 6. Write U, σ, V in sorted order (row-major, r columns). ──
  // sigma is permuted in place through `coef` as a temporary (it is free until pseudoInverseApply).
  const tmp = ws.coef;
  for (let c = 0; c < q; c++) tmp[c] = sigma[perm[c]] * unscale;
  for (let c = 0; c < q; c++) sigma[c] = tmp[c];
  const U = ws.U;
  const V = ws.V;
  const r = q;
  // Ũ (p×r) = the normalized working columns; R (q×q) = the accumulated rotations.
  const Utilde = transposed ? V : U;
  const Rout = transposed ? U : V;
  for (let c = 0; c < r; c++) {
    const oc = perm[c] * p;
    for (let k = 0; k < p; k++) Utilde[k * r + c] = W[oc + k];
    const rc = perm[c] * q;
    for (let k = 0; k < q; k++) Rout[k * r + c] = R[rc + k];
  }
  return ws;
}

/**
 * out = J†·e, the pseudo-inverse applied to e (length m), result of length n:
 *   J† e = V · diag(1/σ_c if σ_c > cutoffRatio·σmax, else 0) · Uᵀ · e = Σ_c (uᶜ·e / σ_c) vᶜ
 * Singular values at or below the cut-off are treated as zero: near a singularity 1/σ would make
 * the joint step explode. Buss's code uses cutoffRatio = 0.01 (the default) [Buss §5]; pass a
 * tiny ratio (e.g. 1e-12) for the textbook Moore–Penrose pseudo-inverse. If σmax = 0, out = 0.
 * `svd` is the workspace after `svd(J, m, n, ws)`; its `coef` buffer is used as scratch.
 * `out` may alias `e` (square J only, since lengths differ otherwise).
 */
export function pseudoInverseApply(out: Float64Array, svd: SvdWorkspace, e: Float64Array, cutoffRatio = 0.01): Float64Array {
  cutoffBox[0] = cutoffRatio;
  return pseudoInverseApplyIn(out, svd, e, cutoffBox);
}

const cutoffBox = new Float64Array(1);

/**
 * perm[0..q) ← the indices 0..q−1 in order of decreasing key[index]: a stable insertion sort (ties
 * keep index order, so the same input always gives the same order), for the few columns of an SVD.
 */
function orderByDecreasing(perm: Int32Array, key: Float64Array, q: number): void {
  for (let c = 0; c < q; c++) perm[c] = c;
  for (let c = 1; c < q; c++) {
    const k = perm[c];
    const s = key[k];
    let d = c - 1;
    while (d >= 0 && key[perm[d]] < s) {
      perm[d + 1] = perm[d];
      d--;
    }
    perm[d + 1] = k;
  }
}

/**
 * pseudoInverseApply with the cut-off ratio read from ratio[0]: the solvers' form. V8 boxes a double
 * passed to a function it does not inline (measured: 16 B a step of the pseudo-inverse on snake100
 * once its direction was called through jacobianCommon.ts jacobianDirection).
 */
export function pseudoInverseApplyIn(out: Float64Array, svd: SvdWorkspace, e: Float64Array, ratio: Float64Array): Float64Array {
  const { m, n, r, U, V, sigma, coef } = svd;
  const cutoff = ratio[0] * (r > 0 ? sigma[0] : 0);
  // coef_c = (uᶜ·e) / σ_c for kept singular values, else 0. All of e is read before out is written.
  for (let c = 0; c < r; c++) {
    const s = sigma[c];
    if (s > cutoff && s > 0) {
      let ue = 0;
      for (let i = 0; i < m; i++) ue += U[i * r + c] * e[i];
      coef[c] = ue / s;
    } else {
      coef[c] = 0;
    }
  }
  // out = Σ_c coef_c vᶜ, i.e. out_j = Σ_c V_jc coef_c: out = V·coef, V n×r.
  return mulJ(out, V, coef, n, r);
}

/**
 * Yoshikawa's manipulability of an m×n Jacobian, w = √det(J Jᵀ) [Yoshikawa 1985, "Manipulability of
 * robotic mechanisms", IJRR 4(2)]: the product of the singular values σᵢ when m ≤ n, and 0 when m > n
 * (J Jᵀ, m×m, then has rank at most n < m). 0 at a singularity. The core's one definition: the
 * solvers' traces, the playground and the lessons all use it. `sigma` is `svd(...).sigma`; m and n
 * default to its length (a square J). An empty σ gives 1.
 */
export function manipulability(sigma: ArrayLike<number>, m = sigma.length, n = sigma.length): number {
  if (m > n) return 0;
  let w = 1;
  for (let i = 0; i < sigma.length; i++) w *= sigma[i];
  return w;
}

/**
 * Eigenvalues of the symmetric m×m matrix A (row-major; destroyed), written into out[0..m) in
 * descending order, negative rounding residues set to 0. Cyclic Jacobi [Golub & Van Loan, "Matrix
 * Computations", §8.5]: rotate away each off-diagonal entry in turn, a_pq → 0, with
 *   ζ = (a_qq − a_pp) / (2 a_pq),  t = sign(ζ) / (|ζ| + √(1 + ζ²)),  c = 1/√(1 + t²),  s = t c,
 * until the off-diagonal part is negligible (a few sweeps for m ≤ 6). Values only, no vectors.
 */
export function symmetricEigenvalues(A: Float64Array, m: number, out: Float64Array): Float64Array {
  let diag2 = 0;
  for (let i = 0; i < m; i++) diag2 += A[i * m + i] * A[i * m + i];
  for (let sweep = 0; sweep < 30; sweep++) {
    let off2 = 0;
    for (let p = 0; p < m; p++) for (let q = p + 1; q < m; q++) off2 += A[p * m + q] * A[p * m + q];
    if (!(off2 > 1e-30 * diag2)) break;
    for (let p = 0; p < m - 1; p++) {
      for (let q = p + 1; q < m; q++) {
        const apq = A[p * m + q];
        if (apq === 0) continue;
        const zeta = (A[q * m + q] - A[p * m + p]) / (2 * apq);
        const t = (zeta >= 0 ? 1 : -1) / (Math.abs(zeta) + Math.sqrt(1 + zeta * zeta));
        const c = 1 / Math.sqrt(1 + t * t);
        const sn = t * c;
        // A ← Gᵀ A G on rows and columns p, q
        for (let k = 0; k < m; k++) {
          const akp = A[k * m + p], akq = A[k * m + q];
          A[k * m + p] = c * akp - sn * akq;
          A[k * m + q] = sn * akp + c * akq;
        }
        for (let k = 0; k < m; k++) {
          const apk = A[p * m + k], aqk = A[q * m + k];
          A[p * m + k] = c * apk - sn * aqk;
          A[q * m + k] = sn * apk + c * aqk;
        }
        A[p * m + q] = 0;
        A[q * m + p] = 0;
      }
    }
  }
  for (let i = 0; i < m; i++) out[i] = Math.max(0, A[i * m + i]);
  // insertion sort, descending
  for (let i = 1; i < m; i++) {
    const x = out[i];
    let j = i - 1;
    while (j >= 0 && out[j] < x) { out[j + 1] = out[j]; j--; }
    out[j + 1] = x;
  }
  return out;
}
