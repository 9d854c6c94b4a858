/**
 * Targets out of reach: Newton steps, shared by the four Jacobian methods (./jacobianTranspose.ts,
 * ./pseudoInverse.ts, ./dls.ts, ./sdls.ts).
 *
 * ## Why the lecture's methods stall there
 *
 * All four methods of the lecture ("Inverting the Jacobian": transpose, pseudo-inverse, DLS, and
 * SDLS after it) minimise the merit Φ = ½|e|², e = t − p, using only the linear model e ≈ J Δθ:
 * the pseudo-inverse and DLS are Gauss–Newton steps (Gauss–Newton's Hessian JᵀJ, damped or cut off),
 * SDLS is the pseudo-inverse with each term clamped, and the transpose is gradient descent on the same
 * model. The true Hessian of Φ is
 *
 *   H = JᵀJ − Σ_r e_r ∂²p_r/∂θ²,
 *
 * and JᵀJ is a good stand-in only where the residual e (nearly) vanishes at the solution (Nocedal &
 * Wright, "Numerical Optimization", 2nd ed., §10.3, "large-residual problems"; Dennis & Schnabel,
 * "Numerical Methods for Unconstrained Optimization and Nonlinear Equations", 1983, §10.2: with a
 * large residual Gauss–Newton converges slowly or not at all). A target farther from the root than
 * the chain's reach bound is exactly that case: |e| can never fall below |t − o_root| − L. At the
 * stretched pose JᵀJ has rank 2 at most (the effector can only move across the chain), while the
 * dropped term, d·(length beyond the later joint) for each pair of joints (d the distance left), is
 * what holds every joint straight. Without it the methods straighten the chain slowly and unevenly
 * (measured before this file, 100 iterations from the straight start, bench/results: within 1e-3 m
 * of stretched on planar10 the transpose 16 %, the pseudo-inverse 18 %, SDLS 82 %, Gauss–Newton DLS
 * 100 %; on snake100 1 %, 0 %, 3 % and 33 %), and the pseudo-inverse's cut-off stops it bent.
 *
 * ## The step
 *
 * So for one position goal beyond the reach bound (no obstacles, no spherical joint on its path:
 * beyondReach), every method takes the regularized Newton step
 *
 *   (H + μI) Δθ = Jᵀe,   μ = ‖Jᵀe‖ / maxStep
 *
 * (Li, Fukushima, Qi & Yamashita, "Regularized Newton methods for convex minimization problems with
 * singular solutions", Comput. Optim. Appl. 28, 2004: μ proportional to the gradient's norm gives
 * superlinear convergence while μ → 0; with H ⪰ 0 it also bounds |Δθ| ≤ ‖Jᵀe‖/μ = maxStep, a trust
 * region of the clamp's size). H is solved in O(n) (newtonDirection). Where H + μI is not positive
 * definite (far from stretched H has negative curvature: the straight start is a saddle), or where
 * the step would be longer than maxStep, μ is raised, ×4 at a time, until it is positive definite
 * and the step within that trust region (newtonStep; the shift of modified Newton methods). A
 * rejected step is retried as a Newton step with μ raised further (×2, ×4, …, as Levenberg–Marquardt
 * raises its damping: retryNewton). The method's own step is taken out of reach only where no shift
 * helps (H of zero scale: nothing moves the effector). Reachable targets never get here, so there
 * every method's step is its own, unchanged (bit for bit: the same iterations and final q on all the
 * benchmark's reachable targets).
 *
 * Measured (the benchmark's unreachable targets, straight start, 100 iterations, within 1e-3 m of
 * the closest reachable distance): every method stretches 100 % on planar3, planar10, spatial7 and
 * snake100, and 93 % on snake1000 (100 % with 200 iterations; the seven left slide slowly along a
 * shallow valley, the second joint turned past the vertical). The first version took the method's
 * own step wherever H + μI was not positive definite; those Gauss–Newton steps bent the chain into
 * hairpins (two neighbouring joints at ±π about crossed axes, a local minimum 2× that link's length
 * short) on 1–6 % of snake100's targets. Without the trust region, 86 % on snake1000: the first step
 * coiled the straight chain (see newtonStep).
 *
 * The trace says which step was taken: trace.jacobian.newton (true for a Newton step) and
 * trace.jacobian.mu (its μ; 0 otherwise), set on every step (jacobianCommon.ts completeTrace).
 */
import { JointKind, VariableUnit } from '../../chain/skeleton';
import { mulJt } from '../../math/linalg';
import type { JacobianWorkspace } from '../jacobianCommon';
import { stepRadius, type IkProblem, type SolverOptions } from '../types';

/**
 * What a Newton step needs for one position goal (built once per problem when it applies, see
 * newtonStretchOf): the variables that move the effector, root first, per-variable scratch, and
 * this step's state.
 */
export interface NewtonStretch {
  /** the variables on the path from the root to the effector, upstream before downstream */
  readonly variable: Int32Array;
  /** their joints, and 1 where the variable is an angle (a rotation about the joint's world axis) */
  readonly joint: Int32Array;
  readonly rotation: Uint8Array;
  /** the path's first joint: its jointFrame origin is fixed, the centre of the reach bound */
  readonly root: number;
  /** the effector's reach from there (Skeleton.reachUpperBound; Infinity with a slide without limits) */
  readonly reach: number;
  /** per path variable: the generator f (3 numbers), the elimination's u (3), pivot d and right side ρ */
  readonly f: Float64Array;
  readonly u: Float64Array;
  readonly d: Float64Array;
  readonly rho: Float64Array;
  /** per path variable: the right-hand side r of (H + μI) x = r (Jᵀe for a Newton step) */
  readonly rhs: Float64Array;
  /** the 3×3 matrix A and 3-vector a of the elimination */
  readonly A: Float64Array;
  readonly a: Float64Array;
  /**
   * [√μ, μ, max|H_kk|]: √μ is what newtonDirection is given, μ = √μ·√μ what it used, max|H_kk| the
   * scale of H's diagonal (a typed array: V8 boxes doubles passed to or returned by functions)
   */
  readonly scalars: Float64Array;
  /** whether ws.dq holds a Newton step (the last newtonDirection succeeded; reset by beginJacobianStep) */
  taken: boolean;
}

/**
 * A Newton path for problems with one position goal and no spherical joint on its path (a spherical
 * joint's local increments have no upstream/downstream order among its three axes, which the
 * formula of newtonDirection needs), else null.
 */
export function newtonStretchOf(problem: IkProblem): NewtonStretch | null {
  const sk = problem.skeleton;
  if (problem.goals.length !== 1 || problem.goals[0].rotation) return null;
  const joints: number[] = [];
  for (let i = sk.effectorParent[problem.goals[0].effector]; i >= 0; i = sk.parent[i]) {
    if (sk.kind[i] === JointKind.Spherical) return null;
    joints.push(i);
  }
  joints.reverse();
  const variable: number[] = [], joint: number[] = [], rotation: number[] = [];
  for (const i of joints) {
    for (let c = 0; c < sk.jointDof[i]; c++) {
      const v = sk.qOffset[i] + c;
      variable.push(v);
      joint.push(i);
      rotation.push(sk.variableUnit[v] === VariableUnit.Angle ? 1 : 0);
    }
  }
  const K = variable.length;
  return {
    variable: Int32Array.from(variable), joint: Int32Array.from(joint), rotation: Uint8Array.from(rotation),
    root: joints.length > 0 ? joints[0] : -1,
    reach: sk.reachUpperBound(problem.goals[0].effector),
    f: new Float64Array(3 * K), u: new Float64Array(3 * K), d: new Float64Array(K), rho: new Float64Array(K), rhs: new Float64Array(K),
    A: new Float64Array(9), a: new Float64Array(3), scalars: new Float64Array(3),
    taken: false,
  };
}

/**
 * Whether this step is for a target out of reach: a Newton path exists (ws.newton), there are no
 * obstacles, and the goal's target lies farther from the root joint than the effector can ever
 * reach (a finite path.reach).
 */
export function beyondReach(problem: IkProblem, ws: JacobianWorkspace): boolean {
  const path = ws.newton;
  if (path === null || path.root < 0 || problem.obstacles.length > 0 || !(path.reach < Infinity)) return false;
  const F = problem.skeleton.jointFrame, b = 16 * path.root, t = problem.goals[0].position;
  const dx = t[0] - F[b + 12], dy = t[1] - F[b + 13], dz = t[2] - F[b + 14];
  return dx * dx + dy * dy + dz * dz > path.reach * path.reach;
}

/**
 * The first Newton step of an iteration, into ws.dq: μ = ‖Jᵀe‖ / maxStep (see the header), then
 * newtonDirection. Returns whether it succeeded (false: H + μI is not positive definite, ws.dq is
 * untouched and the method takes its own step). Call only when beyondReach.
 */
export function newtonStep(problem: IkProblem, ws: JacobianWorkspace, options: SolverOptions): boolean {
  const path = ws.newton as NewtonStretch;
  const g = ws.colScratch;
  mulJt(g, ws.J, ws.e, ws.m, ws.n); // Jᵀe
  let gg = 0;
  for (let v = 0; v < ws.n; v++) gg += g[v] * g[v];
  const radius = stepRadius(options);
  path.scalars[0] = Math.sqrt(Math.sqrt(gg) / radius); // √μ
  // Where H ⪰ 0, |Δθ| ≤ ‖Jᵀe‖/μ = maxStep. Where H curves down (far from stretched; the straight
  // start is a saddle), H + μI may not be positive definite, or Δθ may be far longer: the first step
  // from the straight start bent a 1000-joint snake by 170 rad in all (a coil that 100 iterations
  // did not undo), within the clamp on each joint. So μ is raised, ×4 at a time from at least
  // 10⁻³ max|H_kk|, until H + μI is positive definite (Nocedal & Wright, "Numerical Optimization",
  // 2nd ed., §3.4, Algorithm 3.3, "Cholesky with added multiple of the identity") and |Δθ| ≤ maxStep
  // (the trust region of that radius; ibid. §4.3: its solution is (H + μI)Δθ = Jᵀe with μ ≥ 0 and
  // H + μI positive semi-definite).
  // (H's generators and the right side are set up once; each μ is one more elimination)
  const radius2 = radius * radius;
  let solved = newtonDirection(problem, ws);
  for (let k = 0; k < MAX_SHIFTS; k++) {
    if (solved) {
      let xx = 0;
      for (let v = 0; v < ws.n; v++) xx += ws.dq[v] * ws.dq[v];
      if (xx <= radius2) return true;
    }
    raiseNewtonDamping(path, 2); // √μ·2
    solved = shiftedSolve(ws);
  }
  return false;
}

/** How many times newtonStep raises μ ×4 looking for a positive definite H + μI (4⁴⁰ ≈ 10²⁴) before it gives up. */
const MAX_SHIFTS = 40;

/**
 * Raises μ for a retry after a rejected step (attempt = 1, 2, … rejections so far): μ ← μ·2^attempt,
 * as Levenberg–Marquardt does (Nielsen 1999, "Damping parameter in Marquardt's method",
 * IMM-REP-1999-05), from at least 10⁻³ max|H_kk| (a thousandth of H's scale, so a μ of 0 grows).
 * Works on √μ in path.scalars[0].
 */
function raiseNewtonDamping(path: NewtonStretch, attempt: number): void {
  const floor = Math.sqrt(1e-3 * path.scalars[2]);
  let root = path.scalars[0] < floor ? floor : path.scalars[0];
  for (let k = 0; k < attempt; k++) root *= Math.SQRT2;
  path.scalars[0] = root;
}

/**
 * The jacobianCommon.ts StepRetry for a rejected Newton step, whatever the method (as DLS retries
 * its own steps with λ raised): the Newton step again with μ raised (raiseNewtonDamping; a larger μ
 * turns it toward the gradient Jᵀe and shortens it). H + μI stays positive definite as μ grows, so
 * the fallback, halving the rejected step (the default retry, halveStep), is only a safeguard.
 */
export function retryNewton(_problem: IkProblem, ws: JacobianWorkspace, _options: SolverOptions, attempt: number): number {
  const path = ws.newton as NewtonStretch;
  const wasNewton = path.taken;
  raiseNewtonDamping(path, attempt);
  // H and Jᵀe are this step's, set up by its newtonStep: only μ changes
  if (shiftedSolve(ws)) return 1;
  path.taken = wasNewton; // ws.dq is untouched: the step rejected last, halved below
  for (let v = 0; v < ws.n; v++) ws.dq[v] *= 0.5;
  return 0.5;
}

/**
 * The Newton step Δθ = (H + μI)⁻¹ Jᵀe into ws.dq, μ = √μ² with √μ from ws.newton.scalars[0], H the
 * full Hessian of the merit ½|e|², for one position goal (see the header). Returns false (and leaves
 * dq alone) if H + μI is not positive definite. Sets path.taken to the result.
 *
 * The Hessian of a serial chain's ½|t − p|² (Gauss–Newton's JᵀJ plus the term it drops):
 *   H_kl = c_k·c_l − e·∂²p/∂θ_k∂θ_l,   ∂²p/∂θ_k∂θ_l = ã_k × c_l   for k upstream of l (or k = l)
 * with c the columns of J and ã_k the world axis of an angle (rotating about it turns every vector
 * downstream, c_l included), 0 for a slide. With e·(ã × c) = c·(e × ã), for k ≤ l along the path
 *   H_kl = f_k · c_l,   f_k = c_k − e × ã_k,
 * a symmetric semiseparable matrix (Vandebril, Van Barel & Mastronardi, "Matrix Computations and
 * Semiseparable Matrices", vol. 1, 2008: generators f and c). So (H + μI) x = r takes O(n) work:
 * row k reads f_k·Q_k + c_k·P_k + μ x_k = r_k with Q_k = Σ_{l≥k} c_l x_l, P_k = Σ_{l<k} f_l x_l.
 * Eliminating from the effector back, Q_k = A_k P_k + a_k (A_{K} = 0, a_{K} = 0):
 *   u_k = c_k + A_{k+1} f_k,  d_k = μ + f_k·u_k,  ρ_k = r_k − f_k·a_{k+1},
 *   A_k = A_{k+1} − u_k u_kᵀ / d_k,  a_k = a_{k+1} + u_k ρ_k / d_k,
 * then forward from the root, P_0 = 0: x_k = (ρ_k − u_k·P_k) / d_k,  P_{k+1} = P_k + f_k x_k.
 * This is symmetric Gaussian elimination (LDLᵀ, pivots d_k, last variable first), so H + μI is
 * positive definite exactly when every d_k > 0 (Golub & Van Loan, "Matrix Computations", §4.2).
 * Blocked variables (zero columns of J) get f_k = 0 and so x_k = 0.
 */
function newtonDirection(problem: IkProblem, ws: JacobianWorkspace): boolean {
  const path = ws.newton as NewtonStretch;
  const { J, e, n } = ws;
  generators(problem, ws);
  // the right side Jᵀe
  for (let k = 0; k < path.variable.length; k++) {
    const v = path.variable[k];
    path.rhs[k] = J[v] * e[0] + J[n + v] * e[1] + J[2 * n + v] * e[2];
  }
  return shiftedSolve(ws);
}

/**
 * newtonDirection for another μ (√μ in path.scalars[0]) with the generators and right side already
 * in place: the elimination and the substitution into ws.dq. Sets path.taken to the result.
 */
function shiftedSolve(ws: JacobianWorkspace): boolean {
  const path = ws.newton as NewtonStretch;
  path.scalars[1] = path.scalars[0] * path.scalars[0];
  path.taken = path.scalars[2] > 0 && eliminate(ws, path);
  if (!path.taken) return false;
  substitute(ws, path, ws.dq);
  return true;
}

/**
 * The generators f_k = c_k − e × ã_k of H (see newtonDirection) into path.f, and the scale of H's
 * diagonal, max|H_kk| = max|f_k·c_k|, into path.scalars[2].
 */
function generators(problem: IkProblem, ws: JacobianWorkspace): void {
  const path = ws.newton as NewtonStretch;
  const sk = problem.skeleton;
  const { J, e, blocked, n } = ws;
  const L = sk.linkFrame, axis = sk.axis;
  const { variable, rotation, joint, f } = path;
  const ex = e[0], ey = e[1], ez = e[2];
  let maxDiag = 0;
  for (let k = 0; k < variable.length; k++) {
    const v = variable[k];
    const cx = J[v], cy = J[n + v], cz = J[2 * n + v];
    let fx = cx, fy = cy, fz = cz;
    if (rotation[k] && !blocked[v]) {
      const i = joint[k], b = 16 * i;
      const lx = axis[3 * i], ly = axis[3 * i + 1], lz = axis[3 * i + 2];
      const ax = L[b] * lx + L[b + 4] * ly + L[b + 8] * lz;
      const ay = L[b + 1] * lx + L[b + 5] * ly + L[b + 9] * lz;
      const az = L[b + 2] * lx + L[b + 6] * ly + L[b + 10] * lz;
      fx -= ey * az - ez * ay; fy -= ez * ax - ex * az; fz -= ex * ay - ey * ax;
    }
    f[3 * k] = fx; f[3 * k + 1] = fy; f[3 * k + 2] = fz;
    const diag = Math.abs(fx * cx + fy * cy + fz * cz);
    if (diag > maxDiag) maxDiag = diag;
  }
  path.scalars[2] = maxDiag;
}

/** After eliminate: the forward substitution from the root, x_k = (ρ_k − u_k·P_k) / d_k, into out (by variable; 0 off the path). */
function substitute(ws: JacobianWorkspace, path: NewtonStretch, out: Float64Array): void {
  const { variable, f, u, d, rho } = path;
  out.fill(0);
  let Px = 0, Py = 0, Pz = 0;
  for (let k = 0; k < variable.length; k++) {
    const x = (rho[k] - (u[3 * k] * Px + u[3 * k + 1] * Py + u[3 * k + 2] * Pz)) / d[k];
    out[variable[k]] = x;
    Px += f[3 * k] * x; Py += f[3 * k + 1] * x; Pz += f[3 * k + 2] * x;
  }
}

/**
 * The backward sweep of newtonDirection for μ = path.scalars[1] (into path.u, d, rho); false when a
 * pivot is not above 10⁻¹² of the diagonal's scale (H + μI is not positive definite, to rounding).
 */
function eliminate(ws: JacobianWorkspace, path: NewtonStretch): boolean {
  const { J, n } = ws;
  const { variable, f, u, d, rho, A, a } = path;
  const mu = path.scalars[1];
  const floor = 1e-12 * (path.scalars[2] + mu);
  A.fill(0); a.fill(0);
  for (let k = variable.length - 1; k >= 0; k--) {
    const v = variable[k];
    const cx = J[v], cy = J[n + v], cz = J[2 * n + v];
    const fx = f[3 * k], fy = f[3 * k + 1], fz = f[3 * k + 2];
    // u = c + A f
    const ux = cx + A[0] * fx + A[1] * fy + A[2] * fz;
    const uy = cy + A[3] * fx + A[4] * fy + A[5] * fz;
    const uz = cz + A[6] * fx + A[7] * fy + A[8] * fz;
    const dk = mu + fx * ux + fy * uy + fz * uz;
    if (!(dk > floor)) return false;
    const rk = path.rhs[k] - (fx * a[0] + fy * a[1] + fz * a[2]);
    u[3 * k] = ux; u[3 * k + 1] = uy; u[3 * k + 2] = uz; d[k] = dk; rho[k] = rk;
    // A ← A − u uᵀ/d, a ← a + u ρ/d
    const sx = ux / dk, sy = uy / dk, sz = uz / dk;
    A[0] -= ux * sx; A[1] -= ux * sy; A[2] -= ux * sz;
    A[3] -= uy * sx; A[4] -= uy * sy; A[5] -= uy * sz;
    A[6] -= uz * sx; A[7] -= uz * sy; A[8] -= uz * sz;
    a[0] += sx * rk; a[1] += sy * rk; a[2] += sz * rk;
  }
  return true;
}

/**
 * For jacobianCommon.ts escapeSaddle, where no single joint's turn has negative curvature: a
 * direction of negative curvature of the merit ½|e|² for one position goal, H's eigenvector of its
 * most negative eigenvalue, into out (by variable, 0 off the path, largest |component| 1). Returns
 * false where H has no eigenvalue below −10⁻⁹ max|H_kk| (then there is none to follow).
 *
 * The straight chain with its target on its own line, between the last joint and the tip, is such
 * a point: Jᵀe = 0, and turning any one joint moves the tip away, but folding the chain (the last
 * joints one way, the first ones back) brings it closer.
 *
 * H + μI is positive definite exactly when μ > −λ_min (Sylvester's law of inertia: the elimination's
 * pivots d_k are then all positive; Golub & Van Loan §4.2), so bisection on μ brackets λ_min; then
 * inverse iteration, x ← (H + μI)⁻¹ x with μ just above −λ_min, turns any start toward its
 * eigenvector (Golub & Van Loan §8.2.2). Each test and each solve is one O(n) elimination.
 */
export function negativeCurvature(problem: IkProblem, ws: JacobianWorkspace, out: Float64Array): boolean {
  const path = ws.newton as NewtonStretch;
  const { variable, rhs, f } = path;
  const K = variable.length;
  const { J, n, blocked } = ws;
  generators(problem, ws);
  const scale = path.scalars[2];
  if (!(scale > 0)) return false;
  rhs.fill(0);
  // (μ through path.scalars[1], as everywhere here: V8 boxes a double passed to a function)
  path.scalars[1] = 1e-9 * scale;
  if (eliminate(ws, path)) return false; // H has no (significantly) negative eigenvalue
  // a shift that makes H + μI positive definite (×4 from 10⁻³ of the scale), then bisection
  let lo = 1e-9 * scale, hi = 1e-3 * scale;
  for (let k = 0; k < 40; k++) {
    path.scalars[1] = hi;
    if (eliminate(ws, path)) break;
    lo = hi;
    hi *= 4;
  }
  for (let k = 0; k < 40 && hi - lo > 1e-6 * hi; k++) {
    const mid = 0.5 * (lo + hi);
    path.scalars[1] = mid;
    if (eliminate(ws, path)) hi = mid; else lo = mid;
  }
  // inverse iteration from x = 1 on every free variable of the path, μ = hi
  for (let k = 0; k < K; k++) rhs[k] = blocked[variable[k]] ? 0 : 1;
  path.scalars[1] = hi;
  for (let it = 0; it < 3; it++) {
    if (!eliminate(ws, path)) return false;
    substitute(ws, path, out);
    let big = 0;
    for (let k = 0; k < K; k++) big = Math.max(big, Math.abs(out[variable[k]]));
    if (!(big > 0 && big < Infinity)) return false;
    for (let k = 0; k < K; k++) { out[variable[k]] /= big; rhs[k] = out[variable[k]]; }
  }
  // its curvature xᵀHx, with (Hx)_k = f_k·Q_k + c_k·P_k, Q_k = Σ_{l≥k} c_l x_l, P_k = Σ_{l<k} f_l x_l
  let Qx = 0, Qy = 0, Qz = 0;
  for (let k = 0; k < K; k++) {
    const v = variable[k], x = out[v];
    Qx += J[v] * x; Qy += J[n + v] * x; Qz += J[2 * n + v] * x;
  }
  let Px = 0, Py = 0, Pz = 0, xHx = 0, xx = 0;
  for (let k = 0; k < K; k++) {
    const v = variable[k], x = out[v];
    const cx = J[v], cy = J[n + v], cz = J[2 * n + v];
    xHx += x * (f[3 * k] * Qx + f[3 * k + 1] * Qy + f[3 * k + 2] * Qz + cx * Px + cy * Py + cz * Pz);
    xx += x * x;
    Qx -= cx * x; Qy -= cy * x; Qz -= cz * x;
    Px += f[3 * k] * x; Py += f[3 * k + 1] * x; Pz += f[3 * k + 2] * x;
  }
  return xHx < -1e-9 * scale * xx;
}
