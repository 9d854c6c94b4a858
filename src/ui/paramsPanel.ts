/**
 * The solver panel: the Variant box (Lecture, Enhanced; Custom when a layer differs from the
 * preset), one checkbox per layer the solver has, each with its one-line help (and, for a numeric
 * layer, the field that edits its value), then the method's parameters and the loop's, all read from
 * the core's registry (src/core/ik/registry.ts) through ./params.ts. Each field is validated on
 * change; a bad value gets its message right under the field (aria-invalid, aria-describedby) and the
 * previous value stays in use. Notes say when the page itself switched a layer on (obstacles) and
 * when the solver cannot work on the chain (lecture FABRIK on a slide), and what to do.
 */
import type { PlaygroundModel } from './model';
import { LAYERS, OPTIONS, SOLVER_INFO, hasLayer, layerOn, type LayerKey, type OptionSpec } from '../core/ik/registry';
import type { SolverOptions, Variant } from '../core/ik/types';
import { h, setText, uid } from './dom';
import { checkParam, displayUnit, fieldLabel, fromDisplay, layerParameter, paramsFor, toDisplay } from './params';
import { parseNumber } from './urlState';

/** A field; `off`: the "on" checkbox of an option that Infinity switches off (CCD's damping); `layer`: the layer whose value or parameter it edits. */
interface Field { spec: OptionSpec; input: HTMLInputElement | HTMLSelectElement; off: HTMLInputElement | null; error: HTMLElement; layer: LayerKey | null }

/** Restarts act in solve(), around a whole run; the page steps one run (Step, Play, live IK), so it never restarts. */
const RESTARTS_HERE = ' Here the page steps a single run, so it does not restart; the command line and the benchmark do.';

/** The value an "on" checkbox starts an option at when its field is empty. */
const STARTING_VALUE: Partial<Record<string, number>> = { damping: Math.PI / 18, lookaheadMaxVariables: 32 };
interface LayerRow { key: LayerKey; box: HTMLInputElement; reason: HTMLElement; field: Field | null; node: HTMLElement }

const VARIANT_TEXT: Record<string, string> = { lecture: 'Lecture', enhanced: 'Enhanced', custom: 'Custom' };

export class ParamsPanel {
  readonly el: HTMLElement;
  private readonly variant: HTMLSelectElement;
  private readonly custom: HTMLOptionElement;
  private readonly variantRow: HTMLElement;
  private readonly obstacleNote: HTMLElement;
  private readonly problem: HTMLElement;
  private readonly layersBox: HTMLElement;
  private readonly fieldsBox: HTMLElement;
  private fields: Field[] = [];
  private layers: LayerRow[] = [];
  private builtFor = '';

  constructor(private readonly c: PlaygroundModel) {
    const id = uid('variant'), helpId = `${id}-help`;
    this.custom = h('option', { value: 'custom', text: VARIANT_TEXT.custom, disabled: true });
    this.variant = h('select', { id, class: 'kp-select', 'aria-describedby': helpId },
      h('option', { value: 'lecture', text: VARIANT_TEXT.lecture }), h('option', { value: 'enhanced', text: VARIANT_TEXT.enhanced }), this.custom);
    this.variant.addEventListener('change', () => { if (this.variant.value !== 'custom') c.setVariant(this.variant.value as Variant); });
    this.variantRow = h('div', { class: 'kp-param' },
      h('label', { for: id, class: 'kp-field-label' }, 'Variant'),
      this.variant,
      h('p', { id: helpId, class: 'kp-help' }, OPTIONS.variant.help, ' Custom: a layer below differs from the preset.'));
    this.obstacleNote = h('p', { class: 'kp-note', role: 'status' });
    // the banner over the scene announces it; here it stays while it holds
    this.problem = h('p', { class: 'kp-solver-problem' });
    this.layersBox = h('fieldset', { class: 'kp-fieldset kp-layers' });
    this.fieldsBox = h('div', { class: 'kp-params' });
    this.el = h('div', { class: 'kp-params' }, this.variantRow, this.problem, this.obstacleNote, this.layersBox, this.fieldsBox);
    c.onChange(() => this.update());
    this.update();
  }

  private current(key: string, options: SolverOptions): number | string | boolean {
    if (key === 'iterationsPerFrame') return this.c.iterationsPerFrame;
    return (options as unknown as Record<string, number | string | boolean>)[key];
  }

  /** A labelled field for one option; `layer`: the layer whose value (or parameter) it edits. */
  private field(spec: OptionSpec, layer: LayerKey | null, help = true): { field: Field; node: HTMLElement } {
    const id = uid('param'), errId = `${id}-err`, helpId = `${id}-help`;
    const error = h('p', { id: errId, class: 'kp-field-error', role: 'alert' });
    let input: HTMLInputElement | HTMLSelectElement;
    let off: HTMLInputElement | null = null;
    if (spec.type === 'choice') {
      input = h('select', { id, class: 'kp-select', 'aria-describedby': `${helpId} ${errId}` },
        ...spec.choices!.map((ch) => h('option', { value: String(ch), text: String(ch) === '1' ? '+1 (up)' : String(ch) === '-1' ? '−1 (down)' : String(ch) })));
    } else {
      input = h('input', { id, type: 'text', inputmode: 'decimal', class: 'kp-input', autocomplete: 'off', spellcheck: 'false', 'aria-describedby': `${helpId} ${errId}` });
      input.addEventListener('keydown', (e) => { if ((e as KeyboardEvent).key === 'Enter') this.commit(field); });
      // Infinity is "off" (a layer's own value is switched by the layer's checkbox instead)
      if (spec.allowInfinity && spec.key !== layer) {
        off = h('input', { type: 'checkbox', 'aria-label': `${fieldLabel(spec)}: on` });
        off.addEventListener('change', () => this.commit(field));
      }
    }
    input.addEventListener('change', () => this.commit(field));
    const field: Field = { spec, input, off, error, layer };
    const unit = displayUnit(spec);
    const node = h('div', { class: 'kp-param' },
      h('label', { for: id, class: 'kp-field-label' }, fieldLabel(spec)),
      h('div', { class: 'kp-param-row' }, off ? h('label', { class: 'kp-toggle' }, off, h('span', {}, 'on')) : null, input, unit ? h('span', { class: 'kp-unit' }, unit) : null),
      help && spec.help ? h('p', { id: helpId, class: 'kp-help' }, spec.help) : null,
      error);
    return { field, node };
  }

  private build(): void {
    const c = this.c;
    this.builtFor = `${c.solver}|${c.mode}`;
    const info = SOLVER_INFO[c.solver];
    this.variantRow.hidden = !info.iterative;
    // one checkbox per layer the solver has (registry SOLVER_INFO.layers), in the registry's order
    this.layers = info.layers.map((key) => {
      const spec = LAYERS[key];
      const id = uid('layer'), helpId = `${id}-help`, reasonId = `${id}-why`;
      const box = h('input', { id, type: 'checkbox', 'aria-describedby': `${helpId} ${reasonId}` });
      box.addEventListener('change', () => c.setLayer(key, box.checked));
      const reason = h('p', { id: reasonId, class: 'kp-help' });
      const param = layerParameter(key);
      // the layer's own value (a clamp, a factor, a count): the layer's help says what it is
      const made = param ? this.field(param, key, param.key !== key) : null;
      return { key, box, reason, field: made?.field ?? null, node: h('div', { class: 'kp-layer' },
        h('label', { class: 'kp-check', for: id }, box, h('span', {}, spec.label)),
        h('p', { id: helpId, class: 'kp-help' }, spec.help, key === 'restarts' ? RESTARTS_HERE : ''),
        reason,
        made?.node ?? null) };
    });
    this.layersBox.hidden = this.layers.length === 0;
    this.layersBox.replaceChildren(
      h('legend', { class: 'kp-field-label' }, 'Layers: improvements beyond the lecture’s update'),
      ...this.layers.map((l) => l.node));
    const made = paramsFor(c.solver, c.mode).map((spec) => this.field(spec, null));
    this.fields = made.map((m) => m.field);
    const one = info.iterative ? [] : [h('p', { class: 'kp-note' }, 'The analytic solver has one behaviour: no variants, no layers.')];
    this.fieldsBox.replaceChildren(...one, ...made.map((m) => m.node));
  }

  private commit(f: Field): void {
    const { spec } = f;
    let value: number | string;
    if (spec.type === 'choice') value = f.input.value;
    else if (f.off && !f.off.checked) value = Infinity;
    else if (f.off && (f.input as HTMLInputElement).value.trim() === '') value = STARTING_VALUE[spec.key] ?? 1; // switched on, empty: a sensible start
    else {
      const n = parseNumber((f.input as HTMLInputElement).value, spec.allowInfinity);
      if (n === null) return this.fail(f, `${fieldLabel(spec)} must be a number; got ${JSON.stringify((f.input as HTMLInputElement).value.slice(0, 20))}.`);
      value = fromDisplay(spec, n);
    }
    const r = checkParam(spec, value);
    if (!r.ok) return this.fail(f, r.message);
    f.input.removeAttribute('aria-invalid');
    setText(f.error, '');
    this.c.setOptions({ [spec.key]: r.value } as Partial<SolverOptions>);
  }

  private fail(f: Field, message: string): void {
    f.input.setAttribute('aria-invalid', 'true');
    setText(f.error, `${message} The previous value is still used.`);
    f.error.scrollIntoView?.({ block: 'nearest' });
  }

  private show(f: Field, options: SolverOptions): void {
    if (document.activeElement === f.input || f.input.getAttribute('aria-invalid')) return;
    const v = this.current(f.spec.key, options);
    if (f.spec.type === 'choice') { f.input.value = String(v); return; }
    const off = v === Infinity || (f.layer !== null && f.layer === f.spec.key && !layerOn(options, f.layer));
    if (f.off) { f.off.checked = v !== Infinity; (f.input as HTMLInputElement).disabled = v === Infinity; }
    (f.input as HTMLInputElement).value = off ? '' : String(Number(toDisplay(f.spec, v as number).toPrecision(6)));
    (f.input as HTMLInputElement).placeholder = off ? 'off' : '';
  }

  update(): void {
    const c = this.c;
    if (`${c.solver}|${c.mode}` !== this.builtFor) this.build();
    const options = c.effectiveOptions();
    // the variant: Lecture, Enhanced, or Custom (shown, and chosen, only while a layer differs from the preset)
    const variant = c.variant;
    this.custom.hidden = variant !== 'custom';
    this.variant.value = variant;
    const avoiding = c.avoidsObstacles();
    for (const row of this.layers) {
      const spec = LAYERS[row.key];
      const forced = row.key === 'obstacleAvoidance' && avoiding;
      const needs = spec.requires && !layerOn(options, spec.requires) ? spec.requires : null;
      row.box.checked = forced || layerOn(options, row.key);
      row.box.disabled = forced || needs !== null;
      setText(row.reason, forced ? 'On because the scene has obstacles.' : needs ? `Needs “${LAYERS[needs].label}” on.` : '');
      row.reason.hidden = row.reason.textContent === '';
      if (row.field) {
        // the layer's own number (a clamp, a factor, a count) is edited while the layer is on; a layer's parameter always
        const own = row.field.spec.key === row.key;
        (row.field.input as HTMLInputElement).disabled = own && !row.box.checked;
        this.show(row.field, options);
      }
    }
    for (const f of this.fields) this.show(f, options);
    // notes: the page's own switch (obstacles), and a solver that cannot work on this chain
    const ignores = c.obstacles.length > 0 && SOLVER_INFO[c.solver].iterative && !hasLayer(c.solver, 'obstacleAvoidance');
    setText(this.obstacleNote, avoiding ? 'Obstacle avoidance is on because the scene has obstacles.'
      : ignores ? `${SOLVER_INFO[c.solver].label} has no obstacle avoidance: it ignores the obstacles (CCD and DLS avoid them).`
        : c.obstacles.length > 0 && !SOLVER_INFO[c.solver].iterative ? 'The analytic solver ignores the obstacles.' : '');
    this.obstacleNote.hidden = this.obstacleNote.textContent === '';
    setText(this.problem, c.solverProblem() ?? '');
    this.problem.hidden = this.problem.textContent === '';
  }
}
