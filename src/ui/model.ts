// What the playground's panels may know of the page (docs/ARCHITECTURE.md): the ui layer imports
// nothing from src/app. The panels receive a PlaygroundModel (state to read, actions to call, change
// notifications); the app's Controller is one (src/app/main.ts, page/panels.ts, page/lazyPanels.ts and widget.ts hand it
// to the panels, and TypeScript checks there that it has every member below). Also here: the words the model speaks in
// (modes, variants, race entries, run statuses) and the constants the panels show (the play speeds).
import type { Skeleton } from '../core/chain/skeleton';
import type { ChainDescription } from '../core/chain/types';
import { SOLVER_INFO, type LayerKey } from '../core/ik/registry';
import type { Obstacle, SolverName, SolverOptions, StepTrace, Variant } from '../core/ik/types';
import type { ThemeName } from '../view/palette';

export type MessageKind = 'error' | 'info';
export interface Message { text: string; kind: MessageKind }

/** Play speeds, iterations per second. */
export const SPEEDS = [1, 2, 4, 8, 15, 30, 60] as const;

/** Which helpers the scene draws (the Show panel's checkboxes). */
export interface ShowOptions { axes: boolean; columns: boolean; ellipsoid: boolean; trail: boolean; overlays: boolean }

/** A solver's short name (registry SOLVER_INFO.short), for tight places: lane captions, the plot's legend, the readout. */
export function labelOf(s: SolverName): string {
  return SOLVER_INFO[s]?.short ?? String(s);
}

/** FK: joint sliders; IK: live IK (drag and the chain follows); step: step-through. */
export type Mode = 'fk' | 'ik' | 'step';
export const MODES: readonly Mode[] = ['fk', 'ik', 'step'];

/**
 * What the page calls the options' variant (core/ik/registry.ts variantOf): a preset's name, or
 * 'custom' when a layer differs from the preset.
 */
export type PageVariant = Variant | 'custom';

/** A race entry: a solver, which runs the page's variant, or a solver and a variant ('ccd:enhanced'). */
export type RaceEntry = SolverName | `${SolverName}:${Variant}`;

export type RunStatus = 'ready' | 'iterating' | 'converged' | 'stalled' | 'max-iterations' | 'unreachable' | 'fk';

export type Vec3 = [number, number, number];

/** One solver run as the panels see it (the app's IkSession has these and more). */
export interface SessionView {
  /** the recorded iteration shown (step-through) */
  readonly cursor: number;
  /** CCD joint updates shown into the next sweep (Sub-step), 0 otherwise */
  readonly sub: number;
  /** iterations recorded so far */
  readonly recorded: number;
  /** live IK: iterations since the last change */
  readonly liveIterations: number;
  /** the options the run uses, every one filled in */
  readonly options: SolverOptions;
  /** step-through: the iterations recorded */
  readonly history: { readonly length: number };
  /** step-through: writes the recorded errors into `out`, returns how many */
  errors(out: Float64Array): number;
  /** live IK: the last errors, oldest first (`liveCount` of them) */
  readonly liveErrors: Float64Array;
  readonly liveCount: number;
}

/** A scene lane (a race has several): its run. */
export interface LaneView { readonly session: SessionView }

/** The 3-D scene as the panels use it (the view's Viewport); null when WebGL is missing. */
export interface SceneView {
  /** the canvas's element, placed by the scene box */
  readonly element: HTMLElement;
  /** the target that the arrow keys and the target panel move */
  selected: number;
  readonly view: '3d' | 'top';
  setView(view: '3d' | 'top'): void;
  /** the scene's arrow keys; true when the key was used */
  handleKey(e: KeyboardEvent): boolean;
  /** each lane's rectangle in the canvas, CSS pixels */
  laneRects(): readonly { x: number; y: number; width: number; height: number }[];
}

/** The Jacobian at the pose shown and its singular values (J is 3 × n, row-major). */
export interface PoseJacobian { J: Float64Array; n: number; sigma: Float64Array }

/** The playground as its panels see it. Lane `i` defaults to 0, the first lane (the only one outside a race). */
export interface PlaygroundModel {
  // ── the chain ──
  /** preset name ('planar2') or 'imported:<name>' */
  readonly chainId: string;
  readonly description: ChainDescription | null;
  /** the first lane's skeleton: the pose shown */
  readonly skeleton: Skeleton | null;
  /** a skeleton of the chain at its home pose (link lengths, origins) */
  readonly reference: Skeleton | null;
  /** the chain moves in one plane normal to z (revolute axes along z, slides in the plane) */
  readonly planar: boolean;
  /** the analytic solver applies to this chain */
  readonly analyticOk: boolean;

  // ── the run ──
  readonly mode: Mode;
  readonly solver: SolverName;
  readonly isCcd: boolean;
  readonly variant: PageVariant;
  readonly race: readonly RaceEntry[] | null;
  readonly lanes: readonly LaneView[];
  /** the first lane's run */
  readonly main: SessionView | null;
  readonly playing: boolean;
  /** Play's speed, iterations per second (one of SPEEDS) */
  readonly speed: number;
  /** step-through: every lane has converged at the iteration shown, so Step does nothing */
  readonly converged: boolean;
  readonly iterationsPerFrame: number;
  /** work per frame, ms (0 before it is measured) */
  readonly frameMs: number;
  iteration(i?: number): number;
  error(i?: number): number;
  orientationError(i?: number): number;
  status(i?: number): RunStatus;
  /** what the status does not say (the recovery's search, why a run stalled); '' otherwise */
  statusDetail(i?: number): string;
  /** the trace to explain (live IK: the last iteration; step-through: the one shown); null in FK */
  trace(i?: number): StepTrace | null;
  poseJacobian(): PoseJacobian | null;
  /** a lane's caption: its solver, and its variant when two lanes run the same solver */
  laneLabel(i: number): string;
  /** the page's options over the variant's preset, every one filled in */
  effectiveOptions(): SolverOptions;
  /** the solver avoids the obstacles (the page switches obstacle avoidance on when there are some) */
  avoidsObstacles(): boolean;
  /** why the solver cannot work on this chain, or null */
  solverProblem(): string | null;

  // ── the goals and the scene ──
  /** how many targets (one per effector) */
  readonly goalCount: number;
  /** x, y, z of each target, metres */
  readonly targets: Float64Array;
  /** pose goals: each target's rotation (null: position goals) */
  readonly rotations: Float64Array | null;
  /** roll, pitch, yaw of each target, radians */
  readonly rpy: Float64Array;
  /** 1 for each locked joint variable */
  readonly locked: Uint8Array;
  readonly obstaclesOn: boolean;
  readonly obstacles: readonly Obstacle[];
  readonly show: ShowOptions;
  readonly theme: ThemeName;
  readonly viewport: SceneView | null;

  // ── actions ──
  step(): boolean;
  subStep(): boolean;
  stepBack(): boolean;
  goTo(iteration: number): void;
  togglePlay(): void;
  pause(): void;
  reset(): void;
  setSpeed(iterationsPerSecond: number): void;
  setVariant(variant: Variant): void;
  setLayer(key: LayerKey, on: boolean): void;
  /** false (and a message) when an option is refused */
  setOptions(partial: Record<string, unknown>): boolean;
  setRace(race: RaceEntry[] | null): void;
  setJoint(variable: number, value: number): void;
  setLocked(variable: number, on: boolean): void;
  /** false (and a message) when the target is out of range */
  setTarget(goal: number, p: ArrayLike<number>): boolean;
  setTargetRotation(goal: number, rpy: ArrayLike<number>): boolean;
  setPoseGoals(on: boolean): void;
  setObstacles(on: boolean): void;
  setObstacle(k: number, center: ArrayLike<number>, radius?: number): boolean;
  setShow(patch: Partial<ShowOptions>): void;
  frameCamera(): void;
  /** loads a chain (already validated); the previous one stays if it cannot be shown */
  load(config: { chainData: ChainDescription }): Promise<void>;
  /** the state changed outside an action (`scene`: also redraw) */
  changed(scene?: boolean): void;
  /** a message over the scene */
  message(text: string, kind?: MessageKind): void;

  // ── notifications (each returns an unsubscribe) ──
  /** after a change, throttled to about every 110 ms while something runs */
  onChange(fn: () => void): () => void;
  /** at every change and every frame that changed the state: for cheap readouts */
  onFrame(fn: () => void): () => void;
  onMessage(fn: (m: Message) => void): () => void;
}
