/**
 * Every formula of the lecture (../shared/lecture), checked numerically against the core: where the
 * slide's form holds, under what condition, and where the lessons give a corrected form, that the
 * correction is right and the slide's form is not. The lessons (lessons/*.md) state these findings.
 */
import { describe, expect, it } from 'vitest';
import fc from 'fast-check';
import { solveSuvat, suvatResiduals, SUVAT_VARIABLES, type SuvatVariable } from '../../src/core/motion/suvat';
import { positionAt, velocityAt } from '../../src/core/motion/trajectory';
import { constantAccelerationMotion, integrate, integrationError, springEnergy, springMotion, measureOrder } from '../../src/core/motion/integrators';
import { Skeleton } from '../../src/core/chain/skeleton';
import { JOINT_DOF } from '../../src/core/chain/types';
import { analyticJacobian, numericalJacobian } from '../../src/core/chain/jacobian';
import { createSvdWorkspace, manipulability, mulJ, svd } from '../../src/core/math/linalg';
import { slideTheta1, slideTheta2, twoLinkFK, twoLinkIK, workspaceAnnulus } from '../../src/core/ik/analytic';
import { jacobianTransposeSolver } from '../../src/core/ik/jacobianTranspose';
import { ccdPartialSweep, ccdSolver, createCcdWorkspace } from '../../src/core/ik/ccd';
import { makeProblem } from '../../src/core/ik/goals';
import { withDefaults } from '../../src/core/ik/solve';
import { rightInverseStep, selectRows, slidePseudoInverseStep, svdOf, vectorNorm } from '../../src/lessons/model/inverses';
import { transposeDelta } from '../../src/core/ik/lecture/transpose';
import { pseudoInverseDelta } from '../../src/core/ik/lecture/pseudoInverse';
import { dlsDelta } from '../../src/core/ik/lecture/dls';
import { lectureStep } from '../../src/core/ik/registry';
import { IkLoop } from '../../src/lessons/model/ikLoop';
import { twoLinkChain } from '../../src/lessons/widgets/chainBuilders';
import { loadChain } from '../helpers/chains';

// doubles in [lo, hi], with magnitudes below 1e-6 read as 0 (no underflow in relative checks)
const finite = (lo: number, hi: number) => fc.double({ min: lo, max: hi, noNaN: true, noDefaultInfinity: true }).map((x) => (Math.abs(x) < 1e-6 ? 0 : x));
const angle = finite(-Math.PI, Math.PI);

function jacobianOf(sk: Skeleton, rows = 3): Float64Array {
  return analyticJacobian(sk, [0], rows as 3 | 6, new Float64Array(rows * sk.dof));
}

// the core's lecture formulas (src/core/ik/lecture/), called on a given J (m×n) and e, with fresh scratch
/** Δθ = αJᵀe with Buss's α (transpose.ts) */
function transposeStep(J: Float64Array, m: number, n: number, e: Float64Array): { dq: Float64Array; alpha: number } {
  const dq = new Float64Array(n);
  const alpha = transposeDelta(dq, J, e, m, n, new Float64Array(m));
  return { dq, alpha };
}
/** Δθ = J†e through the SVD, σ ≤ cutoff·σ_max dropped (pseudoInverse.ts) */
function pseudoInverseStep(J: Float64Array, m: number, n: number, e: Float64Array, cutoff = 1e-12): Float64Array {
  return pseudoInverseDelta(new Float64Array(n), J, e, m, n, createSvdWorkspace(m, n), cutoff);
}
/** Δθ = Jᵀ(JJᵀ + λ²I)⁻¹e (dls.ts) */
function dampedLeastSquaresStep(J: Float64Array, m: number, n: number, e: Float64Array, lambda: number): Float64Array {
  const dq = new Float64Array(n);
  expect(dlsDelta(dq, J, e, m, n, lambda, new Float64Array(m * m), new Float64Array(m * m), new Float64Array(m))).toBe(true);
  return dq;
}

// ───────────────────────── slide "Kinematic equations of motion" ─────────────────────────

describe('slide "Kinematic equations of motion": the four equations', () => {
  it('(1) s = t(u+v)/2 and (4) v² = u² + 2as follow from (2) and (3) for constant a', () => {
    fc.assert(fc.property(finite(-50, 50), finite(-20, 20), finite(0, 10), (u, a, t) => {
      const v = u + a * t; // (2)
      const s = u * t + 0.5 * a * t * t; // (3)
      expect(s).toBeCloseTo((t * (u + v)) / 2, 9); // (1)
      expect(v * v).toBeCloseTo(u * u + 2 * a * s, 7); // (4)
      expect(Math.max(...suvatResiduals({ s, u, v, a, t }))).toBeLessThan(1e-9);
    }));
  });

  it('solveSuvat recovers the motion from every choice of three known variables', () => {
    const triples: SuvatVariable[][] = [];
    for (let i = 0; i < 5; i++) for (let j = i + 1; j < 5; j++) for (let k = j + 1; k < 5; k++) triples.push([SUVAT_VARIABLES[i], SUVAT_VARIABLES[j], SUVAT_VARIABLES[k]]);
    expect(triples).toHaveLength(10);
    fc.assert(fc.property(finite(-20, 20), finite(-10, 10).filter((a) => Math.abs(a) > 0.1), finite(0.1, 5), (u, a, t) => {
      const motion = { s: u * t + 0.5 * a * t * t, u, v: u + a * t, a, t };
      if (Math.abs(motion.u + motion.v) < 1e-3) return; // s, u, v then leave t undetermined
      for (const three of triples) {
        const known = Object.fromEntries(three.map((n) => [n, motion[n]]));
        const { solutions } = solveSuvat(known);
        // one of the solutions is the motion we started from
        const match = solutions.some((m) => SUVAT_VARIABLES.every((n) => Math.abs(m[n] - motion[n]) <= 1e-6 * (1 + Math.abs(motion[n]))));
        expect(match, `from ${three.join(', ')}`).toBe(true);
      }
    }), { numRuns: 200 });
  });

  it('in 3D each component obeys (2) and (3): the trajectory of a particle', () => {
    fc.assert(fc.property(fc.tuple(finite(-5, 5), finite(-5, 5), finite(-5, 5)), fc.tuple(finite(-9, 9), finite(-9, 9), finite(-9, 9)), finite(0, 4), (v0, a, t) => {
      const p0 = [0.5, -1, 2];
      const p = positionAt(p0, v0, a, t), v = velocityAt(v0, a, t);
      for (let i = 0; i < 3; i++) {
        expect(p[i] - p0[i]).toBeCloseTo(v0[i] * t + 0.5 * a[i] * t * t, 9);
        expect(v[i]).toBeCloseTo(v0[i] + a[i] * t, 9);
      }
    }));
  });

  it('"valid for constant acceleration": RK4 is exact for constant a, and no suvat equation fits a spring', () => {
    const err = integrationError('rk4', constantAccelerationMotion(-9.81), 0, 12, 0.1, 20);
    expect(err.maxPositionError).toBeLessThan(1e-12);
    // the spring x = cos 2t: over [0, 1] the average velocity is not (u + v)/2
    const spring = springMotion(4);
    const x = new Float64Array(1), v = new Float64Array(1);
    spring.exact(1, [1], [0], x, v);
    const s = x[0] - 1, u = 0, t = 1;
    expect(Math.abs(s - (t * (u + v[0])) / 2)).toBeGreaterThan(0.1);
  });

  it('explicit Euler multiplies a spring’s energy by exactly 1 + kΔt² per step (lesson 1)', () => {
    const k = 4, dt = 0.1;
    const run = integrate('euler', springMotion(k).accel, 1, 0, dt, 10);
    for (let i = 1; i <= 10; i++) {
      const e0 = springEnergy(k, [run.x[i - 1]], [run.v[i - 1]]);
      const e1 = springEnergy(k, [run.x[i]], [run.v[i]]);
      expect(e1 / e0).toBeCloseTo(1 + k * dt * dt, 12);
    }
  });

  it('halving Δt divides RK4’s error by about 2⁴ = 16 and Euler’s by about 2 (lesson 1 exercise)', () => {
    expect(measureOrder('rk4', springMotion(4), 1, 0, 2, 200)).toBeCloseTo(4, 1);
    expect(measureOrder('euler', springMotion(4), 1, 0, 2, 200)).toBeCloseTo(1, 1);
  });
});

// ───────────────────────── slide "Degrees of freedom" ─────────────────────────

describe('slide "Degrees of freedom"', () => {
  it('the six joint types of the slide have 1, 1, 2, 3, 1, 3 DoF', () => {
    expect([JOINT_DOF.revolute, JOINT_DOF.prismatic, JOINT_DOF.cylindrical, JOINT_DOF.planar, JOINT_DOF.screw, JOINT_DOF.spherical]).toEqual([1, 1, 2, 3, 1, 3]);
  });

  it('a chain’s DoF is the sum over its joints (the humanoid: 6 spherical + 4 revolute = 22)', () => {
    for (const name of ['planar2', 'planar3', 'humanoid', 'joint-gallery', 'puma560', 'panda']) {
      const chain = loadChain(name);
      expect(new Skeleton(chain).dof).toBe(chain.joints.reduce((n, j) => n + JOINT_DOF[j.type], 0));
    }
    expect(new Skeleton(loadChain('humanoid')).dof).toBe(22);
  });
});

// ───────────────────────── slide "Two joint chain" ─────────────────────────

describe('slide "Two joint chain": P1, P2 and P2 (expanded) against forward kinematics', () => {
  it('the slide’s P1 and P2 equal the FK of the planar2 chain and of any two-link chain', () => {
    fc.assert(fc.property(finite(0.2, 2), finite(0.2, 2), angle, angle, (L1, L2, t1, t2) => {
      const sk = new Skeleton(twoLinkChain(L1, L2));
      sk.setQ([t1, t2]);
      // P1: Px1 = L1 cos θ1, Py1 = L1 sin θ1
      const Px1 = L1 * Math.cos(t1), Py1 = L1 * Math.sin(t1);
      expect(sk.jointFrame[16 + 12]).toBeCloseTo(Px1, 12);
      expect(sk.jointFrame[16 + 13]).toBeCloseTo(Py1, 12);
      // P2: Px2 = Px1 + L2 cos(θ1 + θ2), Py2 = Py1 + L2 sin(θ1 + θ2)
      expect(sk.effectorFrame[12]).toBeCloseTo(Px1 + L2 * Math.cos(t1 + t2), 12);
      expect(sk.effectorFrame[13]).toBeCloseTo(Py1 + L2 * Math.sin(t1 + t2), 12);
      // P2 (expanded), as the core implements it
      const p = twoLinkFK(L1, L2, t1, t2);
      expect(p.x).toBeCloseTo(sk.effectorFrame[12], 12);
      expect(p.y).toBeCloseTo(sk.effectorFrame[13], 12);
    }));
    const planar2 = new Skeleton(loadChain('planar2'));
    planar2.setQ([0.4, -1.1]);
    expect(planar2.effectorFrame[12]).toBeCloseTo(Math.cos(0.4) + Math.cos(-0.7), 12);
  });

  it('"easily generalisable to n joints": P = Σ Lᵢ (cos, sin)(θ1 + … + θi) for planar4 and planar10', () => {
    for (const name of ['planar3', 'planar4', 'planar10']) {
      const chain = loadChain(name);
      const lengths = [...chain.joints.slice(1).map((j) => j.origin.xyz[0]), chain.effectors[0].origin.xyz[0]];
      const sk = new Skeleton(chain);
      fc.assert(fc.property(fc.array(angle, { minLength: sk.dof, maxLength: sk.dof }), (q) => {
        sk.setQ(q);
        let x = 0, y = 0, sum = 0;
        q.forEach((t, i) => { sum += t; x += lengths[i] * Math.cos(sum); y += lengths[i] * Math.sin(sum); });
        expect(sk.effectorFrame[12]).toBeCloseTo(x, 10);
        expect(sk.effectorFrame[13]).toBeCloseTo(y, 10);
      }), { numRuns: 50 });
    }
  });
});

// ───────────────────────── slide "Analytical solution (geometric)" ─────────────────────────

describe('slide "Analytical solution (geometric)"', () => {
  const reachable = fc.tuple(finite(0.3, 1.5), finite(0.3, 1.5), angle, finite(0.02, 0.98)).map(([l1, l2, phi, f]) => {
    const { inner, outer } = workspaceAnnulus(l1, l2);
    const r = inner + f * (outer - inner);
    return { l1, l2, x: r * Math.cos(phi), y: r * Math.sin(phi) };
  });

  it('the corrected formulas (law of cosines, then atan2) land on the target with both elbows', () => {
    fc.assert(fc.property(reachable, ({ l1, l2, x, y }) => {
      const s = twoLinkIK(l1, l2, x, y);
      expect(s.reachable).toBe(true);
      for (const pose of [s.elbowPositive, s.elbowNegative]) {
        const p = twoLinkFK(l1, l2, pose.theta1, pose.theta2);
        expect(Math.hypot(p.x - x, p.y - y)).toBeLessThan(1e-9);
      }
      // the lessons' formulas, written out: cos θ2 = (r² − l1² − l2²)/(2 l1 l2),
      // θ1 = atan2(y, x) − atan2(l2 sin θ2, l1 + l2 cos θ2)
      const t2 = Math.acos((x * x + y * y - l1 * l1 - l2 * l2) / (2 * l1 * l2));
      const t1 = Math.atan2(y, x) - Math.atan2(l2 * Math.sin(t2), l1 + l2 * Math.cos(t2));
      const p = twoLinkFK(l1, l2, t1, t2);
      expect(Math.hypot(p.x - x, p.y - y)).toBeLessThan(1e-9);
    }));
  });

  it('the slide’s θ2 (its acos) is the interior angle γ = π − θ2 of the FK convention', () => {
    fc.assert(fc.property(reachable, ({ l1, l2, x, y }) => {
      const gamma = slideTheta2(l1, l2, x, y);
      const t2 = twoLinkIK(l1, l2, x, y).elbowPositive.theta2;
      expect(gamma).toBeCloseTo(Math.PI - t2, 7);
    }));
    // …so it equals the joint angle only when γ = 90°, i.e. r² = l1² + l2²
    expect(slideTheta2(1, 1, 1, 1)).toBeCloseTo(twoLinkIK(1, 1, 1, 1).elbowPositive.theta2, 12);
    // and it is NaN out of reach
    expect(slideTheta2(1, 0.7, 3, 0)).toBeNaN();
  });

  it('the slide’s formulas, taken literally, miss the target (lesson 5: l1 = 1, l2 = 0.7, target (1.1, 0.9))', () => {
    const [l1, l2, x, y] = [1, 0.7, 1.1, 0.9];
    const gamma = slideTheta2(l1, l2, x, y);
    const t1 = slideTheta1(l1, l2, x, y, gamma);
    const p = twoLinkFK(l1, l2, t1, gamma);
    expect(Math.hypot(p.x - x, p.y - y)).toBeGreaterThan(1);
    // even with the correct θ2, the slide's θ1 is neither elbow's θ1
    const s = twoLinkIK(l1, l2, x, y);
    const t1b = slideTheta1(l1, l2, x, y, s.elbowPositive.theta2);
    expect(Math.abs(t1b - s.elbowPositive.theta1)).toBeGreaterThan(0.5);
    expect(Math.abs(t1b - s.elbowNegative.theta1)).toBeGreaterThan(0.05);
    // the lesson's 0/0 case: l1 = l2 = 1, target (1, 1)
    expect(slideTheta1(1, 1, 1, 1, slideTheta2(1, 1, 1, 1))).toBeNaN();
    const e = twoLinkIK(1, 1, 1, 1).elbowPositive;
    expect(e.theta1).toBeCloseTo(0, 12);
    expect(e.theta2).toBeCloseTo(Math.PI / 2, 12);
  });

  it('the slide’s θ1 is the "angles from the y axis" solution with the wrong sign on x·l2·sin θ2', () => {
    // angles measured from +y towards +x: x = l1 sin a + l2 sin(a + b), y = l1 cos a + l2 cos(a + b)
    fc.assert(fc.property(finite(0.3, 1.5), finite(0.3, 1.5), finite(-1.4, 1.4), finite(0.2, 2.8), (l1, l2, a, b) => {
      const x = l1 * Math.sin(a) + l2 * Math.sin(a + b), y = l1 * Math.cos(a) + l2 * Math.cos(a + b);
      const k1 = l1 + l2 * Math.cos(b), k2 = l2 * Math.sin(b);
      // the exact solution in that convention
      expect(Math.atan2(x * k1 - y * k2, y * k1 + x * k2)).toBeCloseTo(a, 9);
      // the slide's ratio differs only in that sign, so it agrees when x·k2 = 0 …
      const slide = slideTheta1(l1, l2, x, y, b);
      if (Math.abs(x * k2) > 0.05 && Math.abs(y * k1 - x * k2) > 0.05 && Math.abs(x * k1 - y * k2) > 0.05) {
        const t = Math.tan(a), tSlide = Math.tan(slide);
        expect(Math.abs(t - tSlide)).toBeGreaterThan(1e-6);
      }
    }));
    // … e.g. on the y axis (x = 0), where it gives a modulo π
    const [l1, l2, b] = [1, 0.7, 1.0];
    const a = -Math.atan2(l2 * Math.sin(b), l1 + l2 * Math.cos(b)); // the a that puts the tip on the y axis
    const x = l1 * Math.sin(a) + l2 * Math.sin(a + b), y = l1 * Math.cos(a) + l2 * Math.cos(a + b);
    expect(Math.abs(x)).toBeLessThan(1e-12);
    expect(slideTheta1(l1, l2, x, y, b)).toBeCloseTo(a, 9);
  });

  it('reachable exactly in the annulus |l1 − l2| ≤ r ≤ l1 + l2', () => {
    fc.assert(fc.property(finite(0.3, 1.5), finite(0.3, 1.5), finite(0, 3.5), angle, (l1, l2, r, phi) => {
      const s = twoLinkIK(l1, l2, r * Math.cos(phi), r * Math.sin(phi));
      const inside = r >= Math.abs(l1 - l2) + 1e-9 && r <= l1 + l2 - 1e-9;
      const outside = r < Math.abs(l1 - l2) - 1e-9 || r > l1 + l2 + 1e-9;
      if (inside) expect(s.reachable).toBe(true);
      if (outside) expect(s.reachable).toBe(false);
    }));
  });
});

// ───────────────────────── slides "Cyclic Coordinate Descent" and "CCD - Optimisation/modification" ─────────────────────────

describe('slides "Cyclic Coordinate Descent" and "CCD - Optimisation/modification" (lesson 6)', () => {
  // the core's default: the lecture variant, whose CCD step is the lecture file's rule (every layer off)
  const plain = (extra: Partial<Parameters<typeof withDefaults>[0]> = {}) => {
    const options = withDefaults(extra);
    expect(lectureStep('ccd', options)).toBe(true);
    return options;
  };
  const target = fc.tuple(finite(-2.5, 2.5), finite(-2.5, 2.5)).filter(([x, y]) => Math.hypot(x, y) > 0.2);

  it('each update turns joint i by Δθ = atan2(aᵢ·(r × d), r·d), r = p − oᵢ, d = t − oᵢ, which puts p on the line from oᵢ to t', () => {
    fc.assert(fc.property(fc.tuple(angle, angle, angle), target, (q, [tx, ty]) => {
      const sk = new Skeleton(loadChain('planar3'));
      sk.setQ(q);
      const problem = makeProblem(sk, [{ position: [tx, ty, 0] }]);
      const ws = createCcdWorkspace(problem);
      // by hand, from forward kinematics: the tip joint j3 goes first (the slide's frames, Lander 1998)
      const o = [sk.jointFrame[2 * 16 + 12], sk.jointFrame[2 * 16 + 13]];
      const p = [sk.effectorFrame[12], sk.effectorFrame[13]];
      const r = [p[0] - o[0], p[1] - o[1]], d = [tx - o[0], ty - o[1]];
      if (Math.hypot(...r) < 1e-3 || Math.hypot(...d) < 1e-3) return;
      const expected = Math.atan2(r[0] * d[1] - r[1] * d[0], r[0] * d[0] + r[1] * d[1]); // a = ẑ
      const before = sk.q[2];
      const trace = ccdPartialSweep(problem, ws, plain(), 1);
      expect(trace.substeps?.[0].joint).toBe(2);
      expect(trace.substeps?.[0].angle).toBeCloseTo(expected, 9);
      expect(sk.q[2] - before).toBeCloseTo(expected, 9);
      // after the turn the effector lies on the ray from the joint towards the target
      const r2 = [sk.effectorFrame[12] - o[0], sk.effectorFrame[13] - o[1]];
      expect(Math.abs(r2[0] * d[1] - r2[1] * d[0]) / (Math.hypot(...r2) * Math.hypot(...d))).toBeLessThan(1e-9);
      expect(r2[0] * d[0] + r2[1] * d[1]).toBeGreaterThan(0);
    }), { numRuns: 100 });
  });

  it('damping caps the turn per step, not the joint’s range: every turn ≤ damping, yet the chain turns far and converges', () => {
    const sk = new Skeleton(loadChain('planar4'));
    sk.setQ([0.3, 0.3, 0.3, 0.3]);
    const problem = makeProblem(sk, [{ position: [0.6, 1.6, 0] }]); // lesson 6's race
    const options = plain({ damping: 0.1, maxIterations: 500 });
    const ws = ccdSolver.createWorkspace(problem, options);
    let largest = 0;
    for (let i = 0; i < 500; i++) {
      const trace = ccdSolver.step(problem, ws, options);
      for (const sub of trace.substeps ?? []) largest = Math.max(largest, Math.abs(sub.angle));
      if (trace.errorAfter < 1e-3) break;
    }
    expect(largest).toBeLessThanOrEqual(0.1 + 1e-12);
    expect(largest).toBeGreaterThan(0.099); // the cap was reached: turns were really damped
    const turned = Math.max(...[0.3, 0.3, 0.3, 0.3].map((q0, v) => Math.abs(sk.q[v] - q0)));
    expect(turned).toBeGreaterThan(0.3); // several capped steps add up: no range was limited
    expect(Math.hypot(sk.effectorFrame[12] - 0.6, sk.effectorFrame[13] - 1.6)).toBeLessThan(1e-3);
  });

  it('overshooting multiplies each turn of the plain rule by the overshoot factor', () => {
    fc.assert(fc.property(fc.tuple(angle, angle, angle), target, finite(0.5, 1.5), (q, [tx, ty], k) => {
      const sk = new Skeleton(loadChain('planar3'));
      sk.setQ(q);
      const problem = makeProblem(sk, [{ position: [tx, ty, 0] }]);
      const trace = ccdPartialSweep(problem, createCcdWorkspace(problem), plain({ overshoot: k }), 1);
      const sub = trace.substeps![0];
      expect(sub.angle).toBeCloseTo(k * sub.desired, 9);
    }), { numRuns: 50 });
  });
});

// ───────────────────────── slides "What is a Jacobian?" and "Computing the Jacobian" ─────────────────────────

describe('slides "What is a Jacobian?" and "Computing the Jacobian (analytically)"', () => {
  it('∂p/∂θᵢ = aᵢ × qᵢ, with aᵢ the unit world axis and qᵢ = p − oᵢ, equals the core’s analytic and numerical Jacobians', () => {
    for (const name of ['planar3', 'planar4', 'spatial7', 'puma560', 'panda']) {
      const sk = new Skeleton(loadChain(name));
      fc.assert(fc.property(fc.array(finite(-1.5, 1.5), { minLength: sk.dof, maxLength: sk.dof }), (q) => {
        sk.setQ(q);
        sk.clampToLimits(); sk.forward();
        const n = sk.dof;
        const JA = jacobianOf(sk);
        const JN = numericalJacobian(sk, [0], 3, new Float64Array(3 * n));
        const p = [sk.effectorFrame[12], sk.effectorFrame[13], sk.effectorFrame[14]];
        for (let i = 0; i < sk.jointCount; i++) {
          // the slide's formula, computed here from the joint's world frame
          const F = sk.jointFrame, f = 16 * i;
          const l = [sk.axis[3 * i], sk.axis[3 * i + 1], sk.axis[3 * i + 2]];
          const a = [0, 1, 2].map((r) => F[f + r] * l[0] + F[f + 4 + r] * l[1] + F[f + 8 + r] * l[2]);
          expect(Math.hypot(a[0], a[1], a[2])).toBeCloseTo(1, 12);
          const qi = [p[0] - F[f + 12], p[1] - F[f + 13], p[2] - F[f + 14]];
          const cross = [a[1] * qi[2] - a[2] * qi[1], a[2] * qi[0] - a[0] * qi[2], a[0] * qi[1] - a[1] * qi[0]];
          const v = sk.qOffset[i];
          for (let r = 0; r < 3; r++) {
            expect(JA[r * n + v]).toBeCloseTo(cross[r], 12);
            expect(JN[r * n + v]).toBeCloseTo(cross[r], 8);
          }
        }
      }), { numRuns: 30 });
    }
  });

  it('lesson 7’s conditions: a prismatic column is aᵢ itself, a screw column aᵢ × qᵢ + h·aᵢ (joint-gallery, against FK differences)', () => {
    const sk = new Skeleton(loadChain('joint-gallery'));
    const [prismatic, screw] = [sk.jointIndex('prismatic'), sk.jointIndex('screw')];
    expect(sk.pitch[screw]).toBeGreaterThan(0);
    fc.assert(fc.property(fc.array(finite(-1, 1), { minLength: sk.dof, maxLength: sk.dof }), (q) => {
      sk.setQ(q);
      sk.clampToLimits(); sk.forward();
      const n = sk.dof;
      const JN = numericalJacobian(sk, [0], 3, new Float64Array(3 * n));
      const p = [sk.effectorFrame[12], sk.effectorFrame[13], sk.effectorFrame[14]];
      const worldAxis = (i: number) => [0, 1, 2].map((r) => sk.jointFrame[16 * i + r] * sk.axis[3 * i] + sk.jointFrame[16 * i + 4 + r] * sk.axis[3 * i + 1] + sk.jointFrame[16 * i + 8 + r] * sk.axis[3 * i + 2]);
      const a = worldAxis(prismatic), v = sk.qOffset[prismatic];
      for (let r = 0; r < 3; r++) expect(JN[r * n + v]).toBeCloseTo(a[r], 7);
      const b = worldAxis(screw), w = sk.qOffset[screw], h = sk.pitch[screw];
      const qi = [0, 1, 2].map((r) => p[r] - sk.jointFrame[16 * screw + 12 + r]);
      const column = [b[1] * qi[2] - b[2] * qi[1] + h * b[0], b[2] * qi[0] - b[0] * qi[2] + h * b[1], b[0] * qi[1] - b[1] * qi[0] + h * b[2]];
      for (let r = 0; r < 3; r++) expect(JN[r * n + w]).toBeCloseTo(column[r], 7);
    }), { numRuns: 30 });
  });

  it('the two-link Jacobian by hand, and det J = L1 L2 sin θ2 = ±(manipulability) (lessons 3 and 7)', () => {
    fc.assert(fc.property(finite(0.3, 1.5), finite(0.3, 1.5), angle, angle, (L1, L2, t1, t2) => {
      const sk = new Skeleton(twoLinkChain(L1, L2));
      sk.setQ([t1, t2]);
      const J = jacobianOf(sk);
      const s1 = Math.sin(t1), c1 = Math.cos(t1), s12 = Math.sin(t1 + t2), c12 = Math.cos(t1 + t2);
      const byHand = [-L1 * s1 - L2 * s12, -L2 * s12, L1 * c1 + L2 * c12, L2 * c12];
      [J[0], J[1], J[2], J[3]].forEach((x, i) => expect(x).toBeCloseTo(byHand[i], 12));
      const det = J[0] * J[3] - J[1] * J[2];
      expect(det).toBeCloseTo(L1 * L2 * Math.sin(t2), 12);
      const ws = createSvdWorkspace(2, 2);
      expect(manipulability(svd(selectRows(J, 2, [0, 1]), 2, 2, ws).sigma)).toBeCloseTo(Math.abs(det), 10);
    }));
  });

  it('J·Δθ ≈ Δp to first order: the prediction error falls about 4× when Δθ is halved', () => {
    const sk = new Skeleton(loadChain('spatial7'));
    const q = [0.3, -0.4, 0.5, 0.6, -0.2, 0.3, 0.1];
    const dir = [0.2, -0.5, 0.1, 0.4, 0.3, -0.2, 0.6];
    sk.setQ(q);
    const J = jacobianOf(sk);
    const p0 = [sk.effectorFrame[12], sk.effectorFrame[13], sk.effectorFrame[14]];
    const predictionError = (h: number) => {
      const dq = Float64Array.from(dir, (d) => d * h);
      sk.setQ(q.map((x, i) => x + dq[i]));
      const predicted = mulJ(new Float64Array(3), J, dq, 3, 7);
      return Math.hypot(...[0, 1, 2].map((r) => sk.effectorFrame[12 + r] - p0[r] - predicted[r]));
    };
    for (const h of [0.1, 0.05, 0.025]) {
      const ratio = predictionError(h) / predictionError(h / 2);
      expect(ratio).toBeGreaterThan(3.5);
      expect(ratio).toBeLessThan(4.5);
    }
  });

  it('the slide’s J ≈ Δp/Δθ, read column by column: (p(θ + h·eᵢ) − p(θ))/h → ∂p/∂θᵢ, with an error ∝ h', () => {
    const sk = new Skeleton(loadChain('spatial7'));
    const q = [0.3, -0.4, 0.5, 0.6, -0.2, 0.3, 0.1];
    sk.setQ(q);
    const J = jacobianOf(sk);
    const p0 = [sk.effectorFrame[12], sk.effectorFrame[13], sk.effectorFrame[14]];
    for (let i = 0; i < 7; i++) {
      const columnError = (h: number) => {
        sk.setQ(q.map((x, k) => (k === i ? x + h : x)));
        return Math.hypot(...[0, 1, 2].map((r) => (sk.effectorFrame[12 + r] - p0[r]) / h - J[r * 7 + i]));
      };
      expect(columnError(1e-3)).toBeLessThan(5e-3);
      const ratio = columnError(0.02) / columnError(0.01);
      expect(ratio).toBeGreaterThan(1.7);
      expect(ratio).toBeLessThan(2.3);
    }
  });
});

// ───────────────────────── slides "Inverting the Jacobian" ─────────────────────────

describe('slides "Inverting the Jacobian"', () => {
  const pose = (name: string, q: number[]) => { const sk = new Skeleton(loadChain(name)); sk.setQ(q); return sk; };

  it('transpose: α = ⟨e, JJᵀe⟩/⟨JJᵀe, JJᵀe⟩ minimises |e − αJJᵀe|², and is what the core’s solver uses', () => {
    fc.assert(fc.property(fc.tuple(angle, angle, angle), fc.tuple(finite(-2, 2), finite(-2, 2)), (q, t) => {
      const sk = pose('planar3', q);
      const J = selectRows(jacobianOf(sk), 3, [0, 1]);
      const e = Float64Array.from([t[0] - sk.effectorFrame[12], t[1] - sk.effectorFrame[13]]);
      const { alpha } = transposeStep(J, 2, 3, e);
      const g = new Float64Array(3);
      for (let c = 0; c < 3; c++) g[c] = J[c] * e[0] + J[3 + c] * e[1]; // Jᵀe
      const jjte = mulJ(new Float64Array(2), J, g, 2, 3);
      const formula = (e[0] * jjte[0] + e[1] * jjte[1]) / (jjte[0] ** 2 + jjte[1] ** 2);
      if (!(jjte[0] ** 2 + jjte[1] ** 2 > 1e-12)) return;
      expect(alpha).toBeCloseTo(formula, 9);
      const residual = (a: number) => Math.hypot(e[0] - a * jjte[0], e[1] - a * jjte[1]);
      expect(residual(alpha)).toBeLessThanOrEqual(residual(alpha * 1.01) + 1e-12);
      expect(residual(alpha)).toBeLessThanOrEqual(residual(alpha * 0.99) + 1e-12);
    }), { numRuns: 100 });
    // the core's solver reports the same α on its first step (planar2, lesson 8's exercise)
    const sk = pose('planar2', [0.3, 0.6]);
    const problem = makeProblem(sk, [{ position: [0.8, 1.2, 0] }]);
    const options = withDefaults({}); // the lecture variant: Δθ = αJᵀe, nothing else
    expect(lectureStep('jacobian-transpose', options)).toBe(true);
    const J = selectRows(jacobianOf(sk), 2, [0, 1]);
    const e = Float64Array.from([0.8 - sk.effectorFrame[12], 1.2 - sk.effectorFrame[13]]);
    const expected = transposeStep(J, 2, 2, e).alpha;
    const trace = jacobianTransposeSolver.step(problem, jacobianTransposeSolver.createWorkspace(problem, options), options);
    expect(trace.jacobian?.alpha).toBeCloseTo(expected, 12);
    expect(expected).toBeCloseTo(0.2212, 3);
  });

  it('pseudo-inverse: the slide’s (JᵀJ)⁻¹Jᵀ is J† when J is square and regular (two links) …', () => {
    fc.assert(fc.property(angle, angle.filter((t) => Math.abs(Math.sin(t)) > 0.1), finite(-1, 1), finite(-1, 1), (t1, t2, ex, ey) => {
      const J = selectRows(jacobianOf(pose('planar2', [t1, t2])), 2, [0, 1]);
      const e = Float64Array.from([ex, ey]);
      const slide = slidePseudoInverseStep(J, 2, 2, e)!;
      const pinv = pseudoInverseStep(J, 2, 2, e);
      expect(slide).not.toBeNull();
      for (let i = 0; i < 2; i++) expect(slide[i]).toBeCloseTo(pinv[i], 8);
    }));
  });

  it('… but never exists for a redundant chain (n > m), where Jᵀ(JJᵀ)⁻¹ and the SVD do', () => {
    fc.assert(fc.property(fc.tuple(angle, angle, angle), finite(-1, 1), finite(-1, 1), (q, ex, ey) => {
      const J = selectRows(jacobianOf(pose('planar3', q)), 3, [0, 1]);
      const e = Float64Array.from([ex, ey]);
      expect(slidePseudoInverseStep(J, 2, 3, e)).toBeNull();
      const sigma = svdOf(J, 2, 3).sigma;
      const right = rightInverseStep(J, 2, 3, e);
      const pinv = pseudoInverseStep(J, 2, 3, e);
      // J J† J = J (a Penrose condition), and J J† e = e when J has full row rank
      const moved = mulJ(new Float64Array(2), J, pinv, 2, 3);
      if (sigma[1] > 1e-3) {
        expect(right).not.toBeNull();
        for (let i = 0; i < 3; i++) expect(right![i]).toBeCloseTo(pinv[i], 6);
        expect(moved[0]).toBeCloseTo(ex, 6);
        expect(moved[1]).toBeCloseTo(ey, 6);
      }
    }), { numRuns: 100 });
    // a 7-joint arm reaching a point (3 rows): JᵀJ is 7×7 of rank ≤ 3
    const J = jacobianOf(pose('spatial7', [0.3, -0.4, 0.5, 0.6, -0.2, 0.3, 0.1]));
    expect(slidePseudoInverseStep(J, 3, 7, Float64Array.from([0.1, 0.2, 0.3]))).toBeNull();
  });

  it('the pseudo-inverse is the smallest Δθ among those with J·Δθ = e', () => {
    const J = selectRows(jacobianOf(pose('planar3', [0.3, 0.5, 0.4])), 3, [0, 1]);
    const e = Float64Array.from([0.1, -0.05]);
    const best = pseudoInverseStep(J, 2, 3, e);
    // null space of a 2×3 J: the third right singular vector; adding it keeps J·Δθ and grows |Δθ|
    const ws = svdOf(J, 2, 3);
    const V = ws.V; // 3×2 (thin): the null vector is orthogonal to both columns
    const v1 = [V[0], V[2], V[4]], v2 = [V[1], V[3], V[5]];
    const nul = [v1[1] * v2[2] - v1[2] * v2[1], v1[2] * v2[0] - v1[0] * v2[2], v1[0] * v2[1] - v1[1] * v2[0]];
    for (const k of [-0.3, 0.1, 0.5]) {
      const other = Float64Array.from(best, (x, i) => x + k * nul[i]);
      const moved = mulJ(new Float64Array(2), J, other, 2, 3);
      expect(moved[0]).toBeCloseTo(e[0], 9);
      expect(vectorNorm(other)).toBeGreaterThan(vectorNorm(best));
    }
  });

  it('damped least squares Jᵀ(JJᵀ + λ²I)⁻¹e equals Σ σᵢ/(σᵢ² + λ²) vᵢuᵢᵀe, and never exceeds |e|/(2λ)', () => {
    fc.assert(fc.property(fc.tuple(angle, angle, angle), finite(0.01, 1), finite(-1, 1), finite(-1, 1), (q, lambda, ex, ey) => {
      const J = selectRows(jacobianOf(pose('planar3', q)), 3, [0, 1]);
      const e = Float64Array.from([ex, ey]);
      const dls = dampedLeastSquaresStep(J, 2, 3, e, lambda);
      const ws = svdOf(J, 2, 3);
      const svdForm = new Float64Array(3);
      for (let c = 0; c < 2; c++) {
        const s = ws.sigma[c];
        const ue = ws.U[c] * e[0] + ws.U[2 + c] * e[1];
        for (let j = 0; j < 3; j++) svdForm[j] += (s / (s * s + lambda * lambda)) * ue * ws.V[j * 2 + c];
      }
      for (let j = 0; j < 3; j++) expect(dls[j]).toBeCloseTo(svdForm[j], 8);
      expect(vectorNorm(dls)).toBeLessThanOrEqual(vectorNorm(e) / (2 * lambda) + 1e-12);
    }), { numRuns: 100 });
  });

  it('the pseudo-code loop: with the slide’s dp = p − pTarget the error grows; with e = pTarget − p it converges', () => {
    for (const method of ['pseudo-inverse', 'jacobian-transpose', 'dls'] as const) {
      const slide = new IkLoop(pose('planar3', [0.3, 0.6, 0.6]), [1.2, 1.5, 0], { method, sign: 'slide', rows: [0, 1], maxIterations: 5 });
      for (let i = 0; i < 5; i++) slide.stepIteration();
      expect(slide.errors[slide.errors.length - 1], method).toBeGreaterThan(slide.errors[0]);
      const fixed = new IkLoop(pose('planar3', [0.3, 0.6, 0.6]), [1.2, 1.5, 0], { method, sign: 'corrected', rows: [0, 1], maxIterations: 200 });
      for (let i = 0; i < 200 && !fixed.done; i++) fixed.stepIteration();
      expect(fixed.done, method).toBe(true);
      expect(fixed.error(), method).toBeLessThanOrEqual(1e-3);
    }
  });
});

// ───────────────────────── the lessons' contrasts: the lecture variant against a layer ─────────────────────────

describe('lessons 6 and 8: what the lecture variant does, and what a layer changes (the races’ claims)', () => {
  /** Steps `solver` n times from q (no stopping rule, as a race does); the error and pose after each step. */
  function steps(chain: string, q: number[], target: number[], solver: import('../../src/core/ik/types').Solver, partial: Partial<Parameters<typeof withDefaults>[0]>, n: number) {
    const sk = new Skeleton(loadChain(chain));
    sk.setQ(q);
    const problem = makeProblem(sk, [{ position: [target[0], target[1], 0] }]);
    const options = withDefaults(partial);
    const ws = solver.createWorkspace(problem, options);
    const errors = [Math.hypot(sk.effectorFrame[12] - target[0], sk.effectorFrame[13] - target[1])];
    const moves: number[] = [0];
    const traces = [];
    for (let i = 0; i < n; i++) {
      const before = Float64Array.from(sk.q);
      traces.push(structuredClone(solver.step(problem, ws, options))); // (the workspace owns its trace: keep a copy)
      errors.push(Math.hypot(sk.effectorFrame[12] - target[0], sk.effectorFrame[13] - target[1]));
      moves.push(Math.max(...Array.from(sk.q, (x, v) => Math.abs(x - before[v]))));
    }
    const converged = errors.findIndex((e) => e <= 1e-3);
    return { errors, moves, traces, converged: converged < 0 ? Infinity : converged };
  }

  it('CCD near full stretch: the tip joint takes the first sweep’s biggest turn and the lecture rule needs over 100 sweeps; the look-ahead, 1', async () => {
    const { ccdSolver: ccd } = await import('../../src/core/ik/ccd');
    const lecture = steps('planar4', [0.3, 0.3, 0.3, 0.3], [1.0, 2.5], ccd, {}, 150);
    const turns = lecture.traces[0].substeps!.map((x) => [x.joint, Math.abs(x.angle)]);
    expect(turns.map(([j]) => j)).toEqual([3, 2, 1, 0]); // tip to root
    expect(turns[0][1]).toBeGreaterThan(5 * turns[3][1]); // j4 turns over 5× as far as j1
    expect((turns[0][1] * 180) / Math.PI).toBeCloseTo(59, 0); // the lesson: "about 59°"
    expect((turns[3][1] * 180) / Math.PI).toBeCloseTo(10, 0); // "and the root joint j1 by only 10°"
    expect(lecture.converged).toBeGreaterThan(100);
    expect(lecture.converged).toBeLessThan(150);
    expect(steps('planar4', [0.3, 0.3, 0.3, 0.3], [1.0, 2.5], ccd, { ccdLookahead: true }, 3).converged).toBe(1);
  });

  it('beyond reach the pseudo-inverse jitters, DLS settles; a small λ jitters too (or flips between mirror images), a large λ is slow', async () => {
    const { pseudoInverseSolver } = await import('../../src/core/ik/pseudoInverse');
    const { dlsSolver } = await import('../../src/core/ik/dls');
    const q = [0.2, 0.2, 0.2, 0.2], t = [2.82, 1.03];
    const closest = Math.hypot(t[0], t[1]) - 2.8; // planar4's links: 1 + 0.8 + 0.6 + 0.4
    const pinv = steps('planar4', q, t, pseudoInverseSolver, {}, 60);
    expect(Math.max(...pinv.errors.slice(30))).toBeGreaterThan(5 * closest); // thrown far off, late in the run
    expect(Math.max(...pinv.moves.slice(31))).toBeGreaterThan(0.1);
    const dls = (lambda: number) => steps('planar4', q, t, dlsSolver, { lambda }, 60);
    const settled = (run: ReturnType<typeof dls>) => run.moves.findIndex((_, i) => run.moves.slice(i).every((m) => m <= 1e-3));
    const d3 = dls(0.3);
    for (const e of d3.errors.slice(5)) expect(Math.abs(e - closest)).toBeLessThan(1e-3);
    expect(settled(d3)).toBeGreaterThan(0);
    expect(Math.max(...dls(0.1).moves.slice(31))).toBeGreaterThan(0.1); // the default λ jitters here
    const flip = dls(0.2); // error flat, pose flipping
    expect(Math.max(...flip.errors.slice(40)) - Math.min(...flip.errors.slice(40))).toBeLessThan(1e-6);
    expect(Math.min(...flip.moves.slice(40))).toBeGreaterThan(0.1);
    const d1 = dls(1);
    expect(settled(d1)).toBeGreaterThan(settled(d3));
    expect(settled(d1)).toBeGreaterThan(20);
  });

  it('near a singular pose the pseudo-inverse’s error first grows; DLS with λ = 0.3 goes straight in, faster than λ = 0.02 or λ = 1', async () => {
    const { pseudoInverseSolver } = await import('../../src/core/ik/pseudoInverse');
    const { dlsSolver } = await import('../../src/core/ik/dls');
    const q = [0, 0.02, 0.02, 0.02], t = [1.5, 1.0];
    const pinv = steps('planar4', q, t, pseudoInverseSolver, {}, 30);
    expect(Math.max(...pinv.errors)).toBeGreaterThan(1.8 * pinv.errors[0]);
    const d3 = steps('planar4', q, t, dlsSolver, { lambda: 0.3 }, 30);
    for (let i = 1; i < d3.converged; i++) expect(d3.errors[i]).toBeLessThan(d3.errors[i - 1]);
    expect(d3.converged).toBeLessThan(steps('planar4', q, t, dlsSolver, { lambda: 0.02 }, 30).converged);
    expect(d3.converged).toBeLessThan(steps('planar4', q, t, dlsSolver, { lambda: 1 }, 30).converged);
  });

  it('the transpose: Buss’s α beats every fixed α from 0.02 to 1; small ones crawl, large ones overshoot', () => {
    const q = [0.3, 0.3, 0.3], t = [1.2, 1.5];
    const optimal = steps('planar3', q, t, jacobianTransposeSolver, {}, 100);
    const alphas = optimal.traces.slice(0, optimal.converged).map((x) => x.jacobian!.alpha!);
    expect(Math.max(...alphas.slice(5)) / Math.min(...alphas.slice(5))).toBeGreaterThan(2); // it changes from step to step
    for (let a = 0.02; a <= 1.0001; a += 0.01) {
      expect(steps('planar3', q, t, jacobianTransposeSolver, { alphaMode: 'fixed', alpha: a }, 100).converged, `α = ${a}`).toBeGreaterThan(optimal.converged);
    }
    expect(steps('planar3', q, t, jacobianTransposeSolver, { alphaMode: 'fixed', alpha: 0.05 }, 100).converged).toBe(Infinity);
    const big = steps('planar3', q, t, jacobianTransposeSolver, { alphaMode: 'fixed', alpha: 0.5 }, 100);
    expect(big.converged).toBe(Infinity);
    expect(big.errors.some((e, i) => i > 0 && e > big.errors[i - 1])).toBe(true); // it overshoots
  });

  it('beyond reach the lecture’s transpose and DLS stay short of the closest point; with the Newton stretch layer they reach it', async () => {
    const { dlsSolver } = await import('../../src/core/ik/dls');
    const q = new Array(10).fill(0.1), t = [2.5, 2.0];
    const closest = Math.hypot(t[0], t[1]) - 3; // planar10: 3 m of links
    for (const solver of [jacobianTransposeSolver, dlsSolver]) {
      const lecture = steps('planar10', q, t, solver, {}, 50);
      expect(lecture.errors[50] - closest, solver.name).toBeGreaterThan(1e-2);
      const newton = steps('planar10', q, t, solver, { newtonStretch: true }, 50);
      expect(newton.errors[50] - closest, solver.name).toBeLessThan(1e-3);
      expect(newton.traces.some((x) => x.layers?.newton)).toBe(true);
    }
  });

  it('at the straight chain’s saddle the lecture’s methods never move; the saddle escape layer turns them off it', async () => {
    const { dlsSolver } = await import('../../src/core/ik/dls');
    const { ccdSolver: ccd } = await import('../../src/core/ik/ccd');
    const { fabrikSolver } = await import('../../src/core/ik/fabrik');
    for (const solver of [dlsSolver, ccd, fabrikSolver, jacobianTransposeSolver]) {
      const lecture = steps('planar3', [0, 0, 0], [2.5, 0], solver, {}, 30);
      expect(Math.max(...lecture.moves), solver.name).toBe(0);
      expect(lecture.errors[30]).toBeCloseTo(0.5, 12);
      expect(steps('planar3', [0, 0, 0], [2.5, 0], solver, { saddleEscape: true }, 30).converged, solver.name).toBeLessThan(30);
    }
  });
});

// ──────────── the second edition's widgets and claims (lessons 5, 8, 9, 10; issue 16) ────────────

describe('lesson 5: learning the inverse averages the two elbows', () => {
  it('for l1 = 1, l2 = 0.7 and the target (1.1, 0.9) the average of the two solutions is a straight arm that misses by 0.28 m', () => {
    const sol = twoLinkIK(1, 0.7, 1.1, 0.9);
    expect((sol.elbowPositive.theta2 * 180) / Math.PI).toBeCloseTo(67.8, 1);
    expect((sol.elbowNegative.theta2 * 180) / Math.PI).toBeCloseTo(-67.8, 1);
    const mean = [(sol.elbowPositive.theta1 + sol.elbowNegative.theta1) / 2, (sol.elbowPositive.theta2 + sol.elbowNegative.theta2) / 2];
    expect(Math.abs(mean[1])).toBeLessThan(1e-12); // straight
    const p = twoLinkFK(1, 0.7, mean[0], mean[1]);
    expect(Math.hypot(p.x - 1.1, p.y - 0.9)).toBeCloseTo(0.28, 2);
  });
});

describe('lesson 8: the error landscape of the two-link arm, and the solvers’ paths on it', async () => {
  const { criticalPoints, solverPath, pathStretch, squaredError, hessianEigenvalues } = await import('../../src/lessons/model/landscape');
  const arm = () => new Skeleton(loadChain('planar2'));

  it('two minima (E = 0, one per bend), the straight arm pointing at the target a saddle (lowest along each axis, falling along a fold), one maximum', () => {
    const sk = arm(), t = [1.5, 0.5, 0];
    const points = criticalPoints(sk, 1, 1, t);
    const minima = points.filter((c) => c.kind === 'minimum');
    expect(minima).toHaveLength(2);
    for (const m of minima) expect(m.error).toBeLessThan(1e-20);
    expect(minima.map((m) => Math.sign(m.theta[1])).sort()).toEqual([-1, 1]);
    expect(points.filter((c) => c.kind === 'saddle')).toHaveLength(3);
    expect(points.filter((c) => c.kind === 'maximum')).toHaveLength(1);
    const phi = Math.atan2(0.5, 1.5);
    const saddle = points.find((c) => c.kind === 'saddle' && Math.abs(c.theta[1]) < 1e-12)!;
    expect(saddle.theta[0]).toBeCloseTo(phi, 12);
    // the gradient is zero there: E at ±h along each axis is symmetric to first order
    const E = (a: number, b: number) => squaredError(sk, [phi + a, b], t);
    expect(Math.abs(E(1e-6, 0) - E(-1e-6, 0))).toBeLessThan(1e-12);
    expect(Math.abs(E(0, 1e-6) - E(0, -1e-6))).toBeLessThan(1e-12);
    for (const h of [0.01, -0.01]) {
      expect(E(h, 0)).toBeGreaterThan(E(0, 0)); // along θ1: the lowest point
      expect(E(0, h)).toBeGreaterThan(E(0, 0)); // along θ2 too (which is why CCD, one axis at a time, stays)
    }
    const [lo, hi] = hessianEigenvalues(sk, [phi, 0], t);
    expect(lo).toBeLessThan(0);
    expect(hi).toBeGreaterThan(0);
    // the way down is a fold: θ2 one way, θ1 the other
    const folds = [0.2, 0.5, 1, 2].map((k) => E(-0.01 * k, 0.01));
    expect(Math.min(...folds)).toBeLessThan(E(0, 0));
  });

  it('from the widget’s start: CCD’s path is a staircase, the transpose zig-zags (path over 1.5× the straight line), DLS goes nearly straight (within 5 %)', () => {
    const sk = arm(), t = [1.5, 0.5, 0], start: [number, number] = [-0.8, 2.4];
    const ccd = solverPath(sk, 'ccd', start, t, 20);
    for (let k = 1; k < ccd.length; k++) expect(ccd[k][0] === ccd[k - 1][0] || ccd[k][1] === ccd[k - 1][1]).toBe(true);
    expect(ccd.slice(1).some((p, k) => p[0] !== ccd[k][0])).toBe(true);
    expect(ccd.slice(1).some((p, k) => p[1] !== ccd[k][1])).toBe(true);
    const until = (path: [number, number][]) => path.slice(0, path.findIndex((p) => squaredError(sk, p, t) < 1e-6) + 1);
    const transpose = until(solverPath(sk, 'jacobian-transpose', start, t, 100));
    const dls = until(solverPath(sk, 'dls', start, t, 20));
    expect(transpose.length).toBeGreaterThan(1);
    expect(dls.length).toBeGreaterThan(1);
    const tr = pathStretch(transpose), d = pathStretch(dls);
    expect(tr.length / tr.chord).toBeGreaterThan(1.5);
    expect(d.length / d.chord).toBeLessThan(1.05);
    // and they end in the same minimum (bent counter-clockwise)
    expect(transpose[transpose.length - 1][1]).toBeGreaterThan(0);
    expect(dls[dls.length - 1][1]).toBeGreaterThan(0);
  });

  it('on the saddle none of the three moves; nudged along θ1 all three leave it, along θ2 CCD is back on it after one sweep (lesson 9)', () => {
    const sk = arm(), t = [1.5, 0, 0];
    for (const s of ['ccd', 'jacobian-transpose', 'dls'] as const) {
      for (const p of solverPath(sk, s, [0, 0], t, 20)) expect(p).toEqual([0, 0]);
      const along1 = solverPath(sk, s, [0.05, 0], t, 20);
      expect(squaredError(sk, along1[along1.length - 1], t), s).toBeLessThan(1e-6);
    }
    const ccd = solverPath(sk, 'ccd', [0, 0.05], t, 20);
    expect(Math.hypot(...ccd[2])).toBeLessThan(1e-12); // after the first sweep's two updates: (0, 0)
    expect(Math.sqrt(squaredError(sk, ccd[ccd.length - 1], t))).toBeCloseTo(0.5, 12);
    const tr = solverPath(sk, 'jacobian-transpose', [0, 0.05], t, 20), dls = solverPath(sk, 'dls', [0, 0.05], t, 20);
    expect(Math.sqrt(squaredError(sk, tr[tr.length - 1], t))).toBeLessThan(0.01);
    expect(Math.sqrt(squaredError(sk, dls[dls.length - 1], t))).toBeLessThan(1e-6);
  });
});

describe('lesson 8: the null space, N = I − J†J', async () => {
  const { nullSpaceProjector, planarJacobian, applySquare, selfMotion, selfMotionStep, limitCost, limitDescent } = await import('../../src/lessons/model/nullSpace');

  it('J N = 0, N² = N, Nᵀ = N, and its trace (the null space’s dimension) is n − m, at random poses of planar3 and planar4', () => {
    fc.assert(fc.property(fc.array(angle, { minLength: 4, maxLength: 4 }), (q) => {
      for (const name of ['planar3', 'planar4']) {
        const sk = new Skeleton(loadChain(name));
        sk.setQ(q.slice(0, sk.dof));
        const n = sk.dof, J = planarJacobian(sk), N = nullSpaceProjector(J, 2, n);
        const sigma = svdOf(J, 2, n).sigma;
        if (sigma[1] < 1e-6 * sigma[0]) continue; // a singular pose: rank 1, another dimension
        let trace = 0;
        for (let i = 0; i < n; i++) {
          trace += N[i * n + i];
          for (let j = 0; j < n; j++) {
            expect(Math.abs(N[i * n + j] - N[j * n + i])).toBeLessThan(1e-12);
            let nn = 0;
            for (let k = 0; k < n; k++) nn += N[i * n + k] * N[k * n + j];
            expect(Math.abs(nn - N[i * n + j])).toBeLessThan(1e-12);
          }
        }
        expect(trace).toBeCloseTo(n - 2, 10);
        for (let c = 0; c < n; c++) {
          const col = Float64Array.from({ length: n }, (_, i) => N[i * n + c]);
          expect(vectorNorm(mulJ(new Float64Array(2), J, col, 2, n))).toBeLessThan(1e-12);
        }
      }
    }), { numRuns: 100 });
  });

  it('the slider’s self-motion keeps the tip within 1e-9 m over ±3 for every z; the secondary goal lowers H from 1.71 to 0.54 and stops where N∇H = 0', () => {
    const sk = new Skeleton(loadChain('planar3'));
    const q0 = [0.6, 1.8, -1.8];
    sk.setQ(q0);
    const p0 = [sk.effectorFrame[12], sk.effectorFrame[13]];
    for (const z of [[1, 0, 0], [0, 1, 0], [0, 0, 1]]) for (const s of [-3, 3]) {
      const path = selfMotion(sk, q0, z, s);
      let moved = 0;
      for (const q of path) { sk.setQ(q); moved = Math.max(moved, Math.hypot(sk.effectorFrame[12] - p0[0], sk.effectorFrame[13] - p0[1])); }
      expect(moved).toBeLessThan(1e-9);
      expect(Math.max(...Array.from(path[path.length - 1], (x, v) => Math.abs(x - q0[v])))).toBeGreaterThan(0.3); // the joints did move
    }
    const limits = [[-2, 2], [-2, 2], [-2, 2]] as const;
    sk.setQ(q0);
    expect(limitCost(sk.q, limits)).toBeCloseTo(1.71, 2);
    let step = Infinity, k = 0, drift = 0;
    for (; k < 600 && step >= 1e-3; k++) {
      step = selfMotionStep(sk, [p0[0], p0[1]], (q) => limitDescent(q, limits), 0.1);
      drift = Math.max(drift, Math.hypot(sk.effectorFrame[12] - p0[0], sk.effectorFrame[13] - p0[1]));
    }
    expect(k).toBeLessThan(600);
    expect(limitCost(sk.q, limits)).toBeCloseTo(0.54, 2);
    expect(drift).toBeLessThan(1e-6);
    const Ng = applySquare(nullSpaceProjector(planarJacobian(sk), 2, 3), limitDescent(sk.q, limits), 3);
    expect(vectorNorm(Ng)).toBeLessThan(1e-3);
  });
});

describe('lesson 9: what the layers change (the second edition’s numbers)', () => {
  function run(chain: string, q: number[], target: number[], solver: import('../../src/core/ik/types').Solver, partial: Partial<Parameters<typeof withDefaults>[0]>, n: number) {
    const sk = new Skeleton(loadChain(chain));
    sk.setQ(q);
    const problem = makeProblem(sk, [{ position: [target[0], target[1], target[2] ?? 0] }]);
    const options = withDefaults(partial);
    const ws = solver.createWorkspace(problem, options);
    const errors = [Math.hypot(sk.effectorFrame[12] - target[0], sk.effectorFrame[13] - target[1])];
    for (let i = 0; i < n; i++) { solver.step(problem, ws, options); errors.push(Math.hypot(sk.effectorFrame[12] - target[0], sk.effectorFrame[13] - target[1])); }
    const converged = errors.findIndex((e) => e <= 1e-3);
    return { errors, converged: converged < 0 ? Infinity : converged };
  }

  it('the line search: the pseudo-inverse’s error no longer grows from 1.60 m to 3.08 m, and it gets there in 4 iterations instead of 9', async () => {
    const { pseudoInverseSolver } = await import('../../src/core/ik/pseudoInverse');
    const q = [0, 0.02, 0.02, 0.02], t = [1.5, 1.0];
    const lecture = run('planar4', q, t, pseudoInverseSolver, {}, 30);
    expect(lecture.errors[0]).toBeCloseTo(1.60, 2);
    expect(Math.max(...lecture.errors)).toBeCloseTo(3.08, 2);
    expect(lecture.converged).toBe(9);
    const searched = run('planar4', q, t, pseudoInverseSolver, { lineSearch: true }, 30);
    for (let i = 1; i < searched.errors.length; i++) expect(searched.errors[i]).toBeLessThanOrEqual(searched.errors[i - 1]);
    expect(searched.converged).toBe(4);
  });

  it('beyond reach (100 random targets 5–50 % beyond planar10, from 0.1 rad each): the transpose 91, the pseudo-inverse 92, DLS 100 short after 100 iterations; none with the Newton stretch', async () => {
    const { pseudoInverseSolver } = await import('../../src/core/ik/pseudoInverse');
    const { dlsSolver } = await import('../../src/core/ik/dls');
    const { mulberry32 } = await import('../../src/core/ik/solve');
    const random = mulberry32(2024);
    const targets = Array.from({ length: 100 }, () => { const a = 2 * Math.PI * random(), r = 3 * (1.05 + 0.45 * random()); return [r * Math.cos(a), r * Math.sin(a)]; });
    const short = (solver: import('../../src/core/ik/types').Solver, partial: Partial<Parameters<typeof withDefaults>[0]>) =>
      targets.filter((t) => run('planar10', new Array(10).fill(0.1), t, solver, partial, 100).errors[100] - (Math.hypot(t[0], t[1]) - 3) > 1e-3).length;
    expect([short(jacobianTransposeSolver, {}), short(pseudoInverseSolver, {}), short(dlsSolver, {})]).toEqual([91, 92, 100]);
    expect([short(jacobianTransposeSolver, { newtonStretch: true }), short(pseudoInverseSolver, { newtonStretch: true }), short(dlsSolver, { newtonStretch: true })]).toEqual([0, 0, 0]);
  });

  it('restarts: the lecture’s DLS on 40 random UR5 poses (position and orientation to 1e-5): 15 from the straight start, 35 with up to 20 restarts', async () => {
    const { dlsSolver } = await import('../../src/core/ik/dls');
    const { solve, mulberry32 } = await import('../../src/core/ik/solve');
    const random = mulberry32(7);
    const sk = new Skeleton(loadChain('ur5'));
    const counts = [0, 0];
    for (let k = 0; k < 40; k++) {
      sk.setQ(Array.from({ length: sk.dof }, (_, v) => {
        const lo = Number.isFinite(sk.lower[v]) ? sk.lower[v] : -Math.PI, hi = Number.isFinite(sk.upper[v]) ? sk.upper[v] : Math.PI;
        return lo + (hi - lo) * random();
      }));
      const E = sk.effectorFrame;
      const goal = { position: [E[12], E[13], E[14]], rotation: [E[0], E[4], E[8], E[1], E[5], E[9], E[2], E[6], E[10]] };
      [0, 20].forEach((restarts, i) => {
        const problem = makeProblem(new Skeleton(loadChain('ur5')), [goal]);
        if (solve(problem, dlsSolver, { restarts, tolerance: 1e-5, orientationTolerance: 1e-5 }).status === 'converged') counts[i]++;
      });
    }
    expect(counts).toEqual([15, 35]);
  });
});

describe('lesson 10: obstacles switch the avoidance layer on, and the greedy CCD stalls where DLS bends round', () => {
  it('planar10 from straight to (0.2, 1.6) past the playground’s default sphere (centre (1.36, 0.68), radius 0.48): DLS in 9 iterations; CCD stalls after 12 sweeps, 1.96 m short', async () => {
    const { dlsSolver } = await import('../../src/core/ik/dls');
    const { solve } = await import('../../src/core/ik/solve');
    // the sphere the playground puts between this start and target (src/core/chain/defaults.ts defaultObstacles):
    // the midpoint of the tip's start (3, 0) and the target, moved 15 % towards the root; radius min(0.16·reach, 0.6·gap)
    const mid = [(3 + 0.2) / 2, (0 + 1.6) / 2], center: [number, number, number] = [0.85 * mid[0], 0.85 * mid[1], 0];
    const gap = Math.min(Math.hypot(0.2 - center[0], 1.6 - center[1]), Math.hypot(3 - center[0], center[1]));
    const radius = Math.max(0.02 * 3, Math.min(0.16 * 3, 0.6 * gap));
    expect(center[0]).toBeCloseTo(1.36, 10);
    expect(center[1]).toBeCloseTo(0.68, 10);
    expect(radius).toBeCloseTo(0.48, 10);
    const result = (solver: import('../../src/core/ik/types').Solver) => solve(makeProblem(new Skeleton(loadChain('planar10')), [{ position: [0.2, 1.6, 0] }], [{ center, radius }]), solver, { obstacleAvoidance: true });
    const dls = result(dlsSolver), ccd = result(ccdSolver);
    expect([dls.status, dls.iterations]).toEqual(['converged', 9]);
    expect([ccd.status, ccd.iterations]).toEqual(['stalled', 12]);
    expect(ccd.positionError).toBeCloseTo(1.96, 2);
  });
});

describe('the numbers in the prose of lessons 6 and 8 (measured once, kept here)', () => {
  function iterations(chain: string, q: number[], t: number[], solver: import('../../src/core/ik/types').Solver, partial: Partial<Parameters<typeof withDefaults>[0]>, cap = 100) {
    const sk = new Skeleton(loadChain(chain));
    sk.setQ(q);
    const problem = makeProblem(sk, [{ position: [t[0], t[1], 0] }]);
    const options = withDefaults(partial);
    const ws = solver.createWorkspace(problem, options);
    const traces = [];
    for (let i = 1; i <= cap; i++) {
      traces.push(structuredClone(solver.step(problem, ws, options)));
      if (traces[i - 1].errorAfter <= 1e-3) return { n: i, traces };
    }
    return { n: Infinity, traces };
  }

  it('lesson 6: CCD’s first sweep on planar3 takes the error from 2.34 m to about 0.4 m, and it converges in 3', () => {
    const { n, traces } = iterations('planar3', [0, 0, 0], [1.2, 1.5], ccdSolver, {});
    expect(traces[0].errorBefore).toBeCloseTo(2.34, 2);
    expect(traces[0].errorAfter).toBeCloseTo(0.4, 1);
    expect(n).toBe(3);
  });

  it('lesson 8: the fixed α: 0.1 needs 75 iterations, 0.08 and above converge, 0.07 and below do not; the best, about 0.26, 26; Buss’s α 21, alternating near 0.19 and 0.48; DLS 5', async () => {
    const { dlsSolver } = await import('../../src/core/ik/dls');
    const run = (alpha: number) => iterations('planar3', [0.3, 0.3, 0.3], [1.2, 1.5], jacobianTransposeSolver, { alphaMode: 'fixed', alpha }).n;
    expect(run(0.1)).toBe(75);
    expect(run(0.08)).toBeLessThan(100);
    for (const a of [0.02, 0.05, 0.07]) expect(run(a)).toBe(Infinity);
    const fixed = Array.from({ length: 99 }, (_, k) => 0.02 + 0.01 * k).map((a) => [a, run(a)] as const);
    const best = Math.min(...fixed.map(([, n]) => n));
    expect(best).toBe(26);
    expect(fixed.filter(([, n]) => n === best).map(([a]) => a.toFixed(2))).toContain('0.26');
    // from about 0.33 up: no convergence but for a lucky value or two
    expect(fixed.filter(([a, n]) => a >= 0.325 && n < Infinity).length).toBeLessThanOrEqual(2);
    const buss = iterations('planar3', [0.3, 0.3, 0.3], [1.2, 1.5], jacobianTransposeSolver, {});
    expect(buss.n).toBe(21);
    const alphas = buss.traces.slice(5).map((x) => x.jacobian!.alpha!);
    for (const a of alphas) expect(Math.min(Math.abs(a - 0.19), Math.abs(a - 0.48))).toBeLessThan(0.03);
    expect(iterations('planar3', [0.3, 0.3, 0.3], [1.2, 1.5], dlsSolver, {}).n).toBe(5);
  });
  it('lesson 8: beyond reach the pseudo-inverse moves for over a hundred iterations, DLS (λ = 0.3) stops moving after about fifteen; near the singular start λ = 1 needs 13 against 5', async () => {
    const { dlsSolver } = await import('../../src/core/ik/dls');
    const { pseudoInverseSolver } = await import('../../src/core/ik/pseudoInverse');
    /** the last iteration in which a joint moved by more than 1 mrad */
    const lastMove = (solver: import('../../src/core/ik/types').Solver, partial: Partial<Parameters<typeof withDefaults>[0]>, n: number) => {
      const sk = new Skeleton(loadChain('planar4'));
      sk.setQ([0.2, 0.2, 0.2, 0.2]);
      const problem = makeProblem(sk, [{ position: [2.82, 1.03, 0] }]);
      const options = withDefaults(partial);
      const ws = solver.createWorkspace(problem, options);
      let last = 0;
      for (let i = 1; i <= n; i++) {
        const before = Float64Array.from(sk.q);
        solver.step(problem, ws, options);
        if (Array.from(sk.q).some((x, v) => Math.abs(x - before[v]) > 1e-3)) last = i;
      }
      return last;
    };
    expect(lastMove(pseudoInverseSolver, {}, 300)).toBeGreaterThan(100);
    expect(lastMove(pseudoInverseSolver, {}, 300)).toBeLessThan(300);
    const dls = lastMove(dlsSolver, { lambda: 0.3 }, 60);
    expect(dls).toBeGreaterThanOrEqual(12);
    expect(dls).toBeLessThanOrEqual(18);
    expect(iterations('planar4', [0, 0.02, 0.02, 0.02], [1.5, 1.0], dlsSolver, { lambda: 1 }).n).toBe(13);
    expect(iterations('planar4', [0, 0.02, 0.02, 0.02], [1.5, 1.0], dlsSolver, { lambda: 0.3 }).n).toBe(5);
  });
});
