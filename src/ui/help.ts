/** The playground's keyboard help dialog (the Help button, or ?). */
import { h } from './dom';

const SHORTCUTS: [string, string][] = [
  ['Space', 'Play / Pause'],
  ['→', 'Step (one iteration)'],
  ['.', 'Sub-step (one CCD joint)'],
  ['←', 'Step back'],
  ['Home / End', 'First / last recorded iteration'],
  ['R', 'Reset to the start pose'],
  ['1 / 2 / 3', 'FK / Live IK / Step-through'],
  ['T', 'Top view ⇄ 3D view'],
  ['G', 'Gizmo on the target: off → move (arrows) → turn (rings, pose goals)'],
  ['P', 'Presenter mode (fullscreen, large type)'],
  ['L', 'Copy a link to this state'],
  ['?', 'This help'],
  ['Tab to the scene, then arrows', 'Move the target (Shift+↑/↓: up/down; Alt: finer; [ ]: next target)'],
];

export function helpDialog(): HTMLDialogElement {
  const close = h('button', { type: 'button', class: 'kp-btn', autofocus: true }, h('span', { class: 'kp-btn-label' }, 'Close'));
  const d = h('dialog', { class: 'kp-help-dialog', 'aria-labelledby': 'kp-help-title' },
    h('h2', { id: 'kp-help-title' }, 'Keyboard shortcuts'),
    h('table', { class: 'kp-table kp-shortcuts' },
      h('thead', {}, h('tr', {}, h('th', { scope: 'col' }, 'Key'), h('th', { scope: 'col' }, 'Action'))),
      h('tbody', {}, ...SHORTCUTS.map(([k, v]) => h('tr', {}, h('td', {}, h('kbd', {}, k)), h('td', {}, v))))),
    h('p', { class: 'kp-help' }, 'Shortcuts work when the focus is not in a text field. Esc closes this dialog.'),
    h('div', { class: 'kp-editor-actions' }, close));
  close.addEventListener('click', () => d.close());
  d.addEventListener('click', (e) => { if (e.target === d) d.close(); });
  return d;
}
