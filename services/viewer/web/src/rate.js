// How many frame messages a second the page asks the bridge for (`rate N`, PROTOCOL.md).
// A message the page receives but never draws (two or more arrive between drawn frames, and
// only the newest state is drawn) still costs its parsing, and on a slow machine (software
// WebGL on two cores) that is CPU taken from the drawing. So the page asks for about what
// it draws: once a second, N = clamp(round(1.25 × draws in the last second) + 2, 5, 60).
// It raises N whenever that says so, but lowers it only when messages went undrawn in that
// second: a slow source (10 Hz) or a paused stream draws little because little came, and is
// no reason to throttle. No DOM here, so the Node tests can import it.

export const RATE_MIN = 5;
export const RATE_MAX = 60; // a display's rate: more would only be merged into the same frame
const HEADROOM = 1.25;
const EXTRA = 2;

export function rateForDraws(draws) {
  const n = Math.round(HEADROOM * draws) + EXTRA;
  return Math.min(RATE_MAX, Math.max(RATE_MIN, n));
}

export class AdaptiveRate {
  // fixed: a number of messages a second never changed (0: as fast as the page reads
  // them), or null to adapt.
  constructor(fixed = null) {
    this.fixed = fixed;
    this.rate = fixed ?? RATE_MAX;
    this.changes = 0;
  }

  // Called every animation frame with the time (ms), the frames drawn in the last second
  // and the count of frame messages received so far; once a second it updates the rate from
  // the second past. Returns the new rate when it changed (to be sent), else null.
  tick(nowMs, drawsLastSecond, receivedTotal) {
    if (this.windowStart === undefined) {
      this.windowStart = nowMs;
      this.receivedAtStart = receivedTotal;
      return null;
    }
    const elapsed = nowMs - this.windowStart;
    if (elapsed < 1000) return null;
    const received = receivedTotal - this.receivedAtStart;
    this.windowStart = nowMs;
    this.receivedAtStart = receivedTotal;
    // A longer gap (a hidden tab gets no animation frames) says nothing of the drawing.
    return elapsed > 2000 ? null : this.update(drawsLastSecond, received);
  }

  get adaptive() {
    return this.fixed === null;
  }

  // Called once a second with the frames drawn and the frame messages received in it;
  // returns the new rate when it changed (to be sent), else null.
  update(draws, received) {
    if (!this.adaptive) return null;
    const target = rateForDraws(draws);
    // A small dead band, so jitter of a frame or two does not send a command every second.
    const band = Math.max(2, 0.1 * this.rate);
    const raise = target > this.rate && (target >= this.rate + band || target === RATE_MAX);
    const lower = target < this.rate && received > draws && (target <= this.rate - band || target === RATE_MIN);
    if (!raise && !lower) return null;
    this.rate = target;
    this.changes++;
    return target;
  }
}
