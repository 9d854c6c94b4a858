/**
 * Mounts the page's widgets (elements with data-widget) when they come near the viewport, each from
 * its own lazily loaded module, so a page loads only what the student scrolls to (the three.js
 * chain view is by far the heaviest). A widget that fails shows why, in its place.
 */
import type { MountWidget, WidgetContext, WidgetHandle } from './widgetApi';
import type { WidgetConfig } from '../widgetTypes';
import { fmt } from '../../ui/kit/format';
import { h, prefersReducedMotion, replaceChildren } from '../../ui/kit/dom';

type Loader = () => Promise<{ mount: MountWidget }>;

/**
 * The widget modules: widget type "joint-types" lives in widgets/jointTypes.ts, and so on (Vite makes
 * each its own chunk). The files that several widgets share are not widgets.
 */
const WIDGET_MODULES = import.meta.glob<{ mount: MountWidget }>(['../widgets/*.ts', '!../widgets/{chainBuilders,chainControls,plot,view2d}.ts']);

function loaderOf(type: string): Loader | undefined {
  if (type === 'chain') return () => import('./chainWidget');
  const file = type.replace(/-(\w)/g, (_match, letter: string) => letter.toUpperCase());
  return WIDGET_MODULES[`../widgets/${file}.ts`];
}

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
      const loader = loaderOf(type);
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
