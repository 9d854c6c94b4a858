/** Number formatting for readouts: fixed significant digits, a real minus sign, degrees for angles. */

const MINUS = '\u2212';

/** x with `digits` significant digits (scientific below 1e-4 and above 1e6). */
export function num(x: number, digits = 3): string {
  if (Number.isNaN(x)) return '—';
  if (x === Infinity) return '∞';
  if (x === -Infinity) return `${MINUS}∞`;
  const a = Math.abs(x);
  let s: string;
  if (a === 0) s = '0';
  else if (a < 1e-4 || a >= 1e6) s = x.toExponential(Math.max(0, digits - 1)).replace('e', '×10^').replace(/\^\+?(-?)(\d+)/, (_m, sg, d) => `${sg ? '⁻' : ''}${supDigits(d)}`);
  else s = x.toFixed(Math.max(0, digits - 1 - Math.floor(Math.log10(a))));
  return s.replace(/^-/, MINUS);
}

/** Plain decimals with a fixed number of places (tables). */
export function fixed(x: number, places = 3): string {
  if (!Number.isFinite(x)) return num(x);
  const s = x.toFixed(places);
  return (/^-0\.?0*$/.test(s) ? s.slice(1) : s).replace(/^-/, MINUS);
}

/** A plain machine-readable number for data-testid readouts (parseFloat-able). */
export function plain(x: number, digits = 4): string {
  if (!Number.isFinite(x)) return String(x);
  return String(Number(x.toPrecision(digits)));
}

export function deg(rad: number, places = 1): string {
  return `${fixed((rad * 180) / Math.PI, places)}°`;
}

export function vec(v: ArrayLike<number>, places = 3, max = 6, scale = 1): string {
  const parts: string[] = [];
  for (let i = 0; i < Math.min(v.length, max); i++) parts.push(fixed(v[i] * scale, places));
  if (v.length > max) parts.push(`… ${v.length - max} more`);
  return `(${parts.join(', ')})`;
}

const SUP: Record<string, string> = { '0': '⁰', '1': '¹', '2': '²', '3': '³', '4': '⁴', '5': '⁵', '6': '⁶', '7': '⁷', '8': '⁸', '9': '⁹' };
function supDigits(d: string): string { return d.replace(/^0+(?=\d)/, '').split('').map((c) => SUP[c] ?? c).join(''); }

export const SUB_DIGITS = (n: number) => String(n).split('').map((c) => '₀₁₂₃₄₅₆₇₈₉'[Number(c)] ?? c).join('');

export const STATUS_TEXT: Record<string, string> = {
  ready: 'ready',
  iterating: 'iterating',
  converged: 'converged',
  stalled: 'stalled',
  'max-iterations': 'iteration cap',
  unreachable: 'out of reach',
  fk: 'forward kinematics',
};
