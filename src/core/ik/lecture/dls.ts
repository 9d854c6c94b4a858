/**
 * Damped least squares, lecture variant (slide "Levenberg-Marquardt Damped Least Squares"; Buss 2009
 * §6, eq. 11; Wampler 1986; Nakamura & Hanafusa 1986):
 *
 *   Δθ = Jᵀ (J Jᵀ + λ² I)⁻¹ e,   λ constant
 *
 * Δθ minimises |JΔθ − e|² + λ²|Δθ|²: follow e as well as possible, but pay λ² for each unit of joint
 * motion. In the singular directions (σᵢ → 0) the response σᵢ/(σᵢ² + λ²) stays below 1/(2λ), where
 * the pseudo-inverse's 1/σᵢ explodes; where σᵢ ≫ λ it is nearly 1/σᵢ. So a larger λ is steadier near
 * singular poses and slower everywhere (Buss §6). λ is a length, in metres, like the entries of J's
 * position rows (metres per radian); Buss uses the same λ on orientation rows.
 *
 * JJᵀ + λ²I is symmetric positive definite for λ > 0 (m×m, m the goal rows: small however many joints),
 * so Cholesky solves it. With λ = 0 and a singular JJᵀ there is no solution, and no step.
 */
import { choleskySolve, jjt, mulJt } from '../../math/linalg';
import type { JacobianWorkspace } from '../jacobianCommon';
import type { SolverOptions } from '../types';

/**
 * Δθ = Jᵀ(JJᵀ + λ²I)⁻¹e into `dq` (length n), λ = damping.lambda (metres; through an object, not an
 * argument: V8 boxes a double passed to a function it does not inline). `JJt` and `factor` (m×m) and
 * `y` (m) are scratch: JJt is left holding JJᵀ, factor the Cholesky factor of JJᵀ + λ²I. Returns false
 * (Δθ = 0) when that matrix is singular (only possible for λ = 0).
 */
export function dlsDeltaWith(dq: Float64Array, J: Float64Array, e: Float64Array, m: number, n: number, damping: { readonly lambda: number }, JJt: Float64Array, factor: Float64Array, y: Float64Array): boolean {
  const lambda = damping.lambda;
  jjt(JJt, J, m, n); // J Jᵀ
  factor.set(JJt);
  for (let i = 0; i < m; i++) factor[i * m + i] += lambda * lambda; // J Jᵀ + λ² I
  const solved = choleskySolve(y, factor, e, m, factor); // y = (J Jᵀ + λ² I)⁻¹ e
  if (!solved) { dq.fill(0); return false; }
  mulJt(dq, J, y, m, n); // Δθ = Jᵀ y
  return true;
}

/** dlsDeltaWith for display (the lessons), with λ as a number. */
export function dlsDelta(dq: Float64Array, J: Float64Array, e: Float64Array, m: number, n: number, lambda: number, JJt: Float64Array, factor: Float64Array, y: Float64Array): boolean {
  return dlsDeltaWith(dq, J, e, m, n, { lambda }, JJt, factor, y);
}

/** The solver's step: Δθ into ws.dq, λ into the trace. */
export function lectureDls(ws: JacobianWorkspace, options: SolverOptions): void {
  dlsDeltaWith(ws.dq, ws.J, ws.e, ws.m, ws.n, options, ws.JJt, ws.factor, ws.rowScratch);
  ws.trace.jacobian.lambda = options.lambda;
}
