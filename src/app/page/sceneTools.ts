/**
 * The scene's own buttons, over its corner: the gizmo on the target (off → move → turn), top view
 * ⇄ 3-D view, and reset view. The keys G and T do the same (./keys.ts).
 */
import type { Controller } from '../controller';
import type { GizmoMode } from '../../view/viewport';
import { h, icon } from '../../ui/dom';

const GIZMO_TEXT: Record<GizmoMode, string> = { off: 'off', translate: 'move', rotate: 'turn' };

export class SceneTools {
  readonly el: HTMLElement;
  private readonly viewBtn: HTMLButtonElement;
  private readonly gizmoBtn: HTMLButtonElement;

  constructor(private readonly c: Controller) {
    this.viewBtn = h('button', { type: 'button', class: 'kp-btn kp-btn-ghost kp-btn-icon kp-view-btn', title: 'Top view ⇄ 3D view (T)', 'aria-label': 'Top view' }, icon('top'));
    const frameBtn = h('button', { type: 'button', class: 'kp-btn kp-btn-ghost kp-btn-icon', title: 'Reset view', 'aria-label': 'Reset view' }, icon('frame'));
    this.gizmoBtn = h('button', { type: 'button', class: 'kp-btn kp-btn-ghost kp-btn-icon kp-gizmo-btn', 'aria-keyshortcuts': 'G' }, icon('move'));
    this.viewBtn.addEventListener('click', () => this.toggleView());
    frameBtn.addEventListener('click', () => c.frameCamera());
    this.gizmoBtn.addEventListener('click', () => this.cycleGizmo());
    this.el = h('div', { class: 'kp-view-tools' }, this.gizmoBtn, this.viewBtn, frameBtn);
  }

  /** Top view ⇄ 3-D view. */
  toggleView(): void {
    const vp = this.c.viewport;
    if (!vp) return;
    vp.setView(vp.view === 'top' ? '3d' : 'top');
    this.c.changed();
  }

  /** The gizmo's next mode: off → move → turn → off (no turning for the analytic solver, which has no pose goals). */
  cycleGizmo(): void {
    const c = this.c;
    const next: GizmoMode = c.gizmo === 'off' ? 'translate' : c.gizmo === 'translate' ? (c.solver === 'analytic' ? 'off' : 'rotate') : 'off';
    c.setGizmo(next);
  }

  /** Shows the view and the gizmo's mode (reads c.viewport.view, c.gizmo, c.mode, c.race); no gizmo in FK or a race. */
  sync(): void {
    const c = this.c;
    const top = c.viewport?.view === 'top';
    this.viewBtn.setAttribute('aria-label', top ? '3D view' : 'Top view');
    this.viewBtn.replaceChildren(icon(top ? 'cube' : 'top'));
    const g = c.gizmo;
    this.gizmoBtn.setAttribute('aria-label', `Gizmo: ${GIZMO_TEXT[g]}`);
    this.gizmoBtn.title = `Gizmo on the target: ${GIZMO_TEXT[g]} (G: off → move → turn)`;
    this.gizmoBtn.dataset.gizmo = g;
    this.gizmoBtn.replaceChildren(icon(g === 'rotate' ? 'rotate' : g === 'translate' ? 'move' : 'pointer'));
    this.gizmoBtn.hidden = c.mode === 'fk' || c.race !== null;
  }
}
