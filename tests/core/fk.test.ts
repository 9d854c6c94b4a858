/**
 * Forward kinematics against independent implementations: a three.js Object3D hierarchy built from
 * the same description, the published Denavit–Hartenberg tables of real arms, and the lecture's
 * two-joint formulas.
 */
import { describe, expect, it } from 'vitest';
import fc from 'fast-check';
import { Euler, Matrix4, Object3D, Quaternion, Vector3 } from 'three';
import { Skeleton } from '../../src/core/chain/skeleton';
import { multiplyRigid } from '../../src/core/math/transform';
import type { ChainDescription } from '../../src/core/chain/types';
import { arbChain, arbQ, loadChain } from '../helpers/chains';

/** Builds the chain as three.js objects: per joint, a fixed "origin" node and a "motion" node below it. */
function threeFk(chain: ChainDescription, q: number[]): { effectors: Matrix4[]; joints: Matrix4[] } {
  const root = new Object3D();
  const motion = new Map<string, Object3D>();
  let v = 0;
  const pending = [...chain.joints];
  const varStart = new Map<string, number>();
  for (const j of chain.joints) { varStart.set(j.name, v); v += { revolute: 1, prismatic: 1, cylindrical: 2, planar: 3, screw: 1, spherical: 3, fixed: 0 }[j.type]; }
  while (pending.length) {
    const idx = pending.findIndex((j) => j.parent === null || motion.has(j.parent));
    const j = pending.splice(idx, 1)[0];
    const o = new Object3D();
    o.position.fromArray(j.origin.xyz);
    o.setRotationFromEuler(new Euler(j.origin.rpy[0], j.origin.rpy[1], j.origin.rpy[2], 'ZYX'));
    (j.parent === null ? root : motion.get(j.parent)!).add(o);
    const m = new Object3D();
    o.add(m);
    const a = new Vector3().fromArray(j.axis).normalize();
    const s = varStart.get(j.name)!;
    switch (j.type) {
      case 'revolute': m.quaternion.setFromAxisAngle(a, q[s]); break;
      case 'prismatic': m.position.copy(a).multiplyScalar(q[s]); break;
      case 'cylindrical': m.quaternion.setFromAxisAngle(a, q[s]); m.position.copy(a).multiplyScalar(q[s + 1]); break;
      case 'screw': m.quaternion.setFromAxisAngle(a, q[s]); m.position.copy(a).multiplyScalar((j.pitch ?? 0) * q[s]); break;
      case 'planar': {
        // e1 from x̂ (or ŷ) projected on the plane normal to a, e2 = a × e1
        // the format's rule: x̂ projected onto the plane, unless that projection is shorter than 1e-6 (then ŷ)
        const px = new Vector3(1, 0, 0).sub(a.clone().multiplyScalar(a.x));
        const ref = px.length() < 1e-6 ? new Vector3(0, 1, 0) : new Vector3(1, 0, 0);
        const e1 = ref.clone().sub(a.clone().multiplyScalar(ref.dot(a))).normalize();
        const e2 = new Vector3().crossVectors(a, e1);
        m.position.copy(e1).multiplyScalar(q[s]).addScaledVector(e2, q[s + 1]);
        m.quaternion.setFromAxisAngle(a, q[s + 2]);
        break;
      }
      case 'spherical': {
        const r = new Vector3(q[s], q[s + 1], q[s + 2]);
        const angle = r.length();
        if (angle > 0) m.quaternion.setFromAxisAngle(r.normalize(), angle); else m.quaternion.copy(new Quaternion());
        break;
      }
      default: break;
    }
    motion.set(j.name, m);
  }
  const effs = chain.effectors.map((e) => {
    const o = new Object3D();
    o.position.fromArray(e.origin.xyz);
    o.setRotationFromEuler(new Euler(e.origin.rpy[0], e.origin.rpy[1], e.origin.rpy[2], 'ZYX'));
    motion.get(e.parent)!.add(o);
    return o;
  });
  root.updateMatrixWorld(true);
  return { effectors: effs.map((o) => o.matrixWorld), joints: chain.joints.map((j) => motion.get(j.name)!.matrixWorld) };
}

function expectClose(a: ArrayLike<number>, aOff: number, b: ArrayLike<number>, tol: number) {
  for (let i = 0; i < 16; i++) expect(Math.abs(a[aOff + i] - b[i])).toBeLessThan(tol);
}

describe('forward kinematics equals a three.js Object3D hierarchy', () => {
  it('on random trees of every joint type, to 1e-9', () => {
    fc.assert(
      fc.property(arbChain({ maxJoints: 10 }).chain((c) => fc.tuple(fc.constant(c), arbQ(new Skeleton(c).dof))), ([chain, q]) => {
        const sk = new Skeleton(chain);
        sk.setQ(q);
        const ref = threeFk(chain, q);
        ref.joints.forEach((m, i) => expectClose(sk.linkFrame, 16 * i, m.elements, 1e-9));
        ref.effectors.forEach((m, k) => expectClose(sk.effectorFrame, 16 * k, m.elements, 1e-9));
      }),
      { numRuns: Number(process.env.FK_RUNS ?? 300) },
    );
  });

  it('on the joint gallery (one joint of each type)', () => {
    const chain = loadChain('joint-gallery');
    const sk = new Skeleton(chain);
    const q = [0.3, 0.2, -0.4, 0.1, 1.1, 0.1, -0.2, 0.7, 0.3, -0.5, 0.9];
    expect(sk.dof).toBe(q.length);
    sk.setQ(q);
    expectClose(sk.effectorFrame, 0, threeFk(chain, q).effectors[0].elements, 1e-12);
  });
});

/** Standard DH: T = Rz(θ)·Tz(d)·Tx(a)·Rx(α). Modified (Craig): T = Rx(α)·Tx(a)·Rz(θ)·Tz(d). */
function dh(theta: number, d: number, a: number, alpha: number, modified: boolean): Matrix4 {
  const rz = new Matrix4().makeRotationZ(theta), tz = new Matrix4().makeTranslation(0, 0, d);
  const tx = new Matrix4().makeTranslation(a, 0, 0), rx = new Matrix4().makeRotationX(alpha);
  return modified ? rx.multiply(tx).multiply(rz).multiply(tz) : rz.multiply(tz).multiply(tx).multiply(rx);
}

function dhChain(table: number[][], q: number[], modified: boolean, tool = new Matrix4()): Matrix4 {
  const t = new Matrix4();
  table.forEach(([d, a, alpha], i) => t.multiply(dh(q[i], d, a, alpha, modified)));
  return t.multiply(tool);
}

const PI2 = Math.PI / 2;
// Corke, Robotics Toolbox for Python: Puma560 (standard DH, d1 = 0.67183 m) rows [d, a, α]
const PUMA = [[0.67183, 0, PI2], [0, 0.4318, 0], [0.15005, 0.0203, -PI2], [0.4318, 0, PI2], [0, 0, -PI2], [0, 0, 0]];
// Universal Robots' published UR5 DH parameters (standard DH) [d, a, α]
const UR5 = [[0.089459, 0, PI2], [0, -0.425, 0], [0, -0.39225, 0], [0.10915, 0, PI2], [0.09465, 0, -PI2], [0.0823, 0, 0]];
// Franka Emika's Panda (modified DH, rows [d, a_{i-1}, α_{i-1}]) plus the 0.107 m flange and the RTB tool Tz(0.103)·Rz(−π/4)
const PANDA = [[0.333, 0, 0], [0, 0, -PI2], [0.316, 0, PI2], [0, 0.0825, PI2], [0.384, -0.0825, -PI2], [0, 0, PI2], [0, 0.088, PI2]];
const PANDA_TOOL = new Matrix4().makeTranslation(0, 0, 0.107).multiply(new Matrix4().makeTranslation(0, 0, 0.103)).multiply(new Matrix4().makeRotationZ(-Math.PI / 4));

describe('forward kinematics of real arms equals their published DH models', () => {
  const cases: [string, number[][], boolean, Matrix4?][] = [['puma560', PUMA, false], ['ur5', UR5, false], ['panda', PANDA, true, PANDA_TOOL]];
  for (const [name, table, modified, tool] of cases) {
    it(`${name} at random configurations, to 1e-9`, () => {
      const sk = new Skeleton(loadChain(name));
      fc.assert(fc.property(arbQ(sk.dof), (q) => {
        sk.setQ(q);
        expectClose(sk.effectorFrame, 0, dhChain(table, q, modified, tool).elements, 1e-9);
      }), { numRuns: 200 });
    });
  }

  it('UR5 at its zero pose is at the textbook (a2+a3, −(d4+d6), d1−d5)', () => {
    const sk = new Skeleton(loadChain('ur5'));
    sk.setQ([0, 0, 0, 0, 0, 0]);
    expect(sk.effectorPosition(0, [0, 0, 0])).toEqual([expect.closeTo(-0.81725, 12), expect.closeTo(-0.19145, 12), expect.closeTo(0.089459 - 0.09465, 12)]);
  });

  it('Puma 560 at its zero pose, worked by hand from the DH table', () => {
    const sk = new Skeleton(loadChain('puma560'));
    sk.setQ([0, 0, 0, 0, 0, 0]);
    // x = a2 + a3, y = −d3, z = d1 + d4
    expect(sk.effectorPosition(0, [0, 0, 0])).toEqual([expect.closeTo(0.4521, 12), expect.closeTo(-0.15005, 12), expect.closeTo(0.67183 + 0.4318, 12)]);
  });
});

describe("the lecture's two-joint chain (slide 'Two joint chain')", () => {
  it('P1, P2 and P2 expanded equal FK of planar2', () => {
    const sk = new Skeleton(loadChain('planar2'));
    const L1 = 1, L2 = 1;
    fc.assert(fc.property(arbQ(2, 2 * Math.PI), ([t1, t2]) => {
      sk.setQ([t1, t2]);
      const p1x = L1 * Math.cos(t1), p1y = L1 * Math.sin(t1);
      const p2x = p1x + L2 * Math.cos(t1 + t2), p2y = p1y + L2 * Math.sin(t1 + t2);
      const p2xe = L1 * Math.cos(t1) + L2 * Math.cos(t1 + t2), p2ye = L1 * Math.sin(t1) + L2 * Math.sin(t1 + t2);
      const j2 = 16 * sk.jointIndex('j2');
      expect(sk.jointFrame[j2 + 12]).toBeCloseTo(p1x, 12);
      expect(sk.jointFrame[j2 + 13]).toBeCloseTo(p1y, 12);
      const tip = sk.effectorPosition(0, [0, 0, 0]);
      expect(tip[0]).toBeCloseTo(p2x, 12);
      expect(tip[1]).toBeCloseTo(p2y, 12);
      expect(tip[0]).toBeCloseTo(p2xe, 12);
      expect(tip[1]).toBeCloseTo(p2ye, 12);
      expect(tip[2]).toBe(0);
    }), { numRuns: 200 });
  });
});

describe('Skeleton', () => {
  it('forward allocates nothing (no new arrays: frames are written in place)', () => {
    const sk = new Skeleton(loadChain('humanoid'));
    const frames = sk.effectorFrame;
    sk.setQ(new Array(sk.dof).fill(0.1));
    expect(sk.effectorFrame).toBe(frames);
  });

  it('spherical increments compose as rotations (R·exp(δ₁)·exp(δ₂) equals the product of matrices)', () => {
    const chain = loadChain('joint-gallery');
    const sk = new Skeleton({ ...chain, joints: chain.joints.map((j) => ({ ...j, limits: undefined })) });
    const s = sk.jointIndex('spherical');
    const v = sk.qOffset[s];
    const dq = new Float64Array(sk.dof);
    dq[v] = 0.4; dq[v + 1] = -0.3; dq[v + 2] = 0.9;
    sk.applyDelta(dq);
    dq.fill(0); dq[v] = 1.2; dq[v + 2] = -0.5;
    sk.applyDelta(dq);
    sk.forward();
    const expected = new Matrix4()
      .makeRotationAxis(new Vector3(0.4, -0.3, 0.9).normalize(), Math.hypot(0.4, 0.3, 0.9))
      .multiply(new Matrix4().makeRotationAxis(new Vector3(1.2, 0, -0.5).normalize(), Math.hypot(1.2, 0.5)));
    const m = new Float64Array(16);
    sk.motion(s, sk.q, m);
    for (const i of [0, 1, 2, 4, 5, 6, 8, 9, 10]) expect(m[i]).toBeCloseTo(expected.elements[i], 12);
  });

  it('clampToLimits keeps every variable inside its limits and replaces NaN', () => {
    const sk = new Skeleton(loadChain('joint-gallery'));
    sk.q.fill(100);
    sk.q[0] = NaN;
    sk.clampToLimits();
    for (let v = 0; v < sk.dof; v++) {
      expect(sk.q[v]).toBeGreaterThanOrEqual(sk.lower[v]);
      expect(sk.q[v]).toBeLessThanOrEqual(sk.upper[v]);
    }
    expect(sk.q[0]).toBe(0);
  });
});

describe("forward(): its special cases (origins without rotation, hinges about a local axis) give the general product's frames bit for bit", () => {
  /** The general rule alone: jointFrame = linkFrame_parent · Origin, linkFrame = jointFrame · M(q), full rigid products. */
  function generalFrames(sk: Skeleton): Float64Array[] {
    const J = new Float64Array(16 * sk.jointCount), L = new Float64Array(16 * sk.jointCount), E = new Float64Array(16 * sk.effectorCount);
    const m = new Float64Array(16);
    for (const i of sk.order) {
      const o = 16 * i, p = sk.parent[i];
      if (p < 0) J.set(sk.origin.subarray(o, o + 16), o);
      else multiplyRigid(J, o, L, 16 * p, sk.origin, o);
      sk.motion(i, sk.q, m);
      multiplyRigid(L, o, J, o, m, 0);
    }
    for (let k = 0; k < sk.effectorCount; k++) multiplyRigid(E, 16 * k, L, 16 * sk.effectorParent[k], sk.effectorOrigin, 16 * k);
    return [J, L, E];
  }
  function differences(sk: Skeleton): number {
    const [J, L, E] = generalFrames(sk);
    let differ = 0;
    for (const [a, b] of [[sk.jointFrame, J], [sk.linkFrame, L], [sk.effectorFrame, E]]) for (let e = 0; e < a.length; e++) if (!(a[e] === b[e])) differ++;
    return differ;
  }
  it('on the shipped chains, at random poses', () => {
    for (const name of ['snake100', 'humanoid', 'joint-gallery', 'spatial7', 'planar4', 'puma560', 'panda', 'ur5']) {
      const sk = new Skeleton(loadChain(name));
      fc.assert(fc.property(arbQ(sk.dof, 3), (q) => {
        sk.setQ(q);
        expect(differences(sk), name).toBe(0);
      }), { numRuns: 20, seed: 11 });
    }
  });
  it('on random chains whose joints turn about their local x, y or z and whose origins have no rotation (and others)', () => {
    const axes: [number, number, number][] = [[1, 0, 0], [0, 1, 0], [0, 0, 1], [0, 0.6, 0.8]];
    fc.assert(fc.property(arbChain({ maxJoints: 10 }), fc.array(fc.integer({ min: 0, max: 3 }), { minLength: 10, maxLength: 10 }), fc.array(fc.boolean(), { minLength: 10, maxLength: 10 }), (chain, pick, plain) => {
      const c: ChainDescription = { ...chain, joints: chain.joints.map((j, i) => ({ ...j, axis: axes[pick[i]], origin: plain[i] ? { xyz: j.origin.xyz, rpy: [0, 0, 0] } : j.origin })) };
      const sk = new Skeleton(c);
      for (let v = 0; v < sk.dof; v++) sk.q[v] = Math.sin(7 * v + 1) * 2.5;
      sk.forward();
      expect(differences(sk)).toBe(0);
    }), { numRuns: 200, seed: 12 });
  });
});
