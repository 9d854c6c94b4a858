/**
 * A code lab (lessons 6 and 8): the lecture's lab in the page. The student writes one update of a
 * solver in JavaScript in the editor (a <textarea> named "Code"), presses Run, and the page grades it
 * against the core's lecture variant (../model/labs.ts) and draws the result: the student's pose and
 * the core's on the target shown. The code runs in a Web Worker (../runtime/sandbox.ts), one call at
 * a time, each with a time limit, so a loop that never ends is stopped and the page stays responsive.
 * What the student typed is kept in localStorage, per lab; "Reset to template" brings the template back.
 *
 * Settings: lab=ccd-angle|transpose-step.
 */
import type { MountWidget } from '../runtime/widgetApi';
import { cfgString } from '../runtime/widgetApi';
import { h, uid } from '../../ui/kit/dom';
import { button, drawingWidth } from '../runtime/controls';
import { loadChain, loadSkeleton } from '../runtime/chains';
import { View2D } from './view2d';
import { chainExtent } from './chainControls';
import { Sandbox } from '../runtime/sandbox';
import { LABS, LAB_NAMES, LAB_TIME_LIMIT_MS, gradeLab, labTargets, type LabName, type LabResult } from '../model/labs';
import type { Skeleton } from '../../core/chain/skeleton';

const STORAGE_PREFIX = 'kinematics-lessons/lab/';

function stored(key: string): string | null {
  try { return localStorage.getItem(key); } catch { return null; }
}
function store(key: string, value: string | null): void {
  try { if (value === null) localStorage.removeItem(key); else localStorage.setItem(key, value); } catch { /* storage blocked: the code lives for this visit */ }
}

export const mount: MountWidget = async ({ mount: el, config, setState }) => {
  const name = cfgString(config, 'lab', 'ccd-angle') as LabName;
  if (!LAB_NAMES.includes(name)) throw new Error(`no lab "${name}" (labs: ${LAB_NAMES.join(', ')})`);
  const spec = LABS[name];
  const key = `${STORAGE_PREFIX}${name}`;

  const editorId = uid('lab-code');
  const editor = h('textarea', {
    id: editorId, class: 'lab-code', rows: spec.template.split('\n').length + 1, spellcheck: 'false',
    autocomplete: 'off', autocapitalize: 'off', wrap: 'off', 'aria-describedby': `${editorId}-help`,
  });
  editor.value = stored(key) ?? spec.template;
  editor.addEventListener('input', () => { store(key, editor.value === spec.template ? null : editor.value); });

  const result = h('div', { class: 'lab-result', 'data-testid': 'lab-result', role: 'status', 'aria-live': 'polite', 'data-result': 'none' },
    `Press Run to grade your ${spec.functionName} against the core's lecture variant.`);
  const runButton = button('Run', () => void run());
  const resetButton = button('Reset to template', () => {
    editor.value = spec.template;
    store(key, null);
    show('none', 'The template is back. Press Run to grade it.');
    editor.focus();
  });
  const table = h('table', { class: 'lab-table' });
  const W = drawingWidth(el, 280, 560);
  const viewBox = h('div', { class: 'lab-view' });

  el.append(
    h('label', { for: editorId, class: 'lab-label' }, 'Code'),
    h('p', { id: `${editorId}-help`, class: 'widget-note' }, `Write ${spec.signature} in JavaScript. Your code runs in a worker, away from the page, and each call of it has ${LAB_TIME_LIMIT_MS / 1000} s before it is stopped.`),
    editor,
    h('div', { class: 'widget-toolbar' }, runButton, resetButton),
    result,
    viewBox,
    h('div', { class: 'table-scroll', tabindex: 0 }, table),
  );

  const skeletons = new Map<string, Skeleton>();
  const skeleton = async (chain: string) => {
    let sk = skeletons.get(chain);
    if (!sk) { sk = await loadSkeleton(chain); skeletons.set(chain, sk); }
    return sk;
  };

  let runs = 0;
  function show(state: string, text: string): void {
    result.dataset.result = state;
    result.textContent = text;
    setState(`lab=${name};result=${state};runs=${runs}`);
  }

  async function draw(outcome: LabResult): Promise<void> {
    viewBox.replaceChildren();
    const c = outcome.cases[outcome.shown];
    table.replaceChildren(
      h('thead', {}, h('tr', {}, h('th', { scope: 'col' }, 'Target'), h('th', { scope: 'col' }, 'Where'), h('th', { scope: 'col' }, 'Result'))),
      h('tbody', {}, ...outcome.cases.map((x, k) => h('tr', { class: x.passed ? 'good' : 'bad' },
        h('td', {}, `${k + 1}. (${x.target.map((v) => v.toFixed(2)).join(', ')})`), h('td', {}, x.label),
        h('td', {}, x.passed ? 'same as the core' : Number.isFinite(x.difference) ? `differs by ${x.difference.toPrecision(2)} rad` : 'no usable answer')))),
    );
    if (!c) return;
    const sk = await skeleton(c.chain);
    const view = new View2D({ width: W, height: Math.round(W * 0.7), extent: chainExtent(sk, 'xy'), grid: 0.5, label: `Target ${outcome.shown + 1}: your pose (solid) and the core's (dashed)` });
    sk.setQ(c.coreQ);
    view.drawSkeleton(view.main, sk, { color: '#6b7480', width: 3, dash: '6 4', joints: false });
    sk.setQ(c.studentQ);
    view.drawSkeleton(view.main, sk, { color: c.passed ? 'var(--good)' : 'var(--bad)' });
    const t = view.p(c.target[0], c.target[1], c.target[2] ?? 0);
    view.circle(view.over, t, 7, { fill: 'var(--target)', stroke: '#fff', 'stroke-width': 2 });
    viewBox.append(view.svg, h('p', { class: 'widget-note' }, `Target ${outcome.shown + 1}${c.passed ? '' : ', where it differs'}: your pose after ${name === 'ccd-angle' ? 'the sweeps' : 'the step'} (solid) and the core's (dashed), the target in orange.`));
  }

  let sandbox: Sandbox | null = null;
  async function run(): Promise<void> {
    if (sandbox) return;
    runs++;
    runButton.disabled = true;
    runButton.textContent = 'Running…';
    show('running', `Running your ${spec.functionName}…`);
    sandbox = new Sandbox(editor.value, spec.functionName);
    const box = sandbox;
    try {
      const outcome = await gradeLab(name, (chain) => loadChain(chain), (args) => box.call(args));
      show(outcome.passed ? 'passed' : 'failed', outcome.message);
      await draw(outcome);
    } catch (error) {
      show('failed', `Failed: ${(error as Error).message}`);
    } finally {
      box.stop();
      sandbox = null;
      runButton.disabled = false;
      runButton.textContent = 'Run';
    }
  }

  // before the first run: the targets it will be graded on
  table.replaceChildren(
    h('thead', {}, h('tr', {}, h('th', { scope: 'col' }, 'Target'), h('th', { scope: 'col' }, 'Where'), h('th', { scope: 'col' }, 'Result'))),
    h('tbody', {}, ...labTargets(name).map((x, k) => h('tr', {}, h('td', {}, `${k + 1}. (${x.target.map((v) => v.toFixed(2)).join(', ')})`), h('td', {}, x.label), h('td', {}, 'not run yet')))),
  );
  setState(`lab=${name};result=none;runs=0`);
  return { destroy() { sandbox?.stop(); el.replaceChildren(); } };
};
