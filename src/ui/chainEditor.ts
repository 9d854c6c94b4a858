/**
 * The chain editor: import a chain file or a URDF robot (or paste a chain's JSON), export the chain
 * shown, and edit one joint's type, axis, origin and limits. Every edit is validated by the core (validateChain); an
 * invalid chain gets the validator's message here, in the editor, and the previous chain stays.
 * Edited and imported chains are stored in this browser (./storage.ts) and listed in the Chain menu;
 * text typed in the JSON box but not applied yet is kept there too (a draft), restored after a reload,
 * and never overwritten by a change of chain. Messages appear right under the button that was used.
 *
 * A URDF (picked, or dropped anywhere on the page: ./urdfImport.ts) is converted by the core's
 * converter, loaded on demand; its notes (meshes not loaded, mimic joints frozen) are shown once, with
 * the result. A robot with several leaf links has an effector, and a target, on each: before such a
 * robot is applied the editor lists its effectors, and the ones left unticked are removed (a gripper's
 * two fingers may become one tool point).
 */
import type { PlaygroundModel } from './model';
import type { ChainDescription, JointDescription, JointType } from '../core/chain/types';
import { JOINT_DOF, JOINT_TYPES } from '../core/chain/types';
import { ChainError, formatErrors, validateChain, MAX_CHAIN_TEXT_LENGTH } from '../core/chain/validate';
import { MAX_PLAYGROUND_JOINTS, parseUserChain, errorMessage } from './chainFiles';
import { h, icon, setText, uid } from './dom';
import { loadDraft, saveDraft, storeChain } from './storage';
import { parseNumber } from './urlState';
import { MAX_IMPORT_BYTES, convertUrdfText, isNeitherChainNorUrdf, isUrdf, shortName, type UrdfImport } from './urdfImport';

/** How a file came in: the Import file… button, or dropped on the page. */
export type ImportVia = 'picker' | 'drop';

export class ChainEditor {
  readonly el: HTMLElement;
  private readonly status: HTMLElement;
  private readonly errors: HTMLElement;
  /** the URDF converter's notes for the import just made */
  private readonly notes: HTMLElement;
  /** an imported robot with several effectors, shown for review before it is applied */
  private readonly review: HTMLElement;
  /** errors + status, moved next to the actions that were used */
  private readonly feedback: HTMLElement;
  private readonly importActions: HTMLElement;
  private readonly jointActions: HTMLElement;
  private readonly textActions: HTMLElement;
  /** the JSON text as last filled in from the chain; anything else in the box is the user's draft */
  private filled = '';
  private filledName = '';
  private draftTimer = 0;
  private restored: { text: string; name: string; chain: string } | null = null;
  private draftProblem: string | null = null;
  private readonly text: HTMLTextAreaElement;
  private readonly file: HTMLInputElement;
  private readonly joint: HTMLSelectElement;
  private readonly type: HTMLSelectElement;
  private readonly axis: HTMLInputElement;
  private readonly xyz: HTMLInputElement;
  private readonly rpy: HTMLInputElement;
  private readonly pitch: HTMLInputElement;
  private readonly limits: HTMLInputElement;
  private readonly name: HTMLInputElement;
  private builtFor: unknown = null;
  private textFor: unknown = null;
  /** called after a chain was applied (to refresh the Chain menu) */
  onStored: () => void = () => {};
  /** called when a dropped file needs the editor on screen (to open its panel) */
  onReveal: () => void = () => {};

  constructor(private readonly c: PlaygroundModel) {
    const errId = uid('editor-err');
    this.errors = h('div', { id: errId, class: 'kp-editor-errors', role: 'alert' });
    this.status = h('p', { class: 'kp-editor-status', role: 'status' });
    this.notes = h('ul', { class: 'kp-editor-notes', 'aria-label': 'Notes on the import' });
    this.review = h('div', { class: 'kp-editor-review', hidden: true });
    this.file = h('input', { type: 'file', accept: '.json,.urdf,.xml,application/json,application/xml,text/xml', class: 'kp-sr-only', tabindex: -1, 'aria-hidden': 'true' });
    this.file.addEventListener('change', () => void this.importFile());
    const textId = uid('chain-json');
    this.text = h('textarea', { id: textId, class: 'kp-textarea', rows: 8, spellcheck: 'false', autocomplete: 'off', 'aria-describedby': errId });
    const field = (label: string, input: HTMLElement & { id: string }) => h('div', { class: 'kp-param' }, h('label', { for: input.id, class: 'kp-field-label' }, label), input);
    const text = (placeholder: string) => h('input', { id: uid('je'), type: 'text', class: 'kp-input', autocomplete: 'off', spellcheck: 'false', placeholder, 'aria-describedby': errId });
    this.joint = h('select', { id: uid('je'), class: 'kp-select', onchange: () => this.fillJoint() });
    this.type = h('select', { id: uid('je'), class: 'kp-select' }, ...JOINT_TYPES.map((t) => h('option', { value: t, text: t })));
    this.axis = text('0, 0, 1');
    this.xyz = text('x, y, z (m)');
    this.rpy = text('roll, pitch, yaw (rad)');
    this.pitch = text('m per rad (screw only)');
    this.limits = text('min, max; min, max … (empty: none)');
    this.name = text('chain name');
    this.feedback = h('div', { class: 'kp-editor-feedback' }, this.errors, this.status, this.notes);
    this.importActions = h('div', { class: 'kp-editor-actions' },
      h('button', { type: 'button', class: 'kp-btn kp-btn-small', title: 'Import a chain (.json) or a robot (.urdf); you can also drop the file on the page', onclick: () => this.file.click() }, icon('upload'), h('span', { class: 'kp-btn-label' }, 'Import file…')),
      h('button', { type: 'button', class: 'kp-btn kp-btn-small', onclick: () => this.exportFile() }, icon('download'), h('span', { class: 'kp-btn-label' }, 'Export JSON')),
      this.file);
    this.jointActions = h('div', { class: 'kp-editor-actions' }, h('button', { type: 'button', class: 'kp-btn kp-btn-small kp-btn-primary', onclick: () => this.applyJoint() }, h('span', { class: 'kp-btn-label' }, 'Apply to joint')));
    this.textActions = h('div', { class: 'kp-editor-actions' },
      h('button', { type: 'button', class: 'kp-btn kp-btn-small kp-btn-primary', onclick: () => this.applyText() }, h('span', { class: 'kp-btn-label' }, 'Apply JSON')),
      h('button', { type: 'button', class: 'kp-btn kp-btn-small', onclick: () => this.revertText() }, h('span', { class: 'kp-btn-label' }, 'Revert text')));
    this.el = h('div', { class: 'kp-editor' },
      this.importActions,
      this.review,
      h('h3', { class: 'kp-subhead' }, 'Edit a joint'),
      field('Joint', this.joint),
      h('div', { class: 'kp-editor-grid' },
        field('Type', this.type), field('Axis', this.axis), field('Origin xyz', this.xyz), field('Origin rpy', this.rpy), field('Pitch', this.pitch), field('Limits', this.limits)),
      this.jointActions,
      h('h3', { class: 'kp-subhead' }, 'Chain JSON (paste or edit)'),
      field('Name', this.name),
      h('label', { for: textId, class: 'kp-field-label' }, 'JSON'),
      this.text,
      this.textActions,
      this.feedback);
    // the user's typing is kept in this browser as they type (and when the page goes away)
    const keep = () => { window.clearTimeout(this.draftTimer); this.draftTimer = window.setTimeout(() => this.keepDraft(), 300); };
    this.text.addEventListener('input', keep);
    this.name.addEventListener('input', keep);
    window.addEventListener('pagehide', () => { if (this.draftTimer) this.keepDraft(); });
    const { draft, problem } = loadDraft();
    this.restored = draft;
    this.draftProblem = problem;
    c.onChange(() => this.update());
    this.update();
  }

  /** True when the JSON box or the Name field holds text the user typed and has not applied. */
  get dirty(): boolean {
    return this.restored !== null || this.text.value !== this.filled || this.name.value !== this.filledName;
  }

  private keepDraft(): void {
    window.clearTimeout(this.draftTimer);
    this.draftTimer = 0;
    const draft = this.text.value !== this.filled || this.name.value !== this.filledName ? { chain: this.c.chainId, text: this.text.value, name: this.name.value } : null;
    const problem = saveDraft(draft);
    if (problem) this.show('', problem, this.textActions);
  }

  /**
   * Fills the JSON text (only when the editor is open: big chains make big text). Text the user
   * typed and has not applied is kept (force: replaced, as by Revert text); a draft kept from an
   * earlier visit is put back the first time.
   */
  fillText(force = false): void {
    const d = this.c.description;
    if (!d) return;
    if (!force && this.restored) {
      const r = this.restored;
      this.restored = null;
      this.fillFrom(d);
      this.text.value = r.text;
      this.name.value = r.name;
      const from = r.chain && r.chain !== this.c.chainId ? ` (typed while “${r.chain.replace(/^imported:/, '').slice(0, 60)}” was shown)` : '';
      this.show('', `Your unapplied text from last time was restored${from}: Apply JSON uses it, Revert text drops it.`, this.textActions, false);
      return;
    }
    if (!force && (this.textFor === d || this.dirty)) return;
    this.fillFrom(d);
    this.text.value = this.filled;
    this.name.value = this.filledName;
  }

  private fillFrom(d: ChainDescription): void {
    this.textFor = d;
    this.filled = d.joints.length > 2000 ? JSON.stringify(d) : JSON.stringify(d, null, 1);
    this.filledName = d.name;
  }

  private revertText(): void {
    this.restored = null;
    this.textFor = null;
    this.fillText(true);
    saveDraft(null);
    this.show('', 'The text shows the current chain again.', this.textActions);
  }

  update(): void {
    const d = this.c.description;
    if (!d || this.builtFor === d) return;
    const first = this.builtFor === null;
    this.builtFor = d;
    this.joint.replaceChildren(...d.joints.slice(0, 2000).map((j, i) => h('option', { value: i, text: `${j.name} (${j.type})` })));
    if (!this.dirty) { this.name.value = d.name; this.filledName = d.name; }
    this.fillJoint();
    if (this.el.closest('details')?.open) this.fillText();
    if (first && this.draftProblem) { this.c.message(this.draftProblem); this.draftProblem = null; }
  }

  private fillJoint(): void {
    const d = this.c.description;
    const j = d?.joints[Number(this.joint.value)];
    if (!j) return;
    this.type.value = j.type;
    this.axis.value = j.axis.join(', ');
    this.xyz.value = j.origin.xyz.join(', ');
    this.rpy.value = j.origin.rpy.join(', ');
    this.pitch.value = j.pitch !== undefined ? String(j.pitch) : '';
    this.limits.value = j.limits ? j.limits.map((l) => l.join(', ')).join('; ') : '';
  }

  /** Shows a message (and notes) right under `near` (the actions that were used), and scrolls it into view. */
  private show(errors: string, ok = '', near: HTMLElement = this.textActions, scroll = true, notes: readonly string[] = []): void {
    if (this.feedback.previousElementSibling !== near) near.after(this.feedback);
    setText(this.errors, errors);
    setText(this.status, ok);
    this.notes.replaceChildren(...notes.map((n) => h('li', {}, n)));
    if (scroll && (errors || ok) && this.el.closest('details')?.open) this.feedback.scrollIntoView?.({ block: 'nearest' });
  }

  private numbers(input: HTMLInputElement, what: string, count: number): number[] | string {
    const parts = input.value.split(/[,\s]+/).filter((x) => x !== '');
    const vals = parts.map((p) => parseNumber(p));
    if (vals.some((v) => v === null) || vals.length !== count) return `${what} must be ${count} numbers separated by commas; got ${JSON.stringify(input.value.slice(0, 40))}.`;
    return vals as number[];
  }

  private applyJoint(): void {
    const d = this.c.description;
    if (!d) return;
    const i = Number(this.joint.value);
    const old = d.joints[i];
    if (!old) return;
    const type = this.type.value as JointType;
    const axis = this.numbers(this.axis, 'Axis', 3);
    const xyz = this.numbers(this.xyz, 'Origin xyz', 3);
    const rpy = this.numbers(this.rpy, 'Origin rpy', 3);
    for (const r of [axis, xyz, rpy]) if (typeof r === 'string') return this.show(r, '', this.jointActions);
    const joint: JointDescription = { name: old.name, parent: old.parent, type, origin: { xyz: xyz as [number, number, number], rpy: rpy as [number, number, number] }, axis: axis as [number, number, number] };
    if (type === 'screw') {
      const p = parseNumber(this.pitch.value || '0');
      if (p === null) return this.show(`Pitch must be a number (metres per radian); got ${JSON.stringify(this.pitch.value.slice(0, 20))}.`, '', this.jointActions);
      joint.pitch = p;
    }
    const lim = this.limits.value.trim();
    if (lim !== '') {
      const pairs = lim.split(';').map((s) => s.split(/[,\s]+/).filter((x) => x !== '').map((x) => parseNumber(x)));
      if (pairs.some((p) => p.length !== 2 || p.some((x) => x === null))) return this.show(`Limits must be "min, max" pairs separated by ";" (one per degree of freedom: ${JOINT_DOF[type]} for ${type}); got ${JSON.stringify(lim.slice(0, 40))}.`, '', this.jointActions);
      joint.limits = pairs as [number, number][];
    }
    const next: ChainDescription = { ...d, joints: d.joints.map((j, k) => (k === i ? joint : j)) };
    this.applyChain(next, `Joint "${old.name}" updated.`, undefined, this.jointActions);
  }

  private applyText(): void {
    const text = this.text.value;
    if (text.length > MAX_CHAIN_TEXT_LENGTH) return this.show('The text is too long to be a chain.');
    let value: unknown = text;
    // keep a renamed chain apart from the one it came from (only when the user changed the Name field)
    const name = this.name.value.trim();
    if (name && name !== this.filledName) {
      try { const o = JSON.parse(text) as Record<string, unknown>; if (o && typeof o === 'object' && !Array.isArray(o)) { o.name = name; value = o; } } catch { /* the validator reports it */ }
    }
    this.applyChain(value, 'Chain applied.', undefined, this.textActions, true);
  }

  private async importFile(): Promise<void> {
    const files = Array.from(this.file.files ?? []);
    this.file.value = '';
    await this.importFiles(files, 'picker');
  }

  /**
   * Imports a file: a URDF (by its name or content) is converted, anything else is read as a chain
   * file. Problems are shown under Import file… (and, for a dropped file, over the scene too, where
   * the user is looking); the chain shown stays.
   */
  async importFiles(files: readonly File[], via: ImportVia): Promise<void> {
    const f = files[0];
    if (!f) return;
    const dropped = via === 'drop';
    if (dropped) this.onReveal();
    this.closeReview();
    const name = shortName(f.name);
    const fail = (message: string) => { this.show(message, '', this.importActions); if (dropped) this.c.message(message); };
    const more = files.length > 1 ? ` ${files.length} files were dropped; only the first was read.` : '';
    if (f.size > MAX_IMPORT_BYTES) return fail(`The file "${name}" is ${Math.round(f.size / 1048576)} MB; a chain file is at most 32 MB.`);
    let text: string;
    try { text = await f.text(); } catch { return fail(`The file "${name}" could not be read.`); }
    if (isUrdf(f.name, text)) return this.importUrdf(text, f.name, dropped, more);
    if (dropped && isNeitherChainNorUrdf(text)) return fail(`“${name}” is neither a chain nor a robot: the playground imports chains in the kinematics-chain/1 format (.json) and URDF robots (.urdf). The chain shown is unchanged.`);
    const problem = this.applyChain(text, `Imported "${name}".${more}`, f.name, this.importActions);
    if (dropped) this.c.message(problem ?? `Imported "${name}".`, problem ? 'error' : 'info');
  }

  /** A URDF: converted (the converter's chunk loads now), then applied, or first reviewed when it has several effectors. */
  private async importUrdf(text: string, file: string, dropped: boolean, more: string): Promise<void> {
    let r: UrdfImport;
    try { r = await convertUrdfText(text, file); } catch (e) {
      const message = `${errorMessage(e)} The chain shown is unchanged.`;
      this.show(message, '', this.importActions);
      if (dropped) this.c.message(message);
      return;
    }
    const moving = r.chain.joints.filter((j) => j.type !== 'fixed').length;
    const summary = `robot “${r.chain.name.slice(0, 60)}” from “${shortName(file)}”: ${r.chain.joints.length} joints (${moving} moving), ${r.chain.effectors.length === 1 ? 'one effector' : `${r.chain.effectors.length} effectors`}.${more}`;
    if (r.chain.effectors.length > 1) {
      this.openReview({ ...r, file }, summary);
      if (dropped) this.c.message(`Read the ${summary} Choose its effectors in the Chain editor, then press Apply robot.`, 'info');
      return;
    }
    const problem = this.applyChain(r.chain, `Imported the ${summary}`, file, this.importActions, false, r.notes);
    if (dropped) this.c.message(problem ?? `Imported the ${summary}${r.notes.length ? ' Notes on the import are in the Chain editor.' : ''}`, problem ? 'error' : 'info');
  }

  /** The review of a robot with several effectors: one checkbox each; the unticked ones are removed on Apply robot. */
  private openReview(r: UrdfImport & { file: string }, summary: string): void {
    const boxes = r.chain.effectors.map((e) => h('input', { type: 'checkbox', checked: true, value: e.name }));
    const apply = h('button', { type: 'button', class: 'kp-btn kp-btn-small kp-btn-primary' }, h('span', { class: 'kp-btn-label' }, 'Apply robot'));
    const cancel = h('button', { type: 'button', class: 'kp-btn kp-btn-small' }, h('span', { class: 'kp-btn-label' }, 'Cancel import'));
    const hint = h('p', { class: 'kp-editor-errors', role: 'alert' });
    const kept = () => r.chain.effectors.filter((_, k) => boxes[k].checked);
    const check = () => {
      const none = kept().length === 0;
      apply.disabled = none;
      setText(hint, none ? 'Keep at least one effector: IK needs a point to move.' : '');
    };
    for (const b of boxes) b.addEventListener('change', check);
    apply.addEventListener('click', () => {
      const effectors = kept();
      if (effectors.length === 0) return;
      const removed = r.chain.effectors.length - effectors.length;
      const chain: ChainDescription = { ...r.chain, effectors };
      this.closeReview();
      const which = removed ? ` Effector${removed === 1 ? '' : 's'} removed: ${r.chain.effectors.filter((e) => !effectors.includes(e)).map((e) => e.name).join(', ')}.` : '';
      this.applyChain(chain, `Imported the ${summary}${which}`, r.file, this.importActions, false, r.notes);
    });
    cancel.addEventListener('click', () => { this.closeReview(); this.show('', `The robot from “${shortName(r.file)}” was not imported; the chain shown is unchanged.`, this.importActions); });
    this.review.replaceChildren(
      h('h3', { class: 'kp-subhead' }, 'Imported robot: check before applying'),
      h('p', {}, `Read the ${summary} Each effector is a leaf link and gets a target of its own. Untick the ones you do not need (a gripper's two fingers can become one tool point), then apply.`),
      h('fieldset', {}, h('legend', {}, 'Effectors (one target each)'),
        ...r.chain.effectors.map((e, k) => h('label', { class: 'kp-check' }, boxes[k], h('span', {}, e.name, h('small', {}, ` on joint ${e.parent}`))))),
      hint,
      h('ul', { class: 'kp-editor-notes', 'aria-label': 'Notes on the import' }, ...r.notes.map((n) => h('li', {}, n))),
      h('div', { class: 'kp-editor-actions' }, apply, cancel));
    this.review.hidden = false;
    this.show('', '', this.importActions, false);
    if (this.el.closest('details')?.open) this.review.scrollIntoView?.({ block: 'nearest' });
  }

  private closeReview(): void {
    this.review.hidden = true;
    this.review.replaceChildren();
  }

  /**
   * Validates and loads a chain; on failure shows the validator's message under `near` and keeps
   * the previous chain and the user's text. `fromText`: the JSON box was applied (its draft is done);
   * `notes`: shown with the result (a URDF's). Returns the message shown on failure, else null.
   */
  applyChain(input: unknown, ok: string, source?: string, near: HTMLElement = this.textActions, fromText = false, notes: readonly string[] = []): string | null {
    const fail = (message: string) => { this.show(message, '', near); return message; };
    const joints = typeof input === 'object' && input && Array.isArray((input as { joints?: unknown }).joints) ? (input as { joints: unknown[] }).joints.length : 0;
    if (joints > MAX_PLAYGROUND_JOINTS) return fail(`This chain has ${joints.toLocaleString('en')} joints; the playground shows at most ${MAX_PLAYGROUND_JOINTS.toLocaleString('en')}.`);
    if (typeof input === 'string') {
      try { parseUserChain(input, source ?? 'the text'); } catch (e) { if (!(e instanceof ChainError)) return fail(e instanceof Error ? e.message : String(e)); }
    }
    const r = validateChain(input, source);
    if (!r.ok) return fail(formatErrors(r.errors));
    if (r.chain.joints.length > MAX_PLAYGROUND_JOINTS) return fail(`This chain has ${r.chain.joints.length.toLocaleString('en')} joints; the playground shows at most ${MAX_PLAYGROUND_JOINTS.toLocaleString('en')}.`);
    const stored = storeChain(r.chain);
    const kept = !fromText && this.dirty ? ' Your unapplied text in the JSON box was kept; Revert text shows this chain.' : '';
    this.show('', `${stored ? `${ok} ${stored}` : `${ok} Saved in this browser as “${r.chain.name}”.`}${kept}`, near, true, notes);
    if (fromText) { this.restored = null; this.filled = this.text.value; this.filledName = this.name.value; window.clearTimeout(this.draftTimer); this.draftTimer = 0; saveDraft(null); }
    this.textFor = null;
    // the joint fields, Name and text are refilled as soon as the chain is loaded (not on the next
    // frame's change notice: a user, or a test, typing into a field by then would lose it)
    void this.c.load({ chainData: r.chain }).then(() => { this.update(); this.onStored(); if (this.el.closest('details')?.open) this.fillText(); });
    return null;
  }

  private exportFile(): void {
    const d = this.c.description;
    if (!d) return;
    const blob = new Blob([JSON.stringify(d, null, 1)], { type: 'application/json' });
    const url = URL.createObjectURL(blob);
    const a = h('a', { href: url, download: `${d.name.replace(/[^\w.-]+/g, '_').slice(0, 60) || 'chain'}.json` });
    document.body.append(a);
    a.click();
    a.remove();
    window.setTimeout(() => URL.revokeObjectURL(url), 1000);
    this.show('', `Exported ${d.name}.json.`, this.importActions);
  }
}
