/**
 * Obstacle avoidance (`obstacleAvoidance`): the links as segments, their points' Jacobian rows and
 * their depth into the obstacle spheres, shared by DLS's null-space task (../dls.ts) and CCD's cut-back
 * (../ccd.ts).
 */
import { JointKind, type Skeleton } from '../../chain/skeleton';
import { choleskySubstitute, mulJ, mulJt } from '../../math/linalg';
import type { JacobianWorkspace } from '../jacobianCommon';
import type { IkProblem } from '../types';

/**
 * DLS's part (../dls.ts). A secondary task in the null space of the goals' Jacobian (Liégeois 1977,
 * "Automatic supervisory control of the configuration and behavior of multibody mechanisms", IEEE
 * SMC 7; Maciejewski & Klein 1985, "Obstacle avoidance for kinematically redundant manipulators in
 * dynamically varying environments", IJRR 4(3)):
 *
 *   Δθ = Δθ_goal + (I − J_λ† J) z,   J_λ† = Jᵀ (J Jᵀ + λ² I)⁻¹   (the same factor as the goal step)
 *
 * For every link segment closer than a margin (OBSTACLE_MARGIN · L) to a sphere's surface, x its point
 * nearest the centre c, n̂ = (x − c)/|x − c| and d its depth into the margin: z gets the smallest joint
 * motion that moves x outward by d, z += jᵀ d / |j|², with j = n̂ᵀ ∂x/∂θ (one row of x's Jacobian).
 * Projected, z only uses the freedom the goals leave (a redundant chain bends around the sphere while
 * the effector keeps its course). Where there is no such freedom the goal would still drag a link
 * through, so the step is also checked: if after it some link goes deeper into a sphere than before
 * (or into one at all), it is retried with more damping, like a step that does not lower the error
 * (raiseDamping; a large λ leaves mostly z, which moves the links out), and otherwise not taken. A
 * link that starts clear therefore never enters a sphere; where the goal leaves no way round, the
 * chain stops at the obstacle instead (this avoidance is local: it does not plan a path).
 */

/**
 * The links as segments, each rigidly attached to one joint's moved frame: for every joint j with a
 * parent p, the segment from p's moved origin to j's origin; for every effector k, from its parent's
 * moved origin to the effector. Index arrays built once per chain.
 */
interface LinkSegments {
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
function segmentEnds(sk: Skeleton, segs: LinkSegments, s: number, out: Float64Array): Float64Array {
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
function pointJacobianRow(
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
function segmentPointDistance(ends: Float64Array, cx: number, cy: number, cz: number, closest: Float64Array | null): number {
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

/** Obstacles are felt within this distance of a sphere's surface, as a fraction of the chain's reach L. */
const OBSTACLE_MARGIN = 0.05;

/** What DLS's obstacle task reads and writes of its workspace. */
export interface ObstacleTaskWorkspace extends JacobianWorkspace {
  readonly segments: LinkSegments;
  /** scratch: a segment's two ends, the closest point, one point-Jacobian row, the secondary task z */
  readonly ends: Float64Array;
  readonly closest: Float64Array;
  readonly pointRow: Float64Array;
  readonly z: Float64Array;
  /** this step's bound on the deepest penetration (0, or the current depth if a link is already inside) */
  allowedPenetration: number;
}

/**
 * The obstacle term (I − J_λ† J) z added to ws.dq (see the header). Needs the factor left by
 * dlsDirection. Returns how many segment–sphere pairs were within the margin.
 */
export function addObstacleTask(problem: IkProblem, ws: ObstacleTaskWorkspace): number {
  const sk = problem.skeleton;
  const { z, pointRow, ends, closest, segments, blocked, n, m } = ws;
  const margin = OBSTACLE_MARGIN * ws.reach;
  z.fill(0);
  let active = 0;
  for (let o = 0; o < problem.obstacles.length; o++) {
    const { center, radius } = problem.obstacles[o];
    for (let s = 0; s < segments.count; s++) {
      segmentEnds(sk, segments, s, ends);
      const dist = segmentPointDistance(ends, center[0], center[1], center[2], closest);
      const depth = margin - (dist - radius); // how far inside the margin, metres
      if (depth <= 0 || dist < 1e-12) continue;
      active++;
      // n̂ = (x − c) / |x − c|, outward; j = n̂ᵀ ∂x/∂θ
      const nx = (closest[0] - center[0]) / dist, ny = (closest[1] - center[1]) / dist, nz = (closest[2] - center[2]) / dist;
      pointJacobianRow(sk, segments.link[s], closest[0], closest[1], closest[2], nx, ny, nz, pointRow);
      let jj = 0;
      for (let v = 0; v < n; v++) {
        if (blocked[v]) pointRow[v] = 0;
        jj += pointRow[v] * pointRow[v];
      }
      if (jj < 1e-24) continue;
      // z += jᵀ d / |j|²: the least joint motion that moves x out by d
      const k = depth / jj;
      for (let v = 0; v < n; v++) z[v] += k * pointRow[v];
    }
  }
  if (active === 0) return 0;
  // (I − J_λ† J) z = z − Jᵀ (J Jᵀ + λ² I)⁻¹ J z
  const w = ws.rowScratch2;
  mulJ(w, ws.J, z, m, n); // J z
  choleskySubstitute(w, ws.factor, w, m); // (J Jᵀ + λ² I)⁻¹ J z
  mulJt(ws.colScratch, ws.J, w, m, n); // Jᵀ (…)
  for (let v = 0; v < n; v++) ws.dq[v] += z[v] - ws.colScratch[v];
  return active;
}

/**
 * The obstacle test a step must pass (finishJacobianStep halves the step until it does): no link
 * deeper into a sphere than before the step, and none inside one if all were clear.
 */
export function obstaclesRespected(problem: IkProblem, workspace: JacobianWorkspace): boolean {
  const ws = workspace as ObstacleTaskWorkspace;
  return deepestPenetration(problem, ws.segments, ws.ends) <= ws.allowedPenetration;
}
