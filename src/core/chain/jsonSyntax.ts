/**
 * Reading a chain file's JSON text (./validate.ts): parse it, and where it is not JSON, find the first
 * syntax error ourselves and say where it is, in plain words (engines word and place JSON errors
 * differently, and V8 often gives no position at all).
 */
import { ch, endSentence } from './wording';

/**
 * JSON.parse of a chain file's text, with a syntax error located and worded for people: the value,
 * or the problem's detail (a sentence) and, where known, its line and column.
 */
export function parseJsonText(text: string): { value: unknown } | { detail: string; line?: number; column?: number } {
  const body = text.charCodeAt(0) === 0xfeff ? text.slice(1) : text; // a byte-order mark from some editors
  if (body.trim() === '') return { detail: endSentence('the text is empty; expected a JSON object {"format": "kinematics-chain/1", …}') };
  try {
    return { value: JSON.parse(body) as unknown };
  } catch (e) {
    // Engines word (and place) JSON errors differently, and V8 often gives no position at all, so
    // find the first error ourselves; fall back to the engine's words if the two disagree.
    const found = locateJsonError(body);
    if (found) {
      const { line, column, excerpt } = lineAndColumn(body, found.pos);
      return { detail: endSentence(`the text is not valid JSON at line ${line}, column ${column}: ${found.reason}${excerpt ? `; near ${excerpt}` : ''}`), line, column };
    }
    const raw = e instanceof Error ? e.message : String(e);
    const words = raw.replace(/,\s*".*" is not valid JSON$/s, '').slice(0, 200);
    return { detail: endSentence(`the text is not valid JSON: ${words}`) };
  }
}

function lineAndColumn(text: string, pos: number): { line: number; column: number; excerpt: string } {
  let line = 1;
  let lineStart = 0;
  for (let k = 0; k < pos && k < text.length; k++) {
    if (text.charCodeAt(k) === 10) {
      line++;
      lineStart = k + 1;
    }
  }
  let lineEnd = text.indexOf('\n', lineStart);
  if (lineEnd === -1) lineEnd = text.length;
  const column = pos - lineStart + 1;
  // Up to 30 characters either side of the position, on its line.
  const from = Math.max(lineStart, pos - 30);
  const to = Math.min(lineEnd, pos + 30);
  const excerpt = text.slice(from, to).replace(/\r/g, '').trim();
  return { line, column, excerpt: excerpt === '' ? '' : `\`${from > lineStart ? '…' : ''}${excerpt}${to < lineEnd ? '…' : ''}\`` };
}

/** The first syntax error in `text` (a position and a reason in plain words), or null if it is valid JSON. */
export function locateJsonError(text: string): { pos: number; reason: string } | null {
  const n = text.length;
  let i = 0;
  const stack: number[] = []; // 123 '{' or 91 '['
  const ws = () => {
    while (i < n) {
      const c = text.charCodeAt(i);
      if (c === 32 || c === 9 || c === 10 || c === 13) i++;
      else break;
    }
  };
  const err = (pos: number, reason: string) => ({ pos, reason });
  const endReason = () =>
    stack.length > 0
      ? `the text ends too early: a closing ${ch(stack[stack.length - 1] === 123 ? '}' : ']')} is missing`
      : 'the text ends where a value was expected';

  /** What is wrong with a character where a value was expected. */
  const badValue = (pos: number): { pos: number; reason: string } => {
    if (pos >= n) return err(pos, endReason());
    const c = text[pos];
    if (c === '/') return err(pos, 'JSON does not allow comments (// or /* */); remove them, or use a field whose name starts with "_"');
    if (c === "'") return err(pos, "JSON text must use double quotes \"…\", not single quotes '…'");
    if (c === '.') return err(pos, 'a number must start with a digit: write 0.5, not .5');
    if (c === '+') return err(pos, 'a number must not start with "+": write 1, not +1');
    if (c === ',' ) return err(pos, 'a value is missing before this comma (two commas in a row, or a comma after "[" or ":"?)');
    if (c === ']' || c === '}') return err(pos, `a value was expected before ${ch(c)}`);
    const word = /^[A-Za-z_$][\w$]*/.exec(text.slice(pos, pos + 40))?.[0];
    if (word) {
      if (word === 'NaN' || word === 'Infinity') return err(pos, `JSON has no ${word}: use a finite number (for no limit, leave "limits" out)`);
      if (/^(true|false|null|none)$/i.test(word)) return err(pos, `JSON writes true, false and null in lower case; got ${word}`);
      if (word === 'undefined') return err(pos, 'JSON has no undefined: use null, or leave the field out');
      return err(pos, `unexpected word ${word}: text must be in double quotes, e.g. "${word}"`);
    }
    return err(pos, `unexpected character ${ch(c)} where a value was expected`);
  };

  /** Scan a string starting at the quote at i; returns an error or null (i is left after the closing quote). */
  const scanString = (): { pos: number; reason: string } | null => {
    const start = i;
    i++;
    while (i < n) {
      const c = text.charCodeAt(i);
      if (c === 34) {
        i++;
        return null;
      }
      if (c < 32) return err(i, c === 10 || c === 13 ? 'a line break inside a string: close the string with " before the end of the line' : 'a control character inside a string');
      if (c === 92) {
        const e = text[i + 1];
        if (e === 'u') {
          if (!/^[0-9a-fA-F]{4}$/.test(text.slice(i + 2, i + 6))) return err(i, 'a \\u escape needs 4 hexadecimal digits');
          i += 6;
          continue;
        }
        if (e !== undefined && '"\\/bfnrt'.includes(e)) {
          i += 2;
          continue;
        }
        return err(i, `an unknown escape \\${e ?? ''} in a string (to write a backslash, write \\\\)`);
      }
      i++;
    }
    return err(start, 'a string is never closed: a closing " is missing');
  };

  const scanNumber = (): { pos: number; reason: string } | null => {
    const start = i;
    if (text[i] === '-') i++;
    if (text.startsWith('Infinity', i)) return err(start, 'JSON has no Infinity: use a finite number (for no limit, leave "limits" out)');
    if (text[i] === '0') {
      i++;
      if (i < n && text[i] >= '0' && text[i] <= '9') return err(start, 'a number must not start with 0 (write 7, not 07)');
    } else if (i < n && text[i] >= '1' && text[i] <= '9') {
      while (i < n && text[i] >= '0' && text[i] <= '9') i++;
    } else return err(start, 'a "-" must be followed by digits');
    if (text[i] === '.') {
      i++;
      if (!(i < n && text[i] >= '0' && text[i] <= '9')) return err(i, 'a number needs digits after its decimal point: write 1.0 or 1, not 1.');
      while (i < n && text[i] >= '0' && text[i] <= '9') i++;
    }
    if (text[i] === 'e' || text[i] === 'E') {
      i++;
      if (text[i] === '+' || text[i] === '-') i++;
      if (!(i < n && text[i] >= '0' && text[i] <= '9')) return err(i, 'a number needs digits after its exponent "e"');
      while (i < n && text[i] >= '0' && text[i] <= '9') i++;
    }
    return null;
  };

  // The scanner alternates between "expect a value" and "after a value" states; objects push 123 and
  // arrays 91 on `stack`, so deep nesting needs no recursion.
  let expectKey = false;
  for (;;) {
    ws();
    // --- expect a value (or, in an object after "{" or ",", a key)
    if (expectKey) {
      if (i >= n) return err(i, endReason());
      const c = text[i];
      if (c === '"') {
        const e = scanString();
        if (e) return e;
      } else if (c === "'") return err(i, "names in JSON must use double quotes \"name\", not single quotes 'name'");
      else if (c === '/') return badValue(i);
      else if (/[A-Za-z_$]/.test(c)) return err(i, `a field name must be in double quotes, e.g. "${/^[\w$]+/.exec(text.slice(i, i + 40))?.[0] ?? c}"`);
      else return err(i, `a field name in double quotes was expected; got ${ch(c)}`);
      ws();
      if (text[i] !== ':') return i >= n ? err(i, endReason()) : err(i, `a ${ch(':')} was expected after the field name; got ${ch(text[i])}`);
      i++;
      ws();
      expectKey = false;
    }
    if (i >= n) return err(i, endReason());
    const c = text[i];
    if (c === '{') {
      i++;
      ws();
      if (text[i] === '}') i++;
      else {
        stack.push(123);
        expectKey = true;
        continue;
      }
    } else if (c === '[') {
      i++;
      ws();
      if (text[i] === ']') i++;
      else {
        stack.push(91);
        continue;
      }
    } else if (c === '"') {
      const e = scanString();
      if (e) return e;
    } else if (c === '-' || (c >= '0' && c <= '9')) {
      const e = scanNumber();
      if (e) return e;
    } else if (text.startsWith('true', i)) i += 4;
    else if (text.startsWith('false', i)) i += 5;
    else if (text.startsWith('null', i)) i += 4;
    else return badValue(i);

    // --- after a value: a comma, a closer, or the end
    for (;;) {
      ws();
      if (stack.length === 0) {
        return i >= n ? null : err(i, `extra text after the end of the JSON value (only one top-level {…} is allowed); got ${ch(text[i])}`);
      }
      if (i >= n) return err(i, endReason());
      const top = stack[stack.length - 1];
      const closer = top === 123 ? '}' : ']';
      const c = text[i];
      if (c === closer) {
        i++;
        stack.pop();
        continue;
      }
      if (c === ',') {
        const comma = i;
        i++;
        ws();
        if (text[i] === '}' || text[i] === ']') return err(comma, 'a comma after the last item is not allowed in JSON; remove it');
        if (top === 123) expectKey = true;
        break;
      }
      if (c === '}' || c === ']') return err(i, `${ch(c)} does not match the ${ch(top === 123 ? '{' : '[')} it closes; expected ${ch(closer)}`);
      if (c === '/') return badValue(i);
      return err(i, `a ${ch(',')} or ${ch(closer)} was expected after the ${top === 123 ? 'field value' : 'list item'} (is a comma missing?); got ${ch(c)}`);
    }
  }
}
