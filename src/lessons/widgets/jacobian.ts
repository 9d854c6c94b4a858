/**
 * The Jacobian, two ways (lesson 7): analytically, column i = aᵢ × qᵢ (the core's analyticJacobian),
 * and numerically by central differences (numericalJacobian), side by side with their difference,
 * live as the joints move. The picture shows, for the chosen column, the axis aᵢ, the vector qᵢ from
 * the joint to the effector, and the column itself as the effector's velocity per unit joint speed.
 */
import type { MountWidget } from '../runtime/widgetApi';
import { cfgNumbers, cfgString } from '../runtime/widgetApi';
import { h } from '../../ui/kit/dom';
import { drawingWidth } from '../runtime/controls';
import { fmt, sci } from '../../ui/kit/format';
import { loadSkeleton } from '../runtime/chains';
import { View2D, project, type Plane } from './view2d';
import { chainExtent, effectorIn, jointSliders } from './chainControls';
import { analyticJacobian, numericalJacobian, NUMERICAL_JACOBIAN_STEP } from '../../core/chain/jacobian';

const COLORS = ['var(--c1)', 'var(--c2)', 'var(--c3)', 'var(--c4)', 'var(--c5)', 'var(--c6)'];

function matrixTable(caption: string, M: Float64Array, rows: number, cols: number, rowNames: string[], colNames: string[], highlight: number): HTMLTableElement {
  return h('table', { class: 'matrix' },
    h('caption', {}, caption),
    h('thead', {}, h('tr', {}, h('th', { scope: 'col' }, 'row'), ...colNames.map((c, j) => h('th', { scope: 'col', class: `num${j === highlight ? ' hl' : ''}` }, c)))),
    h('tbody', {}, ...Array.from({ length: rows }, (_, r) => h('tr', {},
      h('th', { scope: 'row' }, rowNames[r]),
      ...Array.from({ length: cols }, (_, c) => h('td', { class: `num${c === highlight ? ' hl' : ''}` }, fmt(M[r * cols + c], 4)))))));
}

export const mount: MountWidget = async ({ mount: el, config, setState, setLive }) => {
  const sk = await loadSkeleton(cfgString(config, 'chain', 'planar3'));
  const plane = cfgString(config, 'plane', 'xy') as Plane;
  const q0 = cfgNumbers(config, 'q');
  if (q0) sk.setQ(q0.concat(new Array(Math.max(0, sk.dof - q0.length)).fill(0)));
  const n = sk.dof;
  let column = Math.min(n - 1, 0);
  const JA = new Float64Array(6 * n);
  const JN = new Float64Array(3 * n);

  const W = drawingWidth(el, 300, 640);
  const view = new View2D({ width: W, height: Math.round(W * 0.62), plane, extent: chainExtent(sk, plane), grid: 0.5, label: 'The chain with the chosen Jacobian column drawn at the effector' });
  const columnButtons = h('div', { class: 'widget-toolbar', role: 'group', 'aria-label': 'Column of J' });
  const buttons = Array.from({ length: n }, (_, i) => {
    const b = h('button', { type: 'button', 'aria-pressed': String(i === column) }, `column ${i + 1}`);
    b.addEventListener('click', () => { column = i; buttons.forEach((x, k) => x.setAttribute('aria-pressed', String(k === i))); draw(); });
    columnButtons.append(b);
    return b;
  });
  const detail = h('div', { class: 'readouts readout jacobian-detail' });
  const tables = h('div', { class: 'matrix-pair' });
  const agreement = h('p', { class: 'widget-note' });
  const sliders = jointSliders(sk, (v, x) => { sk.q[v] = x; sk.forward(); draw(); });
  el.append(view.svg, columnButtons, detail, sliders.root, tables, agreement);

  function draw(): void {
    analyticJacobian(sk, [0], 6, JA); // rows 0–2: aᵢ × qᵢ; rows 3–5: the world axis aᵢ
    numericalJacobian(sk, [0], 3, JN);
    view.main.replaceChildren();
    view.over.replaceChildren();
    view.drawSkeleton(view.main, sk);
    const [ex, ey] = effectorIn(sk, plane);
    const E = view.toScreen(ex, ey);
    const rowsInPlane = plane === 'xy' ? [0, 1] : plane === 'xz' ? [0, 2] : [1, 2];
    for (let c = 0; c < n; c++) {
      const k = 0.45;
      const tip = view.toScreen(ex + k * JA[rowsInPlane[0] * n + c], ey + k * JA[rowsInPlane[1] * n + c]);
      view.arrow(view.over, E, tip, COLORS[c % COLORS.length], c === column ? 3.5 : 1.5, c === column ? undefined : '3 3');
    }
    // the chosen joint: its origin oᵢ, the vector qᵢ = p − oᵢ, its axis aᵢ
    const j = sk.variableJoint[column];
    const o = sk.jointFrame, b = 16 * j;
    const O = view.p(o[b + 12], o[b + 13], o[b + 14]);
    view.arrow(view.over, O, E, COLORS[column % COLORS.length], 1.5, '6 4');
    const a = [JA[3 * n + column], JA[4 * n + column], JA[5 * n + column]];
    const normal = plane === 'xy' ? 2 : plane === 'xz' ? 1 : 0;
    const [au, av] = project(plane, a[0], a[1], a[2]);
    if (Math.abs(a[normal]) > 0.99) {
      // the axis points out of (⊙) or into (⊗) the page
      view.circle(view.over, O, 9, { fill: 'none', stroke: COLORS[column % COLORS.length], 'stroke-width': 2 });
      if (a[normal] > 0) view.circle(view.over, O, 2.5, { fill: COLORS[column % COLORS.length] });
      else { view.line(view.over, [O[0] - 6, O[1] - 6], [O[0] + 6, O[1] + 6], { stroke: COLORS[column % COLORS.length] }); view.line(view.over, [O[0] - 6, O[1] + 6], [O[0] + 6, O[1] - 6], { stroke: COLORS[column % COLORS.length] }); }
    } else {
      view.arrow(view.over, O, [O[0] + 40 * au, O[1] - 40 * av], '#6b7480', 2);
    }
    const qv = [sk.effectorFrame[12] - o[b + 12], sk.effectorFrame[13] - o[b + 13], sk.effectorFrame[14] - o[b + 14]];
    const vec = (v: ArrayLike<number>) => `(${fmt(v[0], 3)}, ${fmt(v[1], 3)}, ${fmt(v[2], 3)})`;
    const colA = [JA[column], JA[n + column], JA[2 * n + column]];
    const colN = [JN[column], JN[n + column], JN[2 * n + column]];
    detail.replaceChildren(
      h('span', {}, `a${column + 1} = ${vec(a)}`),
      h('span', {}, `q${column + 1} = p − o${column + 1} = ${vec(qv)}`),
      h('span', {}, `a${column + 1} × q${column + 1} = ${vec(colA)}`),
      h('span', {}, `numerical column = ${vec(colN)}`),
    );
    let worst = 0;
    for (let i = 0; i < 3 * n; i++) worst = Math.max(worst, Math.abs(JA[i] - JN[i]));
    const colNames = Array.from({ length: n }, (_, c) => `θ${c + 1}`);
    tables.replaceChildren(
      matrixTable('Analytic: columns aᵢ × qᵢ', JA, 3, n, ['∂px', '∂py', '∂pz'], colNames, column),
      matrixTable(`Numerical: central differences, h = ${NUMERICAL_JACOBIAN_STEP}`, JN, 3, n, ['∂px', '∂py', '∂pz'], colNames, column),
    );
    agreement.textContent = `Largest difference between the two: ${sci(worst)} (rounding and the O(h²) error of central differences).`;
    agreement.className = worst < 1e-6 ? 'widget-note good' : 'widget-note bad';
    setLive('diff', sci(worst));
    for (let c = 0; c < Math.min(n, 4); c++) {
      setLive(`jx${c + 1}`, JA[c]); setLive(`jy${c + 1}`, JA[n + c]);
    }
    setState(`col=${column};q=${Array.from(sk.q, (x) => x.toFixed(3)).join(',')};diff=${worst.toExponential(1)}`);
  }

  draw();
  return { destroy() { el.replaceChildren(); } };
};
