/**
 * CCD's root-to-tip sweep out of reach (the layer `ccdReverseSweep`), used by ../ccd.ts.
 */
import type { CcdWorkspace } from '../ccdWorkspace';
import type { IkProblem, SolverOptions } from '../types';

// Unreachable targets: a sweep from the root to the tip.
//
// A tip-to-root sweep curls the chain toward a target it cannot reach: the last joint points the last
// link at the target, and every joint nearer the root then only swings that bent end; the curl
// unrolls a little each sweep (on the 100-joint snake 98 % of unreachable targets are still curled
// after 100 sweeps). The best a chain can do for a target beyond its reach is to stretch straight
// toward it, and from a straight (or nearly straight) start a root-to-tip sweep of the same rule
// keeps it so: the root turns the whole chain to the target, each later joint then finds the rest of
// the chain already pointing at the target from its own pivot and turns little (Lander 1998 notes
// that the order of the joints is free). So when the single goal lies beyond the reach bound of its
// effector (Skeleton.reachUpperBound, measured from the root joint: no pose of the chain reaches it),
// the sweep runs root to tip, plain rule, sub-steps recorded in that order (the layer
// `ccdReverseSweep`; the lecture's rule always sweeps tip to root).
//
// Going root to tip, joint i's frame from the last forward() is out of date by the motion its
// ancestors made earlier in this sweep. That motion is one rigid transform (they all lie on the path
// to the one effector), kept in `carried` and composed with each update: the sweep stays O(n).

/** Whether this sweep runs root to tip: not the lecture's rule, no obstacles, no ball joints, one goal beyond reach. */
export function reverseSweep(problem: IkProblem, ws: CcdWorkspace, options: SolverOptions): boolean {
  if (!options.ccdReverseSweep || ws.avoid || problem.goals.length !== 1 || ws.hasBall) return false;
  const t = problem.goals[0].position, F = problem.skeleton.jointFrame, b = 16 * ws.goalRoot[0];
  const dx = t[0] - F[b + 12], dy = t[1] - F[b + 13], dz = t[2] - F[b + 14];
  return Math.sqrt(dx * dx + dy * dy + dz * dz) > ws.goalReach[0] + 1e-12;
}

/** carried ← identity. */
export function resetCarried(ws: CcdWorkspace): void {
  const M = ws.carried;
  M.fill(0);
  M[0] = 1; M[4] = 1; M[8] = 1;
}

/** sc.pivot, sc.axis (from the last forward()) ← carried by the motion made so far. */
export function carryFrame(ws: CcdWorkspace): void {
  const sc = ws.scratch;
  const M = ws.carried;
  const ox = sc.pivot[0], oy = sc.pivot[1], oz = sc.pivot[2], ax = sc.axis[0], ay = sc.axis[1], az = sc.axis[2];
  sc.pivot[0] = M[0] * ox + M[3] * oy + M[6] * oz + M[9];
  sc.pivot[1] = M[1] * ox + M[4] * oy + M[7] * oz + M[10];
  sc.pivot[2] = M[2] * ox + M[5] * oy + M[8] * oz + M[11];
  sc.axis[0] = M[0] * ax + M[3] * ay + M[6] * az;
  sc.axis[1] = M[1] * ax + M[4] * ay + M[7] * az;
  sc.axis[2] = M[2] * ax + M[5] * ay + M[8] * az;
}

/** carried ← (the update just made, in sc) ∘ carried. */
export function composeCarried(ws: CcdWorkspace): void {
  const sc = ws.scratch;
  const angle = sc.turn, slide = sc.slide;
  if (angle === 0 && slide === 0) return;
  const ox = sc.pivot[0], oy = sc.pivot[1], oz = sc.pivot[2], ax = sc.axis[0], ay = sc.axis[1], az = sc.axis[2];
  const c = sc.trig ? sc.cos : Math.cos(angle), s = sc.trig ? sc.sin : Math.sin(angle), M = ws.carried;
  // each column of the rotation turns about a; the translation is a point: turned about the pivot, then slid
  // (Rodrigues' formula, as movePoint; written out so that no double is passed to a call)
  for (let k = 0; k < 12; k += 3) {
    const point = k === 9;
    const x = M[k] - (point ? ox : 0), y = M[k + 1] - (point ? oy : 0), z = M[k + 2] - (point ? oz : 0);
    const w = (ax * x + ay * y + az * z) * (1 - c);
    M[k] = x * c + (ay * z - az * y) * s + ax * w + (point ? ox + slide * ax : 0);
    M[k + 1] = y * c + (az * x - ax * z) * s + ay * w + (point ? oy + slide * ay : 0);
    M[k + 2] = z * c + (ax * y - ay * x) * s + az * w + (point ? oz + slide * az : 0);
  }
}
