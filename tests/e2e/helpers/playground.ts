/**
 * Helpers for the playground's end-to-end tests: open a state, wait until it is drawn, collect
 * console errors and requests to other origins, read the state, and find screen points.
 */
import { expect, type Page, type TestInfo } from '@playwright/test';
import { mkdirSync } from 'node:fs';
import { join } from 'node:path';

export type Vec3 = [number, number, number];

export interface PlaygroundState {
  chain: string; solver: string; variant: 'lecture' | 'enhanced' | 'custom'; mode: string; iteration: number; subStep: number; error: number;
  status: string; playing: boolean; q: number[]; target: Vec3; targets: Vec3[];
  rpy: Vec3[] | null; obstacles: { center: Vec3; radius: number }[];
  race: { solver: string; variant: 'lecture' | 'enhanced' | 'custom'; iteration: number; error: number; status: string }[];
}

/** Records console errors, page errors and requests that leave the page's origin. */
export function watch(page: Page): { errors: string[]; foreign: string[] } {
  const errors: string[] = [];
  const foreign: string[] = [];
  page.on('console', (m) => { if (m.type() === 'error') errors.push(m.text()); });
  page.on('pageerror', (e) => errors.push(`pageerror: ${e.message}`));
  page.on('request', (r) => {
    const u = r.url();
    if (!u.startsWith(`http://127.0.0.1:${process.env.E2E_PORT ?? 4173}/`) && !u.startsWith('data:') && !u.startsWith('blob:')) foreign.push(u);
  });
  return { errors, foreign };
}

/** Opens index.html with a query string and waits for the first state to be shown. */
export async function open(page: Page, query = ''): Promise<PlaygroundState> {
  await page.goto(`/index.html${query ? `?${query}` : ''}`);
  await page.waitForFunction(() => typeof window.playground !== 'undefined');
  await page.evaluate(() => window.playground.ready);
  return state(page);
}

export function state(page: Page): Promise<PlaygroundState> {
  return page.evaluate(() => window.playground.state() as unknown as PlaygroundState);
}

export function screenOf(page: Page, p: Vec3): Promise<{ x: number; y: number }> {
  return page.evaluate((pp) => window.playground.screenOf(pp), p);
}

/** Waits two animation frames (the scene and the panels have caught up). */
export async function frames(page: Page, n = 2): Promise<void> {
  await page.evaluate((k) => new Promise<void>((resolve) => {
    let left = k;
    const tick = () => (--left <= 0 ? resolve() : requestAnimationFrame(tick));
    requestAnimationFrame(tick);
  }), n);
}

/** A screenshot of the scene element, saved under test-results/playground-screenshots when `name` is given. */
export async function sceneShot(page: Page, testInfo?: TestInfo, name?: string): Promise<Buffer> {
  await frames(page);
  const buf = await page.locator('#scene').screenshot();
  if (name && testInfo) await savedShot(page, testInfo, name, buf);
  return buf;
}

/** Where screenshots go (E2E_SHOTS moves them out of test-results, which other runs clear). */
export const SHOT_DIR = process.env.E2E_SHOTS ?? join(process.cwd(), 'test-results', 'playground-screenshots');

/** A full-page screenshot kept for people to look at. */
export async function savedShot(page: Page, _testInfo: TestInfo, name: string, buf?: Buffer): Promise<string> {
  mkdirSync(SHOT_DIR, { recursive: true });
  const path = join(SHOT_DIR, `${name}.png`);
  if (buf) {
    const { writeFileSync } = await import('node:fs');
    writeFileSync(path, buf);
  } else await page.screenshot({ path });
  return path;
}

export function expectClose(a: ArrayLike<number>, b: ArrayLike<number>, tol: number): void {
  expect(a.length).toBe(b.length);
  for (let i = 0; i < a.length; i++) expect(Math.abs(a[i] - b[i]), `component ${i}: ${a[i]} vs ${b[i]}`).toBeLessThanOrEqual(tol);
}
