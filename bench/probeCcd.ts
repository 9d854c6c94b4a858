/**
 * Where lecture CCD's time per solve goes (the goal "lecture CCD ≤ 1/2 of three.js CCDIKSolver's
 * time", bench/NOTES.md § Lecture CCD), one process, CPU time, medians of batches:
 *   node --expose-gc --import tsx bench/probeCcd.ts [chain,chain…]   (default planar3,planar10,spatial7,snake100)
 * Per chain, over its first 50 reachable targets from the straight start:
 * - solve: reset + solve() of the lecture variant, as the benchmark times it (median over the targets
 *   of each target's time); and the median iterations;
 * - fixed: solve() with nothing to do (the target where the effector already is), minus the reset;
 * - sweep: one `step` (the first sweep from the straight start), minus the reset; split into
 *   the dispatch (ccdPartialSweep → registry lectureStep, which reads every layer option of the
 *   solver), the lecture sweep's own work (lectureCcdSweep), and of that the forward kinematics it
 *   ends with (Skeleton.forward) and the per-joint updates (the rest, ÷ the number of joints).
 */
import { Skeleton } from '../src/core/chain/skeleton';
import { SOLVERS, lectureStep, makeProblem, solve, withDefaults } from '../src/core/ik/index';
import { lectureCcdSweep } from '../src/core/ik/lecture/ccd';
import type { CcdWorkspace } from '../src/core/ik/ccdWorkspace';
import { loadChain, loadTargets } from './lib/chains';

const cpuNow = () => { const c = process.cpuUsage(); return c.user + c.system; };

/** Median CPU µs per call of f over batches lasting about `batchUs`. */
function time(f: () => void, batches = 15, batchUs = 20_000): number {
  let n = 1;
  for (;;) { const a = cpuNow(); for (let i = 0; i < n; i++) f(); if (cpuNow() - a > batchUs) break; n *= 2; }
  const t: number[] = [];
  for (let b = 0; b < batches; b++) { const a = cpuNow(); for (let i = 0; i < n; i++) f(); t.push((cpuNow() - a) / n); }
  return t.sort((x, y) => x - y)[t.length >> 1];
}

const chains = (process.argv[2] ?? 'planar3,planar10,spatial7,snake100').split(',');
const opts = withDefaults({ variant: 'lecture' });
const ccd = SOLVERS.ccd;
console.log('lecture CCD, µs of CPU (medians); sweep = dispatch + lecture sweep; lecture sweep = joint updates + forward kinematics');
console.log('chain      joints  iter med  solve  fixed  reset  sweep  dispatch  lectureStep()  lecture sweep  forward  per joint update');
for (const name of chains) {
  const sk = new Skeleton(loadChain(name));
  const zeros = new Float64Array(sk.dof);
  const cases = loadTargets(name).reachable.slice(0, 50);
  const problems = cases.map((c) => makeProblem(sk, [{ position: c.position }]));
  const ws = ccd.createWorkspace(problems[0], opts) as CcdWorkspace;
  const hooks = { workspace: ws };
  sk.setQ(zeros);
  const here = makeProblem(sk, [{ position: [sk.effectorFrame[12], sk.effectorFrame[13], sk.effectorFrame[14]] }]);
  const iterations: number[] = [];
  for (const p of problems) { sk.setQ(zeros); iterations.push(solve(p, ccd, opts, hooks).iterations); }
  let k = 0;
  const next = () => problems[(k = (k + 1) % problems.length)];
  const reset = time(() => sk.setQ(zeros));
  const perTarget = problems.map((p) => time(() => { sk.setQ(zeros); solve(p, ccd, opts, hooks); }, 7, 2000));
  const solveUs = perTarget.sort((a, b) => a - b)[perTarget.length >> 1];
  const fixed = time(() => { sk.setQ(zeros); solve(here, ccd, opts, hooks); }) - reset;
  const step = time(() => { sk.setQ(zeros); ccd.step(next(), ws, opts); }) - reset;
  const sweep = time(() => { sk.setQ(zeros); lectureCcdSweep(next(), ws, opts); }) - reset;
  let flag = false;
  const check = time(() => { flag = lectureStep('ccd', opts) !== flag; });
  const forward = time(() => sk.forward());
  const joints = sk.jointCount;
  const it = [...iterations].sort((a, b) => a - b)[iterations.length >> 1];
  const f = (x: number) => x.toFixed(x >= 100 ? 0 : x >= 10 ? 1 : 3).padStart(6);
  console.log(`${name.padEnd(10)} ${String(joints).padStart(6)} ${String(it).padStart(9)} ${f(solveUs)} ${f(fixed)} ${f(reset)} ${f(step)} ${f(step - sweep).padStart(9)} ${f(check).padStart(14)} ${f(sweep).padStart(14)} ${f(forward).padStart(8)} ${f((sweep - forward) / joints).padStart(17)}`);
}
