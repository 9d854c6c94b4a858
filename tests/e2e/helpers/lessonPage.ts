/**
 * For the lesson pages: collects console errors (among them CSP violations), page errors and requests
 * that leave this origin, as lines for one `expect(problems).toEqual([])`.
 */
import type { Page } from '@playwright/test';

export function watchLessonPage(page: Page): string[] {
  const problems: string[] = [];
  page.on('console', (m) => { if (m.type() === 'error') problems.push(`console: ${m.text()}`); });
  page.on('pageerror', (e) => problems.push(`page error: ${e.message}`));
  page.on('request', (r) => {
    const url = new URL(r.url());
    if (url.protocol === 'data:' || url.protocol === 'blob:') return;
    if (url.hostname !== '127.0.0.1') problems.push(`request to another origin: ${r.url()}`);
  });
  return problems;
}
