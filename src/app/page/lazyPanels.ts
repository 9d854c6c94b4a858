/**
 * The lazy chunk (../lazy.ts: the chain editor, the race set-up, the panels that start closed),
 * loaded once, after the first frame or as soon as something needs it (a dropped file, a race set
 * up from a script); its panels go into the sections ./panels.ts left waiting. If it cannot be
 * loaded, those sections say so and the rest of the page goes on working.
 */
import type { Controller } from '../controller';
import type { ChainEditor } from '../../ui/chainEditor';
import { errorMessage } from '../../ui/chainFiles';
import { h } from '../../ui/dom';
import { installDropZone } from '../../ui/urdfImport';
import { fillSection, type WaitingSections } from './panels';

type LazyChunk = typeof import('../lazy');

export class LazyPanels {
  private loading: Promise<ChainEditor> | null = null;

  /** `onStored` runs when the chain editor stored a chain (the chain menu lists it). */
  constructor(private readonly c: Controller, private readonly sections: WaitingSections, private readonly onStored: () => void) {}

  /** Loads ../lazy.ts (once) and puts its panels in their sections; resolves with the chain editor. A failed load is tried again by the next call. */
  load(): Promise<ChainEditor> {
    return this.loading ??= import('../lazy').then((m) => this.fill(m)).catch((e: unknown) => this.failed(e));
  }

  /** A file dropped anywhere on `page` is imported by the chain editor (shown open for it). */
  acceptDrops(page: HTMLElement): void {
    installDropZone(page, (files) => void this.load().then((editor) => editor.importFiles(files, 'drop'), () => this.c.message('The chain editor could not be loaded, so the file was not imported; reload the page to try again.')));
  }

  private fill(m: LazyChunk): ChainEditor {
    const c = this.c, s = this.sections;
    fillSection(s.jacobian, new m.JacobianPanel(c).el);
    fillSection(s.target, new m.TargetPanel(c).el);
    fillSection(s.trace, new m.TracePanel(c).el);
    fillSection(s.scene, new m.SceneOptions(c).el);
    fillSection(s.race, new m.RacePanel(c).el);
    const editor = new m.ChainEditor(c);
    fillSection(s.editor, editor.el);
    editor.onStored = this.onStored;
    editor.onReveal = () => { if (!s.editor.open) s.editor.open = true; };
    fillEditorOnOpen(s.editor, editor);
    return editor;
  }

  private failed(e: unknown): never {
    this.loading = null;
    const text = `This part of the page could not be loaded (${errorMessage(e)}); reload the page to try again.`;
    for (const d of Object.values(this.sections)) fillSection(d, h('p', { class: 'kp-field-error', role: 'alert' }, text));
    throw e;
  }
}

/**
 * Fills the editor's JSON box as its panel opens: on the summary's click (before it opens, so that
 * no typing can come first and be replaced), and on toggle (opened by script); a panel opened
 * before the chunk arrived is filled now.
 */
function fillEditorOnOpen(d: HTMLDetailsElement, editor: ChainEditor): void {
  d.querySelector('summary')!.addEventListener('click', () => { if (!d.open) editor.fillText(); });
  d.addEventListener('toggle', () => { if (d.open) editor.fillText(); });
  if (d.open) editor.fillText();
}
