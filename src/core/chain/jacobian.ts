/**
 * Jacobians J = ∂p/∂θ (lecture: "What is a Jacobian?", "Computing the Jacobian (analytically)").
 *
 * Layout: row-major Float64Array, m rows × dof columns. For each selected effector there are 3 rows
 * (position: x, y, z) or 6 rows (position, then orientation as world-frame angular velocity ω), the
 * effector's origin being the reference point: the same convention as Robotics Toolbox's `jacob0`.
 * Stacked effectors follow one another (rows 0–2 or 0–5 for the first, and so on). Columns of joints
 * that do not move an effector are zero in that effector's rows.
 *
 * Analytic columns, with a the joint's world axis, o its world origin and p the effector position:
 *   revolute:    ∂p/∂θ = a × (p − o)          (the lecture's aᵢ × qᵢ, qᵢ = p − oᵢ),    ω = a
 *   prismatic:   ∂p/∂d = a,                                                       ω = 0
 *   cylindrical: θ as revolute, d as prismatic
 *   screw:       ∂p/∂θ = a × (p − o) + pitch·a,                                   ω = a
 *   planar:      ∂p/∂u = e1, ∂p/∂v = e2 (world), ∂p/∂φ = a × (p − o'),  o' the moved origin
 *   spherical:   for each local axis wₖ of the moved frame (k = x, y, z):
 *                ∂p/∂δₖ = wₖ × (p − o), ω = wₖ   — derivatives with respect to local angular
 *                increments δ (R ← R·exp([δ]×)), which is how solvers move a spherical joint
 *                (Skeleton.applyDelta); not with respect to the rotation-vector variables themselves.
 */
import { JointKind, type Skeleton } from './skeleton';

/**
 * Analytic Jacobian at the skeleton's current frames (call skeleton.forward() first).
 * `effectors` are effector indices; `out` must hold effectors.length·rows·dof numbers.
 */
export function analyticJacobian(
  skeleton: Skeleton,
  effectors: ArrayLike<number>,
  rows: 3 | 6,
  out: Float64Array,
): Float64Array {
  const n = skeleton.dof;
  const nJ = skeleton.jointCount;
  const { linkFrame: L, jointFrame: F, effectorFrame: E, axis, planeE1, planeE2, pitch, kind, qOffset, moves } = skeleton;
  out.fill(0, 0, effectors.length * rows * n);
  for (let s = 0; s < effectors.length; s++) {
    const k = effectors[s];
    const r0 = s * rows;
    const px = E[16 * k + 12], py = E[16 * k + 13], pz = E[16 * k + 14];
    for (let i = 0; i < nJ; i++) {
      if (!moves[k * nJ + i]) continue;
      const v = qOffset[i];
      const f = 16 * i;
      // world axis a = R_link · axis (the motion about a leaves a unchanged)
      const lx = axis[3 * i], ly = axis[3 * i + 1], lz = axis[3 * i + 2];
      const ax = L[f] * lx + L[f + 4] * ly + L[f + 8] * lz;
      const ay = L[f + 1] * lx + L[f + 5] * ly + L[f + 9] * lz;
      const az = L[f + 2] * lx + L[f + 6] * ly + L[f + 10] * lz;
      const dx = px - L[f + 12], dy = py - L[f + 13], dz = pz - L[f + 14];
      switch (kind[i]) {
        case JointKind.Revolute:
          setColumn(out, r0, rows, n, v, ay * dz - az * dy, az * dx - ax * dz, ax * dy - ay * dx, ax, ay, az);
          break;
        case JointKind.Prismatic:
          setColumn(out, r0, rows, n, v, ax, ay, az, 0, 0, 0);
          break;
        case JointKind.Cylindrical:
          setColumn(out, r0, rows, n, v, ay * dz - az * dy, az * dx - ax * dz, ax * dy - ay * dx, ax, ay, az);
          setColumn(out, r0, rows, n, v + 1, ax, ay, az, 0, 0, 0);
          break;
        case JointKind.Screw: {
          const h = pitch[i];
          setColumn(out, r0, rows, n, v, ay * dz - az * dy + h * ax, az * dx - ax * dz + h * ay, ax * dy - ay * dx + h * az, ax, ay, az);
          break;
        }
        case JointKind.Planar: {
          // e1, e2 are fixed in the joint frame before the rotation φ
          for (let c = 0; c < 2; c++) {
            const e = c === 0 ? planeE1 : planeE2;
            const ex = e[3 * i], ey = e[3 * i + 1], ez = e[3 * i + 2];
            setColumn(out, r0, rows, n, v + c,
              F[f] * ex + F[f + 4] * ey + F[f + 8] * ez,
              F[f + 1] * ex + F[f + 5] * ey + F[f + 9] * ez,
              F[f + 2] * ex + F[f + 6] * ey + F[f + 10] * ez, 0, 0, 0);
          }
          setColumn(out, r0, rows, n, v + 2, ay * dz - az * dy, az * dx - ax * dz, ax * dy - ay * dx, ax, ay, az);
          break;
        }
        case JointKind.Spherical:
          for (let c = 0; c < 3; c++) {
            const wx = L[f + 4 * c], wy = L[f + 4 * c + 1], wz = L[f + 4 * c + 2];
            setColumn(out, r0, rows, n, v + c, wy * dz - wz * dy, wz * dx - wx * dz, wx * dy - wy * dx, wx, wy, wz);
          }
          break;
        default:
          break;
      }
    }
  }
  return out;
}

function setColumn(
  out: Float64Array, r0: number, rows: number, n: number, col: number,
  jx: number, jy: number, jz: number, wx: number, wy: number, wz: number,
): void {
  out[r0 * n + col] = jx;
  out[(r0 + 1) * n + col] = jy;
  out[(r0 + 2) * n + col] = jz;
  if (rows === 6) {
    out[(r0 + 3) * n + col] = wx;
    out[(r0 + 4) * n + col] = wy;
    out[(r0 + 5) * n + col] = wz;
  }
}

/**
 * The step of the numerical Jacobian's central differences, in radians or metres. With a central
 * difference the truncation error is O(h²)·|f'''| ≈ 1e-12 and the rounding error ≈ ε/h ≈ 1e-10,
 * so h = 1e-6 gives about 1e-10 agreement with the analytic Jacobian for unit-sized chains.
 */
export const NUMERICAL_JACOBIAN_STEP = 1e-6;

/**
 * Numerical Jacobian by central differences (the lecture's "Computing the Jacobian ... Numerically"):
 * column j = (f(θ + h eⱼ) − f(θ − h eⱼ)) / 2h. Orientation rows use the rotation between the two
 * perturbed effector frames, ω ≈ vee(R₊R₋ᵀ − R₋R₊ᵀ)/(4h) (world frame). Limits are ignored while
 * differencing. Restores q and the frames afterwards. Allocates a few scratch arrays (not for hot paths).
 */
export function numericalJacobian(
  skeleton: Skeleton,
  effectors: ArrayLike<number>,
  rows: 3 | 6,
  out: Float64Array,
  h = NUMERICAL_JACOBIAN_STEP,
): Float64Array {
  const n = skeleton.dof;
  const saved = Float64Array.from(skeleton.q);
  const dq = new Float64Array(n);
  const plus = new Float64Array(16 * skeleton.effectorCount);
  for (let j = 0; j < n; j++) {
    dq.fill(0);
    dq[j] = h;
    skeleton.q.set(saved);
    skeleton.applyDelta(dq, 1, false);
    skeleton.forward();
    plus.set(skeleton.effectorFrame);
    skeleton.q.set(saved);
    skeleton.applyDelta(dq, -1, false);
    skeleton.forward();
    const minus = skeleton.effectorFrame;
    for (let s = 0; s < effectors.length; s++) {
      const b = 16 * effectors[s];
      const r0 = s * rows;
      for (let r = 0; r < 3; r++) out[(r0 + r) * n + j] = (plus[b + 12 + r] - minus[b + 12 + r]) / (2 * h);
      if (rows === 6) {
        // M = R₊R₋ᵀ; ω·2h ≈ vee((M − Mᵀ)/2)
        const m = (r: number, c: number) =>
          plus[b + r] * minus[b + c] + plus[b + 4 + r] * minus[b + 4 + c] + plus[b + 8 + r] * minus[b + 8 + c];
        out[(r0 + 3) * n + j] = (m(2, 1) - m(1, 2)) / (4 * h);
        out[(r0 + 4) * n + j] = (m(0, 2) - m(2, 0)) / (4 * h);
        out[(r0 + 5) * n + j] = (m(1, 0) - m(0, 1)) / (4 * h);
      }
    }
  }
  skeleton.q.set(saved);
  skeleton.forward();
  return out;
}
