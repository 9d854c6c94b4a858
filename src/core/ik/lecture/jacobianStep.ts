/**
 * One iteration of the lecture's Jacobian loop (slide "Iterate", Buss 2009 §2–§6), shared by the
 * transpose, the pseudo-inverse, DLS and SDLS in their lecture variant:
 *
 *   e = t − p                           the error: per goal 3 rows (positions, metres), 6 with an orientation (radians)
 *   compute J                           the analytic Jacobian at the current pose (../../chain/jacobian.ts)
 *   Δθ = J* e                           by the method (its own file in this folder)
 *   θ ← θ + Δθ, clamped to the limits   each variable clamped to its limits after the step
 *   compute the new p                   forward kinematics
 *
 * Nothing else: no step clamp, no line search, no second try. The step is skipped (Δθ = 0) only when
 * e is exactly zero. A locked variable gets a zero column of J, so no method moves it (restricting DoF).
 */
import { beginJacobianStep, merit, type JacobianStepTrace, type JacobianWorkspace } from '../jacobianCommon';
import { resetLayerTrace, type IkProblem, type SolverOptions } from '../types';

/** A method's Δθ from ws.J and ws.e, into ws.dq. */
type LectureDelta = (ws: JacobianWorkspace, options: SolverOptions) => void;

export function lectureJacobianStep(problem: IkProblem, ws: JacobianWorkspace, options: SolverOptions, delta: LectureDelta): JacobianStepTrace {
  const sk = problem.skeleton, trace = ws.trace, dq = ws.dq;
  trace.variant = 'lecture';
  resetLayerTrace(trace.layers!);
  beginJacobianStep(problem, ws, null); // e = t − p and J at the current pose (no target clamp)
  if (ws.errorNorm === 0) dq.fill(0); // the target is met exactly: nothing to do
  else delta(ws, options); // Δθ = J* e
  for (let v = 0; v < ws.n; v++) if (!Number.isFinite(dq[v])) { dq.fill(0); break; } // (never expected: no NaN reaches the joints)
  sk.applyDelta(dq, 1, false); // θ ← θ + Δθ (a ball joint: R ← R·exp([δ]×))
  sk.clampToLimits(); // each variable clamped to its limits
  sk.forward(); // the new p
  merit(problem, ws); // the errors after the step, for the trace
  const record = trace.jacobian;
  record.stepScale = 1;
  record.newton = false;
  record.mu = 0;
  let locked = 0;
  for (let v = 0; v < ws.n; v++) locked += problem.locked[v];
  record.blockedCount = locked;
  return trace;
}
