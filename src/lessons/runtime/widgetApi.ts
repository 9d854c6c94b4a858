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
const isNumber = (x: unknown): x is number => typeof x === 'number';
const isString = (x: unknown): x is string => typeof x === 'string';

function valueOf<T>(config: WidgetConfig, key: string, is: (x: unknown) => x is T, fallback: T): T {
  const v: unknown = config[key];
  return is(v) ? v : fallback;
}

function listOf<T>(config: WidgetConfig, key: string, is: (x: unknown) => x is T): T[] | undefined {
  const v: unknown = config[key];
  return Array.isArray(v) && v.every(is) ? v : undefined;
}

export function cfgNumber(config: WidgetConfig, key: string, fallback: number): number { return valueOf(config, key, isNumber, fallback); }
export function cfgNumbers(config: WidgetConfig, key: string): number[] | undefined { return listOf(config, key, isNumber); }
export function cfgString(config: WidgetConfig, key: string, fallback: string): string { return valueOf(config, key, isString, fallback); }
export function cfgList(config: WidgetConfig, key: string): string[] | undefined { return listOf(config, key, isString); }
