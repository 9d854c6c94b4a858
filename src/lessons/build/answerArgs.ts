/** Reading a computation's key=value arguments (build/answers.ts). */
import { parseNumberList, parseNumberWithPi } from '../attributes';
import { AnswerError, type Args } from './answerTypes';

export function num(args: Args, key: string, fallback?: number): number {
  const raw = args[key];
  if (raw === undefined) {
    if (fallback !== undefined) return fallback;
    throw new AnswerError(`needs ${key}=…`);
  }
  const x = parseNumberWithPi(raw);
  if (!Number.isFinite(x)) throw new AnswerError(`${key}="${raw}" is not a number`);
  return x;
}

export function nums(args: Args, key: string): number[] {
  if (args[key] === undefined) throw new AnswerError(`needs ${key}="…"`);
  return parseNumberList(args[key], key);
}

export function angleOut(args: Args, radians: number): number {
  return args.unit === 'deg' ? (radians * 180) / Math.PI : radians;
}

export function pick<T>(list: readonly T[], which: string | undefined, what: string): T {
  if (list.length === 0) throw new AnswerError(`${what}: no solution`);
  if (which === undefined) {
    if (list.length > 1) throw new AnswerError(`${what} has ${list.length} solutions: say pick=first, pick=last or pick=<index>`);
    return list[0];
  }
  if (which === 'first') return list[0];
  if (which === 'last') return list[list.length - 1];
  const i = Number(which);
  if (!Number.isInteger(i) || i < 0 || i >= list.length) throw new AnswerError(`pick=${which}: there are ${list.length} solutions`);
  return list[i];
}
