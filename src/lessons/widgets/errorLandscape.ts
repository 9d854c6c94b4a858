/**
 * The error landscape of the two-link arm (lessons 8 and 9): E(θ₁, θ₂) = |f(θ) − t|² as a shaded map
 * with contour lines over the whole torus θ₁, θ₂ ∈ (−π, π], its critical points (both elbow minima,
 * the saddles and the maximum: ../model/landscape.ts), and the path each solver takes across it, step
 * by step: CCD's axis-parallel staircase (one joint at a time), the transpose's zig-zag (gradient
 * descent), DLS's nearly straight line (a Gauss–Newton step). Beside it, the arm at the chosen
 * iteration. Drag the target (in the arm's view) and the landscape is recomputed; drag the start
 * (the white point on the map) and every path is run again. Everything is the core's: FK for E, the
 * lecture variant of each solver for the paths.
 *
 * Settings: chain (a two-link planar chain, planar2), target, q (the start), iterations, lambda (DLS).
 */
import type { MountWidget } from '../runtime/widgetApi';
import { cfgNumber, cfgNumbers, cfgString } from '../runtime/widgetApi';
import { h, svg as s, uid } from '../../ui/kit/dom';
import { button, slider, columnWidth } from '../runtime/controls';
import { fmt, deg } from '../../ui/kit/format';
import { loadSkeleton } from '../runtime/chains';
import { View2D, type Vec2 } from './view2d';
import { chainExtent } from './chainControls';
import { criticalPoints, errorGrid, solverPath, squaredError, wrappedPieces, type CriticalPoint, type PathSolver } from '../model/landscape';
import { wrapAngle } from '../../core/ik/analytic';

const SOLVERS: { key: PathSolver; label: string; color: string; dash?: string }[] = [
  { key: 'ccd', label: 'CCD', color: 'var(--c1)' },
  { key: 'jacobian-transpose', label: 'Jacobian transpose', color: 'var(--c2)', dash: '6 3' },
  { key: 'dls', label: 'DLS', color: 'var(--c3)', dash: '2 2' },
];
/** Colours of the same three, as numbers for the canvas-free legend swatches. */
const GRID = 120;
/** Contour levels of |f(θ) − t| (metres): the map shows the distance, whose square is E. */
const LEVELS = [0.05, 0.1, 0.2, 0.3, 0.5, 0.75, 1, 1.25, 1.5, 2, 2.5, 3, 3.5];

/** The shade of a distance d (metres) for the map: light near 0, dark far away. */
function shade(d: number, dmax: number): [number, number, number] {
  const x = Math.min(1, Math.sqrt(d / dmax));
  // from a pale yellow (0) through teal to a dark blue (1)
  const stops: [number, number, number][] = [[255, 247, 214], [160, 218, 190], [64, 160, 180], [33, 88, 150], [24, 40, 92]];
  const f = x * (stops.length - 1), i = Math.min(stops.length - 2, Math.floor(f)), t = f - i;
  return [0, 1, 2].map((c) => Math.round(stops[i][c] + t * (stops[i + 1][c] - stops[i][c]))) as [number, number, number];
}

/** Contour segments of a periodic N×N field at `level` (marching squares), in grid coordinates. */
function contour(field: Float64Array, N: number, level: number): [number, number, number, number][] {
  const out: [number, number, number, number][] = [];
  const v = (i: number, j: number) => field[((j + N) % N) * N + ((i + N) % N)];
  for (let j = 0; j < N; j++) for (let i = 0; i < N; i++) {
    const a = v(i, j), b = v(i + 1, j), c = v(i + 1, j + 1), d = v(i, j + 1);
    const pts: [number, number][] = [];
    const edge = (x0: number, y0: number, f0: number, x1: number, y1: number, f1: number) => {
      if ((f0 < level) !== (f1 < level)) { const t = (level - f0) / (f1 - f0); pts.push([x0 + t * (x1 - x0), y0 + t * (y1 - y0)]); }
    };
    edge(i, j, a, i + 1, j, b); edge(i + 1, j, b, i + 1, j + 1, c); edge(i + 1, j + 1, c, i, j + 1, d); edge(i, j + 1, d, i, j, a);
    if (pts.length >= 2) out.push([pts[0][0], pts[0][1], pts[1][0], pts[1][1]]);
    if (pts.length === 4) out.push([pts[2][0], pts[2][1], pts[3][0], pts[3][1]]);
  }
  return out;
}

export const mount: MountWidget = async ({ mount: el, config, setState, setLive }) => {
  const sk = await loadSkeleton(cfgString(config, 'chain', 'planar2'));
  if (sk.dof !== 2) throw new Error('the error landscape needs a two-link chain (two joint variables), such as planar2');
  sk.setQ([0, 0]);
  const l1 = Math.hypot(sk.jointFrame[16 + 12], sk.jointFrame[16 + 13]);
  const l2 = Math.hypot(sk.effectorFrame[12] - sk.jointFrame[16 + 12], sk.effectorFrame[13] - sk.jointFrame[16 + 13]);
  const t0 = cfgNumbers(config, 'target') ?? [1.5, 0.5];
  const target = [t0[0], t0[1], 0];
  const q0 = cfgNumbers(config, 'q') ?? [-0.8, 2.4];
  let start: Vec2 = [wrapAngle(q0[0]), wrapAngle(q0[1] ?? 0)];
  const iterations = Math.max(1, Math.min(100, cfgNumber(config, 'iterations', 20)));
  const lambda = cfgNumber(config, 'lambda', 0.1);
  const visible = new Set<PathSolver>(SOLVERS.map((x) => x.key));
  let shown = iterations;
  let paths: Record<PathSolver, Vec2[]> = { ccd: [], 'jacobian-transpose': [], dls: [] };
  let points: CriticalPoint[] = [];
  let field: Float64Array = new Float64Array(GRID * GRID);

  const W = columnWidth(el, 330);
  // the map: θ₁ to the right, θ₂ up, both from −π to π
  // the torus [−π, π]², with a margin on the left and at the bottom for the axes' labels
  const map = new View2D({ width: W, height: W, extent: { x0: -Math.PI - 0.55, x1: Math.PI + 0.12, y0: -Math.PI - 0.5, y1: Math.PI + 0.17 }, label: 'The error landscape: the squared distance from the tip to the target over θ1 (across) and θ2 (up), with the solvers’ paths' });
  const image = s('image', { preserveAspectRatio: 'none', 'aria-hidden': 'true' });
  const contours = s('g', { 'aria-hidden': 'true' });
  map.back.append(image, contours);
  const [ix0, iy0] = map.toScreen(-Math.PI, Math.PI), [ix1, iy1] = map.toScreen(Math.PI, -Math.PI);
  image.setAttribute('x', String(ix0)); image.setAttribute('y', String(iy0));
  image.setAttribute('width', String(ix1 - ix0)); image.setAttribute('height', String(iy1 - iy0));
  for (const tick of [-Math.PI, -Math.PI / 2, 0, Math.PI / 2, Math.PI]) {
    const label = ['−π', '−π/2', '0', 'π/2', 'π'][[-Math.PI, -Math.PI / 2, 0, Math.PI / 2, Math.PI].indexOf(tick)];
    const [x] = map.toScreen(tick, 0), [, y] = map.toScreen(0, tick);
    map.line(map.back, [x, iy1], [x, iy1 + 4], { stroke: '#1b1f24', 'stroke-width': 1 });
    map.line(map.back, [ix0, y], [ix0 - 4, y], { stroke: '#1b1f24', 'stroke-width': 1 });
    map.text(map.back, [x - 3 * label.length, iy1 + 15], label, { 'font-size': 10, fill: '#1b1f24' });
    map.text(map.back, [ix0 - 7 - 6 * label.length, y + 4], label, { 'font-size': 10, fill: '#1b1f24' });
  }
  map.text(map.back, [map.toScreen(Math.PI / 4, 0)[0] - 14, iy1 + 15], 'θ₁ →', { 'font-size': 12, 'font-weight': 700 });
  map.text(map.back, [ix0 - 30, iy0 + 30], 'θ₂ ↑', { 'font-size': 12, 'font-weight': 700 });
  const startHandle = map.draggable('Start pose (θ1, θ2)', start, (p) => { start = [wrapAngle(p[0]), wrapAngle(p[1])]; recompute(false); }, { color: '#ffffff', step: 0.05 });

  const arm = new View2D({ width: W, height: W, extent: chainExtent(sk, 'xy'), grid: 0.5, label: 'The two-link arm at the chosen iteration of each solver, and its target' });
  const targetHandle = arm.draggable('Target', [target[0], target[1]], (p) => { target[0] = p[0]; target[1] = p[1]; recompute(true); });

  const stepSlider = slider({ label: 'Iterations shown', min: 0, max: iterations, step: 1, value: shown, format: (x) => String(x), onInput: (x) => { shown = x; draw(); } });
  const toggles = h('div', { class: 'widget-row' }, ...SOLVERS.map((x) => {
    const id = uid('landscape-show');
    const box = h('input', { type: 'checkbox', id, checked: true });
    box.addEventListener('change', () => { if (box.checked) visible.add(x.key); else visible.delete(x.key); draw(); });
    return h('label', { for: id, class: 'lock-box' }, box, ' ', h('span', { class: 'swatch', style: `background:${x.color}` }), ` ${x.label}`);
  }));
  const readouts = h('div', { class: 'readouts readout', 'aria-live': 'polite' });
  const critical = h('p', { class: 'widget-note' });
  el.append(
    h('div', { class: 'two-views' }, map.svg, arm.svg),
    h('ul', { class: 'legend' },
      h('li', {}, '● minimum'), h('li', {}, '✕ saddle'), h('li', {}, '▲ maximum'), h('li', {}, '○ start (drag it)'), h('li', {}, 'contours: distance 0.05, 0.1, 0.2, 0.3, 0.5 m, …')),
    toggles,
    stepSlider.root,
    h('div', { class: 'widget-toolbar' },
      button('Step', () => { shown = Math.min(iterations, shown + 1); stepSlider.set(shown); draw(); }),
      button('Step back', () => { shown = Math.max(0, shown - 1); stepSlider.set(shown); draw(); }),
      button('Start on the saddle', () => {
        // the straight arm pointing at the target: Jᵀe = 0 there
        start = [wrapAngle(Math.atan2(target[1], target[0])), 0];
        startHandle.set(start);
        recompute(false);
      }),
      button('Reset', () => {
        target[0] = t0[0]; target[1] = t0[1]; targetHandle.set([target[0], target[1]]);
        start = [wrapAngle(q0[0]), wrapAngle(q0[1] ?? 0)]; startHandle.set(start);
        shown = iterations; stepSlider.set(shown);
        recompute(true);
      })),
    readouts,
    critical,
  );

  function recompute(landscape: boolean): void {
    if (landscape) {
      field = errorGrid(sk, target, GRID, field);
      points = criticalPoints(sk, l1, l2, target);
      paint();
    }
    paths = {
      ccd: solverPath(sk, 'ccd', start, target, iterations),
      'jacobian-transpose': solverPath(sk, 'jacobian-transpose', start, target, iterations),
      dls: solverPath(sk, 'dls', start, target, iterations, { lambda }),
    };
    draw();
  }

  /** The shaded map (an image of the grid, drawn in a canvas that never enters the page) and its contours. */
  function paint(): void {
    const canvas = document.createElement('canvas');
    canvas.width = GRID; canvas.height = GRID;
    const ctx = canvas.getContext('2d');
    const dmax = l1 + l2 + Math.hypot(target[0], target[1]);
    if (ctx) {
      const img = ctx.createImageData(GRID, GRID);
      for (let j = 0; j < GRID; j++) for (let i = 0; i < GRID; i++) {
        const [r, g, b] = shade(Math.sqrt(field[j * GRID + i]), dmax);
        const o = 4 * ((GRID - 1 - j) * GRID + i); // row 0 of the image is the top: θ₂ = π
        img.data[o] = r; img.data[o + 1] = g; img.data[o + 2] = b; img.data[o + 3] = 255;
      }
      ctx.putImageData(img, 0, 0);
      image.setAttribute('href', canvas.toDataURL('image/png'));
    }
    contours.replaceChildren();
    const dist = field.map(Math.sqrt);
    const cell = (2 * Math.PI) / GRID;
    for (const level of LEVELS) {
      const segments = contour(dist, GRID, level);
      if (!segments.length) continue;
      // grid coordinates → angles (cell centres), → the map's screen
      const d = segments.map(([a, b, c, e]) => {
        const p = map.toScreen(-Math.PI + (a + 0.5) * cell, -Math.PI + (b + 0.5) * cell);
        const q = map.toScreen(-Math.PI + (c + 0.5) * cell, -Math.PI + (e + 0.5) * cell);
        return `M${p[0].toFixed(1)} ${p[1].toFixed(1)}L${q[0].toFixed(1)} ${q[1].toFixed(1)}`;
      }).join('');
      contours.append(s('path', { d, fill: 'none', stroke: level < 0.15 ? '#5b4a00' : '#ffffff', 'stroke-width': level < 0.15 ? 0.9 : 0.6, opacity: 0.7 }));
    }
  }

  function draw(): void {
    map.main.replaceChildren();
    map.over.replaceChildren();
    for (const c of points) {
      const [x, y] = map.toScreen(c.theta[0], c.theta[1]);
      if (c.kind === 'minimum') map.circle(map.over, [x, y], 5, { fill: '#1b1f24', stroke: '#fff', 'stroke-width': 1.5 });
      else if (c.kind === 'saddle') map.over.append(s('path', { d: `M${x - 5} ${y - 5}L${x + 5} ${y + 5}M${x - 5} ${y + 5}L${x + 5} ${y - 5}`, stroke: '#1b1f24', 'stroke-width': 2.5 }));
      else map.over.append(s('polygon', { points: `${x},${y - 7} ${x - 6},${y + 5} ${x + 6},${y + 5}`, fill: '#ffffff', stroke: '#1b1f24', 'stroke-width': 1.5 }));
    }
    const errs: Record<string, number> = {};
    arm.main.replaceChildren();
    arm.over.replaceChildren();
    sk.setQ(start);
    arm.drawSkeleton(arm.main, sk, { color: '#b8c0ca', width: 3, joints: false, dash: '5 4' });
    for (const x of SOLVERS) {
      const path = paths[x.key];
      // CCD has two points per iteration (one per joint update)
      const count = x.key === 'ccd' ? 1 + 2 * shown : 1 + shown;
      const part = path.slice(0, Math.min(path.length, count));
      const last = part[part.length - 1];
      errs[x.key] = Math.sqrt(squaredError(sk, last, target));
      if (!visible.has(x.key)) continue;
      for (const piece of wrappedPieces(part)) {
        const pts = piece.map((p) => map.toScreen(p[0], p[1]).map((v) => v.toFixed(1)).join(',')).join(' ');
        map.main.append(s('polyline', { points: pts, fill: 'none', stroke: x.color, 'stroke-width': 3, 'stroke-dasharray': x.dash ?? null, 'stroke-linejoin': 'round' }));
        for (const p of piece) map.circle(map.main, map.toScreen(p[0], p[1]), 2, { fill: x.color });
      }
      sk.setQ(last);
      arm.drawSkeleton(arm.main, sk, { color: x.color, width: 3, dash: x.dash });
    }
    const e0 = Math.sqrt(squaredError(sk, start, target));
    readouts.replaceChildren(
      h('span', {}, `start θ = (${deg(start[0])}, ${deg(start[1])}), distance ${fmt(e0, 3)} m`),
      ...SOLVERS.map((x) => h('span', {}, `${x.label}: ${fmt(errs[x.key], 4)} m after ${shown}`)),
    );
    critical.textContent = `Critical points of E for the target (${fmt(target[0], 2)}, ${fmt(target[1], 2)}): ${points.map((c) => `${c.kind} at θ = (${deg(c.theta[0])}, ${deg(c.theta[1])}), ${c.what}`).join('; ')}.`;
    setLive('step', String(shown));
    setLive('errCcd', fmt(errs.ccd, 4)); setLive('errTranspose', fmt(errs['jacobian-transpose'], 4)); setLive('errDls', fmt(errs.dls, 4));
    const saddles = points.filter((c) => c.kind === 'saddle').length;
    setLive('saddles', String(saddles));
    setState(`t=${target[0].toFixed(3)},${target[1].toFixed(3)};start=${start[0].toFixed(3)},${start[1].toFixed(3)};shown=${shown};minima=${points.filter((c) => c.kind === 'minimum').length};saddles=${saddles};ccd=${errs.ccd.toExponential(2)};transpose=${errs['jacobian-transpose'].toExponential(2)};dls=${errs.dls.toExponential(2)}`);
  }

  recompute(true);
  return { destroy() { el.replaceChildren(); } };
};
