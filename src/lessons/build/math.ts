/**
 * TeX → HTML at build time with KaTeX (no KaTeX in the browser for static text).
 *
 * Live numbers: `\live{name}` inside a formula marks a number that a widget fills in at run time
 * (the widget around the formula knows `name`, e.g. `\live{px2}` in the two-link widget). It becomes
 * an element with `data-live="name"` in both KaTeX's visible HTML and its MathML (read by screen
 * readers), so the runtime can update both by setting their text. Names are letters and digits.
 */
import katex from 'katex';

/** Macros available in every lesson formula. */
const LESSON_MACROS: Record<string, string> = {
  // a live number, filled in by the enclosing widget (see above)
  // braced, so that KaTeX's spacing around it stays outside the element the runtime rewrites
  '\\live': '{\\htmlData{live=#1}{\\text{@#1@}}}',
  '\\R': '\\mathbb{R}',
  '\\T': '^{\\mathsf T}',
};

export function renderTex(tex: string, displayMode: boolean): string {
  const html = katex.renderToString(tex, {
    displayMode,
    throwOnError: true,
    output: 'htmlAndMathml',
    // \htmlData is only used by our \live macro; nothing else from the HTML extension is trusted
    trust: (context) => context.command === '\\htmlData',
    strict: (code: string) => (code === 'htmlExtension' ? 'ignore' : 'error'),
    macros: { ...LESSON_MACROS },
  });
  return html
    .replace(/<mtext>@([A-Za-z][A-Za-z0-9]*)@<\/mtext>/g, '<mtext data-live="$1">…</mtext>')
    .replace(/@([A-Za-z][A-Za-z0-9]*)@/g, '…');
}

/** Names used with \live in a piece of TeX (for the build's checks). */
export function liveNames(tex: string): string[] {
  return [...tex.matchAll(/\\live\{([^}]*)\}/g)].map((m) => m[1]);
}
