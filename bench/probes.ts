/**
 * Small measurements behind bench/NOTES.md (why a goal is missed), one process:
 *   node --expose-gc --import tsx bench/probes.ts
 * - what V8 (this Node) allocates for Math.hypot(x, y, z), a TypedArray subarray and an options spread;
 * - the fixed cost of one `solve()` call that has nothing to do (the target is where the effector
 *   already is), beside the cost of one `step`, per solver and variant (lecture, enhanced), on planar3
 *   and spatial7: on small chains the loop's own per-solve work is a large share of a solve that
 *   takes a few sweeps;
 * - forward kinematics of snake1000 (a reset, and what every iteration ends with).
 * CPU time of this process, medians of batches.
 */
import { Skeleton } from '../src/core/chain/skeleton';
import { SOLVERS, makeProblem, solve, withDefaults, type SolverName } from '../src/core/ik/index';
import { loadChain, loadTargets } from './lib/chains';

const gc: () => void = (globalThis as { gc?: () => void }).gc ?? (() => { throw new Error('run with node --expose-gc'); });
const cpuNow = () => { const c = process.cpuUsage(); return c.user + c.system; };

/** Median CPU µs per call of f over batches of n calls. */
function time(f: () => void, n: number, batches = 15): number {
  for (let i = 0; i < n; i++) f();
  const t: number[] = [];
  for (let b = 0; b < batches; b++) { const a = cpuNow(); for (let i = 0; i < n; i++) f(); t.push((cpuNow() - a) / n); }
  return t.sort((x, y) => x - y)[t.length >> 1];
}

/** Heap bytes per call of f, from a loop with no collection in it (collections show as a drop; retried). */
function bytesPerCall(f: () => void, n = 20_000): number {
  for (let i = 0; i < n; i++) f();
  for (let attempt = 0; attempt < 5; attempt++) {
    gc();
    const a = process.memoryUsage().heapUsed;
    for (let i = 0; i < n; i++) f();
    const d = process.memoryUsage().heapUsed - a;
    if (d >= 0) return d / n;
  }
  return NaN;
}

const v = new Float64Array([0.3, -1.2, 2.5, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0]);
const sinkArr = new Float64Array(1);
const opts = withDefaults({ variant: 'enhanced' });
const VARIANT_OPTIONS = { lecture: withDefaults({ variant: 'lecture' }), enhanced: opts };
let keep: unknown = null;
const result = () => ({ iterations: 3, status: 'converged', positionError: 1e-4, orientationError: 0 });
const probes: [string, () => void][] = [
  ['Math.hypot(x, y, z)', () => { sinkArr[0] += Math.hypot(v[0], v[1], v[2]); }],
  ['Math.sqrt(x*x + y*y + z*z)', () => { sinkArr[0] += Math.sqrt(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]); }],
  ['out.set(a.subarray(0, 3), 3)', () => { v.set(v.subarray(0, 3), 3); }],
  ['withDefaults(options) (spread)', () => { keep = withDefaults(opts); }],
  ['Float64Array.from(q)', () => { keep = Float64Array.from(v); }],
  ['{ ...result, q, restartsUsed }', () => { keep = { ...result(), q: v, restartsUsed: 0 }; }],
  ['explicit result literal', () => { const r = result(); keep = { iterations: r.iterations, status: r.status, positionError: r.positionError, orientationError: r.orientationError, q: v, restartsUsed: 0 }; }],
];
console.log('V8 (this Node) per call:               ns (CPU)   bytes');
for (const [name, f] of probes) console.log(`  ${name.padEnd(34)} ${(1000 * time(f, 100_000)).toFixed(0).padStart(7)} ${bytesPerCall(f).toFixed(0).padStart(7)}`);

const names = Object.keys(SOLVERS).filter((n) => n !== 'analytic') as SolverName[];
for (const chainName of ['planar3', 'spatial7']) {
  const sk = new Skeleton(loadChain(chainName));
  const zeros = new Float64Array(sk.dof);
  sk.setQ(zeros);
  const here = makeProblem(sk, [{ position: [sk.effectorFrame[12], sk.effectorFrame[13], sk.effectorFrame[14]] }]);
  const target = makeProblem(sk, [{ position: loadTargets(chainName).reachable[0].position }]);
  console.log(`\n${chainName}: µs (CPU) per call        solve() with nothing to do   one step()   bytes per solve() with nothing to do`);
  for (const name of names) for (const [variant, o] of Object.entries(VARIANT_OPTIONS)) {
    const solver = SOLVERS[name];
    const ws = solver.createWorkspace(target, o);
    const hooks = { workspace: ws };
    const idle = () => { sk.setQ(zeros); solve(here, solver, o, hooks); };
    const step = () => { sk.setQ(zeros); solver.step(target, ws, o); };
    const reset = () => sk.setQ(zeros);
    const tReset = time(reset, 20_000);
    console.log(`  ${`${name} ${variant}`.padEnd(29)} ${(time(idle, 20_000) - tReset).toFixed(3).padStart(17)} ${(time(step, 5_000) - tReset).toFixed(3).padStart(12)} ${bytesPerCall(idle).toFixed(0).padStart(10)}`);
  }
}

const big = new Skeleton(loadChain('snake1000'));
const z = new Float64Array(big.dof);
console.log(`\nsnake1000: one forward kinematics (setQ of zeros) ${time(() => big.setQ(z), 200).toFixed(1)} µs CPU, ${bytesPerCall(() => big.setQ(z), 2000).toFixed(0)} bytes`);
if (keep === 42) console.log('');
