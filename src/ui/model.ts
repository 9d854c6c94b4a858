// What the playground's panels may know of the page (docs/ARCHITECTURE.md): the ui layer imports
// nothing from src/app; the app's Controller gives the panels this model.
import { SOLVER_INFO } from '../core/ik/registry';
import type { SolverName } from '../core/ik/types';

export type MessageKind = 'error' | 'info';
export interface Message { text: string; kind: MessageKind }

/** Play speeds, iterations per second. */
export const SPEEDS = [1, 2, 4, 8, 15, 30, 60] as const;

/** Which helpers the scene draws (the Show panel's checkboxes). */
export interface ShowOptions { axes: boolean; columns: boolean; ellipsoid: boolean; trail: boolean; overlays: boolean }

/** A solver's short name (registry SOLVER_INFO.short), for tight places: lane captions, the plot's legend, the readout. */
export function labelOf(s: SolverName): string {
  return SOLVER_INFO[s]?.short ?? String(s);
}
