/**
 * The command-line interface's commands, as functions from a parsed JSON request to a JSON response
 * (they read chain and URDF files a request names, and `ik` reports its time) (the programmers' level of control, lecture slide "Hierarchies": "Usable by programmers
 * (API)"). `kin.ts` does the reading and writing; tests call these directly.
 *
 *   fk:       {"chain", "q": [[...], ...]}                     → {"results": [{"effectors": {name: {position, rotation}}}]}
 *   jacobian: {"chain", "q": [[...]], "rows"?: 3|6, "effector"?: name}
 *                                                               → {"results": [{"jacobian": [[...] rows × dof]}]}
 *   suvat:    {"known": {"u": 0, "a": 3, "t": 5}}              → {"solutions": [{s, u, v, a, t}], "notes"?: [...]}
 *   ik:       {"chain", "solver", "targets": [{position, rotation?, effector?}], "options"?, "start"?, "trace"?}
 *                                                               → {"results": [{q, iterations, positionError, orientationError?, status, microseconds, path?}]}
 *             options.variant: "lecture" (default) | "enhanced"; every layer by its name (../core/ik/registry.ts)
 *
 *   convert:  {"urdf": "<URDF text>"}                          → {"chain": {kinematics-chain/1}, "notes"?: [...]}
 *
 * A `chain` is a chain object, {"urdf": "<URDF text>"}, a path to a chain file or a .urdf file, or the
 * name of a shipped preset (public/chains).
 */
import { existsSync, readFileSync } from 'node:fs';
import { dirname, join, resolve } from 'node:path';
import { fileURLToPath } from 'node:url';
import { parseChain, ChainError } from '../core/chain/validate';
import { convertUrdf, UrdfError } from '../core/chain/urdf';
import { Skeleton } from '../core/chain/skeleton';
import { analyticJacobian } from '../core/chain/jacobian';
import { rotationRows } from '../core/math/transform';
import { solveSuvat, SuvatError } from '../core/motion/suvat';
import { SOLVERS, SOLVER_NAMES, makeProblem, solve, withDefaults, type SolverName, type SolverOptions, type GoalInput } from '../core/ik/index';
import { LAYERS, OPTIONS, SOLVER_INFO, VARIANTS, checkOption, layerOn, mapLegacyOptions, optionKeysOf } from '../core/ik/registry';
import { MAX_TARGET_COORDINATE } from '../core/ik/goals';

/** A request problem: reported as {"error"} with exit code 2. */
class InputError extends Error {
  override readonly name = 'InputError';
}

const PRESET_DIR = join(dirname(fileURLToPath(import.meta.url)), '..', '..', 'public', 'chains');

type Json = Record<string, unknown>;

function asObject(value: unknown, what: string): Json {
  if (typeof value !== 'object' || value === null || Array.isArray(value)) throw new InputError(`${what} must be a JSON object`);
  return value as Json;
}

/** Reads the `chain` field: an object, `{"urdf": "<text>"}`, a path to a chain or .urdf file, or a preset name. */
function loadChainField(value: unknown): Skeleton {
  if (value === undefined) throw new InputError('missing field "chain" (a chain object, {"urdf": "<URDF text>"}, a path to a chain or .urdf file, or a preset name)');
  let source: string | undefined;
  let input: unknown = value;
  if (typeof value === 'object' && value !== null && !Array.isArray(value) && 'urdf' in value) {
    input = urdfChain((value as Json).urdf, 'field "chain.urdf"');
  } else if (typeof value === 'string') {
    const candidates = [resolve(value), join(PRESET_DIR, `${value}.json`)];
    const path = candidates.find((p) => existsSync(p));
    if (!path) throw new InputError(`chain file not found: ${JSON.stringify(value)} (give a path to a kinematics-chain/1 or .urdf file, or a preset name)`);
    source = value;
    input = readFileSync(path, 'utf8');
    if (/\.urdf$/i.test(path)) input = urdfChain(input, `URDF file ${JSON.stringify(value)}`);
  }
  try {
    return new Skeleton(parseChain(input, source));
  } catch (e) {
    if (e instanceof ChainError) throw new InputError(e.message);
    throw e;
  }
}

/** The chain of a URDF text (core/chain/urdf.ts); bad URDF is an InputError naming where it came from. */
function urdfChain(text: unknown, where: string): unknown {
  if (typeof text !== 'string') throw new InputError(`${where} must be the text of a URDF file (a string)`);
  try {
    return convertUrdf(text).chain;
  } catch (e) {
    if (e instanceof UrdfError) throw new InputError(`${where}: ${e.message}`);
    throw e;
  }
}

/** `convert`: {"urdf": "<text>"} → {"chain": kinematics-chain/1, "notes"?: [...]}. */
function convertCommand(req: Json): Json {
  if (req.urdf === undefined) throw new InputError('missing field "urdf" (the text of a URDF file)');
  if (typeof req.urdf !== 'string') throw new InputError('field "urdf" must be the text of a URDF file (a string)');
  try {
    const { chain, notes } = convertUrdf(req.urdf);
    const checked = parseChain(chain, 'the converted URDF');
    return notes.length ? { chain: checked, notes } : { chain: checked };
  } catch (e) {
    if (e instanceof UrdfError) throw new InputError(`field "urdf": ${e.message}`);
    if (e instanceof ChainError) throw new InputError(`field "urdf": the converted chain is not valid: ${e.message}`);
    throw e;
  }
}

function readConfigurations(value: unknown, sk: Skeleton, field = 'q'): number[][] {
  if (!Array.isArray(value)) throw new InputError(`field "${field}" must be a list of joint-variable lists, e.g. [[${new Array(sk.dof).fill(0).join(', ')}]]`);
  const list = value.length > 0 && value.every((x) => typeof x === 'number') ? [value] : value;
  return list.map((q, i) => readVector(q, sk.dof, `${field}[${i}]`, `chain "${sk.name}" has ${sk.dof} joint variables (${sk.variableNames.join(', ')})`));
}

function readVector(value: unknown, n: number, field: string, hint = ''): number[] {
  if (!Array.isArray(value) || value.length !== n) throw new InputError(`field "${field}" must be a list of ${n} numbers${hint ? `: ${hint}` : ''}`);
  value.forEach((x, k) => {
    if (typeof x !== 'number' || !Number.isFinite(x)) throw new InputError(`field "${field}[${k}]" must be a finite number, got ${JSON.stringify(x)}`);
  });
  return value as number[];
}

function effectorResult(sk: Skeleton): Json {
  const out: Json = {};
  sk.effectorNames.forEach((name, k) => {
    out[name] = { position: sk.effectorPosition(k, [0, 0, 0]), rotation: rotationRows(sk.effectorFrame, 16 * k) };
  });
  return out;
}

function fkCommand(req: Json): Json {
  const sk = loadChainField(req.chain);
  const qs = readConfigurations(req.q, sk);
  return { results: qs.map((q) => { sk.setQ(q); return { effectors: effectorResult(sk) }; }) };
}

function jacobianCommand(req: Json): Json {
  const sk = loadChainField(req.chain);
  const rows = req.rows === undefined ? 3 : req.rows;
  if (rows !== 3 && rows !== 6) throw new InputError(`field "rows" must be 3 (position) or 6 (position then orientation), got ${JSON.stringify(rows)}`);
  let effectors: number[];
  if (req.effector === undefined) effectors = sk.effectorNames.map((_, k) => k);
  else {
    const k = typeof req.effector === 'string' ? sk.effectorIndex(req.effector) : -1;
    if (k < 0) throw new InputError(`field "effector": unknown effector ${JSON.stringify(req.effector)}; chain "${sk.name}" has ${sk.effectorNames.map((n) => JSON.stringify(n)).join(', ')}`);
    effectors = [k];
  }
  const qs = readConfigurations(req.q, sk);
  const m = rows * effectors.length;
  const J = new Float64Array(m * sk.dof);
  return {
    results: qs.map((q) => {
      sk.setQ(q);
      analyticJacobian(sk, effectors, rows, J);
      return { jacobian: Array.from({ length: m }, (_, r) => Array.from(J.subarray(r * sk.dof, (r + 1) * sk.dof))) };
    }),
  };
}

function suvatCommand(req: Json): Json {
  const known = asObject(req.known, 'field "known"');
  try {
    const result = solveSuvat(known as Record<string, number>);
    return result.notes.length ? { solutions: result.solutions, notes: result.notes } : { solutions: result.solutions };
  } catch (e) {
    if (e instanceof SuvatError) throw new InputError(e.message);
    throw e;
  }
}

/**
 * The `options` field: every key must be an option of this solver in the core's registry (its loop,
 * its own parameters, its layers, `variant`), with a value of the option's type and range. Legacy names
 * are mapped (registry.ts mapLegacyOptions: `dampingMode`). A layer that needs another one (FABRIK's
 * extrapolation needs the joint fit) must not be set on without it.
 */
function readOptions(value: unknown, solver: SolverName): Partial<SolverOptions> {
  if (value === undefined) return {};
  const given = asObject(value, 'field "options"');
  const allowed = new Set<string>(optionKeysOf(solver));
  if (solver === 'dls') allowed.add('dampingMode');
  const out: Record<string, unknown> = {};
  for (const [key, v] of Object.entries(given)) {
    if (!allowed.has(key)) throw new InputError(`field "options.${key}": unknown option for solver "${solver}"; it takes ${[...allowed].sort().join(', ')}`);
    if (key === 'variant' && !(VARIANTS as readonly unknown[]).includes(v)) throw new InputError(`field "options.variant" must be "lecture" or "enhanced", got ${JSON.stringify(v)}`);
    if (key === 'dampingMode') {
      if (v !== 'adaptive' && v !== 'fixed') throw new InputError(`field "options.dampingMode" must be "adaptive" or "fixed", got ${JSON.stringify(v)}`);
      out[key] = v;
      continue;
    }
    const spec = OPTIONS[key as keyof SolverOptions];
    const checked = checkOption(spec, v);
    if (!checked.ok) throw new InputError(`field "options.${key}": ${checked.message}`);
    out[key] = checked.value;
  }
  const options = mapLegacyOptions(out) as Partial<SolverOptions>;
  const full = withDefaults(options);
  for (const key of SOLVER_INFO[solver].layers) {
    const needs = LAYERS[key].requires;
    if (needs && layerOn(full, key) && !layerOn(full, needs)) {
      throw new InputError(`field "options.${key}": the layer "${LAYERS[key].label}" works only with "${LAYERS[needs].label}" (${needs}) on`);
    }
  }
  return options;
}

function readGoal(value: unknown, where: string): GoalInput {
  const t = asObject(value, where);
  const position = readVector(t.position, 3, `${where}.position`);
  position.forEach((x, k) => {
    if (Math.abs(x) > MAX_TARGET_COORDINATE) throw new InputError(`field "${where}.position[${k}]" must be within ±${MAX_TARGET_COORDINATE} m, got ${x}`);
  });
  let rotation: number[][] | undefined;
  if (t.rotation !== undefined) {
    if (!Array.isArray(t.rotation) || t.rotation.length !== 3) throw new InputError(`field "${where}.rotation" must be a 3×3 rotation matrix (3 rows of 3 numbers)`);
    rotation = t.rotation.map((row, r) => readVector(row, 3, `${where}.rotation[${r}]`));
    const R = rotation;
    for (let i = 0; i < 3; i++) for (let j = 0; j < 3; j++) {
      const d = R[0][i] * R[0][j] + R[1][i] * R[1][j] + R[2][i] * R[2][j] - (i === j ? 1 : 0);
      if (Math.abs(d) > 1e-6) throw new InputError(`field "${where}.rotation" is not a rotation matrix (its columns are not orthonormal)`);
    }
  }
  if (t.effector !== undefined && typeof t.effector !== 'string') throw new InputError(`field "${where}.effector" must be an effector name`);
  return { position, rotation, effector: t.effector as string | undefined };
}

function ikCommand(req: Json): Json {
  const sk = loadChainField(req.chain);
  const solverName = req.solver;
  if (typeof solverName !== 'string' || !(SOLVER_NAMES as readonly string[]).includes(solverName)) {
    throw new InputError(`unknown solver ${JSON.stringify(solverName)}; choose one of ${SOLVER_NAMES.join(', ')}`);
  }
  const solver = SOLVERS[solverName as SolverName];
  const options = readOptions(req.options, solverName as SolverName);
  const start = req.start === undefined ? new Array(sk.dof).fill(0) : readVector(req.start, sk.dof, 'start', `chain "${sk.name}" has ${sk.dof} joint variables`);
  if (!Array.isArray(req.targets) || req.targets.length === 0) throw new InputError('field "targets" must be a non-empty list of {"position": [x, y, z], "rotation"?: [[3×3]], "effector"?: name}');
  const problems = req.targets.map((t, i) => {
    const where = `targets[${i}]`;
    const obj = asObject(t, where);
    const goals = Array.isArray(obj.goals) ? obj.goals.map((g, j) => readGoal(g, `${where}.goals[${j}]`)) : [readGoal(obj, where)];
    for (const g of goals) if (g.effector !== undefined && sk.effectorIndex(String(g.effector)) < 0) {
      throw new InputError(`field "${where}.effector": unknown effector ${JSON.stringify(g.effector)}; chain "${sk.name}" has ${sk.effectorNames.join(', ')}`);
    }
    return makeProblem(sk, goals);
  });
  if (req.trace !== undefined && typeof req.trace !== 'boolean') throw new InputError(`field "trace" must be true or false, got ${JSON.stringify(req.trace)}`);
  const full = withDefaults(options);
  // one workspace per shape of goals (a solver may refuse some: lecture FABRIK and pose goals)
  const workspaces = new Map<string, unknown>();
  const workspaceFor = (problem: (typeof problems)[number], i: number): unknown => {
    const shape = problem.goals.map((g) => `${g.effector}${g.rotation ? 'r' : ''}`).join(',');
    if (!workspaces.has(shape)) {
      try {
        workspaces.set(shape, solver.createWorkspace(problem, full));
      } catch (e) {
        const variant = SOLVER_INFO[solverName as SolverName].iterative ? ` (${full.variant} variant)` : '';
        throw new InputError(`field "targets[${i}]": solver "${solverName}"${variant} cannot solve it on chain "${sk.name}": ${(e as Error).message}`);
      }
    }
    return workspaces.get(shape);
  };
  problems.forEach((problem, i) => workspaceFor(problem, i));
  const results = problems.map((problem, i) => {
    sk.setQ(start);
    // trace: the joint values after each iteration, per run (restarts), then the returned run's
    const paths: number[][][] = [];
    const hooks = req.trace === true
      ? { workspace: workspaceFor(problem, i), onRun: () => { paths.push([]); }, onStep: () => { paths[paths.length - 1].push(Array.from(sk.q)); } }
      : { workspace: workspaceFor(problem, i) };
    const t0 = performance.now();
    const r = solve(problem, solver, full, hooks);
    const microseconds = (performance.now() - t0) * 1000;
    const pose = problem.goals.some((g) => g.rotation);
    return {
      q: Array.from(r.q),
      iterations: r.iterations,
      positionError: r.positionError,
      ...(pose ? { orientationError: r.orientationError } : {}),
      status: r.status,
      microseconds: Math.round(microseconds * 1000) / 1000,
      ...(req.trace === true ? { path: paths[r.run] ?? [] } : {}),
    };
  });
  return { results };
}

const COMMANDS: Record<string, (req: Json) => Json> = {
  fk: fkCommand,
  jacobian: jacobianCommand,
  suvat: suvatCommand,
  ik: ikCommand,
  convert: convertCommand,
};

/** Runs a command on JSON text; returns the response and the exit code (0, or 2 for bad input). */
export function runCommand(command: string | undefined, text: string): { output: Json; code: number; message?: string } {
  try {
    const fn = command ? COMMANDS[command] : undefined;
    if (!fn) throw new InputError(`unknown command ${JSON.stringify(command ?? '')}; use one of ${Object.keys(COMMANDS).join(', ')}`);
    let req: unknown;
    try {
      req = JSON.parse(text);
    } catch (e) {
      throw new InputError(`the input is not valid JSON: ${(e as Error).message}`);
    }
    return { output: fn(asObject(req, 'the input')), code: 0 };
  } catch (e) {
    if (e instanceof InputError) return { output: { error: e.message }, code: 2, message: e.message };
    const message = `internal error: ${(e as Error).message}`;
    return { output: { error: message }, code: 1, message };
  }
}
