/**
 * A chain's playground defaults (src/core/chain/defaults.ts), the rpy rotations (core/math/transform.ts)
 * and the manipulability ellipsoid (src/core/chain/ellipsoid.ts), checked against forward kinematics
 * and against the definitions rather than against stored numbers.
 */
import { describe, expect, it } from 'vitest';
import { Skeleton } from '../../src/core/chain/skeleton';
import { defaultObstacles, defaultPoses, isPlanar } from '../../src/core/chain/defaults';
import { createEllipsoidWorkspace, manipulabilityEllipsoid } from '../../src/core/chain/ellipsoid';
import { rotationFromRpy, rpyFromRotation, setFromOrigin } from '../../src/core/math/transform';
import { chainNames, loadChain, serialChain } from '../helpers/chains';

const SMALL = chainNames().filter((n) => !n.startsWith('snake'));

/** The root joint's position and the effector k's position of a skeleton after forward(). */
const root = (sk: Skeleton) => { let r = 0; while (sk.parent[r] >= 0) r = sk.parent[r]; return [sk.jointFrame[16 * r + 12], sk.jointFrame[16 * r + 13], sk.jointFrame[16 * r + 14]]; };
const effector = (sk: Skeleton, k: number) => [sk.effectorFrame[16 * k + 12], sk.effectorFrame[16 * k + 13], sk.effectorFrame[16 * k + 14]];
/** How many joint variables are angles of hinges (the ones the home pose bends). */
const hingeAngles = (sk: Skeleton) => { let n = 0; for (let v = 0; v < sk.dof; v++) if (sk.variableUnit[v] === 0 && sk.jointTypes[sk.variableJoint[v]] !== 'spherical') n++; return n; };
const dist = (a: number[], b: ArrayLike<number>, o = 0) => Math.hypot(a[0] - b[o], a[1] - b[o + 1], a[2] - b[o + 2]);

describe('defaultPoses', () => {
  it.each(SMALL)('%s: the home pose bends each angle by min(0.3, 1.2 / angles), within the limits', (name) => {
    const sk = new Skeleton(loadChain(name));
    const { home } = defaultPoses(sk);
    expect(home.length).toBe(sk.dof);
    const bend = Math.min(0.3, 1.2 / Math.max(1, hingeAngles(sk)));
    for (let v = 0; v < sk.dof; v++) {
      expect(home[v]).toBeGreaterThanOrEqual(sk.lower[v]);
      expect(home[v]).toBeLessThanOrEqual(sk.upper[v]);
      const revolute = sk.variableUnit[v] === 0 && sk.jointTypes[sk.variableJoint[v]] !== 'spherical';
      const wanted = revolute ? bend : 0;
      expect(home[v]).toBe(Math.min(sk.upper[v], Math.max(sk.lower[v], wanted)));
    }
  });

  it.each(SMALL)('%s: each target is where forward kinematics puts its effector at a pose within the limits, within reach', (name) => {
    const sk = new Skeleton(loadChain(name));
    const { targets, rpy } = defaultPoses(sk);
    expect(targets.length).toBe(3 * sk.effectorCount);
    // the pose bent further: 2.5 times home's angles, 60 % along each slide's range
    const far = new Float64Array(sk.dof);
    for (let v = 0; v < sk.dof; v++) {
      const type = sk.jointTypes[sk.variableJoint[v]];
      if (type === 'spherical') far[v] = v % 3 === 1 ? 0.35 : 0;
      else if (sk.variableUnit[v] === 0) far[v] = 2.5 * Math.min(0.3, 1.2 / Math.max(1, hingeAngles(sk)));
      else far[v] = Number.isFinite(sk.lower[v]) && Number.isFinite(sk.upper[v]) ? sk.lower[v] + 0.6 * (sk.upper[v] - sk.lower[v]) : 0.1;
    }
    sk.setQ(far);
    sk.clampToLimits();
    sk.forward();
    const R = new Float64Array(9);
    for (let k = 0; k < sk.effectorCount; k++) {
      // rounded to 0.1 mm: within 5e-5 m per coordinate
      expect(dist(effector(sk, k), targets, 3 * k)).toBeLessThan(1e-4);
      expect(dist(root(sk), targets, 3 * k)).toBeLessThanOrEqual(sk.reachUpperBound(k) + 1e-4);
      // the target rotation is the effector's orientation there
      rotationFromRpy(rpy, 3 * k, R, 0);
      const E = sk.effectorFrame, b = 16 * k;
      for (let r = 0; r < 3; r++) for (let c = 0; c < 3; c++) expect(R[3 * r + c]).toBeCloseTo(E[b + r + 4 * c], 9);
    }
  });

  it('the home pose of a planar arm is not singular (its Jacobian has full rank)', () => {
    for (const name of ['planar2', 'planar3', 'planar4']) {
      const sk = new Skeleton(loadChain(name));
      sk.setQ(defaultPoses(sk).home);
      sk.forward();
      const ws = createEllipsoidWorkspace(sk.dof);
      manipulabilityEllipsoid(sk, 0, ws);
      // a planar arm's velocities span the plane: two non-zero semi-axes
      expect(ws.sigma[1]).toBeGreaterThan(1e-3);
    }
  });
});

describe('defaultObstacles', () => {
  it.each(SMALL)('%s: one sphere between the start and the target, containing neither', (name) => {
    const sk = new Skeleton(loadChain(name));
    const { home, targets } = defaultPoses(sk);
    const [o] = defaultObstacles(sk, home, targets);
    sk.setQ(home);
    sk.forward();
    const start = effector(sk, 0);
    expect(o.radius).toBeGreaterThan(0);
    expect(dist(o.center, start)).toBeGreaterThan(o.radius * 0.99);
    expect(dist(o.center, targets)).toBeGreaterThan(o.radius * 0.99);
    // near the middle of the straight path (pushed 15 % towards the root)
    const mid = [0, 1, 2].map((a) => (start[a] + targets[a]) / 2);
    expect(dist(o.center, mid)).toBeLessThanOrEqual(0.15 * dist(mid, root(sk)) + 1e-12);
  });
});

describe('isPlanar', () => {
  it('planar arms are planar; spatial arms, and an arm with a hinge off the z axis, are not', () => {
    for (const name of ['planar2', 'planar3', 'planar4', 'planar10']) expect(isPlanar(new Skeleton(loadChain(name)))).toBe(true);
    for (const name of ['puma560', 'panda', 'spatial7', 'ur5']) expect(isPlanar(new Skeleton(loadChain(name)))).toBe(false);
    expect(isPlanar(new Skeleton(serialChain([1, 1])))).toBe(true);
    expect(isPlanar(new Skeleton(serialChain([1, 1], (i) => (i === 1 ? [0, 1, 0] : [0, 0, 1]))))).toBe(false);
  });
});

describe('rpy rotations', () => {
  it('rotationFromRpy is the rotation part of setFromOrigin, and rpyFromRotation inverts it', () => {
    const M = new Float64Array(16), R = new Float64Array(9), back = new Float64Array(3);
    for (const rpy of [[0.3, -0.2, 1.1], [-2.5, 1.2, -0.4], [0, 0, 0], [3, -1.5, 2]]) {
      setFromOrigin(M, 0, [0, 0, 0], rpy);
      rotationFromRpy(rpy, 0, R, 0);
      for (let r = 0; r < 3; r++) for (let c = 0; c < 3; c++) expect(R[3 * r + c]).toBe(M[r + 4 * c]);
      // Rz(yaw)·Ry(pitch)·Rx(roll): the x axis goes to (cos y cos p, sin y cos p, −sin p)
      expect(R[6]).toBeCloseTo(-Math.sin(rpy[1]), 15);
      rpyFromRotation(R, 0, 3, 1, back, 0);
      for (let a = 0; a < 3; a++) expect(back[a]).toBeCloseTo(rpy[a], 12);
      rpyFromRotation(M, 0, 1, 4, back, 0);
      for (let a = 0; a < 3; a++) expect(back[a]).toBeCloseTo(rpy[a], 12);
    }
  });
});

describe('manipulabilityEllipsoid', () => {
  it.each([['one hinge', serialChain([1])], ['two hinges', serialChain([0.6, 0.5])], ['spatial7', loadChain('spatial7')]])(
    '%s: U is a right-handed orthonormal frame and U Σ² Uᵀ = J Jᵀ', (_, chain) => {
      const sk = new Skeleton(chain);
      for (let v = 0; v < sk.dof; v++) sk.q[v] = 0.4 + 0.3 * v;
      sk.forward();
      const ws = createEllipsoidWorkspace(sk.dof);
      manipulabilityEllipsoid(sk, 0, ws);
      const U = ws.U, s = ws.sigma, J = ws.J, n = sk.dof;
      for (let a = 0; a < 3; a++) for (let b = 0; b < 3; b++) {
        let dot = 0, uss = 0, jj = 0;
        for (let r = 0; r < 3; r++) dot += U[3 * r + a] * U[3 * r + b];
        expect(dot).toBeCloseTo(a === b ? 1 : 0, 12);
        for (let c = 0; c < 3; c++) uss += U[3 * a + c] * s[c] * s[c] * U[3 * b + c];
        for (let c = 0; c < n; c++) jj += J[a * n + c] * J[b * n + c];
        expect(uss).toBeCloseTo(jj, 10);
      }
      const det = U[0] * (U[4] * U[8] - U[5] * U[7]) - U[1] * (U[3] * U[8] - U[5] * U[6]) + U[2] * (U[3] * U[7] - U[4] * U[6]);
      expect(det).toBeCloseTo(1, 12);
      expect(s[0]).toBeGreaterThanOrEqual(s[1]);
      expect(s[1]).toBeGreaterThanOrEqual(s[2]);
      if (n < 3) expect(s[n]).toBe(0);
    });
});
