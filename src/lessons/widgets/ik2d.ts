/**
 * A 2D IK stepper (lessons 6, 8, 9): one solver of the core, one iteration at a time, with its trace
 * drawn. CCD can also go joint by joint (ccdPartialSweep): each sub-step shows the pivot, the vector
 * to the effector, the vector to the target and the angle turned. FABRIK shows its two passes.
 * Step back restores recorded joint values (never solves backwards). Drag the target at any time.
 */
import type { MountWidget } from '../runtime/widgetApi';
import { optionsFrom } from '../chainConfig';
import { cfgList, cfgNumbers, cfgString, cfgNumber } from '../runtime/widgetApi';
import { h, svg as s } from '../../ui/kit/dom';
import { button, drawingWidth } from '../runtime/controls';
import { fmt, deg } from '../../ui/kit/format';
import { loadSkeleton } from '../runtime/chains';
import { solverFor, SOLVER_LABELS } from '../runtime/solvers';
import { variantCaption } from '../solverSettings';
import { describeLayers } from '../../core/ik/describeLayers';
import { View2D, project, type Plane, type Vec2 } from './view2d';
import { chainExtent } from './chainControls';
import { LinePlot } from './plot';
import { makeProblem } from '../../core/ik/goals';
import { withDefaults } from '../../core/ik/solve';
import { ccdPartialSweep, ccdUpdateCount, type CcdWorkspace } from '../../core/ik/ccd';
import type { SolverName, StepTrace, CcdSubstep } from '../../core/ik/types';
import type { Skeleton } from '../../core/chain/skeleton';

interface Entry { q: Float64Array; iteration: number; sub: number; error: number; trace: StepTrace | null; log: string }

function copySubsteps(trace: StepTrace): CcdSubstep[] | undefined {
  return trace.substeps?.map((x) => ({ ...x, pivot: [...x.pivot], effector: [...x.effector], target: [...x.target], axis: [...x.axis] }));
}

export const mount: MountWidget = async ({ mount: el, config, setState, setLive, reducedMotion }) => {
  const sk: Skeleton = await loadSkeleton(cfgString(config, 'chain', 'planar3'));
  const solverName = cfgString(config, 'solver', 'ccd') as SolverName;
  const solver = solverFor(solverName);
  const plane = cfgString(config, 'plane', 'xy') as Plane;
  // the lecture variant (the core's default) unless the lesson sets variant=enhanced or a layer
  const options = withDefaults(optionsFrom(config));
  const isCcd = solverName === 'ccd';
  const q0 = cfgNumbers(config, 'q');
  if (q0) sk.setQ(q0.concat(new Array(Math.max(0, sk.dof - q0.length)).fill(0)));
  sk.clampToLimits(); sk.forward();
  const start = Float64Array.from(sk.q);
  const t0 = cfgNumbers(config, 'target') ?? [1.2, 1.2, 0];
  const target = [t0[0], t0[1], t0[2] ?? 0];
  const lockedNames = cfgList(config, 'locked') ?? [];
  const locked = new Uint8Array(sk.dof);
  for (const name of lockedNames) { const i = sk.jointIndex(name); if (i >= 0) for (let k = 0; k < sk.jointDof[i]; k++) locked[sk.qOffset[i] + k] = 1; }
  const show = new Set(cfgList(config, 'show') ?? ['locks']);
  const maxIterations = cfgNumber(config, 'maxIterations', 100);

  const problem = makeProblem(sk, [{ position: target }], [], locked);
  let ws = solver.createWorkspace(problem, options);
  const history: Entry[] = [];
  let lastSubsteps: CcdSubstep[] | undefined;
  let timer = 0;

  const W = drawingWidth(el, 300, 640);
  const view = new View2D({ width: W, height: Math.round(W * 0.75), plane, extent: chainExtent(sk, plane), grid: 0.5, label: `${SOLVER_LABELS[solverName]} on ${sk.name}: the chain, its target and the last step` });
  const [tu, tv] = project(plane, target[0], target[1], target[2]);
  const setTarget = (p: Vec2) => {
    if (plane === 'xy') { target[0] = p[0]; target[1] = p[1]; } else if (plane === 'xz') { target[0] = p[0]; target[2] = p[1]; } else { target[1] = p[0]; target[2] = p[1]; }
    problem.goals[0].position.set(target);
    restartFromHere('target moved');
  };
  const targetHandle = view.draggable('Target', [tu, tv], setTarget);
  const initialTarget = [...target];
  const plot = new LinePlot({ title: 'Distance to the target', xLabel: 'iteration', yLabel: 'error (m)', width: W, height: 150, log: true });
  const readouts = h('div', { class: 'readouts readout', 'aria-live': 'polite' });
  const log = h('div', { class: 'log', 'aria-label': 'What each step did', role: 'log', tabindex: 0 });

  const stepJoint = button('Step one joint', () => { stop(); subStep(); });
  const stepIter = button(isCcd ? 'Step one sweep' : 'Step one iteration', () => { stop(); iterate(); });
  const back = button('Step back', () => { stop(); stepBack(); });
  const runButton = button('Run', () => (timer ? stop() : run()), { 'aria-pressed': 'false' });
  const reset = button('Reset', () => { stop(); resetAll(); });
  const lockBoxes = h('div', { class: 'widget-row lock-boxes' });
  if (show.has('locks')) {
    lockBoxes.append(h('span', {}, 'Lock:'));
    for (let i = 0; i < sk.jointCount; i++) {
      if (sk.jointDof[i] === 0) continue;
      const id = `${el.closest('figure')?.id ?? 'ik2d'}-lock-${i}`;
      const box = h('input', { type: 'checkbox', id, checked: Boolean(locked[sk.qOffset[i]]) });
      box.addEventListener('change', () => {
        for (let k = 0; k < sk.jointDof[i]; k++) locked[sk.qOffset[i] + k] = box.checked ? 1 : 0;
        problem.locked.set(locked);
        ws = solver.createWorkspace(problem, options);
        restartFromHere(`${sk.jointNames[i]} ${box.checked ? 'locked' : 'unlocked'}`);
      });
      lockBoxes.append(h('label', { for: id, class: 'lock-box' }, box, ` ${sk.jointNames[i]}`));
    }
  }
  el.append(
    view.svg,
    h('p', { class: 'variant-note' }, `${SOLVER_LABELS[solverName]}, ${variantCaption(solverName, options)}`),
    h('div', { class: 'widget-toolbar' }, ...(isCcd ? [stepJoint] : []), stepIter, back, runButton, reset),
    lockBoxes,
    readouts,
    plot.svg,
    log,
  );

  const current = () => history[history.length - 1];
  const error = () => Math.hypot(sk.effectorFrame[12] - target[0], sk.effectorFrame[13] - target[1], sk.effectorFrame[14] - target[2]);

  function record(iteration: number, sub: number, trace: StepTrace | null, text: string): void {
    history.push({ q: Float64Array.from(sk.q), iteration, sub, error: error(), trace: trace ? { ...trace, substeps: copySubsteps(trace) } : null, log: text });
    if (history.length > 2000) history.splice(1, 1);
  }

  function resetAll(): void {
    sk.setQ(start);
    ws = solver.createWorkspace(problem, options);
    history.length = 0;
    lastSubsteps = undefined;
    record(0, 0, null, `Start: error ${fmt(error(), 3)} m.`);
    draw();
  }

  /** Keeps the pose, forgets the run (after the target or the locks change). */
  function restartFromHere(why: string): void {
    history.length = 0;
    lastSubsteps = undefined;
    ws = solver.createWorkspace(problem, options);
    record(0, 0, null, `${why[0].toUpperCase()}${why.slice(1)}: start again from this pose, error ${fmt(error(), 3)} m.`);
    draw();
  }

  function describeSubstep(x: CcdSubstep): string {
    const limited = x.clampedByLimit ? ' (stopped by its limit)' : x.clampedByDamping ? ` (damped: wanted ${deg(x.desired)})` : x.clampedByObstacle ? ' (cut back by an obstacle)' : '';
    const unit = sk.variableUnit[sk.qOffset[x.joint]] === 0;
    return `${sk.jointNames[x.joint]} ${unit ? `turned ${deg(x.angle)}` : `slid ${fmt(x.angle, 3)} m`}${limited}`;
  }

  function subStep(): void {
    const { iteration, sub } = current();
    const count = ccdUpdateCount(problem, ws as CcdWorkspace);
    if (count === 0) return;
    const trace = ccdPartialSweep(problem, ws as CcdWorkspace, options, sub + 1, sub);
    lastSubsteps = copySubsteps(trace);
    const done = sub + 1 >= count;
    const x = lastSubsteps![0];
    record(done ? iteration + 1 : iteration, done ? 0 : sub + 1, trace, `Sweep ${iteration + 1}, joint ${sub + 1} of ${count}: ${x ? describeSubstep(x) : 'no change'}; error ${fmt(error(), 4)} m.`);
    draw();
  }

  function iterate(): void {
    const { iteration, sub } = current();
    let trace: StepTrace;
    if (isCcd && sub > 0) trace = ccdPartialSweep(problem, ws as CcdWorkspace, options, Infinity, sub);
    else trace = solver.step(problem, ws, options);
    lastSubsteps = copySubsteps(trace);
    const j = trace.jacobian;
    const extra = j?.alpha !== undefined ? `, α = ${fmt(j.alpha, 4)}` : j?.lambda !== undefined ? `, λ = ${fmt(j.lambda, 4)}` : '';
    const what = isCcd && lastSubsteps ? lastSubsteps.map(describeSubstep).join('; ') : `${SOLVER_LABELS[solverName]} step${extra}`;
    // what each layer did, when the lesson switched layers on (nothing in the lecture variant)
    const layers = describeLayers(trace).map((x) => ` ${x.label}: ${x.text}.`).join('');
    record(iteration + 1, 0, trace, `${isCcd ? 'Sweep' : 'Iteration'} ${iteration + 1}: ${what}; error ${fmt(error(), 4)} m.${layers}`);
    draw();
  }

  function stepBack(): void {
    if (history.length <= 1) return;
    history.pop();
    const e = current();
    sk.setQ(e.q);
    lastSubsteps = e.trace?.substeps;
    draw();
  }

  const converged = () => error() <= options.tolerance;

  function run(): Promise<void> {
    return new Promise((resolve) => {
      runButton.textContent = 'Pause';
      runButton.setAttribute('aria-pressed', 'true');
      const delay = reducedMotion ? 0 : isCcd ? 180 : 250;
      const tick = () => {
        if (converged() || current().iteration >= maxIterations) { stop(); resolve(); return; }
        if (isCcd && !reducedMotion) subStep(); else iterate();
        timer = window.setTimeout(tick, delay);
      };
      tick();
    });
  }

  function stop(): void {
    if (timer) window.clearTimeout(timer);
    timer = 0;
    runButton.textContent = 'Run';
    runButton.setAttribute('aria-pressed', 'false');
  }

  function draw(): void {
    view.main.replaceChildren();
    view.over.replaceChildren();
    const e = current();
    // the start pose, faint
    const saved = Float64Array.from(sk.q);
    sk.setQ(history[0].q);
    view.drawSkeleton(view.main, sk, { color: '#b8c0ca', width: 3, joints: false, dash: '5 4' });
    sk.setQ(saved);
    const lockedJoints = new Set<number>();
    for (let i = 0; i < sk.jointCount; i++) if (sk.jointDof[i] > 0 && locked[sk.qOffset[i]]) lockedJoints.add(i);
    view.drawSkeleton(view.main, sk, { highlight: lockedJoints, highlightColor: '#6b7480' });
    // the trace of the last step
    if (e.trace?.fabrik) {
      const pts = (a: Float64Array) => Array.from({ length: a.length / 3 }, (_, i) => view.p(a[3 * i], a[3 * i + 1], a[3 * i + 2]));
      const fwd = pts(e.trace.fabrik.forward), bwd = pts(e.trace.fabrik.backward);
      view.over.append(s('polyline', { points: fwd.map((p) => p.join(',')).join(' '), fill: 'none', stroke: 'var(--c4)', 'stroke-width': 2, 'stroke-dasharray': '4 3' }));
      fwd.forEach((p) => view.circle(view.over, p, 3.5, { fill: 'var(--c4)' }));
      view.over.append(s('polyline', { points: bwd.map((p) => p.join(',')).join(' '), fill: 'none', stroke: 'var(--c3)', 'stroke-width': 2 }));
    }
    const last = lastSubsteps && lastSubsteps.length ? lastSubsteps[lastSubsteps.length - 1] : undefined;
    if (isCcd && last && history.length > 1) {
      const P = view.p(...last.pivot), E = view.p(...last.effector), T = view.p(...last.target);
      view.arrow(view.over, P, E, 'var(--c1)', 2.5);
      view.arrow(view.over, P, T, 'var(--c2)', 2.5, '6 3');
      const [pu, pv] = project(plane, ...last.pivot);
      const [eu, ev] = project(plane, ...last.effector);
      const r = 0.35 * Math.hypot(eu - pu, ev - pv);
      const a0 = Math.atan2(ev - pv, eu - pu);
      const sign = last.axis[plane === 'xy' ? 2 : plane === 'xz' ? 1 : 0] >= 0 ? 1 : -1;
      if (Math.abs(last.angle) > 1e-4 && sk.variableUnit[sk.qOffset[last.joint]] === 0) view.arc(view.over, [pu, pv], r, a0, a0 + sign * last.angle, { stroke: 'var(--c5)', 'stroke-width': 3 });
      view.circle(view.over, P, 7, { fill: 'none', stroke: 'var(--c5)', 'stroke-width': 2.5 });
      view.text(view.over, [P[0] + 9, P[1] + 16], `${sk.jointNames[last.joint]}: ${deg(last.angle)}`, { 'font-size': 12, 'font-weight': 700 });
    }
    const errs = history.map((x) => Math.max(x.error, 1e-9));
    const its = history.map((x) => x.iteration + (x.sub ? x.sub / Math.max(1, isCcd ? ccdUpdateCount(problem, ws as CcdWorkspace) : 1) : 0));
    plot.setSeries([{ name: 'error', xs: its, ys: errs, color: 'var(--c1)', dots: true }]);
    plot.setCursor(its[its.length - 1]);
    const status = converged() ? 'converged' : e.iteration >= maxIterations ? 'gave up (iteration cap)' : e.iteration === 0 && e.sub === 0 ? 'ready' : 'iterating';
    readouts.replaceChildren(
      h('span', {}, `${isCcd ? 'sweep' : 'iteration'} ${e.iteration}${isCcd && e.sub ? ` + ${e.sub} joint${e.sub > 1 ? 's' : ''}` : ''}`),
      h('span', {}, `error ${fmt(e.error, 4)} m`),
      h('span', { class: converged() ? 'good' : '' }, status),
    );
    log.replaceChildren(...history.slice(-40).map((x, i, all) => h('p', { class: i === all.length - 1 ? 'current' : '' }, x.log)));
    log.scrollTop = log.scrollHeight;
    back.disabled = history.length <= 1;
    setLive('iteration', String(e.iteration));
    setLive('error', fmt(e.error, 4));
    setLive('q2', deg(sk.q[Math.min(1, sk.dof - 1)]));
    setState(`it=${e.iteration};sub=${e.sub};err=${e.error.toExponential(3)};q=${Array.from(sk.q, (x) => x.toFixed(3)).join(',')}`);
  }

  resetAll();
  return {
    destroy() { stop(); el.replaceChildren(); },
    /** the predict-then-check run: the lesson's own start and target, then iterate to the end */
    async run() {
      stop();
      target.splice(0, 3, ...initialTarget);
      problem.goals[0].position.set(target);
      targetHandle.set(project(plane, target[0], target[1], target[2]));
      resetAll();
      await run();
    },
  };
};
