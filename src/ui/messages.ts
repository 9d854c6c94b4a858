/**
 * Messages where the user is looking: a banner over the scene (errors as role="alert", kept until
 * dismissed; notes as role="status", fading after a few seconds), and a polite live region
 * announcing iteration, error and status after each action.
 */
import { h, icon } from './dom';
import type { Message } from './model';

export class MessageBanner {
  readonly el: HTMLElement;
  private readonly alerts: HTMLElement;
  private readonly notes: HTMLElement;

  constructor() {
    this.alerts = h('div', { class: 'kp-messages-list', role: 'alert' });
    this.notes = h('div', { class: 'kp-messages-list', role: 'status' });
    this.el = h('div', { class: 'kp-messages' }, this.alerts, this.notes);
  }

  show(m: Message): void {
    const list = m.kind === 'error' ? this.alerts : this.notes;
    // the same text again: just refresh it
    for (const old of Array.from(list.children)) if ((old as HTMLElement).dataset.text === m.text) old.remove();
    const close = h('button', { type: 'button', class: 'kp-message-close', 'aria-label': 'Dismiss message' }, icon('close'));
    // several problems at once arrive as lines: the first introduces them, the rest are a list
    const [head, ...lines] = m.text.split('\n');
    const body = lines.length
      ? h('div', { class: 'kp-message-text' }, h('p', {}, head), h('ul', { class: 'kp-message-list' }, ...lines.map((l) => h('li', {}, l))))
      : h('p', { class: 'kp-message-text' }, m.text);
    const item = h('div', { class: `kp-message kp-message-${m.kind}`, 'data-text': m.text }, body, close);
    close.addEventListener('click', () => item.remove());
    list.append(item);
    while (list.children.length > 3) list.firstElementChild!.remove();
    // an error stays until it is dismissed (or pushed out by three newer ones): a student who looked
    // away, or whose page was slow to open, must still find it (WCAG 2.2.1); notes fade after a while
    if (m.kind !== 'error') window.setTimeout(() => item.remove(), 6000 + 4000 * Math.min(lines.length, 10));
  }

  clear(): void { this.alerts.replaceChildren(); this.notes.replaceChildren(); }
}

/** A polite live region (visually hidden) for screen readers. */
export class Announcer {
  readonly el: HTMLElement;
  private timer = 0;

  constructor() {
    this.el = h('div', { class: 'kp-sr-only', 'aria-live': 'polite', 'aria-atomic': 'true' });
  }

  say(text: string): void {
    window.clearTimeout(this.timer);
    // a short delay so that several quick actions announce once
    this.timer = window.setTimeout(() => { this.el.textContent = text; }, 120);
  }
}
