/**
 * Exercise answers, computed by the core at build time. A lesson never types an answer in: it names
 * a computation and its inputs, e.g.
 *   answer="suvat find=t u=10 a=-9.81 s=3 pick=last"
 * and the build runs it. tests/lessons/lessons.test.ts re-derives every answer independently.
 *
 * Angles are in radians unless `unit=deg` is given (then the result is converted to degrees).
 * Every computation returns a number, or for choice/predict exercises an option key.
 */
import { solveSuvat, SUVAT_VARIABLES, type SuvatKnown, type SuvatVariable } from '../../core/motion/suvat';
import { apex, launchVelocity, range, timeOfFlight } from '../../core/motion/trajectory';
import { compareIntegrators, springMotion, linearDragMotion, constantAccelerationMotion, type IntegrationMethod } from '../../core/motion/integrators';
import { JOINT_DOF, JOINT_TYPES, type JointType } from '../../core/chain/types';
import { analyticJacobian } from '../../core/chain/jacobian';
import { createSvdWorkspace, manipulability, svd } from '../../core/math/linalg';
import { slideTheta1, slideTheta2, twoLinkFK, twoLinkIK, workspaceAnnulus } from '../../core/ik/analytic';
import { parseAttributes } from '../attributes';
import { twoLinkSolutionCount } from '../model/twoLink';
import { angleOut, num, nums, pick } from './answerArgs';
import type { ChainLibrary } from './chains';
import { AnswerError, type Args, type Computation } from './answerTypes';
import type { Skeleton } from '../../core/chain/skeleton';
import { SOLVER_COMPUTATIONS } from './answersSolvers';

export { AnswerError };

/** The answer's preset chain (chain=, default planar2) with its joint variables set to q=. */
function presetAt(args: Args, chains: ChainLibrary): Skeleton {
  const sk = chains.skeleton(args.chain ?? 'planar2');
  sk.setQ(nums(args, 'q'));
  return sk;
}

/** The analytic position Jacobian of the first effector: 3 × dof, rows x, y, z. */
function positionJacobian(sk: Skeleton): Float64Array {
  return analyticJacobian(sk, [0], 3, new Float64Array(3 * sk.dof));
}

const COMPUTATIONS: Record<string, Computation> = {
  suvat: {
    summary: 'solveSuvat: find=<s|u|v|a|t>, three known values (e.g. u=10 a=-9.81 s=3), pick=first|last|<index> when there are two solutions',
    run: (args) => {
      const find = args.find as SuvatVariable;
      if (!SUVAT_VARIABLES.includes(find)) throw new AnswerError(`find must be one of s, u, v, a, t`);
      const known: SuvatKnown = {};
      for (const name of SUVAT_VARIABLES) if (args[name] !== undefined) known[name] = num(args, name);
      const { solutions } = solveSuvat(known);
      return pick(solutions, args.pick, 'this suvat problem')[find];
    },
  },
  projectile: {
    summary: 'a projectile from the origin on level ground: speed=<m/s> angle=<rad or 45deg> g=9.81, out=range|apex|time',
    run: (args) => {
      const v0 = launchVelocity(num(args, 'speed'), num(args, 'angle'));
      const g = [0, 0, -num(args, 'g', 9.81)];
      const p0 = [0, 0, 0];
      if (args.out === 'range') return range(p0, v0, g) ?? NaN;
      if (args.out === 'apex') return apex(p0, v0, g).height;
      if (args.out === 'time') return timeOfFlight(p0, v0, g) ?? NaN;
      throw new AnswerError('out must be range, apex or time');
    },
  },
  integrate: {
    summary: 'an integrator against the exact motion: motion=spring|drag|constant (k=, c=, g=), x0= v0= dt= duration=, method=euler|semi-implicit-euler|rk4, out=error (final position error, m)',
    run: (args) => {
      const motion = args.motion === 'drag' ? linearDragMotion(num(args, 'g', -9.81), num(args, 'c', 0.5))
        : args.motion === 'constant' ? constantAccelerationMotion(num(args, 'g', -9.81)) : springMotion(num(args, 'k', 4));
      const dt = num(args, 'dt');
      const steps = Math.round(num(args, 'duration') / dt);
      const all = compareIntegrators(motion, num(args, 'x0', 1), num(args, 'v0', 0), dt, steps);
      const series = all[args.method as IntegrationMethod];
      if (!series) throw new AnswerError('method must be euler, semi-implicit-euler or rk4');
      return series.finalPositionError;
    },
  },
  dof: {
    summary: 'degrees of freedom: chain=<preset> (the skeleton’s dof), or types="revolute,spherical,…" (their sum)',
    run: (args, chains) => {
      if (args.chain) return chains.skeleton(args.chain).dof;
      const types = (args.types ?? '').split(/[\s,]+/).filter(Boolean) as JointType[];
      if (types.length === 0) throw new AnswerError('needs chain= or types=');
      return types.reduce((sum, t) => {
        if (!JOINT_TYPES.includes(t)) throw new AnswerError(`unknown joint type ${t}`);
        return sum + JOINT_DOF[t];
      }, 0);
    },
  },
  fk: {
    summary: 'forward kinematics on a preset: chain= q="…" out=x|y|z (the first effector) [joint=<name>: that joint’s origin instead]',
    run: (args, chains) => {
      const sk = presetAt(args, chains);
      const axis = { x: 0, y: 1, z: 2 }[args.out as 'x' | 'y' | 'z'];
      if (axis === undefined) throw new AnswerError('out must be x, y or z');
      if (args.joint) {
        const i = sk.jointIndex(args.joint);
        if (i < 0) throw new AnswerError(`no joint ${args.joint}`);
        return sk.jointFrame[16 * i + 12 + axis];
      }
      return sk.effectorFrame[12 + axis];
    },
  },
  twolink: {
    summary: 'analytic two-link IK (twoLinkIK): l1= l2= x= y= elbow=1|-1 out=theta1|theta2 [unit=deg]',
    run: (args) => {
      const sol = twoLinkIK(num(args, 'l1'), num(args, 'l2'), num(args, 'x'), num(args, 'y'));
      const pose = num(args, 'elbow', 1) < 0 ? sol.elbowNegative : sol.elbowPositive;
      if (args.out !== 'theta1' && args.out !== 'theta2') throw new AnswerError('out must be theta1 or theta2');
      return angleOut(args, pose[args.out]);
    },
  },
  'twolink-fk': {
    summary: 'the slide’s P2 (expanded) via twoLinkFK: l1= l2= theta1= theta2= out=x|y',
    run: (args) => {
      const p = twoLinkFK(num(args, 'l1'), num(args, 'l2'), num(args, 'theta1'), num(args, 'theta2'));
      if (args.out !== 'x' && args.out !== 'y') throw new AnswerError('out must be x or y');
      return p[args.out];
    },
  },
  'slide-theta2': {
    summary: 'the slide’s literal θ2 = acos((l1²+l2²−(x²+y²))/(2 l1 l2)): l1= l2= x= y= [unit=deg]',
    run: (args) => angleOut(args, slideTheta2(num(args, 'l1'), num(args, 'l2'), num(args, 'x'), num(args, 'y'))),
  },
  'slide-theta1': {
    summary: 'the slide’s literal θ1 (atan of its ratio) for a given theta2=: l1= l2= x= y= theta2= [unit=deg]',
    run: (args) => angleOut(args, slideTheta1(num(args, 'l1'), num(args, 'l2'), num(args, 'x'), num(args, 'y'), num(args, 'theta2'))),
  },
  annulus: {
    summary: 'the two-link workspace: l1= l2= out=inner|outer (metres)',
    run: (args) => {
      const a = workspaceAnnulus(num(args, 'l1'), num(args, 'l2'));
      if (args.out === 'inner') return a.inner;
      if (args.out === 'outer') return a.outer;
      throw new AnswerError('out must be inner or outer');
    },
  },
  solutions: {
    summary: 'how many poses of the two-link arm put the tip at distance r from the shoulder: l1= l2= r= → "none", "one", "two" or "many" (infinitely many)',
    run: (args) => {
      const n = twoLinkSolutionCount(num(args, 'l1'), num(args, 'l2'), num(args, 'r'));
      return n === 0 ? 'none' : n === 1 ? 'one' : n === 2 ? 'two' : 'many';
    },
  },
  subtree: {
    summary: 'how many joints a joint moves besides itself (its descendants in the tree): chain= joint=<name>',
    run: (args, chains) => {
      const sk = chains.skeleton(args.chain ?? 'humanoid');
      const root = sk.jointIndex(args.joint ?? '');
      if (root < 0) throw new AnswerError(`no joint ${args.joint} in ${sk.name}`);
      let count = 0;
      for (let i = 0; i < sk.jointCount; i++) {
        if (i === root) continue;
        for (let j = sk.parent[i]; j >= 0; j = sk.parent[j]) if (j === root) { count++; break; }
      }
      return count;
    },
  },
  'jacobian-size': {
    summary: 'the size of a chain’s stacked Jacobian with every effector a goal: chain= rows=3|6 (position, or position and orientation, per effector) out=rows|cols',
    run: (args, chains) => {
      const sk = chains.skeleton(args.chain ?? 'humanoid');
      const per = num(args, 'rows', 3);
      if (per !== 3 && per !== 6) throw new AnswerError('rows is 3 (position goals) or 6 (pose goals)');
      if (args.out === 'rows') return per * sk.effectorCount;
      if (args.out === 'cols') return sk.dof;
      throw new AnswerError('out must be rows or cols');
    },
  },
  jacobian: {
    summary: 'an entry of the analytic position Jacobian: chain= q="…" row=0|1|2 (x, y, z) col=<variable index from 0>',
    run: (args, chains) => {
      const sk = presetAt(args, chains);
      const J = positionJacobian(sk);
      const row = num(args, 'row'), col = num(args, 'col');
      if (!(row >= 0 && row < 3 && col >= 0 && col < sk.dof)) throw new AnswerError(`row must be 0–2 and col 0–${sk.dof - 1}`);
      return J[row * sk.dof + col];
    },
  },
  singular: {
    summary: 'singular values of the planar (x, y) Jacobian, or Yoshikawa’s manipulability: chain= q="…" out=sigma1|sigma2|w',
    run: (args, chains) => {
      const sk = presetAt(args, chains);
      const J3 = positionJacobian(sk);
      const J2 = J3.subarray(0, 2 * sk.dof);
      const ws = createSvdWorkspace(2, sk.dof);
      const result = svd(J2, 2, sk.dof, ws);
      if (args.out === 'sigma1') return result.sigma[0];
      if (args.out === 'sigma2') return result.sigma[1];
      if (args.out === 'w') return manipulability(result.sigma);
      throw new AnswerError('out must be sigma1, sigma2 or w');
    },
  },
  ...SOLVER_COMPUTATIONS,
};

/** Runs a lesson's `answer="<computation> key=value …"`. */
export function computeAnswer(spec: string, chains: ChainLibrary): number | string {
  const { positional, named } = parseAttributes(spec);
  const name = positional[0];
  const computation = name ? COMPUTATIONS[name] : undefined;
  if (!computation) throw new AnswerError(`unknown computation "${name ?? ''}" (known: ${Object.keys(COMPUTATIONS).join(', ')})`);
  if (positional.length > 1) throw new AnswerError(`unexpected word "${positional[1]}" (write key=value)`);
  let value: number | string;
  try {
    value = computation.run(named, chains);
  } catch (error) {
    throw new AnswerError(`${name}: ${(error as Error).message}`);
  }
  if (typeof value === 'number' && !Number.isFinite(value)) throw new AnswerError(`${name} gave ${value}: not a usable answer`);
  return value;
}
