/**
 * Tables of a benchmark run, as aligned text for the terminal and as Markdown for the README. Our
 * iterative solvers appear once per variant ("ccd lecture", "ccd enhanced").
 */
import type { AllocResult, PeerName, Variant } from './config';
import type { ChunkWeight, PageWeight } from './pages';
import type { Goal, PoseSummary, PositionSummary, ScaleSummary } from './summary';
import { WARMUP_FACTOR, WARMUP_GOAL_SOLVES, type WarmupSummary } from './warmup';
import { LECTURE_CCD_LIMITS, STRETCH_TOLERANCE, fmtBytes, mixedSuccess } from './summary';

export type Table = { title: string; head: string[]; rows: string[][]; notes?: string[] };

const PEER_SHORT: Record<PeerName, string> = { 'three-ccd': 'three', 'cci-default': 'cci-def', 'cci-tuned': 'cci-tuned', fik: 'fik' };

/** Published and measured anchors for full 6-D poses (../shared/bench/README.md). */
export const POSE_ANCHORS: Record<string, string> = {
  puma560: 'RTB ikine_LM (this machine): 100 %, 0.9 ms',
  panda: 'TRAC-IK (published, C++): 99.88 %, 0.37 ms; KDL 62 %; RTB ikine_LM: 84 % one start, 100 % with 20 restarts, 4.3 ms',
  ur5: 'TRAC-IK (published, C++): 99.17 %, 0.37 ms; KDL 17 %; RTB ikine_LM: 91 % one start, 100 % with 20 restarts, 4.4 ms',
};

const num = (x: number, digits = 3): string => {
  if (!Number.isFinite(x)) return Number.isNaN(x) ? '–' : String(x);
  if (x === 0) return '0';
  const a = Math.abs(x);
  if (a >= 1000) return x.toFixed(0);
  if (a >= 1e-2) return x.toPrecision(digits);
  return x.toExponential(1);
};
const pct = (x: number) => (Number.isFinite(x) ? `${(100 * x).toFixed(1)}%` : '–');
const ratio = (x: number | undefined) => (x === undefined || !Number.isFinite(x) ? '' : x >= 1 ? `${x.toFixed(2)}×` : `1/${(1 / x).toFixed(1)}`);
/** "ccd lecture", "ccd enhanced", "analytic", "three-ccd" */
const rowName = (s: { solver: string; variant: Variant | null }) => (s.variant ? `${s.solver} ${s.variant}` : s.solver);
const SHORT: Record<string, string> = { ccd: 'CCD', dls: 'DLS', sdls: 'SDLS', fabrik: 'FABRIK', 'jacobian-transpose': 'transpose', 'pseudo-inverse': 'pseudo-inverse', 'three-ccd': 'three.js CCD', 'cci-tuned': 'cci tuned', 'cci-default': 'cci default', fik: 'FIK' };
const find = (summaries: PositionSummary[], chain: string, solver: string, variant: Variant | null) => summaries.find((s) => s.chain === chain && s.solver === solver && s.variant === variant);

export function positionTables(summaries: PositionSummary[], chains: readonly string[]): Table[] {
  const peersSeen = [...new Set(summaries.filter((s) => s.peer).map((s) => s.solver as PeerName))];
  return chains.filter((c) => summaries.some((s) => s.chain === c)).map((chain) => {
    const rows = summaries.filter((s) => s.chain === chain);
    const notes: string[] = [];
    for (const s of rows) {
      const name = rowName(s);
      if (s.reachable.count < s.reachable.total || s.unreachable.count < s.unreachable.total) {
        notes.push(`${name}: first ${s.reachable.count} of ${s.reachable.total} reachable and ${s.unreachable.count} of ${s.unreachable.total} unreachable targets only; ratios use the same first targets for both.`);
      } else if (s.unreachable.timed < s.unreachable.count) {
        notes.push(`${name}: all targets solved for the accuracy figures; times over the reachable ones and the first ${s.unreachable.timed} unreachable.`);
      }
      if (s.joints === 'ball joints') notes.push(`${name}: solves with ball joints — an easier problem than our hinges (3 DoF a joint).`);
      if (s.mismatches) notes.push(`${name}: ${s.mismatches} timed solves ended elsewhere than the counted ones.`);
    }
    const first = rows[0];
    return {
      title: `${chain}: ${first.reachable.total} reachable, ${first.unreachable.total} unreachable targets from the straight start`,
      head: ['solver', 'joints', 'success', 'iter med', 'iter p95', 'µs/solve', 'µs/iter', 'wall µs', 'stretched', 'excess med', 'excess max', 'NaN', 'passes', ...peersSeen.map((p) => `÷${PEER_SHORT[p]}`)],
      rows: rows.map((s) => [
        rowName(s),
        s.joints === 'hinges' ? 'hinge' : 'ball*',
        pct(s.reachable.successRate),
        num(s.reachable.iterationsMedian),
        num(s.reachable.iterationsP95),
        num(s.reachable.timeMedianUs),
        num(s.reachable.timePerIterationMedianUs),
        num(s.reachable.wallMedianUs),
        s.unreachable.measured ? pct(s.unreachable.stretchedRate) : '–',
        s.unreachable.measured ? num(s.unreachable.excessMedian, 2) : '–',
        s.unreachable.measured ? num(s.unreachable.excessMax, 2) : '–',
        String(s.nanCount + s.limitViolations),
        String(s.passes),
        ...peersSeen.map((p) => ratio(s.ratios[p]?.ratio)),
      ]),
      notes,
    };
  });
}

/** The overview's columns: our main solvers in both variants, then the peers. */
const OVERVIEW: { solver: string; variant: Variant | null }[] = [
  ...['ccd', 'dls', 'sdls', 'fabrik'].flatMap((solver) => (['lecture', 'enhanced'] as const).map((variant) => ({ solver, variant }))),
  ...['three-ccd', 'cci-tuned', 'fik'].map((solver) => ({ solver, variant: null })),
];

/** One line per chain: success and median CPU µs per solve of the main solvers, both variants, and the peers (the README's table). */
export function overviewTable(summaries: PositionSummary[], chains: readonly string[]): Table {
  const cols = OVERVIEW.filter((c) => summaries.some((s) => s.solver === c.solver && s.variant === c.variant));
  const cell = (s: PositionSummary | undefined) => {
    if (!s) return '';
    const subset = s.reachable.count < s.reachable.total ? ` (${s.reachable.count})` : '';
    return `${pct(s.reachable.successRate)} · ${num(s.reachable.timeMedianUs)}${s.joints === 'ball joints' ? ' ball' : ''}${subset}`;
  };
  return {
    title: 'Overview: success and median µs (CPU) per solve, reachable targets from the straight start, both variants',
    head: ['chain', ...cols.map((c) => (c.variant ? `${SHORT[c.solver]} ${c.variant}` : SHORT[c.solver]))],
    rows: chains.filter((c) => summaries.some((s) => s.chain === c)).map((chain) => [chain, ...cols.map((c) => cell(find(summaries, chain, c.solver, c.variant)))]),
    notes: ['lecture: the published update alone (the core\'s default); enhanced: every layer on (the defaults before the variants).', '"ball": FIK solves with ball joints there (an easier problem); (n): on the first n targets only.'],
  };
}

const stretchedOf = (s: PositionSummary | undefined) => (s && s.unreachable.measured ? `${(100 * s.unreachable.stretchedRate).toFixed(0)} %` : '–');
const successGap = (s: PositionSummary | undefined, peer: PositionSummary | undefined) => {
  const r = s?.ratios[peer?.solver as PeerName];
  if (!r) return '';
  const d = 100 * (r.oursSuccessRate - r.peerSuccessRate);
  return `${d >= 0 ? '+' : '−'}${Math.abs(d).toFixed(1)}`;
};

/**
 * The lecture variant against the peer that runs the same algorithm: CCD with three.js CCDIKSolver,
 * FABRIK with FIK (hinges on the planar chains, ball joints on spatial7 and the snakes). Ratios and
 * success gaps over the same targets; the CCD goal's limit where the issue sets one.
 */
export function lectureVsPeerTable(summaries: PositionSummary[], chains: readonly string[]): Table | null {
  const rows = chains.filter((c) => find(summaries, c, 'ccd', 'lecture') || find(summaries, c, 'fabrik', 'lecture')).map((chain) => {
    const ccd = find(summaries, chain, 'ccd', 'lecture'), three = find(summaries, chain, 'three-ccd', null);
    const fab = find(summaries, chain, 'fabrik', 'lecture'), fik = find(summaries, chain, 'fik', null);
    const limit = LECTURE_CCD_LIMITS[chain];
    const brief = (s: PositionSummary | undefined) => (s ? `${pct(s.reachable.successRate)} · ${num(s.reachable.timeMedianUs)}` : '');
    const pair = (x: PositionSummary | undefined, y: PositionSummary | undefined) => (x || y ? `${stretchedOf(x)} / ${stretchedOf(y)}` : '');
    return [chain, brief(ccd), brief(three), ratio(ccd?.ratios['three-ccd']?.ratio), limit ? `1/${Math.round(1 / limit)}` : '', successGap(ccd, three), pair(ccd, three),
      brief(fab), fik ? `${brief(fik)}${fik.joints === 'ball joints' ? ' ball' : ''}` : '', ratio(fab?.ratios.fik?.ratio), successGap(fab, fik), pair(fab, fik)];
  });
  if (rows.length === 0) return null;
  return {
    title: 'Lecture variant against the peer running the same algorithm: success · median µs per solve, ratio of times, success difference',
    head: ['chain', 'CCD lecture', 'three.js CCD', '÷three', 'goal', 'Δ success (points)', 'stretched CCD / three', 'FABRIK lecture', 'FIK', '÷fik', 'Δ success (points)', 'stretched FABRIK / FIK'],
    rows,
    notes: ['ratios and Δ success over the same reachable targets for both sides; goal: the issue\'s limit for lecture CCD ÷ three.js, with success within 1 point.', 'FIK solves with ball joints on spatial7 and the snakes ("ball"): an easier problem than the lecture FABRIK on hinges.'],
  };
}

/** The enhanced variant against the best peer of its kind (as the README's ratio table): three.js for CCD, tuned closed-chain-ik for DLS and SDLS, FIK for FABRIK. */
export function enhancedVsPeerTable(summaries: PositionSummary[], chains: readonly string[]): Table | null {
  const r = (chain: string, solver: string, peer: PeerName) => ratio(find(summaries, chain, solver, 'enhanced')?.ratios[peer]?.ratio);
  const st = (chain: string, solvers: string[]) => solvers.map((x) => stretchedOf(find(summaries, chain, x, 'enhanced'))).join(' / ');
  const rows = chains.filter((c) => summaries.some((s) => s.chain === c && s.variant === 'enhanced')).map((chain) => [chain,
    r(chain, 'ccd', 'three-ccd'), r(chain, 'dls', 'cci-tuned'), r(chain, 'sdls', 'cci-tuned'), r(chain, 'fabrik', 'fik'),
    st(chain, ['ccd', 'dls', 'fabrik']), st(chain, ['jacobian-transpose', 'pseudo-inverse', 'sdls'])]);
  if (rows.length === 0) return null;
  return {
    title: 'Enhanced variant against the best peer of its kind (ours ÷ peer, same run), and unreachable targets stretched',
    head: ['chain', 'CCD ÷ three.js', 'DLS ÷ cci tuned', 'SDLS ÷ cci tuned', 'FABRIK ÷ FIK', 'stretched: CCD / DLS / FABRIK', 'stretched: transpose / pseudo-inverse / SDLS'],
    rows,
    notes: [`stretched: unreachable targets ending within ${STRETCH_TOLERANCE} m of the closest reachable distance, within 100 iterations.`],
  };
}

/** The generated mixed chains (bench/lib/mixedChains.ts): CCD's and DLS's success in both variants, per chain and over all. */
export function mixedTable(summaries: PositionSummary[]): Table | null {
  const mixed = summaries.filter((s) => /^mixed\d+-\d+$/.test(s.chain));
  if (mixed.length === 0) return null;
  const cols = (['ccd', 'dls'] as const).flatMap((solver) => (['lecture', 'enhanced'] as const).map((variant) => ({ solver, variant })))
    .filter((c) => mixed.some((s) => s.solver === c.solver && s.variant === c.variant));
  const chains = [...new Set(mixed.map((s) => s.chain))];
  const cell = (s: PositionSummary | undefined) => (s ? `${pct(s.reachable.successRate)} · ${num(s.reachable.timeMedianUs)} · ${num(s.reachable.iterationsMedian)} it` : '');
  const total = (solver: string, variant: Variant) => { const m = mixedSuccess(mixed, solver, variant); return m.count ? `${pct(m.success / m.count)} of ${m.count}` : ''; };
  return {
    title: 'Generated mixed chains (prismatic joints, tilted origins, limits): success · median µs per solve · median iterations',
    head: ['chain', ...cols.map((c) => `${SHORT[c.solver]} ${c.variant}`), 'NaN+limits'],
    rows: [
      ...chains.map((chain) => [chain, ...cols.map((c) => cell(find(mixed, chain, c.solver, c.variant))), String(mixed.filter((s) => s.chain === chain).reduce((n, s) => n + s.nanCount + s.limitViolations, 0))]),
      ['all', ...cols.map((c) => total(c.solver, c.variant)), String(mixed.reduce((n, s) => n + s.nanCount + s.limitViolations, 0))],
    ],
    notes: ['mixed<n>-<seed>: n joints drawn from the seed (bench/lib/mixedChains.ts: about a third prismatic, half the origins tilted, limits on every slide and most hinges); targets from forward kinematics of random joint values within the limits; every solve from all joint variables zero.'],
  };
}

export function poseTable(summaries: PoseSummary[]): Table {
  return {
    title: 'Real arms: full 6-D poses (1e-5 m and 1e-5 rad within 100 iterations a start), ours; lecture + restarts = the lecture step with the restarts layer alone',
    head: ['chain', 'solver', 'variant', 'restarts', 'success', 'µs med', 'µs mean', 'µs p95', 'wall µs med', 'iter med', 'restarts used med/max', 'NaN+limits', 'passes'],
    rows: summaries.map((s) => [s.chain, s.solver, s.variant, String(s.restarts), pct(s.successRate), num(s.timeMedianUs), num(s.timeMeanUs), num(s.timeP95Us), num(s.wallMedianUs), num(s.iterationsMedian), `${num(s.restartsUsedMedian)}/${s.restartsUsedMax}`, String(s.nanCount + s.limitViolations), String(s.passes)]),
    notes: Object.entries(POSE_ANCHORS).filter(([c]) => summaries.some((s) => s.chain === c)).map(([c, a]) => `${c}: ${a}`),
  };
}

export function scaleTable(summaries: ScaleSummary[]): Table {
  const sizes = [...new Set(summaries.flatMap((s) => s.sizes.map((z) => z.n)))].sort((a, b) => a - b);
  return {
    title: 'Scale: µs per iteration on snakes of n joints (10 iterations from the straight start, median)',
    head: ['solver', ...sizes.map((n) => `n=${n}`), 'exponent', 'exp. largest', 'snake1000 10 it. ms', 'wall µs/it n=max'],
    rows: summaries.map((s) => [rowName(s), ...sizes.map((n) => num(s.sizes.find((z) => z.n === n)?.perIterationUs ?? NaN)), num(s.exponent), num(s.exponentLargest), num(s.snake1000TenIterationsMs), num(s.sizes[s.sizes.length - 1]?.perIterationWallUs ?? NaN)]),
    notes: [
      'exponent: least-squares fit of log(time per iteration) against log(n) over all sizes (goal ≤ 1.1); exp. largest: the slope between the two largest sizes.',
      `snake1000 10 it.: 10 iterations from the straight start (goal ≤ 2 ms); the reset before them (one forward kinematics of 1000 joints) is not included: ${summaries.map((s) => num(s.snake1000ResetMs)).find((x) => x !== '–') ?? '–'} ms.`,
    ],
  };
}

/** Issue 17: solves until within WARMUP_FACTOR of the steady speed, in a fresh process and after the core's warmUp. */
export function warmupTable(summaries: WarmupSummary[]): Table {
  const keys = [...new Set(summaries.map((s) => `${s.chain}|${s.solver}|${s.variant}`))];
  const count = (x: WarmupSummary | undefined) => (x === undefined ? '' : Number.isNaN(x.solvesToSteady) ? `> ${x.solves / 2}` : String(x.solvesToSteady));
  return {
    title: `Warm-up: solves until within ${WARMUP_FACTOR}× of the steady speed (planar3, spatial7; a fresh process each)`,
    head: ['chain', 'solver', 'cold: solves', 'cold: first 10 ×', 'cold: first 200 ×', 'warmed: solves', 'warmed: first 10 ×', 'warmed: first 200 ×', 'steady µs/solve', 'warmUp ms (solves)'],
    rows: keys.map((k) => {
      const [chain, solver, variant] = k.split('|');
      const mine = summaries.filter((s) => s.chain === chain && s.solver === solver && s.variant === variant);
      const cold = mine.find((s) => !s.warmed), warm = mine.find((s) => s.warmed);
      return [chain, `${solver} ${variant}`, count(cold), num(cold?.firstRatio ?? NaN), num(cold?.first200Ratio ?? NaN), count(warm), num(warm?.firstRatio ?? NaN), num(warm?.first200Ratio ?? NaN),
        num((cold ?? warm)?.steadyUs ?? NaN), warm ? `${warm.warmUpMs.toFixed(0)} (${warm.warmUpSolves})` : ''];
    }),
    notes: [
      `each row: the chain's reachable targets solved in order (cycling), from the straight start, in a fresh process, timed in blocks of 10 solves (wall time: the solving thread's, which the page's user waits for; the process's CPU time also counts the compiler's background threads); each block against the same block of targets in the second half of the run (steady); the count is the first solve after which a running median over 10 blocks (100 solves) stays within ${WARMUP_FACTOR}× (goal: ≤ ${WARMUP_GOAL_SOLVES}); "> n": not within the first half. first 10 ×, first 200 ×: the first block's ratio to steady, and the median over the first 200 solves.`,
      'warmed: after the core\'s warmUp (src/core/ik/warmup.ts) ran to its end in slices of 10 ms, as the page runs it in idle time after its first frame; its time and solves in the last column.',
    ],
  };
}

export function allocTable(results: AllocResult[]): Table {
  const chains = [...new Set(results.flatMap((a) => a.runs.map((r) => `${r.chain}${r.pose ? ' (pose)' : ''}`)))];
  return {
    title: 'Allocation: heap bytes per iteration in steady state (goal 0)',
    head: ['solver', ...chains, 'raw − harness B/iter', 'whole-loop B/iter (GCs)'],
    rows: results.map((a) => [
      rowName(a),
      ...chains.map((c) => { const r = a.runs.find((x) => `${x.chain}${x.pose ? ' (pose)' : ''}` === c); return r ? fmtBytes(r.bytesPerIteration) : ''; }),
      a.runs.map((r) => `${(r.rawBytesPerIteration ?? NaN).toFixed(1)} − ${(r.harnessBytesPerIteration ?? NaN).toFixed(1)}`).join(', '),
      a.runs.map((r) => `${r.totalBytesPerIteration.toFixed(2)} (${r.gcCount})`).join(', '),
    ]),
    notes: [
      'steady state: 25 steps towards a target, then the next target from the straight start; median over chunks of the loop without a collection, minus the same loop without the steps (the harness: its resets run forward kinematics).',
      'whole-loop: heap growth over the whole loop ÷ iterations (steps and harness), exact only when no collection (GCs) ran.',
    ],
  };
}

export function pagesTable(pages: PageWeight[]): Table {
  return {
    title: 'Page weight after npm run build: gzip -9 of what each page loads up front',
    head: ['page', 'kind', 'gzip KB', 'gzip -6 KB', 'limit KB', 'files', 'raw KB', 'fonts on use (KB gz)'],
    rows: pages.map((p) => [p.page, p.kind, (p.gzipBytes / 1024).toFixed(1), p.gzipDefaultBytes === undefined ? '' : (p.gzipDefaultBytes / 1024).toFixed(1), String(p.limitBytes / 1024), String(p.files.length), (p.rawBytes / 1024).toFixed(1), (p.fontsOnUseGzipBytes / 1024).toFixed(1)]),
    notes: pages.some((p) => p.external.length) ? [`external URLs: ${[...new Set(pages.flatMap((p) => p.external))].join(', ')}`] : [],
  };
}

/** Issue 17: every chunk of dist/ (scripts and stylesheets), its size, and whether a page loads it before its first frame. */
export function chunksTable(chunks: ChunkWeight[]): Table {
  const kb = (b: number) => (b / 1024).toFixed(1);
  const sorted = [...chunks].sort((a, b) => b.gzipBytes - a.gzipBytes);
  const upFront = (c: ChunkWeight) => (c.upFrontOn.length === 0 ? 'on demand' : c.upFrontOn.includes('index.html') ? `playground${c.upFrontOn.length > 1 ? ` + ${c.upFrontOn.length - 1} lesson pages` : ''}` : `${c.upFrontOn.length} lesson pages`);
  return {
    title: 'Chunks of dist/: every script and stylesheet, gzip -9 and gzip\'s default level (6, as a CDN serves it), and who loads it up front',
    head: ['chunk', 'raw KB', 'gzip -9 KB', 'gzip -6 KB', 'up front on'],
    rows: sorted.map((c) => [c.path, kb(c.rawBytes), kb(c.gzipBytes), kb(c.gzipDefaultBytes), upFront(c)]),
    notes: [`${chunks.filter((c) => c.upFrontOn.length === 0).length} of ${chunks.length} chunks load on demand (dynamic import) or are unused by the pages' first frame.`],
  };
}

export function goalsTable(goals: Goal[], causes: Record<string, string>): Table {
  const notes: string[] = [];
  for (const g of goals) {
    if (g.met !== false) continue;
    const key = Object.keys(causes).find((k) => g.id === k || g.id.startsWith(`${k}/`));
    notes.push(`${g.id}: ${key ? causes[key] : 'missed; cause not yet investigated (see bench/NOTES.md)'}`);
  }
  return {
    title: 'Goals (ratios from this run; variant: which variant of our solvers the goal is about)',
    head: ['goal', 'variant', 'measured', 'verdict'],
    rows: goals.map((g) => [g.goal, g.variant ?? '–', g.measured, g.met === null ? 'n/a' : g.met ? 'met' : 'MISSED']),
    notes,
  };
}

export function textTable(t: Table): string {
  const widths = t.head.map((h, i) => Math.max(h.length, ...t.rows.map((r) => (r[i] ?? '').length)));
  const line = (cells: string[]) => cells.map((c, i) => (i === 0 ? c.padEnd(widths[i]) : c.padStart(widths[i]))).join('  ').trimEnd();
  return [`\n${t.title}`, line(t.head), widths.map((w) => '-'.repeat(w)).join('  '), ...t.rows.map(line), ...(t.notes ?? []).map((n) => `  * ${n}`)].join('\n');
}

export function markdownTable(t: Table): string {
  const esc = (c: string) => c.replace(/\|/g, '\\|');
  return [`**${t.title}**`, '', `| ${t.head.map(esc).join(' | ')} |`, `|${t.head.map((_, i) => (i === 0 ? '---' : '---:')).join('|')}|`, ...t.rows.map((r) => `| ${r.map(esc).join(' | ')} |`), ...(t.notes?.length ? ['', ...t.notes.map((n) => `- ${n}`)] : [])].join('\n');
}

export const LEGEND = [
  'success: final distance ≤ 1e-3 within 100 iterations, from all joint variables zero; iter: iterations to success (successful solves only).',
  'µs/solve: CPU time of the benchmark process (user + system) per solve, median over reachable targets of the per-target median over the timing passes, the reset to the straight start included; each target runs as a batch of identical repeats of about 0.5 ms. CPU time, because the machine is shared: wall time (wall µs) is shown beside it and is larger whenever other processes load the cores.',
  'µs/iter: median over reachable targets of time ÷ iterations.',
  `stretched: unreachable targets ending within ${STRETCH_TOLERANCE} m of the closest reachable distance; excess: final distance − closest distance (m; negative where ball joints reach closer than the hinge chain can).`,
  '÷peer: our median time per solve ÷ the peer\'s, on the same reachable targets (1/3 = three times faster).',
  'lecture / enhanced: the variant of our iterative solvers (lecture: the published update alone, the core\'s default; enhanced: every layer on, the defaults before the variants existed). The analytic solver and the peers have none.',
  'NaN: solves ending with a non-finite value, plus joint variables outside their limits.',
];
