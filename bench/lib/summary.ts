/**
 * From the workers' per-target records to the numbers the issue asks for, and the goals checked
 * against them (all ratios from the same run). Each of our iterative solvers runs in two variants
 * (lecture, enhanced); every figure and goal says which.
 */
import type { AllocResult, PeerName, PoseResult, PositionResult, ScaleResult, Variant, WorkerResult } from './config';
import { PEERS } from './config';
import { fitExponent, median, p95 } from './stats';
import type { PageWeight } from './pages';
import type { Baseline } from './baseline';
import { isMixedChain } from './mixedChains';
import { WARMUP_FACTOR, WARMUP_GOAL_SOLVES, type WarmupSummary } from './warmup';

/** A configuration's solver with its variant, as in tables and ids: "ccd:lecture", "ccd:enhanced"; the analytic solver and the peers by name. */
export const solverId = (solver: string, variant: Variant | null | undefined): string => (variant ? `${solver}:${variant}` : solver);

/** Whether a position summary is one of the generated mixed chains (its own table and goal, not the shared chains'). */
export const isMixed = (s: { chain: string }): boolean => isMixedChain(s.chain);

/**
 * Results of a run from before the variants (format kinematics-bench/1): our iterative solvers ran
 * with their defaults of then, which are today's enhanced variant. Gives them that name.
 */
export function nameLegacyVariants(raw: WorkerResult[]): WorkerResult[] {
  return raw.map((r) => {
    const named = r as { variant?: Variant | null };
    if (named.variant !== undefined) return r;
    const ours = !(PEERS as readonly string[]).includes(r.solver) && r.solver !== 'analytic';
    return { ...r, variant: ours ? 'enhanced' : null } as WorkerResult;
  });
}

/** An unreachable target counts as stretched when the effector ends within this of the closest reachable distance. */
export const STRETCH_TOLERANCE = 1e-3;

export interface RatioToPeer {
  /** our median time per reachable solve ÷ the peer's, over the same first `targets` reachable targets */
  ratio: number;
  targets: number;
  oursSuccessRate: number;
  peerSuccessRate: number;
  peerJoints: 'hinges' | 'ball joints';
}

export interface PositionSummary {
  chain: string;
  solver: string;
  /** our iterative solvers' variant; null for the peers and the analytic solver */
  variant: Variant | null;
  /** solverId(solver, variant) */
  id: string;
  peer: boolean;
  label: string;
  joints: 'hinges' | 'ball joints';
  iteration: string;
  settings: Record<string, unknown>;
  passes: number;
  reachable: {
    count: number; total: number; success: number; successRate: number;
    /** over the successful solves */
    iterationsMedian: number; iterationsP95: number;
    /** CPU time of the benchmark process (the reported time) */
    timeMedianUs: number; timePerIterationMedianUs: number;
    /** wall time, for reference (inflated when other processes share the cores) */
    wallMedianUs: number;
  };
  unreachable: {
    count: number; total: number;
    /** targets with a defined excess (the arms have none) */
    measured: number; stretched: number; stretchedRate: number;
    excessMedian: number; excessP95: number; excessMax: number;
    iterationsMedian: number; timeMedianUs: number;
    /** how many of them were timed (all were solved for the accuracy figures) */
    timed: number;
  };
  nanCount: number;
  limitViolations: number;
  mismatches: number;
  ratios: Partial<Record<PeerName, RatioToPeer>>;
  load?: { start: number; end: number };
}

const isPeer = (s: string) => (PEERS as readonly string[]).includes(s);

export function summarizePosition(results: PositionResult[]): PositionSummary[] {
  const byKey = new Map(results.map((r) => [`${r.chain}/${r.solver}`, r]));
  return results.map((r) => {
    const R = r.reachable, U = r.unreachable;
    const okIters = R.iterations.filter((_, i) => R.success[i]);
    const perIter = R.timeUs.map((t, i) => t / Math.max(1, R.iterations[i]));
    const excess = U.excess.filter((e): e is number => e !== null);
    const stretched = excess.filter((e) => e <= STRETCH_TOLERANCE).length;
    const ratios: PositionSummary['ratios'] = {};
    if (!isPeer(r.solver)) {
      for (const peer of PEERS) {
        const p = byKey.get(`${r.chain}/${peer}`);
        if (!p) continue;
        const k = Math.min(p.reachable.timeUs.length, R.timeUs.length);
        if (k === 0) continue;
        const rate = (s: boolean[]) => s.slice(0, k).filter(Boolean).length / k;
        ratios[peer] = {
          ratio: median(R.timeUs.slice(0, k)) / median(p.reachable.timeUs.slice(0, k)),
          targets: k,
          oursSuccessRate: rate(R.success),
          peerSuccessRate: rate(p.reachable.success),
          peerJoints: p.joints,
        };
      }
    }
    return {
      chain: r.chain,
      solver: r.solver,
      variant: r.variant ?? null,
      id: solverId(r.solver, r.variant),
      peer: isPeer(r.solver),
      label: r.label,
      joints: r.joints,
      iteration: r.iteration,
      settings: r.settings,
      passes: r.passes,
      reachable: {
        count: R.success.length, total: r.totalCount.reachable,
        success: R.success.filter(Boolean).length,
        successRate: R.success.length ? R.success.filter(Boolean).length / R.success.length : NaN,
        iterationsMedian: median(okIters), iterationsP95: p95(okIters),
        timeMedianUs: median(R.timeUs), timePerIterationMedianUs: median(perIter),
        wallMedianUs: median(R.wallUs ?? []),
      },
      unreachable: {
        count: U.error.length, total: r.totalCount.unreachable,
        measured: excess.length, stretched, stretchedRate: excess.length ? stretched / excess.length : NaN,
        excessMedian: median(excess), excessP95: p95(excess), excessMax: excess.length ? Math.max(...excess) : NaN,
        iterationsMedian: median(U.iterations), timeMedianUs: median(U.timeUs.filter((t): t is number => typeof t === 'number')),
        timed: U.timeUs.filter((t) => typeof t === 'number').length,
      },
      nanCount: r.nanCount,
      limitViolations: r.limitViolations,
      mismatches: r.mismatches,
      ratios,
      load: (r as WorkerResult).load,
    };
  });
}

export interface PoseSummary {
  chain: string; solver: string; variant: Variant; id: string; restarts: number; count: number; passes: number;
  successRate: number; timeMedianUs: number; timeMeanUs: number; timeP95Us: number; wallMedianUs: number;
  iterationsMedian: number; restartsUsedMedian: number; restartsUsedMax: number;
  nanCount: number; limitViolations: number;
}

export function summarizePose(results: PoseResult[]): PoseSummary[] {
  return results.map((r) => ({
    chain: r.chain, solver: r.solver, variant: r.variant, id: solverId(r.solver, r.variant), restarts: r.restarts, count: r.count, passes: r.passes,
    successRate: r.success.filter(Boolean).length / Math.max(1, r.count),
    timeMedianUs: median(r.timeUs), timeMeanUs: r.timeUs.reduce((s, t) => s + t, 0) / Math.max(1, r.timeUs.length), timeP95Us: p95(r.timeUs),
    wallMedianUs: median(r.wallUs ?? []),
    iterationsMedian: median(r.iterations), restartsUsedMedian: median(r.restartsUsed), restartsUsedMax: Math.max(0, ...r.restartsUsed),
    nanCount: r.nanCount, limitViolations: r.limitViolations,
  }));
}

export interface ScaleSummary {
  solver: string;
  variant: Variant;
  id: string;
  sizes: { n: number; perIterationUs: number; perIterationWallUs: number; stepsTimeUs: number; resetUs: number; steps: number; passes: number; targets: number }[];
  /** least-squares exponent k of time per iteration ∝ n^k over all sizes */
  exponent: number;
  /** the local slope between the two largest sizes */
  exponentLargest: number;
  /** time of 10 iterations on snake1000 from the straight start, ms (CPU) */
  snake1000TenIterationsMs: number;
  /** one forward kinematics of snake1000 (the reset), ms: a frame needs it too */
  snake1000ResetMs: number;
}

export function summarizeScale(results: ScaleResult[]): ScaleSummary[] {
  const ids = [...new Set(results.map((r) => solverId(r.solver, r.variant)))];
  return ids.map((id) => {
    const mine = results.filter((r) => solverId(r.solver, r.variant) === id);
    const { solver, variant } = mine[0];
    const sizes = mine.sort((a, b) => a.n - b.n).map((r) => ({
      n: r.n, steps: r.steps, passes: r.passes, targets: r.targets,
      stepsTimeUs: median(r.stepsTimeUs), perIterationUs: median(r.stepsTimeUs) / r.steps,
      perIterationWallUs: median(r.stepsWallUs ?? []) / r.steps, resetUs: median(r.resetUs ?? []),
    }));
    const last = sizes.slice(-2);
    const big = sizes.find((s) => s.n === 1000);
    return {
      solver,
      variant,
      id,
      sizes,
      exponent: fitExponent(sizes.map((s) => s.n), sizes.map((s) => s.perIterationUs)),
      exponentLargest: last.length === 2 ? Math.log(last[1].perIterationUs / last[0].perIterationUs) / Math.log(last[1].n / last[0].n) : NaN,
      snake1000TenIterationsMs: big ? (big.perIterationUs * 10) / 1000 : NaN,
      snake1000ResetMs: big ? big.resetUs / 1000 : NaN,
    };
  });
}

export interface Goal {
  id: string;
  goal: string;
  measured: string;
  /** null when it could not be measured in this run */
  met: boolean | null;
  /** which variant of our solvers the goal is about: 'both' when each variant must meet it, null when none applies (page weight, the analytic solver) */
  variant: Variant | 'both' | null;
}

/** Issue 17: what the playground may load before its first frame (gzip -9). */
const FIRST_FRAME_LIMIT = 200 * 1024;

/** Issue 17's chains for lecture FABRIK against FIK (hinges both sides) and for hinge FABRIK against FIK's ball joints. */
const LECTURE_FABRIK_CHAINS: readonly string[] = ['planar3', 'planar10'];
const HINGE_FABRIK_CHAINS: readonly string[] = ['spatial7', 'snake100'];

/** The chains issue 3 names for its success rates. */
const ISSUE3_CHAINS: readonly string[] = ['planar3', 'planar10', 'spatial7', 'snake100'];

/**
 * Issue 12: lecture CCD against three.js CCDIKSolver (the same algorithm), time per solve at most
 * this fraction of the peer's, with success within LECTURE_SUCCESS_BAND of the peer's.
 */
export const LECTURE_CCD_LIMITS: Readonly<Record<string, number>> = { planar3: 1 / 2, planar10: 1 / 2, spatial7: 1 / 2, snake100: 1 / 20 };
export const LECTURE_SUCCESS_BAND = 0.01;

/**
 * "The enhanced variant keeps or improves every result in bench/results/latest.md": a time counts as
 * kept when it is at most this factor of the baseline's, after the machine factor (CPU times move by
 * up to ±30 % between runs on this shared machine: bench/NOTES.md § Method).
 */
export const KEEP_TIME_TOLERANCE = 1.25;

const pct = (x: number) => `${(100 * x).toFixed(1)} %`;
const fmtRatio = (x: number) => (x >= 1 ? `${x.toFixed(2)}×` : `1/${(1 / x).toFixed(1)}`);
const short = (x: number) => (x >= 100 ? x.toFixed(0) : x >= 10 ? x.toFixed(1) : x.toPrecision(3));
const NAMES: Record<string, string> = { ccd: 'CCD', dls: 'DLS', sdls: 'SDLS', fabrik: 'FABRIK', 'jacobian-transpose': 'Jacobian transpose', 'pseudo-inverse': 'pseudo-inverse', analytic: 'analytic' };
const nameOf = (solver: string, variant: Variant | null) => `${NAMES[solver] ?? solver}${variant ? ` ${variant}` : ''}`;

/** The issue's goals, per chain, solver and variant, from this run's numbers (and, for "keeps", the baseline's). */
export function evaluateGoals(allPos: PositionSummary[], scale: ScaleSummary[], alloc: AllocResult[], pages: PageWeight[] | null, pose: PoseSummary[] = [], baseline: Baseline | null = null, warmup: WarmupSummary[] = []): Goal[] {
  const goals: Goal[] = [];
  const pos = allPos.filter((s) => !isMixed(s));
  const ours = (solver: string, variant: Variant | null = 'enhanced') => pos.filter((s) => s.solver === solver && s.variant === variant);
  // issue 12: lecture CCD against three.js CCDIKSolver, the same algorithm
  for (const s of ours('ccd', 'lecture')) {
    const r = s.ratios['three-ccd'];
    const limit = LECTURE_CCD_LIMITS[s.chain];
    if (!r || limit === undefined) continue;
    const gap = r.oursSuccessRate - r.peerSuccessRate;
    goals.push({
      id: `lecture-ccd-vs-three/${s.chain}`,
      goal: `CCD lecture ≤ 1/${Math.round(1 / limit)} of three.js CCDIKSolver's time per solve, success within ${100 * LECTURE_SUCCESS_BAND} percentage point of it (${s.chain})`,
      measured: `${fmtRatio(r.ratio)} of its time; success ${pct(r.oursSuccessRate)} vs ${pct(r.peerSuccessRate)} (${gap >= 0 ? '+' : '−'}${(100 * Math.abs(gap)).toFixed(1)} points; ${r.targets} targets)`,
      met: r.ratio <= limit && Math.abs(gap) <= LECTURE_SUCCESS_BAND + 1e-12,
      variant: 'lecture',
    });
  }
  // issue 3: success within the protocol's 100 iterations on the shared chains (the defaults of then: enhanced)
  for (const [solvers, floor] of [[['ccd', 'dls', 'sdls', 'fabrik'], 0.99], [['pseudo-inverse'], 0.95]] as const) {
    for (const solver of solvers) {
      for (const s of ours(solver)) {
        if (!ISSUE3_CHAINS.includes(s.chain)) continue;
        goals.push({
          id: `issue3-success/${solver}/${s.chain}`,
          goal: `${nameOf(solver, 'enhanced')} ≥ ${100 * floor} % success within 100 iterations (${s.chain})`,
          measured: `${pct(s.reachable.successRate)} of ${s.reachable.count}`,
          met: s.reachable.successRate >= floor,
          variant: 'enhanced',
        });
      }
    }
  }
  // issue 3: full 6-D poses of the real arms with restarts, ≥ 99.9 % and a median under 0.2 ms
  for (const s of pose) {
    if (s.restarts === 0 || s.variant !== 'enhanced' || !['dls', 'sdls'].includes(s.solver)) continue;
    goals.push({
      id: `arm-pose/${s.solver}/${s.chain}/${s.restarts}`,
      goal: `${nameOf(s.solver, 'enhanced')} ≥ 99.9 % of full 6-D poses, median < 0.2 ms (${s.chain}, ${s.restarts} restarts)`,
      measured: `${pct(s.successRate)} of ${s.count}; median ${s.timeMedianUs.toFixed(0)} µs`,
      met: s.successRate >= 0.999 && s.timeMedianUs < 200,
      variant: 'enhanced',
    });
  }
  for (const s of ours('ccd')) {
    const r = s.ratios['three-ccd'];
    if (!r) continue;
    const limit = s.chain === 'snake100' ? 1 / 20 : 1 / 3;
    goals.push({
      id: `ccd-vs-three/${s.chain}`,
      goal: `CCD enhanced ≤ ${s.chain === 'snake100' ? '1/20' : '1/3'} of three.js CCDIKSolver's time per solve at no lower success (${s.chain})`,
      measured: `${fmtRatio(r.ratio)} of its time; success ${pct(r.oursSuccessRate)} vs ${pct(r.peerSuccessRate)} (${r.targets} targets)`,
      met: r.ratio <= limit && r.oursSuccessRate >= r.peerSuccessRate,
      variant: 'enhanced',
    });
  }
  for (const solver of ['dls', 'sdls']) {
    for (const s of ours(solver)) {
      const r = s.ratios['cci-tuned'];
      goals.push({
        id: `${solver}-success/${s.chain}`,
        goal: `${nameOf(solver, 'enhanced')} ≥ 99.8 % success (${s.chain})`,
        measured: `${pct(s.reachable.successRate)} of ${s.reachable.count}`,
        met: s.reachable.successRate >= 0.998,
        variant: 'enhanced',
      });
      if (r) {
        goals.push({
          id: `${solver}-vs-cci/${s.chain}`,
          goal: `${nameOf(solver, 'enhanced')} ≤ 1/10 of tuned closed-chain-ik's time per solve (${s.chain})`,
          measured: `${fmtRatio(r.ratio)} (${r.targets} targets)`,
          met: r.ratio <= 0.1,
          variant: 'enhanced',
        });
      }
    }
  }
  for (const s of ours('fabrik')) {
    const r = s.ratios.fik;
    if (!r) continue;
    goals.push({
      id: `fabrik-vs-fik/${s.chain}`,
      goal: `FABRIK enhanced with true hinges no slower than FIK (${s.chain}${r.peerJoints === 'ball joints' ? ', where FIK solves with ball joints' : ''})`,
      measured: `${fmtRatio(r.ratio)} of its time; success ${pct(r.oursSuccessRate)} vs ${pct(r.peerSuccessRate)}`,
      met: r.ratio <= 1,
      variant: 'enhanced',
    });
  }
  // issue 17: lecture FABRIK against FIK (hinges on both sides on the planar chains), hinge FABRIK against FIK's ball joints
  for (const s of ours('fabrik', 'lecture')) {
    const r = s.ratios.fik;
    if (!r || !LECTURE_FABRIK_CHAINS.includes(s.chain)) continue;
    goals.push({
      id: `lecture-fabrik-vs-fik/${s.chain}`,
      goal: `FABRIK lecture ≤ 1× FIK's time per solve at no lower success (${s.chain}, hinges on both sides)`,
      measured: `${fmtRatio(r.ratio)} of its time; success ${pct(r.oursSuccessRate)} vs ${pct(r.peerSuccessRate)} (${r.targets} targets)`,
      met: r.ratio <= 1 && r.oursSuccessRate >= r.peerSuccessRate,
      variant: 'lecture',
    });
  }
  for (const s of ours('fabrik')) {
    const r = s.ratios.fik;
    if (!r || !HINGE_FABRIK_CHAINS.includes(s.chain)) continue;
    goals.push({
      id: `hinge-fabrik-vs-fik/${s.chain}`,
      goal: `FABRIK enhanced (hinges) ≤ 2× FIK's time per solve (ball joints) at ≥ 99 % success (${s.chain})`,
      measured: `${fmtRatio(r.ratio)} of its time; success ${pct(r.oursSuccessRate)} vs ${pct(r.peerSuccessRate)} (${r.targets} targets)`,
      met: r.ratio <= 2 && r.oursSuccessRate >= 0.99,
      variant: 'enhanced',
    });
  }
  // issue 17: within 1.5× of the steady speed after at most 200 solves, after the warm-up the page runs in idle time
  for (const w of warmup.filter((x) => x.warmed)) {
    const cold = warmup.find((x) => !x.warmed && x.chain === w.chain && x.solver === w.solver && x.variant === w.variant);
    const n = (x: WarmupSummary) => (Number.isNaN(x.solvesToSteady) ? `more than ${x.solves / 2}` : `${x.solvesToSteady}`);
    goals.push({
      id: `warmup/${w.chain}/${solverId(w.solver, w.variant as Variant)}`,
      goal: `${nameOf(w.solver, w.variant as Variant)}: within ${WARMUP_FACTOR}× of the steady speed after ≤ ${WARMUP_GOAL_SOLVES} solves, after warmUp in idle time (${w.chain})`,
      measured: `${n(w)} solves after warmUp (${w.warmUpMs.toFixed(0)} ms, ${w.warmUpSolves} solves); ${cold ? `${n(cold)} in a cold process` : 'cold not measured'}`,
      met: w.solvesToSteady <= WARMUP_GOAL_SOLVES,
      variant: w.variant as Variant,
    });
  }
  for (const solver of ['ccd', 'dls', 'fabrik']) {
    for (const s of ours(solver)) {
      if (s.unreachable.measured === 0) continue;
      goals.push({
        id: `${solver}-stretch/${s.chain}`,
        goal: `${nameOf(solver, 'enhanced')} stretches 100 % of unreachable targets (${s.chain})`,
        measured: `${pct(s.unreachable.stretchedRate)} within ${STRETCH_TOLERANCE} m; excess median ${s.unreachable.excessMedian.toExponential(1)}, max ${s.unreachable.excessMax.toExponential(1)} m`,
        met: s.unreachable.stretched === s.unreachable.measured,
        variant: 'enhanced',
      });
    }
  }
  for (const s of scale) {
    if (s.variant !== 'enhanced') continue;
    goals.push({
      id: `scale-exponent/${s.solver}`,
      goal: `${nameOf(s.solver, 'enhanced')} time per iteration grows at most as n^1.1 (snakes of 10…1000 joints)`,
      measured: `exponent ${s.exponent.toFixed(2)} (fit over ${s.sizes.length} sizes); ${s.exponentLargest.toFixed(2)} between the two largest`,
      met: Number.isFinite(s.exponent) ? s.exponent <= 1.1 : null,
      variant: 'enhanced',
    });
    if (Number.isFinite(s.snake1000TenIterationsMs)) {
      goals.push({
        id: `snake1000-frame/${s.solver}`,
        goal: `${nameOf(s.solver, 'enhanced')}: 10 iterations of snake1000 ≤ 2 ms`,
        measured: `${s.snake1000TenIterationsMs.toFixed(2)} ms`,
        met: s.snake1000TenIterationsMs <= 2,
        variant: 'enhanced',
      });
    }
  }
  // the hot path allocates nothing, in either variant (issue 12: "keep the hot path allocation-free")
  for (const a of alloc) {
    const worst = Math.max(...a.runs.map((r) => r.bytesPerIteration));
    goals.push({
      id: `alloc/${solverId(a.solver, a.variant)}`,
      goal: `${nameOf(a.solver, a.variant)}: 0 bytes allocated per iteration in steady state`,
      measured: a.runs.map((r) => `${r.chain}${r.pose ? ' (pose)' : ''} ${fmtBytes(r.bytesPerIteration)}`).join(', '),
      met: Number.isFinite(worst) ? worst === 0 : null,
      variant: a.variant,
    });
  }
  goals.push(...mixedGoals(allPos.filter(isMixed)));
  if (baseline) goals.push(...keepGoals(baseline, allPos.filter((s) => !isMixed(s)), pose, scale, alloc));
  // issue 17: the playground's first frame ≤ 200 KB gzip, lesson pages stay ≤ 150 KB (the page/ goals below)
  for (const p of (pages ?? []).filter((x) => x.kind === 'playground')) {
    goals.push({
      id: `first-frame/${p.page}`,
      goal: `${p.page} (playground) loads ≤ ${FIRST_FRAME_LIMIT / 1024} KB gzip before its first frame (issue 17)`,
      measured: `${(p.gzipBytes / 1024).toFixed(1)} KB gzip -9${p.gzipDefaultBytes === undefined ? '' : `, ${(p.gzipDefaultBytes / 1024).toFixed(1)} KB at gzip's default level`}, in ${p.files.length} files`,
      met: p.gzipBytes <= FIRST_FRAME_LIMIT,
      variant: null,
    });
  }
  for (const p of pages ?? []) {
    goals.push({
      id: `page/${p.page}`,
      goal: `${p.page} (${p.kind}) loads ≤ ${p.limitBytes / 1024} KB gzip up front`,
      measured: `${(p.gzipBytes / 1024).toFixed(1)} KB in ${p.files.length} files`,
      met: p.gzipBytes <= p.limitBytes,
      variant: null,
    });
  }
  return goals;
}

/** Success over every target of the mixed chains, per solver and variant. */
export function mixedSuccess(mixed: PositionSummary[], solver: string, variant: Variant): { success: number; count: number; chains: number; worst: PositionSummary | null } {
  const mine = mixed.filter((s) => s.solver === solver && s.variant === variant);
  const success = mine.reduce((n, s) => n + s.reachable.success, 0), count = mine.reduce((n, s) => n + s.reachable.count, 0);
  const worst = mine.reduce<PositionSummary | null>((w, s) => (!w || s.reachable.successRate < w.reachable.successRate ? s : w), null);
  return { success, count, chains: mine.length, worst };
}

/**
 * Issue 12: enhanced CCD is as sure as the Jacobian methods (DLS) on the generated mixed chains
 * (./mixedChains.ts): its success over all their targets at least DLS's, and on no chain lower than
 * DLS's on that chain. The lecture variants' successes are reported beside it.
 */
function mixedGoals(mixed: PositionSummary[]): Goal[] {
  const ccd = mixedSuccess(mixed, 'ccd', 'enhanced'), dls = mixedSuccess(mixed, 'dls', 'enhanced');
  if (ccd.count === 0 || dls.count === 0) return [];
  const lc = mixedSuccess(mixed, 'ccd', 'lecture'), ld = mixedSuccess(mixed, 'dls', 'lecture');
  const rate = (x: { success: number; count: number }) => (x.count ? pct(x.success / x.count) : '–');
  const behind = mixed.filter((s) => s.solver === 'ccd' && s.variant === 'enhanced').filter((s) => {
    const d = mixed.find((x) => x.chain === s.chain && x.solver === 'dls' && x.variant === 'enhanced');
    return d !== undefined && s.reachable.successRate < d.reachable.successRate;
  });
  return [{
    id: 'mixed-ccd',
    goal: `CCD enhanced as sure as DLS enhanced on generated chains of ${mixed[0].chain.replace(/^mixed(\d+)-.*/, '$1')} joints mixing prismatic joints, tilted origins and limits (${ccd.chains} chains, every chain and over all)`,
    measured: `CCD enhanced ${rate(ccd)}, DLS enhanced ${rate(dls)} of ${ccd.count}; lecture: CCD ${rate(lc)}, DLS ${rate(ld)}${behind.length ? `; CCD behind on ${behind.map((s) => `${s.chain} (${pct(s.reachable.successRate)})`).join(', ')}` : ''}`,
    met: ccd.count === dls.count ? ccd.success >= dls.success && behind.length === 0 : null,
    variant: 'enhanced',
  }];
}

/**
 * Issue 12: "the enhanced variant keeps or improves every result in bench/results/latest.md". One goal
 * per section and solver: against the baseline (./baseline.ts: the committed latest.md of the last run
 * before the variants, when the defaults were today's enhanced variant), on the same configurations
 * with the same targets (a partial or quick run is n/a). Success and stretched shares may not fall,
 * NaN and limit violations not rise, bytes not rise, and times may not exceed KEEP_TIME_TOLERANCE ×
 * the baseline's × the machine factor: the median over the peers measured in both runs of (time
 * now ÷ time then), since the peers' code did not change (1 when no peer ran). Each regression is
 * named in the measured column.
 */
function keepGoals(base: Baseline, pos: PositionSummary[], pose: PoseSummary[], scale: ScaleSummary[], alloc: AllocResult[]): Goal[] {
  const goals: Goal[] = [];
  const factors: number[] = [];
  for (const b of base.position) {
    if (!isPeer(b.solver)) continue;
    const s = pos.find((x) => x.chain === b.chain && x.solver === b.solver);
    if (s && s.reachable.count === b.count && b.timeMedianUs > 0) factors.push(s.reachable.timeMedianUs / b.timeMedianUs);
  }
  const factor = factors.length ? median(factors) : 1;
  const machine = factors.length ? `machine factor ${factor.toFixed(2)} (median of ${factors.length} peers' time now ÷ then)` : 'no peer ran: times uncalibrated';
  const limit = KEEP_TIME_TOLERANCE * factor;
  const slower = (now: number, then: number) => now > then * limit;
  const verdict = (compared: number, regressions: string[]) => (compared === 0 ? null : regressions.length === 0);
  const text = (compared: number, total: number, regressions: string[]) => compared === 0 ? `no configuration of the baseline measured alike in this run (a partial or quick run)`
    : `${regressions.length ? `regressed: ${regressions.join('; ')}` : 'no regression'} (${compared} of ${total} configurations compared; ${machine})`;
  const since = `${base.source.commit}, ${base.source.started.slice(0, 16).replace('T', ' ')} UTC`;

  for (const solver of [...new Set(base.position.filter((b) => !isPeer(b.solver)).map((b) => b.solver))]) {
    const variant: Variant | null = solver === 'analytic' ? null : 'enhanced';
    const rows = base.position.filter((b) => b.solver === solver);
    const regressions: string[] = [];
    let compared = 0;
    for (const b of rows) {
      const s = pos.find((x) => x.chain === b.chain && x.solver === solver && x.variant === variant);
      if (!s || s.reachable.count !== b.count || s.unreachable.count !== b.unreachableCount) continue;
      compared++;
      const r: string[] = [];
      // the baseline's shares are rounded to 0.1 %: compare counts of targets
      if (s.reachable.success < Math.round(b.successRate * b.count)) r.push(`success ${pct(s.reachable.successRate)} < ${pct(b.successRate)}`);
      if (b.stretchedRate !== null && s.unreachable.measured > 0 && s.unreachable.stretched < Math.round(b.stretchedRate * s.unreachable.measured)) r.push(`stretched ${pct(s.unreachable.stretchedRate)} < ${pct(b.stretchedRate)}`);
      if (s.nanCount + s.limitViolations > b.nanAndLimits) r.push(`NaN+limits ${s.nanCount + s.limitViolations} > ${b.nanAndLimits}`);
      if (slower(s.reachable.timeMedianUs, b.timeMedianUs)) r.push(`${short(s.reachable.timeMedianUs)} µs/solve vs ${short(b.timeMedianUs)} (×${(s.reachable.timeMedianUs / b.timeMedianUs).toFixed(2)})`);
      if (r.length) regressions.push(`${b.chain}: ${r.join(', ')}`);
    }
    goals.push({
      id: `enhanced-keeps/position/${solver}`,
      goal: `${nameOf(solver, variant)} keeps or improves latest.md's position results of ${since} (success, stretched, NaN, µs/solve ≤ ${KEEP_TIME_TOLERANCE}× after the machine factor)`,
      measured: text(compared, rows.length, regressions),
      met: verdict(compared, regressions),
      variant,
    });
  }
  for (const solver of [...new Set(base.pose.map((b) => b.solver))]) {
    const rows = base.pose.filter((b) => b.solver === solver);
    const regressions: string[] = [];
    let compared = 0;
    for (const b of rows) {
      const s = pose.find((x) => x.chain === b.chain && x.solver === solver && x.variant === 'enhanced' && x.restarts === b.restarts);
      if (!s || s.count !== b.count) continue;
      compared++;
      const r: string[] = [];
      if (Math.round(s.successRate * s.count) < Math.round(b.successRate * b.count)) r.push(`success ${pct(s.successRate)} < ${pct(b.successRate)}`);
      if (slower(s.timeMedianUs, b.timeMedianUs)) r.push(`median ${short(s.timeMedianUs)} µs vs ${short(b.timeMedianUs)} (×${(s.timeMedianUs / b.timeMedianUs).toFixed(2)})`);
      if (r.length) regressions.push(`${b.chain} ${b.restarts} restarts: ${r.join(', ')}`);
    }
    goals.push({
      id: `enhanced-keeps/pose/${solver}`,
      goal: `${nameOf(solver, 'enhanced')} keeps or improves latest.md's arm poses of ${since} (success, median µs ≤ ${KEEP_TIME_TOLERANCE}× after the machine factor)`,
      measured: text(compared, rows.length, regressions),
      met: verdict(compared, regressions),
      variant: 'enhanced',
    });
  }
  for (const b of base.scale) {
    const s = scale.find((x) => x.solver === b.solver && x.variant === 'enhanced');
    const regressions: string[] = [];
    let compared = 0;
    for (const z of s?.sizes ?? []) {
      const then = b.perIterationUs[String(z.n)];
      if (then === undefined || z.targets !== b.targets) continue;
      compared++;
      if (slower(z.perIterationUs, then)) regressions.push(`n=${z.n}: ${short(z.perIterationUs)} µs/iter vs ${short(then)} (×${(z.perIterationUs / then).toFixed(2)})`);
    }
    goals.push({
      id: `enhanced-keeps/scale/${b.solver}`,
      goal: `${nameOf(b.solver, 'enhanced')} keeps or improves latest.md's µs per iteration on the snakes of ${since} (≤ ${KEEP_TIME_TOLERANCE}× after the machine factor)`,
      measured: text(compared, Object.keys(b.perIterationUs).length, regressions),
      met: verdict(compared, regressions),
      variant: 'enhanced',
    });
  }
  for (const b of base.alloc) {
    const variant: Variant | null = b.solver === 'analytic' ? null : 'enhanced';
    const a = alloc.find((x) => x.solver === b.solver && x.variant === variant);
    const regressions: string[] = [];
    let compared = 0;
    for (const run of a?.runs ?? []) {
      const key = `${run.chain}${run.pose ? ' (pose)' : ''}`;
      const then = b.bytesPerIteration[key];
      if (then === undefined || run.iterations !== b.iterations[key]) continue;
      compared++;
      if (!(run.bytesPerIteration <= then)) regressions.push(`${key}: ${fmtBytes(run.bytesPerIteration)} vs ${fmtBytes(then)}`);
    }
    goals.push({
      id: `enhanced-keeps/alloc/${b.solver}`,
      goal: `${nameOf(b.solver, variant)} keeps or improves latest.md's bytes per iteration of ${since}`,
      measured: compared === 0 ? 'no allocation run of the baseline measured alike in this run (a partial or quick run)' : regressions.length ? `regressed: ${regressions.join('; ')}` : `no regression (${compared} chains)`,
      met: verdict(compared, regressions),
      variant,
    });
  }
  return goals;
}

export function fmtBytes(b: number): string {
  if (!Number.isFinite(b)) return 'n/a';
  return b === 0 ? '0 B' : b < 10 ? `${b.toFixed(2)} B` : b < 1024 ? `${b.toFixed(0)} B` : `${(b / 1024).toFixed(1)} KB`;
}
