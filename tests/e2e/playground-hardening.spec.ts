/**
 * Bad input never crashes or freezes the page: it gets a clear message where the user is looking and
 * the previous state stays. Broken links, absurd numbers, malformed chain files, huge chains, corrupted
 * storage; user text is never inserted as HTML; a Content-Security-Policy without unsafe-eval.
 */
import { test, expect } from '@playwright/test';
import { open, state } from './helpers/playground';
import { failOnErrorsAndForeignRequests } from './helpers/watchEach';

test.describe('hardening', () => {
  failOnErrorsAndForeignRequests();

  test('a broken link shows a message and a sensible default', async ({ page }) => {
    const s = await open(page, 'chain=no-such-chain&solver=ccd&t=1e308,0,0&it=banana&lambda=-1&tolerance=0');
    expect(s.chain).toBe('planar2');
    const alert = page.locator('.kp-messages');
    await expect(alert).toContainText('does not exist');
    await expect(page.getByTestId('status')).toHaveText('ready');
  });

  test('keys pressed while the first chain is still loading do nothing, and the page then works', async ({ page }) => {
    // (found by the fuzz: Sub-step's key before the first chain had arrived threw "reading 'subStep'")
    let release: () => void = () => {};
    const held = new Promise<void>((resolve) => { release = resolve; });
    await page.route('**/chains/*.json', async (route) => { await held; await route.continue(); });
    await page.goto('/index.html');
    await page.waitForFunction(() => typeof window.playground !== 'undefined');
    for (const key of ['.', 'ArrowRight', 'ArrowLeft', 'Home', 'End', 'r', '3', '.', ' ']) await page.keyboard.press(key);
    release();
    await page.evaluate(() => window.playground.ready);
    expect((await state(page)).chain).toBe('planar2');
    await page.keyboard.press('ArrowRight');
    await expect.poll(async () => (await state(page)).iteration).toBeGreaterThan(0);
  });

  test('absurd values in a link for a real chain are refused one by one', async ({ page }) => {
    const s = await open(page, 'chain=planar3&solver=dls&t=1e308,0,0&q=NaN,0,0&lambda=-1&tolerance=0&it=99999999');
    expect(s.chain).toBe('planar3');
    expect(s.solver).toBe('dls');
    expect(s.target.every((x) => Number.isFinite(x) && Math.abs(x) < 10)).toBe(true);
    expect(s.q.every(Number.isFinite)).toBe(true);
    const msgs = page.locator('.kp-messages');
    await expect(msgs).toContainText('λ');
    await expect(msgs).toContainText('Tolerance must be greater than');
    expect(s.iteration).toBe(0);
  });

  test('bad script input: NaN target, negative λ, zero tolerance, unknown chain, a 100,000-joint chain', async ({ page }) => {
    await open(page, 'chain=planar2&solver=ccd&mode=step');
    const before = await state(page);
    expect(await page.evaluate(() => window.playground.setTarget([NaN, 0, 0]))).toBe(false);
    expect((await state(page)).target).toEqual(before.target);
    await expect(page.locator('.kp-messages')).toContainText('finite');
    await page.evaluate(() => window.playground.load({ options: { lambda: -1, tolerance: 0 } }));
    await expect(page.locator('.kp-messages')).toContainText('greater than');
    // built in the page, timed in the page: the refusal must be quick, not a freeze
    const { s, ms } = await page.evaluate(async () => {
      const joints = Array.from({ length: 100000 }, (_, i) => ({ name: `j${i}`, parent: i ? `j${i - 1}` : null, type: 'revolute', origin: { xyz: [0.01, 0, 0], rpy: [0, 0, 0] }, axis: [0, 0, 1] }));
      const text = JSON.stringify({ format: 'kinematics-chain/1', name: 'huge', joints, effectors: [{ name: 'tip', parent: 'j99999', origin: { xyz: [0, 0, 0], rpy: [0, 0, 0] } }] });
      const t0 = performance.now();
      const st = await window.playground.load({ chainJson: text });
      return { s: st, ms: performance.now() - t0 };
    });
    expect(ms).toBeLessThan(8000); // generous: CI machines are shared
    expect(s.chain).toBe('planar2'); // the previous chain stays
    await expect(page.locator('.kp-messages')).toContainText('joints');
    await page.evaluate(() => window.playground.load({ chain: 'nope' }));
    expect((await state(page)).chain).toBe('planar2');
  });

  test('a malformed chain file gets the validator\'s message in the editor; the previous chain stays', async ({ page }) => {
    await open(page, 'chain=planar3');
    await page.locator('#panel-editor > summary').click();
    const input = page.locator('#panel-editor input[type="file"]');
    await input.setInputFiles({ name: 'broken.json', mimeType: 'application/json', buffer: Buffer.from('{"format": "kinematics-chain/1", "name": "x", "joints": [ {"name": "a",} ]}') });
    await expect(page.locator('.kp-editor-errors')).toContainText('comma');
    expect((await state(page)).chain).toBe('planar3');
    // a chain whose name is markup stays text
    const evil = JSON.stringify({ format: 'kinematics-chain/1', name: '<img src=x onerror=alert(1)>', joints: [{ name: '<b>j</b>', parent: null, type: 'revolute', origin: { xyz: [0, 0, 0], rpy: [0, 0, 0] }, axis: [0, 0, 1] }], effectors: [{ name: 'tip', parent: '<b>j</b>', origin: { xyz: [1, 0, 0], rpy: [0, 0, 0] } }] });
    await input.setInputFiles({ name: 'evil.json', mimeType: 'application/json', buffer: Buffer.from(evil) });
    await expect.poll(async () => (await state(page)).chain).toBe('imported:<img src=x onerror=alert(1)>');
    expect(await page.locator('img[src="x"]').count()).toBe(0);
    expect(await page.locator('b', { hasText: 'j' }).count()).toBe(0);
    // an edit with a bad axis: message, previous chain kept
    const axis = page.locator('#panel-editor').getByLabel('Axis');
    await expect(page.locator('#panel-editor').getByLabel('Name')).toHaveValue('<img src=x onerror=alert(1)>');
    await axis.fill('0, 0, 0');
    await page.locator('#panel-editor').getByRole('button', { name: 'Apply to joint' }).click();
    await expect(page.locator('.kp-editor-errors')).toContainText('axis');
    expect((await state(page)).chain).toBe('imported:<img src=x onerror=alert(1)>');
  });

  test('edited chains persist in localStorage; corrupted storage is reported once and reset', async ({ page }) => {
    await open(page, 'chain=planar2');
    await page.locator('#panel-editor > summary').click();
    await expect(page.locator('#panel-editor').getByLabel('Name')).toHaveValue('planar2');
    await page.locator('#panel-editor').getByLabel('Limits').fill('-0.5, 0.5');
    await page.locator('#panel-editor').getByRole('button', { name: 'Apply to joint' }).click();
    await expect.poll(async () => (await state(page)).chain).toBe('imported:planar2');
    const link = await page.evaluate(() => window.playground.link());
    // the link carries the edited chain (after "#": from about:blank, so that the page really reloads)
    expect(new URL(link).hash).toMatch(/^#cd=z/);
    await page.goto('about:blank');
    await page.goto(link);
    await page.evaluate(() => window.playground.ready);
    expect((await state(page)).chain).toBe('imported:planar2');
    await expect(page.getByRole('combobox', { name: 'Chain' }).locator('option', { hasText: 'planar2 (yours)' })).toHaveCount(1);
    // corrupt the storage: one message, then a clean slate
    await page.evaluate(() => localStorage.setItem('kinematics-playground/chains/v1', '{"version": 1, "chains": [ {oops'));
    await page.goto('/index.html');
    await page.evaluate(() => window.playground.ready);
    await expect(page.locator('.kp-messages')).toContainText('saved chains could not be read');
    expect(await page.evaluate(() => localStorage.getItem('kinematics-playground/chains/v1'))).toBeNull();
    await page.reload();
    await page.evaluate(() => window.playground.ready);
    await expect(page.locator('.kp-messages')).not.toContainText('saved chains');
  });

  test('a Content-Security-Policy without unsafe-eval, and no inline scripts', async ({ page }) => {
    await open(page);
    const csp = await page.locator('meta[http-equiv="Content-Security-Policy"]').getAttribute('content');
    expect(csp).toBeTruthy();
    expect(csp).not.toContain('unsafe-eval');
    expect(csp).toContain("script-src 'self'");
    const inline = await page.evaluate(() => Array.from(document.scripts).filter((s) => !s.src && s.textContent!.trim() !== '').length);
    expect(inline).toBe(0);
  });

  test('invalid parameter input shows its message under the field; the previous value stays', async ({ page }) => {
    await open(page, 'chain=planar3&solver=dls&mode=step');
    const lambda = page.getByLabel('Damping λ');
    // the message under this field (the layers' fields come before it in the panel)
    const lambdaError = page.locator('#panel-params .kp-param').filter({ has: lambda }).locator('.kp-field-error');
    await lambda.fill('-1');
    await lambda.press('Enter');
    await expect(lambdaError).toContainText('at least 0');
    await page.getByRole('button', { name: 'Step', exact: true }).click();
    expect((await state(page)).iteration).toBe(1);
    await lambda.fill('0.2');
    await lambda.press('Enter');
    await expect(lambdaError).toBeEmpty();
    const tol = page.getByLabel('Tolerance');
    await tol.fill('0');
    await tol.press('Enter');
    await expect(page.locator('#panel-params')).toContainText('greater than');
  });
});
