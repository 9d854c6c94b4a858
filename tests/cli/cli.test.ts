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

  describe('ik: variant and trace', () => {
    const q = (r: { q: number[] }) => r.q;
    it('the default is the lecture variant: the same answer as "variant": "lecture", and not the enhanced one', () => {
      const req = { chain: 'planar3', solver: 'ccd', start: [0.3, 0.3, 0.3], targets: [{ position: [1.2, 1.6, 0] }] };
      const plain = run('ik', req).output.results as { q: number[]; iterations: number }[];
      const lecture = run('ik', { ...req, options: { variant: 'lecture' } }).output.results as { q: number[]; iterations: number }[];
      const enhanced = run('ik', { ...req, options: { variant: 'enhanced' } }).output.results as { q: number[]; iterations: number }[];
      expect(q(plain[0])).toEqual(q(lecture[0]));
      expect(enhanced[0].iterations).toBe(1); // the look-ahead's two-joint answer
      expect(lecture[0].iterations).toBeGreaterThan(1); // the slide's rule needs several sweeps
      // a layer alone, by its name, gives the enhanced answer here (the look-ahead is what converges in one sweep)
      const lookahead = run('ik', { ...req, options: { ccdLookahead: true } }).output.results as { iterations: number }[];
      expect(lookahead[0].iterations).toBe(1);
    });

    it('"trace": true adds the joint values after each iteration; the last is q', () => {
      for (const solver of ['ccd', 'jacobian-transpose', 'pseudo-inverse', 'dls', 'sdls', 'fabrik']) {
        const { output, code } = run('ik', { chain: 'planar3', solver, trace: true, targets: [{ position: [1, 1.5, 0] }, { position: [9, 9, 0] }] });
        expect(code, solver).toBe(0);
        for (const r of output.results as { q: number[]; iterations: number; path: number[][] }[]) {
          expect(r.path.length, solver).toBe(r.iterations);
          expect(r.path.every((p) => p.length === 3 && p.every(Number.isFinite))).toBe(true);
          expect(r.path[r.path.length - 1]).toEqual(r.q);
        }
      }
      // without "trace" there is no path
      const plain = run('ik', { chain: 'planar3', solver: 'ccd', targets: [{ position: [1, 1.5, 0] }] }).output.results as Record<string, unknown>[];
      expect('path' in plain[0]).toBe(false);
    });

    it('with restarts, the path is the one of the run that was returned', () => {
      // a pose the arm does not reach from zero within a few iterations: restarts are used
      const req = {
        chain: 'puma560', solver: 'dls', trace: true,
        options: { variant: 'enhanced', restarts: 20, maxIterations: 30, tolerance: 1e-6, orientationTolerance: 1e-6 },
        targets: [{ position: [0.3, -0.2, 0.5], rotation: [[0, 0, 1], [0, -1, 0], [1, 0, 0]] }],
      };
      const { output, code } = run('ik', req);
      expect(code).toBe(0);
      const r = (output.results as { q: number[]; iterations: number; path: number[][] }[])[0];
      expect(r.path.length).toBe(r.iterations);
      if (r.iterations > 0) expect(r.path[r.path.length - 1]).toEqual(r.q);
    });

    it('an unknown variant, layer or bad layer value exits 2 with a message naming the field', () => {
      const base = { chain: 'planar3', solver: 'ccd', targets: [{ position: [1, 1, 0] }] };
      const cases: [unknown, RegExp][] = [
        [{ variant: 'fancy' }, /options\.variant.*lecture.*enhanced/],
        [{ lookahead: true }, /options\.lookahead.*unknown option/],
        [{ ccdLookahead: 'yes' }, /options\.ccdLookahead.*true or false/],
        [{ lineSearch: true }, /options\.lineSearch.*unknown option/], // a Jacobian layer: not CCD's
        [{ restarts: -1 }, /options\.restarts/],
      ];
      for (const [options, re] of cases) {
        const { output, code } = run('ik', { ...base, options });
        expect(code, JSON.stringify(options)).toBe(2);
        expect(String(output.error)).toMatch(re);
      }
      const needs = run('ik', { chain: 'planar3', solver: 'fabrik', targets: [{ position: [1, 1, 0] }], options: { fabrikExtrapolate: true } });
      expect(needs.code).toBe(2);
      expect(String(needs.output.error)).toMatch(/fabrikExtrapolate.*fabrikJointFit/);
      const trace = run('ik', { ...base, trace: 'yes' });
      expect(trace.code).toBe(2);
      expect(String(trace.output.error)).toMatch(/"trace"/);
      // the lecture FABRIK refuses a chain whose points do not keep their distances, and says why
      const gallery = run('ik', { chain: 'joint-gallery', solver: 'fabrik', targets: [{ position: [0.2, 0.3, 0.5] }] });
      expect(gallery.code).toBe(2);
      expect(String(gallery.output.error)).toMatch(/lecture FABRIK.*enhanced/);
      expect(run('ik', { chain: 'joint-gallery', solver: 'fabrik', targets: [{ position: [0.2, 0.3, 0.5] }], options: { variant: 'enhanced' } }).code).toBe(0);
    });

    it('today\'s dampingMode still works: "adaptive" is the adaptive-damping layer with lambda as its factor', () => {
      const base = { chain: 'planar3', solver: 'dls', targets: [{ position: [1.1, 1.3, 0] }], trace: true };
      const legacy = run('ik', { ...base, options: { dampingMode: 'adaptive', lambda: 0.3 } }).output.results as { path: number[][] }[];
      const layer = run('ik', { ...base, options: { adaptiveDamping: 0.3 } }).output.results as { path: number[][] }[];
      expect(legacy[0].path).toEqual(layer[0].path);
      const constant = run('ik', { ...base, options: { lambda: 0.3 } }).output.results as { path: number[][] }[];
      expect(constant[0].path).not.toEqual(layer[0].path);
    });

    it('answers with both variants and a trace on every shipped chain and iterative solver (FABRIK\'s lecture variant may refuse, with exit 2)', () => {
      for (const name of chainNames()) {
        for (const solver of ['ccd', 'jacobian-transpose', 'pseudo-inverse', 'dls', 'sdls', 'fabrik']) {
          for (const variant of ['lecture', 'enhanced']) {
            const { output, code } = run('ik', { chain: name, solver, trace: true, options: { variant, maxIterations: 5 }, targets: [{ position: [0.3, 0.2, 0.4] }] });
            if (code === 2 && solver === 'fabrik' && variant === 'lecture') { expect(String(output.error)).toMatch(/lecture FABRIK/); continue; }
            expect(code, `${name} ${solver} ${variant}: ${JSON.stringify(output)}`).toBe(0);
            const r = (output.results as { q: number[]; path: number[][]; iterations: number }[])[0];
            expect(r.q.every(Number.isFinite)).toBe(true);
            expect(r.path.length).toBe(r.iterations);
          }
        }
      }
    });
  });
});
