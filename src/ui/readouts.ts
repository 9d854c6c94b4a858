/**
 * The numbers over the scene: iteration, error, status (data-testid "iteration", "error", "status",
 * each holding just its value), what the status does not say (data-testid "status-detail": the
 * live-IK recovery's search, why a run stalled) and the frame time; and, in a race, a caption per
 * lane, placed clear of those badges. They follow every frame (the model's onFrame), so they show what
 * state() returns as soon as a window.playground call returns.
 */
import { labelOf, type PlaygroundModel, type RunStatus } from './model';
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
  private readonly detail: HTMLElement;
  private readonly detailChip: HTMLElement;

  constructor(private readonly c: PlaygroundModel, opts: { frameTime?: boolean } = {}) {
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
    this.detail = h('span', { class: 'kp-readout-value', 'data-testid': 'status-detail' }, '');
    this.detailChip = h('div', { class: 'kp-readout kp-readout-run kp-readout-detail' }, this.detail);
    // a sentence: it may wrap, so its lines get room (set through CSSOM: the page's CSP refuses style attributes)
    this.detailChip.style.lineHeight = '1.3';
    this.detailChip.style.maxWidth = '100%';
    this.detailChip.hidden = true;
    this.el = h('div', { class: 'kp-readouts' },
      h('div', { class: 'kp-readout kp-readout-solver' }, h('span', { class: 'kp-readout-label' }, 'Solver'), this.solver),
      h('div', { class: 'kp-readout kp-readout-run' }, h('span', { class: 'kp-readout-label' }, 'Iteration'), this.iteration),
      h('div', { class: 'kp-readout kp-readout-run' }, h('span', { class: 'kp-readout-label' }, 'Error'), this.error, this.errorHuman, h('span', { class: 'kp-readout-unit' }, 'm')),
      this.orientationChip,
      this.statusChip,
      this.detailChip,
      h('div', { class: 'kp-readout kp-readout-effector' }, h('span', { class: 'kp-readout-label' }, 'Effector'), this.effector, h('span', { class: 'kp-readout-unit' }, 'm')),
      (this.frameChip = opts.frameTime ? h('div', { class: 'kp-readout kp-readout-frame', title: 'Work per frame: solving, drawing' }, h('span', { class: 'kp-readout-label' }, 'Frame'), this.frame, h('span', { class: 'kp-readout-unit' }, 'ms')) : null),
    );
    c.onChange(() => this.update());
    c.onFrame(() => this.update());
    this.update();
  }

  update(): void {
    const t = readoutTexts(this.c);
    setText(this.iteration, t.iteration);
    setText(this.error, t.error);
    setText(this.errorHuman, t.errorHuman);
    this.orientationChip.hidden = t.orientation === null;
    if (t.orientation !== null) setText(this.orientation, t.orientation);
    setText(this.status, t.status);
    this.status.title = STATUS_TEXT[t.status] ?? t.status;
    this.statusChip.dataset.status = t.status;
    setText(this.detail, t.detail);
    this.detailChip.hidden = t.detail === '';
    this.statusChip.classList.toggle('kp-readout-run', t.status === 'fk');
    this.el.dataset.mode = this.c.mode;
    if (t.effector !== null) setText(this.effector, t.effector);
    setText(this.frame, t.frame ?? '–');
    if (this.frameChip) this.frameChip.hidden = t.frame === null;
    setText(this.solver, t.solver);
  }
}

/** What the readouts read from the model. */
export type ReadoutsModel = Pick<PlaygroundModel, 'mode' | 'main' | 'iteration' | 'error' | 'rotations' | 'orientationError'
  | 'status' | 'statusDetail' | 'skeleton' | 'frameMs' | 'race' | 'solver' | 'variant'>;

/** The readouts' texts (no DOM). null: `orientation` and `frame` hide their badge, `effector` keeps the last one (FK only). */
export interface ReadoutTexts {
  /** the iteration, and in step-through the CCD joint updates shown into the next sweep ('3+2') */
  iteration: string;
  /** the error in metres: exact (data-testid "error") and for the eye */
  error: string;
  errorHuman: string;
  /** pose goals: the orientation error in degrees */
  orientation: string | null;
  status: RunStatus;
  detail: string;
  effector: string | null;
  /** the work per frame, ms, once measured */
  frame: string | null;
  solver: string;
}

export function readoutTexts(c: ReadoutsModel): ReadoutTexts {
  const sub = c.mode === 'step' && c.main?.sub ? `+${c.main.sub}` : '';
  const iteration = `${c.iteration()}${sub}`;
  const e = c.error();
  const sk = c.skeleton;
  return {
    iteration,
    error: plain(e, 6),
    errorHuman: num(e, 3),
    orientation: c.rotations ? `${fixed((c.orientationError() * 180) / Math.PI, 1)}°` : null,
    status: c.status(),
    detail: c.statusDetail(),
    effector: sk && c.mode === 'fk' ? `(${fixed(sk.effectorFrame[12], 2)}, ${fixed(sk.effectorFrame[13], 2)}, ${fixed(sk.effectorFrame[14], 2)})` : null,
    frame: c.frameMs ? c.frameMs.toFixed(1) : null,
    solver: c.mode === 'fk' ? 'FK' : c.race ? `Race ×${c.race.length}` : SOLVER_INFO[c.solver].iterative ? `${labelOf(c.solver)} · ${c.variant}` : labelOf(c.solver),
  };
}

/**
 * Lane captions for a race: solver (with its variant when two lanes run the same solver), iteration,
 * error, status over each lane, at the lane's top left, moved down below any badge over the scene
 * (the readouts, the view buttons) that would cover it, at any size or theme.
 */
export class LaneCaptions {
  readonly el: HTMLElement;
  private items: { root: HTMLElement; name: HTMLElement; value: HTMLElement }[] = [];

  constructor(private readonly c: PlaygroundModel) {
    this.el = h('div', { class: 'kp-lane-captions', 'aria-hidden': 'true' });
    c.onChange(() => this.update());
    c.onFrame(() => this.update());
  }

  update(): void {
    const c = this.c, vp = c.viewport;
    const n = c.race && vp ? c.lanes.length : 0;
    while (this.items.length < n) {
      const name = h('strong'), value = h('span');
      const root = h('div', { class: 'kp-lane-caption' }, name, value);
      root.style.marginTop = '0';
      this.items.push({ root, name, value });
      this.el.append(root);
    }
    while (this.items.length > n) this.items.pop()!.root.remove();
    if (!n || !vp) return;
    const rects = vp.laneRects();
    this.items.forEach((it, i) => {
      const r = rects[i];
      it.root.style.left = `${r.x + 8}px`;
      it.root.style.maxWidth = `${Math.max(80, r.width - 16)}px`;
      setText(it.name, c.laneLabel(i));
      setText(it.value, ` · it ${c.iteration(i)} · ${num(c.error(i), 2)} m · ${c.status(i)}`);
      it.root.dataset.status = c.status(i);
    });
    this.place(rects);
  }

  /** Each caption's top: the lane's top, or below the lowest badge it would overlap. */
  private place(rects: readonly { x: number; y: number; width: number; height: number }[]): void {
    const scene = this.el.parentElement;
    const origin = this.el.getBoundingClientRect();
    const badges: DOMRect[] = [];
    if (scene) {
      for (const b of scene.querySelectorAll<HTMLElement>('.kp-hud .kp-readout, .kp-view-tools')) {
        const box = b.getBoundingClientRect();
        if (box.width > 0 && box.height > 0) badges.push(box);
      }
    }
    this.items.forEach((it, i) => {
      const r = rects[i];
      const width = it.root.getBoundingClientRect().width || r.width - 16;
      const height = it.root.getBoundingClientRect().height || 24;
      const left = origin.left + r.x + 8, right = left + width;
      let top = origin.top + r.y + 8;
      // push it down past every badge it overlaps (badges lie in rows: a few passes settle it)
      for (let pass = 0; pass < 4; pass++) {
        let moved = false;
        for (const b of badges) {
          if (b.right <= left || b.left >= right || b.bottom <= top || b.top >= top + height) continue;
          top = b.bottom + 6;
          moved = true;
        }
        if (!moved) break;
      }
      it.root.style.top = `${top - origin.top}px`;
    });
  }
}
