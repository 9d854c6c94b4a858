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
import { DEFAULT_OPTIONS, resetLayerTrace, type IkProblem, type Obstacle, type Solver, type SolverOptions, type StepTrace } from './types';
import { lectureCcdSweep } from './lecture/ccd';
import { extrapolate } from './layers/extrapolate';
import { lectureStepFor } from './registry';
import { Direction, Update, type CcdScratch, createCcdWorkspace, ensureUpdates, hasOrientation, loadGoals, recordOrientation, type CcdWorkspace } from './ccdWorkspace';

export { ccdUpdateCount, createCcdWorkspace, type CcdWorkspace } from './ccdWorkspace';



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


// ---------------------------------------------------------------------------------------------------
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
function reverseSweep(problem: IkProblem, ws: CcdWorkspace, options: SolverOptions): boolean {
  if (!options.ccdReverseSweep || ws.avoid || problem.goals.length !== 1 || ws.hasBall) return false;
  const t = problem.goals[0].position, F = problem.skeleton.jointFrame, b = 16 * ws.goalRoot[0];
  const dx = t[0] - F[b + 12], dy = t[1] - F[b + 13], dz = t[2] - F[b + 14];
  return Math.sqrt(dx * dx + dy * dy + dz * dz) > ws.goalReach[0] + 1e-12;
}

/** carried ← identity. */
function resetCarried(ws: CcdWorkspace): void {
  const M = ws.carried;
  M.fill(0);
  M[0] = 1; M[4] = 1; M[8] = 1;
}

/** frame[0..6) (a pivot and an axis from the last forward()) ← carried by the motion made so far. */
function carryFrame(ws: CcdWorkspace): void {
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

/** carried ← (the update just made, in `frame`) ∘ carried. */
function composeCarried(ws: CcdWorkspace): void {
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


/**
 * sweepErrors[slot] ← Σ w_p|p − t|² + Σ w_o Σ_c |u_c − g_c|² over the goals, from the sweep's effector
 * positions and axes.
 */
function sweepError(problem: IkProblem, ws: CcdWorkspace, slot: number): void {
  const sc = ws.scratch;
  let sum = 0;
  for (let g = 0; g < problem.goals.length; g++) {
    const goal = problem.goals[g], t = goal.position, P = ws.effector, U = ws.effectorAxes;
    sum += goal.positionWeight * ((P[3 * g] - t[0]) ** 2 + (P[3 * g + 1] - t[1]) ** 2 + (P[3 * g + 2] - t[2]) ** 2);
    const R = goal.rotation;
    if (R && goal.orientationWeight > 0) {
      for (let c = 0; c < 3; c++) sum += goal.orientationWeight * ((U[9 * g + 3 * c] - R[c]) ** 2 + (U[9 * g + 3 * c + 1] - R[3 + c]) ** 2 + (U[9 * g + 3 * c + 2] - R[6 + c]) ** 2);
    }
  }
  if (slot === 0) sc.sweepBefore = sum; else sc.sweepAfter = sum;
}

/** Obstacles only: copies every joint's and effector's world origin from the frames. */
function loadPoints(sk: Skeleton, ws: CcdWorkspace): void {
  for (let i = 0; i < sk.jointCount; i++) {
    for (let r = 0; r < 3; r++) {
      ws.jointOrigin[3 * i + r] = sk.jointFrame[16 * i + 12 + r];
      ws.linkOrigin[3 * i + r] = sk.linkFrame[16 * i + 12 + r];
    }
  }
  for (let k = 0; k < sk.effectorCount; k++) for (let r = 0; r < 3; r++) ws.effectorOrigin[3 * k + r] = sk.effectorFrame[16 * k + 12 + r];
}


/** Fills `sums` for joint i with pivot o and unit world axis a (from `frame`), over the goals that i moves. */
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

// ---------------------------------------------------------------------------------------------------
// The error of one hinge update as a function of its turn x (radians), up to a constant:
//   plain (and screw): e(x) = −2(C cos x + S sin x) + W h²x² − 2hAx   (h the screw pitch, else 0)
//   look-ahead:        e(x) = A₁ cos x + A₂ sin x − 2·√(B(x)² + D(x)²),
//                      B(x) = B₀ + B₁ cos x + B₂ sin x, D(x) = D₀ + D₁ cos x + D₂ sin x
// Module-level coefficients (one update at a time), so that evaluating e allocates nothing.

/** The coefficients, by name: sc.objective[K.C] etc. (a typed array keeps the numbers unboxed). */
const K = { C: 0, S: 1, W: 2, A: 3, h: 4, A1: 5, A2: 6, B0: 7, B1: 8, B2: 9, D0: 10, D1: 11, D2: 12 } as const;


/** sc.error ← e(x) at x = sc.x: the error of the update being chosen (up to a constant). */
function turnError(sc: CcdScratch): void {
  const x = sc.x;
  const o = sc.objective, c = Math.cos(x), s = Math.sin(x);
  if (!sc.lookahead) { sc.error = -2 * (o[K.C] * c + o[K.S] * s) + o[K.W] * o[K.h] * o[K.h] * x * x - 2 * o[K.h] * o[K.A] * x; return; }
  const B = o[K.B0] + o[K.B1] * c + o[K.B2] * s, D = o[K.D0] + o[K.D1] * c + o[K.D2] * s;
  sc.error = o[K.A1] * c + o[K.A2] * s - 2 * Math.sqrt(B * B + D * D);
}

/**
 * Screw: the error with the coupled slide pitch·x along the axis is minimised by a few Newton steps
 * from the revolute answer (each kept only if it lowers the error).
 */
/** From θ = sc.x; the result in sc.screw. */
function refineScrew(sc: CcdScratch): void {
  const C = sc.objective[K.C], Sn = sc.objective[K.S], W = sc.objective[K.W], A = sc.objective[K.A], h = sc.objective[K.h];
  let x = sc.x;
  for (let it = 0; it < 4; it++) {
    const g = 2 * (C * Math.sin(x) - Sn * Math.cos(x)) + 2 * W * h * h * x - 2 * h * A;
    const H = 2 * (C * Math.cos(x) + Sn * Math.sin(x)) + 2 * W * h * h;
    if (!(H > 0)) break;
    const next = x - g / H;
    sc.x = next; turnError(sc);
    const en = sc.error;
    sc.x = x; turnError(sc);
    if (!(en < sc.error)) break;
    x = next;
  }
  sc.screw = Number.isFinite(x) ? x : 0;
}

/**
 * A turn outside the allowed [a, b]: the same turn ± 2π (the same pose) if `wrap` and that lies
 * inside, else the end of [a, b] with the smaller error (for the plain hinge the error is a sinusoid,
 * so over an interval not containing its minimum the best is an end; an infinite end, no limit on
 * that side, is the clamp of `turn` itself). Reads turn, a and b from scalars[Out.turn, Out.lo,
 * Out.hi]; the result in sc.limited; returns true if clamped.
 */
function limitTurn(sc: CcdScratch, wrap: boolean): boolean {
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

// ---------------------------------------------------------------------------------------------------
// Look-ahead (the layer `ccdLookahead`; the lecture's plain rule is ./lecture/ccd.ts).
//
// Plain CCD is slow near full stretch and when unrolling a curled chain: a joint can only swing the
// effector about its pivot, never change its distance from it, so an error in that distance, which is
// what the joints nearer the root cannot fix, is left to the joints nearer the tip, which do not look
// at it (coordinate descent on a badly conditioned problem). With the look-ahead, a hinge picks its
// turn x knowing that a later update p of the same sweep (pivot o_p, axis a_p) will make its own best
// turn φ. Whatever x was, the error left after that turn is
//     min over φ of Σ wₖ|R(a_p, φ)xₖ − dₖ|² = Σ wₖ(|xₖ|² + |dₖ|² − 2(xₖ·a_p)(dₖ·a_p)) − 2·√(C_p² + S_p²),
// with xₖ = pₖ(x) − o_p, dₖ = tₖ − o_p and C_p, S_p the hinge sums of p (R(φ)x·d = (x·a_p)(d·a_p)
// + C_p cos φ + S_p sin φ, whose largest value over φ is the axial part + √(C_p² + S_p²)). The
// effector pₖ(x) runs round a circle as this joint turns, so |xₖ|², xₖ·a_p, C_p and S_p are each
// a + b cos x + c sin x: that is e(x) above. Its minimum is found by sampling 8 turns, then
// safeguarded Newton steps (measured on the benchmark chains: 8 samples give the same success and
// sweep counts as 32); for two parallel axes and one point goal, in closed form (parallelTurn).
// In words: p can fix the effector's angle about its own axis, so this joint works on the rest, the
// effector's height along a_p and its distance from it (its cylindrical coordinates about a_p). For
// two parallel hinges this is the two-link arm's law of cosines, solved in one pair of sub-steps.
//
// Which later joint: the root-most hinge (the sweep's last update), which can fix the angle about
// its axis at the very end; but a joint whose axis is parallel to that one cannot change the height
// along it, only the distance from it, and matching that distance alone folds the chain flat (a
// singular pose CCD does not leave), so such a joint counts on the next update (its parent) instead.
// A planar chain therefore pairs every joint with its parent; spatial7 and the snakes (axes z, y, z,
// …) pair the y joints with the root and the z joints with their parents. Measured on the benchmark
// targets from the straight start (to 1e-3, within 100 sweeps): plain 97.0 % / 100 % / 95.6 % / 100 %
// on planar3 / planar10 / spatial7 / snake100, with the look-ahead 100 % on all four, in a median of
// 1, 1, 3 and 3 sweeps.
//
// The look-ahead is used only when the later turn is sure to be made in full (no damping, no
// overshoot, no obstacles, that joint a hinge on the path whose limits span at least 2π). Mixing
// partners, a sweep is not guaranteed to lower the error, so ccdPartialSweep checks and falls back.

/**
 * The default of `lookaheadMaxVariables`: longer chains use the plain rule even with the look-ahead
 * on. A look-ahead sweep costs about four plain ones, and on long chains the plain rule is as sure
 * in no more time per solve (bench/NOTES.md); short spatial chains need it.
 */
export const LOOKAHEAD_MAX_VARIABLES = DEFAULT_OPTIONS.lookaheadMaxVariables;

/** The look-ahead needs the next joint's turn to be made in full: no damping, overshoot or obstacles. */
function lookaheadAllowed(problem: IkProblem, options: SolverOptions): boolean {
  if (!options.ccdLookahead || options.damping !== Infinity || options.overshoot !== 1 || (options.obstacleAvoidance && problem.obstacles.length > 0)) return false;
  return problem.skeleton.dof <= options.lookaheadMaxVariables;
}

/**
 * The update whose joint the look-ahead of update u counts on, or −1 for none: the sweep's last update
 * (the root-most hinge), unless this joint's axis is parallel to that one's; then the next update
 * (see above for why).
 */
function lookaheadUpdate(problem: IkProblem, ws: CcdWorkspace, u: number): number {
  if (ws.plain) return -1;
  const last = ws.updateCount - 1;
  if (u < last && usableLookahead(problem, ws, u, last) && !parallelAxes(problem.skeleton, ws.updateJoint[u], ws.updateJoint[last])) return last;
  return u + 1 <= last && usableLookahead(problem, ws, u, u + 1) ? u + 1 : -1;
}

/** Whether update pu can be counted on by update u: a hinge, an ancestor of u's joint, its limits spanning 2π. */
function usableLookahead(problem: IkProblem, ws: CcdWorkspace, u: number, pu: number): boolean {
  if (ws.updateKind[pu] !== Update.Hinge) return false;
  const i = ws.updateJoint[u], p = ws.updateJoint[pu];
  // p must be an ancestor of i (in a tree the next update can be in a sibling's branch)
  if (p === i || ws.orderIndex[i] <= ws.orderIndex[p] || ws.orderIndex[i] >= ws.subtreeEnd[p]) return false;
  const sk = problem.skeleton, v = ws.updateVariable[pu];
  return sk.upper[v] - sk.lower[v] >= 2 * Math.PI;
}

/** cos 10°: axes closer than this to parallel (or antiparallel) count as parallel. */
const PARALLEL = Math.cos((10 * Math.PI) / 180);

/** Whether joints i and j have (nearly) parallel world axes, from the frames of the last forward(). */
function parallelAxes(sk: Skeleton, i: number, j: number): boolean {
  const F = sk.jointFrame, A = sk.axis;
  let dot = 0;
  for (let r = 0; r < 3; r++) {
    const ai = F[16 * i + r] * A[3 * i] + F[16 * i + 4 + r] * A[3 * i + 1] + F[16 * i + 8 + r] * A[3 * i + 2];
    const aj = F[16 * j + r] * A[3 * j] + F[16 * j + 4 + r] * A[3 * j + 1] + F[16 * j + 8 + r] * A[3 * j + 2];
    dot += ai * aj;
  }
  return Math.abs(dot) >= PARALLEL;
}


/** Samples of the turn for the look-ahead's search: cos and sin of 8 angles round the circle. */
const SAMPLES = 8;
const sampleCos = /* @__PURE__ */ Float64Array.from({ length: SAMPLES }, (_, k) => Math.cos(-Math.PI + (2 * Math.PI * (k + 1)) / SAMPLES));
/** The sample at turn 0 (−π + 2π(k + 1)/SAMPLES = 0), and the samples' errors. */
const ZERO = SAMPLES / 2 - 1;
const sampleSin = /* @__PURE__ */ Float64Array.from({ length: SAMPLES }, (_, k) => Math.sin(-Math.PI + (2 * Math.PI * (k + 1)) / SAMPLES));

/**
 * The look-ahead turn of update u (joint i, pivot o and axis a in `frame`) counting on update pu's
 * joint: fills the look-ahead coefficients of `objective` and leaves the turn minimising e(x), in
 * (−π, π], in sc.iterate.
 */
function lookaheadTurn(problem: IkProblem, ws: CcdWorkspace, u: number, pu: number): void {
  const sc = ws.scratch;
  const sk = problem.skeleton, nJ = sk.jointCount, F = sk.jointFrame;
  const i = ws.updateJoint[u], p = ws.updateJoint[pu], f = 16 * p;
  // the later joint's pivot and world axis into frame[6..12) (a hinge: revolute, cylindrical θ, or planar φ about its moved origin)
  const Pf = sk.kind[p] === JointKind.Planar ? sk.linkFrame : F;
  const px = Pf[f + 12], py = Pf[f + 13], pz = Pf[f + 14];
  const lx = sk.axis[3 * p], ly = sk.axis[3 * p + 1], lz = sk.axis[3 * p + 2];
  sc.partnerPivot[0] = px; sc.partnerPivot[1] = py; sc.partnerPivot[2] = pz;
  sc.partnerAxis[0] = F[f] * lx + F[f + 4] * ly + F[f + 8] * lz;
  sc.partnerAxis[1] = F[f + 1] * lx + F[f + 5] * ly + F[f + 9] * lz;
  sc.partnerAxis[2] = F[f + 2] * lx + F[f + 6] * ly + F[f + 10] * lz;
  const o = sc.objective;
  sc.lookahead = true;
  // two parallel hinges and one point goal: closed form. e(x) itself is then needed only if a limit
  // may stop the turn (a range under 2π; with 2π or more the turn ± 2π always fits)
  let count = 0, only = -1;
  for (let g = 0; g < problem.goals.length; g++) if (sk.moves[problem.goals[g].effector * nJ + p]) { count++; only = g; }
  const v = ws.updateVariable[u];
  const closed = count === 1 && parallelTurn(problem, ws, i, only);
  if (closed && sk.upper[v] - sk.lower[v] >= 2 * Math.PI) return;
  o.fill(0, K.A1, K.D2 + 1);
  for (let g = 0; g < problem.goals.length; g++) {
    const goal = problem.goals[g], e = goal.effector;
    if (!sk.moves[e * nJ + p]) continue;
    const t = goal.position, w = goal.positionWeight;
    // d = t − o_p; C_p terms are x·d − (x·a_p)(d·a_p), S_p terms x·(d × a_p)
    sc.goal[0] = t[0] - px; sc.goal[1] = t[1] - py; sc.goal[2] = t[2] - pz;
    addCircle(sc, ws.effector, 3 * g, sk.moves[e * nJ + i] === 1, w, true);
    const R = goal.rotation;
    if (R && goal.orientationWeight > 0) {
      for (let c = 0; c < 3; c++) {
        sc.goal[0] = R[c]; sc.goal[1] = R[3 + c]; sc.goal[2] = R[6 + c];
        addCircle(sc, ws.effectorAxes, 9 * g + 3 * c, sk.moves[e * nJ + i] === 1, goal.orientationWeight, false);
      }
    }
  }
  if (closed) return;
  // the best of the samples, which brackets a minimum between its neighbours (kept in newtonState[3, 4]:
  // best turn, its error; ties go to no turn, sample ZERO)
  for (let k = 0; k < SAMPLES; k++) {
    const c = sampleCos[k], s = sampleSin[k];
    const B = o[K.B0] + o[K.B1] * c + o[K.B2] * s, D = o[K.D0] + o[K.D1] * c + o[K.D2] * s;
    sc.sampleError[k] = o[K.A1] * c + o[K.A2] * s - 2 * Math.sqrt(B * B + D * D);
  }
  let best = ZERO;
  for (let k = 0; k < SAMPLES; k++) if (sc.sampleError[k] < sc.sampleError[best]) best = k;
  sc.best = -Math.PI + (2 * Math.PI * (best + 1)) / SAMPLES; sc.bestError = sc.sampleError[best]; sc.bestIndex = best;
  // Newton starts from the vertex of the parabola through the best sample and its neighbours
  const em = sc.sampleError[(best + SAMPLES - 1) % SAMPLES], ep = sc.sampleError[(best + 1) % SAMPLES], den = em - 2 * sc.bestError + ep;
  sc.iterate = sc.best + (den > 0 ? (Math.PI / SAMPLES) * (em - ep) / den : 0);
  refineLookahead(sc);
  const x = sc.iterate;
  if (Number.isFinite(x)) sc.iterate = wrapAngle(x); else { sc.iterate = 0; sc.trig = false; }
}

/**
 * The look-ahead turn in closed form when both axes are parallel (a planar chain) and joint p moves
 * one goal, a point: the effector then stays at the same height along b and the error left after p's
 * turn is (ρ(x) − |d⊥|)², ρ(x) the effector's distance from p's axis. So this joint makes
 * ρ(x) = |d⊥|, the two-link arm's law of cosines: ρ(x)² = α + β cos x + γ sin x = α + R cos(x − φ)
 * gives x = φ ± arccos((|d⊥|² − α)/R) (the argument clamped to [−1, 1]: out of the pair's reach, the
 * nearest it gets), the smaller turn of the two. Leaves it in sc.iterate and returns true, or
 * returns false when the case does not apply. (o, a, o_p and b are read from `frame`.)
 */
function parallelTurn(problem: IkProblem, ws: CcdWorkspace, i: number, g: number): boolean {
  const sc = ws.scratch;
  const goal = problem.goals[g];
  if ((goal.rotation && goal.orientationWeight > 0) || !problem.skeleton.moves[goal.effector * problem.skeleton.jointCount + i]) return false;
  const ox = sc.pivot[0], oy = sc.pivot[1], oz = sc.pivot[2], ax = sc.axis[0], ay = sc.axis[1], az = sc.axis[2];
  const px = sc.partnerPivot[0], py = sc.partnerPivot[1], pz = sc.partnerPivot[2], bx = sc.partnerAxis[0], by = sc.partnerAxis[1], bz = sc.partnerAxis[2];
  if (!(Math.abs(ax * bx + ay * by + az * bz) >= 1 - 1e-12)) return false;
  const P = ws.effector, t = goal.position;
  // r = e − o = r∥ + x₁; x₁ turns to x₁ cos x + x₂ sin x, x₂ = a × x₁; x₀ = o + r∥ − o_p, less its part along b
  const rx = P[3 * g] - ox, ry = P[3 * g + 1] - oy, rz = P[3 * g + 2] - oz;
  const ra = rx * ax + ry * ay + rz * az;
  const x1x = rx - ra * ax, x1y = ry - ra * ay, x1z = rz - ra * az;
  const x2x = ay * x1z - az * x1y, x2y = az * x1x - ax * x1z, x2z = ax * x1y - ay * x1x;
  let x0x = ox + ra * ax - px, x0y = oy + ra * ay - py, x0z = oz + ra * az - pz;
  const x0b = x0x * bx + x0y * by + x0z * bz;
  x0x -= x0b * bx; x0y -= x0b * by; x0z -= x0b * bz;
  const dx = t[0] - px, dy = t[1] - py, dz = t[2] - pz, db = dx * bx + dy * by + dz * bz;
  const dd = dx * dx + dy * dy + dz * dz - db * db; // |d⊥|²
  const alpha = x0x * x0x + x0y * x0y + x0z * x0z + x1x * x1x + x1y * x1y + x1z * x1z;
  const beta = 2 * (x0x * x1x + x0y * x1y + x0z * x1z), gamma = 2 * (x0x * x2x + x0y * x2y + x0z * x2z);
  const R = Math.sqrt(beta * beta + gamma * gamma);
    sc.trig = false;
  if (!(R > 1e-300)) { sc.iterate = 0; return true; }
  const phi = Math.atan2(gamma, beta), k = (dd - alpha) / R;
  const cd = k >= 1 ? 1 : k <= -1 ? -1 : k, delta = Math.acos(cd);
  const plus = wrapAngle(phi + delta), minus = wrapAngle(phi - delta);
  const useMinus = Math.abs(minus) < Math.abs(plus);
  sc.iterate = useMinus ? minus : plus;
  // its cosine and sine by the angle sum (cos φ = β/R, sin φ = γ/R, sin δ = √(1 − cos²δ) ≥ 0): moveBelow needs no trigonometry
  const cp = beta / R, sp = gamma / R, sd = Math.sqrt(1 - cd * cd);
  sc.cos = useMinus ? cp * cd + sp * sd : cp * cd - sp * sd;
  sc.sin = useMinus ? sp * cd - cp * sd : sp * cd + cp * sd;
  sc.trig = true;
  return true;
}

/** x in (−π, π]. */
function wrapAngle(x: number): number {
  return x > Math.PI ? x - 2 * Math.PI : x <= -Math.PI ? x + 2 * Math.PI : x;
}

/**
 * Newton steps refine the best sample until they move it by less than 1e-13 rad, or until a Newton step
 * is under 1e-7 rad, which is then taken as the last (the one after it would be of order 1e-14)
 * (typically 3 steps on spatial7: quadratic convergence), at most 40 (each at worst halves the bracket). Converged rather than cut
 * short, so that the turn is a continuous function of the state: a sweep stepped joint by joint from
 * forward kinematics then agrees with the whole sweep to rounding.
 */
const NEWTON_STEPS = 40;

/**
 * Newton steps on e′(x) = 0 from sc.iterate (near the best sample sc.best), kept inside the bracket of its
 * neighbours and bisecting on the sign of e′ when Newton would leave it (Numerical Recipes' "rtsafe");
 * the result in sc.iterate: the last iterate, or the sample itself if that did not lower e.
 */
function refineLookahead(sc: CcdScratch): void {
  const o = sc.objective, best = sc.best;
  sc.bracketLo = best - (2 * Math.PI) / SAMPLES; sc.bracketHi = best + (2 * Math.PI) / SAMPLES;
  // e′ is known only to about 1e-16 of the coefficients' size: below 1e-13 of it, it is rounding
  // noise (the minimum is found, or e is flat and any turn near here is as good)
  const noise = 1e-13 * (Math.abs(o[K.A1]) + Math.abs(o[K.A2]) + 2 * (Math.abs(o[K.B0]) + Math.abs(o[K.B1]) + Math.abs(o[K.B2]) + Math.abs(o[K.D0]) + Math.abs(o[K.D1]) + Math.abs(o[K.D2])));
  // the last iterate evaluated, its error, cosine and sine (the last, not the lowest: near the minimum
  // e is flat to within its rounding, and the lowest would be a noisy choice)
  let xb = best, eb = Infinity, cb = 1, sb = 0;
  // the iterate's cosine and sine: from Math.cos and Math.sin at the start and after a large step,
  // else turned on by the step (the angle-sum formulas, turn's series: no trigonometry)
  let c = Math.cos(sc.iterate), s = Math.sin(sc.iterate);
  for (let it = 0; it < NEWTON_STEPS; it++) {
    const x = sc.iterate;
    const b1 = o[K.B1], b2 = o[K.B2], d1 = o[K.D1], d2 = o[K.D2], a1 = o[K.A1], a2 = o[K.A2];
    const B = o[K.B0] + b1 * c + b2 * s, D = o[K.D0] + d1 * c + d2 * s;
    const Bp = -b1 * s + b2 * c, Dp = -d1 * s + d2 * c; // B′, D′
    const Bpp = -b1 * c - b2 * s, Dpp = -d1 * c - d2 * s; // B″, D″
    const rho = Math.sqrt(B * B + D * D);
    if (!(rho > 1e-300)) break;
    const e = a1 * c + a2 * s - 2 * rho;
    eb = e; xb = x; cb = c; sb = s;
    const m = B * Bp + D * Dp;
    const g1 = -a1 * s + a2 * c - (2 * m) / rho; // e′
    const g2 = -a1 * c - a2 * s - 2 * ((Bp * Bp + B * Bpp + Dp * Dp + D * Dpp) / rho - (m * m) / (rho * rho * rho)); // e″
    if (Math.abs(g1) <= noise) break;
    // the minimum is downhill: shrink the bracket, then Newton's step if it stays inside, else bisect
    if (g1 > 0) sc.bracketHi = x; else sc.bracketLo = x;
    const lo = sc.bracketLo, hi = sc.bracketHi, newton = x - g1 / g2;
    const isNewton = g2 > 0 && newton > lo && newton < hi;
    const next = isNewton ? newton : 0.5 * (lo + hi);
    sc.iterate = next;
    const step = next - x;
    if (Math.abs(step) < 1e-13) break;
    if (Math.abs(step) < 0.05) {
      // cos and sin of the step by their series (to step⁸/8!: below 1e-19 here), then the angle sum
      const h2 = step * step;
      const cs = 1 - h2 / 2 * (1 - h2 / 12 * (1 - h2 / 30 * (1 - h2 / 56)));
      const ss = step * (1 - h2 / 6 * (1 - h2 / 20 * (1 - h2 / 42 * (1 - h2 / 72))));
      const cn = c * cs - s * ss, sn = s * cs + c * ss;
      c = cn; s = sn;
      // a Newton step this small is the last one needed: the next would be of order step² (quadratic
      // convergence), below 1e-13 rad; it is taken without evaluating e there again
      if (isNewton && Math.abs(step) < 1e-7) { xb = next; cb = c; sb = s; break; }
    } else { c = Math.cos(next); s = Math.sin(next); }
  }
  // the last iterate, unless the best sample is better; with its cosine and sine for moveBelow
  if (eb <= sc.bestError) { sc.iterate = xb; sc.cos = cb; sc.sin = sb; } else { sc.iterate = best; sc.cos = sampleCos[sc.bestIndex]; sc.sin = sampleSin[sc.bestIndex]; }
  sc.trig = true;
}

/**
 * Adds one vector's terms to the look-ahead coefficients. The vector is P[at..at+3): a point (an
 * effector, `isPoint`, taken relative to the parent's pivot o_p) or a direction (an effector axis).
 * If this joint moves it (`turns`), it runs round the circle x(x) = x₀ + x₁ cos x + x₂ sin x about this
 * joint's pivot o and axis a; otherwise it is the constant x₀. Its goal is d (relative to o_p for a
 * point), the parent's axis b, the weight w. (o, a, o_p, b and d are read from `frame`.)
 */
function addCircle(sc: CcdScratch, P: Float64Array, at: number, turns: boolean, w: number, isPoint: boolean): void {
  const o = sc.objective;
  const ox = sc.pivot[0], oy = sc.pivot[1], oz = sc.pivot[2], ax = sc.axis[0], ay = sc.axis[1], az = sc.axis[2];
  const px = sc.partnerPivot[0], py = sc.partnerPivot[1], pz = sc.partnerPivot[2], bx = sc.partnerAxis[0], by = sc.partnerAxis[1], bz = sc.partnerAxis[2];
  const dx = sc.goal[0], dy = sc.goal[1], dz = sc.goal[2];
  // r relative to this joint's pivot (a direction: itself)
  const rx = isPoint ? P[at] - ox : P[at], ry = isPoint ? P[at + 1] - oy : P[at + 1], rz = isPoint ? P[at + 2] - oz : P[at + 2];
  let x0x: number, x0y: number, x0z: number, x1x = 0, x1y = 0, x1z = 0, x2x = 0, x2y = 0, x2z = 0;
  if (turns) {
    // r = r∥ + r⊥ turns to r∥ + r⊥ cos x + (a × r⊥) sin x
    const ra = rx * ax + ry * ay + rz * az;
    x0x = ra * ax; x0y = ra * ay; x0z = ra * az;
    x1x = rx - x0x; x1y = ry - x0y; x1z = rz - x0z;
    x2x = ay * x1z - az * x1y; x2y = az * x1x - ax * x1z; x2z = ax * x1y - ay * x1x;
  } else { x0x = rx; x0y = ry; x0z = rz; }
  if (isPoint) { x0x += ox - px; x0y += oy - py; x0z += oz - pz; }
  const db = dx * bx + dy * by + dz * bz;
  const nx = dy * bz - dz * by, ny = dz * bx - dx * bz, nz = dx * by - dy * bx; // d × b
  // C_p term x·d − (x·b)(d·b) and S_p term x·(d × b), for x₀, x₁, x₂
  o[K.B0] += w * (x0x * dx + x0y * dy + x0z * dz - (x0x * bx + x0y * by + x0z * bz) * db);
  o[K.B1] += w * (x1x * dx + x1y * dy + x1z * dz - (x1x * bx + x1y * by + x1z * bz) * db);
  o[K.B2] += w * (x2x * dx + x2y * dy + x2z * dz - (x2x * bx + x2y * by + x2z * bz) * db);
  o[K.D0] += w * (x0x * nx + x0y * ny + x0z * nz);
  o[K.D1] += w * (x1x * nx + x1y * ny + x1z * nz);
  o[K.D2] += w * (x2x * nx + x2y * ny + x2z * nz);
  // the axial part −2(x·b)(d·b), and |x|² = |x₀|² + |x₁|² + 2x₀·x₁ cos x + 2x₀·x₂ sin x
  // (x₁ ⊥ x₂, |x₁| = |x₂|; a direction has |x| = 1)
  o[K.A1] -= 2 * w * (x1x * bx + x1y * by + x1z * bz) * db;
  o[K.A2] -= 2 * w * (x2x * bx + x2y * by + x2z * bz) * db;
  if (isPoint) {
    o[K.A1] += 2 * w * (x0x * x1x + x0y * x1y + x0z * x1z);
    o[K.A2] += 2 * w * (x0x * x2x + x0y * x2y + x0z * x2z);
  }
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

/** x ← o + R(a, angle)(x − o) + slide·a for the point at P[b..b+3) (Rodrigues' formula). */
function movePoint(P: Float64Array, b: number, ox: number, oy: number, oz: number, ax: number, ay: number, az: number, c: number, s: number, slide: number): void {
  const x = P[b] - ox, y = P[b + 1] - oy, z = P[b + 2] - oz;
  const k = (ax * x + ay * y + az * z) * (1 - c);
  P[b] = ox + x * c + (ay * z - az * y) * s + ax * k + slide * ax;
  P[b + 1] = oy + y * c + (az * x - ax * z) * s + ay * k + slide * ay;
  P[b + 2] = oz + z * c + (ax * y - ay * x) * s + az * k + slide * az;
}

/**
 * Moves everything joint i carries by its update (the turn sc.turn about the axis through the
 * pivot in `frame`, then the slide sc.slide along it): the goals' effectors and axes, and with obstacles all points below.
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

// ---------------------------------------------------------------------------------------------------
// Obstacles


/** How deep the segment sc.segment[0..3) → sc.segment[3..6) reaches into the spheres, summed: Σ max(0, r − distance). */
function segmentPenetration(sc: CcdScratch, obstacles: Obstacle[]): number {
  const x0 = sc.segment[0], y0 = sc.segment[1], z0 = sc.segment[2];
  const ux = sc.segment[3] - x0, uy = sc.segment[4] - y0, uz = sc.segment[5] - z0;
  const uu = ux * ux + uy * uy + uz * uz;
  let sum = 0;
  for (let k = 0; k < obstacles.length; k++) {
    const { center: c, radius } = obstacles[k];
    // the closest point of the segment to the centre: x0 + τu, τ clamped to [0, 1]
    let tau = uu > 0 ? ((c[0] - x0) * ux + (c[1] - y0) * uy + (c[2] - z0) * uz) / uu : 0;
    tau = tau < 0 ? 0 : tau > 1 ? 1 : tau;
    const ex = x0 + tau * ux - c[0], ey = y0 + tau * uy - c[1], ez = z0 + tau * uz - c[2];
    const d = Math.sqrt(ex * ex + ey * ey + ez * ez);
    if (d < radius) sum += radius - d;
  }
  return sum;
}

/** sc.segment[o..o+3) ← the point P[b..] moved (if `moved`) by the update being tried. */
function place(sc: CcdScratch, o: number, P: Float64Array, b: number, moved: boolean, ox: number, oy: number, oz: number, ax: number, ay: number, az: number, c: number, s: number, slide: number): void {
  sc.segment[o] = P[b]; sc.segment[o + 1] = P[b + 1]; sc.segment[o + 2] = P[b + 2];
  if (moved) movePoint(sc.segment, o, ox, oy, oz, ax, ay, az, c, s, slide);
}

/** Total penetration of the links below joint i if its update were (angle, slide) about (o, a). */
function penetrationBelow(problem: IkProblem, ws: CcdWorkspace, i: number, ox: number, oy: number, oz: number, ax: number, ay: number, az: number, angle: number, slide: number): number {
  const sc = ws.scratch;
  const sk = problem.skeleton, obstacles = problem.obstacles;
  const c = Math.cos(angle), s = Math.sin(angle);
  const start = ws.orderIndex[i], end = ws.subtreeEnd[i];
  let sum = 0;
  for (let t = start; t < end; t++) {
    const j = sk.order[t];
    // the joint's own slide (its origin before → after its motion)
    place(sc, 0, ws.jointOrigin, 3 * j, j !== i, ox, oy, oz, ax, ay, az, c, s, slide);
    place(sc, 3, ws.linkOrigin, 3 * j, true, ox, oy, oz, ax, ay, az, c, s, slide);
    sum += segmentPenetration(sc, obstacles);
    // the link from the parent's moved origin to this joint (both ends move when j is below i)
    if (j !== i) {
      place(sc, 0, ws.linkOrigin, 3 * sk.parent[j], true, ox, oy, oz, ax, ay, az, c, s, slide);
      place(sc, 3, ws.jointOrigin, 3 * j, true, ox, oy, oz, ax, ay, az, c, s, slide);
      sum += segmentPenetration(sc, obstacles);
    }
  }
  for (let k = 0; k < sk.effectorCount; k++) {
    const p = sk.effectorParent[k];
    if (ws.orderIndex[p] < start || ws.orderIndex[p] >= end) continue;
    place(sc, 0, ws.linkOrigin, 3 * p, true, ox, oy, oz, ax, ay, az, c, s, slide);
    place(sc, 3, ws.effectorOrigin, 3 * k, true, ox, oy, oz, ax, ay, az, c, s, slide);
    sum += segmentPenetration(sc, obstacles);
  }
  return sum;
}

/**
 * The largest fraction of the update (angle, slide) that keeps the links below joint i from entering
 * the spheres more deeply than they are now: sampled along the motion finely enough that no point moves
 * more than a quarter of the smallest radius between samples (at most 64 samples), then bisected.
 */
function obstacleFraction(problem: IkProblem, ws: CcdWorkspace, i: number, ox: number, oy: number, oz: number, ax: number, ay: number, az: number, angle: number, slide: number): number {
  const sk = problem.skeleton;
  const base = penetrationBelow(problem, ws, i, ox, oy, oz, ax, ay, az, 0, 0) + 1e-12;
  // how far any moved point travels: its distance from the pivot · |angle| + |slide|
  let rho = 0;
  const start = ws.orderIndex[i], end = ws.subtreeEnd[i];
  for (let t = start; t < end; t++) {
    const b = 3 * sk.order[t];
    rho = Math.max(rho, distance(ws.jointOrigin, b, ox, oy, oz), distance(ws.linkOrigin, b, ox, oy, oz));
  }
  for (let k = 0; k < sk.effectorCount; k++) {
    const p = ws.orderIndex[sk.effectorParent[k]];
    if (p >= start && p < end) rho = Math.max(rho, distance(ws.effectorOrigin, 3 * k, ox, oy, oz));
  }
  let smallest = Infinity;
  for (let k = 0; k < problem.obstacles.length; k++) smallest = Math.min(smallest, problem.obstacles[k].radius);
  const travel = rho * Math.abs(angle) + Math.abs(slide);
  const samples = Math.max(1, Math.min(64, Math.ceil(travel / Math.max(0.25 * smallest, 1e-9))));
  let good = 0, bad = -1;
  for (let k = 1; k <= samples; k++) {
    const fraction = k / samples;
    if (penetrationBelow(problem, ws, i, ox, oy, oz, ax, ay, az, fraction * angle, fraction * slide) <= base) good = fraction;
    else { bad = fraction; break; }
  }
  if (bad < 0) return 1;
  for (let it = 0; it < 12; it++) {
    const mid = 0.5 * (good + bad);
    if (penetrationBelow(problem, ws, i, ox, oy, oz, ax, ay, az, mid * angle, mid * slide) <= base) good = mid; else bad = mid;
  }
  return good;
}

function distance(P: Float64Array, b: number, x: number, y: number, z: number): number {
  const dx = P[b] - x, dy = P[b + 1] - y, dz = P[b + 2] - z;
  return Math.sqrt(dx * dx + dy * dy + dz * dz);
}

export const ccdSolver: Solver = {
  name: 'ccd',
  options: ['damping', 'overshoot', 'ccdLookahead', 'lookaheadMaxVariables', 'ccdReverseSweep', 'ccdExtrapolate', 'limitWrap', 'saddleEscape', 'obstacleAvoidance'],
  createWorkspace: (problem) => createCcdWorkspace(problem),
  step: (problem, workspace, options, detail = true) => ccdPartialSweep(problem, workspace as CcdWorkspace, options, Infinity, 0, detail),
};
