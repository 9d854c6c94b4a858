/**
 * URDF (the Unified Robot Description Format of ROS, https://wiki.ros.org/urdf/XML) to the
 * `kinematics-chain/1` format. DOM-free: the command line, the tests and the page share it.
 *
 * A URDF robot is a tree of links joined by joints; each joint's `<origin>` places its frame in its
 * parent link's frame, which is the frame of the joint whose child that link is, after its motion:
 * exactly our chain's `origin` from the parent joint. So the conversion is direct:
 * - `revolute` → revolute with `<limit lower upper>`; `continuous` → revolute without limits;
 *   `prismatic` → prismatic with its limits; `fixed` → fixed; `planar` → planar (motion in the plane
 *   normal to the axis: our u, v, φ); `floating` is refused (a free body is not a kinematic chain: its
 *   six variables have no joint to turn);
 * - a missing `<origin>` is the identity, a missing `<axis>` is 1 0 0 (the specification's defaults);
 * - a revolute or prismatic joint without `<limit>` is an error, as in urdfdom; a `<limit>` without
 *   `lower` or `upper` takes the specification's 0 (a joint frozen that way gets a note);
 * - a `<mimic>` joint (a gripper's second finger) becomes a fixed joint at its offset, with a note;
 * - visual, collision, inertial, transmission, gazebo and other elements are ignored.
 * The robot's root link is the world frame: its joints have `parent: null`, with no extra joint. Joints
 * come in depth-first pre-order (a joint, its whole subtree, then its next sibling; siblings in file
 * order), so a serial arm's q is its joints in order. Every leaf link gets an effector named after it,
 * at the link's frame. Joint names are kept.
 *
 * Bad input throws UrdfError with a message naming the element, and a line number where there is one.
 */
import { XMLParser, XMLValidator } from 'fast-xml-parser';
import { CHAIN_FORMAT, type ChainDescription, type EffectorDescription, type JointDescription, type Vec3Tuple } from './types';

export class UrdfError extends Error {
  override readonly name = 'UrdfError';
  constructor(message: string, readonly line?: number) {
    super(line === undefined ? message : `${message} (line ${line})`);
  }
}

interface UrdfConversion {
  chain: ChainDescription;
  /** what the conversion changed or left out that a user should know */
  notes: string[];
}

/** A parsed element with preserveOrder: { tag: children[], ':@': attributes }. */
type Node = Record<string, unknown>;

interface UrdfJoint {
  name: string;
  type: string;
  parent: string;
  child: string;
  xyz: Vec3Tuple;
  rpy: Vec3Tuple;
  axis: Vec3Tuple;
  limit: { lower?: string; upper?: string } | null;
  mimic: { joint: string; multiplier: number; offset: number } | null;
  line?: number;
}

const ATTRIBUTES = ':@';

function tagOf(node: Node): string | undefined {
  return Object.keys(node).find((k) => k !== ATTRIBUTES && k !== '#text');
}

function attributes(node: Node): Record<string, string> {
  return (node[ATTRIBUTES] as Record<string, string> | undefined) ?? {};
}

function children(node: Node, tag: string): Node[] {
  return ((node[tag] as Node[] | undefined) ?? []).filter((c) => typeof c === 'object' && c !== null);
}

/**
 * The line of each top-level `<joint …>` and `<link …>` start tag, by name: found in the text with
 * comments blanked out, keeping only tags with a `type` (joints) so that a transmission's `<joint>`
 * does not count.
 */
function elementLines(text: string): { joint: Map<string, number>; link: Map<string, number> } {
  const clean = text.replace(/<!--[\s\S]*?-->|<!\[CDATA\[[\s\S]*?\]\]>/g, (m) => m.replace(/[^\n]/g, ' '));
  const lineAt = (index: number) => clean.slice(0, index).split('\n').length;
  const joint = new Map<string, number>(), link = new Map<string, number>();
  for (const m of clean.matchAll(/<(joint|link)\b([^>]*)>/g)) {
    const name = /\bname\s*=\s*["']([^"']*)["']/.exec(m[2])?.[1];
    if (name === undefined) continue;
    const map = m[1] === 'joint' ? joint : link;
    if (m[1] === 'joint' && !/\btype\s*=/.test(m[2])) continue;
    if (!map.has(name)) map.set(name, lineAt(m.index ?? 0));
  }
  return { joint, link };
}

function vector(value: string | undefined, fallback: Vec3Tuple, where: string, line?: number): Vec3Tuple {
  if (value === undefined) return fallback;
  const parts = value.trim().split(/\s+/);
  const numbers = parts.map(Number);
  if (parts.length !== 3 || !numbers.every(Number.isFinite)) throw new UrdfError(`${where} must be three numbers, got ${JSON.stringify(value)}`, line);
  return numbers as Vec3Tuple;
}

function number(value: string | undefined, fallback: number, where: string, line?: number): number {
  if (value === undefined) return fallback;
  const x = Number(value.trim());
  if (value.trim() === '' || !Number.isFinite(x)) throw new UrdfError(`${where} must be a number, got ${JSON.stringify(value)}`, line);
  return x;
}

/** Converts URDF text to a chain. Throws UrdfError for bad input. */
export function convertUrdf(text: string): UrdfConversion {
  if (typeof text !== 'string' || text.trim() === '') throw new UrdfError('the URDF is empty');
  const valid = XMLValidator.validate(text);
  if (valid !== true) throw new UrdfError(`not well-formed XML: ${valid.err.msg}`, valid.err.line);
  const parsed = new XMLParser({ ignoreAttributes: false, attributeNamePrefix: '', preserveOrder: true, parseAttributeValue: false, trimValues: true }).parse(text) as Node[];
  const robot = parsed.find((n) => tagOf(n) === 'robot');
  if (!robot) throw new UrdfError('not a URDF: there is no <robot> element at the top');
  const lines = elementLines(text);
  const notes: string[] = [];
  const robotName = attributes(robot).name?.trim() || 'robot';

  // links and joints, in file order
  const links = new Map<string, number | undefined>();
  const joints: UrdfJoint[] = [];
  for (const node of children(robot, 'robot')) {
    const tag = tagOf(node);
    const a = attributes(node);
    if (tag === 'link') {
      if (!a.name) throw new UrdfError('a <link> has no name', undefined);
      const line = lines.link.get(a.name);
      if (links.has(a.name)) throw new UrdfError(`two links are called "${a.name}": link names must be unique`, line);
      links.set(a.name, line);
    } else if (tag === 'joint') {
      joints.push(readJoint(node, lines.joint));
    }
  }
  const seen = new Set<string>();
  for (const j of joints) {
    if (seen.has(j.name)) throw new UrdfError(`two joints are called "${j.name}": joint names must be unique`, j.line);
    seen.add(j.name);
    if (!links.has(j.parent)) throw new UrdfError(`joint "${j.name}": its parent link "${j.parent}" does not exist`, j.line);
    if (!links.has(j.child)) throw new UrdfError(`joint "${j.name}": its child link "${j.child}" does not exist`, j.line);
  }
  if (links.size === 0) throw new UrdfError(`robot "${robotName}" has no links`);

  // the tree: each link is the child of at most one joint; one root link; no loops
  const jointOfChild = new Map<string, UrdfJoint>();
  for (const j of joints) {
    const other = jointOfChild.get(j.child);
    if (other) throw new UrdfError(`link "${j.child}" is the child of two joints, "${other.name}" and "${j.name}": a URDF is a tree (no closed loops)`, j.line);
    jointOfChild.set(j.child, j);
  }
  const roots = [...links.keys()].filter((l) => !jointOfChild.has(l));
  if (roots.length === 0) throw new UrdfError(`the joints form a loop: every link is some joint's child, so there is no root link`);
  if (roots.length > 1) throw new UrdfError(`the robot has ${roots.length} root links (${roots.slice(0, 4).map((r) => `"${r}"`).join(', ')}): every link but one must be the child of a joint`, links.get(roots[1]));
  const root = roots[0];
  const childJoints = new Map<string, UrdfJoint[]>();
  for (const j of joints) childJoints.set(j.parent, [...(childJoints.get(j.parent) ?? []), j]);

  // depth-first pre-order from the root link; a link reached twice means a loop
  const ordered: UrdfJoint[] = [];
  const reached = new Set<string>([root]);
  const visit = (link: string) => {
    for (const j of childJoints.get(link) ?? []) {
      if (reached.has(j.child)) throw new UrdfError(`joint "${j.name}" closes a loop back to link "${j.child}"`, j.line);
      reached.add(j.child);
      ordered.push(j);
      visit(j.child);
    }
  };
  visit(root);
  const unreached = joints.find((j) => !reached.has(j.child));
  if (unreached) throw new UrdfError(`joint "${unreached.name}" is part of a loop not connected to the root link "${root}"`, unreached.line);
  if (ordered.length === 0) throw new UrdfError(`robot "${robotName}" has no joints: there is nothing to move`);

  const byName = new Map(joints.map((j) => [j.name, j]));
  const out: JointDescription[] = ordered.map((j) => toJoint(j, jointOfChild.get(j.parent)?.name ?? null, byName, notes));
  const effectors: EffectorDescription[] = [];
  for (const j of ordered) {
    if ((childJoints.get(j.child) ?? []).length === 0) effectors.push({ name: j.child, parent: j.name, origin: { xyz: [0, 0, 0], rpy: [0, 0, 0] } });
  }
  if (/<(visual|collision)\b/.test(text)) notes.push('Meshes and collision shapes are not loaded: the robot is drawn as its joints and links.');
  return { chain: { format: CHAIN_FORMAT, name: robotName, joints: out, effectors } as ChainDescription, notes };
}

function readJoint(node: Node, lines: Map<string, number>): UrdfJoint {
  const a = attributes(node);
  const name = a.name;
  if (!name) throw new UrdfError('a <joint> has no name');
  const line = lines.get(name);
  const where = `joint "${name}"`;
  const type = a.type;
  if (!type) throw new UrdfError(`${where} has no type`, line);
  if (type === 'floating') throw new UrdfError(`${where} is "floating": a free body has six variables and no joint to turn, so it is not part of a kinematic chain; make it "fixed" (or remove it) to import the rest`, line);
  if (!['revolute', 'continuous', 'prismatic', 'fixed', 'planar'].includes(type)) throw new UrdfError(`${where} has an unknown type "${type}" (URDF has revolute, continuous, prismatic, fixed, floating and planar)`, line);
  const one = (tag: string) => children(node, 'joint').find((c) => tagOf(c) === tag);
  const parent = one('parent'), child = one('child');
  if (!parent || !attributes(parent).link) throw new UrdfError(`${where} has no <parent link="…">`, line);
  if (!child || !attributes(child).link) throw new UrdfError(`${where} has no <child link="…">`, line);
  const origin = one('origin'), axis = one('axis'), limit = one('limit'), mimic = one('mimic');
  const o = origin ? attributes(origin) : {};
  const axisValue = vector(axis ? attributes(axis).xyz : undefined, [1, 0, 0], `${where}: <axis xyz>`, line);
  if (type !== 'fixed' && axisValue.every((x) => x === 0)) throw new UrdfError(`${where}: <axis xyz> is zero; it must give a direction`, line);
  let mimicValue: UrdfJoint['mimic'] = null;
  if (mimic) {
    const m = attributes(mimic);
    if (!m.joint) throw new UrdfError(`${where}: <mimic> has no joint`, line);
    mimicValue = { joint: m.joint, multiplier: number(m.multiplier, 1, `${where}: <mimic multiplier>`, line), offset: number(m.offset, 0, `${where}: <mimic offset>`, line) };
  }
  return {
    name, type, line,
    parent: attributes(parent).link,
    child: attributes(child).link,
    xyz: vector(o.xyz, [0, 0, 0], `${where}: <origin xyz>`, line),
    rpy: vector(o.rpy, [0, 0, 0], `${where}: <origin rpy>`, line),
    axis: axisValue,
    limit: limit ? attributes(limit) : null,
    mimic: mimicValue,
  };
}

function toJoint(j: UrdfJoint, parent: string | null, byName: Map<string, UrdfJoint>, notes: string[]): JointDescription {
  const where = `joint "${j.name}"`;
  if (j.mimic) {
    if (!byName.has(j.mimic.joint)) throw new UrdfError(`${where}: <mimic joint="${j.mimic.joint}"> names a joint that does not exist`, j.line);
    notes.push(`Joint "${j.name}" mimics "${j.mimic.joint}"; it is imported as a fixed joint at its offset (${j.mimic.offset}).`);
    return { name: j.name, parent, type: 'fixed', origin: mimicOrigin(j), axis: j.axis };
  }
  const base = { name: j.name, parent, origin: { xyz: j.xyz, rpy: j.rpy }, axis: j.axis };
  switch (j.type) {
    case 'fixed': return { ...base, type: 'fixed' };
    case 'continuous': return { ...base, type: 'revolute' };
    case 'planar': return { ...base, type: 'planar' };
    default: {
      // revolute and prismatic need <limit> (urdfdom refuses them without); lower/upper default to 0
      if (!j.limit) throw new UrdfError(`${where} is ${j.type} and has no <limit>: URDF requires <limit lower="…" upper="…"> for it (use "continuous" for a joint without limits)`, j.line);
      const lower = number(j.limit.lower, 0, `${where}: <limit lower>`, j.line);
      const upper = number(j.limit.upper, 0, `${where}: <limit upper>`, j.line);
      if (lower > upper) throw new UrdfError(`${where}: <limit> has lower ${lower} above upper ${upper}`, j.line);
      if (lower === upper) notes.push(`Joint "${j.name}" cannot move: its <limit> gives lower = upper = ${lower}${j.limit.lower === undefined || j.limit.upper === undefined ? ' (a missing lower or upper is 0 in URDF)' : ''}.`);
      return { ...base, type: j.type === 'prismatic' ? 'prismatic' : 'revolute', limits: [[lower, upper]] };
    }
  }
}

/** A mimic joint frozen at its offset: its origin followed by its own motion at q = offset. */
function mimicOrigin(j: UrdfJoint): { xyz: Vec3Tuple; rpy: Vec3Tuple } {
  const offset = j.mimic!.offset;
  if (offset === 0 || j.type === 'fixed') return { xyz: j.xyz, rpy: j.rpy };
  const R = rpyMatrix(j.rpy);
  const n = Math.hypot(...j.axis), a = j.axis.map((x) => x / n) as Vec3Tuple;
  if (j.type === 'prismatic') {
    const t = [0, 1, 2].map((r) => j.xyz[r] + offset * (R[r][0] * a[0] + R[r][1] * a[1] + R[r][2] * a[2])) as Vec3Tuple;
    return { xyz: t, rpy: j.rpy };
  }
  // revolute/continuous: R·Rot(a, offset) (Rodrigues), back to roll, pitch, yaw
  const c = Math.cos(offset), s = Math.sin(offset), k = 1 - c;
  const Q = [
    [c + a[0] * a[0] * k, a[0] * a[1] * k - a[2] * s, a[0] * a[2] * k + a[1] * s],
    [a[1] * a[0] * k + a[2] * s, c + a[1] * a[1] * k, a[1] * a[2] * k - a[0] * s],
    [a[2] * a[0] * k - a[1] * s, a[2] * a[1] * k + a[0] * s, c + a[2] * a[2] * k],
  ];
  const M = R.map((row) => [0, 1, 2].map((col) => row[0] * Q[0][col] + row[1] * Q[1][col] + row[2] * Q[2][col]));
  return { xyz: j.xyz, rpy: rpyOf(M) };
}

/** R = Rz(yaw)·Ry(pitch)·Rx(roll), as URDF defines rpy. */
function rpyMatrix([r, p, y]: Vec3Tuple): number[][] {
  const cr = Math.cos(r), sr = Math.sin(r), cp = Math.cos(p), sp = Math.sin(p), cy = Math.cos(y), sy = Math.sin(y);
  return [
    [cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
    [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
    [-sp, cp * sr, cp * cr],
  ];
}

/** The roll, pitch, yaw of a rotation matrix (inverse of rpyMatrix; at pitch ±π/2, roll takes it all). */
function rpyOf(M: number[][]): Vec3Tuple {
  const sp = Math.max(-1, Math.min(1, -M[2][0]));
  const pitch = Math.asin(sp);
  if (Math.abs(sp) > 1 - 1e-12) return [Math.atan2(-M[1][2], M[1][1]), pitch, 0];
  return [Math.atan2(M[2][1], M[2][2]), pitch, Math.atan2(M[1][0], M[0][0])];
}
