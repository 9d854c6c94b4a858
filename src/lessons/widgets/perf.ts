/**
 * Performance (lesson 9): time per iteration of the core's solvers on long chains (up to the
 * 1000-joint snake), measured here, in this browser, on reachable targets from the straight start.
 * Runs only when asked (a button), in small slices so that the page stays responsive.
 */
import type { MountWidget } from '../runtime/widgetApi';
import { cfgList, cfgNumber } from '../runtime/widgetApi';
import { h } from '../../ui/kit/dom';
import { button } from '../runtime/controls';
import { fmt } from '../../ui/kit/format';
import { loadChain } from '../runtime/chains';
import { solverFor, SOLVER_LABELS } from '../runtime/solvers';
import { Skeleton } from '../../core/chain/skeleton';
import { makeProblem, maxPositionError } from '../../core/ik/goals';
import { withDefaults, mulberry32, randomConfiguration } from '../../core/ik/solve';
import type { SolverName } from '../../core/ik/types';

const nextFrame = () => new Promise<void>((resolve) => setTimeout(resolve, 0));

export const mount: MountWidget = ({ mount: el, config, setState }) => {
  const chains = cfgList(config, 'chains') ?? ['planar10', 'snake100', 'snake1000'];
  const solvers = (cfgList(config, 'solvers') ?? ['ccd', 'fabrik', 'dls']) as SolverName[];
  const maxIterations = cfgNumber(config, 'iterations', 100);
  const table = h('table', {});
  const status = h('p', { class: 'widget-note', 'aria-live': 'polite' }, `Press Measure to time ${solvers.length} solvers, each in its lecture variant, on ${chains.join(', ')} (a few seconds).`);
  const measure = button('Measure', () => void run(), { class: 'primary' });
  el.append(h('div', { class: 'widget-toolbar' }, measure), status, h('div', { class: 'table-scroll', tabindex: 0 }, table));
  let cancelled = false;

  function header(): void {
    table.replaceChildren(h('thead', {}, h('tr', {}, ...['Chain', 'joints', 'Solver', 'reached (3 targets)', 'iterations (median)', 'time per iteration (median trial)', 'per joint'].map((c) => h('th', { scope: 'col' }, c)))), h('tbody'));
  }

  async function run(): Promise<void> {
    measure.disabled = true;
    header();
    const body = table.tBodies[0];
    let done = 0;
    for (const name of chains) {
      const description = await loadChain(name);
      for (const solverName of solvers) {
        if (cancelled) return;
        status.textContent = `Timing ${SOLVER_LABELS[solverName]} on ${name}…`;
        await nextFrame();
        let solver;
        try { solver = solverFor(solverName); } catch (error) {
          body.append(h('tr', {}, h('th', { scope: 'row' }, name), h('td', { class: 'num' }, '—'), h('td', {}, SOLVER_LABELS[solverName]), h('td', { colspan: 4 }, (error as Error).message)));
          continue;
        }
        const sk = new Skeleton(description);
        const options = withDefaults({ maxIterations }); // the lecture variant
        const random = mulberry32(7);
        let reached = 0;
        const iterationCounts: number[] = [];
        const perIterationTimes: number[] = [];
        // trial 0 warms up (the first calls of a function run before the JIT has compiled it, and a
        // workspace fills its caches on its first step); trials 1–3 are timed
        for (let trial = 0; trial < 4; trial++) {
          // a reachable target: the effector of a random pose; then solve from the straight pose
          const problem = makeProblem(sk, [{ position: [0, 0, 0] }]);
          randomConfiguration(problem, random);
          problem.goals[0].position.set(sk.effectorFrame.subarray(12, 15));
          sk.q.fill(0); sk.forward();
          const ws = solver.createWorkspace(problem, options);
          let it = 0;
          const t = performance.now();
          while (it < maxIterations && maxPositionError(problem) > options.tolerance) { solver.step(problem, ws, options); it++; }
          const elapsed = performance.now() - t;
          if (trial > 0) {
            iterationCounts.push(it);
            if (it > 0) perIterationTimes.push((1000 * elapsed) / it);
            if (maxPositionError(problem) <= options.tolerance) reached++;
          }
          await nextFrame();
        }
        iterationCounts.sort((a, b) => a - b);
        perIterationTimes.sort((a, b) => a - b);
        // the median trial's time per iteration, µs
        const perIteration = perIterationTimes.length ? perIterationTimes[Math.floor(perIterationTimes.length / 2)] : 0;
        body.append(h('tr', {},
          h('th', { scope: 'row' }, name), h('td', { class: 'num' }, String(sk.jointCount)), h('td', {}, SOLVER_LABELS[solverName]),
          h('td', { class: 'num' }, `${reached} of 3`), h('td', { class: 'num' }, String(iterationCounts[1])),
          h('td', { class: 'num' }, perIteration >= 1000 ? `${fmt(perIteration / 1000, 2)} ms` : `${fmt(perIteration, 1)} µs`),
          h('td', { class: 'num' }, `${fmt(perIteration / sk.jointCount, perIteration / sk.jointCount < 10 ? 2 : 0)} µs`)));
        done++;
        setState(`measured=${done}`);
      }
    }
    status.textContent = 'Done. Times vary from run to run and machine to machine; compare within one table. A frame at 60 Hz lasts 16.7 ms.';
    measure.disabled = false;
  }

  header();
  setState('measured=0');
  return { destroy() { cancelled = true; el.replaceChildren(); }, run: () => run() };
};
