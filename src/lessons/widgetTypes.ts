/**
 * The widgets a lesson can name, and the settings each accepts. Shared by the build (which checks
 * a lesson's `::: widget <type> key=value …` line against this list and turns the values into typed
 * JSON) and by the runtime (which reads that JSON). No DOM here.
 *
 * Setting kinds:
 *   number    one number (also "pi/2", "90deg", in radians)
 *   numbers   a comma- or space-separated list of numbers
 *   string    any text
 *   list      a comma-separated list of words
 *   bool      true/false (a bare "name=true" or "name=false")
 *   chain     the name of a chain preset in public/chains (planar2, planar3, humanoid, …)
 *   solver    a solver name (ccd, fabrik, jacobian-transpose, pseudo-inverse, dls, sdls, analytic)
 *   solvers   a comma-separated list of solver names
 *   enum:a|b  one of the listed words
 */
import { SOLVER_OPTION_SETTINGS } from './solverSettings';

export type SettingKind = 'number' | 'numbers' | 'string' | 'list' | 'bool' | 'chain' | 'solver' | 'solvers' | `enum:${string}`;

interface WidgetSpec {
  /** a short name, used as the widget's accessible label ("Kinematic-equations solver") */
  label: string;
  /** one line for the teacher's reference (lessons/README.md lists these) */
  summary: string;
  /** the live numbers the widget fills into its caption's formulas: \\live{name} */
  outputs?: string[];
  settings: Record<string, SettingKind>;
  /** settings that must be given */
  required?: string[];
  /** whether the widget needs the three.js playground component (lazy-loaded, heavier) */
  heavy?: boolean;
}

/**
 * Solver options a chain-type widget may set directly as settings: every option of the core's
 * registry by its name (src/core/ik/registry.ts OPTIONS), `variant=lecture|enhanced` and each layer
 * among them. Widgets run the lecture variant unless the lesson sets a variant or a layer.
 */
export { SOLVER_OPTION_SETTINGS };

const common: Record<string, SettingKind> = { id: 'string', height: 'number', label: 'string' };

export const WIDGETS: Record<string, WidgetSpec> = {
  chain: {
    label: '3D chain',
    summary: 'The playground’s 3D chain view with its panels (the same component as the playground), configured by the lesson.',
    settings: {
      ...common, chain: 'chain', solver: 'solver', mode: 'enum:fk|ik|step', target: 'numbers', q: 'numbers',
      panels: 'list', race: 'solvers', obstacles: 'bool', ...SOLVER_OPTION_SETTINGS,
    },
    required: ['chain'],
    heavy: true,
  },
  suvat: {
    label: 'Kinematic-equations solver',
    summary: 'The kinematic-equations solver: enter any three of s, u, v, a, t and see every solution.',
    outputs: ['t'],
    settings: { ...common, s: 'number', u: 'number', v: 'number', a: 'number', t: 'number' },
  },
  motion: {
    label: 'Motion plots',
    summary: 'A particle on a line or a projectile, with s-t, v-t and a-t plots sharing one time cursor.',
    outputs: ['t', 's', 'v', 'a'],
    settings: { ...common, mode: 'enum:line|projectile', u: 'number', a: 'number', speed: 'number', angle: 'number', duration: 'number', g: 'number' },
  },
  integrators: {
    label: 'Integrator comparison',
    summary: 'Explicit Euler, semi-implicit Euler and RK4 against the exact solution when the acceleration is not constant.',
    outputs: ['errEuler', 'errSemi', 'errRk4'],
    settings: { ...common, motion: 'enum:spring|drag|constant', k: 'number', c: 'number', g: 'number', x0: 'number', v0: 'number', dt: 'number', duration: 'number' },
  },
  hierarchy: {
    label: 'Joint hierarchy',
    summary: 'A chain’s joint tree next to a 2D view: pick a joint, turn it, see which bones move (bones are directional).',
    outputs: ['selected', 'moved'],
    settings: { ...common, chain: 'chain', plane: 'enum:xy|xz|yz', select: 'string' },
    required: ['chain'],
  },
  'joint-types': {
    label: 'Joint types',
    summary: 'The six joint types of the slide, each animated, with its number of degrees of freedom.',
    outputs: ['time'],
    settings: { ...common, types: 'list' },
  },
  'dof-counter': {
    label: 'Degrees-of-freedom counter',
    summary: 'Count the degrees of freedom of a chain joint by joint, or build one from joint types.',
    outputs: ['dof'],
    settings: { ...common, chains: 'list' },
  },
  chain2d: {
    label: '2D chain',
    summary: 'A light 2D view of any chain with a slider per joint variable (forward kinematics), optional limits and singularity readouts.',
    outputs: ['px', 'py', 'pz', 'w', 'sigma1', 'sigma2', 'q1', 'q2', 'q3', 'q4', 'q5', 'q6'],
    settings: { ...common, chain: 'chain', q: 'numbers', plane: 'enum:xy|xz|yz', show: 'list' },
    required: ['chain'],
  },
  twolink: {
    label: 'Two-joint chain',
    summary: 'The slide’s two-joint chain: sliders for θ1, θ2, L1, L2 and every formula of the slide with live numbers.',
    outputs: ['L1', 'L2', 't1', 't2', 't12', 'c1', 's1', 'c12', 's12', 'px1', 'py1', 'px2', 'py2', 't1deg', 't2deg', 'diff'],
    settings: { ...common, l1: 'number', l2: 'number', theta1: 'number', theta2: 'number' },
  },
  annulus: {
    label: 'Two-link inverse kinematics',
    summary: 'Analytic two-link IK: drag the target; the reachable annulus, both elbow solutions, and the slide’s formulas next to the corrected ones.',
    outputs: ['x', 'y', 'r', 'inner', 'outer', 'gamma', 'slideTheta1', 'theta2', 'theta1', 'theta2neg', 'theta1neg', 'piMinusGamma', 'miss'],
    settings: { ...common, l1: 'number', l2: 'number', target: 'numbers' },
  },
  ik2d: {
    label: 'IK stepper',
    summary: 'A 2D IK stepper: step a solver iteration by iteration (CCD joint by joint, FABRIK pass by pass) with its trace drawn.',
    outputs: ['iteration', 'error', 'q2'],
    settings: {
      ...common, chain: 'chain', solver: 'solver', target: 'numbers', q: 'numbers', plane: 'enum:xy|xz|yz', locked: 'list',
      show: 'list', ...SOLVER_OPTION_SETTINGS,
    },
    required: ['chain'],
  },
  race: {
    label: 'Solver race',
    summary: 'Several solvers (or one solver with different options) on the same problem: error against iteration, and the pose at any iteration.',
    outputs: ['it1', 'it2', 'it3', 'it4', 'it5', 'it6', 'it7', 'it8'],
    settings: { ...common, chain: 'chain', target: 'numbers', q: 'numbers', entries: 'string', iterations: 'number', plane: 'enum:xy|xz|yz', vary: 'string' },
    required: ['chain', 'entries'],
  },
  jacobian: {
    label: 'Jacobian: analytic and numerical',
    summary: 'The Jacobian computed analytically (aᵢ × qᵢ) and numerically (central differences), side by side, live.',
    outputs: ['diff', 'jx1', 'jx2', 'jx3', 'jx4', 'jy1', 'jy2', 'jy3', 'jy4'],
    settings: { ...common, chain: 'chain', q: 'numbers', plane: 'enum:xy|xz|yz' },
    required: ['chain'],
  },
  ellipsoid: {
    label: 'Manipulability ellipse',
    summary: 'The SVD of J drawn as the manipulability ellipse at the effector, with σ₁, σ₂, w = σ₁σ₂ and what 1/σ does near a singularity.',
    outputs: ['sigma1', 'sigma2', 'w'],
    settings: { ...common, chain: 'chain', q: 'numbers', plane: 'enum:xy|xz|yz', lambda: 'number' },
    required: ['chain'],
  },
  'ik-loop': {
    label: 'The IK loop, line by line',
    summary: 'The lecture’s pseudo-code, one line at a time, with the values it computes; the slide’s sign or the corrected one.',
    outputs: ['iteration', 'error'],
    settings: { ...common, chain: 'chain', target: 'numbers', q: 'numbers', method: 'enum:jacobian-transpose|pseudo-inverse|dls', sign: 'enum:slide|corrected', lambda: 'number' },
    required: ['chain'],
  },
  inverses: {
    label: 'Inverting J',
    summary: 'The slide’s (JᵀJ)⁻¹Jᵀ, the right inverse Jᵀ(JJᵀ)⁻¹ and the SVD pseudo-inverse of a planar chain’s J, with J·J*.',
    outputs: ['sigma2'],
    settings: { ...common, chain: 'chain', q: 'numbers' },
    required: ['chain'],
  },
  'cosine-triangle': {
    label: 'The law-of-cosines triangle',
    summary: 'The two-link arm with the triangle of the law of cosines labelled on it (γ, β, φ, θ1, θ2), live with sliders for θ1 and θ2.',
    outputs: ['gamma', 'beta', 'phi', 'theta1', 'theta2', 'piMinusGamma', 'r'],
    settings: { ...common, l1: 'number', l2: 'number', theta1: 'number', theta2: 'number' },
  },
  'resolved-rate': {
    label: 'Joint speeds and tip velocity',
    summary: 'One slider per joint speed θ̇ᵢ, and the tip velocity ṗ = Jθ̇ drawn as an arrow (each joint’s share head to tail); "Move" shows where the tip really goes.',
    outputs: ['pdx', 'pdy', 'speed'],
    settings: { ...common, chain: 'chain', q: 'numbers', qdot: 'numbers' },
    required: ['chain'],
  },
  'error-landscape': {
    label: 'Error landscape',
    summary: 'The two-link arm’s squared error |f(θ) − t|² as a contour map over (θ1, θ2), its minima, saddles and maximum, and the path of CCD, the transpose and DLS on it, step by step; drag the target or the start.',
    outputs: ['step', 'errCcd', 'errTranspose', 'errDls', 'saddles'],
    settings: { ...common, chain: 'chain', target: 'numbers', q: 'numbers', iterations: 'number', lambda: 'number' },
  },
  'null-space': {
    label: 'Null space',
    summary: 'planar3 with its tip pinned: a slider moves the joints along (I − J†J)z and the tip stays put; a secondary goal (away from the joint limits) uses the same motion.',
    outputs: ['drift', 'H', 'nz'],
    settings: { ...common, chain: 'chain', q: 'numbers', limit: 'number' },
  },
  'code-lab': {
    label: 'Code lab',
    summary: 'The lecture’s lab in the page: write ccdAngle(pivot, effector, target) or transposeStep(J, e) in JavaScript; Run grades it against the core’s lecture variant on several targets and draws the result.',
    settings: { ...common, lab: 'enum:ccd-angle|transpose-step' },
    required: ['lab'],
  },
  perf: {
    label: 'Solver timing',
    summary: 'Time per iteration of the solvers on long chains, measured in this browser.',
    settings: { ...common, chains: 'list', solvers: 'solvers', iterations: 'number' },
  },
};

export type WidgetConfig = Record<string, string | number | boolean | number[] | string[]>;
