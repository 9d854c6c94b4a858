// Property tests for src/core/math/linalg.ts, checked against ml-matrix (an independent
// implementation, dev only) on random matrices.
import { describe, expect, it } from 'vitest';
import fc from 'fast-check';
import { mulberry32 } from '../../src/core/ik/solve';
import {
  CholeskyDecomposition,
  LuDecomposition,
  Matrix,
  SingularValueDecomposition,
  pseudoInverse,
  solve as mlSolve,
} from 'ml-matrix';
import {
  addScaledIdentity,
  choleskyFactor,
  choleskySolve,
  choleskySubstitute,
  createSvdWorkspace,
  dot,
  jjt,
  luFactor,
  luSolve,
  manipulability,
  matMul,
  matMulTranspose,
  matTransposeMul,
  mulJ,
  mulJt,
  norm,
  pseudoInverseApply,
  svd,
  transpose,
  type SvdResult,
  type SvdWorkspace,
} from '../../src/core/math/linalg';

// ── helpers ──────────────────────────────────────────────────────────────────────────────────

const entry = fc.double({ min: -10, max: 10, noNaN: true });
const vec = (len: number) =>
  fc.array(entry, { minLength: len, maxLength: len }).map((a) => Float64Array.from(a));
/** An m×n row-major matrix with entries in [-10, 10] (fast-check includes 0, -0, subnormals). */
const mat = (m: number, n: number) => vec(m * n);
/** The same without |entries| < 1e-100, for solves whose answer could overflow (x = b / 5e-324). */
const normalEntry = entry.map((v) => (Math.abs(v) < 1e-100 ? 0 : v));
const normalVec = (len: number) =>
  fc.array(normalEntry, { minLength: len, maxLength: len }).map((a) => Float64Array.from(a));
/** Array of plain numbers with -0 turned into 0 (toEqual tells them apart). */
const plain = (a: ArrayLike<number>) => Array.from(a, (v) => v + 0);

/** Deterministic PRNG (mulberry32) for matrices too large to generate entry by entry. */
const seeded = mulberry32;
function randomMatrix(seed: number, m: number, n: number): Float64Array {
  const rnd = seeded(seed);
  const a = new Float64Array(m * n);
  for (let i = 0; i < a.length; i++) a[i] = 2 * rnd() - 1;
  return a;
}

const toMl = (a: Float64Array, m: number, n: number) => Matrix.from1DArray(m, n, Array.from(a));
const fromMl = (M: Matrix) => Float64Array.from(M.to1DArray());
const frob = (a: ArrayLike<number>) => {
  let s = 0;
  for (let i = 0; i < a.length; i++) s += a[i] * a[i];
  return Math.sqrt(s);
};
const diffNorm = (a: ArrayLike<number>, b: ArrayLike<number>) => {
  expect(a.length).toBe(b.length);
  let s = 0;
  for (let i = 0; i < a.length; i++) s += (a[i] - b[i]) ** 2;
  return Math.sqrt(s);
};
/** Expect ‖a − b‖ ≤ rel·‖b‖ + abs, with a message that shows the numbers. */
function expectClose(a: ArrayLike<number>, b: ArrayLike<number>, rel: number, abs = 0) {
  const d = diffNorm(a, b);
  const bound = rel * frob(b) + abs;
  if (!(d <= bound)) {
    throw new Error(`‖a − b‖ = ${d} > ${bound}\n a = ${Array.from(a)}\n b = ${Array.from(b)}`);
  }
}
const allFinite = (a: ArrayLike<number>) => Array.from(a).every(Number.isFinite);

/** U·diag(σ)·Vᵀ computed with ml-matrix. */
function reconstruct(s: SvdResult): Float64Array {
  const U = toMl(s.U, s.m, s.r);
  const V = toMl(s.V, s.n, s.r);
  return fromMl(U.mmul(Matrix.diag(Array.from(s.sigma))).mmul(V.transpose()));
}
/** Expect the k columns of the rows×k matrix Q to be orthonormal: ‖QᵀQ − I‖_max ≤ tol. */
function expectOrthonormalColumns(Q: Float64Array, rows: number, k: number, tol = 1e-9) {
  const G = toMl(Q, rows, k).transpose().mmul(toMl(Q, rows, k));
  for (let i = 0; i < k; i++) {
    for (let j = 0; j < k; j++) {
      const err = Math.abs(G.get(i, j) - (i === j ? 1 : 0));
      if (!(err <= tol)) throw new Error(`QᵀQ[${i}][${j}] = ${G.get(i, j)}`);
    }
  }
}
/**
 * A power of two c with max|Jᵢⱼ|/c in [1, 2) (1 for J = 0). Dividing by c is exact, and it keeps
 * ml-matrix (which does not rescale) out of underflow for the tiny entries fast-check generates.
 */
function pow2Scale(J: Float64Array): number {
  let maxAbs = 0;
  for (const v of J) maxAbs = Math.max(maxAbs, Math.abs(v));
  return maxAbs > 0 ? 2 ** Math.floor(Math.log2(maxAbs)) : 1;
}
/**
 * ml-matrix's SVD (JAMA's algorithm) of a sanitized copy of J: Js = J/c with c = pow2Scale(J) and
 * entries below 1e-150 (relative to the largest) set to 0. The sanitizing is needed because
 * ml-matrix 6.15 misbehaves on the subnormal entries fast-check generates: it returns wrong values
 * when normal and subnormal entries mix (σ₂ = 9.76e-8 where LAPACK and our svd give 5.63e-8) and
 * it never returns for [[-5e-324, -3.5e-323], [0, -7e-323]]. The flush moves each σ of J by at
 * most 1e-150·√(mn)·c (Weyl), far below every tolerance here; σ(J) = c·σ(Js).
 */
function mlSvd(J: Float64Array, m: number, n: number) {
  const c = pow2Scale(J);
  const Js = J.map((v) => (Math.abs(v / c) < 1e-150 ? 0 : v / c));
  return { c, Js, svd: new SingularValueDecomposition(toMl(Js, m, n), { autoTranspose: true }) };
}
/** ml-matrix's singular values of J (see mlSvd). */
function mlSigma(J: Float64Array, m: number, n: number): number[] {
  const { c, svd: ref } = mlSvd(J, m, n);
  return ref.diagonal.map((v) => v * c);
}
/** Every property of a correct SVD of J that does not depend on the choice of singular vectors. */
function checkSvd(J: Float64Array, m: number, n: number, s: SvdResult) {
  const r = Math.min(m, n);
  expect(s.r).toBe(r);
  expect(allFinite(s.U) && allFinite(s.V) && allFinite(s.sigma)).toBe(true);
  // σ descending and ≥ 0
  for (let i = 0; i < r; i++) {
    expect(s.sigma[i]).toBeGreaterThanOrEqual(0);
    if (i > 0) expect(s.sigma[i]).toBeLessThanOrEqual(s.sigma[i - 1]);
  }
  // J ≈ U Σ Vᵀ to 1e-9 relative (exactly 0 for J = 0); the absolute 1e-300 only matters for
  // subnormal entries, which carry an absolute precision of 5e-324
  expectClose(reconstruct(s), J, 1e-9, 1e-300);
  // σ equal to ml-matrix's
  const ref = mlSigma(J, m, n);
  const scale = Math.max(ref[0] ?? 0, s.sigma[0] ?? 0);
  for (let i = 0; i < r; i++) {
    if (!(Math.abs(s.sigma[i] - ref[i]) <= 1e-9 * scale + 1e-300)) {
      throw new Error(`σ[${i}] = ${s.sigma[i]}, ml-matrix: ${ref[i]} (σ = ${Array.from(s.sigma)})`);
    }
  }
  // U and V have orthonormal columns (all of them: zero σ get an orthonormal completion)
  expectOrthonormalColumns(s.U, m, r);
  expectOrthonormalColumns(s.V, n, r);
  expect(s.converged).toBe(true);
}

/** J† as an explicit n×m matrix, column i = J† eᵢ. */
function explicitPinv(s: SvdWorkspace, cutoffRatio: number): Float64Array {
  const { m, n } = s;
  const P = new Float64Array(n * m);
  const e = new Float64Array(m);
  const x = new Float64Array(n);
  for (let i = 0; i < m; i++) {
    e.fill(0);
    e[i] = 1;
    pseudoInverseApply(x, s, e, cutoffRatio);
    for (let j = 0; j < n; j++) P[j * m + i] = x[j];
  }
  return P;
}

const SHAPES: Array<[number, number]> = [
  [1, 1],
  [3, 1],
  [1, 3],
  [2, 2],
  [3, 7],
  [6, 6],
  [6, 7],
  [7, 3],
  [6, 1],
  [5, 12],
];

// ── vectors and products ─────────────────────────────────────────────────────────────────────

describe('dot, norm', () => {
  it('match a plain sum', () => {
    fc.assert(
      fc.property(fc.integer({ min: 0, max: 20 }).chain((n) => fc.tuple(vec(n), vec(n))), ([a, b]) => {
        let s = 0;
        for (let i = 0; i < a.length; i++) s += a[i] * b[i];
        expect(dot(a, b)).toBeCloseTo(s, 10);
        expect(norm(a)).toBeCloseTo(Math.sqrt(Array.from(a).reduce((t, x) => t + x * x, 0)), 10);
      }),
    );
  });
  it('respect an explicit length', () => {
    const a = Float64Array.of(1, 2, 3, 100);
    const b = Float64Array.of(4, 5, 6, 100);
    expect(dot(a, b, 3)).toBe(32);
    expect(norm(Float64Array.of(3, 4, 12), 2)).toBe(5);
  });
});

describe('products against ml-matrix', () => {
  const dims = fc.record({
    m: fc.integer({ min: 1, max: 7 }),
    k: fc.integer({ min: 1, max: 7 }),
    n: fc.integer({ min: 1, max: 7 }),
  });

  it('matMul: A·B', () => {
    fc.assert(
      fc.property(
        dims.chain((d) => fc.tuple(fc.constant(d), mat(d.m, d.k), mat(d.k, d.n))),
        ([{ m, k, n }, a, b]) => {
          const out = new Float64Array(m * n);
          expect(matMul(out, a, b, m, k, n)).toBe(out);
          expectClose(out, fromMl(toMl(a, m, k).mmul(toMl(b, k, n))), 1e-12, 1e-300);
        },
      ),
    );
  });

  it('matTransposeMul: Aᵀ·B', () => {
    fc.assert(
      fc.property(
        dims.chain((d) => fc.tuple(fc.constant(d), mat(d.k, d.m), mat(d.k, d.n))),
        ([{ m, k, n }, a, b]) => {
          const out = new Float64Array(m * n).fill(NaN); // stale contents must not leak in
          expect(matTransposeMul(out, a, b, m, k, n)).toBe(out);
          expectClose(out, fromMl(toMl(a, k, m).transpose().mmul(toMl(b, k, n))), 1e-12, 1e-300);
        },
      ),
    );
  });

  it('matMulTranspose: A·Bᵀ', () => {
    fc.assert(
      fc.property(
        dims.chain((d) => fc.tuple(fc.constant(d), mat(d.m, d.k), mat(d.n, d.k))),
        ([{ m, k, n }, a, b]) => {
          const out = new Float64Array(m * n).fill(NaN);
          expect(matMulTranspose(out, a, b, m, k, n)).toBe(out);
          expectClose(out, fromMl(toMl(a, m, k).mmul(toMl(b, n, k).transpose())), 1e-12, 1e-300);
        },
      ),
    );
  });

  it('jjt: J·Jᵀ, exactly symmetric', () => {
    fc.assert(
      fc.property(
        fc
          .tuple(fc.integer({ min: 1, max: 6 }), fc.integer({ min: 1, max: 12 }))
          .chain(([m, n]) => fc.tuple(fc.constant(m), fc.constant(n), mat(m, n))),
        ([m, n, J]) => {
          const out = new Float64Array(m * m).fill(NaN);
          expect(jjt(out, J, m, n)).toBe(out);
          const Jm = toMl(J, m, n);
          expectClose(out, fromMl(Jm.mmul(Jm.transpose())), 1e-12, 1e-300);
          for (let i = 0; i < m; i++) for (let j = 0; j < m; j++) expect(out[i * m + j]).toBe(out[j * m + i]);
        },
      ),
    );
  });

  it('mulJ: J·x and mulJt: Jᵀ·v', () => {
    fc.assert(
      fc.property(
        fc
          .tuple(fc.integer({ min: 1, max: 6 }), fc.integer({ min: 1, max: 12 }))
          .chain(([m, n]) => fc.tuple(fc.constant(m), fc.constant(n), mat(m, n), vec(n), vec(m))),
        ([m, n, J, x, v]) => {
          const Jx = new Float64Array(m).fill(NaN);
          const Jtv = new Float64Array(n).fill(NaN);
          expect(mulJ(Jx, J, x, m, n)).toBe(Jx);
          expect(mulJt(Jtv, J, v, m, n)).toBe(Jtv);
          const Jm = toMl(J, m, n);
          expectClose(Jx, fromMl(Jm.mmul(toMl(x, n, 1))), 1e-12, 1e-300);
          expectClose(Jtv, fromMl(Jm.transpose().mmul(toMl(v, m, 1))), 1e-12, 1e-300);
        },
      ),
    );
  });

  it('transpose and addScaledIdentity (also in place: out === a)', () => {
    fc.assert(
      fc.property(
        fc.integer({ min: 1, max: 6 }).chain((m) => fc.tuple(fc.constant(m), mat(m, m), entry)),
        ([m, a, s]) => {
          const t = transpose(new Float64Array(m * m), a, m, m);
          expect(plain(t)).toEqual(plain(fromMl(toMl(a, m, m).transpose())));
          const expected = fromMl(toMl(a, m, m).add(Matrix.eye(m, m, s)));
          const out = addScaledIdentity(new Float64Array(m * m), a, m, s);
          expect(plain(out)).toEqual(plain(expected));
          const inPlace = a.slice();
          expect(addScaledIdentity(inPlace, inPlace, m, s)).toBe(inPlace);
          expect(plain(inPlace)).toEqual(plain(expected));
        },
      ),
    );
  });
});

// ── Cholesky ─────────────────────────────────────────────────────────────────────────────────

/** A random SPD matrix A = BᵀB + δI (exactly symmetric), from a random m×m B. */
function spd(B: Float64Array, m: number, delta: number): Float64Array {
  const A = new Float64Array(m * m);
  for (let i = 0; i < m; i++) {
    for (let j = 0; j <= i; j++) {
      let s = 0;
      for (let p = 0; p < m; p++) s += B[p * m + i] * B[p * m + j];
      A[i * m + j] = A[j * m + i] = s + (i === j ? delta : 0);
    }
  }
  return A;
}

describe('Cholesky', () => {
  const spdCase = fc
    .integer({ min: 1, max: 7 })
    .chain((m) => fc.tuple(fc.constant(m), mat(m, m), vec(m), fc.double({ min: 0.1, max: 10, noNaN: true })));

  it('solves random SPD systems like ml-matrix, and L·Lᵀ = A', () => {
    fc.assert(
      fc.property(spdCase, ([m, B, b, delta]) => {
        const A = spd(B, m, delta);
        const x = new Float64Array(m);
        const work = new Float64Array(m * m);
        expect(choleskySolve(x, A, b, m, work)).toBe(true);
        const ref = new CholeskyDecomposition(toMl(A, m, m)).solve(toMl(b, m, 1));
        // cond(A) ≤ (100·49 + δ)/δ ≤ 5·10⁴, so ~1e-11 relative accuracy is expected
        expectClose(x, fromMl(ref), 1e-9, 1e-12);
        // residual
        const Ax = mulJ(new Float64Array(m), A, x, m, m);
        expectClose(Ax, b, 1e-10, 1e-10);
        // the factor: lower triangular, L Lᵀ = A
        for (let i = 0; i < m; i++) for (let j = i + 1; j < m; j++) expect(work[i * m + j]).toBe(0);
        expectClose(matMulTranspose(new Float64Array(m * m), work, work, m, m, m), A, 1e-12);
      }),
    );
  });

  it('allows out === b and work === A (documented aliasing), with the same result', () => {
    fc.assert(
      fc.property(spdCase, ([m, B, b, delta]) => {
        const A = spd(B, m, delta);
        const x = new Float64Array(m);
        choleskySolve(x, A, b, m, new Float64Array(m * m));
        const bb = b.slice();
        const AA = A.slice();
        expect(choleskySolve(bb, AA, bb, m, AA)).toBe(true);
        expect(Array.from(bb)).toEqual(Array.from(x));
        // and the factor can be reused: choleskySubstitute with the in-place factor
        const again = choleskySubstitute(b.slice(), AA, b.slice(), m);
        expect(Array.from(again)).toEqual(Array.from(x));
        // choleskyFactor in place equals the out-of-place factor
        const L = new Float64Array(m * m);
        choleskyFactor(L, A, m);
        expect(Array.from(AA)).toEqual(Array.from(L));
      }),
    );
  });

  it('returns false (and a zero, NaN-free out) for matrices that are not positive definite', () => {
    fc.assert(
      fc.property(spdCase, ([m, B, b, delta]) => {
        // A − (trace + 1)·I has every eigenvalue < 0
        const A = spd(B, m, delta);
        let trace = 0;
        for (let i = 0; i < m; i++) trace += A[i * m + i];
        addScaledIdentity(A, A, m, -(trace + 1));
        const x = new Float64Array(m).fill(7);
        expect(choleskySolve(x, A, b, m, new Float64Array(m * m))).toBe(false);
        expect(Array.from(x)).toEqual(new Array(m).fill(0));
      }),
    );
    const x = new Float64Array(2);
    expect(choleskySolve(x, Float64Array.of(1, 2, 2, 1), Float64Array.of(1, 1), 2, new Float64Array(4))).toBe(false); // indefinite
    expect(choleskySolve(x, new Float64Array(9), Float64Array.of(1, 1, 1), 3, new Float64Array(9))).toBe(false); // semidefinite
    expect(choleskySolve(x, Float64Array.of(4, 2, 2, 3), Float64Array.of(2, 1), 2, new Float64Array(4))).toBe(true);
    expectClose(x, [0.5, 0], 1e-15);
  });
});

// ── LU ───────────────────────────────────────────────────────────────────────────────────────

describe('LU with partial pivoting', () => {
  const luCase = fc
    .integer({ min: 1, max: 8 })
    .chain((m) => fc.tuple(fc.constant(m), normalVec(m * m), normalVec(m)));
  const condition = (A: Float64Array, m: number) => {
    const s = mlSigma(A, m, m);
    return s[0] / s[m - 1];
  };

  it('solves random well-conditioned systems like ml-matrix', () => {
    fc.assert(
      fc.property(luCase, ([m, A, b]) => {
        fc.pre(condition(A, m) < 1e6);
        const x = new Float64Array(m);
        expect(luSolve(x, A, b, m, new Float64Array(m * m), new Int32Array(m))).toBe(true);
        expectClose(x, fromMl(mlSolve(toMl(A, m, m), toMl(b, m, 1))), 1e-8, 1e-300);
        expectClose(mulJ(new Float64Array(m), A, x, m, m), b, 1e-9, 1e-300);
      }),
    );
  });

  it('factors P·A = L·U with |l_ij| ≤ 1, matching ml-matrix', () => {
    fc.assert(
      fc.property(luCase, ([m, A]) => {
        fc.pre(condition(A, m) < 1e6);
        const LU = new Float64Array(m * m);
        const piv = new Int32Array(m);
        expect(luFactor(LU, piv, A, m)).toBe(true);
        const L = new Float64Array(m * m);
        const U = new Float64Array(m * m);
        for (let i = 0; i < m; i++) {
          for (let j = 0; j < m; j++) {
            if (j < i) L[i * m + j] = LU[i * m + j];
            else U[i * m + j] = LU[i * m + j];
          }
          L[i * m + i] = 1;
        }
        for (const l of L) expect(Math.abs(l)).toBeLessThanOrEqual(1);
        const PA = A.slice();
        for (let k = 0; k < m; k++) {
          for (let j = 0; j < m; j++) {
            const t = PA[k * m + j];
            PA[k * m + j] = PA[piv[k] * m + j];
            PA[piv[k] * m + j] = t;
          }
        }
        expectClose(matMul(new Float64Array(m * m), L, U, m, m, m), PA, 1e-13);
        // same U as ml-matrix's LU (same pivoting rule, up to rounding)
        const mlU = fromMl(new LuDecomposition(toMl(A, m, m)).upperTriangularMatrix);
        expectClose(U, mlU, 1e-12);
      }),
    );
  });

  it('pivots when the leading entry is 0', () => {
    const x = new Float64Array(3);
    // x = (1, 2, 3) for a matrix whose LU without pivoting would divide by zero
    const A = Float64Array.of(0, 1, 1, 1, 0, 1, 1, 1, 0);
    const b = Float64Array.of(5, 4, 3);
    expect(luSolve(x, A, b, 3, new Float64Array(9), new Int32Array(3))).toBe(true);
    expectClose(x, [1, 2, 3], 1e-15);
  });

  it('allows out === b and work === A (documented aliasing)', () => {
    fc.assert(
      fc.property(luCase, ([m, A, b]) => {
        fc.pre(condition(A, m) < 1e6);
        const x = new Float64Array(m);
        luSolve(x, A, b, m, new Float64Array(m * m), new Int32Array(m));
        const bb = b.slice();
        const AA = A.slice();
        expect(luSolve(bb, AA, bb, m, AA, new Int32Array(m))).toBe(true);
        expect(Array.from(bb)).toEqual(Array.from(x));
      }),
    );
  });

  it('returns false (zero out, no NaN) for singular matrices', () => {
    fc.assert(
      fc.property(luCase, ([m, A, b]) => {
        fc.pre(m >= 2);
        for (let j = 0; j < m; j++) A[(m - 1) * m + j] = A[j]; // last row = first row
        const x = new Float64Array(m).fill(7);
        expect(luSolve(x, A, b, m, new Float64Array(m * m), new Int32Array(m))).toBe(false);
        expect(Array.from(x)).toEqual(new Array(m).fill(0));
      }),
    );
    const x = new Float64Array(4);
    expect(luSolve(x, new Float64Array(16), new Float64Array(4), 4, new Float64Array(16), new Int32Array(4))).toBe(false);
  });
});

// ── SVD ──────────────────────────────────────────────────────────────────────────────────────

describe('svd', () => {
  for (const [m, n] of SHAPES) {
    it(`${m}×${n}: J = UΣVᵀ, σ equal ml-matrix's, orthonormal U and V`, () => {
      const ws = createSvdWorkspace(m, n);
      fc.assert(
        fc.property(mat(m, n), (J) => {
          const copy = J.slice();
          const s = svd(J, m, n, ws);
          expect(s.U).toBe(ws.U);
          expect(Array.from(J)).toEqual(Array.from(copy)); // input untouched
          checkSvd(J, m, n, s);
        }),
        { numRuns: 150 },
      );
    });
  }

  for (const [m, n] of [
    [3, 1000],
    [1000, 3],
    [6, 3000],
  ] as Array<[number, number]>) {
    it(`${m}×${n} (large): J = UΣVᵀ, σ equal ml-matrix's, orthonormal U and V`, () => {
      const ws = createSvdWorkspace(m, n);
      fc.assert(
        fc.property(fc.integer(), (seed) => {
          const J = randomMatrix(seed, m, n);
          checkSvd(J, m, n, svd(J, m, n, ws));
        }),
        { numRuns: m * n > 5000 ? 5 : 15 },
      );
    });
  }

  it('random shapes, including rank-deficient products A·B (rank k)', () => {
    const arb = fc
      .record({ m: fc.integer({ min: 1, max: 7 }), n: fc.integer({ min: 1, max: 9 }), k: fc.integer({ min: 0, max: 6 }) })
      .chain((d) => fc.tuple(fc.constant(d), mat(d.m, d.k), mat(d.k, d.n)));
    fc.assert(
      fc.property(arb, ([{ m, n, k }, A, B]) => {
        const J = matMul(new Float64Array(m * n), A, B, m, k, n);
        const s = svd(J, m, n, createSvdWorkspace(m, n));
        checkSvd(J, m, n, s);
        // rank ≤ k: every σ beyond the k-th is (flushed to) exactly zero, up to the tolerance
        for (let i = k; i < s.r; i++) expect(s.sigma[i]).toBeLessThanOrEqual(1e-12 * s.sigma[0] + 1e-300);
      }),
      { numRuns: 300 },
    );
  });

  it('duplicate rows (m ≤ n) or columns (m ≥ n): a zero σ, orthonormal U and V, no NaN', () => {
    // Duplicating a row of a wide J (or a column of a tall J) lowers its rank below min(m, n).
    // In the wide case the rows are exactly the vectors that one-sided Jacobi orthogonalizes.
    const arb = fc
      .tuple(fc.integer({ min: 2, max: 7 }), fc.integer({ min: 2, max: 9 }))
      .chain(([m, n]) => fc.tuple(fc.constant(m), fc.constant(n), mat(m, n), fc.boolean()));
    fc.assert(
      fc.property(arb, ([m, n, J, alsoTheOther]) => {
        const rows = m <= n;
        if (rows || alsoTheOther) for (let j = 0; j < n; j++) J[1 * n + j] = J[j]; // row 1 = row 0
        if (!rows || alsoTheOther) for (let i = 0; i < m; i++) J[i * n + 1] = J[i * n]; // column 1 = column 0
        const s = svd(J, m, n, createSvdWorkspace(m, n));
        checkSvd(J, m, n, s);
        expect(s.sigma[s.r - 1]).toBe(0); // exactly zero after flushing
        expect(manipulability(s.sigma)).toBe(0);
      }),
      { numRuns: 300 },
    );
  });

  it('rank-deficient: no sweeps spent on the noise column (6×7 with two zero columns, as SDLS makes them)', () => {
    // SDLS zeroes the columns of joints blocked at a limit; with two of them a 6×7 J has rank 5, and
    // one working column of Jᵀ shrinks to rounding noise. Rotating that noise never satisfies the
    // relative test, so it must be recognised as negligible: random full-rank 6×7 matrices take 5–7
    // sweeps, and these should too (rotating the noise on took 13–15).
    fc.assert(
      fc.property(fc.integer(), fc.integer({ min: 0, max: 6 }), fc.integer({ min: 1, max: 6 }), (seed, a, shift) => {
        const J = randomMatrix(seed, 6, 7);
        const b = (a + shift) % 7;
        for (let i = 0; i < 6; i++) J[i * 7 + a] = J[i * 7 + b] = 0;
        const s = svd(J, 6, 7, createSvdWorkspace(6, 7));
        checkSvd(J, 6, 7, s);
        expect(s.sigma[5]).toBe(0);
        expect(s.sweeps).toBeLessThanOrEqual(8);
      }),
      { numRuns: 100 },
    );
  });

  it('zero matrices: σ = 0, U and V orthonormal, no NaN', () => {
    for (const [m, n] of [...SHAPES, [3, 1000] as [number, number], [1000, 3] as [number, number]]) {
      const J = new Float64Array(m * n);
      const s = svd(J, m, n, createSvdWorkspace(m, n));
      checkSvd(J, m, n, s);
      expect(Array.from(s.sigma)).toEqual(new Array(s.r).fill(0));
      const x = pseudoInverseApply(new Float64Array(n).fill(NaN), s, new Float64Array(m).fill(1));
      expect(Array.from(x)).toEqual(new Array(n).fill(0));
    }
  });

  it('a single nonzero entry, and a rank-1 3×1000 Jacobian (all rows parallel)', () => {
    const J = new Float64Array(6 * 7);
    J[2 * 7 + 5] = -3;
    const s = svd(J, 6, 7, createSvdWorkspace(6, 7));
    checkSvd(J, 6, 7, s);
    expect(Array.from(s.sigma)).toEqual([3, 0, 0, 0, 0, 0]);

    const n = 1000;
    const row = randomMatrix(42, 1, n);
    const W = new Float64Array(3 * n);
    for (let j = 0; j < n; j++) {
      W[j] = row[j];
      W[n + j] = -2 * row[j];
      W[2 * n + j] = 0.5 * row[j];
    }
    const s2 = svd(W, 3, n, createSvdWorkspace(3, n));
    checkSvd(W, 3, n, s2);
    expect(s2.sigma[1]).toBe(0);
  });

  it('handles tiny and huge scales (no overflow or underflow): σ(c·J) = c·σ(J)', () => {
    const arb = fc.tuple(
      fc.constantFrom<[number, number]>([3, 7], [6, 6], [7, 3]),
      fc.integer(),
      fc.constantFrom(1e-200, 1e-300, 1e200, 1e300, 2 ** 600),
    );
    fc.assert(
      fc.property(arb, ([[m, n], seed, c]) => {
        const J = randomMatrix(seed, m, n);
        const base = svd(J, m, n, createSvdWorkspace(m, n));
        const Jc = J.map((v) => v * c);
        const s = svd(Jc, m, n, createSvdWorkspace(m, n));
        expect(allFinite(s.U) && allFinite(s.V) && allFinite(s.sigma)).toBe(true);
        const expected = Array.from(base.sigma, (v) => v * c);
        expectClose(s.sigma, expected, 1e-12);
        expectOrthonormalColumns(s.U, m, s.r);
        expectOrthonormalColumns(s.V, n, s.r);
        if (c === 2 ** 600) {
          // power-of-two scaling is exact, and svd normalizes by a power of two: bit-identical
          expect(Array.from(s.U)).toEqual(Array.from(base.U));
          expect(Array.from(s.sigma)).toEqual(expected);
        }
      }),
      { numRuns: 60 },
    );
  });

  it('is deterministic: bit-identical output across workspaces and repeated calls', () => {
    fc.assert(
      fc.property(
        fc.constantFrom<[number, number]>([3, 7], [6, 6], [7, 3], [3, 1000]),
        fc.integer(),
        ([m, n], seed) => {
          const J = randomMatrix(seed, m, n);
          const ws1 = createSvdWorkspace(m, n);
          const ws2 = createSvdWorkspace(m, n);
          const a = svd(J, m, n, ws1);
          const snapshot = [a.U.slice(), a.sigma.slice(), a.V.slice()];
          svd(randomMatrix(seed + 1, m, n), m, n, ws2); // dirty the second workspace first
          const b = svd(J, m, n, ws2);
          const c = svd(J, m, n, ws1);
          for (const other of [b, c]) {
            expect(other.U).toEqual(snapshot[0]);
            expect(other.sigma).toEqual(snapshot[1]);
            expect(other.V).toEqual(snapshot[2]);
          }
        },
      ),
      { numRuns: 20 },
    );
  });

  it('stops at maxSweeps with converged = false, still finite and still J = UΣVᵀ', () => {
    fc.assert(
      fc.property(fc.integer(), (seed) => {
        const J = randomMatrix(seed, 6, 7);
        const ws = createSvdWorkspace(6, 7, 1);
        const s = svd(J, 6, 7, ws);
        expect(s.sweeps).toBe(1);
        expect(s.converged).toBe(false); // one sweep never suffices for a random 6×7
        expect(allFinite(s.U) && allFinite(s.V) && allFinite(s.sigma)).toBe(true);
        // every rotation keeps A·R = W, so the factorization holds even before convergence
        expectClose(reconstruct(s), J, 1e-12);
        expectOrthonormalColumns(s.U, 6, 6); // U = R, a product of rotations
      }),
      { numRuns: 20 },
    );
  });

  it('rejects a workspace of the wrong shape', () => {
    expect(() => svd(new Float64Array(21), 3, 7, createSvdWorkspace(7, 3))).toThrow(RangeError);
  });
});

// ── pseudo-inverse and manipulability ─────────────────────────────────────────────────────────

describe('pseudoInverseApply', () => {
  const caseArb = (shapes: Array<[number, number]>) =>
    fc.constantFrom(...shapes).chain(([m, n]) => fc.tuple(fc.constant(m), fc.constant(n), mat(m, n), vec(m)));

  it('equals ml-matrix pseudoInverse(J)·e for full-rank J', () => {
    fc.assert(
      fc.property(caseArb(SHAPES), ([m, n, J, e]) => {
        const ref = mlSigma(J, m, n);
        fc.pre(ref[0] > 1e-3 && ref[ref.length - 1] / ref[0] > 1e-4); // full rank, well conditioned
        const s = svd(J, m, n, createSvdWorkspace(m, n));
        const x = new Float64Array(n).fill(NaN);
        expect(pseudoInverseApply(x, s, e, 1e-12)).toBe(x);
        // J† = (J/c)† / c; ml-matrix on the sanitized J/c (see mlSvd)
        const { c, Js } = mlSvd(J, m, n);
        const expected = fromMl(pseudoInverse(toMl(Js, m, n)).mmul(toMl(e, m, 1))).map((v) => v / c);
        // rounding in either code is of order ε·cond(J)·‖J†‖‖e‖: relative, plus an absolute part
        // for answers that are exactly 0 (e ⟂ range(J))
        expectClose(x, expected, 1e-8, (1e-9 * norm(e)) / ref[ref.length - 1]);
      }),
      { numRuns: 300 },
    );
  });

  it('with Buss’s default cut-off (0.01·σmax) equals ml-matrix’s SVD truncated the same way', () => {
    fc.assert(
      fc.property(caseArb(SHAPES), ([m, n, J, e]) => {
        const { c, svd: ref } = mlSvd(J, m, n); // SVD of the sanitized J/c
        const sv = ref.diagonal;
        fc.pre(sv[0] * c > 1e-3 && sv.every((v) => Math.abs(v / sv[0] - 0.01) > 1e-4)); // none on the edge
        const inv = sv.map((v) => (v > 0.01 * sv[0] ? 1 / v : 0));
        const expected = fromMl(
          ref.rightSingularVectors
            .mmul(Matrix.diag(inv))
            .mmul(ref.leftSingularVectors.transpose())
            .mmul(toMl(e, m, 1)),
        ).map((v) => v / c);
        const s = svd(J, m, n, createSvdWorkspace(m, n));
        const x = pseudoInverseApply(new Float64Array(n), s, e); // default cutoffRatio = 0.01
        expectClose(x, expected, 1e-8, (1e-9 * norm(e)) / (0.01 * sv[0] * c));
      }),
      { numRuns: 300 },
    );
  });

  it('satisfies the Moore–Penrose conditions for rank-deficient J = A·B', () => {
    const arb = fc
      .record({ m: fc.integer({ min: 2, max: 7 }), n: fc.integer({ min: 2, max: 9 }) })
      .chain(({ m, n }) => fc.integer({ min: 1, max: Math.min(m, n) - 1 }).map((k) => ({ m, n, k })))
      .chain((d) => fc.tuple(fc.constant(d), mat(d.m, d.k), mat(d.k, d.n)));
    fc.assert(
      fc.property(arb, ([{ m, n, k }, A, B]) => {
        const J = matMul(new Float64Array(m * n), A, B, m, k, n);
        const ref = mlSigma(J, m, n);
        fc.pre(ref[0] > 1e-3 && ref[k - 1] / ref[0] > 1e-5); // exactly rank k, not nearly lower
        const s = svd(J, m, n, createSvdWorkspace(m, n));
        const P = explicitPinv(s, 1e-10); // n×m
        const Jm = toMl(J, m, n);
        const Pm = toMl(P, n, m);
        const JP = Jm.mmul(Pm); // m×m
        const PJ = Pm.mmul(Jm); // n×n
        expectClose(fromMl(JP.mmul(Jm)), J, 1e-8); // J J† J = J
        expectClose(fromMl(PJ.mmul(Pm)), P, 1e-8); // J† J J† = J†
        expectClose(fromMl(JP.transpose()), fromMl(JP), 1e-8); // (J J†)ᵀ = J J†
        expectClose(fromMl(PJ.transpose()), fromMl(PJ), 1e-8); // (J† J)ᵀ = J† J
        // and J† has rank k: J J† is the projector onto range(J), trace = k
        expect(JP.trace()).toBeCloseTo(k, 8);
      }),
      { numRuns: 300 },
    );
  });

  it('on 3×1000 equals the explicit formula Jᵀ(JJᵀ)⁻¹e (full row rank)', () => {
    const m = 3;
    const n = 1000;
    const ws = createSvdWorkspace(m, n);
    fc.assert(
      fc.property(fc.integer(), (seed) => {
        const J = randomMatrix(seed, m, n);
        const e = randomMatrix(seed ^ 0x5bd1e995, 1, m);
        const x = pseudoInverseApply(new Float64Array(n), svd(J, m, n, ws), e, 0);
        // J† = Jᵀ (J Jᵀ)⁻¹ for full row rank
        const y = new Float64Array(m);
        expect(choleskySolve(y, jjt(new Float64Array(m * m), J, m, n), e, m, new Float64Array(m * m))).toBe(true);
        expectClose(x, mulJt(new Float64Array(n), J, y, m, n), 1e-9);
      }),
      { numRuns: 10 },
    );
  });

  it('allows out === e for square J (documented aliasing)', () => {
    fc.assert(
      fc.property(caseArb([[1, 1], [3, 3], [6, 6]]), ([m, n, J, e]) => {
        const s = svd(J, m, n, createSvdWorkspace(m, n));
        const x = pseudoInverseApply(new Float64Array(n), s, e);
        const ee = e.slice();
        expect(pseudoInverseApply(ee, s, ee)).toBe(ee);
        expect(Array.from(ee)).toEqual(Array.from(x));
      }),
    );
  });
});

describe('manipulability', () => {
  it('equals √det(J Jᵀ) (ml-matrix) for m ≤ n', () => {
    // entries 0 or 1e-3 ≤ |v| ≤ 10, so that det(J Jᵀ) (degree 2m) neither underflows nor overflows
    const moderate = fc.double({ min: -10, max: 10, noNaN: true }).map((v) => (Math.abs(v) < 1e-3 ? 0 : v));
    const arb = fc
      .constantFrom<[number, number]>([1, 1], [2, 3], [3, 7], [6, 6], [6, 7])
      .chain(([m, n]) =>
        fc.tuple(
          fc.constant(m),
          fc.constant(n),
          fc.array(moderate, { minLength: m * n, maxLength: m * n }).map((a) => Float64Array.from(a)),
        ),
      );
    fc.assert(
      fc.property(arb, ([m, n, J]) => {
        const Jm = toMl(J, m, n);
        const det = new LuDecomposition(Jm.mmul(Jm.transpose())).determinant;
        const w = manipulability(svd(J, m, n, createSvdWorkspace(m, n)).sigma);
        const scale = mlSigma(J, m, n)[0] ** m; // |Δw| ≲ ε·σmax^m
        expect(Math.abs(w - Math.sqrt(Math.max(det, 0)))).toBeLessThanOrEqual(1e-8 * scale);
      }),
      { numRuns: 200 },
    );
  });

  it('is 0 at a singularity: a planar 2-link arm stretched straight', () => {
    // J of p(θ1, θ2) = (l1 cos θ1 + l2 cos(θ1+θ2), l1 sin θ1 + l2 sin(θ1+θ2)) at θ = (0.3, 0)
    const [l1, l2, t1] = [1, 0.5, 0.3];
    const J = Float64Array.of(
      -l1 * Math.sin(t1) - l2 * Math.sin(t1),
      -l2 * Math.sin(t1),
      l1 * Math.cos(t1) + l2 * Math.cos(t1),
      l2 * Math.cos(t1),
    );
    const s = svd(J, 2, 2, createSvdWorkspace(2, 2));
    expect(manipulability(s.sigma)).toBeLessThan(1e-15);
    // and elbow bent by 90°: w = l1·l2·|sin θ2| (Yoshikawa's planar 2-link result)
    const t2 = Math.PI / 2;
    const J2 = Float64Array.of(
      -l1 * Math.sin(t1) - l2 * Math.sin(t1 + t2),
      -l2 * Math.sin(t1 + t2),
      l1 * Math.cos(t1) + l2 * Math.cos(t1 + t2),
      l2 * Math.cos(t1 + t2),
    );
    expect(manipulability(svd(J2, 2, 2, createSvdWorkspace(2, 2)).sigma)).toBeCloseTo(l1 * l2, 14);
  });
});
