/**
 * FABRIK as the lecture and the paper state it (Aristidou & Lasenby 2011, "FABRIK: A fast, iterative
 * solver for the Inverse Kinematics problem", Graphical Models 73, Algorithm 1; §4.2 for several end
 * effectors), on the joint positions.
 *
 * The points are the joint origins on the way from the root to the goals' effectors, and the
 * effectors; dᵢ, the distance from a point to the one before it, never changes (true for hinges and
 * ball joints, whose origins ride on the links). One iteration:
 *
 *   target out of reach (one goal, |t − p₁| > Σ dᵢ): stretch toward it, root first:
 *       λᵢ = dᵢ / |t − pᵢ|,   pᵢ₊₁ = (1 − λᵢ) pᵢ + λᵢ t
 *   else forward reaching, from the effector to the root:
 *       pₙ = t,   then   λᵢ = dᵢ / |pᵢ₊₁ − pᵢ|,   pᵢ = (1 − λᵢ) pᵢ₊₁ + λᵢ pᵢ
 *   and backward reaching, from the root to the effector:
 *       p₁ = b (the base),   then   λᵢ = dᵢ / |pᵢ₊₁ − pᵢ|,   pᵢ₊₁ = (1 − λᵢ) pᵢ + λᵢ pᵢ₊₁
 *
 * Several end effectors (a tree, §4.2): the forward pass runs from every effector toward the root; a
 * sub-base (a joint where branches meet) goes to the centroid of the places its branches ask for; the
 * backward pass continues from each sub-base into every branch.
 *
 * Then the joint variables, root first: each joint turns about its own axis so that its link points in
 * the new direction, pᶜ − pᵢ for its child point c (several children: the best fit of them all, the CCD
 * rule Δθ = atan2(Σ a·(r × d), Σ r⊥·d⊥) with r the link now and d its new direction; a ball joint by the
 * shortest arc), then its limits. The positions are the algorithm's state: the next iteration starts
 * from them, not from the pose of the joints. For planar chains of hinges the two agree; a spatial
 * chain of hinges cannot always take the pose the points describe, and the drawing shows both.
 *
 * It applies to chains whose points keep their distances: revolute, spherical and fixed joints, goals
 * on positions only. Other chains are refused (lectureFabrikSupport), with the enhanced variant's
 * joint-constrained passes (../fabrik.ts) as the way to solve them.
 */
import { JointKind, type Skeleton } from '../../chain/skeleton';
import { multiplyRigid } from '../../math/transform';
import { recordDistance } from '../goals';
import { resetLayerTrace, type IkProblem, type SolverOptions, type StepTrace } from '../types';

/** The lecture FABRIK's state and scratch for one problem (see createLectureFabrik). */
export interface LectureFabrik {
  /** the points taking part: 1 per joint on a goal's path, and per goal's effector (index jointCount + k) */
  active: Uint8Array;
  /** each point's distance dᵢ to its parent point (metres; fixed) */
  length: Float64Array;
  /** the points' positions, 3 each (world, metres): the state between iterations */
  P: Float64Array;
  /** the joint variables the last iteration ended with: P is this state's only while q is still these */
  qAfter: Float64Array;
  valid: boolean;
  /** the single goal's path from the root (point indices), for the out-of-reach test and the stretch */
  path: Int32Array;
  /** Σ dᵢ along that path (metres): the chain's reach in Algorithm 1's first test */
  pathLength: number;
  /** per point, how many child points it has in the active tree (for the sub-bases' centroids) */
  childCount: Int32Array;
  /** per joint, its active child points (joints, then effectors, by index): children[childStart[i] .. childStart[i + 1]) */
  childStart: Int32Array;
  children: Int32Array;
  /** the points off every goal's path: they follow the joints */
  passive: Int32Array;
  /**
   * Constant over the run, for the hinges' turns: each joint's axis (3 per joint) and each point's
   * offset from its joint (3 per point), both turned into the frame the joint is fixed to (its
   * parent's moved frame, or the world for a root), since frame_i = frame_parent · origin_i
   */
  axisUp: Float64Array;
  offsetUp: Float64Array;
  /** each point's offset from its joint, in the joint's moved frame (3 per point; a ball's links) */
  offset: Float64Array;
  /** scratch: the centroid sums of the forward pass (3 per point) */
  sums: Float64Array;
  /** the turn's sums and axis of the joint being set (C, S; a ball's n) */
  fit: Float64Array;
}

/** Why the lecture FABRIK cannot run on this problem, or null when it can. */
export function lectureFabrikSupport(problem: IkProblem): string | null {
  const sk = problem.skeleton;
  if (problem.goals.length === 0) return 'there is no goal';
  for (const goal of problem.goals) {
    if (goal.rotation) return 'lecture FABRIK (Aristidou & Lasenby, Algorithm 1) reaches positions only, and this goal has an orientation: use the enhanced variant';
    for (let i = sk.effectorParent[goal.effector]; i >= 0; i = sk.parent[i]) {
      const k = sk.kind[i];
      if (k !== JointKind.Revolute && k !== JointKind.Spherical && k !== JointKind.Fixed) {
        return `lecture FABRIK moves points that keep their distances (hinges and ball joints), and joint "${sk.jointNames[i]}" is ${sk.jointTypes[i]}: use the enhanced variant`;
      }
    }
  }
  return null;
}

export function createLectureFabrik(problem: IkProblem): LectureFabrik {
  const sk = problem.skeleton, nJ = sk.jointCount, nP = nJ + sk.effectorCount;
  const active = new Uint8Array(nP), length = new Float64Array(nP), childCount = new Int32Array(nP);
  for (const goal of problem.goals) {
    active[nJ + goal.effector] = 1;
    for (let i = sk.effectorParent[goal.effector]; i >= 0; i = sk.parent[i]) active[i] = 1;
  }
  for (let p = 0; p < nP; p++) {
    if (!active[p]) continue;
    const up = parentPoint(sk, p);
    if (up >= 0) childCount[up]++;
    // |oᶜ − oᵢ| is the length of the child's offset in the parent's moved frame (a hinge or a ball turns about its own origin)
    const O = p < nJ ? sk.origin : sk.effectorOrigin, b = 16 * (p < nJ ? p : p - nJ);
    length[p] = Math.sqrt(O[b + 12] * O[b + 12] + O[b + 13] * O[b + 13] + O[b + 14] * O[b + 14]);
  }
  // each joint's active child points, in increasing index (the order the turn's sums add them in)
  const childStart = new Int32Array(nJ + 1), children = new Int32Array(nP);
  for (let i = 0; i < nJ; i++) childStart[i + 1] = childStart[i] + childCount[i];
  const filled = Int32Array.from(childStart.subarray(0, nJ));
  for (let c = 0; c < nP; c++) {
    const up = active[c] ? parentPoint(sk, c) : -1;
    if (up >= 0) children[filled[up]++] = c;
  }
  const path: number[] = [];
  if (problem.goals.length === 1) {
    for (let p = nJ + problem.goals[0].effector; p >= 0; p = parentPoint(sk, p)) path.unshift(p);
  }
  let pathLength = 0;
  for (let k = 1; k < path.length; k++) pathLength += length[path[k]];
  const passive: number[] = [];
  for (let p = 0; p < nP; p++) if (!active[p]) passive.push(p);
  // ã = R_origin·a (joint i's axis) and õ = R_origin·offset (child c's offset in joint i's frame), R_origin joint i's origin's rotation
  const axisUp = new Float64Array(3 * nJ), offsetUp = new Float64Array(3 * nP), offset = new Float64Array(3 * nP), O = sk.origin, A = sk.axis;
  for (let i = 0; i < nJ; i++) {
    const f = 16 * i;
    for (let r = 0; r < 3; r++) axisUp[3 * i + r] = O[f + r] * A[3 * i] + O[f + 4 + r] * A[3 * i + 1] + O[f + 8 + r] * A[3 * i + 2];
  }
  for (let c = 0; c < nP; c++) {
    const i = parentPoint(sk, c);
    if (i < 0) continue;
    const C = c < nJ ? sk.origin : sk.effectorOrigin, b = 16 * (c < nJ ? c : c - nJ), f = 16 * i;
    for (let r = 0; r < 3; r++) offset[3 * c + r] = C[b + 12 + r];
    for (let r = 0; r < 3; r++) offsetUp[3 * c + r] = O[f + r] * C[b + 12] + O[f + 4 + r] * C[b + 13] + O[f + 8 + r] * C[b + 14];
  }
  return {
    active, length, P: new Float64Array(3 * nP), qAfter: new Float64Array(sk.dof), valid: false,
    path: Int32Array.from(path), pathLength, childCount, childStart, children, passive: Int32Array.from(passive),
    axisUp, offsetUp, offset, sums: new Float64Array(3 * nP), fit: new Float64Array(5),
  };
}

/** The point before point p: its joint's parent joint (−1 for a root joint), an effector's joint. */
function parentPoint(sk: Skeleton, p: number): number {
  return p < sk.jointCount ? sk.parent[p] : sk.effectorParent[p - sk.jointCount];
}

/**
 * One iteration: stretch, or forward and backward reaching; then the joint variables from the points.
 * `detail` false (nobody reads the trace: solve() without an onStep hook) leaves out the copies of the
 * points into the trace; the errors are always there.
 */
export function lectureFabrikStep(problem: IkProblem, L: LectureFabrik, trace: StepTrace, options: SolverOptions, detail = true): StepTrace {
  void options; // (lecture FABRIK has no parameters; the loop's options are read by solve())
  const sk = problem.skeleton, P = L.P;
  if (sk.clampToLimits()) sk.forward();
  // (the layers' record is all zero after a lecture step: reset it only after another kind)
  if (trace.variant !== 'lecture') resetLayerTrace(trace.layers!);
  trace.variant = 'lecture';
  trace.saddle = false;
  recordDistance(problem, trace, false);
  // the state: the last iteration's points while q is the one it set, else the pose of the joints
  if (!L.valid || !sameValues(L.qAfter, sk.q)) readPoints(sk, P);
  if (outOfReach(problem, L)) {
    stretch(problem, L);
    if (detail) trace.fabrik!.forward.set(P);
  } else if (L.path.length > 0) {
    // one chain: Algorithm 1 as printed
    forwardReachingChain(problem, L);
    if (detail) trace.fabrik!.forward.set(P);
    backwardReachingChain(problem, L);
  } else {
    forwardReaching(problem, L);
    if (detail) trace.fabrik!.forward.set(P);
    backwardReaching(problem, L);
  }
  // the joint variables, root first; every joint's frames are placed on the way (forward kinematics)
  setJointVariables(problem, L);
  for (let k = 0; k < sk.effectorCount; k++) {
    multiplyRigid(sk.effectorFrame, 16 * k, sk.linkFrame, 16 * sk.effectorParent[k], sk.effectorOrigin, 16 * k);
  }
  // points not on a goal's path follow the joints
  for (let k = 0; k < L.passive.length; k++) pointOf(sk, L.passive[k], P, L.passive[k]);
  if (detail) trace.fabrik!.backward.set(P);
  L.qAfter.set(sk.q);
  L.valid = true;
  recordDistance(problem, trace, true);
  trace.orientationErrorAfter = 0;
  return trace;
}

/** P ← every point's position in the skeleton's frames (joint origins, then effectors). */
function readPoints(sk: Skeleton, P: Float64Array): void {
  for (let p = 0; p < sk.jointCount + sk.effectorCount; p++) pointOf(sk, p, P, p);
}

function pointOf(sk: Skeleton, p: number, out: Float64Array, at: number): void {
  const F = p < sk.jointCount ? sk.jointFrame : sk.effectorFrame, b = 16 * (p < sk.jointCount ? p : p - sk.jointCount);
  out[3 * at] = F[b + 12]; out[3 * at + 1] = F[b + 13]; out[3 * at + 2] = F[b + 14];
}

function sameValues(a: Float64Array, b: Float64Array): boolean {
  for (let i = 0; i < a.length; i++) if (a[i] !== b[i]) return false;
  return true;
}

/** One goal, farther from the base than the chain's length Σ dᵢ (Algorithm 1's first test). */
function outOfReach(problem: IkProblem, L: LectureFabrik): boolean {
  if (L.path.length < 2) return false;
  const t = problem.goals[0].position, F = problem.skeleton.jointFrame, b = 16 * L.path[0];
  const dx = t[0] - F[b + 12], dy = t[1] - F[b + 13], dz = t[2] - F[b + 14];
  return Math.sqrt(dx * dx + dy * dy + dz * dz) > L.pathLength;
}

/** The base b: the root joint's origin (fixed to the world). Writes it into P at point `root`. */
function placeBase(sk: Skeleton, P: Float64Array, root: number): void {
  const O = sk.origin, b = 16 * root;
  P[3 * root] = O[b + 12]; P[3 * root + 1] = O[b + 13]; P[3 * root + 2] = O[b + 14];
}

/** Out of reach: from the base, each point on the line toward the target, at its distance. */
function stretch(problem: IkProblem, L: LectureFabrik): void {
  const P = L.P, t = problem.goals[0].position, path = L.path;
  placeBase(problem.skeleton, P, path[0]);
  for (let k = 0; k + 1 < path.length; k++) {
    const i = 3 * path[k], next = 3 * path[k + 1];
    const r = Math.sqrt((t[0] - P[i]) ** 2 + (t[1] - P[i + 1]) ** 2 + (t[2] - P[i + 2]) ** 2); // rᵢ = |t − pᵢ|
    const lambda = r > 0 ? L.length[path[k + 1]] / r : 0; // λᵢ = dᵢ / rᵢ
    for (let c = 0; c < 3; c++) P[next + c] = (1 - lambda) * P[i + c] + lambda * t[c]; // pᵢ₊₁ = (1 − λᵢ)pᵢ + λᵢt
  }
}

/** Forward reaching along one chain (the path p₁ … pₙ): pₙ = t, then for i = n − 1 … 1, λᵢ = dᵢ / |pᵢ₊₁ − pᵢ|, pᵢ = (1 − λᵢ)pᵢ₊₁ + λᵢpᵢ. */
function forwardReachingChain(problem: IkProblem, L: LectureFabrik): void {
  const P = L.P, path = L.path, t = problem.goals[0].position, e = 3 * path[path.length - 1];
  P[e] = t[0]; P[e + 1] = t[1]; P[e + 2] = t[2]; // pₙ = t
  for (let k = path.length - 1; k > 0; k--) {
    const c = 3 * path[k], i = 3 * path[k - 1];
    const r = Math.sqrt((P[i] - P[c]) ** 2 + (P[i + 1] - P[c + 1]) ** 2 + (P[i + 2] - P[c + 2]) ** 2); // |pᵢ₊₁ − pᵢ|
    const lambda = r > 0 ? L.length[path[k]] / r : 0; // λᵢ = dᵢ / |pᵢ₊₁ − pᵢ|
    for (let a = 0; a < 3; a++) P[i + a] = (1 - lambda) * P[c + a] + lambda * P[i + a]; // pᵢ = (1 − λᵢ)pᵢ₊₁ + λᵢpᵢ
  }
}

/** Backward reaching along one chain: p₁ = b, then for i = 1 … n − 1, λᵢ = dᵢ / |pᵢ₊₁ − pᵢ|, pᵢ₊₁ = (1 − λᵢ)pᵢ + λᵢpᵢ₊₁. */
function backwardReachingChain(problem: IkProblem, L: LectureFabrik): void {
  const P = L.P, path = L.path;
  placeBase(problem.skeleton, P, path[0]); // p₁ = b
  for (let k = 0; k + 1 < path.length; k++) {
    const i = 3 * path[k], c = 3 * path[k + 1];
    const r = Math.sqrt((P[c] - P[i]) ** 2 + (P[c + 1] - P[i + 1]) ** 2 + (P[c + 2] - P[i + 2]) ** 2);
    const lambda = r > 0 ? L.length[path[k + 1]] / r : 0;
    for (let a = 0; a < 3; a++) P[c + a] = (1 - lambda) * P[i + a] + lambda * P[c + a]; // pᵢ₊₁ = (1 − λᵢ)pᵢ + λᵢpᵢ₊₁
  }
}

/**
 * Forward reaching on a tree (§4.2): each goal's effector on its target, then, children before parents, each point
 * on the line from its child's new place toward its own old place, at their distance (a sub-base: the
 * centroid of what its children ask for).
 */
function forwardReaching(problem: IkProblem, L: LectureFabrik): void {
  const sk = problem.skeleton, nJ = sk.jointCount, P = L.P, S = L.sums;
  S.fill(0);
  for (const goal of problem.goals) {
    const e = 3 * (nJ + goal.effector);
    P[e] = goal.position[0]; P[e + 1] = goal.position[1]; P[e + 2] = goal.position[2]; // pₙ = t
    propose(L, sk, nJ + goal.effector);
  }
  for (let t = nJ - 1; t >= 0; t--) {
    const j = sk.order[t];
    if (!L.active[j] || L.childCount[j] === 0) continue;
    const n = L.childCount[j], b = 3 * j;
    P[b] = S[b] / n; P[b + 1] = S[b + 1] / n; P[b + 2] = S[b + 2] / n; // (a sub-base: the centroid)
    propose(L, sk, j);
  }
}

/** Point c is placed: add to its parent point's sum the parent's place λ = d/|p − c|, (1 − λ)c + λp (p the parent's old place). */
function propose(L: LectureFabrik, sk: Skeleton, c: number): void {
  const up = parentPoint(sk, c);
  if (up < 0) return;
  const P = L.P, S = L.sums, i = 3 * up, k = 3 * c;
  const r = Math.sqrt((P[i] - P[k]) ** 2 + (P[i + 1] - P[k + 1]) ** 2 + (P[i + 2] - P[k + 2]) ** 2); // |pᵢ − pᵢ₊₁'|
  const lambda = r > 0 ? L.length[c] / r : 0;
  for (let a = 0; a < 3; a++) S[i + a] += (1 - lambda) * P[k + a] + lambda * P[i + a]; // pᵢ' = (1 − λ)pᵢ₊₁' + λpᵢ
}

/** Backward reaching on a tree: the root back on its base, then, parents before children, each point on the line from its parent toward its forward place. */
function backwardReaching(problem: IkProblem, L: LectureFabrik): void {
  const sk = problem.skeleton, nJ = sk.jointCount, P = L.P;
  for (let t = 0; t < nJ; t++) {
    const j = sk.order[t];
    if (!L.active[j]) continue;
    if (sk.parent[j] < 0) placeBase(sk, P, j); // p₁ = b
    else follow(L, sk, j);
  }
  for (const goal of problem.goals) follow(L, sk, nJ + goal.effector);
}

/** Point c, its parent p placed: λ = d/|c − p|, c ← (1 − λ)p + λc. */
function follow(L: LectureFabrik, sk: Skeleton, c: number): void {
  const P = L.P, i = 3 * parentPoint(sk, c), k = 3 * c;
  const r = Math.sqrt((P[k] - P[i]) ** 2 + (P[k + 1] - P[i + 1]) ** 2 + (P[k + 2] - P[i + 2]) ** 2);
  const lambda = r > 0 ? L.length[c] / r : 0;
  for (let a = 0; a < 3; a++) P[k + a] = (1 - lambda) * P[i + a] + lambda * P[k + a]; // pᵢ₊₁ = (1 − λ)pᵢ + λpᵢ₊₁
}

/**
 * The joint variables from the points, root first: each joint with variables turns so that its links
 * to its child points point where the points now are (see the top), then its limits; frames follow
 * joint by joint (Skeleton.placeJoint), each from its parent's new one.
 */
function setJointVariables(problem: IkProblem, L: LectureFabrik): void {
  const sk = problem.skeleton, nJ = sk.jointCount;
  for (let t = 0; t < nJ; t++) {
    const i = sk.order[t];
    if (L.active[i] && sk.kind[i] === JointKind.Revolute) turnHinge(problem, L, i);
    else if (L.active[i] && sk.kind[i] === JointKind.Spherical) {
      sk.placeJoint(i); // joint i's frames with its old value, its parent's already new
      turnBall(problem, L, i);
    }
    sk.placeJoint(i);
  }
}

/**
 * fit[0], fit[1] ← C = Σ r⊥·d⊥ and S = Σ a·(r × d) over joint i's child points about the unit axis
 * a = fit[2..5): r the link to the child, d its new direction pᶜ − pᵢ. The link r is read from the 3×3
 * rotation F[f..f+11) (column-major, 4 numbers a column) applied to the child's offset in `offsets`
 * (3 per point): joint i's moved frame and its offsets (a ball), or the frame joint i is fixed to and
 * the offsets turned into it (a hinge, whose r is then the link at angle 0). (Children are the active
 * joints whose parent is i and the goals' effectors on i. The axis comes in `fit`, not as arguments: a
 * number handed to a function the engine does not inline is boxed on the heap, 16 B each.)
 */
function linkSums(L: LectureFabrik, i: number, F: Float64Array, f: number, offsets: Float64Array): void {
  const P = L.P, ax = L.fit[2], ay = L.fit[3], az = L.fit[4];
  let C = 0, S = 0;
  for (let k = L.childStart[i]; k < L.childStart[i + 1]; k++) {
    const c = L.children[k];
    const ox = offsets[3 * c], oy = offsets[3 * c + 1], oz = offsets[3 * c + 2];
    const rx = F[f] * ox + F[f + 4] * oy + F[f + 8] * oz, ry = F[f + 1] * ox + F[f + 5] * oy + F[f + 9] * oz, rz = F[f + 2] * ox + F[f + 6] * oy + F[f + 10] * oz;
    const dx = P[3 * c] - P[3 * i], dy = P[3 * c + 1] - P[3 * i + 1], dz = P[3 * c + 2] - P[3 * i + 2];
    const ra = rx * ax + ry * ay + rz * az, da = dx * ax + dy * ay + dz * az;
    C += rx * dx + ry * dy + rz * dz - ra * da;
    S += ax * (ry * dz - rz * dy) + ay * (rz * dx - rx * dz) + az * (rx * dy - ry * dx);
  }
  L.fit[0] = C; L.fit[1] = S;
}

/** The identity rotation, for root joints (fixed to the world). */
const IDENTITY = /* @__PURE__ */ new Float64Array([1, 0, 0, 0, 0, 1, 0, 0, 0, 0, 1, 0]);

/**
 * A hinge: the angle θ = atan2(S, C) that turns its links at angle 0 onto their new directions, about
 * its world axis; the turn from the angle it has, Δθ = θ − q (taken within ±π), then its limits (a
 * locked variable stays). Everything comes from the frame the joint is fixed to, already new: its
 * world axis a = R·ã and its links at angle 0 r₀ = R·õ (R that frame's rotation).
 */
function turnHinge(problem: IkProblem, L: LectureFabrik, i: number): void {
  const sk = problem.skeleton, v = sk.qOffset[i], up = sk.parent[i];
  if (problem.locked[v]) return;
  const F = up >= 0 ? sk.linkFrame : IDENTITY, f = up >= 0 ? 16 * up : 0, A = L.axisUp;
  const ax = F[f] * A[3 * i] + F[f + 4] * A[3 * i + 1] + F[f + 8] * A[3 * i + 2];
  const ay = F[f + 1] * A[3 * i] + F[f + 5] * A[3 * i + 1] + F[f + 9] * A[3 * i + 2];
  const az = F[f + 2] * A[3 * i] + F[f + 6] * A[3 * i + 1] + F[f + 10] * A[3 * i + 2];
  L.fit[2] = ax; L.fit[3] = ay; L.fit[4] = az;
  linkSums(L, i, F, f, L.offsetUp);
  let turn = Math.atan2(L.fit[1], L.fit[0]) - sk.q[v];
  if (turn > Math.PI) turn -= 2 * Math.PI;
  else if (turn < -Math.PI) turn += 2 * Math.PI;
  if (turn > Math.PI || turn < -Math.PI) turn -= 2 * Math.PI * Math.round(turn / (2 * Math.PI)); // (q itself beyond ±π)
  sk.q[v] = Math.min(Math.max(sk.q[v] + turn, sk.lower[v]), sk.upper[v]);
}

/** A ball joint: a turn about n = Σ r × d by the angle that best aligns the links (one child: the shortest arc), then its limits. */
function turnBall(problem: IkProblem, L: LectureFabrik, i: number): void {
  const sk = problem.skeleton, P = L.P, F = sk.linkFrame, f = 16 * i, v = sk.qOffset[i], offset = L.offset;
  let nx = 0, ny = 0, nz = 0;
  for (let k = L.childStart[i]; k < L.childStart[i + 1]; k++) {
    const c = L.children[k];
    const ox = offset[3 * c], oy = offset[3 * c + 1], oz = offset[3 * c + 2];
    const rx = F[f] * ox + F[f + 4] * oy + F[f + 8] * oz, ry = F[f + 1] * ox + F[f + 5] * oy + F[f + 9] * oz, rz = F[f + 2] * ox + F[f + 6] * oy + F[f + 10] * oz;
    const dx = P[3 * c] - P[3 * i], dy = P[3 * c + 1] - P[3 * i + 1], dz = P[3 * c + 2] - P[3 * i + 2];
    nx += ry * dz - rz * dy; ny += rz * dx - rx * dz; nz += rx * dy - ry * dx;
  }
  const nn = Math.sqrt(nx * nx + ny * ny + nz * nz);
  if (!(nn > 1e-14)) return;
  const ax = nx / nn, ay = ny / nn, az = nz / nn;
  L.fit[2] = ax; L.fit[3] = ay; L.fit[4] = az;
  linkSums(L, i, F, f, offset);
  const angle = Math.atan2(L.fit[1], L.fit[0]);
  const q = sk.q, r0x = q[v], r0y = q[v + 1], r0z = q[v + 2];
  // the world turn as a local increment δ = angle·(Lᵀn̂), R ← R·exp([δ]×)
  sk.composeSpherical(i, angle * (F[f] * ax + F[f + 1] * ay + F[f + 2] * az), angle * (F[f + 4] * ax + F[f + 5] * ay + F[f + 6] * az), angle * (F[f + 8] * ax + F[f + 9] * ay + F[f + 10] * az));
  for (let c = 0; c < 3; c++) {
    const old = c === 0 ? r0x : c === 1 ? r0y : r0z;
    q[v + c] = problem.locked[v + c] ? old : Math.min(Math.max(q[v + c], sk.lower[v + c]), sk.upper[v + c]);
  }
}
