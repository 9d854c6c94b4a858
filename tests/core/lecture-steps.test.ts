/**
 * Lecture steps (issue 12, "Tests that must exist"): for each iterative method, the core's lecture
 * variant (the default) takes, at every iteration of a run, exactly the step of the slide or paper.
 *
 * From the core's own q_k (recorded after each of its iterations), q_{k+1} is computed again here by
 * an independent implementation written from the slide: its own forward kinematics (a product of
 * 4×4 transforms), its own Jacobian (the slide's cross products ∂p/∂θᵢ = aᵢ × (p − oᵢ)), its own
 * small linear algebra (Gauss elimination below; ml-matrix's SVD for J†), and the method's rule. The
 * two must agree to 1e-9 (relative to the size of the step: 1e-9 · (1 + max|Δθ|)). FABRIK is compared
 * on the joint positions: Algorithm 1 of Aristidou & Lasenby 2011, run here from the core's points
 * at the start of that iteration.
 *
 * Chains: random serial chains of 2–8 revolute joints (random link offsets, random axes, random rpy
 * origins), random limits on some runs, random starts, targets within reach (forward kinematics of a
 * random pose) and beyond it. Nothing from src/core is used but the Skeleton (to build the chain),
 * makeProblem and solve (to run the solver).
 */
import { describe, expect, it } from 'vitest';
import fc from 'fast-check';
import { Matrix, SingularValueDecomposition } from 'ml-matrix';
import { Skeleton } from '../../src/core/chain/skeleton';
import type { ChainDescription } from '../../src/core/chain/types';
import { SOLVERS, makeProblem, solve, type SolverName, type SolverOptions, type StepTrace } from '../../src/core/ik/index';

// ─────────────────────────────────────────────────────────────────────────────────────────────
// Small vectors and 4×4 transforms (row-major arrays of 16)
// ─────────────────────────────────────────────────────────────────────────────────────────────

type V3 = [number, number, number];
const sub = (a: V3, b: V3): V3 => [a[0] - b[0], a[1] - b[1], a[2] - b[2]];
const add = (a: V3, b: V3): V3 => [a[0] + b[0], a[1] + b[1], a[2] + b[2]];
const scale = (a: V3, k: number): V3 => [a[0] * k, a[1] * k, a[2] * k];
const dot = (a: V3, b: V3) => a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
const cross = (a: V3, b: V3): V3 => [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]];
const norm = (a: V3) => Math.sqrt(dot(a, a));
const maxAbs = (a: ArrayLike<number>) => { let m = 0; for (let i = 0; i < a.length; i++) m = Math.max(m, Math.abs(a[i])); return m; };

function matMul(A: number[], B: number[]): number[] {
  const C = new Array<number>(16).fill(0);
  for (let i = 0; i < 4; i++) for (let j = 0; j < 4; j++) for (let k = 0; k < 4; k++) C[4 * i + j] += A[4 * i + k] * B[4 * k + j];
  return C;
}

/** The rotation by angle θ about the unit axis u (Rodrigues: R = I cos θ + sin θ [u]× + (1 − cos θ) uuᵀ), as a 4×4 transform. */
function rotation(u: V3, theta: number): number[] {
  const c = Math.cos(theta), s = Math.sin(theta), C = 1 - c, [x, y, z] = u;
  return [
    c + x * x * C, x * y * C - z * s, x * z * C + y * s, 0,
    y * x * C + z * s, c + y * y * C, y * z * C - x * s, 0,
    z * x * C - y * s, z * y * C + x * s, c + z * z * C, 0,
    0, 0, 0, 1,
  ];
}

/** The origin transform of the chain format: translation xyz, rotation R = Rz(yaw)·Ry(pitch)·Rx(roll) (as URDF). */
function originTransform(xyz: V3, rpy: V3): number[] {
  const R = matMul(matMul(rotation([0, 0, 1], rpy[2]), rotation([0, 1, 0], rpy[1])), rotation([1, 0, 0], rpy[0]));
  R[3] = xyz[0]; R[7] = xyz[1]; R[11] = xyz[2];
  return R;
}

const translationOf = (T: number[]): V3 => [T[3], T[7], T[11]];
const applyRotation = (T: number[], v: V3): V3 => [T[0] * v[0] + T[1] * v[1] + T[2] * v[2], T[4] * v[0] + T[5] * v[1] + T[6] * v[2], T[8] * v[0] + T[9] * v[1] + T[10] * v[2]];

// ─────────────────────────────────────────────────────────────────────────────────────────────
// The chains: serial, revolute, written here
// ─────────────────────────────────────────────────────────────────────────────────────────────

interface JointSpec { xyz: V3; rpy: V3; axis: V3; limit: [number, number] | null }
interface Chain { joints: JointSpec[]; effector: V3 }

/** Forward kinematics (slide "Forward kinematics": a product of transforms down the chain): each joint's world frame, the effector. */
function forward(chain: Chain, q: ArrayLike<number>): { origins: V3[]; axes: V3[]; tip: V3 } {
  let T = [1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1];
  const origins: V3[] = [], axes: V3[] = [];
  chain.joints.forEach((j, i) => {
    T = matMul(T, originTransform(j.xyz, j.rpy)); // the joint's frame: the parent's moved frame times its origin
    origins.push(translationOf(T));
    axes.push(applyRotation(T, j.axis)); // its axis in the world
    T = matMul(T, rotation(j.axis, q[i])); // then its own turn
  });
  const tip = translationOf(matMul(T, originTransform(chain.effector, [0, 0, 0])));
  return { origins, axes, tip };
}

/** The position Jacobian (slide "The Jacobian"): column i = aᵢ × (p − oᵢ) (a zero column for a locked joint). */
function jacobian(chain: Chain, q: ArrayLike<number>, locked: boolean[]): number[][] {
  const { origins, axes, tip } = forward(chain, q);
  const J = [[], [], []] as number[][];
  chain.joints.forEach((_, i) => {
    const c = locked[i] ? [0, 0, 0] : cross(axes[i], sub(tip, origins[i]));
    for (let r = 0; r < 3; r++) J[r].push(c[r]);
  });
  return J;
}

function description(chain: Chain): ChainDescription {
  return {
    format: 'kinematics-chain/1', name: 'lecture-steps',
    joints: chain.joints.map((j, i) => ({
      name: `j${i}`, parent: i ? `j${i - 1}` : null, type: 'revolute' as const, origin: { xyz: j.xyz, rpy: j.rpy }, axis: j.axis,
      ...(j.limit ? { limits: [j.limit] } : {}),
    })),
    effectors: [{ name: 'tip', parent: `j${chain.joints.length - 1}`, origin: { xyz: chain.effector, rpy: [0, 0, 0] } }],
  };
}

const real = (lo: number, hi: number) => fc.double({ min: lo, max: hi, noNaN: true, noDefaultInfinity: true });
const vec = (lo: number, hi: number) => fc.tuple(real(lo, hi), real(lo, hi), real(lo, hi)) as fc.Arbitrary<V3>;
/** links of 0.1–1.7 m in a random direction */
const offset = vec(-1, 1).filter((v) => norm(v) > 0.1);
/** a unit axis in any direction (not only z) */
const unitAxis = vec(-1, 1).filter((v) => norm(v) > 0.2).map((v) => scale(v, 1 / norm(v)));

interface Run { chain: Chain; q0: number[]; target: V3; locked: boolean[] }

/**
 * A chain of 2–8 hinges (the root at a random offset too), limits on some runs (each joint then limited
 * with probability ½), a start within the limits, a target within reach (the tip at a random pose)
 * or beyond it (1.1–3 × the reach bound from the base), and on some runs locked joints.
 */
const arbRun = (opts: { locks: boolean }): fc.Arbitrary<Run> => fc.record({
  joints: fc.array(fc.record({
    xyz: offset, rpy: vec(-Math.PI, Math.PI), axis: unitAxis,
    limit: fc.option(fc.tuple(real(-2.5, -0.2), real(0.2, 2.5)), { freq: 2 }), // (null with probability 1/2)
    u: real(0, 1), goal: real(-Math.PI, Math.PI), lock: fc.integer({ min: 0, max: 4 }),
  }), { minLength: 2, maxLength: 8 }),
  effector: offset,
  limits: fc.boolean(),
  locks: opts.locks ? fc.boolean() : fc.constant(false),
  reachable: fc.boolean(),
  direction: unitAxis,
  beyond: real(1.1, 3),
}).map((r) => {
  const joints: JointSpec[] = r.joints.map((j) => ({ xyz: j.xyz, rpy: j.rpy, axis: j.axis, limit: r.limits ? j.limit : null }));
  const chain: Chain = { joints, effector: r.effector };
  const q0 = joints.map((j, i) => (j.limit ? j.limit[0] + (j.limit[1] - j.limit[0]) * r.joints[i].u : Math.PI * (2 * r.joints[i].u - 1)));
  let target: V3;
  if (r.reachable) target = forward(chain, r.joints.map((j) => j.goal)).tip;
  else {
    const reach = joints.slice(1).reduce((s, j) => s + norm(j.xyz), 0) + norm(r.effector);
    target = add(joints[0].xyz, scale(r.direction, r.beyond * reach));
  }
  // never all joints locked
  const locked = r.joints.map((j, i) => r.locks && j.lock === 0 && i > 0);
  return { chain, q0, target, locked };
});

/** Runs the core's solver (the lecture variant: the default) for `iterations` iterations; q after each, and the traces' variant and FABRIK points. */
function runCore(run: Run, solver: SolverName, options: Partial<SolverOptions>, iterations: number) {
  const sk = new Skeleton(description(run.chain));
  sk.setQ(run.q0);
  const locked = run.locked.map((l) => (l ? 1 : 0));
  const problem = makeProblem(sk, [{ position: run.target }], [], locked);
  const qs: number[][] = [Array.from(sk.q)];
  const traces: { variant: StepTrace['variant']; forward?: number[]; backward?: number[] }[] = [];
  solve(problem, SOLVERS[solver], { ...options, maxIterations: iterations, tolerance: 1e-12, stallIterations: 1_000_000 }, {
    onStep: (t) => {
      qs.push(Array.from(sk.q));
      traces.push({ variant: t.variant, forward: t.fabrik && Array.from(t.fabrik.forward), backward: t.fabrik && Array.from(t.fabrik.backward) });
    },
  });
  return { qs, traces };
}

/** Checks every recorded iteration: q_{k+1} = step(q_k) to 1e-9 · (1 + max|Δθ|). Returns how many were compared. */
function checkEveryIteration(run: Run, solver: SolverName, options: Partial<SolverOptions>, step: (q: number[]) => number[] | null, iterations = 8): number {
  const { qs, traces } = runCore(run, solver, options, iterations);
  let compared = 0; // (none when the start is on the target already)
  for (let k = 0; k + 1 < qs.length; k++) {
    expect(traces[k].variant).toBe('lecture');
    const mine = step(qs[k]);
    if (mine === null) continue; // (an ill-conditioned case the reference cannot decide: see its step)
    compared++;
    const size = 1 + maxAbs(mine.map((x, v) => x - qs[k][v]));
    for (let v = 0; v < mine.length; v++) expect(Math.abs(qs[k + 1][v] - mine[v]), `iteration ${k + 1}, q[${v}]`).toBeLessThanOrEqual(1e-9 * size);
  }
  return compared;
}

/** The problem's size, metres: the links' lengths and the target's distance from the base. */
const sizeOf = (run: Run) => run.chain.joints.slice(1).reduce((s, j) => s + norm(j.xyz), 0) + norm(run.chain.effector) + norm(sub(run.target, run.chain.joints[0].xyz));
const clampTo = (x: number, limit: [number, number] | null) => (limit ? Math.min(Math.max(x, limit[0]), limit[1]) : x);
const errorOf = (run: Run, q: number[]): V3 => sub(run.target, forward(run.chain, q).tip); // e = t − p

// ─────────────────────────────────────────────────────────────────────────────────────────────
// CCD (slide "Cyclic Coordinate Descent"; Lander 1998)
// ─────────────────────────────────────────────────────────────────────────────────────────────

/**
 * One sweep, from the tip's joint to the root, each joint with the others held still: r = p − o,
 * d = t − o projected on the plane normal to the joint's world axis a through its pivot o,
 * Δθ = atan2(a·(r⊥ × d⊥), r⊥·d⊥); then overshoot multiplies it, damping caps |Δθ|, the limits clamp
 * θ + Δθ. A locked joint is skipped (restricting DoF); a joint whose r⊥ or d⊥ is zero does not turn
 * (here: |r⊥||d⊥| ≤ 1e-13 |r||d|, the rounding of an effector or a target on the joint's axis).
 * Returns null for a sweep this reference cannot decide to 1e-9: r⊥ or d⊥ nearly but not quite zero
 * (|r⊥||d⊥| < 1e-4 |r||d|, or either shorter than 1e-6 of the chain's size), where rounding errors
 * of 1e-16 in the points change the turn by more than 1e-9, or a turn within 1e-9 of ±π, where
 * rounding picks the side.
 */
function ccdSweep(run: Run, q0: number[], overshoot: number, damping: number): number[] | null {
  const q = [...q0];
  const L = sizeOf(run);
  for (let i = run.chain.joints.length - 1; i >= 0; i--) {
    if (run.locked[i]) continue;
    const { origins, axes, tip } = forward(run.chain, q);
    const o = origins[i], a = axes[i];
    const r = sub(tip, o), d = sub(run.target, o);
    const rPerp = sub(r, scale(a, dot(r, a))), dPerp = sub(d, scale(a, dot(d, a)));
    const size = norm(rPerp) * norm(dPerp), whole = norm(r) * norm(d);
    if (size <= 1e-13 * whole) continue; // r⊥ or d⊥ zero: no turn
    if (size < 1e-4 * whole || Math.min(norm(rPerp), norm(dPerp)) < 1e-6 * L) return null;
    let delta = Math.atan2(dot(a, cross(rPerp, dPerp)), dot(rPerp, dPerp));
    if (Math.PI - Math.abs(delta) < 1e-9) return null;
    delta *= overshoot; // overshooting
    if (Math.abs(delta) > damping) delta = Math.sign(delta) * damping; // damping
    q[i] = clampTo(q[i] + delta, run.chain.joints[i].limit); // joint limits
  }
  return q;
}

describe('lecture CCD: every sweep is the slide\'s', () => {
  it('plain CCD (no overshoot, no damping): random chains, starts, targets, limits and locks', () => {
    let compared = 0, all = 0;
    fc.assert(fc.property(arbRun({ locks: true }), (run) => {
      compared += checkEveryIteration(run, 'ccd', {}, (q) => { all++; return ccdSweep(run, q, 1, Infinity); });
    }), { numRuns: 120 });
    expect(compared, `${compared} of ${all}`).toBeGreaterThan(0.75 * all);
  });

  it('with the lecture\'s optimisations in its order: overshoot multiplies, damping caps |Δθ|, limits clamp', () => {
    fc.assert(fc.property(arbRun({ locks: true }), real(0.3, 2), real(0.05, 1.5), fc.boolean(), (run, overshoot, damping, damped) => {
      const options = { overshoot, damping: damped ? damping : Infinity };
      checkEveryIteration(run, 'ccd', options, (q) => ccdSweep(run, q, overshoot, options.damping));
    }), { numRuns: 120 });
  });
});

// ─────────────────────────────────────────────────────────────────────────────────────────────
// The Jacobian methods (slide "Iterate": e = t − p, J, Δθ, θ ← θ + Δθ clamped to the limits)
// ─────────────────────────────────────────────────────────────────────────────────────────────

/** θ ← θ + Δθ, each variable then clamped to its limits. */
function applyStep(run: Run, q: number[], dq: number[]): number[] {
  return q.map((x, v) => clampTo(x + dq[v], run.chain.joints[v].limit));
}

function mulMatVec(J: number[][], x: number[]): number[] { return J.map((row) => row.reduce((s, a, j) => s + a * x[j], 0)); }
function mulTransposeVec(J: number[][], y: number[]): number[] { return J[0].map((_, j) => J.reduce((s, row, i) => s + row[j] * y[i], 0)); }

/**
 * Δθ = αJᵀe; Buss's α = ⟨e, JJᵀe⟩ / ⟨JJᵀe, JJᵀe⟩, or a fixed α (slide "Inverting the Jacobian –
 * Transpose"). Buss's α is 0 where JJᵀe = 0 or Jᵀe = 0 (a stationary point), here to rounding:
 * |Jᵀe| ≤ 1e-12 max(‖J‖, 1 m)|e|. Returns null (Buss's α) where α is known only to worse than about 1e-10:
 * near a stationary point (|Jᵀe| < 1e-6 ‖J‖|e|) or where JJᵀe is small against ‖J‖|Jᵀe| (< 1e-3).
 */
function transposeStep(run: Run, q: number[], fixedAlpha: number | null): number[] | null {
  const J = jacobian(run.chain, q, run.locked), e = errorOf(run, q);
  const g = mulTransposeVec(J, e); // Jᵀe
  const h = mulMatVec(J, g); // JJᵀe
  const hh = h.reduce((s, x) => s + x * x, 0), gg = g.reduce((s, x) => s + x * x, 0);
  const JJ = J.flat().reduce((s, x) => s + x * x, 0), ee = dot(e, e);
  let alpha = fixedAlpha ?? 0;
  const big = Math.max(JJ, 1); // (J's rounding: about 1e-16 of the chain's size, 1 m here or more)
  if (fixedAlpha === null && hh > 0 && gg > 1e-24 * big * ee) {
    if (gg < 1e-12 * big * ee || hh < 1e-6 * JJ * gg) return null;
    alpha = dot(e, h as V3) / hh;
  }
  return applyStep(run, q, g.map((x) => alpha * x));
}

/**
 * Δθ = J†e = Σᵢ (uᵢ·e / σᵢ) vᵢ over the σᵢ > cutoff·σmax (σ ≤ that, or σ = 0, counts as 0; and
 * σ ≤ 1e-12 m/rad, which is rounding), from ml-matrix's SVD (slide "Inverting the Jacobian –
 * Pseudo-inverse"). Returns null where some σ lies within 1e-6 of the cut-off, or between 1e-14 and
 * 1e-10 (whether it counts then depends on rounding), and where the step is
 * known only to worse than 1e-10: J's entries carry rounding errors δ ≈ 1e-15 L (L the problem's
 * size), which move J†e by about δ(L + |e|)/σ², σ the smallest singular value kept.
 */
function pseudoInverseStep(run: Run, q: number[], cutoff: number): number[] | null {
  const J = jacobian(run.chain, q, run.locked), e = errorOf(run, q);
  const { U, V, sigma } = svdOf(J);
  const sMax = Math.max(...sigma), limit = Math.max(cutoff * sMax, 1e-12);
  if (sigma.some((s) => Math.abs(s - cutoff * sMax) <= 1e-6 * sMax || (s > 1e-14 && s < 1e-10))) return null;
  const L = sizeOf(run), sKept = Math.min(...sigma.filter((s) => s > limit && s > 0));
  if ((1e-15 * L * (L + norm(e))) / (sKept * sKept) > 1e-10) return null;
  const dq = new Array<number>(J[0].length).fill(0);
  sigma.forEach((s, c) => {
    if (!(s > limit) || s === 0) return;
    const ue = U.getColumn(c).reduce((acc, u, i) => acc + u * e[i], 0);
    for (let j = 0; j < dq.length; j++) dq[j] += (ue / s) * V.get(j, c);
  });
  return applyStep(run, q, dq);
}

function svdOf(J: number[][]) {
  const svd = new SingularValueDecomposition(new Matrix(J), { autoTranspose: true });
  return { U: svd.leftSingularVectors, V: svd.rightSingularVectors, sigma: svd.diagonal };
}

/** x with A x = b, by Gauss elimination with partial pivoting (A square, small). */
function gaussSolve(A: number[][], b: number[]): number[] {
  const n = b.length, M = A.map((row, i) => [...row, b[i]]);
  for (let c = 0; c < n; c++) {
    let p = c;
    for (let r = c + 1; r < n; r++) if (Math.abs(M[r][c]) > Math.abs(M[p][c])) p = r;
    [M[c], M[p]] = [M[p], M[c]];
    for (let r = c + 1; r < n; r++) {
      const f = M[r][c] / M[c][c];
      for (let k = c; k <= n; k++) M[r][k] -= f * M[c][k];
    }
  }
  const x = new Array<number>(n).fill(0);
  for (let r = n - 1; r >= 0; r--) {
    let s = M[r][n];
    for (let k = r + 1; k < n; k++) s -= M[r][k] * x[k];
    x[r] = s / M[r][r];
  }
  return x;
}

/** Δθ = Jᵀ(JJᵀ + λ²I)⁻¹e, λ constant (slide "Levenberg-Marquardt Damped Least Squares"; Buss 2009 eq. 11). */
function dlsStep(run: Run, q: number[], lambda: number): number[] {
  const J = jacobian(run.chain, q, run.locked), e = errorOf(run, q);
  const A = J.map((ri, i) => J.map((rj, j) => ri.reduce((s, x, k) => s + x * rj[k], 0) + (i === j ? lambda * lambda : 0))); // JJᵀ + λ²I
  return applyStep(run, q, mulTransposeVec(J, gaussSolve(A, e)));
}

/** ClampMaxAbs(w, d): w scaled down so that its largest entry is at most d in size (Buss & Kim 2005). */
function clampMaxAbs(w: number[], d: number): number[] {
  const big = maxAbs(w);
  return big > d ? w.map((x) => (x * d) / big) : w;
}

/**
 * Selectively damped least squares (Buss & Kim 2005, §3, for one position goal: one 3-row block).
 * ρⱼ = ‖J's column j‖; for each σᵢ > 1e-12·max(σmax, 1 m/rad) (below, 1/σᵢ is rounding): αᵢ = uᵢ·e, Nᵢ = ‖uᵢ‖, Mᵢ = σᵢ⁻¹ Σⱼ |vⱼᵢ| ρⱼ,
 * γᵢ = min(1, Nᵢ/Mᵢ)·γmax, φᵢ = ClampMaxAbs(σᵢ⁻¹αᵢvᵢ, γᵢ); Δθ = ClampMaxAbs(Σᵢ φᵢ, γmax). Returns
 * null where two σ are within 1e-4 of each other (relative to σmax): their singular vectors are then
 * any basis of a plane, and the clamp of each term depends on which; and where a σ lies between
 * 1e-14 of max(σmax, 1 m/rad) and 1e-3 of σmax: an SVD knows vᵢ only to about 1e-16 σmax/σᵢ, and
 * Mᵢ weighs those errors by ρⱼ/σᵢ, so γᵢ is known only to about 1e-16 (σmax/σᵢ)² (and at the floor,
 * 1e-12, the term appears or not).
 */
function sdlsStep(run: Run, q: number[], gammaMax: number): number[] | null {
  const J = jacobian(run.chain, q, run.locked), e = errorOf(run, q), n = J[0].length;
  const { U, V, sigma } = svdOf(J);
  const sMax = Math.max(...sigma), big = Math.max(sMax, 1);
  if (sigma.some((s) => s > 1e-14 * big && s < 1e-3 * sMax)) return null;
  const kept = sigma.filter((s) => s > 1e-12 * big);
  for (let a = 0; a < kept.length; a++) for (let b = a + 1; b < kept.length; b++) if (Math.abs(kept[a] - kept[b]) < 1e-4 * sMax) return null;
  const rho = J[0].map((_, j) => Math.hypot(J[0][j], J[1][j], J[2][j]));
  let sum = new Array<number>(n).fill(0);
  sigma.forEach((s, i) => {
    if (!(s > 1e-12 * big)) return;
    const u = U.getColumn(i), v = V.getColumn(i);
    const alpha = u.reduce((acc, x, k) => acc + x * e[k], 0);
    const N = Math.hypot(u[0], u[1], u[2]);
    const M = v.reduce((acc, x, j) => acc + Math.abs(x) * rho[j], 0) / s;
    const gamma = Math.min(1, N / M) * gammaMax;
    const phi = clampMaxAbs(v.map((x) => (alpha / s) * x), gamma);
    sum = sum.map((x, j) => x + phi[j]);
  });
  return applyStep(run, q, clampMaxAbs(sum, gammaMax));
}

describe('lecture Jacobian methods: every step is the slide\'s, then each variable clamped to its limits', () => {
  it('Jacobian transpose, Buss\'s optimal α: Δθ = αJᵀe, α = ⟨e, JJᵀe⟩ / ⟨JJᵀe, JJᵀe⟩', () => {
    fc.assert(fc.property(arbRun({ locks: true }), (run) => {
      checkEveryIteration(run, 'jacobian-transpose', {}, (q) => transposeStep(run, q, null));
    }), { numRuns: 100 });
  });

  it('Jacobian transpose, a fixed α: Δθ = αJᵀe', () => {
    fc.assert(fc.property(arbRun({ locks: true }), real(0.01, 0.5), (run, alpha) => {
      checkEveryIteration(run, 'jacobian-transpose', { alphaMode: 'fixed', alpha }, (q) => transposeStep(run, q, alpha));
    }), { numRuns: 100 });
  });

  it('pseudo-inverse: Δθ = J†e from the SVD, σ ≤ cutoff·σmax treated as 0 (the default 0.01, and others)', () => {
    let compared = 0, all = 0;
    fc.assert(fc.property(arbRun({ locks: true }), fc.oneof(fc.constant(0.01), real(0.001, 0.5)), (run, cutoff) => {
      compared += checkEveryIteration(run, 'pseudo-inverse', cutoff === 0.01 ? {} : { cutoff }, (q) => { all++; return pseudoInverseStep(run, q, cutoff); });
    }), { numRuns: 100 });
    expect(compared, `${compared} of ${all}`).toBeGreaterThan(0.75 * all);
  });

  it('DLS: Δθ = Jᵀ(JJᵀ + λ²I)⁻¹e with a constant λ in metres (the default 0.1 m, and others)', () => {
    fc.assert(fc.property(arbRun({ locks: true }), fc.oneof(fc.constant(0.1), real(0.01, 2)), (run, lambda) => {
      checkEveryIteration(run, 'dls', lambda === 0.1 ? {} : { lambda }, (q) => dlsStep(run, q, lambda));
    }), { numRuns: 100 });
  });

  it('SDLS (Buss & Kim 2005): per-direction clamps γᵢ = min(1, Nᵢ/Mᵢ)γmax, the sum clamped to γmax (the default π/4, and others)', () => {
    let compared = 0, all = 0;
    fc.assert(fc.property(arbRun({ locks: true }), fc.oneof(fc.constant(Math.PI / 4), real(0.05, 1.5)), (run, gammaMax) => {
      compared += checkEveryIteration(run, 'sdls', gammaMax === Math.PI / 4 ? {} : { gammaMax }, (q) => { all++; return sdlsStep(run, q, gammaMax); });
    }), { numRuns: 100 });
    expect(compared, `${compared} of ${all}`).toBeGreaterThan(0.75 * all);
  });
});

// ─────────────────────────────────────────────────────────────────────────────────────────────
// FABRIK (Aristidou & Lasenby 2011, Algorithm 1), on the joint positions
// ─────────────────────────────────────────────────────────────────────────────────────────────

/**
 * One iteration of Algorithm 1 on the points p₁ … pₙ (the joints' origins, then the effector), with
 * the distances dᵢ = |pᵢ₊₁ − pᵢ| fixed and the base b = p₁:
 *   the target out of reach (|t − p₁| > Σ dᵢ): for each i, λᵢ = dᵢ / |t − pᵢ|, pᵢ₊₁ = (1 − λᵢ)pᵢ + λᵢt;
 *   else forward reaching, pₙ = t and from the end back λᵢ = dᵢ / |pᵢ₊₁ − pᵢ|, pᵢ = (1 − λᵢ)pᵢ₊₁ + λᵢpᵢ,
 *   then backward reaching, p₁ = b and onward λᵢ = dᵢ / |pᵢ₊₁ − pᵢ|, pᵢ₊₁ = (1 − λᵢ)pᵢ + λᵢpᵢ₊₁.
 * Returns the points after the forward pass (the stretch) and after the whole iteration.
 */
function fabrikIteration(points: V3[], d: number[], base: V3, t: V3): { forward: V3[]; backward: V3[] } {
  const p = points.map((x) => [...x] as V3), n = p.length;
  if (norm(sub(t, p[0])) > d.reduce((s, x) => s + x, 0)) {
    p[0] = base;
    for (let i = 0; i + 1 < n; i++) {
      const lambda = d[i] / norm(sub(t, p[i]));
      p[i + 1] = add(scale(p[i], 1 - lambda), scale(t, lambda));
    }
    return { forward: p.map((x) => [...x] as V3), backward: p };
  }
  p[n - 1] = t; // forward reaching
  for (let i = n - 2; i >= 0; i--) {
    const lambda = d[i] / norm(sub(p[i + 1], p[i]));
    p[i] = add(scale(p[i + 1], 1 - lambda), scale(p[i], lambda));
  }
  const fwd = p.map((x) => [...x] as V3);
  p[0] = base; // backward reaching
  for (let i = 0; i + 1 < n; i++) {
    const lambda = d[i] / norm(sub(p[i + 1], p[i]));
    p[i + 1] = add(scale(p[i], 1 - lambda), scale(p[i + 1], lambda));
  }
  return { forward: fwd, backward: p };
}

const asPoints = (flat: number[]): V3[] => Array.from({ length: flat.length / 3 }, (_, k) => [flat[3 * k], flat[3 * k + 1], flat[3 * k + 2]]);

describe('lecture FABRIK: every iteration moves the points as Algorithm 1 does', () => {
  it('from the core\'s points at the start of each iteration (forward kinematics at the first), both passes, and the stretch out of reach', () => {
    let stretched = 0, reaching = 0;
    fc.assert(fc.property(arbRun({ locks: false }), (run) => {
      const { qs, traces } = runCore(run, 'fabrik', {}, 8);
      // the points at the start: forward kinematics (point index = joint index, the effector after the joints)
      const start = forward(run.chain, qs[0]);
      let points: V3[] = [...start.origins, start.tip];
      const d = points.slice(1).map((x, i) => norm(sub(x, points[i])));
      const base = points[0];
      for (const [k, trace] of traces.entries()) {
        expect(trace.variant).toBe('lecture');
        const mine = fabrikIteration(points, d, base, run.target);
        const gap = norm(sub(run.target, base)) - d.reduce((s, x) => s + x, 0);
        if (Math.abs(gap) < 1e-9) { points = asPoints(trace.backward!); continue; } // (the target at the reach to rounding: either case may be taken)
        if (gap > 0) stretched++; else reaching++;
        const fwd = asPoints(trace.forward!), bwd = asPoints(trace.backward!);
        expect(bwd.length).toBe(points.length);
        const size = 1 + Math.max(...points.map(norm), norm(run.target));
        for (let i = 0; i < points.length; i++) {
          for (let r = 0; r < 3; r++) {
            expect(Math.abs(fwd[i][r] - mine.forward[i][r]), `iteration ${k + 1}, forward point ${i}`).toBeLessThanOrEqual(1e-9 * size);
            expect(Math.abs(bwd[i][r] - mine.backward[i][r]), `iteration ${k + 1}, backward point ${i}`).toBeLessThanOrEqual(1e-9 * size);
          }
        }
        points = bwd; // the next iteration starts from the core's points
      }
    }), { numRuns: 150 });
    expect(stretched).toBeGreaterThan(50);
    expect(reaching).toBeGreaterThan(50);
  });
});

// ─────────────────────────────────────────────────────────────────────────────────────────────
// A joint that cannot move the effector (it lies on the joint's own axis) is not turned
// ─────────────────────────────────────────────────────────────────────────────────────────────

describe('a joint whose axis passes through the effector does not turn (r⊥ = 0; its column of J is 0)', () => {
  /** Two hinges: the root about z at the origin, a wrist about its own x at (0.5, 0, 0) whose effector is `reach` along that x. */
  const wrist = (reach: number): Chain => ({
    joints: [
      { xyz: [0, 0, 0], rpy: [0, 0, 0], axis: [0, 0, 1], limit: null },
      { xyz: [0.5, 0, 0], rpy: [0.3, 0, 0], axis: [1, 0, 0], limit: null },
    ],
    effector: [reach, 0, 0],
  });
  const starts = Array.from({ length: 40 }, (_, k) => [0.7 + 0.13 * k, -2 + 0.1 * k]);

  it('lecture CCD: the wrist stays where it is, whatever the target (it turned by rounding before)', () => {
    for (const q0 of starts) {
      const run: Run = { chain: wrist(0.4), q0, target: [0.2, 0.9, 0.3], locked: [false, false] };
      const { qs } = runCore(run, 'ccd', {}, 3);
      for (const q of qs) expect(q[1]).toBe(q0[1]);
    }
  });

  it('lecture Jacobian transpose: at a stationary point (Jᵀe = 0 but for rounding) nothing moves (α reached 1e40 before)', () => {
    // the wrist's effector on its axis, and a target the root's turn cannot bring nearer: Jᵀe = 0
    const chain: Chain = {
      joints: [
        { xyz: [0.1, 0, 0], rpy: [0, 0, 0], axis: scale([0, -0.9367530500626028, 0.3499910330257204], 1 / norm([0, -0.9367530500626028, 0.3499910330257204])), limit: null },
        { xyz: [0.10152805816325737, 0, 0], rpy: [0, 0, 0], axis: [0, 0, -1], limit: null },
      ],
      effector: [0, 0, 0.37432189895484447],
    };
    const run: Run = { chain, q0: [-Math.PI, -Math.PI], target: forward(chain, [0, 0]).tip, locked: [false, false] };
    const { qs } = runCore(run, 'jacobian-transpose', {}, 3);
    expect(qs.length).toBe(4);
    for (const q of qs) expect(q).toEqual(run.q0);
  });

  it('lecture transpose and pseudo-inverse: nothing moves where the effector is on every joint\'s axis (J is all rounding; the pseudo-inverse sent a joint to its limit)', () => {
    // two hinges about z, the links and the effector along z: J = 0 but for rounding (about 1e-17)
    const chain: Chain = {
      joints: [
        { xyz: [0, 0, 0.1], rpy: [0, 0, 0], axis: [2.146667736360785e-87, 0, -1], limit: [-0.2, 2.4997632322137417] },
        { xyz: [0, 7.08186055051518e-82, -1], rpy: [0, 0, 0], axis: [0, 0, 1], limit: null },
      ],
      effector: [0, 0, 1],
    };
    for (const solver of ['jacobian-transpose', 'pseudo-inverse', 'dls', 'sdls'] as SolverName[]) {
      for (const q0 of [[2.457620623617683, -Math.PI], [0.3, 1.1], [-0.1, 2.5]]) {
        const run: Run = { chain, q0, target: [-3.0706447416961304, -2.632470718714541, 0.1], locked: [false, false] };
        const { qs } = runCore(run, solver, {}, 3);
        for (const q of qs) for (let v = 0; v < 2; v++) expect(Math.abs(q[v] - q0[v]), solver).toBeLessThan(1e-9);
      }
    }
  });

  it('lecture SDLS: the wrist stays where it is also where all of J is small (the effector 1e-6 m from the root\'s axis)', () => {
    for (const q0 of starts) {
      // the effector 1e-6 m from the root's axis: J's other column is 1e-6 long, σmax = 1e-6
      const run: Run = { chain: wrist(-0.5 + 1e-6), q0, target: [0.3, -0.2, 1.5], locked: [false, false] };
      const { qs } = runCore(run, 'sdls', {}, 3);
      for (const q of qs) expect(Math.abs(q[1] - q0[1])).toBeLessThan(1e-9);
      expect(qs[qs.length - 1][0]).not.toBe(q0[0]); // (the root does turn)
    }
  });
});
