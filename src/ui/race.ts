/**
 * Race entries: a solver, which runs the page's variant ('ccd'), or a solver and a variant
 * ('ccd:enhanced'). Read by the link reader (./urlState.ts) and the app (configuration.ts checkConfig for a load, controller.ts setRace). No DOM.
 */
import { describeValue } from '../core/chain/wording';
import { VARIANTS } from '../core/ik/registry';
import { SOLVER_NAMES, type SolverName, type Variant } from '../core/ik/types';
import type { RaceEntry } from './model';

/** One race entry read: 'ccd' (the page's variant) or 'ccd:enhanced'; a string is the message for a bad one. */
export function parseRaceEntry(entry: unknown): { solver: SolverName; variant: Variant | null } {
  const r = readRaceEntry(entry);
  if (typeof r === 'string') throw new Error(r);
  return r;
}

function readRaceEntry(entry: unknown): { solver: SolverName; variant: Variant | null } | string {
  if (typeof entry !== 'string') return `A race entry is a solver name such as "ccd", or a solver and a variant such as "ccd:enhanced"; got ${describeValue(entry)}.`;
  const [name, variant, ...rest] = entry.split(':');
  if (!(SOLVER_NAMES as readonly string[]).includes(name)) return `The race entry ${describeValue(entry)} names no solver; the solvers are ${SOLVER_NAMES.join(', ')}.`;
  if (variant === undefined) return { solver: name as SolverName, variant: null };
  if (rest.length > 0 || !(VARIANTS as readonly string[]).includes(variant)) return `The race entry ${describeValue(entry)} asks for the variant ${describeValue(entry.slice(name.length + 1))}; a variant is lecture or enhanced (for example "ccd:enhanced").`;
  return { solver: name as SolverName, variant: variant as Variant };
}

/** The good entries of a race (two to four, no repeats; null when fewer than two are left) and a message per bad one. */
export function checkRace(race: unknown, analyticOk: boolean): { entries: RaceEntry[] | null; messages: string[] } {
  const messages: string[] = [];
  if (!Array.isArray(race)) return { entries: null, messages: [`A race is a list of two to four solvers; got ${describeValue(race)}.`] };
  const out: RaceEntry[] = [];
  for (const entry of race.slice(0, 16)) {
    const r = readRaceEntry(entry);
    if (typeof r === 'string') { messages.push(r); continue; }
    if (r.solver === 'analytic' && !analyticOk) { messages.push('The analytic solver cannot join a race on this chain.'); continue; }
    const key = (r.variant ? `${r.solver}:${r.variant}` : r.solver) as RaceEntry;
    if (!out.includes(key)) out.push(key);
  }
  if (out.length > 4) { messages.push(`A race takes at most four solvers; the first four race (${out.slice(0, 4).join(', ')}).`); out.length = 4; }
  return { entries: out.length >= 2 ? out : null, messages };
}
