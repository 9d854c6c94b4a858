/**
 * Bringing a robot description into the page: telling a URDF from a chain file, converting it with
 * the core's converter (src/core/chain/urdf.ts) — which, with its XML parser, is loaded only here, as
 * a chunk of its own, the first time a URDF is imported — fetching the `urdf=` file of a link (same
 * origin only), and the page-wide drop zone for files.
 */
import type { ChainDescription } from '../core/chain/types';
import { formatErrors, validateChain } from '../core/chain/validate';
import { checkSize, siteRoot } from './chainFiles';
import { h } from './dom';
import '../styles/import.css';

/** Largest file the page reads, in bytes (as for chain files). */
export const MAX_IMPORT_BYTES = 32 * 1024 * 1024;

export interface UrdfImport {
  chain: ChainDescription;
  /** the converter's notes (meshes not loaded, mimic joints frozen, …) */
  notes: string[];
}

/** A file's name for messages: at most 60 characters. */
export const shortName = (name: string) => name.slice(0, 60);

/**
 * True when a file is a URDF: by its name (`.urdf`), or by its content (a `<robot` element near the
 * top, for a URDF saved as .xml or .txt). A chain file is JSON and starts with `{`.
 */
export function isUrdf(name: string, text: string): boolean {
  if (/\.urdf$/i.test(name)) return true;
  const head = text.slice(0, 65536).trimStart();
  return head.startsWith('<') && /<robot[\s>/]/.test(head);
}

/** True when a text cannot be a chain file or a URDF at all (a picture, a PDF, a program). */
export function isNeitherChainNorUrdf(text: string): boolean {
  const head = text.slice(0, 4096).trimStart();
  return text.includes('\u0000') || !(head.startsWith('{') || head.startsWith('['));
}

/**
 * Converts URDF text to a chain the playground can show. The converter is imported on demand (its
 * own chunk, with fast-xml-parser). Rejects with an Error whose message names the file, the element
 * and the line (from the converter's UrdfError).
 */
export async function convertUrdfText(text: string, source: string): Promise<UrdfImport> {
  let urdf: typeof import('../core/chain/urdf');
  try {
    urdf = await import('../core/chain/urdf');
  } catch {
    throw new Error(`The URDF reader could not be loaded (is the page offline, or was the site updated since it opened?); reload the page and try “${shortName(source)}” again.`);
  }
  let converted: { chain: ChainDescription; notes: string[] };
  try {
    converted = urdf.convertUrdf(text);
  } catch (e) {
    const why = e instanceof Error ? e.message : String(e);
    throw new Error(`The URDF “${shortName(source)}” could not be imported: ${why}.`);
  }
  // the converter writes valid chains; validating again costs little and keeps one rule for the page
  const r = validateChain(converted.chain, source);
  if (!r.ok) throw new Error(`The URDF “${shortName(source)}” converted to a chain the playground cannot use:\n${formatErrors(r.errors)}`);
  return { chain: checkSize(r.chain), notes: converted.notes };
}

/**
 * The `urdf=<path>` key of a link: fetches a URDF from this site (the path is relative to the site's
 * root, where index.html is: `urdf/ur5.urdf`) and converts it. Other origins are refused, so a link
 * cannot make the page fetch from elsewhere.
 */
export async function fetchUrdf(path: string): Promise<UrdfImport> {
  const shown = JSON.stringify(path.slice(0, 80));
  let url: URL;
  try { url = new URL(path, siteRoot()); } catch { throw new Error(`The link's URDF ${shown} is not a path to a file.`); }
  if (url.origin !== location.origin || !/^https?:$/.test(url.protocol)) {
    throw new Error(`The link's URDF ${shown} is not on this site; a link may only open URDF files that the site itself serves (a path such as urdf/ur5.urdf).`);
  }
  let response: Response;
  try { response = await fetch(url.href, { credentials: 'same-origin' }); } catch { throw new Error(`The link's URDF ${shown} could not be loaded (no connection?).`); }
  if (!response.ok) throw new Error(`The link's URDF ${shown} could not be loaded (HTTP ${response.status}: ${response.status === 404 ? 'there is no such file' : response.statusText || 'error'}).`);
  // a static host may answer a missing file with its home page
  if (/text\/html/i.test(response.headers.get('content-type') ?? '')) throw new Error(`The link's URDF ${shown} is not a URDF file: the site sent a web page (there is probably no such file).`);
  const size = Number(response.headers.get('content-length') ?? 0);
  if (size > MAX_IMPORT_BYTES) throw new Error(`The link's URDF ${shown} is ${Math.round(size / 1048576)} MB; a robot file is at most 32 MB.`);
  const text = await response.text();
  return convertUrdfText(text, path.split('/').pop() || path);
}

/**
 * Makes the whole page a drop target for files: while a file is dragged over it a hint covers the
 * page, and a drop hands the files to `onFiles`. Text dragged within the page (into the JSON box) is
 * left alone, and a dropped file never makes the browser navigate away.
 */
export function installDropZone(target: HTMLElement, onFiles: (files: File[]) => void): HTMLElement {
  const hint = h('div', { class: 'kp-drop-hint', hidden: true, 'aria-hidden': 'true' },
    h('p', { class: 'kp-drop-hint-text' }, 'Drop a robot (.urdf) or a chain file (.json) to import it'));
  target.append(hint);
  let depth = 0;
  const hasFiles = (e: DragEvent) => Array.from(e.dataTransfer?.types ?? []).includes('Files');
  const hide = () => { depth = 0; hint.hidden = true; };
  window.addEventListener('dragenter', (e) => { if (!hasFiles(e)) return; depth++; hint.hidden = false; });
  window.addEventListener('dragleave', (e) => { if (!hasFiles(e)) return; depth = Math.max(0, depth - 1); if (depth === 0) hint.hidden = true; });
  window.addEventListener('dragover', (e) => {
    if (!hasFiles(e)) return;
    e.preventDefault();
    if (e.dataTransfer) e.dataTransfer.dropEffect = 'copy';
    hint.hidden = false;
  });
  window.addEventListener('drop', (e) => {
    if (!hasFiles(e)) return;
    e.preventDefault();
    hide();
    const files = Array.from(e.dataTransfer?.files ?? []);
    if (files.length) onFiles(files);
  });
  window.addEventListener('dragend', hide);
  return hint;
}
