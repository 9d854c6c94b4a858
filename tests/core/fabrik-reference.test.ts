/**
 * FABRIK's path against a recorded reference (tests/fixtures/fabrik-reference.json, written by
 * tests/fixtures/record-fabrik-reference.ts with the FABRIK of commit 2d615f7, before the flat-array
 * rewrite of issue 17; the runs are in ./fabrikReference.ts).
 *
 * - The lecture variant: every iteration's joint variables, both passes' points and the errors before
 *   and after are the recorded ones to 1e-12 (times 1 + the size of the number): the rewrite changed
 *   where the numbers live, not Algorithm 1's arithmetic. And on the benchmark's first 100 targets of
 *   planar3 and planar10, the same iterations and final errors.
 * - The enhanced variant: the same path to 1e-9 (its arithmetic was regrouped: the forward pass's
 *   turns are computed in each joint's frame instead of the world's), and on the benchmark's first 100
 *   targets of planar3, planar10, spatial7 and snake100 no target that converged before fails now, and
 *   no target takes more iterations.
 */
import { readFileSync } from 'node:fs';
import { join } from 'node:path';
import { describe, expect, it } from 'vitest';
import { BENCH_CHAINS, fabrikRunCases, runFabrikBench, runFabrikCase, type FabrikBenchRecord, type FabrikRunRecord } from './fabrikReference';

const reference = JSON.parse(readFileSync(join(__dirname, '..', 'fixtures', 'fabrik-reference.json'), 'utf8')) as { runs: FabrikRunRecord[]; bench: FabrikBenchRecord[] };

function expectClose(now: number[], then: number[], tolerance: number, what: string): void {
  expect(now.length, what).toBe(then.length);
  for (let i = 0; i < now.length; i++) {
    expect(Math.abs(now[i] - then[i]), `${what} [${i}]: ${now[i]} against ${then[i]}`).toBeLessThanOrEqual(tolerance * (1 + Math.abs(then[i])));
  }
}

describe('FABRIK against the recorded reference (2d615f7)', () => {
  const cases = fabrikRunCases();
  for (const variant of ['lecture', 'enhanced'] as const) {
    const tolerance = variant === 'lecture' ? 1e-12 : 1e-9;
    it(`${variant}: every iteration's q, points and errors as recorded (to ${tolerance})`, () => {
      const mine = cases.filter((c) => c.variant === variant);
      expect(mine.length).toBeGreaterThan(10);
      for (const c of mine) {
        const then = reference.runs.find((r) => r.name === c.name && r.variant === variant);
        expect(then, c.name).toBeDefined();
        const now = runFabrikCase(c);
        expect(now.iterations.length, c.name).toBe(then!.iterations.length);
        now.iterations.forEach((it, k) => {
          const was = then!.iterations[k], at = `${variant} ${c.name}, iteration ${k + 1}`;
          expectClose(it.q, was.q, tolerance, `${at}: q`);
          expectClose(it.forward, was.forward, tolerance, `${at}: forward points`);
          if (variant === 'lecture') expectClose(it.backward, was.backward, tolerance, `${at}: backward points`);
          expectClose([it.errorBefore, it.errorAfter], [was.errorBefore, was.errorAfter], tolerance, `${at}: errors`);
        });
      }
    });
  }

  for (const chain of BENCH_CHAINS) {
    for (const variant of ['lecture', 'enhanced'] as const) {
      const then = reference.bench.find((b) => b.chain === chain && b.variant === variant);
      if (!then) continue;
      it(`${chain}, ${variant}: the benchmark's first ${then.iterations.length} targets ${variant === 'lecture' ? 'in the same iterations, to the same errors' : 'solved at least as often, in no more iterations'}`, () => {
        const now = runFabrikBench(chain, variant);
        for (let i = 0; i < then.iterations.length; i++) {
          const at = `${chain} ${variant} target ${i}`;
          if (variant === 'lecture') {
            expect(now.iterations[i], at).toBe(then.iterations[i]);
            expect(now.status[i], at).toBe(then.status[i]);
            expectClose([now.error[i]], [then.error[i]], 1e-12, at);
          } else if (then.status[i] === 'converged') {
            expect(now.status[i], at).toBe('converged');
            expect(now.iterations[i], at).toBeLessThanOrEqual(then.iterations[i]);
          }
        }
      });
    }
  }
});
