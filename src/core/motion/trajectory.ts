/**
 * A particle in 3D under constant acceleration: the vector form of the kinematic equations
 * (lecture 02, slide "Kinematic equations of motion", and its "Applications: particle trajectories").
 *
 * Each component moves independently, so the slide's equations hold per axis:
 *   p(t) = p0 + v0·t + ½·a·t²      // s = ut + ½at² (3), with s = p(t) − p0
 *   v(t) = v0 + a·t                // v = u + at (2)
 *
 * Units: positions in m, velocities in m/s, accelerations in m/s², times in s (world frame, z up
 * unless you pass your own gravity vector).
 *
 * Vectors: inputs are any `ArrayLike<number>` of length 3 (a `[x, y, z]` array or a Float64Array);
 * results are written into an optional `out` Float64Array and returned (gl-matrix style). `out` may
 * be one of the inputs.
 */
import { quadraticRoots } from './suvat';

/** Standard gravity, m/s². */
const STANDARD_GRAVITY = 9.81;

/** Gravity along −z (z is up), m/s². Do not modify. */
export const GRAVITY_DOWN_Z: Readonly<ArrayLike<number>> = Object.freeze([0, 0, -STANDARD_GRAVITY]);

/** Position at time t (s): p = p0 + v0·t + ½·a·t² (3), in m. */
export function positionAt(
  p0: ArrayLike<number>,
  v0: ArrayLike<number>,
  a: ArrayLike<number>,
  t: number,
  out: Float64Array = new Float64Array(3),
): Float64Array {
  const halfTT = 0.5 * t * t;
  const x = p0[0] + v0[0] * t + a[0] * halfTT;
  const y = p0[1] + v0[1] * t + a[1] * halfTT;
  const z = p0[2] + v0[2] * t + a[2] * halfTT;
  out[0] = x;
  out[1] = y;
  out[2] = z;
  return out;
}

/** Velocity at time t (s): v = v0 + a·t (2), in m/s. */
export function velocityAt(
  v0: ArrayLike<number>,
  a: ArrayLike<number>,
  t: number,
  out: Float64Array = new Float64Array(3),
): Float64Array {
  const x = v0[0] + a[0] * t;
  const y = v0[1] + a[1] * t;
  const z = v0[2] + a[2] * t;
  out[0] = x;
  out[1] = y;
  out[2] = z;
  return out;
}

/**
 * Launch velocity for a speed (m/s) and an elevation above the horizontal plane (radians), heading
 * `azimuth` radians from +x towards +y. z is up.
 */
export function launchVelocity(
  speed: number,
  elevation: number,
  azimuth = 0,
  out: Float64Array = new Float64Array(3),
): Float64Array {
  const horizontal = speed * Math.cos(elevation);
  out[0] = horizontal * Math.cos(azimuth);
  out[1] = horizontal * Math.sin(azimuth);
  out[2] = speed * Math.sin(elevation);
  return out;
}

// ---------------------------------------------------------------------------------------------
// Projectiles: acceleration = gravity g (default along −z). "Up" is −g/|g|; a height is p·up.
// ---------------------------------------------------------------------------------------------

function gravityMagnitude(g: ArrayLike<number>): number {
  const magnitude = Math.hypot(g[0], g[1], g[2]);
  if (!(magnitude > 0) || !Number.isFinite(magnitude)) {
    throw new RangeError(`gravity must be a non-zero finite vector, got [${g[0]}, ${g[1]}, ${g[2]}]`);
  }
  return magnitude;
}

/** Height of a point above the origin along up = −g/|g|, in m (its z when g is along −z). */
export function heightOf(p: ArrayLike<number>, g: ArrayLike<number> = GRAVITY_DOWN_Z): number {
  return -(p[0] * g[0] + p[1] * g[1] + p[2] * g[2]) / gravityMagnitude(g);
}

interface Apex {
  /** Time of the highest point, s (0 if the particle is launched level or downwards). */
  readonly t: number;
  /** The highest point, m. */
  readonly position: Float64Array;
  /** Its height along −g/|g|, m. */
  readonly height: number;
}

/**
 * The highest point reached for t ≥ 0. The upward speed w = v0·up drops at |g| per second
 * (v = u + at (2) with v = 0): t_apex = w/|g|, and it rises h0 + w²/(2|g|) (v² = u² + 2as (4)).
 */
export function apex(p0: ArrayLike<number>, v0: ArrayLike<number>, g: ArrayLike<number> = GRAVITY_DOWN_Z): Apex {
  const gMagnitude = gravityMagnitude(g);
  const upSpeed = -(v0[0] * g[0] + v0[1] * g[1] + v0[2] * g[2]) / gMagnitude; // m/s
  const t = Math.max(0, upSpeed / gMagnitude);
  const position = positionAt(p0, v0, g, t);
  return { t, position, height: heightOf(position, g) };
}

/**
 * Time of flight, s: when the particle comes down to `groundHeight` (a height along −g/|g|, in m;
 * default: the launch height). Solves h0 + w·t − ½|g|·t² = groundHeight (s = ut + ½at² (3) along up)
 * and takes the later root, the one on the way down. Returns null if the particle never gets there
 * (ground above the apex). Returns 0 when already there and not rising.
 */
export function timeOfFlight(p0: ArrayLike<number>, v0: ArrayLike<number>,
  g: ArrayLike<number> = GRAVITY_DOWN_Z, groundHeight: number = heightOf(p0, g)): number | null {
  const gMagnitude = gravityMagnitude(g);
  const h0 = heightOf(p0, g);
  const upSpeed = -(v0[0] * g[0] + v0[1] * g[1] + v0[2] * g[2]) / gMagnitude;
  // −½|g|·t² + w·t + (h0 − ground) = 0, times 2
  const roots = quadraticRoots(-gMagnitude, 2 * upSpeed, 2 * (h0 - groundHeight));
  if (roots.length === 0) return null;
  const last = roots[roots.length - 1];
  return last >= 0 ? last : null;
}

/** Where the particle lands on `groundHeight` (default: the launch height), in m; null if never. */
export function landingPoint(p0: ArrayLike<number>, v0: ArrayLike<number>, g: ArrayLike<number> = GRAVITY_DOWN_Z,
  groundHeight: number = heightOf(p0, g), out: Float64Array = new Float64Array(3)): Float64Array | null {
  const t = timeOfFlight(p0, v0, g, groundHeight);
  return t === null ? null : positionAt(p0, v0, g, t, out);
}

/**
 * Range, m: the horizontal distance (perpendicular to g) from the launch point to the landing
 * point on `groundHeight` (default: the launch height); null if it never lands there.
 * On level ground with g along −z this is the textbook R = v0²·sin(2θ)/|g|.
 */
export function range(p0: ArrayLike<number>, v0: ArrayLike<number>,
  g: ArrayLike<number> = GRAVITY_DOWN_Z, groundHeight: number = heightOf(p0, g)): number | null {
  const t = timeOfFlight(p0, v0, g, groundHeight);
  if (t === null) return null;
  // displacement d = v0·t + ½·g·t², minus its component along g
  const halfTT = 0.5 * t * t;
  const dx = v0[0] * t + g[0] * halfTT;
  const dy = v0[1] * t + g[1] * halfTT;
  const dz = v0[2] * t + g[2] * halfTT;
  const gg = g[0] * g[0] + g[1] * g[1] + g[2] * g[2];
  const along = (dx * g[0] + dy * g[1] + dz * g[2]) / gg;
  return Math.hypot(dx - along * g[0], dy - along * g[1], dz - along * g[2]);
}
