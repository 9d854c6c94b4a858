/**
 * The solver's options: setting them (checked by the registry's rules, src/ui/params.ts checkOptions),
 * the Variant box, a layer's checkbox; and each lane's name and the problem its solver has with the
 * chain. The Controller's methods of the same names call these.
 */
import { LAYERS, LAYER_KEYS, SOLVER_INFO, VARIANTS, lectureStep, presetOptions, type LayerKey } from '../core/ik/registry';
import type { SolverOptions, Variant } from '../core/ik/types';
import { describeValue } from '../core/chain/wording';
import { capitalise } from './wording';
import type { Controller } from './controller';
import { checkOptions } from '../ui/params';

/** What the options' actions read of the controller and call on it; they change `options` and `iterationsPerFrame`. */
type OptionsHost = Pick<Controller, 'lanes' | 'race' | 'laneVariant' | 'laneOptions' | 'solverProblem' | 'message' | 'pause' | 'changed'>
  & Pick<Controller, 'options' | 'iterationsPerFrame'>;

/** Sets solver options (validated: bad values get a message and the previous value stays). */
export function setOptions(c: OptionsHost, partial: Record<string, unknown>): boolean {
  const { options, messages } = checkOptions(partial);
  for (const m of messages) c.message(m);
  if (messages.length) { c.changed(false); return false; }
  const { iterationsPerFrame, ...rest } = options;
  if (iterationsPerFrame !== undefined) c.iterationsPerFrame = iterationsPerFrame;
  c.options = tidyOptions({ ...c.options, ...rest });
  refreshOptions(c);
  return true;
}

/** The Variant box: every layer back to the preset of `variant` (the other options stay). */
export function setVariant(c: OptionsHost, variant: Variant): void {
  if (!(VARIANTS as readonly unknown[]).includes(variant)) { c.message(`The variant must be 'lecture' or 'enhanced'; got ${describeValue(variant)}.`); c.changed(false); return; }
  c.options = { ...withoutLayers(c.options), variant };
  refreshOptions(c);
}

/**
 * A layer's checkbox: on sets the layer's `on` value (registry LAYERS; a numeric layer's field then
 * edits it), off its `off` value, and switches off the layers that need it.
 */
export function setLayer(c: OptionsHost, key: LayerKey, on: boolean): void {
  const spec = LAYERS[key];
  if (!spec) { c.message(`There is no layer called ${describeValue(key)}.`); return; }
  const patch: Record<string, unknown> = { [key]: on ? spec.on : spec.off };
  if (!on) for (const k of LAYER_KEYS) if (LAYERS[k].requires === key) patch[k] = LAYERS[k].off;
  setOptions(c, patch);
}

/** Every lane's session takes the options again (a new run from the pose shown). */
function refreshOptions(c: OptionsHost): void {
  c.pause();
  c.lanes.forEach((l, i) => { l.session.setOptions(c.laneOptions(l.session.solverName, l.variant)); reportSolverProblem(c, i); });
  c.changed();
}

/** A lane's name: the solver's short name, with its variant when another lane runs the same solver ("CCD (enhanced)"). */
export function laneLabel(c: OptionsHost, i: number): string {
  const l = c.lanes[i];
  if (!l) return '';
  const name = SOLVER_INFO[l.session.solverName].short;
  const twin = c.lanes.some((o, j) => j !== i && o.session.solverName === l.session.solverName);
  return twin ? `${name} (${c.laneVariant(i)})` : name;
}

/**
 * The message of a lane whose solver cannot work on this chain (the session's solverError, e.g.
 * lecture FABRIK on a prismatic joint), with the way out; null when it works.
 */
export function solverProblem(c: OptionsHost, i: number): string | null {
  const s = c.lanes[i]?.session;
  const error = s?.solverError;
  if (!s || !error) return null;
  // the lecture variant refuses some chains (FABRIK: joints other than hinges, pose goals) that the enhanced one solves
  const fix = lectureStep(s.solverName, s.options) && s.worksEnhanced() ? ' Choose Enhanced in the Variant box (Solver panel) to solve this chain with it.' : '';
  return `${c.race ? laneLabel(c, i) : SOLVER_INFO[s.solverName].label}: ${capitalise(error)}${fix}`;
}

/** Tells lane i's solver problem (a solver that cannot work on this chain), if there is one. */
export function reportSolverProblem(c: Pick<Controller, 'solverProblem' | 'message'>, i: number): void {
  const m = c.solverProblem(i);
  if (m) c.message(m);
}

/** The options without the layers (the Variant box and a variant given to load() put the preset's back). */
export function withoutLayers(options: Partial<SolverOptions>): Partial<SolverOptions> {
  const out = { ...options } as Record<string, unknown>;
  for (const k of LAYER_KEYS) delete out[k];
  return out as Partial<SolverOptions>;
}

/** The options of a lane's entry: the page's, or (an entry naming a variant) that variant's preset with the page's other options. */
export function entryOptions(options: Partial<SolverOptions>, variant: Variant | null): Partial<SolverOptions> {
  return variant ? { ...withoutLayers(options), variant } : options;
}

/** Layers set to their preset's value are not kept as explicit options (so links stay short and the Variant box reads the preset's name). */
export function tidyOptions(options: Partial<SolverOptions>): Partial<SolverOptions> {
  const preset = presetOptions(options.variant === 'enhanced' ? 'enhanced' : 'lecture') as unknown as Record<string, unknown>;
  const out = { ...options } as Record<string, unknown>;
  for (const k of LAYER_KEYS) if (k in out && out[k] === preset[k]) delete out[k];
  return out as Partial<SolverOptions>;
}
