/**
 * Counting degrees of freedom (lesson 3): pick a chain and read its joints with their DoF and the
 * total (the core's JOINT_DOF and Skeleton.dof), or build a chain of your own from joint types.
 */
import type { MountWidget } from '../runtime/widgetApi';
import { cfgList } from '../runtime/widgetApi';
import { h } from '../../ui/kit/dom';
import { button, select } from '../runtime/controls';
import { loadSkeleton } from '../runtime/chains';
import { JOINT_DOF, JOINT_TYPES, type JointType } from '../../core/chain/types';

export const mount: MountWidget = async ({ mount: el, config, setState, setLive }) => {
  const chains = cfgList(config, 'chains') ?? ['planar3', 'joint-gallery', 'humanoid', 'puma560'];
  const table = h('table', {});
  const total = h('p', { class: 'dof-total' });
  const built: JointType[] = [];
  const builtList = h('ol', { class: 'dof-built' });
  const builtTotal = h('p', { class: 'dof-total', 'aria-live': 'polite' });
  let current = chains[0];

  const chainSelect = select('Chain', chains.map((c) => [c, c]), current, (v) => { current = v; void show(); });
  el.append(
    h('div', { class: 'widget-row' }, chainSelect.root),
    h('div', { class: 'table-scroll dof-table', tabindex: 0 }, table),
    total,
    h('p', { class: 'widget-title' }, 'Build your own'),
    h('div', { class: 'widget-toolbar', role: 'group', 'aria-label': 'Add a joint' },
      ...JOINT_TYPES.map((t) => button(`+ ${t}`, () => { built.push(t); showBuilt(); }))),
    builtList,
    builtTotal,
    h('div', { class: 'widget-toolbar' }, button('Remove the last joint', () => { built.pop(); showBuilt(); }), button('Clear', () => { built.length = 0; showBuilt(); })),
  );

  async function show(): Promise<void> {
    const sk = await loadSkeleton(current);
    table.replaceChildren(
      h('thead', {}, h('tr', {}, ...['Joint', 'Type', 'DoF', 'Variables', 'Limits'].map((c) => h('th', { scope: 'col' }, c)))),
      h('tbody', {}, ...sk.jointNames.map((name, i) => {
        const vars = sk.variableNames.filter((_, v) => sk.variableJoint[v] === i).map((n) => n.split('.')[1]);
        const limited = vars.some((_, k) => Number.isFinite(sk.lower[sk.qOffset[i] + k]) || Number.isFinite(sk.upper[sk.qOffset[i] + k]));
        return h('tr', {}, h('th', { scope: 'row' }, name), h('td', {}, sk.jointTypes[i]), h('td', { class: 'num' }, String(JOINT_DOF[sk.jointTypes[i]])), h('td', {}, vars.join(', ') || '—'), h('td', {}, vars.length ? (limited ? 'yes' : 'none') : '—'));
      })),
    );
    total.textContent = `${sk.name}: ${sk.jointCount} joints, ${sk.dof} degrees of freedom in all (${sk.effectorCount} effector${sk.effectorCount === 1 ? '' : 's'}).`;
    setLive('dof', String(sk.dof));
    setState(`chain=${current};dof=${sk.dof};built=${built.length}`);
  }

  function showBuilt(): void {
    builtList.replaceChildren(...built.map((t) => h('li', {}, `${t}: ${JOINT_DOF[t]} DoF`)));
    const sum = built.reduce((n, t) => n + JOINT_DOF[t], 0);
    builtTotal.textContent = built.length ? `Your chain: ${built.length} joint${built.length === 1 ? '' : 's'}, ${sum} degrees of freedom.${sum > 6 ? ' More than 6: redundant for placing an effector in space (there are many ways to reach one pose).' : ''}` : 'Add joints to count their degrees of freedom.';
    setState(`chain=${current};built=${built.length};sum=${sum}`);
  }

  showBuilt();
  await show();
  return { destroy() { el.replaceChildren(); } };
};
