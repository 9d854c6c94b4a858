/**
 * Lesson Markdown → HTML (build time). Markdown-it with raw HTML off (a lesson's text is always
 * escaped), plus:
 *
 * - TeX: `$…$` inline and `$$…$$` display, rendered by KaTeX here (./math.ts);
 * - containers, one level deep, opened by a line `::: <kind> <settings>` and closed by a line `:::`:
 *     ::: widget <type> key=value …      a live widget (types and settings: ../widgetTypes.ts); its
 *                                        body, if any, is its caption (may use \live{name} numbers)
 *     ::: exercise numeric|choice|predict id=… answer="<computation> …" …   an exercise (./exercises.ts)
 *     ::: note [title="…"]               an aside
 *     ::: slide title="<slide title>"    what the lecture's slide says, quoted
 *     ::: check title="…"                "checking the slide": a condition, a convention or a correction
 * - headings get ids (for the table of contents and links).
 */
import MarkdownIt from 'markdown-it';
import type { StateBlock, StateInline, Env } from 'markdown-it';
import { renderTex } from './math';
import { parseAttributes } from '../attributes';

export interface Heading { level: number; id: string; text: string }

export interface ContainerContext {
  kind: string;
  settings: string;
  body: string;
  /** 1-based line of the container's first line in the lesson file */
  line: number;
}

/** What the lesson compiler does with containers and where it collects headings. */
export interface MarkdownEnv extends Env {
  headings: Heading[];
  /** file line of the Markdown's first line (front matter offset), for error messages */
  lineOffset: number;
  renderContainer(context: ContainerContext, md: MarkdownRenderer): string;
}

export interface MarkdownRenderer {
  /** renders a piece of Markdown (a container's body) with the same rules */
  render(src: string, env: MarkdownEnv): string;
  renderInline(src: string, env: MarkdownEnv): string;
}

export class LessonSyntaxError extends Error {
  constructor(readonly line: number, message: string) { super(message); }
}

function slugify(text: string): string {
  return text
    .normalize('NFKD')
    .replace(/[\u0300-\u036f]/g, '')
    .toLowerCase()
    .replace(/[^a-z0-9]+/g, '-')
    .replace(/^-+|-+$/g, '') || 'section';
}

export function createMarkdown(): MarkdownRenderer {
  const md = new MarkdownIt({ html: false, linkify: false, typographer: true });

  // ── $$ … $$ display math (its own lines) ──
  md.block.ruler.before('fence', 'math_block', (state: StateBlock, startLine: number, endLine: number, silent: boolean) => {
    const start = state.bMarks[startLine] + state.tShift[startLine];
    const max = state.eMarks[startLine];
    if (state.sCount[startLine] - state.blkIndent >= 4) return false;
    if (state.src.slice(start, start + 2) !== '$$') return false;
    let first = state.src.slice(start + 2, max);
    let last = '';
    let next = startLine;
    let found = false;
    if (first.trim().endsWith('$$')) {
      first = first.trim().slice(0, -2);
      found = true;
    } else {
      for (next = startLine + 1; next < endLine; next++) {
        const s = state.bMarks[next] + state.tShift[next];
        const e = state.eMarks[next];
        const line = state.src.slice(s, e);
        if (line.trim().endsWith('$$')) {
          last = line.trim().slice(0, -2);
          found = true;
          break;
        }
      }
    }
    if (!found) throw new LessonSyntaxError(startLine + 1 + (state.env as MarkdownEnv).lineOffset, 'a display formula opened by $$ is never closed by $$');
    if (silent) return true;
    const middle = next > startLine + 1 ? state.getLines(startLine + 1, next, state.tShift[startLine], true) : '';
    const token = state.push('math_block', 'div', 0);
    token.content = [first, middle, last].join('\n').trim();
    token.map = [startLine, next + 1];
    token.block = true;
    state.line = next + 1;
    return true;
  }, { alt: ['paragraph', 'reference', 'blockquote', 'list'] });

  // ── $ … $ inline math ──
  md.inline.ruler.after('escape', 'math_inline', (state: StateInline, silent: boolean) => {
    const src = state.src;
    const start = state.pos;
    if (src[start] !== '$') return false;
    const display = src[start + 1] === '$';
    const open = display ? 2 : 1;
    if (!display && (start + 1 >= state.posMax || /\s/.test(src[start + 1]))) return false;
    let end = start + open;
    for (;;) {
      end = src.indexOf(display ? '$$' : '$', end);
      if (end < 0) return false;
      if (src[end - 1] === '\\') { end++; continue; }
      if (!display && /\s/.test(src[end - 1])) { end++; continue; }
      break;
    }
    if (!display && /\d/.test(src[end + 1] ?? '')) return false; // "$5 and $6" is money, not math
    if (!silent) {
      const token = state.push('math_inline', 'span', 0);
      token.content = src.slice(start + open, end);
      token.meta = { display };
    }
    state.pos = end + open;
    return true;
  });

  // ── ::: containers ──
  md.block.ruler.before('fence', 'lesson_container', (state: StateBlock, startLine: number, endLine: number, silent: boolean) => {
    if (state.sCount[startLine] - state.blkIndent >= 4) return false;
    const start = state.bMarks[startLine] + state.tShift[startLine];
    const line = state.src.slice(start, state.eMarks[startLine]);
    const m = /^:::\s*([a-z][\w-]*)(.*)$/.exec(line);
    if (!m) return false;
    let next = startLine + 1;
    for (; next < endLine; next++) {
      const s = state.bMarks[next] + state.tShift[next];
      const text = state.src.slice(s, state.eMarks[next]);
      if (/^:::\s*$/.test(text)) break;
      if (/^:::\s*[a-z]/.test(text)) throw new LessonSyntaxError(next + 1 + (state.env as MarkdownEnv).lineOffset, `a "::: ${m[1]}" block (line ${startLine + 1 + (state.env as MarkdownEnv).lineOffset}) must be closed by ":::" before another one opens`);
    }
    if (next >= endLine) throw new LessonSyntaxError(startLine + 1 + (state.env as MarkdownEnv).lineOffset, `"::: ${m[1]}" is never closed: end it with a line ":::"`);
    if (silent) return true;
    const token = state.push('lesson_container', 'div', 0);
    token.info = m[1];
    token.meta = { settings: m[2].trim(), body: state.getLines(startLine + 1, next, state.blkIndent, false), line: startLine + 1 };
    token.map = [startLine, next + 1];
    token.block = true;
    state.line = next + 1;
    return true;
  }, { alt: ['paragraph', 'reference', 'blockquote', 'list'] });

  const renderer: MarkdownRenderer = {
    render: (src, env) => md.render(src, env),
    renderInline: (src, env) => md.renderInline(src, env),
  };

  md.renderer.rules.math_block = (tokens, i, _options, env) => {
    const t = tokens[i];
    return `<div class="math-display">${tex(t.content, true, env as MarkdownEnv, t.map ? t.map[0] + 1 : 0)}</div>\n`;
  };
  md.renderer.rules.math_inline = (tokens, i, _options, env) => tex(tokens[i].content, Boolean(tokens[i].meta?.display), env as MarkdownEnv, 0);
  md.renderer.rules.lesson_container = (tokens, i, _options, env) => {
    const t = tokens[i];
    const meta = t.meta as { settings: string; body: string; line: number };
    const lessonEnv = env as MarkdownEnv;
    const line = meta.line + lessonEnv.lineOffset;
    // the body's own lines count from the container's first line
    return lessonEnv.renderContainer({ kind: t.info, settings: meta.settings, body: meta.body, line }, {
      render: (src, e) => md.render(src, { ...e, lineOffset: line }),
      renderInline: (src, e) => md.renderInline(src, { ...e, lineOffset: line }),
    });
  };

  // headings: ids from their text, unique per page; collected for the table of contents
  md.renderer.rules.heading_open = (tokens, i, options, env, self) => {
    const t = tokens[i];
    const inline = tokens[i + 1];
    const text = inline.children?.filter((c) => c.type === 'text' || c.type === 'code_inline').map((c) => c.content).join('') ?? inline.content;
    let id = slugify(text);
    const headings = (env as MarkdownEnv).headings;
    const taken = new Set(headings.map((h) => h.id));
    for (let k = 2; taken.has(id); k++) id = `${slugify(text)}-${k}`;
    t.attrSet('id', id);
    headings.push({ level: Number(t.tag.slice(1)), id, text });
    return self.renderToken(tokens, i, options);
  };

  // links: external ones open normally but are marked (the site itself makes no request elsewhere)
  return renderer;
}

function tex(src: string, display: boolean, env: MarkdownEnv, line: number): string {
  try {
    return renderTex(src, display);
  } catch (error) {
    throw new LessonSyntaxError(line ? line + env.lineOffset : 0, `TeX error in "${src.slice(0, 80)}": ${(error as Error).message}`);
  }
}

/** Splits a container's settings into its positional words and key=value pairs, with the line for errors. */
export function containerSettings(context: ContainerContext) {
  try {
    return parseAttributes(context.settings);
  } catch (error) {
    throw new LessonSyntaxError(context.line, `"::: ${context.kind} ${context.settings}": ${(error as Error).message}`);
  }
}
