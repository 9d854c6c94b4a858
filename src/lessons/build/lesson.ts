/**
 * One lesson file → its article HTML, headings, widgets and exercises (build time, Node).
 * Every problem is reported as "<file>:<line>: <what is wrong and how to fix it>".
 */
import { basename } from 'node:path';
import { parseFrontMatter } from './frontMatter';
import { containerSettings, createMarkdown, LessonSyntaxError, type ContainerContext, type Heading, type MarkdownEnv, type MarkdownRenderer } from './markdown';
import { escapeHtml, jsonAttribute } from './html';
import { WIDGETS, type WidgetConfig, type SettingKind } from '../widgetTypes';
import type { ExerciseData, ExerciseKind } from '../exerciseTypes';
import { parseNumberList, parseNumberWithPi } from '../attributes';
import { computeAnswer } from './answers';
import type { ChainLibrary } from './chains';
import { liveNames } from './math';
import { parseRaceEntries, parseRaceVary } from '../raceEntries';
import { checkOptionsFor, isSolverOption, optionToJson, parseOptionValue } from '../solverSettings';
import type { SolverName, Variant } from '../../core/ik/types';
import { SOLVER_NAMES_IN_MENU_ORDER, VARIANTS } from '../../core/ik/registry';

const SOLVER_NAMES: readonly string[] = SOLVER_NAMES_IN_MENU_ORDER;

interface CompiledWidget { type: string; id: string; config: WidgetConfig; heavy: boolean }

export interface CompiledLesson {
  file: string;
  slug: string;
  title: string;
  order: number;
  summary: string;
  /** the lecture slides this lesson covers (front matter "slides"), for the index */
  slides: string;
  html: string;
  headings: Heading[];
  widgets: CompiledWidget[];
  exercises: ExerciseData[];
}

class LessonError extends Error {}

/** "01-kinematic-equations.md" → "kinematic-equations" (the number only orders the files). */
export function lessonSlug(file: string): string {
  return basename(file).replace(/\.md$/, '').replace(/^\d+[-_]/, '');
}

const markdown = createMarkdown();

export function compileLesson(file: string, text: string, chains: ChainLibrary): CompiledLesson {
  const where = (line: number) => `${file}${line ? `:${line}` : ''}`;
  const front = parseFrontMatter(text, file);
  for (const key of ['title', 'order', 'summary']) {
    if (!front.data[key]) throw new LessonError(`${where(1)}: the front matter needs "${key}:"`);
  }
  const order = Number(front.data.order);
  if (!Number.isFinite(order)) throw new LessonError(`${where(1)}: order must be a number, got "${front.data.order}"`);
  const slug = lessonSlug(file);

  const widgets: CompiledWidget[] = [];
  const exercises: ExerciseData[] = [];
  const ids = new Set<string>();
  const claimId = (id: string, line: number) => {
    if (!/^[A-Za-z][\w-]*$/.test(id)) throw new LessonSyntaxError(line, `id "${id}" must start with a letter and use letters, digits, - and _`);
    if (ids.has(id)) throw new LessonSyntaxError(line, `the id "${id}" is used twice in this lesson`);
    ids.add(id);
  };

  const env: MarkdownEnv = {
    headings: [],
    lineOffset: front.bodyLineOffset,
    renderContainer: (context, md) => {
      switch (context.kind) {
        case 'widget': return renderWidget(context, md, env, widgets, claimId, chains);
        case 'exercise': return renderExercise(context, md, env, exercises, claimId, chains);
        case 'note': case 'slide': case 'check': return renderCallout(context, md, env);
        default: throw new LessonSyntaxError(context.line, `unknown block "::: ${context.kind}" (use widget, exercise, note, slide or check)`);
      }
    },
  };
  let html: string;
  try {
    // code blocks scroll sideways on a phone: make them reachable by keyboard
    html = markdown.render(front.body, env).replace(/<pre>/g, '<pre tabindex="0">');
  } catch (error) {
    if (error instanceof LessonSyntaxError) throw new LessonError(`${where(error.line)}: ${error.message}`);
    throw error;
  }
  // predict exercises must name a widget of this lesson
  for (const ex of exercises) {
    if (ex.widget && !widgets.some((w) => w.id === ex.widget)) throw new LessonError(`${where(0)}: exercise ${ex.id} names widget=${ex.widget}, but no widget has that id`);
  }
  return {
    file, slug, title: front.data.title, order, summary: front.data.summary, slides: front.data.slides ?? '',
    html, headings: env.headings, widgets, exercises,
  };
}

// ─────────────────────────────────────────── widgets ───────────────────────────────────────────

function convertSetting(kind: SettingKind, key: string, raw: string, chains: ChainLibrary): WidgetConfig[string] {
  const fail = (why: string): never => { throw new Error(`${key}="${raw}": ${why}`); };
  if (kind === 'number') {
    const x = parseNumberWithPi(raw);
    return Number.isFinite(x) ? x : fail('not a number (write e.g. 0.5, -pi/2 or 30deg)');
  }
  if (kind === 'numbers') {
    try { return parseNumberList(raw, key); } catch (error) { return fail((error as Error).message); }
  }
  if (kind === 'bool') return raw === 'true' ? true : raw === 'false' ? false : fail('write true or false');
  if (kind === 'list') return raw.split(',').map((s) => s.trim()).filter(Boolean);
  if (kind === 'chain') return chains.names.includes(raw) ? raw : fail(`no such chain preset (there are ${chains.names.join(', ')})`);
  if (kind === 'solver') return SOLVER_NAMES.includes(raw) ? raw : fail(`no such solver (there are ${SOLVER_NAMES.join(', ')})`);
  if (kind === 'solvers') {
    // each a solver name, or (a chain widget's race) a solver and the variant its lane runs: ccd:enhanced
    const list = raw.split(',').map((s) => s.trim()).filter(Boolean);
    for (const s of list) {
      const [name, variant, ...rest] = s.split(':');
      if (!SOLVER_NAMES.includes(name)) fail(`no such solver "${name}" (there are ${SOLVER_NAMES.join(', ')})`);
      if (rest.length || (variant !== undefined && !VARIANTS.includes(variant as Variant))) fail(`"${s}": write a solver, or a solver and a variant (${VARIANTS.map((v) => `${name}:${v}`).join(', ')})`);
    }
    return list;
  }
  if (kind.startsWith('enum:')) {
    const allowed = kind.slice(5).split('|');
    return allowed.includes(raw) ? raw : fail(`write one of ${allowed.join(', ')}`);
  }
  return raw;
}

function renderWidget(
  context: ContainerContext, md: MarkdownRenderer, env: MarkdownEnv, widgets: CompiledWidget[],
  claimId: (id: string, line: number) => void, chains: ChainLibrary,
): string {
  const { positional, named } = containerSettings(context);
  const type = positional[0];
  if (!type) throw new LessonSyntaxError(context.line, `"::: widget" needs a type, e.g. "::: widget suvat" (types: ${Object.keys(WIDGETS).join(', ')})`);
  const spec = WIDGETS[type];
  if (!spec) throw new LessonSyntaxError(context.line, `unknown widget type "${type}" (types: ${Object.keys(WIDGETS).join(', ')})`);
  if (positional.length > 1) throw new LessonSyntaxError(context.line, `unexpected word "${positional[1]}" after the widget type (write key=value)`);
  const config: WidgetConfig = {};
  for (const [key, raw] of Object.entries(named)) {
    const kind = spec.settings[key];
    if (!kind) throw new LessonSyntaxError(context.line, `widget ${type} has no setting "${key}" (it has ${Object.keys(spec.settings).join(', ')})`);
    try {
      // a solver option: its value as the core's registry checks it (Infinity travels as "off")
      config[key] = isSolverOption(key) ? optionToJson(parseOptionValue(key, raw)) : convertSetting(kind, key, raw, chains);
    } catch (error) {
      throw new LessonSyntaxError(context.line, `widget ${type}: ${(error as Error).message}`);
    }
  }
  for (const key of spec.required ?? []) {
    if (config[key] === undefined) throw new LessonSyntaxError(context.line, `widget ${type} needs ${key}=…`);
  }
  if (type === 'ik2d' || type === 'chain') {
    // the options given must be ones the widget's solver reads (any of the race's, for a race)
    const solvers = (Array.isArray(config.race) ? (config.race as string[]).map((entry) => entry.split(':')[0]) : [typeof config.solver === 'string' ? config.solver : 'ccd']) as SolverName[];
    for (const key of Object.keys(config).filter(isSolverOption)) {
      const errors = solvers.map((solver) => { try { checkOptionsFor(solver, [key]); return ''; } catch (error) { return (error as Error).message; } });
      if (errors.every(Boolean)) throw new LessonSyntaxError(context.line, `widget ${type}: ${errors[0]}`);
    }
  }
  if (type === 'race') {
    let entries: ReturnType<typeof parseRaceEntries> = [];
    try { entries = parseRaceEntries(String(config.entries)); } catch (error) { throw new LessonSyntaxError(context.line, `widget race: ${(error as Error).message}`); }
    if (typeof config.vary === 'string') {
      try { parseRaceVary(config.vary, entries); } catch (error) { throw new LessonSyntaxError(context.line, `widget race: ${(error as Error).message}`); }
    }
    const names = chains.load(String(config.chain)).joints.map((j) => j.name);
    for (const e of entries) for (const j of e.locked) if (!names.includes(j)) throw new LessonSyntaxError(context.line, `widget race: ${config.chain} has no joint "${j}" to lock (it has ${names.join(', ')})`);
  }
  if (type === 'ik2d' && Array.isArray(config.locked)) {
    const names = chains.load(String(config.chain)).joints.map((j) => j.name);
    for (const j of config.locked as string[]) if (!names.includes(j)) throw new LessonSyntaxError(context.line, `widget ik2d: ${config.chain} has no joint "${j}" to lock`);
  }
  const id = typeof config.id === 'string' ? config.id : `w-${type}-${widgets.length + 1}`;
  claimId(id, context.line);
  const outputs = spec.outputs ?? [];
  for (const name of liveNames(context.body)) {
    if (!outputs.includes(name)) throw new LessonSyntaxError(context.line, `widget ${type} has no live number \\live{${name}} (it has ${outputs.join(', ') || 'none'})`);
  }
  widgets.push({ type, id, config, heavy: Boolean(spec.heavy) });
  const caption = context.body.trim() ? `<figcaption class="widget-caption">${md.render(context.body, env)}</figcaption>` : '';
  const label = typeof config.label === 'string' ? config.label : spec.label;
  return `<figure class="widget widget-${type}" id="${escapeHtml(id)}" data-widget="${escapeHtml(type)}" data-config="${jsonAttribute(config)}" aria-label="${escapeHtml(label)}">
<div class="widget-mount"><p class="widget-loading">${escapeHtml(label)}: loading…</p><noscript><p>This live widget needs JavaScript.</p></noscript></div>
${caption}</figure>\n`;
}

// ────────────────────────────────────────── exercises ──────────────────────────────────────────

interface ExerciseParts { prompt: string; options: { key: string; text: string; marked: boolean }[]; hint: string; solution: string }

/** Splits an exercise body: the prompt, its options (- [ ] / - [x] / - (key) lines), "Hint:" and "Solution:" parts. */
export function splitExerciseBody(body: string): ExerciseParts {
  const parts: ExerciseParts = { prompt: '', options: [], hint: '', solution: '' };
  let section: 'prompt' | 'hint' | 'solution' = 'prompt';
  const prompt: string[] = [], hint: string[] = [], solution: string[] = [];
  let letter = 0;
  for (const line of body.split('\n')) {
    const h = /^(Hint|Solution):\s*(.*)$/.exec(line);
    if (h) {
      section = h[1] === 'Hint' ? 'hint' : 'solution';
      (section === 'hint' ? hint : solution).push(h[2]);
      continue;
    }
    if (section === 'prompt') {
      const option = /^\s*[-*]\s+(?:\[( |x|X)\]|\(([A-Za-z][\w-]*)\))\s+(.*)$/.exec(line);
      if (option) {
        const key = option[2] ?? String.fromCharCode(97 + letter);
        letter++;
        parts.options.push({ key, text: option[3], marked: option[1] === 'x' || option[1] === 'X' });
        continue;
      }
      prompt.push(line);
    } else (section === 'hint' ? hint : solution).push(line);
  }
  parts.prompt = prompt.join('\n').trim();
  parts.hint = hint.join('\n').trim();
  parts.solution = solution.join('\n').trim();
  return parts;
}

const EXERCISE_SETTINGS = ['id', 'answer', 'tolerance', 'unit', 'widget'];

function renderExercise(
  context: ContainerContext, md: MarkdownRenderer, env: MarkdownEnv, exercises: ExerciseData[],
  claimId: (id: string, line: number) => void, chains: ChainLibrary,
): string {
  const { positional, named } = containerSettings(context);
  const kind = positional[0] as ExerciseKind;
  const fail = (message: string): never => { throw new LessonSyntaxError(context.line, `exercise ${named.id ?? ''}: ${message}`); };
  if (!['numeric', 'choice', 'predict'].includes(kind)) fail(`write "::: exercise numeric|choice|predict id=…"`);
  for (const key of Object.keys(named)) if (!EXERCISE_SETTINGS.includes(key)) fail(`unknown setting "${key}" (settings: ${EXERCISE_SETTINGS.join(', ')})`);
  if (!named.id) fail('needs id=… (progress is saved under it)');
  claimId(named.id, context.line);
  const parts = splitExerciseBody(context.body);
  if (!parts.prompt) fail('has no question text');
  if (!parts.hint) fail('needs a "Hint:" line (shown after a wrong answer)');

  const data: ExerciseData = { kind, id: named.id, answer: 0, source: named.answer ?? 'marked option' };
  if (kind === 'numeric') {
    if (!named.answer) fail('needs answer="<computation> …" (computed by the core at build time; see lessons/README.md)');
    if (!named.tolerance) fail('needs tolerance=… (how close counts as right, in the answer’s unit)');
    const tolerance = parseNumberWithPi(named.tolerance);
    if (!(tolerance > 0)) fail(`tolerance must be a positive number, got ${named.tolerance}`);
    let answer: number | string = 0;
    try { answer = computeAnswer(named.answer, chains); } catch (error) { fail((error as Error).message); }
    if (typeof answer !== 'number') fail(`answer "${named.answer}" gives "${answer}", not a number`);
    data.answer = answer;
    data.tolerance = tolerance;
    if (named.unit) data.unit = named.unit;
    if (parts.options.length) fail('a numeric exercise has no options (use choice)');
  } else {
    if (parts.options.length < 2) fail('needs at least two options, one per line: "- [ ] wrong", "- [x] right" (or "- (key) text" with a computed answer)');
    // a screen reader cannot name an option that is only a formula: ask for some plain text
    for (const o of parts.options) if (!/[\p{L}\p{N}]/u.test(o.text.replace(/\$[^$]*\$/g, ''))) fail(`option "${o.text}" is only a formula: write it (or part of it) as plain text, e.g. θ₂ = 90°`);
    const marked = parts.options.filter((o) => o.marked);
    if (named.answer) {
      if (marked.length) fail('either mark an option with [x] or compute the answer with answer="…", not both');
      let answer: number | string = '';
      try { answer = computeAnswer(named.answer, chains); } catch (error) { fail((error as Error).message); }
      if (!parts.options.some((o) => o.key === String(answer))) fail(`answer "${named.answer}" gives "${answer}", which is not one of the option keys (${parts.options.map((o) => o.key).join(', ')})`);
      data.answer = String(answer);
    } else {
      if (marked.length !== 1) fail('mark exactly one option as right with "- [x]"');
      data.answer = marked[0].key;
    }
    if (kind === 'predict') {
      if (!named.widget) fail('a predict exercise names the widget it runs after Check: widget=<widget id>');
      data.widget = named.widget;
    }
  }
  exercises.push(data);

  const id = `ex-${data.id}`;
  const prompt = md.render(parts.prompt, env);
  let answerHtml: string;
  if (kind === 'numeric') {
    const unit = data.unit ? ` <span class="exercise-unit">(${escapeHtml(data.unit)})</span>` : '';
    answerHtml = `<div class="exercise-answer"><label for="${id}-input">Your answer${unit}</label>
<input id="${id}-input" class="exercise-input" type="text" inputmode="decimal" autocomplete="off" spellcheck="false">
<button type="button" class="exercise-check">Check</button></div>`;
  } else {
    const options = parts.options.map((o) => `<label class="exercise-option"><input type="radio" name="${id}-choice" value="${escapeHtml(o.key)}"> <span>${md.renderInline(o.text, env)}</span></label>`).join('\n');
    const verb = kind === 'predict' ? 'Check, then run it' : 'Check';
    answerHtml = `<fieldset class="exercise-options"><legend>${kind === 'predict' ? 'Your prediction' : 'Your answer'}</legend>
${options}</fieldset>
<div class="exercise-answer"><button type="button" class="exercise-check">${verb}</button></div>`;
  }
  // numbered, so that each exercise has its own name ("Exercise 3") for assistive technology
  const label = `${kind === 'predict' ? 'Predict, then check' : 'Exercise'} ${exercises.length}`;
  return `<section class="exercise exercise-${kind}" id="${id}" data-exercise="${jsonAttribute(data)}" aria-labelledby="${id}-label">
<p class="exercise-label" id="${id}-label">${label} <span class="exercise-status" aria-hidden="true"></span></p>
<div class="exercise-prompt">${prompt}</div>
${answerHtml}
<p class="exercise-feedback" role="status" aria-live="polite"></p>
<div class="exercise-hint" hidden><p class="exercise-part-label">Hint</p>${md.render(parts.hint, env)}</div>
${parts.solution ? `<div class="exercise-solution" hidden><p class="exercise-part-label">Why</p>${md.render(parts.solution, env)}</div>` : ''}
</section>\n`;
}

// ────────────────────────────────────────── callouts ───────────────────────────────────────────

const CALLOUT_LABEL: Record<string, string> = { note: 'Note', slide: 'The slide says', check: 'Checking the slide' };

function renderCallout(context: ContainerContext, md: MarkdownRenderer, env: MarkdownEnv): string {
  const { positional, named } = containerSettings(context);
  if (positional.length) throw new LessonSyntaxError(context.line, `"::: ${context.kind}" takes only title="…"`);
  for (const key of Object.keys(named)) if (key !== 'title') throw new LessonSyntaxError(context.line, `"::: ${context.kind}" takes only title="…", not ${key}`);
  const title = named.title ? `${CALLOUT_LABEL[context.kind]}: ${named.title}` : CALLOUT_LABEL[context.kind];
  const titleHtml = md.renderInline(title, env);
  // a note in the flow of the text (role="note"), not a page landmark: a lesson has many of them
  const id = `callout-${context.line}`;
  return `<div class="callout callout-${context.kind}" role="note" aria-labelledby="${id}"><p class="callout-title" id="${id}">${titleHtml}</p>
${md.render(context.body, env)}</div>\n`;
}
