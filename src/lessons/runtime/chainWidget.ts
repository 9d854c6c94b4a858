/**
 * The one place where the lessons use the playground's chain widget (src/app/widget.ts, three.js):
 * a lesson's `::: widget chain …` settings become a ChainWidgetConfig. This module is loaded lazily
 * (only when a chain widget scrolls into view), so three.js is never part of a lesson's first load.
 * If the playground widget is not in this build, a 2D view of the same chain stands in.
 */
import type { MountWidget, WidgetHandle } from './widgetApi';
import type { ChainWidgetConfig, PlaygroundState } from '../../app/types';
import { chainWidgetConfig } from '../chainConfig';
import { variantCaption } from '../solverSettings';
import { withDefaults } from '../../core/ik/solve';
import { SOLVER_INFO } from '../../core/ik/registry';
import type { SolverName } from '../../core/ik/types';
import { h } from '../../ui/kit/dom';

/** Which variant the chain widget runs, in words: "DLS: lecture variant", "CCD and DLS: lecture variant, with obstacle avoidance". */
function variantLine(cfg: ChainWidgetConfig, variant?: string): string {
  const solvers = cfg.race?.length ? cfg.race.map((entry) => entry.split(':')[0] as SolverName) : [cfg.solver ?? 'ccd'];
  const chosen = variant === 'lecture' || variant === 'enhanced' ? variant : cfg.variant;
  const options = withDefaults({ ...cfg.options, ...(chosen ? { variant: chosen } : {}) });
  const words = variant === 'custom' ? 'lecture rule with the layers set in its panel' : variantCaption(solvers[0], options);
  const names = solvers.map((s) => SOLVER_INFO[s].short).join(' and ');
  return `${names}: ${words}${cfg.obstacles ? ', with obstacle avoidance (switched on whenever there are obstacles)' : ''}.`;
}

interface PlaygroundWidgetModule {
  mountChainWidget(el: HTMLElement, config: ChainWidgetConfig): { destroy(): void; state(): PlaygroundState; ready?: Promise<void> };
}

// import.meta.glob finds the file only if it exists: the lessons build either way
const modules = import.meta.glob<PlaygroundWidgetModule>('../../app/widget.ts');

export const mount: MountWidget = async (context) => {
  const { figure, mount: el, config, setState } = context;
  const loader = modules['../../app/widget.ts'];
  if (!loader) {
    // stand-in: the 2D view of the same chain
    el.append(h('p', { class: 'widget-note' }, 'The 3D view is not part of this build; here is the chain in 2D.'));
    const { mount: mount2d } = await import('../widgets/chain2d');
    return mount2d({ ...context, config: { chain: config.chain, q: config.q ?? [] } });
  }
  const module = await loader();
  const cfg = chainWidgetConfig(config);
  const widget = module.mountChainWidget(el, cfg);
  const note = h('p', { class: 'variant-note' }, variantLine(cfg));
  el.after(note);
  // the widget brings its own "Open in the playground" link (playgroundLink in src/app/widget.ts),
  // kept up to date as the student plays
  const report = () => {
    try {
      const s = widget.state();
      // the page's own Variant control may change it: say what it runs now
      const variant = (s as { variant?: string }).variant;
      if (variant) note.textContent = variantLine(cfg, variant);
      setState(`chain=${s.chain};solver=${s.solver};it=${s.iteration};err=${s.error.toExponential(3)};status=${s.status};q=${s.q.map((x) => x.toFixed(3)).join(',')}`);
      // the state in the playground's own terms, for the test of the "Open in the playground" link
      figure.dataset.playgroundState = JSON.stringify({
        chain: s.chain, solver: s.solver, mode: s.mode, iteration: s.iteration, status: s.status, q: s.q, target: s.target,
        targets: s.targets, race: s.race.map((r) => r.solver), obstacles: s.obstacles.length,
      });
    } catch { /* not loaded yet */ }
  };
  await widget.ready;
  report();
  const later = () => { setTimeout(report, 60); setTimeout(report, 600); };
  for (const type of ['click', 'keyup', 'pointerup', 'input', 'change']) figure.addEventListener(type, later);
  // and while it plays on its own (live IK, Play): a cheap look twice a second while on screen
  let visible = false;
  const io = new IntersectionObserver((entries) => { visible = entries.some((e) => e.isIntersecting); });
  io.observe(figure);
  const timer = window.setInterval(() => { if (visible) report(); }, 500);
  const handle: WidgetHandle = { destroy() { window.clearInterval(timer); io.disconnect(); widget.destroy(); note.remove(); } };
  return handle;
};
