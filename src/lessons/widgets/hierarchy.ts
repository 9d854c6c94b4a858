/**
 * Hierarchies (lesson 2): a chain's joint tree, read from the compiled skeleton (parent indices),
 * next to a 2D view. Pick a joint: it and everything below it (its subtree) light up; turn it with
 * the slider and only that subtree moves. Bones are directional: parent → child.
 */
import type { MountWidget } from '../runtime/widgetApi';
import { cfgString } from '../runtime/widgetApi';
import { h } from '../../ui/kit/dom';
import { drawingWidth, slider, type Slider } from '../runtime/controls';
import { loadSkeleton } from '../runtime/chains';
import { View2D, type Plane } from './view2d';
import { chainExtent, variableRange, formatVariable } from './chainControls';
import { JOINT_DOF } from '../../core/chain/types';
import { JointKind } from '../../core/chain/skeleton';

export const mount: MountWidget = async ({ mount: el, config, setState, setLive }) => {
  const sk = await loadSkeleton(cfgString(config, 'chain', 'humanoid'));
  const plane = cfgString(config, 'plane', sk.name === 'humanoid' ? 'yz' : 'xy') as Plane;
  const rest = Float64Array.from(sk.q);
  const children: number[][] = Array.from({ length: sk.jointCount }, () => []);
  for (let i = 0; i < sk.jointCount; i++) if (sk.parent[i] >= 0) children[sk.parent[i]].push(i);
  const movable = (i: number) => sk.kind[i] !== JointKind.Fixed;
  const initial = sk.jointIndex(cfgString(config, 'select', ''));
  let selected = initial >= 0 ? initial : sk.order.find((i) => movable(i)) ?? 0;

  const W = drawingWidth(el, 280, 640);
  const wide = W >= 560;
  const viewW = wide ? Math.round(W * 0.55) : W;
  const view = new View2D({ width: viewW, height: Math.round(viewW * (wide ? 1.1 : 0.9)), plane, extent: chainExtent(sk, plane), label: `The ${sk.name} chain, front view; the selected joint’s subtree is highlighted` });
  const treeEl = h('ul', { class: 'tree', 'aria-label': `Joints of ${sk.name}, as a tree` });
  const info = h('p', { class: 'widget-note', 'aria-live': 'polite' });
  const sliderBox = h('div');
  let jointSlider: Slider | null = null;
  const buttons = new Map<number, HTMLButtonElement>();

  const subtree = (i: number, out = new Set<number>()) => { out.add(i); for (const c of children[i]) subtree(c, out); return out; };
  const effectorsBelow = (set: Set<number>) => sk.effectorNames.filter((_, k) => set.has(sk.effectorParent[k]));

  function buildTree(i: number): HTMLLIElement {
    const b = h('button', { type: 'button', class: 'tree-joint', 'aria-pressed': 'false' }, `${sk.jointNames[i]}`, h('span', { class: 'tree-type' }, ` ${sk.jointTypes[i]}, ${JOINT_DOF[sk.jointTypes[i]]} DoF`));
    b.addEventListener('click', () => select(i));
    buttons.set(i, b);
    const li = h('li', {}, b);
    const effs = sk.effectorNames.filter((_, k) => sk.effectorParent[k] === i);
    if (children[i].length || effs.length) {
      li.append(h('ul', {},
        ...children[i].map(buildTree),
        ...effs.map((name) => h('li', { class: 'tree-effector' }, `◎ ${name} (effector)`))));
    }
    return li;
  }
  for (let i = 0; i < sk.jointCount; i++) if (sk.parent[i] < 0) treeEl.append(buildTree(i));

  el.append(
    h('div', { class: wide ? 'hierarchy hierarchy-wide' : 'hierarchy' }, view.svg, h('div', { class: 'hierarchy-side' }, treeEl)),
    info, sliderBox,
    h('div', { class: 'widget-toolbar' }, h('button', { type: 'button', class: 'reset-pose' }, 'Reset pose')),
  );
  el.querySelector('.reset-pose')!.addEventListener('click', () => { sk.setQ(rest); select(selected); });

  function select(i: number): void {
    selected = i;
    for (const [j, b] of buttons) b.setAttribute('aria-pressed', String(j === i));
    sliderBox.replaceChildren();
    jointSlider = null;
    if (movable(i)) {
      // one slider: the joint's first variable (for a ball joint, a turn about one of its axes)
      const v = sk.qOffset[i];
      const [lo, hi] = variableRange(sk, v);
      jointSlider = slider({
        label: `turn ${sk.jointNames[i]} (${sk.variableNames[v].split('.')[1]})`, min: lo, max: hi, step: 0.01, value: sk.q[v],
        format: (x) => formatVariable(sk, v, x),
        onInput: (x) => { sk.q[v] = x; sk.clampToLimits(); sk.forward(); draw(); },
      });
      sliderBox.append(jointSlider.root);
    }
    draw();
  }

  function draw(): void {
    const moved = subtree(selected);
    view.main.replaceChildren();
    view.over.replaceChildren();
    view.drawSkeleton(view.main, sk, { color: '#9aa3ae', highlight: moved, highlightColor: 'var(--c2)' });
    // directional bones: an arrow from each parent to each child, coloured if it moves with the selection
    const pt = (f: Float64Array, i: number) => view.p(f[16 * i + 12], f[16 * i + 13], f[16 * i + 14]);
    for (let i = 0; i < sk.jointCount; i++) {
      const p = sk.parent[i];
      if (p < 0) continue;
      const a = pt(sk.linkFrame, p), b = pt(sk.jointFrame, i);
      if (Math.hypot(b[0] - a[0], b[1] - a[1]) < 12) continue;
      const hot = moved.has(p);
      view.arrow(view.over, a, [a[0] + 0.8 * (b[0] - a[0]), a[1] + 0.8 * (b[1] - a[1])], hot ? 'var(--c2)' : '#6b7480', hot ? 3 : 1.5);
    }
    for (let k = 0; k < sk.effectorCount; k++) {
      const a = pt(sk.linkFrame, sk.effectorParent[k]), b = pt(sk.effectorFrame, k);
      const hot = moved.has(sk.effectorParent[k]);
      view.arrow(view.over, a, [a[0] + 0.8 * (b[0] - a[0]), a[1] + 0.8 * (b[1] - a[1])], hot ? 'var(--c2)' : '#6b7480', hot ? 3 : 1.5);
    }
    const root = sk.order[0];
    const rp = pt(sk.jointFrame, root);
    view.text(view.over, [rp[0] + 10, rp[1] + 4], `root: ${sk.jointNames[root]}`, { 'font-size': 11, 'font-weight': 700 });
    const names = [...moved].map((j) => sk.jointNames[j]);
    const effs = effectorsBelow(moved);
    const above: string[] = [];
    for (let j = sk.parent[selected]; j >= 0; j = sk.parent[j]) above.push(sk.jointNames[j]);
    info.textContent = `${sk.jointNames[selected]} moves ${names.length - 1 === 0 ? 'no other joint' : `${names.length - 1} joint${names.length === 2 ? '' : 's'} below it (${names.slice(1).join(', ')})`}${effs.length ? ` and the effector${effs.length > 1 ? 's' : ''} ${effs.join(', ')}` : ''}; it never moves ${above.length ? above.join(' ← ') : 'anything above it: it is the root'}.`;
    setLive('selected', sk.jointNames[selected]);
    setLive('moved', String(names.length - 1));
    setState(`selected=${sk.jointNames[selected]};q=${Array.from(sk.q, (x) => x.toFixed(2)).join(',')}`);
  }

  select(selected);
  return { destroy() { el.replaceChildren(); } };
};

