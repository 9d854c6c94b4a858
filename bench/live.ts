/**
 * Live IK's goals (issue 15), measured by driving the built playground in Chromium, and the command
 * line's 6-D pose solve with restarts on poses the project has not seen:
 *
 *   npm run bench -- --only live [options]     (bench/run.ts hands the options over)
 *   node --import tsx bench/live.ts [options]
 *
 * Sections (--sections a,b; default all):
 * - arms: Panda, UR5, Puma 560 (--arms), each on --poses random reachable 6-D poses (default 1000):
 *   the forward kinematics of joint values drawn uniformly within the limits (seeded: --seed). Each
 *   pose is set with playground.load({ chain, solver: 'dls', mode: 'ik', variant: 'enhanced', target,
 *   rpy }), which starts from the page's default pose; the page's own frame loop then runs. Reached:
 *   error ≤ 1 mm and orientation error ≤ 0.01 rad, within 1 s of the call (the page's clock). Goal
 *   ≥ 99.5 % of the poses on every arm.
 * - snake: snake1000 (and snake100) with CCD, FABRIK and DLS in the enhanced variant, each on the
 *   issue's target (2, 3, 1) and the first --snake-targets reachable targets of bench/targets, set
 *   with playground.setTarget from the page's default pose (live IK). Two clocks: the frames the
 *   page's loop needs with each frame's own work within 8 ms (advanceFrames(1, { draw: false }) one
 *   frame at a time: frames / 60 is the time at 60 frames a second), and the wall time with the page
 *   drawing (headless Chromium draws with a software renderer, SwiftShader: slow for a 1000-joint
 *   chain, so the wall time here is a bound, not what a laptop's GPU shows). Goal: reached within 1 s.
 * - frame: stats().frameMs with advanceFrames(1, { draw: false }) on snake1000 while live IK follows
 *   a drag (each solver; the target 2 cm further every frame), and each frame timed. Goal ≤ 8 ms.
 * - cli: the command line's ik command (src/cli/commands.ts runCommand, in this process) with the DLS
 *   of the enhanced variant and 20 and 100 restarts, from its default start (zeros), at its default
 *   tolerance (1 mm, 1e-3 rad) and at the benchmark's (1e-5), on --cli-poses poses per arm (default
 *   10 000) drawn with another seed. Goal ≥ 99.9 % on every arm.
 *
 * Options: --poses N, --cli-poses N, --snake-targets N, --arms a,b, --seed S, --sections a,b,
 * --viewport WxH (default 480x360: the software renderer's drawing grows with the pixels, and a
 * laptop's GPU draws these scenes in about a millisecond at any size), --warmup N (poses run first on
 * each arm, not counted: default 30), --dist DIR (the build to serve; default a fresh `vite build`
 * into a temporary directory), --no-build (serve --dist as it is), --out FILE (default
 * bench/results/live.json).
 * Prints the tables; writes the JSON. Needs Chromium: CHROMIUM_PATH, else /usr/bin/chromium.
 */
import { execSync } from 'node:child_process';
import { createServer, type Server } from 'node:http';
import { existsSync, mkdirSync, readFileSync, statSync, writeFileSync } from 'node:fs';
import { cpus, loadavg, tmpdir } from 'node:os';
import { dirname, extname, join, normalize } from 'node:path';
import { chromium, type Page } from 'playwright-core';
import { BENCH_DIR, ROOT_DIR, loadChain, loadTargets } from './lib/chains';
import { Skeleton } from '../src/core/chain/skeleton';
import { mulberry32 } from '../src/core/ik/solve';
import { runCommand } from '../src/cli/commands';
import type { SolverName } from '../src/core/ik/types';

type Vec3 = [number, number, number];
interface Pose { q: number[]; target: Vec3; rpy: Vec3; rotation: number[][] }

const SECTIONS = ['arms', 'snake', 'frame', 'cli'] as const;
type Section = (typeof SECTIONS)[number];
const ARMS = ['panda', 'ur5', 'puma560'];
const SNAKE_SOLVERS: SolverName[] = ['ccd', 'fabrik', 'dls'];
/** the goals of issue 15 */
const GOAL = { armShare: 0.995, reachMs: 1000, position: 1e-3, orientation: 0.01, frameMs: 8, cliShare: 0.999 };

interface Args { sections: Set<Section>; poses: number; cliPoses: number; snakeTargets: number; arms: string[]; seed: number; dist: string | null; build: boolean; out: string; viewport: { width: number; height: number }; warmup: number }

export function parseLiveArgs(argv: string[]): Args {
  const get = (name: string) => { const i = argv.indexOf(name); return i >= 0 ? argv[i + 1] : undefined; };
  const list = (name: string) => get(name)?.split(',').map((x) => x.trim()).filter(Boolean);
  const sections = (list('--sections') ?? [...SECTIONS]) as Section[];
  for (const s of sections) if (!SECTIONS.includes(s)) throw new Error(`unknown section ${s}; sections: ${SECTIONS.join(', ')}`);
  return {
    sections: new Set(sections),
    poses: Number(get('--poses') ?? 1000),
    cliPoses: Number(get('--cli-poses') ?? 10_000),
    snakeTargets: Number(get('--snake-targets') ?? 5),
    arms: list('--arms') ?? ARMS,
    seed: Number(get('--seed') ?? 20261226),
    dist: get('--dist') ?? null,
    build: !argv.includes('--no-build'),
    out: get('--out') ?? join(BENCH_DIR, 'results', 'live.json'),
    viewport: (([w, h]) => ({ width: w, height: h }))((get('--viewport') ?? '480x360').split('x').map(Number)),
    warmup: Number(get('--warmup') ?? 30),
  };
}

/** Random reachable poses of an arm: FK of q uniform within the limits (mulberry32(seed)); rpy as the page takes it (R = Rz(yaw)·Ry(pitch)·Rx(roll)). */
export function randomPoses(chain: string, count: number, seed: number): Pose[] {
  const sk = new Skeleton(loadChain(chain));
  const random = mulberry32(seed);
  const out: Pose[] = [];
  for (let i = 0; i < count; i++) {
    const q: number[] = [];
    for (let v = 0; v < sk.dof; v++) {
      const lo = Number.isFinite(sk.lower[v]) ? sk.lower[v] : -Math.PI, hi = Number.isFinite(sk.upper[v]) ? sk.upper[v] : Math.PI;
      q.push(lo + (hi - lo) * random());
    }
    sk.setQ(q);
    const E = sk.effectorFrame;
    // the effector's rotation row-major (the frame is column-major), and its roll, pitch, yaw
    const R = [[E[0], E[4], E[8]], [E[1], E[5], E[9]], [E[2], E[6], E[10]]];
    const rpy: Vec3 = [Math.atan2(R[2][1], R[2][2]), -Math.asin(Math.max(-1, Math.min(1, R[2][0]))), Math.atan2(R[1][0], R[0][0])];
    out.push({ q, target: [E[12], E[13], E[14]], rpy, rotation: R });
  }
  return out;
}

// ─────────────────────────────── the page ───────────────────────────────

const MIME: Record<string, string> = { '.html': 'text/html', '.js': 'text/javascript', '.css': 'text/css', '.json': 'application/json', '.svg': 'image/svg+xml', '.png': 'image/png', '.woff2': 'font/woff2', '.urdf': 'application/xml' };

/** A static server for the build (only files under `root`). */
function serve(root: string): Promise<{ server: Server; url: string }> {
  const server = createServer((req, res) => {
    const path = normalize(decodeURIComponent((req.url ?? '/').split('?')[0])).replace(/^(\.\.[/\\])+/, '');
    let file = join(root, path);
    if (existsSync(file) && statSync(file).isDirectory()) file = join(file, 'index.html');
    if (!file.startsWith(root) || !existsSync(file)) { res.writeHead(404); res.end(); return; }
    res.writeHead(200, { 'content-type': MIME[extname(file)] ?? 'application/octet-stream' });
    res.end(readFileSync(file));
  });
  return new Promise((resolve) => server.listen(0, '127.0.0.1', () => {
    const a = server.address();
    resolve({ server, url: `http://127.0.0.1:${typeof a === 'object' && a ? a.port : 0}` });
  }));
}

async function openPage(url: string, viewport = { width: 1280, height: 720 }): Promise<{ page: Page; close: () => Promise<void> }> {
  const executablePath = [process.env.CHROMIUM_PATH, '/usr/bin/chromium'].find((p) => p && existsSync(p));
  // the flags of playwright.config.ts: WebGL on SwiftShader without a GPU, QUIC off
  const browser = await chromium.launch({ executablePath, args: ['--use-angle=swiftshader', '--enable-unsafe-swiftshader', '--disable-quic', '--no-sandbox'] });
  const page = await browser.newPage({ viewport });
  // tsx compiles the functions handed to page.evaluate with esbuild's keepNames, which calls __name
  await page.addInitScript('globalThis.__name = (f) => f;');
  const errors: string[] = [];
  page.on('pageerror', (e) => errors.push(e.message));
  await page.goto(`${url}/index.html?chain=planar2&mode=ik`);
  await page.waitForFunction(() => typeof window.playground !== 'undefined');
  await page.evaluate(() => window.playground.ready);
  return { page, close: async () => { await browser.close(); if (errors.length) throw new Error(`page errors: ${errors.join('; ')}`); } };
}

interface ArmRecord { pose: number; reachedMs: number | null; error: number; orientationError: number; status: string; detail: string }

/**
 * Sets each pose with load() and waits, frame by frame, until it is reached or `limitMs` passes
 * (the page's clock, from just before the call). Several poses per evaluate (fewer round trips).
 */
async function runArm(page: Page, chain: string, poses: Pose[], limitMs: number): Promise<ArmRecord[]> {
  const out: ArmRecord[] = [];
  const batch = 25;
  for (let b = 0; b < poses.length; b += batch) {
    const chunk = poses.slice(b, b + batch).map((p) => ({ target: p.target, rpy: p.rpy }));
    const records = await page.evaluate(async ({ chain, chunk, limitMs, goal }) => {
      const rows: { reachedMs: number | null; error: number; orientationError: number; status: string; detail: string }[] = [];
      const frame = () => new Promise<number>((r) => requestAnimationFrame(r));
      for (const p of chunk) {
        const t0 = performance.now();
        let s = await window.playground.load({ chain, solver: 'dls', mode: 'ik', variant: 'enhanced', target: p.target, rpy: [p.rpy] });
        let reachedMs: number | null = null;
        for (;;) {
          if (s.error <= goal.position && s.orientationError <= goal.orientation) { reachedMs = performance.now() - t0; break; }
          if (performance.now() - t0 > limitMs) break;
          await frame();
          s = window.playground.state();
        }
        const detail = document.querySelector('[data-testid="status-detail"]')?.textContent ?? '';
        rows.push({ reachedMs, error: s.error, orientationError: s.orientationError, status: s.status, detail });
      }
      return rows;
    }, { chain, chunk, limitMs, goal: GOAL });
    records.forEach((r, k) => out.push({ pose: b + k, ...r }));
  }
  return out;
}

interface SnakeRecord { chain: string; solver: SolverName; target: Vec3; frames: number | null; frameMsMax: number; frameMsMean: number; wallMs: number | null; status: string; error: number }

/** One snake target: frames to reach it (advanceFrames one at a time, no drawing), then the wall time with the page's loop drawing. */
async function runSnake(page: Page, chain: string, solver: SolverName, target: Vec3, limitMs: number): Promise<SnakeRecord> {
  return page.evaluate(async ({ chain, solver, target, limitMs, tol }) => {
    const pg = window.playground;
    // frames: the page's loop stopped, one frame at a time, each timed
    await pg.load({ chain, solver, mode: 'ik', variant: 'enhanced' });
    pg.loop(false);
    pg.setTarget(target);
    let frames: number | null = null, max = 0, sum = 0, n = 0;
    for (let f = 1; f <= 600; f++) {
      const t = performance.now();
      pg.advanceFrames(1, { draw: false });
      const ms = performance.now() - t;
      max = Math.max(max, ms); sum += ms; n++;
      if (pg.state().error <= tol) { frames = f; break; }
    }
    // wall time: the page's own loop (drawing), from the default pose again
    await pg.load({ chain, solver, mode: 'ik', variant: 'enhanced' });
    pg.loop(true);
    const t0 = performance.now();
    pg.setTarget(target);
    let wallMs: number | null = null;
    for (;;) {
      await new Promise((r) => requestAnimationFrame(r));
      if (pg.state().error <= tol) { wallMs = performance.now() - t0; break; }
      if (performance.now() - t0 > limitMs) break;
    }
    const s = pg.state();
    return { chain, solver, target, frames, frameMsMax: max, frameMsMean: n ? sum / n : 0, wallMs, status: s.status, error: s.error };
  }, { chain, solver, target, limitMs, tol: GOAL.position });
}

interface FrameRecord { solver: SolverName; what: string; frameMs: number; medianMs: number; maxMs: number; frames: number; iterations: number }

/**
 * The frame time while live IK solves on snake1000, advanceFrames(1, { draw: false }) a frame:
 * - 'drag': the target moves 2 cm a frame along a circle of 0.3 m about `center` (setTarget), 20
 *   frames to warm up, then 60 measured;
 * - 'far': then the target jumps to `center` itself from the page's default pose, and 40 frames are
 *   measured while the solver works at full budget (CCD needs hundreds of sweeps to (2, 3, 1)).
 * stats().frameMs is smoothed (0.9 a frame), so the frames before a measurement are frames with
 * solving too; each advanceFrames call is also timed here (the median and the largest).
 */
async function runFrame(page: Page, solver: SolverName, center: Vec3, what: 'drag' | 'far'): Promise<FrameRecord> {
  return page.evaluate(async ({ solver, center, what }) => {
    const pg = window.playground;
    await pg.load({ chain: 'snake1000', solver, mode: 'ik', variant: 'enhanced', target: center });
    pg.loop(false);
    const at = (k: number): [number, number, number] => [center[0] + 0.3 * Math.cos(k / 15), center[1] + 0.3 * Math.sin(k / 15), center[2]];
    const times: number[] = [];
    let iterations = 0;
    const timed = (k: number, move: boolean) => {
      if (move) pg.setTarget(at(k));
      const before = pg.state().iteration;
      const t = performance.now();
      pg.advanceFrames(1, { draw: false });
      times.push(performance.now() - t);
      const after = pg.state().iteration;
      iterations += after >= before ? after - before : after;
    };
    for (let k = 0; k < 80; k++) timed(k, true);
    if (what === 'drag') times.splice(0, 20);
    else {
      // from the default pose to the far target
      await pg.load({ chain: 'snake1000', solver, mode: 'ik', variant: 'enhanced' });
      pg.loop(false);
      pg.setTarget(center);
      times.length = 0;
      iterations = 0;
      for (let k = 0; k < 40; k++) timed(k, false);
    }
    const frameMs = pg.stats().frameMs;
    pg.loop(true);
    const n = times.length;
    times.sort((a, b) => a - b);
    return { solver, what: `${what} (${center.join(', ')})`, frameMs, medianMs: times[n >> 1], maxMs: times[n - 1], frames: n, iterations: iterations / n };
  }, { solver, center, what });
}

// ─────────────────────────────── the command line ───────────────────────────────

interface CliRecord { chain: string; restarts: number; tolerance: number; poses: number; converged: number; share: number; medianUs: number; misses: number[] }

function runCli(chain: string, poses: Pose[], restarts: number, tolerance: number): CliRecord {
  const request = {
    chain, solver: 'dls', options: { variant: 'enhanced', restarts, tolerance, orientationTolerance: tolerance },
    targets: poses.map((p) => ({ position: p.target, rotation: p.rotation })),
  };
  const { output, code, message } = runCommand('ik', JSON.stringify(request));
  if (code !== 0) throw new Error(`kin ik: ${message}`);
  const results = (output as { results: { status: string; microseconds: number }[] }).results;
  const converged = results.filter((r) => r.status === 'converged').length;
  const us = results.map((r) => r.microseconds).sort((a, b) => a - b);
  const misses = results.flatMap((r, i) => (r.status === 'converged' ? [] : [i])).slice(0, 20);
  return { chain, restarts, tolerance, poses: poses.length, converged, share: converged / poses.length, medianUs: us[us.length >> 1], misses };
}

// ─────────────────────────────── the run ───────────────────────────────

const pct = (x: number) => `${(100 * x).toFixed(2)} %`;
const quantile = (xs: number[], q: number) => { const s = [...xs].sort((a, b) => a - b); return s.length ? s[Math.min(s.length - 1, Math.floor(q * s.length))] : NaN; };

export async function runLive(argv: string[]): Promise<void> {
  const args = parseLiveArgs(argv);
  const started = new Date();
  const load0 = loadavg()[0];
  const lines: string[] = [];
  const say = (l: string) => { lines.push(l); console.log(l); };
  const result: Record<string, unknown> = { started: started.toISOString(), args: { ...args, sections: [...args.sections] }, machine: { cpu: cpus()[0]?.model, cores: cpus().length, node: process.version } };
  say(`Live IK benchmark — ${started.toISOString()}; ${cpus()[0]?.model}, ${cpus().length} cores; node ${process.version}; load average ${load0.toFixed(1)}`);
  const commit = (() => { try { return execSync('git rev-parse --short HEAD', { cwd: ROOT_DIR, encoding: 'utf8' }).trim(); } catch { return '?'; } })();
  say(`commit ${commit}; viewport ${args.viewport.width}×${args.viewport.height}`);
  result.commit = commit;

  const needsPage = args.sections.has('arms') || args.sections.has('snake') || args.sections.has('frame');
  let server: Server | null = null;
  let page: Page | null = null;
  let close: (() => Promise<void>) | null = null;
  if (needsPage) {
    const dist = args.dist ?? join(tmpdir(), 'kp-live-dist');
    if (args.build) {
      process.stderr.write(`[live] vite build → ${dist} … `);
      execSync(`npx vite build --outDir ${dist} --emptyOutDir`, { cwd: ROOT_DIR, stdio: 'pipe', env: { ...process.env, VITE_CONFIG_NATIVE_IGNORE_WARNING: 'true' } });
      process.stderr.write('done\n');
    }
    const s = await serve(dist);
    server = s.server;
    ({ page, close } = await openPage(s.url, args.viewport));
  }

  try {
    if (args.sections.has('arms') && page) {
      const arms: Record<string, unknown>[] = [];
      say(`\nArms: ${args.poses} random reachable 6-D poses each (seed ${args.seed}), DLS enhanced, live IK from the page's default pose; reached = ≤ 1 mm and ≤ 0.01 rad within 1 s`);
      say('| arm | reached within 1 s | median ms | 99th percentile ms | slowest ms | reached by a recovery | not reached |');
      say('|---|---:|---:|---:|---:|---:|---|');
      for (const [a, chain] of args.arms.entries()) {
        const poses = randomPoses(chain, args.poses, args.seed + a);
        // warm-up: a page that has run a while (its code compiled), on other poses, not counted
        if (args.warmup > 0) await runArm(page, chain, randomPoses(chain, args.warmup, args.seed + 500 + a), GOAL.reachMs);
        const t = Date.now();
        const records = await runArm(page, chain, poses, GOAL.reachMs);
        const reached = records.filter((r) => r.reachedMs !== null && r.reachedMs <= GOAL.reachMs);
        const times = reached.map((r) => r.reachedMs!);
        const recovered = records.filter((r) => r.reachedMs !== null && /^reached by/.test(r.detail));
        const missed = records.filter((r) => r.reachedMs === null);
        say(`| ${chain} | ${pct(reached.length / records.length)} (${reached.length}/${records.length}) | ${quantile(times, 0.5).toFixed(1)} | ${quantile(times, 0.99).toFixed(1)} | ${Math.max(...times).toFixed(0)} | ${recovered.length} | ${missed.slice(0, 3).map((r) => `#${r.pose} ${r.error.toExponential(1)} m ${r.status}${r.detail ? ` (${r.detail})` : ''}`).join('; ')} |`);
        const stages = { continuation: recovered.filter((r) => r.detail.includes('continuing')).length, nullSpace: recovered.filter((r) => r.detail.includes('null space')).length, restart: recovered.filter((r) => r.detail.includes('restart')).length };
        arms.push({ chain, poses: records.length, reached: reached.length, share: reached.length / records.length, medianMs: quantile(times, 0.5), p99Ms: quantile(times, 0.99), maxMs: Math.max(...times), recovered: stages, seconds: (Date.now() - t) / 1000, missed: missed.slice(0, 20) });
      }
      result.arms = arms;
    }

    if (args.sections.has('snake') && page) {
      const snakes: SnakeRecord[] = [];
      say(`\nSnakes: live IK, enhanced variant, target set from the page's default pose; frames with each frame's own work ≤ 8 ms (s at 60 frames/s), and wall time with the page drawing (headless, software renderer)`);
      say('| chain | solver | target | frames (s at 60/s) | largest frame ms | wall ms (drawing) | status |');
      say('|---|---|---|---:|---:|---:|---|');
      for (const chain of ['snake1000', 'snake100']) {
        const targets: Vec3[] = [[2, 3, 1], ...loadTargets(chain).reachable.slice(0, args.snakeTargets).map((t) => t.position)];
        for (const solver of SNAKE_SOLVERS) {
          for (const target of targets) {
            const r = await runSnake(page, chain, solver, target, 5000);
            snakes.push(r);
            say(`| ${chain} | ${solver} | (${target.map((x) => x.toFixed(2)).join(', ')}) | ${r.frames === null ? 'not in 600' : `${r.frames} (${(r.frames / 60).toFixed(2)} s)`} | ${r.frameMsMax.toFixed(1)} | ${r.wallMs === null ? '> 5000' : r.wallMs.toFixed(0)} | ${r.status} |`);
          }
        }
      }
      result.snake = snakes;
    }

    if (args.sections.has('frame') && page) {
      const frames: FrameRecord[] = [];
      say('\nFrame time on snake1000 (advanceFrames(1, { draw: false }) a frame): following a drag (the target 2 cm further each frame; 60 frames), and solving toward a far target from the default pose (40 frames); stats().frameMs at the end, each call timed');
      say('| solver | case | frameMs | median ms | largest ms | iterations a frame |');
      say('|---|---|---:|---:|---:|---:|');
      for (const solver of SNAKE_SOLVERS) {
        for (const [center, what] of [[[1.5, 2.5, 1], 'drag'], [[2, 3, 1], 'far'], [[-2, 1, 2], 'far']] as [Vec3, 'drag' | 'far'][]) {
          const r = await runFrame(page, solver, center, what);
          frames.push(r);
          say(`| ${solver} | ${r.what} | ${r.frameMs.toFixed(2)} | ${r.medianMs.toFixed(2)} | ${r.maxMs.toFixed(1)} | ${r.iterations.toFixed(1)} |`);
        }
      }
      result.frame = frames;
    }
  } finally {
    if (close) await close();
    server?.close();
  }

  if (args.sections.has('cli')) {
    const cli: CliRecord[] = [];
    say(`\nCommand line: kin ik, DLS enhanced with restarts, from zeros, on ${args.cliPoses} poses per arm not seen before (seed ${args.seed + 1000})`);
    say('| arm | restarts | tolerance | converged | median µs |');
    say('|---|---:|---:|---:|---:|');
    for (const [a, chain] of args.arms.entries()) {
      const poses = randomPoses(chain, args.cliPoses, args.seed + 1000 + a);
      for (const restarts of [20, 100]) {
        for (const tolerance of [1e-3, 1e-5]) {
          const r = runCli(chain, poses, restarts, tolerance);
          cli.push(r);
          say(`| ${chain} | ${restarts} | ${tolerance} | ${pct(r.share)} (${r.converged}/${r.poses}) | ${r.medianUs.toFixed(0)} |`);
        }
      }
    }
    result.cli = cli;
  }

  const load1 = loadavg()[0];
  say(`\nload average ${load0.toFixed(1)} at the start, ${load1.toFixed(1)} at the end; ${((Date.now() - started.getTime()) / 1000).toFixed(0)} s`);
  result.loadAverage = [load0, load1];
  result.seconds = (Date.now() - started.getTime()) / 1000;
  result.goals = GOAL;
  mkdirSync(dirname(args.out), { recursive: true });
  writeFileSync(args.out, JSON.stringify(result, null, 1));
  writeFileSync(args.out.replace(/\.json$/, '.md'), lines.join('\n') + '\n');
  console.log(`wrote ${args.out} and ${args.out.replace(/\.json$/, '.md')}`);
}

if (process.argv[1] && /bench[/\\]live\.ts$/.test(process.argv[1])) {
  runLive(process.argv.slice(2)).catch((e: unknown) => {
    console.error(e instanceof Error ? e.stack ?? e.message : String(e));
    process.exit(1);
  });
}
