/**
 * Live IK as a classroom demo (issue 15), driven as a teacher would: a stalled Panda pose that the
 * recovery layer reaches, named on the page (data-testid="status-detail"), and the same pose stalled,
 * with its reason, without the layer; the lecture variant's honest 'stalled'; a drag along a path
 * whose solution branch must not flip (no joint jumps by more than 0.5 rad between two frames unless
 * the page names a restart); live IK that keeps iterating past the iteration cap; the big snakes with
 * CCD, FABRIK and DLS, each frame's own work budgeted; and the rough edges: badges never cover the race
 * lanes' captions, the Solver menu's full names, a converged run counts no more iterations, the
 * address bar follows the state within a frame or two, and the readouts match state() as soon as a
 * window.playground call returns. (The figures for the goals are measured by bench/live.ts.)
 */
import { test, expect, type Page } from '@playwright/test';
import { readFileSync } from 'node:fs';
import { join } from 'node:path';
import { Skeleton } from '../../src/core/chain/skeleton';
import type { ChainDescription } from '../../src/core/chain/types';
import { frames, open, state, type PlaygroundState, type Vec3 } from './helpers/playground';
import { failOnErrorsAndForeignRequests } from './helpers/watchEach';

const chain = (name: string) => JSON.parse(readFileSync(join(process.cwd(), 'public', 'chains', `${name}.json`), 'utf8')) as ChainDescription;

/** The effector's position and roll, pitch, yaw (R = Rz(yaw)·Ry(pitch)·Rx(roll), as the page takes them) at q, by the core's FK. */
function poseAt(name: string, q: number[]): { target: Vec3; rpy: Vec3 } {
  const sk = new Skeleton(chain(name));
  sk.setQ(q);
  const E = sk.effectorFrame; // column-major: R[r][c] = E[4c + r]
  return { target: [E[12], E[13], E[14]], rpy: [Math.atan2(E[6], E[10]), -Math.asin(Math.max(-1, Math.min(1, E[2]))), Math.atan2(E[1], E[0])] };
}

/** The benchmark's reachable targets of a chain (bench/targets/<name>.json). */
const benchTargets = (name: string) => (JSON.parse(readFileSync(join(process.cwd(), 'bench', 'targets', `${name}.json`), 'utf8')) as { reachable: { position: Vec3 }[] }).reachable.map((t) => t.position);

const detail = (page: Page) => page.getByTestId('status-detail');
const load = (page: Page, config: Record<string, unknown>) => page.evaluate((c) => window.playground.load(c as never) as unknown as Promise<PlaygroundState>, config);

/** A Panda pose the enhanced DLS does not reach from the page's default pose: it stalls on a joint limit (tests/core/recovery.test.ts has it too). */
const PANDA_STALL = [0.271, -0.781, 2.499, -1.549, 0.978, 1.068, -1.393];

test.describe('live IK', () => {
  test.describe.configure({ timeout: 120_000 });
  failOnErrorsAndForeignRequests();

  test('a stalled Panda pose recovers, and the page names the recovery; without the layer it stays stalled, with the reason', async ({ page }) => {
    await open(page, 'chain=panda&solver=dls&mode=ik&variant=enhanced');
    const { target, rpy } = poseAt('panda', PANDA_STALL);
    // the recovery layer is on in the enhanced variant, and has its checkbox
    await expect(page.locator('#panel-params').getByRole('checkbox', { name: 'Live-IK recovery', exact: true })).toBeChecked();
    let s = await load(page, { chain: 'panda', solver: 'dls', mode: 'ik', variant: 'enhanced', target, rpy: [rpy] });
    await expect.poll(async () => (s = await state(page)).status, { timeout: 20_000 }).toBe('converged');
    expect(s.error).toBeLessThanOrEqual(1e-3);
    await expect(detail(page)).toBeVisible();
    await expect(detail(page)).toHaveText(/^reached by (restart \d+ of 100 from a spread start|continuing from the nearest solution|moving away from limits and singular poses in the null space)$/);
    // the same pose with the layer off: the run stalls, and the page says why
    s = await load(page, { chain: 'panda', solver: 'dls', mode: 'ik', variant: 'enhanced', options: { recovery: false }, target, rpy: [rpy] });
    expect(s.variant).toBe('custom');
    await expect.poll(async () => (await state(page)).status, { timeout: 20_000 }).toBe('stalled');
    await expect(page.getByTestId('status')).toHaveText('stalled');
    await expect(detail(page)).toHaveText(/^no progress: (joints at their limits \(.+\)|a singular pose .+|a local minimum .+)$/);
    expect((await state(page)).error).toBeGreaterThan(1e-3);
  });

  test('the lecture variant stays honest: stalled, with the reason, and it keeps applying its rule', async ({ page }) => {
    // planar3 straight, the target on its line: the lecture's DLS step is Jᵀ(…)e = 0 there
    await open(page, 'chain=planar3&solver=dls&mode=ik&q=0,0,0&t=2.5,0,0');
    await page.evaluate(() => window.playground.loop(false));
    await page.evaluate(() => window.playground.advanceFrames(20, { draw: false }));
    let s = await state(page);
    expect(s.variant).toBe('lecture');
    expect(s.status).toBe('stalled');
    await expect(detail(page)).toHaveText(/^no progress: a singular pose \(σmin\/σmax = /);
    // stalled but not stopped: off the line the same rule moves the chain again and reaches the target
    await page.evaluate(() => window.playground.setTarget([2.5, 0.3, 0]));
    await page.evaluate(() => window.playground.advanceFrames(30, { draw: false }));
    s = await state(page);
    expect(s.status).toBe('converged');
    await expect(detail(page)).toHaveText('');
    await expect(detail(page)).toBeHidden();
    await page.evaluate(() => window.playground.loop(true));
  });

  test('a drag along a path keeps the solution\'s branch: no joint jumps by more than 0.5 rad between two frames unless a restart is named', async ({ page }) => {
    // UR5 at an elbow-up, wrist-clear pose, a 6-D pose goal at its own effector
    const q0 = [0.3, -1.2, 1.4, -1.8, -1.5, 0.2];
    const { target, rpy } = poseAt('ur5', q0);
    const s0 = await open(page, `chain=ur5&solver=dls&mode=ik&variant=enhanced&q=${q0.join(',')}&t=${target.join(',')}&rpy=${rpy.join(',')}`);
    expect(s0.rpy).not.toBeNull();
    await page.evaluate(() => window.playground.setGizmo('off')); // drag the target itself, in the plane facing the camera
    // every frame: q and the status detail
    await page.evaluate(() => {
      const w = window as unknown as { samples: { q: number[]; detail: string }[]; sampling: boolean };
      w.samples = [];
      w.sampling = true;
      const tick = () => {
        w.samples.push({ q: window.playground.state().q, detail: document.querySelector('[data-testid="status-detail"]')?.textContent ?? '' });
        if (w.sampling) requestAnimationFrame(tick);
      };
      requestAnimationFrame(tick);
    });
    const from = await page.evaluate((p) => window.playground.screenOf(p), s0.target);
    await page.mouse.move(from.x, from.y);
    await page.mouse.down();
    const steps = 40;
    for (let i = 1; i <= steps; i++) {
      // a smooth path within reach: 150 px to the right (towards the base) and 60 px up, along an arc
      const t = i / steps;
      await page.mouse.move(from.x + 150 * t, from.y - 60 * Math.sin(Math.PI * t / 2));
      await frames(page, 1);
    }
    await page.mouse.up();
    await expect.poll(async () => (await state(page)).status, { timeout: 20_000 }).toBe('converged');
    await frames(page, 3);
    const samples = await page.evaluate(() => { const w = window as unknown as { samples: { q: number[]; detail: string }[]; sampling: boolean }; w.sampling = false; return w.samples; });
    const end = await state(page);
    // the target moved (≥ 10 cm) and the effector followed it
    expect(Math.hypot(...end.target.map((x, k) => x - s0.target[k]))).toBeGreaterThan(0.1);
    expect(end.error).toBeLessThanOrEqual(1e-3);
    expect(samples.length).toBeGreaterThan(steps);
    let largest = 0;
    for (let k = 1; k < samples.length; k++) {
      const jump = Math.max(...samples[k].q.map((x, v) => Math.abs(x - samples[k - 1].q[v])));
      if (jump > 0.5) expect(samples[k].detail, `frame ${k}: a jump of ${jump.toFixed(2)} rad`).toMatch(/restart \d+ of \d+/);
      largest = Math.max(largest, jump);
    }
    test.info().annotations.push({ type: 'largest joint change between two frames', description: `${largest.toFixed(3)} rad` });
    // the branch: the shoulder (q2), elbow (q3) and wrist (q5) keep their signs, and nothing named a restart
    for (const v of [1, 2, 4]) expect(Math.sign(end.q[v]), `q${v + 1}: ${q0[v]} → ${end.q[v]}`).toBe(Math.sign(q0[v]));
    expect(samples.some((x) => /restart/.test(x.detail))).toBe(false);
    expect(largest).toBeLessThanOrEqual(0.5);
  });

  test('live IK keeps iterating past the iteration cap while the target is not reached, and says so', async ({ page }) => {
    // snake1000, CCD in the enhanced variant: (2, 3, 1) takes several hundred sweeps (the cap is 100)
    await open(page, 'chain=snake1000&solver=ccd&mode=ik&variant=enhanced');
    await page.evaluate(() => window.playground.loop(false));
    await page.evaluate(() => window.playground.setTarget([2, 3, 1]));
    let s = await state(page);
    for (let k = 0; k < 400 && s.status !== 'converged'; k++) {
      await page.evaluate(() => window.playground.advanceFrames(5, { draw: false }));
      s = await state(page);
      expect(s.status, `iteration ${s.iteration}`).not.toBe('max-iterations');
      if (s.iteration > 100) expect(['iterating', 'converged']).toContain(s.status);
    }
    expect(s.iteration).toBeGreaterThan(100);
    expect(s.status).toBe('converged');
    await expect(page.getByTestId('status')).toHaveText('converged');
    await page.evaluate(() => window.playground.loop(true));
  });

  for (const name of ['snake100', 'snake1000']) {
    test(`${name}: CCD, FABRIK and DLS (enhanced) reach a target within 60 frames (1 s at 60 frames a second), each frame's own work within its budget`, async ({ page }) => {
      test.setTimeout(240_000);
      await open(page, `chain=${name}&solver=ccd&mode=ik&variant=enhanced`);
      const times: number[] = [];
      for (const solver of ['ccd', 'fabrik', 'dls']) {
        // two of the benchmark's reachable targets (bench/targets; the targets that take CCD hundreds of sweeps are bench/live.ts's)
        for (const target of benchTargets(name).slice(0, 2)) {
          const r = await page.evaluate(async ({ chainName, solver, target }) => {
            const pg = window.playground;
            await pg.load({ chain: chainName, solver: solver as never, mode: 'ik', variant: 'enhanced' });
            pg.loop(false);
            pg.setTarget(target);
            // each frame timed here (stats().frameMs is smoothed over the drawn frames before too)
            let framesTaken = -1;
            const times: number[] = [];
            for (let f = 1; f <= 60; f++) {
              const t0 = performance.now();
              pg.advanceFrames(1, { draw: false });
              times.push(performance.now() - t0);
              if (pg.state().status === 'converged') { framesTaken = f; break; }
            }
            pg.loop(true);
            return { framesTaken, times, status: pg.state().status };
          }, { chainName: name, solver, target });
          expect(r.framesTaken, `${solver} to (${target.join(', ')}): ${r.status}`).toBeGreaterThan(0);
          times.push(...r.times);
        }
      }
      // the frame's own work is budgeted: FRAME_BUDGET_MS (7 ms) of solving and updating the scene by
      // design. Here the median frame is held under 25 ms: a shared test machine preempts the page (its
      // frames then take longer), while an unbudgeted frame would run up to iterationsPerFrame (1000)
      // iterations: 0.3 s of CCD sweeps on snake1000. The 8 ms goal is measured by bench/live.ts.
      times.sort((a, b) => a - b);
      const median = times[times.length >> 1];
      test.info().annotations.push({ type: 'median ms a frame', description: median.toFixed(2) });
      expect(median, `median of ${times.length} frames`).toBeLessThan(25);
    });
  }
});

test.describe('rough edges', () => {
  failOnErrorsAndForeignRequests();

  for (const [what, query, size] of [
    ['desktop', 'chain=planar4&race=ccd,jacobian-transpose,dls,fabrik&mode=step', { width: 1280, height: 720 }],
    ['presenter mode', 'chain=planar4&race=ccd,jacobian-transpose,dls,fabrik&mode=step&theme=projector', { width: 1280, height: 720 }],
    ['a narrow window', 'chain=planar3&race=ccd,dls&mode=ik', { width: 760, height: 800 }],
    ['presenter mode, two lanes', 'chain=planar3&race=ccd,ccd:enhanced&mode=step&theme=projector', { width: 1024, height: 700 }],
  ] as const) {
    test(`badges never cover the race lanes' captions (${what})`, async ({ page }) => {
      await page.setViewportSize(size);
      await open(page, query);
      // Play a few iterations so that the frame-time badge ("Frame") shows, and the status detail
      await page.evaluate(() => window.playground.play());
      await expect(page.locator('.kp-readout-frame')).toBeVisible();
      await page.evaluate(() => window.playground.pause());
      await frames(page, 3);
      const overlaps = await page.evaluate(() => {
        const boxes = (sel: string) => [...document.querySelectorAll<HTMLElement>(sel)].map((e) => ({ e, r: e.getBoundingClientRect() })).filter((b) => b.r.width > 0 && b.r.height > 0);
        const badges = boxes('#scene .kp-hud .kp-readout, #scene .kp-view-tools');
        const captions = boxes('#scene .kp-lane-caption');
        const hits: string[] = [];
        for (const c of captions) for (const b of badges) {
          if (c.r.left < b.r.right && b.r.left < c.r.right && c.r.top < b.r.bottom && b.r.top < c.r.bottom) hits.push(`${c.e.textContent} under ${b.e.textContent}`);
        }
        return { hits, captions: captions.length, badges: badges.length };
      });
      expect(overlaps.captions).toBeGreaterThanOrEqual(2);
      expect(overlaps.badges).toBeGreaterThanOrEqual(4);
      expect(overlaps.hits).toEqual([]);
      // and each caption lies in its own lane's picture (below its top, above its bottom)
      const inside = await page.evaluate(() => {
        const scene = document.querySelector('#scene')!.getBoundingClientRect();
        return [...document.querySelectorAll('#scene .kp-lane-caption')].every((c) => { const r = c.getBoundingClientRect(); return r.top >= scene.top && r.bottom <= scene.bottom; });
      });
      expect(inside).toBe(true);
    });
  }

  test('the Solver menu shows the methods\' full names', async ({ page }) => {
    await open(page);
    const menu = page.getByRole('combobox', { name: 'Solver' });
    await expect(menu.locator('option[value="dls"]')).toHaveText('Damped least squares (DLS)');
    await expect(menu.locator('option[value="sdls"]')).toHaveText('Selectively damped least squares (SDLS)');
    await expect(menu.locator('option[value="ccd"]')).toHaveText('Cyclic coordinate descent (CCD)');
  });

  test('a converged run counts no more iterations: Step is disabled and state().iteration stays', async ({ page }) => {
    await open(page, 'chain=planar3&solver=ccd&variant=enhanced&mode=step&q=0.3,0.3,0.3&t=1.2,1.6,0');
    const stepBtn = page.getByRole('button', { name: 'Step', exact: true });
    await expect(stepBtn).toBeEnabled();
    let s = await state(page);
    for (let k = 0; k < 50 && s.status !== 'converged'; k++) s = await page.evaluate(() => window.playground.step() as unknown as PlaygroundState);
    expect(s.status).toBe('converged');
    const done = s.iteration;
    await expect(stepBtn).toBeDisabled();
    await expect(stepBtn).toHaveAttribute('title', /Converged/);
    // the script's Step and the keyboard's → do nothing either
    s = await page.evaluate(() => window.playground.step() as unknown as PlaygroundState);
    expect(s.iteration).toBe(done);
    await page.locator('#scene').click({ position: { x: 5, y: 5 } });
    await page.keyboard.press('ArrowRight');
    await page.keyboard.press('ArrowRight');
    expect((await state(page)).iteration).toBe(done);
    await expect(page.getByTestId('iteration')).toHaveText(String(done));
    await expect(page.locator('.kp-messages')).toContainText('Converged');
    // moving the target starts a new run: Step works again
    await page.evaluate(() => window.playground.setTarget([1.0, 1.5, 0]));
    await expect(stepBtn).toBeEnabled();
    s = await page.evaluate(() => window.playground.step() as unknown as PlaygroundState);
    expect(s.iteration).toBe(1);
  });

  test('the address bar follows the state within a frame or two, rate-limited, never dropped', async ({ page }) => {
    await page.addInitScript(() => {
      const w = window as unknown as { replaceCalls: number };
      w.replaceCalls = 0;
      const original = history.replaceState.bind(history);
      history.replaceState = (...a: Parameters<History['replaceState']>) => { w.replaceCalls++; original(...a); };
    });
    await open(page, 'chain=planar2&mode=step');
    await frames(page, 5);
    // a script's load: the address follows within two frames of the call's return
    await page.evaluate(() => window.playground.load({ chain: 'planar3' }));
    await frames(page, 2);
    expect(await page.evaluate(() => location.search)).toContain('chain=planar3');
    // the Chain menu (what a user does)
    await page.getByRole('combobox', { name: 'Chain' }).selectOption('planar4');
    await expect.poll(async () => (await state(page)).chain).toBe('planar4');
    await frames(page, 2);
    expect(await page.evaluate(() => location.search)).toContain('chain=planar4');
    // 60 target moves in quick succession: far fewer writes than changes, and the last state is written
    const before = await page.evaluate(() => (window as unknown as { replaceCalls: number }).replaceCalls);
    const t0 = Date.now();
    for (let k = 0; k < 60; k++) await page.evaluate((x) => window.playground.setTarget([x, 1.2, 0]), 1 + k / 200);
    const elapsed = Date.now() - t0;
    await expect.poll(() => page.evaluate(() => location.search)).toContain('t=1.295%2C1.2%2C0');
    const writes = (await page.evaluate(() => (window as unknown as { replaceCalls: number }).replaceCalls)) - before;
    // at most the burst of 4, then one per 150 ms (and the last one)
    expect(writes).toBeLessThanOrEqual(4 + Math.ceil((elapsed + 500) / 150) + 1);
    expect(writes).toBeLessThan(60);
  });

  test('the readouts match state() as soon as a window.playground call returns', async ({ page }) => {
    await open(page, 'chain=planar10&solver=jacobian-transpose&mode=step');
    const check = async (call: string) => {
      const r = await page.evaluate((c) => {
        const pg = window.playground as unknown as Record<string, (...a: unknown[]) => unknown>;
        if (c === 'step') pg.step();
        else if (c === 'stepBack') pg.stepBack();
        else if (c === 'reset') pg.reset();
        else if (c === 'setTarget') pg.setTarget([2, 3, 0]);
        else if (c === 'advanceFrames') pg.advanceFrames(3, { draw: false });
        else if (c === 'play') pg.play();
        else if (c === 'pause') pg.pause();
        const s = window.playground.state();
        const read = (id: string) => document.querySelector(`[data-testid="${id}"]`)?.textContent;
        return { iteration: String(s.iteration), status: s.status, shownIteration: read('iteration'), shownStatus: read('status'), error: s.error, shownError: Number(read('error')) };
      }, call);
      expect(r.shownIteration, call).toBe(r.iteration);
      expect(r.shownStatus, call).toBe(r.status);
      expect(Math.abs(r.shownError - r.error), call).toBeLessThanOrEqual(1e-5 * Math.max(1, r.error)); // (6 significant digits)
    };
    for (const call of ['step', 'step', 'step', 'stepBack', 'setTarget', 'step', 'reset', 'step']) await check(call);
    // live IK: every frame moves the chain; after advanceFrames the readouts show that frame's state
    await page.evaluate(() => window.playground.load({ mode: 'ik', target: [4, 4, 0] }));
    await page.evaluate(() => window.playground.loop(false));
    for (let k = 0; k < 5; k++) await check('advanceFrames');
    await page.evaluate(() => window.playground.loop(true));
    // Play and Pause in step-through
    await page.evaluate(() => window.playground.load({ mode: 'step', target: [2, 6, 0] }));
    await check('play');
    await page.waitForTimeout(300);
    await check('pause');
  });
});
