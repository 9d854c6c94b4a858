/**
 * The null space of a redundant chain's Jacobian (lesson 8): joint motions that do not move the
 * effector. For J (m×n) the projector onto it is
 *
 *   N = I − J†J = I − Σ_{σᵢ > 0} vᵢ vᵢᵀ
 *
 * (J† the Moore–Penrose pseudo-inverse, vᵢ the right singular vectors of J's non-zero singular
 * values; Buss 2009 §5; Liégeois 1977, "Automatic supervisory control of the configuration and
 * behavior of multibody mechanisms", IEEE SMC 7(12)). Any joint velocity N z moves the effector at
 * J N z = 0: to first order the tip stays put, whatever z is. Following N z for a finite distance
 * curves away from the pinned tip at second order, so each small step here is followed by one
 * pseudo-inverse correction Δθ = J†(t − p) back onto it (the usual drift correction of
 * resolved-rate control). A secondary goal uses the same motion with z = −∇H: here H is how close
 * the joints are to their limits, H(θ) = Σ ((θᵢ − cᵢ)/hᵢ)², cᵢ the middle of joint i's range and hᵢ
 * half its width (Liégeois's gradient projection). Built on the core's FK, Jacobian and SVD. No DOM.
 */
import type { Skeleton } from '../../core/chain/skeleton';
import { analyticJacobian } from '../../core/chain/jacobian';
import { createSvdWorkspace, pseudoInverseApply, svd, type SvdWorkspace } from '../../core/math/linalg';
import { selectRows } from './inverses';

/** The rows of the position Jacobian a planar chain in the xy plane uses: x and y. */
const PLANAR_ROWS = [0, 1];

/** The in-plane position Jacobian (2×n, row-major) of the first effector at the skeleton's pose. */
export function planarJacobian(sk: Skeleton): Float64Array {
  const J3 = analyticJacobian(sk, [0], 3, new Float64Array(3 * sk.dof));
  return selectRows(J3, sk.dof, PLANAR_ROWS);
}

/** N = I − J†J (n×n, row-major) from the SVD of J; singular values ≤ 1e-10·σ₁ count as zero. */
export function nullSpaceProjector(J: Float64Array, m: number, n: number, ws: SvdWorkspace = createSvdWorkspace(m, n)): Float64Array {
  svd(J, m, n, ws);
  const N = new Float64Array(n * n);
  for (let i = 0; i < n; i++) N[i * n + i] = 1;
  const cutoff = 1e-10 * (ws.r > 0 ? ws.sigma[0] : 0);
  for (let c = 0; c < ws.r; c++) {
    if (!(ws.sigma[c] > cutoff)) continue;
    for (let i = 0; i < n; i++) for (let j = 0; j < n; j++) N[i * n + j] -= ws.V[i * ws.r + c] * ws.V[j * ws.r + c];
  }
  return N;
}

/** y = A x for a square n×n row-major A. */
export function applySquare(A: Float64Array, x: ArrayLike<number>, n: number): Float64Array {
  const y = new Float64Array(n);
  for (let i = 0; i < n; i++) { let s = 0; for (let j = 0; j < n; j++) s += A[i * n + j] * x[j]; y[i] = s; }
  return y;
}

/** Joint limits for the secondary goal: one [lower, upper] per variable (radians). */
export type Limits = readonly (readonly [number, number])[];

/** H(θ) = Σ ((θᵢ − cᵢ)/hᵢ)²: 0 with every joint in the middle of its range, n with every joint at a limit. */
export function limitCost(q: ArrayLike<number>, limits: Limits): number {
  let H = 0;
  for (let i = 0; i < limits.length; i++) { const [lo, hi] = limits[i]; const c = (lo + hi) / 2, h = (hi - lo) / 2; H += ((q[i] - c) / h) ** 2; }
  return H;
}

/** −∇H(θ): the direction in joint space that moves every joint towards the middle of its range. */
export function limitDescent(q: ArrayLike<number>, limits: Limits): Float64Array {
  const g = new Float64Array(limits.length);
  for (let i = 0; i < limits.length; i++) { const [lo, hi] = limits[i]; const c = (lo + hi) / 2, h = (hi - lo) / 2; g[i] = (-2 * (q[i] - c)) / (h * h); }
  return g;
}

/** The first effector's position in the plane (x, y). */
function tip(sk: Skeleton): [number, number] {
  return [sk.effectorFrame[12], sk.effectorFrame[13]];
}

/**
 * One step of self-motion: θ ← θ + h·N z(θ), then one correction θ ← θ + J†(t − p) back onto the pinned
 * tip t (cut-off 1e-10: the textbook J†). `z` is a fixed vector or a function of θ. Returns |N z|.
 */
export function selfMotionStep(sk: Skeleton, pinned: readonly [number, number], z: ArrayLike<number> | ((q: Float64Array) => ArrayLike<number>), h: number): number {
  const n = sk.dof;
  const J = planarJacobian(sk);
  const N = nullSpaceProjector(J, 2, n);
  const zv = typeof z === 'function' ? z(sk.q) : z;
  const dq = applySquare(N, zv, n);
  let norm = 0;
  for (let v = 0; v < n; v++) { sk.q[v] += h * dq[v]; norm += dq[v] * dq[v]; }
  sk.forward();
  // drift correction: J†e, e = t − p, with the J of the new pose
  const J2 = planarJacobian(sk);
  const ws = createSvdWorkspace(2, n);
  svd(J2, 2, n, ws);
  const p = tip(sk);
  const e = Float64Array.of(pinned[0] - p[0], pinned[1] - p[1]);
  const corr = pseudoInverseApply(new Float64Array(n), ws, e, 1e-10);
  for (let v = 0; v < n; v++) sk.q[v] += corr[v];
  sk.forward();
  return Math.sqrt(norm);
}

/**
 * The pose reached by moving a distance s along N z from θ₀ with the tip pinned where it is at θ₀,
 * in steps of at most `h` (s may be negative: along −N z). Returns the path's poses (the first is θ₀)
 * and leaves the skeleton at the last one.
 */
export function selfMotion(sk: Skeleton, q0: ArrayLike<number>, z: ArrayLike<number>, s: number, h = 0.01): Float64Array[] {
  sk.setQ(Array.from(q0));
  const pinned = tip(sk);
  const steps = Math.ceil(Math.abs(s) / h);
  const path = [Float64Array.from(sk.q)];
  const sign = Math.sign(s);
  for (let k = 0; k < steps; k++) {
    const hk = Math.min(h, Math.abs(s) - k * h) * sign;
    selfMotionStep(sk, pinned, z, hk);
    path.push(Float64Array.from(sk.q));
  }
  return path;
}
