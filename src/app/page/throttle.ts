/**
 * A token bucket: a burst of `burst` uses at once, then one every `intervalMs` as the tokens come
 * back. The address bar (./links.ts) spends one per history.replaceState, which browsers throttle
 * when it is called very often (Chromium: more than 200 times in 10 s).
 */
export class TokenBucket {
  private tokens: number;
  private refilled: number;

  /** `now`: the clock's time (ms) when the bucket starts full. */
  constructor(readonly burst: number, readonly intervalMs: number, now: number) {
    this.tokens = burst;
    this.refilled = now;
  }

  /** Takes a token at time `now` (ms): 0 when there was one, else how long (ms) until one comes back (nothing is taken then). */
  take(now: number): number {
    this.tokens = Math.min(this.burst, this.tokens + (now - this.refilled) / this.intervalMs);
    this.refilled = now;
    if (this.tokens >= 1) { this.tokens -= 1; return 0; }
    return (1 - this.tokens) * this.intervalMs;
  }
}
