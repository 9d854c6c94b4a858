/**
 * One chain's scene: ground grid, world axes, lights, the chain, its targets and the overlays that
 * explain the current iteration. The app hands it what the core computed (`LaneInput`) once per
 * frame; `sync` copies that into the three.js objects without allocating.
 */
import * as THREE from 'three';
import type { Skeleton } from '../core/chain/skeleton';
import type { CcdSubstep, Obstacle } from '../core/ik/types';
import { ChainMeshes } from './chainMeshes';
import { CcdOverlay, EllipsoidOverlay, FabrikOverlay, JacobianOverlay, ObstacleMeshes, TargetMarkers, TrailOverlay } from './overlays';
import type { Palette } from './palette';

/** What to draw for one lane, all computed by the core (plain data, reused between frames). */
export interface LaneInput {
  skeleton: Skeleton;
  /** 3 numbers per goal (world, metres) */
  targets: Float64Array;
  /** 9 per goal (row-major rotation) when the goals are poses, else null */
  rotations: Float64Array | null;
  showTargets: boolean;
  /** the CCD sub-step to explain, and how its joint moved (CcdMotion) */
  ccd: CcdSubstep | null;
  ccdMotion: number;
  /** the Jacobian step to explain: J (m×n), e (m); rows r0..r0+2 belong to effector `jacobianEffector` */
  jacobian: { J: Float64Array; m: number; n: number; e: Float64Array } | null;
  jacobianEffector: number;
  jacobianRow0: number;
  showColumns: boolean;
  /** manipulability ellipsoid: U (3×3 row-major) and σ (3) of the position Jacobian, at `ellipsoidEffector` */
  ellipsoid: { U: Float64Array; sigma: Float64Array } | null;
  ellipsoidEffector: number;
  /** trail: xyz triples, count, and which point is the current iteration */
  trail: Float64Array | null;
  trailCount: number;
  trailHighlight: number;
  /** FABRIK's forward-pass points */
  fabrik: Float64Array | null;
  showAxes: boolean;
  /** the target the keyboard and the gizmo move (drawn with a larger halo when there are several) */
  selected: number;
}

interface SceneLabel { text: string; position: THREE.Vector3; visible: boolean; kind: string }

/** A round grid size: 1, 2 or 5 × 10ⁿ. */
function nice(x: number): number {
  const p = Math.pow(10, Math.floor(Math.log10(x)));
  const f = x / p;
  return (f <= 1 ? 1 : f <= 2 ? 2 : f <= 5 ? 5 : 10) * p;
}

/**
 * The ground grid on the XY plane (the world is Z-up), one short segment per cell edge: long lines
 * that pass behind the camera are clipped badly by some software rasterisers, short ones are not.
 */
const gridMaterial = /* @__PURE__ */ new THREE.LineBasicMaterial({ vertexColors: true });

function groundGrid(cell: number, divisions: number, center: number, color: number): THREE.LineSegments {
  const half = (cell * divisions) / 2;
  const pos: number[] = [], col: number[] = [];
  const c1 = new THREE.Color(center), c2 = new THREE.Color(color);
  for (let i = 0; i <= divisions; i++) {
    const k = -half + i * cell;
    const c = Math.abs(k) < cell * 1e-6 ? c1 : c2;
    for (let j = 0; j < divisions; j++) {
      const a = -half + j * cell, b = a + cell;
      pos.push(a, k, 0, b, k, 0, k, a, 0, k, b, 0);
      for (let n = 0; n < 4; n++) col.push(c.r, c.g, c.b);
    }
  }
  const g = new THREE.BufferGeometry();
  g.setAttribute('position', new THREE.Float32BufferAttribute(pos, 3));
  g.setAttribute('color', new THREE.Float32BufferAttribute(col, 3));
  return new THREE.LineSegments(g, gridMaterial);
}

export class ChainScene {
  readonly scene = new THREE.Scene();
  private readonly decor = new THREE.Group();
  chain: ChainMeshes | null = null;
  targets: TargetMarkers | null = null;
  private ccd: CcdOverlay | null = null;
  private jacobian: JacobianOverlay | null = null;
  private ellipsoid: EllipsoidOverlay | null = null;
  private trail: TrailOverlay | null = null;
  private fabrik: FabrikOverlay | null = null;
  private readonly obstacles: ObstacleMeshes;
  /** labels for the DOM layer: [0] the CCD angle; [1..] targets (multi-effector) */
  readonly labels: SceneLabel[] = [];
  private skeleton: Skeleton | null = null;

  constructor(private palette: Palette) {
    this.scene.background = new THREE.Color(palette.background);
    const hemi = new THREE.HemisphereLight(0xffffff, 0x9aa5b5, 2.2);
    hemi.position.set(0, 0, 1);
    const sun = new THREE.DirectionalLight(0xffffff, 1.7);
    sun.position.set(2, -3, 5);
    this.scene.add(hemi, sun, this.decor);
    this.obstacles = new ObstacleMeshes(palette);
    this.scene.add(this.obstacles.group);
    this.labels.push({ text: '', position: new THREE.Vector3(), visible: false, kind: 'angle' });
  }

  get reach(): number { return this.chain?.reach ?? 1; }
  get unit(): number { return this.chain?.unit ?? 0.05; }

  /** Builds the meshes for a (new) chain with `goalCount` targets. */
  setChain(sk: Skeleton, goalCount: number, obstacles: readonly Obstacle[]): void {
    this.disposeChain();
    this.skeleton = sk;
    const chain = new ChainMeshes(sk, this.palette);
    this.chain = chain;
    const u = chain.unit;
    this.targets = new TargetMarkers(this.palette, u * 0.95, goalCount);
    this.ccd = new CcdOverlay(this.palette, u);
    this.jacobian = new JacobianOverlay(this.palette, u);
    this.ellipsoid = new EllipsoidOverlay(this.palette, u * 0.12);
    this.trail = new TrailOverlay(this.palette, u * 0.28);
    this.fabrik = new FabrikOverlay(this.palette, u * 0.35);
    this.scene.add(chain.group, this.targets.group, this.ccd.group, this.jacobian.group, this.ellipsoid.mesh, this.trail.group, this.fabrik.group);
    this.setObstacles(obstacles);
    this.labels.length = 1;
    for (let k = 0; k < goalCount; k++) this.labels.push({ text: sk.effectorNames[k] ?? `target ${k + 1}`, position: new THREE.Vector3(), visible: false, kind: 'target' });
    this.buildDecor(chain.reach);
  }

  setObstacles(obstacles: readonly Obstacle[]): void { this.obstacles.set(obstacles); }
  /** The same obstacles moved or resized (no new meshes). */
  moveObstacles(obstacles: readonly Obstacle[]): void { this.obstacles.move(obstacles); }

  /** Fades the far grid into the background (near/far distances from the camera, metres). */
  setFog(near: number, far: number): void {
    this.scene.fog = new THREE.Fog(this.palette.background, near, far);
  }

  /** Display scales for the Jacobian arrows and the ellipsoid (metres per m/rad). */
  setScales(columnScale: number, ellipsoidScale: number): void {
    if (this.jacobian) this.jacobian.scale = columnScale;
    if (this.ellipsoid) this.ellipsoid.scale = ellipsoidScale;
  }

  setPalette(p: Palette): void {
    this.palette = p;
    (this.scene.background as THREE.Color).set(p.background);
    if (this.scene.fog) (this.scene.fog as THREE.Fog).color.set(p.background);
    // the meshes take the new colours when the owner calls setChain again
  }

  private buildDecor(reach: number): void {
    for (const c of [...this.decor.children]) {
      this.decor.remove(c);
      // the grid's own material is kept (its program stays compiled); geometries go
      if (c instanceof THREE.AxesHelper) c.dispose();
      else (c as THREE.Mesh).geometry?.dispose();
    }
    const cell = nice(reach / 5);
    const divisions = Math.max(4, Math.min(120, 2 * Math.ceil((reach * 4) / cell)));
    const grid = groundGrid(cell, divisions, this.palette.gridCenter, this.palette.grid);
    grid.position.z = -1e-4 * reach;
    const axes = new THREE.AxesHelper(reach * 0.22);
    (axes.material as THREE.LineBasicMaterial).depthTest = false;
    axes.renderOrder = 1;
    this.decor.add(grid, axes);
  }

  /** Copies one frame's data into the scene. Allocates nothing. */
  sync(input: LaneInput, camera: THREE.Camera): void {
    const chain = this.chain;
    if (!chain || !this.targets || !this.ccd || !this.jacobian || !this.ellipsoid || !this.trail || !this.fabrik) return;
    const sk = input.skeleton;
    chain.showAxes = input.showAxes;
    chain.update(sk);
    this.targets.group.visible = input.showTargets;
    this.targets.selected = input.selected;
    if (input.showTargets) this.targets.update(input.targets, input.rotations, camera);
    const angleLabel = this.labels[0];
    if (input.ccd) {
      this.ccd.update(input.ccd, input.ccdMotion);
      angleLabel.visible = this.ccd.labelVisible;
      angleLabel.position.copy(this.ccd.labelAt);
    } else {
      this.ccd.hide();
      angleLabel.visible = false;
    }
    const E = sk.effectorFrame;
    if (input.jacobian) {
      const b = 16 * input.jacobianEffector;
      this.jacobian.update(input.jacobian.J, input.jacobian.m, input.jacobian.n, input.jacobianRow0, E, b, input.jacobian.e, input.showColumns);
    } else this.jacobian.hide();
    if (input.ellipsoid) {
      const b = 16 * input.ellipsoidEffector;
      this.ellipsoid.update(input.ellipsoid.U, input.ellipsoid.sigma, E, b);
    } else this.ellipsoid.hide();
    if (input.trail) this.trail.update(input.trail, input.trailCount, input.trailHighlight);
    else this.trail.group.visible = false;
    if (input.fabrik) this.fabrik.update(input.fabrik);
    else this.fabrik.hide();
    const multi = input.targets.length > 3;
    for (let k = 1; k < this.labels.length; k++) {
      const l = this.labels[k];
      l.visible = multi && input.showTargets;
      const o = 3 * (k - 1);
      l.position.set(input.targets[o], input.targets[o + 1], input.targets[o + 2]);
    }
  }

  private disposeChain(): void {
    for (const o of [this.chain, this.targets, this.ccd, this.jacobian, this.ellipsoid, this.trail, this.fabrik]) {
      if (!o) continue;
      const obj = o instanceof EllipsoidOverlay ? o.mesh : (o as { group: THREE.Object3D }).group;
      this.scene.remove(obj);
      o.dispose();
    }
    this.chain = this.targets = this.ccd = this.jacobian = this.ellipsoid = this.trail = this.fabrik = null;
  }

  dispose(): void {
    this.disposeChain();
    this.obstacles.dispose();
    this.buildDecor(1);
  }
}
