import { describe, expect, it } from 'vitest';
import { spawnSync } from 'node:child_process';
import { join } from 'node:path';
import { runCommand } from '../../src/cli/commands';
import { chainNames, CHAIN_DIR } from '../helpers/chains';
import { Skeleton } from '../../src/core/chain/skeleton';
import { loadChain } from '../helpers/chains';

const run = (cmd: string, req: unknown) => runCommand(cmd, JSON.stringify(req));

describe('kin CLI', () => {
  it('fk answers on every shipped chain, by preset name and by path', () => {
    for (const name of chainNames()) {
      const dof = new Skeleton(loadChain(name)).dof;
      const q = Array.from({ length: dof }, (_, i) => 0.1 * ((i % 5) - 2));
      for (const chain of [name, join(CHAIN_DIR, `${name}.json`)]) {
        const { output, code } = run('fk', { chain, q: [q] });
        expect(code, JSON.stringify(output)).toBe(0);
        const effs = (output.results as { effectors: Record<string, { position: number[]; rotation: number[][] }> }[])[0].effectors;
        const sk = new Skeleton(loadChain(name));
        sk.setQ(q);
        sk.effectorNames.forEach((e, k) => expect(effs[e].position).toEqual(sk.effectorPosition(k, [0, 0, 0])));
      }
    }
  });

  it('fk of planar2 at (0, π/2) puts the tip at (1, 1, 0)', () => {
    const { output } = run('fk', { chain: 'planar2', q: [[0, Math.PI / 2]] });
    const tip = (output.results as { effectors: Record<string, { position: number[]; rotation: number[][] }> }[])[0].effectors.tip;
    expect(tip.position[0]).toBeCloseTo(1, 12);
    expect(tip.position[1]).toBeCloseTo(1, 12);
    expect(tip.rotation[0][1]).toBeCloseTo(-1, 12); // R = Rz(π/2): row 0 is (0, −1, 0)
  });

  it('jacobian gives rows × dof, 3 or 6 rows, for a named effector', () => {
    const { output, code } = run('jacobian', { chain: 'ur5', q: [[0, 0, 0, 0, 0, 0]], rows: 6, effector: 'tool' });
    expect(code).toBe(0);
    const J = (output.results as { jacobian: number[][] }[])[0].jacobian;
    expect(J.length).toBe(6);
    expect(J[0].length).toBe(6);
    // joint 1 turns about world z at the origin: ∂p/∂θ1 = ẑ × p, with p = (−0.81725, −0.19145, ·)
    expect(J[0][0]).toBeCloseTo(0.19145, 10);
    expect(J[1][0]).toBeCloseTo(-0.81725, 10);
    expect(J[5][0]).toBeCloseTo(1, 12);
    const humanoid = run('jacobian', { chain: 'humanoid', q: [new Array(new Skeleton(loadChain('humanoid')).dof).fill(0)] });
    expect((humanoid.output.results as { jacobian: number[][] }[])[0].jacobian.length).toBe(15); // 5 effectors × 3 rows
  });

  it('suvat returns every solution', () => {
    const { output, code } = run('suvat', { known: { u: 0, a: 3, t: 5 } });
    expect(code).toBe(0);
    const [sol] = output.solutions as { s: number; v: number }[];
    expect(sol.s).toBeCloseTo(37.5, 12);
    expect(sol.v).toBeCloseTo(15, 12);
    const two = run('suvat', { known: { u: 10, a: -9.81, s: 3 } });
    expect((two.output.solutions as unknown[]).length).toBe(2);
  });

  it('bad input is exit code 2 with a message naming the problem', () => {
    const cases: [string, unknown, RegExp][] = [
      ['fk', { chain: 'planar2', q: [[0]] }, /2 numbers/],
      ['fk', { chain: 'no-such-chain', q: [[0]] }, /not found/],
      ['fk', { chain: { format: 'kinematics-chain/1', name: 'x', joints: [], effectors: [] }, q: [[]] }, /joints/],
      ['fk', { chain: 'planar2', q: [[0, 'a']] }, /finite number/],
      ['jacobian', { chain: 'planar2', q: [[0, 0]], rows: 4 }, /rows/],
      ['jacobian', { chain: 'planar2', q: [[0, 0]], effector: 'hand' }, /unknown effector/],
      ['suvat', { known: { u: 0, a: 3 } }, /three|3/i],
      ['suvat', { known: { u: 0, a: 3, t: 'x' } }, /t/],
      ['nope', {}, /unknown command/],
      // finite but absurd: its squared distance would overflow to Infinity (positionError null in JSON)
      ['ik', { chain: 'planar3', solver: 'dls', targets: [{ position: [1e308, 0, 0] }] }, /targets\[0\]\.position\[0\].*within/],
    ];
    for (const [cmd, req, re] of cases) {
      const { output, code } = run(cmd, req);
      expect(code, JSON.stringify(req)).toBe(2);
      expect(String(output.error)).toMatch(re);
    }
    expect(runCommand('fk', '{not json').code).toBe(2);
  });

  it('the real command: JSON on stdout, exit 2 and one line on stderr for bad input', () => {
    const ok = spawnSync('npx', ['tsx', 'src/cli/kin.ts', 'fk'], { input: '{"chain":"planar2","q":[[0,0]]}', encoding: 'utf8' });
    expect(ok.status).toBe(0);
    expect(JSON.parse(ok.stdout).results[0].effectors.tip.position).toEqual([2, 0, 0]);
    const bad = spawnSync('npx', ['tsx', 'src/cli/kin.ts', 'fk'], { input: '{"chain":"planar2"}', encoding: 'utf8' });
    expect(bad.status).toBe(2);
    expect(JSON.parse(bad.stdout).error).toMatch(/"q"/);
    expect(bad.stderr.trim().split('\n')).toHaveLength(1);
  });
});
