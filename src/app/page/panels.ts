/**
 * The panels beside the scene, each a <details> section. The panels open at the start are built
 * now; those that start closed (and the chain editor and the race set-up among them) wait for the
 * lazy chunk (./lazyPanels.ts): their sections and headings are here from the start, showing
 * "Loading…" until it arrives.
 */
import type { Controller } from '../controller';
import { JACOBIAN_SOLVERS } from '../../core/ik/registry';
import { h, setText } from '../../ui/dom';
import { FormulaPanel } from '../../ui/formula';
import { JointsPanel } from '../../ui/joints';
import { ErrorPlot } from '../../ui/plot';
import { ParamsPanel } from '../../ui/paramsPanel';

/** The sections whose contents come with the lazy chunk. */
export interface WaitingSections {
  jacobian: HTMLDetailsElement;
  target: HTMLDetailsElement;
  trace: HTMLDetailsElement;
  scene: HTMLDetailsElement;
  race: HTMLDetailsElement;
  editor: HTMLDetailsElement;
}

/** One panel: `<details id="panel-ID">` with its heading, and its body (or "Loading…" while it has none). */
function section(id: string, title: string, body: HTMLElement | null, open = true): HTMLDetailsElement {
  return h('details', { class: 'kp-panel', id: `panel-${id}`, open }, h('summary', {}, h('h2', { class: 'kp-panel-title' }, title)), h('div', { class: 'kp-panel-body' }, body ?? h('p', { class: 'kp-help kp-panel-loading' }, 'Loading…')));
}

/** Puts `body` in a section in place of what it shows. */
export function fillSection(d: HTMLElement, body: HTMLElement): void {
  d.querySelector('.kp-panel-body')!.replaceChildren(body);
}

export class Panels {
  /** the panels' column, `<aside aria-label="Panels">` */
  readonly el: HTMLElement;
  readonly waiting: WaitingSections;
  private readonly poseText: HTMLElement;

  constructor(c: Controller) {
    this.waiting = {
      jacobian: section('jacobian', 'Jacobian', null, false),
      target: section('target', 'Target', null, false),
      trace: section('trace', 'Trace', null, false),
      scene: section('scene', 'Scene', null, false),
      race: section('race', 'Race', null, false),
      editor: section('editor', 'Chain editor', null, false),
    };
    const w = this.waiting;
    this.poseText = h('p', { class: 'kp-pose-text' });
    this.el = h('aside', { class: 'kp-panels', 'aria-label': 'Panels' },
      section('formula', 'Update formula', new FormulaPanel(c).el),
      section('params', 'Solver: variant, layers, parameters', new ParamsPanel(c).el),
      section('plot', 'Error per iteration', new ErrorPlot(c).el),
      w.jacobian,
      section('joints', 'Joints', new JointsPanel(c).el),
      w.target,
      w.trace,
      w.scene,
      w.race,
      w.editor,
      section('pose', 'Pose in words', this.poseText, false));
  }

  /**
   * Marks the Jacobian panel relevant in FK and for the Jacobian solvers (reads c.mode, c.solver),
   * and copies the scene's description of the pose into "Pose in words".
   */
  sync(c: Controller, poseDescription: string): void {
    this.waiting.jacobian.dataset.relevant = String(c.mode === 'fk' || JACOBIAN_SOLVERS.includes(c.solver));
    setText(this.poseText, poseDescription);
  }
}
