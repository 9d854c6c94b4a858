/**
 * Shared pieces of the 2D chain widgets: one slider per joint variable (ranges from the joint
 * limits, else ±180° or ±1 m), and a world extent that holds the chain.
 */
import type { Skeleton } from '../../core/chain/skeleton';
import { VariableUnit } from '../../core/chain/skeleton';
import { h } from '../../ui/kit/dom';
import { slider, type Slider } from '../runtime/controls';
import { fmt } from '../../ui/kit/format';
import { project, type Plane } from './view2d';

interface JointSliders {
  root: HTMLElement;
  sliders: Slider[];
  /** shows these joint values on the sliders (without firing onChange) */
  show(q: ArrayLike<number>): void;
}

/** Readable label of variable v: "θ1" for the first revolute joint, "d2", … (with the joint name). */
function variableLabel(sk: Skeleton, v: number): string {
  const [joint, name] = sk.variableNames[v].split('.');
  return `${name}${v + 1} (${joint})`;
}

export function variableRange(sk: Skeleton, v: number): [number, number] {
  const angle = sk.variableUnit[v] === VariableUnit.Angle;
  const lo = Number.isFinite(sk.lower[v]) ? sk.lower[v] : angle ? -Math.PI : -1;
  const hi = Number.isFinite(sk.upper[v]) ? sk.upper[v] : angle ? Math.PI : 1;
  return [lo, hi];
}

export function formatVariable(sk: Skeleton, v: number, x: number): string {
  return sk.variableUnit[v] === VariableUnit.Angle ? `${fmt((x * 180) / Math.PI, 1)}°` : `${fmt(x, 2)} m`;
}

export function jointSliders(sk: Skeleton, onChange: (v: number, value: number) => void, variables?: number[]): JointSliders {
  const list = variables ?? Array.from({ length: sk.dof }, (_, v) => v);
  const sliders = list.map((v) => {
    const [lo, hi] = variableRange(sk, v);
    const angle = sk.variableUnit[v] === VariableUnit.Angle;
    return slider({
      label: variableLabel(sk, v), min: lo, max: hi, step: angle ? Math.PI / 360 : 0.005, value: sk.q[v],
      format: (x) => formatVariable(sk, v, x),
      onInput: (x) => onChange(v, x),
    });
  });
  const root = h('div', { class: 'joint-sliders' }, ...sliders.map((s) => s.root));
  return {
    root, sliders,
    show: (q) => list.forEach((v, k) => sliders[k].set(q[v])),
  };
}

/** A world window (in the plane) around the chain: the root ± its reach, or the pose's bounding box for trees. */
export function chainExtent(sk: Skeleton, plane: Plane): { x0: number; x1: number; y0: number; y1: number } {
  if (sk.effectorCount === 1) {
    const r = sk.reachUpperBound(0) * 1.08;
    const root = sk.order[0];
    const [cx, cy] = project(plane, sk.jointFrame[16 * root + 12], sk.jointFrame[16 * root + 13], sk.jointFrame[16 * root + 14]);
    return { x0: cx - r, x1: cx + r, y0: cy - r, y1: cy + r };
  }
  let x0 = Infinity, x1 = -Infinity, y0 = Infinity, y1 = -Infinity;
  const add = (f: Float64Array, o: number) => {
    const [u, v] = project(plane, f[o + 12], f[o + 13], f[o + 14]);
    x0 = Math.min(x0, u); x1 = Math.max(x1, u); y0 = Math.min(y0, v); y1 = Math.max(y1, v);
  };
  for (let i = 0; i < sk.jointCount; i++) add(sk.jointFrame, 16 * i);
  for (let k = 0; k < sk.effectorCount; k++) add(sk.effectorFrame, 16 * k);
  const pad = 0.35 * Math.max(x1 - x0, y1 - y0);
  return { x0: x0 - pad, x1: x1 + pad, y0: y0 - pad, y1: y1 + pad };
}

/** The effector's position projected on the plane. */
export function effectorIn(sk: Skeleton, plane: Plane, k = 0): [number, number] {
  const f = sk.effectorFrame, o = 16 * k;
  return project(plane, f[o + 12], f[o + 13], f[o + 14]);
}
