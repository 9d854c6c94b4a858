/**
 * What the polite live region says (src/ui/messages.ts Announcer): the iteration, the error and the
 * status after each action, and once more when a run ends.
 */
import type { Controller } from '../controller';
import type { Announcer } from '../../ui/messages';
import { num } from '../../ui/format';

export class Narrator {
  /** the last thing said, so that a run's end is announced even when the state it left was never seen (Play from a finished run: back to iteration 0, then converged again) */
  private lastSaid = '';

  constructor(private readonly c: Controller, private readonly announcer: Announcer) {}

  /** Says where the run stands now (after a step, a mode change, a transport button). */
  readonly say = (): void => {
    this.lastSaid = this.spoken();
    this.announcer.say(this.lastSaid);
  };

  /** Says a run's end once: its final state, unless that is what was said last. */
  sayRunEnd(): void {
    const st = this.c.status();
    if ((st === 'converged' || st === 'stalled' || st === 'unreachable' || st === 'max-iterations') && this.spoken() !== this.lastSaid) this.say();
  }

  private spoken(): string {
    const c = this.c;
    return `Iteration ${c.iteration()}${c.main?.sub ? ` plus ${c.main.sub} joint updates` : ''}, error ${num(c.error(), 3)} metres, ${c.status()}.`;
  }
}
