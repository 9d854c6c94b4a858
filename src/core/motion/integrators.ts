/**
 * "Question: what if acceleration isn't constant?" (lecture 02, after the slide "Kinematic
 * equations of motion"). Then s = ut + ½at² no longer holds: the acceleration a(t, x, v) comes from
 * forces (dynamics), and we step the motion forward in small fixed time steps dt instead.
 *
 * State: position x and velocity v, each an n-dimensional Float64Array (n = 1 for a line, 3 for
 * space). Units: x in m, v in m/s, a in m/s², t and dt in s.
 *
 * Three fixed-step integrators of x' = v, v' = a(t, x, v):
 *   explicit Euler          x ← x + dt·v,      v ← v + dt·a(t, x, v)      global error O(dt)
 *   semi-implicit Euler     v ← v + dt·a(t, x, v), then x ← x + dt·v(new)   O(dt), symplectic
 *   classical Runge–Kutta   four slopes per step (RK4)                      O(dt⁴)
 *
 * Each step updates x and v in place using buffers from a workspace made once per dimension, so a
 * step allocates nothing (the acceleration function writes into `out` for the same reason).
 * No DOM and no three.js here.
 */

/** Acceleration a(t, x, v), m/s², written into `out` (length n). Must not keep x, v or out. */
type AccelerationFn = (t: number, x: Float64Array, v: Float64Array, out: Float64Array) => void;

export type IntegrationMethod = 'euler' | 'semi-implicit-euler' | 'rk4';

export const INTEGRATION_METHODS: readonly IntegrationMethod[] = ['euler', 'semi-implicit-euler', 'rk4'];

/** Scratch buffers for one state dimension n; make one with `createIntegratorWorkspace(n)`. */
interface IntegratorWorkspace {
  readonly n: number;
  /** RK4 slopes: kx = dx/dt (a velocity), kv = dv/dt (an acceleration). Euler uses k1v only. */
  readonly k1x: Float64Array;
  readonly k1v: Float64Array;
  readonly k2x: Float64Array;
  readonly k2v: Float64Array;
  readonly k3x: Float64Array;
  readonly k3v: Float64Array;
  readonly k4x: Float64Array;
  readonly k4v: Float64Array;
  /** The trial state at which RK4 evaluates a slope. */
  readonly xTrial: Float64Array;
  readonly vTrial: Float64Array;
}

export function createIntegratorWorkspace(n: number): IntegratorWorkspace {
  if (!Number.isInteger(n) || n < 1) throw new RangeError(`dimension must be a positive integer, got ${n}`);
  const buffer = () => new Float64Array(n);
  return {
    n,
    k1x: buffer(), k1v: buffer(), k2x: buffer(), k2v: buffer(),
    k3x: buffer(), k3v: buffer(), k4x: buffer(), k4v: buffer(),
    xTrial: buffer(), vTrial: buffer(),
  };
}

/** One step of any method: advances x and v (in place) from time t to t + dt. */
type StepFn = (
  accel: AccelerationFn,
  t: number,
  x: Float64Array,
  v: Float64Array,
  dt: number,
  workspace: IntegratorWorkspace,
) => void;

/**
 * Explicit (forward) Euler: both updates use the state at the start of the step.
 *   x(t + dt) = x + dt·v
 *   v(t + dt) = v + dt·a(t, x, v)
 * On a spring it adds energy every step (the factor 1 + ω²dt²), so the oscillation grows.
 */
const eulerStep: StepFn = (accel, t, x, v, dt, ws) => {
  const a = ws.k1v;
  accel(t, x, v, a);
  for (let i = 0; i < ws.n; i++) {
    x[i] += dt * v[i]; // old v
    v[i] += dt * a[i];
  }
};

/**
 * Semi-implicit (symplectic) Euler: the velocity first, then the position with the *new* velocity.
 *   v(t + dt) = v + dt·a(t, x, v)
 *   x(t + dt) = x + dt·v(t + dt)
 * Still first order, but it conserves a nearby energy, so a spring's energy stays bounded.
 */
const semiImplicitEulerStep: StepFn = (accel, t, x, v, dt, ws) => {
  const a = ws.k1v;
  accel(t, x, v, a);
  for (let i = 0; i < ws.n; i++) {
    v[i] += dt * a[i];
    x[i] += dt * v[i]; // new v
  }
};

/**
 * Classical fourth-order Runge–Kutta on the first-order system y = (x, v), y' = (v, a(t, x, v)):
 *   k1 = f(t,        y)
 *   k2 = f(t + dt/2, y + dt/2·k1)
 *   k3 = f(t + dt/2, y + dt/2·k2)
 *   k4 = f(t + dt,   y + dt·k3)
 *   y(t + dt) = y + dt/6·(k1 + 2k2 + 2k3 + k4)
 * where the x-part of each slope is a velocity and the v-part an acceleration.
 */
export const rk4Step: StepFn = (accel, t, x, v, dt, ws) => {
  const { n, k1x, k1v, k2x, k2v, k3x, k3v, k4x, k4v, xTrial, vTrial } = ws;
  const half = 0.5 * dt;

  // k1 at the start of the step
  for (let i = 0; i < n; i++) k1x[i] = v[i];
  accel(t, x, v, k1v);

  // k2 at the midpoint, reached with k1
  for (let i = 0; i < n; i++) {
    xTrial[i] = x[i] + half * k1x[i];
    vTrial[i] = v[i] + half * k1v[i];
    k2x[i] = vTrial[i];
  }
  accel(t + half, xTrial, vTrial, k2v);

  // k3 at the midpoint, reached with k2
  for (let i = 0; i < n; i++) {
    xTrial[i] = x[i] + half * k2x[i];
    vTrial[i] = v[i] + half * k2v[i];
    k3x[i] = vTrial[i];
  }
  accel(t + half, xTrial, vTrial, k3v);

  // k4 at the end of the step, reached with k3
  for (let i = 0; i < n; i++) {
    xTrial[i] = x[i] + dt * k3x[i];
    vTrial[i] = v[i] + dt * k3v[i];
    k4x[i] = vTrial[i];
  }
  accel(t + dt, xTrial, vTrial, k4v);

  // weighted average of the four slopes
  const sixth = dt / 6;
  for (let i = 0; i < n; i++) {
    x[i] += sixth * (k1x[i] + 2 * k2x[i] + 2 * k3x[i] + k4x[i]);
    v[i] += sixth * (k1v[i] + 2 * k2v[i] + 2 * k3v[i] + k4v[i]);
  }
};

const STEP_FUNCTIONS: Readonly<Record<IntegrationMethod, StepFn>> = {
  euler: eulerStep,
  'semi-implicit-euler': semiImplicitEulerStep,
  rk4: rk4Step,
};

/**
 * Samples of an integration, one per step plus the start (steps + 1 of them). Sample i is at time
 * t[i] = t0 + i·dt; its position is x[i·n … i·n + n) (m) and its velocity v[i·n … i·n + n) (m/s).
 */
interface IntegrationSamples {
  readonly method: IntegrationMethod;
  /** Dimension of the state. */
  readonly n: number;
  readonly dt: number;
  readonly steps: number;
  readonly t: Float64Array;
  readonly x: Float64Array;
  readonly v: Float64Array;
}

/** A 1D value (a number) or an n-dimensional one, as a fresh Float64Array. */
function toState(value: number | ArrayLike<number>, name: string): Float64Array {
  const state = typeof value === 'number' ? Float64Array.of(value) : Float64Array.from(value);
  if (state.length === 0) throw new RangeError(`${name} must have at least one component`);
  if (!state.every(Number.isFinite)) throw new RangeError(`${name} must be finite, got [${Array.from(state).join(', ')}]`);
  return state;
}

/**
 * Integrates x' = v, v' = accel(t, x, v) from (x0, v0) at time t0 for `steps` fixed steps of dt
 * seconds with the chosen method. x0 and v0 are numbers (1D) or arrays of the same length n.
 * Allocates the samples and one workspace up front; the steps themselves allocate nothing.
 */
export function integrate(
  method: IntegrationMethod,
  accel: AccelerationFn,
  x0: number | ArrayLike<number>,
  v0: number | ArrayLike<number>,
  dt: number,
  steps: number,
  t0 = 0,
): IntegrationSamples {
  const step = STEP_FUNCTIONS[method];
  if (step === undefined) throw new RangeError(`unknown integration method '${String(method)}' (expected ${INTEGRATION_METHODS.join(', ')})`);
  if (!(dt > 0) || !Number.isFinite(dt)) throw new RangeError(`dt must be a positive finite time step in s, got ${dt}`);
  if (!Number.isInteger(steps) || steps < 0) throw new RangeError(`steps must be a non-negative integer, got ${steps}`);
  if (!Number.isFinite(t0)) throw new RangeError(`t0 must be finite, got ${t0}`);
  const x = toState(x0, 'x0');
  const v = toState(v0, 'v0');
  const n = x.length;
  if (v.length !== n) throw new RangeError(`x0 and v0 must have the same length, got ${n} and ${v.length}`);

  const ws = createIntegratorWorkspace(n);
  const times = new Float64Array(steps + 1);
  const xs = new Float64Array((steps + 1) * n);
  const vs = new Float64Array((steps + 1) * n);
  times[0] = t0;
  xs.set(x, 0);
  vs.set(v, 0);
  for (let i = 1; i <= steps; i++) {
    const t = t0 + (i - 1) * dt; // from the step count, so rounding does not accumulate in t
    step(accel, t, x, v, dt, ws);
    times[i] = t0 + i * dt;
    xs.set(x, i * n);
    vs.set(v, i * n);
  }
  return { method, n, dt, steps, t: times, x: xs, v: vs };
}

// ---------------------------------------------------------------------------------------------
// Example accelerations with known exact solutions, to measure the integrators against
// ---------------------------------------------------------------------------------------------

/** An acceleration together with its exact solution, for checking the integrators. */
export interface ExampleMotion {
  readonly name: string;
  /** The acceleration law, for display, e.g. 'a = −k·x'. */
  readonly law: string;
  readonly accel: AccelerationFn;
  /**
   * The exact state at time t (s after the start) from x(0) = x0, v(0) = v0 (length n each),
   * written into outX (m) and outV (m/s).
   */
  exact(t: number, x0: ArrayLike<number>, v0: ArrayLike<number>, outX: Float64Array, outV: Float64Array): void;
}

/** A number applies to every component (use it in 1D); an array gives one value per component. */
type PerComponent = number | ArrayLike<number>;

function component(value: PerComponent, i: number, n: number): number {
  if (typeof value === 'number') return value;
  if (value.length !== n) throw new RangeError(`expected ${n} components, got ${value.length}`);
  return value[i];
}

/** Constant acceleration a (m/s²): the slide's s = ut + ½at², v = u + at, per component. */
export function constantAccelerationMotion(a: PerComponent): ExampleMotion {
  return {
    name: 'constant acceleration',
    law: 'a = constant',
    accel: (_t, x, _v, out) => {
      for (let i = 0; i < x.length; i++) out[i] = component(a, i, x.length);
    },
    exact: (t, x0, v0, outX, outV) => {
      for (let i = 0; i < outX.length; i++) {
        const ai = component(a, i, outX.length);
        outX[i] = x0[i] + v0[i] * t + 0.5 * ai * t * t; // (3)
        outV[i] = v0[i] + ai * t; // (2)
      }
    },
  };
}

/**
 * A unit mass on a spring of stiffness k (N/m per kg, i.e. 1/s²): a = −k·x, ω = √k (rad/s).
 * Exact: x = x0·cos ωt + (v0/ω)·sin ωt,  v = −x0·ω·sin ωt + v0·cos ωt.
 */
export function springMotion(k: number): ExampleMotion {
  if (!(k > 0) || !Number.isFinite(k)) throw new RangeError(`spring stiffness k must be positive, got ${k}`);
  const omega = Math.sqrt(k);
  return {
    name: 'spring',
    law: 'a = −k·x',
    accel: (_t, x, _v, out) => {
      for (let i = 0; i < x.length; i++) out[i] = -k * x[i];
    },
    exact: (t, x0, v0, outX, outV) => {
      const c = Math.cos(omega * t), s = Math.sin(omega * t);
      for (let i = 0; i < outX.length; i++) {
        outX[i] = x0[i] * c + (v0[i] / omega) * s;
        outV[i] = -x0[i] * omega * s + v0[i] * c;
      }
    },
  };
}

/**
 * Energy per unit mass of the spring, J/kg: E = ½|v|² + ½k|x|². Constant for the exact motion.
 */
export function springEnergy(k: number, x: ArrayLike<number>, v: ArrayLike<number>): number {
  let energy = 0;
  for (let i = 0; i < x.length; i++) energy += 0.5 * v[i] * v[i] + 0.5 * k * x[i] * x[i];
  return energy;
}

/**
 * Gravity g (m/s²) with linear drag c (1/s): a = g − c·v. The velocity relaxes to the terminal
 * velocity g/c:
 *   v = g/c + (v0 − g/c)·e^(−ct)
 *   x = x0 + (g/c)·t + (v0 − g/c)·(1 − e^(−ct))/c
 * (1 − e^(−ct) is computed as −expm1(−ct), accurate for small ct.) With c = 0 this is constant
 * acceleration.
 */
export function linearDragMotion(g: PerComponent, c: number): ExampleMotion {
  if (!(c >= 0) || !Number.isFinite(c)) throw new RangeError(`drag coefficient c must be ≥ 0, got ${c}`);
  if (c === 0) return { ...constantAccelerationMotion(g), name: 'linear drag', law: 'a = g − c·v' };
  return {
    name: 'linear drag',
    law: 'a = g − c·v',
    accel: (_t, x, v, out) => {
      for (let i = 0; i < x.length; i++) out[i] = component(g, i, x.length) - c * v[i];
    },
    exact: (t, x0, v0, outX, outV) => {
      const decay = Math.exp(-c * t);
      const approach = -Math.expm1(-c * t) / c; // ∫0..t e^(−cτ) dτ = (1 − e^(−ct))/c
      for (let i = 0; i < outX.length; i++) {
        const terminal = component(g, i, outX.length) / c;
        outV[i] = terminal + (v0[i] - terminal) * decay;
        outX[i] = x0[i] + terminal * t + (v0[i] - terminal) * approach;
      }
    },
  };
}

// ---------------------------------------------------------------------------------------------
// Error against the exact solution
// ---------------------------------------------------------------------------------------------

/** How far an integration drifts from the exact solution, sample by sample. */
interface ErrorSeries {
  readonly method: IntegrationMethod;
  readonly dt: number;
  /** Sample times, s. */
  readonly t: Float64Array;
  /** |x_numerical − x_exact| at each sample, m. */
  readonly positionError: Float64Array;
  /** |v_numerical − v_exact| at each sample, m/s. */
  readonly velocityError: Float64Array;
  /** The largest position error over the run, m. */
  readonly maxPositionError: number;
  /** The position error at the last sample, m. */
  readonly finalPositionError: number;
}

/** Integrates `motion` from t = 0 with `method` and measures the error at every sample. */
export function integrationError(method: IntegrationMethod, motion: ExampleMotion, x0: number | ArrayLike<number>,
  v0: number | ArrayLike<number>, dt: number, steps: number): ErrorSeries {
  const samples = integrate(method, motion.accel, x0, v0, dt, steps);
  const { n } = samples;
  const start = samples.x.subarray(0, n);
  const startV = samples.v.subarray(0, n);
  const exactX = new Float64Array(n);
  const exactV = new Float64Array(n);
  const positionError = new Float64Array(steps + 1);
  const velocityError = new Float64Array(steps + 1);
  let maxPositionError = 0;
  for (let i = 0; i <= steps; i++) {
    motion.exact(samples.t[i], start, startV, exactX, exactV);
    let ex = 0, ev = 0;
    for (let j = 0; j < n; j++) {
      ex += (samples.x[i * n + j] - exactX[j]) ** 2;
      ev += (samples.v[i * n + j] - exactV[j]) ** 2;
    }
    positionError[i] = Math.sqrt(ex);
    velocityError[i] = Math.sqrt(ev);
    maxPositionError = Math.max(maxPositionError, positionError[i]);
  }
  return {
    method,
    dt,
    t: samples.t,
    positionError,
    velocityError,
    maxPositionError,
    finalPositionError: positionError[steps],
  };
}

/** The error of every method on the same motion, start and step: for a lesson's comparison plot. */
export function compareIntegrators(
  motion: ExampleMotion,
  x0: number | ArrayLike<number>,
  v0: number | ArrayLike<number>,
  dt: number,
  steps: number,
): Record<IntegrationMethod, ErrorSeries> {
  return {
    euler: integrationError('euler', motion, x0, v0, dt, steps),
    'semi-implicit-euler': integrationError('semi-implicit-euler', motion, x0, v0, dt, steps),
    rk4: integrationError('rk4', motion, x0, v0, dt, steps),
  };
}

/**
 * Measured order of global accuracy p (error ∝ dt^p): integrates over `duration` seconds with
 * `steps` steps and again with twice as many (dt halved), and returns
 *   p = log2(maxError(dt) / maxError(dt/2))
 * using the largest position error over the run (the error at one instant can pass through zero).
 * Expect ≈ 1 for the Euler methods and ≈ 4 for RK4 while dt is small but the error is still well
 * above rounding (≈ 1e-13).
 */
export function measureOrder(method: IntegrationMethod, motion: ExampleMotion, x0: number | ArrayLike<number>,
  v0: number | ArrayLike<number>, duration: number, steps: number): number {
  const coarse = integrationError(method, motion, x0, v0, duration / steps, steps).maxPositionError;
  const fine = integrationError(method, motion, x0, v0, duration / (2 * steps), 2 * steps).maxPositionError;
  return Math.log2(coarse / fine);
}
