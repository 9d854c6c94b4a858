/**
 * The adaptive-damping layer of DLS (`adaptiveDamping`, a factor; 0: off): λ = factor·|e| instead of
 * the lecture's constant λ. This is Chan & Lawrence's error-damped pseudo-inverse ("General inverse
 * kinematics with the error damped pseudoinverse", ICRA 1988; the "chan" method of Robotics Toolbox's
 * ikine_LM): λ² grows with the squared error, so the step is strongly damped far away and becomes the
 * Gauss–Newton step J†e as the effector closes in, which converges quadratically at the end. It
 * scales with the chain by itself (|e| is a length) and needs no memory from one step to the next.
 */
import type { SolverOptions } from '../types';

/** What setDamping reads and writes of the DLS workspace. */
interface Damped {
  /** |e|, the length of this step's error vector (metres) */
  errorNorm: number;
  /** the λ of the step (metres) */
  lambdaNow: number;
  trace: { layers?: { adaptiveLambda: number } };
}

/** This step's λ (metres) into ws.lambdaNow: factor·|e| with the layer on, else the constant options.lambda. */
export function setDamping(options: SolverOptions, ws: Damped): void {
  if (options.adaptiveDamping > 0) {
    ws.lambdaNow = options.adaptiveDamping * ws.errorNorm;
    ws.trace.layers!.adaptiveLambda = ws.lambdaNow;
  } else ws.lambdaNow = options.lambda;
}
