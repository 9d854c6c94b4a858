/**
 * Writing instance matrices (column-major 4×4, three.js layout) straight into an InstancedMesh's
 * Float32Array. None of these allocate: they run every frame for every joint.
 *
 * They place glyphs; they never compute kinematics. The frames they read are the core's
 * (Skeleton.jointFrame / linkFrame / effectorFrame).
 */

/** out[o..o+16) = a[ao..] · b[bo..] for affine 4×4 (last row 0 0 0 1). */
export function mulAffine(out: Float32Array, o: number, a: Float64Array, ao: number, b: Float64Array, bo: number): void {
  for (let c = 0; c < 4; c++) {
    const b0 = b[bo + 4 * c], b1 = b[bo + 4 * c + 1], b2 = b[bo + 4 * c + 2], b3 = c === 3 ? 1 : 0;
    out[o + 4 * c] = a[ao] * b0 + a[ao + 4] * b1 + a[ao + 8] * b2 + a[ao + 12] * b3;
    out[o + 4 * c + 1] = a[ao + 1] * b0 + a[ao + 5] * b1 + a[ao + 9] * b2 + a[ao + 13] * b3;
    out[o + 4 * c + 2] = a[ao + 2] * b0 + a[ao + 6] * b1 + a[ao + 10] * b2 + a[ao + 14] * b3;
    out[o + 4 * c + 3] = b3;
  }
}

/** A zero-scale matrix (hides one instance). */
export function hideInstance(out: Float32Array, o: number): void {
  out.fill(0, o, o + 16);
  out[o + 15] = 1;
}

/**
 * Maps the unit segment along +Y (from (0,0,0) to (0,1,0)), with unit radius, onto the segment
 * a → b with radius r (x and z scaled by r, y by |b − a|), S = [ax, ay, az, bx, by, bz, r]. A
 * degenerate segment is hidden. The numbers come in a typed array: a call that is not inlined
 * boxes each floating-point argument (a heap allocation per number).
 */
export function writeSegmentFrom(out: Float32Array, o: number, S: Float64Array): void {
  const ax = S[0], ay = S[1], az = S[2], r = S[6];
  const dx = S[3] - ax, dy = S[4] - ay, dz = S[5] - az;
  const len = Math.sqrt(dx * dx + dy * dy + dz * dz);
  if (!(len > 1e-12) || !Number.isFinite(len)) { hideInstance(out, o); return; }
  // y = the unit direction; x = normalise(h × y) with h = z, or x when y is near z; z = x × y
  const yx = dx / len, yy = dy / len, yz = dz / len;
  const near = Math.abs(yz) > 0.9;
  let xx = near ? 0 : -yy, xy = near ? -yz : yx, xz = near ? yy : 0;
  const xl = Math.sqrt(xx * xx + xy * xy + xz * xz);
  xx /= xl; xy /= xl; xz /= xl;
  const zx = xy * yz - xz * yy, zy = xz * yx - xx * yz, zz = xx * yy - xy * yx;
  out[o] = xx * r; out[o + 1] = xy * r; out[o + 2] = xz * r; out[o + 3] = 0;
  out[o + 4] = dx; out[o + 5] = dy; out[o + 6] = dz; out[o + 7] = 0;
  out[o + 8] = zx * r; out[o + 9] = zy * r; out[o + 10] = zz * r; out[o + 11] = 0;
  out[o + 12] = ax; out[o + 13] = ay; out[o + 14] = az; out[o + 15] = 1;
}

/** writeSegmentBetween's segment, as writeSegmentFrom reads it. */
const between = new Float64Array(7);

/**
 * writeSegmentFrom from the origin of frame A[ai..ai+16) to the origin of frame B[bi..bi+16) (the
 * core's world frames). Reading the points here, rather than passing six numbers, matters per frame:
 * a call that is not inlined boxes each floating-point argument (a heap allocation per number).
 */
export function writeSegmentBetween(out: Float32Array, o: number, A: Float64Array, ai: number, B: Float64Array, bi: number, r: number): void {
  const S = between;
  S[0] = A[ai + 12]; S[1] = A[ai + 13]; S[2] = A[ai + 14];
  S[3] = B[bi + 12]; S[4] = B[bi + 13]; S[5] = B[bi + 14];
  S[6] = r;
  writeSegmentFrom(out, o, S);
}

/** A uniformly scaled translation (a sphere or dot of radius r at (x, y, z)). */
export function writePoint(out: Float32Array | Float64Array, o: number, x: number, y: number, z: number, r: number): void {
  out.fill(0, o, o + 16);
  out[o] = r; out[o + 5] = r; out[o + 10] = r;
  out[o + 12] = x; out[o + 13] = y; out[o + 14] = z; out[o + 15] = 1;
}
