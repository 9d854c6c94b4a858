/**
 * A lesson's front matter: the lines between a first line "---" and the next "---", each
 * `key: value` (a value may be "quoted"). Only flat keys: title, order, summary, slides, …
 */
interface FrontMatter {
  data: Record<string, string>;
  /** the Markdown after the front matter */
  body: string;
  /** how many lines the front matter took (to report errors at the right line of the file) */
  bodyLineOffset: number;
}

export function parseFrontMatter(text: string, file: string): FrontMatter {
  const src = text.replace(/^\uFEFF/, '').replace(/\r\n?/g, '\n');
  if (!src.startsWith('---\n')) throw new Error(`${file}:1: a lesson starts with front matter: a line "---", then title:, order:, summary:, then "---"`);
  const end = src.indexOf('\n---\n', 3);
  if (end < 0) throw new Error(`${file}:1: the front matter opened by "---" is never closed by a second "---" line`);
  const head = src.slice(4, end);
  const data: Record<string, string> = {};
  head.split('\n').forEach((line, i) => {
    if (/^\s*(#.*)?$/.test(line)) return;
    const m = /^([A-Za-z][\w-]*)\s*:\s*(.*)$/.exec(line);
    if (!m) throw new Error(`${file}:${i + 2}: front matter lines are "key: value", got "${line}"`);
    let value = m[2].trim();
    if ((value.startsWith('"') && value.endsWith('"')) || (value.startsWith("'") && value.endsWith("'"))) value = value.slice(1, -1);
    data[m[1]] = value;
  });
  const body = src.slice(end + 5);
  return { data, body, bodyLineOffset: head.split('\n').length + 2 };
}
