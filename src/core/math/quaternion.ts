/**
 * Unit quaternions (x, y, z, w), as in three.js, for spherical joints: a rotation is stored without
 * gimbal lock and moved by small local angular increments q ← q ⊗ exp(δ/2).
 * All functions write into `out` at offset o and never allocate.
 */

/** q from a rotation vector r = θ·n: (sin(θ/2)·n, cos(θ/2)). */
export function quatFromRotationVector(out: Float64Array, o: number, rx: number, ry: number, rz: number): Float64Array {
  const angle = Math.sqrt(rx * rx + ry * ry + rz * rz);
  const half = 0.5 * angle;
  // sin(θ/2)/θ, with its series near 0 so that tiny increments stay exact
  const k = angle < 1e-6 ? 0.5 - (angle * angle) / 48 : Math.sin(half) / angle;
  out[o] = rx * k; out[o + 1] = ry * k; out[o + 2] = rz * k; out[o + 3] = Math.cos(half);
  return out;
}

/** The rotation vector of q (angle in [0, π], taking −q where w < 0: the shortest rotation). */
export function rotationVectorFromQuat(out: Float64Array, o: number, q: Float64Array, qo: number): Float64Array {
  let x = q[qo], y = q[qo + 1], z = q[qo + 2], w = q[qo + 3];
  if (w < 0) { x = -x; y = -y; z = -z; w = -w; }
  const s = Math.sqrt(x * x + y * y + z * z);
  // θ = 2·atan2(|v|, w) is accurate for all angles, unlike 2·acos(w)
  const angle = 2 * Math.atan2(s, w);
  const k = s < 1e-12 ? 2 / (w > 0 ? w : 1) : angle / s;
  out[o] = x * k; out[o + 1] = y * k; out[o + 2] = z * k;
  return out;
}

/** out = a ⊗ b (apply b first, then a); out may alias a or b. */
export function quatMultiply(out: Float64Array, o: number, a: Float64Array, ao: number, b: Float64Array, bo: number): Float64Array {
  const ax = a[ao], ay = a[ao + 1], az = a[ao + 2], aw = a[ao + 3];
  const bx = b[bo], by = b[bo + 1], bz = b[bo + 2], bw = b[bo + 3];
  out[o] = aw * bx + ax * bw + ay * bz - az * by;
  out[o + 1] = aw * by - ax * bz + ay * bw + az * bx;
  out[o + 2] = aw * bz + ax * by - ay * bx + az * bw;
  out[o + 3] = aw * bw - ax * bx - ay * by - az * bz;
  return out;
}

export function quatNormalize(q: Float64Array, o: number): Float64Array {
  const n = Math.hypot(q[o], q[o + 1], q[o + 2], q[o + 3]);
  if (n === 0 || !Number.isFinite(n)) { q[o] = q[o + 1] = q[o + 2] = 0; q[o + 3] = 1; return q; }
  q[o] /= n; q[o + 1] /= n; q[o + 2] /= n; q[o + 3] /= n;
  return q;
}
