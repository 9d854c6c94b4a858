/**
 * The scene sync: what each lane (one solver session) hands the three.js view. A lane keeps its
 * `LaneInput` and the buffers the core fills (the pose Jacobian and its ellipsoid, the trail), all
 * allocated once when the lanes are built; `syncScene` copies the sessions' state into them and
 * calls each lane's `ChainScene.sync`, allocating nothing. Also here: the scenes' set-up when the
 * chain, the lanes or the palette change, and the default camera.
 */
import type { Skeleton } from '../core/chain/skeleton';
import { createEllipsoidWorkspace, manipulabilityEllipsoid, type EllipsoidWorkspace } from '../core/chain/ellipsoid';
import type { Obstacle, SolverName, StepTrace, Variant } from '../core/ik/types';
import { JACOBIAN_SOLVERS } from '../core/ik/registry';
import type { IkSession } from './session';
import type { Mode } from './types';
import type { ShowOptions } from '../ui/model';
import type { LaneInput } from '../view/chainScene';
import type { Viewport } from '../view/viewport';


/** One solver session and what its scene lane is drawn from. */
export interface Lane {
  session: IkSession;
  /** the variant this lane's race entry names ('ccd:enhanced'), or null: the page's variant */
  variant: Variant | null;
  input: LaneInput;
  trailBuf: Float64Array;
  /** J (3 × dof) of the ellipsoid's effector at the pose shown, its SVD, and U/σ padded to 3 */
  ellipsoid: EllipsoidWorkspace;
  /** e (3) at the pose shown, and the views the scene reads (allocated once per lane) */
  e3: Float64Array;
  jacobianView: { J: Float64Array; m: number; n: number; e: Float64Array };
  ellipsoidView: { U: Float64Array; sigma: Float64Array };
  /** what the CCD angle label shows now */
  labelAngle: number;
  labelDamped: boolean;
  labelLimited: boolean;
}

/** A lane for `session`, its buffers allocated for the session's chain. */
export function createLane(
  session: IkSession, variant: Variant | null,
  targets: Float64Array, rotations: Float64Array | null, mode: Mode, showAxes: boolean,
): Lane {
  const sk = session.skeleton;
  const input: LaneInput = {
    skeleton: sk, targets, rotations, showTargets: mode !== 'fk',
    ccd: null, ccdMotion: 0, jacobian: null, jacobianEffector: 0, jacobianRow0: 0, showColumns: true,
    ellipsoid: null, ellipsoidEffector: 0, trail: null, trailCount: 0, trailHighlight: -1, fabrik: null, showAxes, selected: 0,
  };
  const ellipsoid = createEllipsoidWorkspace(sk.dof), e3 = new Float64Array(3);
  return {
    session, variant, input,
    trailBuf: new Float64Array(3 * 1024),
    ellipsoid,
    e3,
    jacobianView: { J: ellipsoid.J, m: 3, n: sk.dof, e: e3 },
    ellipsoidView: { U: ellipsoid.U, sigma: ellipsoid.sigma },
    labelAngle: NaN, labelDamped: false, labelLimited: false,
  };
}

/** J (position rows) of the selected goal's effector at the pose shown, and its SVD padded to 3×3 (the core's manipulabilityEllipsoid). */
export function updateEllipsoid(lane: Lane, selected: number): void {
  const s = lane.session;
  const sel = Math.min(selected, s.problem.goals.length - 1);
  manipulabilityEllipsoid(s.skeleton, s.problem.goals[Math.max(0, sel)]?.effector ?? 0, lane.ellipsoid);
}

/**
 * The display scales, from the home pose of `lane`: the longest Jacobian column is drawn a quarter
 * of the reach long, the ellipsoid's largest semi-axis 0.16 of it.
 */
export function displayScales(lane: Lane, reach: number, selected: number): { column: number; ellipsoid: number } {
  updateEllipsoid(lane, selected);
  const dof = lane.session.skeleton.dof, J = lane.ellipsoid.J, sigma = lane.ellipsoid.sigma;
  let maxCol = 0;
  for (let c = 0; c < dof; c++) maxCol = Math.max(maxCol, Math.hypot(J[c], J[dof + c], J[2 * dof + c]));
  return {
    column: maxCol > 1e-9 ? (0.25 * reach) / maxCol : 1,
    ellipsoid: sigma[0] > 1e-9 ? (0.16 * reach) / sigma[0] : 1,
  };
}

/** Rebuilds every lane's meshes (a new chain, new lanes, a new palette) and the labels. */
export function rebuildScenes(
  vp: Viewport, lanes: readonly Lane[], goalCount: number, obstacles: Obstacle[], columnScale: number, ellipsoidScale: number,
): void {
  lanes.forEach((l, i) => {
    const scene = vp.lanes[i];
    // each lane has its own skeleton, so its meshes are rebuilt with the lanes
    scene.setChain(l.session.skeleton, goalCount, obstacles);
    scene.setScales(columnScale, ellipsoidScale);
  });
  vp.rebuildLabels();
}

/** What the scene sync reads from the controller. */
export interface SceneSource {
  readonly viewport: Viewport | null;
  readonly lanes: readonly Lane[];
  readonly solver: SolverName;
  readonly show: ShowOptions;
  readonly mode: Mode;
  readonly rotations: Float64Array | null;
  trace(i: number): StepTrace | null;
}

/** Copies the core's state into each lane's LaneInput and hands it to the scene. Allocates nothing. */
export function syncScene(c: SceneSource): void {
  const vp = c.viewport;
  const jacobianMethod = JACOBIAN_SOLVERS.includes(c.solver);
  for (let i = 0; i < c.lanes.length; i++) {
    const lane = c.lanes[i], s = lane.session, input = lane.input;
    const trace = c.trace(i);
    const overlays = c.show.overlays;
    // CCD: the sub-step just made
    input.ccd = null;
    if (overlays && trace?.substeps && trace.substeps.length > 0 && s.solverName === 'ccd') {
      const n = trace.substeps.length;
      input.ccd = trace.substeps[n - 1];
      input.ccdMotion = s.ccdMotion(c.mode === 'step' && s.sub > 0 ? s.sub - 1 : n - 1);
    }
    input.fabrik = overlays && trace?.fabrik ? trace.fabrik.forward : null;
    // J at the pose shown: its columns as arrows, and the ellipsoid
    const wantJ = overlays && (c.mode === 'fk' || JACOBIAN_SOLVERS.includes(s.solverName)) && (c.show.columns || c.show.ellipsoid);
    // the ellipsoid belongs to the Jacobian methods (in FK the column arrows show J)
    const wantE = overlays && c.show.ellipsoid && c.mode !== 'fk' && (JACOBIAN_SOLVERS.includes(s.solverName) || jacobianMethod);
    if (wantJ || wantE) updateEllipsoid(lane, vp?.selected ?? 0);
    input.jacobian = wantJ && c.show.columns ? lane.jacobianView : null;
    input.showColumns = s.skeleton.dof <= 64;
    if (input.jacobian) {
      // e at the pose shown: target − effector of the first goal
      const g = s.problem.goals[0];
      const E = s.skeleton.effectorFrame, b = 16 * g.effector;
      lane.e3[0] = c.mode === 'fk' ? 0 : g.position[0] - E[b + 12];
      lane.e3[1] = c.mode === 'fk' ? 0 : g.position[1] - E[b + 13];
      lane.e3[2] = c.mode === 'fk' ? 0 : g.position[2] - E[b + 14];
    }
    input.jacobianEffector = lane.ellipsoid.effectorList[0];
    input.ellipsoid = wantE ? lane.ellipsoidView : null;
    input.ellipsoidEffector = lane.ellipsoid.effectorList[0];
    syncTrail(c, lane);
    input.showTargets = c.mode !== 'fk';
    if (vp && vp.lanes[i]) {
      // the angle label's text changes only when the sub-step does (strings are not made per frame)
      if (input.ccd && (input.ccd.angle !== lane.labelAngle || input.ccd.clampedByDamping !== lane.labelDamped || input.ccd.clampedByLimit !== lane.labelLimited)) {
        lane.labelAngle = input.ccd.angle; lane.labelDamped = input.ccd.clampedByDamping; lane.labelLimited = input.ccd.clampedByLimit;
        vp.setLabelText(i, 0, ccdLabel(input.ccd, input.ccdMotion));
      }
      input.selected = vp.selected;
      vp.lanes[i].sync(input, vp.camera);
    }
  }
  if (vp) { vp.rotations = c.rotations; vp.syncGizmo(); }
}

/** The effector's trail: the recorded iterations in step-through (the one shown highlighted), the live buffer in live IK. */
function syncTrail(c: SceneSource, lane: Lane): void {
  const s = lane.session, input = lane.input;
  if (c.show.trail && c.mode === 'step') {
    input.trailCount = s.trail(lane.ellipsoid.effectorList[0], lane.trailBuf);
    input.trail = lane.trailBuf;
    input.trailHighlight = s.cursor;
  } else if (c.show.trail && c.mode === 'ik') {
    input.trail = s.liveTrail;
    input.trailCount = s.liveCount;
    input.trailHighlight = -1;
  } else input.trail = null;
}

function ccdLabel(s: { angle: number; desired: number; clampedByDamping: boolean; clampedByLimit: boolean }, motion: number): string {
  // a turn that rounds to zero reads 0.0°, not −0.0°
  const shown = motion === 1 ? s.angle.toFixed(3) : ((s.angle * 180) / Math.PI).toFixed(1);
  const text = /^-0\.0+$/.test(shown) ? shown.slice(1) : shown;
  const v = (motion === 1 ? `Δd = ${text} m` : `Δθ = ${text}°`).replace('-', '\u2212');
  const why = s.clampedByLimit ? ' · limit' : s.clampedByDamping ? ' · damped' : '';
  return v + why;
}

/** What the default camera is framed on. */
export interface CameraSource {
  readonly viewport: Viewport | null;
  readonly reference: Skeleton | null;
  readonly main: IkSession | null;
  readonly planar: boolean;
  readonly lanes: readonly Lane[];
  readonly goalCount: number;
  readonly targets: Float64Array;
  reach(sk: Skeleton | null): number;
}

/** The default camera for the chain: top view for planar chains, else a 3D view of the chain and its targets. */
export function frameCamera(c: CameraSource): void {
  const vp = c.viewport, sk = c.reference, main = c.main;
  if (!vp || !sk || !main) return;
  const reach = c.reach(sk);
  const J = main.skeleton.jointFrame, E = main.skeleton.effectorFrame;
  let root = 0;
  while (sk.parent[root] >= 0) root = sk.parent[root];
  if (c.planar && c.lanes.length === 1) {
    // the whole reachable disk around the root
    vp.setView('top');
    vp.frame(J[16 * root + 12], J[16 * root + 13], J[16 * root + 14], reach * 1.02);
    return;
  }
  // the bounding box of the joints, effectors and targets
  const lo = [Infinity, Infinity, Infinity], hi = [-Infinity, -Infinity, -Infinity];
  const add = (x: number, y: number, z: number) => { const p = [x, y, z]; for (let a = 0; a < 3; a++) { lo[a] = Math.min(lo[a], p[a]); hi[a] = Math.max(hi[a], p[a]); } };
  for (let i = 0; i < sk.jointCount; i++) add(J[16 * i + 12], J[16 * i + 13], J[16 * i + 14]);
  for (let k = 0; k < sk.effectorCount; k++) add(E[16 * k + 12], E[16 * k + 13], E[16 * k + 14]);
  for (let k = 0; k < c.goalCount; k++) add(c.targets[3 * k], c.targets[3 * k + 1], c.targets[3 * k + 2]);
  const half = Math.hypot(hi[0] - lo[0], hi[1] - lo[1], hi[2] - lo[2]) / 2;
  if (c.planar) {
    // race lanes are small: frame the chain and its target, a little more than tightly, with the
    // view's centre raised so that the picture sits below the lane's caption (its top ~15 %)
    const r = Math.max(half * 1.45, reach * 0.3);
    vp.setView('top');
    vp.frame((lo[0] + hi[0]) / 2, (lo[1] + hi[1]) / 2 + 0.2 * r, (lo[2] + hi[2]) / 2, r);
    return;
  }
  vp.setView('3d');
  vp.frame((lo[0] + hi[0]) / 2, (lo[1] + hi[1]) / 2, (lo[2] + hi[2]) / 2, Math.max(half * 1.2, reach * 0.3));
}
