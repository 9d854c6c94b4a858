/**
 * CCD's look-ahead (the layer `ccdLookahead`), used by ../ccd.ts.
 */
import { JointKind, type Skeleton } from '../../chain/skeleton';
import { Update, type CcdScratch, type CcdWorkspace } from '../ccdWorkspace';
import { K } from '../ccdObjective';
import { DEFAULT_OPTIONS, type IkProblem, type SolverOptions } from '../types';

// Look-ahead (the layer `ccdLookahead`; the lecture's plain rule is ./lecture/ccd.ts).
//
// Plain CCD is slow near full stretch and when unrolling a curled chain: a joint can only swing the
// effector about its pivot, never change its distance from it, so an error in that distance, which is
// what the joints nearer the root cannot fix, is left to the joints nearer the tip, which do not look
// at it (coordinate descent on a badly conditioned problem). With the look-ahead, a hinge picks its
// turn x knowing that a later update p of the same sweep (pivot o_p, axis a_p) will make its own best
// turn φ. Whatever x was, the error left after that turn is
//     min over φ of Σ wₖ|R(a_p, φ)xₖ − dₖ|² = Σ wₖ(|xₖ|² + |dₖ|² − 2(xₖ·a_p)(dₖ·a_p)) − 2·√(C_p² + S_p²),
// with xₖ = pₖ(x) − o_p, dₖ = tₖ − o_p and C_p, S_p the hinge sums of p (R(φ)x·d = (x·a_p)(d·a_p)
// + C_p cos φ + S_p sin φ, whose largest value over φ is the axial part + √(C_p² + S_p²)). The
// effector pₖ(x) runs round a circle as this joint turns, so |xₖ|², xₖ·a_p, C_p and S_p are each
// a + b cos x + c sin x: that is e(x) above. Its minimum is found by sampling 8 turns, then
// safeguarded Newton steps (measured on the benchmark chains: 8 samples give the same success and
// sweep counts as 32); for two parallel axes and one point goal, in closed form (parallelTurn).
// In words: p can fix the effector's angle about its own axis, so this joint works on the rest, the
// effector's height along a_p and its distance from it (its cylindrical coordinates about a_p). For
// two parallel hinges this is the two-link arm's law of cosines, solved in one pair of sub-steps.
//
// Which later joint: the root-most hinge (the sweep's last update), which can fix the angle about
// its axis at the very end; but a joint whose axis is parallel to that one cannot change the height
// along it, only the distance from it, and matching that distance alone folds the chain flat (a
// singular pose CCD does not leave), so such a joint counts on the next update (its parent) instead.
// A planar chain therefore pairs every joint with its parent; spatial7 and the snakes (axes z, y, z,
// …) pair the y joints with the root and the z joints with their parents. Measured on the benchmark
// targets from the straight start (to 1e-3, within 100 sweeps): plain 97.0 % / 100 % / 95.6 % / 100 %
// on planar3 / planar10 / spatial7 / snake100, with the look-ahead 100 % on all four, in a median of
// 1, 1, 3 and 3 sweeps.
//
// The look-ahead is used only when the later turn is sure to be made in full (no damping, no
// overshoot, no obstacles, that joint a hinge on the path whose limits span at least 2π). Mixing
// partners, a sweep is not guaranteed to lower the error, so ccdPartialSweep checks and falls back.

/**
 * The default of `lookaheadMaxVariables`: longer chains use the plain rule even with the look-ahead
 * on. A look-ahead sweep costs about four plain ones, and on long chains the plain rule is as sure
 * in no more time per solve (bench/NOTES.md); short spatial chains need it.
 */
export const LOOKAHEAD_MAX_VARIABLES = DEFAULT_OPTIONS.lookaheadMaxVariables;

/** The look-ahead needs the next joint's turn to be made in full: no damping, overshoot or obstacles. */
export function lookaheadAllowed(problem: IkProblem, options: SolverOptions): boolean {
  if (!options.ccdLookahead || options.damping !== Infinity || options.overshoot !== 1 || (options.obstacleAvoidance && problem.obstacles.length > 0)) return false;
  return problem.skeleton.dof <= options.lookaheadMaxVariables;
}

/**
 * The update whose joint the look-ahead of update u counts on, or −1 for none: the sweep's last update
 * (the root-most hinge), unless this joint's axis is parallel to that one's; then the next update
 * (see above for why).
 */
export function lookaheadUpdate(problem: IkProblem, ws: CcdWorkspace, u: number): number {
  if (ws.plain) return -1;
  const last = ws.updateCount - 1;
  if (u < last && usableLookahead(problem, ws, u, last) && !parallelAxes(problem.skeleton, ws.updateJoint[u], ws.updateJoint[last])) return last;
  return u + 1 <= last && usableLookahead(problem, ws, u, u + 1) ? u + 1 : -1;
}

/** Whether update pu can be counted on by update u: a hinge, an ancestor of u's joint, its limits spanning 2π. */
function usableLookahead(problem: IkProblem, ws: CcdWorkspace, u: number, pu: number): boolean {
  if (ws.updateKind[pu] !== Update.Hinge) return false;
  const i = ws.updateJoint[u], p = ws.updateJoint[pu];
  // p must be an ancestor of i (in a tree the next update can be in a sibling's branch)
  if (p === i || ws.orderIndex[i] <= ws.orderIndex[p] || ws.orderIndex[i] >= ws.subtreeEnd[p]) return false;
  const sk = problem.skeleton, v = ws.updateVariable[pu];
  return sk.upper[v] - sk.lower[v] >= 2 * Math.PI;
}

/** cos 10°: axes closer than this to parallel (or antiparallel) count as parallel. */
const PARALLEL = Math.cos((10 * Math.PI) / 180);

/** Whether joints i and j have (nearly) parallel world axes, from the frames of the last forward(). */
function parallelAxes(sk: Skeleton, i: number, j: number): boolean {
  const F = sk.jointFrame, A = sk.axis;
  let dot = 0;
  for (let r = 0; r < 3; r++) {
    const ai = F[16 * i + r] * A[3 * i] + F[16 * i + 4 + r] * A[3 * i + 1] + F[16 * i + 8 + r] * A[3 * i + 2];
    const aj = F[16 * j + r] * A[3 * j] + F[16 * j + 4 + r] * A[3 * j + 1] + F[16 * j + 8 + r] * A[3 * j + 2];
    dot += ai * aj;
  }
  return Math.abs(dot) >= PARALLEL;
}


/** Samples of the turn for the look-ahead's search: cos and sin of 8 angles round the circle. */
const SAMPLES = 8;
const sampleCos = /* @__PURE__ */ Float64Array.from({ length: SAMPLES }, (_, k) => Math.cos(-Math.PI + (2 * Math.PI * (k + 1)) / SAMPLES));
/** The sample at turn 0 (−π + 2π(k + 1)/SAMPLES = 0), and the samples' errors. */
const ZERO = SAMPLES / 2 - 1;
const sampleSin = /* @__PURE__ */ Float64Array.from({ length: SAMPLES }, (_, k) => Math.sin(-Math.PI + (2 * Math.PI * (k + 1)) / SAMPLES));

/**
 * The look-ahead turn of update u (joint i, pivot o and axis a in sc) counting on update pu's
 * joint: fills the look-ahead coefficients of `objective` and leaves the turn minimising e(x), in
 * (−π, π], in sc.iterate.
 */
export function lookaheadTurn(problem: IkProblem, ws: CcdWorkspace, u: number, pu: number): void {
  const sc = ws.scratch;
  const sk = problem.skeleton, nJ = sk.jointCount, F = sk.jointFrame;
  const i = ws.updateJoint[u], p = ws.updateJoint[pu], f = 16 * p;
  // the later joint's pivot and world axis into sc.partnerPivot, sc.partnerAxis (a hinge: revolute, cylindrical θ, or planar φ about its moved origin)
  const Pf = sk.kind[p] === JointKind.Planar ? sk.linkFrame : F;
  const px = Pf[f + 12], py = Pf[f + 13], pz = Pf[f + 14];
  const lx = sk.axis[3 * p], ly = sk.axis[3 * p + 1], lz = sk.axis[3 * p + 2];
  sc.partnerPivot[0] = px; sc.partnerPivot[1] = py; sc.partnerPivot[2] = pz;
  sc.partnerAxis[0] = F[f] * lx + F[f + 4] * ly + F[f + 8] * lz;
  sc.partnerAxis[1] = F[f + 1] * lx + F[f + 5] * ly + F[f + 9] * lz;
  sc.partnerAxis[2] = F[f + 2] * lx + F[f + 6] * ly + F[f + 10] * lz;
  const o = sc.objective;
  sc.lookahead = true;
  // two parallel hinges and one point goal: closed form. e(x) itself is then needed only if a limit
  // may stop the turn (a range under 2π; with 2π or more the turn ± 2π always fits)
  let count = 0, only = -1;
  for (let g = 0; g < problem.goals.length; g++) if (sk.moves[problem.goals[g].effector * nJ + p]) { count++; only = g; }
  const v = ws.updateVariable[u];
  const closed = count === 1 && parallelTurn(problem, ws, i, only);
  if (closed && sk.upper[v] - sk.lower[v] >= 2 * Math.PI) return;
  o.fill(0, K.A1, K.D2 + 1);
  for (let g = 0; g < problem.goals.length; g++) {
    const goal = problem.goals[g], e = goal.effector;
    if (!sk.moves[e * nJ + p]) continue;
    const t = goal.position, w = goal.positionWeight;
    // d = t − o_p; C_p terms are x·d − (x·a_p)(d·a_p), S_p terms x·(d × a_p)
    sc.goal[0] = t[0] - px; sc.goal[1] = t[1] - py; sc.goal[2] = t[2] - pz;
    addCircle(sc, ws.effector, 3 * g, sk.moves[e * nJ + i] === 1, w, true);
    const R = goal.rotation;
    if (R && goal.orientationWeight > 0) {
      for (let c = 0; c < 3; c++) {
        sc.goal[0] = R[c]; sc.goal[1] = R[3 + c]; sc.goal[2] = R[6 + c];
        addCircle(sc, ws.effectorAxes, 9 * g + 3 * c, sk.moves[e * nJ + i] === 1, goal.orientationWeight, false);
      }
    }
  }
  if (closed) return;
  // the best of the samples, which brackets a minimum between its neighbours (kept in newtonState[3, 4]:
  // best turn, its error; ties go to no turn, sample ZERO)
  for (let k = 0; k < SAMPLES; k++) {
    const c = sampleCos[k], s = sampleSin[k];
    const B = o[K.B0] + o[K.B1] * c + o[K.B2] * s, D = o[K.D0] + o[K.D1] * c + o[K.D2] * s;
    sc.sampleError[k] = o[K.A1] * c + o[K.A2] * s - 2 * Math.sqrt(B * B + D * D);
  }
  let best = ZERO;
  for (let k = 0; k < SAMPLES; k++) if (sc.sampleError[k] < sc.sampleError[best]) best = k;
  sc.best = -Math.PI + (2 * Math.PI * (best + 1)) / SAMPLES; sc.bestError = sc.sampleError[best]; sc.bestIndex = best;
  // Newton starts from the vertex of the parabola through the best sample and its neighbours
  const em = sc.sampleError[(best + SAMPLES - 1) % SAMPLES], ep = sc.sampleError[(best + 1) % SAMPLES], den = em - 2 * sc.bestError + ep;
  sc.iterate = sc.best + (den > 0 ? (Math.PI / SAMPLES) * (em - ep) / den : 0);
  refineLookahead(sc);
  const x = sc.iterate;
  if (Number.isFinite(x)) sc.iterate = wrapAngle(x); else { sc.iterate = 0; sc.trig = false; }
}

/**
 * The look-ahead turn in closed form when both axes are parallel (a planar chain) and joint p moves
 * one goal, a point: the effector then stays at the same height along b and the error left after p's
 * turn is (ρ(x) − |d⊥|)², ρ(x) the effector's distance from p's axis. So this joint makes
 * ρ(x) = |d⊥|, the two-link arm's law of cosines: ρ(x)² = α + β cos x + γ sin x = α + R cos(x − φ)
 * gives x = φ ± arccos((|d⊥|² − α)/R) (the argument clamped to [−1, 1]: out of the pair's reach, the
 * nearest it gets), the smaller turn of the two. Leaves it in sc.iterate and returns true, or
 * returns false when the case does not apply. (o, a, o_p and b are read from sc.)
 */
function parallelTurn(problem: IkProblem, ws: CcdWorkspace, i: number, g: number): boolean {
  const sc = ws.scratch;
  const goal = problem.goals[g];
  if ((goal.rotation && goal.orientationWeight > 0) || !problem.skeleton.moves[goal.effector * problem.skeleton.jointCount + i]) return false;
  const ox = sc.pivot[0], oy = sc.pivot[1], oz = sc.pivot[2], ax = sc.axis[0], ay = sc.axis[1], az = sc.axis[2];
  const px = sc.partnerPivot[0], py = sc.partnerPivot[1], pz = sc.partnerPivot[2], bx = sc.partnerAxis[0], by = sc.partnerAxis[1], bz = sc.partnerAxis[2];
  if (!(Math.abs(ax * bx + ay * by + az * bz) >= 1 - 1e-12)) return false;
  const P = ws.effector, t = goal.position;
  // r = e − o = r∥ + x₁; x₁ turns to x₁ cos x + x₂ sin x, x₂ = a × x₁; x₀ = o + r∥ − o_p, less its part along b
  const rx = P[3 * g] - ox, ry = P[3 * g + 1] - oy, rz = P[3 * g + 2] - oz;
  const ra = rx * ax + ry * ay + rz * az;
  const x1x = rx - ra * ax, x1y = ry - ra * ay, x1z = rz - ra * az;
  const x2x = ay * x1z - az * x1y, x2y = az * x1x - ax * x1z, x2z = ax * x1y - ay * x1x;
  let x0x = ox + ra * ax - px, x0y = oy + ra * ay - py, x0z = oz + ra * az - pz;
  const x0b = x0x * bx + x0y * by + x0z * bz;
  x0x -= x0b * bx; x0y -= x0b * by; x0z -= x0b * bz;
  const dx = t[0] - px, dy = t[1] - py, dz = t[2] - pz, db = dx * bx + dy * by + dz * bz;
  const dd = dx * dx + dy * dy + dz * dz - db * db; // |d⊥|²
  const alpha = x0x * x0x + x0y * x0y + x0z * x0z + x1x * x1x + x1y * x1y + x1z * x1z;
  const beta = 2 * (x0x * x1x + x0y * x1y + x0z * x1z), gamma = 2 * (x0x * x2x + x0y * x2y + x0z * x2z);
  const R = Math.sqrt(beta * beta + gamma * gamma);
    sc.trig = false;
  if (!(R > 1e-300)) { sc.iterate = 0; return true; }
  const phi = Math.atan2(gamma, beta), k = (dd - alpha) / R;
  const cd = k >= 1 ? 1 : k <= -1 ? -1 : k, delta = Math.acos(cd);
  const plus = wrapAngle(phi + delta), minus = wrapAngle(phi - delta);
  const useMinus = Math.abs(minus) < Math.abs(plus);
  sc.iterate = useMinus ? minus : plus;
  // its cosine and sine by the angle sum (cos φ = β/R, sin φ = γ/R, sin δ = √(1 − cos²δ) ≥ 0): moveBelow needs no trigonometry
  const cp = beta / R, sp = gamma / R, sd = Math.sqrt(1 - cd * cd);
  sc.cos = useMinus ? cp * cd + sp * sd : cp * cd - sp * sd;
  sc.sin = useMinus ? sp * cd - cp * sd : sp * cd + cp * sd;
  sc.trig = true;
  return true;
}

/** x in (−π, π]. */
function wrapAngle(x: number): number {
  return x > Math.PI ? x - 2 * Math.PI : x <= -Math.PI ? x + 2 * Math.PI : x;
}

/**
 * Newton steps refine the best sample until they move it by less than 1e-13 rad, or until a Newton step
 * is under 1e-7 rad, which is then taken as the last (the one after it would be of order 1e-14)
 * (typically 3 steps on spatial7: quadratic convergence), at most 40 (each at worst halves the bracket). Converged rather than cut
 * short, so that the turn is a continuous function of the state: a sweep stepped joint by joint from
 * forward kinematics then agrees with the whole sweep to rounding.
 */
const NEWTON_STEPS = 40;

/**
 * Newton steps on e′(x) = 0 from sc.iterate (near the best sample sc.best), kept inside the bracket of its
 * neighbours and bisecting on the sign of e′ when Newton would leave it (Numerical Recipes' "rtsafe");
 * the result in sc.iterate: the last iterate, or the sample itself if that did not lower e.
 */
function refineLookahead(sc: CcdScratch): void {
  const o = sc.objective, best = sc.best;
  sc.bracketLo = best - (2 * Math.PI) / SAMPLES; sc.bracketHi = best + (2 * Math.PI) / SAMPLES;
  // e′ is known only to about 1e-16 of the coefficients' size: below 1e-13 of it, it is rounding
  // noise (the minimum is found, or e is flat and any turn near here is as good)
  const noise = 1e-13 * (Math.abs(o[K.A1]) + Math.abs(o[K.A2]) + 2 * (Math.abs(o[K.B0]) + Math.abs(o[K.B1]) + Math.abs(o[K.B2]) + Math.abs(o[K.D0]) + Math.abs(o[K.D1]) + Math.abs(o[K.D2])));
  // the last iterate evaluated, its error, cosine and sine (the last, not the lowest: near the minimum
  // e is flat to within its rounding, and the lowest would be a noisy choice)
  let xb = best, eb = Infinity, cb = 1, sb = 0;
  // the iterate's cosine and sine: from Math.cos and Math.sin at the start and after a large step,
  // else turned on by the step (the angle-sum formulas, turn's series: no trigonometry)
  let c = Math.cos(sc.iterate), s = Math.sin(sc.iterate);
  for (let it = 0; it < NEWTON_STEPS; it++) {
    const x = sc.iterate;
    const b1 = o[K.B1], b2 = o[K.B2], d1 = o[K.D1], d2 = o[K.D2], a1 = o[K.A1], a2 = o[K.A2];
    const B = o[K.B0] + b1 * c + b2 * s, D = o[K.D0] + d1 * c + d2 * s;
    const Bp = -b1 * s + b2 * c, Dp = -d1 * s + d2 * c; // B′, D′
    const Bpp = -b1 * c - b2 * s, Dpp = -d1 * c - d2 * s; // B″, D″
    const rho = Math.sqrt(B * B + D * D);
    if (!(rho > 1e-300)) break;
    const e = a1 * c + a2 * s - 2 * rho;
    eb = e; xb = x; cb = c; sb = s;
    const m = B * Bp + D * Dp;
    const g1 = -a1 * s + a2 * c - (2 * m) / rho; // e′
    const g2 = -a1 * c - a2 * s - 2 * ((Bp * Bp + B * Bpp + Dp * Dp + D * Dpp) / rho - (m * m) / (rho * rho * rho)); // e″
    if (Math.abs(g1) <= noise) break;
    // the minimum is downhill: shrink the bracket, then Newton's step if it stays inside, else bisect
    if (g1 > 0) sc.bracketHi = x; else sc.bracketLo = x;
    const lo = sc.bracketLo, hi = sc.bracketHi, newton = x - g1 / g2;
    const isNewton = g2 > 0 && newton > lo && newton < hi;
    const next = isNewton ? newton : 0.5 * (lo + hi);
    sc.iterate = next;
    const step = next - x;
    if (Math.abs(step) < 1e-13) break;
    if (Math.abs(step) < 0.05) {
      // cos and sin of the step by their series (to step⁸/8!: below 1e-19 here), then the angle sum
      const h2 = step * step;
      const cs = 1 - h2 / 2 * (1 - h2 / 12 * (1 - h2 / 30 * (1 - h2 / 56)));
      const ss = step * (1 - h2 / 6 * (1 - h2 / 20 * (1 - h2 / 42 * (1 - h2 / 72))));
      const cn = c * cs - s * ss, sn = s * cs + c * ss;
      c = cn; s = sn;
      // a Newton step this small is the last one needed: the next would be of order step² (quadratic
      // convergence), below 1e-13 rad; it is taken without evaluating e there again
      if (isNewton && Math.abs(step) < 1e-7) { xb = next; cb = c; sb = s; break; }
    } else { c = Math.cos(next); s = Math.sin(next); }
  }
  // the last iterate, unless the best sample is better; with its cosine and sine for moveBelow
  if (eb <= sc.bestError) { sc.iterate = xb; sc.cos = cb; sc.sin = sb; } else { sc.iterate = best; sc.cos = sampleCos[sc.bestIndex]; sc.sin = sampleSin[sc.bestIndex]; }
  sc.trig = true;
}

/**
 * Adds one vector's terms to the look-ahead coefficients. The vector is P[at..at+3): a point (an
 * effector, `isPoint`, taken relative to the parent's pivot o_p) or a direction (an effector axis).
 * If this joint moves it (`turns`), it runs round the circle x(x) = x₀ + x₁ cos x + x₂ sin x about this
 * joint's pivot o and axis a; otherwise it is the constant x₀. Its goal is d (relative to o_p for a
 * point), the parent's axis b, the weight w. (o, a, o_p, b and d are read from sc.)
 */
function addCircle(sc: CcdScratch, P: Float64Array, at: number, turns: boolean, w: number, isPoint: boolean): void {
  const o = sc.objective;
  const ox = sc.pivot[0], oy = sc.pivot[1], oz = sc.pivot[2], ax = sc.axis[0], ay = sc.axis[1], az = sc.axis[2];
  const px = sc.partnerPivot[0], py = sc.partnerPivot[1], pz = sc.partnerPivot[2], bx = sc.partnerAxis[0], by = sc.partnerAxis[1], bz = sc.partnerAxis[2];
  const dx = sc.goal[0], dy = sc.goal[1], dz = sc.goal[2];
  // r relative to this joint's pivot (a direction: itself)
  const rx = isPoint ? P[at] - ox : P[at], ry = isPoint ? P[at + 1] - oy : P[at + 1], rz = isPoint ? P[at + 2] - oz : P[at + 2];
  let x0x: number, x0y: number, x0z: number, x1x = 0, x1y = 0, x1z = 0, x2x = 0, x2y = 0, x2z = 0;
  if (turns) {
    // r = r∥ + r⊥ turns to r∥ + r⊥ cos x + (a × r⊥) sin x
    const ra = rx * ax + ry * ay + rz * az;
    x0x = ra * ax; x0y = ra * ay; x0z = ra * az;
    x1x = rx - x0x; x1y = ry - x0y; x1z = rz - x0z;
    x2x = ay * x1z - az * x1y; x2y = az * x1x - ax * x1z; x2z = ax * x1y - ay * x1x;
  } else { x0x = rx; x0y = ry; x0z = rz; }
  if (isPoint) { x0x += ox - px; x0y += oy - py; x0z += oz - pz; }
  const db = dx * bx + dy * by + dz * bz;
  const nx = dy * bz - dz * by, ny = dz * bx - dx * bz, nz = dx * by - dy * bx; // d × b
  // C_p term x·d − (x·b)(d·b) and S_p term x·(d × b), for x₀, x₁, x₂
  o[K.B0] += w * (x0x * dx + x0y * dy + x0z * dz - (x0x * bx + x0y * by + x0z * bz) * db);
  o[K.B1] += w * (x1x * dx + x1y * dy + x1z * dz - (x1x * bx + x1y * by + x1z * bz) * db);
  o[K.B2] += w * (x2x * dx + x2y * dy + x2z * dz - (x2x * bx + x2y * by + x2z * bz) * db);
  o[K.D0] += w * (x0x * nx + x0y * ny + x0z * nz);
  o[K.D1] += w * (x1x * nx + x1y * ny + x1z * nz);
  o[K.D2] += w * (x2x * nx + x2y * ny + x2z * nz);
  // the axial part −2(x·b)(d·b), and |x|² = |x₀|² + |x₁|² + 2x₀·x₁ cos x + 2x₀·x₂ sin x
  // (x₁ ⊥ x₂, |x₁| = |x₂|; a direction has |x| = 1)
  o[K.A1] -= 2 * w * (x1x * bx + x1y * by + x1z * bz) * db;
  o[K.A2] -= 2 * w * (x2x * bx + x2y * by + x2z * bz) * db;
  if (isPoint) {
    o[K.A1] += 2 * w * (x0x * x1x + x0y * x1y + x0z * x1z);
    o[K.A2] += 2 * w * (x0x * x2x + x0y * x2y + x0z * x2z);
  }
}

/**
 * sweepErrors[slot] ← Σ w_p|p − t|² + Σ w_o Σ_c |u_c − g_c|² over the goals, from the sweep's effector
 * positions and axes.
 */
export function sweepError(problem: IkProblem, ws: CcdWorkspace, slot: number): void {
  const sc = ws.scratch;
  let sum = 0;
  for (let g = 0; g < problem.goals.length; g++) {
    const goal = problem.goals[g], t = goal.position, P = ws.effector, U = ws.effectorAxes;
    sum += goal.positionWeight * ((P[3 * g] - t[0]) ** 2 + (P[3 * g + 1] - t[1]) ** 2 + (P[3 * g + 2] - t[2]) ** 2);
    const R = goal.rotation;
    if (R && goal.orientationWeight > 0) {
      for (let c = 0; c < 3; c++) sum += goal.orientationWeight * ((U[9 * g + 3 * c] - R[c]) ** 2 + (U[9 * g + 3 * c + 1] - R[3 + c]) ** 2 + (U[9 * g + 3 * c + 2] - R[6 + c]) ** 2);
    }
  }
  if (slot === 0) sc.sweepBefore = sum; else sc.sweepAfter = sum;
}
