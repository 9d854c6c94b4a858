/**
 * Error per iteration, on a log scale (errors fall by decades), as a light SVG chart: one curve per
 * lane (a race shows all of them on one plot), the tolerance as a dashed line, and the iteration shown
 * as a vertical marker. Clicking the plot goes to that iteration.
 */
import { h, svg, setText } from './kit/dom';
import { num, power10 } from './kit/format';
import { decades, drawTicks, legendItems, linearScale, niceTicks, pointerX, thinned, type LegendEntry } from './kit/plot';
import { css, PALETTES } from '../view/palette';
import type { PlaygroundModel } from './model';

/** What the error plot reads of the playground (each lane's errors, the tolerance, the iteration shown) and may ask of it. */
export type ErrorPlotModel = Pick<PlaygroundModel, 'mode' | 'theme' | 'lanes' | 'main' | 'laneLabel' | 'onChange' | 'pause' | 'goTo'>;

const W = 360, H = 168, PAD_L = 44, PAD_R = 10, PAD_T = 20, PAD_B = 36;

export class ErrorPlot {
  readonly el: HTMLElement;
  private readonly root: SVGSVGElement;
  private readonly grid: SVGGElement;
  private readonly curves: SVGGElement;
  private readonly marker: SVGLineElement;
  private readonly tol: SVGLineElement;
  private readonly legend: HTMLElement;
  private readonly summary: HTMLElement;
  private buf = new Float64Array(8192);
  private lastKey = '';
  private legendKey = '';
  private readonly paths: SVGElement[] = [];
  private xMax = 1;

  constructor(private readonly c: ErrorPlotModel) {
    this.root = svg('svg', { viewBox: `0 0 ${W} ${H}`, class: 'kp-plot-svg', role: 'img', 'aria-label': 'Error per iteration (log scale)' });
    this.grid = svg('g', { class: 'kp-plot-grid' });
    this.curves = svg('g', { class: 'kp-plot-curves' });
    this.tol = svg('line', { class: 'kp-plot-tol', x1: PAD_L, x2: W - PAD_R });
    this.marker = svg('line', { class: 'kp-plot-marker', y1: PAD_T, y2: H - PAD_B });
    this.root.append(this.grid, this.tol, this.curves, this.marker);
    this.legend = h('div', { class: 'kp-plot-legend' });
    this.summary = h('p', { class: 'kp-sr-only', 'aria-live': 'off' });
    this.root.addEventListener('click', (e) => {
      if (c.mode !== 'step') return;
      const x = pointerX(this.root, e);
      if (x === null) return;
      const it = Math.round(linearScale(0, this.xMax, PAD_L, W - PAD_R).invert(x));
      c.pause();
      c.goTo(Math.max(0, it));
    });
    this.el = h('div', { class: 'kp-plot' }, this.root, this.legend, this.summary);
    c.onChange(() => this.update());
    this.update();
  }

  update(): void {
    const c = this.c;
    // FK has no target, so no error to plot (the history's first entry would show a stale one)
    const fk = c.mode === 'fk';
    this.tol.style.display = fk ? 'none' : '';
    if (fk) {
      if (this.curves.childElementCount) this.curves.replaceChildren();
      this.marker.style.display = 'none';
      if (this.legendKey !== 'fk') {
        this.legendKey = 'fk';
        this.legend.replaceChildren(h('span', { class: 'kp-plot-note' }, 'FK has no target: the error per iteration is plotted in Live IK and Step-through.'));
      }
      setText(this.summary, '');
      return;
    }
    const series: { name: string; values: Float64Array; n: number; color: string }[] = [];
    const palette = PALETTES[c.theme];
    const colors = [palette.toEffector, palette.target, palette.arc, palette.columns[2]];
    c.lanes.forEach((lane, i) => {
      const s = lane.session;
      let values: Float64Array, n: number;
      if (c.mode === 'ik') { values = s.liveErrors; n = s.liveCount; }
      else {
        if (this.buf.length < s.history.length) this.buf = new Float64Array(2 * s.history.length);
        const buf = i === 0 ? this.buf : new Float64Array(s.history.length);
        n = s.errors(buf);
        values = buf.slice(0, n);
      }
      series.push({ name: c.laneLabel(i), values, n, color: css(colors[i % colors.length]) });
    });
    const tol = c.main?.options.tolerance ?? 1e-3;
    let lo = Infinity, hi = 0, xMax = 1;
    for (const s of series) {
      xMax = Math.max(xMax, s.n - 1);
      for (let i = 0; i < s.n; i++) { const v = s.values[i]; if (v > 0 && Number.isFinite(v)) { lo = Math.min(lo, v); hi = Math.max(hi, v); } }
    }
    if (!(hi > 0)) { hi = 1; lo = 1e-3; }
    lo = Math.min(lo, tol * 0.5);
    const dMax = Math.ceil(Math.log10(hi));
    let dMin = Math.floor(Math.log10(lo));
    if (dMax - dMin < 2) dMin = dMax - 2;
    if (dMax - dMin > 12) dMin = dMax - 12;
    this.xMax = xMax;
    const x = linearScale(0, xMax, PAD_L, W - PAD_R);
    const decade = linearScale(dMax, dMin, PAD_T, H - PAD_B);
    // errors below the axis' last decade sit on it
    const y = (v: number) => decade(Math.log10(Math.max(v, Math.pow(10, dMin))));
    const key = `${dMin},${dMax},${xMax}`;
    if (key !== this.lastKey) {
      this.lastKey = key;
      this.grid.replaceChildren();
      const yTicks = decades(dMin, dMax, 5).map((d) => ({ at: y(Math.pow(10, d)), label: d === 0 ? '1' : power10(d) }));
      drawTicks(this.grid, 'y', yTicks, { span: [PAD_L, W - PAD_R], labelAt: PAD_L - 6, shift: 4, text: { 'text-anchor': 'end' } });
      const xTicks = niceTicks(0, xMax, 4, 1).map((t) => ({ at: x(t), label: String(t) }));
      drawTicks(this.grid, 'x', xTicks, { span: [H - PAD_B, H - PAD_B + 4], labelAt: H - PAD_B + 16, shift: 0, text: { 'text-anchor': 'middle' } });
      this.grid.append(svg('text', { x: W - PAD_R, y: H - 3, 'text-anchor': 'end', class: 'kp-plot-axis' }, 'iteration'));
      this.grid.append(svg('text', { x: 2, y: 11, class: 'kp-plot-axis' }, 'error (m)'));
    }
    const ty = y(tol);
    this.tol.setAttribute('y1', String(ty));
    this.tol.setAttribute('y2', String(ty));
    // one path per curve, kept between updates; at most one point per unit of the plot's width
    const shown = series.filter((s) => s.n > 0);
    while (this.paths.length < shown.length) this.paths.push(svg('path', { class: 'kp-plot-line' }));
    const dots = shown.length > 0 && shown.every((s) => s.n <= 60);
    const wanted: SVGElement[] = this.paths.slice(0, shown.length);
    shown.forEach((s, k) => {
      let d = '';
      thinned(s.n, W - PAD_L - PAD_R, (i) => { d += `${i === 0 ? 'M' : 'L'}${x(i).toFixed(1)} ${y(s.values[i]).toFixed(1)}`; });
      const p = this.paths[k];
      if (p.getAttribute('d') !== d) p.setAttribute('d', d);
      if (p.getAttribute('stroke') !== s.color) p.setAttribute('stroke', s.color);
      if (dots) for (let i = 0; i < s.n; i++) wanted.push(svg('circle', { cx: x(i), cy: y(s.values[i]), r: 2.2, fill: s.color }));
    });
    const same = !dots && this.curves.childElementCount === wanted.length && wanted.every((e, i) => this.curves.children[i] === e);
    if (!same) this.curves.replaceChildren(...wanted);
    const cur = c.mode === 'step' ? c.main?.cursor ?? 0 : -1;
    this.marker.style.display = cur >= 0 ? '' : 'none';
    if (cur >= 0) { this.marker.setAttribute('x1', String(x(cur))); this.marker.setAttribute('x2', String(x(cur))); }
    const legendKey = `${series.map((s) => s.name + s.color).join('|')}|${tol}`;
    if (legendKey !== this.legendKey) {
      this.legendKey = legendKey;
      const entries: LegendEntry[] = [...series, { name: `tolerance ${num(tol, 2)} m`, color: '', dash: '4 3' }];
      this.legend.replaceChildren(...legendItems(entries, 'span', swatch, { class: 'kp-plot-key' }));
    }
    const last = series[0];
    setText(this.summary, last && last.n ? `Error after ${last.n - 1} iterations: ${num(last.values[last.n - 1], 3)} m.` : '');
  }
}

/** A bar in the series' colour (the stylesheet's dashed bar for the tolerance). */
function swatch(entry: LegendEntry): HTMLElement {
  if (entry.dash) return h('i', { class: 'kp-swatch kp-swatch-dash' });
  const el = h('i', { class: 'kp-swatch', 'data-color': entry.color });
  el.style.background = entry.color;
  return el;
}
