/** The playground's keyboard shortcuts (src/app/page/keys.ts shortcutOf): which key does what, and when a key is left alone. */
import { describe, expect, it } from 'vitest';
import { shortcutOf, type KeyPress } from '../../src/app/page/keys';

const press = (key: string, more: Partial<KeyPress> = {}): KeyPress => ({ key, ctrlKey: false, metaKey: false, defaultPrevented: false, tag: 'BODY', editable: false, helpOpen: false, ...more });

describe('shortcutOf', () => {
  it('maps each key of the Help dialog to its shortcut', () => {
    const keys: [string, string][] = [
      [' ', 'play'], ['ArrowRight', 'step'], ['ArrowLeft', 'back'], ['.', 'sub'], ['Home', 'first'], ['End', 'last'],
      ['r', 'reset'], ['R', 'reset'], ['1', 'fk'], ['2', 'ik'], ['3', 'step-through'], ['t', 'view'], ['T', 'view'],
      ['g', 'gizmo'], ['G', 'gizmo'], ['p', 'presenter'], ['P', 'presenter'], ['l', 'link'], ['L', 'link'], ['?', 'help'],
    ];
    for (const [key, s] of keys) expect(shortcutOf(press(key)), key).toBe(s);
  });

  it('other keys are not shortcuts', () => {
    for (const key of ['x', '4', '0', 'Enter', 'Escape', 'ArrowUp', 'toString', 'constructor']) expect(shortcutOf(press(key)), key).toBeNull();
  });

  it('no shortcut with Ctrl or ⌘, once handled, in a text field, or while Help is open', () => {
    for (const more of [{ ctrlKey: true }, { metaKey: true }, { defaultPrevented: true }, { tag: 'INPUT' }, { tag: 'TEXTAREA' }, { tag: 'SELECT' }, { editable: true }, { helpOpen: true }]) {
      expect(shortcutOf(press('ArrowRight', more)), JSON.stringify(more)).toBeNull();
    }
  });

  it('Space on a button, a summary or a link presses it; other keys there are still shortcuts', () => {
    for (const tag of ['BUTTON', 'SUMMARY', 'A']) {
      expect(shortcutOf(press(' ', { tag })), tag).toBeNull();
      expect(shortcutOf(press('ArrowRight', { tag })), tag).toBe('step');
    }
    expect(shortcutOf(press(' ', { tag: undefined }))).toBe('play');
  });
});
