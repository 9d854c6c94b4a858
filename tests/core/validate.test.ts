import { readFileSync, readdirSync } from 'node:fs';
import { fileURLToPath } from 'node:url';
import fc from 'fast-check';
import { describe, expect, it } from 'vitest';
import { CHAIN_FORMAT, JOINT_DOF, JOINT_TYPES, type JointType } from '../../src/core/chain/types';
import {
  ChainError,
  MAX_CHAIN_EFFECTORS,
  MAX_CHAIN_JOINTS,
  formatErrors,
  parseChain,
  validateChain,
} from '../../src/core/chain/validate';
import { locateJsonError } from '../../src/core/chain/jsonSyntax';

import { arm, type Loose } from '../fixtures/arm';

const chainsDir = fileURLToPath(new URL('../../public/chains/', import.meta.url));
const exampleFiles = readdirSync(chainsDir).filter((f) => f.endsWith('.json'));

const index = (name: string) => arm().joints.findIndex((j: { name: string }) => j.name === name);

function mutated(change: (c: Loose) => void): Loose {
  const c = arm();
  change(c);
  return c;
}

function errorsOf(input: unknown, source?: string): ChainError[] {
  const result = validateChain(input, source);
  if (result.ok) throw new Error('expected the chain to be rejected, but it was accepted');
  expect(result.errors.length).toBeGreaterThan(0);
  for (const e of result.errors) checkWording(e);
  return result.errors;
}

/** Every message: a ChainError, no leaked "undefined"/"[object Object]", ends as a sentence. */
function checkWording(e: unknown): void {
  expect(e).toBeInstanceOf(ChainError);
  expect(e).toBeInstanceOf(Error);
  const err = e as ChainError;
  expect(err.name).toBe('ChainError');
  expect(err.message).not.toMatch(/undefined|\[object |TypeError|at Object\.|\n/);
  expect(err.message).toMatch(/[.!?]$/);
  expect(err.message.endsWith(err.detail)).toBe(true);
}

interface Expect {
  /** the joint, by name (or null when it has none) and index */
  joint?: [string | null, number];
  effector?: [string | null, number];
  chainLabel?: string;
  /** extra fragments the message must contain */
  says?: (string | RegExp)[];
}

/**
 * Validate `input`, expect a problem at exactly `field`, and check that its message names the chain,
 * the joint or effector (by name and index) and the field. Also checks that parseChain throws a
 * ChainError. Returns the error.
 */
function expectProblem(input: unknown, field: string, want: Expect = {}): ChainError {
  const errors = errorsOf(input);
  const e = errors.find((x) => x.field === field);
  if (!e) throw new Error(`no error at field "${field}"; got:\n${errors.map((x) => `${x.field}: ${x.message}`).join('\n')}`);
  expect(e.message.startsWith(`${want.chainLabel ?? 'Chain "arm"'}: `)).toBe(true);
  expect(e.chain).toBe(want.chainLabel === undefined ? 'arm' : e.chain);
  let local = field;
  if (want.joint) {
    const [name, i] = want.joint;
    const element = `joints[${i}]`;
    expect(e.jointIndex).toBe(i);
    expect(e.joint).toBe(name ?? undefined);
    if (field === element) local = '';
    else {
      expect(field.startsWith(`${element}.`)).toBe(true);
      local = field.slice(element.length + 1);
      expect(e.message).toContain(name !== null ? `joint "${name}" (${element}): ` : `joint at ${element}: `);
    }
    if (local === '') expect(e.message).toContain(element);
  } else if (want.effector) {
    const [name, k] = want.effector;
    const element = `effectors[${k}]`;
    expect(e.effectorIndex).toBe(k);
    expect(e.effector).toBe(name ?? undefined);
    expect(field.startsWith(`${element}`)).toBe(true);
    local = field === element ? '' : field.slice(element.length + 1);
    expect(e.message).toContain(local === '' ? element : name !== null ? `effector "${name}" (${element}): ` : `effector at ${element}: `);
  } else {
    expect(e.jointIndex).toBeUndefined();
    expect(e.effectorIndex).toBeUndefined();
  }
  if (local !== '') expect(e.message).toContain(`field "${local}" `);
  for (const s of want.says ?? []) {
    if (typeof s === 'string') expect(e.message).toContain(s);
    else expect(e.message).toMatch(s);
  }
  let thrown: unknown;
  try {
    parseChain(input);
  } catch (x) {
    thrown = x;
  }
  expect(thrown, 'parseChain should throw a ChainError').toBeInstanceOf(ChainError);
  expect((thrown as ChainError).message).toBe(errors[0].message);
  return e;
}

const jointOf = (name: string): [string, number] => [name, index(name)];

// -------------------------------------------------------------------------------------------------

describe('shipped examples', () => {
  it('there are examples to check', () => {
    expect(exampleFiles.length).toBeGreaterThanOrEqual(10);
  });

  it.each(exampleFiles)('%s parses, from text and from a parsed value, to the same chain', (file) => {
    const text = readFileSync(`${chainsDir}${file}`, 'utf8');
    const fromText = parseChain(text, file);
    const raw = JSON.parse(text);
    const fromValue = parseChain(raw, file);
    expect(fromValue).toEqual(fromText);
    expect(fromText.format).toBe(CHAIN_FORMAT);
    expect(fromText.name).toBe(raw.name);
    expect(fromText.joints.length).toBe(raw.joints.length);
    expect(fromText.effectors.length).toBe(raw.effectors.length);
    for (const j of fromText.joints) {
      expect(Math.hypot(...j.axis)).toBeCloseTo(1, 14);
      expect(j.origin.xyz).toHaveLength(3);
      expect(j.origin.rpy).toHaveLength(3);
      if (j.limits) expect(j.limits).toHaveLength(JOINT_DOF[j.type]);
    }
  });
});

describe('normalisation', () => {
  it('accepts the test chain and keeps its values', () => {
    const c = parseChain(arm());
    expect(c.name).toBe('arm');
    expect(c.description).toBe('test chain');
    expect(c.joints.map((j) => j.type)).toEqual(['revolute', 'revolute', 'prismatic', 'cylindrical', 'screw', 'planar', 'spherical', 'fixed']);
    expect(c.joints[4].pitch).toBe(0.05);
    expect(c.joints[3].limits).toEqual([[-1, 1], [0, 0.2]]);
  });

  it('normalises axes to unit length', () => {
    const c = parseChain(mutated((c) => ((c.joints[0].axis = [0, 0, 2]), (c.joints[1].axis = [3, 4, 0]))));
    expect(c.joints[0].axis).toEqual([0, 0, 1]);
    expect(c.joints[1].axis[0]).toBeCloseTo(0.6, 15);
    expect(c.joints[1].axis[1]).toBeCloseTo(0.8, 15);
    expect(c.joints[1].axis[2]).toBe(0);
  });

  it('gives rpy = [0, 0, 0] when only xyz is given', () => {
    const c = parseChain(arm());
    expect(c.effectors[1].origin).toEqual({ xyz: [0, 0, 0.05], rpy: [0, 0, 0] });
  });

  it('gives a fixed joint without an axis the axis [0, 0, 1]', () => {
    expect(parseChain(arm()).joints[7].axis).toEqual([0, 0, 1]);
  });

  it('keeps "limits" only where given, and "pitch" only on screws', () => {
    const c = parseChain(arm());
    expect('limits' in c.joints[1]).toBe(false);
    expect('limits' in c.joints[0]).toBe(true);
    expect(c.joints.filter((j) => 'pitch' in j).map((j) => j.name)).toEqual(['screw']);
  });

  it('returns a deep copy: the input is untouched and shares nothing with the output', () => {
    const input = arm();
    const before = JSON.stringify(input);
    const c = parseChain(input);
    expect(JSON.stringify(input)).toBe(before);
    expect(c).not.toBe(input);
    expect(c.joints).not.toBe(input.joints);
    expect(c.joints[0].origin).not.toBe(input.joints[0].origin);
    expect(c.joints[0].origin.xyz).not.toBe(input.joints[0].origin.xyz);
    expect(c.joints[0].limits![0]).not.toBe(input.joints[0].limits[0]);
    c.joints[0].limits![0][0] = 99;
    expect(input.joints[0].limits[0][0]).toBe(-3);
  });

  it('ignores fields starting with "_" or "$" and leaves them out of the result', () => {
    const c = parseChain(mutated((c) => ((c._comment = 'hi'), (c.joints[0]._note = 'x'), (c.joints[0].origin.$unit = 'm'))));
    expect('_comment' in c).toBe(false);
    expect('_note' in c.joints[0]).toBe(false);
    expect('$unit' in c.joints[0].origin).toBe(false);
  });

  it('accepts joints listed child-before-parent, and several roots', () => {
    const c = parseChain(mutated((c) => c.joints.reverse()));
    expect(c.joints[0].name).toBe('flange');
    const forest = mutated((c) => (c.joints[3].parent = null));
    expect(validateChain(forest).ok).toBe(true);
  });

  it('accepts a fixed joint with "limits": [] and keeps it', () => {
    expect(parseChain(mutated((c) => (c.joints[7].limits = []))).joints[7].limits).toEqual([]);
  });

  it('accepts equal min and max (a locked variable) and pitch 0', () => {
    expect(validateChain(mutated((c) => ((c.joints[0].limits = [[0.5, 0.5]]), (c.joints[4].pitch = 0)))).ok).toBe(true);
  });

  it('accepts a typed array as a vector in an already-parsed value', () => {
    const c = parseChain(mutated((c) => (c.joints[0].axis = new Float64Array([0, 2, 0]))));
    expect(c.joints[0].axis).toEqual([0, 1, 0]);
    expect(Array.isArray(c.joints[0].axis)).toBe(true);
  });

  it('accepts text with a byte-order mark', () => {
    expect(parseChain(`\uFEFF${JSON.stringify(arm())}`).name).toBe('arm');
  });

  it('accepts the largest chain it allows (its speed is the benchmark\'s business, not a timed test)', () => {
    const c = arm();
    c.joints = Array.from({ length: MAX_CHAIN_JOINTS }, (_, i) => ({
      name: `j${i}`,
      parent: i === 0 ? null : `j${i - 1}`,
      type: 'revolute',
      origin: { xyz: [0.01, 0, 0], rpy: [0, 0, 0] },
      axis: [0, 0, 1],
    }));
    c.effectors = [{ name: 'tip', parent: `j${MAX_CHAIN_JOINTS - 1}`, origin: { xyz: [0, 0, 0] } }];
    expect(parseChain(JSON.stringify(c)).joints).toHaveLength(MAX_CHAIN_JOINTS);
  });
});

// -------------------------------------------------------------------------------------------------

describe('the message format', () => {
  it('reads like the documented example', () => {
    const e = expectProblem(mutated((c) => (c.joints[1].axis = [0, 0, 0])), 'joints[1].axis', { joint: ['elbow', 1] });
    expect(e.message).toBe('Chain "arm": joint "elbow" (joints[1]): field "axis" must be 3 finite numbers, not all zero; got [0, 0, 0].');
    expect(e.detail).toBe('joint "elbow" (joints[1]): field "axis" must be 3 finite numbers, not all zero; got [0, 0, 0].');
  });

  it('collects every problem at once, in document order within a phase', () => {
    const errors = errorsOf(
      mutated((c) => {
        c.format = 'nope';
        c.joints[1].axis = [0, 0, 0];
        c.joints[2].limits = [[1, 0]];
        c.effectors[0].parent = 'nowhere';
      }),
    );
    expect(errors.map((e) => e.field)).toEqual(['format', 'joints[1].axis', 'joints[2].limits[0]', 'effectors[0].parent']);
  });

  it('uses the source name when the chain has no usable name', () => {
    const errors = errorsOf(mutated((c) => delete c.name), 'my-arm.json');
    expect(errors[0].field).toBe('name');
    expect(errors[0].chain).toBe('my-arm.json');
    expect(errors[0].source).toBe('my-arm.json');
    expect(errors[0].message).toMatch(/^Chain in "my-arm\.json": field "name" is missing/);
  });

  it('never throws from validateChain, whatever it is given', () => {
    const cyclic: Loose = arm();
    cyclic.joints[0].origin.self = cyclic;
    const sparse = arm();
    sparse.joints[1].axis = [0, , 1];
    const weird: unknown[] = [
      undefined,
      () => 1,
      Symbol('s'),
      10n,
      new Map(),
      new Float64Array(3),
      'null',
      '"text"',
      cyclic,
      sparse,
      mutated((c) => (c.joints = [null, undefined, 1, 'j', []])),
      mutated((c) => (c.joints[0] = Object.create(null))),
      mutated((c) => (c.effectors = [null, { name: {}, parent: [], origin: [] }])),
      mutated((c) => (c.joints[0].limits = [[NaN, Infinity], null, 'x'])),
    ];
    for (const w of weird) {
      const r = validateChain(w);
      expect(r.ok).toBe(false);
      if (!r.ok) for (const e of r.errors) checkWording(e);
    }
  });
});

// -------------------------------------------------------------------------------------------------

describe('JSON text', () => {
  it('reports invalid JSON with its line and column', () => {
    const text = '{\n  "format": "kinematics-chain/1",\n  "name": "arm"\n  "joints": []\n}';
    const [e, ...rest] = errorsOf(text, 'arm.json');
    expect(rest).toHaveLength(0);
    expect(e.field).toBe('');
    expect(e.line).toBe(4);
    expect(e.column).toBe(3);
    expect(e.message).toMatch(/^Chain in "arm\.json": the text is not valid JSON at line 4, column 3: /);
    expect(e.message).toContain('is a comma missing?');
    expect(e.message).toContain('"joints": []');
  });

  it.each([
    ['a trailing comma', '{"name": "arm",\n}', 1, 15, 'comma after the last item'],
    ['a comment', '{\n  // my arm\n  "name": "arm"}', 2, 3, 'comments'],
    ['single quotes', "{'name': 'arm'}", 1, 2, 'double quotes'],
    ['an unquoted key', '{name: 1}', 1, 2, 'double quotes'],
    ['NaN', '{"pitch": NaN}', 1, 11, 'no NaN'],
    ['Infinity', '{"limits": [[-Infinity, 1]]}', 1, 14, 'no Infinity'],
    ['Python literals', '{"parent": None}', 1, 12, 'lower case'],
    ['a cut-off file', '{"joints": [{"name": "a"}', 1, 26, 'closing `]` is missing'],
    ['a missing comma in a list', '{"axis": [0 0 1]}', 1, 13, 'is a comma missing?'],
    ['text after the object', '{"a": 1} {"b": 2}', 1, 10, 'extra text'],
    ['a line break in a string', '{"name": "ar\nm"}', 1, 13, 'line break inside a string'],
    ['a leading dot', '{"x": .5}', 1, 7, '0.5'],
  ])('explains %s', (_what, text, line, column, says) => {
    expect(() => JSON.parse(text)).toThrow(); // the case really is invalid JSON
    const [e] = errorsOf(text, 'f.json');
    expect(e.field).toBe('');
    expect([e.line, e.column]).toEqual([line, column]);
    expect(e.message).toContain(`line ${line}, column ${column}`);
    expect(e.message).toContain(says);
  });

  it('reports empty text', () => {
    const [e] = errorsOf('  \n ', 'empty.json');
    expect(e.field).toBe('');
    expect(e.message).toBe('Chain in "empty.json": the text is empty; expected a JSON object {"format": "kinematics-chain/1", …}.');
  });

  it('finds an error exactly when JSON.parse does (random documents and corruptions)', () => {
    const noise = fc.constantFrom(',', '}', ']', '{', '[', '"', ':', '0', '-', '.', 'e', 'x', ' ', '\\', '\n', '/', "'");
    fc.assert(
      fc.property(fc.json(), fc.nat(), noise, fc.boolean(), (text, at, c, insert) => {
        expect(locateJsonError(text)).toBeNull();
        const k = text.length === 0 ? 0 : at % text.length;
        const bad = insert ? text.slice(0, k) + c + text.slice(k) : text.slice(0, k) + text.slice(k + 1);
        let valid = true;
        try {
          JSON.parse(bad);
        } catch {
          valid = false;
        }
        const found = locateJsonError(bad);
        expect(found === null).toBe(valid);
        if (found) expect(found.pos).toBeLessThanOrEqual(bad.length);
      }),
      { numRuns: 3000 },
    );
  });

  it('agrees with JSON.parse on every shipped example', () => {
    for (const f of exampleFiles) expect(locateJsonError(readFileSync(`${chainsDir}${f}`, 'utf8'))).toBeNull();
  });
});

// -------------------------------------------------------------------------------------------------

describe('the top level', () => {
  it.each([
    ['a list', '[1, 2]', 'got [1, 2]'],
    ['a number', '5', 'got 5'],
    ['null', 'null', 'got null'],
    ['a string', '"arm"', 'got "arm"'],
  ])('rejects %s at the top level', (_what, text, says) => {
    const [e] = errorsOf(text, 'top.json');
    expect(e.field).toBe('');
    expect(e.message).toMatch(/^Chain in "top\.json": the top level must be a JSON object/);
    expect(e.message).toContain(says);
  });

  it('spots a bare list of joints', () => {
    const [e] = errorsOf(arm().joints);
    expect(e.message).toContain('only the list of joints');
  });

  it('rejects a missing format', () => {
    expectProblem(mutated((c) => delete c.format), 'format', { says: ['is missing', '"kinematics-chain/1"'] });
  });

  it('rejects an unknown format', () => {
    expectProblem(mutated((c) => (c.format = 'kinematics-chain/2')), 'format', {
      says: ['must be "kinematics-chain/1"; got "kinematics-chain/2"', 'version 1'],
    });
  });

  it('rejects a missing name', () => {
    expectProblem(mutated((c) => delete c.name), 'name', { chainLabel: 'Chain (unnamed)', says: ['is missing'] });
  });

  it('rejects a name that is not a string', () => {
    expectProblem(mutated((c) => (c.name = 42)), 'name', { chainLabel: 'Chain (unnamed)', says: ['must be a non-empty string; got 42'] });
  });

  it('rejects a blank name', () => {
    expectProblem(mutated((c) => (c.name = '  ')), 'name', { chainLabel: 'Chain (unnamed)', says: ['must not be empty'] });
  });

  it('rejects a description that is not a string', () => {
    expectProblem(mutated((c) => (c.description = ['a'])), 'description', { says: ['must be a string'] });
  });

  it('rejects missing joints', () => {
    expectProblem(mutated((c) => delete c.joints), 'joints', { says: ['is missing'] });
  });

  it('rejects joints that are not a list', () => {
    expectProblem(mutated((c) => (c.joints = { base: {} })), 'joints', { says: ['must be a list of joints', 'got an object with "base"'] });
  });

  it('rejects an empty list of joints', () => {
    expectProblem(mutated((c) => (c.joints = [])), 'joints', { says: ['at least one joint', 'got an empty list []'] });
  });

  it('rejects an unknown top-level field, suggesting the right one', () => {
    expectProblem(mutated((c) => ((c.effector = c.effectors), delete c.effectors)), 'effector', { says: ['is not part of a chain', 'did you mean "effectors"?'] });
  });
});

// -------------------------------------------------------------------------------------------------

describe('joints', () => {
  it('rejects a joint that is not an object', () => {
    expectProblem(mutated((c) => (c.joints[2] = 'slide')), 'joints[2]', { joint: [null, 2], says: ['joints[2] must be an object', 'got "slide"'] });
  });

  it.each(['name', 'parent', 'type', 'origin', 'axis'])('rejects a joint without "%s"', (field) => {
    const i = index('sleeve');
    expectProblem(mutated((c) => delete c.joints[i][field]), `joints[${i}].${field}`, {
      joint: field === 'name' ? [null, i] : ['sleeve', i],
      says: ['is missing'],
    });
  });

  it.each([
    ['name', 7, 'must be a non-empty string; got 7'],
    ['name', '', 'must not be empty or blank'],
    ['parent', 3, 'or null for the root joint; got 3'],
    ['parent', '', 'use null (without quotes)'],
    ['type', 5, 'must be one of'],
    ['origin', 'here', 'must be an object {"xyz": [x, y, z], "rpy": [roll, pitch, yaw]}; got "here"'],
    ['origin', [0, 0, 0], 'must be an object'],
    ['axis', 'z', 'must be 3 finite numbers, not all zero; got "z"'],
    ['axis', { x: 0 }, 'got an object with "x"'],
  ])('rejects a joint whose "%s" is %j', (field, value, says) => {
    const i = index('sleeve');
    expectProblem(mutated((c) => (c.joints[i][field] = value)), `joints[${i}].${field}`, {
      joint: field === 'name' ? [null, i] : ['sleeve', i],
      says: [says],
    });
  });

  it('rejects an unknown type and lists the valid ones', () => {
    const e = expectProblem(mutated((c) => (c.joints[1].type = 'telescopic')), 'joints[1].type', { joint: jointOf('elbow'), says: ['got "telescopic"'] });
    for (const t of JOINT_TYPES) expect(e.message).toContain(`"${t}"`);
  });

  it.each([
    ['Revolute', 'in lower case: "revolute"'],
    ['continuous', '"revolute" without "limits"'],
    ['hinge', '"revolute"'],
    ['ball', '"spherical"'],
    ['prismatc', 'did you mean "prismatic"?'],
  ])('helps with the type %j', (type, says) => {
    expectProblem(mutated((c) => (c.joints[1].type = type)), 'joints[1].type', { joint: jointOf('elbow'), says: [says] });
  });

  it.each([
    ['all zero', [0, 0, 0], 'got [0, 0, 0]'],
    ['NaN', [0, NaN, 1], 'got [0, NaN, 1]'],
    ['Infinity', [Infinity, 0, 0], 'got [Infinity, 0, 0]'],
    ['too short', [0, 1], '2 items, not 3'],
    ['too long', [0, 0, 1, 0], '4 items, not 3'],
    ['quoted numbers', ['0', '0', '1'], 'numbers must not be in quotes'],
    ['null inside', [0, null, 1], 'got [0, null, 1]'],
    ['too large to normalise', [1.7e308, 1.7e308, 1.7e308], 'small enough to normalise'],
  ])('rejects an axis that is %s', (_what, axis, says) => {
    expectProblem(mutated((c) => (c.joints[2].axis = axis)), 'joints[2].axis', { joint: jointOf('slide'), says: ['must be 3 finite numbers, not all zero', says] });
  });

  it('checks an axis given on a fixed joint too (it is optional there, not ignored)', () => {
    expectProblem(mutated((c) => (c.joints[7].axis = [0, 0, 0])), 'joints[7].axis', { joint: jointOf('flange') });
  });

  it.each([
    ['xyz', [0, 0], 'x, y, z in metres'],
    ['xyz', [0, 'a', 0], 'got [0, "a", 0]'],
    ['xyz', [0, NaN, 0], 'got [0, NaN, 0]'],
    ['rpy', [0, 0, Infinity], 'roll, pitch, yaw in radians'],
    ['rpy', 'none', 'got "none"'],
  ])('rejects an origin whose %s is %j', (part, value, says) => {
    expectProblem(mutated((c) => (c.joints[3].origin[part] = value)), `joints[3].origin.${part}`, {
      joint: jointOf('sleeve'),
      says: ['must be 3 finite numbers', says],
    });
  });

  it('rejects an origin without xyz', () => {
    expectProblem(mutated((c) => delete c.joints[3].origin.xyz), 'joints[3].origin.xyz', { joint: jointOf('sleeve'), says: ['is missing'] });
  });

  it('rejects an unknown field in an origin', () => {
    expectProblem(mutated((c) => (c.joints[3].origin.rot = [0, 0, 0])), 'joints[3].origin.rot', { joint: jointOf('sleeve'), says: ['is not part of an origin'] });
  });

  it('rejects a misspelt joint field, suggesting the right one', () => {
    expectProblem(mutated((c) => ((c.joints[0].limit = c.joints[0].limits), delete c.joints[0].limits)), 'joints[0].limit', {
      joint: jointOf('base'),
      says: ['is not part of a joint', 'did you mean "limits"?'],
    });
  });
});

// -------------------------------------------------------------------------------------------------

describe('the parent graph', () => {
  it('rejects an unknown parent', () => {
    expectProblem(mutated((c) => (c.joints[2].parent = 'ellbow')), 'joints[2].parent', {
      joint: jointOf('slide'),
      says: ['names "ellbow", but no joint in this chain has that name', 'did you mean "elbow"?'],
    });
  });

  it('lists the joints of a small chain when the unknown parent resembles none', () => {
    expectProblem(mutated((c) => (c.joints[2].parent = 'q9')), 'joints[2].parent', { joint: jointOf('slide'), says: ['the joints are "base", "elbow"'] });
  });

  it('rejects a joint that is its own parent', () => {
    expectProblem(mutated((c) => (c.joints[2].parent = 'slide')), 'joints[2].parent', { joint: jointOf('slide'), says: ['the joint itself', 'its own parent'] });
  });

  it('rejects a loop and names the joints in it', () => {
    // base → wrist → table → screw → sleeve → slide → elbow → base
    const e = expectProblem(mutated((c) => (c.joints[0].parent = 'wrist')), 'joints[0].parent', {
      joint: jointOf('base'),
      says: ['makes a loop of parents: "base" → "wrist" → "table" → "screw" → "sleeve" → "slide" → "elbow" → "base"'],
    });
    expect(e.message).not.toContain('flange'); // hangs off the loop, but is not in it
  });

  it('reports a two-joint loop away from the root once, at its first joint', () => {
    const errors = errorsOf(mutated((c) => (c.joints[3].parent = 'screw')));
    const loops = errors.filter((e) => e.message.includes('loop'));
    expect(loops).toHaveLength(1);
    expect(loops[0].field).toBe('joints[3].parent');
    expect(loops[0].message).toContain('"sleeve" → "screw" → "sleeve"');
  });

  it('shortens the description of a huge loop and stays fast', () => {
    const n = MAX_CHAIN_JOINTS;
    const c = arm();
    c.joints = Array.from({ length: n }, (_, i) => ({
      name: `j${i}`,
      parent: `j${(i + 1) % n}`,
      type: 'revolute',
      origin: { xyz: [0, 0, 0] },
      axis: [0, 0, 1],
    }));
    c.effectors = [{ name: 'tip', parent: 'j0', origin: { xyz: [0, 0, 0] } }];
    const e = expectProblem(c, 'joints[0].parent', { joint: ['j0', 0], says: ['"j0" → "j1" →', `(${n.toLocaleString('en-US')} joints in the loop)`] });
    expect(e.message.length).toBeLessThan(400);
  });

  it('rejects duplicate joint names', () => {
    expectProblem(mutated((c) => (c.joints[3].name = 'elbow')), 'joints[3].name', {
      joint: ['elbow', 3],
      says: ['repeats "elbow", already the name of joints[1]'],
    });
  });
});

// -------------------------------------------------------------------------------------------------

describe('limits', () => {
  const wrongCounts: [JointType, number[][][]][] = [
    ['revolute', [[], [[-1, 1], [-1, 1]]]],
    ['prismatic', [[[0, 1], [0, 1]]]],
    ['screw', [[[0, 1], [0, 1]]]],
    ['cylindrical', [[[0, 1]], [[0, 1], [0, 1], [0, 1]]]],
    ['planar', [[[0, 1], [0, 1]]]],
    ['spherical', [[[0, 1]], [[0, 1], [0, 1], [0, 1], [0, 1]]]],
    ['fixed', [[[0, 1]]]],
  ];
  const cases = wrongCounts.flatMap(([type, lists]) => lists.map((limits) => [type, limits] as const));

  it.each(cases)('rejects a %s joint with limits %j (wrong count for its DoF)', (type, limits) => {
    const i = index(type === 'fixed' ? 'flange' : 'elbow');
    const e = expectProblem(
      mutated((c) => {
        c.joints[i].type = type;
        if (type === 'screw') c.joints[i].pitch = 0.01;
        c.joints[i].limits = limits;
      }),
      `joints[${i}].limits`,
      { joint: [arm().joints[i].name, i] },
    );
    const dof = JOINT_DOF[type];
    if (dof === 0) expect(e.message).toContain('must be left out (or be []) on a fixed joint');
    else expect(e.message).toContain(`must have ${dof === 1 ? '1 [min, max] pair' : `${dof} [min, max] pairs`} for a ${type} joint`);
  });

  it('spots a single pair written without its outer list', () => {
    const e = expectProblem(mutated((c) => (c.joints[0].limits = [-1, 1])), 'joints[0].limits', { joint: jointOf('base'), says: ['write [[-1, 1]] instead'] });
    expect(errorsOf(mutated((c) => (c.joints[0].limits = [-1, 1])))).toEqual([e]);
  });

  it('rejects limits that are not a list', () => {
    expectProblem(mutated((c) => (c.joints[0].limits = { min: -1, max: 1 })), 'joints[0].limits', { joint: jointOf('base'), says: ['must be a list of [min, max] pairs'] });
  });

  it.each([
    ['one number', [1]],
    ['three numbers', [0, 1, 2]],
    ['a string', ['a', 1]],
    ['an object', { min: 0, max: 1 }],
    ['null', null],
  ])('rejects a limit that is %s, not [min, max]', (_what, pair) => {
    expectProblem(mutated((c) => (c.joints[3].limits[1] = pair)), 'joints[3].limits[1]', {
      joint: jointOf('sleeve'),
      says: ['must be [min, max], two finite numbers (for d (m))'],
    });
  });

  it('rejects inverted limits', () => {
    expectProblem(mutated((c) => (c.joints[3].limits[0] = [1, -1])), 'joints[3].limits[0]', {
      joint: jointOf('sleeve'),
      says: ['is inverted: min 1 is greater than max -1 (for θ (rad)); write [-1, 1]'],
    });
  });

  it.each([
    ['Infinity', [-1, Infinity], 'got [-1, Infinity]'],
    ['-Infinity', [-Infinity, 1], 'got [-Infinity, 1]'],
    ['NaN', [NaN, 1], 'got [NaN, 1]'],
  ])('rejects a non-finite limit (%s) and says how to write "unlimited"', (_what, pair, says) => {
    expectProblem(mutated((c) => (c.joints[6].limits[2] = pair)), 'joints[6].limits[2]', {
      joint: jointOf('wrist'),
      says: [says, 'leave "limits" out', 'rz (rad)'],
    });
  });
});

// -------------------------------------------------------------------------------------------------

describe('pitch', () => {
  it('rejects a screw without a pitch', () => {
    expectProblem(mutated((c) => delete c.joints[4].pitch), 'joints[4].pitch', { joint: jointOf('screw'), says: ['is missing', 'metres of travel per radian'] });
  });

  it.each([
    ['NaN', NaN, 'got NaN'],
    ['Infinity', Infinity, 'got Infinity'],
    ['a string', '0.05', 'numbers must not be in quotes'],
    ['null', null, 'got null'],
  ])('rejects a screw whose pitch is %s', (_what, pitch, says) => {
    expectProblem(mutated((c) => (c.joints[4].pitch = pitch)), 'joints[4].pitch', { joint: jointOf('screw'), says: ['must be a finite number (metres per radian)', says] });
  });

  it('rejects a pitch on a joint that is not a screw', () => {
    expectProblem(mutated((c) => (c.joints[1].pitch = 0.1)), 'joints[1].pitch', {
      joint: jointOf('elbow'),
      says: ['only applies to a screw joint', 'type is "revolute"'],
    });
  });
});

// -------------------------------------------------------------------------------------------------

describe('effectors', () => {
  it('rejects a chain without effectors', () => {
    expectProblem(mutated((c) => delete c.effectors), 'effectors', { says: ['is missing', 'at least one effector'] });
  });

  it('rejects an empty list of effectors', () => {
    expectProblem(mutated((c) => (c.effectors = [])), 'effectors', { says: ['at least one effector', 'got an empty list []'] });
  });

  it('rejects effectors that are not a list', () => {
    expectProblem(mutated((c) => (c.effectors = c.effectors[0])), 'effectors', { says: ['must be a list of effectors'] });
  });

  it('rejects an effector that is not an object', () => {
    expectProblem(mutated((c) => (c.effectors[1] = 'camera')), 'effectors[1]', { effector: [null, 1], says: ['effectors[1] must be an object'] });
  });

  it('rejects an effector on an unknown joint', () => {
    expectProblem(mutated((c) => (c.effectors[0].parent = 'flang')), 'effectors[0].parent', {
      effector: ['tip', 0],
      says: ['names "flang", but no joint in this chain has that name', 'did you mean "flange"?'],
    });
  });

  it.each([
    ['null', null],
    ['a number', 3],
  ])('rejects an effector whose parent is %s', (_what, parent) => {
    expectProblem(mutated((c) => (c.effectors[0].parent = parent)), 'effectors[0].parent', { effector: ['tip', 0], says: ['the name of the joint that carries the effector'] });
  });

  it('rejects an effector without a parent', () => {
    expectProblem(mutated((c) => delete c.effectors[0].parent), 'effectors[0].parent', { effector: ['tip', 0], says: ['is missing'] });
  });

  it('rejects an effector without a name', () => {
    expectProblem(mutated((c) => delete c.effectors[1].name), 'effectors[1].name', { effector: [null, 1], says: ['is missing'] });
  });

  it('rejects an effector whose name is not a string', () => {
    expectProblem(mutated((c) => (c.effectors[1].name = false)), 'effectors[1].name', { effector: [null, 1], says: ['got false'] });
  });

  it('rejects an effector without an origin', () => {
    expectProblem(mutated((c) => delete c.effectors[1].origin), 'effectors[1].origin', { effector: ['camera', 1], says: ['is missing'] });
  });

  it('rejects an effector whose origin is bad', () => {
    expectProblem(mutated((c) => (c.effectors[1].origin.xyz = [1, 2])), 'effectors[1].origin.xyz', { effector: ['camera', 1], says: ['must be 3 finite numbers'] });
  });

  it('rejects duplicate effector names', () => {
    expectProblem(mutated((c) => (c.effectors[1].name = 'tip')), 'effectors[1].name', { effector: ['tip', 1], says: ['repeats "tip", already the name of effectors[0]'] });
  });

  it('allows an effector to share a name with a joint', () => {
    expect(validateChain(mutated((c) => (c.effectors[0].name = 'flange'))).ok).toBe(true);
  });

  it('rejects an unknown effector field', () => {
    expectProblem(mutated((c) => (c.effectors[0].joint = 'flange')), 'effectors[0].joint', { effector: ['tip', 0], says: ['is not part of an effector'] });
  });
});

// -------------------------------------------------------------------------------------------------

describe('absurd sizes', () => {
  it('rejects more than the maximum number of joints', () => {
    const c = arm();
    c.joints = new Array(MAX_CHAIN_JOINTS + 1).fill(c.joints[0]);
    expectProblem(c, 'joints', { says: [`has ${(MAX_CHAIN_JOINTS + 1).toLocaleString('en-US')} joints`, `at most ${MAX_CHAIN_JOINTS.toLocaleString('en-US')}`] });
  });

  it('rejects more than the maximum number of effectors', () => {
    const c = arm();
    c.effectors = new Array(MAX_CHAIN_EFFECTORS + 1).fill(c.effectors[0]);
    expectProblem(c, 'effectors', { says: [`has ${(MAX_CHAIN_EFFECTORS + 1).toLocaleString('en-US')} effectors`] });
  });
});

// -------------------------------------------------------------------------------------------------

describe('formatErrors', () => {
  const three = () =>
    errorsOf(
      mutated((c) => {
        c.joints[1].axis = [0, 0, 0];
        c.joints[2].limits = [[1, 0]];
        c.effectors[0].parent = 'nowhere';
      }),
    );

  it('gives one message as it is', () => {
    const [e] = errorsOf(mutated((c) => (c.joints[1].axis = [0, 0, 0])));
    expect(formatErrors([e])).toBe(e.message);
    expect(formatErrors(e)).toBe(e.message);
  });

  it('names the chain once, then one line per problem', () => {
    const errors = three();
    const text = formatErrors(errors);
    const lines = text.split('\n');
    expect(lines[0]).toBe('Chain "arm" has 3 problems:');
    expect(lines.slice(1)).toEqual(errors.map((e) => `- ${e.detail}`));
    expect(lines[1]).toBe('- joint "elbow" (joints[1]): field "axis" must be 3 finite numbers, not all zero; got [0, 0, 0].');
  });

  it('stays short when there are many problems', () => {
    const c = arm();
    for (const j of c.joints) j.axis = [0, 0, 0];
    const errors = errorsOf(c);
    expect(errors).toHaveLength(8); // the fixed joint's too: an axis that is given is checked
    const text = formatErrors([...errors, ...errors], { max: 3 });
    expect(text.split('\n')).toHaveLength(5);
    expect(text.endsWith('… and 13 more problems.')).toBe(true);
  });

  it('keeps full messages when the problems come from several chains', () => {
    const a = errorsOf(mutated((c) => (c.joints[1].axis = [0, 0, 0])));
    const b = errorsOf(mutated((c) => ((c.name = 'other'), (c.format = 'x'))));
    expect(formatErrors([...a, ...b]).split('\n')).toEqual([`- ${a[0].message}`, `- ${b[0].message}`]);
  });

  it('gives an empty string for no problems', () => {
    expect(formatErrors([])).toBe('');
  });
});
