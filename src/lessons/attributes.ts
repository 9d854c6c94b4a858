/**
 * The settings on a lesson's container line, e.g.
 *   ::: widget ccd chain=planar3 target="1.2, 1.5, 0" panels=trace,formula
 * Words without "=" are positional (the widget type here); values may be bare, "double-quoted" or
 * 'single-quoted'. Pure string handling, shared by the build (src/lessons/build) and the page: a race
 * widget's entries are parsed with it in the browser (raceEntries.ts), so it lives outside build/.
 */
interface ParsedAttributes {
  positional: string[];
  named: Record<string, string>;
}

class AttributeError extends Error {}

export function parseAttributes(text: string): ParsedAttributes {
  const positional: string[] = [];
  const named: Record<string, string> = {};
  let i = 0;
  const n = text.length;
  while (i < n) {
    while (i < n && /\s/.test(text[i])) i++;
    if (i >= n) break;
    let key = '';
    while (i < n && !/[\s="']/.test(text[i])) key += text[i++];
    if (text[i] === '=') {
      i++;
      let value = '';
      const quote = text[i];
      if (quote === '"' || quote === "'") {
        i++;
        const end = text.indexOf(quote, i);
        if (end < 0) throw new AttributeError(`the value of ${key} opens a ${quote} quote that never closes`);
        value = text.slice(i, end);
        i = end + 1;
      } else {
        while (i < n && !/\s/.test(text[i])) value += text[i++];
      }
      if (!key) throw new AttributeError(`a setting "=${value}" has no name`);
      if (key in named) throw new AttributeError(`the setting ${key} is given twice`);
      named[key] = value;
    } else if (key) {
      positional.push(key);
    } else {
      throw new AttributeError(`unexpected ${text[i]} at "${text.slice(i, i + 20)}" (quote a value after name=)`);
    }
  }
  return { positional, named };
}

/** "1, 2.5,-3" → [1, 2.5, -3]; throws on anything that is not a finite number. */
export function parseNumberList(value: string, what: string): number[] {
  const parts = value.split(/[\s,]+/).filter((p) => p.length > 0);
  return parts.map((p) => {
    const x = parseNumberWithPi(p);
    if (!Number.isFinite(x)) throw new AttributeError(`${what}: "${p}" is not a number`);
    return x;
  });
}

/** A number, allowing "pi", "-pi/2", "2pi/3", "90deg" for the teacher's convenience. */
export function parseNumberWithPi(text: string): number {
  const t = text.trim();
  const deg = /^(-?[\d.]+(?:e-?\d+)?)deg$/i.exec(t);
  if (deg) return (Number(deg[1]) * Math.PI) / 180;
  const pi = /^(-)?([\d.]*)\s*pi(?:\/([\d.]+))?$/i.exec(t);
  if (pi) {
    const sign = pi[1] ? -1 : 1;
    const k = pi[2] ? Number(pi[2]) : 1;
    const d = pi[3] ? Number(pi[3]) : 1;
    return (sign * k * Math.PI) / d;
  }
  if (t === '' || !/^[-+]?(\d+\.?\d*|\.\d+)(e[-+]?\d+)?$/i.test(t)) return NaN;
  return Number(t);
}
