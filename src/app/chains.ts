/**
 * The chain presets (public/chains/*.json, served at chains/NAME.json next to index.html) and
 * loading them: fetched once, validated with the core's parseChain, cached.
 */
import { parseChain, ChainError } from '../core/chain/validate';
import type { ChainDescription } from '../core/chain/types';

interface Preset { name: string; label: string }

/** Every preset, in menu order (the files of ../shared/chains). */
export const PRESETS: readonly Preset[] = [
  { name: 'planar2', label: 'Planar, 2 links (lecture)' },
  { name: 'planar3', label: 'Planar, 3 links' },
  { name: 'planar4', label: 'Planar, 4 links' },
  { name: 'planar10', label: 'Planar, 10 links' },
  { name: 'spatial7', label: 'Spatial arm, 7 joints' },
  { name: 'joint-gallery', label: 'Joint gallery' },
  { name: 'humanoid', label: 'Humanoid (5 effectors)' },
  { name: 'puma560', label: 'Puma 560' },
  { name: 'ur5', label: 'UR5' },
  { name: 'panda', label: 'Franka Panda' },
  { name: 'snake100', label: 'Snake, 100 joints' },
  { name: 'snake1000', label: 'Snake, 1000 joints' },
];

const PRESET_NAMES: readonly string[] = PRESETS.map((p) => p.name);

/** The playground draws and solves at most this many joints (the core validates up to 20 000). */
export const MAX_PLAYGROUND_JOINTS = 5000;

export function isPreset(name: string): boolean {
  return PRESET_NAMES.includes(name);
}

/**
 * The site's root URL (where index.html and chains/ live), from this module's own URL: in a build
 * every chunk sits in `<root>/assets/`; under the dev server this file is `<root>/src/app/chains.ts`.
 * So a widget on a lesson page in a sub-folder finds the chains too.
 */
export function siteRoot(): string {
  const here = import.meta.url;
  return new URL(import.meta.env.DEV ? '../../' : '../', here).href;
}

const cache = new Map<string, Promise<ChainDescription>>();

/** Fetches and validates a preset. Rejects with a readable Error (or ChainError). */
export function loadPreset(name: string): Promise<ChainDescription> {
  if (!isPreset(name)) {
    return Promise.reject(new Error(`There is no chain preset called ${JSON.stringify(name.slice(0, 40))}; the presets are ${PRESET_NAMES.join(', ')}.`));
  }
  let p = cache.get(name);
  if (!p) {
    p = fetch(new URL(`chains/${name}.json`, siteRoot()).href)
      .then((r) => {
        if (!r.ok) throw new Error(`Could not load the chain "${name}" (HTTP ${r.status}).`);
        return r.text();
      })
      .then((text) => checkSize(parseChain(text, `${name}.json`)));
    p.catch(() => cache.delete(name));
    cache.set(name, p);
  }
  return p;
}

/** Parses user text (an imported file or a paste) into a chain the playground can show; throws a readable error. */
export function parseUserChain(text: string, source: string): ChainDescription {
  // a cheap count first: a huge chain is refused before validating every joint
  try {
    const v = JSON.parse(text) as { joints?: unknown; name?: unknown };
    if (v && Array.isArray(v.joints) && v.joints.length > MAX_PLAYGROUND_JOINTS) {
      const name = typeof v.name === 'string' ? v.name.slice(0, 60) : source;
      throw new Error(`Chain "${name}" has ${v.joints.length.toLocaleString('en')} joints; the playground shows at most ${MAX_PLAYGROUND_JOINTS.toLocaleString('en')}, so that the page stays responsive.`);
    }
  } catch (e) {
    if (!(e instanceof SyntaxError)) throw e; // invalid JSON: the validator says where
  }
  return checkSize(parseChain(text, source));
}

export function checkSize(chain: ChainDescription): ChainDescription {
  if (chain.joints.length > MAX_PLAYGROUND_JOINTS) {
    throw new Error(`Chain "${chain.name.slice(0, 60)}" has ${chain.joints.length.toLocaleString('en')} joints; the playground shows at most ${MAX_PLAYGROUND_JOINTS.toLocaleString('en')}, so that the page stays responsive.`);
  }
  return chain;
}

/** A message for any error thrown while reading a chain. */
export function errorMessage(e: unknown): string {
  if (e instanceof ChainError) return e.message;
  if (e instanceof Error) return e.message;
  return String(e);
}
