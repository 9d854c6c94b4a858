/**
 * Analytic two-link IK (lesson 5): drag the target. The reachable annulus |l1 − l2| ≤ r ≤ l1 + l2,
 * both elbow solutions of the core's twoLinkIK (law of cosines, then atan2), and the slide's
 * formulas taken literally (slideTheta2, slideTheta1) with where they put the arm (twoLinkFK).
 */
import type { MountWidget } from '../runtime/widgetApi';
import { cfgNumber, cfgNumbers } from '../runtime/widgetApi';
import { h, svg as s } from '../../ui/kit/dom';
import { slider, drawingWidth } from '../runtime/controls';
import { fmt, deg } from '../../ui/kit/format';
import { View2D, type Vec2 } from './view2d';
import { twoLinkIK, slideTheta1, slideTheta2, workspaceAnnulus, createTwoLinkSolution, type TwoLinkAngles } from '../../core/ik/analytic';
import { Skeleton } from '../../core/chain/skeleton';
import { twoLinkChain } from './chainBuilders';
import { ELBOW_WORDS, twoLinkSolutionCount } from '../model/twoLink';

export const mount: MountWidget = ({ mount: el, config, setState, setLive }) => {
  let l1 = cfgNumber(config, 'l1', 1);
  let l2 = cfgNumber(config, 'l2', 0.7);
  const t0 = cfgNumbers(config, 'target') ?? [1.1, 0.9];
  let target: Vec2 = [t0[0], t0[1]];
  const solution = createTwoLinkSolution();
  let sk = new Skeleton(twoLinkChain(l1, l2));
  /** The elbow (P1) and tip (P2) of a pose, from the core's forward kinematics. */
  const pose = (a: TwoLinkAngles) => {
    sk.q[0] = a.theta1; sk.q[1] = a.theta2; sk.forward();
    return { elbow: [sk.jointFrame[16 + 12], sk.jointFrame[16 + 13]] as Vec2, tip: [sk.effectorFrame[12], sk.effectorFrame[13]] as Vec2 };
  };

  const W = drawingWidth(el, 300, 640);
  const view = new View2D({ width: W, height: Math.round(W * 0.8), extent: { x0: -2.2, x1: 2.2, y0: -2, y1: 2.2 }, grid: 0.5, label: 'Two-link arm, its reachable annulus and both elbow solutions' });
  const annulusLayer = s('g');
  view.back.append(annulusLayer);
  const table = h('table', { class: 'annulus-table' });
  const status = h('p', { class: 'widget-note', 'aria-live': 'polite' });
  const handle = view.draggable('Target', target, (p) => { target = p; update(); });

  el.append(
    view.svg,
    h('ul', { class: 'legend' },
      legendItem('var(--c1)', `elbow +1: ${ELBOW_WORDS.ccw}`, ''), legendItem('var(--c3)', `elbow −1: ${ELBOW_WORDS.cw}`, '6 3'),
      legendItem('var(--bad)', 'the slide’s formulas, literally', '2 3')),
    status,
    slider({ label: 'l1 (m)', min: 0.3, max: 1.3, step: 0.01, value: l1, format: (x) => fmt(x, 2), onInput: (x) => { l1 = x; sk = new Skeleton(twoLinkChain(l1, l2)); update(); } }).root,
    slider({ label: 'l2 (m)', min: 0.3, max: 1.3, step: 0.01, value: l2, format: (x) => fmt(x, 2), onInput: (x) => { l2 = x; sk = new Skeleton(twoLinkChain(l1, l2)); update(); } }).root,
    h('div', { class: 'table-scroll', tabindex: 0 }, table),
  );

  function drawArm(angles: TwoLinkAngles, color: string, dash: string, width = 4): void {
    const { elbow, tip } = pose(angles);
    const O = view.toScreen(0, 0), M = view.toScreen(elbow[0], elbow[1]), E = view.toScreen(tip[0], tip[1]);
    view.line(view.main, O, M, { stroke: color, 'stroke-width': width, 'stroke-dasharray': dash, opacity: 0.9 });
    view.line(view.main, M, E, { stroke: color, 'stroke-width': width, 'stroke-dasharray': dash, opacity: 0.9 });
    view.circle(view.main, M, 4, { fill: '#fff', stroke: color, 'stroke-width': 2 });
    view.circle(view.main, E, 4, { fill: color });
  }

  function update(): void {
    const { inner, outer } = workspaceAnnulus(l1, l2);
    annulusLayer.replaceChildren();
    const c = view.toScreen(0, 0);
    annulusLayer.append(
      s('circle', { cx: c[0], cy: c[1], r: view.len(outer), fill: 'var(--c6)', opacity: 0.18 }),
      s('circle', { cx: c[0], cy: c[1], r: view.len(inner), fill: '#fbfcfd' }),
      s('circle', { cx: c[0], cy: c[1], r: view.len(outer), fill: 'none', stroke: 'var(--c1)', 'stroke-dasharray': '4 3' }),
      s('circle', { cx: c[0], cy: c[1], r: view.len(inner), fill: 'none', stroke: 'var(--c1)', 'stroke-dasharray': '4 3' }),
    );
    const [x, y] = target;
    twoLinkIK(l1, l2, x, y, solution);
    const gamma = slideTheta2(l1, l2, x, y); // the slide's θ2: the interior angle at the elbow
    const slide1 = slideTheta1(l1, l2, x, y, gamma);
    const slidePose = { theta1: slide1, theta2: gamma };
    const missOf = (a: TwoLinkAngles) => { const p = pose(a).tip; return Math.hypot(p[0] - x, p[1] - y); };
    const miss = missOf(slidePose);

    view.main.replaceChildren();
    view.over.replaceChildren();
    view.circle(view.main, c, 3.5, { fill: '#1b1f24' });
    if (Number.isFinite(slide1) && Number.isFinite(gamma)) drawArm(slidePose, 'var(--bad)', '2 3', 3);
    drawArm(solution.elbowNegative, 'var(--c3)', '6 3');
    drawArm(solution.elbowPositive, 'var(--c1)', '');
    const r = solution.distance;
    // how many solutions (../model/twoLink.ts), within the 5 mm a keyboard step can land on
    const count = twoLinkSolutionCount(l1, l2, r, 0.005 / (l1 + l2));
    status.textContent = solution.reachable
      ? count === Infinity
        ? `r = ${fmt(r, 3)} m: the target is on the shoulder and l1 = l2, so the folded arm reaches it whatever θ1 is: infinitely many solutions (the two drawn are two of them).`
        : count === 1
          ? `r = ${fmt(r, 3)} m is on the ${r > (inner + outer) / 2 ? 'outer' : 'inner'} circle of the annulus ${fmt(inner, 2)} ≤ r ≤ ${fmt(outer, 2)}: one solution, the arm ${r > (inner + outer) / 2 ? 'straight' : 'folded'} (the two drawn coincide).`
          : `r = ${fmt(r, 3)} m is inside the annulus ${fmt(inner, 2)} ≤ r ≤ ${fmt(outer, 2)}: two solutions.`
      : `r = ${fmt(r, 3)} m is ${solution.clamped === 'outside' ? 'beyond the outer circle' : 'inside the hole'}: out of reach. Both “solutions” are the nearest reachable pose; the slide’s acos has no answer (its argument leaves [−1, 1]).`;
    status.className = solution.reachable ? 'widget-note' : 'widget-note bad';

    const row = (label: string, a: TwoLinkAngles, reach: string, cls = '') => h('tr', { class: cls },
      h('th', { scope: 'row' }, label), h('td', { class: 'num' }, deg(a.theta1)), h('td', { class: 'num' }, deg(a.theta2)), h('td', { class: 'num' }, reach));
    table.replaceChildren(
      h('thead', {}, h('tr', {}, h('th', { scope: 'col' }, 'Pose'), h('th', { scope: 'col', class: 'num' }, 'θ1'), h('th', { scope: 'col', class: 'num' }, 'θ2'), h('th', { scope: 'col', class: 'num' }, 'tip misses the target by'))),
      h('tbody', {},
        row('elbow +1 (twoLinkIK)', solution.elbowPositive, `${fmt(missOf(solution.elbowPositive), 4)} m`),
        row('elbow −1 (twoLinkIK)', solution.elbowNegative, `${fmt(missOf(solution.elbowNegative), 4)} m`),
        row('the slide, literally', slidePose, Number.isFinite(miss) ? `${fmt(miss, 4)} m` : 'no answer (NaN)', 'bad'),
      ),
    );
    const live: Record<string, string> = {
      x: fmt(x, 3), y: fmt(y, 3), r: fmt(r, 3), inner: fmt(inner, 3), outer: fmt(outer, 3),
      gamma: Number.isFinite(gamma) ? deg(gamma) : 'NaN', slideTheta1: Number.isFinite(slide1) ? deg(slide1) : 'NaN',
      theta2: deg(solution.elbowPositive.theta2), theta1: deg(solution.elbowPositive.theta1),
      theta2neg: deg(solution.elbowNegative.theta2), theta1neg: deg(solution.elbowNegative.theta1),
      piMinusGamma: Number.isFinite(gamma) ? deg(Math.PI - gamma) : 'NaN',
      miss: Number.isFinite(miss) ? `${fmt(miss, 3)} m` : 'nothing: there is no arm (NaN)',
    };
    for (const [k, v] of Object.entries(live)) setLive(k, v);
    setState(`target=${x.toFixed(3)},${y.toFixed(3)};reachable=${solution.reachable};t2=${solution.elbowPositive.theta2.toFixed(4)}`);
  }

  update();
  return {
    destroy() { el.replaceChildren(); },
    run() { handle.set(target); update(); },
  };
};

function legendItem(color: string, text: string, dash: string): HTMLLIElement {
  return h('li', {}, s('svg', { width: 22, height: 8, 'aria-hidden': 'true' }, s('line', { x1: 1, x2: 21, y1: 4, y2: 4, stroke: color, 'stroke-width': 3, 'stroke-dasharray': dash || null })), text);
}
