/**
 * The lessons as content: they compile, follow the lecture's order, and every exercise's answer is
 * re-derived here independently of the build's computation (by hand formulas, or for iteration
 * counts by running the core's solver directly). Plus the pipeline's pieces: settings, numbers,
 * progress storage, escaping, the page template.
 */
import { describe, expect, it } from 'vitest';
import { join } from 'node:path';
import { readFileSync, readdirSync } from 'node:fs';
import { compileAll, renderSite } from '../../src/lessons/build/site';
import { compileLesson, splitExerciseBody } from '../../src/lessons/build/lesson';
import { chainLibrary } from '../../src/lessons/build/chains';
import { parseAttributes, parseNumberWithPi, parseNumberList } from '../../src/lessons/build/attributes';
import { numericAnswerIsRight, parseTypedNumber } from '../../src/lessons/exerciseTypes';
import { parseProgress } from '../../src/lessons/runtime/progress';
import { parseRaceEntries, parseRaceVary } from '../../src/lessons/raceEntries';
import { variantCaption } from '../../src/lessons/solverSettings';
import { optionsFrom } from '../../src/lessons/chainConfig';
import { variantOf } from '../../src/core/ik/registry';
import { CONTENT_SECURITY_POLICY } from '../../src/lessons/build/page';
import { Skeleton } from '../../src/core/chain/skeleton';
import { makeProblem } from '../../src/core/ik/goals';
import { solve, withDefaults } from '../../src/core/ik/solve';
import { ccdSolver } from '../../src/core/ik/ccd';
import { dlsSolver } from '../../src/core/ik/dls';
import { jacobianTransposeSolver } from '../../src/core/ik/jacobianTranspose';
import { pseudoInverseSolver } from '../../src/core/ik/pseudoInverse';
import { wrapAngle } from '../../src/core/ik/analytic';
import { IkLoop } from '../../src/lessons/model/ikLoop';
import type { Solver, SolverOptions } from '../../src/core/ik/types';

const ROOT = join(__dirname, '..', '..');
const lessons = compileAll(ROOT);
const chains = chainLibrary(ROOT);
const deg = (x: number) => (x * Math.PI) / 180;
const toDeg = (x: number) => (x * 180) / Math.PI;

function solveFrom(chain: string, q: number[], target: number[], solver: Solver, options: Partial<SolverOptions> = {}) {
  const sk = chains.skeleton(chain);
  sk.setQ(q);
  const result = solve(makeProblem(sk, [{ position: [target[0], target[1], 0] }]), solver, options); // the core's default: the lecture variant
  return { sk, result };
}

/** Each exercise's answer, derived independently of build/answers.ts. */
const EXPECTED: Record<string, () => number | string> = {
  // lesson 1
  'kinematic-or-dynamic': () => 'b',
  'throw-down': () => (12 + Math.sqrt(144 - 2 * 9.81 * 5)) / 9.81,
  braking: () => (20 * 20) / (2 * 6),
  range: () => (100 * Math.sin(deg(60))) / 9.81,
  slope: () => 'b',
  'rk4-order': () => 'c',
  // lesson 2 (counted by hand from public/chains/humanoid.json)
  'shoulder-subtree': () => 1,
  'spine-subtree': () => 5,
  'humanoid-root': () => 'b',
  'control-level': () => 'b',
  // lesson 3
  'dof-cyl-sph': () => 2 + 3,
  'humanoid-dof': () => 6 * 3 + 4 * 1,
  'singular-angle': () => 'b',
  // lesson 4
  p2x: () => Math.cos(deg(30)) + 0.8 * Math.cos(deg(90)),
  p2y: () => Math.sin(deg(120)) + 0.8 * Math.sin(deg(30)),
  'planar3-x': () => Math.cos(deg(30)) + Math.cos(deg(60)) + Math.cos(deg(90)),
  'fk-unique': () => 'a',
  // lesson 5: the law of cosines and atan2, written out
  theta2: () => toDeg(Math.acos((1.1 ** 2 + 0.9 ** 2 - 1 - 0.49) / 1.4)),
  theta1: () => {
    const t2 = Math.acos((1.1 ** 2 + 0.9 ** 2 - 1 - 0.49) / 1.4);
    return toDeg(Math.atan2(0.9, 1.1) - Math.atan2(0.7 * Math.sin(t2), 1 + 0.7 * Math.cos(t2)));
  },
  'slide-gamma': () => toDeg(Math.acos((1 + 0.49 - (1.1 ** 2 + 0.9 ** 2)) / 1.4)),
  hole: () => 0.3,
  'solutions-on-edge': () => 'b',
  // lesson 6
  'ccd3-iterations': () => solveFrom('planar3', [0, 0, 0], [1.2, 1.5], ccdSolver).result.iterations,
  'ccd-elbow-guess': () => (wrapAngle(solveFrom('planar2', [0, -0.5], [0.6, 1.2], ccdSolver).sk.q[1]) > 0 ? 'up' : 'down'),
  // the lecture's first CCD sweep on planar4 (links 1, 0.8, 0.6, 0.4), by hand: tip joint first,
  // each joint turned by the angle from r = p − oᵢ to d = t − oᵢ; which joint turned the most?
  'ccd-tip-bias': () => {
    const lengths = [1, 0.8, 0.6, 0.4];
    const q = [0.3, 0.3, 0.3, 0.3], t = [1.0, 2.5];
    const points = () => { // joint origins o₀…o₃ and the tip
      const out = [[0, 0]];
      let a = 0;
      lengths.forEach((l, i) => { a += q[i]; const [x, y] = out[i]; out.push([x + l * Math.cos(a), y + l * Math.sin(a)]); });
      return out;
    };
    const turns: number[] = [];
    for (let i = 3; i >= 0; i--) {
      const p = points();
      const r = [p[4][0] - p[i][0], p[4][1] - p[i][1]], d = [t[0] - p[i][0], t[1] - p[i][1]];
      turns[i] = Math.atan2(r[0] * d[1] - r[1] * d[0], r[0] * d[0] + r[1] * d[1]);
      q[i] += turns[i];
    }
    const most = turns.map(Math.abs).indexOf(Math.max(...turns.map(Math.abs)));
    return `j${most + 1}`;
  },
  'damping-cost': () => {
    const plain = solveFrom('planar4', [0.3, 0.3, 0.3, 0.3], [0.6, 1.6], ccdSolver).result.iterations;
    const damped = solveFrom('planar4', [0.3, 0.3, 0.3, 0.3], [0.6, 1.6], ccdSolver, { damping: 0.1 }).result.iterations;
    return plain < damped ? 'a' : 'b';
  },
  // lesson 7: the two-link Jacobian by hand, and ẑ × q₃
  'j-entry': () => -Math.sin(deg(75)),
  'j3-entry': () => Math.cos(1.5),
  'column-direction': () => 'b',
  // lesson 8
  alpha: () => {
    const [t1, t2] = [0.3, 0.6];
    const p = [Math.cos(t1) + Math.cos(t1 + t2), Math.sin(t1) + Math.sin(t1 + t2)];
    const e = [0.8 - p[0], 1.2 - p[1]];
    const J = [[-Math.sin(t1) - Math.sin(t1 + t2), -Math.sin(t1 + t2)], [Math.cos(t1) + Math.cos(t1 + t2), Math.cos(t1 + t2)]];
    const g = [J[0][0] * e[0] + J[1][0] * e[1], J[0][1] * e[0] + J[1][1] * e[1]]; // Jᵀe
    const jjte = [J[0][0] * g[0] + J[0][1] * g[1], J[1][0] * g[0] + J[1][1] * g[1]];
    return (e[0] * jjte[0] + e[1] * jjte[1]) / (jjte[0] ** 2 + jjte[1] ** 2);
  },
  'jtj-exists': () => 'c',
  'fixed-alpha': () => {
    const run = (alpha: number) => solveFrom('planar3', [0.3, 0.3, 0.3], [1.2, 1.5], jacobianTransposeSolver, { alphaMode: 'fixed', alpha }).result;
    const [a, b] = [run(0.1), run(0.5)];
    const count = (r: typeof a) => (r.status === 'converged' ? r.iterations : Infinity);
    return count(a) < count(b) ? 'a' : 'b';
  },
  // the pseudo-inverse stepped 60 times at the target beyond planar4's reach: does some joint still
  // move by more than 1 mrad per iteration in the second half?
  'pinv-out-of-reach': () => {
    const sk = chains.skeleton('planar4');
    sk.setQ([0.2, 0.2, 0.2, 0.2]);
    const problem = makeProblem(sk, [{ position: [2.82, 1.03, 0] }]);
    const options = withDefaults({});
    const ws = pseudoInverseSolver.createWorkspace(problem, options);
    let moving = false;
    for (let i = 1; i <= 60; i++) {
      const before = Array.from(sk.q);
      pseudoInverseSolver.step(problem, ws, options);
      if (i > 30 && before.some((x, v) => Math.abs(sk.q[v] - x) > 1e-3)) moving = true;
    }
    return moving ? 'jitters' : 'settles';
  },
  'dls-lambda': () => {
    const counts = [0.02, 0.3, 1].map((lambda) => {
      const r = solveFrom('planar4', [0, 0.02, 0.02, 0.02], [1.5, 1.0], dlsSolver, { lambda }).result;
      return r.status === 'converged' ? r.iterations : Infinity;
    });
    return 'abc'[counts.indexOf(Math.min(...counts))];
  },
  'transpose-vs-dls': () => {
    const a = solveFrom('planar3', [0.3, 0.3, 0.3], [1.2, 1.5], jacobianTransposeSolver).result.iterations;
    const b = solveFrom('planar3', [0.3, 0.3, 0.3], [1.2, 1.5], dlsSolver).result.iterations;
    return a < b ? 'a' : 'b';
  },
  'loop-sign': () => {
    const sk = chains.skeleton('planar3');
    sk.setQ([0.3, 0.6, 0.6]);
    const loop = new IkLoop(sk, [1.2, 1.5, 0], { method: 'pseudo-inverse', sign: 'slide', rows: [0, 1], maxIterations: 5 });
    for (let i = 0; i < 5; i++) loop.stepIteration();
    return loop.errors[loop.errors.length - 1] > loop.errors[0] ? 'grows' : 'shrinks';
  },
  // lesson 9
  'fabrik-works-on': () => 'b',
  'humanoid-rows': () => new Skeleton(chains.load('humanoid')).dof,
};

describe('the lessons', () => {
  it('cover the lecture in its order, at least the nine lessons of the issue', () => {
    const words = [/kinematics vs dynamics/i, /hierarch/i, /degrees of freedom/i, /forward kinematics/i, /inverse kinematics and the analytic/i,
      /cyclic coordinate descent/i, /the jacobian/i, /inverting the jacobian/i, /beyond/i];
    expect(lessons.length).toBeGreaterThanOrEqual(words.length);
    words.forEach((w, i) => expect(lessons[i].title).toMatch(w));
    for (const l of lessons) {
      expect(l.summary.length).toBeGreaterThan(20);
      expect(l.headings.filter((h) => h.level === 2).length).toBeGreaterThanOrEqual(3);
      expect(l.exercises.length).toBeGreaterThanOrEqual(2);
      expect(l.widgets.length).toBeGreaterThanOrEqual(2);
    }
  });

  it('every exercise answer is re-derived independently (and no exercise is left unchecked)', () => {
    const all = lessons.flatMap((l) => l.exercises.map((e) => ({ lesson: l.slug, ...e })));
    for (const ex of all) {
      const expected = EXPECTED[ex.id];
      expect(expected, `no independent check for exercise ${ex.lesson}/${ex.id}: add one to EXPECTED`).toBeDefined();
      const value = expected();
      if (typeof value === 'number') {
        expect(ex.kind).toBe('numeric');
        expect(Math.abs((ex.answer as number) - value), `${ex.id}: build ${ex.answer}, independent ${value}`).toBeLessThan(Math.min(1e-6, (ex.tolerance ?? 1) / 100) + 1e-9);
        expect(ex.tolerance).toBeGreaterThan(0);
      } else {
        expect(ex.answer, ex.id).toBe(value);
      }
    }
    expect(Object.keys(EXPECTED).sort()).toEqual(all.map((e) => e.id).sort());
  });

  it('numeric tolerances accept the answer and reject an answer one tolerance and a bit away', () => {
    for (const ex of lessons.flatMap((l) => l.exercises).filter((e) => e.kind === 'numeric')) {
      const a = ex.answer as number, t = ex.tolerance!;
      expect(numericAnswerIsRight(a, a, t)).toBe(true);
      expect(numericAnswerIsRight(Number(a.toFixed(4)), a, t)).toBe(true);
      expect(numericAnswerIsRight(a + 1.5 * t, a, t)).toBe(false);
      expect(numericAnswerIsRight(a - 1.5 * t, a, t)).toBe(false);
    }
  });

  it('predict exercises name a widget of their lesson; widget ids are unique', () => {
    for (const l of lessons) {
      const ids = l.widgets.map((w) => w.id);
      expect(new Set(ids).size).toBe(ids.length);
      for (const ex of l.exercises.filter((e) => e.kind === 'predict')) expect(ids).toContain(ex.widget);
    }
  });

  it('renders pages with a CSP, no inline script, prev/next links and a table of contents', () => {
    const pages = renderSite(lessons);
    expect(pages.has('index.html')).toBe(true);
    expect(CONTENT_SECURITY_POLICY).not.toMatch(/unsafe-eval/);
    expect(CONTENT_SECURITY_POLICY).toMatch(/script-src 'self'/);
    lessons.forEach((l, i) => {
      const html = pages.get(`${l.slug}.html`)!;
      expect(html).toContain('http-equiv="Content-Security-Policy"');
      // the only script is the runtime module, by src
      const scripts = [...html.matchAll(/<script\b([^>]*)>([\s\S]*?)<\/script>/g)];
      expect(scripts).toHaveLength(1);
      expect(scripts[0][1]).toMatch(/type="module" src=/);
      expect(scripts[0][2].trim()).toBe('');
      expect(html).not.toMatch(/\son[a-z]+="/); // no inline event handlers
      expect(html).toContain('class="toc"');
      if (i > 0) expect(html).toContain(`href="./${lessons[i - 1].slug}.html"`);
      if (i < lessons.length - 1) expect(html).toContain(`href="./${lessons[i + 1].slug}.html"`);
      expect(html).not.toContain('katex-error');
      expect(html).not.toMatch(/https?:\/\/(?!www\.w3\.org)/); // nothing from another origin
    });
    for (const l of lessons) expect(pages.get('index.html')).toContain(`href="./${l.slug}.html"`);
  });
});

// Where a slide's formula needs a condition, uses another convention or is wrong, the lesson must
// quote the slide, say so in a check block, and demonstrate it live; tests/core/lecture-formulas
// must prove the finding against the core. One row per finding: lesson order, the slide's form (in a
// slide block), the check's title, the widget that shows it, and the lecture-formulas test.
const SLIDE_CORRECTIONS: { lesson: number; slide: RegExp; check: RegExp; widget: string; test: RegExp }[] = [
  { lesson: 1, slide: /valid for constant acceleration/, check: /s = distance.*constant acceleration/, widget: 'integrators', test: /valid for constant acceleration/ },
  { lesson: 5, slide: /\\operatorname\{acos\}\\left\(\\frac\{l_1\^2 \+ l_2\^2 - \(x\^2\+y\^2\)\}/, check: /interior angle γ/, widget: 'annulus', test: /interior angle γ = π − θ2/ },
  { lesson: 5, slide: /\\operatorname\{atan\}/, check: /θ1 does not solve the arm/, widget: 'annulus', test: /taken literally, miss the target/ },
  { lesson: 6, slide: /damping \(limit the range of rotation of joints\)/, check: /damping \(limit the range/, widget: 'race', test: /damping caps the turn per step/ },
  { lesson: 7, slide: /\\approx \\frac\{\\Delta p\}\{\\Delta\\theta\}/, check: /Δp\/Δθ.*shorthand/, widget: 'jacobian', test: /J ≈ Δp\/Δθ, read column by column/ },
  { lesson: 7, slide: /\\vec a_i \\times \\vec q_i/, check: /what aᵢ and qᵢ must be/, widget: 'jacobian', test: /prismatic column is aᵢ itself/ },
  { lesson: 8, slide: /J J\^T \\vec e\}\{J J\^T \\vec e \\cdot J J\^T \\vec e\}/, check: /notation on the transpose slide/, widget: 'race', test: /transpose: α = ⟨e, JJᵀe⟩/ },
  { lesson: 8, slide: /J\^\\dagger = \(J\^TJ\)\^\{-1\}J\^T/, check: /\(JᵀJ\)⁻¹Jᵀ exists only/, widget: 'inverses', test: /never exists for a redundant chain/ },
  { lesson: 8, slide: /dp = p - pTarget/, check: /the sign of dp/, widget: 'ik-loop', test: /the slide’s dp = p − pTarget the error grows/ },
];

describe('the slides’ corrections', () => {
  const files = readdirSync(join(ROOT, 'lessons')).filter((f) => /^\d+.*\.md$/.test(f)).sort();
  const sourceOf = (order: number) => readFileSync(join(ROOT, 'lessons', files.find((f) => Number(/^order:\s*(\d+)/m.exec(readFileSync(join(ROOT, 'lessons', f), 'utf8'))?.[1]) === order)!), 'utf8');
  const formulaTests = readFileSync(join(ROOT, 'tests', 'core', 'lecture-formulas.test.ts'), 'utf8');
  const blocks = (text: string, kind: string) => [...text.matchAll(new RegExp(`^::: ${kind}\\b(.*)\\n([\\s\\S]*?)^:::$`, 'gm'))].map((m) => ({ head: m[1], body: m[2] }));
  for (const c of SLIDE_CORRECTIONS) {
    it(`lesson ${c.lesson}: ${c.check.source}`, () => {
      const text = sourceOf(c.lesson);
      expect(blocks(text, 'slide').some((b) => c.slide.test(b.body)), 'the slide’s form is quoted').toBe(true);
      expect(blocks(text, 'check').some((b) => c.check.test(b.head)), 'a check block says what is wrong').toBe(true);
      expect(lessons[c.lesson - 1].widgets.some((w) => w.type === c.widget), `a ${c.widget} widget demonstrates it`).toBe(true);
      const titles = [...formulaTests.matchAll(/^\s*it\('([^']*)'/gm)].map((m) => m[1]);
      expect(titles.some((t) => c.test.test(t)), 'lecture-formulas.test.ts proves it').toBe(true);
    });
  }
});

describe('lesson syntax: errors name the file and line', () => {
  const compile = (body: string) => compileLesson('lessons/test.md', `---\ntitle: T\norder: 1\nsummary: A test lesson for the syntax errors.\n---\n\n${body}`, chains);
  it.each([
    ['::: widget nonsense\n:::', /test\.md:7: unknown widget type "nonsense"/],
    ['::: widget chain2d chain=planar2 colour=red\n:::', /test\.md:7: widget chain2d has no setting "colour"/],
    ['::: widget chain2d chain=nochain\n:::', /no such chain preset/],
    ['::: widget chain2d chain=planar2 q="1,x"\n:::', /"x" is not a number/],
    ['text\n\n::: note\nnever closed', /test\.md:9: "::: note" is never closed/],
    ['$\\frac{1}{$', /TeX error/],
    ['::: exercise numeric id=a answer="suvat find=t u=1" tolerance=0.1\nQ?\n\nHint: h\n:::', /under-determined|need three/i],
    ['::: exercise numeric id=a answer="suvat find=t u=10 a=-9.81 s=3" tolerance=0.1\nQ?\n\nHint: h\n:::', /pick=first/],
    ['::: exercise choice id=a\nQ?\n- [ ] x\n- [ ] y\n\nHint: h\n:::', /mark exactly one option/],
    ['::: exercise choice id=a\nQ?\n- [x] x\n- [ ] y\n:::', /needs a "Hint:"/],
    ['::: widget twolink\n$\\live{nothere}$\n:::', /has no live number \\live\{nothere\}/],
    ['::: widget race chain=planar3 entries="ccd; warp"\n:::', /start with a solver name/],
  ])('%s', (body, message) => {
    expect(() => compile(body)).toThrow(message);
  });

  it('escapes text: no raw HTML from a lesson reaches the page', () => {
    const l = compile('Hello <script>alert(1)</script> <img src=x onerror=alert(1)>\n\n::: note title="<b>x</b>"\n<i>y</i>\n:::');
    expect(l.html).not.toContain('<script>');
    expect(l.html).not.toContain('<img');
    expect(l.html).not.toContain('<b>x</b>');
    expect(l.html).toContain('&lt;script&gt;');
  });

  it('live numbers become data-live elements in both KaTeX HTML and MathML', () => {
    const l = compile('::: widget twolink\n$P = \\live{px2}$\n:::');
    expect(l.html.match(/data-live="px2"/g)?.length).toBe(2);
    expect(l.html).not.toContain('@px2@');
  });
});

describe('pieces', () => {
  it('parses settings with quotes and positional words', () => {
    expect(parseAttributes(`widget chain=planar2 target="1, 1, 0" label='a b' x=`)).toEqual({ positional: ['widget'], named: { chain: 'planar2', target: '1, 1, 0', label: 'a b', x: '' } });
    expect(() => parseAttributes('a="open')).toThrow(/never closes/);
    expect(() => parseAttributes('a=1 a=2')).toThrow(/twice/);
  });

  it('reads numbers with pi and degrees', () => {
    expect(parseNumberWithPi('pi/2')).toBeCloseTo(Math.PI / 2, 15);
    expect(parseNumberWithPi('-2pi/3')).toBeCloseTo((-2 * Math.PI) / 3, 15);
    expect(parseNumberWithPi('90deg')).toBeCloseTo(Math.PI / 2, 15);
    expect(parseNumberWithPi('1e-3')).toBe(0.001);
    expect(parseNumberWithPi('abc')).toBeNaN();
    expect(parseNumberList('1, 2  3', 'q')).toEqual([1, 2, 3]);
  });

  it('reads typed answers leniently but never guesses', () => {
    expect(parseTypedNumber(' 1,5 ')).toBe(1.5);
    expect(parseTypedNumber('−0.25')).toBe(-0.25);
    expect(parseTypedNumber('+2e-3')).toBe(0.002);
    expect(parseTypedNumber('.5')).toBe(0.5);
    for (const bad of ['', '1.2.3', '1/2', 'pi', '12 m', '1e', '--1']) expect(parseTypedNumber(bad)).toBeNaN();
  });

  it('splits an exercise body into prompt, options, hint and solution', () => {
    const parts = splitExerciseBody('Which?\n- [ ] no\n- [x] yes\n- (k) keyed\n\nHint: think\nmore\n\nSolution: because');
    expect(parts.prompt).toBe('Which?');
    expect(parts.options.map((o) => [o.key, o.marked])).toEqual([['a', false], ['b', true], ['k', false]]);
    expect(parts.hint).toBe('think\nmore');
    expect(parts.solution).toBe('because');
  });

  it('detects damaged progress', () => {
    expect(parseProgress('{"version":1,"exercises":{"a/b":{"correct":true,"answer":"1","attempts":2}}}')).not.toBeNull();
    expect(parseProgress('{"version":1,"exercises":{}}')).not.toBeNull();
    for (const bad of ['', 'not json', '[]', 'null', '{"version":2,"exercises":{}}', '{"version":1}', '{"version":1,"exercises":{"a/b":{"correct":"yes","answer":"1","attempts":1}}}',
      '{"version":1,"exercises":{"<x>":{"correct":true,"answer":"1","attempts":1}}}', '{"version":1,"exercises":{"a/b":{"correct":true,"answer":"1","attempts":-1}}}']) {
      expect(parseProgress(bad), bad).toBeNull();
    }
  });

  it('parses race entries: the lecture variant unless an entry names a variant or a layer; every registry option by its name', () => {
    const entries = parseRaceEntries("ccd; ccd damping=0.2 label='damped'; dls lambda=0.3; ccd ccdLookahead=true; dls variant=enhanced; jacobian-transpose maxStep=off alphaMode=fixed alpha=0.2");
    expect(entries.map((e) => e.solver)).toEqual(['ccd', 'ccd', 'dls', 'ccd', 'dls', 'jacobian-transpose']);
    expect(entries[0].options).toEqual({});
    expect(variantOf('ccd', withDefaults(entries[0].options))).toBe('lecture');
    expect(parseRaceEntries('ccd locked=j1,j2')[0]).toMatchObject({ locked: ['j1', 'j2'], label: 'CCD, j1,j2 locked' });
    expect(entries[1]).toMatchObject({ label: 'damped', options: { damping: 0.2 } });
    expect(entries[2].options).toEqual({ lambda: 0.3 });
    expect(entries[3]).toMatchObject({ label: 'CCD, look-ahead', options: { ccdLookahead: true } });
    expect(variantOf('ccd', withDefaults(entries[3].options))).toBe('custom');
    expect(entries[4].options).toEqual({ variant: 'enhanced' });
    expect(variantOf('dls', withDefaults(entries[4].options))).toBe('enhanced');
    expect(entries[5].options).toEqual({ maxStep: Infinity, alphaMode: 'fixed', alpha: 0.2 });
    expect(() => parseRaceEntries('ccd speed=3')).toThrow(/no option "speed"/);
    expect(() => parseRaceEntries('ccd lambda=0.3')).toThrow(/CCD has no option lambda/);
    expect(() => parseRaceEntries('dls lambda=-1')).toThrow(/Damping λ must be at least 0/);
    expect(() => parseRaceEntries('ccd ccdLookahead=yes')).toThrow(/true or false/);
    expect(() => parseRaceEntries('dls variant=fast')).toThrow(/one of lecture, enhanced/);
    expect(() => parseRaceEntries('jacobian-transpose alphaMode=best')).toThrow(/one of optimal, fixed/);
  });

  it('a race’s vary slider names a numeric option, a range, and the entries that set it', () => {
    const entries = parseRaceEntries("pseudo-inverse; dls lambda=0.3 label='DLS'; dls lambda=1");
    expect(parseRaceVary('lambda 0.02 1', entries)).toEqual({ key: 'lambda', min: 0.02, max: 1, step: 0.0098, entries: [1, 2] });
    expect(parseRaceVary('lambda 0 2 0.05', entries).step).toBe(0.05);
    expect(() => parseRaceVary('cutoff 0 0.5', entries)).toThrow(/no entry sets cutoff/);
    expect(() => parseRaceVary('alphaMode 0 1', entries)).toThrow(/numeric solver option/);
    expect(() => parseRaceVary('lambda 1 0.5', entries)).toThrow(/smallest first/);
    expect(() => parseRaceVary('lambda -1 1', entries)).toThrow(/at least 0/);
  });

  it('says which variant a widget runs', () => {
    expect(variantCaption('ccd', withDefaults({}))).toBe('lecture variant');
    expect(variantCaption('ccd', withDefaults({ ccdLookahead: true }))).toBe('lecture variant + look-ahead');
    expect(variantCaption('dls', withDefaults({ variant: 'enhanced' }))).toBe('enhanced variant: every layer on');
    expect(variantCaption('dls', withDefaults({ variant: 'enhanced', lineSearch: false }))).toBe('enhanced variant without line search');
    expect(variantCaption('jacobian-transpose', withDefaults({ maxStep: 0.5 }))).toBe('lecture variant + step clamp (0.5)');
    expect(variantCaption('dls', withDefaults({ newtonStretch: true }))).toBe('lecture variant + Newton stretch out of reach');
    expect(parseRaceEntries('fabrik fabrikJointFit=true fabrikExtrapolate=true')[0].label).toBe('FABRIK, joint-constrained passes, longer steps where FABRIK crawls');
    expect(variantCaption('analytic', withDefaults({}))).toMatch(/no variants/);
  });

  it('widget settings take solver options by their registry names, checked for the widget’s solver', () => {
    const compile = (body: string) => compileLesson('lessons/test.md', `---\ntitle: T\norder: 1\nsummary: A test lesson for the widget settings.\n---\n\n${body}`, chains);
    const config = (body: string) => compile(body).widgets[0].config;
    expect(config('::: widget ik2d chain=planar3 solver=ccd ccdLookahead=true\n:::')).toMatchObject({ ccdLookahead: true });
    expect(config('::: widget ik2d chain=planar3 solver=dls variant=enhanced maxStep=off\n:::')).toMatchObject({ variant: 'enhanced', maxStep: 'off' });
    expect(optionsFrom({ variant: 'enhanced', maxStep: 'off', lambda: 0.2 })).toEqual({ variant: 'enhanced', maxStep: Infinity, lambda: 0.2 });
    expect(optionsFrom({})).toEqual({});
    expect(() => compile('::: widget ik2d chain=planar3 solver=ccd lambda=0.3\n:::')).toThrow(/test\.md:7: widget ik2d: CCD has no option lambda/);
    expect(() => compile('::: widget ik2d chain=planar3 solver=dls lambda=-2\n:::')).toThrow(/Damping λ must be at least 0/);
    expect(() => compile('::: widget chain chain=planar3 race=ccd,dls:fast\n:::')).toThrow(/ccd:lecture|dls:lecture/);
    expect(config('::: widget chain chain=planar3 race=ccd,dls:enhanced lambda=0.2\n:::')).toMatchObject({ race: ['ccd', 'dls:enhanced'], lambda: 0.2 });
    expect(() => compile('::: widget race chain=planar3 entries="dls lambda=0.3" vary="lambda 0.02"\n:::')).toThrow(/widget race: vary/);
  });
});
