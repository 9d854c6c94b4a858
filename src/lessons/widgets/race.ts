/**
 * A race (lessons 6, 8, 9): several solvers of the core, or one solver with different options, on
 * the same chain, start and target. Error against iteration for all of them on one log plot; the
 * pose of each at any iteration (the slider); iterations to converge, the final error and how much
 * the joints still moved in the last iteration (a pose that jitters, or flips between two mirror
 * images, keeps moving even where its error looks flat). Each lane says which variant it runs (the
 * lecture variant unless its entry sets variant=enhanced or a layer). With `vary`, a second slider
 * moves one option (λ, a fixed α …) in the entries that set it, and the race runs again. Drag the
 * target in any of the small views to race again.
 */
import type { MountWidget } from '../runtime/widgetApi';
import { cfgNumber, cfgNumbers, cfgString } from '../runtime/widgetApi';
import { h } from '../../ui/kit/dom';
import { slider, drawingWidth } from '../runtime/controls';
import { fmt, sci } from '../../ui/kit/format';
import { loadChain } from '../runtime/chains';
import { solverFor } from '../runtime/solvers';
import { View2D, project, type Plane, type Vec2 } from './view2d';
import { chainExtent } from './chainControls';
import { LinePlot, legend } from './plot';
import { parseRaceEntries, parseRaceVary, type RaceVary } from '../raceEntries';
import { variantCaption } from '../solverSettings';
import { OPTIONS, formatOption } from '../../core/ik/registry';
import { Skeleton } from '../../core/chain/skeleton';
import { makeProblem, maxPositionError } from '../../core/ik/goals';
import { withDefaults } from '../../core/ik/solve';

const COLORS = ['var(--c1)', 'var(--c2)', 'var(--c3)', 'var(--c4)', 'var(--c5)', 'var(--c6)', '#444', '#8a4b00'];
const DASHES = [undefined, '6 3', '2 3', '8 3 2 3', undefined, '6 3', '2 3', '8 3 2 3'];

/** The locked variables of a race entry (joint names → one flag per joint variable). */
function lockedOf(sk: Skeleton, names: string[]): Uint8Array {
  const locked = new Uint8Array(sk.dof);
  for (const name of names) {
    const j = sk.jointIndex(name);
    if (j < 0) throw new Error(`no joint ${name} in ${sk.name}`);
    for (let d = 0; d < sk.jointDof[j]; d++) locked[sk.qOffset[j] + d] = 1;
  }
  return locked;
}

interface Run { errors: number[]; poses: Float64Array[]; converged: number | null; error: string | null }

/** The largest change of a joint variable from pose a to pose b (radians, or metres for a slide). */
function largestChange(a: Float64Array, b: Float64Array): number {
  let d = 0;
  for (let v = 0; v < a.length; v++) d = Math.max(d, Math.abs(b[v] - a[v]));
  return d;
}

export const mount: MountWidget = async ({ mount: el, config, setState, setLive }) => {
  const description = await loadChain(cfgString(config, 'chain', 'planar3'));
  const entries = parseRaceEntries(cfgString(config, 'entries', 'ccd'));
  const vary: RaceVary | null = typeof config.vary === 'string' ? parseRaceVary(config.vary, entries) : null;
  const plane = cfgString(config, 'plane', 'xy') as Plane;
  const iterations = Math.max(1, Math.min(500, cfgNumber(config, 'iterations', 40)));
  const q0 = cfgNumbers(config, 'q');
  const t0 = cfgNumbers(config, 'target') ?? [1.2, 1.4, 0];
  const target = [t0[0], t0[1], t0[2] ?? 0];
  const skeletons = entries.map(() => new Skeleton(description));
  const startQ = new Float64Array(skeletons[0].dof);
  if (q0) startQ.set(q0.slice(0, startQ.length));
  let runs: Run[] = [];
  let shown = 0;
  let shownOnce = false;

  const W = drawingWidth(el, 300, 720);
  const cols = W >= 600 ? 3 : 2;
  const small = Math.floor((W - (cols - 1) * 8) / cols);
  skeletons[0].setQ(startQ);
  // the views start with the whole reach, then zoom to what the race visits (see fitViews)
  let extent = chainExtent(skeletons[0], plane);
  /** An entry's name in the legend, the captions and the table: its label, and the varied option's value. */
  const laneLabel = (k: number) => {
    if (!vary || !vary.entries.includes(k)) return entries[k].label;
    return `${entries[k].label}, ${OPTIONS[vary.key].label.toLowerCase()} ${formatOption(OPTIONS[vary.key], Number(entries[k].options[vary.key]))}`;
  };
  const views = entries.map((entry, k) => {
    const view = new View2D({ width: small, height: Math.round(small * 0.85), plane, extent, label: `${entry.label}: the pose at the chosen iteration` });
    const [u, v] = project(plane, target[0], target[1], target[2]);
    const handle = view.draggable('Target', [u, v], (p) => moveTarget(p));
    const name = h('span', {}, ` ${entry.label}`);
    const variant = h('span', { class: 'race-variant' }, variantCaption(entry.solver, withDefaults(entry.options)));
    return { view, handle, name, caption: h('p', { class: 'race-caption' }, h('span', { class: 'swatch', style: `background:${COLORS[k]}` }), h('span', { class: 'race-lane' }, name, variant)) };
  });
  const plot = new LinePlot({ title: 'Distance to the target', xLabel: 'iteration', yLabel: 'error (m)', width: W, height: 220, log: true });
  const table = h('table', {});
  const legendBox = h('div', {});
  const iterationSlider = slider({ label: 'iteration', min: 0, max: iterations, step: 1, value: 0, format: (x) => fmt(x, 0), onInput: (x) => { shown = x; drawPoses(); } });
  // the varied option's slider: it starts at the value the (first) entry gives
  const varySlider = vary ? slider({
    label: `${OPTIONS[vary.key].label} (${vary.entries.map((k) => entries[k].label).join(', ')})`,
    min: vary.min, max: vary.max, step: vary.step, value: Number(entries[vary.entries[0]].options[vary.key]),
    format: (x) => formatOption(OPTIONS[vary.key], x),
    onInput: (x) => {
      for (const k of vary.entries) (entries[k].options as Record<string, unknown>)[vary.key] = x;
      race();
    },
  }) : null;

  el.append(
    ...(varySlider ? [varySlider.root] : []),
    legendBox,
    plot.svg,
    iterationSlider.root,
    h('div', { class: 'race-grid', style: `grid-template-columns: repeat(${cols}, minmax(0, 1fr))` }, ...views.map((v) => h('figure', { class: 'race-cell' }, v.view.svg, v.caption))),
    h('div', { class: 'table-scroll', tabindex: 0 }, table),
  );

  function moveTarget(p: Vec2): void {
    if (plane === 'xy') { target[0] = p[0]; target[1] = p[1]; } else if (plane === 'xz') { target[0] = p[0]; target[2] = p[1]; } else { target[1] = p[0]; target[2] = p[1]; }
    for (const v of views) v.handle.set(p);
    race();
  }

  /** Runs every entry. (Time per iteration is measured by the perf widget, on chains long enough to time.) */
  function race(): void {
    runs = runOnce();
    fitViews();
    show();
  }

  /** Zooms the small views onto the root, the target and every pose of the race (with a margin), so
   * that the chains are drawn large; the views only ever grow, so a dragged target stays put. */
  function fitViews(): void {
    let x0 = Infinity, x1 = -Infinity, y0 = Infinity, y1 = -Infinity;
    const add = (x: number, y: number, z: number) => {
      const [u, v] = project(plane, x, y, z);
      x0 = Math.min(x0, u); x1 = Math.max(x1, u); y0 = Math.min(y0, v); y1 = Math.max(y1, v);
    };
    add(target[0], target[1], target[2]);
    runs.forEach((r, k) => {
      const sk = skeletons[k];
      for (const q of r.poses) {
        sk.setQ(q);
        for (let i = 0; i < sk.jointCount; i++) add(sk.jointFrame[16 * i + 12], sk.jointFrame[16 * i + 13], sk.jointFrame[16 * i + 14]);
        add(sk.effectorFrame[12], sk.effectorFrame[13], sk.effectorFrame[14]);
      }
    });
    if (!Number.isFinite(x0)) return;
    const pad = 0.12 * Math.max(x1 - x0, y1 - y0, 0.5);
    const fitted = { x0: x0 - pad, x1: x1 + pad, y0: y0 - pad, y1: y1 + pad };
    const first = !shownOnce;
    extent = first ? fitted : { x0: Math.min(extent.x0, fitted.x0), x1: Math.max(extent.x1, fitted.x1), y0: Math.min(extent.y0, fitted.y0), y1: Math.max(extent.y1, fitted.y1) };
    shownOnce = true;
    const [u, v] = project(plane, target[0], target[1], target[2]);
    for (const { view, handle } of views) { view.setExtent(extent); handle.set([u, v]); }
  }

  function runOnce(): Run[] {
    return entries.map((entry, k) => {
      const sk = skeletons[k];
      sk.setQ(startQ);
      sk.clampToLimits(); sk.forward();
      const run: Run = { errors: [], poses: [], converged: null, error: null };
      try {
        const solver = solverFor(entry.solver);
        const options = withDefaults(entry.options);
        const problem = makeProblem(sk, [{ position: target }], [], lockedOf(sk, entry.locked));
        const ws = solver.createWorkspace(problem, options);
        run.errors.push(maxPositionError(problem));
        run.poses.push(Float64Array.from(sk.q));
        if (run.errors[0] <= options.tolerance) run.converged = 0;
        for (let i = 1; i <= iterations; i++) {
          if (run.converged !== null) { run.errors.push(run.errors[i - 1]); run.poses.push(run.poses[i - 1]); continue; }
          const trace = solver.step(problem, ws, options);
          run.errors.push(trace.errorAfter);
          run.poses.push(Float64Array.from(sk.q));
          if (trace.errorAfter <= options.tolerance) run.converged = i;
        }
      } catch (error) {
        run.error = (error as Error).message;
      }
      return run;
    });
  }

  function show(): void {
    const xs = Array.from({ length: iterations + 1 }, (_, i) => i);
    legendBox.replaceChildren(legend(entries.map((_, k) => ({ name: laneLabel(k), color: COLORS[k], dash: DASHES[k] }))));
    views.forEach((v, k) => { v.name.textContent = ` ${laneLabel(k)}`; });
    plot.setSeries(runs.map((r, k) => ({ name: laneLabel(k), xs: xs.slice(0, r.errors.length), ys: r.errors.map((e) => Math.max(e, 1e-7)), color: COLORS[k], dash: DASHES[k] })));
    // the joints' largest change in the last iteration: near 0 once a pose has come to rest
    const lastChange = (r: Run) => (r.poses.length > 1 ? largestChange(r.poses[r.poses.length - 2], r.poses[r.poses.length - 1]) : 0);
    const angles = skeletons[0].variableUnit.every((u) => u === 0); // every variable an angle: show degrees
    const change = (r: Run) => (angles ? `${fmt((lastChange(r) * 180) / Math.PI, 2)}°` : fmt(lastChange(r), 4));
    table.replaceChildren(
      h('thead', {}, h('tr', {}, ...['Solver', 'converged (error ≤ 1 mm) after', `error after ${iterations}`, 'last step’s largest Δθ'].map((c) => h('th', { scope: 'col' }, c)))),
      h('tbody', {}, ...runs.map((r, k) => h('tr', {},
        h('th', { scope: 'row' }, laneLabel(k)),
        h('td', { class: 'num' }, r.error ? r.error : r.converged === null ? 'not yet' : `${r.converged} iteration${r.converged === 1 ? '' : 's'}`),
        h('td', { class: 'num' }, r.error ? '—' : sci(r.errors[r.errors.length - 1])),
        h('td', { class: 'num' }, r.error ? '—' : r.converged !== null ? 'converged' : change(r)))),
      ),
    );
    runs.forEach((r, k) => setLive(`it${k + 1}`, r.converged === null ? 'not yet' : String(r.converged)));
    drawPoses();
  }

  function drawPoses(): void {
    plot.setCursor(shown);
    views.forEach(({ view }, k) => {
      const r = runs[k];
      view.main.replaceChildren();
      const sk = skeletons[k];
      if (!r || r.error) return;
      sk.setQ(r.poses[Math.min(shown, r.poses.length - 1)]);
      view.drawSkeleton(view.main, sk, { color: COLORS[k], width: 3.5 });
    });
    const varied = vary ? `;${vary.key}=${Number(entries[vary.entries[0]].options[vary.key]).toFixed(3)}` : '';
    setState(`shown=${shown};target=${target.map((x) => x.toFixed(2)).join(',')};converged=${runs.map((r) => r.converged ?? '-').join(',')}${varied}`);
  }

  race();
  shown = iterations;
  iterationSlider.set(shown);
  drawPoses();
  return { destroy() { el.replaceChildren(); }, run() { shown = iterations; iterationSlider.set(shown); drawPoses(); } };
};
