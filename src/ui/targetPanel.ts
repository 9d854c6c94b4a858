/**
 * The target(s) as numbers: x, y, z per target (metres), and for pose goals roll, pitch, yaw
 * (degrees). Typing moves the target like a drag does; bad input gets its message under the field.
 */
import type { PlaygroundModel } from './model';
import { h, setText, uid } from './dom';
import { parseNumber } from './urlState';

export class TargetPanel {
  readonly el: HTMLElement;
  private readonly select: HTMLSelectElement;
  private readonly pos: HTMLInputElement[];
  private readonly rot: HTMLInputElement[];
  private readonly pose: HTMLInputElement;
  private readonly rotRow: HTMLElement;
  private readonly error: HTMLElement;
  private readonly selectRow: HTMLElement;
  private builtFor: unknown = null;

  constructor(private readonly c: PlaygroundModel) {
    const errId = uid('target-err');
    this.error = h('p', { id: errId, class: 'kp-field-error', role: 'alert' });
    const selId = uid('target');
    this.select = h('select', { id: selId, class: 'kp-select', onchange: () => { if (c.viewport) c.viewport.selected = Number(this.select.value); c.changed(); } });
    this.selectRow = h('div', { class: 'kp-param' }, h('label', { for: selId, class: 'kp-field-label' }, 'Effector'), this.select);
    const mk = (label: string, unit: string) => {
      const id = uid('t');
      const input = h('input', { id, type: 'text', inputmode: 'decimal', class: 'kp-input kp-input-short', autocomplete: 'off', 'aria-describedby': errId });
      input.addEventListener('change', () => this.commit());
      input.addEventListener('keydown', (e) => { if ((e as KeyboardEvent).key === 'Enter') this.commit(); });
      return { input, node: h('label', { for: id, class: 'kp-coord' }, h('span', { class: 'kp-field-label' }, `${label} (${unit})`), input) };
    };
    const p = ['x', 'y', 'z'].map((a) => mk(a, 'm'));
    const r = ['roll', 'pitch', 'yaw'].map((a) => mk(a, '°'));
    this.pos = p.map((x) => x.input);
    this.rot = r.map((x) => x.input);
    this.pose = h('input', { type: 'checkbox', onchange: () => c.setPoseGoals(this.pose.checked) });
    this.rotRow = h('div', { class: 'kp-coords' }, ...r.map((x) => x.node));
    this.el = h('div', { class: 'kp-target' },
      this.selectRow,
      h('div', { class: 'kp-coords' }, ...p.map((x) => x.node)),
      h('label', { class: 'kp-check' }, this.pose, h('span', {}, 'Pose goal (position and orientation)')),
      this.rotRow,
      this.error,
      h('p', { class: 'kp-help' }, 'Drag the red target in the scene, or Tab to the scene and use the arrow keys (Shift+↑/↓ for height).'));
    c.onChange(() => this.update());
    this.update();
  }

  private get goal(): number { return Math.min(this.c.viewport?.selected ?? Number(this.select.value) ?? 0, this.c.goalCount - 1); }

  private commit(): void {
    const vals = this.pos.map((i) => parseNumber(i.value));
    const bad = vals.findIndex((v) => v === null);
    if (bad >= 0) return this.fail(`${'xyz'[bad]} must be a number; got ${JSON.stringify(this.pos[bad].value.slice(0, 20))}. The target was not moved.`, this.pos[bad]);
    const k = this.goal;
    if (!this.c.setTarget(k, vals as number[])) return this.fail('The target must be within range (see the message over the scene). It was not moved.', this.pos[0]);
    if (this.c.rotations) {
      const rv = this.rot.map((i) => parseNumber(i.value));
      const rb = rv.findIndex((v) => v === null);
      if (rb >= 0) return this.fail(`${['roll', 'pitch', 'yaw'][rb]} must be a number (degrees).`, this.rot[rb]);
      this.c.setTargetRotation(k, (rv as number[]).map((d) => (d * Math.PI) / 180));
    }
    for (const i of [...this.pos, ...this.rot]) i.removeAttribute('aria-invalid');
    setText(this.error, '');
  }

  private fail(msg: string, input: HTMLInputElement): void {
    input.setAttribute('aria-invalid', 'true');
    setText(this.error, msg);
  }

  update(): void {
    const c = this.c, sk = c.skeleton;
    if (!sk) return;
    if (this.builtFor !== sk) {
      this.builtFor = sk;
      this.select.replaceChildren(...Array.from({ length: c.goalCount }, (_, k) => h('option', { value: k, text: sk.effectorNames[k] ?? `target ${k + 1}` })));
    }
    this.selectRow.hidden = c.goalCount < 2;
    const k = this.goal;
    if (this.select.value !== String(k)) this.select.value = String(k);
    const active = document.activeElement;
    this.pos.forEach((i, a) => { if (i !== active && !i.getAttribute('aria-invalid')) i.value = String(Number(c.targets[3 * k + a].toFixed(4))); });
    this.pose.checked = c.rotations !== null;
    this.pose.disabled = c.solver === 'analytic';
    this.rotRow.hidden = c.rotations === null;
    this.rot.forEach((i, a) => { if (i !== active && !i.getAttribute('aria-invalid')) i.value = String(Number(((c.rpy[3 * k + a] * 180) / Math.PI).toFixed(2))); });
    for (const i of [...this.pos, ...this.rot]) i.disabled = c.mode === 'fk';
  }
}
