/**
 * The playground's state in the URL's query string, so that the same link shows the same picture in
 * any browser. Readable keys (chain=planar2&solver=ccd&t=1.2,0.8,0&it=3); an imported or edited chain
 * travels compressed in `cd` (deflate + base64url) after a "#": the fragment never goes to the server,
 * so a long chain cannot make a static host refuse the link (most refuse request lines over 8–16 KB);
 * a `cd` in the query (older links) is read too. Reading is strict: each bad value gets a message
 * and is left out (the caller falls back to defaults); nothing in a link can crash or freeze the page.
 */
import type { ChainDescription } from '../core/chain/types';
import { SOLVER_NAMES, type SolverName } from '../core/ik/types';
import { OPTIONS, type OptionSpec } from '../core/ik/registry';
import { MODES, type Mode, type PageVariant, type RaceEntry, type Vec3 } from './model';
import { checkRace } from './race';
import { ITERATIONS_PER_FRAME, PAGE_OPTION_KEYS, checkParam } from './params';
import type { CameraState } from '../view/viewport';

export interface LinkState {
  /** preset name, or 'imported:<name>' with `chainData` */
  chain?: string;
  chainData?: ChainDescription;
  /** the chain data as JSON text (from the link, not yet validated) */
  chainText?: string;
  /**
   * `urdf=<path>`: a URDF file of this site to open, relative to the site's root (`urdf/ur5.urdf`);
   * the page fetches and converts it (src/ui/urdfImport.ts), and writes the result as `cd`.
   */
  urdf?: string;
  solver?: SolverName;
  /**
   * `variant=lecture|enhanced|custom`: the preset of the layers; 'custom' carries every layer that
   * differs from the lecture variant in the options. A link without it opens the lecture variant.
   */
  variant?: PageVariant;
  mode?: Mode;
  /** the run's start pose */
  q?: number[];
  targets?: Vec3[];
  /** pose goals: roll, pitch, yaw per target (radians) */
  rpy?: Vec3[];
  iteration?: number;
  sub?: number;
  /** solver options by name (the registry's keys; booleans as true/false, Infinity as inf) */
  options?: Record<string, number | string | boolean>;
  locked?: number[];
  obstacles?: boolean;
  /** the obstacle spheres when moved from their default place: `obs=x,y,z,r;…` (metres) */
  obstacleList?: { center: Vec3; radius: number }[];
  /** entries 'ccd' or 'ccd:enhanced' */
  race?: RaceEntry[];
  camera?: CameraState;
  theme?: 'light' | 'projector';
}

/** The link format's version, written as v=1; a link without v is read as this version. */
export const LINK_VERSION = 1;

/** Largest |coordinate| a link may carry, metres (and radians for q). */
export const MAX_COORDINATE = 1000;
/** Largest iteration a link may ask to replay. */
const MAX_LINK_ITERATION = 5000;
/** Largest encoded chain a link carries, characters. */
const MAX_CHAIN_PARAM = 200_000;

const NUMBER = /^[-+]?(\d+\.?\d*|\.\d+)(e[-+]?\d+)?$/i;

/** true / false (also 1 / 0, on / off), or null. */
function parseBoolean(s: string): boolean | null {
  const t = s.trim().toLowerCase();
  return t === 'true' || t === '1' || t === 'on' ? true : t === 'false' || t === '0' || t === 'off' ? false : null;
}

/** A strict number: no "", no "Infinity" (unless allowed as "inf"), no hex, no trailing text. */
export function parseNumber(s: string, allowInfinity = false): number | null {
  const t = s.trim();
  if (allowInfinity && /^(inf|infinity|off|none)$/i.test(t)) return Infinity;
  if (!NUMBER.test(t)) return null;
  const v = Number(t);
  return Number.isFinite(v) ? v : null;
}

function numberList(s: string, name: string, messages: string[], max = MAX_COORDINATE, maxLength = 100_000): number[] | null {
  const parts = s.split(',');
  if (parts.length > maxLength) { messages.push(`The link's ${name} has ${parts.length} numbers; at most ${maxLength} are allowed.`); return null; }
  const out: number[] = [];
  for (const p of parts) {
    const v = parseNumber(p);
    if (v === null) { messages.push(`The link's ${name} has ${JSON.stringify(p.slice(0, 24))}, which is not a number.`); return null; }
    if (Math.abs(v) > max) { messages.push(`The link's ${name} has ${v}, beyond ±${max}.`); return null; }
    out.push(v);
  }
  return out;
}

function vecList(s: string, name: string, messages: string[]): Vec3[] | null {
  const out: Vec3[] = [];
  const groups = s.split(';');
  if (groups.length > 64) { messages.push(`The link has ${groups.length} ${name}s; at most 64.`); return null; }
  for (const g of groups) {
    const v = numberList(g, name, messages);
    if (!v) return null;
    if (v.length !== 3) { messages.push(`The link's ${name} needs 3 numbers (x, y, z); got ${v.length}.`); return null; }
    out.push([v[0], v[1], v[2]]);
  }
  return out;
}

const num = (x: number) => String(x);
const vecs = (v: Vec3[]) => v.map((p) => p.map(num).join(',')).join(';');

/** The query string (without "?"; a packed chain follows as "#cd=…") for a state. Async because the chain data is compressed. */
export async function encodeState(s: LinkState): Promise<string> {
  const packed = s.chainData ? await packChain(s.chainData) : undefined;
  return encodeStateSync(s, packed !== undefined && packed.length <= MAX_CHAIN_PARAM ? packed : undefined);
}

/** The query string for a state whose chain data (if any) is already packed. */
export function encodeStateSync(s: LinkState, packedChain?: string): string {
  const p = new URLSearchParams();
  p.set('v', String(LINK_VERSION));
  if (s.chain) p.set('chain', s.chain);
  if (s.urdf) p.set('urdf', s.urdf);
  if (s.solver) p.set('solver', s.solver);
  if (s.variant) p.set('variant', s.variant);
  if (s.race && s.race.length > 1) p.set('race', s.race.join(','));
  if (s.mode) p.set('mode', s.mode);
  if (s.q) p.set('q', s.q.map(num).join(','));
  if (s.targets) p.set('t', vecs(s.targets));
  if (s.rpy) p.set('rpy', vecs(s.rpy));
  if (s.iteration) p.set('it', String(s.iteration));
  if (s.sub) p.set('sub', String(s.sub));
  if (s.options) for (const [k, v] of Object.entries(s.options)) if (k !== 'variant') p.set(k, v === Infinity ? 'inf' : String(v));
  if (s.locked && s.locked.length) p.set('lock', s.locked.join(','));
  if (s.obstacles) p.set('obstacles', '1');
  if (s.obstacles && s.obstacleList && s.obstacleList.length) p.set('obs', s.obstacleList.map((o) => [...o.center, o.radius].map(num).join(',')).join(';'));
  if (s.camera) {
    const c = s.camera;
    p.set('view', c.view);
    // full precision: the same link must give the same picture, pixel for pixel
    p.set('cam', [...c.position, ...c.target, c.zoom].map((x) => String(x)).join(','));
  }
  if (s.theme === 'projector') p.set('theme', 'projector');
  return packedChain ? `${p.toString()}#cd=${packedChain}` : p.toString();
}

/** The solver options a link may carry: the registry's (but `variant`, a key of its own), and the page's (registry.ts, ./params.ts). */
const LINK_OPTIONS: readonly OptionSpec[] = [...Object.values(OPTIONS).filter((o) => o.key !== 'variant'), ITERATIONS_PER_FRAME];

const KNOWN = new Set(['v', 'chain', 'cd', 'urdf', 'solver', 'variant', 'race', 'mode', 'q', 't', 'rpy', 'it', 'sub', 'lock', 'obstacles', 'obs', 'view', 'cam', 'theme', ...LINK_OPTIONS.map((x) => x.key as string), ...PAGE_OPTION_KEYS]);

/** Reads a query string (and the fragment, for `cd`). Bad values are dropped with a message each. Never throws. */
export async function decodeState(search: string, hash = ''): Promise<{ state: LinkState; messages: string[] }> {
  const messages: string[] = [];
  const state: LinkState = {};
  let p: URLSearchParams;
  try {
    p = new URLSearchParams(search.length > 2_000_000 ? '' : search);
    if (search.length > 2_000_000) messages.push('The link is too long to read; showing the default chain.');
  } catch {
    return { state, messages: ['The link could not be read; showing the default chain.'] };
  }
  const v = p.get('v');
  const otherVersion = v !== null && v !== String(LINK_VERSION);
  if (otherVersion) {
    messages.push(`This link was made by ${/^\d{1,6}$/.test(v) ? `version ${v}` : 'another version'} of the playground (this is version ${LINK_VERSION}); the settings this version understands were used.`);
  }
  const unknown = [...new Set(p.keys())].filter((k) => !KNOWN.has(k));
  if (unknown.length && !otherVersion) {
    const names = unknown.slice(0, 3).map((k) => JSON.stringify(k.slice(0, 30))).join(', ');
    messages.push(`The link has ${unknown.length === 1 ? 'an unknown setting' : `${unknown.length} unknown settings`} ${names}${unknown.length > 3 ? ', …' : ''}; ${unknown.length === 1 ? 'it was' : 'they were'} ignored.`);
  }
  const chain = p.get('chain');
  if (chain !== null) {
    if (/^[\w.:-]{1,120}$/.test(chain)) state.chain = chain;
    else messages.push('The link names a chain that cannot exist; showing the default chain.');
  }
  let cd = p.get('cd');
  if (cd === null && hash.length > 1 && hash.length <= 2_000_000) {
    try { cd = new URLSearchParams(hash.replace(/^#/, '')).get('cd'); } catch { cd = null; }
  }
  if (cd !== null) {
    if (cd.length > MAX_CHAIN_PARAM) messages.push('The chain in the link is too large to read.');
    else {
      try { state.chainText = await unpackChain(cd); }
      catch { messages.push('The chain in the link is damaged (the link may have been cut short or edited), so it was left out.'); }
    }
  }
  const urdf = p.get('urdf');
  if (urdf !== null) {
    // a path on this site (checked again, against the page's origin, when it is fetched)
    if (/^(?![a-z][\w+.-]*:|[/\\]{2})[^\s\\]{1,300}$/i.test(urdf)) state.urdf = urdf;
    else messages.push(`The link's URDF ${JSON.stringify(urdf.slice(0, 60))} is not a path on this site (such as urdf/ur5.urdf), so it was not opened.`);
  }
  const solver = p.get('solver');
  if (solver !== null) {
    if ((SOLVER_NAMES as readonly string[]).includes(solver)) state.solver = solver as SolverName;
    else messages.push(`The link asks for a solver ${JSON.stringify(solver.slice(0, 30))}, which does not exist; the solvers are ${SOLVER_NAMES.join(', ')}.`);
  }
  const variant = p.get('variant');
  if (variant !== null) {
    if (variant === 'lecture' || variant === 'enhanced' || variant === 'custom') state.variant = variant;
    else messages.push(`The link's variant ${JSON.stringify(variant.slice(0, 30))} is not one of lecture, enhanced, custom; the lecture variant is used.`);
  }
  const race = p.get('race');
  if (race !== null) {
    const parts = race.split(',');
    // the analytic solver's own check needs the chain: the page makes it
    const { entries, messages: bad } = checkRace(parts.slice(0, 16), true);
    if (entries && bad.length === 0 && entries.length === parts.length) state.race = entries;
    else messages.push(`The link's race needs 2 to 4 solver names separated by commas (each may name a variant: ccd:enhanced); it was ignored.${bad.length ? ` ${bad[0]}` : ''}`);
  }
  const mode = p.get('mode');
  if (mode !== null) {
    if ((MODES as readonly string[]).includes(mode)) state.mode = mode as Mode;
    else messages.push(`The link's mode ${JSON.stringify(mode.slice(0, 20))} is not one of fk, ik, step.`);
  }
  const q = p.get('q');
  if (q !== null) { const v = numberList(q, 'pose (q)', messages, MAX_COORDINATE, 20_000); if (v) state.q = v; }
  const t = p.get('t');
  if (t !== null) { const v = vecList(t, 'target', messages); if (v) state.targets = v; }
  const rpy = p.get('rpy');
  if (rpy !== null) { const v = vecList(rpy, 'target rotation', messages); if (v) state.rpy = v; }
  const it = p.get('it');
  if (it !== null) {
    const v = parseNumber(it);
    if (v === null || !Number.isInteger(v) || v < 0) messages.push(`The link's iteration ${JSON.stringify(it.slice(0, 20))} must be a whole number, 0 or more.`);
    else if (v > MAX_LINK_ITERATION) messages.push(`The link asks for iteration ${v}; the playground replays at most ${MAX_LINK_ITERATION}, so it shows the start.`);
    else state.iteration = v;
  }
  const sub = p.get('sub');
  if (sub !== null) {
    const v = parseNumber(sub);
    if (v === null || !Number.isInteger(v) || v < 0 || v > 20_000) messages.push('The link\'s sub-step must be a whole number, 0 or more.');
    else state.sub = v;
  }
  const options: Record<string, number | string | boolean> = {};
  for (const spec of LINK_OPTIONS) {
    const raw = p.get(spec.key);
    if (raw === null) continue;
    const value = spec.type === 'choice' ? raw : spec.type === 'boolean' ? parseBoolean(raw) : parseNumber(raw, spec.allowInfinity);
    if (value === null) { messages.push(`The link's ${spec.label} ${JSON.stringify(raw.slice(0, 20))} is not ${spec.type === 'boolean' ? 'true or false' : 'a number'}; the default is used.`); continue; }
    const r = checkParam(spec, value);
    if (r.ok) options[spec.key] = r.value;
    else messages.push(`From the link: ${r.message} The default is used.`);
  }
  // older links: dampingMode=adaptive|fixed (mapped to the adaptive-damping layer when the page reads the options)
  const dampingMode = p.get('dampingMode');
  if (dampingMode !== null) {
    if (dampingMode === 'adaptive' || dampingMode === 'fixed') options.dampingMode = dampingMode;
    else messages.push(`The link's damping mode ${JSON.stringify(dampingMode.slice(0, 20))} is not adaptive or fixed; the default is used.`);
  }
  if (Object.keys(options).length) state.options = options;
  const lock = p.get('lock');
  if (lock !== null) {
    const v = numberList(lock, 'locked joints', messages, 1e6, 20_000);
    if (v && v.every((x) => Number.isInteger(x) && x >= 0)) state.locked = v;
    else if (v) messages.push('The link\'s locked joints must be variable numbers (0, 1, 2, …).');
  }
  if (p.get('obstacles') === '1') state.obstacles = true;
  const obs = p.get('obs');
  if (obs !== null) {
    const groups = obs.split(';').slice(0, 17).map((g) => numberList(g, 'obstacle', messages));
    if (groups.length <= 16 && groups.every((v) => v && v.length === 4 && v[3] > 0)) state.obstacleList = groups.map((v) => ({ center: [v![0], v![1], v![2]], radius: v![3] }));
    else messages.push('The link\'s obstacles (obs) must be at most 16 spheres of x, y, z, radius (metres, radius > 0); the default obstacle is used.');
  }
  const view = p.get('view'), cam = p.get('cam');
  if (view !== null || cam !== null) {
    const v = cam !== null ? numberList(cam, 'camera', messages) : null;
    if ((view === '3d' || view === 'top') && v && v.length === 7 && v[6] > 0) {
      state.camera = { view, position: [v[0], v[1], v[2]], target: [v[3], v[4], v[5]], zoom: v[6] };
    } else messages.push('The link\'s camera could not be read; the default view is used.');
  }
  const theme = p.get('theme');
  if (theme === 'projector') state.theme = 'projector';
  return { state, messages };
}

// ---------------------------------------------------------------------------------------------
// chain data: deflate-raw + base64url ("z…"), or plain base64url JSON ("j…") where compression is missing

function toBase64Url(bytes: Uint8Array): string {
  let s = '';
  for (let i = 0; i < bytes.length; i += 0x8000) s += String.fromCharCode(...bytes.subarray(i, i + 0x8000));
  return btoa(s).replace(/\+/g, '-').replace(/\//g, '_').replace(/=+$/, '');
}

function fromBase64Url(s: string): Uint8Array {
  const b = atob(s.replace(/-/g, '+').replace(/_/g, '/'));
  const out = new Uint8Array(b.length);
  for (let i = 0; i < b.length; i++) out[i] = b.charCodeAt(i);
  return out;
}

async function pipe(bytes: Uint8Array, stream: CompressionStream | DecompressionStream, limit = 64 * 1024 * 1024): Promise<Uint8Array> {
  const reader = new Blob([bytes as BlobPart]).stream().pipeThrough(stream).getReader();
  const chunks: Uint8Array[] = [];
  let total = 0;
  for (;;) {
    const { done, value } = await reader.read();
    if (done) break;
    total += value.length;
    if (total > limit) throw new Error('too large');
    chunks.push(value);
  }
  const out = new Uint8Array(total);
  let o = 0;
  for (const c of chunks) { out.set(c, o); o += c.length; }
  return out;
}

export async function packChain(chain: ChainDescription): Promise<string> {
  const bytes = new TextEncoder().encode(JSON.stringify(chain));
  if (typeof CompressionStream === 'function') {
    try { return `z${toBase64Url(await pipe(bytes, new CompressionStream('deflate-raw')))}`; } catch { /* fall through */ }
  }
  return `j${toBase64Url(bytes)}`;
}

async function unpackChain(s: string): Promise<string> {
  const kind = s[0], body = fromBase64Url(s.slice(1));
  if (kind === 'z') return new TextDecoder().decode(await pipe(body, new DecompressionStream('deflate-raw')));
  if (kind === 'j') return new TextDecoder().decode(body);
  throw new Error('unknown chain encoding');
}
