// URDF import (src/core/chain/urdf.ts): the shipped UR5 description converts and its forward
// kinematics equals the product of the URDF's own transforms, computed here; every rule of the
// conversion and every error on a synthetic URDF.
import { describe, expect, it } from 'vitest';
import fc from 'fast-check';
import { readFileSync } from 'node:fs';
import { convertUrdf, UrdfError } from '../../src/core/chain/urdf';
import { parseChain } from '../../src/core/chain/validate';
import { Skeleton } from '../../src/core/chain/skeleton';
import { runCommand } from '../../src/cli/commands';
import { SOLVERS, makeProblem, solve } from '../../src/core/ik/index';

// the published UR5 description, as the site ships it (public/urdf/ur5.urdf: a byte-for-byte copy of
// ../shared/urdf/ur5.urdf, kept in the repository so that a clean clone tests it)
const UR5_PATH = new URL('../../public/urdf/ur5.urdf', import.meta.url);
const UR5 = readFileSync(UR5_PATH, 'utf8');

type M = number[][];
const mul = (A: M, B: M): M => A.map((row) => B[0].map((_, c) => row.reduce((s, x, k) => s + x * B[k][c], 0)));
/** The URDF origin transform: translation xyz, then R = Rz(yaw)·Ry(pitch)·Rx(roll) (the URDF specification). */
function originT(xyz: number[], rpy: number[]): M {
  const [r, p, y] = rpy;
  const Rx = [[1, 0, 0], [0, Math.cos(r), -Math.sin(r)], [0, Math.sin(r), Math.cos(r)]];
  const Ry = [[Math.cos(p), 0, Math.sin(p)], [0, 1, 0], [-Math.sin(p), 0, Math.cos(p)]];
  const Rz = [[Math.cos(y), -Math.sin(y), 0], [Math.sin(y), Math.cos(y), 0], [0, 0, 1]];
  const R = mul(Rz, mul(Ry, Rx));
  return [[...R[0], xyz[0]], [...R[1], xyz[1]], [...R[2], xyz[2]], [0, 0, 0, 1]];
}
/** A rotation by θ about the unit axis a (Rodrigues). */
function rotT(a: number[], t: number): M {
  const n = Math.hypot(...a), [x, y, z] = a.map((v) => v / n), c = Math.cos(t), s = Math.sin(t), k = 1 - c;
  return [[c + x * x * k, x * y * k - z * s, x * z * k + y * s, 0], [y * x * k + z * s, c + y * y * k, y * z * k - x * s, 0], [z * x * k - y * s, z * y * k + x * s, c + z * z * k, 0], [0, 0, 0, 1]];
}
const nums = (s: string) => s.trim().split(/\s+/).map(Number);

/** The UR5's joints straight from its text (a regex reading of each <joint> block), in file order. */
function urdfJoints(text: string) {
  return [...text.matchAll(/<joint name="([^"]+)" type="([^"]+)">([\s\S]*?)<\/joint>/g)].map((m) => ({
    name: m[1], type: m[2],
    xyz: nums(/<origin[^>]*xyz="([^"]+)"/.exec(m[3])![1]), rpy: nums(/<origin[^>]*rpy="([^"]+)"/.exec(m[3])![1]),
    axis: /<axis xyz="([^"]+)"/.exec(m[3]) ? nums(/<axis xyz="([^"]+)"/.exec(m[3])![1]) : [1, 0, 0],
  }));
}

describe('URDF import', () => {
  it('converts the published UR5; FK at random q equals the product of its URDF transforms', () => {
    const { chain } = convertUrdf(UR5);
    const sk = new Skeleton(parseChain(chain));
    const joints = urdfJoints(UR5);
    expect(sk.jointNames).toEqual(joints.map((j) => j.name));
    expect(sk.dof).toBe(6);
    expect(sk.effectorNames).toEqual(['ee_link']);
    fc.assert(fc.property(fc.array(fc.double({ min: -Math.PI, max: Math.PI, noNaN: true }), { minLength: 6, maxLength: 6 }), (q) => {
      sk.setQ(q);
      let T: M = [[1, 0, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]];
      let v = 0;
      for (const j of joints) {
        T = mul(T, originT(j.xyz, j.rpy));
        if (j.type !== 'fixed') T = mul(T, rotT(j.axis, q[v++]));
      }
      const p = sk.effectorPosition(0, [0, 0, 0]);
      for (let r = 0; r < 3; r++) expect(p[r]).toBeCloseTo(T[r][3], 12);
      const F = sk.effectorFrame;
      for (let r = 0; r < 3; r++) for (let c = 0; c < 3; c++) expect(F[4 * c + r]).toBeCloseTo(T[r][c], 12);
    }), { numRuns: 100 });
  });

  it('every solver works on the imported robot (CCD reaches a reachable pose of the UR5)', () => {
    const sk = new Skeleton(parseChain(convertUrdf(UR5).chain));
    sk.setQ([0.3, -0.5, 0.8, 0.2, 0.4, 0.1]);
    const target = sk.effectorPosition(0, [0, 0, 0]);
    for (const name of ['ccd', 'dls'] as const) {
      sk.setQ([0, 0, 0, 0, 0, 0]);
      const r = solve(makeProblem(sk, [{ position: target }]), SOLVERS[name], { variant: 'enhanced', maxIterations: 300 });
      expect(r.status, name).toBe('converged');
    }
  });

  const robot = (body: string) => `<?xml version="1.0"?>\n<robot name="test">\n${body}\n</robot>\n`;
  const link = (n: string) => `<link name="${n}"/>`;

  it('joint types, default origin and axis, limits, continuous, planar; depth-first pre-order; a leaf link is an effector', () => {
    const text = robot([
      link('base'), link('a'), link('b'), link('c'), link('d'), link('e'),
      // siblings in file order: j1 (to a) then j4 (to d); j1's subtree (j2, j3) comes before j4
      '<joint name="j4" type="prismatic"><parent link="base"/><child link="d"/><axis xyz="0 0 2"/><limit lower="-0.1" upper="0.2"/></joint>',
      '<joint name="j1" type="revolute"><parent link="base"/><child link="a"/><limit lower="-1" upper="1.5" effort="1" velocity="1"/></joint>',
      '<joint name="j2" type="continuous"><parent link="a"/><child link="b"/><origin xyz="1 0 0"/><axis xyz="0 0 1"/></joint>',
      '<joint name="j3" type="fixed"><parent link="b"/><child link="c"/><origin rpy="0 0 1.5707963267948966" xyz="0.5 0 0"/></joint>',
      '<joint name="j5" type="planar"><parent link="d"/><child link="e"/><axis xyz="0 0 1"/></joint>',
    ].join('\n'));
    const { chain } = convertUrdf(text);
    const joints = chain.joints;
    expect(joints.map((j) => j.name)).toEqual(['j4', 'j5', 'j1', 'j2', 'j3']);
    const by = Object.fromEntries(joints.map((j) => [j.name, j]));
    expect(by.j1).toMatchObject({ type: 'revolute', parent: null, axis: [1, 0, 0], origin: { xyz: [0, 0, 0], rpy: [0, 0, 0] }, limits: [[-1, 1.5]] });
    expect(by.j2).toMatchObject({ type: 'revolute', parent: 'j1' });
    expect(by.j2.limits).toBeUndefined();
    expect(by.j3).toMatchObject({ type: 'fixed', parent: 'j2' });
    expect(by.j4).toMatchObject({ type: 'prismatic', parent: null, limits: [[-0.1, 0.2]] });
    expect(by.j5).toMatchObject({ type: 'planar', parent: 'j4' });
    expect(chain.effectors.map((e) => [e.name, e.parent])).toEqual([['e', 'j5'], ['c', 'j3']]);
    const sk = new Skeleton(parseChain(chain));
    expect(sk.dof).toBe(1 + 3 + 1 + 1);
  });

  it('a limit without lower or upper takes 0, and a joint frozen that way gets a note', () => {
    const { chain, notes } = convertUrdf(robot(`${link('a')}${link('b')}<joint name="j" type="revolute"><parent link="a"/><child link="b"/><limit upper="0"/></joint>`));
    expect(chain.joints[0].limits).toEqual([[0, 0]]);
    expect(notes.join(' ')).toMatch(/"j" cannot move.*missing lower or upper is 0/);
  });

  it('a mimic joint becomes a fixed joint at its offset, with a note', () => {
    const text = robot([link('base'), link('f1'), link('f2'),
      '<joint name="finger1" type="prismatic"><parent link="base"/><child link="f1"/><axis xyz="0 1 0"/><limit lower="0" upper="0.04"/></joint>',
      '<joint name="finger2" type="prismatic"><parent link="base"/><child link="f2"/><origin xyz="1 0 0"/><axis xyz="0 -1 0"/><limit lower="0" upper="0.04"/><mimic joint="finger1" multiplier="1" offset="0.01"/></joint>',
    ].join('\n'));
    const { chain, notes } = convertUrdf(text);
    const f2 = chain.joints.find((j) => j.name === 'finger2')!;
    expect(f2.type).toBe('fixed');
    expect(f2.origin.xyz[0]).toBeCloseTo(1, 12);
    expect(f2.origin.xyz[1]).toBeCloseTo(-0.01, 12); // slid by the offset along its axis
    expect(notes.join(' ')).toMatch(/"finger2" mimics "finger1".*fixed/);
    expect(chain.effectors.map((e) => e.name)).toEqual(['f1', 'f2']);
    // a revolute mimic: its frame turned by the offset
    const rev = convertUrdf(robot(`${link('a')}${link('b')}${link('c')}<joint name="m" type="revolute"><parent link="a"/><child link="b"/><axis xyz="0 0 1"/><limit lower="-1" upper="1"/></joint><joint name="n" type="revolute"><parent link="a"/><child link="c"/><axis xyz="0 0 1"/><limit lower="-1" upper="1"/><mimic joint="m" offset="0.5"/></joint>`));
    expect(rev.chain.joints.find((j) => j.name === 'n')!.origin.rpy[2]).toBeCloseTo(0.5, 12);
  });

  it('visual, collision, inertial, transmission and gazebo elements are ignored, and the meshes get one note', () => {
    const text = robot([
      '<link name="a"><visual><geometry><mesh filename="package://x/a.dae"/></geometry></visual><collision><geometry><box size="1 1 1"/></geometry></collision><inertial><mass value="1"/></inertial></link>',
      link('b'),
      '<joint name="j" type="continuous"><parent link="a"/><child link="b"/></joint>',
      '<transmission name="t"><type>transmission_interface/SimpleTransmission</type><joint name="j"><hardwareInterface>x</hardwareInterface></joint></transmission>',
      '<gazebo reference="a"><material>Gazebo/Grey</material></gazebo>',
    ].join('\n'));
    const { chain, notes } = convertUrdf(text);
    expect(chain.joints.map((j) => j.name)).toEqual(['j']);
    expect(notes.filter((n) => /Meshes/.test(n))).toHaveLength(1);
  });

  it('bad input: a clear message naming the element, with a line number where there is one, never a crash', () => {
    const cases: [string, RegExp][] = [
      ['this is not xml <', /not well-formed XML.*line \d/],
      ['<a><b></a>', /not well-formed XML.*\(line 1\)/],
      ['<?xml version="1.0"?><model/>', /no <robot> element/],
      [robot(`${link('a')}\n${link('b')}\n<joint name="j" type="revolute"><parent link="a"/><child link="nope"/><limit lower="0" upper="1"/></joint>`), /joint "j": its child link "nope" does not exist \(line 5\)/],
      [robot(`${link('a')}${link('b')}<joint name="j" type="revolute"><parent link="zz"/><child link="b"/><limit lower="0" upper="1"/></joint>`), /parent link "zz" does not exist/],
      [robot(`${link('a')}${link('b')}${link('c')}<joint name="j" type="continuous"><parent link="a"/><child link="b"/></joint>`), /2 root links.*"a", "c"/],
      [robot(`${link('a')}${link('b')}<joint name="j" type="continuous"><parent link="a"/><child link="b"/></joint><joint name="k" type="continuous"><parent link="b"/><child link="a"/></joint>`), /loop/],
      [robot(`${link('a')}${link('b')}${link('c')}<joint name="j" type="continuous"><parent link="a"/><child link="b"/></joint><joint name="k" type="continuous"><parent link="b"/><child link="c"/></joint><joint name="l" type="continuous"><parent link="c"/><child link="b"/></joint>`), /child of two joints/],
      [robot(`${link('a')}${link('a')}`), /two links are called "a"/],
      [robot(`${link('a')}${link('b')}${link('c')}<joint name="j" type="continuous"><parent link="a"/><child link="b"/></joint><joint name="j" type="continuous"><parent link="b"/><child link="c"/></joint>`), /two joints are called "j"/],
      [robot(`${link('a')}${link('b')}<joint name="j" type="revolute"><parent link="a"/><child link="b"/></joint>`), /revolute and has no <limit>/],
      [robot(`${link('a')}${link('b')}<joint name="j" type="prismatic"><parent link="a"/><child link="b"/></joint>`), /prismatic and has no <limit>/],
      [robot(`${link('a')}${link('b')}<joint name="j" type="floating"><parent link="a"/><child link="b"/></joint>`), /"floating".*free body/],
      [robot(`${link('a')}${link('b')}<joint name="j" type="hinge"><parent link="a"/><child link="b"/></joint>`), /unknown type "hinge"/],
      [robot(`${link('a')}${link('b')}<joint name="j" type="continuous"><parent link="a"/><child link="b"/><origin xyz="1 x 0"/></joint>`), /<origin xyz> must be three numbers/],
      [robot(`${link('a')}${link('b')}<joint name="j" type="revolute"><parent link="a"/><child link="b"/><limit lower="a" upper="1"/></joint>`), /<limit lower> must be a number/],
      [robot(`${link('a')}${link('b')}<joint name="j" type="continuous"><parent link="a"/><child link="b"/><axis xyz="0 0 0"/></joint>`), /axis.*zero/],
      [robot(`${link('a')}${link('b')}<joint name="j" type="continuous"><parent link="a"/><child link="b"/><mimic joint="ghost"/></joint>`), /mimic joint="ghost".*does not exist/],
      [robot(link('a')), /no joints/],
      ['', /empty/],
    ];
    for (const [text, re] of cases) {
      let error: unknown = null;
      try { convertUrdf(text); } catch (e) { error = e; }
      expect(error, text.slice(0, 80)).toBeInstanceOf(UrdfError);
      expect((error as Error).message).toMatch(re);
    }
  });

  it('the command line: convert, and {"urdf"} or a .urdf path wherever a chain is taken; bad URDF exits 2', () => {
    const ok = runCommand('convert', JSON.stringify({ urdf: UR5 }));
    expect(ok.code).toBe(0);
    expect((ok.output.chain as { name: string }).name).toBe('ur5');
    const q = [[0.1, 0.2, 0.3, 0.4, 0.5, 0.6]];
    const byText = runCommand('fk', JSON.stringify({ chain: { urdf: UR5 }, q }));
    const byPath = runCommand('fk', JSON.stringify({ chain: UR5_PATH.pathname, q }));
    expect(byText.code).toBe(0);
    expect(byPath.output).toEqual(byText.output);
    const ik = runCommand('ik', JSON.stringify({ chain: { urdf: UR5 }, solver: 'dls', targets: [{ position: [0.4, 0.2, 0.3] }] }));
    expect(ik.code).toBe(0);
    const bad = runCommand('convert', JSON.stringify({ urdf: '<robot name="x"><link name="a"/></robot>' }));
    expect(bad.code).toBe(2);
    expect(String(bad.output.error)).toMatch(/"urdf".*no joints/);
    const badChain = runCommand('fk', JSON.stringify({ chain: { urdf: '<nope' }, q: [[]] }));
    expect(badChain.code).toBe(2);
    expect(String(badChain.output.error)).toMatch(/chain\.urdf.*XML/);
    expect(runCommand('convert', JSON.stringify({})).code).toBe(2);
  });
});
