/**
 * The solver options the page lets a user set, read from the core's registry
 * (src/core/ik/registry.ts: OPTIONS, checkOption, SOLVER_INFO): labels, help, units, ranges and the
 * students' messages all come from there. The page adds only what is the page's own: the live-IK
 * budget (iterationsPerFrame), how a value is shown (degrees for radians, a step for the field) and
 * which fields the parameter panel shows for a solver. Used by the parameter panel, the URL reader
 * and the controller alike. Values are in the core's units (radians, metres).
 */
import {
  OPTIONS, SOLVER_INFO, checkOption, mapLegacyOptions,
  type LayerKey, type OptionKey, type OptionSpec,
} from '../core/ik/registry';
import type { SolverName, SolverOptions } from '../core/ik/types';

type ParamKey = OptionKey | 'iterationsPerFrame';

export const ITERATIONS_PER_FRAME_DEFAULT = 1000;

/** The page's own option (live IK's budget per frame), in the registry's shape. */
export const ITERATIONS_PER_FRAME: OptionSpec = {
  key: 'iterationsPerFrame' as OptionKey, label: 'Iterations per frame (live IK)', help: 'Live IK spends at most this many iterations (and 7 ms, with the scene update) per frame.',
  type: 'integer', unit: '', min: 1, max: 1000, default: ITERATIONS_PER_FRAME_DEFAULT,
};

/** The options the page accepts besides the registry's: the page's own, and today's renamed ones (mapped by mapLegacyOptions). */
export const PAGE_OPTION_KEYS: readonly string[] = ['iterationsPerFrame', 'dampingMode'];

/**
 * Field names the panel had before the registry, kept so that scripts and tests that find a field
 * by its accessible name keep working (the registry calls maxStep "Max change per iteration").
 */
const KEPT_FIELD_LABELS: Partial<Record<ParamKey, string>> = { maxStep: 'Max angle per iteration' };

/** The spec of an option the page knows, or undefined. */
function specOf(key: string): OptionSpec | undefined {
  if (key === 'iterationsPerFrame') return ITERATIONS_PER_FRAME;
  return (OPTIONS as Record<string, OptionSpec>)[key];
}

/** A field's label in the panel. */
export function fieldLabel(spec: OptionSpec): string {
  return KEPT_FIELD_LABELS[spec.key as ParamKey] ?? spec.label;
}

/** The numeric parameter that goes with a layer, edited in the field under its checkbox (the layer's own value, or its parameter). */
export function layerParameter(key: LayerKey): OptionSpec | null {
  if (key === 'ccdLookahead') return OPTIONS.lookaheadMaxVariables;
  const spec = OPTIONS[key];
  return spec.type === 'number' || spec.type === 'integer' ? spec : null;
}

/**
 * The fields of the parameter panel for a solver, in order: the method's own parameters (registry
 * SOLVER_INFO.params), then the loop's tolerance and iteration cap, then (live IK) the frame budget.
 * The layers' numeric values sit with their checkboxes (layerParameter).
 */
export function paramsFor(solver: SolverName, mode: string): OptionSpec[] {
  const out = SOLVER_INFO[solver].params.map((k) => OPTIONS[k]);
  if (SOLVER_INFO[solver].iterative) out.push(OPTIONS.tolerance, OPTIONS.maxIterations);
  if (mode === 'ik') out.push(ITERATIONS_PER_FRAME);
  return out;
}

/** Checks one value (core units) against its spec: the registry's checkOption and its messages. */
export const checkParam = checkOption;

type PageOptions = Partial<SolverOptions> & { iterationsPerFrame?: number };

/**
 * Validates a set of user options (a script's, a link's, a widget's); returns the good ones and a
 * message per bad one (the bad ones are dropped, so the previous or default value stays). Today's
 * renamed options are mapped first (`dampingMode`, registry mapLegacyOptions).
 */
export function checkOptions(input: Record<string, unknown>): { options: PageOptions; messages: string[] } {
  const options: Record<string, unknown> = {};
  const messages: string[] = [];
  let given: Record<string, unknown> = input;
  if ('dampingMode' in input) {
    given = mapLegacyOptions(input);
    if ('dampingMode' in given) {
      messages.push(`Damping mode (an older option) must be "adaptive" or "fixed"; got ${JSON.stringify(String(given.dampingMode).slice(0, 30))}.`);
      const { dampingMode: _unused, ...rest } = given;
      given = rest;
    }
  }
  for (const [key, value] of Object.entries(given)) {
    if (value === undefined) continue;
    const spec = specOf(key);
    if (!spec) { messages.push(`There is no solver option called ${JSON.stringify(key.slice(0, 30))}.`); continue; }
    if (key === 'variant' && value === 'custom') {
      messages.push('The variant is "lecture" or "enhanced" ("custom" is what the page calls a variant whose layers were changed: set the layers themselves). The lecture variant is used.');
      continue;
    }
    const r = checkOption(spec, value);
    if (r.ok) options[key] = r.value;
    else messages.push(key === 'variant' ? `${r.message} The lecture variant is used.` : r.message);
  }
  return { options: options as PageOptions, messages };
}

/** Display value of a parameter (degrees for angles; a value in radians or metres, per joint variable, stays as it is). */
export function toDisplay(spec: OptionSpec, v: number): number {
  return spec.unit === 'rad' ? (v * 180) / Math.PI : v;
}

export function fromDisplay(spec: OptionSpec, v: number): number {
  return spec.unit === 'rad' ? (v * Math.PI) / 180 : v;
}

/** The unit shown beside a field. */
export function displayUnit(spec: OptionSpec): string {
  return spec.unit === 'rad' ? '°' : spec.unit === 'm' ? 'm' : spec.unit === 'm|rad' ? 'rad/m' : '';
}
