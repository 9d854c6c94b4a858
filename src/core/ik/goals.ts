/**
 * Goals and their errors, shared by all solvers.
 */
import type { Skeleton } from '../chain/skeleton';
import type { Goal, IkProblem, Obstacle, StepTrace } from './types';

export interface GoalInput {
  /** effector name or index; default the first effector */
  effector?: string | number;
  position: ArrayLike<number>;
  /** 3×3 rotation, row-major nested or flat */
  rotation?: ArrayLike<ArrayLike<number>> | ArrayLike<number> | null;
  positionWeight?: number;
  orientationWeight?: number;
}

/**
 * Targets farther than this from the origin (any coordinate, metres) are refused: beyond about
 * 1e154 m a squared distance overflows to Infinity, and no chain here is a thousandth of this long.
 */
export const MAX_TARGET_COORDINATE = 1e9;

function makeGoal(skeleton: Skeleton, input: GoalInput): Goal {
  const eff = input.effector ?? 0;
  const effector = typeof eff === 'number' ? eff : skeleton.effectorIndex(eff);
  if (effector < 0 || effector >= skeleton.effectorCount) throw new Error(`unknown effector ${JSON.stringify(eff)}; the chain has ${skeleton.effectorNames.join(', ')}`);
  for (let i = 0; i < 3; i++) {
    if (typeof input.position?.[i] !== 'number' || !Number.isFinite(input.position[i])) {
      throw new RangeError(`the target position must be 3 finite numbers (x, y, z in metres); got ${JSON.stringify(Array.from(input.position ?? []))}`);
    }
    if (Math.abs(input.position[i]) > MAX_TARGET_COORDINATE) {
      throw new RangeError(`the target position must be within ±${MAX_TARGET_COORDINATE} m in x, y and z; got ${JSON.stringify(Array.from(input.position))}`);
    }
  }
  let rotation: Float64Array | null = null;
  if (input.rotation) {
    const r = input.rotation as ArrayLike<unknown>;
    rotation = new Float64Array(9);
    if (r.length === 3) for (let i = 0; i < 3; i++) for (let j = 0; j < 3; j++) rotation[3 * i + j] = (r[i] as ArrayLike<number>)[j];
    else for (let i = 0; i < 9; i++) rotation[i] = r[i] as number;
    if (!rotation.every(Number.isFinite)) throw new RangeError('the target rotation must be a 3×3 matrix of finite numbers');
  }
  return {
    effector,
    position: Float64Array.from({ length: 3 }, (_, i) => input.position[i]),
    rotation,
    positionWeight: input.positionWeight ?? 1,
    orientationWeight: input.orientationWeight ?? 1,
  };
}

export function makeProblem(skeleton: Skeleton, goals: GoalInput[], obstacles: Obstacle[] = [], locked?: ArrayLike<number>): IkProblem {
  const lockedArr = new Uint8Array(skeleton.dof);
  if (locked) for (let v = 0; v < skeleton.dof; v++) lockedArr[v] = locked[v] ? 1 : 0;
  return { skeleton, goals: goals.map((g) => makeGoal(skeleton, g)), obstacles, locked: lockedArr };
}

/** Distance from goal g's effector to its target, metres (at the skeleton's current frames). */
export function positionError(skeleton: Skeleton, g: Goal): number {
  const f = skeleton.effectorFrame, b = 16 * g.effector;
  const dx = g.position[0] - f[b + 12], dy = g.position[1] - f[b + 13], dz = g.position[2] - f[b + 14];
  return Math.sqrt(dx * dx + dy * dy + dz * dz);
}

/**
 * Rotation error as a world-frame rotation vector ω with exp([ω]×)·R_effector = R_goal, written into
 * out[o..o+3]; returns its angle |ω| in radians. (0 for a position-only goal.)
 */
export function orientationErrorVector(skeleton: Skeleton, g: Goal, out: Float64Array, o: number): number {
  writeOrientationError(skeleton, g, out, o);
  return orientationAngle[0];
}

/**
 * The angle |ω| of the last writeOrientationError, radians. The solvers' iterations read it here
 * instead of from a return value: V8 boxes a double returned by a function it does not inline (a
 * 16-byte allocation per call), and an iteration must allocate nothing.
 */
export const orientationAngle = /* @__PURE__ */ new Float64Array(1);

/** orientationErrorVector without the return value: ω into out[o..o+3], its angle into orientationAngle[0]. */
export function writeOrientationError(skeleton: Skeleton, g: Goal, out: Float64Array, o: number): void {
  if (!g.rotation) { out[o] = out[o + 1] = out[o + 2] = 0; orientationAngle[0] = 0; return; }
  const f = skeleton.effectorFrame, b = 16 * g.effector, R = g.rotation;
  // M = R_goal · R_effᵀ: M[r][c] = Σₖ R_goal[r][k]·R_eff[c][k]; effector rotation (r, c) is f[b + 4c + r]
  const e00 = f[b], e10 = f[b + 1], e20 = f[b + 2], e01 = f[b + 4], e11 = f[b + 5], e21 = f[b + 6], e02 = f[b + 8], e12 = f[b + 9], e22 = f[b + 10];
  const m00 = R[0] * e00 + R[1] * e01 + R[2] * e02, m01 = R[0] * e10 + R[1] * e11 + R[2] * e12, m02 = R[0] * e20 + R[1] * e21 + R[2] * e22;
  const m10 = R[3] * e00 + R[4] * e01 + R[5] * e02, m11 = R[3] * e10 + R[4] * e11 + R[5] * e12, m12 = R[3] * e20 + R[4] * e21 + R[5] * e22;
  const m20 = R[6] * e00 + R[7] * e01 + R[8] * e02, m21 = R[6] * e10 + R[7] * e11 + R[8] * e12, m22 = R[6] * e20 + R[7] * e21 + R[8] * e22;
  const vx = m21 - m12, vy = m02 - m20, vz = m10 - m01;
  const s = 0.5 * Math.sqrt(vx * vx + vy * vy + vz * vz); // sin θ
  const c = 0.5 * (m00 + m11 + m22 - 1); // cos θ
  const angle = Math.atan2(s, c);
  if (s > 1e-9) {
    const k = angle / (2 * s);
    out[o] = vx * k; out[o + 1] = vy * k; out[o + 2] = vz * k;
  } else if (c > 0) {
    // θ ≈ 0: ω ≈ vee(M − Mᵀ)/2
    out[o] = 0.5 * vx; out[o + 1] = 0.5 * vy; out[o + 2] = 0.5 * vz;
  } else {
    // θ ≈ π: axis from the diagonal of M = 2nnᵀ − I
    const nx = Math.sqrt(Math.max(0, (m00 + 1) / 2)), ny = Math.sqrt(Math.max(0, (m11 + 1) / 2)), nz = Math.sqrt(Math.max(0, (m22 + 1) / 2));
    // signs from the off-diagonal terms (symmetric part), relative to the largest component
    let x = nx, y = ny, z = nz;
    if (nx >= ny && nx >= nz) { y = Math.sign(m01 + m10) * ny || ny; z = Math.sign(m02 + m20) * nz || nz; }
    else if (ny >= nz) { x = Math.sign(m01 + m10) * nx || nx; z = Math.sign(m12 + m21) * nz || nz; }
    else { x = Math.sign(m02 + m20) * nx || nx; y = Math.sign(m12 + m21) * ny || ny; }
    out[o] = x * angle; out[o + 1] = y * angle; out[o + 2] = z * angle;
  }
  orientationAngle[0] = angle;
}

const scratch3 = /* @__PURE__ */ new Float64Array(3);

/** Largest position error over the goals, metres. */
export function maxPositionError(problem: IkProblem): number {
  let e = 0;
  for (let i = 0; i < problem.goals.length; i++) e = Math.max(e, positionError(problem.skeleton, problem.goals[i]));
  return e;
}

/** Largest orientation error over the pose goals, radians. */
export function maxOrientationError(problem: IkProblem): number {
  let e = 0;
  for (let i = 0; i < problem.goals.length; i++) {
    const g = problem.goals[i];
    if (g.rotation) {
      writeOrientationError(problem.skeleton, g, scratch3, 0);
      if (orientationAngle[0] > e) e = orientationAngle[0];
    }
  }
  return e;
}

/** Whether any goal has an orientation. Jacobian methods then use 6 rows per goal. */
export function hasPoseGoals(problem: IkProblem): boolean {
  for (let i = 0; i < problem.goals.length; i++) if (problem.goals[i].rotation !== null) return true;
  return false;
}

/**
 * trace.errorBefore (or errorAfter) ← the largest distance from a goal's effector to its target,
 * metres, at the current frames: what maxPositionError computes, with √(x² + y² + z²)
 * instead of Math.hypot (which allocates in V8) and stored here rather than returned (a returned
 * number may be boxed), so that a step allocates nothing.
 */
export function recordDistance(problem: IkProblem, trace: StepTrace, after: boolean): void {
  const E = problem.skeleton.effectorFrame;
  distance2[0] = 0;
  for (let g = 0; g < problem.goals.length; g++) {
    const t = problem.goals[g].position, b = 16 * problem.goals[g].effector;
    const dx = t[0] - E[b + 12], dy = t[1] - E[b + 13], dz = t[2] - E[b + 14];
    distance2[0] = Math.max(distance2[0], dx * dx + dy * dy + dz * dz);
  }
  if (after) trace.errorAfter = Math.sqrt(distance2[0]);
  else trace.errorBefore = Math.sqrt(distance2[0]);
}

/** recordDistance's running maximum (squared), in a typed array so that it stays unboxed. */
const distance2 = /* @__PURE__ */ new Float64Array(1);
