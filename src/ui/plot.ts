/**
 * Error per iteration, on a log scale (errors fall by decades), as a light SVG chart: one curve per
 * lane (a race shows all of them on one plot), the tolerance as a dashed line, and the iteration shown
 * as a vertical marker. Clicking the plot goes to that iteration.
 */
import type { Controller } from '../app/controller';
import { h, svg, setText } from './dom';
import { num } from './format';
import { css, PALETTES } from '../view/palette';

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

  constructor(private readonly c: Controller) {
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
      const box = this.root.getBoundingClientRect();
      const x = ((e.clientX - box.left) / box.width) * W;
      const it = Math.round(((x - PAD_L) / (W - PAD_L - PAD_R)) * this.xMax);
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
    const x = (i: number) => PAD_L + (i / xMax) * (W - PAD_L - PAD_R);
    const y = (v: number) => {
      const l = Math.log10(Math.max(v, Math.pow(10, dMin)));
      return PAD_T + ((dMax - l) / (dMax - dMin)) * (H - PAD_T - PAD_B);
    };
    const key = `${dMin},${dMax},${xMax}`;
    if (key !== this.lastKey) {
      this.lastKey = key;
      this.grid.replaceChildren();
      const step = Math.max(1, Math.ceil((dMax - dMin) / 5));
      for (let d = dMin; d <= dMax; d += step) {
        const yy = y(Math.pow(10, d));
        this.grid.append(svg('line', { x1: PAD_L, x2: W - PAD_R, y1: yy, y2: yy }));
        this.grid.append(svg('text', { x: PAD_L - 6, y: yy + 4, 'text-anchor': 'end' }, d === 0 ? '1' : `10${superscript(d)}`));
      }
      const ticks = niceTicks(xMax);
      for (const t of ticks) {
        this.grid.append(svg('line', { x1: x(t), x2: x(t), y1: H - PAD_B, y2: H - PAD_B + 4 }));
        this.grid.append(svg('text', { x: x(t), y: H - PAD_B + 16, 'text-anchor': 'middle' }, String(t)));
      }
      this.grid.append(svg('text', { x: W - PAD_R, y: H - 3, 'text-anchor': 'end', class: 'kp-plot-axis' }, 'iteration'));
      this.grid.append(svg('text', { x: 2, y: 11, class: 'kp-plot-axis' }, 'error (m)'));
    }
    const ty = y(tol);
    this.tol.setAttribute('y1', String(ty));
    this.tol.setAttribute('y2', String(ty));
    // one path per curve, kept between updates; at most one point per unit of the plot's width
    // (a long run would otherwise make a string of thousands of points ~10 times a second)
    const shown = series.filter((s) => s.n > 0);
    while (this.paths.length < shown.length) this.paths.push(svg('path', { class: 'kp-plot-line' }));
    const dots = shown.length > 0 && shown.every((s) => s.n <= 60);
    const wanted: SVGElement[] = this.paths.slice(0, shown.length);
    shown.forEach((s, k) => {
      const stride = Math.max(1, Math.ceil(s.n / (W - PAD_L - PAD_R)));
      let d = '';
      for (let i = 0; i < s.n; i += stride) d += `${i === 0 ? 'M' : 'L'}${x(i).toFixed(1)} ${y(s.values[i]).toFixed(1)}`;
      if ((s.n - 1) % stride) d += `L${x(s.n - 1).toFixed(1)} ${y(s.values[s.n - 1]).toFixed(1)}`;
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
      this.legend.replaceChildren(...series.map((s) => h('span', { class: 'kp-plot-key' }, h('i', { class: 'kp-swatch', 'data-color': s.color }), s.name)),
        h('span', { class: 'kp-plot-key' }, h('i', { class: 'kp-swatch kp-swatch-dash' }), `tolerance ${num(tol, 2)} m`));
      this.legend.querySelectorAll<HTMLElement>('.kp-swatch[data-color]').forEach((el) => { el.style.background = el.dataset.color!; });
    }
    const last = series[0];
    setText(this.summary, last && last.n ? `Error after ${last.n - 1} iterations: ${num(last.values[last.n - 1], 3)} m.` : '');
  }
}

function superscript(n: number): string {
  return String(n).replace('-', '⁻').split('').map((ch) => ('⁰¹²³⁴⁵⁶⁷⁸⁹'['0123456789'.indexOf(ch)] ?? ch)).join('');
}

function niceTicks(max: number): number[] {
  const raw = max / 4;
  const p = Math.pow(10, Math.floor(Math.log10(Math.max(1, raw))));
  const step = Math.max(1, [1, 2, 5, 10].map((m) => m * p).find((s) => s >= raw) ?? p);
  const out: number[] = [];
  for (let t = 0; t <= max; t += step) out.push(t);
  return out;
}
