/**
 * Exercise progress in localStorage, under one key, as versioned JSON:
 *   { "version": 1, "exercises": { "<lesson>/<id>": { "correct": true, "answer": "0.42", "attempts": 2 } } }
 * If what is stored cannot be read (not JSON, another shape, wrong types), it is reported once, on
 * the page that found it, and replaced by empty progress. If storage is blocked (some private
 * modes), progress lives in memory for the visit and the page says so.
 */
import { safeStorage } from '../../ui/kit/storage';

interface ExerciseRecord {
  correct: boolean;
  /** what the student last checked: a number as typed, or an option key */
  answer: string;
  attempts: number;
}

interface Stored { version: 1; exercises: Record<string, ExerciseRecord> }

type LoadOutcome = 'ok' | 'empty' | 'corrupted' | 'unavailable';

/** Where the progress is stored, and the version of its format. */
const PROGRESS_KEY = 'kinematics-lessons/progress';
const VERSION = 1;

function isRecord(x: unknown): x is ExerciseRecord {
  if (typeof x !== 'object' || x === null) return false;
  const r = x as Record<string, unknown>;
  return typeof r.correct === 'boolean' && typeof r.answer === 'string' && r.answer.length <= 200
    && typeof r.attempts === 'number' && Number.isInteger(r.attempts) && r.attempts >= 0;
}

/** Parses stored text; null if it is not valid progress. */
export function parseProgress(text: string): Stored | null {
  let value: unknown;
  try { value = JSON.parse(text); } catch { return null; }
  if (typeof value !== 'object' || value === null || Array.isArray(value)) return null;
  const v = value as Record<string, unknown>;
  if (v.version !== VERSION || typeof v.exercises !== 'object' || v.exercises === null || Array.isArray(v.exercises)) return null;
  const exercises: Record<string, ExerciseRecord> = {};
  for (const [key, record] of Object.entries(v.exercises as Record<string, unknown>)) {
    if (!/^[\w-]+\/[\w-]+$/.test(key) || !isRecord(record)) return null;
    exercises[key] = { correct: record.correct, answer: record.answer, attempts: record.attempts };
  }
  return { version: VERSION, exercises };
}

type Listener = () => void;

export class Progress {
  private data: Stored = { version: VERSION, exercises: {} };
  private storage: Storage | null = null;
  private listeners: Listener[] = [];
  readonly outcome: LoadOutcome;

  constructor() {
    this.outcome = this.load();
    window.addEventListener('storage', (event) => {
      if (event.key !== PROGRESS_KEY && event.key !== null) return;
      // another tab changed it: take what is stored now if it is readable. Read it again rather than
      // trust the event: events can arrive late (one from the page this tab showed before has been
      // seen after this page had saved an answer), and what is stored is the truth
      let text: string | null;
      try { text = this.storage ? this.storage.getItem(PROGRESS_KEY) : event.newValue; } catch { return; }
      const parsed = text ? parseProgress(text) : { version: VERSION as 1, exercises: {} };
      if (!parsed || JSON.stringify(parsed) === JSON.stringify(this.data)) return;
      this.data = parsed;
      this.emit();
    });
  }

  private load(): LoadOutcome {
    this.storage = safeStorage();
    try {
      if (!this.storage) return 'unavailable';
      const text = this.storage.getItem(PROGRESS_KEY);
      if (text === null) return 'empty';
      const parsed = parseProgress(text);
      if (parsed) { this.data = parsed; return 'ok'; }
      // damaged: start again, and overwrite it so that it is reported only this once
      this.storage.removeItem(PROGRESS_KEY);
      this.save();
      return 'corrupted';
    } catch {
      this.storage = null;
      return 'unavailable';
    }
  }

  private save(): void {
    if (!this.storage) return;
    try { this.storage.setItem(PROGRESS_KEY, JSON.stringify(this.data)); } catch { /* full or blocked: keep it in memory */ }
  }

  private emit(): void { for (const l of this.listeners) l(); }

  onChange(listener: Listener): void { this.listeners.push(listener); }

  get(lesson: string, id: string): ExerciseRecord | undefined { return this.data.exercises[`${lesson}/${id}`]; }

  /**
   * Records a checked answer. Once an exercise was answered right it stays done (a later wrong try,
   * e.g. to see what happens, does not undo it); the answer kept is the last right one, else the last try.
   */
  record(lesson: string, id: string, correct: boolean, answer: string): ExerciseRecord {
    const key = `${lesson}/${id}`;
    const previous = this.data.exercises[key];
    const attempts = (previous?.attempts ?? 0) + 1;
    const next: ExerciseRecord = correct || !previous?.correct
      ? { correct, answer: answer.slice(0, 200), attempts }
      : { ...previous, attempts };
    this.data.exercises[key] = next;
    this.save();
    this.emit();
    return next;
  }

  /** How many of these exercises of a lesson are done (answered right). */
  doneCount(lesson: string, ids: readonly string[]): number {
    return ids.filter((id) => this.data.exercises[`${lesson}/${id}`]?.correct).length;
  }

  reset(): void {
    this.data = { version: VERSION, exercises: {} };
    if (this.storage) { try { this.storage.removeItem(PROGRESS_KEY); } catch { /* ignore */ } }
    this.emit();
  }
}
