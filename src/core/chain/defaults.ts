/**
 * A chain's defaults in the playground: its start pose, its targets and their orientations, the
 * obstacle sphere of the lecture's "obstacles", and whether the chain is planar (drawn from the top).
 * Computed from the chain alone, so a link or a widget that names only a chain gets the same picture.
 */
import { Skeleton } from './skeleton';
import { rpyFromRotation } from '../math/transform';
import type { Obstacle } from '../ik/types';

/** Rounds to 0.1 mm (targets shown and linked with short, exact numbers). */
function roundMm(v: number): number { return Math.round(v * 1e4) / 1e4; }

/**
 * A chain's default poses: `home` bends every angle a little (so no Jacobian starts singular), the
 * targets are where the effectors are at a pose bent further (reachable by construction), and the
 * rotations are the effectors' orientations there (roll, pitch, yaw; see rotationFromRpy).
 */
export function defaultPoses(sk: Skeleton): { home: Float64Array; targets: Float64Array; rpy: Float64Array } {
  let angles = 0;
  for (let v = 0; v < sk.dof; v++) if (sk.variableUnit[v] === 0 && sk.jointTypes[sk.variableJoint[v]] !== 'spherical') angles++;
  const s = Math.min(0.3, 1.2 / Math.max(1, angles));
  const home = new Float64Array(sk.dof), far = new Float64Array(sk.dof);
  for (let v = 0; v < sk.dof; v++) {
    const type = sk.jointTypes[sk.variableJoint[v]];
    if (type === 'spherical') { home[v] = 0; far[v] = v % 3 === 1 ? 0.35 : 0; continue; }
    if (sk.variableUnit[v] === 0) { home[v] = s; far[v] = 2.5 * s; }
    else {
      const lo = sk.lower[v], hi = sk.upper[v];
      home[v] = 0;
      far[v] = Number.isFinite(lo) && Number.isFinite(hi) ? lo + 0.6 * (hi - lo) : 0.1;
    }
  }
  const probe = new Skeleton(sk.description);
  probe.setQ(home);
  probe.clampToLimits();
  home.set(probe.q);
  probe.setQ(far);
  probe.clampToLimits();
  probe.forward();
  const targets = new Float64Array(3 * sk.effectorCount);
  const rpy = new Float64Array(3 * sk.effectorCount);
  const E = probe.effectorFrame;
  for (let k = 0; k < sk.effectorCount; k++) {
    const b = 16 * k;
    targets[3 * k] = roundMm(E[b + 12]); targets[3 * k + 1] = roundMm(E[b + 13]); targets[3 * k + 2] = roundMm(E[b + 14]);
    // the frame is column-major: element (row r, column c) at b + r + 4c
    rpyFromRotation(E, b, 1, 4, rpy, 3 * k);
  }
  return { home, targets, rpy };
}

/** One sphere between the first effector's start and its target (the lecture's "obstacles"). */
export function defaultObstacles(sk: Skeleton, home: Float64Array, targets: Float64Array): Obstacle[] {
  const probe = new Skeleton(sk.description);
  probe.setQ(home);
  const E = probe.effectorFrame;
  const sx = E[12], sy = E[13], sz = E[14];
  const tx = targets[0], ty = targets[1], tz = targets[2];
  let reach = 0;
  for (let k = 0; k < sk.effectorCount; k++) reach = Math.max(reach, sk.reachUpperBound(k));
  const mx = (sx + tx) / 2, my = (sy + ty) / 2, mz = (sz + tz) / 2;
  // push the sphere a little towards the root so the straight path is blocked, not the target
  const J = probe.jointFrame;
  const rx = J[12], ry = J[13], rz = J[14];
  const cx = mx + 0.15 * (rx - mx), cy = my + 0.15 * (ry - my), cz = mz + 0.15 * (rz - mz);
  const gap = Math.min(Math.hypot(tx - cx, ty - cy, tz - cz), Math.hypot(sx - cx, sy - cy, sz - cz));
  const radius = Math.max(0.02 * reach, Math.min(0.16 * reach, 0.6 * gap));
  return [{ center: [cx, cy, cz], radius }];
}

/** A chain that moves in one plane normal to z: revolute axes along z, slides in the plane, effectors at one height. */
export function isPlanar(sk: Skeleton): boolean {
  const J = sk.jointFrame;
  let z0: number | null = null;
  for (let i = 0; i < sk.jointCount; i++) {
    const t = sk.jointTypes[i];
    if (t === 'fixed') continue;
    const f = 16 * i, lx = sk.axis[3 * i], ly = sk.axis[3 * i + 1], lz = sk.axis[3 * i + 2];
    const az = J[f + 2] * lx + J[f + 6] * ly + J[f + 10] * lz;
    if (t === 'revolute') { if (Math.abs(Math.abs(az) - 1) > 1e-9) return false; }
    else if (t === 'prismatic') { if (Math.abs(az) > 1e-9) return false; }
    else return false;
    if (z0 === null) z0 = J[f + 14];
    else if (Math.abs(J[f + 14] - z0) > 1e-9) return false;
  }
  for (let k = 0; k < sk.effectorCount; k++) if (z0 !== null && Math.abs(sk.effectorFrame[16 * k + 14] - z0) > 1e-9) return false;
  return sk.jointCount > 0;
}
