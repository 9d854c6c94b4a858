/**
 * Runs a student's code (the code labs, ../widgets/codeLab.ts) in a Web Worker: no access to the
 * page, a time limit per call, and a clear message when it does not load, throws, loops forever or
 * returns the wrong shape (the shape is judged by the grader, ../model/labs.ts).
 *
 * How the code runs without `eval`: the pages' Content-Security-Policy (../build/page.ts) has
 * `script-src 'self'` and no 'unsafe-eval', and a worker made from a blob: URL inherits it, so
 * `eval`, `new Function` and `importScripts(blob:)` are all refused inside it (checked in Chromium).
 * What the policy does allow, through `worker-src 'self' blob:`, is the worker's own script. So the
 * student's code *is* the worker's script: one line of harness first (it answers each message by
 * calling the student's function), then the code exactly as typed, its line n on line n + 1 of the
 * script. A syntax error fails the worker's load; a loop that never returns is ended by terminate().
 */
import { LAB_TIME_LIMIT_MS, LabCallError, type LabValue } from '../model/labs';

/** Line 1 of the worker's script: call `name` with each message's arguments, post the packed result. */
function harness(name: string): string {
  // (the same packing as ../model/labs.ts packValue; one line, so the student's line n is line n + 1)
  return `self.onmessage=function(ev){var d=ev.data,r;if(typeof ${name}!=='function'){postMessage({id:d.id,missing:typeof ${name}});return;}try{r=${name}.apply(null,d.args);}catch(e){var m;try{m=e&&e.name?e.name+': '+e.message:String(e);}catch(x){m='an exception';}postMessage({id:d.id,error:m,stack:String(e&&e.stack||'')});return;}var p;try{p=__labPack(r);}catch(x){p={t:'object',s:''};}postMessage({id:d.id,value:p});};function __labPack(v){if(typeof v==='number')return{t:'number',v:v};if(Array.isArray(v)||ArrayBuffer.isView(v)){var a=[];for(var i=0;i<v.length&&i<10000;i++){var x=v[i];a.push(typeof x==='number'?x:{t:x===null?'null':typeof x,s:String(x).slice(0,40)});}return{t:'array',v:a,length:v.length};}return{t:v===null?'null':typeof v,s:String(v).slice(0,60)};}\n`;
}

/** The student's line of a blob: URL location in a stack trace ("blob:…:4:11" → 3), or undefined. */
function lineFromStack(stack: string): number | undefined {
  const m = /blob:[^\s)]*?:(\d+):\d+/.exec(stack);
  const line = m ? Number(m[1]) - 1 : NaN;
  return line >= 1 ? line : undefined;
}

export class Sandbox {
  private worker: Worker | null;
  private readonly url: string;
  private next = 1;
  private pending = new Map<number, { resolve: (v: LabValue) => void; reject: (e: LabCallError) => void; timer: number }>();
  /** why the worker is gone (it failed to load, or was stopped): every later call fails with it */
  private dead: LabCallError | null = null;

  constructor(code: string, private readonly functionName: string, private readonly limitMs = LAB_TIME_LIMIT_MS) {
    if (!/^[A-Za-z_$][\w$]*$/.test(functionName)) throw new Error(`bad function name ${functionName}`);
    this.url = URL.createObjectURL(new Blob([harness(functionName), code], { type: 'text/javascript' }));
    this.worker = new Worker(this.url);
    this.worker.onmessage = (event: MessageEvent) => this.answer(event.data as { id: number; value?: LabValue; error?: string; stack?: string; missing?: string });
    // the script did not load (a syntax error), or its top level threw
    this.worker.onerror = (event: ErrorEvent) => {
      event.preventDefault();
      const message = (event.message || 'the code could not be loaded').replace(/^Uncaught /, '');
      const line = event.lineno ? event.lineno - 1 : undefined;
      this.stop(new LabCallError(/SyntaxError/.test(message) ? 'syntax' : 'throw', message, line && line >= 1 ? line : undefined));
    };
  }

  /** Calls the student's function with `args` (structured-cloned into the worker). */
  call(args: unknown[]): Promise<LabValue> {
    if (this.dead || !this.worker) return Promise.reject(this.dead ?? new LabCallError('stopped', 'the worker was stopped'));
    const id = this.next++;
    return new Promise<LabValue>((resolve, reject) => {
      const timer = window.setTimeout(() => {
        this.stop(new LabCallError('timeout', `no answer within ${this.limitMs} ms`));
      }, this.limitMs);
      this.pending.set(id, { resolve, reject, timer });
      this.worker!.postMessage({ id, args });
    });
  }

  private answer(data: { id: number; value?: LabValue; error?: string; stack?: string; missing?: string }): void {
    const call = this.pending.get(data.id);
    if (!call) return;
    this.pending.delete(data.id);
    window.clearTimeout(call.timer);
    if (data.missing !== undefined) call.reject(new LabCallError('missing', data.missing === 'undefined' ? `there is no ${this.functionName} in it (check the spelling)` : `${this.functionName} is ${/^[aeiou]/.test(data.missing) ? 'an' : 'a'} ${data.missing}, not a function`));
    else if (data.error !== undefined) call.reject(new LabCallError('throw', data.error, lineFromStack(data.stack ?? '')));
    else call.resolve(data.value as LabValue);
  }

  /** Ends the worker; every call still waiting fails with `why`. */
  stop(why: LabCallError = new LabCallError('stopped', 'the worker was stopped')): void {
    if (!this.dead) this.dead = why;
    this.worker?.terminate();
    this.worker = null;
    URL.revokeObjectURL(this.url);
    for (const call of this.pending.values()) { window.clearTimeout(call.timer); call.reject(this.dead); }
    this.pending.clear();
  }
}
