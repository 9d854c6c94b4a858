/** Test helpers: load the shipped chains and generate random chains for property tests. */
import { readFileSync, readdirSync } from 'node:fs';
import { join } from 'node:path';
import fc from 'fast-check';
import type { ChainDescription, JointDescription, JointType, Vec3Tuple } from '../../src/core/chain/types';
import { JOINT_DOF } from '../../src/core/chain/types';

export const CHAIN_DIR = join(__dirname, '..', '..', 'public', 'chains');

export function loadChain(name: string): ChainDescription {
  return JSON.parse(readFileSync(join(CHAIN_DIR, `${name}.json`), 'utf8')) as ChainDescription;
}

export function chainNames(): string[] {
  return readdirSync(CHAIN_DIR).filter((f) => f.endsWith('.json')).map((f) => f.replace(/\.json$/, '')).sort();
}

const finite = (lo: number, hi: number) => fc.double({ min: lo, max: hi, noNaN: true, noDefaultInfinity: true });
const vec = (lo: number, hi: number) => fc.tuple(finite(lo, hi), finite(lo, hi), finite(lo, hi)) as fc.Arbitrary<Vec3Tuple>;
const unitAxis = vec(-1, 1).filter((a) => Math.hypot(...a) > 0.2);
const MOVING: JointType[] = ['revolute', 'prismatic', 'cylindrical', 'planar', 'screw', 'spherical', 'fixed'];

export interface ArbChainOptions { minJoints?: number; maxJoints?: number; types?: JointType[]; tree?: boolean; limits?: boolean }

/** Random chains (trees when `tree`): random types, axes, origins, optional limits; 1–3 effectors. */
export function arbChain(opts: ArbChainOptions = {}): fc.Arbitrary<ChainDescription> {
  const { minJoints = 1, maxJoints = 8, types = MOVING, tree = true, limits = false } = opts;
  const joint = fc.record({
    type: fc.constantFrom(...types),
    xyz: vec(-1, 1),
    rpy: vec(-Math.PI, Math.PI),
    axis: unitAxis,
    pitch: finite(-0.3, 0.3),
    parentPick: fc.double({ min: 0, max: 1, noNaN: true, maxExcluded: true }),
    lim: fc.array(fc.tuple(finite(-2, 0), finite(0, 2)), { minLength: 3, maxLength: 3 }),
  });
  return fc
    .record({
      joints: fc.array(joint, { minLength: minJoints, maxLength: maxJoints }),
      effectors: fc.array(fc.record({ at: fc.double({ min: 0, max: 1, noNaN: true, maxExcluded: true }), xyz: vec(-1, 1), rpy: vec(-Math.PI, Math.PI) }), { minLength: 1, maxLength: 3 }),
    })
    .map(({ joints, effectors }) => {
      const js: JointDescription[] = joints.map((j, i) => {
        const parent = i === 0 ? null : tree ? `j${Math.floor(j.parentPick * i)}` : `j${i - 1}`;
        const d: JointDescription = { name: `j${i}`, parent, type: j.type, origin: { xyz: j.xyz, rpy: j.rpy }, axis: j.axis };
        if (j.type === 'screw') d.pitch = j.pitch;
        if (limits && JOINT_DOF[j.type] > 0) d.limits = j.lim.slice(0, JOINT_DOF[j.type]) as [number, number][];
        return d;
      });
      return {
        format: 'kinematics-chain/1' as const,
        name: 'random',
        joints: js,
        effectors: effectors.map((e, k) => ({ name: `e${k}`, parent: `j${tree ? Math.floor(e.at * js.length) : js.length - 1}`, origin: { xyz: e.xyz, rpy: e.rpy } })),
      };
    });
}

/** Random joint variables for a chain with `dof` variables. */
export const arbQ = (dof: number, range = Math.PI) => fc.array(finite(-range, range), { minLength: dof, maxLength: dof });

/**
 * A serial chain of revolute joints with the given link lengths along x, straight along +x at q = 0:
 * joint i at x = l₀ + … + lᵢ₋₁ turning about axisOf(i) (default z: a planar chain), the effector `tip`
 * lᵢ beyond the last joint.
 */
export function serialChain(lengths: number[], axisOf: (i: number) => Vec3Tuple = () => [0, 0, 1]): ChainDescription {
  const n = lengths.length;
  return {
    format: 'kinematics-chain/1', name: 'generated',
    joints: lengths.map((_, i) => ({ name: `j${i}`, parent: i ? `j${i - 1}` : null, type: 'revolute' as const, origin: { xyz: [i ? lengths[i - 1] : 0, 0, 0], rpy: [0, 0, 0] }, axis: axisOf(i) })),
    effectors: [{ name: 'tip', parent: `j${n - 1}`, origin: { xyz: [lengths[n - 1], 0, 0], rpy: [0, 0, 0] } }],
  };
}

/** The snakes' axes: z, y, z, y, … */
export const snakeAxis = (i: number): Vec3Tuple => (i % 2 ? [0, 1, 0] : [0, 0, 1]);
