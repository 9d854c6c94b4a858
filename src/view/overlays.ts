/**
 * Overlays that explain an iteration, drawn from the trace the solver returned (src/core/ik/types.ts
 * StepTrace): CCD's pivot, vectors and angle arc; the Jacobian's columns and the error vector; the
 * manipulability ellipsoid; the effector's trail; targets; obstacles. Every buffer is allocated when
 * the chain is loaded; `update` calls write into them and allocate nothing.
 */
import * as THREE from 'three';
import type { CcdSubstep, Obstacle } from '../core/ik/types';
import { ArrowSet } from './arrows';
import type { Palette } from './palette';
import { writePoint } from './matrices';
import { flat, line, lit, withInstanceColor } from './materials';

const ARC_SEGMENTS = 48;

/** A geometry whose positions (xyz triples in `positions`) are rewritten every frame. */
function dynamicGeometry(positions: Float32Array): THREE.BufferGeometry {
  const g = new THREE.BufferGeometry();
  g.setAttribute('position', new THREE.BufferAttribute(positions, 3).setUsage(THREE.DynamicDrawUsage));
  return g;
}

/** A flat sector (pie slice) plus a ribbon along its rim, in the plane normal to a hinge axis. */
class ArcMesh {
  readonly group = new THREE.Group();
  private readonly fill: THREE.Mesh;
  private readonly rim: THREE.Mesh;
  private readonly fillPos: Float32Array;
  private readonly rimPos: Float32Array;

  constructor(color: number, fillOpacity: number, rimOpacity: number) {
    this.fillPos = new Float32Array(3 * (ARC_SEGMENTS + 2));
    const fillGeo = dynamicGeometry(this.fillPos);
    const idx: number[] = [];
    for (let s = 0; s < ARC_SEGMENTS; s++) idx.push(0, s + 1, s + 2);
    fillGeo.setIndex(idx);
    this.fill = new THREE.Mesh(fillGeo, flat(color, fillOpacity));
    this.rimPos = new Float32Array(3 * 2 * (ARC_SEGMENTS + 1));
    const rimGeo = dynamicGeometry(this.rimPos);
    const ridx: number[] = [];
    for (let s = 0; s < ARC_SEGMENTS; s++) ridx.push(2 * s, 2 * s + 1, 2 * s + 2, 2 * s + 1, 2 * s + 3, 2 * s + 2);
    rimGeo.setIndex(ridx);
    this.rim = new THREE.Mesh(rimGeo, flat(color, rimOpacity));
    for (const m of [this.fill, this.rim]) { m.frustumCulled = false; this.group.add(m); }
  }

  /**
   * The arc about axis a (unit) through centre o, from direction u (unit, ⟂ a) turning by `angle`
   * radians (right-handed about a), radius R, rim width w: P = [ox, oy, oz, ax, ay, az, ux, uy, uz,
   * angle, R, w] (numbers in a typed array: a call does not box them).
   */
  set(P: Float64Array, showFill: boolean): void {
    const ox = P[0], oy = P[1], oz = P[2], ax = P[3], ay = P[4], az = P[5], ux = P[6], uy = P[7], uz = P[8];
    const angle = P[9], R = P[10], w = P[11];
    const vx = ay * uz - az * uy, vy = az * ux - ax * uz, vz = ax * uy - ay * ux; // a × u
    const f = this.fillPos, r = this.rimPos;
    f[0] = ox; f[1] = oy; f[2] = oz;
    for (let s = 0; s <= ARC_SEGMENTS; s++) {
      const phi = (angle * s) / ARC_SEGMENTS, c = Math.cos(phi), si = Math.sin(phi);
      const dx = c * ux + si * vx, dy = c * uy + si * vy, dz = c * uz + si * vz;
      f[3 + 3 * s] = ox + R * dx; f[4 + 3 * s] = oy + R * dy; f[5 + 3 * s] = oz + R * dz;
      const ri = R - w;
      r[6 * s] = ox + ri * dx; r[6 * s + 1] = oy + ri * dy; r[6 * s + 2] = oz + ri * dz;
      r[6 * s + 3] = ox + R * dx; r[6 * s + 4] = oy + R * dy; r[6 * s + 5] = oz + R * dz;
    }
    (this.fill.geometry.getAttribute('position') as THREE.BufferAttribute).needsUpdate = true;
    (this.rim.geometry.getAttribute('position') as THREE.BufferAttribute).needsUpdate = true;
    this.fill.visible = showFill;
    this.group.visible = true;
  }

  dispose(): void {
    for (const m of [this.fill, this.rim]) m.geometry.dispose();
  }
}

/** How a CCD update moved its joint (from the CCD workspace's update kinds). */
export const CcdMotion = { Hinge: 0, Slide: 1, Screw: 2, Ball: 3 } as const;

export class CcdOverlay {
  readonly group = new THREE.Group();
  private readonly pivotRing: THREE.Mesh;
  private readonly arrows: ArrowSet;
  private readonly applied: ArcMesh;
  private readonly desired: ArcMesh;
  private readonly stop: THREE.Mesh;
  /** world position for the angle label, and whether the turn was clamped */
  readonly labelAt = new THREE.Vector3();
  labelVisible = false;
  /** the arcs' parameters (ArcMesh.set) */
  private readonly arc = new Float64Array(12);

  constructor(private readonly palette: Palette, private readonly unit: number) {
    const ringGeo = new THREE.TorusGeometry(1.75, 0.22, 10, 40);
    this.pivotRing = new THREE.Mesh(ringGeo, flat(palette.pivot));
    this.pivotRing.matrixAutoUpdate = false;
    this.arrows = new ArrowSet(3, unit * 0.2 * palette.stroke);
    this.applied = new ArcMesh(palette.arc, 0.4, 1);
    this.desired = new ArcMesh(palette.clamp, 0, 0.7);
    this.stop = new THREE.Mesh(new THREE.BoxGeometry(1, 1, 1), flat(palette.clamp));
    this.stop.matrixAutoUpdate = false;
    this.group.add(this.pivotRing, this.arrows.group, this.applied.group, this.desired.group, this.stop);
    this.group.visible = false;
  }

  hide(): void { this.group.visible = false; this.labelVisible = false; }

  /** Draws one CCD sub-step: pivot, pivot → effector, pivot → target, and the turn (or slide). */
  update(s: CcdSubstep, motion: number): void {
    this.group.visible = true;
    const ox = s.pivot[0], oy = s.pivot[1], oz = s.pivot[2], ax = s.axis[0], ay = s.axis[1], az = s.axis[2];
    const rx = s.effector[0] - ox, ry = s.effector[1] - oy, rz = s.effector[2] - oz;
    const dx = s.target[0] - ox, dy = s.target[1] - oy, dz = s.target[2] - oz;
    const u = this.unit;
    const p = this.palette;

    // the pivot ring, normal to the axis (a rotation taking +Z to a, scaled by unit)
    const m = this.pivotRing.matrix.elements;
    basisFromZ(m, s.axis, u);
    m[12] = ox; m[13] = oy; m[14] = oz;
    this.pivotRing.matrixWorldNeedsUpdate = true;

    const A = this.arrows.arrow;
    A[0] = ox; A[1] = oy; A[2] = oz;
    A[3] = rx; A[4] = ry; A[5] = rz;
    this.arrows.put(0, p.toEffector);
    A[3] = dx; A[4] = dy; A[5] = dz;
    this.arrows.put(1, p.toTarget);
    if (motion === CcdMotion.Slide) {
      // the slide, drawn at the effector along the axis
      A[0] = s.effector[0]; A[1] = s.effector[1]; A[2] = s.effector[2];
      A[3] = ax * s.angle; A[4] = ay * s.angle; A[5] = az * s.angle;
      this.arrows.put(2, p.arc);
      this.arrows.commit(3);
      this.applied.group.visible = false;
      this.desired.group.visible = false;
      this.stop.visible = false;
      this.labelAt.set(s.effector[0] + ax * s.angle * 0.5, s.effector[1] + ay * s.angle * 0.5, s.effector[2] + az * s.angle * 0.5);
      this.labelVisible = true;
      return;
    }
    this.arrows.commit(2);

    // project r and d onto the plane normal to a: the arc starts along r⊥
    const ra = rx * ax + ry * ay + rz * az, da = dx * ax + dy * ay + dz * az;
    let px = rx - ra * ax, py = ry - ra * ay, pz = rz - ra * az;
    const qx = dx - da * ax, qy = dy - da * ay, qz = dz - da * az;
    let pl = Math.hypot(px, py, pz);
    const ql = Math.hypot(qx, qy, qz);
    if (pl < 1e-9) { px = qx; py = qy; pz = qz; pl = ql; }
    if (pl < 1e-9) { this.applied.group.visible = this.desired.group.visible = this.stop.visible = false; this.labelVisible = false; return; }
    px /= pl; py /= pl; pz /= pl;
    const R = Math.max(2.5 * u, 0.7 * Math.min(pl, ql > 1e-9 ? ql : pl));
    const w = Math.min(0.45 * u * p.stroke, 0.3 * R);
    const P = this.arc;
    P[0] = ox; P[1] = oy; P[2] = oz; P[3] = ax; P[4] = ay; P[5] = az; P[6] = px; P[7] = py; P[8] = pz;
    P[9] = s.angle; P[10] = R; P[11] = w;
    this.applied.set(P, true);
    const clamped = s.clampedByDamping || s.clampedByLimit;
    if (clamped && Math.abs(s.desired - s.angle) > 1e-9) {
      P[9] = s.desired; P[10] = R + 1.6 * w; P[11] = 0.6 * w;
      this.desired.set(P, false);
      // a bar across the rim where the turn was stopped
      const c = Math.cos(s.angle), sn = Math.sin(s.angle);
      const vx = ay * pz - az * py, vy = az * px - ax * pz, vz = ax * py - ay * px;
      const ex = c * px + sn * vx, ey = c * py + sn * vy, ez = c * pz + sn * vz;
      const e = this.stop.matrix.elements;
      // x along the radius (long), y along the axis, z tangent
      const tx = ay * ez - az * ey, ty = az * ex - ax * ez, tz = ax * ey - ay * ex;
      const L = 4 * w, T = 0.9 * w;
      e[0] = ex * L; e[1] = ey * L; e[2] = ez * L; e[3] = 0;
      e[4] = ax * T; e[5] = ay * T; e[6] = az * T; e[7] = 0;
      e[8] = tx * T; e[9] = ty * T; e[10] = tz * T; e[11] = 0;
      e[12] = ox + ex * (R - 0.5 * w); e[13] = oy + ey * (R - 0.5 * w); e[14] = oz + ez * (R - 0.5 * w); e[15] = 1;
      this.stop.matrixWorldNeedsUpdate = true;
      this.stop.visible = true;
    } else {
      this.desired.group.visible = false;
      this.stop.visible = false;
    }
    // the label sits just outside the middle of the arc
    const half = s.angle / 2, c = Math.cos(half), sn = Math.sin(half);
    const vx = ay * pz - az * py, vy = az * px - ax * pz, vz = ax * py - ay * px;
    const k = R + 3 * w;
    this.labelAt.set(ox + k * (c * px + sn * vx), oy + k * (c * py + sn * vy), oz + k * (c * pz + sn * vz));
    this.labelVisible = true;
  }

  dispose(): void {
    this.applied.dispose();
    this.desired.dispose();
    this.arrows.dispose();
    this.pivotRing.geometry.dispose();
    this.stop.geometry.dispose();
  }
}

/** Writes into a 4×4 (column-major) a rotation taking +Z to unit a = (a[0], a[1], a[2]), uniformly scaled by s. */
function basisFromZ(m: number[] | Float32Array, a: ArrayLike<number>, s: number): void {
  const ax = a[0], ay = a[1], az = a[2];
  const hz = 0;
  let hx = 1, hy = 0;
  if (Math.abs(ax) > 0.9) { hx = 0; hy = 1; }
  // x = normalise(h − (h·a)a), y = a × x
  const ha = hx * ax + hy * ay + hz * az;
  let xx = hx - ha * ax, xy = hy - ha * ay, xz = hz - ha * az;
  const xl = Math.hypot(xx, xy, xz);
  xx /= xl; xy /= xl; xz /= xl;
  const yx = ay * xz - az * xy, yy = az * xx - ax * xz, yz = ax * xy - ay * xx;
  m[0] = xx * s; m[1] = xy * s; m[2] = xz * s; m[3] = 0;
  m[4] = yx * s; m[5] = yy * s; m[6] = yz * s; m[7] = 0;
  m[8] = ax * s; m[9] = ay * s; m[10] = az * s; m[11] = 0;
  m[15] = 1;
}

/** The columns of J (position rows) as arrows at the effector, and the error vector e. */
export class JacobianOverlay {
  readonly group = new THREE.Group();
  readonly arrows: ArrowSet;
  /** display scale of the column arrows (metres per m/rad), shown in the legend */
  scale = 1;

  constructor(private readonly palette: Palette, unit: number, readonly capacity = 64) {
    this.arrows = new ArrowSet(capacity + 1, unit * 0.16 * palette.stroke);
    this.group.add(this.arrows.group);
    this.group.visible = false;
  }

  hide(): void { this.group.visible = false; }

  /**
   * J is m×n row-major; rows r0..r0+2 are the position rows of the effector whose world frame is
   * E[eo..eo+16); e (length m) the error, from row r0 for this effector.
   */
  update(J: Float64Array, m: number, n: number, r0: number, E: Float64Array, eo: number, e: Float64Array | null, showColumns: boolean): void {
    this.group.visible = true;
    let count = 0;
    const cols = this.palette.columns;
    const A = this.arrows.arrow, k = this.scale;
    A[0] = E[eo + 12]; A[1] = E[eo + 13]; A[2] = E[eo + 14];
    if (showColumns) {
      for (let c = 0; c < n && count < this.capacity; c++) {
        A[3] = J[r0 * n + c] * k; A[4] = J[(r0 + 1) * n + c] * k; A[5] = J[(r0 + 2) * n + c] * k;
        this.arrows.put(count++, cols[c % cols.length]);
      }
    }
    if (e && r0 + 2 < m) {
      A[3] = e[r0]; A[4] = e[r0 + 1]; A[5] = e[r0 + 2];
      this.arrows.put(count++, this.palette.error);
    }
    this.arrows.commit(count);
  }

  dispose(): void { this.arrows.dispose(); }
}

/** The manipulability ellipsoid {J q̇ : |q̇| ≤ 1} at the effector: semi-axes σᵢuᵢ (scaled). */
export class EllipsoidOverlay {
  readonly mesh: THREE.Mesh;
  private readonly outline: THREE.LineSegments;
  scale = 1;

  constructor(palette: Palette, private readonly minRadius: number) {
    this.mesh = new THREE.Mesh(
      new THREE.SphereGeometry(1, 40, 20),
      lit(palette.ellipsoid, 0.3, 60),
    );
    this.mesh.matrixAutoUpdate = false;
    this.mesh.visible = false;
    this.mesh.frustumCulled = false;
    // three principal axes as lines
    const g = new THREE.BufferGeometry();
    g.setAttribute('position', new THREE.Float32BufferAttribute([-1, 0, 0, 1, 0, 0, 0, -1, 0, 0, 1, 0, 0, 0, -1, 0, 0, 1], 3));
    this.outline = new THREE.LineSegments(g, line(palette.ellipsoid));
    this.outline.matrixAutoUpdate = false;
    this.outline.frustumCulled = false;
    this.mesh.add(this.outline);
  }

  hide(): void { this.mesh.visible = false; }

  /** U: 3×3 row-major (columns = principal directions), sigma: 3 values, at the origin of frame E[eo..eo+16). */
  update(U: Float64Array, sigma: Float64Array, E: Float64Array, eo: number): void {
    const e = this.mesh.matrix.elements;
    for (let c = 0; c < 3; c++) {
      const s = Math.max(this.minRadius, (sigma[c] || 0) * this.scale);
      e[4 * c] = U[c] * s; e[4 * c + 1] = U[3 + c] * s; e[4 * c + 2] = U[6 + c] * s; e[4 * c + 3] = 0;
    }
    e[12] = E[eo + 12]; e[13] = E[eo + 13]; e[14] = E[eo + 14]; e[15] = 1;
    this.mesh.matrixWorldNeedsUpdate = true;
    this.mesh.visible = true;
  }

  dispose(): void { this.mesh.geometry.dispose(); this.outline.geometry.dispose(); }
}

/** The effector's positions over the iterations: a dot per iteration joined by a line. */
export class TrailOverlay {
  readonly group = new THREE.Group();
  private readonly dots: THREE.InstancedMesh;
  private readonly line: THREE.Line;
  private readonly linePos: Float32Array;

  constructor(palette: Palette, private readonly radius: number, readonly capacity = 1024) {
    this.dots = withInstanceColor(new THREE.InstancedMesh(new THREE.SphereGeometry(1, 10, 6), lit(palette.trail), capacity));
    this.dots.count = 0;
    this.dots.frustumCulled = false;
    this.linePos = new Float32Array(3 * capacity);
    const g = dynamicGeometry(this.linePos);
    g.setDrawRange(0, 0);
    this.line = new THREE.Line(g, line(palette.trail, 0.7));
    this.line.frustumCulled = false;
    this.group.add(this.line, this.dots);
  }

  /**
   * points: xyz triples (the last `count` entries are drawn, oldest first); `highlight` is the index
   * of the point shown larger (the current iteration), or −1.
   */
  update(points: Float64Array, count: number, highlight: number): void {
    const n = Math.min(count, this.capacity);
    const start = count - n;
    const arr = this.dots.instanceMatrix.array as Float32Array;
    for (let i = 0; i < n; i++) {
      const b = 3 * (start + i);
      const x = points[b], y = points[b + 1], z = points[b + 2];
      this.linePos[3 * i] = x; this.linePos[3 * i + 1] = y; this.linePos[3 * i + 2] = z;
      writePoint(arr, 16 * i, x, y, z, start + i === highlight ? this.radius * 1.7 : this.radius);
    }
    this.dots.count = n;
    this.dots.instanceMatrix.needsUpdate = true;
    this.line.geometry.setDrawRange(0, n);
    (this.line.geometry.getAttribute('position') as THREE.BufferAttribute).needsUpdate = true;
    this.group.visible = n > 0;
  }

  dispose(): void {
    this.dots.geometry.dispose();
    this.dots.dispose();
    this.line.geometry.dispose();
  }
}

/** FABRIK's two passes: the joint positions after the forward (tip → root) and backward pass. */
export class FabrikOverlay {
  readonly group = new THREE.Group();
  private readonly forward: THREE.Line;
  private readonly forwardDots: THREE.InstancedMesh;
  private readonly pos: Float32Array;
  private readonly dist: Float32Array;

  constructor(palette: Palette, private readonly radius: number, readonly capacity = 2048) {
    this.pos = new Float32Array(3 * capacity);
    this.dist = new Float32Array(capacity);
    const g = dynamicGeometry(this.pos);
    // the dashes' arc length, kept up to date here (computeLineDistances would allocate every frame)
    g.setAttribute('lineDistance', new THREE.BufferAttribute(this.dist, 1).setUsage(THREE.DynamicDrawUsage));
    g.setDrawRange(0, 0);
    this.forward = new THREE.Line(g, new THREE.LineDashedMaterial({ color: palette.toEffector, dashSize: radius * 3, gapSize: radius * 2 }));
    this.forward.frustumCulled = false;
    this.forwardDots = withInstanceColor(new THREE.InstancedMesh(new THREE.SphereGeometry(1, 10, 6), lit(palette.toEffector, 0.6), capacity));
    this.forwardDots.count = 0;
    this.forwardDots.frustumCulled = false;
    this.group.add(this.forward, this.forwardDots);
    this.group.visible = false;
  }

  hide(): void { this.group.visible = false; }

  /** The forward pass's points (xyz triples). */
  update(points: Float64Array): void {
    const n = Math.min(points.length / 3, this.capacity);
    const arr = this.forwardDots.instanceMatrix.array as Float32Array;
    const stride = n > 200 ? Math.ceil(n / 200) : 1;
    let d = 0;
    for (let i = 0; i < n; i++) {
      this.pos[3 * i] = points[3 * i]; this.pos[3 * i + 1] = points[3 * i + 1]; this.pos[3 * i + 2] = points[3 * i + 2];
      if (i % stride === 0) writePoint(arr, 16 * d++, points[3 * i], points[3 * i + 1], points[3 * i + 2], this.radius);
    }
    this.forwardDots.count = d;
    this.forwardDots.instanceMatrix.needsUpdate = true;
    for (let i = 0; i < n; i++) {
      this.dist[i] = i === 0 ? 0 : this.dist[i - 1] + Math.hypot(this.pos[3 * i] - this.pos[3 * i - 3], this.pos[3 * i + 1] - this.pos[3 * i - 2], this.pos[3 * i + 2] - this.pos[3 * i - 1]);
    }
    this.forward.geometry.setDrawRange(0, n);
    (this.forward.geometry.getAttribute('position') as THREE.BufferAttribute).needsUpdate = true;
    (this.forward.geometry.getAttribute('lineDistance') as THREE.BufferAttribute).needsUpdate = true;
    this.group.visible = n > 0;
  }

  dispose(): void {
    this.forward.geometry.dispose();
    (this.forward.material as THREE.Material).dispose();
    this.forwardDots.geometry.dispose();
    this.forwardDots.dispose();
  }
}

/** One marker per goal: a ball with a halo; the selected one has a larger halo. Pose goals show axes. */
export class TargetMarkers {
  readonly group = new THREE.Group();
  readonly balls: THREE.Mesh[] = [];
  private readonly halos: THREE.Mesh[] = [];
  private readonly axes: ArrowSet;
  selected = 0;

  constructor(palette: Palette, readonly radius: number, count: number) {
    const ballGeo = new THREE.SphereGeometry(1, 24, 14);
    const haloGeo = new THREE.RingGeometry(1.35, 1.75, 40);
    for (let k = 0; k < count; k++) {
      const ball = new THREE.Mesh(ballGeo, lit(palette.target, 1, 70));
      ball.scale.setScalar(radius);
      const halo = new THREE.Mesh(haloGeo, flat(palette.targetHalo, 0.55));
      halo.scale.setScalar(radius);
      this.balls.push(ball);
      this.halos.push(halo);
      this.group.add(ball, halo);
    }
    this.axes = new ArrowSet(3 * Math.max(1, count), radius * 0.16);
    this.group.add(this.axes.group);
  }

  /** positions: 3 per goal; rotations: 9 per goal (row-major) or null; camera: halos face it. */
  update(positions: Float64Array, rotations: Float64Array | null, camera: THREE.Camera): void {
    let arrows = 0;
    for (let k = 0; k < this.balls.length; k++) {
      const x = positions[3 * k], y = positions[3 * k + 1], z = positions[3 * k + 2];
      this.balls[k].position.set(x, y, z);
      const halo = this.halos[k];
      halo.position.set(x, y, z);
      halo.quaternion.copy(camera.quaternion);
      halo.scale.setScalar(this.radius * (k === this.selected && this.balls.length > 1 ? 1.35 : 1));
      if (rotations) {
        const L = this.radius * 4.5;
        const A = this.axes.arrow;
        A[0] = x; A[1] = y; A[2] = z;
        for (let c = 0; c < 3; c++) {
          // column c of the goal's rotation: its local axis c in world coordinates (x red, y green, z blue)
          A[3] = rotations[9 * k + c] * L; A[4] = rotations[9 * k + 3 + c] * L; A[5] = rotations[9 * k + 6 + c] * L;
          this.axes.put(arrows++, c === 0 ? 0xdc2626 : c === 1 ? 0x16a34a : 0x2563eb);
        }
      }
    }
    this.axes.commit(arrows);
  }

  dispose(): void {
    this.balls[0]?.geometry.dispose();
    this.halos[0]?.geometry.dispose();
    this.axes.dispose();
  }
}

/** Obstacle spheres. */
export class ObstacleMeshes {
  readonly group = new THREE.Group();
  private readonly geo = new THREE.SphereGeometry(1, 36, 18);
  private readonly mat: THREE.MeshPhongMaterial;

  constructor(palette: Palette) {
    this.mat = lit(palette.obstacle, 0.45, 20);
  }

  set(obstacles: readonly Obstacle[]): void {
    this.group.clear();
    for (const o of obstacles) {
      const m = new THREE.Mesh(this.geo, this.mat);
      m.position.set(o.center[0], o.center[1], o.center[2]);
      m.scale.setScalar(o.radius);
      this.group.add(m);
    }
  }

  /** Moves the existing spheres to the obstacles' (same count) centres and radii. */
  move(obstacles: readonly Obstacle[]): void {
    if (obstacles.length !== this.group.children.length) { this.set(obstacles); return; }
    for (let k = 0; k < obstacles.length; k++) {
      const m = this.group.children[k], o = obstacles[k];
      m.position.set(o.center[0], o.center[1], o.center[2]);
      m.scale.setScalar(o.radius);
    }
  }

  dispose(): void { this.geo.dispose(); }
}
