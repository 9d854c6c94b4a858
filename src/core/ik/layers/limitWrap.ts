/**
 * The limit-wrap layer (`limitWrap`) of the Jacobian methods: a joint angle whose limits span a full
 * turn goes round (±2π) instead of stopping at a limit; and CCD's part (limitTurn): the same turn the
 * other way round, or the better end of the allowed range.
 */
import { JointKind, type Skeleton } from '../../chain/skeleton';
import type { CcdScratch } from '../ccdWorkspace';
import { turnError } from '../ccdObjective';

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

/**
 * A turn outside the allowed [a, b]: the same turn ± 2π (the same pose) if `wrap` and that lies
 * inside, else the end of [a, b] with the smaller error (for the plain hinge the error is a sinusoid,
 * so over an interval not containing its minimum the best is an end; an infinite end, no limit on
 * that side, is the clamp of `turn` itself). Reads turn, a and b from scalars[Out.turn, Out.lo,
 * Out.hi]; the result in sc.limited; returns true if clamped.
 */
export function limitTurn(sc: CcdScratch, wrap: boolean): boolean {
  const turn = sc.wanted, a = sc.lo, b = sc.hi;
  const down = turn - 2 * Math.PI, up = turn + 2 * Math.PI;
  if (wrap && down >= a && down <= b) { sc.limited = down; return false; }
  if (wrap && up >= a && up <= b) { sc.limited = up; return false; }
  if (!Number.isFinite(a)) { sc.limited = b; return true; }
  if (!Number.isFinite(b)) { sc.limited = a; return true; }
  sc.x = a; turnError(sc);
  const ea = sc.error;
  sc.x = b; turnError(sc);
  const eb = sc.error;
  sc.limited = ea === eb ? (turn < a ? a : b) : ea < eb ? a : b;
  return true;
}
