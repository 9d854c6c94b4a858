/**
 * The chain presets (public/chains/*.json, served at chains/NAME.json next to index.html) and
 * loading them: fetched once, validated with the core's parseChain, cached. What the playground
 * accepts as a chain (the joint limit, user text, error messages) is in src/ui/chainFiles.ts.
 */
import { parseChain } from '../core/chain/validate';
import type { ChainDescription } from '../core/chain/types';
import { checkSize, siteRoot } from '../ui/chainFiles';
import presets from './presets.json';

interface Preset { name: string; label: string }

/** Every preset, in menu order (the files of public/chains), with its label in the Chain menu (./presets.json). */
export const PRESETS: readonly Preset[] = presets;

const PRESET_NAMES: readonly string[] = PRESETS.map((p) => p.name);

export function isPreset(name: string): boolean {
  return PRESET_NAMES.includes(name);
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
