/**
 * What the page opens with: the link's chain (a preset, the chain the link carries, a chain stored
 * in this browser, or a URDF file of this site), else the default chain; the rest of the link when
 * its chain could be opened; and the messages the opening leaves for the student. No DOM: the page
 * (../main.ts) decodes the link, calls these, and loads the result.
 */
import type { LoadConfig } from '../controller';
import type { ChainDescription } from '../../core/chain/types';
import type { LinkState } from '../../ui/urlState';
import type { Message } from '../../ui/model';
import { isPreset } from '../chains';
import { parseUserChain, errorMessage } from '../../ui/chainFiles';

/** The chain the page opens when the link names none it can open. */
export const DEFAULT_CHAIN = 'planar2';

/** A URDF file of this site, fetched and converted (src/ui/urdfImport.ts fetchUrdf). */
export type FetchUrdf = (path: string) => Promise<{ chain: ChainDescription; notes: string[] }>;

/** The link's own chain, if it has one that opens; `problems` say why not, `urdfNotes` what the URDF conversion changed. */
export interface OpeningChain { chainData?: ChainDescription; problems: string[]; urdfNotes: string[] }

/**
 * Reads the chain the link asks for: `urdf=` (fetched), the chain the link carries (`cd`), an
 * `imported:` chain stored in this browser, or a preset name (a preset needs no `chainData`).
 */
export async function openingChain(state: LinkState, storedChains: readonly ChainDescription[], fetchUrdf: FetchUrdf): Promise<OpeningChain> {
  const opened: OpeningChain = { problems: [], urdfNotes: [] };
  if (state.urdf !== undefined) {
    try { const r = await fetchUrdf(state.urdf); opened.chainData = r.chain; opened.urdfNotes.push(...r.notes); }
    catch (e) { opened.problems.push(`${errorMessage(e)}${state.chain && isPreset(state.chain) ? '' : ' Showing the default chain.'}`); }
  } else if (state.chainText !== undefined) {
    try { opened.chainData = parseUserChain(state.chainText, 'the link'); } catch (e) { opened.problems.push(`The chain in the link is not valid: ${errorMessage(e)} Showing the default chain.`); }
  } else if (state.chain?.startsWith('imported:')) {
    opened.chainData = storedChains.find((d) => `imported:${d.name}` === state.chain);
    if (!opened.chainData) opened.problems.push(`The link refers to the chain “${state.chain.slice(9, 69)}”, which is not stored in this browser (the link did not carry it); showing the default chain.`);
  } else if (state.chain && !isPreset(state.chain)) {
    opened.problems.push(`The link names a chain “${state.chain.slice(0, 60)}” that does not exist; showing the default chain.`);
  }
  return opened;
}

/**
 * The first configuration: the link's chain and everything else the link holds when that chain
 * opens; otherwise the default chain with only the link's solver. Step-through unless the link
 * says otherwise.
 */
export function openingConfig(state: LinkState, chainData: ChainDescription | undefined): LoadConfig {
  const config: LoadConfig = {};
  const linkOk = chainData !== undefined || (state.chain !== undefined && isPreset(state.chain));
  if (chainData) config.chainData = chainData;
  else config.chain = linkOk ? state.chain : DEFAULT_CHAIN;
  if (linkOk) {
    Object.assign(config, {
      solver: state.solver, mode: state.mode, q: state.q, targets: state.targets, rpy: state.rpy, iteration: state.iteration, sub: state.sub,
      // variant=custom: its layers are among the options, over the lecture variant
      variant: state.variant === 'custom' ? 'lecture' : state.variant,
      options: state.options as LoadConfig['options'], locked: state.locked, obstacles: state.obstacles, obstacleList: state.obstacles ? state.obstacleList : undefined, race: state.race, camera: state.camera,
    } satisfies LoadConfig);
  } else if (state.solver) config.solver = state.solver;
  if (!config.mode) config.mode = 'step';
  return config;
}

/**
 * What the banner says once the page has opened: each problem on its own (errors), or, for more
 * than two, one message listing them all (the banner shows three at a time); then the URDF's notes.
 */
export function openingMessages(problems: readonly string[], urdf: string | undefined, urdfNotes: readonly string[]): Message[] {
  const said: Message[] = problems.length > 2
    ? [{ text: `Opening this page found ${problems.length} problems; the rest of the link was used:\n${problems.join('\n')}`, kind: 'error' }]
    : problems.map((text) => ({ text, kind: 'error' }));
  if (urdfNotes.length) said.push({ text: `Notes on the URDF “${urdf?.split('/').pop()?.slice(0, 60)}”:\n${urdfNotes.join('\n')}`, kind: 'info' });
  return said;
}
