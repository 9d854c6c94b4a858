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
import { defaultObstacles, defaultPoses, isPlanar } from '../core/chain/defaults';
import { rotationFromRpy, rpyFromRotation } from '../core/math/transform';
import { analyticSupport } from '../core/ik/analytic';
import { maxOrientationError } from '../core/ik/goals';
import { SOLVER_NAMES, type Obstacle, type SolverName, type SolverOptions, type StepTrace, type Variant } from '../core/ik/types';
import { LAYERS, LAYER_KEYS, SOLVER_INFO, VARIANTS, hasLayer, lectureStep, presetOptions, variantOf, type LayerKey } from '../core/ik/registry';
import { withDefaults } from '../core/ik/solve';
import { IkSession, MAX_RECORDED } from './session';
import { checkRace, parseRaceEntry } from './race';
import { isPreset, loadPreset, checkSize, errorMessage } from './chains';
import type { Mode, PageVariant, PlaygroundState, RaceEntry, RunStatus, Vec3 } from './types';
import { checkOptions, ITERATIONS_PER_FRAME_DEFAULT } from '../ui/params';
import type { Message, MessageKind, ShowOptions } from '../ui/model';
import { createLane, displayScales, frameCamera, rebuildScenes, syncScene, updateEllipsoid, type Lane } from './sceneSync';
import { Viewport, type CameraState, type DragPhase, type GizmoMode } from '../view/viewport';
import type { Surface } from '../view/surface';
import { PALETTES, type ThemeName } from '../view/palette';

/** Everything a playground can be loaded with (a link, a widget config, a script). */
export interface LoadConfig {
  chain?: string;
  /** an imported or edited chain (validated), shown as 'imported:<name>' */
  chainData?: ChainDescription;
  solver?: SolverName;
  mode?: Mode;
  q?: number[];
  target?: Vec3;
  targets?: Vec3[];
  rpy?: Vec3[] | null;
  iteration?: number;
  sub?: number;
  /**
   * 'lecture' or 'enhanced': the layers go back to that variant's preset (registry.ts), then
   * `options` apply over it. Without it, the page keeps its variant.
   */
  variant?: Variant;
  options?: Partial<SolverOptions> & { iterationsPerFrame?: number };
  locked?: number[];
  obstacles?: boolean;
  /** the obstacle spheres themselves (moved by a student); implies `obstacles: true` */
  obstacleList?: { center: Vec3; radius: number }[];
  /** two to four entries: a solver ('ccd', runs the page's variant) or a solver and a variant ('ccd:enhanced') */
  race?: RaceEntry[] | null;
  camera?: CameraState | null;
}

/**
 * A frame's own work in live IK (solving and updating the scene, not three.js's drawing), ms: 1 ms
 * under the 8 ms a frame may take, for the loop's own overhead and the spread of one iteration's time
 * (the solving stops before an iteration that would overrun, judging by the frame's earlier ones).
 */
export const FRAME_BUDGET_MS = 7;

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
  /** work per frame (solve + sync + draw), ms, smoothed */
  frameMs = 0;
  /** how many times the scene was drawn (it is drawn only when something changed) */
  renderCount = 0;
  /** frames that updated the scene without drawing it (advanceFrames with draw = false) */
  private syncCount = 0;
  /** how many targets the chain has (one per effector) */
  goalCount = 1;
  loading: Promise<void> = Promise.resolve();
  private loadToken = 0;
  private columnScale = 1;
  private ellipsoidScale = 1;
  private dirty = true;
  private renderDirty = true;
  private pending = false;
  private lastNotify = 0;
  private acc = 0;
  private lastTime = 0;
  private raf = 0;
  visible = true;
  private readonly listeners = new Set<() => void>();
  private readonly frameListeners = new Set<() => void>();
  /** the time updating the scene takes (sync), ms, smoothed: live IK's solving gets the rest of the frame */
  private syncMs = 0;
  private syncSamples = 0;
  private readonly messageListeners = new Set<(m: Message) => void>();
  private destroyed = false;

  constructor(surface: Surface | null, private readonly interactive = true) {
    this.viewport = surface && surface.ok
      ? new Viewport(surface, PALETTES[this.theme], {
        invalidate: () => { this.renderDirty = true; },
        onCamera: () => this.changed(false),
        onDrag: (goal, x, y, z, phase) => this.dragTarget(goal, x, y, z, phase),
        onRotate: (goal, R, phase) => this.rotateTarget(goal, R, phase),
        onObstacle: (k, x, y, z, phase) => this.dragObstacle(k, x, y, z, phase),
        onNudge: (goal, dx, dy, dz) => this.nudgeTarget(goal, dx, dy, dz),
        onSelect: () => this.changed(true),
      })
      : null;
    this.lastTime = performance.now();
    this.raf = requestAnimationFrame(this.tick);
  }

  // ───────────────────────────── events ─────────────────────────────

  /** Called when something a panel shows has changed (throttled while running). Returns an unsubscribe. */
  onChange(fn: () => void): () => void { this.listeners.add(fn); return () => this.listeners.delete(fn); }
  /** Called at every change and after every frame that changed the state when onChange is not (it is throttled), so that cheap readouts and controls stay current; listeners of both see every state. */
  onFrame(fn: () => void): () => void { this.frameListeners.add(fn); return () => this.frameListeners.delete(fn); }
  onMessage(fn: (m: Message) => void): () => void { this.messageListeners.add(fn); return () => this.messageListeners.delete(fn); }
  message(text: string, kind: MessageKind = 'error'): void { for (const fn of this.messageListeners) fn({ text, kind }); }

  /**
   * Marks the state changed (`scene`: also redraw). The cheap widgets (onFrame: the readouts, the
   * Step button's state) follow at once, the other panels with the next frame.
   */
  changed(scene = true): void {
    if (scene) this.dirty = true;
    this.renderDirty = true;
    this.pending = true;
    for (const fn of this.frameListeners) fn();
  }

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

  private anyActive(): boolean {
    for (let i = 0; i < this.lanes.length; i++) if (isActive(this.lanes[i].session.status())) return true;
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

  private apply(description: ChainDescription, chainId: string, config: LoadConfig): void {
    const messages: string[] = [];
    const chainChanged = description !== this.description;
    const sk = new Skeleton(description);
    this.reference = sk;
    this.analyticOk = analyticSupport(sk).ok;
    this.description = description;
    this.chainId = chainId;
    this.goalCount = Math.max(1, sk.effectorCount);
    this.pause();

    // solver(s)
    let solver = config.solver ?? (chainChanged && !this.main ? 'ccd' : this.solver);
    if (!SOLVER_NAMES.includes(solver)) { messages.push(`There is no solver "${String(solver).slice(0, 30)}".`); solver = 'ccd'; }
    let race: RaceEntry[] | null = config.race === undefined ? this.race : config.race;
    if (race) {
      const checked = checkRace(race, this.analyticOk);
      messages.push(...checked.messages);
      race = checked.entries;
      if (!race) messages.push('A race needs two to four solvers.');
    }
    if (solver === 'analytic' && !this.analyticOk) {
      const r = analyticSupport(sk);
      messages.push(`${r.ok ? '' : capitalise(r.reason)} Using CCD instead.`);
      solver = 'ccd';
    }
    this.solver = race ? parseRaceEntry(race[0]).solver : solver;
    this.race = race;
    if (config.mode) this.mode = config.mode;

    // options: the variant stays (across chains, and when a script sets other options) unless one is given
    let explicit: Partial<SolverOptions>;
    if (config.options) {
      const { options, messages: m } = checkOptions({ ...config.options });
      messages.push(...m);
      const { iterationsPerFrame, ...rest } = options;
      if (iterationsPerFrame !== undefined) this.iterationsPerFrame = iterationsPerFrame;
      explicit = rest.variant === undefined && this.options.variant ? { variant: this.options.variant, ...rest } : rest;
    } else explicit = chainChanged ? (this.options.variant ? { variant: this.options.variant } : {}) : this.options;
    if (config.variant !== undefined) {
      // a variant given: its preset of the layers, then the options given with it
      const ok = (VARIANTS as readonly unknown[]).includes(config.variant);
      if (!ok) messages.push(`The variant must be 'lecture' or 'enhanced'; got ${describeValue(config.variant)}. Using the lecture variant.`);
      explicit = { ...(config.options ? explicit : withoutLayers(explicit)), variant: ok ? config.variant : 'lecture' };
    }
    this.options = tidyOptions(explicit);

    // poses
    const defaults = defaultPoses(sk);
    this.homeQ = defaults.home;
    if (config.q) {
      if (config.q.length !== sk.dof) messages.push(`The pose has ${config.q.length} value${config.q.length === 1 ? '' : 's'}; chain "${sk.name}" has ${sk.dof} joint variables. Using its default pose.`);
      else if (!config.q.every((x) => Number.isFinite(x) && Math.abs(x) <= 1000)) messages.push('The pose has a value that is not a finite number within ±1000; using the default pose.');
      else this.homeQ = Float64Array.from(config.q);
    } else if (!chainChanged && this.main && !config.chain && !config.chainData) {
      this.homeQ = Float64Array.from(this.main.q0);
    }

    // targets: one per effector
    const G = this.goalCount;
    const targets = new Float64Array(3 * G);
    targets.set(defaults.targets.subarray(0, 3 * G));
    if (!chainChanged && this.targets.length === 3 * G) targets.set(this.targets);
    const given = config.targets ?? (config.target ? [config.target] : null);
    if (given) {
      const bound = Math.max(50 * this.reach(sk), 10);
      given.slice(0, G).forEach((t, k) => {
        const ok = Array.isArray(t) && t.length === 3 && t.every((x) => typeof x === 'number' && Number.isFinite(x) && Math.abs(x) <= bound);
        if (ok) targets.set(t, 3 * k);
        else messages.push(`Target ${G > 1 ? `${k + 1} ` : ''}must be three finite numbers within ±${formatNum(bound)} m; got ${describeVec(t)}. Using the default target.`);
      });
      if (given.length > G) messages.push(`Chain "${sk.name}" has ${G} effector${G === 1 ? '' : 's'}; the extra targets were ignored.`);
    }
    this.targets = targets;

    // pose goals (orientation)
    const rpyIn = config.rpy === undefined ? (chainChanged ? null : this.rotations ? rpyList(this.rpy) : null) : config.rpy;
    if (rpyIn) {
      const rpy = new Float64Array(3 * G);
      rpy.set(defaults.rpy.subarray(0, 3 * G));
      rpyIn.slice(0, G).forEach((r, k) => {
        if (Array.isArray(r) && r.length === 3 && r.every((x) => Number.isFinite(x) && Math.abs(x) <= 100)) rpy.set(r, 3 * k);
        else messages.push('A target rotation must be three finite angles (radians); using the default.');
      });
      this.rpy = rpy;
      this.rotations = new Float64Array(9 * G);
      for (let k = 0; k < G; k++) rotationFromRpy(this.rpy, 3 * k, this.rotations, 9 * k);
    } else {
      this.rpy = Float64Array.from(defaults.rpy.subarray(0, 3 * G));
      this.rotations = null;
    }

    // locks
    this.locked = new Uint8Array(sk.dof);
    const locked = config.locked ?? (chainChanged ? [] : null);
    if (locked) {
      for (const v of locked) {
        if (Number.isInteger(v) && v >= 0 && v < sk.dof) this.locked[v] = 1;
        else { messages.push(`Joint variable ${v} does not exist in chain "${sk.name}" (it has ${sk.dof}); it was not locked.`); break; }
      }
    } else if (this.main && this.main.problem.locked.length === sk.dof) this.locked.set(this.main.problem.locked);

    if (config.obstacles !== undefined) this.obstaclesOn = config.obstacles;
    const list = config.obstacleList;
    const kept = !chainChanged && this.obstaclesOn && this.obstacles.length > 0 && config.obstacles === undefined ? this.obstacles : null;
    this.obstacles = kept ?? (this.obstaclesOn ? defaultObstacles(sk, this.homeQ, this.targets) : []);
    if (list) {
      const bound = Math.max(50 * this.reach(sk), 10);
      const ok = Array.isArray(list) && list.length <= 16 && list.every((o) => o && Array.isArray(o.center) && o.center.length === 3
        && o.center.every((x) => Number.isFinite(x) && Math.abs(x) <= bound) && Number.isFinite(o.radius) && o.radius > 0 && o.radius <= bound);
      if (ok) { this.obstaclesOn = list.length > 0; this.obstacles = list.map((o) => ({ center: [o.center[0], o.center[1], o.center[2]], radius: o.radius })); }
      else messages.push(`Obstacles must be at most 16 spheres, each a centre of three finite numbers within ±${formatNum(bound)} m and a positive radius; the default obstacle is used.`);
    }
    this.planar = isPlanar(sk);

    if (chainChanged && this.autoGizmo) this.gizmo = this.planar ? 'off' : 'translate';
    if (this.gizmo === 'rotate' && !this.rotations) this.gizmo = 'translate';
    if (this.viewport) this.viewport.gizmoMode = this.gizmo;
    this.buildLanes();

    // camera
    if (this.viewport) {
      if (chainChanged || config.camera === null) this.frameCamera();
      if (config.camera) this.viewport.setCamera(config.camera);
    }

    // replay a link's iterations (bounded in time; the page stays responsive)
    if (this.mode === 'step' && (config.iteration || config.sub)) {
      const t0 = performance.now();
      const want = Math.min(config.iteration ?? 0, MAX_RECORDED);
      let done = 0;
      for (; done < want; done++) {
        if (performance.now() - t0 > 3000) { messages.push(`Replaying the link took too long; showing iteration ${done} of ${want}.`); break; }
        let ok = true;
        for (const l of this.lanes) ok = l.session.step().ok && ok;
        if (!ok) break;
      }
      if (done === want && config.sub && this.isCcd && !this.race) {
        const total = this.main!.sweepLength();
        for (let k = 0; k < Math.min(config.sub, Math.max(0, total - 1)); k++) this.main!.subStep();
      }
    }
    for (const m of messages) this.message(m);
    this.changed();
  }

  reach(sk: Skeleton | null = this.reference): number {
    if (!sk) return 1;
    let r = 0;
    for (let k = 0; k < sk.effectorCount; k++) r = Math.max(r, sk.reachUpperBound(k));
    return Number.isFinite(r) && r > 1e-6 ? r : 1;
  }

  private buildLanes(): void {
    const description = this.description!;
    const entries = this.race && this.mode !== 'fk' ? this.race.map(parseRaceEntry) : [{ solver: this.solver, variant: null }];
    const q0 = this.homeQ;
    this.lanes = entries.map(({ solver: name, variant }) => createLane(
      new IkSession(description, name, this.laneOptions(name, variant), this.targets, this.rotations, this.obstacles, this.locked, q0),
      variant, this.targets, this.rotations, this.mode, this.show.axes));
    this.lanes.forEach((_, i) => this.reportSolverError(i));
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
    this.acc = 1; // the first iteration right away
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
    else if (this.main) { this.main.setSolver(name, this.laneOptions(name, null)); this.reportSolverError(0); }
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
    this.lanes.forEach((l, i) => { l.session.setOptions(this.laneOptions(l.session.solverName, l.variant)); this.reportSolverError(i); });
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

  private reportSolverError(i: number): void {
    const m = this.solverProblem(i);
    if (m) this.message(m);
  }

  /** Moves target k (world, metres). Invalid coordinates get a message and the target stays. */
  setTarget(k: number, p: ArrayLike<number>): boolean {
    if (!(k >= 0 && k < this.goalCount)) { this.message(`There is no target ${k + 1}; this chain has ${this.goalCount}.`); return false; }
    const bound = Math.max(50 * this.reach(), 10);
    if (!p || p.length !== 3 || ![0, 1, 2].every((i) => typeof p[i] === 'number' && Number.isFinite(p[i]) && Math.abs(p[i]) <= bound)) {
      this.message(`A target must be three finite numbers within ±${formatNum(bound)} m; got ${describeVec(p)}. The target was not moved.`);
      this.changed(false);
      return false;
    }
    this.targets[3 * k] = p[0]; this.targets[3 * k + 1] = p[1]; this.targets[3 * k + 2] = p[2];
    this.targetsMoved();
    return true;
  }

  /** Sets target k's orientation (roll, pitch, yaw, radians) and turns pose goals on. */
  setTargetRotation(k: number, rpy: ArrayLike<number>): boolean {
    if (![0, 1, 2].every((i) => Number.isFinite(rpy[i]) && Math.abs(rpy[i]) <= 100)) { this.message('A rotation must be three finite angles.'); return false; }
    if (!this.rotations) { this.setPoseGoals(true); }
    this.rpy[3 * k] = rpy[0]; this.rpy[3 * k + 1] = rpy[1]; this.rpy[3 * k + 2] = rpy[2];
    rotationFromRpy(this.rpy, 3 * k, this.rotations!, 9 * k);
    this.targetsMoved();
    return true;
  }

  /** Position-only goals, or pose goals (position and orientation). */
  setPoseGoals(on: boolean): void {
    if (on === (this.rotations !== null)) return;
    this.pause();
    if (on) {
      if (this.solver === 'analytic') { this.message('The analytic two-link solver solves positions only.', 'info'); return; }
      this.rotations = new Float64Array(9 * this.goalCount);
      for (let k = 0; k < this.goalCount; k++) rotationFromRpy(this.rpy, 3 * k, this.rotations, 9 * k);
    } else {
      this.rotations = null;
      if (this.gizmo === 'rotate') { this.gizmo = 'translate'; if (this.viewport) this.viewport.gizmoMode = 'translate'; }
    }
    this.lanes.forEach((l, i) => { l.session.setGoals(this.targets, this.rotations); l.input.rotations = this.rotations; this.reportSolverError(i); });
    this.changed();
  }

  private targetsMoved(): void {
    if (this.mode === 'step') this.pause();
    const live = this.mode === 'ik';
    for (let i = 0; i < this.lanes.length; i++) this.lanes[i].session.targetsChanged(live);
    this.changed();
  }

  private rotateTarget(goal: number, R: Float64Array, phase: DragPhase): void {
    if (!this.rotations || !(goal >= 0 && goal < this.goalCount)) return;
    if (phase === 'start') { this.pause(); return; }
    // roll, pitch, yaw of R (row-major), rounded to 1e-4 rad for short links
    const r = (v: number) => Math.round(v * 1e4) / 1e4;
    const [roll, pitch, yaw] = rpyFromRotation(R, 0, 3, 1, new Float64Array(3), 0);
    if (![roll, pitch, yaw].every(Number.isFinite)) return;
    this.rpy[3 * goal] = r(roll); this.rpy[3 * goal + 1] = r(pitch); this.rpy[3 * goal + 2] = r(yaw);
    rotationFromRpy(this.rpy, 3 * goal, this.rotations, 9 * goal);
    this.targetsMoved();
  }

  private dragObstacle(k: number, x: number, y: number, z: number, phase: DragPhase): void {
    const o = this.obstacles[k];
    if (!o || ![x, y, z].every(Number.isFinite)) return;
    if (phase === 'start') this.pause();
    const r = (v: number) => Math.round(v * 1e4) / 1e4;
    this.setObstacle(k, [r(x), r(y), r(z)], o.radius);
  }

  private dragTarget(goal: number, x: number, y: number, z: number, phase: DragPhase): void {
    const r = (v: number) => Math.round(v * 1e4) / 1e4; // 0.1 mm: short, exact links
    if (![x, y, z].every(Number.isFinite)) return;
    this.targets[3 * goal] = r(x); this.targets[3 * goal + 1] = r(y); this.targets[3 * goal + 2] = r(z);
    if (phase === 'start') this.pause();
    this.targetsMoved();
  }

  private nudgeTarget(goal: number, dx: number, dy: number, dz: number): void {
    const r = (v: number) => Math.round(v * 1e4) / 1e4;
    const t = this.targets;
    this.setTarget(goal, [r(t[3 * goal] + dx), r(t[3 * goal + 1] + dy), r(t[3 * goal + 2] + dz)]);
  }

  /** FK: sets joint variable v of the main lane (clamped to its limits). */
  setJoint(v: number, value: number): void {
    const s = this.main;
    if (!s || !(v >= 0 && v < s.skeleton.dof) || !Number.isFinite(value)) return;
    const q = Float64Array.from(s.skeleton.q);
    q[v] = value;
    for (const l of this.lanes) { l.session.setPose(q); l.session.restart(); }
    if (this.mode === 'fk') this.homeQ = Float64Array.from(s.skeleton.q);
    this.changed();
  }

  /** Sets the whole pose (clamped), starting a new run from it. */
  setPose(q: ArrayLike<number>): boolean {
    const s = this.main;
    if (!s) return false;
    if (q.length !== s.skeleton.dof || !Array.from(q).every((x) => Number.isFinite(x) && Math.abs(x) <= 1000)) {
      this.message(`A pose must be ${s.skeleton.dof} finite numbers (one per joint variable).`);
      return false;
    }
    for (const l of this.lanes) { l.session.setPose(q); l.session.restart(); }
    this.changed();
    return true;
  }

  setLocked(v: number, on: boolean): void {
    if (!(v >= 0 && v < this.locked.length)) return;
    this.locked[v] = on ? 1 : 0;
    this.pause();
    for (const l of this.lanes) l.session.setLocked(this.locked);
    this.changed();
  }

  setObstacles(on: boolean): void {
    this.obstaclesOn = on;
    const sk = this.main?.skeleton;
    this.obstacles = on && sk ? defaultObstacles(sk, this.homeQ, this.targets) : [];
    this.pause();
    // the obstacle-avoidance layer follows the obstacles (laneOptions)
    for (const l of this.lanes) l.session.setObstacles(this.obstacles, this.laneOptions(l.session.solverName, l.variant));
    this.viewport?.lanes.forEach((s) => s.setObstacles(this.obstacles));
    if (this.viewport) this.viewport.obstacles = this.obstacles;
    this.changed();
  }

  /**
   * Moves and/or resizes obstacle k (centre in metres, world frame; radius > 0). The solvers see it
   * at once (the problem holds the same objects); a step-through run starts again from the pose shown.
   * Invalid numbers get a message and the obstacle stays.
   */
  setObstacle(k: number, center: ArrayLike<number>, radius = this.obstacles[k]?.radius ?? 0): boolean {
    const o = this.obstacles[k];
    if (!o) { this.message(`There is no obstacle ${k + 1}; turn the obstacle on first.`); return false; }
    const bound = Math.max(50 * this.reach(), 10);
    if (!center || center.length !== 3 || ![0, 1, 2].every((i) => Number.isFinite(center[i]) && Math.abs(center[i]) <= bound)) {
      this.message(`An obstacle's centre must be three finite numbers within ±${formatNum(bound)} m; got ${describeVec(center)}. It was not moved.`);
      return false;
    }
    if (!(Number.isFinite(radius) && radius > 0 && radius <= bound)) {
      this.message(`An obstacle's radius must be a positive number of metres up to ${formatNum(bound)}; got ${String(radius).slice(0, 20)}. It was not changed.`);
      return false;
    }
    o.center[0] = center[0]; o.center[1] = center[1]; o.center[2] = center[2];
    o.radius = radius;
    this.viewport?.lanes.forEach((s) => s.moveObstacles(this.obstacles));
    this.targetsMoved();
    return true;
  }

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

  // ───────────────────────────── frame loop ─────────────────────────────

  private readonly tick = (now: number): void => {
    if (this.destroyed) return;
    this.raf = requestAnimationFrame(this.tick);
    const dt = Math.min(0.25, Math.max(0, (now - this.lastTime) / 1000));
    this.lastTime = now;
    if (!this.visible || this.lanes.length === 0) return;
    this.frameNow = now;
    this.frameDt = dt;
    this.frame(true, true);
  };

  /** the frame being run: its time (ms, the rAF clock) and the time since the last one (s); fields, not arguments, so that the call boxes no number */
  private frameNow = 0;
  private frameDt = 0;

  /**
   * Runs `n` frames of the loop at once, `dtMs` apart, without telling the panels (for tests that
   * measure what one frame allocates, and for scripts). Returns how many frames were drawn.
   */
  advanceFrames(n: number, draw = true, dtMs = 1000 / 60): number {
    const before = this.renderCount + this.syncCount;
    this.frameNow = this.lastTime;
    this.frameDt = dtMs / 1000;
    for (let i = 0; i < n && this.lanes.length > 0; i++) { this.frameNow += dtMs; this.frame(false, draw); }
    // the readouts show the state the frames left, as state() does
    for (const fn of this.frameListeners) fn();
    return this.renderCount + this.syncCount - before;
  }

  /** One frame: a bounded amount of solving (live IK, Play), then a redraw if anything changed. */
  private frame(notify: boolean, draw: boolean): void {
    const now = this.frameNow, dt = this.frameDt;
    const t0 = performance.now();
    let work = false;
    if (this.mode === 'ik') {
      // the frame's budget, less what updating the scene will take, shared by the lanes
      const budget = Math.max(1, FRAME_BUDGET_MS - this.syncMs) / this.lanes.length;
      for (let i = 0; i < this.lanes.length; i++) {
        if (this.lanes[i].session.live(this.iterationsPerFrame, budget) > 0) { work = true; this.dirty = true; this.pending = true; }
      }
    } else if (this.mode === 'step' && this.playing) {
      work = true;
      this.acc += dt * this.speed;
      let steps = Math.floor(this.acc);
      this.acc -= steps;
      while (steps-- > 0) {
        if (!this.anyActive()) { this.playing = false; break; }
        let stop = false;
        for (let i = 0; i < this.lanes.length; i++) {
          const s = this.lanes[i].session;
          if (!isActive(s.status())) continue;
          const r = s.step();
          if (!r.ok) { stop = true; if (r.message) this.message(r.message); }
        }
        this.dirty = true;
        this.pending = true;
        if (stop) { this.playing = false; break; }
        if (performance.now() - t0 > 12) break;
      }
      if (!this.anyActive()) this.playing = false;
    }
    const changed = this.dirty;
    if (this.dirty) {
      // the scene update's time, for live IK's budget: sampled every 16th update (each clock reading
      // allocates a number, and a frame should allocate next to nothing)
      if ((this.syncSamples++ & 15) === 0) {
        const ts = performance.now();
        this.sync();
        // the low envelope of the samples: down fast, up slowly (a sample the machine preempted is long
        // and would shrink the solving budget for nothing)
        const ms = performance.now() - ts;
        this.syncMs = this.syncMs === 0 ? ms : ms < this.syncMs ? 0.5 * (this.syncMs + ms) : 0.95 * this.syncMs + 0.05 * ms;
      } else this.sync();
      this.dirty = false; this.renderDirty = true; if (!draw) this.syncCount++;
    }
    if (draw && this.renderDirty && this.viewport) { this.viewport.render(); this.renderDirty = false; this.renderCount++; work = true; }
    if (work) {
      const ms = performance.now() - t0;
      this.frameMs = this.frameMs === 0 ? ms : this.frameMs * 0.9 + ms * 0.1;
    }
    if (notify && this.pending && (!this.running || now - this.lastNotify > 110)) {
      this.pending = false;
      this.lastNotify = now;
      for (const fn of this.listeners) fn();
    } else if (notify && changed) for (const fn of this.frameListeners) fn();
  }

  /** Brings the panels and readouts up to date now, without drawing (after a script's call). */
  syncPanels(): void {
    if (this.dirty) { this.sync(); this.dirty = false; this.renderDirty = true; }
    if (this.pending) { this.pending = false; for (const fn of this.listeners) fn(); }
    for (const fn of this.frameListeners) fn();
  }

  /** Draws right away (for tests and screenshots that need the newest frame). */
  flush(): void {
    if (this.dirty) { this.sync(); this.dirty = false; }
    if (this.viewport) { this.viewport.render(); this.renderCount++; }
    this.renderDirty = false;
    if (this.pending) { this.pending = false; for (const fn of this.listeners) fn(); }
    for (const fn of this.frameListeners) fn();
  }

  /** The scene sync (sceneSync.ts): the sessions' state into the lanes' LaneInput, then the scene. Allocates nothing. */
  private sync(): void { syncScene(this); }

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
    cancelAnimationFrame(this.raf);
    this.viewport?.dispose();
    this.listeners.clear();
    this.messageListeners.clear();
  }
}

// ───────────────────────────── helpers ─────────────────────────────


export function isActive(s: RunStatus): boolean { return s === 'ready' || s === 'iterating'; }

function livePositionError(s: IkSession): number {
  let e = 0;
  const E = s.skeleton.effectorFrame;
  for (const g of s.problem.goals) {
    const b = 16 * g.effector;
    e = Math.max(e, Math.hypot(g.position[0] - E[b + 12], g.position[1] - E[b + 13], g.position[2] - E[b + 14]));
  }
  return e;
}

function capitalise(s: string): string { return s ? s[0].toUpperCase() + s.slice(1) + (/[.!?]$/.test(s) ? '' : '.') : s; }

/** The options without the layers (the Variant box and a variant given to load() put the preset's back). */
function withoutLayers(options: Partial<SolverOptions>): Partial<SolverOptions> {
  const out = { ...options } as Record<string, unknown>;
  for (const k of LAYER_KEYS) delete out[k];
  return out as Partial<SolverOptions>;
}

/** Layers set to their preset's value are not kept as explicit options (so links stay short and the Variant box reads the preset's name). */
function tidyOptions(options: Partial<SolverOptions>): Partial<SolverOptions> {
  const preset = presetOptions(options.variant === 'enhanced' ? 'enhanced' : 'lecture') as unknown as Record<string, unknown>;
  const out = { ...options } as Record<string, unknown>;
  for (const k of LAYER_KEYS) if (k in out && out[k] === preset[k]) delete out[k];
  return out as Partial<SolverOptions>;
}

function describeValue(v: unknown): string {
  if (typeof v === 'string') return JSON.stringify(v.slice(0, 40));
  if (typeof v === 'number' || typeof v === 'boolean' || v === null || v === undefined) return String(v);
  return Array.isArray(v) ? 'a list' : typeof v;
}

function formatNum(x: number): string { return Number(x.toPrecision(3)).toString(); }

function describeVec(v: unknown): string {
  if (!v || typeof v !== 'object' || !('length' in (v as object))) return String(v);
  const a = Array.from(v as ArrayLike<unknown>).slice(0, 4);
  return `[${a.map((x) => (typeof x === 'number' ? String(x) : JSON.stringify(x) ?? String(x))).join(', ')}]`;
}

function rpyList(rpy: Float64Array): Vec3[] {
  const out: Vec3[] = [];
  for (let k = 0; k < rpy.length / 3; k++) out.push([rpy[3 * k], rpy[3 * k + 1], rpy[3 * k + 2]]);
  return out;
}

export { isPreset };
export { JACOBIAN_SOLVERS } from './sceneSync';
