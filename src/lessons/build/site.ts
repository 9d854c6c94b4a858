/**
 * All lessons → learn/<slug>.html and learn/index.html (build time, Node). Used by the Vite plugin
 * (../vitePlugin.ts) and by the tests.
 */
import { existsSync, mkdirSync, readFileSync, readdirSync, rmSync, writeFileSync } from 'node:fs';
import { join } from 'node:path';
import { compileLesson, type CompiledLesson } from './lesson';
import { chainLibrary } from './chains';
import { indexPage, lessonPage, teacherPage } from './page';

export const LESSONS_DIR = 'lessons';
export const OUTPUT_DIR = 'learn';
/** The teachers' page (a class plan with the playground), lessons/teacher.md → learn/teacher.html: not a numbered lesson. */
const TEACHER_FILE = 'teacher.md';

/** The lesson files, by name (lessons/*.md except README.md and the teachers' page). */
export function lessonFiles(root: string): string[] {
  const dir = join(root, LESSONS_DIR);
  if (!existsSync(dir)) return [];
  return readdirSync(dir).filter((f) => f.endsWith('.md') && f.toLowerCase() !== 'readme.md' && f !== TEACHER_FILE).sort();
}

/** The teachers' page, compiled like a lesson (same Markdown, callouts and checks), or null if there is none. */
export function compileTeacher(root: string): CompiledLesson | null {
  const path = join(root, LESSONS_DIR, TEACHER_FILE);
  if (!existsSync(path)) return null;
  return compileLesson(`${LESSONS_DIR}/${TEACHER_FILE}`, readFileSync(path, 'utf8'), chainLibrary(root));
}

/** Compiles every lesson, sorted by their front matter's order. Throws the first error, with file and line. */
export function compileAll(root: string): CompiledLesson[] {
  const chains = chainLibrary(root);
  const lessons = lessonFiles(root).map((f) => compileLesson(`${LESSONS_DIR}/${f}`, readFileSync(join(root, LESSONS_DIR, f), 'utf8'), chains));
  lessons.sort((a, b) => a.order - b.order);
  const slugs = new Set<string>();
  const orders = new Set<number>();
  for (const l of lessons) {
    if (slugs.has(l.slug)) throw new Error(`${l.file}: another lesson has the same name "${l.slug}"`);
    if (orders.has(l.order)) throw new Error(`${l.file}: another lesson has the same order ${l.order}`);
    slugs.add(l.slug);
    orders.add(l.order);
  }
  return lessons;
}

/** The pages, by file name in learn/ (the teachers' page, when given, as teacher.html, linked from the index). */
export function renderSite(lessons: CompiledLesson[], teacher: CompiledLesson | null = null): Map<string, string> {
  const pages = new Map<string, string>();
  pages.set('index.html', indexPage(lessons, teacher !== null));
  lessons.forEach((l, i) => pages.set(`${l.slug}.html`, lessonPage(l, i, lessons)));
  if (teacher) pages.set('teacher.html', teacherPage(teacher, lessons));
  return pages;
}

/** Writes learn/ (removing pages of lessons that no longer exist); returns the page paths by input name. */
export function writeSite(root: string, pages: Map<string, string>): Record<string, string> {
  const out = join(root, OUTPUT_DIR);
  mkdirSync(out, { recursive: true });
  for (const f of readdirSync(out)) if (f.endsWith('.html') && !pages.has(f)) rmSync(join(out, f));
  const inputs: Record<string, string> = {};
  for (const [name, html] of pages) {
    const path = join(out, name);
    if (!existsSync(path) || readFileSync(path, 'utf8') !== html) writeFileSync(path, html);
    inputs[`learn/${name.replace(/\.html$/, '')}`] = path;
  }
  return inputs;
}

/** A page shown in the dev server while a lesson has an error (the build itself fails instead). */
export function errorPage(error: unknown): string {
  const message = String((error as Error)?.message ?? error).replace(/[&<>]/g, (c) => ({ '&': '&amp;', '<': '&lt;', '>': '&gt;' })[c]!);
  return `<!doctype html><html lang="en"><head><meta charset="utf-8"><link rel="icon" href="data:,"><title>Lesson error</title></head>
<body style="font-family:system-ui,sans-serif;margin:2rem;max-width:60rem"><h1>A lesson has an error</h1><pre style="white-space:pre-wrap;background:#fee;padding:1rem;border:1px solid #c00">${message}</pre><p>Fix the lesson file and save: this page reloads.</p></body></html>`;
}
