/**
 * "J may not be square and/or invertible" (lesson 8): for a chain in the plane, its 2×n Jacobian and
 * three candidate inverses side by side: the slide's (JᵀJ)⁻¹Jᵀ, the right inverse Jᵀ(JJᵀ)⁻¹ and the
 * SVD pseudo-inverse J†, each with the product J·J* (the identity when J* inverts J on its range).
 * The first two from ../model/inverses.ts, J† from the core's lecture formula
 * (src/core/ik/lecture/pseudoInverse.ts pseudoInverseDelta).
 */
import type { MountWidget } from '../runtime/widgetApi';
import { cfgNumbers, cfgString } from '../runtime/widgetApi';
import { h } from '../../ui/kit/dom';
import { drawingWidth } from '../runtime/controls';
import { fmt } from '../../ui/kit/format';
import { loadSkeleton } from '../runtime/chains';
import { View2D } from './view2d';
import { chainExtent, jointSliders } from './chainControls';
import { analyticJacobian } from '../../core/chain/jacobian';
import { createSvdWorkspace, matMul } from '../../core/math/linalg';
import { pseudoInverseDelta } from '../../core/ik/lecture/pseudoInverse';
import { rightInverseStep, selectRows, slidePseudoInverseStep, svdOf } from '../model/inverses';

type Step = (J: Float64Array, m: number, n: number, e: Float64Array) => Float64Array | null;

/** The matrix of a linear map given by its action on the unit vectors (n×m), or null. */
function asMatrix(step: Step, J: Float64Array, m: number, n: number): Float64Array | null {
  const out = new Float64Array(n * m);
  for (let k = 0; k < m; k++) {
    const unit = new Float64Array(m);
    unit[k] = 1;
    const col = step(J, m, n, unit);
    if (!col) return null;
    for (let i = 0; i < n; i++) out[i * m + k] = col[i];
  }
  return out;
}

function table(M: Float64Array, rows: number, cols: number): HTMLTableElement {
  return h('table', { class: 'matrix small' }, h('tbody', {}, ...Array.from({ length: rows }, (_, r) =>
    h('tr', {}, ...Array.from({ length: cols }, (_, c) => h('td', { class: 'num' }, fmt(M[r * cols + c], 3)))))));
}

export const mount: MountWidget = async ({ mount: el, config, setState, setLive }) => {
  const sk = await loadSkeleton(cfgString(config, 'chain', 'planar3'));
  const q0 = cfgNumbers(config, 'q');
  if (q0) sk.setQ(q0.concat(new Array(Math.max(0, sk.dof - q0.length)).fill(0)));
  const n = sk.dof, m = 2;
  const J3 = new Float64Array(3 * n);
  const W = drawingWidth(el, 300, 640);
  const view = new View2D({ width: W, height: Math.round(W * 0.5), extent: chainExtent(sk, 'xy'), grid: 0.5, label: 'The chain whose Jacobian is inverted below' });
  const out = h('div', { class: 'inverse-grid' });
  const verdict = h('p', { class: 'widget-note', 'aria-live': 'polite' });
  el.append(view.svg, jointSliders(sk, (v, x) => { sk.q[v] = x; sk.forward(); draw(); }).root, verdict, out);

  function card(title: string, M: Float64Array | null, why: string): HTMLElement {
    if (!M) return h('figure', { class: 'inverse-card missing' }, h('figcaption', {}, title), h('p', { class: 'bad' }, why));
    const JM = matMul(new Float64Array(m * m), J, M, m, n, m);
    return h('figure', { class: 'inverse-card' }, h('figcaption', {}, title), table(M, n, m), h('p', { class: 'widget-note' }, 'J·J* ='), table(JM, m, m));
  }

  let J: Float64Array = new Float64Array(m * n);
  function draw(): void {
    view.main.replaceChildren();
    view.drawSkeleton(view.main, sk);
    analyticJacobian(sk, [0], 3, J3);
    J = selectRows(J3, n, [0, 1]);
    const sigma = svdOf(J, m, n).sigma;
    const slide = asMatrix(slidePseudoInverseStep, J, m, n);
    const right = asMatrix(rightInverseStep, J, m, n);
    const pinv = asMatrix((a, b, c, e) => pseudoInverseDelta(new Float64Array(c), a, e, b, c, createSvdWorkspace(b, c), 1e-12), J, m, n)!;
    out.replaceChildren(
      h('figure', { class: 'inverse-card' }, h('figcaption', {}, `J (${m}×${n}): rows x, y`), table(J, m, n)),
      card('the slide: (JᵀJ)⁻¹Jᵀ', slide, n > m
        ? `JᵀJ is ${n}×${n} but has rank at most ${m}: it is singular, so (JᵀJ)⁻¹ does not exist for this chain, in any pose.`
        : 'JᵀJ is singular in this pose (the arm is straight or folded).'),
      card('right inverse: Jᵀ(JJᵀ)⁻¹', right, 'JJᵀ is singular in this pose: J has lost a rank (a singularity).'),
      card('pseudo-inverse J† = VΣ⁺Uᵀ (SVD)', pinv, ''),
    );
    verdict.textContent = `σ = (${Array.from(sigma, (x) => fmt(x, 3)).join(', ')}). ${n > m ? `With ${n} joints and ${m} rows, J has more columns than rows: the slide’s formula never applies; the right inverse does away from singularities; J† always exists.` : 'With as many joints as rows, J is square: all three agree away from a singularity (then J† = J⁻¹).'}`;
    setLive('sigma2', sigma[1] ?? 0, 4);
    setState(`q=${Array.from(sk.q, (x) => x.toFixed(3)).join(',')};slide=${slide ? 'yes' : 'no'};right=${right ? 'yes' : 'no'}`);
  }

  draw();
  return { destroy() { el.replaceChildren(); } };
};
