/**
 * Rigid transforms as 4×4 matrices stored column-major in a Float64Array, the same layout as
 * three.js `Matrix4.elements`: element (row r, column c) is at index c*4 + r. Many transforms live
 * side by side in one array, so every function takes an offset (a multiple of 16).
 *
 * Functions write into `out` and return it (gl-matrix style) and never allocate.
 */

/** Writes the identity at out[o..o+16). */
export function setIdentity(out: Float64Array, o = 0): Float64Array {
  out.fill(0, o, o + 16);
  out[o] = out[o + 5] = out[o + 10] = out[o + 15] = 1;
  return out;
}

/**
 * Rotation R = Rz(yaw)·Ry(pitch)·Rx(roll) (URDF rpy: fixed-axis roll about x, then pitch about y,
 * then yaw about z), written into out with element (row r, column c) at o + r·rowStride + c·colStride:
 * strides (3, 1) give a row-major 3×3, (1, 4) the rotation part of a column-major 4×4 transform.
 */
function setRpyRotation(
  out: Float64Array, o: number, rowStride: number, colStride: number,
  roll: number, pitch: number, yaw: number,
): Float64Array {
  const cr = Math.cos(roll), sr = Math.sin(roll);
  const cp = Math.cos(pitch), sp = Math.sin(pitch);
  const cy = Math.cos(yaw), sy = Math.sin(yaw);
  const r0 = o, r1 = o + rowStride, r2 = o + 2 * rowStride, c1 = colStride, c2 = 2 * colStride;
  // Rz·Ry·Rx, written out row by row
  out[r0] = cy * cp; out[r0 + c1] = cy * sp * sr - sy * cr; out[r0 + c2] = cy * sp * cr + sy * sr;
  out[r1] = sy * cp; out[r1 + c1] = sy * sp * sr + cy * cr; out[r1 + c2] = sy * sp * cr - cy * sr;
  out[r2] = -sp; out[r2 + c1] = cp * sr; out[r2 + c2] = cp * cr;
  return out;
}

/** R = Rz(yaw)·Ry(pitch)·Rx(roll) of the angles rpy[ro..ro+3) (roll, pitch, yaw), row-major 3×3 into out[o..o+9). */
export function rotationFromRpy(rpy: ArrayLike<number>, ro: number, out: Float64Array, o: number): Float64Array {
  return setRpyRotation(out, o, 3, 1, rpy[ro], rpy[ro + 1], rpy[ro + 2]);
}

/**
 * The inverse of setRpyRotation (same strides): roll, pitch, yaw of R into out[oo..oo+3), from
 * r20 = −sin(pitch), r21/r22 = tan(roll), r10/r00 = tan(yaw). Pitch is clamped to ±π/2 (gimbal lock
 * at its ends, where roll and yaw share one angle).
 */
export function rpyFromRotation(
  R: ArrayLike<number>, o: number, rowStride: number, colStride: number, out: Float64Array, oo: number,
): Float64Array {
  const r1 = o + rowStride, r2 = o + 2 * rowStride;
  out[oo] = Math.atan2(R[r2 + colStride], R[r2 + 2 * colStride]);
  out[oo + 1] = -Math.asin(Math.max(-1, Math.min(1, R[r2])));
  out[oo + 2] = Math.atan2(R[r1], R[o]);
  return out;
}

/**
 * Transform from a URDF origin: translation xyz, rotation R = Rz(yaw)·Ry(pitch)·Rx(roll).
 * (URDF specification, <origin rpy="roll pitch yaw">: fixed-axis roll about x, then pitch about y, then yaw about z.)
 */
export function setFromOrigin(
  out: Float64Array,
  o: number,
  xyz: ArrayLike<number>,
  rpy: ArrayLike<number>,
): Float64Array {
  setRpyRotation(out, o, 1, 4, rpy[0], rpy[1], rpy[2]);
  out[o + 3] = 0; out[o + 7] = 0; out[o + 11] = 0;
  out[o + 12] = xyz[0]; out[o + 13] = xyz[1]; out[o + 14] = xyz[2]; out[o + 15] = 1;
  return out;
}

/**
 * out = a · b for rigid transforms (the last row is taken to be 0 0 0 1).
 * `out` may alias `a` or `b` only if the offsets are equal (the inputs are read before writing).
 */
export function multiplyRigid(out: Float64Array, oo: number, a: Float64Array, ao: number, b: Float64Array, bo: number): Float64Array {
  const a00 = a[ao], a10 = a[ao + 1], a20 = a[ao + 2];
  const a01 = a[ao + 4], a11 = a[ao + 5], a21 = a[ao + 6];
  const a02 = a[ao + 8], a12 = a[ao + 9], a22 = a[ao + 10];
  const a03 = a[ao + 12], a13 = a[ao + 13], a23 = a[ao + 14];
  const b00 = b[bo], b10 = b[bo + 1], b20 = b[bo + 2];
  const b01 = b[bo + 4], b11 = b[bo + 5], b21 = b[bo + 6];
  const b02 = b[bo + 8], b12 = b[bo + 9], b22 = b[bo + 10];
  const b03 = b[bo + 12], b13 = b[bo + 13], b23 = b[bo + 14];
  out[oo] = a00 * b00 + a01 * b10 + a02 * b20;
  out[oo + 1] = a10 * b00 + a11 * b10 + a12 * b20;
  out[oo + 2] = a20 * b00 + a21 * b10 + a22 * b20;
  out[oo + 3] = 0;
  out[oo + 4] = a00 * b01 + a01 * b11 + a02 * b21;
  out[oo + 5] = a10 * b01 + a11 * b11 + a12 * b21;
  out[oo + 6] = a20 * b01 + a21 * b11 + a22 * b21;
  out[oo + 7] = 0;
  out[oo + 8] = a00 * b02 + a01 * b12 + a02 * b22;
  out[oo + 9] = a10 * b02 + a11 * b12 + a12 * b22;
  out[oo + 10] = a20 * b02 + a21 * b12 + a22 * b22;
  out[oo + 11] = 0;
  out[oo + 12] = a00 * b03 + a01 * b13 + a02 * b23 + a03;
  out[oo + 13] = a10 * b03 + a11 * b13 + a12 * b23 + a13;
  out[oo + 14] = a20 * b03 + a21 * b13 + a22 * b23 + a23;
  out[oo + 15] = 1;
  return out;
}

/**
 * Rotation by `angle` (rad) about the unit axis (x, y, z), then a translation t·(x, y, z) along
 * the same axis: the motion of a revolute (t = 0), cylindrical or screw joint.
 * Rodrigues' formula: R = I + sinθ [a]× + (1 − cosθ) [a]×².
 */
export function setAxisMotion(
  out: Float64Array, o: number,
  x: number, y: number, z: number,
  angle: number, slide: number,
): Float64Array {
  const c = Math.cos(angle), s = Math.sin(angle), k = 1 - c;
  out[o] = c + x * x * k; out[o + 1] = y * x * k + z * s; out[o + 2] = z * x * k - y * s; out[o + 3] = 0;
  out[o + 4] = x * y * k - z * s; out[o + 5] = c + y * y * k; out[o + 6] = z * y * k + x * s; out[o + 7] = 0;
  out[o + 8] = x * z * k + y * s; out[o + 9] = y * z * k - x * s; out[o + 10] = c + z * z * k; out[o + 11] = 0;
  out[o + 12] = x * slide; out[o + 13] = y * slide; out[o + 14] = z * slide; out[o + 15] = 1;
  return out;
}

/**
 * Rotation given by a rotation vector r = θ·n (axis n, angle θ = |r|), no translation:
 * the exponential map used for spherical joints' variables.
 */
export function setRotationVector(out: Float64Array, o: number, rx: number, ry: number, rz: number): Float64Array {
  const angle = Math.sqrt(rx * rx + ry * ry + rz * rz);
  if (angle < 1e-300) return setIdentity(out, o);
  return setAxisMotion(out, o, rx / angle, ry / angle, rz / angle, angle, 0);
}

/** Copies the rotation part (3×3, row-major) of the transform at offset o into a plain array. */
export function rotationRows(m: ArrayLike<number>, o: number): number[][] {
  return [
    [m[o], m[o + 4], m[o + 8]],
    [m[o + 1], m[o + 5], m[o + 9]],
    [m[o + 2], m[o + 6], m[o + 10]],
  ];
}
