/**
 * A small SVG line plot: axes with "nice" ticks, series drawn as polylines, an optional vertical
 * cursor that can be dragged (shared between plots by the widget that owns them), linear or log y.
 * Drawing only: the numbers come from the core.
 */
import { svg as s } from '../../ui/kit/dom';
import { power10 } from '../../ui/kit/format';
import { decades, drawTicks, legendItems, lineSwatch, linearScale, niceTicks, pointerX, tickLabel, type LegendEntry, type Scale } from '../../ui/kit/plot';

export interface Series {
  name: string;
  color: string;
  xs: ArrayLike<number>;
  ys: ArrayLike<number>;
  dash?: string;
  width?: number;
  /** draw dots at the samples instead of (or as well as) a line */
  dots?: boolean;
}

interface PlotOptions {
  title: string;
  xLabel: string;
  yLabel: string;
  width?: number;
  height?: number;
  log?: boolean;
  /** fixed ranges; default: fitted to the data */
  xRange?: [number, number];
  yRange?: [number, number];
  /** always include 0 on the y axis */
  includeZero?: boolean;
}

export class LinePlot {
  readonly svg: SVGSVGElement;
  private readonly w: number;
  private readonly h: number;
  private readonly m = { left: 52, right: 12, top: 24, bottom: 36 };
  private x0 = 0; private x1 = 1; private y0 = 0; private y1 = 1;
  /** data → pixels (y: its log10 on a log plot) */
  private sx: Scale = linearScale(0, 1, 0, 1);
  private sv: Scale = linearScale(0, 1, 0, 1);
  private readonly dataLayer: SVGGElement;
  private readonly axisLayer: SVGGElement;
  private readonly cursorLine: SVGLineElement;
  private readonly cursorDots: SVGGElement;
  private series: Series[] = [];
  private cursorX: number | null = null;
  private cursorListener: ((x: number) => void) | null = null;

  constructor(private readonly options: PlotOptions) {
    this.w = options.width ?? 360;
    this.h = options.height ?? 210;
    this.svg = s('svg', { viewBox: `0 0 ${this.w} ${this.h}`, width: this.w, height: this.h, class: 'plot', role: 'img', 'aria-label': `${options.title}: ${options.yLabel} against ${options.xLabel}` });
    this.axisLayer = s('g', { class: 'plot-axes' });
    this.dataLayer = s('g', { class: 'plot-data' });
    this.cursorLine = s('line', { class: 'plot-cursor', stroke: '#444', 'stroke-width': 1, 'stroke-dasharray': '4 3', visibility: 'hidden' });
    this.cursorDots = s('g');
    this.svg.append(
      s('text', { x: this.m.left, y: 15, 'font-size': 12, 'font-weight': 700 }, options.title),
      this.axisLayer, this.dataLayer, this.cursorLine, this.cursorDots,
    );
  }

  /** Lets the reader drag the cursor along x (the widget keeps all plots' cursors in step). */
  onCursorDrag(listener: (x: number) => void): void {
    this.cursorListener = listener;
    let dragging = false;
    const toX = (event: PointerEvent) => {
      const px = pointerX(this.svg, event);
      return px === null ? null : Math.max(this.x0, Math.min(this.x1, this.sx.invert(px)));
    };
    this.svg.style.cursor = 'ew-resize';
    this.svg.addEventListener('pointerdown', (event) => {
      dragging = true;
      this.svg.setPointerCapture(event.pointerId);
      const x = toX(event);
      if (x !== null) this.cursorListener?.(x);
    });
    this.svg.addEventListener('pointermove', (event) => {
      if (!dragging) return;
      const x = toX(event);
      if (x !== null) this.cursorListener?.(x);
    });
    const stop = () => { dragging = false; };
    this.svg.addEventListener('pointerup', stop);
    this.svg.addEventListener('pointercancel', stop);
  }

  private sy(y: number): number { return this.sv(this.options.log ? Math.log10(Math.max(y, 1e-300)) : y); }

  setSeries(series: Series[]): void {
    this.series = series;
    const o = this.options;
    let x0 = Infinity, x1 = -Infinity, y0 = Infinity, y1 = -Infinity;
    for (const se of series) {
      for (let i = 0; i < se.xs.length; i++) {
        const x = se.xs[i], y = se.ys[i];
        if (!Number.isFinite(x) || !Number.isFinite(y)) continue;
        if (o.log && !(y > 0)) continue;
        const v = o.log ? Math.log10(y) : y;
        x0 = Math.min(x0, x); x1 = Math.max(x1, x);
        y0 = Math.min(y0, v); y1 = Math.max(y1, v);
      }
    }
    if (!Number.isFinite(x0)) { x0 = 0; x1 = 1; y0 = 0; y1 = 1; }
    if (o.xRange) [x0, x1] = o.xRange;
    if (o.yRange) [y0, y1] = o.log ? [Math.log10(o.yRange[0]), Math.log10(o.yRange[1])] : o.yRange;
    if (o.includeZero && !o.log) { y0 = Math.min(y0, 0); y1 = Math.max(y1, 0); }
    if (y1 - y0 < 1e-12) { y0 -= 1; y1 += 1; }
    if (!o.yRange) {
      if (o.log) { y0 = Math.floor(y0); y1 = Math.ceil(y1); if (y1 === y0) y1 += 1; }
      else { const pad = 0.06 * (y1 - y0); y0 -= pad; y1 += pad; }
    }
    if (x1 - x0 < 1e-12) x1 = x0 + 1;
    this.x0 = x0; this.x1 = x1; this.y0 = y0; this.y1 = y1;
    this.sx = linearScale(x0, x1, this.m.left, this.w - this.m.right);
    this.sv = linearScale(y0, y1, this.h - this.m.bottom, this.m.top);
    this.drawAxes();
    this.drawData();
    this.drawCursor();
  }

  private drawAxes(): void {
    const { m, w, h } = this;
    const o = this.options;
    const g = this.axisLayer;
    g.replaceChildren();
    g.append(s('rect', { x: m.left, y: m.top, width: w - m.left - m.right, height: h - m.top - m.bottom, fill: '#fbfcfd', stroke: '#9aa3ae' }));
    const grid = { stroke: '#e3e7ec' };
    const text = (anchor: string) => ({ 'font-size': 10, 'text-anchor': anchor, class: 'svg-muted' });
    const xt = niceTicks(this.x0, this.x1, 5);
    const xstep = xt.length > 1 ? xt[1] - xt[0] : 1;
    const xTicks = xt.map((t) => ({ at: this.sx(t), label: tickLabel(t, xstep) }));
    drawTicks(g, 'x', xTicks, { span: [m.top, h - m.bottom], labelAt: h - m.bottom + 13, shift: 0, line: grid, text: text('middle') });
    const yStyle = { span: [m.left, w - m.right] as [number, number], labelAt: m.left - 4, shift: 3, line: grid, text: text('end') };
    if (o.log) {
      // at most about six labelled decades
      drawTicks(g, 'y', decades(this.y0, this.y1, 6).map((e) => ({ at: this.sy(Math.pow(10, e)), label: power10(e) })), yStyle);
    } else {
      const yt = niceTicks(this.y0, this.y1, 4);
      const ystep = yt.length > 1 ? yt[1] - yt[0] : 1;
      // the zero line darker
      drawTicks(g, 'y', yt.map((t) => ({ at: this.sy(t), label: tickLabel(t, ystep), line: t === 0 ? { stroke: '#9aa3ae' } : undefined })), yStyle);
    }
    g.append(s('text', { x: (m.left + w - m.right) / 2, y: h - 6, 'font-size': 11, 'text-anchor': 'middle' }, o.xLabel));
    g.append(s('text', { x: 12, y: (m.top + h - m.bottom) / 2, 'font-size': 11, 'text-anchor': 'middle', transform: `rotate(-90 12 ${(m.top + h - m.bottom) / 2})` }, o.yLabel));
  }

  private drawData(): void {
    const g = this.dataLayer;
    g.replaceChildren();
    const clip = (v: number, lo: number, hi: number) => Math.max(lo, Math.min(hi, v));
    for (const se of this.series) {
      const pts: string[] = [];
      const dots: SVGElement[] = [];
      for (let i = 0; i < se.xs.length; i++) {
        const x = se.xs[i], y = se.ys[i];
        if (!Number.isFinite(x) || !Number.isFinite(y) || (this.options.log && !(y > 0))) continue;
        const px = this.sx(x), py = clip(this.sy(y), this.m.top - 2, this.h - this.m.bottom + 2);
        pts.push(`${px.toFixed(1)},${py.toFixed(1)}`);
        if (se.dots) dots.push(s('circle', { cx: px.toFixed(1), cy: py.toFixed(1), r: 2.4, fill: se.color }));
      }
      if (pts.length > 1 && !(se.dots && se.width === 0)) {
        g.append(s('polyline', { points: pts.join(' '), fill: 'none', stroke: se.color, 'stroke-width': se.width ?? 2, 'stroke-dasharray': se.dash ?? null, 'stroke-linejoin': 'round' }));
      }
      g.append(...dots);
    }
  }

  /** Moves the cursor to x (null hides it) and marks each series' value there. */
  setCursor(x: number | null): void {
    this.cursorX = x;
    this.drawCursor();
  }

  private drawCursor(): void {
    const x = this.cursorX;
    this.cursorDots.replaceChildren();
    if (x === null) { this.cursorLine.setAttribute('visibility', 'hidden'); return; }
    const px = this.sx(x);
    for (const [k, v] of Object.entries({ x1: px, x2: px, y1: this.m.top, y2: this.h - this.m.bottom })) this.cursorLine.setAttribute(k, String(v));
    this.cursorLine.setAttribute('visibility', 'visible');
    for (const se of this.series) {
      const y = valueAt(se, x);
      if (y === null || (this.options.log && !(y > 0))) continue;
      const py = this.sy(y);
      if (py < this.m.top - 1 || py > this.h - this.m.bottom + 1) continue;
      this.cursorDots.append(s('circle', { cx: px, cy: py, r: 4, fill: se.color, stroke: '#fff', 'stroke-width': 1.5 }));
    }
  }
}

/** The series' value at x by linear interpolation between samples (null outside them). */
function valueAt(se: Series, x: number): number | null {
  const n = se.xs.length;
  if (n === 0) return null;
  if (x <= se.xs[0]) return x === se.xs[0] ? se.ys[0] : null;
  for (let i = 1; i < n; i++) {
    if (x <= se.xs[i]) {
      const a = se.xs[i - 1], b = se.xs[i];
      const f = b > a ? (x - a) / (b - a) : 0;
      return se.ys[i - 1] + f * (se.ys[i] - se.ys[i - 1]);
    }
  }
  return null;
}

/** An HTML legend for a set of series. */
export function legend(series: LegendEntry[]): HTMLUListElement {
  const ul = document.createElement('ul');
  ul.className = 'legend';
  ul.append(...legendItems(series, 'li', lineSwatch));
  return ul;
}
