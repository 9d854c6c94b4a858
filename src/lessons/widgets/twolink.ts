/**
 * The slide "Two joint chain" (lesson 4): θ1, θ2, L1, L2 on sliders; the chain drawn with its angles;
 * every formula of the slide filled with live numbers. Two independent computations are shown side
 * by side: the slide's expanded P2 (the core's twoLinkFK) and the chain's forward kinematics
 * (Skeleton.forward on a two-joint chain built from L1, L2), and their difference.
 */
import type { MountWidget } from '../runtime/widgetApi';
import { cfgNumber } from '../runtime/widgetApi';
import { h, svg as s } from '../../ui/kit/dom';
import { slider, drawingWidth } from '../runtime/controls';
import { fmt, deg, sci } from '../../ui/kit/format';
import { View2D } from './view2d';
import { Skeleton } from '../../core/chain/skeleton';
import { twoLinkChain } from './chainBuilders';
import { twoLinkFK } from '../../core/ik/analytic';

export const mount: MountWidget = ({ mount: el, config, setState, setLive }) => {
  const state = {
    l1: cfgNumber(config, 'l1', 1),
    l2: cfgNumber(config, 'l2', 0.8),
    t1: cfgNumber(config, 'theta1', Math.PI / 6),
    t2: cfgNumber(config, 'theta2', Math.PI / 3),
  };
  let sk = new Skeleton(twoLinkChain(state.l1, state.l2));
  const W = drawingWidth(el, 300, 640);
  const view = new View2D({ width: W, height: Math.round(W * 0.7), extent: { x0: -2.1, x1: 2.1, y0: -1.5, y1: 2.1 }, grid: 0.5, label: 'The two-joint chain with its angles θ1 and θ2' });
  const compare = h('div', { class: 'readouts readout' });

  const sliders = [
    slider({ label: 'θ1', min: -Math.PI, max: Math.PI, step: Math.PI / 360, value: state.t1, format: (x) => deg(x), onInput: (x) => { state.t1 = x; update(); } }),
    slider({ label: 'θ2', min: -Math.PI, max: Math.PI, step: Math.PI / 360, value: state.t2, format: (x) => deg(x), onInput: (x) => { state.t2 = x; update(); } }),
    slider({ label: 'L1 (m)', min: 0.2, max: 1.2, step: 0.01, value: state.l1, format: (x) => fmt(x, 2), onInput: (x) => { state.l1 = x; rebuild(); } }),
    slider({ label: 'L2 (m)', min: 0.2, max: 1.2, step: 0.01, value: state.l2, format: (x) => fmt(x, 2), onInput: (x) => { state.l2 = x; rebuild(); } }),
  ];
  el.append(view.svg, ...sliders.map((x) => x.root), compare);

  function rebuild(): void {
    sk = new Skeleton(twoLinkChain(state.l1, state.l2));
    update();
  }

  function update(): void {
    sk.q[0] = state.t1;
    sk.q[1] = state.t2;
    sk.forward();
    // FK of the chain: P1 is joint 2's origin, P2 the effector (world frames from the core)
    const P1: [number, number] = [sk.jointFrame[16 + 12], sk.jointFrame[16 + 13]];
    const P2: [number, number] = [sk.effectorFrame[12], sk.effectorFrame[13]];
    // the slide's expanded formula, as the core implements it
    const slide = twoLinkFK(state.l1, state.l2, state.t1, state.t2);
    const diff = Math.hypot(slide.x - P2[0], slide.y - P2[1]);

    view.main.replaceChildren();
    view.over.replaceChildren();
    const O = view.toScreen(0, 0), A = view.toScreen(P1[0], P1[1]), B = view.toScreen(P2[0], P2[1]);
    // projections of P1 on the axes: Px1 and Py1
    view.line(view.over, A, view.toScreen(P1[0], 0), { stroke: 'var(--c1)', 'stroke-width': 1, 'stroke-dasharray': '3 3' });
    view.line(view.over, A, view.toScreen(0, P1[1]), { stroke: 'var(--c1)', 'stroke-width': 1, 'stroke-dasharray': '3 3' });
    view.line(view.over, B, view.toScreen(P2[0], 0), { stroke: 'var(--c2)', 'stroke-width': 1, 'stroke-dasharray': '3 3' });
    // the extension of link 1, from which θ2 is measured
    const ext = view.toScreen(P1[0] + 0.45 * (P1[0] / state.l1), P1[1] + 0.45 * (P1[1] / state.l1));
    view.line(view.over, A, ext, { stroke: '#8a94a3', 'stroke-width': 1, 'stroke-dasharray': '5 3' });
    view.arc(view.over, [0, 0], 0.3, 0, state.t1, { stroke: 'var(--c1)', 'stroke-width': 2 });
    view.arc(view.over, P1, 0.25, state.t1, state.t1 + state.t2, { stroke: 'var(--c2)', 'stroke-width': 2 });
    const lab = (x: number, y: number, text: string, color: string) => view.text(view.over, view.toScreen(x, y), text, { fill: color, 'font-size': 13, 'font-weight': 700 });
    lab(0.36 * Math.cos(state.t1 / 2), 0.36 * Math.sin(state.t1 / 2), 'θ1', 'var(--c1)');
    lab(P1[0] + 0.31 * Math.cos(state.t1 + state.t2 / 2), P1[1] + 0.31 * Math.sin(state.t1 + state.t2 / 2), 'θ2', 'var(--c2)');
    view.drawSkeleton(view.main, sk, { joints: true });
    view.text(view.over, [(O[0] + A[0]) / 2 - 14, (O[1] + A[1]) / 2 - 6], 'L1', { 'font-size': 12 });
    view.text(view.over, [(A[0] + B[0]) / 2 + 6, (A[1] + B[1]) / 2 - 6], 'L2', { 'font-size': 12 });
    view.text(view.over, [A[0] + 8, A[1] + 14], 'P1', { 'font-size': 12, 'font-weight': 700 });
    view.text(view.over, [B[0] + 8, B[1] + 14], 'P2', { 'font-size': 12, 'font-weight': 700 });
    view.main.prepend(s('circle', { cx: O[0], cy: O[1], r: 3, fill: '#1b1f24' }));

    compare.replaceChildren(
      h('span', {}, `slide’s P2: (${fmt(slide.x, 4)}, ${fmt(slide.y, 4)})`),
      h('span', {}, `chain FK: (${fmt(P2[0], 4)}, ${fmt(P2[1], 4)})`),
      h('span', { class: diff < 1e-12 ? 'good' : 'bad' }, `difference ${sci(diff, 1)} m`),
    );

    const t12 = state.t1 + state.t2;
    const live: Record<string, number> = {
      L1: state.l1, L2: state.l2, t1: state.t1, t2: state.t2, t12,
      c1: Math.cos(state.t1), s1: Math.sin(state.t1), c12: Math.cos(t12), s12: Math.sin(t12),
      px1: P1[0], py1: P1[1], px2: P2[0], py2: P2[1],
    };
    for (const [name, value] of Object.entries(live)) setLive(name, value, name.startsWith('t') ? 3 : 3);
    setLive('t1deg', deg(state.t1));
    setLive('t2deg', deg(state.t2));
    setLive('diff', sci(diff, 1));
    setState(`t1=${state.t1.toFixed(3)};t2=${state.t2.toFixed(3)};p2=${P2[0].toFixed(4)},${P2[1].toFixed(4)}`);
  }

  update();
  return { destroy() { el.replaceChildren(); } };
};
