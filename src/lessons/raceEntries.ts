/**
 * The `entries` of a race widget: solvers (or one solver with different options) separated by
 * semicolons, e.g.  entries="ccd; ccd ccdLookahead=true; dls lambda=0.3; fabrik". Each entry runs
 * the lecture variant unless it names `variant=enhanced` or a layer (every option of the core's
 * registry is accepted by its name, src/core/ik/registry.ts OPTIONS), plus `label='…'` and
 * `locked=j1,j2` (joints the entry may not move). And the race's `vary` setting: a slider for one
 * option, e.g. vary="lambda 0.02 1", which moves that option in every entry that sets it.
 * Pure: the build checks them (unknown solver or option → an error at the lesson's line) and the
 * widget runs them.
 */
import { parseAttributes, parseNumberWithPi } from './attributes';
import { checkOptionsFor, layerName, parseOptionValue } from './solverSettings';
import { OPTIONS, SOLVER_INFO, SOLVER_NAMES_IN_MENU_ORDER, checkOption, type LayerKey, type OptionKey } from '../core/ik/registry';
import type { SolverName, SolverOptions } from '../core/ik/types';

export interface RaceEntry {
  solver: SolverName;
  options: Partial<SolverOptions>;
  label: string;
  /** joints this entry may not move (the lecture's "restricting DoF"), by name */
  locked: string[];
}

const NAMES: readonly string[] = SOLVER_NAMES_IN_MENU_ORDER;

/** How an option reads in an entry's label: "damping 0.1", "look-ahead", "enhanced". */
function describe(key: string, raw: string): string {
  if (key === 'locked') return `${raw} locked`;
  if (key === 'variant') return raw;
  if (OPTIONS[key as OptionKey]?.layer && raw === 'true') return layerName(key as LayerKey);
  return `${key} ${raw}`;
}

export function parseRaceEntries(text: string): RaceEntry[] {
  const entries = text.split(';').map((x) => x.trim()).filter(Boolean).map((part) => {
    const { positional, named } = parseAttributes(part);
    const solver = positional[0];
    if (!solver || !NAMES.includes(solver)) throw new Error(`race entry "${part}": start with a solver name (${NAMES.join(', ')})`);
    if (positional.length > 1) throw new Error(`race entry "${part}": unexpected "${positional[1]}" (write key=value)`);
    const options: Record<string, number | string | boolean> = {};
    const locked = named.locked ? named.locked.split(',').map((x) => x.trim()).filter(Boolean) : [];
    const keys = Object.keys(named).filter((k) => k !== 'label' && k !== 'locked');
    try {
      checkOptionsFor(solver as SolverName, keys);
      for (const key of keys) options[key] = parseOptionValue(key, named[key]);
    } catch (error) {
      throw new Error(`race entry "${part}": ${(error as Error).message}`);
    }
    const details = Object.entries(named).filter(([k]) => k !== 'label').map(([k, v]) => describe(k, v)).join(', ');
    const short = SOLVER_INFO[solver as SolverName].short;
    return { solver: solver as SolverName, options: options as Partial<SolverOptions>, locked, label: named.label ?? (details ? `${short}, ${details}` : short) };
  });
  if (entries.length === 0) throw new Error('a race needs at least one entry');
  if (entries.length > 8) throw new Error('a race takes at most 8 entries');
  return entries;
}

/** A race's slider for one option: its key and range; it moves the option in the entries that set it. */
export interface RaceVary {
  key: OptionKey;
  min: number;
  max: number;
  step: number;
  /** the entries (indices) whose option the slider moves */
  entries: number[];
}

/** `vary="lambda 0.02 1"` (option, min, max, optionally the step; default: a hundredth of the range). */
export function parseRaceVary(text: string, entries: readonly RaceEntry[]): RaceVary {
  const [key, ...numbers] = text.trim().split(/\s+/);
  const spec = OPTIONS[key as OptionKey];
  if (!spec || (spec.type !== 'number' && spec.type !== 'integer')) throw new Error(`vary="${text}": name a numeric solver option first, e.g. vary="lambda 0.02 1"`);
  const [min, max, step] = numbers.map(parseNumberWithPi);
  if (!(numbers.length === 2 || numbers.length === 3) || !Number.isFinite(min) || !Number.isFinite(max) || !(max > min)) {
    throw new Error(`vary="${text}": give the option's range as two numbers, smallest first (and optionally the step)`);
  }
  for (const x of [min, max]) {
    const checked = checkOption(spec, x);
    if (!checked.ok) throw new Error(`vary="${text}": ${checked.message}`);
  }
  const using = entries.map((e, k) => (e.options[key as OptionKey] !== undefined ? k : -1)).filter((k) => k >= 0);
  if (using.length === 0) throw new Error(`vary="${text}": no entry sets ${key} (write e.g. "dls ${key}=${min}" in entries: the slider starts at that value)`);
  const s = numbers.length === 3 ? step : (max - min) / 100;
  if (!(s > 0)) throw new Error(`vary="${text}": the step must be greater than 0`);
  return { key: key as OptionKey, min, max, step: s, entries: using };
}
