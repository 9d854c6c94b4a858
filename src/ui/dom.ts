/**
 * The playground's DOM helpers: the kit's builders (src/ui/kit/dom.ts, shared with the lessons) and
 * the icons of its buttons.
 */
import { h, svg, setText, type Attrs } from './kit/dom';

export { h, setText, uid } from './kit/dom';

/** Icons (24×24, stroke) for the transport buttons; decorative (aria-hidden). */
const ICONS: Record<string, string> = {
  back: 'M11 6 5 12l6 6M19 6l-6 6 6 6',
  sub: 'M8 6v12M13 7l6 5-6 5z',
  step: 'M6 6l7 6-7 6zM16 6v12',
  play: 'M7 5v14l12-7z',
  pause: 'M8 5v14M16 5v14',
  reset: 'M4 12a8 8 0 1 0 2.5-5.8M4 4v4.5h4.5',
  link: 'M10 14a4 4 0 0 0 5.7 0l3-3a4 4 0 0 0-5.7-5.7l-1 1M14 10a4 4 0 0 0-5.7 0l-3 3a4 4 0 0 0 5.7 5.7l1-1',
  present: 'M3 5h18v11H3zM8 20h8M12 16v4',
  help: 'M9.5 9a2.5 2.5 0 1 1 3.5 2.3c-.7.4-1 1-1 1.7v.5M12 17h.01',
  view: 'M3 12s3.5-6 9-6 9 6 9 6-3.5 6-9 6-9-6-9-6zM12 9.5a2.5 2.5 0 1 1 0 5 2.5 2.5 0 0 1 0-5z',
  top: 'M4 4h16v16H4zM4 12h16M12 4v16',
  cube: 'M12 3 20 7.5v9L12 21l-8-4.5v-9zM12 12l8-4.5M12 12v9M12 12 4 7.5',
  frame: 'M4 9V4h5M15 4h5v5M20 15v5h-5M9 20H4v-5',
  close: 'M6 6l12 12M18 6 6 18',
  upload: 'M12 16V4M7 9l5-5 5 5M5 20h14',
  download: 'M12 4v12M7 11l5 5 5-5M5 20h14',
  move: 'M12 3v18M3 12h18M12 3l-3 3M12 3l3 3M21 12l-3-3M21 12l-3 3M12 21l-3-3M12 21l3-3M3 12l3-3M3 12l3 3',
  rotate: 'M20 12a8 8 0 1 1-2.3-5.7M20 4v4.5h-4.5M12 9.5a2.5 2.5 0 1 1 0 5 2.5 2.5 0 0 1 0-5z',
  pointer: 'M6 3l12 9-5.5 1 3 6.5-2.5 1-3-6.5L6 18z',
  book: 'M4 5.5C6.5 4 9.5 4 12 6c2.5-2 5.5-2 8-.5V19c-2.5-1.5-5.5-1.5-8 .5-2.5-2-5.5-2-8-.5zM12 6v13.5',
};

export function icon(name: keyof typeof ICONS | string): SVGSVGElement {
  const s = svg('svg', { viewBox: '0 0 24 24', width: 20, height: 20, 'aria-hidden': 'true', focusable: 'false', class: 'kp-icon' });
  s.append(svg('path', { d: ICONS[name] ?? '', fill: 'none', stroke: 'currentColor', 'stroke-width': 2, 'stroke-linecap': 'round', 'stroke-linejoin': 'round' }));
  return s;
}

/** A button with an icon and a visible (or, with `compact`, visually hidden) text that is its accessible name. */
export function iconButton(name: string, label: string, onClick: () => void, extra: Attrs = {}): HTMLButtonElement {
  const b = h('button', { type: 'button', class: 'kp-btn', ...extra, onclick: () => onClick() }, icon(name), h('span', { class: 'kp-btn-label' }, label));
  return b;
}

/** Sets a button's visible label and accessible name together. */
export function setButtonLabel(b: HTMLButtonElement, label: string): void {
  const span = b.querySelector('.kp-btn-label');
  if (span) setText(span, label);
}
