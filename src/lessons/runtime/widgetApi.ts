/** What a lesson widget receives when it mounts, and what it gives back. */
import type { WidgetConfig } from '../widgetTypes';

export interface WidgetContext {
  /** the <figure data-widget> element */
  figure: HTMLElement;
  /** the element to draw into (emptied before mount) */
  mount: HTMLElement;
  config: WidgetConfig;
  /** fills every \live{name} of the widget's caption with this value (numbers: fixed `digits`) */
  setLive(name: string, value: number | string, digits?: number): void;
  /** a short text of the widget's current state: data-state on the figure (tests read it) */
  setState(state: string): void;
  reducedMotion: boolean;
}

export interface WidgetHandle {
  destroy(): void;
  /** predict-then-check exercises call this after Check: run the widget to show what happens */
  run?(): void | Promise<void>;
}

export type MountWidget = (context: WidgetContext) => WidgetHandle | Promise<WidgetHandle>;

/** Typed readers for config values (the build already checked their kinds). */
export function cfgNumber(config: WidgetConfig, key: string, fallback: number): number {
  const v = config[key];
  return typeof v === 'number' ? v : fallback;
}
export function cfgNumbers(config: WidgetConfig, key: string): number[] | undefined {
  const v = config[key];
  return Array.isArray(v) && v.every((x) => typeof x === 'number') ? (v as number[]) : undefined;
}
export function cfgString(config: WidgetConfig, key: string, fallback: string): string {
  const v = config[key];
  return typeof v === 'string' ? v : fallback;
}
export function cfgList(config: WidgetConfig, key: string): string[] | undefined {
  const v = config[key];
  return Array.isArray(v) && v.every((x) => typeof x === 'string') ? (v as string[]) : undefined;
}
