// The core's one manipulability, w = √det(J Jᵀ) (Yoshikawa 1985): linalg.ts manipulability, and the
// solvers' traces (from J Jᵀ's Cholesky factor for the transpose and DLS, from the SVD for the
// pseudo-inverse and SDLS) give the same number, including 0 when J has more rows than columns.
import { describe, expect, it } from 'vitest';
import { Matrix, LuDecomposition } from 'ml-matrix';
import { Skeleton } from '../../src/core/chain/skeleton';
import { createSvdWorkspace, manipulability, svd } from '../../src/core/math/linalg';
import { SOLVERS, makeProblem, withDefaults } from '../../src/core/ik/index';
import type { JacobianStepTrace } from '../../src/core/ik/jacobianCommon';
import { loadChain } from '../helpers/chains';

describe('one manipulability', () => {
  it('is 0 for a J with more rows than columns, the product of σ otherwise', () => {
    const J = Float64Array.of(1, 2, 3, 4, 5, 7); // 3×2
    const s = svd(J, 3, 2, createSvdWorkspace(3, 2)).sigma;
    expect(s[0] * s[1]).toBeGreaterThan(0.1);
    expect(manipulability(s, 3, 2)).toBe(0);
    const Jt = Float64Array.of(1, 3, 5, 2, 4, 7); // its transpose, 2×3
    const w = manipulability(svd(Jt, 2, 3, createSvdWorkspace(2, 3)).sigma, 2, 3);
    const M = new Matrix([[1, 3, 5], [2, 4, 7]]);
    expect(w).toBeCloseTo(Math.sqrt(new LuDecomposition(M.mmul(M.transpose())).determinant), 12);
  });

  it('every Jacobian solver\'s trace agrees with linalg.ts on the same J, for m ≤ n and m > n', () => {
    for (const [chain, pose] of [['spatial7', false], ['puma560', true], ['ur5', true], ['planar2', true], ['spatial7', true]] as const) {
      const sk = new Skeleton(loadChain(chain));
      for (let v = 0; v < sk.dof; v++) sk.q[v] = 0.3 + 0.2 * v;
      sk.forward();
      for (const solver of ['jacobian-transpose', 'pseudo-inverse', 'dls', 'sdls'] as const) {
        for (const variant of ['lecture', 'enhanced'] as const) {
          sk.forward();
          const rotation = pose ? [[0, -1, 0], [1, 0, 0], [0, 0, 1]] : undefined;
          const problem = makeProblem(sk, [{ position: [0.2, 0.3, 0.4], rotation }]);
          const options = withDefaults({ variant });
          const ws = SOLVERS[solver].createWorkspace(problem, options);
          const q0 = Float64Array.from(sk.q);
          const trace = SOLVERS[solver].step(problem, ws, options) as JacobianStepTrace;
          const { J, m, n } = trace.jacobian;
          const expected = manipulability(svd(J, m, n, createSvdWorkspace(m, n)).sigma, m, n);
          if (m > n) expect(trace.jacobian.manipulability, `${chain} ${solver}`).toBe(0);
          expect(trace.jacobian.manipulability).toBeCloseTo(expected, 9);
          sk.q.set(q0);
        }
      }
    }
  });
});
