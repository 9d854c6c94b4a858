/**
 * The page's header: the brand, the chain and solver menus, the mode switch, and the page's
 * actions (Lessons, Copy link, Presenter, Help). The solver menu and the mode switch live here;
 * the chain menu is ./chainMenu.ts, the Copy link button ./links.ts, Presenter ./presenter.ts.
 */
import type { Controller } from '../controller';
import { SOLVER_NAMES, type SolverName } from '../../core/ik/types';
import { SOLVER_LABELS } from '../../core/ik/registry';
import { h, icon, iconButton } from '../../ui/dom';
import { MODES, type Mode } from '../../ui/model';

const MODE_LABELS: Record<Mode, string> = { fk: 'FK', ik: 'Live IK', step: 'Step-through' };

/** The solver menu: every solver; the analytic one only on two-link chains; disabled during a race. */
export class SolverMenu {
  readonly el: HTMLSelectElement;

  constructor(private readonly c: Controller) {
    this.el = h('select', { id: 'solver-select', class: 'kp-select' }, ...SOLVER_NAMES.map((s) => h('option', { value: s, text: SOLVER_LABELS[s] })));
  }

  /** Switches the solver when the student picks one. */
  listen(): void {
    this.el.addEventListener('change', () => this.c.setSolver(this.el.value as SolverName));
  }

  /** Shows the controller's solver (reads c.analyticOk, c.solver, c.race). */
  sync(): void {
    const c = this.c;
    const analyticOk = c.analyticOk;
    const a = this.el.querySelector<HTMLOptionElement>('option[value="analytic"]');
    if (a) { a.disabled = !analyticOk; a.textContent = analyticOk ? SOLVER_LABELS.analytic : `${SOLVER_LABELS.analytic}, two-link chains only`; }
    this.el.value = c.solver;
    this.el.disabled = c.race !== null;
  }
}

/** The mode switch (FK, Live IK, Step-through: radio buttons, keys 1, 2, 3). */
export class ModePicker {
  readonly el: HTMLElement;
  private readonly inputs = new Map<Mode, HTMLInputElement>();

  /** `say` announces the run's state after the student switched the mode. */
  constructor(private readonly c: Controller, say: () => void) {
    this.el = h('div', { class: 'kp-segmented', role: 'radiogroup', 'aria-label': 'Mode' },
      ...MODES.map((m) => {
        const input = h('input', { type: 'radio', name: 'mode', value: m, id: `mode-${m}`, class: 'kp-sr-only', onchange: () => { c.setMode(m); say(); } });
        this.inputs.set(m, input);
        return h('label', { for: `mode-${m}`, class: 'kp-segment', 'aria-keyshortcuts': String(MODES.indexOf(m) + 1) }, input, h('span', {}, MODE_LABELS[m]));
      }));
  }

  /** Checks the controller's mode, and marks the page (`<html data-mode data-race>`, for the stylesheet). */
  sync(): void {
    const c = this.c;
    this.inputs.get(c.mode)!.checked = true;
    document.documentElement.dataset.mode = c.mode;
    document.documentElement.dataset.race = String(c.race !== null && c.mode !== 'fk');
  }
}

/** The parts the header lays out, each built by its own room. */
export interface HeaderParts {
  chainSelect: HTMLSelectElement;
  solverSelect: HTMLSelectElement;
  modes: HTMLElement;
  copyButton: HTMLButtonElement;
  presenterButton: HTMLButtonElement;
  help: HTMLDialogElement;
}

/** Lays the header out: brand, pickers, mode switch, then the page's actions. */
export function pageHeader(p: HeaderParts): HTMLElement {
  const helpBtn = iconButton('help', 'Help', () => p.help.showModal(), { 'aria-keyshortcuts': '?', class: 'kp-btn kp-btn-ghost kp-btn-icon', title: 'Keyboard shortcuts (?)' });
  const lessonsLink = h('a', { class: 'kp-btn kp-btn-ghost kp-lessons-link', href: './learn/index.html', title: 'The lessons: kinematics step by step, with live chains' }, icon('book'), h('span', { class: 'kp-btn-label' }, 'Lessons'));
  return h('header', { class: 'kp-header' },
    h('div', { class: 'kp-brand' }, logo(), h('h1', {}, 'Kinematics ', h('span', {}, 'Playground'))),
    h('div', { class: 'kp-pickers' },
      h('label', { class: 'kp-field kp-field-inline', for: 'chain-select' }, h('span', { class: 'kp-field-label' }, 'Chain'), p.chainSelect),
      h('label', { class: 'kp-field kp-field-inline', for: 'solver-select' }, h('span', { class: 'kp-field-label' }, 'Solver'), p.solverSelect)),
    p.modes,
    h('nav', { class: 'kp-actions', 'aria-label': 'Page' }, lessonsLink, p.copyButton, p.presenterButton, helpBtn));
}

/** The brand's logo: a two-link arm reaching for its target (decorative). */
function logo(): SVGSVGElement {
  const s = document.createElementNS('http://www.w3.org/2000/svg', 'svg');
  s.setAttribute('viewBox', '0 0 32 32');
  s.setAttribute('width', '30');
  s.setAttribute('height', '30');
  s.setAttribute('aria-hidden', 'true');
  s.classList.add('kp-logo');
  const add = (tag: string, attrs: Record<string, string>) => { const e = document.createElementNS('http://www.w3.org/2000/svg', tag); for (const [k, v] of Object.entries(attrs)) e.setAttribute(k, v); s.append(e); };
  add('path', { d: 'M5 26 L14 13 L25 9', fill: 'none', stroke: 'currentColor', 'stroke-width': '3', 'stroke-linecap': 'round', 'stroke-linejoin': 'round' });
  add('circle', { cx: '5', cy: '26', r: '3.2', class: 'kp-logo-joint' });
  add('circle', { cx: '14', cy: '13', r: '3.2', class: 'kp-logo-joint' });
  add('circle', { cx: '25', cy: '9', r: '2.6', class: 'kp-logo-tip' });
  add('circle', { cx: '27', cy: '20', r: '2.4', class: 'kp-logo-target' });
  return s;
}
