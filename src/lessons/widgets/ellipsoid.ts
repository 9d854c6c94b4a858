/**
 * Singular values and the manipulability ellipse (lesson 8). J = UΣVᵀ (the core's SVD of the
 * in-plane Jacobian): unit joint speeds |Δθ| = 1 move the effector onto the ellipse with semi-axes
 * σ₁u₁ and σ₂u₂. Near a singularity σ₂ → 0: the ellipse flattens, and asking for motion along u₂
 * makes the pseudo-inverse's 1/σ₂ explode, while damped least squares stays bounded. The three
 * answers are the core's lecture formulas (src/core/ik/lecture/pseudoInverse.ts, dls.ts).
 */
import type { MountWidget } from '../runtime/widgetApi';
import { cfgNumber, cfgNumbers, cfgString } from '../runtime/widgetApi';
import { h, svg as s } from '../../ui/kit/dom';
import { drawingWidth, slider } from '../runtime/controls';
import { fmt } from '../../ui/kit/format';
import { loadSkeleton } from '../runtime/chains';
import { View2D, type Plane } from './view2d';
import { chainExtent, effectorIn, jointSliders } from './chainControls';
import { analyticJacobian } from '../../core/chain/jacobian';
import { createSvdWorkspace, manipulability, mulJ } from '../../core/math/linalg';
import { pseudoInverseDelta } from '../../core/ik/lecture/pseudoInverse';
import { dlsDelta } from '../../core/ik/lecture/dls';
import { selectRows, svdOf, vectorNorm } from '../model/inverses';

export const mount: MountWidget = async ({ mount: el, config, setState, setLive }) => {
  const sk = await loadSkeleton(cfgString(config, 'chain', 'planar2'));
  const plane = cfgString(config, 'plane', 'xy') as Plane;
  const q0 = cfgNumbers(config, 'q');
  if (q0) sk.setQ(q0.concat(new Array(Math.max(0, sk.dof - q0.length)).fill(0)));
  let lambda = cfgNumber(config, 'lambda', 0.1);
  const n = sk.dof;
  const rows = plane === 'xy' ? [0, 1] : plane === 'xz' ? [0, 2] : [1, 2];
  const J3 = new Float64Array(3 * n);

  const W = drawingWidth(el, 300, 640);
  const view = new View2D({ width: W, height: Math.round(W * 0.62), plane, extent: chainExtent(sk, plane), grid: 0.5, label: 'The chain with its manipulability ellipse at the effector' });
  const readouts = h('div', { class: 'readouts readout' });
  const table = h('table', {});
  const sliders = jointSliders(sk, (v, x) => { sk.q[v] = x; sk.forward(); draw(); });
  el.append(
    view.svg, readouts, sliders.root,
    slider({ label: 'DLS damping λ', min: 0.01, max: 0.5, step: 0.01, value: lambda, format: (x) => fmt(x, 2), onInput: (x) => { lambda = x; draw(); } }).root,
    h('p', { class: 'widget-title' }, 'Ask for a 1 cm move along the weakest direction u₂:'),
    h('div', { class: 'table-scroll', tabindex: 0 }, table),
  );

  function draw(): void {
    analyticJacobian(sk, [0], 3, J3);
    const J = selectRows(J3, n, rows); // 2×n: the plane's two rows
    const res = svdOf(J, 2, n);
    const [s1, s2] = [res.sigma[0], res.sigma[1] ?? 0];
    const u1 = [res.U[0], res.U[2]], u2 = [res.U[1], res.U[3]]; // columns of U (2×2, row-major)
    const w = manipulability(res.sigma);
    view.main.replaceChildren();
    view.over.replaceChildren();
    view.drawSkeleton(view.main, sk);
    const [ex, ey] = effectorIn(sk, plane);
    const E = view.toScreen(ex, ey);
    const k = 0.35; // metres of ellipse per unit of σ
    const angle = (Math.atan2(u1[1], u1[0]) * 180) / Math.PI;
    view.over.append(s('ellipse', {
      cx: E[0], cy: E[1], rx: Math.max(0.5, view.len(k * s1)), ry: Math.max(0.5, view.len(k * s2)),
      transform: `rotate(${-angle} ${E[0]} ${E[1]})`, fill: 'var(--c6)', 'fill-opacity': 0.25, stroke: 'var(--c1)', 'stroke-width': 2,
    }));
    view.arrow(view.over, E, view.toScreen(ex + k * s1 * u1[0], ey + k * s1 * u1[1]), 'var(--c1)', 2.5);
    view.arrow(view.over, E, view.toScreen(ex + k * s2 * u2[0], ey + k * s2 * u2[1]), 'var(--c2)', 2.5);
    view.text(view.over, view.toScreen(ex + k * s1 * u1[0], ey + k * s1 * u1[1]), ' σ₁u₁', { fill: 'var(--c1)', 'font-weight': 700 });
    view.text(view.over, view.toScreen(ex + k * Math.max(s2, 0.15) * u2[0], ey + k * Math.max(s2, 0.15) * u2[1]), ' σ₂u₂', { fill: 'var(--c2)', 'font-weight': 700 });
    readouts.replaceChildren(
      h('span', {}, `σ₁ = ${fmt(s1, 4)}`), h('span', {}, `σ₂ = ${fmt(s2, 4)}`),
      h('span', {}, `w = σ₁σ₂ = ${fmt(w, 4)}`),
      h('span', {}, `σ₁/σ₂ = ${s2 > 1e-12 ? fmt(s1 / s2, 1) : '∞'}`),
      h('span', {}, `(ellipse drawn at ${k} m per m/s of tip speed)`),
    );
    // the same small request, e = 1 cm along u₂, through each inverse
    const e = Float64Array.from([0.01 * u2[0], 0.01 * u2[1]]);
    const pinv = pseudoInverseDelta(new Float64Array(n), J, e, 2, n, createSvdWorkspace(2, n), 1e-12); // J†e, every σ > 0 inverted
    const buss = pseudoInverseDelta(new Float64Array(n), J, e, 2, n, createSvdWorkspace(2, n), 0.01); // σ ≤ 0.01σ₁ dropped
    const dls = new Float64Array(n);
    dlsDelta(dls, J, e, 2, n, lambda, new Float64Array(4), new Float64Array(4), new Float64Array(2)); // Jᵀ(JJᵀ + λ²I)⁻¹e
    const row = (name: string, dq: Float64Array, note: string) => {
      const moved = mulJ(new Float64Array(2), J, dq, 2, n); // the first-order move J·Δθ
      return h('tr', {}, h('th', { scope: 'row' }, name), h('td', { class: 'num' }, `${fmt((vectorNorm(dq) * 180) / Math.PI, 2)}°`), h('td', { class: 'num' }, `${fmt(100 * vectorNorm(moved), 2)} cm`), h('td', {}, note));
    };
    table.replaceChildren(
      h('thead', {}, h('tr', {}, ...['Inverse', '|Δθ|', 'predicted move J·Δθ', 'why'].map((c) => h('th', { scope: 'col' }, c)))),
      h('tbody', {},
        row('pseudo-inverse J†', pinv, s2 > 1e-12 ? '1/σ₂ grows without bound as σ₂ → 0' : 'σ₂ = 0: the direction is dropped'),
        row('J† with Buss’s cut-off (σ < 0.01σ₁ dropped)', buss, s2 < 0.01 * s1 ? 'dropped: no move at all along u₂' : 'same as J† here'),
        row(`damped least squares, λ = ${fmt(lambda, 2)}`, dls, 'σ/(σ² + λ²): bounded by 1/(2λ)'),
      ),
    );
    setLive('sigma1', s1, 4); setLive('sigma2', s2, 4); setLive('w', w, 4);
    setState(`q=${Array.from(sk.q, (x) => x.toFixed(3)).join(',')};s=${s1.toFixed(4)},${s2.toFixed(4)}`);
  }

  draw();
  return { destroy() { el.replaceChildren(); } };
};
