/**
 * The public shapes shared by the playground page, the embeddable chain widget (./widget.ts) and the
 * scripting interface `window.playground` (./README-scripting.md). Plain data only. The words they
 * use (Mode, PageVariant, RaceEntry, RunStatus, Vec3) are the panels' model's (src/ui/model.ts).
 */
import type { SolverName, SolverOptions, Variant } from '../core/ik/types';
import type { Mode, PageVariant, RaceEntry, RunStatus, Vec3 } from '../ui/model';

export type { SolverName, SolverOptions, Variant };
export type { Mode, PageVariant, RaceEntry, RunStatus, Vec3 };

/** The panels a widget can show beside its scene. */
export type PanelName = 'controls' | 'formula' | 'jacobian' | 'joints' | 'plot' | 'trace' | 'ellipsoid';
export const PANEL_NAMES: readonly PanelName[] = ['controls', 'formula', 'jacobian', 'joints', 'plot', 'trace', 'ellipsoid'];

/**
 * Configuration of an embedded chain widget (and the subset of the playground's state a link carries).
 * Every field but `chain` is optional; see DEFAULT_WIDGET_PANELS for the default panels.
 */
export interface ChainWidgetConfig {
  /** preset file name without `.json`, e.g. 'planar2' (public/chains/planar2.json) */
  chain: string;
  /** default: 'ccd' ('analytic' only applies to two-link chains) */
  solver?: SolverName;
  /** default: 'step' */
  mode?: Mode;
  /** the first effector's target, metres, world frame; default: a reachable point chosen per chain */
  target?: Vec3;
  /** the start pose, one number per joint variable (radians / metres); default: a gentle bend */
  q?: number[];
  /** 'lecture' (the default) or 'enhanced': the preset of the layers (src/core/ik/registry.ts); `options` apply over it */
  variant?: Variant;
  /** solver options over the variant's preset (src/core/ik/registry.ts); invalid values are reported, not used */
  options?: Partial<SolverOptions>;
  /** panels below the scene; default ['controls'] (the Step / Sub-step / Step back / Play / Reset bar) */
  panels?: PanelName[];
  /** two to four solvers racing side by side on the same chain and target (overrides `solver`); an entry may name a variant ('ccd:enhanced') */
  race?: RaceEntry[];
  /** show the chain's obstacle spheres (and hand them to the solvers) */
  obstacles?: boolean;
  /** scene height in CSS pixels; default 320 */
  height?: number;
}

/** The readable state of a playground or widget (what `window.playground.state()` returns). */
export interface PlaygroundState {
  /** preset file name ('planar2'), or 'imported:<name>' for an imported or edited chain */
  chain: string;
  /** solver by its CLI name ('ccd', 'dls', …) */
  solver: SolverName;
  /** 'lecture' (every layer off), 'enhanced' (the enhanced preset) or 'custom' (a layer differs from the preset) */
  variant: PageVariant;
  mode: Mode;
  /** iterations from the start pose to the pose shown */
  iteration: number;
  /** CCD joint updates shown into the next sweep (Sub-step), 0 otherwise */
  subStep: number;
  /** largest distance from an effector to its target, metres */
  error: number;
  /** largest orientation error of pose goals, radians (0 without pose goals) */
  orientationError: number;
  /** 'ready' | 'iterating' | 'converged' | 'stalled' | 'max-iterations' | 'unreachable' | 'fk' */
  status: RunStatus;
  playing: boolean;
  /** the joint variables shown (radians, metres) */
  q: number[];
  /** the first effector's target, metres */
  target: Vec3;
  /** one target per effector (multi-effector chains) */
  targets: Vec3[];
  /** pose goals: each target's roll, pitch, yaw (radians, R = Rz(yaw)·Ry(pitch)·Rx(roll)); null for position goals */
  rpy: Vec3[] | null;
  /** the obstacle spheres the solvers avoid (empty when obstacles are off): centre (m), radius (m) */
  obstacles: { center: Vec3; radius: number }[];
  /** the racing solvers, when racing, each with the variant its lane runs */
  race: { solver: SolverName; variant: PageVariant; iteration: number; error: number; status: RunStatus }[];
}
