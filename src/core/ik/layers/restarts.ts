/**
 * The restarts layer (`restarts`, a count; 0: off), run by ../solve.ts around the steps: a run that
 * does not converge is tried again from spread-out starts within the limits, keeping the best.
 */
import { JointKind } from '../../chain/skeleton';
import type { IkProblem } from '../types';

/**
 * Sets q uniformly within limits and runs FK: over a variable's whole range where both its limits are
 * finite, else over ±π (angles) or ±1 m (lengths) clamped to the one finite limit; spherical
 * components over ±1 rad.
 */
export function randomConfiguration(problem: IkProblem, random: () => number): void {
  const sk = problem.skeleton;
  for (let v = 0; v < sk.dof; v++) {
    if (problem.locked[v]) continue;
    const [lo, hi] = sampleRange(sk, v);
    sk.q[v] = lo + (hi - lo) * random();
  }
  sk.clampToLimits();
  sk.forward();
}

/** The interval randomConfiguration draws variable v from (a fresh pair: only used per restart). */
function sampleRange(sk: IkProblem['skeleton'], v: number): [number, number] {
  const spherical = sk.kind[sk.variableJoint[v]] === JointKind.Spherical;
  const span = spherical || sk.variableUnit[v] !== 0 ? 1 : Math.PI;
  if (!spherical && Number.isFinite(sk.lower[v]) && Number.isFinite(sk.upper[v])) return [sk.lower[v], sk.upper[v]];
  return [Math.max(sk.lower[v], -span), Math.min(sk.upper[v], span)];
}

/** How many uniform candidates each restart draws before keeping the one farthest from the others. */
export const RESTART_CANDIDATES = 8;

/**
 * The starts of the restarts: "best-candidate" sampling (Mitchell 1991, "Spectrally optimal sampling
 * for distribution ray tracing", SIGGRAPH: of k uniform samples keep the one farthest from those
 * already taken). Each restart draws RESTART_CANDIDATES uniform configurations (randomConfiguration)
 * and starts from the one whose nearest earlier point is farthest; the points are this solve's
 * earlier starts and the configurations its failed attempts ended in, with each variable's distance
 * measured as a fraction of its sampling range. Uniform draws clump; spread-out starts reach more of
 * the basins of a 6-DoF arm's few solutions per restart, and a start near the end of a failed attempt
 * would mostly slide back into the same local minimum (on the real arms almost all failed attempts
 * end pressed on a joint limit). Measured (DLS, 20 restarts, 600 poses per arm from random in-limit
 * configurations): mean restarts used 0.95 / 0.79 / 0.25 on puma560 / panda / ur5 against 0.96 /
 * 1.04 / 0.35 for plain uniform starts. Deterministic: only the seeded generator decides.
 */
export class RestartPoints {
  private readonly points: Float64Array;
  private readonly candidate: Float64Array;
  private readonly scale: Float64Array;
  private count = 0;

  constructor(private readonly dof: number, restarts: number) {
    this.points = new Float64Array(2 * (restarts + 1) * dof);
    this.candidate = new Float64Array(dof);
    this.scale = new Float64Array(dof);
  }

  /** Records q (a start or the end of an attempt) as a point to keep away from. */
  add(problem: IkProblem, q: Float64Array): void {
    if (this.count === 0) {
      // 1 / (the range each variable is drawn from), for the distances
      for (let v = 0; v < this.dof; v++) {
        const [lo, hi] = sampleRange(problem.skeleton, v);
        this.scale[v] = hi > lo ? 1 / (hi - lo) : 0;
      }
    }
    if (this.count * this.dof < this.points.length) this.points.set(q, this.count++ * this.dof);
  }

  /** Sets the skeleton to the next start (and runs FK). */
  next(problem: IkProblem, random: () => number): void {
    const sk = problem.skeleton;
    const { dof, points, candidate, scale } = this;
    let farthest = -1;
    for (let k = 0; k < RESTART_CANDIDATES; k++) {
      randomConfiguration(problem, random);
      let nearest = Infinity;
      for (let t = 0; t < this.count; t++) {
        let d = 0;
        for (let v = 0; v < dof; v++) {
          const x = (sk.q[v] - points[t * dof + v]) * scale[v];
          d += x * x;
        }
        if (d < nearest) nearest = d;
      }
      if (nearest > farthest) { farthest = nearest; candidate.set(sk.q); }
    }
    sk.q.set(candidate);
    sk.forward();
    this.add(problem, sk.q);
  }
}
