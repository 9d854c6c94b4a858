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
 * frames, 16 numbers a joint in the skeleton's layout; the fit's sums, 16 a joint).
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
 *    moments shifted to its parent's origin: the parallel-axis rule), so the pass is O(n).
 *
 * The two agree with ./fabrik.ts's passes up to rounding (tests/core/fabrik-hinges.test.ts: every
 * iteration, to 1e-9). Allocation: none (module scratch and the workspace's arrays).
 */
import { JointKind, type Skeleton } from '../chain/skeleton';
import { multiplyRigid } from '../math/transform';
import type { IkProblem } from './types';

/** Points closer than this (metres) to a hinge's axis line cannot steer it (./fabrik.ts LEVER_EPSILON). */
const LEVER_EPSILON = 1e-9;
/** How many joints toward the root the forward pass looks for a lever (./fabrik.ts LEVER_SEARCH, two candidates a joint). */
const LEVER_JOINTS = 8;

/** A chain's hinge path, and the flat arrays of its passes. */
export interface HingePath {
  /** the joints taking part, from the effectors' joint to the root */
  joints: Int32Array;
  /** per joint: its axis a and e₁, e₂ with e₁ × e₂ = a, in its own frame (9 numbers: e₁, e₂, a) */
  basis: Float64Array;
  /** per joint: 1 when a is the frame's z, 2 its x, 3 its y (then e₁, e₂ are two of the frame's axes), 0 another axis */
  code: Uint8Array;
  /** per joint: 1 when its origin has no rotation */
  plain: Uint8Array;
  /** the forward pose's link frames (16 per joint, as Skeleton.linkFrame): the fit's reference */
  frames: Float64Array;
  /** the fit's moments per joint, about its reference origin: count, Σa (3), Σb (3), Σa bᵀ (9, row-major); a = x₀ − oᶠ, b = y − oᶠ */
  sums: Float64Array;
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
  const basis = new Float64Array(9 * nJ), code = new Uint8Array(nJ), plain = new Uint8Array(nJ);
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
    const O = sk.origin, o = 16 * j;
    plain[j] = O[o] === 1 && O[o + 1] === 0 && O[o + 2] === 0 && O[o + 4] === 0 && O[o + 5] === 1 && O[o + 6] === 0 && O[o + 8] === 0 && O[o + 9] === 0 && O[o + 10] === 1 ? 1 : 0;
  }
  return { joints: Int32Array.from(path), basis, code, plain, frames: new Float64Array(16 * nJ), sums: new Float64Array(16 * nJ) };
}

// ---------------------------------------------------------------------------------------------------
// Scratch (module level: numbers handed between helpers in typed arrays stay unboxed; ./fabrik.ts)

/** the in-plane axes e₁, e₂ of two frames, in the world (12 numbers: frame A's e₁, e₂, frame B's e₁, e₂) */
const plane = /* @__PURE__ */ new Float64Array(12);
/** a 3×3 rotation (column-major) */
const rot = /* @__PURE__ */ new Float64Array(9);
/** a limited turn's result */
const turnOut = /* @__PURE__ */ new Float64Array(1);

/** plane[at..at+6) ← F's rotation times joint j's e₁ and e₂ (the frame's own axes for a coded hinge). */
function planeAxes(hp: HingePath, j: number, F: Float64Array, f: number, at: number): void {
  const c = hp.code[j];
  if (c !== 0) {
    // z: (x, y); x: (y, z); y: (z, x)
    const u = c === 1 ? f : c === 2 ? f + 4 : f + 8, w = c === 1 ? f + 4 : c === 2 ? f + 8 : f;
    plane[at] = F[u]; plane[at + 1] = F[u + 1]; plane[at + 2] = F[u + 2];
    plane[at + 3] = F[w]; plane[at + 4] = F[w + 1]; plane[at + 5] = F[w + 2];
    return;
  }
  const B = hp.basis, b = 9 * j;
  for (let k = 0; k < 2; k++) {
    const x = B[b + 3 * k], y = B[b + 3 * k + 1], z = B[b + 3 * k + 2], o = at + 3 * k;
    plane[o] = F[f] * x + F[f + 4] * y + F[f + 8] * z;
    plane[o + 1] = F[f + 1] * x + F[f + 5] * y + F[f + 9] * z;
    plane[o + 2] = F[f + 2] * x + F[f + 6] * y + F[f + 10] * z;
  }
}

/**
 * turnOut[0] ← the turn x kept within [a, b] (./fabrik.ts limitTurn): x itself if inside, x ± 2π (the
 * same pose) if that is inside, else the end with the smaller error −(C cos x + S sin x) of the rule
 * whose best turn x is, C = r cos x, S = r sin x.
 */
function limitTurn(x: number, a: number, b: number, r: number): void {
  if (x >= a && x <= b) turnOut[0] = x;
  else if (x - 2 * Math.PI >= a && x - 2 * Math.PI <= b) turnOut[0] = x - 2 * Math.PI;
  else if (x + 2 * Math.PI >= a && x + 2 * Math.PI <= b) turnOut[0] = x + 2 * Math.PI;
  else if (!Number.isFinite(a)) turnOut[0] = b;
  else if (!Number.isFinite(b)) turnOut[0] = a;
  else {
    const C = r * Math.cos(x), S = r * Math.sin(x);
    turnOut[0] = C * Math.cos(a) + S * Math.sin(a) >= C * Math.cos(b) + S * Math.sin(b) ? a : b;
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
  const ex = E[e + 12], ey = E[e + 13], ez = E[e + 14];
  shortestArc(sk, path[0], ex, ey, ez, t[0], t[1], t[2]);
  const j0 = 16 * path[0];
  for (let c = 0; c < 3; c++) {
    for (let r = 0; r < 3; r++) F[j0 + 4 * c + r] = rot[r] * L[j0 + 4 * c] + rot[3 + r] * L[j0 + 4 * c + 1] + rot[6 + r] * L[j0 + 4 * c + 2];
  }
  const lx = L[j0 + 12] - ex, ly = L[j0 + 13] - ey, lz = L[j0 + 14] - ez;
  F[j0 + 12] = rot[0] * lx + rot[3] * ly + rot[6] * lz + t[0];
  F[j0 + 13] = rot[1] * lx + rot[4] * ly + rot[7] * lz + t[1];
  F[j0 + 14] = rot[2] * lx + rot[5] * ly + rot[8] * lz + t[2];
  const pe = 3 * (nJ + effector);
  fwd[pe] = t[0]; fwd[pe + 1] = t[1]; fwd[pe + 2] = t[2];

  for (let n = 0; n < path.length; n++) {
    const j = path[n], f = 16 * j, up = sk.parent[j];
    const ofx = F[f + 12], ofy = F[f + 13], ofz = F[f + 14];
    fwd[3 * j] = ofx; fwd[3 * j + 1] = ofy; fwd[3 * j + 2] = ofz;
    if (up < 0) break; // the root's inner side is the world: the pass ends there, the root displaced
    // cos θ and sin θ of the joint's frame in the forward pose, F·Rot(a, θ): θ = −(its new value)
    let c = 1, s = 0;
    if (sk.kind[j] === JointKind.Revolute) {
      const v = sk.qOffset[j], qv = q[v];
      let turned = false;
      if (!problem.locked[v]) {
        planeAxes(hp, j, J, f, 0); // e₁, e₂ of the joint's frame now
        planeAxes(hp, j, F, f, 6); // and of its link frame in the forward pose
        const ox = J[f + 12], oy = J[f + 13], oz = J[f + 14];
        // the lever: the first point toward the root off the axis line (joints on the path: hinges and fixed)
        let k = up;
        for (let m = 0; m < LEVER_JOINTS && k >= 0; m++, k = sk.parent[k]) {
          const px = J[16 * k + 12], py = J[16 * k + 13], pz = J[16 * k + 14];
          const rx = px - ox, ry = py - oy, rz = pz - oz;
          const w1 = plane[0] * rx + plane[1] * ry + plane[2] * rz, w2 = plane[3] * rx + plane[4] * ry + plane[5] * rz;
          if (!(w1 * w1 + w2 * w2 > LEVER_EPSILON * LEVER_EPSILON)) continue;
          const dx = px - ofx, dy = py - ofy, dz = pz - ofz;
          const d1 = plane[6] * dx + plane[7] * dy + plane[8] * dz, d2 = plane[9] * dx + plane[10] * dy + plane[11] * dz;
          // (its old place on the axis line: no direction to turn toward; ./fabrik.ts turnInner)
          if (!(d1 * d1 + d2 * d2 > LEVER_EPSILON * LEVER_EPSILON)) break;
          // the hinge projection: −θ = atan2(w × d, w·d) in the plane; the inner side's turn φ = q − θ within ±π
          const C = w1 * d1 + w2 * d2, S = w1 * d2 - w2 * d1, r = Math.sqrt(C * C + S * S);
          let phi = qv + Math.atan2(S, C);
          if (phi > Math.PI || phi < -Math.PI) phi -= 2 * Math.PI * Math.round(phi / (2 * Math.PI));
          limitTurn(phi, qv - sk.upper[v], qv - sk.lower[v], r);
          const limited = turnOut[0];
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
    rotateAbout(hp, j, F, f, c, s);
    const O = sk.origin, tx = O[f + 12], ty = O[f + 13], tz = O[f + 14], g = 16 * up;
    if (hp.plain[j]) { for (let m = 0; m < 9; m++) F[g + m + (m / 3 | 0)] = rot[m]; }
    else {
      // rotation rot·R_originᵀ
      for (let col = 0; col < 3; col++) {
        for (let r = 0; r < 3; r++) F[g + 4 * col + r] = rot[r] * O[f + col] + rot[3 + r] * O[f + 4 + col] + rot[6 + r] * O[f + 8 + col];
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
 * the target, moved with the effector onto t, toward its old place (./fabrik.ts turnBall: the lever's
 * r = p − e, its target d = p − t; a lever exactly opposite turns half a turn about an axis normal to it).
 */
function shortestArc(sk: Skeleton, j: number, ex: number, ey: number, ez: number, tx: number, ty: number, tz: number): void {
  rot[0] = 1; rot[1] = 0; rot[2] = 0; rot[3] = 0; rot[4] = 1; rot[5] = 0; rot[6] = 0; rot[7] = 0; rot[8] = 1;
  const L = sk.linkFrame;
  for (let m = 0; m < LEVER_JOINTS && j >= 0; m++, j = sk.parent[j]) {
    const px = L[16 * j + 12], py = L[16 * j + 13], pz = L[16 * j + 14];
    const rx = px - ex, ry = py - ey, rz = pz - ez;
    if (!(rx * rx + ry * ry + rz * rz > LEVER_EPSILON * LEVER_EPSILON)) continue;
    const dx = px - tx, dy = py - ty, dz = pz - tz;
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

/** rot ← F's rotation times Rot(a, θ) in joint j's frame, cos θ = c, sin θ = s (e₁ → c e₁ + s e₂, e₂ → c e₂ − s e₁, a → a). */
function rotateAbout(hp: HingePath, j: number, F: Float64Array, f: number, c: number, s: number): void {
  for (let m = 0; m < 3; m++) { rot[m] = F[f + m]; rot[3 + m] = F[f + 4 + m]; rot[6 + m] = F[f + 8 + m]; }
  if (c === 1 && s === 0) return;
  const code = hp.code[j];
  if (code !== 0) {
    // the two in-plane columns mix: z: (x, y); x: (y, z); y: (z, x)
    const u = code === 1 ? 0 : code === 2 ? 3 : 6, w = code === 1 ? 3 : code === 2 ? 6 : 0;
    for (let m = 0; m < 3; m++) {
      const a = rot[u + m], b = rot[w + m];
      rot[u + m] = c * a + s * b;
      rot[w + m] = c * b - s * a;
    }
    return;
  }
  // R·Rot(a, θ) = c R + (1 − c)(R a) aᵀ + s R [a]×, column by column
  const B = hp.basis, ax = B[9 * j + 6], ay = B[9 * j + 7], az = B[9 * j + 8];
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
 * The fit's moments of each joint on the path about its reference origin oᶠ (the translation of
 * R[16j..]): the points it carries, reference positions X and targets Y (3 per point: joints, then
 * effectors): its children's origins (unless `effectorsOnly`) with their own moments shifted
 * (Σ(a + δ)(b + δ)ᵀ = Σabᵀ + (Σa)δᵀ + δ(Σb)ᵀ + n δδᵀ, δ = o_child − o), and the goals' effectors on it.
 */
export function gatherHingeSums(problem: IkProblem, hp: HingePath, R: Float64Array, X: Float64Array, Y: Float64Array, effectorStart: Int32Array, effectorsOn: Int32Array, effectorsOnly: boolean): void {
  const sk = problem.skeleton, nJ = sk.jointCount, M = hp.sums, path = hp.joints;
  for (let n = 0; n < path.length; n++) {
    const j = path[n], m = 16 * j, f = 16 * j;
    const ox = R[f + 12], oy = R[f + 13], oz = R[f + 14];
    for (let r = 0; r < 16; r++) M[m + r] = 0;
    if (n > 0) {
      // the child on the path, its moments moved to this origin
      const c = path[n - 1], mc = 16 * c, fc = 16 * c;
      const dx = R[fc + 12] - ox, dy = R[fc + 13] - oy, dz = R[fc + 14] - oz, k = M[mc];
      const ax = M[mc + 1], ay = M[mc + 2], az = M[mc + 3], bx = M[mc + 4], by = M[mc + 5], bz = M[mc + 6];
      M[m] = k;
      M[m + 1] = ax + k * dx; M[m + 2] = ay + k * dy; M[m + 3] = az + k * dz;
      M[m + 4] = bx + k * dx; M[m + 5] = by + k * dy; M[m + 6] = bz + k * dz;
      M[m + 7] = M[mc + 7] + ax * dx + dx * bx + k * dx * dx; M[m + 8] = M[mc + 8] + ax * dy + dx * by + k * dx * dy; M[m + 9] = M[mc + 9] + ax * dz + dx * bz + k * dx * dz;
      M[m + 10] = M[mc + 10] + ay * dx + dy * bx + k * dy * dx; M[m + 11] = M[mc + 11] + ay * dy + dy * by + k * dy * dy; M[m + 12] = M[mc + 12] + ay * dz + dy * bz + k * dy * dz;
      M[m + 13] = M[mc + 13] + az * dx + dz * bx + k * dz * dx; M[m + 14] = M[mc + 14] + az * dy + dz * by + k * dz * dy; M[m + 15] = M[mc + 15] + az * dz + dz * bz + k * dz * dz;
      if (!effectorsOnly) addPoint(M, m, X, 3 * c, Y, 3 * c, ox, oy, oz);
    }
    for (let i = effectorStart[j]; i < effectorStart[j + 1]; i++) {
      const p = 3 * (nJ + effectorsOn[i]);
      addPoint(M, m, X, p, Y, p, ox, oy, oz);
    }
  }
}

/** Adds a point (a = X[x..] − o, b = Y[y..] − o) to the moments at M[m..m+16). */
function addPoint(M: Float64Array, m: number, X: Float64Array, x: number, Y: Float64Array, y: number, ox: number, oy: number, oz: number): void {
  const ax = X[x] - ox, ay = X[x + 1] - oy, az = X[x + 2] - oz, bx = Y[y] - ox, by = Y[y + 1] - oy, bz = Y[y + 2] - oz;
  M[m] += 1;
  M[m + 1] += ax; M[m + 2] += ay; M[m + 3] += az;
  M[m + 4] += bx; M[m + 5] += by; M[m + 6] += bz;
  M[m + 7] += ax * bx; M[m + 8] += ax * by; M[m + 9] += ax * bz;
  M[m + 10] += ay * bx; M[m + 11] += ay * by; M[m + 12] += ay * bz;
  M[m + 13] += az * bx; M[m + 14] += az * by; M[m + 15] += az * bz;
}

/**
 * The backward pass from the root outwards: each joint placed from its parent's new frame, each hinge
 * on the path turned to the least-squares fit of its points (the reference link frames R, the moments
 * of gatherHingeSums) within its limits, then placed with its new angle (Skeleton.placeJoint: the
 * frames end exactly forward kinematics of the new q).
 */
export function hingeBackwardPass(problem: IkProblem, hp: HingePath, R: Float64Array, active: Uint8Array): void {
  const sk = problem.skeleton, q = sk.q, L = sk.linkFrame, O = sk.origin, M = hp.sums;
  for (let s = 0; s < sk.jointCount; s++) {
    const j = sk.order[s], v = sk.qOffset[j];
    if (!active[j] || sk.kind[j] !== JointKind.Revolute || problem.locked[v] || !(M[16 * j] > 0)) { sk.placeJoint(j); continue; }
    // the joint's frame now (its parent's new link frame times its origin): its origin o and e₁, e₂ in the world
    const f = 16 * j, up = sk.parent[j];
    let ox: number, oy: number, oz: number;
    if (up < 0) {
      ox = O[f + 12]; oy = O[f + 13]; oz = O[f + 14];
      planeAxes(hp, j, O, f, 6);
    } else {
      const g = 16 * up, tx = O[f + 12], ty = O[f + 13], tz = O[f + 14];
      ox = L[g] * tx + L[g + 4] * ty + L[g + 8] * tz + L[g + 12];
      oy = L[g + 1] * tx + L[g + 5] * ty + L[g + 9] * tz + L[g + 13];
      oz = L[g + 2] * tx + L[g + 6] * ty + L[g + 10] * tz + L[g + 14];
      if (hp.plain[j]) planeAxes(hp, j, L, g, 6);
      else {
        // the rotation L_parent·R_origin into rot's layout (4 numbers a column, as a frame) via the scratch frame
        for (let col = 0; col < 3; col++) {
          for (let r = 0; r < 3; r++) frame[4 * col + r] = L[g + r] * O[f + 4 * col] + L[g + 4 + r] * O[f + 4 * col + 1] + L[g + 8 + r] * O[f + 4 * col + 2];
        }
        planeAxes(hp, j, frame, 0, 6);
      }
    }
    planeAxes(hp, j, R, f, 0); // e₁, e₂ of the reference link frame
    // Σ u dᵀ's in-plane block, u = Rᵀ(x₀ − oᶠ), d = Jᵀ(y − o): Σ(x₀ − oᶠ)(y − o)ᵀ = Σabᵀ + (Σa)δᵀ, δ = oᶠ − o
    const m = 16 * j, dx = R[f + 12] - ox, dy = R[f + 13] - oy, dz = R[f + 14] - oz;
    const wx = M[m + 1], wy = M[m + 2], wz = M[m + 3];
    let C = 0, S = 0;
    for (let k = 0; k < 2; k++) {
      // column k of the joint's plane: M·jₖ = Σabᵀ jₖ + Σa (δ·jₖ)
      const jx = plane[6 + 3 * k], jy = plane[7 + 3 * k], jz = plane[8 + 3 * k], dj = dx * jx + dy * jy + dz * jz;
      const mx = M[m + 7] * jx + M[m + 8] * jy + M[m + 9] * jz + wx * dj;
      const my = M[m + 10] * jx + M[m + 11] * jy + M[m + 12] * jz + wy * dj;
      const mz = M[m + 13] * jx + M[m + 14] * jy + M[m + 15] * jz + wz * dj;
      const u1 = plane[0] * mx + plane[1] * my + plane[2] * mz, u2 = plane[3] * mx + plane[4] * my + plane[5] * mz;
      // C = Σ u₁d₁ + u₂d₂, S = Σ u₁d₂ − u₂d₁
      if (k === 0) { C += u1; S -= u2; } else { C += u2; S += u1; }
    }
    // the best angle θ = atan2(S, C); the turn from the reference value, within ±π, then the limits
    const qv = q[v];
    let turn = Math.atan2(S, C) - qv;
    if (turn > Math.PI || turn < -Math.PI) turn -= 2 * Math.PI * Math.round(turn / (2 * Math.PI));
    limitTurn(turn, sk.lower[v] - qv, sk.upper[v] - qv, Math.sqrt(C * C + S * S));
    q[v] = Math.min(Math.max(qv + turnOut[0], sk.lower[v]), sk.upper[v]);
    sk.placeJoint(j);
  }
  for (let k = 0; k < sk.effectorCount; k++) {
    multiplyRigid(sk.effectorFrame, 16 * k, L, 16 * sk.effectorParent[k], sk.effectorOrigin, 16 * k);
  }
}

/** scratch: a joint's frame now, when its origin has a rotation (rotation only, 4 numbers a column) */
const frame = /* @__PURE__ */ new Float64Array(12);
