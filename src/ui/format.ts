/** The playground's number formatting: the kit's (src/ui/kit/format.ts, shared with the lessons) and its status words. */
export { num, fixed, plain, deg, vec, SUB_DIGITS } from './kit/format';

export const STATUS_TEXT: Record<string, string> = {
  ready: 'ready',
  iterating: 'iterating',
  converged: 'converged',
  stalled: 'stalled',
  'max-iterations': 'iteration cap',
  unreachable: 'out of reach',
  fk: 'forward kinematics',
};
