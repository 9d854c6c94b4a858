/**
 * Obstacle avoidance (`obstacleAvoidance`): the links as segments, their points' Jacobian rows and
 * their depth into the obstacle spheres, shared by DLS's null-space task (../dls.ts) and CCD's cut-back
 * (../ccd.ts).
 */
import { JointKind, type Skeleton } from '../../chain/skeleton';
import type { IkProblem } from '../types';

/**
 * The links as segments, each rigidly attached to one joint's moved frame: for every joint j with a
 * parent p, the segment from p's moved origin to j's origin; for every effector k, from its parent's
 * moved origin to the effector. Index arrays built once per chain.
 */
export interface LinkSegments {
  readonly count: number;
  /** the joint whose moved frame carries segment s */
  readonly link: Int32Array;
  /** the far end: a joint index (its jointFrame origin) or, when ≥ jointCount, effector (end − jointCount) */
  readonly end: Int32Array;
}

export function linkSegments(sk: Skeleton): LinkSegments {
  const links: number[] = [];
  const ends: number[] = [];
  for (let j = 0; j < sk.jointCount; j++) if (sk.parent[j] >= 0) { links.push(sk.parent[j]); ends.push(j); }
  for (let k = 0; k < sk.effectorCount; k++) { links.push(sk.effectorParent[k]); ends.push(sk.jointCount + k); }
  return { count: links.length, link: Int32Array.from(links), end: Int32Array.from(ends) };
}

/** Writes segment s's endpoints (world, metres) into out[0..6): a (the link's moved origin), then b. */
export function segmentEnds(sk: Skeleton, segs: LinkSegments, s: number, out: Float64Array): Float64Array {
  const a = 16 * segs.link[s];
  out[0] = sk.linkFrame[a + 12]; out[1] = sk.linkFrame[a + 13]; out[2] = sk.linkFrame[a + 14];
  const e = segs.end[s];
  const F = e < sk.jointCount ? sk.jointFrame : sk.effectorFrame;
  const b = 16 * (e < sk.jointCount ? e : e - sk.jointCount);
  out[3] = F[b + 12]; out[4] = F[b + 13]; out[5] = F[b + 14];
  return out;
}

/**
 * One row of a point Jacobian: out[v] = d̂ · ∂x/∂θᵥ for a world point x rigidly attached to joint
 * `link`'s moved frame and a world direction d̂ (the same columns as ../chain/jacobian.ts:
 * a × (x − o) for a rotation about a, a for a slide; spherical joints by local angular increments).
 * Columns of joints that do not carry the link are 0.
 */
export function pointJacobianRow(
  sk: Skeleton, link: number, px: number, py: number, pz: number, nx: number, ny: number, nz: number, out: Float64Array,
): Float64Array {
  out.fill(0);
  const L = sk.linkFrame, F = sk.jointFrame, axis = sk.axis;
  for (let i = link; i >= 0; i = sk.parent[i]) {
    const v = sk.qOffset[i];
    const f = 16 * i;
    const lx = axis[3 * i], ly = axis[3 * i + 1], lz = axis[3 * i + 2];
    const ax = L[f] * lx + L[f + 4] * ly + L[f + 8] * lz;
    const ay = L[f + 1] * lx + L[f + 5] * ly + L[f + 9] * lz;
    const az = L[f + 2] * lx + L[f + 6] * ly + L[f + 10] * lz;
    const dx = px - L[f + 12], dy = py - L[f + 13], dz = pz - L[f + 14];
    // d̂ · (a × (x − o)) and d̂ · a
    const rot = nx * (ay * dz - az * dy) + ny * (az * dx - ax * dz) + nz * (ax * dy - ay * dx);
    const slide = nx * ax + ny * ay + nz * az;
    switch (sk.kind[i]) {
      case JointKind.Revolute: out[v] = rot; break;
      case JointKind.Prismatic: out[v] = slide; break;
      case JointKind.Cylindrical: out[v] = rot; out[v + 1] = slide; break;
      case JointKind.Screw: out[v] = rot + sk.pitch[i] * slide; break;
      case JointKind.Planar: {
        for (let c = 0; c < 2; c++) {
          const e = c === 0 ? sk.planeE1 : sk.planeE2;
          const ex = e[3 * i], ey = e[3 * i + 1], ez = e[3 * i + 2];
          out[v + c] = nx * (F[f] * ex + F[f + 4] * ey + F[f + 8] * ez) +
            ny * (F[f + 1] * ex + F[f + 5] * ey + F[f + 9] * ez) +
            nz * (F[f + 2] * ex + F[f + 6] * ey + F[f + 10] * ez);
        }
        out[v + 2] = rot;
        break;
      }
      case JointKind.Spherical:
        for (let c = 0; c < 3; c++) {
          const wx = L[f + 4 * c], wy = L[f + 4 * c + 1], wz = L[f + 4 * c + 2];
          out[v + c] = nx * (wy * dz - wz * dy) + ny * (wz * dx - wx * dz) + nz * (wx * dy - wy * dx);
        }
        break;
      default: break;
    }
  }
  return out;
}

/**
 * The deepest penetration of any link segment into any obstacle sphere, metres (≤ 0 when every
 * segment is clear: then minus the smallest clearance). `ends` is a scratch of 6 numbers.
 */
export function deepestPenetration(problem: IkProblem, segs: LinkSegments, ends: Float64Array): number {
  const sk = problem.skeleton;
  let deepest = -Infinity;
  for (let o = 0; o < problem.obstacles.length; o++) {
    const { center, radius } = problem.obstacles[o];
    for (let s = 0; s < segs.count; s++) {
      segmentEnds(sk, segs, s, ends);
      const d = segmentPointDistance(ends, center[0], center[1], center[2], null);
      if (radius - d > deepest) deepest = radius - d;
    }
  }
  return deepest;
}

/**
 * Distance from the point c to the segment [a, b] (ends = a then b); with `closest`, writes the
 * segment's closest point there. x = a + t (b − a), t = clamp(((c − a)·(b − a)) / |b − a|², 0, 1).
 */
export function segmentPointDistance(ends: Float64Array, cx: number, cy: number, cz: number, closest: Float64Array | null): number {
  const ax = ends[0], ay = ends[1], az = ends[2];
  const ux = ends[3] - ax, uy = ends[4] - ay, uz = ends[5] - az;
  const uu = ux * ux + uy * uy + uz * uz;
  let t = uu > 0 ? ((cx - ax) * ux + (cy - ay) * uy + (cz - az) * uz) / uu : 0;
  t = t < 0 ? 0 : t > 1 ? 1 : t;
  const x = ax + t * ux, y = ay + t * uy, z = az + t * uz;
  if (closest) { closest[0] = x; closest[1] = y; closest[2] = z; }
  const dx = x - cx, dy = y - cy, dz = z - cz;
  return Math.sqrt(dx * dx + dy * dy + dz * dz);
}
