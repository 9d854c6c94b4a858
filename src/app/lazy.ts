/**
 * What the playground's first frame does not need, loaded as a chunk of its own (dynamic import in
 * ./page/lazyPanels.ts) right after that frame: the chain editor, the race set-up, and the panels
 * that start closed (Jacobian, Target, Trace, Scene). Their sections' headings are on the page from
 * the start; their contents arrive with this chunk. The chunk is built into dist/assets, so it
 * works offline.
 */
export { ChainEditor } from '../ui/chainEditor';
export { RacePanel, SceneOptions } from '../ui/scenePanels';
export { JacobianPanel } from '../ui/jacobianPanel';
export { TargetPanel } from '../ui/targetPanel';
export { TracePanel } from '../ui/trace';
