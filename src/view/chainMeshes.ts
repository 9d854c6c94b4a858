/**
 * The chain as three.js objects: one glyph per joint type (so each type is recognisable), links as
 * directional bones from root to tip, effectors, and joint axes on demand.
 *
 * Everything is instanced (one draw call per glyph part, whatever the chain's length) and every
 * instance matrix is the core's world frame (Skeleton.jointFrame / linkFrame / effectorFrame) times a
 * fixed glyph placement chosen once per chain. `update()` allocates nothing.
 *
 * Glyphs (geometry built along +Z = the joint axis, unit size, scaled by `unit`):
 *   revolute     a hinge: a cylinder along the axis on a thin axle
 *   prismatic    a square sleeve (fixed part) and a carriage that slides with the joint
 *   cylindrical  a long round sleeve and a ring that turns and slides on it
 *   screw        a helix around a rod and a hexagonal nut that rides it
 *   planar       a flat plate normal to the axis and a puck that moves on it
 *   spherical    a ball in a socket ring
 *   fixed        a small cube
 */
import * as THREE from 'three';
import type { Skeleton } from '../core/chain/skeleton';
import type { JointType } from '../core/chain/types';
import type { Palette } from './palette';
import { hideInstance, mulAffine, writePoint, writeSegmentBetween } from './matrices';
import { lit, line, withInstanceColor } from './materials';

type FrameKind = 'joint' | 'link';

interface PartSpec { geometry: () => THREE.BufferGeometry; frame: FrameKind; accent?: boolean; opacity?: number }

const alongZ = (g: THREE.BufferGeometry) => g.rotateX(Math.PI / 2);

function helixGeometry(): THREE.BufferGeometry {
  class Helix extends THREE.Curve<THREE.Vector3> {
    constructor() { super(); }
    override getPoint(t: number, out = new THREE.Vector3()) {
      const turns = 3.5, a = t * turns * 2 * Math.PI;
      return out.set(0.95 * Math.cos(a), 0.95 * Math.sin(a), -1.6 + 3.2 * t);
    }
  }
  return new THREE.TubeGeometry(new Helix(), 120, 0.17, 6, false);
}

const PARTS: Record<JointType, PartSpec[]> = {
  revolute: [
    { geometry: () => alongZ(new THREE.CylinderGeometry(1, 1, 2.0, 28)), frame: 'link' },
    { geometry: () => alongZ(new THREE.CylinderGeometry(0.38, 0.38, 3.0, 16)), frame: 'joint', accent: true },
  ],
  prismatic: [
    { geometry: () => new THREE.BoxGeometry(1.25, 1.25, 3.6), frame: 'joint', opacity: 0.55 },
    { geometry: () => new THREE.BoxGeometry(0.85, 0.85, 1.1), frame: 'link', accent: true },
  ],
  cylindrical: [
    { geometry: () => alongZ(new THREE.CylinderGeometry(0.62, 0.62, 3.8, 24)), frame: 'joint', opacity: 0.7 },
    { geometry: () => new THREE.TorusGeometry(1.0, 0.3, 12, 32), frame: 'link', accent: true },
  ],
  screw: [
    { geometry: helixGeometry, frame: 'joint' },
    { geometry: () => alongZ(new THREE.CylinderGeometry(0.4, 0.4, 3.6, 12)), frame: 'joint', accent: true },
    { geometry: () => alongZ(new THREE.CylinderGeometry(1.15, 1.15, 0.6, 6)), frame: 'link' },
  ],
  planar: [
    { geometry: () => new THREE.BoxGeometry(3.4, 3.4, 0.2), frame: 'joint', opacity: 0.6 },
    { geometry: () => alongZ(new THREE.CylinderGeometry(0.9, 0.9, 0.6, 24)), frame: 'link', accent: true },
  ],
  spherical: [
    { geometry: () => new THREE.SphereGeometry(1.05, 28, 16), frame: 'link' },
    { geometry: () => new THREE.TorusGeometry(1.12, 0.2, 10, 36), frame: 'joint', accent: true },
  ],
  fixed: [{ geometry: () => new THREE.BoxGeometry(1.1, 1.1, 1.1), frame: 'link' }],
};

/** An octahedral bone along +Y from 0 to 1, widest (radius 1) at 18 % of its length: points root → tip. */
function boneGeometry(): THREE.BufferGeometry {
  const w = 0.18;
  const v = [0, 0, 0, 1, w, 0, 0, w, 1, -1, w, 0, 0, w, -1, 0, 1, 0];
  const idx = [0, 2, 1, 0, 3, 2, 0, 4, 3, 0, 1, 4, 5, 1, 2, 5, 2, 3, 5, 3, 4, 5, 4, 1];
  const g = new THREE.BufferGeometry();
  g.setAttribute('position', new THREE.Float32BufferAttribute(v, 3));
  g.setIndex(idx);
  const flat = g.toNonIndexed();
  flat.computeVertexNormals();
  g.dispose();
  return flat;
}

interface Part { mesh: THREE.InstancedMesh; frame: FrameKind; joints: Int32Array }

/** The accent colour of a joint type: the light accent tinted a quarter towards the type's hue. */
function accentOf(accent: number, hue: number): number {
  return new THREE.Color(accent).lerp(new THREE.Color(hue), 0.25).getHex();
}

/** Characteristic sizes of a chain, from its description (metres). */
function chainScale(sk: Skeleton): { reach: number; unit: number } {
  let reach = 0;
  for (let k = 0; k < sk.effectorCount; k++) reach = Math.max(reach, sk.reachUpperBound(k));
  const lengths: number[] = [];
  for (let i = 0; i < sk.jointCount; i++) {
    if (sk.parent[i] < 0) continue;
    const o = 16 * i;
    const l = Math.hypot(sk.origin[o + 12], sk.origin[o + 13], sk.origin[o + 14]);
    if (l > 1e-9) lengths.push(l);
  }
  for (let k = 0; k < sk.effectorCount; k++) {
    const o = 16 * k;
    const l = Math.hypot(sk.effectorOrigin[o + 12], sk.effectorOrigin[o + 13], sk.effectorOrigin[o + 14]);
    if (l > 1e-9) lengths.push(l);
  }
  lengths.sort((a, b) => a - b);
  if (!(reach > 1e-6) || !Number.isFinite(reach)) reach = 1;
  const median = lengths.length ? lengths[lengths.length >> 1] : reach / 4;
  const unit = Math.min(Math.max(0.18 * median, 0.009 * reach), 0.05 * reach);
  return { reach, unit };
}

export class ChainMeshes {
  readonly group = new THREE.Group();
  readonly reach: number;
  readonly unit: number;
  private readonly parts: Part[] = [];
  /** per joint: the glyph placement R(ẑ → axis)·S(unit), in the joint's frame */
  private readonly local: Float64Array;
  private readonly bones: THREE.InstancedMesh;
  /** per bone: [from joint, to joint] or [from joint, −1 − effector] */
  private readonly boneEnds: Int32Array;
  private readonly effectors: THREE.InstancedMesh;
  private readonly axisLines: THREE.LineSegments;
  private readonly boneRadius: number;
  private readonly disposables: { dispose(): void }[] = [];

  constructor(sk: Skeleton, palette: Palette) {
    const { reach, unit } = chainScale(sk);
    this.reach = reach;
    this.unit = unit;
    this.boneRadius = unit * 0.62 * palette.stroke;
    const nJ = sk.jointCount;

    // glyph placement per joint: rotate +Z onto the joint's axis, scale to `unit`
    this.local = new Float64Array(16 * nJ);
    const q = new THREE.Quaternion(), z = new THREE.Vector3(0, 0, 1), a = new THREE.Vector3(), m = new THREE.Matrix4();
    const s = new THREE.Vector3(unit, unit, unit), zero = new THREE.Vector3();
    for (let i = 0; i < nJ; i++) {
      a.set(sk.axis[3 * i], sk.axis[3 * i + 1], sk.axis[3 * i + 2]).normalize();
      q.setFromUnitVectors(z, a);
      m.compose(zero, q, s);
      for (let k = 0; k < 16; k++) this.local[16 * i + k] = m.elements[k];
    }

    // long chains: draw every stride-th joint's glyph so glyphs do not pile up (bones are all drawn)
    const stride = Math.max(1, Math.ceil(nJ / 160));
    const byType = new Map<JointType, number[]>();
    for (let i = 0; i < nJ; i++) {
      const t = sk.jointTypes[i];
      if (stride > 1 && i % stride !== 0 && i !== nJ - 1) continue;
      const list = byType.get(t) ?? [];
      list.push(i);
      byType.set(t, list);
    }
    for (const [type, list] of byType) {
      for (const spec of PARTS[type]) {
        const geometry = spec.geometry();
        const material = lit(spec.accent ? accentOf(palette.jointAccent, palette.joint[type]) : palette.joint[type], spec.opacity ?? 1);
        const mesh = withInstanceColor(new THREE.InstancedMesh(geometry, material, list.length));
        mesh.frustumCulled = false;
        mesh.name = `joint-${type}`;
        this.parts.push({ mesh, frame: spec.frame, joints: Int32Array.from(list) });
        this.group.add(mesh);
        this.disposables.push(geometry);
      }
    }

    // bones: parent's moved frame → child's joint frame; joint → effector
    const ends: number[] = [];
    for (let i = 0; i < nJ; i++) if (sk.parent[i] >= 0) ends.push(sk.parent[i], i);
    for (let k = 0; k < sk.effectorCount; k++) ends.push(sk.effectorParent[k], -1 - k);
    this.boneEnds = Int32Array.from(ends);
    const boneGeo = boneGeometry();
    // flat facets come from the non-indexed geometry's face normals (no flatShading: one program less)
    const boneMat = lit(palette.bone, 1, 25);
    this.bones = withInstanceColor(new THREE.InstancedMesh(boneGeo, boneMat, Math.max(1, ends.length / 2)));
    this.bones.count = ends.length / 2;
    this.bones.frustumCulled = false;
    this.bones.name = 'bones';
    this.group.add(this.bones);
    this.disposables.push(boneGeo);

    const effGeo = new THREE.SphereGeometry(1, 24, 14);
    const effMat = lit(palette.effector, 1, 60);
    this.effectors = withInstanceColor(new THREE.InstancedMesh(effGeo, effMat, Math.max(1, sk.effectorCount)));
    this.effectors.count = sk.effectorCount;
    this.effectors.frustumCulled = false;
    this.effectors.name = 'effectors';
    this.group.add(this.effectors);
    this.disposables.push(effGeo);

    const axisGeo = new THREE.BufferGeometry();
    axisGeo.setAttribute('position', new THREE.BufferAttribute(new Float32Array(6 * nJ), 3).setUsage(THREE.DynamicDrawUsage));
    const axisMat = line(palette.axis);
    this.axisLines = new THREE.LineSegments(axisGeo, axisMat);
    this.axisLines.frustumCulled = false;
    this.axisLines.visible = false;
    this.group.add(this.axisLines);
    this.disposables.push(axisGeo);

    this.update(sk);
  }

  set showAxes(v: boolean) { this.axisLines.visible = v; }
  get showAxes(): boolean { return this.axisLines.visible; }

  /** Copies the core's frames into the instances. Allocates nothing. */
  update(sk: Skeleton): void {
    const { jointFrame: J, linkFrame: L, effectorFrame: E } = sk;
    for (let p = 0; p < this.parts.length; p++) {
      const part = this.parts[p];
      const arr = part.mesh.instanceMatrix.array as Float32Array;
      const F = part.frame === 'joint' ? J : L;
      for (let n = 0; n < part.joints.length; n++) {
        const i = part.joints[n];
        mulAffine(arr, 16 * n, F, 16 * i, this.local, 16 * i);
      }
      part.mesh.instanceMatrix.needsUpdate = true;
    }

    const bones = this.bones.instanceMatrix.array as Float32Array;
    const ends = this.boneEnds, r = this.boneRadius;
    for (let b = 0; b < ends.length / 2; b++) {
      const from = 16 * ends[2 * b], to = ends[2 * b + 1];
      const T = to >= 0 ? J : E, t = to >= 0 ? 16 * to : 16 * (-1 - to);
      writeSegmentBetween(bones, 16 * b, L, from, T, t, r);
    }
    this.bones.instanceMatrix.needsUpdate = true;

    const eff = this.effectors.instanceMatrix.array as Float32Array;
    const er = this.unit * 0.78;
    for (let k = 0; k < sk.effectorCount; k++) writePoint(eff, 16 * k, E[16 * k + 12], E[16 * k + 13], E[16 * k + 14], er);
    this.effectors.instanceMatrix.needsUpdate = true;

    if (this.axisLines.visible) {
      const pos = this.axisLines.geometry.getAttribute('position') as THREE.BufferAttribute;
      const arr = pos.array as Float32Array;
      const h = this.unit * 4;
      for (let i = 0; i < sk.jointCount; i++) {
        const f = 16 * i, lx = sk.axis[3 * i], ly = sk.axis[3 * i + 1], lz = sk.axis[3 * i + 2];
        // the axis in world coordinates: the core's joint frame applied to the local axis
        const ax = J[f] * lx + J[f + 4] * ly + J[f + 8] * lz;
        const ay = J[f + 1] * lx + J[f + 5] * ly + J[f + 9] * lz;
        const az = J[f + 2] * lx + J[f + 6] * ly + J[f + 10] * lz;
        const ox = J[f + 12], oy = J[f + 13], oz = J[f + 14];
        arr[6 * i] = ox - ax * h; arr[6 * i + 1] = oy - ay * h; arr[6 * i + 2] = oz - az * h;
        arr[6 * i + 3] = ox + ax * h; arr[6 * i + 4] = oy + ay * h; arr[6 * i + 5] = oz + az * h;
      }
      pos.needsUpdate = true;
    }
  }

  /** Hides every instance (used while no skeleton is loaded). */
  hide(): void {
    for (const part of this.parts) {
      const arr = part.mesh.instanceMatrix.array as Float32Array;
      for (let n = 0; n < part.joints.length; n++) hideInstance(arr, 16 * n);
    }
  }

  dispose(): void {
    for (const d of this.disposables) d.dispose();
    this.group.clear();
  }
}
