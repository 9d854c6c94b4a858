/**
 * The solvers' warm-up (src/core/ik/warmup.ts): it runs in slices until every solver has had its
 * solves, then reports done and does nothing more; it leaves no trace in later solves (the same
 * problem solves bit for bit the same before and after it, every solver, both variants).
 */
import { describe, expect, it } from 'vitest';
import { Skeleton } from '../../src/core/chain/skeleton';
import { SOLVERS, makeProblem, solve, withDefaults, type SolverName } from '../../src/core/ik/index';
import { WARM_UP_SOLVES, warmUp, warmUpProgress } from '../../src/core/ik/warmup';
import { loadChain } from '../helpers/chains';

const NAMES: SolverName[] = ['ccd', 'jacobian-transpose', 'pseudo-inverse', 'dls', 'sdls', 'fabrik'];

/** Every solver in both variants on spatial7 toward one target from a bent start: the q each ends with. */
function solveAll(): number[][] {
  const out: number[][] = [];
  for (const name of NAMES) {
    for (const variant of ['lecture', 'enhanced'] as const) {
      const sk = new Skeleton(loadChain('spatial7'));
      sk.setQ([0.3, -0.2, 0.5, 0.4, -0.6, 0.2, 0.1]);
      const problem = makeProblem(sk, [{ position: [0.6, 0.9, 0.4] }]);
      out.push(Array.from(solve(problem, SOLVERS[name], withDefaults({ variant })).q));
    }
  }
  return out;
}

describe('warmUp', () => {
  it('runs in slices until every solver has had its solves, then says so and does nothing more; later solves are the same bit for bit', () => {
    const before = solveAll();
    const start = warmUpProgress();
    expect(start.done).toBe(false);
    expect(start.total).toBe(2 * 6 * 2 * WARM_UP_SOLVES); // two chains, six solvers, two variants
    let slices = 0;
    let last = 0;
    while (!warmUp(5)) {
      slices++;
      const p = warmUpProgress();
      // each slice runs at least one solve, and the count only grows
      expect(p.solves).toBeGreaterThan(last);
      expect(p.done).toBe(false);
      last = p.solves;
      expect(slices).toBeLessThan(100_000);
    }
    const end = warmUpProgress();
    expect(end.done).toBe(true);
    expect(end.solves).toBe(end.total);
    expect(slices).toBeGreaterThan(1); // (a slice of 5 ms does not hold them all)
    // done: another call returns at once, with no solve
    expect(warmUp(50)).toBe(true);
    expect(warmUpProgress().solves).toBe(end.total);
    expect(solveAll()).toEqual(before);
  });
});
