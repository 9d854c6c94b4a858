/**
 * Warm-up (issue 17): from one fresh process's solve times (bench/worker.ts runWarmup, blocks of
 * consecutive solves, wall time), how many solves it took until the solver ran within WARMUP_FACTOR
 * of its steady speed.
 *
 * Targets differ in cost, so each block is compared with the same block of targets later on: its
 * steady time is the median of that block's runs in the second half of the run (by then every solver
 * is long optimised; the targets cycle, so each block recurs there). The ratios are smoothed by a
 * running median over WARMUP_WINDOW blocks (one block slowed by a collection or by the shared machine
 * is not a slow start); the count is the first solve from which every later window of the first half
 * stays within the factor.
 */
import type { WarmupResult } from './config';
import { median } from './stats';

/** "within 1.5× of steady state" */
export const WARMUP_FACTOR = 1.5;
/** blocks in the running median (100 solves) */
export const WARMUP_WINDOW = 10;
/** The goal: within the factor after at most this many solves. */
export const WARMUP_GOAL_SOLVES = 200;

export interface WarmupSummary {
  chain: string;
  solver: string;
  variant: string;
  warmed: boolean;
  warmUpMs: number;
  warmUpSolves: number;
  solves: number;
  /** solves before the speed stays within WARMUP_FACTOR of the steady one (NaN: never within the first half) */
  solvesToSteady: number;
  /** median µs a solve in the second half */
  steadyUs: number;
  /** the first block's µs a solve, and its ratio to steady; the median ratio over the first 200 solves */
  firstUs: number;
  firstRatio: number;
  first200Ratio: number;
}

export function summarizeWarmup(r: WarmupResult): WarmupSummary {
  // wall time: the thread that solves is what a page's user waits for (the process's CPU time also counts
  // the compiler's and the collector's background threads, which are busiest exactly while warming up)
  const time = r.blockWallUs;
  const blocks = time.length, half = Math.floor(blocks / 2), period = Math.max(1, Math.round(r.targets / r.block));
  // steady time of each block of targets (block b covers the same targets as b + period, b + 2·period, …)
  const steady: number[] = [];
  for (let b = 0; b < period; b++) {
    const later: number[] = [];
    for (let c = b; c < blocks; c += period) if (c >= half) later.push(time[c]);
    steady.push(later.length ? median(later) : NaN);
  }
  const ratio = time.map((t, b) => t / steady[b % period]);
  const windows: number[] = [];
  for (let j = 0; j + WARMUP_WINDOW <= half; j++) windows.push(median(ratio.slice(j, j + WARMUP_WINDOW)));
  let last = -1;
  for (let j = 0; j < windows.length; j++) if (!(windows[j] <= WARMUP_FACTOR)) last = j;
  return {
    chain: r.chain, solver: r.solver, variant: r.variant, warmed: r.warmed, warmUpMs: r.warmUpMs, warmUpSolves: r.warmUpSolves, solves: blocks * r.block,
    solvesToSteady: last + 1 >= windows.length ? NaN : (last + 1) * r.block,
    steadyUs: median(time.slice(half)) / r.block,
    firstUs: time[0] / r.block,
    firstRatio: ratio[0],
    first200Ratio: median(ratio.slice(0, Math.ceil(200 / r.block))),
  };
}
