/**
 * The lecture's lab in the page (lessons 6 and 8): the student writes one update of a solver in
 * JavaScript, and it is graded here against the core's lecture variant.
 *
 * - `ccdAngle(pivot, effector, target)`: three [x, y] points; the angle (radians, counter-clockwise
 *   positive) by which the joint at `pivot` turns. Graded by running the lecture's CCD sweep on
 *   planar3 (tip joint first, every joint once, the effector recomputed after each turn) with the
 *   student's function in place of the core's rule Δθ = atan2(a·(r × d), r·d), against the core's own
 *   sweep (src/core/ik/lecture/ccd.ts, through the CCD solver in the lecture variant).
 * - `transposeStep(J, e)`: J an array of m rows of n numbers, e an array of m numbers; Δθ (n numbers)
 *   = αJᵀe with Buss's α. Graded against the core's lecture transpose (src/core/ik/lecture/transpose.ts
 *   transposeDelta) on several chains, poses and targets.
 *
 * "Passed" means within 1e-9 of the core on every graded target, angles compared modulo 2π; "failed"
 * names the first target where it differs, and by how much. The student's code never runs here: the
 * page runs it in a Web Worker (../runtime/sandbox.ts) and hands the grader a `call` that sends one
 * set of arguments there and waits for the packed result (`LabValue`); the tests call a plain
 * function through `directCall`. No DOM.
 */
import type { ChainDescription } from '../../core/chain/types';
import { Skeleton } from '../../core/chain/skeleton';
import { analyticJacobian } from '../../core/chain/jacobian';
import { makeProblem } from '../../core/ik/goals';
import { withDefaults } from '../../core/ik/solve';
import { ccdSolver } from '../../core/ik/ccd';
import { transposeDelta } from '../../core/ik/lecture/transpose';
import { wrapAngle } from '../../core/ik/analytic';
import { selectRows } from './inverses';

export type LabName = 'ccd-angle' | 'transpose-step';
export const LAB_NAMES: readonly LabName[] = ['ccd-angle', 'transpose-step'];

/** How close counts as the same (radians): the issue's 1e-9. */
const LAB_TOLERANCE = 1e-9;
/** The student's function has this long per call before the worker is stopped (ms). */
export const LAB_TIME_LIMIT_MS = 1000;

interface LabSpec {
  name: LabName;
  /** the function the student's code must declare */
  functionName: 'ccdAngle' | 'transposeStep';
  signature: string;
  template: string;
}

export const LABS: Readonly<Record<LabName, LabSpec>> = {
  'ccd-angle': {
    name: 'ccd-angle',
    functionName: 'ccdAngle',
    signature: 'ccdAngle(pivot, effector, target)',
    template: `// One joint of the lecture's CCD: the angle by which the joint at \`pivot\`
// turns, so that the effector swings onto the line from the pivot to the
// target. pivot, effector and target are [x, y] points (metres).
// Return radians, counter-clockwise positive. If the effector or the target
// is at the pivot, there is no direction to turn to: return 0.
function ccdAngle(pivot, effector, target) {
  // r: from the pivot to the effector; d: from the pivot to the target
  const r = [effector[0] - pivot[0], effector[1] - pivot[1]];
  const d = [target[0] - pivot[0], target[1] - pivot[1]];
  // your code: the signed angle from r to d
  return 0;
}
`,
  },
  'transpose-step': {
    name: 'transpose-step',
    functionName: 'transposeStep',
    signature: 'transposeStep(J, e)',
    template: `// One step of the Jacobian transpose with Buss's alpha:
//   dTheta = alpha * J^T e,  alpha = <e, J J^T e> / <J J^T e, J J^T e>
// (alpha = 0 when J J^T e is zero: there is nothing to do).
// J is an array of m rows of n numbers, e an array of m numbers (metres).
// Return dTheta: an array of n numbers (radians).
function transposeStep(J, e) {
  const m = J.length, n = J[0].length;
  const dTheta = new Array(n).fill(0);
  // your code: g = J^T e, then JJte = J g, then alpha, then dTheta = alpha * g
  return dTheta;
}
`,
  },
};

// ───────────────────────────── what the student's function returned ─────────────────────────────

/**
 * The student's result as it crosses from the worker: a number, an array (numbers stay numbers,
 * anything else becomes its type and text), or something else (its type and a short text).
 */
export type LabValue =
  | { t: 'number'; v: number }
  | { t: 'array'; v: (number | { t: string; s: string })[]; length: number }
  | { t: string; s: string };

/** Why a call did not return: the code did not load, threw, ran too long, or lacks the function. */
export class LabCallError extends Error {
  constructor(readonly kind: 'syntax' | 'throw' | 'timeout' | 'missing' | 'stopped', message: string, readonly line?: number) { super(message); }
}

type LabCall = (args: unknown[]) => Promise<LabValue>;

/** The worker's packing of a result (../runtime/sandbox.ts does the same in the worker). */
export function packValue(v: unknown): LabValue {
  if (typeof v === 'number') return { t: 'number', v };
  if (Array.isArray(v) || ArrayBuffer.isView(v)) {
    const a = v as ArrayLike<unknown>;
    const items: (number | { t: string; s: string })[] = [];
    for (let i = 0; i < a.length && i < 10_000; i++) { const x = a[i]; items.push(typeof x === 'number' ? x : { t: x === null ? 'null' : typeof x, s: String(x).slice(0, 40) }); }
    return { t: 'array', v: items, length: a.length };
  }
  return { t: v === null ? 'null' : Array.isArray(v) ? 'array' : typeof v, s: String(v).slice(0, 60) };
}

/** A plain function as a LabCall (the unit tests; no worker, no time limit). */
export function directCall(fn: (...args: never[]) => unknown): LabCall {
  return async (args) => {
    try { return packValue((fn as (...a: unknown[]) => unknown)(...args)); } catch (error) { throw new LabCallError('throw', String(error)); }
  };
}

/** "undefined", "NaN", "an array of 3", "the string "0.5"": what a wrong result was, for a message. */
export function describeValue(v: LabValue): string {
  if (v.t === 'number') { const x = (v as { v: number }).v; return Number.isNaN(x) ? 'NaN' : Number.isFinite(x) ? String(x) : x > 0 ? 'Infinity' : '-Infinity'; }
  if (v.t === 'array') return `an array of ${(v as { length: number }).length}`;
  if (v.t === 'undefined') return 'undefined (did you forget return?)';
  if (v.t === 'string') return `the string "${(v as { s: string }).s}"`;
  return `${/^[aeiou]/.test(v.t) ? 'an' : 'a'} ${v.t}`;
}

// ─────────────────────────────────────────── grading ───────────────────────────────────────────

/** One graded target, and what happened there (for the message and the drawing). */
interface LabCase {
  label: string;
  chain: string;
  /** the start pose (radians) and the target (metres, in the chain's plane, or in space for spatial7) */
  q: number[];
  target: number[];
  passed: boolean;
  /** the largest difference from the core (radians, modulo 2π) */
  difference: number;
  /** the student's pose and the core's after the graded steps (for the drawing) */
  studentQ: number[];
  coreQ: number[];
}

export interface LabResult {
  passed: boolean;
  /** one paragraph: passed, or the first target where it differs and by how much, or why the code did not run */
  message: string;
  cases: LabCase[];
  /** the case to draw: the first that failed, or the last */
  shown: number;
}

type ChainLoader = (name: string) => ChainDescription | Promise<ChainDescription>;

const f = (x: number, d = 4) => (Math.abs(x) < 5e-13 ? '0' : Number(x.toFixed(d)).toString().replace('-', '−'));
const point = (p: ArrayLike<number>) => `(${Array.from(p, (x) => f(x, 3)).join(', ')})`;
const sci = (x: number) => (x === 0 ? '0' : x.toExponential(1).replace('-', '−'));

/** The message for a call that never returned. */
function callFailure(error: unknown, where: string, fn: string): string {
  if (error instanceof LabCallError) {
    const at = error.line ? ` (line ${error.line} of your code)` : '';
    if (error.kind === 'timeout') return `Failed: ${fn} did not return within ${LAB_TIME_LIMIT_MS / 1000} s ${where}, so it was stopped. Is there a loop that never ends?`;
    if (error.kind === 'syntax') return `Failed: your code could not be read: ${error.message}${at}. Fix it and press Run again.`;
    if (error.kind === 'missing') return `Failed: your code must declare function ${fn}(…): ${error.message}`;
    if (error.kind === 'stopped') return `Failed: ${error.message}`;
    return `Failed: ${fn} threw ${error.message}${at} ${where}.`;
  }
  return `Failed: ${String(error)} ${where}.`;
}

// ── CCD: ccdAngle(pivot, effector, target) ──

interface CcdTarget { q: number[]; target: [number, number]; label: string }

/**
 * The graded targets of the CCD lab on planar3 (three links of 1 m), each for SWEEPS sweeps: a
 * target ahead, one behind (turns of more than 90°), clockwise turns, turns near ±π, a target out of
 * reach, and one at the root (where the root joint's d is zero: no turn).
 */
const CCD_LAB_TARGETS: readonly CcdTarget[] = [
  { q: [0, 0, 0], target: [1.2, 1.5], label: 'ahead, from the straight start' },
  { q: [0.3, 0.3, 0.3], target: [-1.0, 1.8], label: 'behind the chain' },
  { q: [0.5, 0.4, 0.8], target: [0.5, -1.5], label: 'below: clockwise turns' },
  { q: [0.2, -0.3, 0.4], target: [-2.2, -0.4], label: 'almost straight behind the root: turns near ±180°' },
  { q: [0.4, 0.2, 0.1], target: [3.5, 1.0], label: 'out of reach' },
  { q: [0.6, 0.9, 0.5], target: [0, 0], label: 'at the root itself' },
];
const CCD_LAB_SWEEPS = 2;

/**
 * Grades ccdAngle: for each target, CCD_LAB_SWEEPS sweeps of planar3 with the student's function
 * (joint j3 first, then j2, j1; after each turn the effector is recomputed by forward kinematics)
 * against the core's lecture CCD (ccdSolver.step, variant 'lecture') from the same start, joint
 * update by joint update. The first update that differs by more than LAB_TOLERANCE (mod 2π) fails it.
 */
export async function gradeCcdAngle(load: ChainLoader, call: LabCall): Promise<LabResult> {
  const description = await load('planar3');
  const cases: LabCase[] = [];
  const fn = 'ccdAngle';
  for (const [k, spec] of CCD_LAB_TARGETS.entries()) {
    const student = new Skeleton(description), core = new Skeleton(description);
    student.setQ(spec.q); core.setQ(spec.q);
    const target = [spec.target[0], spec.target[1], 0];
    const problem = makeProblem(core, [{ position: target }]);
    const options = withDefaults({}); // the lecture variant
    const ws = ccdSolver.createWorkspace(problem, options);
    const where = `on target ${k + 1} of ${CCD_LAB_TARGETS.length}, t = ${point(spec.target)} (${spec.label})`;
    const record = (passed: boolean, difference: number): LabCase => ({ label: spec.label, chain: 'planar3', q: spec.q, target: [...spec.target], passed, difference, studentQ: Array.from(student.q), coreQ: Array.from(core.q) });
    let largest = 0;
    for (let sweep = 1; sweep <= CCD_LAB_SWEEPS; sweep++) {
      const trace = ccdSolver.step(problem, ws, options);
      if (trace.variant !== 'lecture') throw new Error('the core did not run its lecture CCD');
      const turns = trace.substeps ?? [];
      for (const sub of turns) {
        const i = sub.joint, v = student.qOffset[i];
        student.forward();
        const pivot = [student.jointFrame[16 * i + 12], student.jointFrame[16 * i + 13]];
        const effector = [student.effectorFrame[12], student.effectorFrame[13]];
        let value: LabValue;
        try { value = await call([pivot, effector, [spec.target[0], spec.target[1]]]); } catch (error) {
          cases.push(record(false, Infinity));
          return { passed: false, message: callFailure(error, `${where}, sweep ${sweep}, joint ${student.jointNames[i]}`, fn), cases, shown: cases.length - 1 };
        }
        const name = student.jointNames[i];
        const args = `pivot ${point(pivot)}, effector ${point(effector)}, target ${point(spec.target)}`;
        if (value.t !== 'number' || !Number.isFinite((value as { v: number }).v)) {
          cases.push(record(false, Infinity));
          return { passed: false, message: `Failed ${where}: in sweep ${sweep}, for joint ${name} (${args}), ccdAngle returned ${describeValue(value)}, not a finite number of radians. The core's rule turns it by ${f(sub.angle)} rad.`, cases, shown: cases.length - 1 };
        }
        const turn = (value as { v: number }).v;
        student.q[v] = Math.min(Math.max(student.q[v] + turn, student.lower[v]), student.upper[v]);
        const difference = Math.abs(wrapAngle(turn - sub.angle));
        largest = Math.max(largest, difference);
        if (difference > LAB_TOLERANCE) {
          student.forward();
          cases.push(record(false, difference));
          return {
            passed: false,
            message: `Failed ${where}: in sweep ${sweep}, for joint ${name} (${args}), your ccdAngle turns ${f(turn)} rad where the core's lecture CCD turns ${f(sub.angle)} rad: a difference of ${difference > 1e-3 ? `${f(difference)} rad` : `${sci(difference)} rad`} (modulo 2π; at most 1e-9 passes).`,
            cases, shown: cases.length - 1,
          };
        }
      }
      student.forward();
    }
    cases.push(record(true, largest));
  }
  const worst = Math.max(...cases.map((c) => c.difference));
  return { passed: true, message: `Passed: on all ${cases.length} targets, ${CCD_LAB_SWEEPS} sweeps each, every turn of your ccdAngle equals the core's lecture CCD to within 1e-9 rad (the largest difference, modulo 2π: ${sci(worst)} rad).`, cases, shown: cases.length - 1 };
}

// ── The Jacobian transpose: transposeStep(J, e) ──

interface TransposeCase { chain: string; q: number[]; target: number[]; rows: number[]; label: string }

/**
 * The graded cases of the transpose lab: J 2×2, 2×3, 2×4 (the planar chains, rows x and y) and 3×7
 * (spatial7), and a saddle (the straight planar3 with the target on its own line: JJᵀe = 0, so α = 0).
 */
const TRANSPOSE_LAB_CASES: readonly TransposeCase[] = [
  { chain: 'planar2', q: [0.3, 0.6], target: [0.8, 1.2], rows: [0, 1], label: 'the two-link arm, J 2×2' },
  { chain: 'planar3', q: [0.3, 0.3, 0.3], target: [1.2, 1.5], rows: [0, 1], label: 'three links, J 2×3' },
  { chain: 'planar4', q: [0.2, 0.5, -0.4, 0.9], target: [-0.6, 1.7], rows: [0, 1], label: 'four links, J 2×4' },
  { chain: 'spatial7', q: [0.3, -0.4, 0.5, 0.6, -0.2, 0.4, 0.1], target: [0.3, 0.4, 0.9], rows: [0, 1, 2], label: 'a 7-joint arm in space, J 3×7' },
  { chain: 'planar3', q: [0, 0, 0], target: [2.5, 0], rows: [0, 1], label: 'the straight chain with the target on its line: JJᵀe = 0' },
];

/** J (rows × n) and e = t − p of a case, from the core's FK and analytic Jacobian. */
function transposeCaseData(description: ChainDescription, c: { q: number[]; target: number[]; rows: number[] }): { J: Float64Array; e: Float64Array; m: number; n: number; sk: Skeleton } {
  const sk = new Skeleton(description);
  sk.setQ(c.q);
  const n = sk.dof, m = c.rows.length;
  const J = selectRows(analyticJacobian(sk, [0], 3, new Float64Array(3 * n)), n, c.rows);
  const e = new Float64Array(m);
  c.rows.forEach((r, k) => { e[k] = (c.target[r] ?? 0) - sk.effectorFrame[12 + r]; });
  return { J, e, m, n, sk };
}

/** Grades transposeStep on every case against transposeDelta (Buss's α), component by component. */
export async function gradeTransposeStep(load: ChainLoader, call: LabCall): Promise<LabResult> {
  const cases: LabCase[] = [];
  const fn = 'transposeStep';
  for (const [k, c] of TRANSPOSE_LAB_CASES.entries()) {
    const { J, e, m, n, sk } = transposeCaseData(await load(c.chain), c);
    const expected = new Float64Array(n);
    const alpha = transposeDelta(expected, J, e, m, n, new Float64Array(m));
    const rowsOfJ = Array.from({ length: m }, (_, i) => Array.from(J.subarray(i * n, i * n + n)));
    const where = `on target ${k + 1} of ${TRANSPOSE_LAB_CASES.length} (${c.label}, t = ${point(c.target)})`;
    const coreQ = Array.from(sk.q, (x, v) => x + expected[v]);
    const record = (passed: boolean, difference: number, step: ArrayLike<number> | null): LabCase => ({ label: c.label, chain: c.chain, q: c.q, target: [...c.target], passed, difference, studentQ: step ? Array.from(sk.q, (x, v) => x + (Number.isFinite(step[v]) ? step[v] : 0)) : Array.from(sk.q), coreQ });
    let value: LabValue;
    try { value = await call([rowsOfJ, Array.from(e)]); } catch (error) {
      cases.push(record(false, Infinity, null));
      return { passed: false, message: callFailure(error, where, fn), cases, shown: cases.length - 1 };
    }
    const items = value.t === 'array' ? (value as { v: (number | { t: string })[] }).v : null;
    if (!items || items.length !== n || (value as { length: number }).length !== n || !items.every((x) => typeof x === 'number' && Number.isFinite(x))) {
      const what = !items ? describeValue(value) : items.length !== n ? `an array of ${(value as { length: number }).length} numbers` : `an array with ${items.filter((x) => !(typeof x === 'number' && Number.isFinite(x))).map((x) => (typeof x === 'number' ? String(x) : x.t)).slice(0, 2).join(' and ')} in it`;
      cases.push(record(false, Infinity, null));
      const zeroHint = alpha === 0 ? ' Here JJᵀe is zero, so Buss’s α is 0 and Δθ is all zeros: a division 0/0 gives NaN.' : '';
      return { passed: false, message: `Failed ${where}: transposeStep returned ${what}; it must return Δθ, an array of n = ${n} finite numbers (one per column of J).${zeroHint}`, cases, shown: cases.length - 1 };
    }
    const step = items as number[];
    let difference = 0, worst = 0;
    for (let v = 0; v < n; v++) { const d = Math.abs(wrapAngle(step[v] - expected[v])); if (d > difference) { difference = d; worst = v; } }
    if (difference > LAB_TOLERANCE) {
      cases.push(record(false, difference, step));
      // a step along Jᵀe with another length: say which α it used
      const g = new Float64Array(n);
      for (let v = 0; v < n; v++) for (let i = 0; i < m; i++) g[v] += J[i * n + v] * e[i];
      const gg = g.reduce((s, x) => s + x * x, 0);
      const implied = gg > 0 ? step.reduce((s, x, v) => s + x * g[v], 0) / gg : 0;
      const along = gg > 0 && step.every((x, v) => Math.abs(x - implied * g[v]) <= 1e-9 * (1 + Math.abs(x)));
      const hint = step.every((x) => x === 0) ? ' Your Δθ is all zeros: did you fill it in?' : along ? ` Your Δθ points along Jᵀe, but with α = ${f(implied)} instead of Buss’s α = ${f(alpha)}.` : '';
      return {
        passed: false,
        message: `Failed ${where}: component ${worst + 1} of your Δθ is ${f(step[worst], 6)} where the core's lecture transpose gives ${f(expected[worst], 6)}: a difference of ${difference > 1e-3 ? f(difference) : sci(difference)} rad (at most 1e-9 passes).${hint}`,
        cases, shown: cases.length - 1,
      };
    }
    cases.push(record(true, difference, step));
  }
  const worst = Math.max(...cases.map((c) => c.difference));
  return { passed: true, message: `Passed: on all ${cases.length} targets your transposeStep equals the core's lecture transpose, Δθ = αJᵀe with Buss’s α, to within 1e-9 (the largest difference: ${sci(worst)} rad).`, cases, shown: cases.length - 1 };
}

/** The graded targets of a lab, before any run: what the page lists under the editor. */
export function labTargets(name: LabName): { label: string; target: number[]; chain: string }[] {
  return name === 'ccd-angle'
    ? CCD_LAB_TARGETS.map((c) => ({ label: c.label, target: [...c.target], chain: 'planar3' }))
    : TRANSPOSE_LAB_CASES.map((c) => ({ label: c.label, target: [...c.target], chain: c.chain }));
}

export function gradeLab(name: LabName, load: ChainLoader, call: LabCall): Promise<LabResult> {
  return name === 'ccd-angle' ? gradeCcdAngle(load, call) : gradeTransposeStep(load, call);
}
