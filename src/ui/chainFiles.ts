/**
 * What the playground accepts as a chain, for the panels (the chain editor, the URDF import, the
 * stored chains) and the app's preset loader (../app/chains.ts): at most MAX_PLAYGROUND_JOINTS joints,
 * user text read into a chain by the core's parseChain, a message for any error met on the way, and
 * where the site's files are (siteRoot: chains/, urdf/).
 */
import { parseChain } from '../core/chain/validate';
import type { ChainDescription } from '../core/chain/types';

/** The playground draws and solves at most this many joints (the core validates up to 20 000). */
export const MAX_PLAYGROUND_JOINTS = 5000;

/**
 * The site's root URL (where index.html and chains/ live), from this module's own URL: in a build
 * every chunk sits in `<root>/assets/`; under the dev server this file is `<root>/src/ui/chainFiles.ts`.
 * So a widget on a lesson page in a sub-folder finds the chains too.
 */
export function siteRoot(): string {
  const here = import.meta.url;
  return new URL(import.meta.env.DEV ? '../../' : '../', here).href;
}

/** The error for a chain over the playground's limit (`name`: the chain's own, or where it came from). */
function tooManyJoints(name: string, joints: number): Error {
  return new Error(`Chain "${name}" has ${joints.toLocaleString('en')} joints; the playground shows at most ${MAX_PLAYGROUND_JOINTS.toLocaleString('en')}, so that the page stays responsive.`);
}

/** Parses user text (an imported file or a paste) into a chain the playground can show; throws a readable error. */
export function parseUserChain(text: string, source: string): ChainDescription {
  // a cheap count first: a huge chain is refused before validating every joint
  try {
    const v = JSON.parse(text) as { joints?: unknown; name?: unknown };
    if (v && Array.isArray(v.joints) && v.joints.length > MAX_PLAYGROUND_JOINTS) {
      throw tooManyJoints(typeof v.name === 'string' ? v.name.slice(0, 60) : source, v.joints.length);
    }
  } catch (e) {
    if (!(e instanceof SyntaxError)) throw e; // invalid JSON: the validator says where
  }
  return checkSize(parseChain(text, source));
}

/** The chain itself, or an Error when it has more joints than the playground shows. */
export function checkSize(chain: ChainDescription): ChainDescription {
  if (chain.joints.length > MAX_PLAYGROUND_JOINTS) throw tooManyJoints(chain.name.slice(0, 60), chain.joints.length);
  return chain;
}

/** A message for any error thrown while reading a chain (the core's ChainError is an Error with the validator's message). */
export function errorMessage(e: unknown): string {
  return e instanceof Error ? e.message : String(e);
}
