/**
 * The kinematic equations of motion ("suvat"), lecture 02, slide "Kinematic equations of motion".
 *
 * Variables (SI units), all along one straight line:
 *   s  displacement from the start, m (signed: "distance" on the slide, but it can be negative)
 *   u  initial velocity, m/s
 *   v  final velocity (at time t), m/s
 *   a  acceleration, m/s² — constant ("Important: valid for constant acceleration")
 *   t  time since the start, s (t ≥ 0)
 *
 * The slide's four equations, numbered as in every comment below:
 *   (1) s = t(u + v)/2
 *   (2) v = u + at
 *   (3) s = ut + ½at²
 *   (4) v² = u² + 2as
 *
 * Knowing any three of the five variables fixes the motion, up to a choice of sign: (4) and (3) are
 * quadratic, so a ball thrown up passes a height twice (once rising, once falling). `solveSuvat`
 * returns every real solution with t ≥ 0, or throws a `SuvatError` saying why there is none or why
 * there are infinitely many.
 *
 * No DOM and no three.js here: this is pure math, run under test in Node.
 */

/** The five suvat variables, in the order of the name. */
export type SuvatVariable = 's' | 'u' | 'v' | 'a' | 't';

export const SUVAT_VARIABLES: readonly SuvatVariable[] = ['s', 'u', 'v', 'a', 't'];

/** What is known: any three (or more) of the five variables; leave the others out (or undefined). */
export type SuvatKnown = Partial<Record<SuvatVariable, number>>;

/** One complete motion: all five variables (m, m/s, m/s, m/s², s). */
export interface SuvatSolution {
  readonly s: number;
  readonly u: number;
  readonly v: number;
  readonly a: number;
  readonly t: number;
}

interface SuvatResult {
  /** Every real solution with t ≥ 0, sorted by t (one or two of them). Never empty. */
  readonly solutions: readonly SuvatSolution[];
  /** How the unknowns were found, and anything dropped (e.g. a root with t < 0), for the reader. */
  readonly notes: readonly string[];
}

/**
 * Why a suvat problem has no answer:
 * - 'invalid-input': a value is not a finite number, t < 0, or a key is not one of s, u, v, a, t;
 * - 'under-determined': fewer than three known, or a degenerate case with infinitely many solutions;
 * - 'inconsistent': no real solution with t ≥ 0 (e.g. v² < 0), or given values contradict each other.
 */
type SuvatErrorKind = 'invalid-input' | 'under-determined' | 'inconsistent';

export class SuvatError extends Error {
  override readonly name = 'SuvatError';
  readonly kind: SuvatErrorKind;
  /** The variable at fault, when there is one (e.g. the one that is NaN). */
  readonly variable: SuvatVariable | undefined;

  constructor(kind: SuvatErrorKind, message: string, variable?: SuvatVariable) {
    super(message);
    this.kind = kind;
    this.variable = variable;
  }
}

/** Tolerance of the consistency check when more than three values are given (relative, per equation). */
const SUVAT_CONSISTENCY_TOLERANCE = 1e-9;

/**
 * A negative discriminant this small (relative to the size of its terms) is rounding error in a
 * double root — e.g. s given exactly at the top of a throw — and is treated as zero.
 */
const DISCRIMINANT_ROUNDING = 1e-12;

/**
 * Real roots of A·x² + B·x + C = 0 (A ≠ 0), distinct and sorted ascending: [], [x] or [x1, x2].
 *
 * The school formula (−B ± √disc)/(2A) loses every digit of the small root when B² ≫ |4AC|
 * (−B + √disc subtracts two nearly equal numbers). Instead (Numerical Recipes §5.6):
 *   q  = −½(B + sign(B)·√disc)      // B and sign(B)·√disc have the same sign: no cancellation
 *   x1 = q / A,   x2 = C / q        // since x1·x2 = C/A
 */
export function quadraticRoots(A: number, B: number, C: number): number[] {
  if (A === 0) throw new RangeError('quadraticRoots: A must be non-zero (the equation is linear)');
  let disc = B * B - 4 * A * C;
  if (disc < 0) {
    if (disc < -DISCRIMINANT_ROUNDING * (B * B + Math.abs(4 * A * C))) return [];
    disc = 0;
  }
  if (disc === 0) return [-B / (2 * A) + 0]; // a double root (+ 0 turns −0 into 0)
  const q = -0.5 * (B + (B >= 0 ? 1 : -1) * Math.sqrt(disc));
  // q = 0 only if B = 0 and disc = 0, handled above
  const x1 = q / A + 0;
  const x2 = C / q + 0;
  return x1 < x2 ? [x1, x2] : [x2, x1];
}

/**
 * How far a motion is from satisfying each of the four equations, relative to the size of the
 * terms of that equation: |lhs − rhs| / max|term| (0 when all terms are 0). Order: (1), (2), (3), (4).
 */
export function suvatResiduals(m: SuvatSolution): [number, number, number, number] {
  const { s, u, v, a, t } = m;
  return [
    relative(s - (t * (u + v)) / 2, s, (t * u) / 2, (t * v) / 2), // (1) s = t(u + v)/2
    relative(v - u - a * t, v, u, a * t), //                           (2) v = u + at
    relative(s - u * t - 0.5 * a * t * t, s, u * t, 0.5 * a * t * t), // (3) s = ut + ½at²
    relative(v * v - u * u - 2 * a * s, v * v, u * u, 2 * a * s), //    (4) v² = u² + 2as
  ];
}

function relative(difference: number, ...terms: number[]): number {
  let scale = 0;
  for (const term of terms) scale = Math.max(scale, Math.abs(term));
  return scale === 0 ? Math.abs(difference) : Math.abs(difference) / scale;
}

const EQUATIONS = ['(1) s = t(u + v)/2', '(2) v = u + at', '(3) s = ut + ½at²', '(4) v² = u² + 2as'];

/**
 * Solves the kinematic equations for constant acceleration (slide "Kinematic equations of motion").
 *
 * Give any three of s, u, v, a, t; the other two are found. Given more than three, they are checked
 * for consistency (each equation to 1e-9 relative) and the matching solutions are returned.
 *
 * @example solveSuvat({ u: 10, a: -9.81, s: 3 }) // a ball thrown up at 10 m/s passes 3 m twice:
 *   // solutions ≈ [{ t: 0.366, v: 6.41, … }, { t: 1.67, v: -6.41, … }]
 * @throws SuvatError when the input is invalid, under-determined or inconsistent (see SuvatErrorKind).
 */
export function solveSuvat(known: SuvatKnown): SuvatResult {
  const given = readKnown(known);
  const names = SUVAT_VARIABLES.filter((name) => given[name] !== undefined);
  if (names.length < 3) {
    const got = names.length === 0 ? 'none' : `${names.length} (${names.join(', ')})`;
    throw new SuvatError(
      'under-determined',
      `Under-determined: need three of the five variables s, u, v, a, t to find the other two; got ${got}.`,
    );
  }
  if (names.length === 3) return solveThree(given as Record<SuvatVariable, number>, names);
  return solveMoreThanThree(given, names);
}

/** Checks every value: undefined means unknown; anything else must be a finite number, and t ≥ 0. */
function readKnown(known: SuvatKnown): SuvatKnown {
  if (typeof known !== 'object' || known === null) {
    throw new SuvatError('invalid-input', `Invalid input: expected an object such as { u: 10, a: -9.81, t: 1 }.`);
  }
  const given: SuvatKnown = {};
  for (const [key, value] of Object.entries(known) as [string, unknown][]) {
    if (!(SUVAT_VARIABLES as readonly string[]).includes(key)) {
      throw new SuvatError('invalid-input', `Invalid input: unknown variable '${key}' (expected s, u, v, a or t).`);
    }
    const name = key as SuvatVariable;
    if (value === undefined) continue;
    if (typeof value !== 'number' || !Number.isFinite(value)) {
      throw new SuvatError('invalid-input', `Invalid input: ${name} must be a finite number, got ${describe(value)}.`, name);
    }
    if (name === 't' && value < 0) {
      throw new SuvatError(
        'invalid-input',
        `Invalid input: t must be ≥ 0 (time since the start of the motion, in s), got ${fmt(value)}.`,
        't',
      );
    }
    given[name] = value + 0; // + 0 turns −0 into 0
  }
  return given;
}

function describe(value: unknown): string {
  if (typeof value === 'string') return `the string ${JSON.stringify(value)}`;
  if (typeof value === 'number') return String(value); // NaN, Infinity, -Infinity
  if (value === null) return 'null';
  return `a value of type ${typeof value}`;
}

/** A number for a message: 4 significant digits, no trailing zeros. */
function fmt(x: number): string {
  return String(Number(x.toPrecision(4)));
}

// ---------------------------------------------------------------------------------------------
// Exactly three known: one small solver per pair of unknowns (10 cases)
// ---------------------------------------------------------------------------------------------

/** A solver's answer before t < 0 roots are dropped. */
interface Candidates {
  readonly candidates: SuvatSolution[];
  readonly notes: string[];
}

type Known = Record<SuvatVariable, number>;
type CaseSolver = (k: Known) => Candidates;

const underDetermined = (message: string) => new SuvatError('under-determined', `Under-determined: ${message}`);
const inconsistent = (message: string) => new SuvatError('inconsistent', `Inconsistent: ${message}`);

/** t = 0 in the cases that divide by t: nothing moves and no velocity changes in zero time. */
function zeroTime(s: number, free: string): never {
  if (s !== 0) throw inconsistent(`t = 0 but s = ${fmt(s)} m: the particle cannot move in zero time.`);
  throw underDetermined(`t = 0 and s = 0: no time passes, so ${free} can be anything.`);
}

/** The solver for each set of three known variables, keyed by their names in s-u-v-a-t order. */
const CASES: Record<string, CaseSolver> = {
  // known u, a, t → s, v: direct substitution
  uat: ({ u, a, t }) => ({
    candidates: [{ s: u * t + 0.5 * a * t * t, u, v: u + a * t, a, t }],
    notes: ['v = u + at (2); s = ut + ½at² (3).'],
  }),

  // known v, a, t → s, u
  vat: ({ v, a, t }) => ({
    // u from (2); then (1) with u = v − at gives s = vt − ½at²
    candidates: [{ s: v * t - 0.5 * a * t * t, u: v - a * t, v, a, t }],
    notes: ['u = v − at (2); s = vt − ½at² (from (1) with u = v − at).'],
  }),

  // known u, v, t → s, a
  uvt: ({ u, v, t }) => {
    if (t === 0) {
      if (u !== v) throw inconsistent(`t = 0 but u ≠ v: the velocity cannot change in zero time.`);
      throw underDetermined(`t = 0 and u = v: no time passes, so a can be anything.`);
    }
    return {
      candidates: [{ s: (t * (u + v)) / 2, u, v, a: (v - u) / t, t }],
      notes: ['a = (v − u)/t (2); s = t(u + v)/2 (1).'],
    };
  },

  // known u, v, a → s, t
  uva: ({ u, v, a }) => {
    if (a === 0) {
      if (u !== v) throw inconsistent(`a = 0 but u ≠ v: without acceleration the velocity cannot change.`);
      throw underDetermined(`a = 0 and u = v: the velocity never changes, so t (and s = ut) can be anything.`);
    }
    // t from (2); s from (4) written as (v − u)(v + u)/(2a), which avoids the cancellation in v² − u²
    return {
      candidates: [{ s: ((v - u) * (v + u)) / (2 * a), u, v, a, t: (v - u) / a }],
      notes: ['t = (v − u)/a (2); s = (v² − u²)/(2a) (4).'],
    };
  },

  // known s, a, t → u, v
  sat: ({ s, a, t }) => {
    if (t === 0) zeroTime(s, 'u (= v)');
    // (3) gives u; (2) then gives v. Their mean s/t is the average velocity, as in (1).
    return {
      candidates: [{ s, u: s / t - 0.5 * a * t, v: s / t + 0.5 * a * t, a, t }],
      notes: ['u = s/t − ½at (3); v = u + at = s/t + ½at (2).'],
    };
  },

  // known s, v, t → u, a
  svt: ({ s, v, t }) => {
    if (t === 0) zeroTime(s, 'a (with u = v)');
    const u = (2 * s) / t - v; // (1)
    return {
      candidates: [{ s, u, v, a: (2 * (v * t - s)) / (t * t), t }], // (2) a = (v − u)/t with u from (1)
      notes: ['u = 2s/t − v (1); a = (v − u)/t = 2(vt − s)/t² (2).'],
    };
  },

  // known s, u, t → v, a
  sut: ({ s, u, t }) => {
    if (t === 0) zeroTime(s, 'a (with v = u)');
    return {
      candidates: [{ s, u, v: (2 * s) / t - u, a: (2 * (s - u * t)) / (t * t), t }],
      notes: ['v = 2s/t − u (1); a = 2(s − ut)/t² (3).'],
    };
  },

  // known s, u, a → v, t: the quadratic case (a thrown ball passes a height twice)
  sua: ({ s, u, a }) => {
    if (a === 0) {
      // uniform motion: s = ut (3), v = u (2)
      if (u !== 0) return { candidates: [{ s, u, v: u, a, t: s / u }], notes: ['a = 0: uniform motion, v = u and t = s/u (3).'] };
      if (s !== 0) throw inconsistent(`a = 0 and u = 0: the particle never moves, so it never reaches s = ${fmt(s)} m.`);
      throw underDetermined(`a = 0, u = 0 and s = 0: the particle stays where it is, so t can be anything.`);
    }
    // (3) as a quadratic in t: ½a·t² + u·t − s = 0, times 2 (so that A = a, never ½a rounded to 0):
    // a·t² + 2u·t − 2s = 0; its discriminant 4(u² + 2as) is 4v², as in (4)
    const roots = quadraticRoots(a, 2 * u, -2 * s);
    if (roots.length === 0) {
      throw inconsistent(
        `v² = u² + 2as = ${fmt(u * u + 2 * a * s)} < 0 (4): the particle never reaches s = ${fmt(s)} m.`,
      );
    }
    return {
      candidates: roots.map((t) => ({ s, u, v: u + a * t, a, t })),
      notes: [
        roots.length === 2
          ? 'Solved ½at² + ut − s = 0 (3) for t: two roots, so v = u + at (2) is ±√(u² + 2as) (4).'
          : 'Solved ½at² + ut − s = 0 (3) for t: a double root (v = 0 there); v = u + at (2).',
      ],
    };
  },

  // known s, v, a → u, t: the quadratic case seen from the end of the motion
  sva: ({ s, v, a }) => {
    if (a === 0) {
      // (2) gives u = v; (1) gives s = vt
      if (v !== 0) return { candidates: [{ s, u: v, v, a, t: s / v }], notes: ['a = 0: uniform motion, u = v and t = s/v (1).'] };
      if (s !== 0) throw inconsistent(`a = 0 and v = 0: the particle never moves, so it cannot have moved s = ${fmt(s)} m.`);
      throw underDetermined(`a = 0, v = 0 and s = 0: the particle stays where it is, so t can be anything.`);
    }
    // s = vt − ½at² (from (1) with u = v − at) as a quadratic in t, times 2: −a·t² + 2v·t − 2s = 0
    const roots = quadraticRoots(-a, 2 * v, -2 * s);
    if (roots.length === 0) {
      throw inconsistent(
        `u² = v² − 2as = ${fmt(v * v - 2 * a * s)} < 0 (4): no initial velocity reaches v = ${fmt(v)} m/s at s = ${fmt(s)} m.`,
      );
    }
    return {
      candidates: roots.map((t) => ({ s, u: v - a * t, v, a, t })),
      notes: [
        roots.length === 2
          ? 'Solved −½at² + vt − s = 0 for t (from (1) and (2)): two roots, so u = v − at (2) is ±√(v² − 2as) (4).'
          : 'Solved −½at² + vt − s = 0 for t (from (1) and (2)): a double root (u = 0); u = v − at (2).',
      ],
    };
  },

  // known s, u, v → a, t
  suv: ({ s, u, v }) => {
    if (u + v === 0) {
      // the average velocity (u + v)/2 is zero, so (1) says s = 0 whatever t is
      if (s !== 0) throw inconsistent(`u = −v, so s = t(u + v)/2 = 0 (1), but s = ${fmt(s)} m.`);
      if (u === 0) throw underDetermined(`s = 0 and u = v = 0: a particle at rest, so a and t can be anything.`);
      throw underDetermined(
        `s = 0 and u = −v: the particle comes back to its start with reversed velocity, but only at = v − u (2) is known, not a and t.`,
      );
    }
    const t = (2 * s) / (u + v); // (1)
    if (t === 0) {
      // s = 0 with u + v ≠ 0
      if (u !== v) throw inconsistent(`s = 0 and u + v ≠ 0 give t = 0 (1), but the velocity cannot change from u to v in zero time.`);
      throw underDetermined(`s = 0 and u = v give t = 0 (1): no time passes, so a can be anything.`);
    }
    // a from (4): (v² − u²)/(2s), written as (v − u)(v + u)/(2s)
    return {
      candidates: [{ s, u, v, a: ((v - u) * (v + u)) / (2 * s), t }],
      notes: ['t = 2s/(u + v) (1); a = (v² − u²)/(2s) (4).'],
    };
  },
};

function solveThree(k: Known, names: SuvatVariable[]): SuvatResult {
  const solve = CASES[names.join('')];
  const { candidates, notes } = solve(k);
  const solutions = keepPhysical(candidates, notes);
  if (solutions.length === 2) notes.push(twoSolutionsNote(names, solutions));
  return { solutions, notes };
}

/**
 * Keeps the physically meaningful candidates: finite, with t ≥ 0; sorted by t; duplicates removed.
 * Says in `notes` what was dropped; throws if nothing is left.
 */
function keepPhysical(candidates: SuvatSolution[], notes: string[]): SuvatSolution[] {
  const kept: SuvatSolution[] = [];
  const dropped: number[] = [];
  for (const c of candidates) {
    const m = { s: c.s + 0, u: c.u + 0, v: c.v + 0, a: c.a + 0, t: c.t + 0 }; // −0 → 0
    if (![m.s, m.u, m.v, m.a, m.t].every(Number.isFinite)) {
      notes.push('Dropped a solution that is not a finite number (it overflowed: the motion never gets there).');
    } else if (m.t < 0) {
      dropped.push(m.t);
    } else if (!kept.some((k) => sameMotion(k, m))) {
      kept.push(m);
    }
  }
  for (const t of dropped) {
    notes.push(`Dropped the solution with t = ${fmt(t)} s < 0: it lies before the motion started.`);
  }
  if (kept.length === 0) {
    const times = dropped.map((t) => `t = ${fmt(t)} s`).join(' and ');
    throw inconsistent(`no solution with t ≥ 0${times ? ` (the equations give only ${times}, before the motion started)` : ''}.`);
  }
  return kept.sort((p, q) => p.t - q.t);
}

function sameMotion(p: SuvatSolution, q: SuvatSolution): boolean {
  return SUVAT_VARIABLES.every((name) => Math.abs(p[name] - q[name]) <= 1e-12 * Math.max(Math.abs(p[name]), Math.abs(q[name])));
}

function twoSolutionsNote(names: readonly SuvatVariable[], [first, second]: readonly SuvatSolution[]): string {
  const times = `t = ${fmt(first.t)} s and t = ${fmt(second.t)} s`;
  if (!names.includes('u')) {
    return `Two solutions (${times}): two initial velocities, u = ${fmt(first.u)} m/s and u = ${fmt(second.u)} m/s, reach v = ${fmt(first.v)} m/s at s = ${fmt(first.s)} m.`;
  }
  return `Two solutions (${times}): the particle passes s = ${fmt(first.s)} m twice, first with v = ${fmt(first.v)} m/s, then with v = ${fmt(second.v)} m/s.`;
}

// ---------------------------------------------------------------------------------------------
// More than three known: solve from three of them, then check the rest
// ---------------------------------------------------------------------------------------------

function solveMoreThanThree(given: SuvatKnown, names: SuvatVariable[]): SuvatResult {
  // With four or five values known at most one motion fits (the extra value picks the root), but a
  // particular three may be degenerate (a = 0 and u = v) or badly conditioned (a double root), so
  // try each three in turn and keep the first whose solution passes the check.
  let firstFailure: SuvatError | undefined;
  for (const three of subsetsOfThree(names)) {
    let result: SuvatResult;
    try {
      result = solveThree(given as Known, three);
    } catch (error) {
      if (!(error instanceof SuvatError)) throw error;
      firstFailure ??= error;
      continue;
    }
    // Put the given values back in place of the computed ones and check all four equations.
    const extra = names.filter((name) => !three.includes(name));
    const solutions: SuvatSolution[] = [];
    let worst = { equation: '', residual: Infinity };
    for (const solution of result.solutions) {
      const candidate = { ...solution, ...given } as SuvatSolution;
      const residuals = suvatResiduals(candidate);
      const bad = residuals.findIndex((r) => !(r <= SUVAT_CONSISTENCY_TOLERANCE));
      if (bad < 0) {
        if (!solutions.some((kept) => sameMotion(kept, candidate))) solutions.push(candidate);
      } else if (residuals[bad] < worst.residual) {
        worst = { equation: EQUATIONS[bad], residual: residuals[bad] };
      }
    }
    if (solutions.length > 0) {
      const notes = [
        `Solved from ${three.join(', ')}; the given ${extra.join(', ')} ${extra.length === 1 ? 'agrees' : 'agree'} with the equations (to 1e-9 relative).`,
      ];
      // the extra values may have picked one of two roots: then "two solutions" no longer applies
      const kept = result.notes.filter((note) => solutions.length > 1 || !note.startsWith('Two solutions'));
      return { solutions, notes: notes.concat(kept) };
    }
    if (firstFailure === undefined || firstFailure.kind === 'under-determined') {
      const computed = result.solutions
        .map((solution) => extra.map((name) => `${name} = ${fmt(solution[name])}`).join(', '))
        .join(' or ');
      firstFailure = inconsistent(
        `the given ${names.join(', ')} contradict each other: from ${three.join(', ')} the equations give ${computed}, ` +
          `but ${extra.map((name) => `${name} = ${fmt(given[name] as number)}`).join(', ')} was given ` +
          `(${worst.equation} is off by ${worst.residual.toExponential(2)} relative).`,
      );
    }
  }
  // No three of the values gave a solution that fits the rest. An inconsistency found on the way
  // explains it best; if every three was degenerate, the motion is under-determined.
  if (firstFailure?.kind === 'under-determined') {
    throw new SuvatError('under-determined', `${firstFailure.message} (The other given values do not settle it.)`);
  }
  throw firstFailure ?? inconsistent(`the given ${names.join(', ')} contradict each other.`);
}

function* subsetsOfThree(names: readonly SuvatVariable[]): Generator<SuvatVariable[]> {
  for (let i = 0; i < names.length; i++) {
    for (let j = i + 1; j < names.length; j++) {
      for (let k = j + 1; k < names.length; k++) yield [names[i], names[j], names[k]];
    }
  }
}
