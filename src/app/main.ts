/**
 * index.html: the full playground. Builds the page from the parts in src/ui, keeps the state in the
 * URL, wires the keyboard shortcuts and presenter mode, and offers `window.playground` for scripts
 * and tests (see ./README-scripting.md).
 */
import { Controller, type LoadConfig } from './controller';
import { DirectSurface } from '../view/surface';
import type { GizmoMode } from '../view/viewport';
import { PRESETS, isPreset, parseUserChain, errorMessage } from './chains';
import type { Mode, PlaygroundState, Vec3 } from './types';
import { SOLVER_NAMES, type SolverName } from '../core/ik/types';
import { SOLVER_LABELS } from '../core/ik/registry';
import type { ChainDescription } from '../core/chain/types';
import { h, icon, iconButton, setButtonLabel, setText } from '../ui/dom';
import { SceneBox } from '../ui/sceneBox';
import { Transport } from '../ui/transport';
import { FormulaPanel } from '../ui/formula';
import { JointsPanel } from '../ui/joints';
import { ErrorPlot } from '../ui/plot';
import { ParamsPanel } from '../ui/paramsPanel';
import { helpDialog } from '../ui/help';
import type { ChainEditor } from '../ui/chainEditor';
import { Announcer } from '../ui/messages';
import { decodeState, encodeState, type LinkState } from '../ui/urlState';
import { loadStoredChains } from '../ui/storage';
import { fetchUrdf, installDropZone } from '../ui/urdfImport';
import { num } from '../ui/format';

/** The scripting interface (documented in src/app/README-scripting.md). */
export interface PlaygroundApi {
  state(): PlaygroundState;
  load(config: LoadConfig & { chainJson?: string }): Promise<PlaygroundState>;
  setTarget(p: [number, number, number], index?: number): boolean;
  screenOf(p: [number, number, number]): { x: number; y: number };
  /** page coordinates of a gizmo handle (an arrow end, or a point on a ring), or null when no gizmo is shown */
  gizmoHandle(axis: 'x' | 'y' | 'z'): { x: number; y: number } | null;
  /** the scene's gizmo on the selected target: 'off', 'translate' or 'rotate' (turns pose goals on) */
  setGizmo(mode: GizmoMode): GizmoMode;
  /** moves / resizes obstacle k (metres) */
  setObstacle(k: number, center: [number, number, number], radius?: number): boolean;
  /**
   * Runs n frames of the frame loop now (solving, then updating the scene); returns how many of them
   * changed the scene. `draw: false` skips three.js's drawing (to measure the playground's own work).
   */
  advanceFrames(n: number, options?: { draw?: boolean }): number;
  /** stops (false) or restarts (true) the page's own frame loop, so that only advanceFrames runs frames */
  loop(on: boolean): void;
  /** how often the scene was drawn (it is drawn only when something changed), and the frame time (ms) */
  stats(): { renders: number; frameMs: number };
  step(): PlaygroundState;
  subStep(): PlaygroundState;
  stepBack(): PlaygroundState;
  play(): void;
  pause(): void;
  reset(): PlaygroundState;
  link(): Promise<string>;
  ready: Promise<void>;
}

declare global { interface Window { playground: PlaygroundApi } }

const MODE_LABELS: Record<Mode, string> = { fk: 'FK', ik: 'Live IK', step: 'Step-through' };
const GIZMO_TEXT: Record<GizmoMode, string> = { off: 'off', translate: 'move', rotate: 'turn' };
const reducedMotion = window.matchMedia?.('(prefers-reduced-motion: reduce)').matches ?? false;

async function start(): Promise<void> {
  const app = document.getElementById('app')!;
  const surface = new DirectSurface((lost) => c.message(lost ? 'The graphics context was lost; it will come back by itself.' : 'Graphics restored.', 'info'));
  const c = new Controller(surface);
  const announcer = new Announcer();
  // what the polite live region says; `lastSaid` lets a run's end be announced even when the state
  // it left (e.g. Play from a finished run: back to iteration 0, then converged again) was never seen
  const spoken = () => `Iteration ${c.iteration()}${c.main?.sub ? ` plus ${c.main.sub} joint updates` : ''}, error ${num(c.error(), 3)} metres, ${c.status()}.`;
  let lastSaid = '';
  const say = () => { lastSaid = spoken(); announcer.say(lastSaid); };

  // ── header ──
  const chainSelect = h('select', { id: 'chain-select', class: 'kp-select' });
  const solverSelect = h('select', { id: 'solver-select', class: 'kp-select' }, ...SOLVER_NAMES.map((s) => h('option', { value: s, text: SOLVER_LABELS[s] })));
  const modeInputs = new Map<Mode, HTMLInputElement>();
  const modeGroup = h('div', { class: 'kp-segmented', role: 'radiogroup', 'aria-label': 'Mode' },
    ...(['fk', 'ik', 'step'] as Mode[]).map((m) => {
      const input = h('input', { type: 'radio', name: 'mode', value: m, id: `mode-${m}`, class: 'kp-sr-only', onchange: () => { c.setMode(m); say(); } });
      modeInputs.set(m, input);
      return h('label', { for: `mode-${m}`, class: 'kp-segment', 'aria-keyshortcuts': String(['fk', 'ik', 'step'].indexOf(m) + 1) }, input, h('span', {}, MODE_LABELS[m]));
    }));
  const copyBtn = iconButton('link', 'Copy link', () => void copyLink(), { 'aria-keyshortcuts': 'L', class: 'kp-btn kp-btn-ghost kp-btn-copy', title: 'Copy a link to exactly this state (L)' });
  const presenterBtn = iconButton('present', 'Presenter', () => togglePresenter(), { 'aria-keyshortcuts': 'P', 'aria-pressed': 'false', class: 'kp-btn kp-btn-ghost kp-btn-presenter', title: 'Presenter mode (P)' });
  const help = helpDialog();
  const helpBtn = iconButton('help', 'Help', () => help.showModal(), { 'aria-keyshortcuts': '?', class: 'kp-btn kp-btn-ghost kp-btn-icon', title: 'Keyboard shortcuts (?)' });
  const lessonsLink = h('a', { class: 'kp-btn kp-btn-ghost kp-lessons-link', href: './learn/index.html', title: 'The lessons: kinematics step by step, with live chains' }, icon('book'), h('span', { class: 'kp-btn-label' }, 'Lessons'));
  const header = h('header', { class: 'kp-header' },
    h('div', { class: 'kp-brand' }, logo(), h('h1', {}, 'Kinematics ', h('span', {}, 'Playground'))),
    h('div', { class: 'kp-pickers' },
      h('label', { class: 'kp-field kp-field-inline', for: 'chain-select' }, h('span', { class: 'kp-field-label' }, 'Chain'), chainSelect),
      h('label', { class: 'kp-field kp-field-inline', for: 'solver-select' }, h('span', { class: 'kp-field-label' }, 'Solver'), solverSelect)),
    modeGroup,
    h('nav', { class: 'kp-actions', 'aria-label': 'Page' }, lessonsLink, copyBtn, presenterBtn, helpBtn));

  // ── scene ──
  const scene = new SceneBox(c, { frameTime: true });
  scene.el.id = 'scene';
  const viewBtn = h('button', { type: 'button', class: 'kp-btn kp-btn-ghost kp-btn-icon kp-view-btn', title: 'Top view ⇄ 3D view (T)', 'aria-label': 'Top view' }, icon('top'));
  const frameBtn = h('button', { type: 'button', class: 'kp-btn kp-btn-ghost kp-btn-icon', title: 'Reset view', 'aria-label': 'Reset view' }, icon('frame'));
  const gizmoBtn = h('button', { type: 'button', class: 'kp-btn kp-btn-ghost kp-btn-icon kp-gizmo-btn', 'aria-keyshortcuts': 'G' }, icon('move'));
  viewBtn.addEventListener('click', () => toggleView());
  frameBtn.addEventListener('click', () => c.frameCamera());
  gizmoBtn.addEventListener('click', () => cycleGizmo());
  scene.el.append(h('div', { class: 'kp-view-tools' }, gizmoBtn, viewBtn, frameBtn));
  c.autoGizmo = true;
  const transport = new Transport(c, { onAction: say });
  const stage = h('section', { class: 'kp-stage', 'aria-label': 'Scene and step controls' }, scene.el, transport.el);

  // ── panels ──
  // The panels open at the start are built now; those that start closed (and the chain editor and
  // the race set-up among them) come with the lazy chunk ./lazy.ts, requested after the first frame:
  // their sections and headings are here from the start, their contents fill in when it arrives.
  const section = (id: string, title: string, body: HTMLElement | null, open = true) => {
    const d = h('details', { class: 'kp-panel', id: `panel-${id}`, open }, h('summary', {}, h('h2', { class: 'kp-panel-title' }, title)), h('div', { class: 'kp-panel-body' }, body ?? h('p', { class: 'kp-help kp-panel-loading' }, 'Loading…')));
    return d;
  };
  const jacobianSection = section('jacobian', 'Jacobian', null, false);
  const targetSection = section('target', 'Target', null, false);
  const traceSection = section('trace', 'Trace', null, false);
  const sceneSection = section('scene', 'Scene', null, false);
  const raceSection = section('race', 'Race', null, false);
  const editorSection = section('editor', 'Chain editor', null, false);
  const poseText = h('p', { class: 'kp-pose-text' });
  const panels = h('aside', { class: 'kp-panels', 'aria-label': 'Panels' },
    section('formula', 'Update formula', new FormulaPanel(c).el),
    section('params', 'Solver: variant, layers, parameters', new ParamsPanel(c).el),
    section('plot', 'Error per iteration', new ErrorPlot(c).el),
    jacobianSection,
    section('joints', 'Joints', new JointsPanel(c).el),
    targetSection,
    traceSection,
    sceneSection,
    raceSection,
    editorSection,
    section('pose', 'Pose in words', poseText, false));
  const main = h('main', { class: 'kp-main', id: 'main' }, stage, panels);
  // focus the scene without touching the URL's fragment (it carries an imported chain: #cd=…)
  const skip = h('a', { class: 'kp-skip', href: '#scene', onclick: (e: Event) => { e.preventDefault(); scene.el.focus(); } }, 'Skip to the scene');
  app.replaceChildren(skip, header, main, help, announcer.el);

  // ── the lazy chunk: closed panels, the chain editor, the race set-up ──
  let lazyPanels: Promise<ChainEditor> | null = null;
  /** Loads ./lazy.ts (once) and puts its panels in their sections; resolves with the chain editor. */
  const loadLazyPanels = (): Promise<ChainEditor> => lazyPanels ??= import('./lazy').then((m) => {
    const fill = (d: HTMLElement, el: HTMLElement) => d.querySelector('.kp-panel-body')!.replaceChildren(el);
    fill(jacobianSection, new m.JacobianPanel(c).el);
    fill(targetSection, new m.TargetPanel(c).el);
    fill(traceSection, new m.TracePanel(c).el);
    fill(sceneSection, new m.SceneOptions(c).el);
    fill(raceSection, new m.RacePanel(c).el);
    const editor = new m.ChainEditor(c);
    fill(editorSection, editor.el);
    editor.onStored = fillChains;
    // a file dropped anywhere on the page is imported by the chain editor (shown open for it)
    editor.onReveal = () => { if (!editorSection.open) editorSection.open = true; };
    // fill the JSON box as the panel opens: on the summary's click (before it opens, so that no
    // typing can come first and be replaced), and on toggle (opened by script); a panel opened
    // before the chunk arrived is filled now
    editorSection.querySelector('summary')!.addEventListener('click', () => { if (!editorSection.open) editor.fillText(); });
    editorSection.addEventListener('toggle', () => { if (editorSection.open) editor.fillText(); });
    if (editorSection.open) editor.fillText();
    return editor;
  }).catch((e: unknown) => {
    lazyPanels = null; // a later call tries again
    const text = `This part of the page could not be loaded (${errorMessage(e)}); reload the page to try again.`;
    for (const d of [jacobianSection, targetSection, traceSection, sceneSection, raceSection, editorSection]) d.querySelector('.kp-panel-body')!.replaceChildren(h('p', { class: 'kp-field-error', role: 'alert' }, text));
    throw e;
  });
  installDropZone(app, (files) => void loadLazyPanels().then((editor) => editor.importFiles(files, 'drop'), () => c.message('The chain editor could not be loaded, so the file was not imported; reload the page to try again.')));

  // ── chain menu (presets, then the user's chains) ──
  let stored = loadStoredChains();
  const storedProblem = stored.problem;
  const fillChains = () => {
    stored = loadStoredChains();
    const groups: HTMLElement[] = [h('optgroup', { label: 'Presets' }, ...PRESETS.map((p) => h('option', { value: p.name, text: p.label })))];
    const mine = stored.chains.map((d) => h('option', { value: `imported:${d.name}`, text: `${d.name} (yours)` }));
    if (c.chainId.startsWith('imported:') && !stored.chains.some((d) => `imported:${d.name}` === c.chainId)) mine.push(h('option', { value: c.chainId, text: `${c.chainId.slice(9)} (from the link)` }));
    if (mine.length) groups.push(h('optgroup', { label: 'Your chains' }, ...mine));
    chainSelect.replaceChildren(...groups);
    chainSelect.value = c.chainId;
  };
  chainSelect.addEventListener('change', () => {
    const v = chainSelect.value;
    if (v.startsWith('imported:')) {
      const d = stored.chains.find((x) => `imported:${x.name}` === v);
      if (d) void c.load({ chainData: d, camera: null });
    } else void c.load({ chain: v, camera: null });
  });
  solverSelect.addEventListener('change', () => c.setSolver(solverSelect.value as SolverName));

  // ── keep the header, panels, URL and announcements in step with the state ──
  let lastChain: unknown = null;
  c.onChange(() => {
    if (c.description !== lastChain) { lastChain = c.description; fillChains(); }
    if (chainSelect.value !== c.chainId) chainSelect.value = c.chainId;
    const analyticOk = c.analyticOk;
    const a = solverSelect.querySelector<HTMLOptionElement>('option[value="analytic"]');
    if (a) { a.disabled = !analyticOk; a.textContent = analyticOk ? SOLVER_LABELS.analytic : `${SOLVER_LABELS.analytic}, two-link chains only`; }
    solverSelect.value = c.solver;
    solverSelect.disabled = c.race !== null;
    modeInputs.get(c.mode)!.checked = true;
    document.documentElement.dataset.mode = c.mode;
    document.documentElement.dataset.race = String(c.race !== null && c.mode !== 'fk');
    jacobianSection.dataset.relevant = String(c.mode === 'fk' || ['jacobian-transpose', 'pseudo-inverse', 'dls', 'sdls'].includes(c.solver));
    viewBtn.setAttribute('aria-label', c.viewport?.view === 'top' ? '3D view' : 'Top view');
    const g = c.gizmo;
    gizmoBtn.setAttribute('aria-label', `Gizmo: ${GIZMO_TEXT[g]}`);
    gizmoBtn.title = `Gizmo on the target: ${GIZMO_TEXT[g]} (G: off → move → turn)`;
    gizmoBtn.dataset.gizmo = g;
    gizmoBtn.replaceChildren(icon(g === 'rotate' ? 'rotate' : g === 'translate' ? 'move' : 'pointer'));
    gizmoBtn.hidden = c.mode === 'fk' || c.race !== null;
    viewBtn.replaceChildren(icon(c.viewport?.view === 'top' ? 'cube' : 'top'));
    setText(poseText, scene.description.textContent ?? '');
    scheduleUrl();
  });
  // a run that ends is announced once (its final state, unless that is what was said last)
  c.onChange(() => {
    const st = c.status();
    if ((st === 'converged' || st === 'stalled' || st === 'unreachable' || st === 'max-iterations') && spoken() !== lastSaid) say();
  });

  // ── URL ──
  // the address bar follows the state at once; browsers throttle history.replaceState called very
  // often (Chromium: more than 200 times in 10 s), so writes spend tokens of a small bucket (a burst
  // of URL_BURST, then one every URL_INTERVAL_MS), and a change that finds none is written as soon as
  // one comes back, never dropped
  const URL_BURST = 4, URL_INTERVAL_MS = 150;
  let urlTokens = URL_BURST;
  let urlRefilled = performance.now();
  let urlTimer = 0;
  let urlSeq = 0;
  let lastQuery = '';
  const scheduleUrl = () => {
    if (urlTimer) return; // a write is already due, and will read the state then
    const now = performance.now();
    urlTokens = Math.min(URL_BURST, urlTokens + (now - urlRefilled) / URL_INTERVAL_MS);
    urlRefilled = now;
    if (urlTokens >= 1) { urlTokens -= 1; void writeUrl(); return; }
    urlTimer = window.setTimeout(() => { urlTimer = 0; scheduleUrl(); }, (1 - urlTokens) * URL_INTERVAL_MS);
  };
  const linkState = (): LinkState => {
    const s = c.linkState();
    const options: Record<string, number | string | boolean> = {};
    for (const [k, v] of Object.entries(s.options ?? {})) if (typeof v === 'number' || typeof v === 'string' || typeof v === 'boolean') options[k] = v;
    return {
      chain: s.chainId, chainData: s.chainData, solver: s.solver, variant: s.variant, race: s.race ?? undefined, mode: s.mode, q: s.q, targets: s.targets,
      rpy: s.rpy ?? undefined, iteration: s.iteration, sub: s.sub, options, locked: s.locked, obstacles: s.obstacles, obstacleList: s.obstacleList,
      camera: s.camera ?? undefined, theme: c.theme,
    };
  };
  const writeUrl = async () => {
    if (!c.description) return;
    const seq = ++urlSeq;
    const q = await encodeState(linkState());
    if (seq !== urlSeq || q === lastQuery) return; // a later write has the newer state
    lastQuery = q;
    try { history.replaceState(null, '', `${location.pathname}?${q}`); } catch { /* a very long URL: keep the old one */ }
  };
  const currentLink = async () => {
    const q = await encodeState(linkState());
    return new URL(`${location.pathname}?${q}`, location.href).href;
  };
  async function copyLink(): Promise<void> {
    const url = await currentLink();
    let ok = false;
    try { await navigator.clipboard.writeText(url); ok = true; } catch { ok = false; }
    if (!ok) {
      const t = h('textarea', { class: 'kp-sr-only' });
      t.value = url;
      document.body.append(t);
      t.select();
      try { ok = document.execCommand('copy'); } catch { ok = false; }
      t.remove();
    }
    c.message(ok ? 'Link copied: it opens exactly this picture.' : `Copy this link: ${url}`, 'info');
    setButtonLabel(copyBtn, ok ? 'Copied' : 'Copy link');
    window.setTimeout(() => setButtonLabel(copyBtn, 'Copy link'), 1600);
  }

  // ── presenter mode, view, shortcuts ──
  const setPresenter = (on: boolean) => {
    document.documentElement.classList.toggle('kp-presenter', on);
    presenterBtn.setAttribute('aria-pressed', String(on));
    c.setTheme(on ? 'projector' : 'light');
    c.viewport?.measure();
  };
  function togglePresenter(): void {
    const on = !document.documentElement.classList.contains('kp-presenter');
    setPresenter(on);
    try {
      if (on && !document.fullscreenElement) void document.documentElement.requestFullscreen?.().catch(() => {});
      if (!on && document.fullscreenElement) void document.exitFullscreen?.().catch(() => {});
    } catch { /* fullscreen is optional */ }
  }
  function cycleGizmo(): void {
    const next: GizmoMode = c.gizmo === 'off' ? 'translate' : c.gizmo === 'translate' ? (c.solver === 'analytic' ? 'off' : 'rotate') : 'off';
    c.setGizmo(next);
  }
  function toggleView(): void {
    const vp = c.viewport;
    if (!vp) return;
    vp.setView(vp.view === 'top' ? '3d' : 'top');
    c.changed();
  }
  document.addEventListener('keydown', (e) => {
    if (e.defaultPrevented || e.ctrlKey || e.metaKey) return;
    const t = e.target as HTMLElement;
    const tag = t?.tagName;
    if (tag === 'INPUT' || tag === 'TEXTAREA' || tag === 'SELECT' || t?.isContentEditable) return;
    if (help.open) return;
    const onButton = tag === 'BUTTON' || tag === 'SUMMARY' || tag === 'A';
    let used = true;
    switch (e.key) {
      case ' ': if (onButton) return; c.togglePlay(); break;
      case 'ArrowRight': c.step(); say(); break;
      case 'ArrowLeft': c.stepBack(); say(); break;
      case '.': c.subStep(); say(); break;
      case 'Home': c.goTo(0); say(); break;
      case 'End': c.goTo(c.main?.recorded ?? 0); say(); break;
      case 'r': case 'R': c.reset(); say(); break;
      case '1': c.setMode('fk'); break;
      case '2': c.setMode('ik'); break;
      case '3': c.setMode('step'); break;
      case 't': case 'T': toggleView(); break;
      case 'g': case 'G': cycleGizmo(); break;
      case 'p': case 'P': togglePresenter(); break;
      case 'l': case 'L': void copyLink(); break;
      case '?': help.showModal(); break;
      default: used = false;
    }
    if (used) e.preventDefault();
  });
  if (reducedMotion) document.documentElement.classList.add('kp-reduced-motion');

  // ── first load: the link, else the default ──
  const { state, messages } = await decodeState(location.search.slice(1), location.hash);
  const config: LoadConfig = {};
  let chainData: ChainDescription | undefined;
  // urdf=<path>: a robot file of this site, fetched and converted (the converter's chunk loads now)
  const urdfNotes: string[] = [];
  if (state.urdf !== undefined) {
    try { const r = await fetchUrdf(state.urdf); chainData = r.chain; urdfNotes.push(...r.notes); }
    catch (e) { messages.push(`${errorMessage(e)}${state.chain && isPreset(state.chain) ? '' : ' Showing the default chain.'}`); }
  } else if (state.chainText !== undefined) {
    try { chainData = parseUserChain(state.chainText, 'the link'); } catch (e) { messages.push(`The chain in the link is not valid: ${errorMessage(e)} Showing the default chain.`); }
  } else if (state.chain?.startsWith('imported:')) {
    chainData = stored.chains.find((d) => `imported:${d.name}` === state.chain);
    if (!chainData) messages.push(`The link refers to the chain “${state.chain.slice(9, 69)}”, which is not stored in this browser (the link did not carry it); showing the default chain.`);
  } else if (state.chain && !isPreset(state.chain)) {
    messages.push(`The link names a chain “${state.chain.slice(0, 60)}” that does not exist; showing the default chain.`);
  }
  const linkOk = chainData !== undefined || (state.chain !== undefined && isPreset(state.chain));
  if (chainData) config.chainData = chainData;
  else config.chain = linkOk ? state.chain : 'planar2';
  if (linkOk) {
    Object.assign(config, {
      solver: state.solver, mode: state.mode, q: state.q, targets: state.targets, rpy: state.rpy, iteration: state.iteration, sub: state.sub,
      // variant=custom: its layers are among the options, over the lecture variant
      variant: state.variant === 'custom' ? 'lecture' : state.variant,
      options: state.options as LoadConfig['options'], locked: state.locked, obstacles: state.obstacles, obstacleList: state.obstacles ? state.obstacleList : undefined, race: state.race, camera: state.camera,
    } satisfies LoadConfig);
  } else if (state.solver) config.solver = state.solver;
  if (!config.mode) config.mode = 'step';
  if (state.theme === 'projector') setPresenter(true);
  if (storedProblem) messages.push(storedProblem);
  const ready = c.load(config).then(() => {
    // many problems at once: one message listing them all (the banner shows three at a time)
    if (messages.length > 2) c.message(`Opening this page found ${messages.length} problems; the rest of the link was used:\n${messages.join('\n')}`);
    else for (const m of messages) c.message(m);
    if (urdfNotes.length) c.message(`Notes on the URDF “${state.urdf?.split('/').pop()?.slice(0, 60)}”:\n${urdfNotes.join('\n')}`, 'info');
    c.flush();
  })
    // the first frame is drawn (c.flush) before the lazy chunk is asked for; `ready` waits for it too,
    // so that a script finds every panel (and a failed chunk still lets the page be used)
    .then(afterPaint)
    .then(() => loadLazyPanels().then(() => {}, () => {}));

  // ── window.playground ──
  const api: PlaygroundApi = {
    state: () => c.state(),
    load: async (cfg) => {
      const next: LoadConfig = { ...cfg };
      if (cfg.chainJson !== undefined) {
        try { next.chainData = parseUserChain(cfg.chainJson, 'the script'); } catch (e) { c.message(errorMessage(e)); return c.state(); }
      }
      if (next.chain && !next.chainData && !isPreset(next.chain) && !next.chain.startsWith('imported:')) { c.message(`There is no chain preset “${next.chain.slice(0, 60)}”.`); return c.state(); }
      if (next.camera === undefined && (next.chain || next.chainData)) next.camera = null;
      // a race set up from a script: its panel (in the lazy chunk) is there when load returns
      if (next.race) await loadLazyPanels().catch(() => {});
      await c.load(next);
      c.flush();
      return c.state();
    },
    setTarget: (p, index = 0) => { const ok = c.setTarget(index, p as Vec3); c.flush(); return ok; },
    screenOf: (p) => {
      c.flush();
      const r = c.viewport?.screenOf(p[0], p[1], p[2]);
      return r ? { x: r.x, y: r.y } : { x: NaN, y: NaN };
    },
    gizmoHandle: (axis) => { c.flush(); return c.viewport?.gizmoHandle(axis) ?? null; },
    setGizmo: (mode) => { if (mode === 'off' || mode === 'translate' || mode === 'rotate') c.setGizmo(mode); else c.message(`The gizmo is 'off', 'translate' or 'rotate'; got ${JSON.stringify(String(mode).slice(0, 20))}.`); c.flush(); return c.gizmo; },
    setObstacle: (k, center, radius) => { const ok = c.setObstacle(k, center, radius); c.flush(); return ok; },
    advanceFrames: (n, o) => c.advanceFrames(Math.max(0, Math.min(100_000, Math.floor(n) || 0)), o?.draw !== false),
    loop: (on) => { c.visible = on !== false; if (c.visible) c.changed(); },
    stats: () => ({ renders: c.renderCount, frameMs: c.frameMs }),
    step: () => { c.step(); c.flush(); return c.state(); },
    subStep: () => { c.subStep(); c.flush(); return c.state(); },
    stepBack: () => { c.stepBack(); c.flush(); return c.state(); },
    play: () => { c.play(); c.syncPanels(); },
    pause: () => { c.pause(); c.syncPanels(); },
    reset: () => { c.reset(); c.flush(); return c.state(); },
    link: () => currentLink(),
    ready,
  };
  window.playground = api;
}

/** Resolves once the browser has painted the frame just drawn (the next animation frame; at most 200 ms in a hidden tab, where there is none). */
function afterPaint(): Promise<void> {
  return new Promise((resolve) => {
    requestAnimationFrame(() => setTimeout(resolve, 0));
    setTimeout(resolve, 200);
  });
}

function logo(): SVGSVGElement {
  const s = document.createElementNS('http://www.w3.org/2000/svg', 'svg');
  s.setAttribute('viewBox', '0 0 32 32');
  s.setAttribute('width', '30');
  s.setAttribute('height', '30');
  s.setAttribute('aria-hidden', 'true');
  s.classList.add('kp-logo');
  const add = (tag: string, attrs: Record<string, string>) => { const e = document.createElementNS('http://www.w3.org/2000/svg', tag); for (const [k, v] of Object.entries(attrs)) e.setAttribute(k, v); s.append(e); };
  add('path', { d: 'M5 26 L14 13 L25 9', fill: 'none', stroke: 'currentColor', 'stroke-width': '3', 'stroke-linecap': 'round', 'stroke-linejoin': 'round' });
  add('circle', { cx: '5', cy: '26', r: '3.2', class: 'kp-logo-joint' });
  add('circle', { cx: '14', cy: '13', r: '3.2', class: 'kp-logo-joint' });
  add('circle', { cx: '25', cy: '9', r: '2.6', class: 'kp-logo-tip' });
  add('circle', { cx: '27', cy: '20', r: '2.4', class: 'kp-logo-target' });
  return s;
}

void start().catch((e) => {
  const app = document.getElementById('app');
  if (app) app.replaceChildren(h('p', { class: 'kp-fatal', role: 'alert' }, `The playground could not start: ${errorMessage(e)}`));
});
