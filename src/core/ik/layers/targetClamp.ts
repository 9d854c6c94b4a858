/**
 * The target-clamp layer (`clampDistance`; Infinity: off) [Buss & Kim 2005, "clamping the target
 * distance"; Buss §6]: each goal's position error t − p is shortened to at most clampDistance metres,
 * so a far target pulls no harder than a near one (orientation rows are bounded by π anyway).
 */
import type { JacobianWorkspace } from '../jacobianCommon';

/**
 * The factor a goal's error of length `distance` is scaled by, min(1, D / |e|) with D = ws.clampLength
 * (set by beginJacobianStep); a clamp is recorded in the trace's layers.
 */
export function targetClamp(ws: JacobianWorkspace, distance: number): number {
  const D = ws.clampLength;
  if (!(distance > D)) return 1;
  const layers = ws.trace.layers!;
  if (distance > layers.clampedFrom) { layers.clampedFrom = distance; layers.clampedTo = D; }
  return D / distance;
}
