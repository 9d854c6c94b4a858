/**
 * The law-of-cosines triangle of the two-link arm (lesson 5), labelled on the arm and live with the
 * sliders: the shoulder O, the elbow E and the tip P; the sides l1, l2 and r = |P|; the interior angle
 * γ at the elbow; θ2, the elbow joint's angle, from the line of link 1 produced beyond the elbow to
 * link 2; φ = atan2(y, x), the direction of the tip from the shoulder; β, the angle at the shoulder
 * between the tip's direction and link 1; and θ1 = φ − β. The numbers check the two lines of the
 * solution: θ2 = ±(π − γ) and θ1 = φ − β, with β = atan2(l2 sin θ2, l1 + l2 cos θ2). The positions
 * are the core's FK (Skeleton.forward); the angles are computed from them, not from the sliders.
 *
 * Settings: l1, l2, theta1, theta2.
 */
import type { MountWidget } from '../runtime/widgetApi';
import { cfgNumber } from '../runtime/widgetApi';
import { h, svg as svg } from '../../ui/kit/dom';
import { slider, drawingWidth } from '../runtime/controls';
import { fmt, deg } from '../../ui/kit/format';
import { View2D, type Vec2 } from './view2d';
import { Skeleton } from '../../core/chain/skeleton';
import { twoLinkChain } from './chainBuilders';
import { wrapAngle } from '../../core/ik/analytic';
import { ELBOW_WORDS, elbowOf } from '../model/twoLink';

export const mount: MountWidget = ({ mount: el, config, setState, setLive }) => {
  const l1 = cfgNumber(config, 'l1', 1), l2 = cfgNumber(config, 'l2', 0.7);
  const sk = new Skeleton(twoLinkChain(l1, l2));
  let t1 = cfgNumber(config, 'theta1', 0.3), t2 = cfgNumber(config, 'theta2', 1.2);
  const W = drawingWidth(el, 300, 640);
  const R = l1 + l2;
  // the view follows the triangle (it is refitted at every redraw), so that its labels stay readable on a phone
  const view = new View2D({ width: W, height: Math.round(W * 0.8), extent: { x0: -R, x1: R, y0: -R, y1: R }, label: 'The two-link arm and the triangle of the law of cosines, with its angles labelled' });
  const readouts = h('div', { class: 'readouts readout', 'aria-live': 'polite' });
  el.append(
    view.svg,
    slider({ label: 'θ1', min: -Math.PI, max: Math.PI, step: Math.PI / 180, value: t1, format: (x) => deg(x, 0), onInput: (x) => { t1 = x; draw(); } }).root,
    slider({ label: 'θ2', min: -Math.PI, max: Math.PI, step: Math.PI / 180, value: t2, format: (x) => deg(x, 0), onInput: (x) => { t2 = x; draw(); } }).root,
    readouts,
  );

  /** An angle mark: an arc at c (world) of radius r from direction a0 by the signed angle sweep, with its label. */
  function mark(c: Vec2, r: number, a0: number, sweep: number, color: string, label: string): void {
    if (Math.abs(sweep) < 1e-3) return;
    view.arc(view.over, c, r, a0, a0 + sweep, { stroke: color, 'stroke-width': 2.5 });
    const mid = a0 + sweep / 2;
    const at = view.toScreen(c[0] + (r + 0.05 * R) * Math.cos(mid), c[1] + (r + 0.05 * R) * Math.sin(mid));
    view.text(view.over, [at[0] - 6, at[1] + 5], label, { 'font-size': 13, 'font-weight': 700, fill: color });
  }

  function draw(): void {
    sk.q[0] = t1; sk.q[1] = t2; sk.forward();
    const E: Vec2 = [sk.jointFrame[16 + 12], sk.jointFrame[16 + 13]];
    const P: Vec2 = [sk.effectorFrame[12], sk.effectorFrame[13]];
    const r = Math.hypot(P[0], P[1]);
    // fit the view to the shoulder, the elbow, the tip and the angle marks around them
    const xs = [0, E[0], P[0], 0.6 * R], ys = [0, E[1], P[1]];
    const pad = 0.3 * R;
    view.setExtent({ x0: Math.min(...xs) - pad, x1: Math.max(...xs) + pad, y0: Math.min(...ys) - pad, y1: Math.max(...ys) + pad });
    // the angles, from the drawn points
    const dir = (a: Vec2, b: Vec2) => Math.atan2(b[1] - a[1], b[0] - a[0]);
    const link1 = dir([0, 0], E), link2 = dir(E, P), phi = Math.atan2(P[1], P[0]);
    const theta2 = wrapAngle(link2 - link1); // from link 1 produced to link 2
    const gamma = Math.abs(wrapAngle(dir(E, [0, 0]) - link2)); // interior angle at the elbow, in [0, π]
    const beta = wrapAngle(phi - link1); // from link 1 to the tip's direction
    const theta1 = wrapAngle(phi - beta);
    view.main.replaceChildren();
    view.over.replaceChildren();
    const O = view.toScreen(0, 0), Es = view.toScreen(E[0], E[1]), Ps = view.toScreen(P[0], P[1]);
    // the triangle, the x axis and link 1 produced
    view.main.append(svg('polygon', { points: [O, Es, Ps].map((p) => p.join(',')).join(' '), fill: 'var(--c6)', opacity: 0.12 }));
    view.line(view.main, O, Ps, { stroke: 'var(--c6)', 'stroke-width': 2, 'stroke-dasharray': '6 4' });
    view.line(view.main, O, view.toScreen(0.6 * R, 0), { stroke: '#6b7480', 'stroke-width': 1, 'stroke-dasharray': '3 3' });
    view.line(view.main, Es, view.toScreen(E[0] + 0.45 * l2 * Math.cos(link1), E[1] + 0.45 * l2 * Math.sin(link1)), { stroke: '#6b7480', 'stroke-width': 1, 'stroke-dasharray': '3 3' });
    view.line(view.main, O, Es, { stroke: 'var(--chain)', 'stroke-width': 5 });
    view.line(view.main, Es, Ps, { stroke: 'var(--chain)', 'stroke-width': 5 });
    for (const [p, name] of [[O, 'O'], [Es, 'E'], [Ps, 'P']] as const) {
      view.circle(view.main, p, 5, { fill: '#fff', stroke: 'var(--chain)', 'stroke-width': 2 });
      view.text(view.main, [p[0] - 16, p[1] - 8], name, { 'font-size': 12, 'font-weight': 700 });
    }
    // a side's name beside its middle, on the side away from the triangle's centroid
    const centroid: Vec2 = [(E[0] + P[0]) / 3, (E[1] + P[1]) / 3];
    const side = (a: Vec2, b: Vec2, label: string, color: string) => {
      const m: Vec2 = [(a[0] + b[0]) / 2, (a[1] + b[1]) / 2];
      const len = Math.hypot(b[0] - a[0], b[1] - a[1]) || 1;
      let nx = -(b[1] - a[1]) / len, ny = (b[0] - a[0]) / len;
      if (nx * (m[0] - centroid[0]) + ny * (m[1] - centroid[1]) < 0) { nx = -nx; ny = -ny; }
      const at = view.toScreen(m[0] + 0.07 * R * nx, m[1] + 0.07 * R * ny);
      view.text(view.main, [at[0] - 5, at[1] + 5], label, { 'font-size': 13, fill: color, 'font-style': 'italic', 'font-weight': 700 });
    };
    side([0, 0], E, 'l1', 'var(--chain)'); side(E, P, 'l2', 'var(--chain)'); side([0, 0], P, 'r', 'var(--c6)');
    // at the shoulder, three arcs from the inside out: θ1 (x axis to link 1), β (link 1 to the tip), φ (x axis to the tip)
    const s = 0.16 * R;
    mark([0, 0], s * 0.9, 0, link1, 'var(--c1)', 'θ1');
    mark([0, 0], s * 1.45, link1, beta, 'var(--c4)', 'β');
    mark([0, 0], s * 2.1, 0, phi, 'var(--c6)', 'φ');
    // at the elbow: θ2 from link 1 produced to link 2, outside; γ inside the triangle
    mark(E, s * 1.1, link1, theta2, 'var(--c2)', 'θ2');
    mark(E, s * 0.6, link2, wrapAngle(dir(E, [0, 0]) - link2), 'var(--c3)', 'γ');
    const check2 = Math.abs(Math.abs(theta2) - (Math.PI - gamma));
    const betaFormula = Math.atan2(l2 * Math.sin(t2), l1 + l2 * Math.cos(t2));
    readouts.replaceChildren(
      h('span', {}, `r = ${fmt(r, 3)} m`),
      h('span', {}, `γ = ${deg(gamma)}, π − γ = ${deg(Math.PI - gamma)}, θ2 = ${deg(theta2)} (${ELBOW_WORDS[elbowOf(theta2)]})`),
      h('span', {}, `φ = atan2(y, x) = ${deg(phi)}, β = ${deg(beta)} (formula: ${deg(betaFormula)}), θ1 = φ − β = ${deg(theta1)}`),
    );
    setLive('gamma', deg(gamma)); setLive('beta', deg(beta)); setLive('phi', deg(phi)); setLive('theta1', deg(theta1)); setLive('theta2', deg(theta2));
    setLive('piMinusGamma', deg(Math.PI - gamma)); setLive('r', fmt(r, 3));
    setState(`t1=${t1.toFixed(3)};t2=${t2.toFixed(3)};gamma=${gamma.toFixed(4)};beta=${beta.toFixed(4)};check=${check2.toExponential(1)}`);
  }

  draw();
  return { destroy() { el.replaceChildren(); } };
};
