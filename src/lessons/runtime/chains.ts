/**
 * Chain presets for the widgets, fetched from this site's chains/ folder (same origin) once each and
 * validated by the core's parseChain, as the playground's presets are (src/app/chains.ts): a damaged
 * file gets the same message there and here.
 */
import type { ChainDescription } from '../../core/chain/types';
import { parseChain } from '../../core/chain/validate';
import { Skeleton } from '../../core/chain/skeleton';

const cache = new Map<string, Promise<ChainDescription>>();

function chainUrl(name: string): string {
  return new URL(`../chains/${encodeURIComponent(name)}.json`, document.baseURI).href;
}

export function loadChain(name: string): Promise<ChainDescription> {
  let p = cache.get(name);
  if (!p) {
    p = fetch(chainUrl(name)).then((r) => {
      if (!r.ok) throw new Error(`chain preset "${name}" could not be loaded (${r.status})`);
      return r.text();
    }).then((text) => parseChain(text, `${name}.json`));
    cache.set(name, p);
  }
  return p;
}

export async function loadSkeleton(name: string): Promise<Skeleton> {
  return new Skeleton(await loadChain(name));
}
