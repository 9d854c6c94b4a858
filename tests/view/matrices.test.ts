/**
 * view/matrices.ts: the segment glyph's instance matrix. writeSegmentBetween (bones, between two
 * frames' origins) and writeSegmentFrom (arrows, from a point array) are one construction.
 */
import { describe, expect, it } from 'vitest';
import { writeSegmentBetween, writeSegmentFrom } from '../../src/view/matrices';

/** A column-major 4×4 applied to the point (x, y, z). */
function apply(m: Float32Array, x: number, y: number, z: number): number[] {
  return [0, 1, 2].map((r) => m[r] * x + m[4 + r] * y + m[8 + r] * z + m[12 + r]);
}

/** Two frames (column-major 4×4, identity rotation) with their origins at a and b. */
function framesAt(a: number[], b: number[]): Float64Array {
  const F = new Float64Array(32);
  for (const [o, p] of [[0, a], [16, b]] as const) {
    F[o] = 1; F[o + 5] = 1; F[o + 10] = 1; F[o + 15] = 1;
    F[o + 12] = p[0]; F[o + 13] = p[1]; F[o + 14] = p[2];
  }
  return F;
}

const SEGMENTS: [number[], number[], number][] = [
  [[0, 0, 0], [1, 0, 0], 0.1],
  [[0.5, -1, 2], [0.5, 3, 2], 0.05],
  [[1, 2, 3], [1.1, 2.05, 7], 0.2], // nearly along z: the other helper axis
  [[-1, 0.3, 0.2], [0.4, -0.9, -1.3], 0.02],
];

describe('segment matrices', () => {
  it('map the unit +Y segment onto a → b, with x and z of length r, perpendicular to it and to each other', () => {
    for (const [a, b, r] of SEGMENTS) {
      const m = new Float32Array(16);
      writeSegmentFrom(m, 0, Float64Array.from([...a, ...b, r]));
      apply(m, 0, 0, 0).forEach((v, k) => expect(v).toBeCloseTo(a[k], 5));
      apply(m, 0, 1, 0).forEach((v, k) => expect(v).toBeCloseTo(b[k], 5));
      const col = (c: number) => [m[4 * c], m[4 * c + 1], m[4 * c + 2]];
      const dot = (u: number[], v: number[]) => u[0] * v[0] + u[1] * v[1] + u[2] * v[2];
      expect(Math.sqrt(dot(col(0), col(0)))).toBeCloseTo(r, 6);
      expect(Math.sqrt(dot(col(2), col(2)))).toBeCloseTo(r, 6);
      expect(dot(col(0), col(1))).toBeCloseTo(0, 6);
      expect(dot(col(2), col(1))).toBeCloseTo(0, 6);
      expect(dot(col(0), col(2))).toBeCloseTo(0, 6);
      expect([m[3], m[7], m[11], m[15]]).toEqual([0, 0, 0, 1]);
    }
  });

  it('between two frames writes the same matrix as from their origins', () => {
    for (const [a, b, r] of SEGMENTS) {
      const between = new Float32Array(32).fill(7), from = new Float32Array(32).fill(7);
      writeSegmentBetween(between, 16, framesAt(a, b), 0, framesAt(a, b), 16, r);
      writeSegmentFrom(from, 16, Float64Array.from([...a, ...b, r]));
      expect(Array.from(between)).toEqual(Array.from(from));
      expect(between.subarray(0, 16).every((v) => v === 7)).toBe(true);
    }
  });

  it('hides a degenerate segment (zero scale)', () => {
    const m = new Float32Array(16).fill(3);
    writeSegmentBetween(m, 0, framesAt([1, 2, 3], [1, 2, 3]), 0, framesAt([1, 2, 3], [1, 2, 3]), 16, 0.1);
    expect(Array.from(m)).toEqual([0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 1]);
  });
});
