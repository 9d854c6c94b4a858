/**
 * Presenter mode (the P key or the Presenter button): the projector theme, large type, and the
 * page fullscreen when the browser allows it.
 */
import type { Controller } from '../controller';
import { iconButton } from '../../ui/dom';

export class Presenter {
  readonly button: HTMLButtonElement;

  constructor(private readonly c: Controller) {
    this.button = iconButton('present', 'Presenter', () => this.toggle(), { 'aria-keyshortcuts': 'P', 'aria-pressed': 'false', class: 'kp-btn kp-btn-ghost kp-btn-presenter', title: 'Presenter mode (P)' });
  }

  /** Turns presenter mode on or off: `<html class="kp-presenter">`, the button's state, the theme, and the scene's size. */
  set(on: boolean): void {
    document.documentElement.classList.toggle('kp-presenter', on);
    this.button.setAttribute('aria-pressed', String(on));
    this.c.setTheme(on ? 'projector' : 'light');
    this.c.viewport?.measure();
  }

  /** Switches presenter mode, and fullscreen with it (fullscreen is optional: a refusal changes nothing else). */
  toggle(): void {
    const on = !document.documentElement.classList.contains('kp-presenter');
    this.set(on);
    try {
      if (on && !document.fullscreenElement) void document.documentElement.requestFullscreen?.().catch(() => {});
      if (!on && document.fullscreenElement) void document.exitFullscreen?.().catch(() => {});
    } catch { /* fullscreen is optional */ }
  }
}
