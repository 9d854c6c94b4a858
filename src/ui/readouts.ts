/**
 * The numbers over the scene: iteration, error, status (data-testid "iteration", "error", "status",
 * each holding just its value) and the frame time; and, in a race, a caption per lane.
 */
import type { Controller } from '../app/controller';
import { labelOf } from '../app/controller';
import { SOLVER_INFO } from '../core/ik/registry';
import { h, setText } from './dom';
import { fixed, num, plain, STATUS_TEXT } from './format';

export class Readouts {
  readonly el: HTMLElement;
  private readonly iteration: HTMLElement;
  private readonly error: HTMLElement;
  private readonly errorHuman: HTMLElement;
  private readonly status: HTMLElement;
  private readonly statusChip: HTMLElement;
  private readonly frame: HTMLElement;
  private readonly frameChip: HTMLElement | null;
  private readonly solver: HTMLElement;
  private readonly effector: HTMLElement;
  private readonly orientation: HTMLElement;
  private readonly orientationChip: HTMLElement;

  constructor(private readonly c: Controller, opts: { frameTime?: boolean } = {}) {
    this.iteration = h('span', { class: 'kp-readout-value', 'data-testid': 'iteration' }, '0');
    this.error = h('span', { class: 'kp-readout-value kp-sr-only', 'data-testid': 'error' }, '0');
    this.errorHuman = h('span', { class: 'kp-readout-value', 'aria-hidden': 'true' }, '0');
    this.status = h('span', { class: 'kp-readout-value', 'data-testid': 'status' }, 'ready');
    this.statusChip = h('div', { class: 'kp-readout kp-status' }, h('span', { class: 'kp-readout-label' }, 'Status'), this.status);
    this.frame = h('span', { class: 'kp-readout-value' }, '–');
    this.solver = h('span', { class: 'kp-readout-value' }, '');
    this.effector = h('span', { class: 'kp-readout-value' }, '');
    this.orientation = h('span', { class: 'kp-readout-value' }, '');
    this.orientationChip = h('div', { class: 'kp-readout kp-readout-run', title: 'Largest orientation error of the pose goals' }, h('span', { class: 'kp-readout-label' }, 'Turn'), this.orientation);
    this.el = h('div', { class: 'kp-readouts' },
      h('div', { class: 'kp-readout kp-readout-solver' }, h('span', { class: 'kp-readout-label' }, 'Solver'), this.solver),
      h('div', { class: 'kp-readout kp-readout-run' }, h('span', { class: 'kp-readout-label' }, 'Iteration'), this.iteration),
      h('div', { class: 'kp-readout kp-readout-run' }, h('span', { class: 'kp-readout-label' }, 'Error'), this.error, this.errorHuman, h('span', { class: 'kp-readout-unit' }, 'm')),
      this.orientationChip,
      this.statusChip,
      h('div', { class: 'kp-readout kp-readout-effector' }, h('span', { class: 'kp-readout-label' }, 'Effector'), this.effector, h('span', { class: 'kp-readout-unit' }, 'm')),
      (this.frameChip = opts.frameTime ? h('div', { class: 'kp-readout kp-readout-frame', title: 'Work per frame: solving, drawing' }, h('span', { class: 'kp-readout-label' }, 'Frame'), this.frame, h('span', { class: 'kp-readout-unit' }, 'ms')) : null),
    );
    c.onChange(() => this.update());
    this.update();
  }

  update(): void {
    const c = this.c;
    const sub = c.mode === 'step' && c.main?.sub ? `+${c.main.sub}` : '';
    setText(this.iteration, `${c.iteration()}${sub}`);
    const e = c.error();
    setText(this.error, plain(e, 6));
    setText(this.errorHuman, num(e, 3));
    this.orientationChip.hidden = !c.rotations;
    if (c.rotations) setText(this.orientation, `${fixed((c.state().orientationError * 180) / Math.PI, 1)}°`);
    const st = c.status();
    setText(this.status, st);
    this.status.title = STATUS_TEXT[st] ?? st;
    this.statusChip.dataset.status = st;
    this.statusChip.classList.toggle('kp-readout-run', st === 'fk');
    this.el.dataset.mode = c.mode;
    const sk = c.skeleton;
    if (sk && c.mode === 'fk') setText(this.effector, `(${fixed(sk.effectorFrame[12], 2)}, ${fixed(sk.effectorFrame[13], 2)}, ${fixed(sk.effectorFrame[14], 2)})`);
    setText(this.frame, c.frameMs ? c.frameMs.toFixed(1) : '–');
    if (this.frameChip) this.frameChip.hidden = !c.frameMs;
    setText(this.solver, c.mode === 'fk' ? 'FK' : c.race ? `Race ×${c.race.length}` : SOLVER_INFO[c.solver].iterative ? `${labelOf(c.solver)} · ${c.variant}` : labelOf(c.solver));
  }
}

/** Lane captions for a race: solver (with its variant when two lanes run the same solver), iteration, error, status over each lane. */
export class LaneCaptions {
  readonly el: HTMLElement;
  private items: { root: HTMLElement; name: HTMLElement; value: HTMLElement }[] = [];

  constructor(private readonly c: Controller) {
    this.el = h('div', { class: 'kp-lane-captions', 'aria-hidden': 'true' });
    c.onChange(() => this.update());
  }

  update(): void {
    const c = this.c, vp = c.viewport;
    const n = c.race && vp ? c.lanes.length : 0;
    while (this.items.length < n) {
      const name = h('strong'), value = h('span');
      const root = h('div', { class: 'kp-lane-caption' }, name, value);
      this.items.push({ root, name, value });
      this.el.append(root);
    }
    while (this.items.length > n) this.items.pop()!.root.remove();
    if (!n || !vp) return;
    const rects = vp.laneRects();
    this.items.forEach((it, i) => {
      const r = rects[i];
      it.root.style.left = `${r.x + 8}px`;
      it.root.style.top = `${r.y + 8}px`;
      it.root.style.maxWidth = `${Math.max(80, r.width - 16)}px`;
      setText(it.name, c.laneLabel(i));
      setText(it.value, ` · it ${c.iteration(i)} · ${num(c.error(i), 2)} m · ${c.status(i)}`);
      it.root.dataset.status = c.status(i);
    });
  }
}
