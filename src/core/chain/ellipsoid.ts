/**
 * The manipulability ellipsoid of one effector at the pose shown: the velocities {J q̇ : |q̇| ≤ 1}
 * the joints can give it (Yoshikawa 1985). With the SVD J = U Σ Vᵀ of its position Jacobian (3 × n),
 * the ellipsoid's semi-axes are σᵢ uᵢ. The playground draws it; a workspace keeps a frame from
 * allocating.
 */
import { analyticJacobian } from './jacobian';
import type { Skeleton } from './skeleton';
import { createSvdWorkspace, svd, type SvdWorkspace } from '../math/linalg';

export interface EllipsoidWorkspace {
  /** J, 3 × dof row-major: the position rows of the effector's Jacobian at the pose */
  readonly J: Float64Array;
  /** the ellipsoid's axes: U (3×3 row-major, orthonormal columns uᵢ) and σ (3, descending, 0 for the missing ones) */
  readonly U: Float64Array;
  readonly sigma: Float64Array;
  /** the effector, as the list analyticJacobian takes */
  readonly effectorList: Int32Array;
  readonly svd: SvdWorkspace;
}

export function createEllipsoidWorkspace(dof: number): EllipsoidWorkspace {
  return {
    J: new Float64Array(3 * dof),
    U: new Float64Array(9),
    sigma: new Float64Array(3),
    effectorList: Int32Array.of(0),
    svd: createSvdWorkspace(3, Math.max(1, dof)),
  };
}

/**
 * J (position rows) of `effector` at the skeleton's pose (forward() done), and its SVD padded to
 * 3×3: with fewer than 3 joint variables the SVD has fewer than 3 singular triples, and the
 * missing columns of U are completed to a right-handed orthonormal frame by cross products, with
 * σ = 0 (a flat ellipsoid).
 * A chain without joint variables gives σ = 0 and U = I. Allocates nothing.
 */
export function manipulabilityEllipsoid(sk: Skeleton, effector: number, ws: EllipsoidWorkspace): void {
  ws.effectorList[0] = effector;
  analyticJacobian(sk, ws.effectorList, 3, ws.J);
  const U = ws.U, sigma = ws.sigma;
  if (sk.dof === 0) { sigma.fill(0); U.fill(0); U[0] = U[4] = U[8] = 1; return; }
  const r = svd(ws.J, 3, sk.dof, ws.svd);
  // U: 3×r row-major → 3×3
  const k = r.r;
  U.fill(0);
  sigma.fill(0);
  for (let c = 0; c < k && c < 3; c++) {
    sigma[c] = r.sigma[c];
    for (let row = 0; row < 3; row++) U[3 * row + c] = r.U[row * k + c];
  }
  if (k < 2) {
    // u₂ = u₁ × h, with h a unit axis not near u₁
    const ux = U[0], uy = U[3], uz = U[6];
    const far = Math.abs(ux) > 0.9, hx = far ? 0 : 1, hy = far ? 1 : 0, hz = 0;
    U[1] = uy * hz - uz * hy; U[4] = uz * hx - ux * hz; U[7] = ux * hy - uy * hx;
    normaliseColumn(U, 1);
  }
  // u₃ = u₁ × u₂
  if (k < 3) { U[2] = U[3] * U[7] - U[6] * U[4]; U[5] = U[6] * U[1] - U[0] * U[7]; U[8] = U[0] * U[4] - U[3] * U[1]; normaliseColumn(U, 2); }
}

function normaliseColumn(U: Float64Array, c: number): void {
  const l = Math.hypot(U[c], U[3 + c], U[6 + c]) || 1;
  U[c] /= l; U[3 + c] /= l; U[6 + c] /= l;
}
