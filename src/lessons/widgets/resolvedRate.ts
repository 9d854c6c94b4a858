/**
 * "J maps velocities" (lesson 7): one slider per joint speed θ̇ᵢ (rad/s), and at the tip the
 * velocity ṗ = J θ̇ that they produce, drawn as an arrow; thin arrows, head to tail, are each joint's
 * share θ̇ᵢ·(column i of J). "Move for 0.5 s" turns the joints at those speeds (small steps of the
 * core's FK) and leaves a trail: the tip starts along the arrow, then curves away from it, because J
 * changes as the chain moves. The core computes J (analyticJacobian) and the FK.
 *
 * Settings: chain (a planar chain), q (the pose), qdot (the speeds to start with).
 */
import type { MountWidget } from '../runtime/widgetApi';
import { cfgNumbers, cfgString } from '../runtime/widgetApi';
import { h } from '../../ui/kit/dom';
import { button, slider, drawingWidth } from '../runtime/controls';
import { fmt } from '../../ui/kit/format';
import { loadSkeleton } from '../runtime/chains';
import { View2D } from './view2d';
import { chainExtent } from './chainControls';
import { planarJacobian } from '../model/nullSpace';
import { mulJ } from '../../core/math/linalg';

const COLORS = ['var(--c1)', 'var(--c2)', 'var(--c3)', 'var(--c4)', 'var(--c5)', 'var(--c6)'];
/** Arrows show the displacement in this many seconds at the velocity (metres per m/s). */
const ARROW_SECONDS = 0.5;

export const mount: MountWidget = async ({ mount: el, config, setState, setLive, reducedMotion }) => {
  const sk = await loadSkeleton(cfgString(config, 'chain', 'planar3'));
  const n = sk.dof;
  const q0 = cfgNumbers(config, 'q') ?? [0.3, 0.6, 0.6];
  const start = Float64Array.from({ length: n }, (_, v) => q0[v] ?? 0);
  sk.setQ(start);
  const speeds = Float64Array.from({ length: n }, (_, v) => (cfgNumbers(config, 'qdot') ?? [])[v] ?? (v === 0 ? 1 : 0));
  const trail: [number, number][] = [];
  /** the pose the last "Move" started from (the arrows are J θ̇ there) */
  let origin = Float64Array.from(start);
  let timer = 0;

  const W = drawingWidth(el, 300, 640);
  const view = new View2D({ width: W, height: Math.round(W * 0.7), extent: chainExtent(sk, 'xy'), grid: 0.5, label: 'The chain, and the tip velocity its joint speeds produce' });
  // (not in the monospace font of the other readouts: its combining dot, θ̇, would sit beside the θ)
  const readouts = h('div', { class: 'readouts', 'aria-live': 'polite' });
  const sliders = Array.from({ length: n }, (_, v) => slider({
    label: `θ̇${v + 1} (rad/s)`, min: -2, max: 2, step: 0.05, value: speeds[v], format: (x) => fmt(x, 2),
    onInput: (x) => { speeds[v] = x; trail.length = 0; origin = Float64Array.from(sk.q); draw(); },
  }));
  const move = button(`Move for ${ARROW_SECONDS} s`, () => animate());
  el.append(
    view.svg,
    h('ul', { class: 'legend' }, h('li', {}, h('span', { class: 'swatch', style: 'background:var(--ink)' }), ' ṗ = J θ̇ (the arrow is the motion in 0.5 s)'), h('li', {}, 'thin arrows: each joint’s share θ̇ᵢ·Jᵢ'), h('li', {}, 'orange dots: where the tip really went')),
    ...sliders.map((x) => x.root),
    h('div', { class: 'widget-toolbar' }, move, button('Reset pose', () => { stopTimer(); sk.setQ(start); origin = Float64Array.from(start); trail.length = 0; draw(); })),
    readouts,
  );

  function stopTimer(): void { if (timer) window.clearTimeout(timer); timer = 0; move.disabled = false; }

  /** Turns the joints at θ̇ for ARROW_SECONDS, in 50 small steps of FK, recording where the tip goes. */
  function animate(): void {
    stopTimer();
    trail.length = 0;
    origin = Float64Array.from(sk.q);
    trail.push([sk.effectorFrame[12], sk.effectorFrame[13]]);
    move.disabled = true;
    const steps = 50, dt = ARROW_SECONDS / steps;
    let k = 0;
    const tick = () => {
      for (let j = 0; j < (reducedMotion ? steps : 5) && k < steps; j++, k++) {
        for (let v = 0; v < n; v++) sk.q[v] += speeds[v] * dt;
        sk.forward();
        trail.push([sk.effectorFrame[12], sk.effectorFrame[13]]);
      }
      draw();
      if (k < steps) timer = window.setTimeout(tick, 30);
      else { timer = 0; move.disabled = false; }
    };
    tick();
  }

  function draw(): void {
    view.main.replaceChildren();
    view.over.replaceChildren();
    // J, and the arrows, at the pose the motion starts from (the pose shown, until "Move" moves it)
    const now = Float64Array.from(sk.q);
    if (trail.length) {
      sk.setQ(origin);
      view.drawSkeleton(view.main, sk, { color: '#b8c0ca', width: 3, joints: false, dash: '5 4' });
    }
    const J = planarJacobian(sk);
    const pdot = mulJ(new Float64Array(2), J, speeds, 2, n);
    const tip: [number, number] = [sk.effectorFrame[12], sk.effectorFrame[13]];
    sk.setQ(now);
    view.drawSkeleton(view.main, sk);
    // each joint's share, head to tail, from the tip where the motion started
    let at: [number, number] = [...tip];
    for (let v = 0; v < n; v++) {
      const next: [number, number] = [at[0] + ARROW_SECONDS * J[v] * speeds[v], at[1] + ARROW_SECONDS * J[n + v] * speeds[v]];
      view.arrow(view.over, view.p(at[0], at[1]), view.p(next[0], next[1]), COLORS[v % COLORS.length], 1.5, '4 2');
      at = next;
    }
    view.arrow(view.over, view.p(tip[0], tip[1]), view.p(tip[0] + ARROW_SECONDS * pdot[0], tip[1] + ARROW_SECONDS * pdot[1]), 'var(--ink)', 3);
    for (const p of trail) view.circle(view.over, view.p(p[0], p[1]), 2.2, { fill: 'var(--target)' });
    const speed = Math.hypot(pdot[0], pdot[1]);
    readouts.replaceChildren(
      h('span', {}, `θ̇ = (${Array.from(speeds, (x) => fmt(x, 2)).join(', ')}) rad/s`),
      h('span', {}, `ṗ = J θ̇ = (${fmt(pdot[0], 3)}, ${fmt(pdot[1], 3)}) m/s`),
      h('span', {}, `|ṗ| = ${fmt(speed, 3)} m/s`),
    );
    setLive('pdx', fmt(pdot[0], 3)); setLive('pdy', fmt(pdot[1], 3)); setLive('speed', fmt(speed, 3));
    setState(`q=${Array.from(sk.q, (x) => x.toFixed(3)).join(',')};qdot=${Array.from(speeds, (x) => x.toFixed(2)).join(',')};pdot=${pdot[0].toFixed(4)},${pdot[1].toFixed(4)};trail=${trail.length}`);
  }

  draw();
  return { destroy() { stopTimer(); el.replaceChildren(); } };
};
