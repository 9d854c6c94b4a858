// The readouts over the scene, driven by a fake model: a plain object with the PlaygroundModel
// members the readouts read (src/ui/model.ts), no controller, no viewport, no three.js. The skeleton
// is the core's (planar2, the lecture's two unit links), so the effector's position is known: (2, 0, 0)
// at θ = 0, (0, 2, 0) with θ₁ = 90°.
import { describe, expect, it } from 'vitest';
import { Skeleton } from '../../src/core/chain/skeleton';
import { withDefaults } from '../../src/core/ik/solve';
import { readoutTexts, type ReadoutsModel } from '../../src/ui/readouts';
import type { RunStatus, SessionView } from '../../src/ui/model';
import { loadChain } from '../helpers/chains';

function session(sub: number): SessionView {
  return {
    cursor: 5, sub, recorded: 5, liveIterations: 0, options: withDefaults({}),
    history: { length: 5 }, errors: () => 0, liveErrors: new Float64Array(0), liveCount: 0,
  };
}

/** A model in step-through after five CCD iterations, two joint updates into the sixth. */
function fakeModel(over: Partial<ReadoutsModel> = {}): ReadoutsModel {
  const status: RunStatus = 'iterating';
  return {
    mode: 'step',
    main: session(2),
    iteration: () => 5,
    error: () => 0.125,
    rotations: null,
    orientationError: () => 0,
    status: () => status,
    statusDetail: () => '',
    skeleton: new Skeleton(loadChain('planar2')),
    frameMs: 0,
    race: null,
    solver: 'ccd',
    variant: 'lecture',
    ...over,
  };
}

describe('readouts from a PlaygroundModel', () => {
  it('shows the iteration with the joint updates into the next sweep, the error, the status and the solver', () => {
    const t = readoutTexts(fakeModel());
    expect(t.iteration).toBe('5+2');
    expect(Number(t.error)).toBe(0.125);
    expect(t.status).toBe('iterating');
    expect(t.solver).toBe('CCD · lecture');
    // no pose goals, no frame time measured yet, no effector readout outside FK: those badges hide or stay
    expect(t.orientation).toBeNull();
    expect(t.frame).toBeNull();
    expect(t.effector).toBeNull();
  });

  it('counts joint updates only in step-through', () => {
    expect(readoutTexts(fakeModel({ mode: 'ik' })).iteration).toBe('5');
    expect(readoutTexts(fakeModel({ main: session(0) })).iteration).toBe('5');
  });

  it('names a race by its lanes and FK as FK', () => {
    expect(readoutTexts(fakeModel({ race: ['ccd', 'dls', 'fabrik'] })).solver).toBe('Race ×3');
    expect(readoutTexts(fakeModel({ mode: 'fk', race: ['ccd', 'dls'] })).solver).toBe('FK');
    expect(readoutTexts(fakeModel({ solver: 'dls', variant: 'enhanced' })).solver).toBe('DLS · enhanced');
  });

  it('in FK shows where forward kinematics put the effector', () => {
    const sk = new Skeleton(loadChain('planar2'));
    expect(readoutTexts(fakeModel({ mode: 'fk', skeleton: sk })).effector).toBe('(2.00, 0.00, 0.00)');
    sk.q[0] = Math.PI / 2;
    sk.forward();
    expect(readoutTexts(fakeModel({ mode: 'fk', skeleton: sk })).effector).toBe('(0.00, 2.00, 0.00)');
  });

  it('shows the orientation error of pose goals in degrees and the frame time in ms', () => {
    const t = readoutTexts(fakeModel({ rotations: new Float64Array(9), orientationError: () => Math.PI / 36, frameMs: 3.14159 }));
    expect(t.orientation).toBe('5.0°');
    expect(t.frame).toBe('3.1');
  });
});
