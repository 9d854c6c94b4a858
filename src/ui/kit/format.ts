/**
 * Number formatting for the playground's readouts and the lessons' widgets alike: a real minus sign
 * (U+2212), no "−0", degrees for angles, powers of ten with superscript exponents.
 */

const MINUS = '\u2212';

const SUPERSCRIPT: Record<string, string> = { '-': '⁻', '0': '⁰', '1': '¹', '2': '²', '3': '³', '4': '⁴', '5': '⁵', '6': '⁶', '7': '⁷', '8': '⁸', '9': '⁹' };

/** "10⁻⁴" (log-scale axis labels, and the exponent of `num` and `sci`). */
export function power10(exponent: number): string {
  return `10${[...String(exponent)].map((c) => SUPERSCRIPT[c]).join('')}`;
}

/** x with `digits` significant digits (scientific, "1.23×10⁻⁵", below 1e-4 and from 1e6). NaN is "—". */
export function num(x: number, digits = 3): string {
  if (Number.isNaN(x)) return '—';
  if (x === Infinity) return '∞';
  if (x === -Infinity) return `${MINUS}∞`;
  const a = Math.abs(x);
  let s: string;
  if (a === 0) s = '0';
  else if (a < 1e-4 || a >= 1e6) {
    const [mantissa, exponent] = x.toExponential(Math.max(0, digits - 1)).split('e');
    s = `${mantissa}×${power10(Number(exponent))}`;
  } else s = x.toFixed(Math.max(0, digits - 1 - Math.floor(Math.log10(a))));
  return s.replace(/^-/, MINUS);
}

/** Plain decimals with a fixed number of places (tables, readouts). NaN is "—". */
export function fixed(x: number, places = 3): string {
  if (!Number.isFinite(x)) return num(x);
  const s = x.toFixed(places);
  return (/^-0\.?0*$/.test(s) ? s.slice(1) : s).replace(/^-/, MINUS);
}

/** The lessons' readouts: `fixed`, except that NaN is spelled "NaN" (a code lab can return it). */
export function fmt(x: number, digits = 3): string {
  return Number.isNaN(x) ? 'NaN' : fixed(x, digits);
}

/** Degrees from radians, formatted: "45.0°". */
export function deg(rad: number, places = 1): string {
  return `${fixed((rad * 180) / Math.PI, places)}°`;
}

/** A plain machine-readable number for data-testid readouts (parseFloat-able). */
export function plain(x: number, digits = 4): string {
  if (!Number.isFinite(x)) return String(x);
  return String(Number(x.toPrecision(digits)));
}

/** A vector "(0.100, −0.200, …)", at most `max` entries shown. */
export function vec(v: ArrayLike<number>, places = 3, max = 6, scale = 1): string {
  const parts: string[] = [];
  for (let i = 0; i < Math.min(v.length, max); i++) parts.push(fixed(v[i] * scale, places));
  if (v.length > max) parts.push(`… ${v.length - max} more`);
  return `(${parts.join(', ')})`;
}

/** For errors that span many orders of magnitude: plain decimals from 0.01 to 999 ("0.124", "4.06"),
 * powers of ten outside ("2.22×10⁻⁴", "10⁻⁸"), with `digits` digits after the first. */
export function sci(x: number, digits = 2): string {
  if (!Number.isFinite(x)) return fmt(x);
  if (x === 0) return '0';
  const [mantissa, exponentText] = x.toExponential(digits).split('e');
  const exponent = Number(exponentText);
  if (exponent >= -2 && exponent <= 2) return fmt(Number(x.toPrecision(digits + 1)), Math.max(0, digits - exponent));
  const m = mantissa.replace('-', MINUS);
  return m === '1' ? power10(exponent) : m === `${MINUS}1` ? `${MINUS}${power10(exponent)}` : `${m}×${power10(exponent)}`;
}

/** "₁₂" (subscript digits: θ₁, J₁₂). */
export const SUB_DIGITS = (n: number) => String(n).split('').map((c) => '₀₁₂₃₄₅₆₇₈₉'[Number(c)] ?? c).join('');
