// The wording of the playground's messages: the parts several rooms put into their sentences.

/** "the solver needs a chain of two links" → "The solver needs a chain of two links." */
export function capitalise(s: string): string { return s ? s[0].toUpperCase() + s.slice(1) + (/[.!?]$/.test(s) ? '' : '.') : s; }

/** A bound or a size in a message: three significant digits, no trailing zeros (12.5, 0.001). */
export function formatNum(x: number): string { return Number(x.toPrecision(3)).toString(); }

/** A value that should have been three numbers, as the message quotes it: its first four entries. */
export function describeVec(v: unknown): string {
  if (!v || typeof v !== 'object' || !('length' in (v as object))) return String(v);
  const a = Array.from(v as ArrayLike<unknown>).slice(0, 4);
  return `[${a.map((x) => (typeof x === 'number' ? String(x) : JSON.stringify(x) ?? String(x))).join(', ')}]`;
}
