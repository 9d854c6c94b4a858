/**
 * The iteration's trace as a table: for CCD one row per joint update (joint, the turn the plain rule
 * asked for, the turn applied, and what clamped it); for the other solvers the step's scalars.
 */
import type { PlaygroundModel } from './model';
import { h } from './dom';
import { deg, fixed, num } from './format';

export class TracePanel {
  readonly el: HTMLElement;
  private lastKey = '';

  constructor(private readonly c: PlaygroundModel) {
    this.el = h('div', { class: 'kp-trace' });
    c.onChange(() => this.update());
    this.update();
  }

  update(): void {
    const c = this.c, sk = c.skeleton;
    if (!sk) return;
    const key = `${c.mode}|${c.solver}|${c.iteration()}|${c.main?.sub}|${c.mode === 'ik' ? c.main?.liveIterations : ''}`;
    if (key === this.lastKey) return;
    this.lastKey = key;
    const t = c.trace();
    if (!t) { this.el.replaceChildren(h('p', { class: 'kp-note' }, c.mode === 'fk' ? 'No iterations in FK mode.' : 'Take a step to see its trace.')); return; }
    const rows: HTMLElement[] = [];
    if (t.substeps) {
      const show = t.substeps.slice(0, 60);
      const body = show.map((s, i) => {
        const slide = sk.jointTypes[s.joint] === 'prismatic';
        const f = (x: number) => (slide ? `${fixed(x, 3)} m` : deg(x));
        const flags = [s.clampedByDamping ? 'damping' : '', s.clampedByLimit ? 'limit' : '', (s as { clampedByObstacle?: boolean }).clampedByObstacle ? 'obstacle' : ''].filter(Boolean).join(', ');
        return h('tr', { class: i === show.length - 1 ? 'kp-current' : '' }, h('td', {}, String(i + 1)), h('th', { scope: 'row' }, sk.jointNames[s.joint] ?? String(s.joint)), h('td', {}, f(s.desired)), h('td', {}, f(s.angle)), h('td', { class: flags ? 'kp-clamp' : '' }, flags || '—'));
      });
      rows.push(h('div', { class: 'kp-table-wrap' }, h('table', { class: 'kp-table' },
        h('caption', { class: 'kp-sr-only' }, 'CCD joint updates of this iteration'),
        h('thead', {}, h('tr', {}, h('th', { scope: 'col' }, '#'), h('th', { scope: 'col' }, 'Joint'), h('th', { scope: 'col' }, 'Wanted'), h('th', { scope: 'col' }, 'Turned'), h('th', { scope: 'col' }, 'Clamped by'))),
        h('tbody', {}, ...body))));
      if (t.substeps.length > show.length) rows.push(h('p', { class: 'kp-note' }, `… ${t.substeps.length - show.length} more updates.`));
    } else {
      const dl = h('dl', { class: 'kp-dl' });
      const add = (k: string, v: string) => dl.append(h('dt', {}, k), h('dd', {}, v));
      add('solver', t.solver);
      if (t.jacobian) {
        add('J', `${t.jacobian.m} × ${t.jacobian.n}`);
        if (t.jacobian.alpha !== undefined) add('α', num(t.jacobian.alpha, 4));
        if (t.jacobian.lambda !== undefined) add('λ', num(t.jacobian.lambda, 4));
        let big = 0;
        for (let i = 0; i < t.jacobian.dq.length; i++) big = Math.max(big, Math.abs(t.jacobian.dq[i]));
        add('largest |Δθ|', deg(big, 2));
        if (t.jacobian.manipulability !== undefined) add('manipulability', num(t.jacobian.manipulability, 3));
      }
      if (t.fabrik) add('points', String(t.fabrik.forward.length / 3));
      rows.push(dl);
    }
    rows.push(h('p', { class: 'kp-note' }, `error ${num(t.errorBefore, 3)} m → ${num(t.errorAfter, 3)} m`));
    this.el.replaceChildren(...rows);
  }
}
