// Smoke test of the benchmark (`npm run bench -- --quick`): two targets per set on two chains, two of
// our solvers in both variants (lecture, enhanced) and one peer, a tiny scaling, allocation and
// mixed-chain run. It checks that the JSON has the fields and values the tables and goals are made
// from (counts that agree with the per-target records, each variant named and run, no NaN, finite
// ratios); it never asserts a time. The full benchmark takes minutes and is not part of `npm test`.
import { execFileSync } from 'node:child_process';
import { mkdtempSync, readFileSync, rmSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { dirname, join } from 'node:path';
import { fileURLToPath } from 'node:url';
import { afterAll, describe, expect, it } from 'vitest';
import type { AllocResult, PositionResult, WorkerResult } from '../../bench/lib/config';
import type { Goal, PositionSummary, ScaleSummary } from '../../bench/lib/summary';

const root = join(dirname(fileURLToPath(import.meta.url)), '..', '..');
const out = mkdtempSync(join(tmpdir(), 'bench-smoke-'));
afterAll(() => rmSync(out, { recursive: true, force: true }));

const CHAINS = ['planar3', 'spatial7'];
const SOLVERS = ['ccd', 'dls'];
const VARIANTS = ['lecture', 'enhanced'] as const;
const PEER = 'three-ccd';
const MIXED = 'mixed12-1';
/** every (solver, variant) of ours, and the peer (no variant) */
const RUNS = [...SOLVERS.flatMap((solver) => VARIANTS.map((variant) => ({ solver, variant }))), { solver: PEER, variant: null }];

describe('npm run bench -- --quick', () => {
  it('measures both variants of our solvers and a peer on the same targets and writes consistent JSON', () => {
    execFileSync(process.execPath, [
      '--expose-gc', '--import', 'tsx', 'bench/run.ts', '--quick', '--targets', '2',
      '--chains', CHAINS.join(','), '--solvers', SOLVERS.join(','), '--peers', PEER,
      '--only', 'position,scale,alloc,mixed', '--sizes', '10,30', '--mixed', '1', '--out', out,
    ], { cwd: root, stdio: 'pipe', timeout: 170_000 });
    const json = JSON.parse(readFileSync(join(out, 'latest.json'), 'utf8'));
    expect(json.format).toBe('kinematics-bench/2');
    expect(json.failures).toEqual([]);
    expect(json.machine.nproc).toBeGreaterThan(0);
    expect(typeof json.machine.node).toBe('string');

    const raw = json.raw as WorkerResult[];
    const rawPosition = (chain: string, solver: string, variant: string | null): PositionResult | undefined =>
      raw.find((r) => r.kind === 'position' && r.chain === chain && r.solver === solver && r.variant === variant) as PositionResult | undefined;
    const position = json.summary.position as PositionSummary[];
    for (const chain of [...CHAINS, MIXED]) {
      const mixed = chain === MIXED;
      for (const { solver, variant } of mixed ? RUNS.filter((r) => r.variant) : RUNS) {
        const name = `${chain}/${solver}${variant ? `:${variant}` : ''}`;
        const s = position.find((p) => p.chain === chain && p.solver === solver && p.variant === variant);
        expect(s, name).toBeDefined();
        const r = rawPosition(chain, solver, variant);
        expect(r, `${name} (raw)`).toBeDefined();
        if (!s || !r) continue;
        expect(s.id).toBe(variant ? `${solver}:${variant}` : solver);
        expect(s.peer).toBe(solver === PEER);
        // the variant reached the solver: the adapter ran with it and says so
        if (variant) {
          expect(r.settings.variant, name).toBe(variant);
          expect(r.label, name).toContain(`(${variant})`);
        }
        expect(s.reachable.count).toBe(2);
        expect(s.unreachable.count).toBe(mixed ? 0 : 2);
        // success: the converged share, from the per-target records (final distance ≤ 1e-3 within 100 iterations)
        expect(r.reachable.success).toHaveLength(2);
        r.reachable.success.forEach((ok, i) => expect(ok, `${name} target ${i}`).toBe(r.reachable.error[i] <= 1e-3 && r.reachable.iterations[i] <= 100));
        const converged = r.reachable.success.filter(Boolean).length;
        expect(s.reachable.success, name).toBe(converged);
        expect(s.reachable.successRate, name).toBe(converged / r.reachable.success.length);
        expect(s.reachable.successRate).toBeGreaterThanOrEqual(0);
        expect(s.reachable.successRate).toBeLessThanOrEqual(1);
        expect(s.nanCount).toBe(0);
        expect(s.limitViolations).toBe(0);
        expect(s.mismatches).toBe(0);
        expect(s.reachable.timeMedianUs).toBeGreaterThan(0);
        expect(Number.isFinite(s.reachable.timePerIterationMedianUs)).toBe(true);
        if (s.reachable.success > 0) {
          expect(s.reachable.iterationsMedian).toBeGreaterThanOrEqual(1);
          expect(s.reachable.iterationsP95).toBeLessThanOrEqual(100);
        }
        if (mixed) continue;
        // the protocol defines the closest reachable distance on planar3 and spatial7
        expect(s.unreachable.measured).toBe(2);
        expect(Number.isFinite(s.unreachable.excessMedian)).toBe(true);
        expect(s.unreachable.excessMax).toBeGreaterThan(-1e-6);
        if (!s.peer) {
          const ratio = s.ratios[PEER];
          expect(ratio, `${name} ÷ ${PEER}`).toBeDefined();
          expect(ratio!.targets).toBe(2);
          expect(Number.isFinite(ratio!.ratio) && ratio!.ratio > 0).toBe(true);
          expect(ratio!.oursSuccessRate).toBe(s.reachable.successRate);
        }
      }
    }
    // the two variants are different solvers: lecture CCD does not end where enhanced CCD does
    const ends = (variant: string) => CHAINS.flatMap((c) => rawPosition(c, 'ccd', variant)!.reachable.error);
    expect(ends('lecture')).not.toEqual(ends('enhanced'));
    // something solves: every solver succeeds on at least one of the four reachable targets
    for (const { solver, variant } of RUNS) {
      const mine = position.filter((p) => CHAINS.includes(p.chain) && p.solver === solver && p.variant === variant);
      expect(mine.reduce((n, p) => n + p.reachable.success, 0), `${solver} ${variant}`).toBeGreaterThan(0);
    }

    const ids = RUNS.filter((r) => r.variant).map((r) => `${r.solver}:${r.variant}`).sort();
    const scale = json.summary.scale as ScaleSummary[];
    expect(scale.map((s) => s.id).sort()).toEqual(ids);
    for (const s of scale) {
      expect(s.sizes.map((z) => z.n)).toEqual([10, 30]);
      for (const z of s.sizes) expect(z.perIterationUs).toBeGreaterThan(0);
      expect(Number.isFinite(s.exponent)).toBe(true);
    }

    const alloc = json.summary.alloc as AllocResult[];
    expect(alloc.map((a) => `${a.solver}:${a.variant}`).sort()).toEqual(ids);
    for (const a of alloc) {
      expect(a.runs.length).toBeGreaterThan(0);
      for (const r of a.runs) {
        expect(r.iterations).toBeGreaterThan(0);
        expect(Number.isFinite(r.bytesPerIteration) && r.bytesPerIteration >= 0).toBe(true);
      }
    }

    const goals = json.summary.goals as Goal[];
    for (const g of goals) expect(['lecture', 'enhanced', 'both', null], g.id).toContain(g.variant);
    const goal = (id: string) => goals.find((g) => g.id === id);
    for (const chain of CHAINS) {
      // the issue's lecture-CCD goal against three.js, and the old CCD goal, now the enhanced variant's
      expect(goal(`lecture-ccd-vs-three/${chain}`)?.variant, chain).toBe('lecture');
      expect(typeof goal(`lecture-ccd-vs-three/${chain}`)?.met).toBe('boolean');
      expect(goal(`ccd-vs-three/${chain}`)?.variant, chain).toBe('enhanced');
    }
    expect(goal('mixed-ccd')?.variant).toBe('enhanced');
    expect(typeof goal('mixed-ccd')?.met).toBe('boolean');
    // against the committed baseline, a quick run on two targets compares nothing: n/a, never met or missed
    const keeps = goals.filter((g) => g.id.startsWith('enhanced-keeps/'));
    expect(keeps.length).toBeGreaterThan(0);
    for (const g of keeps) expect(g.met, g.id).toBeNull();

    const md = readFileSync(join(out, 'latest.md'), 'utf8');
    expect(md).toContain('| solver |');
    expect(md).toContain('CCD lecture');
    expect(md).toContain('CCD enhanced');
  }, 180_000);
});
