/**
 * "What if acceleration isn't constant?" (lesson 1): explicit Euler, semi-implicit Euler and RK4
 * stepping x' = v, v' = a(t, x, v) with a fixed step dt, against the exact solution. All numbers
 * from the core (integrators.ts: integrate, integrationError, measureOrder, springEnergy).
 */
import type { MountWidget } from '../runtime/widgetApi';
import { cfgNumber, cfgString } from '../runtime/widgetApi';
import { h } from '../../ui/kit/dom';
import { slider, select, columnWidth } from '../runtime/controls';
import { fmt, sci } from '../../ui/kit/format';
import { LinePlot, legend, type Series } from './plot';
import {
  INTEGRATION_METHODS, integrate, integrationError, measureOrder, springMotion, linearDragMotion, constantAccelerationMotion,
  springEnergy, type ExampleMotion, type IntegrationMethod,
} from '../../core/motion/integrators';

const LABEL: Record<IntegrationMethod, string> = { euler: 'Explicit Euler', 'semi-implicit-euler': 'Semi-implicit Euler', rk4: 'RK4' };
const COLOR: Record<IntegrationMethod, string> = { euler: 'var(--c2)', 'semi-implicit-euler': 'var(--c3)', rk4: 'var(--c4)' };
const DASH: Record<IntegrationMethod, string | undefined> = { euler: undefined, 'semi-implicit-euler': '6 3', rk4: '2 3' };

type MotionName = 'spring' | 'drag' | 'constant';

export const mount: MountWidget = ({ mount: el, config, setState, setLive }) => {
  let motionName = cfgString(config, 'motion', 'spring') as MotionName;
  const k = cfgNumber(config, 'k', 4);
  const c = cfgNumber(config, 'c', 0.5);
  const g = cfgNumber(config, 'g', -9.81);
  let dt = cfgNumber(config, 'dt', 0.1);
  const duration = cfgNumber(config, 'duration', 10);

  const start = () => motionName === 'spring'
    ? { x0: cfgNumber(config, 'x0', 1), v0: cfgNumber(config, 'v0', 0) }
    : { x0: cfgNumber(config, 'x0', 0), v0: cfgNumber(config, 'v0', 0) };
  const motionOf = (name: MotionName): ExampleMotion => name === 'spring' ? springMotion(k) : name === 'drag' ? linearDragMotion(g, c) : constantAccelerationMotion(g);

  const W = columnWidth(el);
  const xPlot = new LinePlot({ title: 'Position x(t)', xLabel: 't (s)', yLabel: 'x (m)', width: W, height: 220 });
  const ePlot = new LinePlot({ title: 'Error |x − x_exact| (log scale)', xLabel: 't (s)', yLabel: 'error (m)', width: W, height: 220, log: true });
  const table = h('table', {});
  const note = h('p', { class: 'widget-note' });

  const motionSelect = select('Acceleration', [['spring', 'a = −k·x (a spring)'], ['drag', 'a = −g − c·v (falling with drag, up positive)'], ['constant', 'a = −g (constant, falling freely)']], motionName, (v) => { motionName = v as MotionName; update(); });
  const dtSlider = slider({ label: 'step dt', min: -2.3, max: -0.3, step: 0.01, value: Math.log10(dt), format: (x) => `${fmt(Math.pow(10, x), 3)} s`, onInput: (x) => { dt = Math.pow(10, x); update(); } });

  el.append(
    h('div', { class: 'widget-row' }, motionSelect.root),
    dtSlider.root,
    legend([{ name: 'exact', color: 'var(--ink)' }, ...INTEGRATION_METHODS.map((m) => ({ name: LABEL[m], color: COLOR[m], dash: DASH[m] }))]),
    h('div', { class: 'plot-pair' }, xPlot.svg, ePlot.svg),
    h('div', { class: 'table-scroll', tabindex: 0 }, table),
    note,
  );

  function update(): void {
    const motion = motionOf(motionName);
    const { x0, v0 } = start();
    const steps = Math.max(1, Math.round(duration / dt));
    // the exact curve, finely sampled
    const N = 400;
    const ts = new Float64Array(N + 1), xs = new Float64Array(N + 1);
    const ox = new Float64Array(1), ov = new Float64Array(1);
    for (let i = 0; i <= N; i++) {
      ts[i] = (steps * dt * i) / N;
      motion.exact(ts[i], [x0], [v0], ox, ov);
      xs[i] = ox[0];
    }
    const xSeries: Series[] = [{ name: 'exact', xs: ts, ys: xs, color: 'var(--ink)', width: 3 }];
    const eSeries: Series[] = [];
    table.replaceChildren(h('thead', {}, h('tr', {},
      h('th', { scope: 'col' }, 'Method'),
      h('th', { scope: 'col', class: 'num' }, `x(${fmt(steps * dt, 1)} s)`),
      h('th', { scope: 'col', class: 'num' }, 'error'),
      h('th', { scope: 'col', class: 'num' }, 'order p'),
      ...(motionName === 'spring' ? [h('th', { scope: 'col', class: 'num' }, 'energy')] : []),
    )));
    const body = h('tbody', {});
    const e0 = springEnergy(k, [x0], [v0]);
    const summary: string[] = [];
    for (const method of INTEGRATION_METHODS) {
      const samples = integrate(method, motion.accel, x0, v0, dt, steps);
      const err = integrationError(method, motion, x0, v0, dt, steps);
      const exact = err.maxPositionError < 1e-10; // RK4 on a polynomial motion: nothing left to measure
      const order = exact ? NaN : measureOrder(method, motion, x0, v0, Math.min(duration, 2), 200);
      xSeries.push({ name: LABEL[method], xs: samples.t, ys: samples.x, color: COLOR[method], dash: DASH[method], width: 2 });
      eSeries.push({ name: LABEL[method], xs: err.t, ys: err.positionError, color: COLOR[method], dash: DASH[method], width: 2 });
      const xEnd = samples.x[steps];
      const energy = motionName === 'spring' ? springEnergy(k, [xEnd], [samples.v[steps]]) / e0 : NaN;
      body.append(h('tr', {},
        h('th', { scope: 'row' }, LABEL[method]),
        h('td', { class: 'num' }, fmt(xEnd, 4)),
        h('td', { class: 'num' }, sci(err.finalPositionError)),
        h('td', { class: 'num' }, exact ? 'exact' : fmt(order, 2)),
        ...(motionName === 'spring' ? [h('td', { class: 'num' }, `${fmt(energy, 3)}×`)] : []),
      ));
      summary.push(`${method}=${err.finalPositionError.toExponential(3)}`);
      setLive(method === 'euler' ? 'errEuler' : method === 'rk4' ? 'errRk4' : 'errSemi', sci(err.finalPositionError));
    }
    table.append(body);
    motion.exact(steps * dt, [x0], [v0], ox, ov);
    xPlot.setSeries(xSeries);
    ePlot.setSeries(eSeries);
    note.textContent = motionName === 'constant'
      ? 'With constant acceleration RK4 is exact (up to rounding), explicit Euler is not: it uses the velocity at the start of each step.'
      : `${steps} steps of ${fmt(dt, 3)} s. Exact x at the end: ${fmt(ox[0], 4)} m. The error is the final |x − x_exact|; the order p (error ∝ dtᵖ) is measured by halving dt (the core’s measureOrder)${motionName === 'spring' ? '; energy is the spring’s energy at the end, as a multiple of its start' : ''}.`;
    setState(`${motionName};dt=${dt.toFixed(4)};${summary.join(';')}`);
  }

  update();
  return { destroy() { el.replaceChildren(); } };
};
