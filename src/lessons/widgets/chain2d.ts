/**
 * Forward kinematics in 2D (lessons 3 and 4): any chain preset drawn in a plane, one slider per
 * joint variable; the effector's position from the core's FK (Skeleton.forward). Options (show=…):
 *   limits     draw each hinge's allowed range; the sliders stop at the limits
 *   singular   σ₁, σ₂ of the in-plane Jacobian and w = σ₁σ₂; says when the pose is singular
 *   velocities each joint's column of J (∂p/∂θᵢ) as an arrow at the effector
 *   trail      leave a trace of where the effector has been
 *   labels     joint names
 */
import type { MountWidget } from '../runtime/widgetApi';
import { cfgList, cfgNumbers, cfgString } from '../runtime/widgetApi';
import { h, svg as s } from '../../ui/kit/dom';
import { button, drawingWidth } from '../runtime/controls';
import { fmt } from '../../ui/kit/format';
import { loadSkeleton } from '../runtime/chains';
import { View2D, project, type Plane } from './view2d';
import { chainExtent, effectorIn, jointSliders, formatVariable } from './chainControls';
import { analyticJacobian } from '../../core/chain/jacobian';
import { createSvdWorkspace, svd, manipulability } from '../../core/math/linalg';
import { JointKind } from '../../core/chain/skeleton';

const COLORS = ['var(--c1)', 'var(--c2)', 'var(--c3)', 'var(--c4)', 'var(--c5)', 'var(--c6)'];

export const mount: MountWidget = async ({ mount: el, config, setState, setLive }) => {
  const sk = await loadSkeleton(cfgString(config, 'chain', 'planar2'));
  const plane = cfgString(config, 'plane', 'xy') as Plane;
  const show = new Set(cfgList(config, 'show') ?? []);
  const q0 = cfgNumbers(config, 'q');
  if (q0) sk.setQ(q0.concat(new Array(Math.max(0, sk.dof - q0.length)).fill(0)));
  if (show.has('limits')) { sk.clampToLimits(); sk.forward(); }
  const start = Float64Array.from(sk.q);

  const W = drawingWidth(el, 300, 640);
  const view = new View2D({ width: W, height: Math.round(W * 0.62), plane, extent: chainExtent(sk, plane), grid: 0.5, label: `The chain ${sk.name}, drawn in the ${plane} plane` });
  const trail: [number, number][] = [];
  const readouts = h('div', { class: 'readouts readout' });
  const singularNote = h('p', { class: 'widget-note', 'aria-live': 'polite' });
  const J = new Float64Array(6 * sk.dof);
  const rowsInPlane = plane === 'xy' ? [0, 1] : plane === 'xz' ? [0, 2] : [1, 2];
  const J2 = new Float64Array(2 * sk.dof);
  const svdWs = createSvdWorkspace(2, sk.dof);

  const sliders = jointSliders(sk, (v, x) => { sk.q[v] = x; sk.forward(); draw(); });
  el.append(
    view.svg,
    readouts,
    singularNote,
    sliders.root,
    h('div', { class: 'widget-toolbar' },
      button('Reset pose', () => { sk.setQ(start); sliders.show(sk.q); trail.length = 0; draw(); }),
      ...(show.has('trail') ? [button('Clear trail', () => { trail.length = 0; draw(); })] : [])),
  );

  function draw(): void {
    view.main.replaceChildren();
    view.over.replaceChildren();
    const [ex, ey] = effectorIn(sk, plane);
    if (show.has('trail')) {
      trail.push(view.toScreen(ex, ey));
      if (trail.length > 2000) trail.shift();
      if (trail.length > 1) view.main.append(s('polyline', { points: trail.map((p) => `${p[0].toFixed(1)},${p[1].toFixed(1)}`).join(' '), fill: 'none', stroke: 'var(--c6)', 'stroke-width': 2 }));
    }
    if (show.has('limits')) drawLimits();
    view.drawSkeleton(view.main, sk, { labels: show.has('labels') });
    analyticJacobian(sk, [0], 6, J); // rows 0–2: ∂p/∂θ; rows 3–5: each hinge's world axis
    for (let r = 0; r < 2; r++) for (let c = 0; c < sk.dof; c++) J2[r * sk.dof + c] = J[rowsInPlane[r] * sk.dof + c];
    const result = svd(J2, 2, sk.dof, svdWs);
    const w = manipulability(result.sigma);
    if (show.has('velocities')) {
      const e = view.toScreen(ex, ey);
      for (let c = 0; c < sk.dof; c++) {
        const scale = 0.35;
        const tip = view.toScreen(ex + scale * J2[c], ey + scale * J2[sk.dof + c]);
        view.arrow(view.over, e, tip, COLORS[c % COLORS.length], 2.5);
        view.text(view.over, [tip[0] + 4, tip[1] - 4], `∂p/∂${sk.variableNames[c].split('.')[1]}${c + 1}`, { 'font-size': 10, fill: COLORS[c % COLORS.length] });
      }
    }
    const p = sk.effectorFrame;
    readouts.replaceChildren(
      h('span', {}, `effector p = (${fmt(p[12], 3)}, ${fmt(p[13], 3)}, ${fmt(p[14], 3)}) m`),
      ...(show.has('singular') ? [h('span', {}, `σ₁ = ${fmt(result.sigma[0], 3)}`), h('span', {}, `σ₂ = ${fmt(result.sigma[1] ?? 0, 3)}`), h('span', {}, `w = σ₁σ₂ = ${fmt(w, 3)}`)] : []),
    );
    if (show.has('singular')) {
      const singular = (result.sigma[1] ?? 0) < 1e-3 * Math.max(result.sigma[0], 1e-12);
      singularNote.textContent = singular
        ? 'Singular: the effector cannot move in some direction of the plane at all, whatever the joint speeds (σ₂ = 0).'
        : (result.sigma[1] ?? 0) < 0.1 * result.sigma[0] ? 'Nearly singular: one direction needs very fast joint motion (σ₂ is small).' : '';
      singularNote.className = singular ? 'widget-note bad' : 'widget-note';
    }
    setLive('px', p[12]); setLive('py', p[13]); setLive('pz', p[14]);
    setLive('w', w); setLive('sigma1', result.sigma[0]); setLive('sigma2', result.sigma[1] ?? 0);
    for (let v = 0; v < Math.min(sk.dof, 6); v++) setLive(`q${v + 1}`, formatVariable(sk, v, sk.q[v]));
    setState(`q=${Array.from(sk.q, (x) => x.toFixed(3)).join(',')};p=${p[12].toFixed(3)},${p[13].toFixed(3)},${p[14].toFixed(3)}`);
  }

  /** Allowed range of each hinge whose axis is normal to the plane, as an arc around the joint. */
  function drawLimits(): void {
    const normal = plane === 'xy' ? 2 : plane === 'xz' ? 1 : 0;
    for (let i = 0; i < sk.jointCount; i++) {
      if (sk.kind[i] !== JointKind.Revolute) continue;
      const v = sk.qOffset[i];
      if (!Number.isFinite(sk.lower[v]) || !Number.isFinite(sk.upper[v])) continue;
      const F = sk.jointFrame, o = 16 * i;
      // the hinge's world axis (rows 3–5 of its Jacobian column) must be (anti)parallel to the plane normal
      const axisAlongNormal = J[(3 + normal) * sk.dof + v];
      if (Math.abs(axisAlongNormal) < 0.99) continue;
      const sign = axisAlongNormal > 0 ? 1 : -1;
      // the zero direction: where the child link points at q = 0 (the joint frame's x axis, for these chains)
      const [zx, zy] = project(plane, F[o], F[o + 1], F[o + 2]);
      const base = Math.atan2(zy, zx);
      const c = project(plane, F[o + 12], F[o + 13], F[o + 14]);
      const r = 0.12 * (view.toWorld(view.width, 0)[0] - view.toWorld(0, 0)[0]) / 2;
      view.arc(view.main, c, r, base + sign * sk.lower[v], base + sign * sk.upper[v], { stroke: 'var(--c3)', 'stroke-width': 5, opacity: 0.5 });
    }
  }

  draw();
  return { destroy() { el.replaceChildren(); } };
};
