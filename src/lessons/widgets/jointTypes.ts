/**
 * The six joint types of the slide "Degrees of freedom" (lesson 3), each a one-joint chain moved by
 * the core (Skeleton.forward) through all its variables, drawn in a slanted 3D view with the moved
 * frame's axes. The DoF count is the core's JOINT_DOF, the variables its variableNames.
 */
import type { MountWidget } from '../runtime/widgetApi';
import { cfgList } from '../runtime/widgetApi';
import { h, svg as s } from '../../ui/kit/dom';
import { button, slider } from '../runtime/controls';
import { fmt } from '../../ui/kit/format';
import { Skeleton, VariableUnit } from '../../core/chain/skeleton';
import { JOINT_DOF, type ChainDescription, type JointType } from '../../core/chain/types';

interface Card {
  type: JointType;
  title: string;
  example: string;
  axis: [number, number, number];
  tip: [number, number, number];
  pitch?: number;
  /** per variable: amplitude and phase of its sine motion (radians or metres) */
  motion: [number, number, number][]; // [centre, amplitude, phase]
}

const CARDS: Card[] = [
  { type: 'revolute', title: 'Revolute', example: 'a hinge: elbow, knee, door', axis: [0, 0, 1], tip: [0.7, 0, 0], motion: [[0, 1.2, 0]] },
  { type: 'prismatic', title: 'Prismatic', example: 'a slider: piston, telescope', axis: [1, 0, 0], tip: [0.35, 0, 0], motion: [[0.2, 0.2, 0]] },
  { type: 'cylindrical', title: 'Cylindrical', example: 'turn and slide on one axis', axis: [1, 0, 0], tip: [0.3, 0, 0.3], motion: [[0, 1.4, 0], [0.15, 0.15, 1.3]] },
  { type: 'planar', title: 'Planar', example: 'slide anywhere on a plane, and turn', axis: [0, 0, 1], tip: [0.35, 0, 0], motion: [[0, 0.25, 0], [0, 0.25, 1.6], [0, 1, 0.7]] },
  { type: 'screw', title: 'Screw', example: 'a bolt: turning moves it along', axis: [0, 0, 1], tip: [0.4, 0, 0], pitch: 0.06, motion: [[0, 5, 0]] },
  { type: 'spherical', title: 'Spherical', example: 'a ball joint: shoulder, hip', axis: [0, 0, 1], tip: [0.6, 0, 0], motion: [[0, 0.6, 0], [0, 0.6, 1.1], [0, 0.9, 2.3]] },
];

function chainFor(card: Card): ChainDescription {
  return {
    format: 'kinematics-chain/1', name: card.type,
    joints: [{ name: card.type, parent: null, type: card.type, origin: { xyz: [0, 0, 0], rpy: [0, 0, 0] }, axis: card.axis, ...(card.pitch ? { pitch: card.pitch } : {}) }],
    effectors: [{ name: 'tip', parent: card.type, origin: { xyz: card.tip, rpy: [0, 0, 0] } }],
  };
}

/** A slanted view: x to the right, y into the page (up-left), z up. viewBox units per metre: K. */
const K = 150;
function iso(x: number, y: number, z: number): [number, number] {
  return [100 + K * (0.92 * x - 0.45 * y), 118 - K * (z + 0.12 * x + 0.36 * y)];
}

export const mount: MountWidget = ({ mount: el, config, setState, setLive, reducedMotion }) => {
  const wanted = cfgList(config, 'types');
  const cards = CARDS.filter((c) => !wanted || wanted.includes(c.type));
  let time = 0;
  let raf = 0;
  let visible = true;
  let playing = !reducedMotion;

  const built = cards.map((card) => {
    const sk = new Skeleton(chainFor(card));
    const svg = s('svg', { viewBox: '0 0 220 170', role: 'img', 'aria-label': `${card.title} joint, ${JOINT_DOF[card.type]} degree${JOINT_DOF[card.type] === 1 ? '' : 's'} of freedom, moving` });
    const layer = s('g');
    svg.append(s('rect', { x: 0, y: 0, width: 220, height: 170, fill: '#fbfcfd' }), layer);
    const values = h('p', { class: 'joint-card-values readout' });
    const dof = JOINT_DOF[card.type];
    const root = h('div', { class: 'joint-card' },
      h('p', { class: 'joint-card-title' }, card.title, h('span', { class: 'dof-badge' }, `${dof} DoF`)),
      svg,
      h('p', { class: 'joint-card-example' }, card.example),
      values);
    const trail: [number, number][] = [];
    return { card, sk, layer, values, root, trail };
  });

  const playButton = button(playing ? 'Pause' : 'Play', () => { playing = !playing; playButton.textContent = playing ? 'Pause' : 'Play'; playButton.setAttribute('aria-pressed', String(playing)); if (playing) loop(); }, { 'aria-pressed': String(playing) });
  const timeSlider = slider({ label: 'time', min: 0, max: 12.566, step: 0.01, value: 0, format: (x) => `${fmt(x, 1)} s`, onInput: (x) => { time = x; draw(); } });
  el.append(
    h('div', { class: 'widget-toolbar' }, playButton),
    timeSlider.root,
    h('div', { class: 'joint-cards' }, ...built.map((b) => b.root)),
  );

  function draw(): void {
    for (const b of built) {
      const { card, sk, layer, values, trail } = b;
      card.motion.forEach(([c, a, ph], v) => { sk.q[v] = c + a * Math.sin(0.8 * time + ph); });
      sk.forward();
      layer.replaceChildren();
      // the fixed base and the joint's axis (dashed), both in world coordinates
      const axisEnd = (t: number) => iso(card.axis[0] * t, card.axis[1] * t, card.axis[2] * t);
      const [a0, a1] = [axisEnd(-0.35), axisEnd(card.type === 'prismatic' || card.type === 'cylindrical' ? 0.75 : 0.45)];
      layer.append(s('line', { x1: a0[0], y1: a0[1], x2: a1[0], y2: a1[1], stroke: '#8a94a3', 'stroke-dasharray': '4 3', 'stroke-width': 1.5 }));
      const base = iso(0, 0, 0);
      layer.append(s('rect', { x: base[0] - 12, y: base[1] - 6, width: 24, height: 12, fill: '#9aa3ae', rx: 2 }));
      // the moving body: joint origin after the motion → effector
      const L = sk.linkFrame, E = sk.effectorFrame;
      const o = iso(L[12], L[13], L[14]);
      const p = iso(E[12], E[13], E[14]);
      if (card.type === 'planar') {
        // the plane it slides on
        const c = [[-0.35, -0.35], [0.35, -0.35], [0.35, 0.35], [-0.35, 0.35]].map(([x, y]) => iso(x, y, 0));
        layer.prepend(s('polygon', { points: c.map((q) => q.join(',')).join(' '), fill: 'var(--c6)', opacity: 0.18, stroke: 'var(--c6)' }));
      }
      if (Math.hypot(o[0] - base[0], o[1] - base[1]) > 1) layer.append(s('line', { x1: base[0], y1: base[1], x2: o[0], y2: o[1], stroke: 'var(--c5)', 'stroke-width': 6, opacity: 0.7 }));
      trail.push(p);
      if (trail.length > 90) trail.shift();
      layer.append(s('polyline', { points: trail.map((q) => `${q[0].toFixed(1)},${q[1].toFixed(1)}`).join(' '), fill: 'none', stroke: 'var(--c6)', 'stroke-width': 1.5 }));
      layer.append(s('line', { x1: o[0], y1: o[1], x2: p[0], y2: p[1], stroke: 'var(--chain)', 'stroke-width': 5, 'stroke-linecap': 'round' }));
      layer.append(s('circle', { cx: o[0], cy: o[1], r: 5, fill: '#fff', stroke: 'var(--chain)', 'stroke-width': 2 }));
      // the moved frame's axes at the effector: x, y, z (columns of its rotation)
      const colors = ['var(--c2)', 'var(--c3)', 'var(--c1)'];
      for (let c = 0; c < 3; c++) {
        const tip = iso(E[12] + 0.16 * E[4 * c], E[13] + 0.16 * E[4 * c + 1], E[14] + 0.16 * E[4 * c + 2]);
        layer.append(s('line', { x1: p[0], y1: p[1], x2: tip[0], y2: tip[1], stroke: colors[c], 'stroke-width': 2 }));
      }
      values.textContent = sk.variableNames.map((name, v) => `${name.split('.')[1]} = ${sk.variableUnit[v] === VariableUnit.Angle ? `${fmt((sk.q[v] * 180) / Math.PI, 0)}°` : `${fmt(sk.q[v], 2)} m`}`).join(', ')
        + (card.type === 'screw' ? `; it has slid ${fmt(sk.linkFrame[14], 3)} m along its axis, tied to θ` : '');
    }
    setLive('time', time, 1);
    setState(`time=${time.toFixed(2)}`);
  }

  let last = 0;
  function loop(): void {
    cancelAnimationFrame(raf);
    last = performance.now();
    const frame = (now: number) => {
      if (!playing) return;
      if (visible) {
        time = (time + Math.min(0.05, (now - last) / 1000)) % 12.566;
        timeSlider.set(time);
        draw();
      }
      last = now;
      raf = requestAnimationFrame(frame);
    };
    raf = requestAnimationFrame(frame);
  }
  const observer = new IntersectionObserver((entries) => { visible = entries.some((e) => e.isIntersecting); });
  observer.observe(el);

  draw();
  if (playing) loop();
  return { destroy() { cancelAnimationFrame(raf); observer.disconnect(); el.replaceChildren(); } };
};
