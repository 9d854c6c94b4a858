/**
 * The baseline of the goal "the enhanced variant keeps or improves every result in
 * bench/results/latest.md" (issue 12): the figures of the last full run before the variants existed,
 * when our solvers' defaults were today's enhanced variant. That run's latest.json was never committed
 * (bench/results/latest.json is ignored by git); its tables were, as bench/results/latest.md, so the
 * baseline is read from those tables (3 significant digits) and kept in bench/results/baseline.json.
 *
 *   node --import tsx bench/lib/baseline.ts <latest.md> > bench/results/baseline.json
 *   (made from `git show 8dadac0:bench/results/latest.md`, the run of 2026-12-24 03:49 UTC)
 *
 * summary.ts keepGoals compares a run with it, configuration by configuration.
 */
import { existsSync, readFileSync } from 'node:fs';
import { join } from 'node:path';
import { pathToFileURL } from 'node:url';
import { BENCH_DIR, loadTargets } from './chains';

export interface Baseline {
  format: 'kinematics-bench-baseline/1';
  source: { file: string; started: string; commit: string; coreSources: string; load: string };
  /** our solvers (then with their defaults: today's enhanced variant) and the peers, per chain */
  position: {
    chain: string; solver: string;
    /** reachable and unreachable targets the row is over */
    count: number; unreachableCount: number;
    successRate: number; timeMedianUs: number;
    /** null where the protocol defines no closest distance ('–') */
    stretchedRate: number | null;
    nanAndLimits: number;
  }[];
  pose: { chain: string; solver: string; restarts: number; count: number; successRate: number; timeMedianUs: number }[];
  /** µs per iteration by snake size ("10", "30", …), over `targets` targets */
  scale: { solver: string; targets: number; perIterationUs: Record<string, number> }[];
  /** bytes per iteration by "chain" or "chain (pose)", and the iterations each was measured over */
  alloc: { solver: string; bytesPerIteration: Record<string, number>; iterations: Record<string, number> }[];
}

export const BASELINE_FILE = join(BENCH_DIR, 'results', 'baseline.json');

/** The baseline kept beside the results, or null when there is none. */
export function loadBaseline(file = BASELINE_FILE): Baseline | null {
  if (!existsSync(file)) return null;
  const b = JSON.parse(readFileSync(file, 'utf8')) as Baseline;
  if (b.format !== 'kinematics-bench-baseline/1') throw new Error(`${file}: format ${JSON.stringify(b.format)}, expected "kinematics-bench-baseline/1"`);
  return b;
}

/** The Markdown tables of a latest.md: title → rows of cells (header row first), and the notes under each. */
function tables(md: string): { title: string; rows: string[][]; notes: string[] }[] {
  const out: { title: string; rows: string[][]; notes: string[] }[] = [];
  let current: { title: string; rows: string[][]; notes: string[] } | null = null;
  for (const line of md.split('\n')) {
    const title = /^\*\*(.+)\*\*$/.exec(line.trim());
    if (title) { current = { title: title[1], rows: [], notes: [] }; out.push(current); continue; }
    if (!current) continue;
    if (line.startsWith('|') && !/^\|-/.test(line)) current.rows.push(line.slice(1, -1).split(' | ').map((c) => c.trim().replace(/^\| ?/, '')));
    else if (line.startsWith('- ')) current.notes.push(line.slice(2));
  }
  return out;
}

const percent = (c: string) => Number(c.replace('%', '')) / 100;

/** Statically measured iterations of the full run's allocation configs (bench/run.ts buildConfigs). */
const FULL_ALLOC_ITERATIONS: Record<string, number> = { planar2: 1e5, spatial7: 1e5, snake100: 2e4, 'puma560 (pose)': 1e5 };

export function parseLatestMd(md: string, file: string): Baseline {
  const head = md.split('\n').slice(0, 3).join(' ');
  const source = {
    file,
    started: /benchmark — (\S+)/.exec(head)?.[1] ?? 'unknown',
    commit: /commit (\w+)/.exec(head)?.[1] ?? 'unknown',
    coreSources: /src\/core (\w+)/.exec(head)?.[1] ?? 'unknown',
    load: /load average \(1 min\) ([\d.]+ at start, [\d.]+ at the end)/.exec(head)?.[1] ?? 'unknown',
  };
  const base: Baseline = { format: 'kinematics-bench-baseline/1', source, position: [], pose: [], scale: [], alloc: [] };
  for (const t of tables(md)) {
    const [header, ...rows] = t.rows;
    const col = (name: string) => header.indexOf(name);
    const chainTable = /^(\w+): (\d+) reachable, (\d+) unreachable targets/.exec(t.title);
    if (chainTable) {
      const [, chain, reachable, unreachable] = chainTable;
      for (const r of rows) {
        const solver = r[col('solver')];
        const note = t.notes.map((n) => new RegExp(`^${solver}: first (\\d+) of \\d+ reachable and (\\d+) of`).exec(n)).find(Boolean);
        const stretched = r[col('stretched')];
        base.position.push({
          chain, solver,
          count: note ? Number(note[1]) : Number(reachable),
          unreachableCount: note ? Number(note[2]) : Number(unreachable),
          successRate: percent(r[col('success')]),
          timeMedianUs: Number(r[col('µs/solve')]),
          stretchedRate: stretched === '–' ? null : percent(stretched),
          nanAndLimits: Number(r[col('NaN')]),
        });
      }
    } else if (t.title.startsWith('Real arms')) {
      for (const r of rows) {
        const chain = r[col('chain')];
        base.pose.push({ chain, solver: r[col('solver')], restarts: Number(r[col('restarts')]), count: loadTargets(chain).reachable.length, successRate: percent(r[col('success')]), timeMedianUs: Number(r[col('µs med')]) });
      }
    } else if (t.title.startsWith('Scale')) {
      const sizes = header.filter((h) => /^n=\d+$/.test(h));
      for (const r of rows) base.scale.push({ solver: r[0], targets: 20, perIterationUs: Object.fromEntries(sizes.map((h) => [h.slice(2), Number(r[col(h)])])) });
    } else if (t.title.startsWith('Allocation')) {
      const chains = header.slice(1).filter((h) => !h.includes('B/iter'));
      for (const r of rows) {
        const measured = chains.filter((c) => r[col(c)] !== '');
        base.alloc.push({
          solver: r[0],
          bytesPerIteration: Object.fromEntries(measured.map((c) => [c, r[col(c)] === '0 B' ? 0 : Number(r[col(c)].replace(/ ?[KB].*$/, '')) * (r[col(c)].includes('KB') ? 1024 : 1)])),
          iterations: Object.fromEntries(measured.map((c) => [c, FULL_ALLOC_ITERATIONS[c]])),
        });
      }
    }
  }
  return base;
}

if (process.argv[1] && import.meta.url === pathToFileURL(process.argv[1]).href) {
  const file = process.argv[2];
  if (!file) { console.error('usage: node --import tsx bench/lib/baseline.ts <latest.md> > bench/results/baseline.json'); process.exit(2); }
  process.stdout.write(JSON.stringify(parseLatestMd(readFileSync(file, 'utf8'), process.argv[3] ?? file), null, 1) + '\n');
}
