/**
 * Selectively damped least squares, lecture variant (Buss & Kim 2005, "Selectively damped least
 * squares for inverse kinematics", J. Graphics Tools 10(3), §3): the paper's Δθ, then each variable
 * clamped to its limits (./jacobianStep.ts). The formulas and the choices where the paper and Buss's
 * published code differ are in ../sdls.ts's header; this follows the paper.
 */
import { svd, type SvdWorkspace } from '../../math/linalg';
import type { JacobianWorkspace } from '../jacobianCommon';
import type { SolverOptions } from '../types';

/**
 * Singular values at or below this fraction of σ_max, or below this many metres per radian, are
 * skipped (their 1/σ is meaningless): J's entries carry rounding errors of about 1e-16 of the
 * chain's size, so where every column is small (the effector near every axis) a direction made of
 * rounding alone can be above 1e-12 σ_max, and its term, clamped to γᵢ ≈ γ_max, turned a joint that
 * cannot move the effector by up to γ_max (Buss's code skips σ below an absolute 1e-10).
 */
const SIGMA_FLOOR = 1e-12;

export interface SdlsWorkspace extends JacobianWorkspace {
  /** ρⱼ of the orientation blocks (ws.colScratch holds those of the position blocks) */
  readonly rhoAngle: Float64Array;
}

/** ‖rows row…row+2 of column j‖ of the m×n row-major J (one 3-row block of one column). */
function blockNorm(J: Float64Array, n: number, row: number, j: number): number {
  const a = J[row * n + j], b = J[(row + 1) * n + j], c = J[(row + 2) * n + j];
  return Math.sqrt(a * a + b * b + c * c);
}

/** min(1, N/M), and 1 where M ≤ N (also 0/0: no motion of this kind at all). */
function ratio(N: number, M: number): number {
  return M > N ? N / M : 1;
}

/**
 * Δθ by SDLS into ws.dq, with γ_max = options.gammaMax. ws.colScratch and ws.rhoAngle receive ρⱼ
 * of the position and of the orientation blocks.
 */
export function lectureSdls(ws: SdlsWorkspace, options: SolverOptions): void {
  const { J, e, dq, m, n, goalRow, goalRows } = ws;
  const gammaMax = options.gammaMax;
  const res = svd(J, m, n, ws.svd as SvdWorkspace);
  const { U, V, sigma, r } = res;
  const goals = goalRow.length;
  // ρⱼ = Σₗ ‖Jₗ,ⱼ‖ over column j's position blocks (metres) and, apart, its orientation blocks (radians)
  const rho = ws.colScratch, rhoAngle = ws.rhoAngle;
  for (let j = 0; j < n; j++) {
    let p = 0, o = 0;
    for (let g = 0; g < goals; g++) {
      p += blockNorm(J, n, goalRow[g], j);
      if (goalRows[g] === 6) o += blockNorm(J, n, goalRow[g] + 3, j);
    }
    rho[j] = p;
    rhoAngle[j] = o;
  }
  dq.fill(0);
  const floor = SIGMA_FLOOR * Math.max(r > 0 ? sigma[0] : 0, 1);
  for (let i = 0; i < r; i++) {
    const s = sigma[i];
    if (!(s > floor)) continue;
    // αᵢ = uᵢᵀ e; Nᵢ = Σₗ ‖uᵢ,ₗ‖ and the share wᵢ = Σ uᵢ,ₖ² of uᵢ in the rows, for each kind of block
    let alpha = 0;
    for (let k = 0; k < m; k++) alpha += U[k * r + i] * e[k];
    let N = 0, NAngle = 0, wAngle = 0;
    for (let g = 0; g < goals; g++) {
      N += blockNorm(U, r, goalRow[g], i);
      if (goalRows[g] === 6) {
        const norm = blockNorm(U, r, goalRow[g] + 3, i);
        NAngle += norm;
        wAngle += norm * norm;
      }
    }
    // Mᵢ = σᵢ⁻¹ Σⱼ |vⱼ,ᵢ| ρⱼ for each kind, and the largest |vⱼ,ᵢ| for the clamp below
    let M = 0, MAngle = 0;
    let vMax = 0;
    for (let j = 0; j < n; j++) {
      const v = Math.abs(V[j * r + i]);
      M += v * rho[j];
      MAngle += v * rhoAngle[j];
      if (v > vMax) vMax = v;
    }
    M /= s;
    MAngle /= s;
    // γᵢ = min(1, Nᵢ/Mᵢ) · γ_max, lengths against lengths and angles against angles (see the header)
    const gamma = ((1 - wAngle) * ratio(N, M) + wAngle * ratio(NAngle, MAngle)) * gammaMax;
    // φᵢ = ClampMaxAbs(σᵢ⁻¹ αᵢ vᵢ, γᵢ): the pseudo-inverse term, scaled down if it moves a joint by more than γᵢ
    let scale = alpha / s;
    const biggest = Math.abs(scale) * vMax;
    if (biggest > gamma) scale *= gamma / biggest;
    for (let j = 0; j < n; j++) dq[j] += scale * V[j * r + i];
  }
  // Δθ = ClampMaxAbs(Σ φᵢ, γ_max)
  let biggest = 0;
  for (let j = 0; j < n; j++) biggest = Math.max(biggest, Math.abs(dq[j]));
  if (biggest > gammaMax) {
    const k = gammaMax / biggest;
    for (let j = 0; j < n; j++) dq[j] *= k;
  }
}

