/**
 * The enhanced FABRIK's two passes (./fabrik.ts, steps 1–3) for one chain of hinges, on flat arrays:
 * the rule of ./fabrik.ts, with its arithmetic done in each joint's own frame.
 *
 * It applies where the goals' effectors hang off one path of revolute (and fixed) joints: one goal, or
 * several whose paths never branch (a sub-base, where branches meet, averages their motions, and a ball
 * joint or a slide needs the general code). Every preset but the humanoid and the joint gallery is such
 * a chain: the planar chains, spatial7, the snakes, the real arms.
 *
 * Why a second form of the same passes: ./fabrik.ts carries the inner side's motion as a world-frame
 * rigid transform (3×4) from joint to joint and composes it with every turn, and its backward pass
 * keeps the outer side's motion the same way; in the hinge's own frame the same numbers take a few
 * products of 3-vectors, and the backward pass needs no motion at all, only the frames forward
 * kinematics computes anyway. Everything lives in Float64Arrays of the workspace (the forward pose's
 * frames, 16 numbers a joint in the skeleton's layout; the fit's terms, 8 a joint).
 *
 * 1. Forward pass (tip to root). The forward pose is built as one frame per joint, Fⱼ (rotation and
 *    origin), starting with the effector's link on the target (turned about it by the shortest arc so
 *    that its first lever heads back to its old place; ./fabrik.ts turnBall). At hinge j, with axis a
 *    and two unit vectors e₁, e₂ completing a right-handed basis of its frame (e₁ × e₂ = a):
 *      the lever, the first point toward the root off the hinge's axis line (its parent's origin, or
 *      further where joints coincide), has coordinates w = Jⱼᵀ(p − oⱼ) in the joint's frame now (fixed
 *      to the inner side), and its old place d = Fⱼᵀ(p − oⱼᶠ) in the forward pose's link frame;
 *      the hinge projection: the inner side turns about a only, so the joint's new angle θ puts
 *      Rot(a, −θ)·w on d's direction in the (e₁, e₂) plane, −θ = atan2(w × d, w·d) (the CCD rule
 *      for one point, Lander 1998); as a turn of the inner side, φ = q − θ within ±π, limited as
 *      ./fabrik.ts limitTurn does;
 *    then the joint's frame in the forward pose is Fⱼ·Rot(a, −θ) (two columns mixed by cos θ, sin θ,
 *    which the rule gives without trigonometry: (w·d, w × d)/|…|), and its parent's link frame that
 *    times the inverse of joint j's fixed origin. The forward positions are the frames' origins.
 * 2. The reference pose of the fit is the forward pose itself (it is one configuration of the chain).
 * 3. Backward pass (root to tip): each hinge's frame comes from its parent's new one (forward
 *    kinematics, Skeleton.placeJoint), and the points it carries — joint origins further out and the
 *    goals' effectors, where the forward pass put them — are fitted in the least-squares sense: with
 *    u = Fⱼᵀ(x₀ − oⱼᶠ) a point in the reference link frame and d = Jⱼᵀ(y − oⱼ) its target in the joint's
 *    frame now, the best angle is θ = atan2(Σ u × d, Σ u⊥·d⊥) (the same rule for many points; Kabsch's
 *    fit about one axis). The sums come from per-joint moments about the reference origin,
 *    Σ(x₀ − oᶠ)(y − oᶠ)ᵀ, Σ(x₀ − oᶠ), Σ(y − oᶠ) and the count, gathered from the tip inwards (a child's
 *    moments shifted to its parent's origin: the parallel-axis rule), so the pass is O(n); what the fit
 *    needs of them, with the reference frame's e₁ and e₂, is ready before the backward pass starts.
 *
 * The two agree with ./fabrik.ts's passes up to rounding (tests/core/fabrik-hinges.test.ts: every
 * iteration, to 1e-9). Allocation: none (module scratch and the workspace's arrays).
 */
import { JointKind, type Skeleton } from '../chain/skeleton';
import { multiplyRigid } from '../math/transform';
import type { IkProblem } from './types';

/** Points closer than this (metres) to a pivot, or to a hinge's axis line, cannot steer that joint (both FABRIK passes). */
export const LEVER_EPSILON = 1e-9;
/** How many joints toward the root the forward pass looks for a lever (./fabrik.ts looks at two candidates a joint). */
export const LEVER_JOINTS = 8;

/** A chain's hinge path, and the flat arrays of its passes. */
export interface HingePath {
  /** the joints taking part, from the effectors' joint to the root */
  joints: Int32Array;
  /** per joint: its axis a and e₁, e₂ with e₁ × e₂ = a, in its own frame (9 numbers: e₁, e₂, a) */
  basis: Float64Array;
  /** per joint: 1 when a is the frame's z, 2 its x, 3 its y (then e₁, e₂ are two of the frame's axes), 0 another axis */
  code: Uint8Array;
  /** per coded joint: the offsets (0, 4 or 8) of the frame's columns e₁, e₂, a in a 16-number frame; −1 for another axis */
  columns: Int8Array;
  /** per joint: 1 when its origin has no rotation */
  plain: Uint8Array;
  /** the forward pose's link frames (16 per joint, as Skeleton.linkFrame): the fit's reference */
  frames: Float64Array;
  /** per joint: its e₁ and e₂ turned by its origin's rotation, in its parent's frame (6 numbers: joint frame = parent frame · origin) */
  upBasis: Float64Array;
  /**
   * The fit's terms per joint (8 numbers), from the moments of the points it carries about its reference
   * origin oᶠ (a = x₀ − oᶠ, b = y − oᶠ): Kᵀl₁ and Kᵀl₂ (K = Σ a bᵀ, l₁ and l₂ the reference frame's e₁,
   * e₂ in the world), then l₁·Σa and l₂·Σa; and the count in `count`
   */
  sums: Float64Array;
  count: Float64Array;
}

/**
 * The hinge path of a problem (the joints on its goals' paths, tip first), or null where the passes of
 * ./fabrik.ts are needed: a joint on the path that is not a hinge or fixed, or where branches meet.
 */
export function hingePathOf(problem: IkProblem, active: Uint8Array, childStart: Int32Array, effectorStart: Int32Array): HingePath | null {
  const sk = problem.skeleton, nJ = sk.jointCount;
  const path: number[] = [];
  for (let s = nJ - 1; s >= 0; s--) {
    const j = sk.order[s];
    if (!active[j]) continue;
    const kind = sk.kind[j];
    if (kind !== JointKind.Revolute && kind !== JointKind.Fixed) return null;
    if (childStart[j + 1] - childStart[j] + effectorStart[j + 1] - effectorStart[j] !== 1) return null;
    path.push(j);
  }
  if (path.length === 0) return null;
  // a single path: each joint's one active child is the one before it
  for (let n = 0; n + 1 < path.length; n++) if (sk.parent[path[n]] !== path[n + 1]) return null;
  if (sk.parent[path[path.length - 1]] >= 0) return null;
  const basis = new Float64Array(9 * nJ), code = new Uint8Array(nJ), plain = new Uint8Array(nJ), O = sk.origin;
  for (let j = 0; j < nJ; j++) {
    const ax = sk.axis[3 * j], ay = sk.axis[3 * j + 1], az = sk.axis[3 * j + 2], b = 9 * j;
    code[j] = ax === 0 && ay === 0 && az === 1 ? 1 : ax === 1 && ay === 0 && az === 0 ? 2 : ax === 0 && ay === 1 && az === 0 ? 3 : 0;
    // e₁: the frame's axis least along a, made normal to it; e₂ = a × e₁
    const k = Math.abs(ax) <= Math.abs(ay) && Math.abs(ax) <= Math.abs(az) ? 0 : Math.abs(ay) <= Math.abs(az) ? 1 : 2;
    let x = k === 0 ? 1 : 0, y = k === 1 ? 1 : 0, z = k === 2 ? 1 : 0;
    const along = x * ax + y * ay + z * az;
    x -= along * ax; y -= along * ay; z -= along * az;
    const n = Math.sqrt(x * x + y * y + z * z) || 1;
    x /= n; y /= n; z /= n;
    if (code[j] === 1) { x = 1; y = 0; z = 0; } else if (code[j] === 2) { x = 0; y = 1; z = 0; } else if (code[j] === 3) { x = 0; y = 0; z = 1; }
    basis[b] = x; basis[b + 1] = y; basis[b + 2] = z;
    basis[b + 3] = ay * z - az * y; basis[b + 4] = az * x - ax * z; basis[b + 5] = ax * y - ay * x;
    basis[b + 6] = ax; basis[b + 7] = ay; basis[b + 8] = az;
    const o = 16 * j;
    plain[j] = O[o] === 1 && O[o + 1] === 0 && O[o + 2] === 0 && O[o + 4] === 0 && O[o + 5] === 1 && O[o + 6] === 0 && O[o + 8] === 0 && O[o + 9] === 0 && O[o + 10] === 1 ? 1 : 0;
  }
  const columns = new Int8Array(3 * nJ).fill(-1);
  for (let j = 0; j < nJ; j++) {
    // z: (x, y, z); x: (y, z, x); y: (z, x, y)
    const c = code[j];
    if (c !== 0) { columns[3 * j] = c === 1 ? 0 : c === 2 ? 4 : 8; columns[3 * j + 1] = c === 1 ? 4 : c === 2 ? 8 : 0; columns[3 * j + 2] = c === 1 ? 8 : c === 2 ? 0 : 4; }
  }
  const upBasis = new Float64Array(6 * nJ);
  for (let j = 0; j < nJ; j++) {
    for (let k = 0; k < 2; k++) {
      const x = basis[9 * j + 3 * k], y = basis[9 * j + 3 * k + 1], z = basis[9 * j + 3 * k + 2], f = 16 * j;
      for (let r = 0; r < 3; r++) upBasis[6 * j + 3 * k + r] = O[f + r] * x + O[f + 4 + r] * y + O[f + 8 + r] * z;
    }
  }
  return { joints: Int32Array.from(path), basis, code, columns, plain, upBasis, frames: new Float64Array(16 * nJ), sums: new Float64Array(8 * nJ), count: new Float64Array(nJ) };
}

// ---------------------------------------------------------------------------------------------------
// Scratch (module level; numbers handed to helpers go in typed arrays: a double passed to a function
// the engine does not inline is boxed on the heap, ./fabrik.ts)

/** in-plane axes e₁, e₂ of frames in the world, for hinges about another axis than the frame's own (12 numbers) */
const plane = /* @__PURE__ */ new Float64Array(12);
/** a 3×3 rotation (column-major) */
const rot = /* @__PURE__ */ new Float64Array(9);
/** limitTurn's inputs (the best turn x, the range [a, b], the rule's size r) and its result */
const limits = /* @__PURE__ */ new Float64Array(5);

/** plane[at..at+6) ← F's rotation times joint j's e₁ and e₂. */
function planeAxes(hp: HingePath, j: number, F: Float64Array, f: number, at: number): void {
  const B = hp.basis, b = 9 * j;
  for (let k = 0; k < 2; k++) {
    const x = B[b + 3 * k], y = B[b + 3 * k + 1], z = B[b + 3 * k + 2], o = at + 3 * k;
    plane[o] = F[f] * x + F[f + 4] * y + F[f + 8] * z;
    plane[o + 1] = F[f + 1] * x + F[f + 5] * y + F[f + 9] * z;
    plane[o + 2] = F[f + 2] * x + F[f + 6] * y + F[f + 10] * z;
  }
}

/**
 * limits[4] ← the turn x = limits[0] kept within [a, b] = limits[1..3) (./fabrik.ts limitTurn): x
 * itself if inside, x ± 2π (the same pose) if that is inside, else the end with the smaller error
 * −(C cos x + S sin x) of the rule whose best turn x is, C = r cos x, S = r sin x, r = limits[3].
 */
function limitTurn(): void {
  const x = limits[0], a = limits[1], b = limits[2], r = limits[3];
  if (x >= a && x <= b) limits[4] = x;
  else if (x - 2 * Math.PI >= a && x - 2 * Math.PI <= b) limits[4] = x - 2 * Math.PI;
  else if (x + 2 * Math.PI >= a && x + 2 * Math.PI <= b) limits[4] = x + 2 * Math.PI;
  else if (!Number.isFinite(a)) limits[4] = b;
  else if (!Number.isFinite(b)) limits[4] = a;
  else {
    const C = r * Math.cos(x), S = r * Math.sin(x);
    limits[4] = C * Math.cos(a) + S * Math.sin(a) >= C * Math.cos(b) + S * Math.sin(b) ? a : b;
  }
}

// ---------------------------------------------------------------------------------------------------
// 1. Forward reaching

/**
 * The forward pass: q ← the forward pass's joint values, hp.frames ← the forward pose's link frames,
 * fwd ← its points (joint origins, then effectors; points off the path keep their places).
 */
export function hingeForwardPass(problem: IkProblem, hp: HingePath, effector: number, fwd: Float64Array): void {
  const sk = problem.skeleton, nJ = sk.jointCount, q = sk.q, J = sk.jointFrame, L = sk.linkFrame, F = hp.frames;
  const t = problem.goals[effectorGoal(problem, effector)].position, E = sk.effectorFrame, e = 16 * effector;
  const path = hp.joints;
  if (path.length < sk.jointCount + sk.effectorCount - 1) recordPositions(sk, fwd);
  // the effector's link onto the target, turned about it by the shortest arc so that the first point
  // toward the root off the target heads back to its old place (./fabrik.ts: the paper's first step)
  shortestArc(sk, path[0], E, e, t);
  const ex = E[e + 12], ey = E[e + 13], ez = E[e + 14], j0 = 16 * path[0];
  for (let c = 0; c < 3; c++) {
    for (let r = 0; r < 3; r++) F[j0 + 4 * c + r] = rot[r] * L[j0 + 4 * c] + rot[3 + r] * L[j0 + 4 * c + 1] + rot[6 + r] * L[j0 + 4 * c + 2];
  }
  const lx = L[j0 + 12] - ex, ly = L[j0 + 13] - ey, lz = L[j0 + 14] - ez;
  F[j0 + 12] = rot[0] * lx + rot[3] * ly + rot[6] * lz + t[0];
  F[j0 + 13] = rot[1] * lx + rot[4] * ly + rot[7] * lz + t[1];
  F[j0 + 14] = rot[2] * lx + rot[5] * ly + rot[8] * lz + t[2];
  const pe = 3 * (nJ + effector);
  fwd[pe] = t[0]; fwd[pe + 1] = t[1]; fwd[pe + 2] = t[2];

  // step 3's moments of the points each joint carries (the joint origins further out and the
  // effector, at their forward places, which are also the reference: a = b = x₀ − oᶠ), carried from
  // the tip inwards as the forward pose is built (gatherHingeSums for these points: K = Σ a aᵀ is
  // symmetric); the joint before's count k, Σa and K, and its origin
  let k = 0, ax = 0, ay = 0, az = 0, kxx = 0, kxy = 0, kxz = 0, kyy = 0, kyz = 0, kzz = 0;
  let px = t[0], py = t[1], pz = t[2];
  for (let n = 0; n < path.length; n++) {
    const j = path[n], f = 16 * j, up = sk.parent[j];
    const ofx = F[f + 12], ofy = F[f + 13], ofz = F[f + 14];
    fwd[3 * j] = ofx; fwd[3 * j + 1] = ofy; fwd[3 * j + 2] = ofz;
    // the moments moved to this origin, with the point before (the child's origin, or the effector
    // at the first joint) at δ = p − oᶠ: K + Σa δᵀ + δ Σaᵀ + (k + 1) δδᵀ, Σa + (k + 1) δ
    const dx = px - ofx, dy = py - ofy, dz = pz - ofz, k1 = k + 1;
    kxx += 2 * ax * dx + k1 * dx * dx; kxy += ax * dy + dx * ay + k1 * dx * dy; kxz += ax * dz + dx * az + k1 * dx * dz;
    kyy += 2 * ay * dy + k1 * dy * dy; kyz += ay * dz + dy * az + k1 * dy * dz; kzz += 2 * az * dz + k1 * dz * dz;
    ax += k1 * dx; ay += k1 * dy; az += k1 * dz; k = k1;
    px = ofx; py = ofy; pz = ofz;
    moments[0] = k; moments[1] = ax; moments[2] = ay; moments[3] = az;
    moments[4] = kxx; moments[5] = kxy; moments[6] = kxz; moments[7] = kxy; moments[8] = kyy; moments[9] = kyz; moments[10] = kxz; moments[11] = kyz; moments[12] = kzz;
    hingeTerms(hp, j, F, f);
    if (up < 0) break; // the root's inner side is the world: the pass ends there, the root displaced
    // cos θ and sin θ of the joint's frame in the forward pose, F·Rot(a, θ): θ = −(its new value)
    let c = 1, s = 0;
    const cu = hp.columns[3 * j];
    if (sk.kind[j] === JointKind.Revolute) {
      const v = sk.qOffset[j], qv = q[v];
      let turned = false;
      if (!problem.locked[v]) {
        // e₁, e₂ of the joint's frame now (A at a1, a2) and of its link frame in the forward pose (B at b1, b2):
        // the frames' own columns for a hinge about one of them, else turned into plane
        let A = J, a1 = f + cu, a2 = f + hp.columns[3 * j + 1], B = F, b1 = a1, b2 = a2;
        if (cu < 0) { planeAxes(hp, j, J, f, 0); planeAxes(hp, j, F, f, 6); A = plane; a1 = 0; a2 = 3; B = plane; b1 = 6; b2 = 9; }
        const ox = J[f + 12], oy = J[f + 13], oz = J[f + 14];
        // the lever: the first point toward the root off the axis line (joints on the path: hinges and fixed)
        let k = up;
        for (let m = 0; m < LEVER_JOINTS && k >= 0; m++, k = sk.parent[k]) {
          const px = J[16 * k + 12], py = J[16 * k + 13], pz = J[16 * k + 14];
          const rx = px - ox, ry = py - oy, rz = pz - oz;
          const w1 = A[a1] * rx + A[a1 + 1] * ry + A[a1 + 2] * rz, w2 = A[a2] * rx + A[a2 + 1] * ry + A[a2 + 2] * rz;
          if (!(w1 * w1 + w2 * w2 > LEVER_EPSILON * LEVER_EPSILON)) continue;
          const dx = px - ofx, dy = py - ofy, dz = pz - ofz;
          const d1 = B[b1] * dx + B[b1 + 1] * dy + B[b1 + 2] * dz, d2 = B[b2] * dx + B[b2 + 1] * dy + B[b2 + 2] * dz;
          // (its old place on the axis line: no direction to turn toward; ./fabrik.ts turnInner)
          if (!(d1 * d1 + d2 * d2 > LEVER_EPSILON * LEVER_EPSILON)) break;
          // the hinge projection: −θ = atan2(w × d, w·d) in the plane; the inner side's turn φ = q − θ within ±π
          const C = w1 * d1 + w2 * d2, S = w1 * d2 - w2 * d1, r = Math.sqrt(C * C + S * S);
          let phi = qv + Math.atan2(S, C);
          if (phi > Math.PI || phi < -Math.PI) phi -= 2 * Math.PI * Math.round(phi / (2 * Math.PI));
          // the variable becomes q − φ: φ within [q − upper, q − lower]
          let limited = phi;
          if (phi < qv - sk.upper[v] || phi > qv - sk.lower[v]) {
            limits[0] = phi; limits[1] = qv - sk.upper[v]; limits[2] = qv - sk.lower[v]; limits[3] = r;
            limitTurn();
            limited = limits[4];
          }
          if (limited === 0) break;
          q[v] = Math.min(Math.max(qv - limited, sk.lower[v]), sk.upper[v]);
          if (limited === phi && r > 0) { c = C / r; s = S / r; } else { c = Math.cos(q[v]); s = -Math.sin(q[v]); }
          turned = true;
          break;
        }
      }
      if (!turned) { c = Math.cos(qv); s = -Math.sin(qv); }
    }
    // the parent's link frame in the forward pose: F_j·Rot(a, θ)·origin_j⁻¹
    const O = sk.origin, tx = O[f + 12], ty = O[f + 13], tz = O[f + 14], g = 16 * up;
    if (cu >= 0 && hp.plain[j]) {
      // the two in-plane columns mix (e₁ → c e₁ + s e₂, e₂ → c e₂ − s e₁), the axis stays
      const cw = hp.columns[3 * j + 1], ca = hp.columns[3 * j + 2];
      for (let m = 0; m < 3; m++) {
        const a = F[f + cu + m], b = F[f + cw + m];
        F[g + cu + m] = c * a + s * b;
        F[g + cw + m] = c * b - s * a;
        F[g + ca + m] = F[f + ca + m];
      }
    } else {
      rot[0] = c; rot[1] = s;
      rotateAbout(hp, j, F, f);
      if (hp.plain[j]) { for (let m = 0; m < 9; m++) F[g + m + (m / 3 | 0)] = rot[m]; }
      else {
        // rotation rot·R_originᵀ
        for (let col = 0; col < 3; col++) {
          for (let r = 0; r < 3; r++) F[g + 4 * col + r] = rot[r] * O[f + col] + rot[3 + r] * O[f + 4 + col] + rot[6 + r] * O[f + 8 + col];
        }
      }
    }
    F[g + 12] = ofx - (F[g] * tx + F[g + 4] * ty + F[g + 8] * tz);
    F[g + 13] = ofy - (F[g + 1] * tx + F[g + 5] * ty + F[g + 9] * tz);
    F[g + 14] = ofz - (F[g + 2] * tx + F[g + 6] * ty + F[g + 10] * tz);
  }
}

function effectorGoal(problem: IkProblem, effector: number): number {
  let g = -1;
  for (let k = 0; k < problem.goals.length; k++) if (problem.goals[k].effector === effector) g = k;
  return g;
}

/**
 * rot ← the shortest-arc rotation (about the target t) turning the first point toward the root off
 * the effector (E[e + 12..]), moved with it onto t, toward its old place (./fabrik.ts turnBall: the
 * lever's r = p − e, its target d = p − t; a lever exactly opposite turns half a turn about an axis
 * normal to it).
 */
function shortestArc(sk: Skeleton, j: number, E: Float64Array, e: number, t: Float64Array): void {
  rot[0] = 1; rot[1] = 0; rot[2] = 0; rot[3] = 0; rot[4] = 1; rot[5] = 0; rot[6] = 0; rot[7] = 0; rot[8] = 1;
  const L = sk.linkFrame;
  for (let m = 0; m < LEVER_JOINTS && j >= 0; m++, j = sk.parent[j]) {
    const px = L[16 * j + 12], py = L[16 * j + 13], pz = L[16 * j + 14];
    const rx = px - E[e + 12], ry = py - E[e + 13], rz = pz - E[e + 14];
    if (!(rx * rx + ry * ry + rz * rz > LEVER_EPSILON * LEVER_EPSILON)) continue;
    const dx = px - t[0], dy = py - t[1], dz = pz - t[2];
    if (!(dx * dx + dy * dy + dz * dz > LEVER_EPSILON * LEVER_EPSILON)) return; // (its old place on the target: no turn)
    let nx = ry * dz - rz * dy, ny = rz * dx - rx * dz, nz = rx * dy - ry * dx;
    let nn = Math.sqrt(nx * nx + ny * ny + nz * nz);
    const dot = rx * dx + ry * dy + rz * dz;
    if (!(nn > 1e-300)) {
      if (!(dot < 0)) return;
      nx = 0; ny = rz; nz = -ry;
      if (ny * ny + nz * nz < 1e-18 * (rx * rx + ry * ry + rz * rz)) { nx = -rz; ny = 0; nz = rx; }
      nn = Math.sqrt(nx * nx + ny * ny + nz * nz);
      if (!(nn > 0)) return;
    }
    const angle = Math.atan2(nn, dot) || (dot < 0 ? Math.PI : 0);
    const x = nx / nn, y = ny / nn, z = nz / nn, c = Math.cos(angle), s = Math.sin(angle), k = 1 - c;
    // Rodrigues' formula, column-major
    rot[0] = c + x * x * k; rot[1] = y * x * k + z * s; rot[2] = z * x * k - y * s;
    rot[3] = x * y * k - z * s; rot[4] = c + y * y * k; rot[5] = z * y * k + x * s;
    rot[6] = x * z * k + y * s; rot[7] = y * z * k - x * s; rot[8] = c + z * z * k;
    return;
  }
}

/**
 * rot ← F's rotation times Rot(a, θ) in joint j's frame, cos θ = rot[0], sin θ = rot[1] on entry:
 * R·Rot(a, θ) = c R + (1 − c)(R a) aᵀ + s R [a]× (Rodrigues), column by column.
 */
function rotateAbout(hp: HingePath, j: number, F: Float64Array, f: number): void {
  const c = rot[0], s = rot[1], B = hp.basis, ax = B[9 * j + 6], ay = B[9 * j + 7], az = B[9 * j + 8];
  const Rax = F[f] * ax + F[f + 4] * ay + F[f + 8] * az, Ray = F[f + 1] * ax + F[f + 5] * ay + F[f + 9] * az, Raz = F[f + 2] * ax + F[f + 6] * ay + F[f + 10] * az;
  for (let col = 0; col < 3; col++) {
    // a × ê_col
    const cx = col === 0 ? 0 : col === 1 ? -az : ay, cy = col === 0 ? az : col === 1 ? 0 : -ax, cz = col === 0 ? -ay : col === 1 ? ax : 0;
    const acol = col === 0 ? ax : col === 1 ? ay : az;
    for (let m = 0; m < 3; m++) {
      rot[3 * col + m] = c * F[f + 4 * col + m] + (1 - c) * (m === 0 ? Rax : m === 1 ? Ray : Raz) * acol + s * (F[f + m] * cx + F[f + 4 + m] * cy + F[f + 8 + m] * cz);
    }
  }
}

/** Joint origins (jointFrame translations), then effector positions, 3 numbers each. */
function recordPositions(sk: Skeleton, out: Float64Array): void {
  for (let i = 0; i < sk.jointCount; i++) for (let r = 0; r < 3; r++) out[3 * i + r] = sk.jointFrame[16 * i + 12 + r];
  for (let k = 0; k < sk.effectorCount; k++) for (let r = 0; r < 3; r++) out[3 * (sk.jointCount + k) + r] = sk.effectorFrame[16 * k + 12 + r];
}

// ---------------------------------------------------------------------------------------------------
// 3. Backward reaching

/**
 * The fit's terms of each joint on the path (hp.sums, hp.count), from the points it carries: their
 * reference positions X and targets Y (3 per point: joints, then effectors), the reference link frames
 * R: its child's origin on the path (unless `effectorsOnly`) and the goals' effectors on it, with
 * everything its child carries. The moments about the joint's reference origin o (a = x₀ − o,
 * b = y − o): count k, Σa, Σb, K = Σ a bᵀ, carried from the tip inwards, the child's shifted to o by
 * δ = o_child − o (Σ(a + δ)(b + δ)ᵀ = K + (Σa)δᵀ + δ(Σb)ᵀ + k δδᵀ); then what the fit needs of them.
 */
export function gatherHingeSums(problem: IkProblem, hp: HingePath, R: Float64Array, X: Float64Array, Y: Float64Array, effectorStart: Int32Array, effectorsOn: Int32Array, effectorsOnly: boolean): void {
  const nJ = problem.skeleton.jointCount, path = hp.joints;
  // the moments of the joint before (its origin px, py, pz)
  let k = 0, ax = 0, ay = 0, az = 0, bx = 0, by = 0, bz = 0;
  let kxx = 0, kxy = 0, kxz = 0, kyx = 0, kyy = 0, kyz = 0, kzx = 0, kzy = 0, kzz = 0;
  let px = 0, py = 0, pz = 0;
  for (let n = 0; n < path.length; n++) {
    const j = path[n], f = 16 * j;
    const ox = R[f + 12], oy = R[f + 13], oz = R[f + 14];
    // the child's moments moved to this origin (none at the effector's joint)
    const dx = px - ox, dy = py - oy, dz = pz - oz;
    kxx += ax * dx + dx * bx + k * dx * dx; kxy += ax * dy + dx * by + k * dx * dy; kxz += ax * dz + dx * bz + k * dx * dz;
    kyx += ay * dx + dy * bx + k * dy * dx; kyy += ay * dy + dy * by + k * dy * dy; kyz += ay * dz + dy * bz + k * dy * dz;
    kzx += az * dx + dz * bx + k * dz * dx; kzy += az * dy + dz * by + k * dz * dy; kzz += az * dz + dz * bz + k * dz * dz;
    ax += k * dx; ay += k * dy; az += k * dz; bx += k * dx; by += k * dy; bz += k * dz;
    // the points: the child's origin, the goals' effectors on this joint
    const first = n > 0 && !effectorsOnly ? -1 : 0;
    for (let i = effectorStart[j] + first; i < effectorStart[j + 1]; i++) {
      const p = i < effectorStart[j] ? 3 * path[n - 1] : 3 * (nJ + effectorsOn[i]);
      const ux = X[p] - ox, uy = X[p + 1] - oy, uz = X[p + 2] - oz, vx = Y[p] - ox, vy = Y[p + 1] - oy, vz = Y[p + 2] - oz;
      k++;
      ax += ux; ay += uy; az += uz; bx += vx; by += vy; bz += vz;
      kxx += ux * vx; kxy += ux * vy; kxz += ux * vz; kyx += uy * vx; kyy += uy * vy; kyz += uy * vz; kzx += uz * vx; kzy += uz * vy; kzz += uz * vz;
    }
    moments[0] = k; moments[1] = ax; moments[2] = ay; moments[3] = az;
    moments[4] = kxx; moments[5] = kxy; moments[6] = kxz; moments[7] = kyx; moments[8] = kyy; moments[9] = kyz; moments[10] = kzx; moments[11] = kzy; moments[12] = kzz;
    hingeTerms(hp, j, R, f);
    px = ox; py = oy; pz = oz;
  }
}

/** a joint's moments for hingeTerms: count k, Σa (3), K = Σ a bᵀ (9, row-major) */
const moments = /* @__PURE__ */ new Float64Array(13);

/**
 * hp.sums, hp.count ← joint j's fit terms from its moments (in `moments`) and its reference frame
 * R[f..]: Kᵀl₁, Kᵀl₂, l₁·Σa, l₂·Σa, with l₁, l₂ the frame's e₁, e₂ in the world.
 */
function hingeTerms(hp: HingePath, j: number, R: Float64Array, f: number): void {
  const cu = hp.columns[3 * j], T = hp.sums, t = 8 * j, M = moments;
  let A = R, l1 = f + cu, l2 = f + hp.columns[3 * j + 1];
  if (cu < 0) { planeAxes(hp, j, R, f, 0); A = plane; l1 = 0; l2 = 3; }
  for (let h = 0; h < 2; h++) {
    const l = h === 0 ? l1 : l2, x = A[l], y = A[l + 1], z = A[l + 2];
    T[t + 3 * h] = M[4] * x + M[7] * y + M[10] * z;
    T[t + 3 * h + 1] = M[5] * x + M[8] * y + M[11] * z;
    T[t + 3 * h + 2] = M[6] * x + M[9] * y + M[12] * z;
    T[t + 6 + h] = x * M[1] + y * M[2] + z * M[3];
  }
  hp.count[j] = M[0];
}

/**
 * The backward pass from the root outwards: each joint placed from its parent's new frame, each hinge
 * on the path turned to the least-squares fit of its points (the reference link frames R, the terms
 * of gatherHingeSums) within its limits, then placed with its new angle (Skeleton.placeJoint: the
 * frames end exactly forward kinematics of the new q).
 */
export function hingeBackwardPass(problem: IkProblem, hp: HingePath, R: Float64Array, active: Uint8Array): void {
  const sk = problem.skeleton, q = sk.q, L = sk.linkFrame, O = sk.origin, T = hp.sums;
  for (let s = 0; s < sk.jointCount; s++) {
    const j = sk.order[s], v = sk.qOffset[j];
    if (!active[j] || sk.kind[j] !== JointKind.Revolute || problem.locked[v] || !(hp.count[j] > 0)) { sk.placeJoint(j); continue; }
    // the joint's frame now (its parent's new link frame times its origin): its origin o and e₁, e₂
    // in the world (A at j1, j2: the parent frame's own columns for a hinge about one of them, else turned into plane)
    const f = 16 * j, up = sk.parent[j], g = 16 * up, tx = O[f + 12], ty = O[f + 13], tz = O[f + 14];
    let A = L, j1 = g + hp.columns[3 * j], j2 = g + hp.columns[3 * j + 1];
    let ox = tx, oy = ty, oz = tz;
    if (up >= 0) {
      ox = L[g] * tx + L[g + 4] * ty + L[g + 8] * tz + L[g + 12];
      oy = L[g + 1] * tx + L[g + 5] * ty + L[g + 9] * tz + L[g + 13];
      oz = L[g + 2] * tx + L[g + 6] * ty + L[g + 10] * tz + L[g + 14];
    }
    if (up < 0 || !hp.plain[j] || hp.columns[3 * j] < 0) {
      const U = hp.upBasis, b = 6 * j;
      for (let k = 0; k < 6; k++) {
        const r = k % 3, c = b + k - r;
        plane[k] = up < 0 ? U[b + k] : L[g + r] * U[c] + L[g + 4 + r] * U[c + 1] + L[g + 8 + r] * U[c + 2];
      }
      A = plane; j1 = 0; j2 = 3;
    }
    // Σ u dᵀ's in-plane block, u = Rᵀ(x₀ − oᶠ), d = Jᵀ(y − o): lᵢᵀ(K + Σa δᵀ)jₖ = (Kᵀlᵢ)·jₖ + (lᵢ·Σa)(δ·jₖ), δ = oᶠ − o
    const t = 8 * j, dx = R[f + 12] - ox, dy = R[f + 13] - oy, dz = R[f + 14] - oz;
    const e1 = dx * A[j1] + dy * A[j1 + 1] + dz * A[j1 + 2], e2 = dx * A[j2] + dy * A[j2 + 1] + dz * A[j2 + 2];
    const m11 = T[t] * A[j1] + T[t + 1] * A[j1 + 1] + T[t + 2] * A[j1 + 2] + T[t + 6] * e1;
    const m12 = T[t] * A[j2] + T[t + 1] * A[j2 + 1] + T[t + 2] * A[j2 + 2] + T[t + 6] * e2;
    const m21 = T[t + 3] * A[j1] + T[t + 4] * A[j1 + 1] + T[t + 5] * A[j1 + 2] + T[t + 7] * e1;
    const m22 = T[t + 3] * A[j2] + T[t + 4] * A[j2 + 1] + T[t + 5] * A[j2 + 2] + T[t + 7] * e2;
    // C = Σ u₁d₁ + u₂d₂, S = Σ u₁d₂ − u₂d₁; the best angle θ = atan2(S, C); the turn from the
    // reference value, within ±π, then the limits
    const C = m11 + m22, S = m12 - m21, qv = q[v];
    let turn = Math.atan2(S, C) - qv;
    if (turn > Math.PI || turn < -Math.PI) turn -= 2 * Math.PI * Math.round(turn / (2 * Math.PI));
    if (turn < sk.lower[v] - qv || turn > sk.upper[v] - qv) {
      limits[0] = turn; limits[1] = sk.lower[v] - qv; limits[2] = sk.upper[v] - qv; limits[3] = Math.sqrt(C * C + S * S);
      limitTurn();
      turn = limits[4];
    }
    q[v] = Math.min(Math.max(qv + turn, sk.lower[v]), sk.upper[v]);
    sk.placeJoint(j);
  }
  for (let k = 0; k < sk.effectorCount; k++) {
    multiplyRigid(sk.effectorFrame, 16 * k, L, 16 * sk.effectorParent[k], sk.effectorOrigin, 16 * k);
  }
}
