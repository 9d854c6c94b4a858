/**
 * The limit-wrap layer (`limitWrap`) of the Jacobian methods: a joint angle whose limits span a full
 * turn goes round (±2π) instead of stopping at a limit. (CCD's part of the layer is in ../ccd.ts
 * limitTurn: the same turn the other way round, or the better end of the range.)
 */
import { JointKind, type Skeleton } from '../../chain/skeleton';

/**
 * Which variables wrap around: the rotation angle of a revolute, cylindrical or planar joint whose
 * limits span 2π or more (UR5's ±π, Puma's q6 ±266°). θ and θ ± 2π are the same pose, so such a joint
 * has no wall at its limits: a step that would leave [min, max] is brought back by a whole turn
 * instead of clamped, and the joint is never blocked there. Clamping would stop it at +π while the
 * pose it is heading for is just past −π, a local minimum that exists only in the numbers. (Not the
 * screw: its angle also drives a slide, so θ ± 2π is another pose.)
 */
export function wrappingAngles(sk: Skeleton): Uint8Array {
  const wraps = new Uint8Array(sk.dof);
  for (let i = 0; i < sk.jointCount; i++) {
    const k = sk.kind[i];
    const v = k === JointKind.Revolute || k === JointKind.Cylindrical ? sk.qOffset[i] : k === JointKind.Planar ? sk.qOffset[i] + 2 : -1;
    if (v >= 0 && sk.upper[v] - sk.lower[v] >= 2 * Math.PI && Number.isFinite(sk.upper[v] - sk.lower[v])) wraps[v] = 1;
  }
  return wraps;
}

/**
 * θ ← θ ⊕ Δθ, wrapping the `wraps` angles by whole turns into their limits, then clamping everything
 * to the limits. Returns how many angles were wrapped (for the trace's layers.wrapped).
 */
export function applyStepWithinLimits(sk: Skeleton, dq: Float64Array, wraps: Uint8Array): number {
  sk.applyDelta(dq, 1, false);
  const { q, lower, upper } = sk;
  const turn = 2 * Math.PI;
  let wrapped = 0;
  for (let v = 0; v < sk.dof; v++) {
    if (!wraps[v]) continue;
    if (q[v] > upper[v]) { q[v] -= turn * Math.ceil((q[v] - upper[v]) / turn); wrapped++; }
    else if (q[v] < lower[v]) { q[v] += turn * Math.ceil((lower[v] - q[v]) / turn); wrapped++; }
  }
  sk.clampToLimits();
  return wrapped;
}
