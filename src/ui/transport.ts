/**
 * The step-through controls: Step back, Sub-step (CCD), Step, Play/Pause, Reset, the speed and a
 * scrubber over the recorded iterations. Accessible names are the button texts ("Step", "Play" —
 * which reads "Pause" while playing — …), as the scripting interface documents. Step is disabled
 * once the run shown has converged.
 */
import { SPEEDS, type PlaygroundModel } from './model';
import { h, iconButton, setButtonLabel, setText, uid } from './dom';

export class Transport {
  readonly el: HTMLElement;
  private readonly back: HTMLButtonElement;
  private readonly sub: HTMLButtonElement;
  private readonly stepBtn: HTMLButtonElement;
  private readonly playBtn: HTMLButtonElement;
  private readonly resetBtn: HTMLButtonElement;
  private readonly speed: HTMLSelectElement;
  private readonly scrub: HTMLInputElement;
  private readonly scrubOut: HTMLOutputElement;
  private readonly playIcon: HTMLElement;

  constructor(private readonly c: PlaygroundModel, opts: { compact?: boolean; onAction?: (what: string) => void } = {}) {
    const act = (what: string, fn: () => void) => () => { fn(); opts.onAction?.(what); };
    this.back = iconButton('back', 'Step back', act('back', () => c.stepBack()), { 'aria-keyshortcuts': 'ArrowLeft' });
    this.sub = iconButton('sub', 'Sub-step', act('sub', () => c.subStep()), { 'aria-keyshortcuts': '.' });
    this.stepBtn = iconButton('step', 'Step', act('step', () => c.step()), { 'aria-keyshortcuts': 'ArrowRight', class: 'kp-btn kp-btn-primary' });
    this.playBtn = iconButton('play', 'Play', act('play', () => c.togglePlay()), { 'aria-keyshortcuts': 'Space', class: 'kp-btn kp-btn-primary' });
    this.playIcon = this.playBtn.querySelector('svg') as unknown as HTMLElement;
    this.resetBtn = iconButton('reset', 'Reset', act('reset', () => c.reset()), { 'aria-keyshortcuts': 'R' });
    const speedId = uid('speed');
    this.speed = h('select', { id: speedId, class: 'kp-select kp-speed', 'aria-label': 'Speed', title: 'Play speed', onchange: () => c.setSpeed(Number(this.speed.value)) },
      ...SPEEDS.map((s) => h('option', { value: s, text: `${s} it/s` })));
    this.speed.value = String(c.speed);
    const scrubId = uid('scrub');
    this.scrub = h('input', { id: scrubId, type: 'range', min: 0, max: 0, step: 1, value: 0, class: 'kp-scrub', oninput: () => { c.pause(); c.goTo(Number(this.scrub.value)); } });
    this.scrubOut = h('output', { for: scrubId, class: 'kp-scrub-out' });
    this.el = h('div', { class: `kp-transport${opts.compact ? ' kp-transport-compact' : ''}`, role: 'toolbar', 'aria-label': 'Step-through' },
      h('div', { class: 'kp-transport-buttons' }, this.back, this.sub, this.stepBtn, this.playBtn, this.resetBtn),
      h('div', { class: 'kp-transport-rest' },
        this.speed,
        h('label', { class: 'kp-field kp-scrub-field', for: scrubId }, h('span', { class: 'kp-field-label' }, 'Iteration'), this.scrub, this.scrubOut),
      ),
    );
    c.onChange(() => this.update());
    // at once (the model's onFrame): Step is enabled as soon as a converged run's target moves
    c.onFrame(() => this.updateStep());
    this.update();
  }

  /** Step: disabled while the run shown has converged (a converged run takes no more iterations). */
  private updateStep(): void {
    const converged = this.c.converged;
    this.stepBtn.disabled = converged;
    const title = converged ? 'Converged: nothing to step (move the target, or Reset)' : 'One iteration (→)';
    if (this.stepBtn.title !== title) this.stepBtn.title = title;
  }

  update(): void {
    const c = this.c, s = c.main;
    const step = c.mode === 'step';
    setButtonLabel(this.playBtn, c.playing ? 'Pause' : 'Play');
    this.playBtn.setAttribute('aria-pressed', String(c.playing));
    const path = this.playIcon.querySelector('path');
    path?.setAttribute('d', c.playing ? 'M8 5v14M16 5v14' : 'M7 5v14l12-7z');
    this.sub.disabled = !c.isCcd || c.race !== null;
    this.sub.title = this.sub.disabled ? 'Sub-step works with CCD (one joint at a time)' : 'One joint update of the next CCD sweep (.)';
    this.back.disabled = !step || !s || (s.cursor === 0 && s.sub === 0);
    this.back.title = 'Back one iteration (←)';
    this.updateStep();
    this.playBtn.title = 'Play or pause (Space)';
    this.resetBtn.title = 'Back to the start pose (R)';
    const recorded = s ? s.recorded : 0;
    this.scrub.max = String(recorded);
    this.scrub.value = String(step && s ? s.cursor : 0);
    this.scrub.disabled = !step || recorded === 0;
    this.scrub.setAttribute('aria-valuetext', `iteration ${step && s ? s.cursor : 0} of ${recorded}`);
    setText(this.scrubOut, `${step && s ? s.cursor : 0}${s && s.sub ? `+${s.sub}` : ''} / ${recorded}`);
    if (this.speed.value !== String(c.speed)) this.speed.value = String(c.speed);
  }
}
