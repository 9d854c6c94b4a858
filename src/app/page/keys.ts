/**
 * The keyboard shortcuts (listed in the Help dialog, src/ui/help.ts). `shortcutOf` decides which
 * one a key press is, without the DOM; `listenForShortcuts` listens on the page and `doShortcut`
 * does what it says.
 */
import type { Controller } from '../controller';
import type { SceneTools } from './sceneTools';
import type { Presenter } from './presenter';
import type { CopyLinkButton } from './links';

export type Shortcut = 'play' | 'step' | 'back' | 'sub' | 'first' | 'last' | 'reset' | 'fk' | 'ik' | 'step-through' | 'view' | 'gizmo' | 'presenter' | 'link' | 'help';

/** A key press as the shortcuts see it. */
export interface KeyPress {
  key: string;
  ctrlKey: boolean;
  metaKey: boolean;
  defaultPrevented: boolean;
  /** the focused element's tag name (e.g. 'INPUT'), if any */
  tag: string | undefined;
  /** the focused element is editable text (contenteditable) */
  editable: boolean;
  /** the Help dialog is open */
  helpOpen: boolean;
}

const KEYS: Record<string, Shortcut> = {
  ' ': 'play', ArrowRight: 'step', ArrowLeft: 'back', '.': 'sub', Home: 'first', End: 'last', r: 'reset', R: 'reset',
  1: 'fk', 2: 'ik', 3: 'step-through', t: 'view', T: 'view', g: 'gizmo', G: 'gizmo', p: 'presenter', P: 'presenter', l: 'link', L: 'link', '?': 'help',
};

/**
 * The shortcut a key press asks for, or null: none with Ctrl or ⌘, in a text field, or while the
 * Help dialog is open, and Space on a button, a summary or a link is theirs (it presses them).
 */
export function shortcutOf(e: KeyPress): Shortcut | null {
  if (e.defaultPrevented || e.ctrlKey || e.metaKey) return null;
  if (e.tag === 'INPUT' || e.tag === 'TEXTAREA' || e.tag === 'SELECT' || e.editable) return null;
  if (e.helpOpen) return null;
  const onButton = e.tag === 'BUTTON' || e.tag === 'SUMMARY' || e.tag === 'A';
  if (e.key === ' ' && onButton) return null;
  return Object.hasOwn(KEYS, e.key) ? KEYS[e.key] : null;
}

/** Runs `run` for each shortcut pressed on the page (the key's default action is then prevented). */
export function listenForShortcuts(help: HTMLDialogElement, run: (s: Shortcut) => void): void {
  document.addEventListener('keydown', (e) => {
    const t = e.target as HTMLElement;
    const s = shortcutOf({ key: e.key, ctrlKey: e.ctrlKey, metaKey: e.metaKey, defaultPrevented: e.defaultPrevented, tag: t?.tagName, editable: !!t?.isContentEditable, helpOpen: help.open });
    if (s === null) return;
    run(s);
    e.preventDefault();
  });
}

/** What the shortcuts act on. */
export interface ShortcutTargets {
  c: Controller;
  /** announces the run's state (./narrator.ts) */
  say: () => void;
  tools: SceneTools;
  presenter: Presenter;
  copyLink: CopyLinkButton;
  help: HTMLDialogElement;
}

/** Does what shortcut `s` says; the transport's keys announce the run's state after. */
export function doShortcut(s: Shortcut, p: ShortcutTargets): void {
  const c = p.c;
  switch (s) {
    case 'play': c.togglePlay(); break;
    case 'step': c.step(); p.say(); break;
    case 'back': c.stepBack(); p.say(); break;
    case 'sub': c.subStep(); p.say(); break;
    case 'first': c.goTo(0); p.say(); break;
    case 'last': c.goTo(c.main?.recorded ?? 0); p.say(); break;
    case 'reset': c.reset(); p.say(); break;
    case 'fk': c.setMode('fk'); break;
    case 'ik': c.setMode('ik'); break;
    case 'step-through': c.setMode('step'); break;
    case 'view': p.tools.toggleView(); break;
    case 'gizmo': p.tools.cycleGizmo(); break;
    case 'presenter': p.presenter.toggle(); break;
    case 'link': void p.copyLink.copy(); break;
    case 'help': p.help.showModal(); break;
  }
}
