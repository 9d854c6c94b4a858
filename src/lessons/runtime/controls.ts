/**
 * The lessons' form controls (a labelled slider with its value, a button, a select) and the widths
 * their drawings get, built with the kit's DOM builder (src/ui/kit/dom.ts).
 */
import { h, uid, type Attrs } from '../../ui/kit/dom';

/** A labelled range slider with its value shown next to it. */
export interface Slider {
  root: HTMLElement;
  input: HTMLInputElement;
  value(): number;
  set(value: number): void;
}

export function slider(opts: { label: string; min: number; max: number; step: number; value: number; format: (x: number) => string; onInput: (x: number) => void }): Slider {
  const id = uid('slider');
  const input = h('input', { type: 'range', id, min: opts.min, max: opts.max, step: opts.step, value: opts.value });
  const out = h('output', { for: id, class: 'slider-value' }, opts.format(opts.value));
  const update = () => {
    const x = Number(input.value);
    out.textContent = opts.format(x);
    input.setAttribute('aria-valuetext', opts.format(x));
    opts.onInput(x);
  };
  input.setAttribute('aria-valuetext', opts.format(opts.value));
  input.addEventListener('input', update);
  const root = h('div', { class: 'slider' }, h('label', { for: id }, opts.label), input, out);
  return {
    root, input,
    value: () => Number(input.value),
    set: (x) => { input.value = String(x); out.textContent = opts.format(Number(input.value)); input.setAttribute('aria-valuetext', opts.format(Number(input.value))); },
  };
}

export function button(label: string, onClick: () => void, attrs: Attrs = {}): HTMLButtonElement {
  const b = h('button', { type: 'button', ...attrs }, label);
  b.addEventListener('click', onClick);
  return b;
}

/** A <select> of options (value, label). */
export function select(label: string, options: [string, string][], value: string, onChange: (v: string) => void): { root: HTMLElement; input: HTMLSelectElement } {
  const id = uid('select');
  const input = h('select', { id }, ...options.map(([v, l]) => h('option', { value: v, selected: v === value }, l)));
  input.addEventListener('change', () => onChange(input.value));
  return { root: h('div', { class: 'select' }, h('label', { for: id }, label), input), input };
}

/**
 * The width (CSS px) to give an SVG drawn in `el`, so that one viewBox unit is about one pixel and
 * its text stays readable on a phone and on a projector. Between min and max.
 */
export function drawingWidth(el: HTMLElement, min = 300, max = 720): number {
  const w = Math.round(el.getBoundingClientRect().width);
  return Math.max(min, Math.min(max, w || 360));
}

/** Two drawings side by side when there is room for both at `each` px, else one per row. */
export function columnWidth(el: HTMLElement, each = 330, gap = 12): number {
  const w = drawingWidth(el, 280, 1400);
  return w >= 2 * each + gap ? Math.floor((w - gap) / 2) : Math.min(w, 720);
}
