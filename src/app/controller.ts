/**
 * Wires one playground (or one embedded widget): the chain, the solver session(s), the mode, the
 * targets, the frame loop, and the scene. Panels (src/ui) read it and call its actions; they are
 * told about changes at most ~10 times a second while something runs, at once otherwise.
 *
 * The frame loop (fixed budget): in live IK the lanes share FRAME_BUDGET_MS of work a frame, less what
 * updating the scene takes, each lane at most `iterationsPerFrame` iterations of its run (the
 * recovery layer's searches only count against the time); live IK has no iteration cap and goes on
 * while a target is not reached. In step-through, Play advances `speed` iterations per second through
 * the same `step()` that the Step button calls. The scene is redrawn only when something changed; the
 * readouts (onFrame) follow every frame, the other panels (onChange) at most ~10 times a second.
 */
import { Skeleton } from '../core/chain/skeleton';
import type { ChainDescription } from '../core/chain/types';
import { analyticSupport } from '../core/ik/analytic';
import { maxOrientationError } from '../core/ik/goals';
import { SOLVER_NAMES, type Obstacle, type SolverName, type SolverOptions, type StepTrace, type Variant } from '../core/ik/types';
import { LAYERS, LAYER_KEYS, SOLVER_INFO, VARIANTS, hasLayer, lectureStep, presetOptions, variantOf, type LayerKey } from '../core/ik/registry';
import { withDefaults } from '../core/ik/solve';
import { IkSession } from './session';
import { checkRace, parseRaceEntry } from './race';
import { isPreset, loadPreset, checkSize, errorMessage } from './chains';
import type { Mode, PageVariant, PlaygroundState, RaceEntry, RunStatus, Vec3 } from './types';
import { checkOptions, ITERATIONS_PER_FRAME_DEFAULT } from '../ui/params';
import type { Message, MessageKind, ShowOptions } from '../ui/model';
import { FrameLoop, isActive } from './frameLoop';
import * as goals from './goals';
import {
  capitalise, checkConfig, describeValue, reachOf, replayLink, rpyList, tidyOptions, withoutLayers,
  type LoadConfig,
} from './configuration';
import { createLane, displayScales, frameCamera, rebuildScenes, syncScene, updateEllipsoid, type Lane } from './sceneSync';
import { Viewport, type GizmoMode } from '../view/viewport';
import type { Surface } from '../view/surface';
import { PALETTES, type ThemeName } from '../view/palette';

export class Controller {
  readonly viewport: Viewport | null;
  chainId = '';
  description: ChainDescription | null = null;
  /** a skeleton of the chain at its home pose (for sizes, names, formulas) */
  reference: Skeleton | null = null;
  /** whether the analytic solver can solve this chain (found once per chain: panels ask on every update) */
  analyticOk = false;
  lanes: Lane[] = [];
  mode: Mode = 'step';
  solver: SolverName = 'ccd';
  /** the race's entries ('ccd', 'ccd:enhanced'), or null */
  race: RaceEntry[] | null = null;
  /**
   * The options set explicitly (by the panel, a link, a script), `variant` among them; the solvers
   * run withDefaults(options): the variant's preset with these over it. See laneOptions.
   */
  options: Partial<SolverOptions> = {};
  iterationsPerFrame = ITERATIONS_PER_FRAME_DEFAULT;
  targets: Float64Array = new Float64Array(3);
  rotations: Float64Array | null = null;
  rpy: Float64Array = new Float64Array(3);
  locked: Uint8Array = new Uint8Array(0);
  obstaclesOn = false;
  obstacles: Obstacle[] = [];
  homeQ: Float64Array = new Float64Array(0);
  planar = false;
  playing = false;
  speed = 8;
  show: ShowOptions = { axes: false, columns: true, ellipsoid: true, trail: true, overlays: true };
  theme: ThemeName = 'light';
  /** how many targets the chain has (one per effector) */
  goalCount = 1;
  loading: Promise<void> = Promise.resolve();
  private loadToken = 0;
  private columnScale = 1;
  private ellipsoidScale = 1;
  visible = true;
  /** the frame loop (frameLoop.ts): solving within a budget, the scene sync, the panels' notifications */
  private readonly loop: FrameLoop;
  private readonly messageListeners = new Set<(m: Message) => void>();
  private destroyed = false;

  constructor(surface: Surface | null, private readonly interactive = true) {
    // first: the viewport's constructor already asks for a redraw
    this.loop = new FrameLoop(this, () => syncScene(this));
    this.viewport = surface && surface.ok
      ? new Viewport(surface, PALETTES[this.theme], {
        invalidate: () => { this.loop.renderDirty = true; },
        onCamera: () => this.changed(false),
        onDrag: (goal, x, y, z, phase) => goals.dragTarget(this, goal, x, y, z, phase),
        onRotate: (goal, R, phase) => goals.rotateTarget(this, goal, R, phase),
        onObstacle: (k, x, y, z, phase) => goals.dragObstacle(this, k, x, y, z, phase),
        onNudge: (goal, dx, dy, dz) => goals.nudgeTarget(this, goal, dx, dy, dz),
        onSelect: () => this.changed(true),
      })
      : null;
  }

  /** work per frame (solve + sync + draw), ms, smoothed */
  get frameMs(): number { return this.loop.frameMs; }
  /** how many times the scene was drawn (it is drawn only when something changed) */
  get renderCount(): number { return this.loop.renderCount; }

  // ───────────────────────────── events ─────────────────────────────

  /** Called when something a panel shows has changed (throttled while running). Returns an unsubscribe. */
  onChange(fn: () => void): () => void { const l = this.loop.listeners; l.add(fn); return () => l.delete(fn); }
  /** Called at every change and after every frame that changed the state when onChange is not (it is throttled), so that cheap readouts and controls stay current; listeners of both see every state. */
  onFrame(fn: () => void): () => void { const l = this.loop.frameListeners; l.add(fn); return () => l.delete(fn); }
  onMessage(fn: (m: Message) => void): () => void { this.messageListeners.add(fn); return () => this.messageListeners.delete(fn); }
  message(text: string, kind: MessageKind = 'error'): void { for (const fn of this.messageListeners) fn({ text, kind }); }

  /**
   * Marks the state changed (`scene`: also redraw). The cheap widgets (onFrame: the readouts, the
   * Step button's state) follow at once, the other panels with the next frame.
   */
  changed(scene = true): void { this.loop.changed(scene); }

  get main(): IkSession | null { return this.lanes[0]?.session ?? null; }
  get skeleton(): Skeleton | null { return this.main?.skeleton ?? null; }
  get isCcd(): boolean { return this.solver === 'ccd'; }
  /** Something is moving (Play, live IK still solving, a drag): panels are then updated at most ~10×/s. */
  get running(): boolean {
    if (this.playing || (this.viewport?.isDragging ?? false)) return true;
    if (this.mode !== 'ik') return false;
    // live IK goes on until every target is reached (a stalled run still applies its rule)
    for (let i = 0; i < this.lanes.length; i++) if (this.lanes[i].session.liveStatus() !== 'converged') return true;
    return false;
  }

  // ───────────────────────────── loading ─────────────────────────────

  /**
   * Loads a configuration. Anything invalid gets a message and a sensible default; when the chain
   * itself cannot be loaded, the previous chain stays (or the default chain, on first load).
   */
  load(config: LoadConfig): Promise<void> {
    const token = ++this.loadToken;
    const run = async () => {
      let description: ChainDescription;
      let chainId: string;
      try {
        if (config.chainData) {
          description = checkSize(config.chainData);
          chainId = `imported:${description.name}`;
        } else {
          const name = config.chain ?? (this.description ? this.chainId : 'planar2');
          if (name === this.chainId && this.description) description = this.description;
          else if (name.startsWith('imported:') && this.description && `imported:${this.description.name}` === name) description = this.description;
          else description = await loadPreset(name);
          chainId = name;
        }
      } catch (e) {
        if (token !== this.loadToken) return;
        this.message(errorMessage(e));
        if (this.description) return;
        description = await loadPreset('planar2');
        chainId = 'planar2';
        config = {};
      }
      if (token !== this.loadToken || this.destroyed) return;
      this.apply(description, chainId, config);
    };
    this.loading = run().catch((e) => this.message(errorMessage(e)));
    return this.loading;
  }

  /** Checks the configuration (configuration.ts), then applies the plan; each message is told after. */
  private apply(description: ChainDescription, chainId: string, config: LoadConfig): void {
    const { plan, messages } = checkConfig(this, description, chainId, config);
    this.reference = plan.reference;
    this.analyticOk = plan.analyticOk;
    this.description = description;
    this.chainId = chainId;
    this.goalCount = plan.goalCount;
    this.pause();
    this.solver = plan.solver;
    this.race = plan.race;
    if (plan.mode) this.mode = plan.mode;
    if (plan.iterationsPerFrame !== undefined) this.iterationsPerFrame = plan.iterationsPerFrame;
    this.options = plan.options;
    this.homeQ = plan.homeQ;
    this.targets = plan.targets;
    this.rpy = plan.rpy;
    this.rotations = plan.rotations;
    this.locked = plan.locked;
    this.obstaclesOn = plan.obstaclesOn;
    this.obstacles = plan.obstacles;
    this.planar = plan.planar;

    if (plan.chainChanged && this.autoGizmo) this.gizmo = this.planar ? 'off' : 'translate';
    if (this.gizmo === 'rotate' && !this.rotations) this.gizmo = 'translate';
    if (this.viewport) this.viewport.gizmoMode = this.gizmo;
    this.buildLanes();
    if (this.viewport) {
      if (plan.chainChanged || config.camera === null) this.frameCamera();
      if (config.camera) this.viewport.setCamera(config.camera);
    }
    if (this.mode === 'step' && (config.iteration || config.sub)) {
      const m = replayLink(this.lanes, config.iteration ?? 0, config.sub ?? 0, this.isCcd && !this.race);
      if (m) messages.push(m);
    }
    for (const m of messages) this.message(m);
    this.changed();
  }

  reach(sk: Skeleton | null = this.reference): number { return reachOf(sk); }

  private buildLanes(): void {
    const description = this.description!;
    const entries = this.race && this.mode !== 'fk' ? this.race.map(parseRaceEntry) : [{ solver: this.solver, variant: null }];
    const q0 = this.homeQ;
    this.lanes = entries.map(({ solver: name, variant }) => createLane(
      new IkSession(description, name, this.laneOptions(name, variant), this.targets, this.rotations, this.obstacles, this.locked, q0),
      variant, this.targets, this.rotations, this.mode, this.show.axes));
    this.lanes.forEach((_, i) => goals.reportSolverProblem(this, i));
    const scales = displayScales(this.lanes[0], this.reach(this.lanes[0].session.skeleton), this.viewport?.selected ?? 0);
    this.columnScale = scales.column;
    this.ellipsoidScale = scales.ellipsoid;
    if (this.viewport) {
      const vp = this.viewport;
      vp.setLaneCount(this.lanes.length);
      rebuildScenes(vp, this.lanes, this.goalCount, this.obstacles, this.columnScale, this.ellipsoidScale);
      vp.targets = this.targets;
      vp.rotations = this.rotations;
      vp.obstacles = this.obstacles;
      vp.targetsEnabled = this.mode !== 'fk' && this.interactive;
      if (vp.selected >= this.goalCount) vp.selected = 0;
    }
  }

  /** The default camera for the chain: top view for planar chains, else a 3D view of the chain and its targets. */
  frameCamera(): void { frameCamera(this); }

  // ───────────────────────────── actions ─────────────────────────────

  /**
   * One iteration on every lane (Step). A lane that has converged takes none (its iteration stays);
   * when every lane has, Step says so and does nothing.
   */
  step(): boolean {
    if (this.mode !== 'step') this.setMode('step');
    if (this.converged) {
      this.message('Converged: every effector is within tolerance of its target, so Step does nothing. Move the target, or Reset.', 'info');
      this.changed(false);
      return false;
    }
    let ok = true;
    for (const l of this.lanes) {
      if (l.session.sub === 0 && l.session.status() === 'converged') continue;
      const r = l.session.step();
      if (!r.ok) { ok = false; if (r.message) this.message(this.race ? `${this.laneLabel(this.lanes.indexOf(l))}: ${r.message}` : r.message); }
    }
    this.changed();
    return ok;
  }

  /** Step-through: whether every lane's run has converged at the iteration shown (Step then does nothing). */
  get converged(): boolean {
    if (this.mode !== 'step' || this.lanes.length === 0) return false;
    return this.lanes.every((l) => l.session.sub === 0 && l.session.status() === 'converged');
  }

  /** One CCD joint update (Sub-step). */
  subStep(): boolean {
    if (this.mode !== 'step') this.setMode('step');
    if (!this.isCcd || this.race) { this.message('Sub-step shows CCD one joint at a time: choose the CCD solver (without a race).', 'info'); return false; }
    const main = this.main;
    if (!main) return false; // no chain yet (the first one still loading: the key works before it arrives)
    const r = main.subStep();
    if (!r.ok && r.message) this.message(r.message, 'info');
    this.changed();
    return r.ok;
  }

  stepBack(): boolean {
    if (this.mode !== 'step') return false;
    let moved = false;
    for (const l of this.lanes) moved = l.session.stepBack() || moved;
    this.changed();
    return moved;
  }

  /** Shows recorded iteration i on every lane (the scrubber). */
  goTo(i: number): void {
    for (const l of this.lanes) l.session.goTo(i);
    this.changed();
  }

  play(): void {
    if (this.mode !== 'step') this.setMode('step');
    if (this.lanes.every((l) => !isActive(l.session.status()))) {
      // finished runs: Play starts again from the start pose
      if (this.main && this.main.cursor === this.main.recorded && this.main.status() !== 'ready') {
        for (const l of this.lanes) l.session.goTo(0);
      }
      if (this.lanes.every((l) => !isActive(l.session.status()))) { this.changed(); return; }
    }
    this.playing = true;
    this.loop.startPlay();
    this.changed(false);
  }

  pause(): void {
    if (!this.playing) return;
    this.playing = false;
    this.changed(false);
  }

  togglePlay(): void { if (this.playing) this.pause(); else this.play(); }

  /** Back to the home pose, iteration 0 (Reset). */
  reset(): void {
    this.pause();
    for (const l of this.lanes) l.session.resetTo(this.homeQ);
    this.changed();
  }

  setMode(mode: Mode): void {
    if (mode === this.mode) return;
    this.pause();
    const wasRace = this.race && this.mode !== 'fk';
    this.mode = mode;
    if (this.race && ((mode === 'fk') !== !wasRace)) {
      const q = this.main ? Float64Array.from(this.main.skeleton.q) : this.homeQ;
      this.homeQ = q;
      this.buildLanes();
    }
    for (const l of this.lanes) { l.session.restart(); l.input.showTargets = mode !== 'fk'; }
    if (this.viewport) this.viewport.targetsEnabled = mode !== 'fk' && this.interactive;
    this.changed();
  }

  setSolver(name: SolverName): void {
    if (!SOLVER_NAMES.includes(name)) { this.message(`There is no solver "${String(name).slice(0, 30)}".`); return; }
    if (name === 'analytic' && this.reference) {
      const r = analyticSupport(this.reference);
      if (!r.ok) { this.message(capitalise(r.reason)); this.changed(false); return; }
    }
    this.pause();
    this.solver = name;
    if (this.race) { this.race = null; this.homeQ = Float64Array.from(this.main!.skeleton.q); this.buildLanes(); }
    else if (this.main) { this.main.setSolver(name, this.laneOptions(name, null)); goals.reportSolverProblem(this, 0); }
    this.changed();
  }

  /** Starts (2–4 entries: 'ccd', 'ccd:enhanced', …) or ends (null) a race. Every lane starts from the pose shown. */
  setRace(race: RaceEntry[] | null): void {
    this.pause();
    if (race) {
      const checked = checkRace(race, this.analyticOk);
      for (const m of checked.messages) this.message(m, 'info');
      if (!checked.entries) { this.message('Choose two to four solvers for a race.', 'info'); return; }
      race = checked.entries;
      this.solver = parseRaceEntry(race[0]).solver;
      if (this.mode === 'fk') this.mode = 'step';
    }
    this.race = race;
    if (this.main) this.homeQ = Float64Array.from(this.main.skeleton.q);
    this.buildLanes();
    this.frameCamera();
    this.changed();
  }

  /** Sets solver options (validated: bad values get a message and the previous value stays). */
  setOptions(partial: Record<string, unknown>): boolean {
    const { options, messages } = checkOptions(partial);
    for (const m of messages) this.message(m);
    if (messages.length) { this.changed(false); return false; }
    const { iterationsPerFrame, ...rest } = options;
    if (iterationsPerFrame !== undefined) this.iterationsPerFrame = iterationsPerFrame;
    this.options = tidyOptions({ ...this.options, ...rest });
    this.refreshOptions();
    return true;
  }

  /** The Variant box: every layer back to the preset of `variant` (the other options stay). */
  setVariant(variant: Variant): void {
    if (!(VARIANTS as readonly unknown[]).includes(variant)) { this.message(`The variant must be 'lecture' or 'enhanced'; got ${describeValue(variant)}.`); this.changed(false); return; }
    this.options = { ...withoutLayers(this.options), variant };
    this.refreshOptions();
  }

  /**
   * A layer's checkbox: on sets the layer's `on` value (registry LAYERS; a numeric layer's field then
   * edits it), off its `off` value, and switches off the layers that need it.
   */
  setLayer(key: LayerKey, on: boolean): void {
    const spec = LAYERS[key];
    if (!spec) { this.message(`There is no layer called ${describeValue(key)}.`); return; }
    const patch: Record<string, unknown> = { [key]: on ? spec.on : spec.off };
    if (!on) for (const k of LAYER_KEYS) if (LAYERS[k].requires === key) patch[k] = LAYERS[k].off;
    this.setOptions(patch);
  }

  /** Every lane's session takes the options again (a new run from the pose shown). */
  private refreshOptions(): void {
    this.pause();
    this.lanes.forEach((l, i) => { l.session.setOptions(this.laneOptions(l.session.solverName, l.variant)); goals.reportSolverProblem(this, i); });
    this.changed();
  }

  /** The options of a lane's entry: the page's, or (an entry naming a variant) that variant's preset with the page's other options. */
  private baseOptions(variant: Variant | null): Partial<SolverOptions> {
    return variant ? { ...withoutLayers(this.options), variant } : this.options;
  }

  /**
   * What a lane's solver runs with: its entry's options, and, when the scene has obstacles, the
   * obstacle-avoidance layer on (in either variant) for the solvers that have it (CCD, DLS).
   */
  laneOptions(solver: SolverName, variant: Variant | null): Partial<SolverOptions> {
    const base = this.baseOptions(variant);
    return this.avoidsObstacles(solver) ? { ...base, obstacleAvoidance: true } : base;
  }

  /** Whether the page switched obstacle avoidance on for this solver (obstacles in the scene, and the solver has the layer). */
  avoidsObstacles(solver: SolverName = this.solver): boolean {
    return this.obstacles.length > 0 && hasLayer(solver, 'obstacleAvoidance');
  }

  /** The variant of the solver shown, as the page names it: 'lecture', 'enhanced', or 'custom' when a layer differs from the preset (registry variantOf). */
  get variant(): PageVariant { return variantOf(this.solver, withDefaults(this.options)); }

  /** The variant lane i runs (its entry's, else the page's), without the obstacle avoidance the page adds. */
  laneVariant(i = 0): PageVariant {
    const l = this.lanes[i];
    if (!l) return this.variant;
    return variantOf(l.session.solverName, withDefaults(this.baseOptions(l.variant)));
  }

  /** The options the panel shows: the page's, complete (the obstacle avoidance the page adds is not among them). */
  effectiveOptions(): SolverOptions { return withDefaults(this.options); }

  /** A lane's name: the solver's short name, with its variant when another lane runs the same solver ("CCD (enhanced)"). */
  laneLabel(i: number): string {
    const l = this.lanes[i];
    if (!l) return '';
    const name = SOLVER_INFO[l.session.solverName].short;
    const twin = this.lanes.some((o, j) => j !== i && o.session.solverName === l.session.solverName);
    return twin ? `${name} (${this.laneVariant(i)})` : name;
  }

  /**
   * The message of a lane whose solver cannot work on this chain (the session's solverError, e.g.
   * lecture FABRIK on a prismatic joint), with the way out; null when it works.
   */
  solverProblem(i = 0): string | null {
    const s = this.lanes[i]?.session;
    const error = s?.solverError;
    if (!s || !error) return null;
    // the lecture variant refuses some chains (FABRIK: joints other than hinges, pose goals) that the enhanced one solves
    const fix = lectureStep(s.solverName, s.options) && s.worksEnhanced() ? ' Choose Enhanced in the Variant box (Solver panel) to solve this chain with it.' : '';
    return `${this.race ? this.laneLabel(i) : SOLVER_INFO[s.solverName].label}: ${capitalise(error)}${fix}`;
  }

  // ───────────────────────────── goals (goals.ts) ─────────────────────────────

  /** Moves target k (world, metres). Invalid coordinates get a message and the target stays. */
  setTarget(k: number, p: ArrayLike<number>): boolean { return goals.setTarget(this, k, p); }
  /** Sets target k's orientation (roll, pitch, yaw, radians) and turns pose goals on. */
  setTargetRotation(k: number, rpy: ArrayLike<number>): boolean { return goals.setTargetRotation(this, k, rpy); }
  /** Position-only goals, or pose goals (position and orientation). */
  setPoseGoals(on: boolean): void { goals.setPoseGoals(this, on); }
  /** FK: sets joint variable v of the main lane (clamped to its limits). */
  setJoint(v: number, value: number): void { goals.setJoint(this, v, value); }
  /** Sets the whole pose (clamped), starting a new run from it. */
  setPose(q: ArrayLike<number>): boolean { return goals.setPose(this, q); }
  setLocked(v: number, on: boolean): void { goals.setLocked(this, v, on); }
  setObstacles(on: boolean): void { goals.setObstacles(this, on); }
  /** Moves and/or resizes obstacle k (centre in metres, world frame; radius > 0); invalid numbers get a message and the obstacle stays. */
  setObstacle(k: number, center: ArrayLike<number>, radius = this.obstacles[k]?.radius ?? 0): boolean { return goals.setObstacle(this, k, center, radius); }

  /** The scene's gizmo on the selected target: off, move (arrows, planes) or turn (rings; pose goals). */
  gizmo: GizmoMode = 'off';
  /** the playground page: a new chain gets the move gizmo in 3D, none for planar chains (top view) */
  autoGizmo = false;
  setGizmo(mode: GizmoMode): void {
    if (mode === 'rotate' && !this.rotations) {
      this.setPoseGoals(true);
      if (!this.rotations) return;
      this.message('Pose goals are on: the effector now matches the target\'s orientation as well as its position.', 'info');
    }
    this.gizmo = mode;
    if (this.viewport) this.viewport.gizmoMode = mode;
    this.changed();
  }

  setShow(patch: Partial<ShowOptions>): void {
    this.show = { ...this.show, ...patch };
    for (const l of this.lanes) l.input.showAxes = this.show.axes;
    this.changed();
  }

  setTheme(theme: ThemeName): void {
    if (theme === this.theme) return;
    this.theme = theme;
    const vp = this.viewport;
    if (vp) {
      vp.setPalette(PALETTES[theme]);
      rebuildScenes(vp, this.lanes, this.goalCount, this.obstacles, this.columnScale, this.ellipsoidScale);
    }
    this.changed();
  }

  setSpeed(s: number): void {
    if (Number.isFinite(s) && s > 0 && s <= 1000) this.speed = s;
    this.changed(false);
  }

  // ───────────────────────────── reading ─────────────────────────────

  /** The status of lane i (mode-aware). */
  status(i = 0): RunStatus {
    const s = this.lanes[i]?.session;
    if (!s) return 'ready';
    if (this.mode === 'fk') return 'fk';
    return this.mode === 'ik' ? s.liveStatus() : s.status();
  }

  /**
   * What lane i's status does not say (data-testid="status-detail"): the recovery's search in live
   * IK, why a stalled run makes no progress, the iteration cap; '' otherwise (IkSession.statusDetail).
   */
  statusDetail(i = 0): string {
    const s = this.lanes[i]?.session;
    if (!s || this.mode === 'fk') return '';
    return s.statusDetail(this.mode === 'ik');
  }

  iteration(i = 0): number {
    const s = this.lanes[i]?.session;
    if (!s) return 0;
    return this.mode === 'ik' ? s.liveIterations : s.cursor;
  }

  error(i = 0): number {
    const s = this.lanes[i]?.session;
    if (!s) return 0;
    return this.mode === 'step' ? s.error : livePositionError(s);
  }

  /** Largest orientation error of lane i's pose goals, radians (0 without them). */
  orientationError(i = 0): number {
    const s = this.lanes[i]?.session;
    if (!s || !this.rotations) return 0;
    return this.mode === 'step' ? s.orientationError : maxOrientationError(s.problem);
  }

  /** The trace explaining what is shown on lane i (the last iteration, or the partial sweep). */
  trace(i = 0): StepTrace | null {
    const s = this.lanes[i]?.session;
    if (!s || this.mode === 'fk') return null;
    return this.mode === 'ik' ? s.liveTrace : s.trace;
  }

  state(): PlaygroundState {
    const s = this.main;
    const t: Vec3[] = [];
    for (let k = 0; k < this.goalCount; k++) t.push([this.targets[3 * k], this.targets[3 * k + 1], this.targets[3 * k + 2]]);
    return {
      chain: this.chainId,
      solver: this.solver,
      variant: this.variant,
      mode: this.mode,
      iteration: this.iteration(),
      subStep: this.mode === 'step' ? s?.sub ?? 0 : 0,
      error: this.error(),
      orientationError: this.orientationError(),
      status: this.status(),
      playing: this.playing,
      q: s ? Array.from(s.skeleton.q) : [],
      target: t[0] ?? [0, 0, 0],
      targets: t,
      rpy: this.rotations ? rpyList(this.rpy) : null,
      obstacles: this.obstacles.map((o) => ({ center: [o.center[0], o.center[1], o.center[2]] as Vec3, radius: o.radius })),
      race: this.race ? this.lanes.map((l, i) => ({ solver: l.session.solverName, variant: this.laneVariant(i), iteration: this.iteration(i), error: this.error(i), status: this.status(i) })) : [],
    };
  }

  /**
   * The options a link carries, and its variant: the explicit options over the preset ('lecture',
   * 'enhanced'); for 'custom', every layer that differs from the lecture variant (which a link
   * without a preset starts from), so that the link rebuilds exactly these options.
   */
  linkOptions(): { variant: PageVariant; options: Record<string, number | string | boolean> } {
    const variant = this.variant;
    const out: Record<string, unknown> = variant === 'custom' ? withoutLayers(this.options) : { ...this.options };
    delete out.variant;
    if (variant === 'custom') {
      const now = withDefaults(this.options) as unknown as Record<string, unknown>;
      const lecture = presetOptions('lecture') as unknown as Record<string, unknown>;
      for (const k of LAYER_KEYS) if (now[k] !== lecture[k]) out[k] = now[k];
    }
    if (this.iterationsPerFrame !== ITERATIONS_PER_FRAME_DEFAULT) out.iterationsPerFrame = this.iterationsPerFrame;
    const options: Record<string, number | string | boolean> = {};
    for (const [k, v] of Object.entries(out)) if (typeof v === 'number' || typeof v === 'string' || typeof v === 'boolean') options[k] = v;
    return { variant, options };
  }

  /** What a link needs to rebuild the picture. */
  linkState(): Omit<LoadConfig, 'variant'> & { chainId: string; variant: PageVariant } {
    const s = this.main;
    const t: Vec3[] = [];
    for (let k = 0; k < this.goalCount; k++) t.push([this.targets[3 * k], this.targets[3 * k + 1], this.targets[3 * k + 2]]);
    const locked: number[] = [];
    this.locked.forEach((x, v) => { if (x) locked.push(v); });
    const q = this.mode === 'step' && s ? Array.from(s.q0) : s ? Array.from(s.skeleton.q) : [];
    const link = this.linkOptions();
    return {
      chainId: this.chainId,
      chain: this.chainId,
      chainData: this.chainId.startsWith('imported:') ? this.description ?? undefined : undefined,
      solver: this.solver,
      race: this.race,
      mode: this.mode,
      q,
      targets: t,
      rpy: this.rotations ? rpyList(this.rpy) : null,
      iteration: this.mode === 'step' ? s?.cursor ?? 0 : 0,
      sub: this.mode === 'step' ? s?.sub ?? 0 : 0,
      variant: link.variant,
      options: link.options as LoadConfig['options'],
      locked,
      obstacles: this.obstaclesOn,
      obstacleList: this.obstacles.map((o) => ({ center: [o.center[0], o.center[1], o.center[2]] as Vec3, radius: o.radius })),
      camera: this.viewport?.getCamera() ?? null,
    };
  }

  // ───────────────────────────── frame loop (frameLoop.ts) ─────────────────────────────

  /**
   * Runs `n` frames of the loop at once, `dtMs` apart, without telling the panels (for tests that
   * measure what one frame allocates, and for scripts). Returns how many frames were drawn.
   */
  advanceFrames(n: number, draw = true, dtMs = 1000 / 60): number { return this.loop.advanceFrames(n, draw, dtMs); }

  /** Brings the panels and readouts up to date now, without drawing (after a script's call). */
  syncPanels(): void { this.loop.syncPanels(); }

  /** Draws right away (for tests and screenshots that need the newest frame). */
  flush(): void { this.loop.flush(); }

  /** J (3 × dof, position rows) of the selected goal's effector at the pose shown, with its σ and U (3×3). */
  poseJacobian(): { J: Float64Array; n: number; sigma: Float64Array; U: Float64Array; effector: number } | null {
    const lane = this.lanes[0];
    if (!lane) return null;
    updateEllipsoid(lane, this.viewport?.selected ?? 0);
    const ws = lane.ellipsoid;
    return { J: ws.J, n: lane.session.skeleton.dof, sigma: ws.sigma, U: ws.U, effector: ws.effectorList[0] };
  }

  destroy(): void {
    this.destroyed = true;
    this.loop.stop();
    this.viewport?.dispose();
    this.messageListeners.clear();
  }
}

// ───────────────────────────── helpers ─────────────────────────────



function livePositionError(s: IkSession): number {
  let e = 0;
  const E = s.skeleton.effectorFrame;
  for (const g of s.problem.goals) {
    const b = 16 * g.effector;
    e = Math.max(e, Math.hypot(g.position[0] - E[b + 12], g.position[1] - E[b + 13], g.position[2] - E[b + 14]));
  }
  return e;
}

export { isPreset };
export type { LoadConfig } from './configuration';
export { JACOBIAN_SOLVERS } from './sceneSync';
export { FRAME_BUDGET_MS, isActive } from './frameLoop';
