/**
 * The limit-blocking layer (`limitBlocking`) of the Jacobian methods: a joint on a limit that the
 * step pushes further out is left out of J, and the step recomputed for the others.
 */
import { JointKind } from '../../chain/skeleton';
import { zeroColumn, type JacobianWorkspace } from '../jacobianCommon';
import type { IkProblem } from '../types';

/** How many times Δθ is recomputed after blocking joints that push against a limit. */
export const LIMIT_PASSES = 2;

/**
 * A variable within this distance of a limit (radians or metres) counts as "on" it. Clamping puts a
 * variable exactly on its limit, so this only has to absorb rounding.
 */
const LIMIT_TOLERANCE = 1e-9;

/**
 * Step 2's limit rule, the "clamping loop" (a simple form of Baerlocher & Boulic's clamping loop,
 * "An inverse kinematics architecture enforcing an arbitrary number of strict priority levels", The
 * Visual Computer 20, 2004): a variable that sits on a limit while Δθ pushes it further out would
 * only be clamped back, and the rest of the chain, which counted on its motion, would fall short. So
 * its column of J is zeroed (it is "blocked" for this step) and the caller recomputes Δθ, which then
 * leaves the work to the other joints. Returns how many variables it newly blocked (0: Δθ is final).
 *
 * Only one-variable-per-axis variables are blocked (revolute, prismatic, cylindrical, planar, screw;
 * not the full-turn angles of wrappingAngles, which have no wall). A spherical joint's limits bound
 * the components of its rotation vector, while Δθ turns it by a local increment that changes all
 * three at once: blocking its three columns whenever one component is on a limit froze whole limbs
 * (measured on the humanoid: 91 % of position targets with 10 restarts, 99 % when spherical joints are
 * only clamped), so they are only clamped, by applyStepWithinLimits.
 */
export function blockLimitPushers(problem: IkProblem, ws: JacobianWorkspace): number {
  const sk = problem.skeleton;
  const { q, lower, upper } = sk;
  const { dq, blocked, J, m, n } = ws;
  const wraps = ws.activeWraps;
  let count = 0;
  for (let i = 0; i < sk.jointCount; i++) {
    if (sk.kind[i] === JointKind.Spherical) continue;
    const v0 = sk.qOffset[i];
    for (let v = v0; v < v0 + sk.jointDof[i]; v++) {
      if (blocked[v] || wraps[v]) continue;
      const pushesOut = (dq[v] < 0 && q[v] <= lower[v] + LIMIT_TOLERANCE) || (dq[v] > 0 && q[v] >= upper[v] - LIMIT_TOLERANCE);
      if (pushesOut) { blocked[v] = 1; zeroColumn(J, m, n, v); count++; }
    }
  }
  return count;
}
