/**
 * Bring your own robot (issue 14, the playground): a URDF imported through the chain editor's
 * Import file… and by dropping it on the page, opened by a `?urdf=` link, bad URDFs reported with
 * their element and line while the chain shown stays, a gripper's second finger removed before the
 * robot is applied, and the robot kept by the permalink and by a reload. The targets are the core's
 * own forward kinematics of the converted robot at a chosen pose, so each is reachable; CCD (and
 * every other solver) must bring the effector there. The XML parser comes in its own chunk, requested
 * only when a URDF is imported.
 */
import { test, expect, type Page } from '@playwright/test';
import AxeBuilder from '@axe-core/playwright';
import { mkdirSync, readFileSync } from 'node:fs';
import { join } from 'node:path';
import { convertUrdf } from '../../src/core/chain/urdf';
import { Skeleton } from '../../src/core/chain/skeleton';
import type { ChainDescription } from '../../src/core/chain/types';
import { open, state, type PlaygroundState, type Vec3 } from './helpers/playground';
import { failOnErrorsAndForeignRequests } from './helpers/watchEach';

const SHOTS = '/tmp/shots-urdf';
const UR5 = readFileSync(join(process.cwd(), 'public', 'urdf', 'ur5.urdf'), 'utf8');

/**
 * A small arm with a two-finger gripper: shoulder (z), elbow and wrist (y), two prismatic fingers,
 * the right one mimicking the left (imported as fixed), and a mesh the page does not load. Its leaf
 * links are the two fingers: two effectors.
 */
const GRIPPER = `<?xml version="1.0"?>
<robot name="gripper_arm">
  <link name="base"/>
  <link name="upper">
    <visual><geometry><mesh filename="package://gripper_arm/meshes/upper.stl"/></geometry></visual>
  </link>
  <link name="fore"/>
  <link name="palm"/>
  <link name="finger_left"/>
  <link name="finger_right"/>
  <joint name="shoulder" type="revolute">
    <parent link="base"/><child link="upper"/>
    <origin xyz="0 0 0.1"/><axis xyz="0 0 1"/>
    <limit lower="-3" upper="3" effort="10" velocity="1"/>
  </joint>
  <joint name="elbow" type="revolute">
    <parent link="upper"/><child link="fore"/>
    <origin xyz="0 0 0.4"/><axis xyz="0 1 0"/>
    <limit lower="-2.5" upper="2.5" effort="10" velocity="1"/>
  </joint>
  <joint name="wrist" type="continuous">
    <parent link="fore"/><child link="palm"/>
    <origin xyz="0 0 0.35"/><axis xyz="0 1 0"/>
  </joint>
  <joint name="finger_left_joint" type="prismatic">
    <parent link="palm"/><child link="finger_left"/>
    <origin xyz="0 0.02 0.08"/><axis xyz="0 1 0"/>
    <limit lower="0" upper="0.04" effort="1" velocity="0.1"/>
  </joint>
  <joint name="finger_right_joint" type="prismatic">
    <parent link="palm"/><child link="finger_right"/>
    <origin xyz="0 -0.02 0.08"/><axis xyz="0 -1 0"/>
    <limit lower="0" upper="0.04" effort="1" velocity="0.1"/>
    <mimic joint="finger_left_joint"/>
  </joint>
</robot>
`;

/** Where the core's FK puts effector k of a chain at pose q: a target the chain can reach. */
function reachable(chain: ChainDescription, q: number[], k = 0): Vec3 {
  const sk = new Skeleton(chain);
  sk.setQ(q);
  sk.forward();
  const p = sk.effectorPosition(k, [0, 0, 0]);
  return [p[0], p[1], p[2]];
}

const ur5 = convertUrdf(UR5).chain;
/** the UR5's six joint variables at a pose away from its start (radians) */
const UR5_POSE = [0.3, -1.0, 1.2, -0.5, 0.8, 0.2];

async function openEditor(page: Page) {
  const editor = page.locator('#panel-editor');
  if (!(await editor.evaluate((d: HTMLDetailsElement) => d.open))) await editor.locator('> summary').click();
  return {
    editor,
    file: editor.locator('input[type="file"]'),
    errors: editor.locator('.kp-editor-feedback .kp-editor-errors'),
    status: editor.locator('.kp-editor-feedback .kp-editor-status'),
    review: editor.locator('.kp-editor-review'),
  };
}

/** Drops a file on the scene as a browser does: dragenter, dragover (the hint shows), drop, with a DataTransfer holding a File. */
async function dropFile(page: Page, name: string, content: string | number[], checkHint = false): Promise<void> {
  const dt = await page.evaluateHandle(({ name, content }) => {
    const d = new DataTransfer();
    const body = typeof content === 'string' ? content : new Uint8Array(content);
    d.items.add(new File([body], name));
    return d;
  }, { name, content });
  await page.dispatchEvent('#scene', 'dragenter', { dataTransfer: dt });
  await page.dispatchEvent('#scene', 'dragover', { dataTransfer: dt });
  if (checkHint) {
    await expect(page.locator('.kp-drop-hint')).toBeVisible();
    await expect(page.locator('.kp-drop-hint')).toContainText('.urdf');
  }
  await page.dispatchEvent('#scene', 'drop', { dataTransfer: dt });
  await expect(page.locator('.kp-drop-hint')).toBeHidden();
}

/** Steps a solver (step-through mode) from the chain's start pose towards targets until its run ends. */
async function solveSteps(page: Page, solver: string, targets: Vec3[], options: Record<string, unknown> = {}): Promise<PlaygroundState> {
  await page.evaluate(({ solver, targets, options }) => window.playground.load({ solver: solver as never, mode: 'step', targets, options: { maxIterations: 2000, ...options } as never }), { solver, targets, options });
  return page.evaluate(() => {
    let s = window.playground.state();
    for (let i = 0; i < 2000 && (s.status === 'ready' || s.status === 'iterating'); i++) s = window.playground.step();
    return s;
  }) as Promise<PlaygroundState>;
}

function distance(a: Vec3, b: Vec3): number {
  return Math.hypot(a[0] - b[0], a[1] - b[1], a[2] - b[2]);
}

/** The URDF chunk's requests (assets/urdf-<hash>.js). */
function watchUrdfChunk(page: Page): string[] {
  const seen: string[] = [];
  page.on('request', (r) => { if (/\/assets\/urdf-[\w-]+\.js$/.test(r.url())) seen.push(r.url()); });
  return seen;
}

test.describe('URDF import in the playground', () => {
  failOnErrorsAndForeignRequests();

  test('Import file… takes a .urdf; the XML parser loads only then; the gripper loses a finger before it is applied; CCD solves it', async ({ page }) => {
    test.setTimeout(120_000);
    const chunk = watchUrdfChunk(page);
    const before = await open(page, 'chain=planar3&solver=ccd&mode=step');
    expect(chunk, 'the URDF reader is not part of the first load').toEqual([]);
    const e = await openEditor(page);
    await expect(e.file).toHaveAttribute('accept', /\.urdf/);
    await e.file.setInputFiles({ name: 'gripper_arm.urdf', mimeType: 'application/octet-stream', buffer: Buffer.from(GRIPPER) });
    // the review: both fingers listed, the converter's notes shown once, nothing applied yet
    await expect(e.review).toBeVisible();
    expect(chunk.length, 'the URDF chunk was requested for the import').toBe(1);
    const left = e.review.getByRole('checkbox', { name: /finger_left/ });
    const right = e.review.getByRole('checkbox', { name: /finger_right/ });
    await expect(left).toBeChecked();
    await expect(right).toBeChecked();
    await expect(e.review).toContainText('Meshes and collision shapes are not loaded');
    await expect(e.review).toContainText('"finger_right_joint" mimics "finger_left_joint"');
    await expect(page.locator('#panel-editor').getByText('Meshes and collision shapes are not loaded')).toHaveCount(1);
    expect((await state(page)).chain).toBe('planar3');
    // at least one effector must stay
    await left.uncheck();
    await right.uncheck();
    const apply = e.review.getByRole('button', { name: 'Apply robot' });
    await expect(apply).toBeDisabled();
    await expect(e.review).toContainText('Keep at least one effector');
    await left.check();
    await apply.click();
    await expect.poll(async () => (await state(page)).chain).toBe('imported:gripper_arm');
    await expect(e.review).toBeHidden();
    await expect(e.status).toContainText('Effector removed: finger_right');
    await expect(page.locator('#panel-editor .kp-editor-feedback')).toContainText('Meshes and collision shapes are not loaded');
    const s = await state(page);
    expect(s.targets, 'one target: the removed finger has none').toHaveLength(1);
    expect(s.q).toHaveLength(4); // shoulder, elbow, wrist, left finger (the mimic finger is fixed)
    expect(s.q).not.toEqual(before.q);
    // CCD to a point the left finger reaches
    const gripper = convertUrdf(GRIPPER).chain;
    const oneFinger: ChainDescription = { ...gripper, effectors: gripper.effectors.filter((x) => x.name === 'finger_left') };
    const target = reachable(oneFinger, [0.5, 0.7, -0.6, 0.02]);
    const solved = await solveSteps(page, 'ccd', [target]);
    expect(solved.status).toBe('converged');
    expect(solved.error).toBeLessThan(1e-3);
    expect(reachable(oneFinger, solved.q)[0]).toBeCloseTo(target[0], 2);
    expect(distance(reachable(oneFinger, solved.q), target)).toBeLessThan(1e-3);
    // the chain menu lists it as the user's
    await expect(page.getByRole('combobox', { name: 'Chain' })).toHaveValue('imported:gripper_arm');
    // a second import of the same file gets a fresh review; Cancel import keeps the chain
    await e.file.setInputFiles({ name: 'gripper_arm.urdf', mimeType: 'application/octet-stream', buffer: Buffer.from(GRIPPER) });
    await e.review.getByRole('button', { name: 'Cancel import' }).click();
    await expect(e.review).toBeHidden();
    await expect(e.status).toContainText('was not imported');
    expect((await state(page)).targets).toHaveLength(1);
  });

  test('a URDF dropped on the page is imported (the hint shows while dragging); CCD solves the UR5; a non-chain file gets a message', async ({ page }) => {
    test.setTimeout(120_000);
    const before = await open(page, 'chain=planar3&solver=ccd&mode=step');
    // a picture: a message, never a crash, the chain stays
    await dropFile(page, 'photo.png', [0x89, 0x50, 0x4e, 0x47, 0x0d, 0x0a, 0x1a, 0x0a, 0, 0, 0, 13]);
    await expect(page.locator('.kp-message-error')).toContainText('“photo.png” is neither a chain nor a robot');
    expect((await state(page)).chain).toBe('planar3');
    expect((await state(page)).q).toEqual(before.q);
    // the UR5 as a file named .xml: recognised by its <robot> element
    await dropFile(page, 'ur5-description.xml', UR5, true);
    await expect.poll(async () => (await state(page)).chain).toBe('imported:ur5');
    await expect(page.locator('#panel-editor')).toHaveAttribute('open', '');
    await expect(page.locator('#panel-editor .kp-editor-status')).toContainText('Imported the robot “ur5” from “ur5-description.xml”: 8 joints (6 moving), one effector.');
    const s = await state(page);
    expect(s.q).toHaveLength(6);
    expect(s.targets).toHaveLength(1);
    const target = reachable(ur5, UR5_POSE);
    const solved = await solveSteps(page, 'ccd', [target]);
    expect(solved.status).toBe('converged');
    expect(distance(reachable(ur5, solved.q), target)).toBeLessThan(1e-3);
    // live IK too: the effector follows a reachable target until converged
    await page.evaluate((t) => window.playground.load({ solver: 'ccd', mode: 'ik', target: t }), reachable(ur5, [-0.4, -1.3, 1.0, 0.2, -0.6, 0]));
    await page.evaluate(() => window.playground.advanceFrames(300, { draw: false }));
    const live = await state(page);
    expect(live.status).toBe('converged');
    expect(distance(reachable(ur5, live.q), reachable(ur5, [-0.4, -1.3, 1.0, 0.2, -0.6, 0]))).toBeLessThan(1e-3);
  });

  test('every solver works on the imported UR5', async ({ page }) => {
    test.setTimeout(180_000);
    await open(page, 'urdf=urdf/ur5.urdf&mode=step');
    expect((await state(page)).chain).toBe('imported:ur5');
    const target = reachable(ur5, UR5_POSE);
    const start = await state(page);
    const first = distance(reachable(ur5, start.q), target);
    // the lecture variant of each iterative method, and the enhanced FABRIK: all converge. (The
    // lecture FABRIK, Algorithm 1 on the joint points with the hinges fitted after, stalls on this arm
    // whose joints sit off its links' line, as it does on the ur5 preset: it must only stay finite.)
    const runs: [string, 'lecture' | 'enhanced', boolean][] = [
      ['ccd', 'lecture', true], ['jacobian-transpose', 'lecture', true], ['pseudo-inverse', 'lecture', true], ['dls', 'lecture', true],
      ['sdls', 'lecture', true], ['fabrik', 'enhanced', true], ['fabrik', 'lecture', false],
    ];
    for (const [solver, variant, converges] of runs) {
      await test.step(`${solver} (${variant})`, async () => {
        await page.evaluate((v) => window.playground.load({ variant: v }), variant);
        const s = await solveSteps(page, solver, [target]);
        expect(s.solver).toBe(solver);
        expect(s.variant).toBe(variant);
        expect(s.q.every(Number.isFinite), 'finite q').toBe(true);
        expect(Math.abs(s.error - distance(reachable(ur5, s.q), target)), 'the error shown is the core\'s FK distance').toBeLessThan(1e-6);
        if (converges) {
          expect(s.status, `error ${s.error} m after ${s.iteration} iterations`).toBe('converged');
          expect(s.error).toBeLessThan(1e-3);
        } else expect(s.error).toBeLessThanOrEqual(first);
      });
    }
  });

  test('a ?urdf= link opens the UR5; a missing or foreign file gets a message and the default chain', async ({ page }) => {
    test.setTimeout(120_000);
    const chunk = watchUrdfChunk(page);
    const s = await open(page, 'urdf=urdf/ur5.urdf&solver=dls&mode=step');
    expect(s.chain).toBe('imported:ur5');
    expect(s.solver).toBe('dls');
    expect(s.q).toHaveLength(6);
    expect(chunk).toHaveLength(1);
    // the page writes the robot into its own link (cd), as for any imported chain
    await expect.poll(() => page.url()).toContain('#cd=');
    expect(new URL(page.url()).searchParams.get('chain')).toBe('imported:ur5');
    // a reload of that link keeps it
    await page.reload();
    await page.waitForFunction(() => typeof window.playground !== 'undefined');
    await page.evaluate(() => window.playground.ready);
    expect((await state(page)).chain).toBe('imported:ur5');
    expect((await state(page)).q).toHaveLength(6);
    // no such file: the static server answers with its home page
    const missing = await open(page, 'urdf=urdf/no-such-robot.urdf');
    expect(missing.chain).toBe('planar2');
    await expect(page.locator('.kp-message-error')).toContainText('"urdf/no-such-robot.urdf"');
    await expect(page.locator('.kp-message-error')).toContainText('Showing the default chain');
    // another site: refused before any request
    const foreign = await open(page, `urdf=${encodeURIComponent('http://example.com/robot.urdf')}`);
    expect(foreign.chain).toBe('planar2');
    await expect(page.locator('.kp-message-error')).toContainText('not a path on this site');
    const protocolRelative = await open(page, `urdf=${encodeURIComponent('//example.com/robot.urdf')}`);
    expect(protocolRelative.chain).toBe('planar2');
    await expect(page.locator('.kp-message-error')).toContainText('not a path on this site');
    // a file of this site that is not a URDF
    const notUrdf = await open(page, 'urdf=chains/planar3.json');
    expect(notUrdf.chain).toBe('planar2');
    await expect(page.locator('.kp-message-error')).toContainText('not well-formed XML');
  });

  test('a bad URDF shows its element and line, and the previous chain stays', async ({ page }) => {
    test.setTimeout(120_000);
    const before = await open(page, 'chain=planar3&solver=ccd&mode=step');
    const e = await openEditor(page);
    const cases: [string, string, RegExp][] = [
      ['a joint whose parent link does not exist', GRIPPER.replace('<parent link="upper"/>', '<parent link="uper"/>'), /joint "elbow": its parent link "uper" does not exist \(line 16\)/],
      ['a revolute joint without <limit>', GRIPPER.replace(/\s*<limit lower="-2.5"[^>]*>/, ''), /joint "elbow" is revolute and has no <limit>.*\(line 16\)/],
      ['a floating joint', GRIPPER.replace('name="wrist" type="continuous"', 'name="wrist" type="floating"'), /joint "wrist" is "floating".*\(line 21\)/],
      ['not XML', GRIPPER.replace('</robot>', '</robt>'), /not well-formed XML.*\(line \d+\)/],
      ['a non-numeric origin', GRIPPER.replace('<origin xyz="0 0 0.35"/>', '<origin xyz="0 0 far"/>'), /joint "wrist": <origin xyz> must be three numbers.*\(line 21\)/],
    ];
    for (const [what, text, message] of cases) {
      await test.step(what, async () => {
        await e.file.setInputFiles({ name: 'bad.urdf', mimeType: 'application/octet-stream', buffer: Buffer.from(text) });
        await expect(e.errors, what).toContainText(message);
        await expect(e.errors).toContainText('The URDF “bad.urdf” could not be imported');
        await expect(e.errors).toContainText('The chain shown is unchanged.');
        await expect(e.review).toBeHidden();
        const now = await state(page);
        expect(now.chain).toBe('planar3');
        expect(now.q).toEqual(before.q);
      });
    }
    // dropped, the message shows over the scene as well
    await dropFile(page, 'bad.urdf', cases[0][1]);
    await expect(page.locator('.kp-message-error')).toContainText(cases[0][2]);
    expect((await state(page)).chain).toBe('planar3');
    // and a good one afterwards still works
    await e.file.setInputFiles({ name: 'ur5.urdf', mimeType: 'application/octet-stream', buffer: Buffer.from(UR5) });
    await expect.poll(async () => (await state(page)).chain).toBe('imported:ur5');
    await expect(e.errors).toBeEmpty();
  });

  test('the permalink carries the imported robot (its removed effector too), and storage keeps it across a reload', async ({ page, browser }) => {
    test.setTimeout(120_000);
    await open(page, 'chain=planar3&solver=ccd&mode=step');
    const e = await openEditor(page);
    await e.file.setInputFiles({ name: 'gripper_arm.urdf', mimeType: 'application/octet-stream', buffer: Buffer.from(GRIPPER) });
    await e.review.getByRole('checkbox', { name: /finger_left/ }).uncheck();
    await e.review.getByRole('button', { name: 'Apply robot' }).click();
    await expect.poll(async () => (await state(page)).chain).toBe('imported:gripper_arm');
    const gripper = convertUrdf(GRIPPER).chain;
    const rightOnly: ChainDescription = { ...gripper, effectors: gripper.effectors.filter((x) => x.name === 'finger_right') };
    const target = reachable(rightOnly, [-0.8, 0.5, 0.4, 0]);
    const solved = await solveSteps(page, 'ccd', [target]);
    expect(solved.status).toBe('converged');
    await page.evaluate(() => window.playground.stepBack());
    const here = await state(page);
    const link = await page.evaluate(() => window.playground.link());
    expect(link).toContain('#cd=');
    // a browser that has never seen the robot (empty storage) opens the link
    const other = await browser.newContext();
    const fresh = await other.newPage();
    await fresh.goto(link);
    await fresh.waitForFunction(() => typeof window.playground !== 'undefined');
    await fresh.evaluate(() => window.playground.ready);
    const there = await state(fresh);
    expect(there.chain).toBe('imported:gripper_arm');
    expect(there.q).toEqual(here.q);
    expect(there.iteration).toBe(here.iteration);
    expect(there.targets).toEqual(here.targets);
    expect(there.targets).toHaveLength(1);
    expect(await fresh.evaluate(() => localStorage.getItem('kinematics-playground/chains/v1'))).toBeNull();
    await other.close();
    // this browser stored it: a link by name alone (no cd) finds it, also after a reload
    await open(page, 'chain=imported:gripper_arm&mode=step');
    const stored = await state(page);
    expect(stored.chain).toBe('imported:gripper_arm');
    expect(stored.targets).toHaveLength(1);
    await page.reload();
    await page.waitForFunction(() => typeof window.playground !== 'undefined');
    await page.evaluate(() => window.playground.ready);
    expect((await state(page)).chain).toBe('imported:gripper_arm');
  });

  for (const [label, viewport] of [['desktop', { width: 1280, height: 800 }], ['phone', { width: 390, height: 844 }]] as const) {
    test(`screenshots (${label}): the imported UR5, and the editor with the URDF notes`, async ({ page }) => {
      test.setTimeout(120_000);
      mkdirSync(SHOTS, { recursive: true });
      await page.setViewportSize(viewport);
      await open(page, 'urdf=urdf/ur5.urdf&mode=step&solver=ccd');
      await page.evaluate((t) => window.playground.load({ target: t }), reachable(ur5, UR5_POSE));
      await page.evaluate(() => window.playground.step());
      await page.evaluate(() => new Promise((r) => requestAnimationFrame(() => requestAnimationFrame(r))));
      // the robot is drawn: the scene is not one colour
      const shot = await page.locator('#scene').screenshot();
      expect(shot.length).toBeGreaterThan(5000);
      await page.screenshot({ path: join(SHOTS, `ur5-${label}.png`) });
      // a file dragged over the page: the drop hint
      const dt = await page.evaluateHandle(() => { const d = new DataTransfer(); d.items.add(new File(['<robot name="r"/>'], 'robot.urdf')); return d; });
      await page.dispatchEvent('#scene', 'dragenter', { dataTransfer: dt });
      await expect(page.locator('.kp-drop-hint')).toBeVisible();
      await page.screenshot({ path: join(SHOTS, `drop-hint-${label}.png`) });
      await page.dispatchEvent('#scene', 'dragleave', { dataTransfer: dt });
      await expect(page.locator('.kp-drop-hint')).toBeHidden();
      const e = await openEditor(page);
      await e.file.setInputFiles({ name: 'gripper_arm.urdf', mimeType: 'application/octet-stream', buffer: Buffer.from(GRIPPER) });
      await expect(e.review).toBeVisible();
      await e.review.getByRole('checkbox', { name: /finger_right/ }).uncheck();
      await e.review.scrollIntoViewIfNeeded();
      await expect(e.review).toBeInViewport();
      await page.screenshot({ path: join(SHOTS, `editor-review-${label}.png`) });
      // the review is usable with assistive technology: axe finds nothing serious in the editor
      const axe = await new AxeBuilder({ page }).include('#panel-editor').analyze();
      expect(axe.violations.filter((v) => v.impact === 'serious' || v.impact === 'critical').map((v) => `${v.id}: ${v.help}`)).toEqual([]);
      await e.review.getByRole('button', { name: 'Apply robot' }).click();
      await expect.poll(async () => (await state(page)).chain).toBe('imported:gripper_arm');
      await expect(page.locator('#panel-editor .kp-editor-feedback .kp-editor-notes')).toBeInViewport();
      await page.screenshot({ path: join(SHOTS, `editor-notes-${label}.png`) });
      await page.locator('#scene').scrollIntoViewIfNeeded();
      await page.screenshot({ path: join(SHOTS, `gripper-${label}.png`) });
    });
  }
});
