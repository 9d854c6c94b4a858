/**
 * A 2D diagram of chains: world coordinates (metres) projected on a plane (xy by default) and mapped
 * to an SVG viewBox, y up. Draws what the core computed (the skeleton's world frames), and offers
 * draggable points (targets) that also move with the arrow keys. No kinematics here.
 */
import { svg as s } from '../../ui/kit/dom';
import type { Skeleton } from '../../core/chain/skeleton';
import { JointKind } from '../../core/chain/skeleton';

export type Plane = 'xy' | 'xz' | 'yz';
export type Vec2 = [number, number];

export function project(plane: Plane, x: number, y: number, z: number): Vec2 {
  return plane === 'xy' ? [x, y] : plane === 'xz' ? [x, z] : [y, z];
}

interface View2DOptions {
  /** world window: [xmin, xmax] × [ymin, ymax] in the plane's coordinates; fitted to the viewBox's aspect */
  extent: { x0: number; x1: number; y0: number; y1: number };
  width?: number;
  height?: number;
  plane?: Plane;
  label: string;
  /** draw a light grid every `grid` metres */
  grid?: number;
}

interface ChainStyle {
  color?: string;
  width?: number;
  opacity?: number;
  dash?: string;
  /** highlight these joints (indices) */
  highlight?: Set<number>;
  highlightColor?: string;
  /** joint dots */
  joints?: boolean;
  /** label the joints with their names */
  labels?: boolean;
}

export class View2D {
  readonly svg: SVGSVGElement;
  readonly plane: Plane;
  readonly width: number;
  readonly height: number;
  private scale = 1;
  private cx = 0;
  private cy = 0;
  /** layers, bottom to top */
  readonly back: SVGGElement;
  readonly main: SVGGElement;
  readonly over: SVGGElement;
  readonly handles: SVGGElement;

  constructor(options: View2DOptions) {
    this.width = options.width ?? 360;
    this.height = options.height ?? 260;
    this.plane = options.plane ?? 'xy';
    this.svg = s('svg', { viewBox: `0 0 ${this.width} ${this.height}`, width: this.width, height: this.height, class: 'view2d', role: 'img', 'aria-label': options.label });
    this.back = s('g');
    this.main = s('g');
    this.over = s('g');
    this.handles = s('g');
    this.svg.append(s('rect', { x: 0, y: 0, width: this.width, height: this.height, fill: '#fbfcfd' }), this.back, this.main, this.over, this.handles);
    this.setExtent(options.extent);
    if (options.grid) this.drawGrid(options.grid);
  }

  setExtent(e: { x0: number; x1: number; y0: number; y1: number }): void {
    const pad = 8;
    this.scale = Math.min((this.width - 2 * pad) / (e.x1 - e.x0), (this.height - 2 * pad) / (e.y1 - e.y0));
    this.cx = (e.x0 + e.x1) / 2;
    this.cy = (e.y0 + e.y1) / 2;
  }

  /** World metres → viewBox units (viewBox y grows downwards). */
  toScreen(u: number, v: number): Vec2 {
    return [this.width / 2 + (u - this.cx) * this.scale, this.height / 2 - (v - this.cy) * this.scale];
  }

  toWorld(px: number, py: number): Vec2 {
    return [this.cx + (px - this.width / 2) / this.scale, this.cy - (py - this.height / 2) / this.scale];
  }

  /** Metres → viewBox units (for radii). */
  len(m: number): number { return m * this.scale; }

  p(x: number, y: number, z = 0): Vec2 {
    const [u, v] = project(this.plane, x, y, z);
    return this.toScreen(u, v);
  }

  drawGrid(step: number): void {
    const [u0, v1] = this.toWorld(0, 0);
    const [u1, v0] = this.toWorld(this.width, this.height);
    for (let u = Math.ceil(u0 / step) * step; u <= u1; u += step) {
      const [x] = this.toScreen(u, 0);
      this.back.append(s('line', { x1: x, x2: x, y1: 0, y2: this.height, stroke: Math.abs(u) < 1e-9 ? '#b8c0ca' : '#edf0f3' }));
    }
    for (let v = Math.ceil(v0 / step) * step; v <= v1; v += step) {
      const [, y] = this.toScreen(0, v);
      this.back.append(s('line', { x1: 0, x2: this.width, y1: y, y2: y, stroke: Math.abs(v) < 1e-9 ? '#b8c0ca' : '#edf0f3' }));
    }
  }

  line(layer: SVGGElement, a: Vec2, b: Vec2, attrs: Record<string, string | number> = {}): SVGLineElement {
    const el = s('line', { x1: a[0], y1: a[1], x2: b[0], y2: b[1], stroke: '#1b1f24', 'stroke-width': 2, 'stroke-linecap': 'round', ...attrs });
    layer.append(el);
    return el;
  }

  circle(layer: SVGGElement, c: Vec2, r: number, attrs: Record<string, string | number> = {}): SVGCircleElement {
    const el = s('circle', { cx: c[0], cy: c[1], r, ...attrs });
    layer.append(el);
    return el;
  }

  text(layer: SVGGElement, at: Vec2, text: string, attrs: Record<string, string | number> = {}): SVGTextElement {
    const el = s('text', { x: at[0], y: at[1], 'font-size': 11, ...attrs }, text);
    layer.append(el);
    return el;
  }

  /** An arrow from a to b (viewBox units). */
  arrow(layer: SVGGElement, a: Vec2, b: Vec2, color: string, width = 2, dash?: string): void {
    const dx = b[0] - a[0], dy = b[1] - a[1];
    const L = Math.hypot(dx, dy);
    if (L < 1e-6) return;
    const ux = dx / L, uy = dy / L;
    const head = Math.min(9, 0.4 * L);
    const base: Vec2 = [b[0] - ux * head, b[1] - uy * head];
    this.line(layer, a, base, { stroke: color, 'stroke-width': width, ...(dash ? { 'stroke-dasharray': dash } : {}) });
    const left: Vec2 = [base[0] - uy * head * 0.5, base[1] + ux * head * 0.5];
    const right: Vec2 = [base[0] + uy * head * 0.5, base[1] - ux * head * 0.5];
    layer.append(s('polygon', { points: `${b[0]},${b[1]} ${left[0]},${left[1]} ${right[0]},${right[1]}`, fill: color }));
  }

  /** An arc of radius r (metres) around c (world) from angle a0 to a1 (radians, in the plane). */
  arc(layer: SVGGElement, c: Vec2, r: number, a0: number, a1: number, attrs: Record<string, string | number> = {}): void {
    const [sx, sy] = this.toScreen(c[0] + r * Math.cos(a0), c[1] + r * Math.sin(a0));
    const [ex, ey] = this.toScreen(c[0] + r * Math.cos(a1), c[1] + r * Math.sin(a1));
    const large = Math.abs(a1 - a0) > Math.PI ? 1 : 0;
    const sweep = a1 > a0 ? 0 : 1; // y is flipped on screen
    const R = this.len(r);
    layer.append(s('path', { d: `M ${sx} ${sy} A ${R} ${R} 0 ${large} ${sweep} ${ex} ${ey}`, fill: 'none', stroke: '#1b1f24', ...attrs }));
  }

  /**
   * Draws a skeleton from its world frames: a segment from each joint's parent (moved frame) to the
   * joint, prismatic travel as a thick segment, effectors as open circles, the root as a base.
   */
  drawSkeleton(layer: SVGGElement, sk: Skeleton, style: ChainStyle = {}): void {
    const color = style.color ?? 'var(--chain)';
    const width = style.width ?? 4;
    const g = s('g', { opacity: style.opacity ?? 1 });
    layer.append(g);
    const J = sk.jointFrame, L = sk.linkFrame, E = sk.effectorFrame;
    const pt = (frames: Float64Array, i: number) => this.p(frames[16 * i + 12], frames[16 * i + 13], frames[16 * i + 14]);
    const dash: Record<string, string> = style.dash ? { 'stroke-dasharray': style.dash } : {};
    for (let i = 0; i < sk.jointCount; i++) {
      const parent = sk.parent[i];
      const at = pt(J, i);
      if (parent < 0) {
        g.append(s('rect', { x: at[0] - 9, y: at[1] - 4, width: 18, height: 12, fill: '#9aa3ae', rx: 2 }));
      } else {
        this.line(g, pt(L, parent), at, { stroke: color, 'stroke-width': width, ...dash });
      }
      const moved = pt(L, i);
      if (Math.hypot(moved[0] - at[0], moved[1] - at[1]) > 0.5) this.line(g, at, moved, { stroke: color, 'stroke-width': width + 3, opacity: 0.6, ...dash });
    }
    for (let k = 0; k < sk.effectorCount; k++) {
      const from = pt(L, sk.effectorParent[k]);
      const to = pt(E, k);
      this.line(g, from, to, { stroke: color, 'stroke-width': width, ...dash });
      g.append(s('circle', { cx: to[0], cy: to[1], r: 4.5, fill: '#fff', stroke: color, 'stroke-width': 2 }));
    }
    if (style.joints !== false) {
      for (let i = 0; i < sk.jointCount; i++) {
        if (sk.kind[i] === JointKind.Fixed && sk.parent[i] >= 0) continue;
        const at = pt(J, i);
        const hi = style.highlight?.has(i);
        g.append(s('circle', { cx: at[0], cy: at[1], r: hi ? 6 : 4, fill: hi ? style.highlightColor ?? 'var(--c2)' : '#fff', stroke: hi ? style.highlightColor ?? 'var(--c2)' : color, 'stroke-width': 2 }));
        if (style.labels) g.append(s('text', { x: at[0] + 7, y: at[1] - 6, 'font-size': 10, class: 'svg-muted' }, sk.jointNames[i]));
      }
    }
  }

  /**
   * A draggable point (world coordinates in the plane): pointer drag, or focus and arrow keys
   * (Shift for bigger steps). Calls onMove with the new world position.
   */
  draggable(label: string, at: Vec2, onMove: (p: Vec2) => void, options: { color?: string; step?: number } = {}): { set(p: Vec2): void; el: SVGGElement } {
    const color = options.color ?? 'var(--target)';
    const step = options.step ?? 0.05;
    const g = s('g', { tabindex: 0, role: 'button', 'aria-roledescription': 'draggable point', class: 'drag-handle', style: 'cursor: grab' });
    // a picture with a control inside is a group, not an image (an image's children are hidden from assistive technology)
    this.svg.setAttribute('role', 'group');
    const halo = s('circle', { r: 14, fill: color, opacity: 0.15 });
    const dot = s('circle', { r: 7, fill: color, stroke: '#fff', 'stroke-width': 2 });
    const cross1 = s('line', { stroke: '#fff', 'stroke-width': 1.5 });
    const cross2 = s('line', { stroke: '#fff', 'stroke-width': 1.5 });
    g.append(halo, dot, cross1, cross2);
    this.handles.append(g);
    let pos: Vec2 = [at[0], at[1]];
    const place = () => {
      const [x, y] = this.toScreen(pos[0], pos[1]);
      for (const c of [halo, dot]) { c.setAttribute('cx', String(x)); c.setAttribute('cy', String(y)); }
      cross1.setAttribute('x1', String(x - 3)); cross1.setAttribute('x2', String(x + 3)); cross1.setAttribute('y1', String(y)); cross1.setAttribute('y2', String(y));
      cross2.setAttribute('y1', String(y - 3)); cross2.setAttribute('y2', String(y + 3)); cross2.setAttribute('x1', String(x)); cross2.setAttribute('x2', String(x));
      g.setAttribute('aria-label', `${label} at (${pos[0].toFixed(2)}, ${pos[1].toFixed(2)}). Drag it, or use the arrow keys.`);
    };
    place();
    const move = (p: Vec2) => { pos = p; place(); onMove([p[0], p[1]]); };
    let dragging = false;
    const toWorld = (event: PointerEvent): Vec2 | null => {
      const ctm = this.svg.getScreenCTM();
      if (!ctm) return null;
      const q = new DOMPoint(event.clientX, event.clientY).matrixTransform(ctm.inverse());
      return this.toWorld(q.x, q.y);
    };
    g.addEventListener('pointerdown', (event) => {
      dragging = true;
      g.setPointerCapture(event.pointerId);
      g.style.cursor = 'grabbing';
      event.preventDefault();
    });
    g.addEventListener('pointermove', (event) => {
      if (!dragging) return;
      const p = toWorld(event);
      if (p) move(p);
    });
    const stop = () => { dragging = false; g.style.cursor = 'grab'; };
    g.addEventListener('pointerup', stop);
    g.addEventListener('pointercancel', stop);
    g.addEventListener('keydown', (event) => {
      const k = event.shiftKey ? 4 : 1;
      const d: Record<string, Vec2> = { ArrowLeft: [-step * k, 0], ArrowRight: [step * k, 0], ArrowUp: [0, step * k], ArrowDown: [0, -step * k] };
      const delta = d[event.key];
      if (!delta) return;
      event.preventDefault();
      move([Math.round((pos[0] + delta[0]) * 1000) / 1000, Math.round((pos[1] + delta[1]) * 1000) / 1000]);
    });
    return { set: (p) => { pos = [p[0], p[1]]; place(); }, el: g };
  }
}
