/**
 * The joint values table: each variable's value (degrees or metres), its limits, a lock (the lecture's
 * "restricting DoF"), and in FK mode a slider. Long chains show the first rows and a "Show all" button.
 */
import type { PlaygroundModel } from './model';
import { h, setText, uid } from './dom';
import { fixed } from './format';

const FIRST_ROWS = 40;

interface Row { tr: HTMLTableRowElement; value: HTMLElement; slider: HTMLInputElement; lock: HTMLInputElement; v: number }

export class JointsPanel {
  readonly el: HTMLElement;
  private readonly body: HTMLTableSectionElement;
  private readonly more: HTMLButtonElement;
  private rows: Row[] = [];
  private builtFor: unknown = null;
  private showAll = false;

  constructor(private readonly c: PlaygroundModel, private readonly opts: { sliders?: boolean; locks?: boolean } = { sliders: true, locks: true }) {
    this.body = h('tbody');
    this.more = h('button', { type: 'button', class: 'kp-btn kp-btn-small', hidden: true, onclick: () => { this.showAll = true; this.builtFor = null; this.update(); } });
    this.el = h('div', { class: 'kp-joints' },
      h('div', { class: 'kp-table-wrap' }, h('table', { class: 'kp-table' },
        h('caption', { class: 'kp-sr-only' }, 'Joint variables'),
        h('thead', {}, h('tr', {}, h('th', { scope: 'col' }, 'Variable'), h('th', { scope: 'col' }, 'Value'), h('th', { scope: 'col' }, 'Limits'), opts.locks !== false ? h('th', { scope: 'col' }, 'Lock') : null)),
        this.body)),
      this.more);
    c.onChange(() => this.update());
    this.update();
  }

  private build(): void {
    const c = this.c, sk = c.skeleton!;
    this.builtFor = sk;
    const count = this.showAll ? sk.dof : Math.min(sk.dof, FIRST_ROWS);
    this.rows = [];
    const trs: HTMLTableRowElement[] = [];
    for (let v = 0; v < count; v++) {
      const angle = sk.variableUnit[v] === 0;
      const lo = sk.lower[v], hi = sk.upper[v];
      const sMin = Number.isFinite(lo) ? lo : angle ? -Math.PI : -1;
      const sMax = Number.isFinite(hi) ? hi : angle ? Math.PI : 1;
      const id = uid('q');
      const name = sk.variableNames[v];
      const value = h('output', { class: 'kp-num', for: id });
      const slider = h('input', {
        id, type: 'range', class: 'kp-slider', min: angle ? (sMin * 180) / Math.PI : sMin, max: angle ? (sMax * 180) / Math.PI : sMax, step: angle ? 0.5 : 0.001,
        'aria-label': `${name} (${angle ? 'degrees' : 'metres'})`,
        oninput: () => c.setJoint(v, angle ? (Number(slider.value) * Math.PI) / 180 : Number(slider.value)),
      });
      const lock = h('input', { type: 'checkbox', 'aria-label': `Lock ${name}`, onchange: () => c.setLocked(v, lock.checked) });
      const limits = Number.isFinite(lo) || Number.isFinite(hi) ? `${angle ? fixed((lo * 180) / Math.PI, 0) : fixed(lo, 2)} … ${angle ? fixed((hi * 180) / Math.PI, 0) + '°' : fixed(hi, 2) + ' m'}` : 'none';
      const tr = h('tr', {}, h('th', { scope: 'row' }, name), h('td', { class: 'kp-joint-value' }, slider, value), h('td', { class: 'kp-joint-limits' }, limits),
        this.opts.locks !== false ? h('td', {}, lock) : null);
      this.rows.push({ tr, value, slider, lock, v });
      trs.push(tr);
    }
    this.body.replaceChildren(...trs);
    this.more.hidden = count >= sk.dof;
    setText(this.more, `Show all ${sk.dof} variables`);
  }

  update(): void {
    const c = this.c, sk = c.skeleton;
    if (!sk) return;
    if (this.builtFor !== sk) this.build();
    const fk = c.mode === 'fk' && this.opts.sliders !== false;
    for (const r of this.rows) {
      const angle = sk.variableUnit[r.v] === 0;
      const x = sk.q[r.v];
      setText(r.value, angle ? `${fixed((x * 180) / Math.PI, 1)}°` : `${fixed(x, 3)} m`);
      r.slider.hidden = !fk;
      if (fk && document.activeElement !== r.slider) r.slider.value = String(angle ? (x * 180) / Math.PI : x);
      r.lock.checked = c.locked[r.v] === 1;
      r.tr.classList.toggle('kp-locked', r.lock.checked);
      const atLimit = x <= sk.lower[r.v] + 1e-9 || x >= sk.upper[r.v] - 1e-9;
      r.tr.classList.toggle('kp-at-limit', atLimit);
    }
  }
}
