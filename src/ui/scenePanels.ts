/**
 * Small panels: what the scene shows (axes, Jacobian arrows, ellipsoid, trail, obstacles, the view)
 * and the race set-up. Both start closed, so the playground loads them after its first frame
 * (../app/lazy.ts); the keyboard help dialog is in ./help.ts.
 */
import type { PlaygroundModel, RaceEntry } from './model';
import { SOLVER_LABELS } from '../core/ik/registry';
import { SOLVER_NAMES, type SolverName } from '../core/ik/types';
import { h, setText, uid } from './dom';
import { parseNumber } from './urlState';

export class SceneOptions {
  readonly el: HTMLElement;
  private readonly boxes: Record<string, HTMLInputElement> = {};
  private readonly topBtn: HTMLButtonElement;
  private readonly obstacleFields: HTMLElement;
  private readonly obstacleError: HTMLElement;
  private obstacleInputs: HTMLInputElement[][] = [];

  constructor(private readonly c: PlaygroundModel) {
    const errId = uid('obstacle-err');
    this.obstacleError = h('p', { id: errId, class: 'kp-field-error', role: 'alert' });
    this.obstacleFields = h('div', { class: 'kp-obstacles' });
    const box = (key: string, label: string, on: (v: boolean) => void) => {
      const input = h('input', { type: 'checkbox', onchange: () => on(input.checked) });
      this.boxes[key] = input;
      return h('label', { class: 'kp-check' }, input, h('span', {}, label));
    };
    this.topBtn = h('button', { type: 'button', class: 'kp-btn kp-btn-small', onclick: () => { c.viewport?.setView(c.viewport.view === 'top' ? '3d' : 'top'); this.update(); c.changed(); } });
    this.el = h('div', { class: 'kp-scene-options' },
      box('overlays', 'Explain the step (CCD vectors and arc, FABRIK passes)', (v) => c.setShow({ overlays: v })),
      box('columns', 'Jacobian columns aᵢ × qᵢ at the effector', (v) => c.setShow({ columns: v })),
      box('ellipsoid', 'Manipulability ellipsoid', (v) => c.setShow({ ellipsoid: v })),
      box('trail', 'Effector trail', (v) => c.setShow({ trail: v })),
      box('axes', 'Joint axes', (v) => c.setShow({ axes: v })),
      box('obstacles', 'Obstacle (a sphere the solvers avoid; drag it in the scene)', (v) => c.setObstacles(v)),
      this.obstacleFields, this.obstacleError,
      h('div', { class: 'kp-editor-actions' }, this.topBtn,
        h('button', { type: 'button', class: 'kp-btn kp-btn-small', onclick: () => { c.frameCamera(); this.update(); } }, h('span', { class: 'kp-btn-label' }, 'Reset view'))),
      h('p', { class: 'kp-help' }, 'Drag to orbit, right-drag or two fingers to pan, wheel or pinch to zoom.'));
    c.onChange(() => this.update());
    this.update();
  }

  update(): void {
    const c = this.c;
    for (const k of ['overlays', 'columns', 'ellipsoid', 'trail', 'axes'] as const) this.boxes[k].checked = c.show[k];
    this.boxes.obstacles.checked = c.obstaclesOn;
    setText(this.topBtn, c.viewport?.view === 'top' ? '3D view' : 'Top view (2D)');
    this.updateObstacles();
  }

  /** x, y, z and radius of each obstacle (metres); typing moves it like a drag does. */
  private updateObstacles(): void {
    const c = this.c, obs = c.obstacles;
    if (this.obstacleInputs.length !== obs.length) {
      this.obstacleInputs = obs.map((_, k) => ['x', 'y', 'z', 'radius'].map((a) => {
        const input = h('input', { type: 'text', inputmode: 'decimal', class: 'kp-input kp-input-short', autocomplete: 'off', 'aria-label': `Obstacle ${obs.length > 1 ? `${k + 1} ` : ''}${a} (m)`, 'aria-describedby': this.obstacleError.id });
        input.addEventListener('change', () => this.commitObstacle(k));
        input.addEventListener('keydown', (e) => { if ((e as KeyboardEvent).key === 'Enter') this.commitObstacle(k); });
        return input;
      }));
      this.obstacleFields.replaceChildren(...this.obstacleInputs.map((row) => h('div', { class: 'kp-coords' },
        ...row.map((input, a) => h('label', { class: 'kp-coord' }, h('span', { class: 'kp-field-label', 'aria-hidden': 'true' }, `${['x', 'y', 'z', 'r'][a]} (m)`), input)))));
    }
    const active = document.activeElement;
    obs.forEach((o, k) => this.obstacleInputs[k].forEach((input, a) => {
      if (input !== active && !input.getAttribute('aria-invalid')) input.value = String(Number((a < 3 ? o.center[a] : o.radius).toFixed(4)));
    }));
    this.obstacleFields.hidden = obs.length === 0;
  }

  private commitObstacle(k: number): void {
    const inputs = this.obstacleInputs[k];
    if (!inputs) return;
    const v = inputs.map((i) => parseNumber(i.value));
    const at = v.findIndex((x, a) => x === null || (a === 3 && x <= 0));
    for (const i of inputs) i.removeAttribute('aria-invalid');
    if (at >= 0) {
      inputs[at].setAttribute('aria-invalid', 'true');
      setText(this.obstacleError, at === 3 ? 'The radius must be a positive number of metres; the obstacle was not changed.' : `${'xyz'[at]} must be a number (metres); the obstacle was not moved.`);
      return;
    }
    if (!this.c.setObstacle(k, [v[0]!, v[1]!, v[2]!], v[3]!)) { inputs[0].setAttribute('aria-invalid', 'true'); setText(this.obstacleError, 'The obstacle was not changed (see the message over the scene).'); return; }
    setText(this.obstacleError, '');
  }
}

export class RacePanel {
  readonly el: HTMLElement;
  private readonly boxes = new Map<SolverName, HTMLInputElement>();
  private readonly button: HTMLButtonElement;
  private readonly note: HTMLElement;
  /** each solver twice: its lecture variant against its enhanced one */
  private readonly both: HTMLInputElement;

  constructor(private readonly c: PlaygroundModel) {
    this.button = h('button', { type: 'button', class: 'kp-btn kp-btn-small kp-btn-primary', onclick: () => this.toggle() });
    this.note = h('p', { class: 'kp-help' });
    this.both = h('input', { type: 'checkbox', onchange: () => this.update() });
    this.el = h('div', { class: 'kp-race' },
      h('fieldset', { class: 'kp-fieldset' }, h('legend', { class: 'kp-field-label' }, 'Solvers (two to four)'),
        ...SOLVER_NAMES.map((s) => {
          const input = h('input', { type: 'checkbox', value: s, onchange: () => this.update() });
          this.boxes.set(s, input);
          return h('label', { class: 'kp-check' }, input, h('span', {}, SOLVER_LABELS[s]));
        })),
      h('label', { class: 'kp-check' }, this.both, h('span', {}, 'Lecture against enhanced: each solver twice, once in each variant (one or two solvers)')),
      h('div', { class: 'kp-editor-actions' }, this.button), this.note);
    for (const s of ['ccd', 'jacobian-transpose', 'dls', 'fabrik'] as SolverName[]) this.boxes.get(s)!.checked = true;
    c.onChange(() => this.update());
    this.update();
  }

  private chosen(): SolverName[] { return SOLVER_NAMES.filter((s) => this.boxes.get(s)!.checked && !this.boxes.get(s)!.disabled); }

  /** The race's entries: the solvers chosen (each running the page's variant), or each twice, 'ccd:lecture' and 'ccd:enhanced'. */
  private entries(): RaceEntry[] {
    const chosen = this.chosen().filter((s) => !this.both.checked || s !== 'analytic');
    return this.both.checked ? chosen.flatMap((s) => [`${s}:lecture`, `${s}:enhanced`] as RaceEntry[]) : chosen;
  }

  private toggle(): void {
    if (this.c.race) this.c.setRace(null);
    else this.c.setRace(this.entries());
  }

  update(): void {
    const c = this.c;
    const analyticOk = c.analyticOk;
    const a = this.boxes.get('analytic')!;
    a.disabled = !analyticOk;
    if (!analyticOk) a.checked = false;
    const n = this.entries().length;
    setText(this.button, c.race ? 'End the race' : `Race ${n} ${this.both.checked ? 'lanes' : 'solvers'}`);
    this.button.disabled = !c.race && (n < 2 || n > 4);
    setText(this.note, c.race ? 'Each lane starts from the same pose; Step, Play and dragging the target drive them all.'
      : n > 4 ? (this.both.checked ? 'At most four lanes: choose one or two solvers.' : 'At most four solvers.')
        : 'The lanes share the chain, the target and the camera; the plot shows every error curve.');
  }
}
