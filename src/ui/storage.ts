/**
 * The user's own chains (imported or edited in the chain editor), kept in localStorage so that they
 * survive a reload. Everything read back is validated again; corrupted storage is reported once
 * and reset, never trusted.
 */
import type { ChainDescription } from '../core/chain/types';
import { validateChain } from '../core/chain/validate';
import { MAX_PLAYGROUND_JOINTS } from './chainFiles';
import { safeStorage as storage } from './kit/storage';

const KEY = 'kinematics-playground/chains/v1';
const MAX_CHAINS = 8;

/** The stored chains, and a message if the storage was corrupted (it is then reset). */
export function loadStoredChains(): { chains: ChainDescription[]; problem: string | null } {
  const s = storage();
  if (!s) return { chains: [], problem: null };
  let raw: string | null;
  try { raw = s.getItem(KEY); } catch { return { chains: [], problem: null }; }
  if (raw === null) return { chains: [], problem: null };
  const reset = (why: string) => {
    try { s.removeItem(KEY); } catch { /* ignore */ }
    return { chains: [], problem: `Your saved chains could not be read (${why}); they were cleared.` };
  };
  let data: unknown;
  try { data = JSON.parse(raw); } catch { return reset('the stored text is not valid JSON'); }
  if (!data || typeof data !== 'object' || (data as { version?: unknown }).version !== 1 || !Array.isArray((data as { chains?: unknown }).chains)) return reset('unknown format');
  const chains: ChainDescription[] = [];
  let dropped = 0;
  for (const c of (data as { chains: unknown[] }).chains.slice(0, MAX_CHAINS)) {
    const r = validateChain(c);
    if (r.ok && r.chain.joints.length <= MAX_PLAYGROUND_JOINTS) chains.push(r.chain);
    else dropped++;
  }
  if (dropped) {
    save(chains);
    return { chains, problem: `${dropped} of your saved chains ${dropped === 1 ? 'was' : 'were'} damaged and removed.` };
  }
  return { chains, problem: null };
}

function save(chains: ChainDescription[]): string | null {
  const s = storage();
  if (!s) return 'This browser does not let the page store data, so the chain will not survive a reload.';
  try {
    s.setItem(KEY, JSON.stringify({ version: 1, chains: chains.slice(-MAX_CHAINS) }));
    return null;
  } catch {
    return 'The chain could not be saved in this browser (storage is full or blocked); it stays until you reload.';
  }
}

/** Stores (or replaces, by name) a chain. Returns a message if it could not be stored. */
export function storeChain(chain: ChainDescription): string | null {
  const { chains } = loadStoredChains();
  const rest = chains.filter((c) => c.name !== chain.name);
  rest.push(chain);
  return save(rest);
}

// ---------------------------------------------------------------------------------------------
// The chain editor's unapplied text (a draft), so that a reload or a closed tab loses no typing.

const DRAFT_KEY = 'kinematics-playground/editor-draft/v1';
/** A draft longer than this is not kept (it would crowd out the saved chains). */
const MAX_DRAFT_LENGTH = 1_000_000;

interface EditorDraft {
  /** the chain shown when the draft was typed (chainId, e.g. "planar3" or "imported:arm") */
  chain: string;
  text: string;
  /** the Name field */
  name: string;
}

/** The stored draft, and a message if what was stored could not be read (it is then removed). */
export function loadDraft(): { draft: EditorDraft | null; problem: string | null } {
  const s = storage();
  if (!s) return { draft: null, problem: null };
  let raw: string | null;
  try { raw = s.getItem(DRAFT_KEY); } catch { return { draft: null, problem: null }; }
  if (raw === null) return { draft: null, problem: null };
  const reset = (why: string) => {
    try { s.removeItem(DRAFT_KEY); } catch { /* ignore */ }
    return { draft: null, problem: `Your unsaved chain-editor text could not be read (${why}); it was cleared.` };
  };
  if (raw.length > MAX_DRAFT_LENGTH + 1000) return reset('it is too long');
  let data: unknown;
  try { data = JSON.parse(raw); } catch { return reset('the stored text is not valid JSON'); }
  const d = data as Partial<Record<keyof EditorDraft | 'version', unknown>> | null;
  if (!d || typeof d !== 'object' || Array.isArray(d) || d.version !== 1 || typeof d.chain !== 'string' || typeof d.text !== 'string' || typeof d.name !== 'string'
    || d.chain.length > 200 || d.name.length > 200) return reset('unknown format');
  return { draft: { chain: d.chain, text: d.text, name: d.name }, problem: null };
}

/** Keeps the draft (null removes it). Returns a message if it could not be kept. */
export function saveDraft(draft: EditorDraft | null): string | null {
  const s = storage();
  if (!s) return null;
  try {
    if (draft === null || draft.text.length > MAX_DRAFT_LENGTH) s.removeItem(DRAFT_KEY);
    else s.setItem(DRAFT_KEY, JSON.stringify({ version: 1, ...draft }));
    return null;
  } catch {
    return 'Your chain-editor text could not be kept in this browser (storage is full or blocked); apply it or export it before you reload.';
  }
}
