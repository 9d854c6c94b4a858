/**
 * Page weight: after `npm run build`, the gzip size (level 9) of what each page of dist/ loads up
 * front: the HTML, its scripts (`<script src>`, `<link rel="modulepreload">`) with every module they
 * import statically (transitively; dynamic `import()` is not up front), its stylesheets (with their
 * `@import`s) and images. Fonts referenced by the stylesheets load only when text uses them: they are
 * listed separately (woff2, the format browsers pick) and not counted.
 */
import { existsSync, readdirSync, readFileSync, statSync } from 'node:fs';
import { dirname, join, relative, resolve } from 'node:path';
import { gzipSync } from 'node:zlib';

export interface PageWeight {
  /** path of the HTML file relative to dist/ */
  page: string;
  kind: 'playground' | 'lesson';
  /** gzip bytes of everything loaded up front */
  gzipBytes: number;
  rawBytes: number;
  limitBytes: number;
  files: { path: string; rawBytes: number; gzipBytes: number }[];
  /** fonts the stylesheets reference (loaded on use; not counted): woff2 gzip bytes */
  fontsOnUseGzipBytes: number;
  /** URLs outside dist/ (other hosts), which would break the offline promise */
  external: string[];
  /** gzip at its default level (6) of the same files: what a CDN usually serves */
  gzipDefaultBytes?: number;
}

export const PAGE_LIMITS = { playground: 250 * 1024, lesson: 150 * 1024 } as const;

const gz = (buf: Buffer) => gzipSync(buf, { level: 9 }).length;

function htmlFiles(dir: string, root = dir): string[] {
  const out: string[] = [];
  for (const name of readdirSync(dir)) {
    const p = join(dir, name);
    if (statSync(p).isDirectory()) { if (name !== 'assets') out.push(...htmlFiles(p, root)); } else if (name.endsWith('.html')) out.push(p);
  }
  return out.sort();
}

const attr = (tag: string, name: string) => new RegExp(`\\b${name}\\s*=\\s*("([^"]*)"|'([^']*)'|([^\\s>]+))`, 'i').exec(tag)?.slice(2).find((x) => x !== undefined);

/** Static imports of an ES module (minified or not): `import … from "x"`, `import "x"`, `export … from "x"`. */
function staticImports(code: string): string[] {
  const out: string[] = [];
  const re = /(?:^|[;}\s)])(?:import|export)\s*(?:[\w*{}\s,$]+?\s*from\s*)?["']([^"']+)["']/g;
  for (let m = re.exec(code); m; m = re.exec(code)) out.push(m[1]);
  return out;
}

export function measurePages(dist: string): PageWeight[] {
  if (!existsSync(dist)) throw new Error(`${dist} does not exist: run npm run build first`);
  return htmlFiles(dist).map((htmlPath) => {
    const page = relative(dist, htmlPath);
    const kind = page === 'index.html' ? 'playground' : 'lesson';
    const seen = new Set<string>();
    const files: PageWeight['files'] = [];
    const external: string[] = [];
    let fontsOnUseGzipBytes = 0;
    const fonts = new Set<string>();
    const add = (p: string) => {
      if (seen.has(p) || !existsSync(p)) return false;
      seen.add(p);
      const buf = readFileSync(p);
      files.push({ path: relative(dist, p), rawBytes: buf.length, gzipBytes: gz(buf) });
      return true;
    };
    const local = (url: string, from: string): string | null => {
      if (/^(data:|#|about:)/i.test(url)) return null;
      if (/^([a-z]+:)?\/\//i.test(url)) { external.push(url); return null; }
      const clean = url.split(/[?#]/)[0];
      return clean.startsWith('/') ? join(dist, clean) : resolve(dirname(from), clean);
    };
    const addModule = (p: string) => {
      if (!add(p)) return;
      for (const spec of staticImports(readFileSync(p, 'utf8'))) {
        const q = local(spec, p);
        if (q && /\.m?js$/.test(q)) addModule(q);
      }
    };
    const addCss = (p: string) => {
      if (!add(p)) return;
      const css = readFileSync(p, 'utf8');
      for (const m of css.matchAll(/@import\s+(?:url\()?["']?([^"')\s;]+)/g)) { const q = local(m[1], p); if (q) addCss(q); }
      for (const m of css.matchAll(/url\(\s*["']?([^"')]+?\.woff2)["']?\s*\)/g)) { const q = local(m[1], p); if (q && existsSync(q)) fonts.add(q); }
    };
    add(htmlPath);
    const html = readFileSync(htmlPath, 'utf8');
    for (const m of html.matchAll(/<(script|link|img)\b[^>]*>/gi)) {
      const tag = m[0], name = m[1].toLowerCase();
      if (name === 'script') {
        const src = attr(tag, 'src');
        const q = src && local(src, htmlPath);
        if (q) addModule(q);
      } else if (name === 'link') {
        const rel = (attr(tag, 'rel') ?? '').toLowerCase(), href = attr(tag, 'href');
        const q = href && local(href, htmlPath);
        if (!q) continue;
        if (rel.includes('stylesheet')) addCss(q);
        else if (rel.includes('modulepreload')) addModule(q);
        else if (rel.includes('preload')) add(q);
      } else {
        const src = attr(tag, 'src');
        const q = src && !/loading\s*=\s*["']?lazy/i.test(tag) && local(src, htmlPath);
        if (q) add(q);
      }
    }
    // inline module scripts can import too
    for (const m of html.matchAll(/<script\b[^>]*type\s*=\s*["']?module["']?[^>]*>([\s\S]*?)<\/script>/gi)) {
      for (const spec of staticImports(m[1])) { const q = local(spec, htmlPath); if (q) addModule(q); }
    }
    for (const f of fonts) fontsOnUseGzipBytes += gz(readFileSync(f));
    return {
      page,
      kind,
      gzipBytes: files.reduce((s, f) => s + f.gzipBytes, 0),
      gzipDefaultBytes: files.reduce((s, f) => s + gzipSync(readFileSync(join(dist, f.path))).length, 0),
      rawBytes: files.reduce((s, f) => s + f.rawBytes, 0),
      limitBytes: PAGE_LIMITS[kind],
      files,
      fontsOnUseGzipBytes,
      external,
    };
  });
}

/** One script or stylesheet of dist/ (issue 17: every chunk's size, and which pages load it up front). */
export interface ChunkWeight {
  path: string;
  rawBytes: number;
  /** gzip -9, and gzip's default level (6, what a CDN usually serves) */
  gzipBytes: number;
  gzipDefaultBytes: number;
  /** pages that load it before their first frame (measurePages); none: loaded on demand (a lazy chunk) or unused */
  upFrontOn: string[];
}

function assetFiles(dir: string): string[] {
  const out: string[] = [];
  for (const name of readdirSync(dir)) {
    const p = join(dir, name);
    if (statSync(p).isDirectory()) out.push(...assetFiles(p));
    else if (/\.(m?js|css)$/.test(name)) out.push(p);
  }
  return out.sort();
}

/** Every .js and .css file of dist/, with its sizes and the pages that load it up front. */
export function measureChunks(dist: string, pages: PageWeight[]): ChunkWeight[] {
  return assetFiles(dist).map((p) => {
    const path = relative(dist, p), buf = readFileSync(p);
    return {
      path, rawBytes: buf.length, gzipBytes: gz(buf), gzipDefaultBytes: gzipSync(buf).length,
      upFrontOn: pages.filter((pg) => pg.files.some((f) => f.path === path)).map((pg) => pg.page),
    };
  });
}

