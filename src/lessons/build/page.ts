/**
 * The HTML around a lesson (and the lessons' index page). Static, generated at build time; the only
 * script is the lesson runtime, loaded as a module from this origin (no inline script: the CSP
 * below forbids it, and forbids eval).
 */
import type { CompiledLesson } from './lesson';
import { escapeHtml, jsonAttribute } from './html';

/**
 * default-src 'self': nothing from another origin. style-src allows inline style attributes because
 * KaTeX's HTML positions glyphs with them; scripts are only 'self' (no inline script, no eval).
 */
export const CONTENT_SECURITY_POLICY = [
  "default-src 'self'",
  "script-src 'self'",
  "style-src 'self' 'unsafe-inline'",
  "img-src 'self' data: blob:",
  "font-src 'self' data:",
  "connect-src 'self'",
  "worker-src 'self' blob:",
  "object-src 'none'",
  "base-uri 'self'",
  "form-action 'none'",
].join('; ');

const RUNTIME_ENTRY = '/src/lessons/runtime/main.ts';
const SITE_TITLE = 'Kinematics lessons';
const LECTURE_CREDIT = 'After the lecture “Physics based animation, Lecture 02 – Kinematics” (G. Leplâtre, Edinburgh Napier University, 2016/17) and its reading list.';

function head(title: string, description: string): string {
  return `<!doctype html>
<html lang="en">
<head>
<meta charset="utf-8">
<meta name="viewport" content="width=device-width, initial-scale=1">
<meta http-equiv="Content-Security-Policy" content="${CONTENT_SECURITY_POLICY}">
<meta name="referrer" content="no-referrer">
<link rel="icon" href="data:,">
<title>${escapeHtml(title)}</title>
<meta name="description" content="${escapeHtml(description)}">
<script type="module" src="${RUNTIME_ENTRY}"></script>
</head>`;
}

function siteHeader(current: 'index' | 'lesson'): string {
  return `<a class="skip-link" href="#content">Skip to the content</a>
<header class="site-header">
<nav class="site-nav" aria-label="Site">
<a class="site-title" href="./index.html"${current === 'index' ? ' aria-current="page"' : ''}>${SITE_TITLE}</a>
<a href="../index.html">Playground</a>
</nav>
<div class="site-tools">
<button type="button" class="present-toggle" aria-pressed="false" title="Larger text for a projector">Presentation mode</button>
</div>
</header>`;
}

function siteFooter(): string {
  return `<footer class="site-footer">
<div class="progress-tools">
<p>Your answers are saved in this browser only. <button type="button" class="reset-progress">Reset progress</button></p>
<p class="storage-status" role="status" aria-live="polite"></p>
</div>
<p class="credit">${escapeHtml(LECTURE_CREDIT)}</p>
</footer>`;
}

export function lessonPage(lesson: CompiledLesson, index: number, all: CompiledLesson[]): string {
  const prev = all[index - 1];
  const next = all[index + 1];
  const pager = `<nav class="pager" aria-label="Previous and next lesson">
${prev ? `<a class="pager-prev" rel="prev" href="./${prev.slug}.html"><span class="pager-dir">Previous</span> <span class="pager-title">${index}. ${escapeHtml(prev.title)}</span></a>` : `<a class="pager-prev" href="./index.html"><span class="pager-dir">All lessons</span> <span class="pager-title">Index</span></a>`}
${next ? `<a class="pager-next" rel="next" href="./${next.slug}.html"><span class="pager-dir">Next</span> <span class="pager-title">${index + 2}. ${escapeHtml(next.title)}</span></a>` : `<a class="pager-next" href="./index.html"><span class="pager-dir">Done</span> <span class="pager-title">Back to the index</span></a>`}
</nav>`;
  const progress = lesson.exercises.length ? `<p class="lesson-progress" data-progress-for="${escapeHtml(lesson.slug)}" data-exercises="${jsonAttribute(lesson.exercises.map((e) => e.id))}"></p>` : '';
  return articlePage(lesson, {
    documentTitle: `${index + 1}. ${lesson.title} · ${SITE_TITLE}`,
    bodyClass: 'lesson-page',
    dataLesson: lesson.slug,
    number: `Lesson ${index + 1} of ${all.length}`,
    afterSummary: `${progress}\n`,
    pager,
  });
}

/** The teachers' page: the class plan, in the lessons' layout, linked from the index (not numbered). */
export function teacherPage(page: CompiledLesson, all: CompiledLesson[]): string {
  const first = all[0];
  return articlePage(page, {
    documentTitle: `${page.title} · ${SITE_TITLE}`,
    bodyClass: 'lesson-page teacher-page',
    dataLesson: 'teacher',
    number: 'For teachers',
    afterSummary: '',
    pager: `<nav class="pager" aria-label="The lessons">
<a class="pager-prev" href="./index.html"><span class="pager-dir">All lessons</span> <span class="pager-title">Index</span></a>
${first ? `<a class="pager-next" href="./${first.slug}.html"><span class="pager-dir">Start</span> <span class="pager-title">1. ${escapeHtml(first.title)}</span></a>` : ''}
</nav>`,
  });
}

/** What a lesson page and the teachers' page put around the same layout (table of contents, article, pager). */
interface ArticleFrame {
  /** the document's <title> */
  documentTitle: string;
  bodyClass: string;
  /** the body's data-lesson (the lesson's slug, or "teacher") */
  dataLesson: string;
  /** the line above the title, e.g. "Lesson 2 of 9" */
  number: string;
  /** lines between the summary and the end of the header, each ending in a newline ('': none) */
  afterSummary: string;
  /** the pager's <nav> below the article */
  pager: string;
}

/** A compiled page in the lessons' layout: site header, "On this page" contents of its h2s, the article, the pager, the footer. */
function articlePage(page: CompiledLesson, frame: ArticleFrame): string {
  const toc = page.headings.filter((h) => h.level === 2)
    .map((h) => `<li><a href="#${escapeHtml(h.id)}">${escapeHtml(h.text)}</a></li>`).join('\n');
  return `${head(frame.documentTitle, page.summary)}
<body class="${frame.bodyClass}" data-lesson="${escapeHtml(frame.dataLesson)}" data-exercises="${jsonAttribute(page.exercises.map((e) => e.id))}">
${siteHeader('lesson')}
<div class="layout">
<nav class="toc" aria-label="On this page">
<details class="toc-details" open><summary>On this page</summary>
<ol>
${toc}
</ol>
</details>
</nav>
<main id="content" class="lesson-main">
<article class="lesson">
<header class="lesson-header">
<p class="lesson-number">${frame.number}</p>
<h1>${escapeHtml(page.title)}</h1>
<p class="lesson-summary">${escapeHtml(page.summary)}</p>
${frame.afterSummary}</header>
${page.html}
</article>
${frame.pager}
</main>
</div>
${siteFooter()}
</body>
</html>
`;
}

export function indexPage(all: CompiledLesson[], teacher = false): string {
  const items = all.map((lesson, i) => `<li class="lesson-card">
<h2><a href="./${lesson.slug}.html"><span class="lesson-card-number">${i + 1}.</span> ${escapeHtml(lesson.title)}</a></h2>
<p>${escapeHtml(lesson.summary)}</p>
${lesson.slides ? `<p class="lesson-card-slides">Slides: ${escapeHtml(lesson.slides)}</p>` : ''}
<p class="lesson-card-meta">${lesson.widgets.length} live widget${lesson.widgets.length === 1 ? '' : 's'}, ${lesson.exercises.length} exercise${lesson.exercises.length === 1 ? '' : 's'}${lesson.exercises.length ? ` · <span class="lesson-progress" data-progress-for="${escapeHtml(lesson.slug)}" data-exercises="${jsonAttribute(lesson.exercises.map((e) => e.id))}"></span>` : ''}</p>
</li>`).join('\n');
  return `${head(SITE_TITLE, 'Lessons that walk through the kinematics lecture with live widgets: kinematic equations, hierarchies, degrees of freedom, forward and inverse kinematics.')}
<body class="index-page">
${siteHeader('index')}
<main id="content" class="index-main">
<h1>${SITE_TITLE}</h1>
<p class="index-intro">These lessons follow the lecture “Kinematics” slide by slide, in its order. Every formula is checked against the project’s kinematics core, and every figure is live: drag it, step it, break it. Where a slide compresses a formula so that it only holds under a condition, or gets it wrong, the lesson says so and shows the general form. Start at lesson 1, or jump to any lesson.</p>
${teacher ? '<p class="index-teacher"><a href="./teacher.html">For teachers: a 50-minute class through the lecture with the playground</a>, one link per slide, with tips, what each widget shows and the mistakes students make.</p>' : ''}
<ol class="lesson-list">
${items}
</ol>
</main>
${siteFooter()}
</body>
</html>
`;
}
