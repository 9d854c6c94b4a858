/**
 * The compiled chain: a tree of joints with a flat array of joint variables `q` and preallocated
 * world transforms. `forward()` is the lecture's p = f(θ) ("Forward Kinematics: General problem"),
 * generalised from the two-joint planar chain to any tree of the six joint types.
 *
 * Frames (all 4×4 column-major, three.js layout, see ../math/transform.ts):
 * - `jointFrame[i]`: the world frame of joint i before its own motion = linkFrame[parent] · origin_i;
 *   its axis is `axis[i]` in this frame.
 * - `linkFrame[i]`: the world frame after joint i's motion = jointFrame[i] · M_i(q); children and
 *   effectors hang from it.
 * - `effectorFrame[k]`: linkFrame[parent_k] · origin_k.
 *
 * The motion M_i(q) of each type (variables as documented in ./types.ts):
 *   revolute R(a, θ); prismatic T(d·a); cylindrical R(a, θ)·T(d·a); screw R(a, θ)·T(pitch·θ·a);
 *   planar T(u·e1 + v·e2)·R(a, φ); spherical exp([r]×) with r the rotation vector; fixed I.
 */
import { JOINT_DOF, type ChainDescription, type JointType } from './types';
import { multiplyRigid, setAxisMotion, setFromOrigin, setIdentity, setRotationVector } from '../math/transform';
import { quatFromRotationVector, quatMultiply, quatNormalize, rotationVectorFromQuat } from '../math/quaternion';

/** Numeric codes for joint types, so the hot loops switch on small integers. */
export const JointKind = { Revolute: 0, Prismatic: 1, Cylindrical: 2, Planar: 3, Screw: 4, Spherical: 5, Fixed: 6 } as const;
export type JointKind = (typeof JointKind)[keyof typeof JointKind];

/** Skeleton.forward()'s special case of a revolute joint about its local +x, +y or +z. */
const HINGE_X = 1, HINGE_Y = 2, HINGE_Z = 3;

const KIND: Record<JointType, JointKind> = {
  revolute: JointKind.Revolute,
  prismatic: JointKind.Prismatic,
  cylindrical: JointKind.Cylindrical,
  planar: JointKind.Planar,
  screw: JointKind.Screw,
  spherical: JointKind.Spherical,
  fixed: JointKind.Fixed,
};

/** Whether a variable is an angle (radians) or a length (metres); for display and step clamps. */
export const VariableUnit = { Angle: 0, Length: 1 } as const;
export type VariableUnit = (typeof VariableUnit)[keyof typeof VariableUnit];

export class Skeleton {
  readonly description: ChainDescription;
  readonly name: string;
  readonly jointCount: number;
  readonly effectorCount: number;
  /** total degrees of freedom = length of q */
  readonly dof: number;

  readonly jointNames: string[];
  readonly jointTypes: JointType[];
  readonly kind: Uint8Array;
  /** index of the parent joint, −1 for a root */
  readonly parent: Int32Array;
  /** joints in an order where every parent comes before its children */
  readonly order: Int32Array;
  /** first variable of joint i in q, and its count */
  readonly qOffset: Int32Array;
  readonly jointDof: Int32Array;
  /** for each variable: the joint it belongs to, and its unit */
  readonly variableJoint: Int32Array;
  readonly variableUnit: Uint8Array;
  /** human-readable variable names, e.g. "j1.θ", "planar.u" */
  readonly variableNames: string[];

  /** unit axis of each joint in its own frame (3 per joint) */
  readonly axis: Float64Array;
  /** planar joints' in-plane directions e1, e2 in the joint frame (3 per joint) */
  readonly planeE1: Float64Array;
  readonly planeE2: Float64Array;
  /** screw pitch, metres per radian (0 for other types) */
  readonly pitch: Float64Array;
  /** fixed transform from the parent's moved frame to the joint frame (16 per joint) */
  readonly origin: Float64Array;
  /** limits per variable; −∞/+∞ where unlimited */
  readonly lower: Float64Array;
  readonly upper: Float64Array;

  readonly effectorNames: string[];
  readonly effectorParent: Int32Array;
  readonly effectorOrigin: Float64Array;

  /** the joint variables (radians, metres; spherical: rotation vector), in the chain file's joint order */
  readonly q: Float64Array;
  readonly jointFrame: Float64Array;
  readonly linkFrame: Float64Array;
  readonly effectorFrame: Float64Array;
  /** moves[k * jointCount + i] = 1 when joint i lies on the path from a root to effector k */
  readonly moves: Uint8Array;

  private readonly scratch = new Float64Array(16);
  /** per joint, how forward() computes its frames (see there): HINGE_X/Y/Z for a revolute joint about its local +x, +y, +z, else 0 */
  private readonly hinge: Uint8Array;
  /** per joint: 1 if its origin has no rotation (the identity 3×3, exactly) */
  private readonly plainOrigin: Uint8Array;
  private readonly quatA = new Float64Array(8);

  constructor(chain: ChainDescription) {
    this.description = chain;
    this.name = chain.name;
    const joints = chain.joints;
    const nJ = joints.length;
    this.jointCount = nJ;
    this.effectorCount = chain.effectors.length;
    const index = new Map<string, number>();
    joints.forEach((j, i) => index.set(j.name, i));

    this.jointNames = joints.map((j) => j.name);
    this.jointTypes = joints.map((j) => j.type);
    this.kind = Uint8Array.from(joints, (j) => KIND[j.type]);
    this.parent = Int32Array.from(joints, (j) => (j.parent === null ? -1 : index.get(j.parent) ?? -1));
    this.jointDof = Int32Array.from(joints, (j) => JOINT_DOF[j.type]);
    this.qOffset = new Int32Array(nJ);
    let dof = 0;
    for (let i = 0; i < nJ; i++) { this.qOffset[i] = dof; dof += this.jointDof[i]; }
    this.dof = dof;

    this.order = topologicalOrder(this.parent);

    this.axis = new Float64Array(3 * nJ);
    this.planeE1 = new Float64Array(3 * nJ);
    this.planeE2 = new Float64Array(3 * nJ);
    this.pitch = new Float64Array(nJ);
    this.origin = new Float64Array(16 * nJ);
    this.lower = new Float64Array(dof).fill(-Infinity);
    this.upper = new Float64Array(dof).fill(Infinity);
    this.variableJoint = new Int32Array(dof);
    this.variableUnit = new Uint8Array(dof);
    this.variableNames = [];

    joints.forEach((j, i) => {
      const a = j.axis ?? [0, 0, 1];
      const n = Math.hypot(a[0], a[1], a[2]) || 1;
      const ax = a[0] / n, ay = a[1] / n, az = a[2] / n;
      this.axis[3 * i] = ax; this.axis[3 * i + 1] = ay; this.axis[3 * i + 2] = az;
      // planar in-plane basis: e1 = normalise(x̂ − (x̂·a)a), or from ŷ if a ∥ x̂; e2 = a × e1
      let ex = 1 - ax * ax, ey = -ax * ay, ez = -ax * az;
      if (Math.hypot(ex, ey, ez) < 1e-6) { ex = -ay * ax; ey = 1 - ay * ay; ez = -ay * az; }
      const en = Math.hypot(ex, ey, ez);
      ex /= en; ey /= en; ez /= en;
      this.planeE1.set([ex, ey, ez], 3 * i);
      this.planeE2.set([ay * ez - az * ey, az * ex - ax * ez, ax * ey - ay * ex], 3 * i);
      this.pitch[i] = j.type === 'screw' ? j.pitch ?? 0 : 0;
      setFromOrigin(this.origin, 16 * i, j.origin.xyz, j.origin.rpy);
      const names = variableLabels(j.type);
      for (let k = 0; k < this.jointDof[i]; k++) {
        const v = this.qOffset[i] + k;
        this.variableJoint[v] = i;
        this.variableUnit[v] = names[k].unit;
        this.variableNames.push(`${j.name}.${names[k].name}`);
        const lim = j.limits?.[k];
        if (lim) { this.lower[v] = lim[0]; this.upper[v] = lim[1]; }
      }
    });

    this.effectorNames = chain.effectors.map((e) => e.name);
    this.effectorParent = Int32Array.from(chain.effectors, (e) => index.get(e.parent) ?? 0);
    this.effectorOrigin = new Float64Array(16 * this.effectorCount);
    chain.effectors.forEach((e, k) => setFromOrigin(this.effectorOrigin, 16 * k, e.origin.xyz, e.origin.rpy));

    this.moves = new Uint8Array(this.effectorCount * nJ);
    for (let k = 0; k < this.effectorCount; k++) {
      for (let i = this.effectorParent[k]; i >= 0; i = this.parent[i]) this.moves[k * nJ + i] = 1;
    }

    this.hinge = new Uint8Array(nJ);
    this.plainOrigin = new Uint8Array(nJ);
    for (let i = 0; i < nJ; i++) {
      const x = this.axis[3 * i], y = this.axis[3 * i + 1], z = this.axis[3 * i + 2];
      if (this.kind[i] === JointKind.Revolute) this.hinge[i] = x === 1 && y === 0 && z === 0 ? HINGE_X : x === 0 && y === 1 && z === 0 ? HINGE_Y : x === 0 && y === 0 && z === 1 ? HINGE_Z : 0;
      const O = this.origin, o = 16 * i;
      this.plainOrigin[i] = O[o] === 1 && O[o + 1] === 0 && O[o + 2] === 0 && O[o + 4] === 0 && O[o + 5] === 1 && O[o + 6] === 0
        && O[o + 8] === 0 && O[o + 9] === 0 && O[o + 10] === 1 ? 1 : 0;
    }

    this.q = new Float64Array(dof);
    this.jointFrame = new Float64Array(16 * nJ);
    this.linkFrame = new Float64Array(16 * nJ);
    this.effectorFrame = new Float64Array(16 * this.effectorCount);
    this.forward();
  }

  /** Index of a joint or effector by name, or −1. */
  jointIndex(name: string): number { return this.jointNames.indexOf(name); }
  effectorIndex(name: string): number { return this.effectorNames.indexOf(name); }

  /** Copies joint variables into q (no clamping) and recomputes the frames. */
  setQ(values: ArrayLike<number>): void {
    for (let v = 0; v < this.dof; v++) this.q[v] = values[v];
    this.forward();
  }

  /**
   * Forward kinematics: fills jointFrame, linkFrame and effectorFrame from q. Allocates nothing.
   *
   * For each joint i, parents first (lecture: "Forward Kinematics: General problem"),
   *   jointFrame_i = linkFrame_parent · Origin_i,   linkFrame_i = jointFrame_i · M_i(q),
   * with M_i from `motion` (Rodrigues' formula, transform.ts setAxisMotion) and both products full
   * rigid products (multiplyRigid). Two special cases, common in chains (the snakes, the planar
   * chains, spatial7; Panda's hinges), are written out, with the same result bit for bit as the full
   * products (tests/core/fk.test.ts) at about half the cost:
   * - Origin_i without rotation (rpy 0): the first product only moves the translation, the rotation
   *   is the parent's;
   * - a revolute joint about its local +x, +y or +z: M_i turns two columns of jointFrame_i into each
   *   other (cos, sin) and scales the third by setAxisMotion's diagonal term c + (1 − c) (1 up to
   *   rounding, kept so that the result is the same bit for bit); no translation.
   * The products' terms that are exact zeros are left out (adding +0 changes no sum but −0 + 0, so a
   * zero's sign may differ: −0 and +0 compare equal).
   */
  forward(): void {
    const { q, origin: O, jointFrame: J, linkFrame: L, order, parent, qOffset, hinge, plainOrigin } = this;
    for (let t = 0; t < order.length; t++) {
      const i = order[t], o = 16 * i, p = parent[i];
      if (p < 0) for (let e = 0; e < 16; e++) J[o + e] = O[o + e];
      else if (plainOrigin[i] === 1) {
        // jointFrame = parent's link frame, translated by its rotation times the origin's offset
        const b = 16 * p, tx = O[o + 12], ty = O[o + 13], tz = O[o + 14];
        const r00 = L[b], r10 = L[b + 1], r20 = L[b + 2], r01 = L[b + 4], r11 = L[b + 5], r21 = L[b + 6], r02 = L[b + 8], r12 = L[b + 9], r22 = L[b + 10];
        J[o] = r00; J[o + 1] = r10; J[o + 2] = r20; J[o + 3] = 0;
        J[o + 4] = r01; J[o + 5] = r11; J[o + 6] = r21; J[o + 7] = 0;
        J[o + 8] = r02; J[o + 9] = r12; J[o + 10] = r22; J[o + 11] = 0;
        J[o + 12] = r00 * tx + r01 * ty + r02 * tz + L[b + 12];
        J[o + 13] = r10 * tx + r11 * ty + r12 * tz + L[b + 13];
        J[o + 14] = r20 * tx + r21 * ty + r22 * tz + L[b + 14];
        J[o + 15] = 1;
      } else multiplyRigid(J, o, L, 16 * p, O, o);
      const m = hinge[i];
      if (m === 0) { this.motion(i, q, this.scratch); multiplyRigid(L, o, J, o, this.scratch, 0); continue; }
      // a hinge about local axis k: the other two columns (u, w), in the right-handed order (z: x, y;
      // x: y, z; y: z, x), become u c + w s and w c − u s; column k is scaled by c + (1 − c)
      const angle = q[qOffset[i]], c = Math.cos(angle), s = Math.sin(angle), diagonal = c + (1 - c);
      const x0 = J[o], x1 = J[o + 1], x2 = J[o + 2], y0 = J[o + 4], y1 = J[o + 5], y2 = J[o + 6], z0 = J[o + 8], z1 = J[o + 9], z2 = J[o + 10];
      if (m === HINGE_Z) {
        L[o] = x0 * c + y0 * s; L[o + 1] = x1 * c + y1 * s; L[o + 2] = x2 * c + y2 * s;
        L[o + 4] = x0 * -s + y0 * c; L[o + 5] = x1 * -s + y1 * c; L[o + 6] = x2 * -s + y2 * c;
        L[o + 8] = z0 * diagonal; L[o + 9] = z1 * diagonal; L[o + 10] = z2 * diagonal;
      } else if (m === HINGE_Y) {
        L[o + 8] = z0 * c + x0 * s; L[o + 9] = z1 * c + x1 * s; L[o + 10] = z2 * c + x2 * s;
        L[o] = z0 * -s + x0 * c; L[o + 1] = z1 * -s + x1 * c; L[o + 2] = z2 * -s + x2 * c;
        L[o + 4] = y0 * diagonal; L[o + 5] = y1 * diagonal; L[o + 6] = y2 * diagonal;
      } else {
        L[o + 4] = y0 * c + z0 * s; L[o + 5] = y1 * c + z1 * s; L[o + 6] = y2 * c + z2 * s;
        L[o + 8] = y0 * -s + z0 * c; L[o + 9] = y1 * -s + z1 * c; L[o + 10] = y2 * -s + z2 * c;
        L[o] = x0 * diagonal; L[o + 1] = x1 * diagonal; L[o + 2] = x2 * diagonal;
      }
      L[o + 3] = 0; L[o + 7] = 0; L[o + 11] = 0;
      L[o + 12] = J[o + 12]; L[o + 13] = J[o + 13]; L[o + 14] = J[o + 14]; L[o + 15] = 1;
    }
    for (let k = 0; k < this.effectorCount; k++) {
      multiplyRigid(this.effectorFrame, 16 * k, L, 16 * this.effectorParent[k], this.effectorOrigin, 16 * k);
    }
  }

  /**
   * Joint i's two frames, as forward() computes them: jointFrame from its parent's linkFrame (which
   * must be current) and its origin, then linkFrame from its motion at q. For solvers that set the
   * variables one joint at a time from the root outwards (lecture FABRIK). The same arithmetic as the
   * body of forward()'s loop, written out there again on purpose: forward() calling this method was
   * measured 5–10 % slower and made callers that inline it allocate (32 B a step of the analytic solver);
   * one loop over a range of joints shared by both (tried for issue 13) kept forward()'s speed but made
   * the analytic solver allocate the same 32 B a step (`npm run bench -- --only alloc`).
   */
  placeJoint(i: number): void {
    const { q, origin: O, jointFrame: J, linkFrame: L, parent, qOffset, hinge, plainOrigin } = this;
    const o = 16 * i, p = parent[i];
    if (p < 0) for (let e = 0; e < 16; e++) J[o + e] = O[o + e];
    else if (plainOrigin[i] === 1) {
      // jointFrame = parent's link frame, translated by its rotation times the origin's offset
      const b = 16 * p, tx = O[o + 12], ty = O[o + 13], tz = O[o + 14];
      const r00 = L[b], r10 = L[b + 1], r20 = L[b + 2], r01 = L[b + 4], r11 = L[b + 5], r21 = L[b + 6], r02 = L[b + 8], r12 = L[b + 9], r22 = L[b + 10];
      J[o] = r00; J[o + 1] = r10; J[o + 2] = r20; J[o + 3] = 0;
      J[o + 4] = r01; J[o + 5] = r11; J[o + 6] = r21; J[o + 7] = 0;
      J[o + 8] = r02; J[o + 9] = r12; J[o + 10] = r22; J[o + 11] = 0;
      J[o + 12] = r00 * tx + r01 * ty + r02 * tz + L[b + 12];
      J[o + 13] = r10 * tx + r11 * ty + r12 * tz + L[b + 13];
      J[o + 14] = r20 * tx + r21 * ty + r22 * tz + L[b + 14];
      J[o + 15] = 1;
    } else multiplyRigid(J, o, L, 16 * p, O, o);
    const m = hinge[i];
    if (m === 0) { this.motion(i, q, this.scratch); multiplyRigid(L, o, J, o, this.scratch, 0); return; }
    // a hinge about local axis k: the other two columns (u, w), in the right-handed order (z: x, y;
    // x: y, z; y: z, x), become u c + w s and w c − u s; column k is scaled by c + (1 − c)
    const angle = q[qOffset[i]], c = Math.cos(angle), s = Math.sin(angle), diagonal = c + (1 - c);
    const x0 = J[o], x1 = J[o + 1], x2 = J[o + 2], y0 = J[o + 4], y1 = J[o + 5], y2 = J[o + 6], z0 = J[o + 8], z1 = J[o + 9], z2 = J[o + 10];
    if (m === HINGE_Z) {
      L[o] = x0 * c + y0 * s; L[o + 1] = x1 * c + y1 * s; L[o + 2] = x2 * c + y2 * s;
      L[o + 4] = x0 * -s + y0 * c; L[o + 5] = x1 * -s + y1 * c; L[o + 6] = x2 * -s + y2 * c;
      L[o + 8] = z0 * diagonal; L[o + 9] = z1 * diagonal; L[o + 10] = z2 * diagonal;
    } else if (m === HINGE_Y) {
      L[o + 8] = z0 * c + x0 * s; L[o + 9] = z1 * c + x1 * s; L[o + 10] = z2 * c + x2 * s;
      L[o] = z0 * -s + x0 * c; L[o + 1] = z1 * -s + x1 * c; L[o + 2] = z2 * -s + x2 * c;
      L[o + 4] = y0 * diagonal; L[o + 5] = y1 * diagonal; L[o + 6] = y2 * diagonal;
    } else {
      L[o + 4] = y0 * c + z0 * s; L[o + 5] = y1 * c + z1 * s; L[o + 6] = y2 * c + z2 * s;
      L[o + 8] = y0 * -s + z0 * c; L[o + 9] = y1 * -s + z1 * c; L[o + 10] = y2 * -s + z2 * c;
      L[o] = x0 * diagonal; L[o + 1] = x1 * diagonal; L[o + 2] = x2 * diagonal;
    }
    L[o + 3] = 0; L[o + 7] = 0; L[o + 11] = 0;
    L[o + 12] = J[o + 12]; L[o + 13] = J[o + 13]; L[o + 14] = J[o + 14]; L[o + 15] = 1;
  }

  /** The motion M_i(q) of joint i, written into out[0..16). */
  motion(i: number, q: ArrayLike<number>, out: Float64Array): Float64Array {
    const v = this.qOffset[i];
    const ax = this.axis[3 * i], ay = this.axis[3 * i + 1], az = this.axis[3 * i + 2];
    switch (this.kind[i] as JointKind) {
      case JointKind.Revolute: return setAxisMotion(out, 0, ax, ay, az, q[v], 0);
      case JointKind.Prismatic: return setAxisMotion(out, 0, ax, ay, az, 0, q[v]);
      case JointKind.Cylindrical: return setAxisMotion(out, 0, ax, ay, az, q[v], q[v + 1]);
      case JointKind.Screw: return setAxisMotion(out, 0, ax, ay, az, q[v], this.pitch[i] * q[v]);
      case JointKind.Planar: {
        setAxisMotion(out, 0, ax, ay, az, q[v + 2], 0);
        const e1 = this.planeE1, e2 = this.planeE2, b = 3 * i;
        out[12] = q[v] * e1[b] + q[v + 1] * e2[b];
        out[13] = q[v] * e1[b + 1] + q[v + 1] * e2[b + 1];
        out[14] = q[v] * e1[b + 2] + q[v + 1] * e2[b + 2];
        return out;
      }
      case JointKind.Spherical: return setRotationVector(out, 0, q[v], q[v + 1], q[v + 2]);
      default: return setIdentity(out, 0);
    }
  }

  /**
   * q ← q ⊕ scale·dq: adds a step to the variables. A spherical joint's three entries are a local
   * angular increment δ (radians, in the joint's moved frame): its rotation becomes R·exp([δ]×),
   * composed as quaternions, so there is no gimbal lock. With `clamp`, the result is clamped to the
   * limits. Does not call forward().
   */
  applyDelta(dq: ArrayLike<number>, scale = 1, clamp = true): void {
    const { q } = this;
    for (let i = 0; i < this.jointCount; i++) {
      const v = this.qOffset[i];
      const n = this.jointDof[i];
      if (n === 0) continue;
      if (this.kind[i] === JointKind.Spherical) {
        this.composeSpherical(i, scale * dq[v], scale * dq[v + 1], scale * dq[v + 2]);
      } else {
        for (let k = 0; k < n; k++) q[v + k] += scale * dq[v + k];
      }
    }
    if (clamp) this.clampToLimits();
  }

  /** Spherical joint i: R ← R·exp([δ]×) with δ = (dx, dy, dz) in the joint's moved frame. */
  composeSpherical(i: number, dx: number, dy: number, dz: number): void {
    const v = this.qOffset[i], qa = this.quatA, q = this.q;
    quatFromRotationVector(qa, 0, q[v], q[v + 1], q[v + 2]);
    quatFromRotationVector(qa, 4, dx, dy, dz);
    quatMultiply(qa, 0, qa, 0, qa, 4);
    quatNormalize(qa, 0);
    rotationVectorFromQuat(q, v, qa, 0);
  }

  /** Clamps every variable to its limits; returns true if any moved. Non-finite values become 0 (then clamped). */
  clampToLimits(): boolean {
    let moved = false;
    const { q, lower, upper } = this;
    for (let v = 0; v < this.dof; v++) {
      let x = q[v];
      if (!Number.isFinite(x)) { x = 0; moved = true; }
      if (x < lower[v]) { x = lower[v]; moved = true; } else if (x > upper[v]) { x = upper[v]; moved = true; }
      q[v] = x;
    }
    return moved;
  }

  /** World position of effector k, copied into out at offset o. */
  effectorPosition(k: number, out: Float64Array | number[], o = 0): typeof out {
    const f = this.effectorFrame, b = 16 * k;
    out[o] = f[b + 12]; out[o + 1] = f[b + 13]; out[o + 2] = f[b + 14];
    return out;
  }

  /** Sum of link lengths along the longest root-to-effector path plus prismatic/planar travel: an upper bound on reach. */
  reachUpperBound(k = 0): number {
    let total = Math.hypot(this.effectorOrigin[16 * k + 12], this.effectorOrigin[16 * k + 13], this.effectorOrigin[16 * k + 14]);
    for (let i = this.effectorParent[k]; i >= 0; i = this.parent[i]) {
      const o = 16 * i;
      if (this.parent[i] >= 0) total += Math.hypot(this.origin[o + 12], this.origin[o + 13], this.origin[o + 14]);
      for (let d = 0; d < this.jointDof[i]; d++) {
        const v = this.qOffset[i] + d;
        if (this.variableUnit[v] === VariableUnit.Length) total += Math.max(Math.abs(this.lower[v]), Math.abs(this.upper[v]));
      }
      if (this.kind[i] === JointKind.Screw) total += Math.abs(this.pitch[i]) * Math.max(Math.abs(this.lower[this.qOffset[i]]), Math.abs(this.upper[this.qOffset[i]]));
    }
    return total;
  }
}

function variableLabels(type: JointType): { name: string; unit: VariableUnit }[] {
  const A = VariableUnit.Angle, L = VariableUnit.Length;
  switch (type) {
    case 'revolute': return [{ name: 'θ', unit: A }];
    case 'prismatic': return [{ name: 'd', unit: L }];
    case 'cylindrical': return [{ name: 'θ', unit: A }, { name: 'd', unit: L }];
    case 'screw': return [{ name: 'θ', unit: A }];
    case 'planar': return [{ name: 'u', unit: L }, { name: 'v', unit: L }, { name: 'φ', unit: A }];
    case 'spherical': return [{ name: 'rx', unit: A }, { name: 'ry', unit: A }, { name: 'rz', unit: A }];
    default: return [];
  }
}

/** Parents before children (the chain is validated to be acyclic). */
function topologicalOrder(parent: Int32Array): Int32Array {
  const n = parent.length;
  const children: number[][] = Array.from({ length: n }, () => []);
  const roots: number[] = [];
  for (let i = 0; i < n; i++) (parent[i] < 0 ? roots : children[parent[i]]).push(i);
  const order = new Int32Array(n);
  let count = 0;
  const stack = roots.reverse();
  while (stack.length) {
    const i = stack.pop()!;
    order[count++] = i;
    for (let c = children[i].length - 1; c >= 0; c--) stack.push(children[i][c]);
  }
  return order;
}
