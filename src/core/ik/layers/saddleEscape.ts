/**
 * The saddle-escape layer (`saddleEscape`): after an iteration that made (almost) no progress short
 * of the tolerance, a turn along a direction of negative curvature of ½|e|², out of a saddle such as
 * the straight start with the target on the chain's line, where every first-order method stands
 * still. escapeSaddle serves the Jacobian methods (from ../jacobianCommon.ts finishJacobianStep),
 * leaveSaddleAfter CCD and FABRIK (after a sweep or an iteration).
 */
import type { Skeleton } from '../../chain/skeleton';
import { JointKind } from '../../chain/skeleton';
import { recordDistance } from '../goals';
import { beginJacobianStep, createJacobianWorkspace, merit, type JacobianWorkspace } from '../jacobianCommon';
import { BACKTRACKS, ROUNDING_FLOOR } from './lineSearch';
import { applyStepWithinLimits } from './limitWrap';
import { negativeCurvature } from './newtonStretch';
import { STEP_RADIUS, type IkProblem, type SolverName, type SolverOptions, type StepTrace } from '../types';

/** Scratch for leaveSaddle, kept by the CCD and FABRIK workspaces: a Jacobian workspace and the skeleton it was built for. */
export interface SaddleScratch { ws: JacobianWorkspace | null; skeleton: Skeleton | null }

/**
 * The Jacobian workspace of `scratch` for `problem`: the one there if it was built for this skeleton
 * and goals of the same effectors and kinds, else a new one (built on the first stall, then reused).
 */
function saddleWorkspace(problem: IkProblem, scratch: SaddleScratch, solver: SolverName): JacobianWorkspace {
  const ws = scratch.ws;
  let same = ws !== null && scratch.skeleton === problem.skeleton && ws.goalRows.length === problem.goals.length;
  for (let g = 0; same && g < problem.goals.length; g++) {
    const goal = problem.goals[g];
    same = ws!.goalEffector[g][0] === goal.effector && ws!.goalRows[g] === (goal.rotation ? 6 : 3);
  }
  if (same) return ws!;
  scratch.skeleton = problem.skeleton;
  return (scratch.ws = createJacobianWorkspace(problem, solver, { svd: false, scalar: 'none' }));
}

/** A step that lowers the merit by less than this fraction counts as no progress (see escapeSaddle). */
export const SADDLE_PROGRESS = 1e-6;

/**
 * The end of a CCD sweep or a FABRIK iteration: where it made (almost) no progress while still short
 * of the tolerance (a converged iteration makes none either, and solve() stops before it), and the
 * problem is one position goal, the way out of a saddle (leaveSaddle), with `scratch`'s workspace.
 * Sets trace.saddle, and trace.errorAfter when the chain was turned.
 */
export function leaveSaddleAfter(problem: IkProblem, trace: StepTrace, scratch: SaddleScratch, options: SolverOptions): void {
  trace.saddle = false;
  if (problem.goals.length !== 1 || problem.goals[0].rotation || !(trace.errorAfter > options.tolerance)) return;
  if (trace.errorAfter < (1 - SADDLE_PROGRESS) * trace.errorBefore) return;
  trace.saddle = leaveSaddle(problem, saddleWorkspace(problem, scratch, trace.solver), options);
  if (trace.saddle) recordDistance(problem, trace, true);
}

/**
 * The way out of a saddle for the methods without a Jacobian (CCD, FABRIK), for when one of their
 * iterations made (almost) no progress: a chain lying on one line with its target on that line (the
 * straight start, or a chain CCD has folded flat onto it) can be such a point. Each joint sees the
 * effector and the target on one line through its pivot, so where no joint has the target behind
 * it, no turn of one joint alone brings them closer, and both FABRIK passes keep the points on the
 * line. From the skeleton's current pose, as escapeSaddle does for the Jacobian
 * methods: a turn along a direction of negative curvature of ½|e|², if one lowers the error. For
 * one position goal without spherical joints on its path (the case of ./newtonStretch.ts), and no
 * obstacles; elsewhere these methods are left as they are. `ws` is a Jacobian workspace for the
 * problem (saddleWorkspace), used as scratch. Returns whether the chain was turned (the frames are
 * those of q either way).
 */
export function leaveSaddle(problem: IkProblem, ws: JacobianWorkspace, options: SolverOptions): boolean {
  // one position goal, no spherical joint on its path, no obstacles (the turn does not look at them)
  if (ws.newton === null || problem.obstacles.length > 0) return false;
  ws.activeWraps = options.limitWrap ? ws.wraps : ws.noWraps;
  beginJacobianStep(problem, ws, null);
  const floor = ROUNDING_FLOOR * ws.reach;
  if (ws.meritBefore <= 0.5 * floor * floor) return false;
  const sk = problem.skeleton;
  ws.qBefore.set(sk.q);
  ws.dq.fill(0);
  if (!saddleDirection(problem, ws, options)) return false;
  saddleTurn[1] = ws.meritBefore;
  if (turnOutOfSaddle(problem, ws)) return true;
  sk.forward(); // (the frames of the last try)
  return false;
}

/**
 * Where the gradient Jᵀe (nearly) vanishes but the chain is not at a minimum, every first-order
 * method stands still: the straight chain with its target straight behind it is the standard case
 * (e lies along the chain, every column of J across it, so Jᵀe = 0). The second-order term that
 * Gauss–Newton drops tells which way is down: for a rotation about the world axis a through o,
 * r = p − o, the merit's curvature is H_vv = (JᵀJ)_vv + S_vv with
 *   S_vv = Σ_g w_g² s_g (t_g − p_g)·(r − a (a·r))      (∂²p/∂θ² = a (a·r) − r)
 * and H_vv < 0 means that turning joint v lowers the error at second order however it turns
 * (Nocedal & Wright, "Numerical Optimization", §4.3 on directions of negative curvature): with the
 * target behind the straight chain's root, every joint; with it on the chain's line short of the tip,
 * every joint beyond the target. So from the start of the step, the variable with the most negative
 * H_vv is turned by options.maxStep (halved up to BACKTRACKS times until the merit falls below what
 * the ordinary step reached, then the other way). Where no single variable curves down (the target
 * between the last joint and the tip: only folding the chain helps) and there is one position goal,
 * the direction is H's eigenvector of its most negative eigenvalue instead (./newtonStretch.ts
 * negativeCurvature). Only tried after a step that made (almost) no progress, so it never changes
 * an ordinary iteration.
 * Returns whether it was taken (then the skeleton, ws.dq and the trace's errors and step scale are
 * set; otherwise the state of the ordinary step is restored).
 */
export function escapeSaddle(problem: IkProblem, ws: JacobianWorkspace, options: SolverOptions, taken: boolean): boolean {
  const sk = problem.skeleton;
  const kept = ws.colScratch; // the ordinary step's result, to restore
  kept.set(sk.q);
  const keptMerit = taken ? ws.meritAfter : ws.meritBefore;
  sk.q.set(ws.qBefore);
  sk.forward();
  saddleTurn[1] = keptMerit;
  if (saddleDirection(problem, ws, options) && turnOutOfSaddle(problem, ws)) return true;
  // not taken: back to the ordinary step's result
  sk.q.set(kept);
  sk.forward();
  merit(problem, ws);
  return false;
}

/**
 * escapeSaddle's direction at the current frames (those of ws.qBefore), into ws.escape, with the
 * first turn (±options.maxStep) into saddleTurn[0]. Returns false where none curves down.
 */
function saddleDirection(problem: IkProblem, ws: JacobianWorkspace, options: SolverOptions): boolean {
  const sk = problem.skeleton;
  // S_vv over the goals' position rows (see escapeSaddle), then H_vv and its most negative entry
  const L = sk.linkFrame, E = sk.effectorFrame, axis = sk.axis;
  let best = -1;
  let bestCurvature = 0;
  const S = ws.curvature;
  S.fill(0);
  for (let g = 0; g < problem.goals.length; g++) {
    const goal = problem.goals[g];
    const w2 = goal.positionWeight * goal.positionWeight * ws.goalClamp[g];
    const b = 16 * goal.effector;
    const px = E[b + 12], py = E[b + 13], pz = E[b + 14];
    const ex = w2 * (goal.position[0] - px), ey = w2 * (goal.position[1] - py), ez = w2 * (goal.position[2] - pz);
    for (let i = sk.effectorParent[goal.effector]; i >= 0; i = sk.parent[i]) {
      const kind = sk.kind[i];
      if (kind === JointKind.Prismatic || kind === JointKind.Screw) continue;
      const f = 16 * i;
      const rx = px - L[f + 12], ry = py - L[f + 13], rz = pz - L[f + 14];
      const er = ex * rx + ey * ry + ez * rz;
      const axes = kind === JointKind.Spherical ? 3 : 1;
      for (let c = 0; c < axes; c++) {
        let ax: number, ay: number, az: number;
        if (kind === JointKind.Spherical) { ax = L[f + 4 * c]; ay = L[f + 4 * c + 1]; az = L[f + 4 * c + 2]; }
        else {
          const lx = axis[3 * i], ly = axis[3 * i + 1], lz = axis[3 * i + 2];
          ax = L[f] * lx + L[f + 4] * ly + L[f + 8] * lz;
          ay = L[f + 1] * lx + L[f + 5] * ly + L[f + 9] * lz;
          az = L[f + 2] * lx + L[f + 6] * ly + L[f + 10] * lz;
        }
        const v = kind === JointKind.Planar ? sk.qOffset[i] + 2 : sk.qOffset[i] + c;
        S[v] += er - (ex * ax + ey * ay + ez * az) * (ax * rx + ay * ry + az * rz); // S_vv, summed over the goals
      }
    }
  }
  // the whole curvature: plus (JᵀJ)_vv, the goals' rows of J (the position rows with this step's clamp factors)
  const { J, n } = ws;
  for (let g = 0; g < problem.goals.length; g++) {
    const r0 = ws.goalRow[g], rows = ws.goalRows[g], clamp = ws.goalClamp[g];
    for (let r = r0; r < r0 + rows; r++) {
      const k = r < r0 + 3 ? clamp : 1;
      for (let v = 0; v < n; v++) S[v] += k * J[r * n + v] * J[r * n + v];
    }
  }
  for (let v = 0; v < n; v++) if (!problem.locked[v] && S[v] < bestCurvature) { bestCurvature = S[v]; best = v; }
  // The direction: that variable alone; where none curves down (beyond rounding), for one position
  // goal, H's eigenvector of its most negative eigenvalue (./newtonStretch.ts negativeCurvature)
  const dir = ws.escape;
  let found = false;
  // the first turn, ±maxStep (../types.ts stepRadius), straight into saddleTurn[0] (not a local: see saddleTurn)
  saddleTurn[0] = options.maxStep;
  if (!(saddleTurn[0] < Infinity)) saddleTurn[0] = STEP_RADIUS;
  if (best >= 0 && bestCurvature < -1e-9 * ws.reach * ws.reach) {
    dir.fill(0);
    dir[best] = 1;
    found = true;
    // turn toward the side with room first (a variable on its upper limit turns down)
    if (!ws.activeWraps[best] && sk.q[best] + 0.5 * saddleTurn[0] > sk.upper[best]) saddleTurn[0] = -saddleTurn[0];
  } else if (ws.newton !== null && negativeCurvature(problem, ws, dir)) {
    found = true;
    // downhill first, if the gradient Jᵀe tells (dir·Jᵀe < 0: turn the other way)
    let slope = 0;
    for (let v = 0; v < n; v++) {
      let g = 0;
      for (let r = 0; r < ws.m; r++) g += J[r * n + v] * ws.e[r];
      slope += g * dir[v];
    }
    if (slope < 0) saddleTurn[0] = -saddleTurn[0];
  }
  return found;
}

/**
 * turnOutOfSaddle's first turn (radians) and the merit to beat. A typed array: V8 boxes doubles
 * passed between functions, and a local taking the turn from the options and then its negation
 * would be boxed too (../jacobianCommon.ts, "Allocation").
 */
const saddleTurn = new Float64Array(2);

/**
 * From ws.qBefore, turns by saddleTurn[0] along ws.escape, halved up to BACKTRACKS times until the
 * merit falls below saddleTurn[1], then the other way. Returns whether it was taken (skeleton, ws.dq and
 * the trace's errors and step scale set); otherwise q is ws.qBefore again and ws.dq as it was, the
 * frames those of the last try.
 */
function turnOutOfSaddle(problem: IkProblem, ws: JacobianWorkspace): boolean {
  const sk = problem.skeleton;
  const { dq, n } = ws;
  const dir = ws.escape, S = ws.curvature;
  S.set(dq); // the ordinary step, in case the escape is not taken
  let turn = saddleTurn[0];
  for (let side = 0; side < 2; side++, turn = -turn) {
    let t = turn;
    for (let k = 0; k <= BACKTRACKS; k++, t *= 0.5) {
      for (let v = 0; v < n; v++) dq[v] = t * dir[v];
      const wrapped = applyStepWithinLimits(sk, dq, ws.activeWraps);
      sk.forward();
      merit(problem, ws);
      if (ws.meritAfter < saddleTurn[1]) {
        ws.trace.layers!.wrapped = wrapped;
        ws.trace.jacobian.stepScale = 1;
        ws.trace.saddle = true;
        if (ws.newton !== null) ws.newton.taken = false; // Δθ is this turn, not a Newton step
        return true;
      }
      sk.q.set(ws.qBefore);
    }
  }
  dq.set(S);
  return false;
}
