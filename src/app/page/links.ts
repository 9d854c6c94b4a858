/**
 * Links to exactly this picture: the address bar follows the state as it changes, and the Copy
 * link button (or L) copies a link to it. The state goes into the URL by src/ui/urlState.ts.
 */
import type { Controller } from '../controller';
import { h, iconButton, setButtonLabel } from '../../ui/dom';
import { encodeState, type LinkState } from '../../ui/urlState';
import { TokenBucket } from './throttle';

/** history.replaceState calls: a burst of URL_BURST, then one every URL_INTERVAL_MS. */
const URL_BURST = 4, URL_INTERVAL_MS = 150;

/** What the link holds, from the controller's linkState() and theme (options that are not a number, a string or a boolean stay out). */
function toLinkState(s: ReturnType<Controller['linkState']>, theme: LinkState['theme']): LinkState {
  const options: Record<string, number | string | boolean> = {};
  for (const [k, v] of Object.entries(s.options ?? {})) if (typeof v === 'number' || typeof v === 'string' || typeof v === 'boolean') options[k] = v;
  return {
    chain: s.chainId, chainData: s.chainData, solver: s.solver, variant: s.variant, race: s.race ?? undefined, mode: s.mode, q: s.q, targets: s.targets,
    rpy: s.rpy ?? undefined, iteration: s.iteration, sub: s.sub, options, locked: s.locked, obstacles: s.obstacles, obstacleList: s.obstacleList,
    camera: s.camera ?? undefined, theme,
  };
}

/** The link to the state now (an absolute URL to this page). */
export async function currentLink(c: Controller): Promise<string> {
  const q = await encodeState(toLinkState(c.linkState(), c.theme));
  return new URL(`${location.pathname}?${q}`, location.href).href;
}

/**
 * The address bar follows the state at once, within the browser's limits: writes spend tokens of a
 * small bucket, and a change that finds none is written as soon as one comes back, never dropped.
 */
export class AddressBar {
  private readonly bucket = new TokenBucket(URL_BURST, URL_INTERVAL_MS, performance.now());
  private timer = 0;
  /** the number of the latest write, so that an earlier one that finishes later is not written */
  private seq = 0;
  private lastQuery = '';

  constructor(private readonly c: Controller) {}

  /** Writes the state into the address bar now, or as soon as a token comes back. */
  follow(): void {
    if (this.timer) return; // a write is already due, and will read the state then
    const wait = this.bucket.take(performance.now());
    if (wait === 0) { void this.write(); return; }
    this.timer = window.setTimeout(() => { this.timer = 0; this.follow(); }, wait);
  }

  private async write(): Promise<void> {
    const c = this.c;
    if (!c.description) return;
    const seq = ++this.seq;
    const q = await encodeState(toLinkState(c.linkState(), c.theme));
    if (seq !== this.seq || q === this.lastQuery) return; // a later write has the newer state
    this.lastQuery = q;
    try { history.replaceState(null, '', `${location.pathname}?${q}`); } catch { /* a very long URL: keep the old one */ }
  }
}

/** The Copy link button: copies the link (the clipboard, else the old copy command, else shows it in a message). */
export class CopyLinkButton {
  readonly el: HTMLButtonElement;

  constructor(private readonly c: Controller) {
    this.el = iconButton('link', 'Copy link', () => void this.copy(), { 'aria-keyshortcuts': 'L', class: 'kp-btn kp-btn-ghost kp-btn-copy', title: 'Copy a link to exactly this state (L)' });
  }

  async copy(): Promise<void> {
    const url = await currentLink(this.c);
    const ok = await copyText(url);
    this.c.message(ok ? 'Link copied: it opens exactly this picture.' : `Copy this link: ${url}`, 'info');
    setButtonLabel(this.el, ok ? 'Copied' : 'Copy link');
    window.setTimeout(() => setButtonLabel(this.el, 'Copy link'), 1600);
  }
}

/** Puts text on the clipboard; true when that worked. */
async function copyText(text: string): Promise<boolean> {
  try { await navigator.clipboard.writeText(text); return true; } catch { /* try the old way */ }
  const t = h('textarea', { class: 'kp-sr-only' });
  t.value = text;
  document.body.append(t);
  t.select();
  let ok = false;
  try { ok = document.execCommand('copy'); } catch { ok = false; }
  t.remove();
  return ok;
}
