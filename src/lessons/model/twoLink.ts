/**
 * Words and counts for the two-link arm (lessons 5 and 6), in one place so that every lesson, widget
 * and exercise says the same thing. No DOM.
 *
 * The elbow: with angles counter-clockwise positive (lesson 4), θ₂ < 0 bends link 2 clockwise from
 * the line of link 1, which puts the elbow on the *left* of the directed line from the shoulder to
 * the tip. Whether that is "up" depends on where the target is (to the right of the shoulder, left
 * is up; to its left, left is down), so the lessons name the two solutions by the way the arm bends,
 * which cannot flip with the target. The words are the playground's (the core's registry,
 * src/core/ik/registry.ts OPTIONS.elbow.help: "+1 for θ₂ ≥ 0 (bent counter-clockwise), −1 for θ₂ < 0
 * (bent clockwise)").
 */
import { wrapAngle } from '../../core/ik/analytic';

type ElbowKey = 'ccw' | 'cw';

/** The two solutions, as the lessons and the playground's Elbow help call them. */
export const ELBOW_WORDS: Readonly<Record<ElbowKey, string>> = {
  ccw: 'bent counter-clockwise (θ₂ ≥ 0)',
  cw: 'bent clockwise (θ₂ < 0)',
};

/** Which way a two-link pose bends: θ₂ (wrapped to (−π, π]) ≥ 0 is counter-clockwise. */
export function elbowOf(theta2: number): ElbowKey {
  return wrapAngle(theta2) >= 0 ? 'ccw' : 'cw';
}

/**
 * The side of the directed line from the shoulder (the origin) to the tip on which the elbow lies:
 * 'left' when the cross product (tip × elbow) is positive. θ₂ < 0 (bent clockwise) gives 'left'.
 */
export function elbowSide(elbow: readonly [number, number], tip: readonly [number, number]): 'left' | 'right' | 'on the line' {
  const cross = tip[0] * elbow[1] - tip[1] * elbow[0];
  const scale = Math.hypot(...tip) * Math.hypot(...elbow);
  if (Math.abs(cross) <= 1e-12 * Math.max(scale, 1e-300)) return 'on the line';
  return cross > 0 ? 'left' : 'right';
}

/**
 * How many poses (θ₁, θ₂) of the arm with links l1, l2 put its tip at distance r from the shoulder
 * (the direction of the target does not matter): 0 outside the annulus |l1 − l2| ≤ r ≤ l1 + l2, 2
 * strictly inside it, 1 on either circle (straight, or folded back), except when l1 = l2 and r = 0:
 * the inner circle is then the shoulder itself, the folded arm's tip is there whatever θ₁ is, and
 * there are infinitely many solutions. `eps` is a relative tolerance on the radii.
 */
export function twoLinkSolutionCount(l1: number, l2: number, r: number, eps = 1e-9): number {
  const inner = Math.abs(l1 - l2), outer = l1 + l2, tol = eps * outer;
  if (r > outer + tol || r < inner - tol) return 0;
  if (Math.abs(r - outer) <= tol) return 1;
  if (Math.abs(r - inner) <= tol) return inner <= tol ? Infinity : 1;
  return 2;
}
