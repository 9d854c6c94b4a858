/**
 * The kinematic-equations solver (lesson 1): type any three of s, u, v, a, t; every solution the
 * core finds (solveSuvat) is listed, with the four equations of the slide checked on it
 * (suvatResiduals). Leaving a box empty means "unknown".
 */
import type { MountWidget } from '../runtime/widgetApi';
import { h, uid } from '../../ui/kit/dom';
import { button } from '../runtime/controls';
import { fmt } from '../../ui/kit/format';
import { solveSuvat, suvatResiduals, SuvatError, SUVAT_VARIABLES, type SuvatKnown, type SuvatSolution, type SuvatVariable } from '../../core/motion/suvat';
import { parseTypedNumber } from '../exerciseTypes';

const META: Record<SuvatVariable, { name: string; unit: string }> = {
  s: { name: 'displacement', unit: 'm' },
  u: { name: 'initial velocity', unit: 'm/s' },
  v: { name: 'final velocity', unit: 'm/s' },
  a: { name: 'acceleration', unit: 'm/s²' },
  t: { name: 'time', unit: 's' },
};

const PRESETS: { label: string; known: SuvatKnown }[] = [
  { label: 'Ball thrown up, passing 3 m', known: { u: 10, a: -9.81, s: 3 } },
  { label: 'Car braking to a stop', known: { u: 20, v: 0, a: -6 } },
  { label: 'Stone dropped for 2 s', known: { u: 0, a: -9.81, t: 2 } },
  { label: 'Too high to reach', known: { u: 5, a: -9.81, s: 3 } },
];

function equationChecks(m: SuvatSolution): { text: string; ok: boolean }[] {
  const r = suvatResiduals(m);
  const f = (x: number) => fmt(x, 3);
  const p = (x: number) => (x < 0 ? `(${f(x)})` : f(x));
  return [
    { text: `(1) s = t(u + v)/2:  ${f(m.s)} = ${p(m.t)} × (${f(m.u)} + ${p(m.v)}) / 2`, ok: r[0] < 1e-9 },
    { text: `(2) v = u + at:  ${f(m.v)} = ${f(m.u)} + ${p(m.a)} × ${p(m.t)}`, ok: r[1] < 1e-9 },
    { text: `(3) s = ut + ½at²:  ${f(m.s)} = ${p(m.u)} × ${p(m.t)} + ½ × ${p(m.a)} × ${p(m.t)}²`, ok: r[2] < 1e-9 },
    { text: `(4) v² = u² + 2as:  ${p(m.v)}² = ${p(m.u)}² + 2 × ${p(m.a)} × ${p(m.s)}`, ok: r[3] < 1e-9 },
  ];
}

export const mount: MountWidget = ({ mount: el, config, setState, setLive }) => {
  const inputs = {} as Record<SuvatVariable, HTMLInputElement>;
  const rows = SUVAT_VARIABLES.map((name) => {
    const id = uid(`suvat-${name}`);
    const input = h('input', { id, type: 'text', inputmode: 'decimal', autocomplete: 'off', spellcheck: 'false', class: 'suvat-input', placeholder: 'unknown' });
    const initial = config[name];
    if (typeof initial === 'number') input.value = String(initial);
    input.addEventListener('input', update);
    inputs[name] = input;
    return h('div', { class: 'suvat-field' },
      h('label', { for: id }, h('strong', {}, name), ` ${META[name].name} (${META[name].unit})`), input);
  });
  const presets = h('div', { class: 'widget-toolbar', role: 'group', 'aria-label': 'Examples' },
    ...PRESETS.map((p) => button(p.label, () => {
      for (const name of SUVAT_VARIABLES) inputs[name].value = p.known[name] === undefined ? '' : String(p.known[name]);
      update();
    })),
    button('Clear', () => { for (const name of SUVAT_VARIABLES) inputs[name].value = ''; update(); }),
  );
  const result = h('div', { class: 'suvat-result', 'aria-live': 'polite' });
  el.append(
    h('p', { class: 'widget-note' }, 'Fill in any three boxes; leave the other two empty. Negative numbers point the other way (here: down).'),
    h('div', { class: 'suvat-fields' }, ...rows),
    presets,
    result,
  );

  function update(): void {
    const known: SuvatKnown = {};
    const bad: string[] = [];
    for (const name of SUVAT_VARIABLES) {
      const text = inputs[name].value.trim();
      if (text === '') continue;
      const x = parseTypedNumber(text);
      if (Number.isNaN(x)) bad.push(name);
      else known[name] = x;
      inputs[name].setAttribute('aria-invalid', String(Number.isNaN(x)));
    }
    result.replaceChildren();
    if (bad.length) {
      result.append(h('p', { class: 'bad' }, `Not a number: ${bad.join(', ')}. Write numbers like 9.81, -2.5 or 1e-3.`));
      setState(`invalid:${bad.join(',')}`);
      return;
    }
    try {
      const { solutions, notes } = solveSuvat(known);
      const table = h('table', {},
        h('thead', {}, h('tr', {}, h('th', { scope: 'col' }, 'Solution'), ...SUVAT_VARIABLES.map((n) => h('th', { scope: 'col', class: 'num' }, `${n} (${META[n].unit})`)))),
        h('tbody', {}, ...solutions.map((m, i) => h('tr', {},
          h('th', { scope: 'row' }, String(i + 1)),
          ...SUVAT_VARIABLES.map((n) => h('td', { class: `num${known[n] === undefined ? ' found' : ''}` }, known[n] === undefined ? h('strong', {}, fmt(m[n], 3)) : fmt(m[n], 3))),
        ))),
      );
      result.append(
        h('p', {}, solutions.length === 1 ? 'One solution (found values in bold):' : `${solutions.length} solutions (found values in bold):`),
        table,
        ...notes.map((n) => h('p', { class: 'widget-note' }, n)),
        h('p', { class: 'widget-title' }, solutions.length > 1 ? 'The four equations, checked on solution 1:' : 'The four equations, checked on this solution:'),
        h('ul', { class: 'suvat-checks' }, ...equationChecks(solutions[0]).map((c) => h('li', { class: c.ok ? 'good' : 'bad' }, `${c.ok ? '✓' : '✗'} ${c.text}`))),
      );
      setLive('t', solutions[0].t);
      setState(`solutions:${solutions.length};t=${solutions.map((m) => m.t.toFixed(4)).join(',')}`);
    } catch (error) {
      if (!(error instanceof SuvatError)) throw error;
      result.append(h('p', { class: error.kind === 'inconsistent' ? 'bad' : 'widget-note' }, error.message));
      setState(`error:${error.kind}`);
    }
  }

  update();
  return { destroy() { el.replaceChildren(); } };
};
