/**
 * The wording of the chain validator's messages (./validate.ts): quoting, describing a value in a few
 * words, "did you mean" suggestions (edit distance). No knowledge of the chain format.
 */

/** One character of JSON text, shown in backticks (a quote inside quotes would read badly). */
export function ch(c: string): string {
  return `\`${c}\``;
}

/** A string in double quotes, shortened past 60 characters. */
export function quote(s: string): string {
  return JSON.stringify(s.length > 60 ? `${s.slice(0, 57)}…` : s);
}

export function formatCount(n: number): string {
  return String(n).replace(/\B(?=(\d{3})+(?!\d))/g, ',');
}

/** A short, readable description of any value, for "got …" (never "undefined" or "[object Object]"). */
export function describe(v: unknown, depth = 0): string {
  if (v === undefined) return depth === 0 ? 'nothing' : 'empty';
  if (v === null) return 'null';
  switch (typeof v) {
    case 'number':
      return String(v);
    case 'string':
      return quote(v);
    case 'boolean':
      return String(v);
    case 'bigint':
      return `the big integer ${String(v)}`;
    case 'function':
      return 'a function';
    case 'symbol':
      return 'a symbol';
  }
  if (Array.isArray(v)) {
    if (v.length === 0) return depth === 0 ? 'an empty list []' : '[]';
    if (depth >= 2) return '[…]';
    const shown: string[] = [];
    for (let k = 0; k < Math.min(v.length, 6); k++) shown.push(describe(v[k], depth + 1));
    if (v.length > 6) shown.push(`… ${formatCount(v.length)} items in all`);
    return `[${shown.join(', ')}]`;
  }
  if (ArrayBuffer.isView(v)) return `a ${v.constructor?.name ?? 'typed array'}`;
  if (depth > 0) return '{…}';
  let keys: string[] = [];
  try {
    keys = Object.keys(v as object);
  } catch {
    return 'an object';
  }
  if (keys.length === 0) return 'an empty object {}';
  const shown = keys.slice(0, 5).map(quote).join(', ');
  return `an object with ${shown}${keys.length > 5 ? `, … (${formatCount(keys.length)} fields)` : ''}`;
}

/** The candidate within edit distance 2 (1 for short words) of `word`, if exactly one is closest. */
export function closest(word: string, candidates: readonly string[]): string | undefined {
  const w = word.toLowerCase();
  const limit = w.length <= 4 ? 1 : 2;
  let best: string | undefined;
  let bestD = limit + 1;
  for (const c of candidates) {
    if (Math.abs(c.length - w.length) > limit) continue;
    const d = editDistance(w, c.toLowerCase(), limit);
    if (d < bestD) {
      bestD = d;
      best = c;
    }
  }
  return best;
}

/** Levenshtein distance, giving up (returning limit + 1) once it must exceed `limit`. */
function editDistance(a: string, b: string, limit: number): number {
  if (a === b) return 0;
  let prev = new Array<number>(b.length + 1);
  let cur = new Array<number>(b.length + 1);
  for (let j = 0; j <= b.length; j++) prev[j] = j;
  for (let i = 1; i <= a.length; i++) {
    cur[0] = i;
    let rowMin = cur[0];
    for (let j = 1; j <= b.length; j++) {
      const cost = a.charCodeAt(i - 1) === b.charCodeAt(j - 1) ? 0 : 1;
      cur[j] = Math.min(prev[j] + 1, cur[j - 1] + 1, prev[j - 1] + cost);
      if (cur[j] < rowMin) rowMin = cur[j];
    }
    if (rowMin > limit) return limit + 1;
    [prev, cur] = [cur, prev];
  }
  return prev[b.length];
}

/** A value a student gave, as a message quotes it: a string (its first 40 characters) quoted, a number, boolean, null or undefined as written, else its kind. */
export function describeValue(v: unknown): string {
  if (typeof v === 'string') return JSON.stringify(v.slice(0, 40));
  if (typeof v === 'number' || typeof v === 'boolean' || v === null || v === undefined) return String(v);
  return Array.isArray(v) ? 'a list' : typeof v;
}

export function endSentence(s: string): string {
  return /[.!?]$/.test(s) ? s : `${s}.`;
}

// ---------------------------------------------------------------------------------------------
// The chain

export function numericStringHint(v: unknown): string {
  return typeof v === 'string' && v.trim() !== '' && Number.isFinite(Number(v)) ? ' (numbers must not be in quotes)' : '';
}
