/**
 * Cyclic coordinate descent as the lecture teaches it (slide "Cyclic Coordinate Descent"; Lander
 * 1998, "Making Kine More Flexible", Game Developer; Welman 1993, ch. 5).
 *
 * One iteration is one sweep: every joint variable is updated once, from the tip's joint to the root,
 * each with all the others held still, by the change that brings the effector p closest to the target t:
 *
 *   revolute    Δθ = atan2(a·(r⊥ × d⊥), r⊥·d⊥)    r = p − o, d = t − o, both projected on the plane
 *                                                 normal to the joint's world axis a through its pivot o
 *   prismatic   Δd = a·(t − p)
 *
 * A joint whose r⊥ or d⊥ is zero does not turn (atan2(0, 0) = 0). Then the lecture's own
 * optimisations, only as the user sets them, in this order: overshoot multiplies the rule's change,
 * damping caps |Δθ|, and the joint's limits clamp its value. A locked variable is skipped
 * (restricting DoF). Nothing else: no look-ahead, no other sweep order, no second try.
 *
 * Other joint types, in the same spirit (the change of that one variable that brings p closest to t):
 * - cylindrical: θ by the revolute rule, then d by the prismatic rule; planar: φ by the revolute rule
 *   about its moved origin, then u and v by the prismatic rule along e1 and e2;
 * - screw: θ with its coupled slide hθ along a: from the revolute rule's turn, Newton steps on the
 *   error |p(θ) − t|², each kept only if it lowers it;
 * - spherical: a turn about n = r × d by the angle from r to d (the shortest arc), as a local increment.
 * Several goals (a tree), or a goal with an orientation (its effector's three axes should match the
 * goal's): the same rules on the weighted sums over every vector the joint moves,
 *   Δθ = atan2(Σ w a·(r × d), Σ w r⊥·d⊥),   Δd = Σ w a·(t − p) / Σ w,   n = Σ w r × d,
 * which is the turn (slide) minimising Σ w|R(Δθ)r − d|²; for one goal they are the rules above.
 *
 * Cost: a sweep is O(n). Going tip to root, joint i's frame depends only on the joints nearer the root,
 * which this sweep has not moved yet, so the frames of the last forward kinematics are still right for
 * it; only the effectors move, and they are turned about each pivot as the sweep goes. Forward
 * kinematics runs once, at the end of the sweep.
 */
import { JointKind } from '../../chain/skeleton';
import { quatFromRotationVector, quatMultiply, rotationVectorFromQuat } from '../../math/quaternion';
import { Direction, Update, ensureUpdates, hasOrientation, loadGoals, recordOrientation, type CcdWorkspace } from '../ccdWorkspace';
import { recordDistance } from '../goals';
import { resetLayerTrace, type Goal, type IkProblem, type SolverOptions, type StepTrace } from '../types';

/**
 * The joint updates `from … count − 1` of one sweep (all of them: one iteration), then forward
 * kinematics. The trace's sub-steps are those updates (their pivots, vectors and axes only with
 * `detail`: solve() leaves them out when nobody reads the traces).
 */
export function lectureCcdSweep(problem: IkProblem, ws: CcdWorkspace, options: SolverOptions, count = Infinity, from = 0, detail = true): StepTrace {
  const sk = problem.skeleton;
  ensureUpdates(problem, ws);
  if (sk.clampToLimits()) sk.forward(); // limits hold before the sweep (q may have been set by hand)
  const end = Math.max(0, Math.min(count, ws.updateCount));
  const start = Math.max(0, Math.min(from, end));
  const trace = ws.trace;
  if (trace.variant !== 'lecture') resetLayerTrace(trace.layers!); // (no layer acts here: the record stays empty)
  trace.variant = 'lecture';
  trace.saddle = false;
  recordDistance(problem, trace, false);
  ws.orientation = hasOrientation(problem);
  loadGoals(problem, ws); // each goal's effector p (and axes), kept up to date through the sweep
  for (let u = start; u < end; u++) updateJoint(problem, ws, options, u, detail);
  sk.forward();
  recordDistance(problem, trace, true);
  recordOrientation(problem, trace);
  trace.substeps = start === 0 && end === ws.updateCount ? ws.substeps : ws.substeps.slice(start, end);
  return trace;
}

/** One joint update u of the sweep: the rule's change, overshoot, damping, limits; then the effectors follow. */
function updateJoint(problem: IkProblem, ws: CcdWorkspace, options: SolverOptions, u: number, detail: boolean): void {
  const sk = problem.skeleton, q = sk.q;
  const i = ws.updateJoint[u], v = ws.updateVariable[u], kind = ws.updateKind[u];
  const F = sk.jointFrame, f = 16 * i;
  const o = ws.pivot, a = ws.axis, change = ws.change;
  // the pivot o: the joint's origin (a planar joint's φ and a ball turn about the moved origin)
  const moved = kind === Update.Ball || (kind === Update.Hinge && sk.kind[i] === JointKind.Planar);
  const P = moved ? sk.linkFrame : F;
  o[0] = P[f + 12]; o[1] = P[f + 13]; o[2] = P[f + 14];
  // the world axis a: the joint frame's rotation times the local axis (or a planar joint's e1, e2)
  const dir = ws.updateDirection[u];
  const local = dir === Direction.E1 ? sk.planeE1 : dir === Direction.E2 ? sk.planeE2 : sk.axis;
  for (let r = 0; r < 3; r++) a[r] = F[f + r] * local[3 * i] + F[f + 4 + r] * local[3 * i + 1] + F[f + 8 + r] * local[3 * i + 2];

  const rec = ws.substeps[u];
  const g = ws.updateGoal[u];
  if (detail) for (let r = 0; r < 3; r++) { rec.pivot[r] = o[r]; rec.effector[r] = ws.effector[3 * g + r]; rec.target[r] = problem.goals[g].position[r]; }
  rec.clampedByDamping = false; rec.clampedByLimit = false; rec.clampedByObstacle = false;

  if (kind === Update.Ball) { ballUpdate(problem, ws, options, i, u); return; }

  hingeSums(problem, ws, i);
  const s = ws.sums;
  let desired: number;
  if (kind === Update.Slide) desired = s.W > 0 ? s.A / s.W : 0; // Δd = a·(t − p)
  else {
    desired = Math.atan2(s.S, s.C); // Δθ = atan2(a·(r⊥ × d⊥), r⊥·d⊥)
    if (kind === Update.Screw) desired = screwTurn(s.C, s.S, s.W, s.A, sk.pitch[i], desired);
  }
  let delta = desired * options.overshoot; // overshooting
  if (kind !== Update.Slide && Math.abs(delta) > options.damping) { delta = Math.sign(delta) * options.damping; rec.clampedByDamping = true; } // damping
  const before = q[v];
  const after = Math.min(Math.max(before + delta, sk.lower[v]), sk.upper[v]); // joint limits
  if (after !== before + delta) rec.clampedByLimit = true;
  q[v] = after;
  rec.desired = desired;
  rec.angle = after - before;
  if (detail) for (let r = 0; r < 3; r++) rec.axis[r] = a[r];
  // the effectors (and their axes) move with the change actually made; when that is the rule's turn
  // itself, its cosine and sine are C/√(C² + S²) and S/√(C² + S²), and need no trigonometry
  change[0] = kind === Update.Slide ? 0 : after - before; // turn, radians
  change[1] = kind === Update.Slide ? after - before : kind === Update.Screw ? sk.pitch[i] * (after - before) : 0; // slide, metres
  const h = Math.sqrt(s.C * s.C + s.S * s.S);
  const exact = kind === Update.Hinge && delta === desired && after === before + delta && h > 0;
  change[2] = exact ? s.C / h : Math.cos(change[0]);
  change[3] = exact ? s.S / h : Math.sin(change[0]);
  moveGoals(problem, ws, i);
}

/**
 * ws.sums ← the rule's sums for joint i about pivot ws.pivot and unit axis ws.axis, over the goals it
 * moves (weights w): C = Σ w r⊥·d⊥, S = Σ w a·(r × d), W = Σ w, A = Σ w a·(t − p); an orientation
 * goal adds its effector's axes u_c, to be turned onto the goal's axes g_c, to C and S.
 * A joint whose r⊥ or d⊥ is zero does not turn: C and S below the rounding of their terms (C² + S²
 * = |r⊥|²|d⊥|² ≤ 1e-24 Σ (w|r||d|)²) are set to 0, else atan2 would turn by an angle made of rounding
 * errors (an effector on a wrist's own axis spun by up to π).
 */
function hingeSums(problem: IkProblem, ws: CcdWorkspace, i: number): void {
  const sk = problem.skeleton, P = ws.effector, U = ws.effectorAxes, o = ws.pivot, a = ws.axis;
  let C = 0, S = 0, W = 0, A = 0, N2 = 0;
  for (let g = 0; g < problem.goals.length; g++) {
    const goal = problem.goals[g];
    if (!sk.moves[goal.effector * sk.jointCount + i]) continue;
    const w = goal.positionWeight, t = goal.position;
    const rx = P[3 * g] - o[0], ry = P[3 * g + 1] - o[1], rz = P[3 * g + 2] - o[2]; // r = p − o
    const dx = t[0] - o[0], dy = t[1] - o[1], dz = t[2] - o[2]; // d = t − o
    const ra = rx * a[0] + ry * a[1] + rz * a[2], da = dx * a[0] + dy * a[1] + dz * a[2];
    C += w * (rx * dx + ry * dy + rz * dz - ra * da); // r⊥·d⊥ = r·d − (r·a)(d·a)
    S += w * (a[0] * (ry * dz - rz * dy) + a[1] * (rz * dx - rx * dz) + a[2] * (rx * dy - ry * dx)); // a·(r × d)
    W += w;
    A += w * (da - ra); // a·(t − p)
    N2 += w * w * (rx * rx + ry * ry + rz * rz) * (dx * dx + dy * dy + dz * dz); // (w|r||d|)², the terms' size
    if (goal.rotation && goal.orientationWeight > 0) {
      axisSums(goal, U, 9 * g, a, ws.axisSums);
      C += ws.axisSums[0]; S += ws.axisSums[1]; N2 += ws.axisSums[2];
    }
  }
  if (!(C * C + S * S > 1e-24 * N2)) { C = 0; S = 0; } // r⊥ or d⊥ zero (to rounding): no turn
  const s = ws.sums;
  s.C = C; s.S = S; s.W = W; s.A = A;
}

/**
 * An orientation goal's terms: its effector's axes u_c (U[b + 3c …]) to be turned onto the goal's axes
 * g_c (the columns of its rotation R), with its orientation weight w, about the unit axis a;
 * out[0], out[1], out[2] ← Σ w u⊥·g⊥, Σ w a·(u × g), Σ w².
 */
function axisSums(goal: Goal, U: Float64Array, b: number, a: Float64Array, out: Float64Array): void {
  const R = goal.rotation!, w = goal.orientationWeight;
  let C = 0, S = 0;
  for (let c = 0; c < 3; c++) {
    const ux = U[b + 3 * c], uy = U[b + 3 * c + 1], uz = U[b + 3 * c + 2]; // the effector's axis c
    const gx = R[c], gy = R[3 + c], gz = R[6 + c]; // the goal's axis c (column c of R)
    const ua = ux * a[0] + uy * a[1] + uz * a[2], ga = gx * a[0] + gy * a[1] + gz * a[2];
    C += w * (ux * gx + uy * gy + uz * gz - ua * ga);
    S += w * (a[0] * (uy * gz - uz * gy) + a[1] * (uz * gx - ux * gz) + a[2] * (ux * gy - uy * gx));
  }
  out[0] = C; out[1] = S; out[2] = 3 * w * w; // |u||g| = 1
}

/**
 * Screw joint: the turn x minimising e(x) = −2(C cos x + S sin x) + W h²x² − 2hAx, the error (up to a
 * constant) with the coupled slide hx along the axis: Newton steps from the revolute rule's x0, each
 * kept only if it lowers e.
 */
function screwTurn(C: number, S: number, W: number, A: number, h: number, x0: number): number {
  let x = x0;
  for (let it = 0; it < 4; it++) {
    const g = 2 * (C * Math.sin(x) - S * Math.cos(x)) + 2 * W * h * h * x - 2 * h * A; // e′(x)
    const H = 2 * (C * Math.cos(x) + S * Math.sin(x)) + 2 * W * h * h; // e″(x)
    if (!(H > 0)) break;
    const next = x - g / H;
    if (!(screwError(C, S, W, A, h, next) < screwError(C, S, W, A, h, x))) break;
    x = next;
  }
  return Number.isFinite(x) ? x : 0;
}

function screwError(C: number, S: number, W: number, A: number, h: number, x: number): number {
  return -2 * (C * Math.cos(x) + S * Math.sin(x)) + W * h * h * x * x - 2 * h * A * x;
}

/**
 * Ball joint i: the turn about n = Σ w r × d (for one goal the shortest arc from r to d) by the
 * hinge rule's angle about n, damped, applied as a local increment, each component then clamped to
 * its limits (a locked component kept); the effectors follow the rotation actually made.
 */
function ballUpdate(problem: IkProblem, ws: CcdWorkspace, options: SolverOptions, i: number, u: number): void {
  const sk = problem.skeleton, P = ws.effector, U = ws.effectorAxes, o = ws.pivot, a = ws.axis, rec = ws.substeps[u];
  let nx = 0, ny = 0, nz = 0;
  for (let g = 0; g < problem.goals.length; g++) {
    const goal = problem.goals[g];
    if (!sk.moves[goal.effector * sk.jointCount + i]) continue;
    const w = goal.positionWeight, t = goal.position;
    const rx = P[3 * g] - o[0], ry = P[3 * g + 1] - o[1], rz = P[3 * g + 2] - o[2];
    const dx = t[0] - o[0], dy = t[1] - o[1], dz = t[2] - o[2];
    nx += w * (ry * dz - rz * dy); ny += w * (rz * dx - rx * dz); nz += w * (rx * dy - ry * dx);
    const R = goal.rotation, wo = goal.orientationWeight;
    if (!R || !(wo > 0)) continue;
    for (let c = 0; c < 3; c++) {
      const ux = U[9 * g + 3 * c], uy = U[9 * g + 3 * c + 1], uz = U[9 * g + 3 * c + 2];
      nx += wo * (uy * R[6 + c] - uz * R[3 + c]); ny += wo * (uz * R[c] - ux * R[6 + c]); nz += wo * (ux * R[3 + c] - uy * R[c]);
    }
  }
  const nn = Math.sqrt(nx * nx + ny * ny + nz * nz);
  let desired = 0;
  if (nn > 1e-14) {
    a[0] = nx / nn; a[1] = ny / nn; a[2] = nz / nn;
    hingeSums(problem, ws, i);
    desired = Math.atan2(ws.sums.S, ws.sums.C);
  }
  let turn = desired * options.overshoot;
  if (Math.abs(turn) > options.damping) { turn = Math.sign(turn) * options.damping; rec.clampedByDamping = true; }
  // the local increment δ = turn·(Lᵀn̂) in the joint's moved frame L, R ← R·exp([δ]×)
  const L = sk.linkFrame, f = 16 * i, q = sk.q, v = sk.qOffset[i];
  const r0x = q[v], r0y = q[v + 1], r0z = q[v + 2];
  if (turn !== 0) {
    sk.composeSpherical(i,
      turn * (L[f] * a[0] + L[f + 1] * a[1] + L[f + 2] * a[2]),
      turn * (L[f + 4] * a[0] + L[f + 5] * a[1] + L[f + 6] * a[2]),
      turn * (L[f + 8] * a[0] + L[f + 9] * a[1] + L[f + 10] * a[2]));
  }
  for (let c = 0; c < 3; c++) {
    const old = c === 0 ? r0x : c === 1 ? r0y : r0z;
    let x = problem.locked[v + c] ? old : q[v + c];
    if (x < sk.lower[v + c]) { x = sk.lower[v + c]; rec.clampedByLimit = true; } else if (x > sk.upper[v + c]) { x = sk.upper[v + c]; rec.clampedByLimit = true; }
    q[v + c] = x;
  }
  // the rotation actually made, Δ = R₀ᵀR (local), as a world axis and an angle
  const Q = ws.quat;
  quatFromRotationVector(Q, 0, -r0x, -r0y, -r0z);
  quatFromRotationVector(Q, 4, q[v], q[v + 1], q[v + 2]);
  quatMultiply(Q, 8, Q, 0, Q, 4);
  rotationVectorFromQuat(Q, 12, Q, 8);
  const kx = Q[12], ky = Q[13], kz = Q[14], angle = Math.sqrt(kx * kx + ky * ky + kz * kz);
  if (angle > 1e-300) for (let r = 0; r < 3; r++) a[r] = (L[f + r] * kx + L[f + 4 + r] * ky + L[f + 8 + r] * kz) / angle;
  rec.desired = desired;
  rec.angle = angle;
  for (let r = 0; r < 3; r++) rec.axis[r] = a[r];
  ws.change[0] = angle; ws.change[1] = 0; ws.change[2] = Math.cos(angle); ws.change[3] = Math.sin(angle);
  moveGoals(problem, ws, i);
}

/**
 * The goals' effectors (and axes) that joint i moves, turned by ws.change[0] (its cosine and sine in
 * ws.change[2], [3]) about the axis ws.axis through ws.pivot and slid by ws.change[1] along it
 * (Rodrigues' formula).
 */
function moveGoals(problem: IkProblem, ws: CcdWorkspace, i: number): void {
  const turn = ws.change[0], slide = ws.change[1];
  if (turn === 0 && slide === 0) return;
  const sk = problem.skeleton, o = ws.pivot, a = ws.axis;
  for (let g = 0; g < problem.goals.length; g++) {
    if (!sk.moves[problem.goals[g].effector * sk.jointCount + i]) continue;
    rotate(ws.effector, 3 * g, o, a, ws.change, true);
    if (ws.orientation && turn !== 0) for (let k = 0; k < 3; k++) rotate(ws.effectorAxes, 9 * g + 3 * k, o, a, ws.change, false);
  }
}

/**
 * x ← o + R(a)(x − o) + slide·a for the point at X[b..b+3) (a direction: about the origin, no slide),
 * with the slide, cosine and sine in change[1..3].
 */
function rotate(X: Float64Array, b: number, o: Float64Array, a: Float64Array, change: Float64Array, point: boolean): void {
  const c = change[2], s = change[3], slide = point ? change[1] : 0;
  const ox = point ? o[0] : 0, oy = point ? o[1] : 0, oz = point ? o[2] : 0;
  const x = X[b] - ox, y = X[b + 1] - oy, z = X[b + 2] - oz;
  const k = (a[0] * x + a[1] * y + a[2] * z) * (1 - c);
  X[b] = ox + x * c + (a[1] * z - a[2] * y) * s + a[0] * k + slide * a[0];
  X[b + 1] = oy + y * c + (a[2] * x - a[0] * z) * s + a[1] * k + slide * a[1];
  X[b + 2] = oz + z * c + (a[0] * y - a[1] * x) * s + a[2] * k + slide * a[2];
}
