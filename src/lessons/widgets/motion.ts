/**
 * A particle on a line, or a projectile, under constant acceleration (lesson 1), with its s-t, v-t
 * and a-t plots sharing one time cursor: drag the cursor on any plot, use the time slider, or play.
 * Positions and velocities come from the core (trajectory.ts: positionAt, velocityAt, apex, range).
 */
import type { MountWidget } from '../runtime/widgetApi';
import { cfgNumber, cfgString } from '../runtime/widgetApi';
import { h, svg as s } from '../../ui/kit/dom';
import { slider, button, drawingWidth } from '../runtime/controls';
import { fmt } from '../../ui/kit/format';
import { LinePlot, legend, type Series } from './plot';
import { positionAt, velocityAt, launchVelocity, apex, timeOfFlight, range } from '../../core/motion/trajectory';

const SAMPLES = 161;

export const mount: MountWidget = ({ mount: el, config, setState, setLive }) => {
  const mode = cfgString(config, 'mode', 'line') as 'line' | 'projectile';
  const g = cfgNumber(config, 'g', 9.81);
  const params = {
    u: cfgNumber(config, 'u', 2),
    a: cfgNumber(config, 'a', -1),
    speed: cfgNumber(config, 'speed', 12),
    angle: cfgNumber(config, 'angle', Math.PI / 4),
    duration: cfgNumber(config, 'duration', 4),
  };
  let t = 0;
  let tEnd = 1;
  let playing = 0;

  // stacked plots with aligned time axes, so the one cursor reads across all three
  const W = drawingWidth(el);
  const plots = {
    s: new LinePlot({ title: mode === 'line' ? 's–t: displacement' : 's–t: position', xLabel: 't (s)', yLabel: 's (m)', width: W, height: 150, includeZero: true }),
    v: new LinePlot({ title: 'v–t: velocity', xLabel: 't (s)', yLabel: 'v (m/s)', width: W, height: 150, includeZero: true }),
    a: new LinePlot({ title: 'a–t: acceleration', xLabel: 't (s)', yLabel: 'a (m/s²)', width: W, height: 150, includeZero: true }),
  };
  for (const p of Object.values(plots)) p.onCursorDrag((x) => setTime(x));

  // the scene: a track (line) or the flight path (projectile)
  const sceneW = W, sceneH = mode === 'line' ? 70 : Math.round(Math.min(240, W * 0.42));
  const scene = s('svg', { viewBox: `0 0 ${sceneW} ${sceneH}`, role: 'img', 'aria-label': mode === 'line' ? 'The particle on its line' : 'The projectile’s path' });
  const sceneStatic = s('g');
  const sceneDot = s('circle', { r: 7, fill: 'var(--c1)', stroke: '#fff', 'stroke-width': 2 });
  const velArrow = s('g');
  scene.append(s('rect', { x: 0, y: 0, width: sceneW, height: sceneH, fill: '#fbfcfd' }), sceneStatic, velArrow, sceneDot);

  const readouts = h('div', { class: 'readouts readout', 'aria-live': 'off' });
  const facts = h('p', { class: 'widget-note' });
  const timeSlider = slider({ label: 'time t', min: 0, max: 1, step: 0.001, value: 0, format: (x) => `${fmt(x, 2)} s`, onInput: (x) => setTime(x * tEnd) });
  const controls = mode === 'line'
    ? [
      slider({ label: 'u (m/s)', min: -5, max: 5, step: 0.1, value: params.u, format: (x) => fmt(x, 1), onInput: (x) => { params.u = x; rebuild(); } }).root,
      slider({ label: 'a (m/s²)', min: -4, max: 4, step: 0.1, value: params.a, format: (x) => fmt(x, 1), onInput: (x) => { params.a = x; rebuild(); } }).root,
    ]
    : [
      slider({ label: 'speed (m/s)', min: 2, max: 25, step: 0.5, value: params.speed, format: (x) => fmt(x, 1), onInput: (x) => { params.speed = x; rebuild(); } }).root,
      slider({ label: 'angle', min: 5, max: 85, step: 1, value: Math.round((params.angle * 180) / Math.PI), format: (x) => `${fmt(x, 0)}°`, onInput: (x) => { params.angle = (x * Math.PI) / 180; rebuild(); } }).root,
    ];
  const playButton = button('Play', () => togglePlay(), { 'aria-pressed': 'false' });
  const series = mode === 'line'
    ? [{ name: 'along the line', color: 'var(--c1)' }]
    : [{ name: 'horizontal (x)', color: 'var(--c1)' }, { name: 'vertical (z)', color: 'var(--c2)', dash: '6 3' }];

  el.append(
    scene,
    h('div', { class: 'widget-toolbar' }, playButton, button('Reset time', () => setTime(0))),
    timeSlider.root,
    ...controls,
    readouts,
    legend(series),
    h('div', { class: 'plot-stack' }, plots.s.svg, plots.v.svg, plots.a.svg),
    facts,
  );

  // the motion as vectors in the plane of the scene: x along the line (or horizontal), z up
  const p0 = [0, 0, 0];
  let v0 = [0, 0, 0];
  let acc = [0, 0, 0];
  let worldBox = { x0: -1, x1: 1, z0: 0, z1: 1 };
  const scr = (x: number, z: number): [number, number] => {
    const m = 14;
    const sx = (sceneW - 2 * m) / (worldBox.x1 - worldBox.x0);
    const sz = mode === 'line' ? 0 : (sceneH - 2 * m) / (worldBox.z1 - worldBox.z0);
    const k = mode === 'line' ? sx : Math.min(sx, sz);
    const cx = mode === 'line' ? m + (x - worldBox.x0) * sx : sceneW / 2 + (x - (worldBox.x0 + worldBox.x1) / 2) * k;
    const cz = mode === 'line' ? sceneH / 2 : sceneH - m - (z - worldBox.z0) * k;
    return [cx, cz];
  };

  function rebuild(): void {
    if (mode === 'line') {
      v0 = [params.u, 0, 0];
      acc = [params.a, 0, 0];
      tEnd = params.duration;
    } else {
      v0 = Array.from(launchVelocity(params.speed, params.angle));
      acc = [0, 0, -g];
      tEnd = timeOfFlight(p0, v0, acc) ?? params.duration;
    }
    const ts = new Float64Array(SAMPLES);
    const xs = new Float64Array(SAMPLES), zs = new Float64Array(SAMPLES);
    const vxs = new Float64Array(SAMPLES), vzs = new Float64Array(SAMPLES);
    const p = new Float64Array(3), v = new Float64Array(3);
    for (let i = 0; i < SAMPLES; i++) {
      const ti = (tEnd * i) / (SAMPLES - 1);
      positionAt(p0, v0, acc, ti, p);
      velocityAt(v0, acc, ti, v);
      ts[i] = ti; xs[i] = p[0]; zs[i] = p[2]; vxs[i] = v[0]; vzs[i] = v[2];
    }
    const ax = new Float64Array(SAMPLES).fill(acc[0]);
    const az = new Float64Array(SAMPLES).fill(acc[2]);
    const mk = (name: string, ys: Float64Array, color: string, dash?: string): Series => ({ name, xs: ts, ys, color, dash });
    if (mode === 'line') {
      plots.s.setSeries([mk('s', xs, 'var(--c1)')]);
      plots.v.setSeries([mk('v', vxs, 'var(--c1)')]);
      plots.a.setSeries([mk('a', ax, 'var(--c1)')]);
      let lo = 0, hi = 0;
      for (const x of xs) { lo = Math.min(lo, x); hi = Math.max(hi, x); }
      const pad = Math.max(0.5, 0.08 * (hi - lo));
      worldBox = { x0: lo - pad, x1: hi + pad, z0: 0, z1: 1 };
    } else {
      plots.s.setSeries([mk('x', xs, 'var(--c1)'), mk('z', zs, 'var(--c2)', '6 3')]);
      plots.v.setSeries([mk('vx', vxs, 'var(--c1)'), mk('vz', vzs, 'var(--c2)', '6 3')]);
      plots.a.setSeries([mk('ax', ax, 'var(--c1)'), mk('az', az, 'var(--c2)', '6 3')]);
      const top = apex(p0, v0, acc);
      const R = range(p0, v0, acc) ?? 1;
      worldBox = { x0: -0.05 * R, x1: 1.05 * R, z0: 0, z1: Math.max(top.height * 1.1, 0.1) };
      facts.textContent = `Highest point ${fmt(top.height, 2)} m at t = ${fmt(top.t, 2)} s; lands ${fmt(R, 2)} m away at t = ${fmt(tEnd, 2)} s (from the core: apex, range, timeOfFlight).`;
    }
    // static scene: the track or the path
    sceneStatic.replaceChildren();
    if (mode === 'line') {
      const [xa, y] = scr(worldBox.x0, 0), [xb] = scr(worldBox.x1, 0);
      sceneStatic.append(s('line', { x1: xa, x2: xb, y1: y, y2: y, stroke: '#9aa3ae', 'stroke-width': 2 }));
      const [x0] = scr(0, 0);
      sceneStatic.append(s('line', { x1: x0, x2: x0, y1: y - 10, y2: y + 10, stroke: '#1b1f24', 'stroke-width': 2 }));
      sceneStatic.append(s('text', { x: x0, y: y + 24, 'font-size': 11, 'text-anchor': 'middle' }, 's = 0'));
    } else {
      const pts: string[] = [];
      for (let i = 0; i < SAMPLES; i += 2) { const [a, b] = scr(xs[i], zs[i]); pts.push(`${a.toFixed(1)},${b.toFixed(1)}`); }
      const [ga, gy] = scr(worldBox.x0, 0), [gb] = scr(worldBox.x1, 0);
      sceneStatic.append(s('line', { x1: ga, x2: gb, y1: gy, y2: gy, stroke: '#9aa3ae', 'stroke-width': 2 }));
      sceneStatic.append(s('polyline', { points: pts.join(' '), fill: 'none', stroke: 'var(--c1)', 'stroke-width': 1.5, 'stroke-dasharray': '4 3' }));
    }
    setTime(Math.min(t, tEnd));
  }

  function setTime(time: number): void {
    t = Math.max(0, Math.min(tEnd, time));
    timeSlider.set(tEnd > 0 ? t / tEnd : 0);
    timeSlider.root.querySelector('output')!.textContent = `${fmt(t, 2)} s`;
    for (const p of Object.values(plots)) p.setCursor(t);
    const p = positionAt(p0, v0, acc, t);
    const v = velocityAt(v0, acc, t);
    const [cx, cy] = scr(p[0], p[2]);
    sceneDot.setAttribute('cx', String(cx));
    sceneDot.setAttribute('cy', String(cy));
    velArrow.replaceChildren();
    const k = mode === 'line' ? 12 : 0.08 * (sceneW / Math.max(1, worldBox.x1 - worldBox.x0));
    const tip: [number, number] = [cx + v[0] * k, cy - v[2] * k];
    if (Math.hypot(tip[0] - cx, tip[1] - cy) > 3) velArrow.append(s('line', { x1: cx, y1: cy, x2: tip[0], y2: tip[1], stroke: 'var(--c3)', 'stroke-width': 2.5 }));
    readouts.replaceChildren(
      ...(mode === 'line'
        ? [h('span', {}, `t = ${fmt(t, 2)} s`), h('span', {}, `s = ${fmt(p[0], 3)} m`), h('span', {}, `v = ${fmt(v[0], 3)} m/s`), h('span', {}, `a = ${fmt(acc[0], 2)} m/s²`)]
        : [h('span', {}, `t = ${fmt(t, 2)} s`), h('span', {}, `x = ${fmt(p[0], 2)} m`), h('span', {}, `z = ${fmt(p[2], 2)} m`), h('span', {}, `vx = ${fmt(v[0], 2)} m/s`), h('span', {}, `vz = ${fmt(v[2], 2)} m/s`), h('span', {}, `az = ${fmt(acc[2], 2)} m/s²`)]),
    );
    setLive('t', t, 2);
    setLive('s', mode === 'line' ? p[0] : p[2], 3);
    setLive('v', mode === 'line' ? v[0] : v[2], 3);
    setLive('a', mode === 'line' ? acc[0] : acc[2], 2);
    setState(`t=${t.toFixed(3)};x=${p[0].toFixed(3)};z=${p[2].toFixed(3)}`);
  }

  function togglePlay(): void {
    if (playing) { cancelAnimationFrame(playing); playing = 0; playButton.textContent = 'Play'; playButton.setAttribute('aria-pressed', 'false'); return; }
    if (t >= tEnd - 1e-9) setTime(0);
    playButton.textContent = 'Pause';
    playButton.setAttribute('aria-pressed', 'true');
    let last = performance.now();
    const frame = (now: number) => {
      const dt = Math.min(0.05, (now - last) / 1000);
      last = now;
      setTime(t + dt);
      if (t >= tEnd) { playing = 0; playButton.textContent = 'Play'; playButton.setAttribute('aria-pressed', 'false'); return; }
      playing = requestAnimationFrame(frame);
    };
    playing = requestAnimationFrame(frame);
  }

  rebuild();
  return {
    destroy() { cancelAnimationFrame(playing); el.replaceChildren(); },
    run() { if (!playing) togglePlay(); },
  };
};
