/**
 * A lesson widget's settings as the playground's ChainWidgetConfig (src/app/types.ts), and the
 * solver options among the settings. Pure: used by the build (to check the settings) and by the
 * runtime (to mount the widget). The "Open in the playground" link is the playground widget's own
 * (src/app/widget.ts, playgroundLink), kept up to date with the widget's state.
 */
import type { ChainWidgetConfig, PanelName } from '../app/types';
import type { SolverName, SolverOptions } from '../core/ik/types';
import type { WidgetConfig } from './widgetTypes';
import { SOLVER_OPTION_SETTINGS, optionFromJson } from './solverSettings';

/**
 * Solver options given as widget settings (damping=0.2, variant=enhanced, ccdLookahead=true …). The
 * widget runs the core's defaults, the lecture variant, for every option not given.
 */
export function optionsFrom(config: WidgetConfig): Partial<SolverOptions> {
  const options: Record<string, unknown> = {};
  for (const key of Object.keys(SOLVER_OPTION_SETTINGS)) {
    const value = optionFromJson(key, config[key]);
    if (value !== undefined) options[key] = value;
  }
  return options as Partial<SolverOptions>;
}

const nums = (v: unknown): number[] | undefined => (Array.isArray(v) && v.every((x) => typeof x === 'number') ? (v as number[]) : undefined);
const strs = (v: unknown): string[] | undefined => (Array.isArray(v) && v.every((x) => typeof x === 'string') ? (v as string[]) : undefined);

export function chainWidgetConfig(config: WidgetConfig): ChainWidgetConfig {
  const cfg: ChainWidgetConfig = { chain: typeof config.chain === 'string' ? config.chain : 'planar2' };
  if (typeof config.solver === 'string') cfg.solver = config.solver as SolverName;
  if (typeof config.mode === 'string') cfg.mode = config.mode as ChainWidgetConfig['mode'];
  const target = nums(config.target);
  if (target) cfg.target = [target[0], target[1] ?? 0, target[2] ?? 0];
  const q = nums(config.q);
  if (q) cfg.q = q;
  const { variant, ...options } = optionsFrom(config);
  if (variant) cfg.variant = variant;
  if (Object.keys(options).length) cfg.options = options;
  const panels = strs(config.panels);
  if (panels) cfg.panels = panels as PanelName[];
  const race = strs(config.race);
  if (race) cfg.race = race as ChainWidgetConfig['race'];
  if (typeof config.obstacles === 'boolean') cfg.obstacles = config.obstacles;
  if (typeof config.height === 'number') cfg.height = config.height;
  return cfg;
}
