/**
 * CCD's part of obstacle avoidance (the layer `obstacleAvoidance`), used by ../ccd.ts: a joint's change
 * is cut back so that the links it moves stay out of the spheres.
 */
import type { Skeleton } from '../../chain/skeleton';
import { movePoint, type CcdScratch, type CcdWorkspace } from '../ccdWorkspace';
import type { IkProblem, Obstacle } from '../types';

/** Obstacles only: copies every joint's and effector's world origin from the frames. */
export function loadPoints(sk: Skeleton, ws: CcdWorkspace): void {
  for (let i = 0; i < sk.jointCount; i++) {
    for (let r = 0; r < 3; r++) {
      ws.jointOrigin[3 * i + r] = sk.jointFrame[16 * i + 12 + r];
      ws.linkOrigin[3 * i + r] = sk.linkFrame[16 * i + 12 + r];
    }
  }
  for (let k = 0; k < sk.effectorCount; k++) for (let r = 0; r < 3; r++) ws.effectorOrigin[3 * k + r] = sk.effectorFrame[16 * k + 12 + r];
}

/** How deep the segment sc.segment[0..3) → sc.segment[3..6) reaches into the spheres, summed: Σ max(0, r − distance). */
function segmentPenetration(sc: CcdScratch, obstacles: Obstacle[]): number {
  const x0 = sc.segment[0], y0 = sc.segment[1], z0 = sc.segment[2];
  const ux = sc.segment[3] - x0, uy = sc.segment[4] - y0, uz = sc.segment[5] - z0;
  const uu = ux * ux + uy * uy + uz * uz;
  let sum = 0;
  for (let k = 0; k < obstacles.length; k++) {
    const { center: c, radius } = obstacles[k];
    // the closest point of the segment to the centre: x0 + τu, τ clamped to [0, 1]
    let tau = uu > 0 ? ((c[0] - x0) * ux + (c[1] - y0) * uy + (c[2] - z0) * uz) / uu : 0;
    tau = tau < 0 ? 0 : tau > 1 ? 1 : tau;
    const ex = x0 + tau * ux - c[0], ey = y0 + tau * uy - c[1], ez = z0 + tau * uz - c[2];
    const d = Math.sqrt(ex * ex + ey * ey + ez * ez);
    if (d < radius) sum += radius - d;
  }
  return sum;
}

/** sc.segment[o..o+3) ← the point P[b..] moved (if `moved`) by the update being tried. */
function place(sc: CcdScratch, o: number, P: Float64Array, b: number, moved: boolean, ox: number, oy: number, oz: number, ax: number, ay: number, az: number, c: number, s: number, slide: number): void {
  sc.segment[o] = P[b]; sc.segment[o + 1] = P[b + 1]; sc.segment[o + 2] = P[b + 2];
  if (moved) movePoint(sc.segment, o, ox, oy, oz, ax, ay, az, c, s, slide);
}

/** Total penetration of the links below joint i if its update were (angle, slide) about (o, a). */
function penetrationBelow(problem: IkProblem, ws: CcdWorkspace, i: number, ox: number, oy: number, oz: number, ax: number, ay: number, az: number, angle: number, slide: number): number {
  const sc = ws.scratch;
  const sk = problem.skeleton, obstacles = problem.obstacles;
  const c = Math.cos(angle), s = Math.sin(angle);
  const start = ws.orderIndex[i], end = ws.subtreeEnd[i];
  let sum = 0;
  for (let t = start; t < end; t++) {
    const j = sk.order[t];
    // the joint's own slide (its origin before → after its motion)
    place(sc, 0, ws.jointOrigin, 3 * j, j !== i, ox, oy, oz, ax, ay, az, c, s, slide);
    place(sc, 3, ws.linkOrigin, 3 * j, true, ox, oy, oz, ax, ay, az, c, s, slide);
    sum += segmentPenetration(sc, obstacles);
    // the link from the parent's moved origin to this joint (both ends move when j is below i)
    if (j !== i) {
      place(sc, 0, ws.linkOrigin, 3 * sk.parent[j], true, ox, oy, oz, ax, ay, az, c, s, slide);
      place(sc, 3, ws.jointOrigin, 3 * j, true, ox, oy, oz, ax, ay, az, c, s, slide);
      sum += segmentPenetration(sc, obstacles);
    }
  }
  for (let k = 0; k < sk.effectorCount; k++) {
    const p = sk.effectorParent[k];
    if (ws.orderIndex[p] < start || ws.orderIndex[p] >= end) continue;
    place(sc, 0, ws.linkOrigin, 3 * p, true, ox, oy, oz, ax, ay, az, c, s, slide);
    place(sc, 3, ws.effectorOrigin, 3 * k, true, ox, oy, oz, ax, ay, az, c, s, slide);
    sum += segmentPenetration(sc, obstacles);
  }
  return sum;
}

/**
 * The largest fraction of the update (angle, slide) that keeps the links below joint i from entering
 * the spheres more deeply than they are now: sampled along the motion finely enough that no point moves
 * more than a quarter of the smallest radius between samples (at most 64 samples), then bisected.
 */
export function obstacleFraction(problem: IkProblem, ws: CcdWorkspace, i: number, ox: number, oy: number, oz: number, ax: number, ay: number, az: number, angle: number, slide: number): number {
  const sk = problem.skeleton;
  const base = penetrationBelow(problem, ws, i, ox, oy, oz, ax, ay, az, 0, 0) + 1e-12;
  // how far any moved point travels: its distance from the pivot · |angle| + |slide|
  let rho = 0;
  const start = ws.orderIndex[i], end = ws.subtreeEnd[i];
  for (let t = start; t < end; t++) {
    const b = 3 * sk.order[t];
    rho = Math.max(rho, distance(ws.jointOrigin, b, ox, oy, oz), distance(ws.linkOrigin, b, ox, oy, oz));
  }
  for (let k = 0; k < sk.effectorCount; k++) {
    const p = ws.orderIndex[sk.effectorParent[k]];
    if (p >= start && p < end) rho = Math.max(rho, distance(ws.effectorOrigin, 3 * k, ox, oy, oz));
  }
  let smallest = Infinity;
  for (let k = 0; k < problem.obstacles.length; k++) smallest = Math.min(smallest, problem.obstacles[k].radius);
  const travel = rho * Math.abs(angle) + Math.abs(slide);
  const samples = Math.max(1, Math.min(64, Math.ceil(travel / Math.max(0.25 * smallest, 1e-9))));
  let good = 0, bad = -1;
  for (let k = 1; k <= samples; k++) {
    const fraction = k / samples;
    if (penetrationBelow(problem, ws, i, ox, oy, oz, ax, ay, az, fraction * angle, fraction * slide) <= base) good = fraction;
    else { bad = fraction; break; }
  }
  if (bad < 0) return 1;
  for (let it = 0; it < 12; it++) {
    const mid = 0.5 * (good + bad);
    if (penetrationBelow(problem, ws, i, ox, oy, oz, ax, ay, az, mid * angle, mid * slide) <= base) good = mid; else bad = mid;
  }
  return good;
}

function distance(P: Float64Array, b: number, x: number, y: number, z: number): number {
  const dx = P[b] - x, dy = P[b + 1] - y, dz = P[b + 2] - z;
  return Math.sqrt(dx * dx + dy * dy + dz * dz);
}
