/**
 * Reading the playground: each lane's status, iteration, errors and trace as the mode shows them;
 * `state()` (what window.playground.state() returns, src/app/README-scripting.md)
 * and what a link carries (`linkState`, `linkOptions`), as plain data copied from the controller.
 */
import { maxOrientationError } from '../core/ik/goals';
import { LAYER_KEYS, presetOptions } from '../core/ik/registry';
import type { StepTrace } from '../core/ik/types';
import { withDefaults } from '../core/ik/solve';
import { rpyList, type LoadConfig } from './configuration';
import { withoutLayers } from './solverOptions';
import type { Controller } from './controller';

/** What the readings read of the controller (they change nothing). */
type ReadHost = Pick<Controller, 'mode' | 'lanes' | 'chainId' | 'description' | 'solver' | 'variant' | 'race' | 'main' | 'options'
  | 'iterationsPerFrame' | 'playing' | 'goalCount' | 'targets' | 'rotations' | 'rpy' | 'locked' | 'obstaclesOn' | 'obstacles'
  | 'viewport' | 'laneVariant' | 'status' | 'iteration' | 'error' | 'orientationError'>;
import type { IkSession } from './session';
import type { PageVariant, PlaygroundState, RunStatus, Vec3 } from './types';
import { ITERATIONS_PER_FRAME_DEFAULT } from '../ui/params';

/** The status of lane i (mode-aware). */
export function status(c: ReadHost, i: number): RunStatus {
  const s = c.lanes[i]?.session;
  if (!s) return 'ready';
  if (c.mode === 'fk') return 'fk';
  return c.mode === 'ik' ? s.liveStatus() : s.status();
}

/**
 * What lane i's status does not say (data-testid="status-detail"): the recovery's search in live
 * IK, why a stalled run makes no progress, the iteration cap; '' otherwise (IkSession.statusDetail).
 */
export function statusDetail(c: ReadHost, i: number): string {
  const s = c.lanes[i]?.session;
  if (!s || c.mode === 'fk') return '';
  return s.statusDetail(c.mode === 'ik');
}

export function iteration(c: ReadHost, i: number): number {
  const s = c.lanes[i]?.session;
  if (!s) return 0;
  return c.mode === 'ik' ? s.liveIterations : s.cursor;
}

export function error(c: ReadHost, i: number): number {
  const s = c.lanes[i]?.session;
  if (!s) return 0;
  return c.mode === 'step' ? s.error : livePositionError(s);
}

/** Largest orientation error of lane i's pose goals, radians (0 without them). */
export function orientationError(c: ReadHost, i: number): number {
  const s = c.lanes[i]?.session;
  if (!s || !c.rotations) return 0;
  return c.mode === 'step' ? s.orientationError : maxOrientationError(s.problem);
}

/** The trace explaining what is shown on lane i (the last iteration, or the partial sweep). */
export function trace(c: ReadHost, i: number): StepTrace | null {
  const s = c.lanes[i]?.session;
  if (!s || c.mode === 'fk') return null;
  return c.mode === 'ik' ? s.liveTrace : s.trace;
}

export function playgroundState(c: ReadHost): PlaygroundState {
  const s = c.main;
  const t = targetList(c);
  return {
    chain: c.chainId,
    solver: c.solver,
    variant: c.variant,
    mode: c.mode,
    iteration: c.iteration(),
    subStep: c.mode === 'step' ? s?.sub ?? 0 : 0,
    error: c.error(),
    orientationError: c.orientationError(),
    status: c.status(),
    playing: c.playing,
    q: s ? Array.from(s.skeleton.q) : [],
    target: t[0] ?? [0, 0, 0],
    targets: t,
    rpy: c.rotations ? rpyList(c.rpy) : null,
    obstacles: obstacleList(c),
    race: c.race ? c.lanes.map((l, i) => ({ solver: l.session.solverName, variant: c.laneVariant(i), iteration: c.iteration(i), error: c.error(i), status: c.status(i) })) : [],
  };
}

/**
 * The options a link carries, and its variant: the explicit options over the preset ('lecture',
 * 'enhanced'); for 'custom', every layer that differs from the lecture variant (which a link
 * without a preset starts from), so that the link rebuilds exactly these options.
 */
export function linkOptions(c: ReadHost): { variant: PageVariant; options: Record<string, number | string | boolean> } {
  const variant = c.variant;
  const out: Record<string, unknown> = variant === 'custom' ? withoutLayers(c.options) : { ...c.options };
  delete out.variant;
  if (variant === 'custom') {
    const now = withDefaults(c.options) as unknown as Record<string, unknown>;
    const lecture = presetOptions('lecture') as unknown as Record<string, unknown>;
    for (const k of LAYER_KEYS) if (now[k] !== lecture[k]) out[k] = now[k];
  }
  if (c.iterationsPerFrame !== ITERATIONS_PER_FRAME_DEFAULT) out.iterationsPerFrame = c.iterationsPerFrame;
  const options: Record<string, number | string | boolean> = {};
  for (const [k, v] of Object.entries(out)) if (typeof v === 'number' || typeof v === 'string' || typeof v === 'boolean') options[k] = v;
  return { variant, options };
}

/** What a link needs to rebuild the picture. */
export function linkState(c: ReadHost): Omit<LoadConfig, 'variant'> & { chainId: string; variant: PageVariant } {
  const s = c.main;
  const t = targetList(c);
  const locked: number[] = [];
  c.locked.forEach((x, v) => { if (x) locked.push(v); });
  const q = c.mode === 'step' && s ? Array.from(s.q0) : s ? Array.from(s.skeleton.q) : [];
  const link = linkOptions(c);
  return {
    chainId: c.chainId,
    chain: c.chainId,
    chainData: c.chainId.startsWith('imported:') ? c.description ?? undefined : undefined,
    solver: c.solver,
    race: c.race,
    mode: c.mode,
    q,
    targets: t,
    rpy: c.rotations ? rpyList(c.rpy) : null,
    iteration: c.mode === 'step' ? s?.cursor ?? 0 : 0,
    sub: c.mode === 'step' ? s?.sub ?? 0 : 0,
    variant: link.variant,
    options: link.options as LoadConfig['options'],
    locked,
    obstacles: c.obstaclesOn,
    obstacleList: obstacleList(c),
    camera: c.viewport?.getCamera() ?? null,
  };
}

/** The targets, one [x, y, z] per goal. */
function targetList(c: ReadHost): Vec3[] {
  const t: Vec3[] = [];
  for (let k = 0; k < c.goalCount; k++) t.push([c.targets[3 * k], c.targets[3 * k + 1], c.targets[3 * k + 2]]);
  return t;
}

/** The obstacles, copied. */
function obstacleList(c: ReadHost): { center: Vec3; radius: number }[] {
  return c.obstacles.map((o) => ({ center: [o.center[0], o.center[1], o.center[2]] as Vec3, radius: o.radius }));
}

/** Live IK: the largest distance from an effector to its target, metres (computed from the pose shown). */
function livePositionError(s: IkSession): number {
  let e = 0;
  const E = s.skeleton.effectorFrame;
  for (const g of s.problem.goals) {
    const b = 16 * g.effector;
    e = Math.max(e, Math.hypot(g.position[0] - E[b + 12], g.position[1] - E[b + 13], g.position[2] - E[b + 14]));
  }
  return e;
}
