/**
 * `npm run bench` (node --expose-gc --import tsx bench/run.ts [options]): the project's solvers and
 * the peers of ../shared/bench/README.md (three.js CCDIKSolver, closed-chain-ik with its defaults
 * and tuned, FIK's FABRIK) on the same targets, in one run, one child process per configuration
 * (bench/worker.ts), then the real arms' full poses, the scaling run on snakes of 10…1000 joints,
 * the allocation run, the generated mixed chains (prismatic joints, tilted origins, limits) and the
 * page weight of the build. Prints the tables and writes JSON (and the tables as Markdown) to
 * bench/results/.
 *
 * Every iterative solver of ours runs in both variants (src/core/ik/registry.ts), each named:
 * 'lecture' (the published update alone; the core's default) and 'enhanced' (every layer on). The
 * lecture variant is compared with the peer running the same algorithm (CCD with three.js
 * CCDIKSolver, FABRIK with FIK), the enhanced variant with every peer; the arms' poses run the
 * enhanced variant with 0, 20 and 100 restarts and the lecture variant with 0 and 20 (its step with
 * the restarts layer alone).
 *
 * Options:
 *   --quick            a few targets per chain, short timing (the smoke test uses it); writes to bench/results/quick/
 *   --targets N        the first N reachable and N unreachable targets per chain (caps still apply)
 *   --chains a,b       position chains (default: planar2 planar3 planar4 planar10 spatial7 snake100 snake1000)
 *   --solvers a,b      our solvers (default: all that apply; "none" for none)
 *   --peers a,b        three-ccd, cci-default, cci-tuned, fik (default: all; "none" for none)
 *   --variants a,b     lecture, enhanced (default: both)
 *   --mixed N          how many generated mixed chains (default 8; --quick: 2)
 *   --only a,b         sections: position, pose, scale, alloc, mixed, warmup, pages (default: all; --quick: all but pages)
 *   --sizes a,b        snake sizes of the scaling run (default 10,30,100,300,1000)
 *   --no-build         page weight of the dist/ already there (default: npm run build first)
 *   --out DIR          where to write the JSON (default bench/results, or bench/results/quick with --quick)
 *   --list             print the configurations and exit
 *   --report [FILE]    no measuring: the tables and goals of a saved run (default bench/results/latest.json), rewritten with the current report code
 */
import { spawn, execSync } from 'node:child_process';
import { createHash } from 'node:crypto';
import { existsSync, mkdirSync, readdirSync, readFileSync, statSync, writeFileSync } from 'node:fs';
import { availableParallelism, cpus, loadavg, totalmem } from 'node:os';
import { dirname, join, resolve } from 'node:path';
import { BENCH_DIR, POSE_CHAINS, POSITION_CHAINS, ROOT_DIR, SNAKE_SIZES, TARGET_DIR } from './lib/chains';
import { PEERS, VARIANTS, type AllocConfig, type AllocResult, type Budget, type PoseResult, type PositionResult, type ScaleResult, type Variant, type WarmupResult, type WorkerConfig, type WorkerResult } from './lib/config';
import { summarizeWarmup, type WarmupSummary } from './lib/warmup';
import { MIXED_CHAINS, mixedChainName } from './lib/mixedChains';
import { loadBaseline } from './lib/baseline';
import { measureChunks, measurePages, type ChunkWeight, type PageWeight } from './lib/pages';
import { LEGEND, allocTable, enhancedVsPeerTable, goalsTable, lectureVsPeerTable, markdownTable, mixedTable, overviewTable, pagesTable, poseTable, positionTables, scaleTable, textTable, warmupTable, chunksTable, type Table } from './lib/report';
import { evaluateGoals, isMixed, nameLegacyVariants, summarizePose, summarizePosition, summarizeScale, type Goal, type PoseSummary, type PositionSummary, type ScaleSummary } from './lib/summary';
import { KNOWN_CAUSES } from './lib/causes';

type Section = 'position' | 'pose' | 'scale' | 'alloc' | 'mixed' | 'warmup' | 'pages';
const SECTIONS: Section[] = ['position', 'pose', 'scale', 'alloc', 'mixed', 'warmup', 'pages'];

/** Our iterative solvers on position chains, each in both variants ('analytic', which has one behaviour, only where it applies: two links). */
const OUR_POSITION_SOLVERS = ['ccd', 'jacobian-transpose', 'pseudo-inverse', 'dls', 'sdls', 'fabrik'];
const POSE_SOLVERS = ['dls', 'sdls', 'pseudo-inverse'];
// 100 restarts: what the published solvers' time budgets amount to (TRAC-IK: 5 ms), for the 99.9 % goal
const POSE_RESTARTS: Record<Variant, number[]> = { enhanced: [0, 20, 100], lecture: [0, 20] };
const SCALE_SOLVERS = ['ccd', 'dls', 'sdls', 'fabrik'];
const ALLOC_SOLVERS = ['analytic', 'ccd', 'jacobian-transpose', 'pseudo-inverse', 'dls', 'sdls', 'fabrik'];
/** Warm-up (issue 17): every iterative solver in both variants on these chains, cold and after the core's warmUp. */
const WARMUP_CHAINS = ['planar3', 'spatial7'];
const WARMUP_SOLVERS = ['ccd', 'jacobian-transpose', 'pseudo-inverse', 'dls', 'sdls', 'fabrik'];
/** solves a warm-up run: 300 blocks of 10, the second half the steady state */
const WARMUP_SOLVES = 3000;
/** The mixed chains' goal compares CCD with the Jacobian methods' DLS. */
const MIXED_SOLVERS = ['ccd', 'dls'];

/**
 * The peers' protocol (issue 12: "warm-up, median of 5 passes"): warm-up of at least 1000 solves (and
 * 0.3 s), then at least 5 timing passes (as many as fit in 1.5 s, at most 15), the per-target median kept.
 */
const BUDGET: Budget = { seconds: 1.5, minPasses: 5, maxPasses: 15, warmupSeconds: 0.3, warmupPasses: 1, warmupSolves: 1000 };
/** The mixed chains are about success: a shorter timing. */
const MIXED_BUDGET: Budget = { seconds: 0.5, minPasses: 3, maxPasses: 5, warmupSeconds: 0.1, warmupPasses: 1 };
/** For peers that take seconds a pass: the counted pass is the warm-up, then as few timing passes as the budget allows. */
const HEAVY: Partial<Budget> = { minPasses: 1, warmupPasses: 0, warmupSeconds: 0 };
const QUICK_BUDGET: Budget = { seconds: 0.05, minPasses: 1, maxPasses: 2, warmupSeconds: 0, warmupPasses: 1 };

/**
 * Target caps where a full pass would take minutes: three.js CCD's O(n²) sweep and closed-chain-ik's
 * finite-difference Jacobian on the snakes (measured here: snake1000 ≈ 1 s a reachable solve for
 * three.js, 15 s an unreachable one; ≈ 1.4 s a solve for tuned closed-chain-ik). Ratios are taken over
 * the same first targets for both sides.
 */
const CAPS: Record<string, { reachable?: number; unreachable?: number; timeUnreachable?: number; budget?: Partial<Budget> }> = {
  // ours on snake1000: every target solved once for the figures; times over the reachable ones and
  // the first 20 unreachable (an unreachable target runs all 100 iterations)
  ...Object.fromEntries(OUR_POSITION_SOLVERS.map((s) => [`snake1000/${s}`, { timeUnreachable: 20, budget: { minPasses: 2, warmupPasses: 0 } }])),
  // three.js on snake100 takes the full protocol (≈ 1000 solves of warm-up, 5 passes): a goal compares lecture CCD with it
  'snake100/three-ccd': { unreachable: 20 },
  'snake100/cci-default': { reachable: 100, unreachable: 20, budget: { ...HEAVY, minPasses: 2 } },
  'snake100/cci-tuned': { reachable: 100, unreachable: 20, budget: { ...HEAVY, minPasses: 2 } },
  'snake1000/three-ccd': { reachable: 5, unreachable: 0, budget: { ...HEAVY, seconds: 0 } },
  'snake1000/cci-default': { reachable: 5, unreachable: 2, budget: { ...HEAVY, seconds: 0 } },
  'snake1000/cci-tuned': { reachable: 5, unreachable: 2, budget: { ...HEAVY, seconds: 0 } },
};

interface Args {
  quick: boolean; targets?: number; chains: string[]; chainsGiven: boolean; solvers?: string[]; peers: string[]; variants: Variant[];
  sections: Set<Section>; sizes: number[]; mixed: number; build: boolean; out: string; list: boolean;
}

function parseArgs(argv: string[]): Args {
  const get = (name: string) => { const i = argv.indexOf(name); return i >= 0 ? argv[i + 1] : undefined; };
  const list = (name: string) => { const v = get(name); return v === undefined ? undefined : v === 'none' ? [] : v.split(',').map((s) => s.trim()).filter(Boolean); };
  const known = new Set(['--report', '--quick', '--targets', '--chains', '--solvers', '--peers', '--variants', '--mixed', '--only', '--sizes', '--no-build', '--out', '--list', '--help']);
  for (const a of argv) if (a.startsWith('--') && !known.has(a)) throw new Error(`unknown option ${a} (see the top of bench/run.ts)`);
  if (argv.includes('--help')) {
    process.stdout.write(readFileSync(new URL(import.meta.url), 'utf8').split('*/')[0] + '*/\n');
    process.exit(0);
  }
  const quick = argv.includes('--quick');
  const targetsArg = get('--targets');
  const peers = list('--peers') ?? [...PEERS];
  for (const p of peers) if (!(PEERS as readonly string[]).includes(p)) throw new Error(`unknown peer ${p}; peers: ${PEERS.join(', ')}`);
  const variants = (list('--variants') ?? [...VARIANTS]) as Variant[];
  for (const v of variants) if (!(VARIANTS as readonly string[]).includes(v)) throw new Error(`unknown variant ${v}; variants: ${VARIANTS.join(', ')}`);
  const only = list('--only') as Section[] | undefined;
  for (const s of only ?? []) if (!SECTIONS.includes(s)) throw new Error(`unknown section ${s}; sections: ${SECTIONS.join(', ')}`);
  return {
    quick,
    targets: targetsArg !== undefined ? Number(targetsArg) : quick ? 3 : undefined,
    chains: list('--chains') ?? [...POSITION_CHAINS],
    chainsGiven: list('--chains') !== undefined,
    solvers: list('--solvers'),
    peers,
    variants,
    mixed: get('--mixed') !== undefined ? Number(get('--mixed')) : quick ? 2 : MIXED_CHAINS,
    sections: new Set(only ?? (quick ? SECTIONS.filter((s) => s !== 'pages') : SECTIONS)),
    sizes: (list('--sizes') ?? (quick ? ['10', '30', '100'] : SNAKE_SIZES.map(String))).map(Number),
    build: !argv.includes('--no-build'),
    out: resolve(get('--out') ?? join(BENCH_DIR, 'results', quick ? 'quick' : '')),
    list: argv.includes('--list'),
  };
}

function buildConfigs(args: Args, ours: string[]): WorkerConfig[] {
  const configs: WorkerConfig[] = [];
  const budget = (extra?: Partial<Budget>): Budget => (args.quick ? { ...QUICK_BUDGET } : { ...BUDGET, ...extra });
  const pick = (wanted: string[]) => wanted.filter((s) => ours.includes(s) && (!args.solvers || args.solvers.includes(s)));
  const cap = (n: number | undefined) => (args.targets === undefined ? n : n === undefined ? args.targets : Math.min(n, args.targets));
  // each iterative solver of ours once per variant asked for; the analytic solver and the peers once
  const variantsOf = (solver: string): (Variant | undefined)[] => (solver === 'analytic' || (PEERS as readonly string[]).includes(solver) ? [undefined] : args.variants);
  if (args.sections.has('position')) {
    for (const chain of args.chains) {
      const solvers = [...pick(chain === 'planar2' ? ['analytic', ...OUR_POSITION_SOLVERS] : OUR_POSITION_SOLVERS), ...args.peers];
      for (const solver of solvers) for (const variant of variantsOf(solver)) {
        const c = CAPS[`${chain}/${solver}`] ?? {};
        configs.push({ kind: 'position', chain, solver, ...(variant ? { variant } : {}), reachable: cap(c.reachable), unreachable: cap(c.unreachable), timeUnreachable: c.timeUnreachable, budget: budget(c.budget) });
      }
    }
  }
  if (args.sections.has('pose')) {
    for (const chain of POSE_CHAINS) for (const solver of pick(POSE_SOLVERS)) for (const variant of args.variants) for (const restarts of POSE_RESTARTS[variant]) {
      configs.push({ kind: 'pose', chain, solver, variant, restarts, count: args.targets, budget: budget() });
    }
  }
  if (args.sections.has('scale')) {
    for (const solver of pick(SCALE_SOLVERS)) for (const variant of args.variants) for (const n of args.sizes) {
      configs.push({ kind: 'scale', n, solver, variant, targets: args.quick ? 2 : 20, steps: 10, budget: args.quick ? { ...QUICK_BUDGET } : { seconds: 1, minPasses: 3, maxPasses: 25, warmupSeconds: 0.3, warmupPasses: 1 } });
    }
  }
  if (args.sections.has('alloc')) {
    for (const solver of pick(ALLOC_SOLVERS)) for (const variant of variantsOf(solver)) {
      const k = args.quick ? 0.02 : 1;
      const runs: AllocConfig['runs'] = solver === 'analytic'
        ? [{ chain: 'planar2', iterations: 1e5 * k, pose: false }]
        : [{ chain: 'spatial7', iterations: 1e5 * k, pose: false }, { chain: 'snake100', iterations: 2e4 * k, pose: false }];
      if (['ccd', 'jacobian-transpose', 'pseudo-inverse', 'dls', 'sdls'].includes(solver)) runs.push({ chain: 'puma560', iterations: 1e5 * k, pose: true });
      configs.push({ kind: 'alloc', solver, ...(variant ? { variant } : {}), runs });
    }
  }
  if (args.sections.has('mixed')) {
    for (let seed = 1; seed <= args.mixed; seed++) for (const solver of pick(MIXED_SOLVERS)) for (const variant of args.variants) {
      configs.push({ kind: 'position', chain: mixedChainName(seed), solver, variant, reachable: args.targets, unreachable: 0, budget: args.quick ? { ...QUICK_BUDGET } : { ...MIXED_BUDGET } });
    }
  }
  if (args.sections.has('warmup')) {
    const chains = WARMUP_CHAINS.filter((c) => !args.chainsGiven || args.chains.includes(c));
    for (const chain of chains) for (const solver of pick(WARMUP_SOLVERS)) for (const variant of args.variants) for (const warmed of [false, true]) {
      configs.push({ kind: 'warmup', chain, solver, variant, warmed, solves: args.quick ? 400 : WARMUP_SOLVES });
    }
  }
  return configs;
}

const describe = (c: WorkerConfig) => {
  const v = 'variant' in c && c.variant ? ` ${c.variant}` : '';
  return c.kind === 'position' ? `position ${c.chain} ${c.solver}${v}` : c.kind === 'pose' ? `pose ${c.chain} ${c.solver}${v} restarts=${c.restarts}`
    : c.kind === 'scale' ? `scale snake${c.n} ${c.solver}${v}` : c.kind === 'warmup' ? `warmup ${c.chain} ${c.solver}${v}${c.warmed ? ' warmed' : ' cold'}` : `alloc ${c.solver}${v}`;
};

function runWorker(cfg: WorkerConfig): Promise<WorkerResult> {
  return new Promise((resolvePromise, reject) => {
    const child = spawn(process.execPath, ['--expose-gc', '--import', 'tsx', join(BENCH_DIR, 'worker.ts'), JSON.stringify(cfg)], { cwd: ROOT_DIR, stdio: ['ignore', 'pipe', 'pipe'] });
    let out = '', err = '';
    child.stdout.on('data', (d: Buffer) => { out += d.toString(); });
    child.stderr.on('data', (d: Buffer) => { err += d.toString(); });
    child.on('error', reject);
    child.on('close', (code) => {
      const line = out.trim().split('\n').pop() ?? '';
      if (code === 0 && line.startsWith('{')) resolvePromise(JSON.parse(line) as WorkerResult);
      else reject(new Error(`exit code ${code}: ${(err || out).trim().split('\n').slice(-6).join('\n')}`));
    });
  });
}

function machine() {
  let model = cpus()[0]?.model ?? 'unknown';
  try {
    const m = /Model name:\s*(.+)/.exec(execSync('lscpu', { encoding: 'utf8' }));
    if (m) model = m[1].trim();
  } catch { /* lscpu missing: keep os.cpus()'s model */ }
  let commit = 'unknown';
  try {
    commit = execSync('git rev-parse --short HEAD', { cwd: ROOT_DIR, encoding: 'utf8' }).trim();
    if (execSync('git status --porcelain', { cwd: ROOT_DIR, encoding: 'utf8' }).trim()) commit += ' (uncommitted changes)';
  } catch { /* not a git checkout */ }
  return { cpu: model, nproc: availableParallelism(), memoryGiB: Math.round(totalmem() / 2 ** 30), node: process.version, platform: `${process.platform} ${process.arch}`, commit };
}

/** A hash of the core's sources (src/core/**), to tell whether they changed while the benchmark ran. */
function coreHash(): string {
  const h = createHash('sha256');
  const walk = (dir: string) => {
    for (const name of readdirSync(dir).sort()) {
      const p = join(dir, name);
      if (statSync(p).isDirectory()) walk(p);
      else if (name.endsWith('.ts')) h.update(name).update(readFileSync(p));
    }
  };
  walk(join(ROOT_DIR, 'src', 'core'));
  return h.digest('hex').slice(0, 12);
}

function checkTargetsCopy(): string | null {
  const shared = join(ROOT_DIR, '..', 'shared', 'bench', 'targets');
  if (!existsSync(shared)) return null;
  const differ = POSITION_CHAINS.concat(POSE_CHAINS as unknown as typeof POSITION_CHAINS).filter((c) => {
    const a = join(shared, `${c}.json`), b = join(TARGET_DIR, `${c}.json`);
    return existsSync(a) && (!existsSync(b) || readFileSync(a, 'utf8') !== readFileSync(b, 'utf8'));
  });
  return differ.length ? `bench/targets differs from ../shared/bench/targets for ${differ.join(', ')}: copy them again` : null;
}

async function main(): Promise<void> {
  const argv = process.argv.slice(2);
  // --only live: live IK's goals, driving the built page in Chromium (bench/live.ts, its own options; not part of a full run)
  const only = argv.indexOf('--only');
  if (only >= 0 && argv[only + 1] === 'live') {
    const { runLive } = await import('./live');
    await runLive(argv.filter((_, i) => i !== only && i !== only + 1));
    return;
  }
  const saved = argv.indexOf('--report');
  if (saved >= 0) {
    // re-render the tables and goals of a saved run (after changing the report or the causes), no measuring
    const file = resolve(argv[saved + 1] ?? join(BENCH_DIR, 'results', 'latest.json'));
    const run = JSON.parse(readFileSync(file, 'utf8')) as SavedRun;
    report(run, dirname(file));
    return;
  }
  const args = parseArgs(argv);
  const started = new Date();
  const loadStart = loadavg()[0];
  const warn = checkTargetsCopy();
  if (warn) console.error(`warning: ${warn}`);

  // our solvers may be missing while they are being written: then run the peers only, and say so
  let ours: string[] = [];
  let oursError: string | null = null;
  try {
    const ik = await import('../src/core/ik/index');
    ours = Object.keys(ik.SOLVERS);
  } catch (e) {
    oursError = e instanceof Error ? e.message : String(e);
    console.error(`warning: the project's solvers do not load (${oursError}); running the peers only`);
  }

  const hashStart = coreHash();
  const configs = buildConfigs(args, ours);
  if (args.list) { for (const c of configs) console.log(describe(c), JSON.stringify(c)); return; }

  const results: WorkerResult[] = [];
  const failures: { config: WorkerConfig; error: string }[] = [];
  const t0 = Date.now();
  for (let i = 0; i < configs.length; i++) {
    const c = configs[i];
    const ts = Date.now();
    process.stderr.write(`[${i + 1}/${configs.length}] ${describe(c)} … `);
    try {
      const r = await runWorker(c);
      results.push(r);
      process.stderr.write(`${((Date.now() - ts) / 1000).toFixed(1)} s (load ${loadavg()[0].toFixed(1)})\n`);
    } catch (e) {
      const error = e instanceof Error ? e.message : String(e);
      failures.push({ config: c, error });
      process.stderr.write(`FAILED\n  ${error.replace(/\n/g, '\n  ')}\n`);
    }
  }

  let pages: PageWeight[] | null = null;
  let chunks: ChunkWeight[] | null = null;
  let pagesError: string | null = null;
  if (args.sections.has('pages')) {
    try {
      if (args.build) {
        process.stderr.write('[pages] npm run build … ');
        const tb = Date.now();
        execSync('npm run build', { cwd: ROOT_DIR, stdio: 'pipe', encoding: 'utf8' });
        process.stderr.write(`${((Date.now() - tb) / 1000).toFixed(1)} s\n`);
      }
      pages = measurePages(join(ROOT_DIR, 'dist'));
      chunks = measureChunks(join(ROOT_DIR, 'dist'), pages);
    } catch (e) {
      const x = e as { stdout?: string; stderr?: string; message?: string };
      pagesError = `${x.message ?? String(e)}\n${(x.stderr ?? '') + (x.stdout ?? '')}`.trim().split('\n').slice(-8).join('\n');
      process.stderr.write(`FAILED\n  ${pagesError.replace(/\n/g, '\n  ')}\n`);
    }
  }

  const info = { ...machine(), coreSources: hashStart };
  const hashEnd = coreHash();
  const changed = hashEnd !== hashStart ? `the core's sources (src/core) changed while the benchmark ran (${hashStart} → ${hashEnd}): rerun for numbers of one version` : null;
  const problems = [
    ...(oursError ? [`our solvers did not load: ${oursError}`] : []),
    ...failures.map((f) => `FAILED ${describe(f.config)}: ${f.error}`),
    ...(pagesError ? [`page weight: ${pagesError}`] : []),
    ...(warn ? [warn] : []),
    ...(changed ? [changed] : []),
  ];
  const run: SavedRun = {
    format: 'kinematics-bench/2',
    started: started.toISOString(),
    seconds: (Date.now() - t0) / 1000,
    quick: args.quick,
    machine: { ...info, coreSourcesChanged: changed !== null, loadAverageStart: loadStart, loadAverageEnd: loadavg() },
    args: { ...args, sections: [...args.sections] },
    summary: { position: [], pose: [], scale: [], alloc: [], warmup: [], pages, chunks, goals: [] },
    iterationMeaning: {},
    failures,
    problems,
    raw: results,
  };
  report(run, args.out);
  if (failures.length) process.exitCode = 1;
}

/**
 * What bench/results/latest.json holds. Format 2 names each configuration's variant; a format-1 file
 * (before the variants) ran today's enhanced behaviour as the default, and reads as such (--report).
 */
interface SavedRun {
  format: 'kinematics-bench/1' | 'kinematics-bench/2';
  started: string;
  seconds: number;
  quick: boolean;
  machine: ReturnType<typeof machine> & { coreSources: string; coreSourcesChanged: boolean; loadAverageStart: number; loadAverageEnd: number[] };
  args: Omit<Args, 'sections'> & { sections: Section[] };
  summary: { position: PositionSummary[]; pose: PoseSummary[]; scale: ScaleSummary[]; alloc: AllocResult[]; warmup?: WarmupSummary[]; pages: PageWeight[] | null; chunks?: ChunkWeight[] | null; goals: Goal[] };
  iterationMeaning: Record<string, string>;
  failures: { config: WorkerConfig; error: string }[];
  problems: string[];
  raw: WorkerResult[];
}

/** Summaries, goals and tables from a run's raw results: printed, and written as latest.json and latest.md in `out`. */
function report(run: SavedRun, out: string): void {
  // a run from before the variants ran today's enhanced variant by default
  const results = run.format === 'kinematics-bench/1' ? nameLegacyVariants(run.raw) : run.raw;
  const chains = run.args.chains;
  const position = summarizePosition(results.filter((r): r is PositionResult => r.kind === 'position'));
  const pose = summarizePose(results.filter((r): r is PoseResult => r.kind === 'pose'));
  const scale = summarizeScale(results.filter((r): r is ScaleResult => r.kind === 'scale'));
  const alloc = results.filter((r): r is AllocResult => r.kind === 'alloc');
  const warmup = results.filter((r): r is WarmupResult => r.kind === 'warmup').map(summarizeWarmup);
  const pages = run.summary.pages, chunks = run.summary.chunks ?? null;
  const goals = evaluateGoals(position, scale, alloc, pages, pose, loadBaseline(), warmup);
  const info = run.machine;
  const shared = position.filter((s) => !isMixed(s));

  const tables: Table[] = [
    ...(shared.length ? [overviewTable(shared, chains)] : []),
    ...[lectureVsPeerTable(shared, chains), enhancedVsPeerTable(shared, chains)].filter((t): t is Table => t !== null),
    ...positionTables(shared, chains),
    ...(pose.length ? [poseTable(pose)] : []),
    ...(scale.length ? [scaleTable(scale)] : []),
    ...(alloc.length ? [allocTable(alloc)] : []),
    ...[mixedTable(position)].filter((t): t is Table => t !== null),
    ...(warmup.length ? [warmupTable(warmup)] : []),
    ...(pages ? [pagesTable(pages)] : []),
    ...(chunks ? [chunksTable(chunks)] : []),
    ...(goals.length ? [goalsTable(goals, KNOWN_CAUSES)] : []),
  ];
  const meaning = new Map(position.map((s) => [s.id, s.iteration]));
  const iterationMeaning = [...meaning.entries()].map(([s, it]) => `${s}: ${it}`);
  const peerSettings = [...new Map(position.filter((s) => s.peer).map((s) => [s.solver, `${s.label} — ${JSON.stringify(s.settings)}`])).entries()].map(([s, d]) => `${s}: ${d}`);
  const header = [
    `Kinematics playground benchmark — ${run.started}${run.quick ? ' (quick: a few targets, short timing; not for comparison)' : ''}`,
    `machine: ${info.cpu}, ${info.nproc} cores, ${info.memoryGiB} GiB; node ${info.node}; ${info.platform}; commit ${info.commit}; src/core ${info.coreSources}${info.coreSourcesChanged ? ' (CHANGED during the run)' : ''}`,
    `load average (1 min) ${info.loadAverageStart.toFixed(1)} at start, ${info.loadAverageEnd[0].toFixed(1)} at the end (other work shares the machine: times are CPU time); wall time ${run.seconds.toFixed(0)} s; one process per configuration, run one after another`,
  ];
  const problems = run.problems;
  const text = [
    ...header,
    ...LEGEND.map((l) => `  ${l}`),
    ...tables.map(textTable),
    '\nWhat one iteration is:', ...iterationMeaning.map((l) => `  ${l}`),
    '\nPeers as run:', ...peerSettings.map((l) => `  ${l}`),
    ...(problems.length ? ['\nProblems:', ...problems.map((p) => `  ${p}`)] : []),
  ].join('\n');
  console.log(text);

  mkdirSync(out, { recursive: true });
  const json: SavedRun = { ...run, summary: { position, pose, scale, alloc, warmup, pages, chunks, goals }, iterationMeaning: Object.fromEntries(meaning) };
  writeFileSync(join(out, 'latest.json'), JSON.stringify(json));
  writeFileSync(join(out, 'latest.md'), [...header.map((h) => `${h}  `), '', ...LEGEND.map((l) => `- ${l}`), '', ...tables.map((t) => markdownTable(t) + '\n'),
    '**What one iteration is**', '', ...iterationMeaning.map((l) => `- ${l}`), '', '**Peers as run**', '', ...peerSettings.map((l) => `- ${l}`),
    ...(problems.length ? ['', '**Problems**', '', ...problems.map((p) => `- ${p}`)] : [])].join('\n') + '\n');
  console.log(`\nwrote ${join(out, 'latest.json')} and latest.md`);
}

main().catch((e: unknown) => {
  console.error(e instanceof Error ? e.stack ?? e.message : String(e));
  process.exit(1);
});
