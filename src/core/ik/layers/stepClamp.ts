/**
 * The step-clamp layer (`maxStep`; Infinity: off) of the Jacobian methods [Buss §4–§6 and his code's
 * MaxAngle… constants]: Δθ ← Δθ · min(1, maxStep / max|Δθᵢ|), so that a step near a singular pose
 * cannot jump. A non-finite Δθ (never expected) becomes 0, so no NaN can reach the joints.
 */
import type { JacobianWorkspace } from '../jacobianCommon';
import type { SolverOptions } from '../types';

/** Clamps ws.dq to options.maxStep; the factor applied goes into ws.stepFactor (0 for a non-finite Δθ). */
export function clampStep(ws: JacobianWorkspace, options: SolverOptions): void {
  const dq = ws.dq, maxStep = options.maxStep;
  let big = 0;
  for (let v = 0; v < dq.length; v++) {
    const a = Math.abs(dq[v]);
    if (!(a <= big)) big = a; // also catches NaN
  }
  if (!(big < Infinity)) { dq.fill(0); ws.stepFactor = 0; return; }
  if (big <= maxStep) { ws.stepFactor = 1; return; }
  const s = maxStep / big;
  for (let v = 0; v < dq.length; v++) dq[v] *= s;
  ws.stepFactor = s;
}
