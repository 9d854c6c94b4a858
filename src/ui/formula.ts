/**
 * The current update formula with its numbers substituted, from the trace the solver returned (never
 * recomputed here): FK's p = f(θ) (for planar chains the lecture's P₁, P₂ lines), CCD's turn of one
 * joint, Δθ = αJᵀe, Δθ = J†e, Δθ = Jᵀ(JJᵀ + λ²I)⁻¹e, SDLS, FABRIK's passes, the analytic two-link.
 * The lecture's update of the method is always shown; when a layer (an improvement beyond it, core
 * registry.ts LAYERS) changed the step, one line per layer says what it did, with its numbers, in
 * the core's words (describeLayers). The lecture variant has no such line.
 */
import type { PlaygroundModel } from './model';
import { describeLayers } from '../core/ik/describeLayers';
import type { CcdSubstep, StepTrace } from '../core/ik/types';
import type { AnalyticStepTrace } from '../core/ik/analytic';
import { h } from './dom';
import { deg, fixed, num, SUB_DIGITS, vec } from './format';

type Piece = Node | string;

const v = (name: string, sub?: string | number, sup?: string) => h('var', {}, name, sub !== undefined ? h('sub', {}, String(sub)) : null, sup ? h('sup', {}, sup) : null);
const n = (x: string) => h('span', { class: 'kp-num' }, x);
const eq = (...parts: Piece[]) => h('div', { class: 'kp-eq' }, ...parts);
const note = (...parts: Piece[]) => h('p', { class: 'kp-note' }, ...parts);
const title = (text: string) => h('h3', { class: 'kp-formula-title' }, text);

export class FormulaPanel {
  readonly el: HTMLElement;
  private lastKey = '';

  constructor(private readonly c: PlaygroundModel) {
    this.el = h('div', { class: 'kp-formula', 'aria-live': 'off' });
    c.onChange(() => this.update());
    this.update();
  }

  update(): void {
    const c = this.c, s = c.main, sk = c.skeleton;
    if (!s || !sk) return;
    const trace = c.trace();
    const key = `${c.mode}|${c.solver}|${c.iteration()}|${s.sub}|${trace?.errorAfter}|${c.mode === 'fk' || c.mode === 'ik' ? Array.from(sk.q.subarray(0, 8)).join(',') + sk.effectorFrame[12] : ''}`;
    if (key === this.lastKey) return;
    this.lastKey = key;
    const parts: Node[] = [];
    if (c.mode === 'fk') parts.push(...this.fk());
    else if (!trace) parts.push(...this.intro());
    else parts.push(...this.forTrace(trace));
    this.el.replaceChildren(...parts);
  }

  private intro(): Node[] {
    const c = this.c;
    const what: Record<string, Node[]> = {
      ccd: [eq('one joint at a time, tip to root: turn joint ', v('i'), ' so that ', v('p'), ' − ', v('o', 'i'), ' points at ', v('t'), ' − ', v('o', 'i'))],
      'jacobian-transpose': [eq(v('Δθ'), ' = ', v('α'), ' ', v('J', undefined, 'T'), ' ', v('e'))],
      'pseudo-inverse': [eq(v('Δθ'), ' = ', v('J', undefined, '†'), ' ', v('e'), ',  ', v('J', undefined, '†'), ' = ', v('V'), 'Σ', h('sup', {}, '+'), v('U', undefined, 'T'))],
      dls: [eq(v('Δθ'), ' = ', v('J', undefined, 'T'), '(', v('J'), v('J', undefined, 'T'), ' + ', v('λ', undefined, '2'), v('I'), ')', h('sup', {}, '−1'), ' ', v('e'))],
      sdls: [eq(v('Δθ'), ' = Σ', h('sub', {}, 'i'), ' clamp(', v('σ', 'i'), h('sup', {}, '−1'), v('u', 'i'), h('sup', {}, 'T'), v('e'), ' ', v('v', 'i'), ', ', v('γ', 'i'), ')')],
      fabrik: [eq('forward pass (tip → root), then backward pass (root → tip), keeping every link length')],
      analytic: [eq(v('θ', 2), ' = ±acos((', v('x', undefined, '2'), ' + ', v('y', undefined, '2'), ' − ', v('l', 1, '2'), ' − ', v('l', 2, '2'), ') / 2', v('l', 1), v('l', 2), ')')],
    };
    return [title('Next: iteration 1'), ...(what[c.solver] ?? []), note('Press Step (→) to take one iteration', c.isCcd ? ', or Sub-step (.) for one joint.' : '.')];
  }

  private forTrace(t: StepTrace): Node[] {
    const c = this.c;
    const it = c.iteration();
    const head = title(c.mode === 'step' && c.main!.sub > 0 ? `Iteration ${it + 1}, joint update ${c.main!.sub}` : `Iteration ${it}`);
    const errs = note('error ', n(num(t.errorBefore, 3)), ' m → ', n(num(t.errorAfter, 3)), ' m');
    const partial = c.mode === 'step' && c.main!.sub > 0;
    // what the layers did (none in the lecture variant); a partial CCD sweep shows the joint updates only
    const layers = partial ? [] : this.layerLines(t);
    // CCD and FABRIK: the iteration alone made no progress (a saddle, such as the straight chain with
    // its target on its own line), so it ended with a turn where ½|e|² curves down (the saddle-escape layer)
    const saddle = t.saddle && (t.substeps || t.fabrik) && !partial
      ? [note(h('span', { class: 'kp-clamp' }, 'saddle'), ': no joint could bring the effector closer on its own (it and the target lie on one line through every joint), so the chain turned where ½|e|² curves down')]
      : [];
    if (t.substeps && t.substeps.length) return [head, ...this.ccd(t.substeps[t.substeps.length - 1]), ...layers, ...saddle, errs];
    const a = (t as AnalyticStepTrace).analytic;
    if (a) return [head, ...this.analytic(a), errs];
    if (t.jacobian) return [head, ...this.jacobian(t, layers), errs];
    if (t.fabrik) return [head, eq('forward pass: ', v('p', 'n'), ' ← ', v('t'), ', then each ', v('p', 'i'), ' ← ', v('p', 'i+1'), ' + ', v('d', 'i'), ' (', v('p', 'i'), ' − ', v('p', 'i+1'), ')/|…|'),
      eq('backward pass: ', v('p', 0), ' ← root, then each ', v('p', 'i+1'), ' ← ', v('p', 'i'), ' + ', v('d', 'i'), ' (', v('p', 'i+1'), ' − ', v('p', 'i'), ')/|…|'),
      note('Dashed: the joints after the forward pass.'), ...layers, ...saddle, errs];
    return [head, ...layers, errs];
  }

  /** One line per layer that acted in this iteration: its label and what it did, with its numbers (the core's describeLayers). */
  private layerLines(t: StepTrace): Node[] {
    return describeLayers(t).map((x) => h('p', { class: 'kp-note kp-layer-note', 'data-layer': x.layer }, h('span', { class: 'kp-clamp' }, x.label), ': ', x.text));
  }

  private ccd(s: CcdSubstep): Node[] {
    const sk = this.c.skeleton!;
    const name = sk.jointNames[s.joint] ?? `#${s.joint}`;
    const r = [s.effector[0] - s.pivot[0], s.effector[1] - s.pivot[1], s.effector[2] - s.pivot[2]];
    const d = [s.target[0] - s.pivot[0], s.target[1] - s.pivot[1], s.target[2] - s.pivot[2]];
    const slide = sk.jointTypes[s.joint] === 'prismatic';
    const out: Node[] = [
      eq('joint ', h('strong', {}, name), ', pivot ', v('o'), ' = ', n(vec(s.pivot, 2))),
      eq(v('r'), ' = ', v('p'), ' − ', v('o'), ' = ', n(vec(r, 2)), h('span', { class: 'kp-key kp-key-effector' }, ' blue')),
      eq(v('d'), ' = ', v('t'), ' − ', v('o'), ' = ', n(vec(d, 2)), h('span', { class: 'kp-key kp-key-target' }, ' red')),
    ];
    if (slide) out.push(eq(v('Δd'), ' = ', v('a'), '·(', v('t'), ' − ', v('p'), ') = ', n(`${fixed(s.desired, 3)} m`)));
    else out.push(eq(v('Δθ'), ' = atan2(', v('a'), '·(', v('r'), '⊥ × ', v('d'), '⊥), ', v('r'), '⊥·', v('d'), '⊥) = ', n(deg(s.desired))));
    const o = this.c.main!.options;
    if (o.overshoot !== 1) out.push(eq('overshoot × ', n(fixed(o.overshoot, 2))));
    if (s.clampedByDamping) out.push(eq(h('span', { class: 'kp-clamp' }, 'damped'), ': |Δθ| ≤ ', n(deg(o.damping)), ' → ', n(slide ? `${fixed(s.angle, 3)} m` : deg(s.angle))));
    if (s.clampedByLimit) out.push(eq(h('span', { class: 'kp-clamp' }, 'joint limit'), ' → ', n(slide ? `${fixed(s.angle, 3)} m` : deg(s.angle))));
    if ((s as CcdSubstep & { clampedByObstacle?: boolean }).clampedByObstacle) out.push(eq(h('span', { class: 'kp-clamp' }, 'obstacle'), ' → ', n(deg(s.angle))));
    if (!s.clampedByDamping && !s.clampedByLimit) out.push(eq('applied: ', n(slide ? `${fixed(s.angle, 3)} m` : deg(s.angle))));
    return out;
  }

  /** The method's own update (the lecture's), then what the layers did (`layers`), then e and the step taken. */
  private jacobian(t: StepTrace, layers: Node[]): Node[] {
    const j = t.jacobian!, c = this.c;
    // Δθ in degrees (vec formats the first six only: no copy of a long chain's Δθ)
    const e = n(vec(j.e, 3, 6)), dq = n(vec(j.dq, 1, 6, 180 / Math.PI));
    const out: Node[] = [];
    const value = (x: number | undefined) => (x === undefined || !Number.isFinite(x) ? [] : [' = ', n(num(x, 3))]);
    switch (t.solver) {
      case 'jacobian-transpose':
        out.push(eq(v('Δθ'), ' = ', v('α'), ' ', v('J', undefined, 'T'), ' ', v('e')));
        out.push(eq(v('α'), c.main!.options.alphaMode === 'optimal' ? ' = ⟨e, JJᵀe⟩ / ⟨JJᵀe, JJᵀe⟩' : ' (fixed)', ...value(j.alpha)));
        break;
      case 'pseudo-inverse':
        out.push(eq(v('Δθ'), ' = ', v('J', undefined, '†'), ' ', v('e'), ',  ', v('J', undefined, '†'), ' = ', v('V'), 'Σ', h('sup', {}, '+'), v('U', undefined, 'T')));
        if (j.singularValues) out.push(eq('σ = ', n(vec(j.singularValues, 3)), ', cut-off ', n(num(c.main!.options.cutoff, 2)), '·σ', h('sub', {}, 'max')));
        break;
      case 'dls':
        out.push(eq(v('Δθ'), ' = ', v('J', undefined, 'T'), '(', v('J'), v('J', undefined, 'T'), ' + ', v('λ', undefined, '2'), v('I'), ')', h('sup', {}, '−1'), ' ', v('e')));
        out.push(eq(v('λ'), ' = ', n(`${num(j.lambda ?? c.main!.options.lambda, 3)} m`)));
        break;
      case 'sdls':
        out.push(eq(v('Δθ'), ' = Σ', h('sub', {}, 'i'), ' clamp(', v('σ', 'i'), h('sup', {}, '−1'), v('u', 'i'), h('sup', {}, 'T'), v('e'), ' ', v('v', 'i'), ', ', v('γ', 'i'), ')'));
        out.push(eq(v('γ', 'max'), ' = ', n(deg(c.main!.options.gammaMax))));
        if (j.singularValues) out.push(eq('σ = ', n(vec(j.singularValues, 3))));
        break;
    }
    out.push(...layers);
    if (t.saddle) {
      // a saddle (e.g. the straight start): no method moves along Jᵀe = 0 (the saddle-escape layer, core/ik/layers)
      out.push(note(h('span', { class: 'kp-clamp' }, 'saddle'), ': the method\'s own step made no progress (Jᵀe ≈ 0), so the chain turns where ½|e|² curves down'));
      out.push(eq(v('Δθ'), ' = ±Δθ', h('sub', {}, 'max'), ' ', v('d'), ',  ', v('d'), h('sup', {}, 'T'), v('H'), v('d'), ' < 0'));
    } else if (j.newton) {
      // a target out of reach: the Newton-stretch layer's step instead of the method's (core/ik/newtonStretch.ts)
      out.push(note(h('span', { class: 'kp-clamp' }, 'out of reach'), ': a Newton step on ½|e|², not the method\'s own (which stalls when e cannot vanish)'));
      out.push(eq('(', v('H'), ' + ', v('μ'), v('I'), ')', v('Δθ'), ' = ', v('J', undefined, 'T'), v('e'), ',  ', v('H'), ' = ', v('J', undefined, 'T'), v('J'), ' − Σ e·∂²p/∂θ²'));
      out.push(eq(v('μ'), ' = ', n(num(j.mu ?? NaN, 3))));
    }
    out.push(eq(v('e'), ' = ', v('t'), ' − ', v('p'), ' = ', e, j.m > 3 ? ' (m, rad)' : ' m'));
    out.push(eq(v('Δθ'), ' = ', dq, ' °'));
    let w = j.manipulability;
    // planar chains: J's z row is zero, so Π over all σ is 0; the plane's σ₁σ₂ is what matters
    if (this.c.planar && j.m === 3 && j.singularValues && j.singularValues.length >= 2) w = j.singularValues[0] * j.singularValues[1];
    if (w !== undefined) out.push(note('manipulability ', v('w'), ' = Πσ', h('sub', {}, 'i'), this.c.planar ? ' (in the plane)' : '', ' = ', n(num(w, 3)), w < 1e-6 ? ' — at a singularity' : ''));
    return out;
  }

  private analytic(a: AnalyticStepTrace['analytic']): Node[] {
    const [x, y] = a.target;
    const c2 = (x * x + y * y - a.l1 * a.l1 - a.l2 * a.l2) / (2 * a.l1 * a.l2);
    const out: Node[] = [
      eq(v('l', 1), ' = ', n(fixed(a.l1, 3)), ', ', v('l', 2), ' = ', n(fixed(a.l2, 3)), ', target (', v('x'), ', ', v('y'), ') = ', n(`(${fixed(x, 3)}, ${fixed(y, 3)})`)),
      eq('cos ', v('θ', 2), ' = (', v('x', undefined, '2'), ' + ', v('y', undefined, '2'), ' − ', v('l', 1, '2'), ' − ', v('l', 2, '2'), ') / 2', v('l', 1), v('l', 2), ' = ', n(fixed(c2, 3))),
      eq('elbow +1: ', v('θ', 1), ' = ', n(deg(a.solutions.elbowPositive.theta1)), ', ', v('θ', 2), ' = ', n(deg(a.solutions.elbowPositive.theta2))),
      eq('elbow −1: ', v('θ', 1), ' = ', n(deg(a.solutions.elbowNegative.theta1)), ', ', v('θ', 2), ' = ', n(deg(a.solutions.elbowNegative.theta2))),
    ];
    if (!a.reachable) out.push(note(h('span', { class: 'kp-clamp' }, 'out of reach'), a.clamped === 'inside' ? ': too close to the base; the nearest reachable pose is used.' : ': beyond l₁ + l₂; the arm points at the target.'));
    if (a.limits !== 'within') out.push(note(h('span', { class: 'kp-clamp' }, a.limits === 'other-elbow' ? 'the other elbow' : 'clamped'), ' because of the joint limits.'));
    out.push(note('The slide writes θ₂ = acos((l₁² + l₂² − x² − y²)/2l₁l₂): that is the interior angle at the elbow, π − θ₂.'));
    return out;
  }

  private fk(): Node[] {
    const c = this.c, sk = c.skeleton!;
    const out: Node[] = [title('Forward kinematics: p = f(θ)')];
    const chainOk = c.planar && sk.jointTypes.every((t) => t === 'revolute' || t === 'fixed') && sk.effectorCount === 1;
    const moving = [];
    for (let i = 0; i < sk.jointCount; i++) if (sk.jointTypes[i] === 'revolute') moving.push(i);
    const E = sk.effectorFrame;
    if (chainOk && moving.length <= 4 && this.slideApplies()) {
      // the lecture's two-joint chain, generalised: P_i = P_{i−1} + L_i·(cos Σθ, sin Σθ)
      let px = 0, py = 0, sum = 0;
      const L = this.linkLengths();
      const sumNames: string[] = [];
      moving.forEach((i, k) => {
        sum += sk.q[sk.qOffset[i]];
        sumNames.push(`θ${SUB_DIGITS(k + 1)}`);
        const ang = sumNames.length > 1 ? `(${sumNames.join(' + ')})` : sumNames[0];
        const Pk = `P${SUB_DIGITS(k + 1)}`, prev = k === 0 ? '' : `P${SUB_DIGITS(k)}`;
        const nx = px + L[k] * Math.cos(sum), ny = py + L[k] * Math.sin(sum);
        out.push(eq(h('var', {}, `${Pk}x`), ' = ', prev ? `${prev}x + ` : '', h('var', {}, `L${SUB_DIGITS(k + 1)}`), `·cos${ang}`, ' = ', prev ? n(`${fixed(px, 3)} + `) : '', n(`${fixed(L[k], 2)}·cos(${deg(sum)})`), ' = ', n(fixed(nx, 3))));
        out.push(eq(h('var', {}, `${Pk}y`), ' = ', prev ? `${prev}y + ` : '', h('var', {}, `L${SUB_DIGITS(k + 1)}`), `·sin${ang}`, ' = ', prev ? n(`${fixed(py, 3)} + `) : '', n(`${fixed(L[k], 2)}·sin(${deg(sum)})`), ' = ', n(fixed(ny, 3))));
        px = nx; py = ny;
      });
      const ok = Math.hypot(px - E[12], py - E[13]) < 1e-6;
      out.push(note('the core’s FK puts the effector at ', n(`(${fixed(E[12], 3)}, ${fixed(E[13], 3)})`), ok ? ' ✓ the same' : ' — differs: this chain is not the slide’s form'));
    } else {
      const names = sk.variableNames.slice(0, 8).join(', ') + (sk.dof > 8 ? ', …' : '');
      out.push(eq(v('θ'), ' = (', names, ') = ', n(vec(Array.from(sk.q, (x, i) => (sk.variableUnit[i] === 0 ? (x * 180) / Math.PI : x)), 1, 8))));
      for (let k = 0; k < Math.min(sk.effectorCount, 5); k++) {
        out.push(eq(v('p'), sk.effectorCount > 1 ? h('sub', {}, sk.effectorNames[k]) : '', ' = ', n(vec([E[16 * k + 12], E[16 * k + 13], E[16 * k + 14]], 3)), ' m'));
      }
      out.push(note('Each joint’s world frame is its parent’s moved frame times its fixed origin, times its own motion.'));
    }
    return out;
  }

  /** Link lengths along the moving joints (from each joint's origin to the next, then to the effector). */
  private linkLengths(): number[] {
    const sk = this.c.reference!;
    const L: number[] = [];
    const moving: number[] = [];
    for (let i = 0; i < sk.jointCount; i++) if (sk.jointTypes[i] === 'revolute') moving.push(i);
    for (let k = 0; k < moving.length; k++) {
      if (k + 1 < moving.length) { const o = 16 * moving[k + 1]; L.push(Math.hypot(sk.origin[o + 12], sk.origin[o + 13])); }
      else L.push(Math.hypot(sk.effectorOrigin[12], sk.effectorOrigin[13]));
    }
    return L;
  }

  /** The slide's form holds when every link lies along its joint's +x with no extra rotation. */
  private slideApplies(): boolean {
    const sk = this.c.reference!;
    for (const j of sk.description.joints) if (j.parent !== null && (Math.abs(j.origin.xyz[1]) > 1e-12 || j.origin.rpy.some((r) => Math.abs(r) > 1e-12))) return false;
    for (const e of sk.description.effectors) if (Math.abs(e.origin.xyz[1]) > 1e-12) return false;
    return true;
  }
}
