/**
 * The goals' actions: the targets (moved, dragged, nudged, turned), pose goals, the pose itself, the
 * locks and the obstacles. Each checks its input (a bad one gets a message and nothing changes) and
 * tells the lanes' sessions; the Controller's methods of the same names call these.
 */
import { defaultObstacles } from '../core/chain/defaults';
import { rotationFromRpy, rpyFromRotation } from '../core/math/transform';
import { coordinateBound } from './configuration';
import { describeVec, formatNum } from './wording';
import type { Controller } from './controller';
import { reportSolverProblem } from './solverOptions';
import type { DragPhase } from '../view/viewport';

/** What the goals' actions read of the controller and call on it. */
type GoalsReads = Pick<Controller, 'goalCount' | 'reference' | 'mode' | 'solver' | 'main' | 'lanes' | 'viewport' | 'laneOptions'
  | 'solverProblem' | 'message' | 'pause' | 'changed'>;
/** What they change: the targets and their rotations, the pose, the locks, the obstacles, the gizmo. */
type GoalsWrites = Pick<Controller, 'targets' | 'rpy' | 'rotations' | 'homeQ' | 'locked' | 'obstacles' | 'obstaclesOn' | 'gizmo'>;
type GoalsHost = GoalsReads & GoalsWrites;

/** Rounds to 1e-4 (0.1 mm, or 1e-4 rad): dragged targets get short, exact numbers in links. */
function round4(v: number): number { return Math.round(v * 1e4) / 1e4; }

/** Moves target k (world, metres). Invalid coordinates get a message and the target stays. */
export function setTarget(c: GoalsHost, k: number, p: ArrayLike<number>): boolean {
  if (!(k >= 0 && k < c.goalCount)) { c.message(`There is no target ${k + 1}; this chain has ${c.goalCount}.`); return false; }
  const bound = coordinateBound(c.reference);
  if (!p || p.length !== 3 || ![0, 1, 2].every((i) => typeof p[i] === 'number' && Number.isFinite(p[i]) && Math.abs(p[i]) <= bound)) {
    c.message(`A target must be three finite numbers within ±${formatNum(bound)} m; got ${describeVec(p)}. The target was not moved.`);
    c.changed(false);
    return false;
  }
  c.targets[3 * k] = p[0]; c.targets[3 * k + 1] = p[1]; c.targets[3 * k + 2] = p[2];
  targetsMoved(c);
  return true;
}

/** Sets target k's orientation (roll, pitch, yaw, radians) and turns pose goals on. */
export function setTargetRotation(c: GoalsHost, k: number, rpy: ArrayLike<number>): boolean {
  if (![0, 1, 2].every((i) => Number.isFinite(rpy[i]) && Math.abs(rpy[i]) <= 100)) { c.message('A rotation must be three finite angles.'); return false; }
  if (!c.rotations) { setPoseGoals(c, true); }
  c.rpy[3 * k] = rpy[0]; c.rpy[3 * k + 1] = rpy[1]; c.rpy[3 * k + 2] = rpy[2];
  rotationFromRpy(c.rpy, 3 * k, c.rotations!, 9 * k);
  targetsMoved(c);
  return true;
}

/** Position-only goals, or pose goals (position and orientation). */
export function setPoseGoals(c: GoalsHost, on: boolean): void {
  if (on === (c.rotations !== null)) return;
  c.pause();
  if (on) {
    if (c.solver === 'analytic') { c.message('The analytic two-link solver solves positions only.', 'info'); return; }
    c.rotations = new Float64Array(9 * c.goalCount);
    for (let k = 0; k < c.goalCount; k++) rotationFromRpy(c.rpy, 3 * k, c.rotations, 9 * k);
  } else {
    c.rotations = null;
    if (c.gizmo === 'rotate') { c.gizmo = 'translate'; if (c.viewport) c.viewport.gizmoMode = 'translate'; }
  }
  c.lanes.forEach((l, i) => { l.session.setGoals(c.targets, c.rotations); l.input.rotations = c.rotations; reportSolverProblem(c, i); });
  c.changed();
}

/** A target or an obstacle moved: step-through pauses, and every lane's session is told (IkSession.targetsChanged). */
function targetsMoved(c: GoalsHost): void {
  if (c.mode === 'step') c.pause();
  const live = c.mode === 'ik';
  for (let i = 0; i < c.lanes.length; i++) c.lanes[i].session.targetsChanged(live);
  c.changed();
}

/** The viewport's rotation gizmo turned target `goal` to R (row-major). */
export function rotateTarget(c: GoalsHost, goal: number, R: Float64Array, phase: DragPhase): void {
  if (!c.rotations || !(goal >= 0 && goal < c.goalCount)) return;
  if (phase === 'start') { c.pause(); return; }
  // roll, pitch, yaw of R (row-major), rounded to 1e-4 rad for short links
  const [roll, pitch, yaw] = rpyFromRotation(R, 0, 3, 1, new Float64Array(3), 0);
  if (![roll, pitch, yaw].every(Number.isFinite)) return;
  c.rpy[3 * goal] = round4(roll); c.rpy[3 * goal + 1] = round4(pitch); c.rpy[3 * goal + 2] = round4(yaw);
  rotationFromRpy(c.rpy, 3 * goal, c.rotations, 9 * goal);
  targetsMoved(c);
}

/** The viewport: obstacle k dragged to (x, y, z). */
export function dragObstacle(c: GoalsHost, k: number, x: number, y: number, z: number, phase: DragPhase): void {
  const o = c.obstacles[k];
  if (!o || ![x, y, z].every(Number.isFinite)) return;
  if (phase === 'start') c.pause();
  setObstacle(c, k, [round4(x), round4(y), round4(z)], o.radius);
}

/** The viewport: target `goal` dragged to (x, y, z). */
export function dragTarget(c: GoalsHost, goal: number, x: number, y: number, z: number, phase: DragPhase): void {
  if (![x, y, z].every(Number.isFinite)) return;
  c.targets[3 * goal] = round4(x); c.targets[3 * goal + 1] = round4(y); c.targets[3 * goal + 2] = round4(z);
  if (phase === 'start') c.pause();
  targetsMoved(c);
}

/** The viewport's arrow keys: target `goal` moved by (dx, dy, dz). */
export function nudgeTarget(c: GoalsHost, goal: number, dx: number, dy: number, dz: number): void {
  const t = c.targets;
  setTarget(c, goal, [round4(t[3 * goal] + dx), round4(t[3 * goal + 1] + dy), round4(t[3 * goal + 2] + dz)]);
}

/** FK: sets joint variable v of the main lane (clamped to its limits). */
export function setJoint(c: GoalsHost, v: number, value: number): void {
  const s = c.main;
  if (!s || !(v >= 0 && v < s.skeleton.dof) || !Number.isFinite(value)) return;
  const q = Float64Array.from(s.skeleton.q);
  q[v] = value;
  for (const l of c.lanes) { l.session.setPose(q); l.session.restart(); }
  if (c.mode === 'fk') c.homeQ = Float64Array.from(s.skeleton.q);
  c.changed();
}

/** Sets the whole pose (clamped), starting a new run from it. */
export function setPose(c: GoalsHost, q: ArrayLike<number>): boolean {
  const s = c.main;
  if (!s) return false;
  if (q.length !== s.skeleton.dof || !Array.from(q).every((x) => Number.isFinite(x) && Math.abs(x) <= 1000)) {
    c.message(`A pose must be ${s.skeleton.dof} finite numbers (one per joint variable).`);
    return false;
  }
  for (const l of c.lanes) { l.session.setPose(q); l.session.restart(); }
  c.changed();
  return true;
}

export function setLocked(c: GoalsHost, v: number, on: boolean): void {
  if (!(v >= 0 && v < c.locked.length)) return;
  c.locked[v] = on ? 1 : 0;
  c.pause();
  for (const l of c.lanes) l.session.setLocked(c.locked);
  c.changed();
}

export function setObstacles(c: GoalsHost, on: boolean): void {
  c.obstaclesOn = on;
  const sk = c.main?.skeleton;
  c.obstacles = on && sk ? defaultObstacles(sk, c.homeQ, c.targets) : [];
  c.pause();
  // the obstacle-avoidance layer follows the obstacles (laneOptions)
  for (const l of c.lanes) l.session.setObstacles(c.obstacles, c.laneOptions(l.session.solverName, l.variant));
  c.viewport?.lanes.forEach((s) => s.setObstacles(c.obstacles));
  if (c.viewport) c.viewport.obstacles = c.obstacles;
  c.changed();
}

/**
 * Moves and/or resizes obstacle k (centre in metres, world frame; radius > 0). The solvers see it
 * at once (the problem holds the same objects); a step-through run starts again from the pose shown.
 * Invalid numbers get a message and the obstacle stays.
 */
export function setObstacle(c: GoalsHost, k: number, center: ArrayLike<number>, radius = c.obstacles[k]?.radius ?? 0): boolean {
  const o = c.obstacles[k];
  if (!o) { c.message(`There is no obstacle ${k + 1}; turn the obstacle on first.`); return false; }
  const bound = coordinateBound(c.reference);
  if (!center || center.length !== 3 || ![0, 1, 2].every((i) => Number.isFinite(center[i]) && Math.abs(center[i]) <= bound)) {
    c.message(`An obstacle's centre must be three finite numbers within ±${formatNum(bound)} m; got ${describeVec(center)}. It was not moved.`);
    return false;
  }
  if (!(Number.isFinite(radius) && radius > 0 && radius <= bound)) {
    c.message(`An obstacle's radius must be a positive number of metres up to ${formatNum(bound)}; got ${String(radius).slice(0, 20)}. It was not changed.`);
    return false;
  }
  o.center[0] = center[0]; o.center[1] = center[1]; o.center[2] = center[2];
  o.radius = radius;
  c.viewport?.lanes.forEach((s) => s.moveObstacles(c.obstacles));
  targetsMoved(c);
  return true;
}
