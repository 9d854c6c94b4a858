/**
 * The second edition's widgets in the built site (issue 16): the code labs (a correct answer passes,
 * `return 0` fails, a loop that never ends is stopped within the time limit while the page stays
 * responsive, the code survives a reload and "Reset to template" brings the template back; the student's
 * code runs in a blob worker under the page's CSP, which has no 'unsafe-eval'), the error landscape,
 * the null space, the joint speeds and the law-of-cosines triangle (each draws, answers input, and
 * logs no error), and the teachers' page with its permalinks.
 */
import { test, expect, type Page, type Locator } from '@playwright/test';
import { watchLessonPage as watch } from './helpers/lessonPage';


async function widget(page: Page, id: string): Promise<Locator> {
  const w = page.locator(`#${id}`);
  await w.scrollIntoViewIfNeeded();
  await expect(w, `${id} mounts`).toHaveAttribute('data-ready', 'true', { timeout: 30_000 });
  return w;
}

const state = async (w: Locator) => Object.fromEntries(((await w.getAttribute('data-state')) ?? '').split(';').map((kv) => kv.split('=') as [string, string]));

const CCD_ANGLE = `function ccdAngle(pivot, effector, target) {
  const r = [effector[0] - pivot[0], effector[1] - pivot[1]];
  const d = [target[0] - pivot[0], target[1] - pivot[1]];
  return Math.atan2(r[0] * d[1] - r[1] * d[0], r[0] * d[0] + r[1] * d[1]);
}`;

const TRANSPOSE_STEP = `function transposeStep(J, e) {
  const m = J.length, n = J[0].length;
  const g = new Array(n).fill(0);
  for (let v = 0; v < n; v++) for (let i = 0; i < m; i++) g[v] += J[i][v] * e[i];
  const jg = J.map((row) => row.reduce((s, x, v) => s + x * g[v], 0));
  let num = 0, den = 0;
  for (let i = 0; i < m; i++) { num += e[i] * jg[i]; den += jg[i] * jg[i]; }
  const alpha = den > 0 ? num / den : 0;
  return g.map((x) => alpha * x);
}`;

test.describe('the code labs', () => {
  test('lesson 6, ccdAngle: the template fails, a correct rule passes, a loop is stopped, the page stays responsive, the code survives a reload', async ({ page }) => {
    test.setTimeout(120_000);
    const problems = watch(page);
    await page.goto('/learn/cyclic-coordinate-descent.html');
    await expect(page.locator('meta[http-equiv="Content-Security-Policy"]')).toHaveAttribute('content', /worker-src 'self' blob:/);
    await expect(page.locator('meta[http-equiv="Content-Security-Policy"]')).not.toHaveAttribute('content', /unsafe-eval/);
    const lab = await widget(page, 'ccd-lab');
    await expect(lab).toHaveAttribute('data-widget', 'code-lab');
    const code = lab.getByRole('textbox', { name: 'Code' });
    const run = lab.getByRole('button', { name: 'Run' });
    const result = lab.getByTestId('lab-result');
    await expect(code).toHaveValue(/^\/\/ One joint of the lecture's CCD[\s\S]*function ccdAngle\(pivot, effector, target\) \{/);

    // the template as it is: failed, naming the first target and the difference
    await run.click();
    await expect(result).toHaveAttribute('data-result', 'failed', { timeout: 20_000 });
    await expect(result).toContainText(/^Failed on target 1 of 6, t = \(1\.2, 1\.5\).*joint j3.*turns 0 rad where the core's lecture CCD turns 2\.0608 rad/);
    await expect(lab.locator('.lab-view svg')).toBeVisible();

    // a correct rule: passed, every target
    await code.fill(CCD_ANGLE);
    await run.click();
    await expect(result).toHaveAttribute('data-result', 'passed', { timeout: 20_000 });
    await expect(result).toContainText(/^Passed: on all 6 targets/);
    await expect(lab.locator('.lab-table tbody tr.good')).toHaveCount(6);

    // return 0: failed
    await code.fill('function ccdAngle(pivot, effector, target) {\n  return 0;\n}');
    await run.click();
    await expect(result).toHaveAttribute('data-result', 'failed', { timeout: 20_000 });

    // a loop that never ends: stopped after the time limit, while the page answers
    const stepper = await widget(page, 'ccd-3');
    await lab.scrollIntoViewIfNeeded();
    await code.fill('function ccdAngle(pivot, effector, target) {\n  while (true) {}\n}');
    // when the lab gives up and when another widget answered a click, by the page's own clock
    await page.evaluate(() => {
      const times: Record<string, number> = {};
      (window as unknown as { __times: Record<string, number> }).__times = times;
      const result = document.querySelector('#ccd-lab [data-testid="lab-result"]') as HTMLElement;
      new MutationObserver(() => { if (result.dataset.result === 'failed' && !times.failed) times.failed = performance.now(); }).observe(result, { attributes: true });
      const other = document.getElementById('ccd-3')!;
      new MutationObserver(() => { if (!times.answered) times.answered = performance.now(); }).observe(other, { attributes: true, attributeFilter: ['data-state'] });
    });
    const started = Date.now();
    await run.click();
    await expect(result).toHaveAttribute('data-result', 'running');
    // the page stays responsive: another widget still answers while the student's loop runs
    await stepper.getByRole('button', { name: /^step one sweep/i }).click();
    await expect(result).toHaveAttribute('data-result', 'failed', { timeout: 10_000 });
    await expect(result).toContainText(/did not return within 1 s .*, so it was stopped\. Is there a loop that never ends\?/);
    const times = await page.evaluate(() => (window as unknown as { __times: Record<string, number> }).__times);
    expect(times.answered, 'the other widget answered').toBeGreaterThan(0);
    expect(times.answered, 'before the loop was stopped').toBeLessThan(times.failed);
    const took = Date.now() - started;
    expect(took, 'stopped within about the time limit').toBeLessThan(6_000);
    expect(took).toBeGreaterThanOrEqual(1_000);

    // a throw, and a syntax error, with the student's line numbers
    await code.fill('function ccdAngle(pivot, effector, target) {\n  const x = 1;\n  return effector.nothing.here;\n}');
    await run.click();
    await expect(result).toContainText(/ccdAngle threw TypeError: .* \(line 3 of your code\)/, { timeout: 20_000 });
    await code.fill('function ccdAngle(pivot, effector, target) {\n  return (;\n}');
    await run.click();
    await expect(result).toContainText(/your code could not be read: SyntaxError.*\(line 2 of your code\)/, { timeout: 20_000 });
    await code.fill('function ccdTurn(pivot, effector, target) { return 0; }');
    await run.click();
    await expect(result).toContainText(/must declare function ccdAngle.*there is no ccdAngle in it/, { timeout: 20_000 });
    // the worker cannot reach the page
    await code.fill('function ccdAngle(pivot, effector, target) { return document.title.length; }');
    await run.click();
    await expect(result).toContainText(/ReferenceError: document is not defined/, { timeout: 20_000 });

    // what was typed survives a reload; Reset to template brings the template back
    await code.fill(CCD_ANGLE);
    await page.reload();
    const again = await widget(page, 'ccd-lab');
    await expect(again.getByRole('textbox', { name: 'Code' })).toHaveValue(CCD_ANGLE);
    await again.getByRole('button', { name: 'Reset to template' }).click();
    await expect(again.getByRole('textbox', { name: 'Code' })).toHaveValue(/\/\/ your code: the signed angle from r to d\n  return 0;/);
    await page.reload();
    await expect((await widget(page, 'ccd-lab')).getByRole('textbox', { name: 'Code' })).toHaveValue(/return 0;/);
    // no CSP violation, no error: the student's code ran without eval
    expect(problems).toEqual([]);
  });

  test('lesson 8, transposeStep: a correct step passes, zeros fail, a missing guard fails at the saddle, a loop is stopped', async ({ page }) => {
    test.setTimeout(120_000);
    const problems = watch(page);
    await page.goto('/learn/inverting-the-jacobian.html');
    const lab = await widget(page, 'transpose-lab');
    const code = lab.getByRole('textbox', { name: 'Code' });
    const run = lab.getByRole('button', { name: 'Run' });
    const result = lab.getByTestId('lab-result');
    await expect(code).toHaveValue(/function transposeStep\(J, e\) \{/);
    await run.click();
    await expect(result).toHaveAttribute('data-result', 'failed', { timeout: 20_000 });
    await expect(result).toContainText(/^Failed on target 1 of 5 .*all zeros/);
    await code.fill(TRANSPOSE_STEP);
    await run.click();
    await expect(result).toHaveAttribute('data-result', 'passed', { timeout: 20_000 });
    await expect(result).toContainText(/^Passed: on all 5 targets/);
    await code.fill(TRANSPOSE_STEP.replace('den > 0 ? num / den : 0', 'num / den'));
    await run.click();
    await expect(result).toContainText(/^Failed on target 5 of 5 .*NaN.*JJᵀe is zero/, { timeout: 20_000 });
    await code.fill('function transposeStep(J, e) { for (;;) {} }');
    await run.click();
    await expect(result).toContainText(/did not return within 1 s/, { timeout: 10_000 });
    expect(problems).toEqual([]);
  });
});

test.describe('the new widgets draw, answer input, and log no error', () => {
  test('error landscape: the map and its critical points; dragging the target redraws the map; the paths step; on the saddle nothing moves', async ({ page }) => {
    test.setTimeout(90_000);
    const problems = watch(page);
    await page.goto('/learn/inverting-the-jacobian.html');
    const w = await widget(page, 'landscape');
    const image = w.locator('svg image').first();
    await expect(image).toHaveAttribute('href', /^data:image\/png;base64,/);
    const first = await image.getAttribute('href');
    let s = await state(w);
    expect(s.minima).toBe('2');
    expect(s.saddles).toBe('3');
    expect(Number(s.dls)).toBeLessThan(1e-3); // DLS has reached the minimum after 20 iterations
    expect(await w.locator('polyline').count()).toBeGreaterThanOrEqual(3);
    // drag the target with the keyboard: the landscape is recomputed
    const target = w.getByRole('button', { name: /^Target at/ });
    await target.focus();
    await target.press('ArrowLeft');
    await target.press('ArrowLeft');
    await expect.poll(async () => (await state(w)).t).toBe('1.400,0.500');
    expect(await image.getAttribute('href')).not.toBe(first);
    // a real pointer drag of the target, too
    const box = (await target.boundingBox())!;
    await page.mouse.move(box.x + box.width / 2, box.y + box.height / 2);
    await page.mouse.down();
    await page.mouse.move(box.x + box.width / 2 - 30, box.y + box.height / 2 - 20, { steps: 4 });
    await page.mouse.up();
    await expect.poll(async () => (await state(w)).t).not.toBe('1.400,0.500');
    // step back to 0 iterations: every path is back at the start
    const slider = w.getByLabel('Iterations shown');
    await slider.focus();
    await slider.press('Home');
    await expect.poll(async () => (await state(w)).shown).toBe('0');
    s = await state(w);
    expect(s.ccd).toBe(s.transpose);
    await w.getByRole('button', { name: 'Step', exact: true }).click();
    await expect.poll(async () => (await state(w)).shown).toBe('1');
    // on the saddle the three errors stay the start's
    await w.getByRole('button', { name: 'Start on the saddle' }).click();
    await slider.focus();
    await slider.press('End');
    await expect.poll(async () => (await state(w)).shown).toBe('20');
    s = await state(w);
    expect(s.start.split(',')[1]).toBe('0.000');
    expect(s.ccd).toBe(s.transpose);
    expect(s.ccd).toBe(s.dls);
    expect(problems).toEqual([]);
  });

  test('null space: the slider moves the joints and the tip stays; the secondary goal lowers H with the tip pinned', async ({ page }) => {
    test.setTimeout(60_000);
    const problems = watch(page);
    await page.goto('/learn/inverting-the-jacobian.html');
    const w = await widget(page, 'null-space');
    const before = await state(w);
    const slider = w.getByLabel('Move along N z');
    await slider.focus();
    for (let i = 0; i < 20; i++) await slider.press('ArrowRight');
    await expect.poll(async () => (await state(w)).q).not.toBe(before.q);
    let s = await state(w);
    expect(Number(s.drift)).toBeLessThan(1e-9);
    await w.getByLabel('z pushes joint').selectOption('2');
    await expect.poll(async () => (await state(w)).z).toBe('2');
    await slider.focus();
    for (let i = 0; i < 20; i++) await slider.press('ArrowLeft');
    await expect.poll(async () => Number((await state(w)).drift)).toBeLessThan(1e-9);
    await w.getByRole('button', { name: 'Reset' }).click();
    await expect.poll(async () => (await state(w)).q).toBe(before.q);
    const H0 = Number((await state(w)).H);
    await w.getByRole('button', { name: /^Secondary goal/ }).click();
    await expect(w.locator('.widget-note').last()).toContainText(/The secondary goal moved the joints from H = 1\.710 to H = 0\.536/, { timeout: 20_000 });
    s = await state(w);
    expect(Number(s.H)).toBeLessThan(H0);
    expect(Number(s.drift)).toBeLessThan(1e-6);
    expect(problems).toEqual([]);
  });

  test('joint speeds: ṗ = Jθ̇ follows the sliders; Move leaves a trail', async ({ page }) => {
    const problems = watch(page);
    await page.goto('/learn/the-jacobian.html');
    const w = await widget(page, 'joint-speeds');
    const s0 = await state(w);
    const speed2 = w.getByLabel('θ̇2 (rad/s)');
    await speed2.focus();
    for (let i = 0; i < 10; i++) await speed2.press('ArrowRight');
    await expect.poll(async () => (await state(w)).pdot).not.toBe(s0.pdot);
    expect((await state(w)).qdot).toBe('1.00,0.50,0.00');
    await w.getByRole('button', { name: /^Move for/ }).click();
    await expect.poll(async () => Number((await state(w)).trail), { timeout: 10_000 }).toBe(51);
    expect(problems).toEqual([]);
  });

  test('the law-of-cosines triangle: |θ2| = π − γ and β follow the sliders', async ({ page }) => {
    const problems = watch(page);
    await page.goto('/learn/inverse-kinematics-analytic.html');
    const w = await widget(page, 'cosine-triangle');
    const s0 = await state(w);
    expect(Number(s0.check)).toBeLessThan(1e-9);
    const theta2 = w.getByLabel('θ2');
    await theta2.focus();
    await theta2.press('Home'); // −180°: folded the other way
    for (let i = 0; i < 60; i++) await theta2.press('ArrowRight'); // −120°
    await expect.poll(async () => (await state(w)).t2).toBe((-120 * Math.PI / 180).toFixed(3));
    const s = await state(w);
    expect(Number(s.check)).toBeLessThan(1e-9);
    expect(Number(s.beta)).toBeLessThan(0); // bent clockwise: β changes sign
    await expect(w.locator('.readouts')).toContainText('bent clockwise (θ₂ < 0)');
    expect(problems).toEqual([]);
  });
});

test.describe('the teachers’ page', () => {
  test('is linked from the index, loads cleanly, and its permalinks set up the playground in presenter mode', async ({ page }) => {
    test.setTimeout(120_000);
    const problems = watch(page);
    await page.goto('/learn/index.html');
    await page.getByRole('link', { name: /For teachers/ }).click();
    await expect(page).toHaveURL(/\/learn\/teacher\.html$/);
    await expect(page.locator('h1')).toHaveText('Teaching the lecture with the playground');
    const links = await page.locator('article a[href^="../index.html?"]').evaluateAll((as) => as.map((a) => (a as HTMLAnchorElement).getAttribute('href')!));
    expect(links.length).toBeGreaterThanOrEqual(20);
    // three of them, opened as a teacher would: the chain, solver, mode and presenter mode they ask for
    for (const href of [links[0], links.find((h) => /race=/.test(h))!, links.find((h) => /solver=analytic.*elbow=-1/.test(h))!]) {
      const url = new URL(href, page.url());
      await page.goto(url.href);
      const shown = await page.evaluate(async () => {
        const pg = (window as unknown as { playground: { ready: Promise<unknown>; state(): { chain: string; solver: string; mode: string; race: { solver: string }[] } } }).playground;
        await pg.ready;
        return { ...pg.state(), presenter: document.documentElement.classList.contains('kp-presenter') };
      });
      const p = url.searchParams;
      expect(shown.chain, href).toBe(p.get('chain'));
      if (p.get('solver')) expect(shown.solver, href).toBe(p.get('solver'));
      if (p.get('mode')) expect(shown.mode, href).toBe(p.get('mode'));
      if (p.get('race')) expect(shown.race.map((r) => r.solver).length, href).toBe(p.get('race')!.split(',').length);
      expect(shown.presenter, href).toBe(true);
      await expect(page.locator('.kp-messages .kp-message-text')).toHaveCount(0);
    }
    expect(problems).toEqual([]);
  });
});
