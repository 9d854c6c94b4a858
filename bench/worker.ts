/**
 * One benchmark configuration in its own process:
 *   node --expose-gc --import tsx bench/worker.ts '<config JSON>'
 * (bench/run.ts spawns one per chain and solver). Prints one JSON line (a WorkerResult) on stdout.
 *
 * Timing protocol, the same for our solvers and the peers: a counted pass (iterations, errors, NaN,
 * limits; peers count through wrappers), then warm-up passes without counting (at least one, at
 * least `warmupSeconds` and at least `warmupSolves` solves), then timing passes (as many as fit in `seconds`, within [minPasses,
 * maxPasses]), each after a full GC; every solve is timed on its own with performance.now() and the
 * per-target median over the passes is kept. Every solve starts from all joint variables zero, and
 * the reset is inside the timed region for everyone. Our iterative solvers run in the variant the
 * config names (`variant`: 'lecture' or 'enhanced'; the core's own default is the lecture variant).
 */
import { loadavg } from 'node:os';
import { performance, PerformanceObserver } from 'node:perf_hooks';
import { closestReachableDistance, firstCases, loadChain, loadTargets } from './lib/chains';
import type { AllocConfig, AllocResult, AllocRun, Budget, PoseConfig, PoseResult, PositionConfig, PositionResult, ScaleConfig, ScaleResult, Variant, WarmupConfig, WarmupResult, WorkerConfig, WorkerResult } from './lib/config';
import { medianOverPasses } from './lib/stats';
import type { PositionAdapter } from './adapters/types';
import type { ChainDescription } from '../src/core/chain/types';

const gc: () => void = (globalThis as { gc?: () => void }).gc ?? (() => { throw new Error('run the worker with node --expose-gc'); });

async function makeAdapter(solver: string, variant: Variant | null, chain: ChainDescription, targets: Float64Array[], options: Record<string, unknown> = {}): Promise<PositionAdapter> {
  switch (solver) {
    case 'three-ccd': return (await import('./adapters/threeCcd')).threeCcdAdapter(chain, targets);
    case 'cci-default': return (await import('./adapters/closedChainIk')).closedChainIkAdapter('default', chain, targets);
    case 'cci-tuned': return (await import('./adapters/closedChainIk')).closedChainIkAdapter('tuned', chain, targets);
    case 'fik': return (await import('./adapters/fik')).fikAdapter(chain, targets);
    default: {
      const { oursAdapter } = await import('./adapters/ours');
      return oursAdapter(solver as Parameters<typeof oursAdapter>[0], variant, chain, targets, options);
    }
  }
}

/** Per-item medians over the timing passes, µs: CPU time of this process (the reported time) and wall time. */
interface Timing { timeUs: number[]; wallUs: number[]; passes: number; repeats: number[] }

/** CPU time of this process (user + system), µs; 1 µs resolution on Linux. */
const cpuNow = () => { const c = process.cpuUsage(); return c.user + c.system; };

/** What reading the clocks costs (µs of CPU per pair of reads), subtracted from every batch. */
let clockOverheadUs = NaN;
function clockOverhead(): number {
  if (Number.isNaN(clockOverheadUs)) {
    const d: number[] = [];
    for (let i = 0; i < 2000; i++) { const a = cpuNow(); d.push(cpuNow() - a); }
    d.sort((x, y) => x - y);
    clockOverheadUs = d[d.length >> 1];
  }
  return clockOverheadUs;
}

/** A batch of repeats of one item should last about this long, so the clocks' resolution and cost do not matter. */
const BATCH_US = 500;

/**
 * Warm-up, then timing passes of `run(i)` over `count` items. The machine is shared (other
 * processes may load both cores), so the reported time is the CPU time this process spent, which
 * other processes barely change, and the wall time is recorded beside it. Each item is run as a
 * batch of identical repeats (every run starts from the same reset, so repeats are the same work)
 * lasting about BATCH_US, and the per-run time is the batch's time ÷ repeats.
 */
function timePasses(count: number, run: (i: number) => void, budget: Budget, afterLastPass?: (i: number) => void): Timing {
  const overhead = clockOverhead();
  const start = performance.now();
  const warmUs = new Float64Array(count).fill(NaN);
  let warm = 0;
  const enough = () => warm >= (budget.warmupPasses ?? 1) && warm * count >= (budget.warmupSolves ?? 0);
  while (!enough() || (performance.now() - start < budget.warmupSeconds * 1000 && warm < 1000)) {
    for (let i = 0; i < count; i++) { const t0 = performance.now(); run(i); warmUs[i] = (performance.now() - t0) * 1000; }
    warm++;
  }
  // without a warm-up (heavy peers: the counted pass warmed them), one run per item
  const repeats = Array.from(warmUs, (w) => (Number.isNaN(w) ? 1 : Math.max(1, Math.min(10_000, Math.ceil(BATCH_US / Math.max(w, 0.05))))));
  const passUs = Array.from(warmUs, (w, i) => (Number.isNaN(w) ? Infinity : w * repeats[i])).reduce((a, b) => a + b, 0);
  const passes = Math.max(budget.minPasses, Math.min(budget.maxPasses, Math.floor((budget.seconds * 1e6) / Math.max(passUs, 1))));
  const cpu: number[][] = [], wall: number[][] = [];
  for (let p = 0; p < passes; p++) {
    gc();
    const c = new Array<number>(count), w = new Array<number>(count);
    for (let i = 0; i < count; i++) {
      const R = repeats[i];
      const t0 = performance.now(), c0 = cpuNow();
      for (let r = 0; r < R; r++) run(i);
      const c1 = cpuNow(), t1 = performance.now();
      c[i] = Math.max(0, c1 - c0 - overhead) / R;
      w[i] = ((t1 - t0) * 1000) / R;
      if (p === passes - 1) afterLastPass?.(i);
    }
    cpu.push(c);
    wall.push(w);
  }
  return { timeUs: medianOverPasses(cpu), wallUs: medianOverPasses(wall), passes, repeats };
}

async function runPosition(cfg: PositionConfig): Promise<PositionResult> {
  const chain = loadChain(cfg.chain);
  const file = loadTargets(cfg.chain);
  const reach = firstCases(file.reachable, cfg.reachable);
  const unreach = firstCases(file.unreachable, cfg.unreachable);
  const cases = [...reach, ...unreach];
  const targets = cases.map((c) => Float64Array.from(c.position));
  const variant = cfg.variant ?? null;
  const adapter = await makeAdapter(cfg.solver, variant, chain, targets, cfg.options);
  const nR = reach.length;
  const iterations: number[] = [], error: number[] = [];
  const finalPos = targets.map(() => new Float64Array(3));
  let nanCount = 0, limitViolations = 0;
  const p = new Float64Array(3);
  const dist = (a: Float64Array, b: Float64Array) => Math.hypot(a[0] - b[0], a[1] - b[1], a[2] - b[2]);

  adapter.setCounting(true);
  for (let i = 0; i < targets.length; i++) {
    iterations.push(adapter.solve(i));
    if (!adapter.final(p)) nanCount++;
    finalPos[i].set(p);
    error.push(dist(p, targets[i]));
    limitViolations += adapter.limitViolations();
  }
  adapter.setCounting(false);

  let mismatches = 0;
  const timed = nR + Math.min(unreach.length, cfg.timeUnreachable ?? unreach.length);
  const { timeUs, wallUs, passes } = timePasses(timed, (i) => { adapter.solve(i); }, cfg.budget, (i) => {
    adapter.final(p);
    if (!(dist(p, finalPos[i]) <= 1e-12) && !(Number.isNaN(p[0]) && Number.isNaN(finalPos[i][0]))) mismatches++;
  });

  const success = error.slice(0, nR).map((e, i) => e <= 1e-3 && iterations[i] <= 100);
  const excess = unreach.map((c, k) => {
    const closest = closestReachableDistance(chain, file.reach_upper_bound, c.position);
    return closest === null ? null : error[nR + k] - closest;
  });
  return {
    kind: 'position',
    chain: cfg.chain,
    solver: cfg.solver,
    variant,
    label: adapter.label,
    iteration: adapter.iteration,
    joints: adapter.joints,
    settings: { ...adapter.settings },
    passes,
    reachableIndex: reach.map((_, i) => i),
    unreachableIndex: unreach.map((_, i) => i),
    reachable: { success, iterations: iterations.slice(0, nR), error: error.slice(0, nR), timeUs: timeUs.slice(0, nR), wallUs: wallUs.slice(0, nR) },
    unreachable: { excess, error: error.slice(nR), iterations: iterations.slice(nR), timeUs: unreach.map((_, k) => (nR + k < timed ? timeUs[nR + k] : null)) },
    nanCount,
    limitViolations,
    mismatches,
    totalCount: { reachable: file.reachable.length, unreachable: file.unreachable.length },
  };
}

async function runPose(cfg: PoseConfig): Promise<PoseResult> {
  const { Skeleton } = await import('../src/core/chain/skeleton');
  const ik = await import('../src/core/ik/index');
  const chain = loadChain(cfg.chain);
  const cases = firstCases(loadTargets(cfg.chain).reachable, cfg.count);
  const sk = new Skeleton(chain);
  const solver = ik.SOLVERS[cfg.solver as keyof typeof ik.SOLVERS];
  if (!solver) throw new Error(`unknown solver ${cfg.solver}`);
  const tol = 1e-5;
  const opts = ik.withDefaults({ variant: cfg.variant, tolerance: tol, orientationTolerance: tol, restarts: cfg.restarts, seed: 1 });
  const problems = cases.map((c) => ik.makeProblem(sk, [{ position: c.position, rotation: c.rotation }]));
  const workspace = solver.createWorkspace(problems[0], opts);
  const zeros = new Float64Array(sk.dof);
  const out: PoseResult = {
    kind: 'pose', chain: cfg.chain, solver: cfg.solver, variant: cfg.variant, restarts: cfg.restarts, passes: 0, count: cases.length,
    success: [], iterations: [], restartsUsed: [], positionError: [], orientationError: [], timeUs: [], nanCount: 0, limitViolations: 0,
  };
  let steps = 0;
  const counted = { workspace, onStep: () => { steps++; } };
  for (const problem of problems) {
    sk.setQ(zeros);
    steps = 0;
    const r = ik.solve(problem, solver, opts, counted);
    const finite = [...r.q].every(Number.isFinite) && Number.isFinite(r.positionError) && Number.isFinite(r.orientationError);
    if (!finite) out.nanCount++;
    for (let v = 0; v < sk.dof; v++) if (!(r.q[v] >= sk.lower[v] - 1e-12 && r.q[v] <= sk.upper[v] + 1e-12)) out.limitViolations++;
    out.success.push(r.positionError <= tol && r.orientationError <= tol && r.iterations <= 100);
    out.iterations.push(steps);
    out.restartsUsed.push(r.restartsUsed);
    out.positionError.push(r.positionError);
    out.orientationError.push(r.orientationError);
  }
  const hooks = { workspace };
  const { timeUs, wallUs, passes } = timePasses(problems.length, (i) => { sk.setQ(zeros); ik.solve(problems[i], solver, opts, hooks); }, cfg.budget);
  out.timeUs = timeUs;
  out.wallUs = wallUs;
  out.passes = passes;
  return out;
}

async function runScale(cfg: ScaleConfig): Promise<ScaleResult> {
  const { Skeleton } = await import('../src/core/chain/skeleton');
  const ik = await import('../src/core/ik/index');
  const name = `snake${cfg.n}`;
  const sk = new Skeleton(loadChain(name));
  const cases = firstCases(loadTargets(name).reachable, cfg.targets);
  const solver = ik.SOLVERS[cfg.solver as keyof typeof ik.SOLVERS];
  const opts = ik.withDefaults({ variant: cfg.variant, ...cfg.options });
  const problems = cases.map((c) => ik.makeProblem(sk, [{ position: c.position }]));
  const workspace = solver.createWorkspace(problems[0], opts);
  const zeros = new Float64Array(sk.dof);
  // time (reset + steps) and the reset alone (setQ runs FK), per target; the steps' time is the difference
  const withSteps = timePasses(problems.length, (i) => {
    sk.setQ(zeros);
    for (let k = 0; k < cfg.steps; k++) solver.step(problems[i], workspace, opts);
  }, cfg.budget);
  const resetOnly = timePasses(problems.length, () => sk.setQ(zeros), { ...cfg.budget, seconds: cfg.budget.seconds / 4 });
  return {
    kind: 'scale', n: cfg.n, solver: cfg.solver, variant: cfg.variant, steps: cfg.steps, passes: withSteps.passes, targets: problems.length,
    stepsTimeUs: withSteps.timeUs.map((t, i) => t - resetOnly.timeUs[i]),
    stepsWallUs: withSteps.wallUs.map((t, i) => t - resetOnly.wallUs[i]),
    resetUs: resetOnly.timeUs,
  };
}

/**
 * Warm-up: in this fresh process (nothing optimised yet), `solves` solves of the chain's reachable
 * targets in order, cycling, each from the straight start through solve() with one workspace (as the
 * position run does), timed in blocks of WARMUP_BLOCK consecutive solves (CPU time of this process,
 * which other processes on the shared machine barely change; a single solve is too short for its
 * 1 µs resolution). With `warmed`, the core's warmUp runs to its end first, in slices of 10 ms as the
 * page's idle callbacks would run it.
 */
async function runWarmup(cfg: WarmupConfig): Promise<WarmupResult> {
  let warmUpMs = 0, warmUpSolves = 0;
  if (cfg.warmed) {
    const { warmUp, warmUpProgress } = await import('../src/core/ik/warmup');
    const t0 = performance.now();
    while (!warmUp(10)) { /* slices of 10 ms */ }
    warmUpMs = performance.now() - t0;
    warmUpSolves = warmUpProgress().solves;
  }
  const { Skeleton } = await import('../src/core/chain/skeleton');
  const ik = await import('../src/core/ik/index');
  const sk = new Skeleton(loadChain(cfg.chain));
  const cases = loadTargets(cfg.chain).reachable;
  const solver = ik.SOLVERS[cfg.solver as keyof typeof ik.SOLVERS];
  const opts = ik.withDefaults({ variant: cfg.variant });
  const problems = cases.map((c) => ik.makeProblem(sk, [{ position: c.position }]));
  const hooks = { workspace: solver.createWorkspace(problems[0], opts) };
  const zeros = new Float64Array(sk.dof);
  const blockUs: number[] = [], blockWallUs: number[] = [];
  for (let i = 0; i < cfg.solves; i += WARMUP_BLOCK) {
    const w0 = performance.now(), c0 = cpuNow();
    for (let k = i; k < i + WARMUP_BLOCK; k++) {
      sk.q.set(zeros);
      ik.solve(problems[k % problems.length], solver, opts, hooks);
    }
    blockUs.push(cpuNow() - c0);
    blockWallUs.push((performance.now() - w0) * 1000);
  }
  return { kind: 'warmup', chain: cfg.chain, solver: cfg.solver, variant: cfg.variant, warmed: cfg.warmed, warmUpMs, warmUpSolves, targets: problems.length, block: WARMUP_BLOCK, blockUs, blockWallUs };
}

/** Solves a warm-up block (its targets: WARMUP_BLOCK consecutive ones of the list). */
const WARMUP_BLOCK = 10;

async function runAlloc(cfg: AllocConfig): Promise<AllocResult> {
  const { Skeleton } = await import('../src/core/chain/skeleton');
  const ik = await import('../src/core/ik/index');
  const solver = ik.SOLVERS[cfg.solver as keyof typeof ik.SOLVERS];
  const runs: AllocRun[] = [];
  for (const run of cfg.runs) {
    const sk = new Skeleton(loadChain(run.chain));
    const cases = loadTargets(run.chain).reachable.slice(0, 50);
    const opts = ik.withDefaults({ variant: cfg.variant, ...(run.pose ? { tolerance: 1e-5, orientationTolerance: 1e-5 } : {}) });
    const problems = cases.map((c) => ik.makeProblem(sk, [{ position: c.position, rotation: run.pose ? c.rotation : null }]));
    const workspace = solver.createWorkspace(problems[0], opts);
    // steady state: 25 steps towards a target, then the next target from the straight start. The
    // reset runs forward kinematics, which may allocate itself: the same loop without the steps is
    // measured too (the harness), and subtracted.
    let k = 0, t = 0;
    const step = () => {
      solver.step(problems[t], workspace, opts);
      if (++k === 25) { k = 0; t = (t + 1) % problems.length; sk.q.fill(0); sk.forward(); }
    };
    let k2 = 0;
    const harness = () => { if (++k2 === 25) { k2 = 0; sk.q.fill(0); sk.forward(); } };
    const measured = await measureAllocation(step, run.iterations, run.chain, run.pose);
    const base = await measureAllocation(harness, run.iterations, run.chain, run.pose, false);
    runs.push({
      ...measured,
      rawBytesPerIteration: measured.bytesPerIteration,
      harnessBytesPerIteration: base.bytesPerIteration,
      bytesPerIteration: Math.max(0, measured.bytesPerIteration - (Number.isFinite(base.bytesPerIteration) ? base.bytesPerIteration : 0)),
    });
  }
  return { kind: 'alloc', solver: cfg.solver, variant: cfg.variant ?? null, runs };
}

/**
 * Heap bytes allocated per call of `step` in steady state: after a warm-up, the loop is cut in
 * chunks; each chunk's heap growth (process.memoryUsage().heapUsed before and after, minus the
 * growth of an empty chunk, which is the measuring itself) divided by its length, median over
 * the chunks in which no collection ran (a collection shows as a drop). The whole loop's growth
 * is reported too, with the number of collections seen by a PerformanceObserver ('gc' entries):
 * with none, it is exact.
 */
async function measureAllocation(step: () => void, iterations: number, chain: string, pose: boolean, sample = true): Promise<AllocRun> {
  const heap = () => process.memoryUsage().heapUsed;
  for (let i = 0; i < Math.max(2000, iterations / 10); i++) step();
  const chunk = Math.max(10, Math.min(1000, Math.floor(iterations / 100)));
  const chunkCount = Math.max(1, Math.floor(iterations / chunk));
  const loop = (n: number) => { for (let i = 0; i < n; i++) step(); };
  // overhead of measuring an empty chunk
  gc();
  const empty: number[] = [];
  for (let i = 0; i < 50; i++) { const a = heap(); loop(0); empty.push(heap() - a); }
  empty.sort((a, b) => a - b);
  const overhead = empty[Math.floor(empty.length / 2)];

  let gcCount = 0;
  const obs = new PerformanceObserver((list) => { gcCount += list.getEntries().length; });
  obs.observe({ entryTypes: ['gc'] });
  gc();
  await new Promise((r) => setTimeout(r, 10));
  gcCount = 0;
  const sampling = sample ? await startHeapSampling() : null;
  const perChunk = new Float64Array(chunkCount).fill(NaN);
  let withGc = 0;
  const h0 = heap();
  for (let c = 0; c < chunkCount; c++) {
    const a = heap();
    loop(chunk);
    const d = heap() - a - overhead;
    if (d < 0) withGc++;
    else perChunk[c] = d / chunk;
  }
  const h1 = heap();
  await sampling?.stop(`${chain}${pose ? '-pose' : ''}`);
  await new Promise((r) => setTimeout(r, 10));
  obs.disconnect();
  const clean = [...perChunk].filter((x) => !Number.isNaN(x)).sort((a, b) => a - b);
  const total = (h1 - h0 - chunkCount * 2 * overhead) / (chunk * chunkCount);
  return {
    chain,
    pose,
    iterations: chunk * chunkCount,
    bytesPerIteration: clean.length ? clean[Math.floor(clean.length / 2)] : NaN,
    totalBytesPerIteration: total,
    gcCount,
    chunks: chunkCount,
    chunksWithGc: withGc,
  };
}

/**
 * With BENCH_HEAP_SAMPLE=<prefix> (bench/profile.ts heap), V8's sampling heap profiler records every
 * allocation of the measured loop, including objects already collected, and writes
 * <prefix>-<chain>.heapprofile. Sampling allocates itself, so the numbers measured meanwhile are not
 * the ones to report.
 */
async function startHeapSampling(): Promise<{ stop: (name: string) => Promise<void> } | null> {
  const prefix = process.env.BENCH_HEAP_SAMPLE;
  if (!prefix) return null;
  const { Session } = await import('node:inspector/promises');
  const { writeFileSync } = await import('node:fs');
  const session = new Session();
  session.connect();
  await session.post('HeapProfiler.startSampling', { samplingInterval: 256, includeObjectsCollectedByMajorGC: true, includeObjectsCollectedByMinorGC: true });
  return {
    async stop(name) {
      const { profile } = await session.post('HeapProfiler.stopSampling');
      writeFileSync(`${prefix}-${name}.heapprofile`, JSON.stringify(profile));
      session.disconnect();
    },
  };
}

async function main(): Promise<void> {
  const arg = process.argv[2];
  if (!arg) throw new Error("usage: node --expose-gc --import tsx bench/worker.ts '<config JSON>'");
  const cfg = JSON.parse(arg) as WorkerConfig;
  const load0 = loadavg()[0], t0 = performance.now();
  let result: WorkerResult;
  switch (cfg.kind) {
    case 'position': result = await runPosition(cfg); break;
    case 'pose': result = await runPose(cfg); break;
    case 'scale': result = await runScale(cfg); break;
    case 'alloc': result = await runAlloc(cfg); break;
    case 'warmup': result = await runWarmup(cfg); break;
    default: throw new Error(`unknown config kind ${JSON.stringify((cfg as { kind: unknown }).kind)}`);
  }
  result.load = { start: load0, end: loadavg()[0], seconds: (performance.now() - t0) / 1000 };
  process.stdout.write(JSON.stringify(result) + '\n');
}

main().catch((e: unknown) => {
  process.stderr.write(`${e instanceof Error ? e.stack ?? e.message : String(e)}\n`);
  process.exit(1);
});
