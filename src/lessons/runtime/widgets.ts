/**
 * Mounts the page's widgets (elements with data-widget) when they come near the viewport, each from
 * its own lazily loaded module, so a page loads only what the student scrolls to (the three.js
 * chain view is by far the heaviest). A widget that fails shows why, in its place.
 */
import type { MountWidget, WidgetContext, WidgetHandle } from './widgetApi';
import type { WidgetConfig } from '../widgetTypes';
import { fmt } from './format';
import { h, prefersReducedMotion, replaceChildren } from './dom';

type Loader = () => Promise<{ mount: MountWidget }>;

const LOADERS: Record<string, Loader> = {
  chain: () => import('./chainWidget'),
  suvat: () => import('../widgets/suvat'),
  motion: () => import('../widgets/motion'),
  integrators: () => import('../widgets/integrators'),
  hierarchy: () => import('../widgets/hierarchy'),
  'joint-types': () => import('../widgets/jointTypes'),
  'dof-counter': () => import('../widgets/dofCounter'),
  chain2d: () => import('../widgets/chain2d'),
  twolink: () => import('../widgets/twolink'),
  annulus: () => import('../widgets/annulus'),
  ik2d: () => import('../widgets/ik2d'),
  race: () => import('../widgets/race'),
  jacobian: () => import('../widgets/jacobian'),
  ellipsoid: () => import('../widgets/ellipsoid'),
  'ik-loop': () => import('../widgets/ikLoop'),
  inverses: () => import('../widgets/inverses'),
  perf: () => import('../widgets/perf'),
  'cosine-triangle': () => import('../widgets/cosineTriangle'),
  'resolved-rate': () => import('../widgets/resolvedRate'),
  'error-landscape': () => import('../widgets/errorLandscape'),
  'null-space': () => import('../widgets/nullSpace'),
  'code-lab': () => import('../widgets/codeLab'),
};

const mounted = new Map<HTMLElement, Promise<WidgetHandle | null>>();

function context(figure: HTMLElement, mountEl: HTMLElement, config: WidgetConfig): WidgetContext {
  let renders = 0;
  return {
    figure,
    mount: mountEl,
    config,
    reducedMotion: prefersReducedMotion(),
    setLive(name, value, digits = 3) {
      const text = typeof value === 'number' ? fmt(value, digits) : value;
      figure.querySelectorAll(`[data-live="${CSS.escape(name)}"]`).forEach((el) => {
        if (el.textContent !== text) el.textContent = text;
      });
    },
    setState(state) {
      renders += 1;
      figure.dataset.state = state;
      figure.dataset.renders = String(renders);
    },
  };
}

/** Mounts one widget now (idempotent); resolves to its handle, or null if it failed. */
function mountWidget(figure: HTMLElement): Promise<WidgetHandle | null> {
  const existing = mounted.get(figure);
  if (existing) return existing;
  const type = figure.dataset.widget ?? '';
  const promise = (async () => {
    const mountEl = figure.querySelector<HTMLElement>('.widget-mount') ?? figure;
    try {
      const loader = LOADERS[type];
      if (!loader) throw new Error(`unknown widget type "${type}"`);
      const config = JSON.parse(figure.dataset.config ?? '{}') as WidgetConfig;
      const module = await loader();
      replaceChildren(mountEl);
      const handle = await module.mount(context(figure, mountEl, config));
      figure.dataset.ready = 'true';
      return handle;
    } catch (error) {
      figure.dataset.ready = 'error';
      replaceChildren(mountEl, h('p', { class: 'widget-error', role: 'alert' }, `This widget could not start: ${(error as Error).message}`));
      // a failure must be visible to the tests too
      console.error(`[lessons] widget ${figure.id} (${type}) failed:`, error);
      return null;
    }
  })();
  mounted.set(figure, promise);
  return promise;
}

/** Finds a widget by its id (for predict exercises) and mounts it if needed. */
export function widgetById(id: string): Promise<WidgetHandle | null> {
  const figure = document.getElementById(id);
  if (!figure || !figure.dataset.widget) return Promise.resolve(null);
  figure.scrollIntoView({ block: 'nearest', behavior: prefersReducedMotion() ? 'auto' : 'smooth' });
  return mountWidget(figure);
}

export function initWidgets(): void {
  const figures = [...document.querySelectorAll<HTMLElement>('[data-widget]')];
  if (!('IntersectionObserver' in window)) { figures.forEach(mountWidget); return; }
  const observer = new IntersectionObserver((entries) => {
    for (const entry of entries) {
      if (!entry.isIntersecting) continue;
      observer.unobserve(entry.target);
      void mountWidget(entry.target as HTMLElement);
    }
  }, { rootMargin: '400px 0px' });
  figures.forEach((f) => observer.observe(f));
}
