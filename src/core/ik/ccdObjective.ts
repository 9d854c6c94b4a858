/**
 * The error of one hinge update of the enhanced CCD as a function of its turn (../ccd.ts; the look-ahead
 * layer fills the look-ahead's coefficients, ./layers/ccdLookahead.ts), and the screw rule built on it.
 */
import type { CcdScratch } from './ccdWorkspace';

// The error of one hinge update as a function of its turn x (radians), up to a constant:
//   plain (and screw): e(x) = −2(C cos x + S sin x) + W h²x² − 2hAx   (h the screw pitch, else 0)
//   look-ahead:        e(x) = A₁ cos x + A₂ sin x − 2·√(B(x)² + D(x)²),
//                      B(x) = B₀ + B₁ cos x + B₂ sin x, D(x) = D₀ + D₁ cos x + D₂ sin x
// The coefficients live in the update record (CcdScratch.objective), so that evaluating e allocates nothing.

/** The coefficients, by name: sc.objective[K.C] etc. (a typed array keeps the numbers unboxed). */
export const K = { C: 0, S: 1, W: 2, A: 3, h: 4, A1: 5, A2: 6, B0: 7, B1: 8, B2: 9, D0: 10, D1: 11, D2: 12 } as const;


/** sc.error ← e(x) at x = sc.x: the error of the update being chosen (up to a constant). */
export function turnError(sc: CcdScratch): void {
  const x = sc.x;
  const o = sc.objective, c = Math.cos(x), s = Math.sin(x);
  if (!sc.lookahead) { sc.error = -2 * (o[K.C] * c + o[K.S] * s) + o[K.W] * o[K.h] * o[K.h] * x * x - 2 * o[K.h] * o[K.A] * x; return; }
  const B = o[K.B0] + o[K.B1] * c + o[K.B2] * s, D = o[K.D0] + o[K.D1] * c + o[K.D2] * s;
  sc.error = o[K.A1] * c + o[K.A2] * s - 2 * Math.sqrt(B * B + D * D);
}

/**
 * Screw: the error with the coupled slide pitch·x along the axis is minimised by a few Newton steps
 * from the revolute answer (each kept only if it lowers the error).
 */
/** From θ = sc.x; the result in sc.screw. */
export function refineScrew(sc: CcdScratch): void {
  const C = sc.objective[K.C], Sn = sc.objective[K.S], W = sc.objective[K.W], A = sc.objective[K.A], h = sc.objective[K.h];
  let x = sc.x;
  for (let it = 0; it < 4; it++) {
    const g = 2 * (C * Math.sin(x) - Sn * Math.cos(x)) + 2 * W * h * h * x - 2 * h * A;
    const H = 2 * (C * Math.cos(x) + Sn * Math.sin(x)) + 2 * W * h * h;
    if (!(H > 0)) break;
    const next = x - g / H;
    sc.x = next; turnError(sc);
    const en = sc.error;
    sc.x = x; turnError(sc);
    if (!(en < sc.error)) break;
    x = next;
  }
  sc.screw = Number.isFinite(x) ? x : 0;
}
