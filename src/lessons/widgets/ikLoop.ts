/**
 * The lecture's IK pseudo-code, one line at a time (lesson 8), with the numbers each line computes
 * (../model/ikLoop.ts, on the core). Switch between the slide's sign (dp = p − pTarget) and the
 * corrected one (e = pTarget − p), and between three choices of J*.
 */
import type { MountWidget } from '../runtime/widgetApi';
import { cfgNumber, cfgNumbers, cfgString } from '../runtime/widgetApi';
import { h } from '../../ui/kit/dom';
import { button, select, drawingWidth } from '../runtime/controls';
import { fmt, deg } from '../../ui/kit/format';
import { loadSkeleton } from '../runtime/chains';
import { View2D, type Plane } from './view2d';
import { chainExtent } from './chainControls';
import { LinePlot } from './plot';
import { IkLoop, PSEUDO_CODE, type LoopMethod, type LoopSign } from '../model/ikLoop';

function matrix(M: Float64Array, rows: number, cols: number): HTMLTableElement {
  return h('table', { class: 'matrix small' }, h('tbody', {}, ...Array.from({ length: rows }, (_, r) =>
    h('tr', {}, ...Array.from({ length: cols }, (_, c) => h('td', { class: 'num' }, fmt(M[r * cols + c], 3)))))));
}

export const mount: MountWidget = async ({ mount: el, config, setState, setLive }) => {
  const sk = await loadSkeleton(cfgString(config, 'chain', 'planar3'));
  const plane: Plane = 'xy';
  const q0 = cfgNumbers(config, 'q') ?? [0.3, 0.6, 0.6];
  const t0 = cfgNumbers(config, 'target') ?? [1.2, 1.5, 0];
  const target = [t0[0], t0[1], t0[2] ?? 0];
  let method = cfgString(config, 'method', 'pseudo-inverse') as LoopMethod;
  let sign = cfgString(config, 'sign', 'slide') as LoopSign;
  const lambda = cfgNumber(config, 'lambda', 0.1);
  let loop: IkLoop;

  const W = drawingWidth(el, 300, 640);
  const view = new View2D({ width: W, height: Math.round(W * 0.6), plane, extent: chainExtent(sk, plane), grid: 0.5, label: 'The chain and its target, as the loop runs' });
  const code = h('div', { class: 'pseudo-code', role: 'list', tabindex: 0, 'aria-label': 'The pseudo-code; the highlighted line runs next' });
  const values = h('div', { class: 'loop-values' });
  const status = h('p', { class: 'widget-note', 'aria-live': 'polite' });
  const plot = new LinePlot({ title: 'Error after each iteration', xLabel: 'iteration', yLabel: '|pTarget − p| (m)', width: W, height: 150, log: true });

  const signSelect = select('Sign', [['slide', 'as on the slide: dp = p − pTarget'], ['corrected', 'corrected: e = pTarget − p']], sign, (v) => { sign = v as LoopSign; reset(); });
  const methodSelect = select('J*', [['pseudo-inverse', 'pseudo-inverse J†'], ['jacobian-transpose', 'transpose αJᵀ'], ['dls', `damped least squares (λ = ${lambda})`]], method, (v) => { method = v as LoopMethod; reset(); });
  el.append(
    h('div', { class: 'widget-row' }, signSelect.root, methodSelect.root),
    h('div', { class: 'loop-layout' }, code, view.svg),
    h('div', { class: 'widget-toolbar' },
      button('Next line', () => { loop.stepLine(); draw(); }),
      button('Next iteration', () => { loop.stepIteration(); draw(); }),
      button('Run to the end', () => { runToEnd(); }),
      button('Reset', () => reset())),
    status, values, plot.svg,
  );

  function runToEnd(): void {
    for (let i = 0; i < 400 && !loop.done; i++) loop.stepLine();
    draw();
  }

  function reset(): void {
    sk.setQ(q0.concat(new Array(Math.max(0, sk.dof - q0.length)).fill(0)));
    loop = new IkLoop(sk, target, { method, sign, rows: [0, 1], lambda, maxIterations: 30 });
    draw();
  }

  function draw(): void {
    const lines = PSEUDO_CODE[sign];
    code.replaceChildren(...lines.map((text, i) => h('div', { role: 'listitem', class: i === loop.line ? 'current' : '', 'aria-current': i === loop.line ? 'step' : null }, text)));
    view.main.replaceChildren();
    view.over.replaceChildren();
    view.drawSkeleton(view.main, sk);
    const T = view.p(target[0], target[1], target[2]);
    view.circle(view.over, T, 7, { fill: 'var(--target)', stroke: '#fff', 'stroke-width': 2 });
    const E = view.p(sk.effectorFrame[12], sk.effectorFrame[13], sk.effectorFrame[14]);
    // the vector the loop computed on line 1, drawn from the effector
    const dpEnd = view.p(sk.effectorFrame[12] + loop.dp[0], sk.effectorFrame[13] + loop.dp[1], sk.effectorFrame[14]);
    if (loop.line >= 2 || loop.iteration > 0) view.arrow(view.over, E, dpEnd, sign === 'slide' ? 'var(--bad)' : 'var(--good)', 2.5, '5 3');
    const name = sign === 'slide' ? 'dp' : 'e';
    values.replaceChildren(
      h('div', { class: 'readouts readout' },
        h('span', {}, `iteration ${loop.iteration}`),
        h('span', {}, `${name} = (${fmt(loop.dp[0], 3)}, ${fmt(loop.dp[1], 3)})`),
        h('span', {}, `|pTarget − p| = ${fmt(loop.error(), 4)} m`),
        ...(method === 'jacobian-transpose' && Number.isFinite(loop.alpha) ? [h('span', {}, `α = ${fmt(loop.alpha, 4)}`)] : []),
        h('span', {}, `dAngle = (${Array.from(loop.dAngle, (x) => deg(x)).join(', ')})`),
        h('span', {}, `Angle = (${Array.from(sk.q, (x) => deg(x)).join(', ')})`)),
      h('div', { class: 'matrix-pair' },
        h('figure', {}, h('figcaption', {}, 'J (rows x, y)'), matrix(loop.J, loop.m, loop.n)),
        h('figure', {}, h('figcaption', {}, 'J*'), matrix(loop.Jstar, loop.n, loop.m))),
    );
    const errs = loop.errors;
    plot.setSeries([{ name: 'error', xs: errs.map((_, i) => i), ys: errs.map((e) => Math.max(e, 1e-9)), color: sign === 'slide' ? 'var(--bad)' : 'var(--c1)', dots: true }]);
    const grew = errs.length > 1 && errs[errs.length - 1] > errs[0];
    status.textContent = loop.done
      ? `The loop ended: ${loop.reason}.${grew ? ' The error grew: with dp = p − pTarget every step goes away from the target.' : ''}`
      : grew ? 'The error is growing: this dp points from the target to the effector, so J*·dp moves the effector away.' : '';
    status.className = grew ? 'widget-note bad' : 'widget-note';
    setLive('iteration', String(loop.iteration));
    setLive('error', fmt(loop.error(), 4));
    setState(`sign=${sign};method=${method};line=${loop.line};it=${loop.iteration};err=${loop.error().toExponential(3)}`);
  }

  reset();
  return { destroy() { el.replaceChildren(); }, run() { runToEnd(); } };
};
