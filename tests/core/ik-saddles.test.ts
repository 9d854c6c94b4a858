/**
 * Saddles: the straight start with the target on the chain's own line, within reach (root to tip).
 * There every iterative solver's own update leaves the chain as it is: Jᵀe = 0 for the Jacobian
 * methods, and each joint sees the effector and the target on one line through its pivot, so no CCD
 * turn of one joint helps and FABRIK's passes keep the points collinear. Yet the pose is no minimum:
 * every joint beyond the target curves down (turning it brings the tip closer), and with the target
 * between the last joint and the tip, folding the chain does (the Hessian's eigenvector of negative
 * curvature: src/core/ik/newtonStretch.ts negativeCurvature). The issue: "singular configurations
 * (the straight start) never stall a solver that can move".
 *
 * Measured before the escape looked at the whole curvature (jacobianCommon.ts escapeSaddle; CCD and
 * FABRIK through leaveSaddle): every Jacobian method stalled at the start on all of these, FABRIK
 * on planar chains with the target between the last joint and the tip, CCD on spatial7 (folded flat,
 * 0.03–0.1 m short) and on snake100 with the target behind the root.
 *
 * The escape is a layer (saddleEscape): the lecture variant, the default, stands still there. The
 * generated planar chains run the lecture variant with that one layer on; the shipped chains the
 * enhanced variant (spatial7's CCD also needs the look-ahead, FABRIK on spatial7 and snake100 its
 * joint-constrained passes).
 */
import { describe, expect, it } from 'vitest';
import fc from 'fast-check';
import { Skeleton } from '../../src/core/chain/skeleton';
import { makeProblem } from '../../src/core/ik/goals';
import { solve } from '../../src/core/ik/solve';
import type { Solver, SolverOptions } from '../../src/core/ik/types';
import { ccdSolver } from '../../src/core/ik/ccd';
import { fabrikSolver } from '../../src/core/ik/fabrik';
import { jacobianTransposeSolver } from '../../src/core/ik/jacobianTranspose';
import { pseudoInverseSolver } from '../../src/core/ik/pseudoInverse';
import { dlsSolver } from '../../src/core/ik/dls';
import { sdlsSolver } from '../../src/core/ik/sdls';
import { loadChain, serialChain } from '../helpers/chains';

const SOLVERS: readonly Solver[] = [ccdSolver, fabrikSolver, jacobianTransposeSolver, pseudoInverseSolver, dlsSolver, sdlsSolver];


/** Solves from q = 0 toward t; returns the result and how many iterations the trace marks as a turn out of a saddle. */
function fromStraight(sk: Skeleton, t: number[], solver: Solver, options: Partial<SolverOptions>) {
  sk.q.fill(0);
  sk.forward();
  let saddles = 0;
  const result = solve(makeProblem(sk, [{ position: t }]), solver, { ...options, maxIterations: 1000 }, {
    onStep: (trace) => { if (trace.saddle) saddles++; },
  });
  return { result, saddles };
}

const arbCase = fc.record({
  lengths: fc.array(fc.double({ min: 0.1, max: 1, noNaN: true }), { minLength: 2, maxLength: 8 }),
  fraction: fc.double({ min: 0, max: 1, noNaN: true }),
});

describe('saddles: the straight start with the target on its own line, within reach', () => {
  for (const solver of SOLVERS) {
    it(`${solver.name} with the saddle escape converges on generated planar chains (the target anywhere on the chain's line, root to tip)`, () => {
      let saddles = 0;
      fc.assert(fc.property(arbCase, ({ lengths, fraction }) => {
        const sk = new Skeleton(serialChain(lengths));
        // within reach, 5 % of the reach away from its edges (near them the transpose and the
        // pseudo-inverse slow down for another reason: the pose there is singular); the inner
        // radius of the annulus is max(0, 2·longest − total)
        const R = lengths.reduce((a, b) => a + b, 0), inner = Math.max(0, 2 * Math.max(...lengths) - R);
        fc.pre(R - inner > 0.2 * R);
        const d = inner + 0.05 * R + fraction * (R - inner - 0.1 * R);
        const run = fromStraight(sk, [d, 0, 0], solver, { saddleEscape: true });
        expect(run.result.status).toBe('converged');
        saddles += run.saddles;
      }), { numRuns: 60, seed: 99 });
      // the trace says where the solver turned out of a saddle (CCD folds a planar chain by itself:
      // a joint with the target behind it turns by π)
      if (solver !== ccdSolver) expect(saddles).toBeGreaterThan(0);
    });
  }
  for (const solver of SOLVERS) {
    for (const name of ['planar3', 'spatial7', 'snake100']) {
      it(`${solver.name} on ${name} (enhanced): the target on the straight chain's line, behind the root, at it, and on to the tip`, () => {
        const sk = new Skeleton(loadChain(name));
        sk.q.fill(0);
        sk.forward();
        const tip = sk.effectorPosition(0, new Float64Array(3));
        for (const f of [-0.5, 0, 0.1, 0.25, 0.5, 0.9, 0.99]) {
          const { result } = fromStraight(sk, [f * tip[0], f * tip[1], f * tip[2]], solver, { variant: 'enhanced' });
          expect(result.status, `${f} of the way`).toBe('converged');
        }
      });
    }
  }
});
