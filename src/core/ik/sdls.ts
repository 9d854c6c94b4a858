/**
 * Selectively damped least squares, SDLS (Buss & Kim 2005, "Selectively damped least squares for
 * inverse kinematics", J. Graphics Tools 10(3), §3; Buss's reference code: Jacobian.cpp,
 * CalcDeltaThetasSDLS).
 *
 * The pseudo-inverse step is a sum over the singular triples (σᵢ, uᵢ, vᵢ) of J = Σ σᵢ uᵢ vᵢᵀ:
 *
 *   J† e = Σᵢ σᵢ⁻¹ (uᵢᵀ e) vᵢ
 *
 * DLS damps every term with one λ. SDLS instead limits each term on its own, by how much joint
 * motion that term needs compared with how much effector motion it buys:
 *
 *   Nᵢ = Σₗ ‖uᵢ,ₗ‖                       the size of the effector change uᵢ asks for (a unit vector,
 *                                        split into the 3-row blocks ℓ of the effectors, see below)
 *   Mᵢ = σᵢ⁻¹ Σⱼ |vⱼ,ᵢ| Σₗ ‖Jₗ,ⱼ‖          the size of the effector motion if each joint j moved by
 *                                        its share |vⱼ,ᵢ|/σᵢ separately (‖Jₗ,ⱼ‖: block ℓ of column j)
 *   γᵢ = min(1, Nᵢ / Mᵢ) · γ_max          the largest joint change allowed for term i
 *   φᵢ = ClampMaxAbs(σᵢ⁻¹ (uᵢᵀ e) vᵢ, γᵢ)
 *   Δθ = ClampMaxAbs(Σᵢ φᵢ, γ_max)
 *
 * with ClampMaxAbs(w, d) = w if max|wⱼ| ≤ d, else w · d / max|wⱼ| (the direction is kept). Where
 * the joints' motions cancel out (Mᵢ ≫ Nᵢ: a near-singular direction, σᵢ small) the term gets a
 * small γᵢ; where they add up (Mᵢ ≈ Nᵢ) it gets the full γ_max. No λ to tune: γ_max = options.gammaMax
 * (Buss & Kim: π/4).
 *
 * The blocks ℓ are Buss & Kim's end effectors: the position rows of each goal (3 rows, metres). A
 * pose goal's 3 orientation rows still take part in the SVD and in αᵢ = uᵢᵀe, but not in Nᵢ and Mᵢ.
 * Counting them as a block of their own was tried first and is what made SDLS slow on the arms: every
 * revolute column has ‖Jₒ,ⱼ‖ = 1 (a unit axis), and a 6-joint arm can only translate its hand by
 * joint turns whose rotations cancel, so every translation direction looked like a near-singular one
 * (measured on panda: Nᵢ/Mᵢ ≈ 0.03, γᵢ ≈ 0.025 rad for tens of iterations; median 31–98 iterations a
 * pose on puma560, panda and ur5 against 14–23 with position blocks only, with the same success). For
 * position goals nothing changes: their rows are all position blocks.
 *
 * Differences from the reference code, on purpose: it scales φᵢ by γᵢ/(γᵢ + max|φᵢ|) and the sum by
 * γ_max/(γ_max + max|Δθ|), a smooth variant; here ClampMaxAbs is used as the paper states it. The
 * target clamping (options.clampDistance, Buss & Kim's clamping of e) is applied to e first, and the
 * shared largest-change clamp (options.maxStep) and the halving of a step that does not lower the
 * error after, as for every Jacobian method here (jacobianCommon.ts finishJacobianStep).
 *
 * Near a solution the terms are small and none is clamped (SDLS is then the pseudo-inverse).
 *
 * Targets out of reach (one position goal beyond the chain's reach bound): the step is the
 * regularized Newton step of ./newtonStretch.ts instead, (H + μI)Δθ = Jᵀe with the full Hessian H,
 * wherever H + μI is positive definite; SDLS, like the pseudo-inverse it damps, only sees JᵀJ and
 * straightens the chain slowly there (the trace's `newton` says which step was taken; the SVD is
 * still computed, for the trace's σ).
 *
 * One iteration: one Jacobian, one SVD (../math/linalg.ts), the norms ‖Jₗ,ⱼ‖, one forward kinematics.
 */
import { svd, type SvdWorkspace } from '../math/linalg';
import { lectureSdls, type SdlsWorkspace } from './lecture/sdls';
import { lectureJacobianStep } from './lecture/jacobianStep';
import { lectureStepFor } from './registry';
import {
  beginEnhancedStep,
  beginJacobianStep,
  createJacobianWorkspace,
  finishJacobianStep,
  jacobianDirection,
  setManipulabilityFromSigma,
  type JacobianStepTrace,
  type JacobianWorkspace,
} from './jacobianCommon';
import type { IkProblem, Solver, SolverOptions } from './types';

/** SDLS's Δθ (the paper's, ./lecture/sdls.ts), as the enhanced loop calls a method. */
const sdlsDirection = (_problem: IkProblem, ws: SdlsWorkspace, options: SolverOptions): void => lectureSdls(ws, options);
const sdlsDelta = (ws: JacobianWorkspace, options: SolverOptions): void => lectureSdls(ws as SdlsWorkspace, options);

export const sdlsSolver: Solver = {
  name: 'sdls',
  options: ['gammaMax', 'lineSearch', 'newtonStretch', 'saddleEscape', 'limitBlocking', 'limitWrap', 'maxStep', 'clampDistance'],
  createWorkspace(problem: IkProblem): SdlsWorkspace {
    const ws = createJacobianWorkspace(problem, 'sdls', { svd: true, scalar: 'none' });
    return Object.assign(ws, { rhoAngle: new Float64Array(ws.n) });
  },
  step(problem: IkProblem, workspace: unknown, options: SolverOptions): JacobianStepTrace {
    const ws = workspace as SdlsWorkspace;
    if (lectureStepFor('sdls', options, ws.variantMemo)) {
      lectureJacobianStep(problem, ws, options, sdlsDelta);
      if (ws.errorNorm === 0) svd(ws.J, ws.m, ws.n, ws.svd as SvdWorkspace); // (no step: the trace's σ still)
      setManipulabilityFromSigma(ws, ws.sigma as Float64Array);
      return ws.trace;
    }
    beginEnhancedStep(ws, options);
    beginJacobianStep(problem, ws, options);
    // SDLS, or out of reach the Newton step; limit passes (jacobianCommon.ts)
    jacobianDirection(problem, ws, options, sdlsDirection);
    // a Newton step needs no SVD; the trace's σ and manipulability still do
    if (ws.newton !== null && ws.newton.taken) svd(ws.J, ws.m, ws.n, ws.svd as SvdWorkspace);
    setManipulabilityFromSigma(ws, ws.sigma as Float64Array);
    return finishJacobianStep(problem, ws, options);
  },
};
