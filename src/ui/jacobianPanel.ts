/**
 * The Jacobian as a live matrix with numbers (the step's J, or J at the pose shown), the error e,
 * Δθ as a bar per joint variable, and the singular values as bars with the manipulability
 * w = Πσᵢ (it falls to 0 at a singularity, where the ellipsoid in the scene collapses).
 */
import type { PlaygroundModel } from './model';
import { manipulability } from '../core/math/linalg';
import { h, setText } from './dom';
import { fixed, num } from './format';
import { css, PALETTES } from '../view/palette';

const MAX_COLS = 10;
const MAX_BARS = 24;

export class JacobianPanel {
  readonly el: HTMLElement;
  private readonly caption: HTMLElement;
  private readonly table: HTMLTableElement;
  private readonly bars: HTMLElement;
  private readonly sigma: HTMLElement;
  private readonly manip: HTMLElement;
  private lastKey = '';
  private watching = false;

  constructor(private readonly c: PlaygroundModel, private readonly parts: { matrix: boolean; sigma: boolean } = { matrix: true, sigma: true }) {
    this.caption = h('p', { class: 'kp-note' });
    this.table = h('table', { class: 'kp-matrix' });
    this.bars = h('div', { class: 'kp-bars', 'aria-label': 'Δθ per joint variable' });
    this.sigma = h('div', { class: 'kp-bars kp-bars-sigma', 'aria-label': 'Singular values of J' });
    this.manip = h('p', { class: 'kp-note' });
    this.el = h('div', { class: 'kp-jacobian' },
      parts.matrix ? this.caption : null,
      parts.matrix ? h('div', { class: 'kp-matrix-wrap', tabindex: 0, role: 'region', 'aria-label': 'Jacobian matrix' }, this.table) : null,
      parts.matrix ? h('h3', { class: 'kp-subhead' }, 'Δθ per joint') : null,
      parts.matrix ? this.bars : null,
      parts.sigma ? h('h3', { class: 'kp-subhead' }, 'Singular values σ of J') : null,
      parts.sigma ? this.sigma : null,
      parts.sigma ? this.manip : null,
    );
    c.onChange(() => this.update());
    this.update();
  }

  update(): void {
    const c = this.c, sk = c.skeleton;
    if (!sk) return;
    // a closed panel is not kept up to date (a table and bars per update); it catches up as it opens
    const panel = this.el.closest('details');
    if (panel && !panel.open) {
      if (!this.watching) { this.watching = true; panel.addEventListener('toggle', () => { if (panel.open) this.update(); }); }
      return;
    }
    const key = `${c.mode}|${c.solver}|${c.iteration()}|${c.main?.sub}|${sk.effectorFrame[12]}|${sk.effectorFrame[13]}|${c.targets[0]}|${c.targets[1]}|${c.theme}`;
    if (key === this.lastKey) return;
    this.lastKey = key;
    const trace = c.trace();
    const pose = c.poseJacobian();
    let J: Float64Array, m: number, n: number, e: Float64Array | null = null, dq: Float64Array | null = null, sigma: ArrayLike<number> | null = null, w: number | undefined;
    if (trace?.jacobian) {
      ({ J, m, n, e, dq } = trace.jacobian);
      sigma = trace.jacobian.singularValues ?? null;
      w = trace.jacobian.manipulability;
      setText(this.caption, `J (${m}×${n}), e and Δθ of iteration ${c.iteration()} — J was computed at the pose before the step.`);
    } else {
      if (!pose) return;
      J = pose.J; m = 3; n = pose.n;
      setText(this.caption, `J (3×${n}) at the pose shown: column i is ∂p/∂θᵢ = aᵢ × (p − oᵢ) for a hinge, aᵢ for a slide.`);
    }
    if (!sigma && pose) sigma = pose.sigma.subarray(0, Math.min(3, n));
    // a planar chain's z row is zero, so its third σ is 0 by construction: show the plane's two
    // (then the plane's 2×n Jacobian is what w measures)
    let rows = m;
    if (sigma && c.planar && m === 3) { sigma = Array.from(sigma).slice(0, 2); w = undefined; rows = 2; }
    if (this.parts.matrix) this.matrix(J, m, n, e);
    if (this.parts.matrix) this.deltaBars(dq, n);
    if (this.parts.sigma) this.sigmaBars(sigma, w ?? (sigma ? manipulability(sigma, rows, n) : undefined));
  }

  private matrix(J: Float64Array, m: number, n: number, e: Float64Array | null): void {
    const sk = this.c.skeleton!;
    const rowNames = ['x', 'y', 'z', 'ωx', 'ωy', 'ωz'];
    const cols = Math.min(n, MAX_COLS);
    const pal = PALETTES[this.c.theme];
    const head = h('tr', {}, h('th', { scope: 'col' }, h('span', { class: 'kp-sr-only' }, 'row')),
      ...Array.from({ length: cols }, (_, c) => {
        const th = h('th', { scope: 'col' }, sk.variableNames[c] ?? `θ${c + 1}`);
        // the column's arrow colour as an underline (coloured text would be too faint to read)
        if (n <= 64) th.style.boxShadow = `inset 0 -3px 0 ${css(pal.columns[c % pal.columns.length])}`;
        return th;
      }),
      n > cols ? h('th', { scope: 'col' }, `+${n - cols}`) : null,
      e ? h('th', { scope: 'col', class: 'kp-matrix-e' }, 'e') : null);
    const rows: HTMLTableRowElement[] = [];
    const mr = Math.min(m, 12);
    for (let r = 0; r < mr; r++) {
      rows.push(h('tr', {}, h('th', { scope: 'row' }, m > 6 ? `${Math.floor(r / 6) + 1}.${rowNames[r % 6]}` : rowNames[r] ?? String(r)),
        ...Array.from({ length: cols }, (_, c) => h('td', {}, fixed(J[r * n + c], 3))),
        n > cols ? h('td', { class: 'kp-matrix-more' }, '…') : null,
        e ? h('td', { class: 'kp-matrix-e' }, fixed(e[r], 3)) : null));
    }
    if (m > mr) rows.push(h('tr', {}, h('td', { colspan: cols + 2 }, `… ${m - mr} more rows`)));
    this.table.replaceChildren(h('caption', { class: 'kp-sr-only' }, `Jacobian, ${m} rows by ${n} columns`), h('thead', {}, head), h('tbody', {}, ...rows));
  }

  private deltaBars(dq: Float64Array | null, n: number): void {
    const sk = this.c.skeleton!;
    if (!dq) { this.bars.removeAttribute('role'); this.bars.replaceChildren(h('p', { class: 'kp-note' }, 'Take a step to see Δθ.')); return; }
    this.bars.setAttribute('role', 'list');
    const k = Math.min(n, MAX_BARS);
    let max = 1e-12;
    for (let i = 0; i < n; i++) max = Math.max(max, Math.abs(dq[i]));
    const items: HTMLElement[] = [];
    for (let i = 0; i < k; i++) {
      const unitAngle = sk.variableUnit[i] === 0;
      const val = unitAngle ? `${fixed((dq[i] * 180) / Math.PI, 2)}°` : `${fixed(dq[i], 4)} m`;
      const bar = h('span', { class: `kp-bar-fill ${dq[i] < 0 ? 'kp-neg' : ''}` });
      bar.style.width = `${(50 * Math.abs(dq[i])) / max}%`;
      items.push(h('div', { class: 'kp-bar', role: 'listitem' }, h('span', { class: 'kp-bar-label' }, sk.variableNames[i] ?? String(i)), h('span', { class: 'kp-bar-track kp-bar-centered' }, bar), h('span', { class: 'kp-bar-value' }, val)));
    }
    if (n > k) items.push(h('p', { class: 'kp-note', role: 'listitem' }, `… and ${n - k} more.`));
    this.bars.replaceChildren(...items);
  }

  private sigmaBars(sigma: ArrayLike<number> | null, w: number | undefined): void {
    if (!sigma || sigma.length === 0) { this.sigma.removeAttribute('role'); this.sigma.replaceChildren(); setText(this.manip, ''); return; }
    this.sigma.setAttribute('role', 'list');
    let max = 1e-12;
    for (let i = 0; i < sigma.length; i++) max = Math.max(max, sigma[i]);
    const items: HTMLElement[] = [];
    for (let i = 0; i < Math.min(sigma.length, 6); i++) {
      const bar = h('span', { class: 'kp-bar-fill kp-sigma' });
      bar.style.width = `${(100 * sigma[i]) / max}%`;
      items.push(h('div', { class: 'kp-bar', role: 'listitem' }, h('span', { class: 'kp-bar-label' }, `σ${'₁₂₃₄₅₆'[i]}`), h('span', { class: 'kp-bar-track' }, bar), h('span', { class: 'kp-bar-value' }, num(sigma[i], 3))));
    }
    this.sigma.replaceChildren(...items);
    // w from the trace, or the core's manipulability of J at the pose shown (core/math/linalg.ts: Π σᵢ, 0 when m > n)
    const ww = w ?? 0;
    const min = sigma[sigma.length - 1];
    setText(this.manip, `w = Πσᵢ = ${num(ww, 3)}${this.c.planar ? ' (in the plane of motion)' : ''}; condition σmax/σmin = ${min > 1e-12 ? num(max / min, 3) : '∞'}${ww < 1e-6 ? ' — singular: some direction cannot be reached' : ''}.`);
  }
}
