/**
 * Screenshots at the three sizes that matter — a desktop or laptop (1280×800), a classroom projector in presenter
 * mode (1920×1080) and a phone with touch (390×844) — saved under test-results/playground-screenshots
 * for people to look at. Each asserts on the visible readouts first.
 */
import { test, expect } from '@playwright/test';
import { open, savedShot, frames, watch } from './helpers/playground';
import type { Page, TestInfo } from '@playwright/test';

const CASES = [
  // mid-sweep: damping (20° per joint update) keeps CCD from finishing in one sweep
  { name: 'ccd-substep', q: 'chain=planar3&solver=ccd&mode=step&damping=0.35&t=-1.6,1.7,0&it=1&sub=2', status: 'iterating' },
  { name: 'dls-step', q: 'chain=planar4&solver=dls&mode=step&it=2', status: 'iterating' },
  { name: 'fk-planar2', q: 'chain=planar2&mode=fk', status: 'fk' },
  { name: 'race', q: 'chain=planar4&race=ccd,jacobian-transpose,dls,fabrik&mode=step&it=3' },
  { name: 'humanoid', q: 'chain=humanoid&solver=dls&mode=ik' },
  { name: 'joint-gallery', q: 'chain=joint-gallery&mode=fk', status: 'fk' },
];

test.describe('screenshots', () => {
  test.setTimeout(240_000);
  test('desktop 1280×800', async ({ page }, info) => {
    const w = watch(page);
    await page.setViewportSize({ width: 1280, height: 800 });
    for (const c of CASES) {
      await open(page, c.q);
      await expect(page.getByTestId('status')).not.toBeEmpty();
      if (c.status) await expect(page.getByTestId('status')).toHaveText(c.status);
      // nothing sticks out sideways
      expect(await page.evaluate(() => document.documentElement.scrollWidth)).toBeLessThanOrEqual(1280);
      await frames(page, 3);
      await savedShot(page, info, `desktop-${c.name}`);
    }
    expect(w.errors).toEqual([]);
  });

  test('projector 1920×1080, presenter mode', async ({ page }, info) => {
    await page.setViewportSize({ width: 1920, height: 1080 });
    for (const c of CASES.slice(0, 5)) {
      await open(page, `${c.q}&theme=projector`);
      await expect(page.locator('html')).toHaveClass(/kp-presenter/);
      await frames(page, 3);
      await savedShot(page, info, `projector-${c.name}`);
    }
    await page.keyboard.press('?');
    await savedShot(page, info, 'projector-help');
  });
});

test.describe('phone screenshots', () => {
  test.setTimeout(240_000);
  test.use({ viewport: { width: 390, height: 844 }, hasTouch: true, isMobile: true, deviceScaleFactor: 2 });
  test('phone 390×844', async ({ page }, info) => {
    for (const c of CASES.slice(0, 5)) {
      await open(page, c.q);
      expect(await page.evaluate(() => document.documentElement.scrollWidth)).toBeLessThanOrEqual(390);
      await frames(page, 3);
      await savedShot(page, info, `phone-${c.name}`);
    }
    await page.evaluate(() => window.scrollTo(0, document.body.scrollHeight));
    await savedShot(page, info, 'phone-panels');
  });
});

/**
 * The solver panel (Variant box, layer checkboxes with their help, the numeric layers' fields) for
 * CCD, DLS with obstacles and FABRIK on the joint gallery: every control inside the panel, none on
 * top of another, no sideways scroll; a screenshot of the panel each.
 */
async function solverPanelShots(page: Page, info: TestInfo, size: string, width: number): Promise<void> {
  const cases = [
    { name: 'ccd', q: 'chain=planar3&solver=ccd&mode=step' },
    { name: 'dls-obstacles', q: 'chain=planar3&solver=dls&mode=step&variant=enhanced&obstacles=1&lineSearch=false' },
    { name: 'fabrik-gallery', q: 'chain=joint-gallery&solver=fabrik&mode=step' },
  ];
  for (const c of cases) {
    await open(page, c.q);
    const panel = page.locator('#panel-params');
    await panel.scrollIntoViewIfNeeded();
    await expect(panel.getByRole('combobox', { name: 'Variant', exact: true })).toBeVisible();
    expect(await page.evaluate(() => document.documentElement.scrollWidth)).toBeLessThanOrEqual(width);
    const box = (await panel.boundingBox())!;
    const boxes = await panel.locator('.kp-check, .kp-param-row, .kp-unit, select, .kp-help, .kp-field-error, .kp-note, .kp-solver-problem').evaluateAll((els) => els
      .filter((e) => (e as HTMLElement).offsetParent !== null)
      .map((e) => { const r = e.getBoundingClientRect(); return { x: r.x, y: r.y, w: r.width, h: r.height, scroll: e.scrollWidth - e.clientWidth, text: (e.textContent ?? '').slice(0, 40) }; }));
    expect(boxes.length).toBeGreaterThan(5);
    for (const b of boxes) {
      expect(b.x, `${b.text}: inside the panel (left)`).toBeGreaterThanOrEqual(box.x - 0.5);
      expect(b.x + b.w, `${b.text}: inside the panel (right)`).toBeLessThanOrEqual(box.x + box.width + 0.5);
      expect(b.scroll, `${b.text}: no text cut off sideways`).toBeLessThanOrEqual(1);
    }
    // the checkboxes' rows do not overlap each other
    const checks = await panel.locator('.kp-check').evaluateAll((els) => els.map((e) => { const r = e.getBoundingClientRect(); return { top: r.top, bottom: r.bottom }; }));
    for (let i = 1; i < checks.length; i++) expect(checks[i].top, 'each layer below the one before').toBeGreaterThanOrEqual(checks[i - 1].bottom - 0.5);
    await frames(page, 2);
    if (size === 'desktop') {
      // the panel as it is seen (the side column scrolls), then all of it (a tall window: same width, same wrapping)
      await savedShot(page, info, `solver-panel-${size}-${c.name}-page`);
      const vp = page.viewportSize()!;
      await page.setViewportSize({ width: vp.width, height: 2600 });
      await frames(page, 2);
      await savedShot(page, info, `solver-panel-${size}-${c.name}`, await panel.screenshot());
      await page.setViewportSize(vp);
    } else await savedShot(page, info, `solver-panel-${size}-${c.name}`, await panel.screenshot());
  }
}

test.describe('solver panel', () => {
  test.setTimeout(180_000);
  test('desktop 1280×800: Variant box and layer checkboxes', async ({ page }, info) => {
    await page.setViewportSize({ width: 1280, height: 800 });
    await solverPanelShots(page, info, 'desktop', 1280);
  });
  test.describe('phone', () => {
    test.use({ viewport: { width: 390, height: 844 }, hasTouch: true, isMobile: true, deviceScaleFactor: 2 });
    test('phone 390×844: Variant box and layer checkboxes', async ({ page }, info) => {
      await solverPanelShots(page, info, 'phone', 390);
    });
  });
});
