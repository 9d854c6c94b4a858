/**
 * Cyclic Coordinate Descent, the enhanced variant (lecture: "Cyclic Coordinate Descent"; Wang & Chen
 * 1991; Lander 1998; Welman 1993, ch. 5). The lecture's sweep is ./lecture/ccd.ts; this file is the
 * same rule with the layers the options switch on, and `ccdSolver` runs the lecture file whenever
 * every CCD layer is off (registry.ts lectureStep).
 *
 * One iteration (`step`) is one sweep: each movable joint on the path of a goal's effector, in turn,
 * makes the single change of its own variable(s) that brings the effector(s) it moves closest to
 * their targets, all other joints held still (the rules by joint type, and for several goals or an
 * orientation, are those of ./lecture/ccd.ts). Each joint update is one sub-step in the trace.
 * Overshoot multiplies each change, damping caps each turn, the limits clamp; locked variables are
 * skipped.
 *
 * The layers (each reports in trace.layers what it did):
 * - look-ahead (`ccdLookahead`, chains of up to `lookaheadMaxVariables` variables): a hinge chooses
 *   its turn so that the effector ends closest after one later joint of the same sweep has made its
 *   own best turn too. This is what makes CCD converge in a few sweeps near full stretch and on
 *   spatial chains, where the plain rule crawls; see the section "Look-ahead" below. A look-ahead
 *   sweep is kept only if it lowered the error; otherwise it is redone with the plain rule.
 * - root-to-tip sweep out of reach (`ccdReverseSweep`): with one goal beyond the reach bound, the
 *   sweep runs root to tip (plain rule), which keeps a straight chain straight while it turns toward
 *   the target: from the straight start every benchmark chain, the snakes included, ends within
 *   ~1e-14 m of the closest reachable distance (see "Unreachable targets" below). Tip to root, a snake
 *   curls and unrolls only slowly: long, gentle bends are CCD's slowest mode.
 * - extrapolation (`ccdExtrapolate`): a whole sweep that removed less than half of the error is tried
 *   four times as long along its own change of q, kept if closer (./layers/extrapolate.ts).
 * - limit wrap (`limitWrap`): a hinge that cannot make its turn because of a limit takes the same
 *   turn the other way round (±2π) if that is allowed, or else stops at the better end of its
 *   allowed range (the lecture clamps the value: the nearer end).
 * - saddle escape (`saddleEscape`): after a whole sweep that made no progress, the turn along a
 *   direction of negative curvature of jacobianCommon.ts leaveSaddleAfter.
 * - obstacle avoidance (`obstacleAvoidance`, spheres; lecture: "dealing with obstacles"): after
 *   choosing a change, the links moved by that joint (segments from each joint origin to its child
 *   joints' origins and to its effectors) are checked along the motion; if they would enter a sphere
 *   (more deeply than they already were), the change is cut back to the largest fraction that keeps
 *   them out (sampled along the motion, then bisected). Only the moving joint's own motion is
 *   checked, not the rest of the sweep.
 *
 * Cost: a sweep is O(n). Going tip to root, joint i's frame depends only on the joints before it,
 * which this sweep has not moved yet, so the frames from the last `forward()` are still right for it;
 * only the effector positions (and, for orientation goals, axes) change, and they are kept up to date
 * by rotating them about each pivot. (Root to tip, the frames are carried by one rigid transform.)
 * Forward kinematics runs once, at the end of the sweep. With obstacles, every point below the joint is
 * moved too, so a sweep costs O(n²) then. A step allocates nothing once warm.
 */
import { JointKind, type Skeleton } from '../chain/skeleton';
import { quatFromRotationVector, quatMultiply, rotationVectorFromQuat } from '../math/quaternion';
import { recordDistance } from './goals';
import { leaveSaddleAfter } from './layers/saddleEscape';
import { resetLayerTrace, type IkProblem, type Solver, type SolverOptions, type StepTrace } from './types';
import { lectureCcdSweep } from './lecture/ccd';
import { extrapolate } from './layers/extrapolate';
import { K, refineScrew } from './ccdObjective';
import { lookaheadAllowed, lookaheadTurn, lookaheadUpdate, sweepError } from './layers/ccdLookahead';
import { composeCarried, carryFrame, resetCarried, reverseSweep } from './layers/ccdReverseSweep';
import { loadPoints, obstacleFraction } from './layers/ccdObstacles';
import { limitTurn } from './layers/limitWrap';
import { lectureStepFor } from './registry';
import { Direction, Update, type CcdScratch, createCcdWorkspace, movePoint, ensureUpdates, hasOrientation, loadGoals, recordOrientation, type CcdWorkspace } from './ccdWorkspace';

export { ccdUpdateCount, createCcdWorkspace, type CcdWorkspace } from './ccdWorkspace';
export { LOOKAHEAD_MAX_VARIABLES } from './layers/ccdLookahead';



/**
 * Performs the joint updates `from .. count − 1` of a sweep (for the playground's "Sub-step" button),
 * then runs forward kinematics, leaving q and the frames in that partial state. The trace's substeps
 * are those updates (a new array, unless it is the whole sweep). `count` ≥ the number of updates is a
 * whole sweep, bit for bit what `step` does. To step through a sweep, either restore the state before
 * it and call with count = 1, 2, …, or call with (from, count) = (k, k + 1) on the partial state: the
 * later updates then read the effector from forward kinematics instead of the incremental rotation,
 * which agrees to rounding (about 1e-15), not bit for bit.
 */
export function ccdPartialSweep(problem: IkProblem, workspace: CcdWorkspace, options: SolverOptions, count: number, from = 0, detail = true): StepTrace {
  if (lectureStepFor('ccd', options, workspace.variantMemo)) return lectureCcdSweep(problem, workspace, options, count, from, detail);
  return enhancedCcdSweep(problem, workspace, options, count, from);
}

/** The enhanced sweep: the lecture's rule with the layers the options switch on (see the top). */
export function enhancedCcdSweep(problem: IkProblem, workspace: CcdWorkspace, options: SolverOptions, count: number, from = 0): StepTrace {
  const sc = workspace.scratch;
  const ws = workspace, sk = problem.skeleton;
  ensureUpdates(problem, ws);
  // limits hold before the sweep (q may have been set by hand); forward() only if something moved
  if (sk.clampToLimits()) sk.forward();
  const end = Math.max(0, Math.min(count, ws.updateCount));
  const start = Math.max(0, Math.min(from, end));
  const trace = ws.trace;
  trace.variant = 'enhanced';
  const layers = trace.layers!;
  resetLayerTrace(layers);
  recordDistance(problem, trace, false);
  ws.orientation = hasOrientation(problem);
  ws.avoid = options.obstacleAvoidance && problem.obstacles.length > 0;
  ws.wrap = options.limitWrap;
  loadGoals(problem, ws);
  if (ws.avoid) loadPoints(sk, ws);
  if (options.ccdExtrapolate) ws.extrapolation.qStart.set(sk.q);
  // a single goal beyond reach: one plain sweep from the root to the tip (see "Unreachable targets")
  ws.reverse = reverseSweep(problem, ws, options);
  if (ws.reverse) {
    layers.reverseSweep = true;
    ws.plain = true;
    resetCarried(ws);
    for (let k = start; k < end; k++) updateJoint(problem, ws, options, ws.updateCount - 1 - k);
    sk.forward();
    recordDistance(problem, trace, true);
    finishSweep(problem, ws, options, end);
    trace.substeps = start === 0 && end === ws.updateCount ? ws.substepsReversed : ws.substepsReversed.slice(start, end);
    return trace;
  }
  // the look-ahead sweep is kept only if it lowers the error; otherwise the sweep is redone with the
  // plain rule (from the same q and frames: nothing has called forward() yet), so no sweep makes the
  // error worse. A partial sweep makes the same choice, by running the rest of the sweep first.
  ws.plain = !lookaheadAllowed(problem, options);
  let done = false;
  if (!ws.plain) {
    ws.qStart.set(sk.q);
    sweepError(problem, ws, 0);
    for (let u = start; u < ws.updateCount; u++) updateJoint(problem, ws, options, u);
    sweepError(problem, ws, 1);
    if (!(sc.sweepAfter <= sc.sweepBefore)) { ws.plain = true; layers.lookaheadDropped = true; }
    done = !ws.plain && end === ws.updateCount;
    if (!done) { sk.q.set(ws.qStart); loadGoals(problem, ws); layers.lookaheadUpdates = 0; layers.wrapped = 0; layers.betterEnd = 0; layers.obstacleCuts = 0; }
  }
  if (!done) for (let u = start; u < end; u++) updateJoint(problem, ws, options, u);
  sk.forward();
  recordDistance(problem, trace, true);
  // the extrapolation layer: a whole sweep that crawled is tried four times as long
  if (options.ccdExtrapolate && start === 0 && end === ws.updateCount && trace.errorAfter > options.tolerance) extrapolate(problem, ws.extrapolation, trace);
  finishSweep(problem, ws, options, end);
  trace.substeps = start === 0 && end === ws.updateCount ? ws.substeps : ws.substeps.slice(start, end);
  return trace;
}

/**
 * After a whole sweep (end = the update count) that made (almost) no progress: the way out of a
 * saddle (jacobianCommon.ts leaveSaddleAfter), such as the straight chain with its target on its own
 * line, where every joint sees the effector and the target on one line through its pivot and no
 * single turn helps, so the sweep leaves the chain as it is. Then the trace's orientation error.
 */
function finishSweep(problem: IkProblem, ws: CcdWorkspace, options: SolverOptions, end: number): void {
  ws.trace.saddle = false;
  if (end === ws.updateCount && options.saddleEscape) {
    const from = ws.trace.errorAfter;
    leaveSaddleAfter(problem, ws.trace, ws.saddle, options);
    if (ws.trace.saddle) { ws.trace.layers!.saddle = true; ws.trace.layers!.saddleFrom = from; }
  }
  recordOrientation(problem, ws.trace);
}



/** Fills `sums` for joint i with pivot o and unit world axis a (from sc), over the goals that i moves. */
function accumulate(problem: IkProblem, ws: CcdWorkspace, i: number): CcdWorkspace['sums'] {
  const sc = ws.scratch;
  const sk = problem.skeleton, nJ = sk.jointCount, P = ws.effector, U = ws.effectorAxes;
  const ox = sc.pivot[0], oy = sc.pivot[1], oz = sc.pivot[2], ax = sc.axis[0], ay = sc.axis[1], az = sc.axis[2];
  let C = 0, S = 0, W = 0, A = 0, first = -1;
  for (let g = 0; g < problem.goals.length; g++) {
    const goal = problem.goals[g];
    if (!sk.moves[goal.effector * nJ + i]) continue;
    if (first < 0) first = g;
    const w = goal.positionWeight;
    const t = goal.position;
    // r = p − o, d = t − o (world, metres)
    const rx = P[3 * g] - ox, ry = P[3 * g + 1] - oy, rz = P[3 * g + 2] - oz;
    const dx = t[0] - ox, dy = t[1] - oy, dz = t[2] - oz;
    const cx = ry * dz - rz * dy, cy = rz * dx - rx * dz, cz = rx * dy - ry * dx;
    const ra = rx * ax + ry * ay + rz * az, da = dx * ax + dy * ay + dz * az;
    C += w * (rx * dx + ry * dy + rz * dz - ra * da); // r⊥·d⊥ = r·d − (r·a)(d·a)
    S += w * (cx * ax + cy * ay + cz * az); // a·(r × d) = a·(r⊥ × d⊥)
    W += w;
    A += w * (da - ra); // a·(t − p)
    const R = goal.rotation;
    if (R && goal.orientationWeight > 0) {
      // the effector's axis u_c should become the goal's axis g_c (column c of the row-major R)
      const wo = goal.orientationWeight;
      for (let c = 0; c < 3; c++) {
        const ux = U[9 * g + 3 * c], uy = U[9 * g + 3 * c + 1], uz = U[9 * g + 3 * c + 2];
        const gx = R[c], gy = R[3 + c], gz = R[6 + c];
        const kx = uy * gz - uz * gy, ky = uz * gx - ux * gz, kz = ux * gy - uy * gx;
        const ua = ux * ax + uy * ay + uz * az, ga = gx * ax + gy * ay + gz * az;
        C += wo * (ux * gx + uy * gy + uz * gz - ua * ga);
        S += wo * (kx * ax + ky * ay + kz * az);
      }
    }
  }
  const sums = ws.sums;
  sums.C = C; sums.S = S; sums.W = W; sums.A = A; sums.first = first;
  return sums;
}

/** One joint update u of the sweep: choose the change, limit it, apply it, record it. */
function updateJoint(problem: IkProblem, ws: CcdWorkspace, options: SolverOptions, u: number): void {
  const sc = ws.scratch;
  const sk = problem.skeleton;
  const i = ws.updateJoint[u], v = ws.updateVariable[u], kind = ws.updateKind[u] as Update;
  const F = sk.jointFrame, L = sk.linkFrame, f = 16 * i;
  const rec = ws.substeps[u];
  rec.clampedByDamping = false; rec.clampedByLimit = false; rec.clampedByObstacle = false;
  sc.trig = false;

  // the direction in the joint's frame, then in the world (the joint frame's rotation; a joint's own
  // rotation about its axis leaves the axis unchanged)
  const dir = ws.updateDirection[u];
  const local = dir === Direction.E1 ? sk.planeE1 : dir === Direction.E2 ? sk.planeE2 : sk.axis;
  const lx = local[3 * i], ly = local[3 * i + 1], lz = local[3 * i + 2];
  let ax = F[f] * lx + F[f + 4] * ly + F[f + 8] * lz;
  let ay = F[f + 1] * lx + F[f + 5] * ly + F[f + 9] * lz;
  let az = F[f + 2] * lx + F[f + 6] * ly + F[f + 10] * lz;
  // the pivot: a planar joint turns about its moved origin, a ball about its centre; others about the joint origin
  const pivotFrame = kind === Update.Ball || (kind === Update.Hinge && sk.kind[i] === JointKind.Planar) ? L : F;
  let ox = pivotFrame[f + 12], oy = pivotFrame[f + 13], oz = pivotFrame[f + 14];

  sc.pivot[0] = ox; sc.pivot[1] = oy; sc.pivot[2] = oz; sc.axis[0] = ax; sc.axis[1] = ay; sc.axis[2] = az;
  if (ws.reverse) { carryFrame(ws); ox = sc.pivot[0]; oy = sc.pivot[1]; oz = sc.pivot[2]; ax = sc.axis[0]; ay = sc.axis[1]; az = sc.axis[2]; }
  const s = accumulate(problem, ws, i);
  const g = s.first;
  rec.pivot[0] = ox; rec.pivot[1] = oy; rec.pivot[2] = oz;
  rec.effector[0] = ws.effector[3 * g]; rec.effector[1] = ws.effector[3 * g + 1]; rec.effector[2] = ws.effector[3 * g + 2];
  const t = problem.goals[g].position;
  rec.target[0] = t[0]; rec.target[1] = t[1]; rec.target[2] = t[2];

  const q = sk.q, lo = sk.lower[v], hi = sk.upper[v];
  const damping = options.damping, overshoot = options.overshoot;
  let angle = 0, slide = 0;

  if (kind === Update.Hinge || kind === Update.Screw) {
    const h = kind === Update.Screw ? sk.pitch[i] : 0;
    sc.lookahead = false;
    sc.objective[K.C] = s.C; sc.objective[K.S] = s.S; sc.objective[K.W] = s.W; sc.objective[K.A] = s.A; sc.objective[K.h] = h;
    // plain CCD: θ = atan2(S, C), the signed angle from r⊥ to d⊥ (atan2(0, 0) = 0: no turn)
    let desired = Math.atan2(s.S, s.C);
    // its cosine and sine are C/√(C² + S²) and S/√(C² + S²): moveBelow needs no trigonometry
    const hyp = Math.sqrt(s.C * s.C + s.S * s.S);
    if (hyp > 0) { sc.cos = s.C / hyp; sc.sin = s.S / hyp; sc.trig = true; }
    if (h !== 0) { sc.x = desired; refineScrew(sc); desired = sc.screw; }
    else {
      const pu = lookaheadUpdate(problem, ws, u);
      if (pu >= 0) { lookaheadTurn(problem, ws, u, pu); desired = sc.iterate; ws.trace.layers!.lookaheadUpdates++; }
    }
    rec.desired = desired;
    let turn = desired * overshoot;
    if (Math.abs(turn) > damping) { turn = Math.sign(turn) * damping; rec.clampedByDamping = true; }
    // the allowed turns: inside the limits and within the damping
    const a = Math.max(lo - q[v], -damping), b = Math.min(hi - q[v], damping);
    if (!(turn >= a && turn <= b)) {
      sc.wanted = turn; sc.lo = a; sc.hi = b;
      if (ws.wrap) {
        // the limit-wrap layer: the same turn ± 2π, else the better end of the range
        if (limitTurn(sc, h === 0)) rec.clampedByLimit = true; else ws.trace.layers!.wrapped++;
        if (rec.clampedByLimit && sc.limited !== (turn < a ? a : b)) ws.trace.layers!.betterEnd++;
        turn = sc.limited;
      } else {
        // the lecture: the limits clamp the value
        turn = turn < a ? a : b;
        rec.clampedByLimit = true;
      }
    }
    angle = turn; slide = h * turn;
    if (turn !== desired || h !== 0) sc.trig = false;
  } else if (kind === Update.Slide) {
    // closest point along a: Δ = Σ w a·(t − p) / Σ w
    const desired = s.W > 0 ? s.A / s.W : 0;
    rec.desired = desired;
    let d = desired * overshoot;
    const a = lo - q[v], b = hi - q[v];
    if (d < a) { d = a; rec.clampedByLimit = true; } else if (d > b) { d = b; rec.clampedByLimit = true; }
    slide = d;
  } else {
    // ball: the rotation that best turns every r onto its d (for one goal the shortest arc)
    const desired = bestBallRotation(problem, ws, i);
    ax = sc.ballMotion[3]; ay = sc.ballMotion[4]; az = sc.ballMotion[5];
    rec.desired = desired;
    let turn = desired * overshoot;
    if (Math.abs(turn) > damping) { turn = Math.sign(turn) * damping; rec.clampedByDamping = true; }
    // the local increment δ = turn·(Lᵀa), in the joint's moved frame (Skeleton.composeSpherical)
    sc.ballMotion[6] = turn * (L[f] * ax + L[f + 1] * ay + L[f + 2] * az);
    sc.ballMotion[7] = turn * (L[f + 4] * ax + L[f + 5] * ay + L[f + 6] * az);
    sc.ballMotion[8] = turn * (L[f + 8] * ax + L[f + 9] * ay + L[f + 10] * az);
    const ox0 = q[v], oy0 = q[v + 1], oz0 = q[v + 2];
    if (applyBall(problem, i, ox0, oy0, oz0, sc.ballMotion[6], sc.ballMotion[7], sc.ballMotion[8], 1)) rec.clampedByLimit = true;
    angle = ballMotion(sc, sk, i, ox0, oy0, oz0);
    ax = sc.ballMotion[3]; ay = sc.ballMotion[4]; az = sc.ballMotion[5];
    if (ws.avoid && angle !== 0) {
      const fraction = obstacleFraction(problem, ws, i, ox, oy, oz, ax, ay, az, angle, 0);
      if (fraction < 1) {
        rec.clampedByObstacle = true;
        ws.trace.layers!.obstacleCuts++;
        // the same rotation, cut back: R_old·exp(fraction·angle·k) with k its local axis
        const k = fraction * angle;
        const kx = L[f] * ax + L[f + 1] * ay + L[f + 2] * az, ky = L[f + 4] * ax + L[f + 5] * ay + L[f + 6] * az, kz = L[f + 8] * ax + L[f + 9] * ay + L[f + 10] * az;
        applyBall(problem, i, ox0, oy0, oz0, k * kx, k * ky, k * kz, 1);
        angle = ballMotion(sc, sk, i, ox0, oy0, oz0);
        if (angle !== 0) { ax = sc.ballMotion[3]; ay = sc.ballMotion[4]; az = sc.ballMotion[5]; }
      }
    }
    rec.angle = angle;
    rec.axis[0] = ax; rec.axis[1] = ay; rec.axis[2] = az;
    sc.axis[0] = ax; sc.axis[1] = ay; sc.axis[2] = az; sc.turn = angle; sc.slide = 0;
    moveBelow(problem, ws, i);
    return;
  }

  if (ws.avoid && (angle !== 0 || slide !== 0)) {
    const fraction = obstacleFraction(problem, ws, i, ox, oy, oz, ax, ay, az, angle, slide);
    if (fraction < 1) { angle *= fraction; slide *= fraction; rec.clampedByObstacle = true; sc.trig = false; ws.trace.layers!.obstacleCuts++; }
  }
  // apply, keeping the limits exact despite rounding; the change actually made is what moves the points
  const before = q[v];
  const after = Math.min(Math.max(before + (kind === Update.Slide ? slide : angle), lo), hi);
  q[v] = after;
  if (kind === Update.Slide) slide = after - before;
  else { angle = after - before; slide = kind === Update.Screw ? sk.pitch[i] * angle : 0; }
  rec.angle = kind === Update.Slide ? slide : angle;
  rec.axis[0] = ax; rec.axis[1] = ay; rec.axis[2] = az;
  sc.turn = angle; sc.slide = slide;
  moveBelow(problem, ws, i);
  if (ws.reverse) composeCarried(ws);
}

/**
 * Ball joint i with pivot o: the rotation W minimising Σ wₖ|W rₖ − dₖ|² (+ the orientation terms), by
 * repeated turns about the torque axis n = Σ wₖ (W rₖ) × dₖ, each by its best angle (the hinge rule
 * about n). For one goal the first turn is the shortest arc from r to d and the next finds n = 0.
 * Writes W's unit world axis into sc.ballMotion[3..5] and returns its angle (radians, ≥ 0).
 */
function bestBallRotation(problem: IkProblem, ws: CcdWorkspace, i: number): number {
  const sc = ws.scratch;
  const ox = sc.pivot[0], oy = sc.pivot[1], oz = sc.pivot[2];
  const sk = problem.skeleton, nJ = sk.jointCount, goals = problem.goals;
  const R = ws.ballVectors, P = ws.effector, U = ws.effectorAxes;
  // copies of r = p − o and of the effector axes, turned by W as it grows
  for (let g = 0; g < goals.length; g++) {
    R[12 * g] = P[3 * g] - ox; R[12 * g + 1] = P[3 * g + 1] - oy; R[12 * g + 2] = P[3 * g + 2] - oz;
    for (let k = 0; k < 9; k++) R[12 * g + 3 + k] = U[9 * g + k];
  }
  sc.quat[8] = 0; sc.quat[9] = 0; sc.quat[10] = 0; sc.quat[11] = 1; // W = identity
  for (let it = 0; it < 8; it++) {
    let nx = 0, ny = 0, nz = 0;
    for (let g = 0; g < goals.length; g++) {
      const goal = goals[g];
      if (!sk.moves[goal.effector * nJ + i]) continue;
      const t = goal.position, w = goal.positionWeight, b = 12 * g;
      const dx = t[0] - ox, dy = t[1] - oy, dz = t[2] - oz;
      nx += w * (R[b + 1] * dz - R[b + 2] * dy); ny += w * (R[b + 2] * dx - R[b] * dz); nz += w * (R[b] * dy - R[b + 1] * dx);
      const G = goal.rotation;
      if (G && goal.orientationWeight > 0) {
        for (let c = 0; c < 3; c++) {
          const u = b + 3 + 3 * c, wo = goal.orientationWeight;
          nx += wo * (R[u + 1] * G[6 + c] - R[u + 2] * G[3 + c]); ny += wo * (R[u + 2] * G[c] - R[u] * G[6 + c]); nz += wo * (R[u] * G[3 + c] - R[u + 1] * G[c]);
        }
      }
    }
    const nn = Math.sqrt(nx * nx + ny * ny + nz * nz);
    if (!(nn > 1e-14)) break;
    const ax = nx / nn, ay = ny / nn, az = nz / nn;
    // the hinge rule about n: angle = atan2(S, C) over the same vectors
    let C = 0, S = 0;
    for (let g = 0; g < goals.length; g++) {
      const goal = goals[g];
      if (!sk.moves[goal.effector * nJ + i]) continue;
      const t = goal.position, b = 12 * g;
      const hs = hingeSums(sc, R, b, t[0] - ox, t[1] - oy, t[2] - oz, ax, ay, az);
      C += goal.positionWeight * hs; S += goal.positionWeight * sc.hingeS;
      const G = goal.rotation;
      if (G && goal.orientationWeight > 0) {
        for (let c = 0; c < 3; c++) {
          const hc = hingeSums(sc, R, b + 3 + 3 * c, G[c], G[3 + c], G[6 + c], ax, ay, az);
          C += goal.orientationWeight * hc; S += goal.orientationWeight * sc.hingeS;
        }
      }
    }
    const phi = Math.atan2(S, C);
    if (!(Math.abs(phi) > 1e-15)) break;
    // turn the copies, and W ← q(n, φ) ⊗ W
    const c = Math.cos(phi), sn = Math.sin(phi);
    for (let g = 0; g < goals.length; g++) {
      if (!sk.moves[goals[g].effector * nJ + i]) continue;
      for (let k = 0; k < 4; k++) movePoint(R, 12 * g + 3 * k, 0, 0, 0, ax, ay, az, c, sn, 0);
    }
    quatFromRotationVector(sc.quat, 4, phi * ax, phi * ay, phi * az);
    quatMultiply(sc.quat, 8, sc.quat, 4, sc.quat, 8);
  }
  rotationVectorFromQuat(sc.ballMotion, 0, sc.quat, 8);
  const angle = Math.sqrt(sc.ballMotion[0] * sc.ballMotion[0] + sc.ballMotion[1] * sc.ballMotion[1] + sc.ballMotion[2] * sc.ballMotion[2]);
  if (!(angle > 1e-300)) { sc.ballMotion[3] = 0; sc.ballMotion[4] = 0; sc.ballMotion[5] = 1; return 0; }
  sc.ballMotion[3] = sc.ballMotion[0] / angle; sc.ballMotion[4] = sc.ballMotion[1] / angle; sc.ballMotion[5] = sc.ballMotion[2] / angle;
  return angle;
}


/** For the vector V[b..b+3) and the goal vector d about unit axis a: returns C = V⊥·d⊥ and sets sc.hingeS = a·(V × d). */
function hingeSums(sc: CcdScratch, V: Float64Array, b: number, dx: number, dy: number, dz: number, ax: number, ay: number, az: number): number {
  const rx = V[b], ry = V[b + 1], rz = V[b + 2];
  const ra = rx * ax + ry * ay + rz * az, da = dx * ax + dy * ay + dz * az;
  sc.hingeS = ax * (ry * dz - rz * dy) + ay * (rz * dx - rx * dz) + az * (rx * dy - ry * dx);
  return rx * dx + ry * dy + rz * dz - ra * da;
}

/**
 * Ball joint i: q ← (rotation vector r0) ⊕ fraction·δ (composeSpherical), then locked components
 * restored and limits clamped. Returns true if the limits or locks changed the result.
 */
function applyBall(problem: IkProblem, i: number, r0x: number, r0y: number, r0z: number, dx: number, dy: number, dz: number, fraction: number): boolean {
  const sk = problem.skeleton, q = sk.q, v = sk.qOffset[i];
  q[v] = r0x; q[v + 1] = r0y; q[v + 2] = r0z;
  sk.composeSpherical(i, fraction * dx, fraction * dy, fraction * dz);
  let clamped = false;
  for (let c = 0; c < 3; c++) {
    let x = q[v + c];
    if (problem.locked[v + c]) x = c === 0 ? r0x : c === 1 ? r0y : r0z;
    else if (x < sk.lower[v + c]) { x = sk.lower[v + c]; clamped = true; } else if (x > sk.upper[v + c]) { x = sk.upper[v + c]; clamped = true; }
    q[v + c] = x;
  }
  return clamped;
}

/**
 * The rotation ball joint i actually made, from rotation vector r0 to its current q: Δ = R₀ᵀR (in the
 * moved frame before the update). Writes its unit world axis L·k into sc.ballMotion[3..5] and returns its angle.
 */
function ballMotion(sc: CcdScratch, sk: Skeleton, i: number, r0x: number, r0y: number, r0z: number): number {
  const q = sk.q, v = sk.qOffset[i], L = sk.linkFrame, f = 16 * i;
  quatFromRotationVector(sc.quat, 0, -r0x, -r0y, -r0z); // R₀ᵀ
  quatFromRotationVector(sc.quat, 4, q[v], q[v + 1], q[v + 2]);
  quatMultiply(sc.quat, 8, sc.quat, 0, sc.quat, 4);
  rotationVectorFromQuat(sc.ballMotion, 0, sc.quat, 8);
  const kx = sc.ballMotion[0], ky = sc.ballMotion[1], kz = sc.ballMotion[2];
  const angle = Math.sqrt(kx * kx + ky * ky + kz * kz);
  if (!(angle > 1e-300)) { sc.ballMotion[3] = L[f + 8]; sc.ballMotion[4] = L[f + 9]; sc.ballMotion[5] = L[f + 10]; return 0; }
  sc.ballMotion[3] = (L[f] * kx + L[f + 4] * ky + L[f + 8] * kz) / angle;
  sc.ballMotion[4] = (L[f + 1] * kx + L[f + 5] * ky + L[f + 9] * kz) / angle;
  sc.ballMotion[5] = (L[f + 2] * kx + L[f + 6] * ky + L[f + 10] * kz) / angle;
  return angle;
}

/**
 * Moves everything joint i carries by its update (the turn sc.turn about the axis through the
 * pivot in sc, then the slide sc.slide along it): the goals' effectors and axes, and with obstacles all points below.
 */
function moveBelow(problem: IkProblem, ws: CcdWorkspace, i: number): void {
  const sc = ws.scratch;
  const angle = sc.turn, slide = sc.slide;
  if (angle === 0 && slide === 0) return;
  const ox = sc.pivot[0], oy = sc.pivot[1], oz = sc.pivot[2], ax = sc.axis[0], ay = sc.axis[1], az = sc.axis[2];
  const sk = problem.skeleton, nJ = sk.jointCount;
  // (the turn applied is after − before in q, which may differ from the chosen one in the last bit)
  const c = sc.trig ? sc.cos : Math.cos(angle), s = sc.trig ? sc.sin : Math.sin(angle);
  for (let g = 0; g < problem.goals.length; g++) {
    if (!sk.moves[problem.goals[g].effector * nJ + i]) continue;
    movePoint(ws.effector, 3 * g, ox, oy, oz, ax, ay, az, c, s, slide);
    // axes are directions: rotate about the origin, no slide
    if (angle !== 0 && ws.orientation) for (let k = 0; k < 3; k++) movePoint(ws.effectorAxes, 9 * g + 3 * k, 0, 0, 0, ax, ay, az, c, s, 0);
  }
  if (!ws.avoid) return;
  const start = ws.orderIndex[i], end = ws.subtreeEnd[i];
  for (let t = start; t < end; t++) {
    const j = sk.order[t];
    if (j !== i) movePoint(ws.jointOrigin, 3 * j, ox, oy, oz, ax, ay, az, c, s, slide);
    movePoint(ws.linkOrigin, 3 * j, ox, oy, oz, ax, ay, az, c, s, slide);
  }
  for (let k = 0; k < sk.effectorCount; k++) {
    const p = ws.orderIndex[sk.effectorParent[k]];
    if (p >= start && p < end) movePoint(ws.effectorOrigin, 3 * k, ox, oy, oz, ax, ay, az, c, s, slide);
  }
}

export const ccdSolver: Solver = {
  name: 'ccd',
  options: ['damping', 'overshoot', 'ccdLookahead', 'lookaheadMaxVariables', 'ccdReverseSweep', 'ccdExtrapolate', 'limitWrap', 'saddleEscape', 'obstacleAvoidance'],
  createWorkspace: (problem) => createCcdWorkspace(problem),
  step: (problem, workspace, options, detail = true) => ccdPartialSweep(problem, workspace as CcdWorkspace, options, Infinity, 0, detail),
};
