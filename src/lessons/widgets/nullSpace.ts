/**
 * The null space of a redundant chain (lesson 8): planar3 with its tip pinned. The slider moves the
 * joints along N z, N = I − J†J (../model/nullSpace.ts), from the pose you started at: the tip does
 * not move (the readout says by how much it did: rounding). A secondary goal uses the same motion:
 * "stay away from the limits" follows N(−∇H), H the joints' distance from the middle of their
 * ranges, until the null space can do no more. z is a unit push on one joint, which you choose.
 *
 * Settings: chain (planar3), q (the start), limit (each joint's range is ±limit, radians).
 */
import type { MountWidget } from '../runtime/widgetApi';
import { cfgNumber, cfgNumbers, cfgString } from '../runtime/widgetApi';
import { h, svg as s } from '../../ui/kit/dom';
import { button, slider, select, drawingWidth } from '../runtime/controls';
import { fmt, deg, sci } from '../../ui/kit/format';
import { loadSkeleton } from '../runtime/chains';
import { View2D } from './view2d';
import { chainExtent } from './chainControls';
import { applySquare, limitCost, limitDescent, nullSpaceProjector, planarJacobian, selfMotion, selfMotionStep, type Limits } from '../model/nullSpace';
import { mulJ } from '../../core/math/linalg';

/** The secondary goal's steps along N(−∇H) (radians per unit of |N∇H|), at most this many, until |N∇H| is below GOAL_DONE. */
const GOAL_STEP = 0.1;
const GOAL_MAX_STEPS = 600;
const GOAL_DONE = 1e-3;

export const mount: MountWidget = async ({ mount: el, config, setState, setLive, reducedMotion }) => {
  const sk = await loadSkeleton(cfgString(config, 'chain', 'planar3'));
  const n = sk.dof;
  const limit = cfgNumber(config, 'limit', 2);
  const limits: Limits = Array.from({ length: n }, () => [-limit, limit] as const);
  const q0 = cfgNumbers(config, 'q') ?? [0.6, 1.8, -1.8];
  const start = Float64Array.from({ length: n }, (_, v) => q0[v] ?? 0);
  let base = Float64Array.from(start); // the pose the slider moves from
  sk.setQ(base);
  let pinned: [number, number] = [sk.effectorFrame[12], sk.effectorFrame[13]];
  let pushed = 0; // z = e_pushed
  let amount = 0;
  let timer = 0;

  const W = drawingWidth(el, 300, 640);
  const view = new View2D({ width: W, height: Math.round(W * 0.7), extent: chainExtent(sk, 'xy'), grid: 0.5, label: 'The three-link chain with its tip pinned, moving in the null space of its Jacobian' });
  const limitsLayer = s('g');
  view.back.append(limitsLayer);
  const readouts = h('div', { class: 'readouts readout', 'aria-live': 'polite' });
  const bars = h('div', { class: 'limit-bars' });
  const note = h('p', { class: 'widget-note', 'aria-live': 'polite' });
  const z = () => Float64Array.from({ length: n }, (_, v) => (v === pushed ? 1 : 0));
  const amountSlider = slider({ label: 'Move along N z', min: -3, max: 3, step: 0.02, value: 0, format: (x) => fmt(x, 2), onInput: (x) => { stop(); amount = x; moveTo(); } });
  const pushSelect = select('z pushes joint', Array.from({ length: n }, (_, v) => [String(v), `${sk.jointNames[v]} (z = e${v + 1})`] as [string, string]), '0', (v) => { stop(); rebase(); pushed = Number(v); draw(); });
  const goal = button('Secondary goal: away from the limits', () => { if (timer) stop(); else runGoal(); }, { 'aria-pressed': 'false' });
  el.append(
    view.svg,
    h('div', { class: 'widget-row' }, pushSelect.root),
    amountSlider.root,
    h('div', { class: 'widget-toolbar' }, goal, button('Reset', () => { stop(); base = Float64Array.from(start); sk.setQ(base); pinned = [sk.effectorFrame[12], sk.effectorFrame[13]]; amount = 0; amountSlider.set(0); note.textContent = ''; draw(); })),
    readouts,
    bars,
    note,
  );

  /** The slider's motion starts again from the pose shown. */
  function rebase(): void {
    base = Float64Array.from(sk.q);
    amount = 0;
    amountSlider.set(0);
  }

  function moveTo(): void {
    selfMotion(sk, base, z(), amount);
    draw();
  }

  function stop(): void {
    if (timer) window.clearTimeout(timer);
    timer = 0;
    goal.setAttribute('aria-pressed', 'false');
  }

  /** Follows N(−∇H) from the pose shown, a few small steps a frame, until |N∇H| is tiny. */
  function runGoal(): void {
    rebase();
    const before = limitCost(sk.q, limits);
    goal.setAttribute('aria-pressed', 'true');
    let steps = 0;
    let moved = Infinity;
    const tick = () => {
      for (let k = 0; k < (reducedMotion ? GOAL_MAX_STEPS : 8) && steps < GOAL_MAX_STEPS && moved >= GOAL_DONE; k++, steps++) moved = selfMotionStep(sk, pinned, (q) => limitDescent(q, limits), GOAL_STEP);
      draw();
      if (moved < GOAL_DONE || steps >= GOAL_MAX_STEPS) {
        stop();
        rebase();
        const after = limitCost(sk.q, limits);
        note.textContent = `The secondary goal moved the joints from H = ${fmt(before, 3)} to H = ${fmt(after, 3)} (${steps} steps), with the tip where it was. It stops where N∇H = 0: no motion of the null space brings the joints nearer the middle of their ranges.`;
        draw();
        return;
      }
      timer = window.setTimeout(tick, 30);
    };
    tick();
  }

  /** The chain at the pose shown, the base pose faint, the limits, the pinned tip and the numbers. */
  function draw(): void {
    const shown = Float64Array.from(sk.q);
    view.main.replaceChildren();
    view.over.replaceChildren();
    limitsLayer.replaceChildren();
    for (let i = 0; i < sk.jointCount; i++) {
      const F = sk.jointFrame, o = 16 * i, v = sk.qOffset[i];
      const zero = Math.atan2(F[o + 1], F[o]); // where the link points at θ = 0: the joint frame's x axis (before its turn)
      view.arc(limitsLayer, [F[o + 12], F[o + 13]], 0.2, zero + limits[v][0], zero + limits[v][1], { stroke: 'var(--c3)', 'stroke-width': 5, opacity: 0.35 });
    }
    sk.setQ(base);
    view.drawSkeleton(view.main, sk, { color: '#b8c0ca', width: 3, joints: false, dash: '5 4' });
    sk.setQ(shown);
    view.drawSkeleton(view.main, sk, {});
    // the pinned tip, and the null-space velocity N z of each joint drawn as its share
    const p = view.p(pinned[0], pinned[1]);
    view.circle(view.over, p, 9, { fill: 'none', stroke: 'var(--target)', 'stroke-width': 2.5 });
    view.text(view.over, [p[0] + 11, p[1] - 8], 'pinned', { 'font-size': 11, fill: 'var(--target)' });
    const J = planarJacobian(sk);
    const N = nullSpaceProjector(J, 2, n);
    const Nz = applySquare(N, z(), n);
    const tipVelocity = mulJ(new Float64Array(2), J, Nz, 2, n);
    const drift = Math.hypot(sk.effectorFrame[12] - pinned[0], sk.effectorFrame[13] - pinned[1]);
    const H = limitCost(sk.q, limits);
    readouts.replaceChildren(
      h('span', {}, `θ = (${Array.from(sk.q, (x) => deg(x)).join(', ')})`),
      h('span', {}, `N z = (${Array.from(Nz, (x) => fmt(x, 3)).join(', ')})`),
      h('span', {}, `J N z = (${Array.from(tipVelocity, (x) => sci(x, 1)).join(', ')}) m/s`),
      h('span', {}, `the tip moved ${sci(drift * 1000, 1)} mm`),
      h('span', {}, `H = ${fmt(H, 3)}`),
    );
    bars.replaceChildren(...Array.from(sk.q, (x, v) => {
      const [lo, hi] = limits[v];
      const share = (x - lo) / (hi - lo);
      return h('div', { class: 'limit-bar' },
        h('span', { class: 'limit-bar-label' }, `${sk.jointNames[v]} ${deg(x)}`),
        s('svg', { width: 160, height: 12, viewBox: '0 0 160 12', role: 'img', 'aria-label': `${sk.jointNames[v]}: ${Math.round(100 * share)} % of the way from its lower limit to its upper limit` },
          s('rect', { x: 0, y: 3, width: 160, height: 6, rx: 3, fill: '#e3e7ec' }),
          s('line', { x1: 80, x2: 80, y1: 0, y2: 12, stroke: '#6b7480', 'stroke-width': 1 }),
          s('circle', { cx: Math.max(0, Math.min(160, share * 160)), cy: 6, r: 5, fill: Math.abs(share - 0.5) > 0.4 ? 'var(--bad)' : 'var(--c3)' })));
    }));
    setLive('drift', `${sci(drift * 1000, 1)} mm`);
    setLive('H', fmt(H, 3));
    setLive('nz', `(${Array.from(Nz, (x) => fmt(x, 3)).join(', ')})`);
    setState(`q=${Array.from(sk.q, (x) => x.toFixed(4)).join(',')};drift=${drift.toExponential(2)};H=${H.toFixed(4)};z=${pushed}`);
  }

  draw();
  return { destroy() { stop(); el.replaceChildren(); } };
};
