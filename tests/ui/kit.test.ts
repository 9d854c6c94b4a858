/**
 * The kit shared by the playground and the lessons (src/ui/kit): its number formatting and the plot
 * core's scales, ticks and thinning. Pure functions, so they run in Node.
 */
import { describe, expect, it } from 'vitest';
import { deg, fixed, fmt, num, plain, power10, sci, SUB_DIGITS, vec } from '../../src/ui/kit/format';
import { decades, linearScale, niceTicks, thinned, tickLabel } from '../../src/ui/kit/plot';

const MINUS = '\u2212';

describe('kit format', () => {
  it('num: significant digits, a real minus, powers of ten outside [1e-4, 1e6)', () => {
    expect(num(0.123456)).toBe('0.123');
    expect(num(-12.3456, 4)).toBe(`${MINUS}12.35`);
    expect(num(1.23e-5)).toBe('1.23×10⁻⁵');
    expect(num(-4.5e7, 2)).toBe(`${MINUS}4.5×10⁷`);
    expect(num(2e-12, 1)).toBe('2×10⁻¹²');
    expect(num(0)).toBe('0');
    expect(num(NaN)).toBe('—');
    expect(num(-Infinity)).toBe(`${MINUS}∞`);
  });

  it('fixed and fmt: no "−0", NaN as a dash in the playground and as NaN in the lessons', () => {
    expect(fixed(-0.0004, 3)).toBe('0.000');
    expect(fixed(-1.5, 2)).toBe(`${MINUS}1.50`);
    expect(fmt(-0.0004, 3)).toBe('0.000');
    expect(fmt(2.25, 1)).toBe((2.25).toFixed(1));
    expect(fixed(NaN)).toBe('—');
    expect(fmt(NaN)).toBe('NaN');
    expect(fmt(Infinity)).toBe('∞');
    expect(fmt(-Infinity)).toBe(`${MINUS}∞`);
  });

  it('deg, plain, vec, subscripts', () => {
    expect(deg(Math.PI / 4)).toBe('45.0°');
    expect(deg(-Math.PI, 0)).toBe(`${MINUS}180°`);
    expect(plain(0.000123456)).toBe('0.0001235');
    expect(Number.parseFloat(plain(-3.14159, 3))).toBe(-3.14);
    expect(vec([1, -2, 3], 1)).toBe(`(1.0, ${MINUS}2.0, 3.0)`);
    expect(vec([1, 2, 3, 4], 0, 2)).toBe('(1, 2, … 2 more)');
    expect(SUB_DIGITS(12)).toBe('₁₂');
  });

  it('sci: decimals from 0.01 to 999, powers of ten outside, a bare power for a mantissa of exactly 1', () => {
    expect(sci(0.1234)).toBe('0.123');
    expect(sci(4.056)).toBe('4.06');
    expect(sci(2.2222e-4)).toBe('2.22×10⁻⁴');
    expect(sci(1e-8)).toBe('1.00×10⁻⁸');
    expect(sci(1e-8, 0)).toBe('10⁻⁸');
    expect(sci(-1e-8, 0)).toBe(`${MINUS}10⁻⁸`);
    expect(sci(0)).toBe('0');
    expect(power10(-12)).toBe('10⁻¹²');
    expect(power10(3)).toBe('10³');
  });
});

describe('kit plot scales', () => {
  it('linearScale maps the ends of the domain to the ends of the range, and invert maps back', () => {
    const x = linearScale(-2, 6, 44, 350);
    expect(x(-2)).toBe(44);
    expect(x(6)).toBe(350);
    expect(x(2)).toBe(197);
    for (const v of [-2, -0.5, 1, 3.7, 6]) expect(x.invert(x(v))).toBeCloseTo(v, 12);
    // a y axis points up: the larger value has the smaller pixel
    const y = linearScale(0, 10, 174, 24);
    expect(y(10)).toBe(24);
    expect(y(5)).toBe(99);
    // an empty domain does not divide by zero
    expect(Number.isFinite(linearScale(3, 3, 0, 100)(3))).toBe(true);
  });

  it('gives the same pixels, to the bit, as the formulas the two plots had before the kit', () => {
    // the error plot (W 360, H 168, padding left 44, right 10, top 20, bottom 36)
    for (const xMax of [1, 7, 49, 4999]) {
      const x = linearScale(0, xMax, 44, 360 - 10);
      for (const i of [0, 1, Math.floor(xMax / 3), xMax]) expect(x(i)).toBe(44 + (i / xMax) * (360 - 44 - 10));
    }
    for (const [dMin, dMax] of [[-5, 1], [-12, 0], [-3, -1]]) {
      const y = linearScale(dMax, dMin, 20, 168 - 36);
      for (const l of [dMin, -2.345, 0.7, dMax]) expect(y(l)).toBe(20 + ((dMax - l) / (dMax - dMin)) * (168 - 20 - 36));
    }
    // the lessons' line plot (margins left 52, right 12, top 24, bottom 36), y pointing up
    const [w, h, y0, y1] = [427, 210, -0.37, 2.9];
    const sy = linearScale(y0, y1, h - 36, 24);
    for (const v of [y0, 0, 1.234, y1]) expect(sy(v)).toBe(h - 36 - ((v - y0) / (y1 - y0)) * (h - 24 - 36));
    const sx = linearScale(0.5, 9.5, 52, w - 12);
    for (const v of [0.5, 3.3, 9.5]) expect(sx(v)).toBe(52 + ((v - 0.5) / 9) * (w - 52 - 12));
  });

  it('niceTicks: steps of 1, 2 or 5 × 10^k that cover the range, whole steps when asked', () => {
    expect(niceTicks(0, 10, 5)).toEqual([0, 2, 4, 6, 8, 10]);
    expect(niceTicks(-1, 1, 4)).toEqual([-1, -0.5, 0, 0.5, 1]);
    expect(niceTicks(3, 3)).toEqual([3]);
    // iteration numbers: never a fractional step
    expect(niceTicks(0, 2, 4, 1)).toEqual([0, 1, 2]);
    expect(niceTicks(0, 2, 4)).toEqual([0, 0.5, 1, 1.5, 2]);
    for (const [a, b, count] of [[0, 7, 4], [0, 123, 4], [-3.3, 17.9, 5], [0.001, 0.0042, 5]]) {
      const t = niceTicks(a, b, count);
      const step = t[1] - t[0];
      const mantissa = step / Math.pow(10, Math.floor(Math.log10(step) + 1e-9));
      expect([1, 2, 5].some((m) => Math.abs(mantissa - m) < 1e-6)).toBe(true);
      expect(t[0]).toBeGreaterThanOrEqual(a - 1e-9);
      expect(t[0] - step).toBeLessThan(a);
      expect(t[t.length - 1]).toBeLessThanOrEqual(b + 1e-9);
      expect(t[t.length - 1] + step).toBeGreaterThan(b);
    }
  });

  it('decades: every decade when few, every k-th when many', () => {
    expect(decades(-3, 0, 5)).toEqual([-3, -2, -1, 0]);
    expect(decades(-12, 0, 5)).toEqual([-12, -9, -6, -3, 0]);
    expect(decades(-2.5, 1, 6)).toEqual([-2, -1, 0, 1]);
  });

  it('tickLabel: as many decimals as the spacing needs', () => {
    expect(tickLabel(0.5, 0.5)).toBe('0.5');
    expect(tickLabel(20, 10)).toBe('20');
    expect(tickLabel(-0.02, 0.01)).toBe(`${MINUS}0.02`);
  });

  it('thinned: the first, every stride-th and the last sample, at most about `most` of them', () => {
    const visited = (n: number, most: number) => { const out: number[] = []; thinned(n, most, (i) => out.push(i)); return out; };
    expect(visited(5, 306)).toEqual([0, 1, 2, 3, 4]);
    expect(visited(0, 306)).toEqual([]);
    expect(visited(7, 3)).toEqual([0, 3, 6]);
    expect(visited(8, 3)).toEqual([0, 3, 6, 7]);
    const t = visited(5000, 306);
    expect(t[0]).toBe(0);
    expect(t[t.length - 1]).toBe(4999);
    expect(t.length).toBeLessThanOrEqual(307);
    expect(new Set(t.slice(1, -1).map((v, i) => v - t[i])).size).toBe(1);
  });
});
