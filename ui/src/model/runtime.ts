// What the browser believes runs on the robot, followed from the station's annotated protocol
// messages (docs/protocol.md; the station adds "path", "outcome_name", "target", "active_paths"):
// the active states, pending outcome requests, held outcomes, locks, input requests, autonomy,
// pause, the last status and a log. Like the station's own mirror it checks itself against the
// heartbeat's checksum of active state ids and asks for a sync when it disagrees twice in a row.

import type { AutonomyLevel, Severity } from './types';

/** tandem::state_id_of: FNV-1a 32 of the path's UTF-8 bytes. */
export function stateIdOf(path: string): number {
  let h = 0x811c9dc5;
  for (const b of new TextEncoder().encode(path)) {
    h ^= b;
    h = Math.imul(h, 16777619) >>> 0;
  }
  return h >>> 0;
}

function mix(h: number): number {
  h = (h ^ (h >>> 16)) >>> 0;
  h = Math.imul(h, 0x85ebca6b) >>> 0;
  h = (h ^ (h >>> 13)) >>> 0;
  h = Math.imul(h, 0xc2b2ae35) >>> 0;
  h = (h ^ (h >>> 16)) >>> 0;
  return h;
}

/** link::checksum_of (docs/protocol.md, section 7). */
export function checksumOf(ids: number[]): number {
  let sum = 0;
  for (const id of ids) sum = (sum + mix((id ^ 0x9e3779b9) >>> 0)) >>> 0;
  return mix((sum + ids.length) >>> 0);
}

export interface StructureNode {
  id: number;
  path: string;
  kind: string; // state, state_machine, concurrency, priority
  outcomes: string[];
  implementation?: string;
  behavior?: string;
}

export interface PendingRequest {
  outcome: string;
  required: AutonomyLevel;
  since: number;
}

export interface LogEntry {
  seq: number;
  time: number;
  severity: Severity;
  path: string;
  text: string;
  origin: 'robot' | 'station' | 'ui';
}

export interface InputRequest {
  type: string;
  prompt?: string;
  format?: string;
  attempt?: number;
  options?: string[];
  min?: number;
  max?: number;
  error?: string;
}

export interface StatusInfo {
  status: string;
  behavior: number;
  name: string;
  detail: string;
  command: number;
  time: number;
}

export interface RuntimeState {
  behavior: number;
  name: string;
  hash: string;
  autonomy: AutonomyLevel;
  paused: boolean;
  attached: boolean;
  /** active state paths, each with its ancestors ("/" included while a behavior runs) */
  active: string[];
  /** the last state that became active (the one to show) */
  focus?: string;
  locked: string[];
  requests: Record<string, PendingRequest>;
  held: Record<string, string>;
  inputs: Record<string, InputRequest>;
  status?: StatusInfo;
  log: LogEntry[];
  logSeq: number;
  lastHeartbeat?: number;
  heartbeatBehavior?: number;
  mismatches: number;
  /** the structure of the running version: path -> node */
  nodes: Record<string, StructureNode>;
  structureBehavior: number;
  /** the station's link to the robot */
  robotConnected?: boolean;
}

export const LOG_LIMIT = 1000;

export function initialRuntime(): RuntimeState {
  return {
    behavior: 0,
    name: '',
    hash: '',
    autonomy: 'off',
    paused: false,
    attached: false,
    active: [],
    locked: [],
    requests: {},
    held: {},
    inputs: {},
    log: [],
    logSeq: 0,
    mismatches: 0,
    nodes: {},
    structureBehavior: 0,
  };
}

export interface Effects {
  /** send sync: the mirror drifted */
  sync?: boolean;
  /** fetch the running version's structure */
  structure?: boolean;
}

export type Message = { type: string; [field: string]: unknown };

export function parentOf(path: string): string | undefined {
  if (path === '/' || !path.startsWith('/')) return undefined;
  const i = path.lastIndexOf('/');
  return i === 0 ? '/' : path.slice(0, i);
}

export function ancestorsOf(path: string): string[] {
  const out: string[] = [];
  for (let p: string | undefined = path; p !== undefined; p = parentOf(p)) out.unshift(p);
  return out;
}

const isBelow = (path: string, root: string) => path === root || path.startsWith(root === '/' ? '/' : root + '/');

function withoutSubtree(paths: string[], root: string): string[] {
  return paths.filter((p) => !isBelow(p, root));
}

function dropKeys<T>(m: Record<string, T>, root: string): Record<string, T> {
  const out: Record<string, T> = {};
  for (const [k, v] of Object.entries(m)) if (!isBelow(k, root)) out[k] = v;
  return out;
}

function addLog(s: RuntimeState, entry: Omit<LogEntry, 'seq'>): RuntimeState {
  const seq = s.logSeq + 1;
  const log = [...s.log, { ...entry, seq }];
  return { ...s, log: log.length > LOG_LIMIT ? log.slice(log.length - LOG_LIMIT) : log, logSeq: seq };
}

export function logLine(s: RuntimeState, severity: Severity, text: string, origin: LogEntry['origin'] = 'ui', path = '', now = Date.now()) {
  return addLog(s, { time: now, severity, path, text, origin });
}

function activate(s: RuntimeState, path: string): string[] {
  const set = new Set(s.active);
  for (const a of ancestorsOf(path)) set.add(a);
  return [...set];
}

/** The kind of the container of `path` ("state_machine" when unknown: the common case). */
function parentKind(s: RuntimeState, path: string): string {
  const p = parentOf(path);
  return (p && s.nodes[p]?.kind) || 'state_machine';
}

export function setStructure(s: RuntimeState, behavior: number, nodes: StructureNode[]): RuntimeState {
  const byPath: Record<string, StructureNode> = {};
  for (const n of nodes) byPath[n.path] = n;
  return { ...s, nodes: byPath, structureBehavior: behavior };
}

export function apply(state: RuntimeState, m: Message, now = Date.now()): { state: RuntimeState; effects: Effects } {
  let s = state;
  const effects: Effects = {};
  const path = typeof m.path === 'string' ? m.path : '';
  switch (m.type) {
    case 'snapshot': {
      s = {
        ...s,
        behavior: Number(m.behavior ?? 0),
        name: String(m.name ?? ''),
        hash: String(m.hash ?? ''),
        autonomy: (m.autonomy as AutonomyLevel) ?? s.autonomy,
        paused: Boolean(m.paused),
        active: Array.isArray(m.active_paths) ? (m.active_paths as string[]) : [],
        locked: Array.isArray(m.locked_paths) ? (m.locked_paths as string[]) : [],
        requests: {},
        held: {},
        inputs: {},
        attached: true,
        mismatches: 0,
      };
      const leaf = deepest(s.active);
      s.focus = leaf;
      if (s.behavior !== 0 && s.structureBehavior !== s.behavior) effects.structure = true;
      break;
    }
    case 'status': {
      const kind = String(m.status ?? '');
      const info: StatusInfo = {
        status: kind,
        behavior: Number(m.behavior ?? 0),
        name: String(m.name ?? ''),
        detail: String(m.detail ?? ''),
        command: Number(m.command ?? 0),
        time: now,
      };
      s = { ...s, status: info };
      if (kind === 'started') {
        s = { ...s, behavior: info.behavior, name: info.name, hash: '', active: ['/'], locked: [], requests: {}, held: {}, inputs: {}, paused: false, focus: '/' };
        effects.structure = true;
      } else if (kind === 'switched') {
        s = { ...s, behavior: info.behavior };
        effects.sync = true;
        effects.structure = true;
      } else if (kind === 'finished' || kind === 'failed') {
        s = { ...s, behavior: 0, active: [], locked: [], requests: {}, held: {}, inputs: {}, paused: false, focus: undefined };
      } else if (kind === 'ready') {
        s = { ...s, behavior: 0, active: [], locked: [], requests: {}, held: {}, inputs: {}, focus: undefined };
      }
      const severity: Severity = kind === 'failed' || kind === 'error' ? 'error' : 'info';
      const what = info.name ? ` '${info.name}'` : '';
      s = addLog(s, { time: now, severity, path: '', text: `${kind}${what}${info.detail ? ': ' + info.detail : ''}`, origin: m.origin === 'station' ? 'station' : 'robot' });
      break;
    }
    case 'entered': {
      let active = activate(s, path);
      if (parentKind(s, path) !== 'concurrency') {
        const parent = parentOf(path);
        if (parent) {
          // the siblings of a state machine's child are inactive now
          for (const a of [...active]) if (parentOf(a) === parent && a !== path) active = withoutSubtree(active, a);
        }
      }
      s = { ...s, active, focus: path };
      break;
    }
    case 'transition': {
      let active = withoutSubtree(s.active, path);
      const target = typeof m.target === 'string' ? m.target : undefined;
      if (target) active = [...new Set([...active, ...ancestorsOf(target)])];
      s = {
        ...s,
        active,
        requests: dropKeys(s.requests, path),
        held: dropKeys(s.held, path),
        inputs: dropKeys(s.inputs, path),
        locked: s.locked.filter((l) => !isBelow(l, path)),
        focus: target ?? parentOf(path) ?? s.focus,
      };
      break;
    }
    case 'request':
      s = { ...s, requests: { ...s.requests, [path]: { outcome: String(m.outcome_name ?? m.outcome), required: (m.required as AutonomyLevel) ?? 'off', since: now } } };
      break;
    case 'withdrawn':
      s = { ...s, requests: dropKey(s.requests, path) };
      break;
    case 'held':
      s = { ...s, held: { ...s.held, [path]: String(m.outcome_name ?? m.outcome) }, requests: dropKey(s.requests, path) };
      break;
    case 'locked':
      s = { ...s, locked: s.locked.includes(path) ? s.locked : [...s.locked, path] };
      break;
    case 'unlocked':
      s = { ...s, locked: s.locked.filter((l) => l !== path), held: dropKey(s.held, path) };
      break;
    case 'paused':
      s = { ...s, paused: true };
      break;
    case 'resumed':
      s = { ...s, paused: false };
      break;
    case 'autonomy_changed':
      s = { ...s, autonomy: (m.level as AutonomyLevel) ?? s.autonomy };
      break;
    case 'input_request':
      s = { ...s, inputs: { ...s.inputs, [path]: (m.request as InputRequest) ?? { type: 'text' } } };
      break;
    case 'log': {
      const origin = m.origin === 'station' ? 'station' : 'robot';
      s = addLog(s, { time: now, severity: (m.severity as Severity) ?? 'info', path, text: String(m.text ?? ''), origin });
      if (m.origin === 'station' && m.event === 'link_up') s = { ...s, robotConnected: true };
      if (m.origin === 'station' && m.event === 'link_down') s = { ...s, robotConnected: false, attached: false };
      break;
    }
    case 'heartbeat': {
      const behavior = Number(m.behavior ?? 0);
      s = { ...s, lastHeartbeat: now, heartbeatBehavior: behavior, robotConnected: true };
      if (behavior !== 0) s.autonomy = (m.autonomy as AutonomyLevel) ?? s.autonomy;
      const mine = checksumOf(s.active.map(stateIdOf));
      const agrees = behavior === s.behavior && (behavior === 0 || Number(m.checksum) === mine);
      s.mismatches = agrees ? 0 : s.mismatches + 1;
      if (s.mismatches >= 2) {
        effects.sync = true;
        s.mismatches = 0;
      }
      break;
    }
    default:
      break;
  }
  return { state: s, effects };
}

function dropKey<T>(m: Record<string, T>, key: string): Record<string, T> {
  if (!(key in m)) return m;
  const out = { ...m };
  delete out[key];
  return out;
}

/** The deepest of a set of paths (the active leaf of a single active path). */
export function deepest(paths: string[]): string | undefined {
  let best: string | undefined;
  for (const p of paths) if (best === undefined || depthOf(p) > depthOf(best)) best = p;
  return best;
}

export function depthOf(path: string): number {
  return path === '/' ? 0 : path.split('/').length - 1;
}

/** The active leaves: active states none of whose children is active. */
export function activeLeaves(active: string[]): string[] {
  return active.filter((p) => !active.some((q) => q !== p && parentOf(q) === p));
}

/** What an outcome of a state means for the operator: whether forcing it deserves a second look. */
export function isDangerous(outcome: string, required: AutonomyLevel | undefined, target: string | undefined): boolean {
  if (required === 'full') return true;
  const failure = /fail|error|abort|emergency|unsafe/i;
  return failure.test(outcome) || (target !== undefined && failure.test(target));
}
