/**
 * The extrapolation layers, CCD's `ccdExtrapolate` and FABRIK's `fabrikExtrapolate`: where an
 * iteration removed less than half of the error (a crawl), its change of the joint variables is tried
 * EXTEND times as long (within the limits), and kept only if the goals' effectors end closer.
 *
 * Both methods crawl the same way where the problem is badly conditioned: CCD is coordinate descent,
 * and each joint can only fix what the joints after it leave; FABRIK alternates two projections that
 * meet at a small angle near full stretch. Each iteration then moves a little of the way, always the
 * same way, so a longer step along the iteration's own direction (an over-relaxation) saves many of
 * them. It never makes an iteration worse: a try that is not closer is undone.
 */
import { Skeleton } from '../../chain/skeleton';
import type { IkProblem, StepTrace } from '../types';

/** How many times its own change of q an iteration tries… */
const EXTEND = 4;
/** …when it removed less than this share of the error. */
const CRAWL = 0.5;

/**
 * The layer's buffers: q at the iteration's start and after it, frames a solver may put back (joint,
 * link, effector; FABRIK's gap sweep uses them), and the skeleton the longer step is tried on.
 */
export interface Extrapolation {
  readonly qStart: Float64Array;
  readonly qPlain: Float64Array;
  readonly frames: Float64Array[];
  /** the plain iteration's error, and the try's squared error as it is summed (a typed array keeps them unboxed) */
  readonly plainError: Float64Array;
  /**
   * A second skeleton of the same chain, made at the first try: the longer step is posed on it, so that
   * a try not kept (most of them) leaves the solver's skeleton as it was, with nothing to copy back
   */
  trial: Skeleton | null;
}

export function createExtrapolation(sk: Skeleton): Extrapolation {
  return {
    qStart: new Float64Array(sk.dof), qPlain: new Float64Array(sk.dof),
    frames: [new Float64Array(16 * sk.jointCount), new Float64Array(16 * sk.jointCount), new Float64Array(16 * sk.effectorCount)],
    plainError: new Float64Array(2),
    trial: null,
  };
}

/** The skeleton's frames into `to` (joint, link, effector), and back (TypedArray.set copies: cheaper than forward kinematics). */
export function saveFrames(sk: Skeleton, to: Float64Array[]): void {
  to[0].set(sk.jointFrame); to[1].set(sk.linkFrame); to[2].set(sk.effectorFrame);
}

export function restoreFrames(sk: Skeleton, from: Float64Array[]): void {
  sk.jointFrame.set(from[0]); sk.linkFrame.set(from[1]); sk.effectorFrame.set(from[2]);
}

/**
 * After an iteration from x.qStart to the skeleton's q (frames current, trace.errorBefore and
 * errorAfter set): if it crawled, tries q₀ + EXTEND·(q − q₀) within the limits and keeps it if the
 * effectors end closer (then the skeleton has that q and its frames, trace.errorAfter is the new
 * error, trace.layers says so, and this returns true); else the iteration's result stays, frames and all.
 */
export function extrapolate(problem: IkProblem, x: Extrapolation, trace: StepTrace): boolean {
  const sk = problem.skeleton, q0 = x.qStart, q1 = sk.q;
  if (!(trace.errorAfter > 0) || !(trace.errorAfter > CRAWL * trace.errorBefore)) return false;
  const T = x.trial ?? (x.trial = new Skeleton(sk.description));
  const q = T.q;
  let moved = false;
  for (let v = 0; v < sk.dof; v++) {
    // (a variable the iteration left alone, e.g. a locked one, stays exactly as it is)
    const d = q1[v] - q0[v];
    const value = d === 0 ? q1[v] : Math.min(Math.max(q0[v] + EXTEND * d, sk.lower[v]), sk.upper[v]);
    if (value !== q1[v]) moved = true;
    q[v] = value;
  }
  if (!moved) return false;
  T.forward();
  // the try's error, as recordDistance measures it: the largest goal distance
  const E = T.effectorFrame;
  x.plainError[1] = 0;
  for (let g = 0; g < problem.goals.length; g++) {
    const t = problem.goals[g].position, b = 16 * problem.goals[g].effector;
    const dx = t[0] - E[b + 12], dy = t[1] - E[b + 13], dz = t[2] - E[b + 14];
    x.plainError[1] = Math.max(x.plainError[1], dx * dx + dy * dy + dz * dz);
  }
  const error = Math.sqrt(x.plainError[1]);
  if (!(error < trace.errorAfter)) return false; // no closer: the plain iteration stays
  x.plainError[0] = trace.errorAfter;
  trace.layers!.extrapolated = true;
  trace.layers!.plainError = trace.errorAfter;
  trace.errorAfter = error;
  sk.q.set(q);
  sk.jointFrame.set(T.jointFrame); sk.linkFrame.set(T.linkFrame); sk.effectorFrame.set(T.effectorFrame);
  return true;
}
