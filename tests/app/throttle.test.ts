/** The address bar's token bucket (src/app/page/throttle.ts): a burst, then one write per interval, and the wait until the next. */
import { describe, expect, it } from 'vitest';
import { TokenBucket } from '../../src/app/page/throttle';

describe('TokenBucket', () => {
  it('gives a burst at once, then says how long until the next token', () => {
    const b = new TokenBucket(4, 150, 1000);
    for (let k = 0; k < 4; k++) expect(b.take(1000)).toBe(0);
    expect(b.take(1000)).toBe(150);
    // 60 ms later 0.4 of a token is back: 90 ms to go
    expect(b.take(1060)).toBeCloseTo(90, 9);
    expect(b.take(1150)).toBe(0);
    expect(b.take(1150)).toBe(150);
  });

  it('refills no more than the burst', () => {
    const b = new TokenBucket(2, 100, 0);
    expect(b.take(0)).toBe(0);
    // a long pause: still only two at once
    expect(b.take(10_000)).toBe(0);
    expect(b.take(10_000)).toBe(0);
    expect(b.take(10_000)).toBe(100);
  });
});
