/**
 * The scene as a page element: the canvas, the readouts over it, race captions, the message banner,
 * a keyboard hint, a text description of the pose (for screen readers, and visible on request), and
 * a plain message when WebGL is missing. The scene is focusable (Tab): arrows then move the target.
 */
import type { PlaygroundModel } from './model';
import { h, setText, uid } from './dom';
import { LaneCaptions, Readouts } from './readouts';
import { MessageBanner } from './messages';
import { fixed } from './format';

export class SceneBox {
  readonly el: HTMLElement;
  readonly banner = new MessageBanner();
  readonly readouts: Readouts;
  readonly description: HTMLElement;
  private readonly hint: HTMLElement;

  constructor(private readonly c: PlaygroundModel, opts: { frameTime?: boolean; label?: string; hud?: HTMLElement | null } = {}) {
    this.readouts = new Readouts(c, { frameTime: opts.frameTime });
    const descId = uid('pose');
    this.description = h('p', { id: descId, class: 'kp-sr-only' });
    this.hint = h('div', { class: 'kp-scene-hint', 'aria-hidden': 'true' }, 'Arrows move the target · Shift+↑↓ or PgUp/PgDn: up/down · Alt: finer · [ ] next target · Esc: leave');
    const captions = new LaneCaptions(c);
    this.el = h('div', {
      class: 'kp-scene', tabindex: 0, role: 'application', 'aria-roledescription': 'kinematics scene',
      'aria-label': opts.label ?? 'Scene. Drag the target with the mouse or a finger; with the keyboard, use the arrow keys.',
      'aria-describedby': descId,
    });
    if (c.viewport) this.el.append(c.viewport.element);
    else this.el.append(h('div', { class: 'kp-no-webgl' }, h('p', {}, 'This browser cannot draw the 3D scene (WebGL is not available). The numbers, formulas and plots below still work.')));
    this.el.append(captions.el, h('div', { class: 'kp-hud' }, this.readouts.el, opts.hud ?? null), this.banner.el, this.hint, this.description);
    c.onMessage((m) => this.banner.show(m));
    this.el.addEventListener('keydown', (e) => {
      if (e.target !== this.el) return;
      if (e.key === 'Escape') { this.el.blur(); return; }
      if (c.viewport?.handleKey(e)) { e.preventDefault(); e.stopPropagation(); }
    });
    c.onChange(() => this.update());
    this.update();
  }

  /** The pose in words (what a screen reader reads for the scene). */
  update(): void {
    const c = this.c, sk = c.skeleton;
    if (!sk) return;
    const parts: string[] = [`Chain ${sk.name}: ${sk.jointCount} joint${sk.jointCount === 1 ? '' : 's'}, ${sk.dof} variables.`];
    const n = Math.min(sk.dof, 8);
    const vals: string[] = [];
    for (let v = 0; v < n; v++) vals.push(`${sk.variableNames[v]} ${sk.variableUnit[v] === 0 ? `${fixed((sk.q[v] * 180) / Math.PI, 1)} degrees` : `${fixed(sk.q[v], 3)} m`}`);
    parts.push(`${vals.join(', ')}${sk.dof > n ? `, and ${sk.dof - n} more` : ''}.`);
    const E = sk.effectorFrame;
    for (let k = 0; k < Math.min(sk.effectorCount, 5); k++) {
      const p = `${fixed(E[16 * k + 12], 2)}, ${fixed(E[16 * k + 13], 2)}, ${fixed(E[16 * k + 14], 2)}`;
      let s = `Effector ${sk.effectorNames[k]} at (${p}) m`;
      if (c.mode !== 'fk' && k < c.goalCount) {
        const t = c.targets;
        const d = Math.hypot(t[3 * k] - E[16 * k + 12], t[3 * k + 1] - E[16 * k + 13], t[3 * k + 2] - E[16 * k + 14]);
        s += `; its target at (${fixed(t[3 * k], 2)}, ${fixed(t[3 * k + 1], 2)}, ${fixed(t[3 * k + 2], 2)}), ${fixed(d, 3)} m away`;
      }
      parts.push(`${s}.`);
    }
    setText(this.description, parts.join(' '));
  }
}
