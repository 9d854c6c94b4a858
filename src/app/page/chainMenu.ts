/**
 * The chain menu: the presets, then the chains stored in this browser (src/ui/storage.ts) and a
 * chain that came with the link. Picking one loads it.
 */
import type { Controller } from '../controller';
import type { ChainDescription } from '../../core/chain/types';
import { PRESETS } from '../chains';
import { h } from '../../ui/dom';
import { loadStoredChains } from '../../ui/storage';

export class ChainMenu {
  readonly el: HTMLSelectElement;
  /** the chains stored in this browser, as last read */
  stored: ChainDescription[];
  /** why the stored chains could not all be read when the page opened, or null */
  readonly storedProblem: string | null;
  /** the chain the menu was last filled for */
  private lastChain: unknown = null;

  constructor(private readonly c: Controller) {
    this.el = h('select', { id: 'chain-select', class: 'kp-select' });
    const first = loadStoredChains();
    this.stored = first.chains;
    this.storedProblem = first.problem;
  }

  /** Loads the chain the student picks (a preset by name, a stored chain by its data). */
  listen(): void {
    this.el.addEventListener('change', () => {
      const v = this.el.value;
      if (v.startsWith('imported:')) {
        const d = this.stored.find((x) => `imported:${x.name}` === v);
        if (d) void this.c.load({ chainData: d, camera: null });
      } else void this.c.load({ chain: v, camera: null });
    });
  }

  /** Reads the stored chains again and rebuilds the menu's options (after a chain was stored, or another chain loaded). */
  readonly fill = (): void => {
    const c = this.c;
    this.stored = loadStoredChains().chains;
    const groups: HTMLElement[] = [h('optgroup', { label: 'Presets' }, ...PRESETS.map((p) => h('option', { value: p.name, text: p.label })))];
    const mine = this.stored.map((d) => h('option', { value: `imported:${d.name}`, text: `${d.name} (yours)` }));
    if (c.chainId.startsWith('imported:') && !this.stored.some((d) => `imported:${d.name}` === c.chainId)) mine.push(h('option', { value: c.chainId, text: `${c.chainId.slice(9)} (from the link)` }));
    if (mine.length) groups.push(h('optgroup', { label: 'Your chains' }, ...mine));
    this.el.replaceChildren(...groups);
    this.el.value = c.chainId;
  };

  /** Shows the controller's chain (reads c.description, c.chainId); refills the menu when the chain changed. */
  sync(): void {
    const c = this.c;
    if (c.description !== this.lastChain) { this.lastChain = c.description; this.fill(); }
    if (this.el.value !== c.chainId) this.el.value = c.chainId;
  }
}
