/**
 * The plot core shared by the playground's error plot (src/ui/plot.ts) and the lessons' line plot
 * (src/lessons/widgets/plot.ts): scales from data to pixels, "nice" ticks and decades, tick lines with
 * their labels, the pointer's position in the plot, thinned polylines and the legend's entries. Each
 * plot keeps its own look (the playground's styles come from its stylesheet, the lessons' partly
 * inline); the arithmetic is written once, here.
 */
import { h, svg, type Attrs } from './dom';
import { fmt } from './format';

/** A map from data to pixels along one axis; `invert` maps back. */
export interface Scale {
  (v: number): number;
  invert(px: number): number;
}

/** The linear map taking d0 to r0 and d1 to r1 (r1 < r0 for a y axis pointing up). */
export function linearScale(d0: number, d1: number, r0: number, r1: number): Scale {
  const span = d1 - d0 || 1;
  const scale = (v: number) => r0 + ((v - d0) / span) * (r1 - r0);
  scale.invert = (px: number) => d0 + ((px - r0) / (r1 - r0)) * (d1 - d0);
  return scale;
}

/**
 * Ticks at 1, 2 or 5 × 10^k covering [a, b], about `count` of them, never closer than `minStep`
 * (1 for iteration numbers, which are whole).
 */
export function niceTicks(a: number, b: number, count = 5, minStep = 0): number[] {
  if (!(b > a)) return [a];
  const raw = (b - a) / count;
  const mag = Math.pow(10, Math.floor(Math.log10(raw)));
  const step = Math.max(minStep, [1, 2, 5, 10].map((k) => k * mag).find((k) => k >= raw) ?? 10 * mag);
  const ticks: number[] = [];
  for (let t = Math.ceil(a / step - 1e-9) * step; t <= b + step * 1e-9; t += step) ticks.push(Math.abs(t) < step * 1e-9 ? 0 : t);
  return ticks;
}

/** The decades (exponents of ten) to label on a log axis from 10^lo to 10^hi: at most about `most`. */
export function decades(lo: number, hi: number, most: number): number[] {
  const every = Math.max(1, Math.ceil((hi - lo) / most));
  const out: number[] = [];
  for (let e = Math.ceil(lo); e <= hi; e += every) out.push(e);
  return out;
}

/** A tick's label with as many decimals as the ticks' spacing needs (0.5 → "0.5", 20 → "20"). */
export function tickLabel(t: number, step: number): string {
  const digits = Math.max(0, Math.min(4, -Math.floor(Math.log10(step) + 1e-9)));
  return fmt(t, digits);
}

/** One tick: its pixel position along the axis, its label, and attributes of its own line. */
export interface Tick { at: number; label: string; line?: Attrs }

export interface TickStyle {
  /** the tick line from … to, across the axis (pixels) */
  span: [number, number];
  /** the label's position across the axis, and its shift along it (pixels) */
  labelAt: number;
  shift: number;
  line?: Attrs;
  text?: Attrs;
}

/** Appends each tick's line and label to `g`: vertical lines for the x axis, horizontal for y. */
export function drawTicks(g: SVGGElement, axis: 'x' | 'y', ticks: Tick[], style: TickStyle): void {
  const [from, to] = style.span;
  for (const t of ticks) {
    const line = axis === 'x' ? { x1: t.at, x2: t.at, y1: from, y2: to } : { x1: from, x2: to, y1: t.at, y2: t.at };
    const text = axis === 'x' ? { x: t.at + style.shift, y: style.labelAt } : { x: style.labelAt, y: t.at + style.shift };
    g.append(svg('line', { ...line, ...style.line, ...t.line }), svg('text', { ...text, ...style.text }, t.label));
  }
}

/** The x coordinate, in the SVG's own (viewBox) units, under a pointer event; null if unknown. */
export function pointerX(root: SVGSVGElement, event: MouseEvent): number | null {
  const ctm = root.getScreenCTM();
  if (!ctm) return null;
  return new DOMPoint(event.clientX, event.clientY).matrixTransform(ctm.inverse()).x;
}

/**
 * Visits the samples of a curve of n values to draw when at most `most` fit across the plot: every
 * stride-th one, and the last (a long run would otherwise make a string of thousands of points).
 * A callback rather than a list, so that a plot redrawn ten times a second allocates no array.
 */
export function thinned(n: number, most: number, visit: (i: number) => void): void {
  const stride = Math.max(1, Math.ceil(n / most));
  for (let i = 0; i < n; i += stride) visit(i);
  if ((n - 1) % stride) visit(n - 1);
}

/** A legend entry: a series' name, colour and dash pattern (none: a solid line). */
export interface LegendEntry { name: string; color: string; dash?: string }

/** A short line in the entry's colour and dash (the lessons' legends). */
export function lineSwatch(entry: LegendEntry): SVGSVGElement {
  return svg('svg', { width: 22, height: 8, 'aria-hidden': 'true' }, svg('line', { x1: 1, x2: 21, y1: 4, y2: 4, stroke: entry.color, 'stroke-width': 3, 'stroke-dasharray': entry.dash ?? null }));
}

/** The legend's items: one `tag` element per entry, its swatch then its name. */
export function legendItems<K extends keyof HTMLElementTagNameMap>(entries: readonly LegendEntry[], tag: K, swatch: (entry: LegendEntry) => Element, attrs: Attrs = {}): HTMLElementTagNameMap[K][] {
  return entries.map((entry) => h(tag, attrs, swatch(entry), entry.name));
}
