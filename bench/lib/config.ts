/** What one benchmark worker process measures (one configuration per process), and what it answers. */

export const PEERS = ['three-ccd', 'cci-default', 'cci-tuned', 'fik'] as const;
export type PeerName = (typeof PEERS)[number];

/**
 * Which variant of our iterative solvers a configuration runs (src/core/ik/registry.ts): 'lecture',
 * the published update alone, or 'enhanced', every layer on. The benchmark always says which: the
 * core's default is the lecture variant. The analytic solver and the peers have none (null).
 */
export const VARIANTS = ['lecture', 'enhanced'] as const;
export type Variant = (typeof VARIANTS)[number];

/** Time budget knobs shared by every measuring config. */
export interface Budget {
  /** seconds of timing passes to aim for (after warm-up) */
  seconds: number;
  minPasses: number;
  maxPasses: number;
  /** warm-up without counting: at least `warmupPasses` passes (default 1) and at least `warmupSeconds` */
  warmupSeconds: number;
  warmupPasses?: number;
  /** and at least this many solves (whole passes; the peers' protocol warms up on about a thousand) */
  warmupSolves?: number;
}

/** Success rate, iterations and times of one solver (ours or a peer) on one position chain. */
export interface PositionConfig {
  kind: 'position';
  chain: string;
  solver: string;
  /** the first N reachable / unreachable targets (all when absent) */
  reachable?: number;
  unreachable?: number;
  /** time only the first N of those unreachable targets (all are still solved once, for accuracy) */
  timeUnreachable?: number;
  /** our iterative solvers: the variant (absent for the peers and the analytic solver) */
  variant?: Variant;
  /** our solvers only: options over the variant's preset (investigations; `npm run bench` sets none) */
  options?: Record<string, unknown>;
  budget: Budget;
}

/** Full 6-D poses on a real arm (ours only): success and time, with random restarts. */
export interface PoseConfig {
  kind: 'pose';
  chain: string;
  solver: string;
  variant: Variant;
  /** the restarts layer (a count; the lecture variant has it off, so lecture + restarts is that layer alone) */
  restarts: number;
  count?: number;
  budget: Budget;
}

/** Per-iteration time of one solver on a snake of n joints: `steps` steps from the straight start. */
export interface ScaleConfig {
  kind: 'scale';
  n: number;
  solver: string;
  variant: Variant;
  targets: number;
  steps: number;
  /** options over the variant's preset (investigations only) */
  options?: Record<string, unknown>;
  budget: Budget;
}

/** Bytes allocated per iteration in steady state, one solver, on a few chains. */
export interface AllocConfig {
  kind: 'alloc';
  solver: string;
  /** absent for the analytic solver */
  variant?: Variant;
  /** chain name → iterations to measure over; pose chains get full-pose goals */
  runs: { chain: string; iterations: number; pose: boolean }[];
}

/**
 * Warm-up (issue 17): how many solves a fresh process takes until our solver runs within
 * WARMUP_FACTOR of its steady speed. Solves of the chain's reachable targets in order (cycling),
 * each from the straight start, each timed on its own; `warmed`: after the core's warmUp
 * (src/core/ik/warmup.ts) has run to the end, as the page runs it in idle time after its first frame.
 */
export interface WarmupConfig {
  kind: 'warmup';
  chain: string;
  solver: string;
  variant: Variant;
  solves: number;
  warmed: boolean;
}

export type WorkerConfig = PositionConfig | PoseConfig | ScaleConfig | AllocConfig | WarmupConfig;

/** Per-target records of a position run (times in µs, medians over the timing passes). */
export interface PositionResult {
  kind: 'position';
  chain: string;
  solver: string;
  /** null for the peers and the analytic solver */
  variant: Variant | null;
  label: string;
  iteration: string;
  joints: 'hinges' | 'ball joints';
  settings: Record<string, unknown>;
  passes: number;
  /** indices into the target file's lists */
  reachableIndex: number[];
  unreachableIndex: number[];
  /** timeUs: CPU time of the process per solve (the reported time); wallUs: wall time beside it */
  reachable: { success: boolean[]; iterations: number[]; error: number[]; timeUs: number[]; wallUs: number[] };
  /**
   * excess: final distance minus the closest the chain can reach (null where the protocol defines
   * none); timeUs: null for targets solved once for accuracy but not timed (timeUnreachable)
   */
  unreachable: { excess: (number | null)[]; error: number[]; iterations: number[]; timeUs: (number | null)[] };
  nanCount: number;
  limitViolations: number;
  /** solves whose timed run ended elsewhere than the counted run (should be 0: everything is deterministic) */
  mismatches: number;
  totalCount: { reachable: number; unreachable: number };
}

export interface PoseResult {
  kind: 'pose';
  chain: string;
  solver: string;
  variant: Variant;
  restarts: number;
  passes: number;
  count: number;
  success: boolean[];
  /** all iterations of the solve, over every start */
  iterations: number[];
  restartsUsed: number[];
  positionError: number[];
  orientationError: number[];
  /** CPU µs per solve (reported) and wall µs */
  timeUs: number[];
  wallUs?: number[];
  nanCount: number;
  limitViolations: number;
}

export interface ScaleResult {
  kind: 'scale';
  n: number;
  solver: string;
  variant: Variant;
  steps: number;
  passes: number;
  targets: number;
  /** per target: median over passes of the CPU time of `steps` steps from the straight start, µs (reset excluded) */
  stepsTimeUs: number[];
  stepsWallUs: number[];
  /** the reset alone (setQ of zeros, i.e. one forward kinematics), CPU µs */
  resetUs: number[];
}

export interface AllocRun {
  chain: string;
  pose: boolean;
  iterations: number;
  /** the solver's bytes per iteration: rawBytesPerIteration − harnessBytesPerIteration */
  bytesPerIteration: number;
  /** median over chunks without a collection of (heap growth − measuring overhead) / iterations, steps and resets */
  rawBytesPerIteration?: number;
  /** the same loop without the steps (the resets between targets: forward kinematics) */
  harnessBytesPerIteration?: number;
  /** heap growth over the whole loop / iterations; exact when gcCount is 0 */
  totalBytesPerIteration: number;
  gcCount: number;
  chunks: number;
  chunksWithGc: number;
}

export interface AllocResult { kind: 'alloc'; solver: string; variant: Variant | null; runs: AllocRun[] }

/** The 1-minute load average when the worker started and ended (the machine is shared: say how busy it was). */
export interface LoadInfo { start: number; end: number; seconds: number }

export interface WarmupResult {
  kind: 'warmup';
  chain: string;
  solver: string;
  variant: Variant;
  warmed: boolean;
  /** wall time the core's warmUp took before the first solve (ms; 0 when not warmed) */
  warmUpMs: number;
  /** how many solves warmUp ran */
  warmUpSolves: number;
  /** the targets cycled through (solve i solves target i mod targets) */
  targets: number;
  /** solves a block: block b is solves b·block … b·block + block − 1 */
  block: number;
  /** CPU µs of each block of solves, in order, and wall µs */
  blockUs: number[];
  blockWallUs: number[];
}

export type WorkerResult = (PositionResult | PoseResult | ScaleResult | AllocResult | WarmupResult) & { load?: LoadInfo };
