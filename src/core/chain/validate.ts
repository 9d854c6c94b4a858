/**
 * Reading a chain description (format `kinematics-chain/1`, see ./types.ts and docs/ARCHITECTURE.md) from JSON
 * text or from an already-parsed value, with messages written for students and teachers.
 *
 * Every message names the chain, the joint or effector (by name and by index) and the field, and
 * says what was expected and what was found, e.g.
 *   Chain "arm": joint "elbow" (joints[1]): field "axis" must be 3 finite numbers, not all zero; got [0, 0, 0].
 *
 * What validation decides, beyond the format's own rules:
 * - `origin` is required, and so is `origin.xyz`; `origin.rpy` may be left out and then means [0, 0, 0].
 * - `axis` is required for every joint type except `fixed`; a fixed joint without one gets [0, 0, 1].
 *   An axis that is given (on any type) must be 3 finite numbers, not all zero; it is normalised to
 *   unit length.
 * - `limits` is optional (absent = unlimited). When given it must hold exactly one [min, max] pair of
 *   finite numbers with min ≤ max per degree of freedom (a fixed joint: none, so [] or leave it out).
 *   min = max is allowed (a locked variable). JSON cannot carry Infinity, so "unlimited" is written by
 *   leaving `limits` out, never with ±Infinity.
 * - `pitch` is required on a screw joint (a finite number, metres per radian; 0 is allowed) and is an
 *   error on any other type: a pitch on a revolute joint almost always means "type" should be "screw".
 * - Joints may be listed in any order (a child before its parent is fine) and there may be several
 *   roots (`parent: null`); the parent graph must have no loops. Joint names must be unique, and so
 *   must effector names (an effector may share a name with a joint: they are separate lists).
 * - Fields that are not part of the format are errors (they are usually typos: "orgin", "limit"),
 *   except names starting with "_" or "$", which are ignored so a file can carry comments.
 * - At most {@link MAX_CHAIN_JOINTS} joints and {@link MAX_CHAIN_EFFECTORS} effectors, and at most
 *   {@link MAX_CHAIN_TEXT_LENGTH} characters of JSON text, so a page never freezes on a bad file.
 *
 * The returned description is a fresh deep copy holding only the format's fields, in a fixed order;
 * the input is never modified. No DOM, no three.js.
 */
import {
  CHAIN_FORMAT,
  JOINT_DOF,
  JOINT_TYPES,
  type ChainDescription,
  type EffectorDescription,
  type JointDescription,
  type JointType,
  type Origin,
  type Vec3Tuple,
} from './types';
import { parseJsonText } from './jsonSyntax';
import { closest, describe, endSentence, formatCount, numericStringHint, quote } from './wording';

export const MAX_CHAIN_JOINTS = 20_000;
export const MAX_CHAIN_EFFECTORS = 20_000;
/** characters of JSON text accepted by {@link parseChain} (64 Mi: far above any real chain) */
export const MAX_CHAIN_TEXT_LENGTH = 64 * 1024 * 1024;

/** One problem in a chain description. `message` is complete and ready to show. */
export class ChainError extends Error {
  /** the chain's name, or else the source name, or else "(unnamed chain)" */
  readonly chain: string;
  /** the source name given to parseChain/validateChain (e.g. a file name), if any */
  readonly source?: string;
  /** the joint's name, when the problem is in a joint that has a valid name */
  readonly joint?: string;
  /** the joint's index in `joints`, when the problem is in a joint */
  readonly jointIndex?: number;
  /** the effector's name, when the problem is in an effector that has a valid name */
  readonly effector?: string;
  /** the effector's index in `effectors`, when the problem is in an effector */
  readonly effectorIndex?: number;
  /** path of the bad field, e.g. `joints[2].axis`, `effectors[0].origin.xyz`, `format`; "" = the whole document */
  readonly field: string;
  /** the message without its leading `Chain "…": ` (for lists that already name the chain) */
  readonly detail: string;
  /** invalid JSON only: 1-based line and column of the problem in the text */
  readonly line?: number;
  readonly column?: number;

  constructor(init: {
    chain: string;
    chainLabel: string;
    source?: string;
    field: string;
    detail: string;
    joint?: string;
    jointIndex?: number;
    effector?: string;
    effectorIndex?: number;
    line?: number;
    column?: number;
  }) {
    super(`${init.chainLabel}: ${init.detail}`);
    this.name = 'ChainError';
    this.chain = init.chain;
    this.field = init.field;
    this.detail = init.detail;
    if (init.source !== undefined) this.source = init.source;
    if (init.joint !== undefined) this.joint = init.joint;
    if (init.jointIndex !== undefined) this.jointIndex = init.jointIndex;
    if (init.effector !== undefined) this.effector = init.effector;
    if (init.effectorIndex !== undefined) this.effectorIndex = init.effectorIndex;
    if (init.line !== undefined) this.line = init.line;
    if (init.column !== undefined) this.column = init.column;
  }
}

type ChainValidation = { ok: true; chain: ChainDescription } | { ok: false; errors: ChainError[] };

/**
 * Parse and validate a chain. `input` is JSON text (a string) or an already-parsed value.
 * Returns a normalised deep copy; throws the first {@link ChainError} found (use
 * {@link validateChain} to get all of them).
 */
export function parseChain(input: string | unknown, sourceName?: string): ChainDescription {
  const result = validateChain(input, sourceName);
  if (!result.ok) throw result.errors[0];
  return result.chain;
}

/** Like {@link parseChain}, but collects every problem instead of throwing. Never throws. */
export function validateChain(input: string | unknown, sourceName?: string): ChainValidation {
  const source = typeof sourceName === 'string' && sourceName.trim() !== '' ? sourceName : undefined;
  let value: unknown = input;
  if (typeof input === 'string') {
    const parsed = readJsonText(input, source);
    if (parsed instanceof ChainError) return { ok: false, errors: [parsed] };
    value = parsed.value;
  }
  const errors: ChainError[] = [];
  const chain = checkChain(value, source, errors);
  return chain && errors.length === 0 ? { ok: true, chain } : { ok: false, errors };
}

/** The chain file's JSON text, or the ChainError that says why it is not one (./jsonSyntax.ts). */
function readJsonText(text: string, source: string | undefined): { value: unknown } | ChainError {
  const fail = (detail: string, line?: number, column?: number) =>
    new ChainError({ chain: source ?? '(unnamed chain)', chainLabel: source !== undefined ? `Chain in ${quote(source)}` : 'Chain (unnamed)', source, field: '', detail, line, column });
  if (text.length > MAX_CHAIN_TEXT_LENGTH) {
    return fail(endSentence(`the text is ${formatCount(text.length)} characters long; the playground reads at most ${formatCount(MAX_CHAIN_TEXT_LENGTH)}, so that the page does not freeze`));
  }
  const parsed = parseJsonText(text);
  return 'value' in parsed ? parsed : fail(parsed.detail, parsed.line, parsed.column);
}

/**
 * A short multi-line text for display: one line per problem, at most `max` (default 12) lines of
 * problems, then "… and N more problems." When all problems are in one chain, the chain is named
 * once in a heading. An empty list gives "".
 */
export function formatErrors(errors: readonly ChainError[] | ChainError, options: { max?: number } = {}): string {
  const list = errors instanceof ChainError ? [errors] : [...errors];
  if (list.length === 0) return '';
  if (list.length === 1) return list[0].message;
  const max = Math.max(1, Math.floor(options.max ?? 12));
  const chains = new Set(list.map((e) => e.chain));
  const oneChain = chains.size === 1;
  const lines: string[] = [];
  if (oneChain) lines.push(`${chainLabelOf(list[0])} has ${list.length} problems:`);
  for (const e of list.slice(0, max)) lines.push(`- ${oneChain ? e.detail : e.message}`);
  const rest = list.length - max;
  if (rest > 0) lines.push(`… and ${rest} more problem${rest === 1 ? '' : 's'}.`);
  return lines.join('\n');
}

function chainLabelOf(e: ChainError): string {
  return e.message.slice(0, e.message.length - e.detail.length - 2);
}

// ---------------------------------------------------------------------------------------------
// Reporting

type Where = { kind: 'top' } | { kind: 'joint'; index: number; name?: string } | { kind: 'effector'; index: number; name?: string };

class Reporter {
  label = '';
  chain = '';
  constructor(
    readonly source: string | undefined,
    readonly errors: ChainError[],
  ) {
    this.setName(undefined);
  }

  setName(name: string | undefined): void {
    if (name !== undefined) {
      this.chain = name;
      this.label = `Chain ${quote(name)}`;
    } else if (this.source !== undefined) {
      this.chain = this.source;
      this.label = `Chain in ${quote(this.source)}`;
    } else {
      this.chain = '(unnamed chain)';
      this.label = 'Chain (unnamed)';
    }
  }

  /**
   * Report a problem with `local` (a field path inside the joint/effector, or at the top level;
   * "" = the element itself). `problem` continues the sentence after `field "local"`.
   */
  report(where: Where, local: string, problem: string): void {
    let prefix = '';
    let path = local;
    const init: Partial<ConstructorParameters<typeof ChainError>[0]> = {};
    if (where.kind !== 'top') {
      const list = where.kind === 'joint' ? 'joints' : 'effectors';
      const element = `${list}[${where.index}]`;
      path = local === '' ? element : `${element}.${local}`;
      if (where.kind === 'joint') {
        init.jointIndex = where.index;
        if (where.name !== undefined) init.joint = where.name;
      } else {
        init.effectorIndex = where.index;
        if (where.name !== undefined) init.effector = where.name;
      }
      if (local === '') prefix = `${element} `;
      else {
        const noun = where.kind === 'joint' ? 'joint' : 'effector';
        prefix = where.name !== undefined ? `${noun} ${quote(where.name)} (${element}): ` : `${noun} at ${element}: `;
      }
    }
    const detail = local === '' ? `${prefix}${problem}` : `${prefix}field ${quote(local)} ${problem}`;
    this.errors.push(
      new ChainError({
        ...init,
        chain: this.chain,
        chainLabel: this.label,
        source: this.source,
        field: path,
        detail: endSentence(detail),
      }),
    );
  }
}

const TOP_KEYS = ['format', 'name', 'description', 'joints', 'effectors'] as const;
const JOINT_KEYS = ['name', 'parent', 'type', 'origin', 'axis', 'pitch', 'limits'] as const;
const EFFECTOR_KEYS = ['name', 'parent', 'origin'] as const;
const ORIGIN_KEYS = ['xyz', 'rpy'] as const;

/** variables of each type, in q order (see the table in ./types.ts) */
const VARIABLES: Readonly<Record<JointType, readonly string[]>> = {
  revolute: ['θ (rad)'],
  prismatic: ['d (m)'],
  cylindrical: ['θ (rad)', 'd (m)'],
  screw: ['θ (rad)'],
  planar: ['u (m)', 'v (m)', 'φ (rad)'],
  spherical: ['rx (rad)', 'ry (rad)', 'rz (rad)'],
  fixed: [],
};

/** what people coming from URDF, Unity or a textbook might write instead */
const TYPE_HINTS: Readonly<Record<string, string>> = {
  continuous: 'URDF\'s "continuous" is "revolute" without "limits"',
  hinge: 'a hinge is "revolute"',
  rotational: 'use "revolute"',
  rotary: 'use "revolute"',
  slider: 'a slider is "prismatic"',
  sliding: 'use "prismatic"',
  linear: 'use "prismatic"',
  translational: 'use "prismatic"',
  ball: 'a ball joint is "spherical"',
  balljoint: 'a ball joint is "spherical"',
  'ball-and-socket': 'a ball-and-socket joint is "spherical"',
  helical: 'a helical joint is "screw"',
  floating: 'a floating base is not supported; chain a planar or prismatic and spherical joint instead',
  weld: 'use "fixed"',
};

function checkChain(value: unknown, source: string | undefined, errors: ChainError[]): ChainDescription | null {
  const r = new Reporter(source, errors);
  const top: Where = { kind: 'top' };

  if (!isPlainObject(value)) {
    let problem = `the top level must be a JSON object {"format": ${quote(CHAIN_FORMAT)}, "name": …, "joints": […], "effectors": […]}; got ${describe(value)}`;
    if (Array.isArray(value) && value.length > 0 && isPlainObject(value[0]) && 'type' in value[0]) {
      problem += ' (this looks like only the list of joints: put it under "joints" in an object)';
    }
    r.errors.push(new ChainError({ chain: r.chain, chainLabel: r.label, source, field: '', detail: endSentence(problem) }));
    return null;
  }

  // The name first, so that every later message can use it.
  let name: string | undefined;
  if (!has(value, 'name')) r.report(top, 'name', 'is missing; give the chain a name, e.g. "name": "arm"');
  else {
    const problem = checkName(value.name);
    if (problem) r.report(top, 'name', problem);
    else name = value.name as string;
  }
  r.setName(name);

  if (!has(value, 'format')) r.report(top, 'format', `is missing; expected ${quote(CHAIN_FORMAT)}`);
  else if (value.format !== CHAIN_FORMAT) {
    let problem = `must be ${quote(CHAIN_FORMAT)}; got ${describe(value.format)}`;
    if (typeof value.format === 'string' && /^kinematics-chain\/\d+$/.test(value.format.trim()) && value.format.trim() !== CHAIN_FORMAT) {
      problem += ' (this playground reads version 1 of the format only)';
    }
    r.report(top, 'format', problem);
  }

  let description: string | undefined;
  if (has(value, 'description') && value.description !== undefined) {
    if (typeof value.description !== 'string') r.report(top, 'description', `must be a string (it is optional); got ${describe(value.description)}`);
    else description = value.description;
  }

  checkUnknownKeys(r, top, '', value, TOP_KEYS, 'a chain');

  // Joints, one by one.
  const joints: (JointDescription | null)[] = [];
  const jointInfo: { name?: string; parent?: string | null }[] = [];
  let jointsOk = false;
  if (!has(value, 'joints')) r.report(top, 'joints', 'is missing; expected a list of joints, e.g. [{"name": "j1", "parent": null, "type": "revolute", …}]');
  else if (!Array.isArray(value.joints)) r.report(top, 'joints', `must be a list of joints [ … ]; got ${describe(value.joints)}`);
  else if (value.joints.length === 0) r.report(top, 'joints', 'must list at least one joint; got an empty list []');
  else if (value.joints.length > MAX_CHAIN_JOINTS) {
    r.report(top, 'joints', `has ${formatCount(value.joints.length)} joints; the playground accepts at most ${formatCount(MAX_CHAIN_JOINTS)}, so that the page does not freeze`);
  } else {
    jointsOk = true;
    const list = value.joints as unknown[];
    for (let i = 0; i < list.length; i++) {
      const info: { name?: string; parent?: string | null } = {};
      joints.push(checkJoint(r, list[i], i, info));
      jointInfo.push(info);
    }
  }

  // Names, parents, loops.
  const jointIndexByName = new Map<string, number>();
  if (jointsOk) checkJointGraph(r, jointInfo, jointIndexByName);

  // Effectors.
  const effectors: (EffectorDescription | null)[] = [];
  if (!has(value, 'effectors')) {
    r.report(top, 'effectors', 'is missing; a chain needs at least one effector (the point that IK moves), e.g. [{"name": "tip", "parent": "<a joint>", "origin": {"xyz": [0, 0, 0]}}]');
  } else if (!Array.isArray(value.effectors)) r.report(top, 'effectors', `must be a list of effectors [ … ]; got ${describe(value.effectors)}`);
  else if (value.effectors.length === 0) r.report(top, 'effectors', 'must list at least one effector (the point that IK moves); got an empty list []');
  else if (value.effectors.length > MAX_CHAIN_EFFECTORS) {
    r.report(top, 'effectors', `has ${formatCount(value.effectors.length)} effectors; the playground accepts at most ${formatCount(MAX_CHAIN_EFFECTORS)}, so that the page does not freeze`);
  } else {
    const list = value.effectors as unknown[];
    const effectorIndexByName = new Map<string, number>();
    for (let k = 0; k < list.length; k++) {
      effectors.push(checkEffector(r, list[k], k, jointsOk ? jointIndexByName : null, effectorIndexByName));
    }
  }

  if (errors.length > 0 || name === undefined) return null;
  const chain: ChainDescription = {
    format: CHAIN_FORMAT,
    name,
    ...(description !== undefined ? { description } : {}),
    joints: joints as JointDescription[],
    effectors: effectors as EffectorDescription[],
  };
  return chain;
}

function checkName(v: unknown): string | null {
  if (typeof v !== 'string') return `must be a non-empty string; got ${describe(v)}`;
  if (v.trim() === '') return `must not be empty or blank; got ${describe(v)}`;
  return null;
}

/** The "name" of a joint or effector object, or undefined after reporting it missing (with `hint`) or not a valid name. */
function checkNameField(r: Reporter, raw: Record<string, unknown>, where: Where, hint: string): string | undefined {
  if (!has(raw, 'name')) { r.report(where, 'name', `is missing; ${hint}`); return undefined; }
  const problem = checkName(raw.name);
  if (problem) { r.report(where, 'name', problem); return undefined; }
  return raw.name as string;
}

function checkJoint(r: Reporter, raw: unknown, i: number, info: { name?: string; parent?: string | null }): JointDescription | null {
  if (!isPlainObject(raw)) {
    r.report({ kind: 'joint', index: i }, '', `must be an object with "name", "parent", "type", "origin" and "axis"; got ${describe(raw)}`);
    return null;
  }
  const before = r.errors.length;

  // name (first, so the other messages can use it)
  const name = checkNameField(r, raw, { kind: 'joint', index: i }, 'every joint needs a unique name, e.g. "name": "elbow"');
  info.name = name;
  const w: Where = { kind: 'joint', index: i, name };

  // parent (existence is checked later, once all names are known)
  let parent: string | null = null;
  if (!has(raw, 'parent')) r.report(w, 'parent', 'is missing; give the parent joint\'s name, or null for the root joint');
  else if (raw.parent === null) info.parent = parent = null;
  else if (typeof raw.parent !== 'string') r.report(w, 'parent', `must be the name of the parent joint (a string), or null for the root joint; got ${describe(raw.parent)}`);
  else if (raw.parent.trim() === '') r.report(w, 'parent', `must not be empty; use null (without quotes) for the root joint; got ${describe(raw.parent)}`);
  else info.parent = parent = raw.parent;

  // type
  let type: JointType | undefined;
  const validTypes = JOINT_TYPES.map(quote).join(', ');
  if (!has(raw, 'type')) r.report(w, 'type', `is missing; expected one of ${validTypes}`);
  else if (typeof raw.type === 'string' && (JOINT_TYPES as readonly string[]).includes(raw.type)) type = raw.type as JointType;
  else {
    let problem = `must be one of ${validTypes}; got ${describe(raw.type)}`;
    if (typeof raw.type === 'string') {
      const t = raw.type.trim().toLowerCase();
      if ((JOINT_TYPES as readonly string[]).includes(t)) problem += ` (write it exactly, in lower case: ${quote(t)})`;
      else if (TYPE_HINTS[t]) problem += ` (${TYPE_HINTS[t]})`;
      else {
        const guess = closest(t, JOINT_TYPES);
        if (guess) problem += ` (did you mean ${quote(guess)}?)`;
      }
    }
    r.report(w, 'type', problem);
  }

  // origin
  const origin = checkOrigin(r, w, raw);

  // axis: required except on fixed joints; if given, always checked
  let axis: Vec3Tuple | undefined;
  const axisExpected = '3 finite numbers, not all zero';
  if (!has(raw, 'axis') || raw.axis === undefined) {
    if (type === 'fixed') axis = [0, 0, 1];
    else if (type !== undefined) r.report(w, 'axis', `is missing; a ${type} joint needs an axis: ${axisExpected}, e.g. [0, 0, 1]`);
  } else {
    const v = readVec3(raw.axis);
    if (typeof v === 'string' || v === null) r.report(w, 'axis', `must be ${axisExpected}; got ${describe(raw.axis)}${v ? ` (${v})` : ''}`);
    else {
      const n = Math.hypot(v[0], v[1], v[2]);
      if (n === 0) r.report(w, 'axis', `must be ${axisExpected}; got ${describe(raw.axis)}`);
      else if (!Number.isFinite(n)) r.report(w, 'axis', `must be ${axisExpected}, small enough to normalise; got ${describe(raw.axis)}`);
      else axis = [v[0] / n, v[1] / n, v[2] / n];
    }
  }

  // pitch: screw only
  let pitch: number | undefined;
  const hasPitch = has(raw, 'pitch') && raw.pitch !== undefined;
  if (type === 'screw') {
    if (!hasPitch) r.report(w, 'pitch', 'is missing; a screw joint needs its pitch: a finite number, in metres of travel per radian of turn, e.g. 0.01');
    else if (typeof raw.pitch !== 'number' || !Number.isFinite(raw.pitch)) r.report(w, 'pitch', `must be a finite number (metres per radian); got ${describe(raw.pitch)}${numericStringHint(raw.pitch)}`);
    else pitch = raw.pitch;
  } else if (type !== undefined && hasPitch) {
    r.report(w, 'pitch', `only applies to a screw joint, but this joint's type is ${quote(type)}; remove "pitch", or set "type" to "screw"`);
  }

  // limits: one [min, max] per degree of freedom
  let limits: [number, number][] | undefined;
  if (has(raw, 'limits') && raw.limits !== undefined) limits = checkLimits(r, w, raw.limits, type);

  checkUnknownKeys(r, w, '', raw, JOINT_KEYS, 'a joint');

  if (r.errors.length > before || name === undefined || type === undefined || origin === null || axis === undefined) return null;
  const joint: JointDescription = { name, parent, type, origin, axis };
  if (pitch !== undefined) joint.pitch = pitch;
  if (limits !== undefined) joint.limits = limits;
  return joint;
}

function checkLimits(r: Reporter, w: Where, raw: unknown, type: JointType | undefined): [number, number][] | undefined {
  const example = '[[-1.57, 1.57]]';
  if (!Array.isArray(raw)) {
    r.report(w, 'limits', `must be a list of [min, max] pairs, one per degree of freedom, e.g. ${example} (leave "limits" out for no limits); got ${describe(raw)}`);
    return undefined;
  }
  let countOk = true;
  let checkPairs = raw.length <= 12;
  if (type !== undefined) {
    const dof = JOINT_DOF[type];
    const vars = VARIABLES[type];
    if (raw.length !== dof) {
      countOk = false;
      if (dof === 0) {
        r.report(w, 'limits', `must be left out (or be []) on a fixed joint, which has no degrees of freedom; got ${raw.length} ${raw.length === 1 ? 'entry' : 'entries'}: ${describe(raw)}`);
      } else if (dof === 1 && raw.length === 2 && typeof raw[0] === 'number' && typeof raw[1] === 'number') {
        r.report(w, 'limits', `must be a list of 1 [min, max] pair for a ${type} joint (for ${vars[0]}); got ${describe(raw)}: write [${describe(raw)}] instead`);
        checkPairs = false;
      } else {
        const pairs = dof === 1 ? '1 [min, max] pair' : `${dof} [min, max] pairs`;
        r.report(w, 'limits', `must have ${pairs} for a ${type} joint (one for each of ${vars.join(', ')}); got ${raw.length} ${raw.length === 1 ? 'entry' : 'entries'}: ${describe(raw)}`);
      }
    }
  }
  // With the wrong count, still check the pairs (when there are few), so every problem shows at once.
  if (!checkPairs) return undefined;
  const out: [number, number][] = [];
  let pairsOk = true;
  for (let k = 0; k < raw.length; k++) {
    const local = `limits[${k}]`;
    const varName = type !== undefined && k < VARIABLES[type].length ? ` (for ${VARIABLES[type][k]})` : '';
    const pair = raw[k];
    const expected = `must be [min, max], two finite numbers${varName}`;
    if (!Array.isArray(pair) || pair.length !== 2) {
      r.report(w, local, `${expected}; got ${describe(pair)}`);
      pairsOk = false;
      continue;
    }
    const [lo, hi] = pair as unknown[];
    if (typeof lo !== 'number' || typeof hi !== 'number') {
      r.report(w, local, `${expected}; got ${describe(pair)}${numericStringHint(typeof lo !== 'number' ? lo : hi)}`);
      pairsOk = false;
    } else if (!Number.isFinite(lo) || !Number.isFinite(hi)) {
      r.report(w, local, `${expected}; got ${describe(pair)} (for no limit, leave "limits" out of the joint)`);
      pairsOk = false;
    } else if (lo > hi) {
      r.report(w, local, `is inverted: min ${describe(lo)} is greater than max ${describe(hi)}${varName}; write [${describe(hi)}, ${describe(lo)}]`);
      pairsOk = false;
    } else out.push([lo, hi]);
  }
  return countOk && pairsOk ? out : undefined;
}

function checkOrigin(r: Reporter, w: Where, raw: Record<string, unknown>): Origin | null {
  const shape = '{"xyz": [x, y, z], "rpy": [roll, pitch, yaw]}';
  if (!has(raw, 'origin') || raw.origin === undefined) {
    r.report(w, 'origin', `is missing; expected ${shape} (metres and radians; "rpy" may be left out for no rotation)`);
    return null;
  }
  const o = raw.origin;
  if (!isPlainObject(o)) {
    r.report(w, 'origin', `must be an object ${shape}; got ${describe(o)}`);
    return null;
  }
  let ok = true;
  let xyz: Vec3Tuple | undefined;
  if (!has(o, 'xyz') || o.xyz === undefined) {
    r.report(w, 'origin.xyz', 'is missing; expected 3 finite numbers (x, y, z in metres), e.g. [0, 0, 0]');
    ok = false;
  } else {
    const v = readVec3(o.xyz);
    if (Array.isArray(v)) xyz = v;
    else {
      r.report(w, 'origin.xyz', `must be 3 finite numbers (x, y, z in metres); got ${describe(o.xyz)}${v ? ` (${v})` : ''}`);
      ok = false;
    }
  }
  let rpy: Vec3Tuple = [0, 0, 0];
  if (has(o, 'rpy') && o.rpy !== undefined) {
    const v = readVec3(o.rpy);
    if (Array.isArray(v)) rpy = v;
    else {
      r.report(w, 'origin.rpy', `must be 3 finite numbers (roll, pitch, yaw in radians), or be left out for no rotation; got ${describe(o.rpy)}${v ? ` (${v})` : ''}`);
      ok = false;
    }
  }
  checkUnknownKeys(r, w, 'origin.', o, ORIGIN_KEYS, 'an origin');
  return ok && xyz ? { xyz, rpy } : null;
}

/** A triple of finite numbers, or null (not 3 finite numbers), or a hint string explaining why. */
function readVec3(v: unknown): Vec3Tuple | string | null {
  let items: ArrayLike<unknown>;
  if (Array.isArray(v)) items = v;
  else if (ArrayBuffer.isView(v) && !(v instanceof DataView)) items = v as unknown as ArrayLike<number>;
  else return null;
  if (items.length !== 3) return `${items.length} item${items.length === 1 ? '' : 's'}, not 3`;
  const out: number[] = [];
  for (let k = 0; k < 3; k++) {
    const x = items[k];
    if (typeof x !== 'number') return numericStringHint(x).replace(/^ \(|\)$/g, '') || null;
    if (!Number.isFinite(x)) return null;
    out.push(x);
  }
  return out as Vec3Tuple;
}


function checkJointGraph(r: Reporter, info: { name?: string; parent?: string | null }[], indexByName: Map<string, number>): void {
  const n = info.length;
  for (let i = 0; i < n; i++) {
    const name = info[i].name;
    if (name === undefined) continue;
    const first = indexByName.get(name);
    if (first === undefined) indexByName.set(name, i);
    else r.report({ kind: 'joint', index: i, name }, 'name', `repeats ${quote(name)}, already the name of joints[${first}]; joint names must be unique`);
  }

  // parentIndex[i]: index of i's parent, −1 for a root or a parent that could not be resolved.
  const parentIndex = new Int32Array(n).fill(-1);
  for (let i = 0; i < n; i++) {
    const p = info[i].parent;
    if (p === undefined || p === null) continue;
    const w: Where = { kind: 'joint', index: i, name: info[i].name };
    if (p === info[i].name) {
      r.report(w, 'parent', `is ${quote(p)}, the joint itself; a joint cannot be its own parent (use null for the root joint)`);
      continue;
    }
    const j = indexByName.get(p);
    if (j === undefined) r.report(w, 'parent', `names ${quote(p)}, but no joint in this chain has that name${nameSuggestion(p, indexByName)}`);
    else parentIndex[i] = j;
  }

  // Loops: follow parents from every joint; a walk that comes back onto itself has found a loop.
  // state 0 = not visited, 1 = on the current walk, 2 = done. O(n) in all.
  const state = new Uint8Array(n);
  const walk: number[] = [];
  for (let start = 0; start < n; start++) {
    if (state[start] !== 0) continue;
    walk.length = 0;
    let i = start;
    while (i !== -1 && state[i] === 0) {
      state[i] = 1;
      walk.push(i);
      i = parentIndex[i];
    }
    if (i !== -1 && state[i] === 1) {
      const loop = walk.slice(walk.indexOf(i));
      reportLoop(r, loop, info);
    }
    for (const k of walk) state[k] = 2;
  }
}

function reportLoop(r: Reporter, loop: number[], info: { name?: string }[]): void {
  // Start the description at the lowest index, so the report is stable.
  let first = 0;
  for (let k = 1; k < loop.length; k++) if (loop[k] < loop[first]) first = k;
  const ordered = [...loop.slice(first), ...loop.slice(0, first)];
  const shown = ordered.slice(0, 8).map((k) => quote(info[k].name ?? `joints[${k}]`));
  const chainText =
    ordered.length <= 8 ? `${shown.join(' → ')} → ${shown[0]}` : `${shown.join(' → ')} → … → ${shown[0]} (${formatCount(ordered.length)} joints in the loop)`;
  const start = ordered[0];
  r.report(
    { kind: 'joint', index: start, name: info[start].name },
    'parent',
    `makes a loop of parents: ${chainText} (each arrow points to that joint's parent); joints must form a tree whose root has "parent": null`,
  );
}

function checkEffector(
  r: Reporter,
  raw: unknown,
  k: number,
  jointIndexByName: Map<string, number> | null,
  effectorIndexByName: Map<string, number>,
): EffectorDescription | null {
  if (!isPlainObject(raw)) {
    r.report({ kind: 'effector', index: k }, '', `must be an object with "name", "parent" and "origin"; got ${describe(raw)}`);
    return null;
  }
  const before = r.errors.length;
  const name = checkNameField(r, raw, { kind: 'effector', index: k }, 'every effector needs a unique name, e.g. "name": "tip"');
  const w: Where = { kind: 'effector', index: k, name };
  if (name !== undefined) {
    const first = effectorIndexByName.get(name);
    if (first === undefined) effectorIndexByName.set(name, k);
    else r.report(w, 'name', `repeats ${quote(name)}, already the name of effectors[${first}]; effector names must be unique`);
  }

  let parent: string | undefined;
  if (!has(raw, 'parent')) r.report(w, 'parent', 'is missing; give the name of the joint that carries the effector');
  else if (typeof raw.parent !== 'string' || raw.parent.trim() === '') {
    r.report(w, 'parent', `must be the name of the joint that carries the effector (a non-empty string); got ${describe(raw.parent)}`);
  } else if (jointIndexByName && !jointIndexByName.has(raw.parent)) {
    // Only when the joints list itself was usable; otherwise that is the problem to fix first.
    r.report(w, 'parent', `names ${quote(raw.parent)}, but no joint in this chain has that name${nameSuggestion(raw.parent, jointIndexByName)}`);
  } else parent = raw.parent;

  const origin = checkOrigin(r, w, raw);
  checkUnknownKeys(r, w, '', raw, EFFECTOR_KEYS, 'an effector');
  if (r.errors.length > before || name === undefined || parent === undefined || origin === null) return null;
  return { name, parent, origin };
}

function checkUnknownKeys(r: Reporter, w: Where, prefix: string, obj: Record<string, unknown>, known: readonly string[], what: string): void {
  let reported = 0;
  for (const key of Object.keys(obj)) {
    if (known.includes(key) || key.startsWith('_') || key.startsWith('$')) continue;
    if (reported++ >= 5) break;
    const guess = closest(key, known) ?? known.find((k) => k.toLowerCase() === key.toLowerCase());
    const hint = guess ? ` (did you mean ${quote(guess)}?)` : '';
    r.report(
      w,
      `${prefix}${key}`,
      `is not part of ${what}${hint}; ${what} has ${known.map(quote).join(', ')} (fields starting with "_" are ignored, for comments)`,
    );
  }
}

function nameSuggestion(name: string, indexByName: Map<string, number>): string {
  const lower = name.toLowerCase();
  if (indexByName.size <= 500) {
    const names = [...indexByName.keys()];
    // Edit distance misleads on short numbered names ("j4" is not a typo of "j1"), so only past 4 letters.
    const guess = names.find((k) => k.toLowerCase() === lower) ?? (name.length > 4 ? closest(name, names) : undefined);
    if (guess) return ` (did you mean ${quote(guess)}?)`;
    if (names.length > 0 && names.length <= 8) return `; the joints are ${names.map(quote).join(', ')}`;
  }
  return '';
}

function isPlainObject(v: unknown): v is Record<string, unknown> {
  return typeof v === 'object' && v !== null && !Array.isArray(v) && !ArrayBuffer.isView(v);
}

function has(obj: Record<string, unknown>, key: string): boolean {
  return Object.prototype.hasOwnProperty.call(obj, key);
}
