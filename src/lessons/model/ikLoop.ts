/**
 * The lecture's pseudo-code for Jacobian IK, executed one line at a time (lesson 8):
 *
 *   while dp is larger than tolerance{
 *       dp = p - pTarget
 *       compute J
 *       compute J* = approximation of inv(J)
 *       compute dAngle = J* dX
 *       Angle = Angle + dAngle // update joint angle
 *       compute new p
 *   }
 *
 * Taken literally, dp = p − pTarget points from the target to the effector, so adding J*·dp moves
 * the effector *away* from the target (to first order J·J*·dp ≈ dp). The corrected loop uses
 * e = pTarget − p (Buss's e = t − s). Both are here, `sign: 'slide' | 'corrected'`, so a lesson can
 * run them side by side. Everything is computed by the core (FK, the analytic Jacobian, and J* from
 * the lecture variant's own formulas in src/core/ik/lecture/); this class only sequences the lines.
 * No DOM.
 */
import type { Skeleton } from '../../core/chain/skeleton';
import { analyticJacobian } from '../../core/chain/jacobian';
import { createSvdWorkspace, mulJ, transpose, type SvdWorkspace } from '../../core/math/linalg';
import { transposeDelta } from '../../core/ik/lecture/transpose';
import { pseudoInverseDelta } from '../../core/ik/lecture/pseudoInverse';
import { dlsDelta } from '../../core/ik/lecture/dls';
import { DEFAULT_OPTIONS } from '../../core/ik/types';
import { selectRows } from './inverses';

export type LoopMethod = 'jacobian-transpose' | 'pseudo-inverse' | 'dls';
export type LoopSign = 'slide' | 'corrected';

export const PSEUDO_CODE: Record<LoopSign, readonly string[]> = {
  slide: [
    'while dp is larger than tolerance{',
    '    dp = p - pTarget',
    '    compute J',
    '    compute J* = approximation of inv(J)',
    '    compute dAngle = J* dX',
    '    Angle = Angle + dAngle // update joint angle',
    '    compute new p',
    '}',
  ],
  corrected: [
    'while |pTarget - p| is larger than tolerance{',
    '    e = pTarget - p',
    '    compute J',
    '    compute J* = approximation of inv(J)',
    '    compute dAngle = J* e',
    '    Angle = Angle + dAngle // update joint angle',
    '    compute new p',
    '}',
  ],
};

interface IkLoopOptions {
  method: LoopMethod;
  sign: LoopSign;
  /** which rows of the position Jacobian to use (x, y for a chain in the xy plane) */
  rows: number[];
  lambda?: number;
  tolerance?: number;
  maxIterations?: number;
}

export class IkLoop {
  /** the line about to run (0 … 7; 7 = the loop has ended) */
  line = 0;
  iteration = 0;
  done = false;
  reason = '';
  readonly m: number;
  readonly n: number;
  /** the vector the loop works with: dp (slide) or e (corrected), length m */
  readonly dp: Float64Array;
  readonly J: Float64Array;
  /** J* as an n×m matrix */
  readonly Jstar: Float64Array;
  readonly dAngle: Float64Array;
  alpha = NaN;
  /** the error |pTarget − p| after each completed iteration (entry 0: the start) */
  readonly errors: number[] = [];
  private readonly J3: Float64Array;
  // scratch for the core's formulas
  private readonly svdWs: SvdWorkspace;
  private readonly rowsA: Float64Array;
  private readonly rowsB: Float64Array;
  private readonly rowVector: Float64Array;
  private readonly column: Float64Array;
  private readonly unit: Float64Array;

  constructor(readonly skeleton: Skeleton, readonly target: ArrayLike<number>, readonly options: IkLoopOptions) {
    this.m = options.rows.length;
    this.n = skeleton.dof;
    this.dp = new Float64Array(this.m);
    this.J = new Float64Array(this.m * this.n);
    this.Jstar = new Float64Array(this.n * this.m);
    this.dAngle = new Float64Array(this.n);
    this.J3 = new Float64Array(3 * this.n);
    this.svdWs = createSvdWorkspace(this.m, this.n);
    this.rowsA = new Float64Array(this.m * this.m);
    this.rowsB = new Float64Array(this.m * this.m);
    this.rowVector = new Float64Array(this.m);
    this.column = new Float64Array(this.n);
    this.unit = new Float64Array(this.m);
    this.errors.push(this.error());
  }

  get tolerance(): number { return this.options.tolerance ?? 1e-3; }

  /** |pTarget − p|, metres, over the loop's rows. */
  error(): number {
    const f = this.skeleton.effectorFrame;
    let s = 0;
    for (const r of this.options.rows) s += (this.target[r] - f[12 + r]) ** 2;
    return Math.sqrt(s);
  }

  /** Runs the current line and moves to the next. */
  stepLine(): void {
    if (this.done) return;
    const { skeleton: sk, m, n } = this;
    switch (this.line) {
      case 0: {
        const e = this.error();
        if (!(e > this.tolerance)) { this.finish(`the error ${e.toExponential(2)} m is within the tolerance`); return; }
        if (this.iteration >= (this.options.maxIterations ?? 30)) { this.finish(`gave up after ${this.iteration} iterations`); return; }
        if (!Number.isFinite(e) || e > 1e3) { this.finish('the error blew up'); return; }
        this.line = 1;
        return;
      }
      case 1: {
        const f = sk.effectorFrame;
        const sign = this.options.sign === 'slide' ? 1 : -1; // slide: p − pTarget; corrected: pTarget − p
        this.options.rows.forEach((r, k) => { this.dp[k] = sign * (f[12 + r] - this.target[r]); });
        break;
      }
      case 2:
        analyticJacobian(sk, [0], 3, this.J3);
        this.J.set(selectRows(this.J3, n, this.options.rows));
        break;
      case 3: this.computeJstar(); break;
      case 4: mulJ(this.dAngle, this.Jstar, this.dp, n, m); break;
      case 5: sk.applyDelta(this.dAngle, 1, true); break;
      case 6:
        sk.forward();
        this.iteration += 1;
        this.errors.push(this.error());
        this.line = 0;
        return;
      default: return;
    }
    this.line += 1;
  }

  /** Runs lines until the loop is back at its test (one iteration) or ends. */
  stepIteration(): void {
    if (this.done) return;
    do this.stepLine(); while (!this.done && this.line !== 0);
  }

  private finish(reason: string): void {
    this.done = true;
    this.reason = reason;
    this.line = 7;
  }

  /**
   * J* as a matrix, with the core's lecture formulas: αJᵀ with Buss's α (transpose.ts), J† with every
   * σ > 0 inverted (pseudoInverse.ts, cut-off 10⁻¹²) or Jᵀ(JJᵀ + λ²I)⁻¹ (dls.ts); the last two column
   * by column, as their action on the unit vectors eₖ.
   */
  private computeJstar(): void {
    const { J, m, n, Jstar, unit, column } = this;
    if (this.options.method === 'jacobian-transpose') {
      this.alpha = transposeDelta(column, J, this.dp, m, n, this.rowVector); // α for this dp (the step itself is J*·dp, line 4)
      transpose(Jstar, J, m, n);
      for (let i = 0; i < n * m; i++) Jstar[i] *= this.alpha;
      return;
    }
    for (let k = 0; k < m; k++) {
      unit.fill(0);
      unit[k] = 1;
      if (this.options.method === 'pseudo-inverse') pseudoInverseDelta(column, J, unit, m, n, this.svdWs, 1e-12);
      else dlsDelta(column, J, unit, m, n, this.options.lambda ?? DEFAULT_OPTIONS.lambda, this.rowsA, this.rowsB, this.rowVector);
      for (let i = 0; i < n; i++) Jstar[i * m + k] = column[i];
    }
  }
}
