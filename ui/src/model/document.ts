// Edits of a behavior document. Every function takes a document and returns a new one (the
// argument is never changed), so that the editor's history can keep each version as it was.
// Containers are addressed by the names of the states leading to them from the root: [] is the
// root, ['measure'] the container state 'measure' in it, and so on.

import type {
  AutonomyLevel,
  BehaviorDocument,
  BehaviorParameter,
  Condition,
  ContainerBody,
  ContainerKind,
  Json,
  Note,
  Position,
  StateEntry,
} from './types';

export type ContainerPath = string[];

export const IDENTIFIER = /^[A-Za-z_][A-Za-z0-9_]*$/;
export const RESERVED_OUTCOME = 'preempted';

export class EditError extends Error {}

export function isIdentifier(name: string): boolean {
  return IDENTIFIER.test(name);
}

/** "/" for the root, "/a/b" for state b in container a. */
export function pathOf(container: ContainerPath, name?: string): string {
  const parts = name === undefined ? container : [...container, name];
  return '/' + parts.join('/');
}

export function splitPath(path: string): string[] {
  return path.split('/').filter((p) => p.length > 0);
}

/** A container as the editor sees it: its body and its interface (the root's is the behavior's). */
export interface ContainerView {
  body: ContainerBody | StateEntry;
  kind: ContainerKind;
  outcomes: string[];
  inputKeys: string[];
  outputKeys: string[];
  userdata: Record<string, Json>;
  states: StateEntry[];
  isRoot: boolean;
}

function viewOf(doc: BehaviorDocument, path: ContainerPath): ContainerView | undefined {
  if (path.length === 0) {
    return {
      body: doc.root,
      kind: doc.root.container,
      outcomes: doc.interface.outcomes ?? [],
      inputKeys: doc.interface.input_keys ?? [],
      outputKeys: doc.interface.output_keys ?? [],
      userdata: doc.userdata ?? {},
      states: doc.root.states ?? [],
      isRoot: true,
    };
  }
  let states = doc.root.states ?? [];
  let entry: StateEntry | undefined;
  for (const name of path) {
    entry = states.find((s) => s.name === name);
    if (!entry || !entry.container) return undefined;
    states = entry.states ?? [];
  }
  if (!entry || !entry.container) return undefined;
  return {
    body: entry,
    kind: entry.container,
    outcomes: entry.outcomes ?? [],
    inputKeys: entry.input_keys ?? [],
    outputKeys: entry.output_keys ?? [],
    userdata: entry.userdata ?? {},
    states,
    isRoot: false,
  };
}

export function container(doc: BehaviorDocument, path: ContainerPath): ContainerView {
  const v = viewOf(doc, path);
  if (!v) throw new EditError(`no container ${pathOf(path)}`);
  return v;
}

export function hasContainer(doc: BehaviorDocument, path: ContainerPath): boolean {
  return viewOf(doc, path) !== undefined;
}

export function findState(doc: BehaviorDocument, path: ContainerPath, name: string): StateEntry | undefined {
  const v = viewOf(doc, path);
  return v?.states.find((s) => s.name === name);
}

/** The state at a path such as "/a/b", with the path of its container; undefined when there is none. */
export function stateAt(doc: BehaviorDocument, path: string): { container: ContainerPath; entry: StateEntry } | undefined {
  const parts = splitPath(path);
  if (parts.length === 0) return undefined;
  const name = parts[parts.length - 1];
  const c = parts.slice(0, -1);
  const entry = findState(doc, c, name);
  return entry ? { container: c, entry } : undefined;
}

/** The deepest container of the document on `path` (a state path): where the editor shows that state. */
export function deepestContainer(doc: BehaviorDocument, path: string): ContainerPath {
  const parts = splitPath(path);
  const out: ContainerPath = [];
  for (let i = 0; i < parts.length - 1; i++) {
    const next = [...out, parts[i]];
    if (!hasContainer(doc, next)) break;
    out.push(parts[i]);
  }
  return out;
}

// ---------------------------------------------------------------------------------------------
// The machinery: copy, change the copy, return it.

function clone<T>(value: T): T {
  return structuredClone(value);
}

function edit(doc: BehaviorDocument, path: ContainerPath, change: (v: ContainerView, d: BehaviorDocument) => void) {
  const d = clone(doc);
  change(container(d, path), d);
  return d;
}

function mutableStates(v: ContainerView): StateEntry[] {
  if (!v.body.states) v.body.states = [];
  return v.body.states;
}

function entryOf(v: ContainerView, name: string): StateEntry {
  const e = mutableStates(v).find((s) => s.name === name);
  if (!e) throw new EditError(`no state '${name}' in this container`);
  return e;
}

function dropEmpty<T extends object>(obj: T, key: keyof T) {
  const value = obj[key] as unknown;
  if (value === undefined) return;
  if (Array.isArray(value) ? value.length === 0 : typeof value === 'object' && value !== null && Object.keys(value).length === 0) {
    delete obj[key];
  }
}

export function uniqueName(taken: Iterable<string>, base: string): string {
  const used = new Set(taken);
  let stem = base.replace(/[^A-Za-z0-9_]+/g, '_').replace(/^_+|_+$/g, '') || 'state';
  if (/^[0-9]/.test(stem)) stem = 's_' + stem;
  if (!used.has(stem)) return stem;
  const m = /^(.*?)_(\d+)$/.exec(stem);
  const root = m ? m[1] : stem;
  for (let i = m ? Number(m[2]) + 1 : 2; ; i++) {
    const candidate = `${root}_${i}`;
    if (!used.has(candidate)) return candidate;
  }
}

/** "PatrolCheckpoint" -> "patrol_checkpoint". */
export function snakeCase(text: string): string {
  return text
    .replace(/([a-z0-9])([A-Z])/g, '$1_$2')
    .replace(/[^A-Za-z0-9]+/g, '_')
    .replace(/^_+|_+$/g, '')
    .toLowerCase();
}

// ---------------------------------------------------------------------------------------------
// States

export type NewState =
  | { kind: 'implementation'; implementation: string; parameters?: Record<string, Json> }
  | { kind: 'container'; container: ContainerKind }
  | { kind: 'behavior'; behavior: string };

export function addState(
  doc: BehaviorDocument,
  path: ContainerPath,
  what: NewState,
  position?: Position,
  name?: string,
): { doc: BehaviorDocument; name: string } {
  let chosen = '';
  const out = edit(doc, path, (v) => {
    const states = mutableStates(v);
    const base =
      name ??
      (what.kind === 'implementation'
        ? snakeCase(what.implementation)
        : what.kind === 'behavior'
          ? snakeCase(what.behavior)
          : what.container === 'concurrency'
            ? 'concurrent'
            : what.container === 'priority'
              ? 'priority'
              : 'machine');
    chosen = uniqueName(
      states.map((s) => s.name),
      base,
    );
    if (name !== undefined && chosen !== name) throw new EditError(`a state '${name}' exists already here`);
    const entry: StateEntry = { name: chosen };
    if (what.kind === 'implementation') {
      entry.implementation = what.implementation;
      if (what.parameters && Object.keys(what.parameters).length) entry.parameters = clone(what.parameters);
    } else if (what.kind === 'behavior') {
      entry.behavior = what.behavior;
    } else {
      entry.container = what.container;
      entry.outcomes = ['finished'];
      entry.states = [];
      if (what.container === 'concurrency') entry.conditions = [];
    }
    if (position) entry.position = [Math.round(position[0]), Math.round(position[1])];
    states.push(entry);
    if (v.kind !== 'concurrency' && !v.body.initial) v.body.initial = chosen;
  });
  return { doc: out, name: chosen };
}

/**
 * A new state takes over an outcome (a library state dropped onto an outcome's port): the outcome
 * leads to it, without the autonomy it required (that guarded where it led before), and the new
 * state goes on where the outcome went: each of its outcomes leads to the old target, or, when
 * the old target finished the container, to the container's outcome of its own name if there is
 * one. Parameters the new state shares by name with the old one are copied (the same checkpoint,
 * the same device). `outcomes` and `parameters` are the new state's, from the state library.
 */
export function takeOverOutcome(
  doc: BehaviorDocument,
  path: ContainerPath,
  from: string,
  outcome: string,
  what: NewState,
  outcomes: string[],
  parameters: string[],
  position?: Position,
): { doc: BehaviorDocument; name: string } {
  const v = container(doc, path);
  if (v.kind === 'concurrency') throw new EditError('children of a concurrency container have no transitions: use its conditions');
  const source = v.states.find((s) => s.name === from);
  if (!source) throw new EditError(`no state '${from}' here`);
  const old = source.transitions?.[outcome];
  const shared: Record<string, Json> = {};
  for (const p of parameters) if (source.parameters && p in source.parameters) shared[p] = clone(source.parameters[p]);
  const seeded: NewState = what.kind === 'implementation' ? { ...what, parameters: { ...shared, ...(what.parameters ?? {}) } } : what;
  const added = addState(doc, path, seeded, position);
  let d = setTransition(added.doc, path, from, outcome, added.name);
  d = setAutonomy(d, path, from, outcome, undefined);
  if (old !== undefined) {
    const finishes = v.outcomes.includes(old);
    for (const o of outcomes) d = setTransition(d, path, added.name, o, finishes && v.outcomes.includes(o) ? o : old);
  }
  return { doc: d, name: added.name };
}

export function renameState(doc: BehaviorDocument, path: ContainerPath, from: string, to: string): BehaviorDocument {
  if (from === to) return doc;
  if (!isIdentifier(to)) throw new EditError(`'${to}' is no identifier: letters, digits and '_', not starting with a digit`);
  return edit(doc, path, (v) => {
    const states = mutableStates(v);
    if (states.some((s) => s.name === to)) throw new EditError(`a state '${to}' exists already here`);
    if (v.outcomes.includes(to)) throw new EditError(`'${to}' is an outcome of this container: a transition to it would be ambiguous`);
    entryOf(v, from).name = to;
    for (const s of states) {
      for (const [o, t] of Object.entries(s.transitions ?? {})) if (t === from) s.transitions![o] = to;
    }
    if (v.body.initial === from) v.body.initial = to;
    for (const c of v.body.conditions ?? []) {
      if (from in c.when) {
        const when: Record<string, string> = {};
        for (const [k, o] of Object.entries(c.when)) when[k === from ? to : k] = o;
        c.when = when;
      }
    }
  });
}

export function deleteStates(doc: BehaviorDocument, path: ContainerPath, names: string[]): BehaviorDocument {
  if (names.length === 0) return doc;
  const gone = new Set(names);
  return edit(doc, path, (v) => {
    v.body.states = mutableStates(v).filter((s) => !gone.has(s.name));
    for (const s of v.body.states) {
      for (const [o, t] of Object.entries(s.transitions ?? {})) if (gone.has(t)) delete s.transitions![o];
      dropEmpty(s, 'transitions');
    }
    if (v.body.initial && gone.has(v.body.initial)) {
      const first = v.body.states[0];
      if (first) v.body.initial = first.name;
      else delete v.body.initial;
    }
    if (v.body.conditions) {
      for (const c of v.body.conditions) for (const n of names) delete c.when[n];
      v.body.conditions = v.body.conditions.filter((c) => Object.keys(c.when).length > 0);
    }
  });
}

export function setTransition(
  doc: BehaviorDocument,
  path: ContainerPath,
  state: string,
  outcome: string,
  target: string | undefined,
): BehaviorDocument {
  return edit(doc, path, (v) => {
    if (v.kind === 'concurrency') throw new EditError('children of a concurrency container have no transitions: use its conditions');
    const e = entryOf(v, state);
    if (target === undefined || target === '') {
      if (e.transitions) delete e.transitions[outcome];
      dropEmpty(e, 'transitions');
      return;
    }
    const sibling = v.states.some((s) => s.name === target);
    if (!sibling && !v.outcomes.includes(target)) throw new EditError(`'${target}' is neither a state here nor an outcome of this container`);
    e.transitions = { ...(e.transitions ?? {}), [outcome]: target };
  });
}

export function setAutonomy(
  doc: BehaviorDocument,
  path: ContainerPath,
  state: string,
  outcome: string,
  level: AutonomyLevel | undefined,
): BehaviorDocument {
  return edit(doc, path, (v) => {
    const e = entryOf(v, state);
    if (level === undefined) {
      if (e.autonomy) delete e.autonomy[outcome];
      dropEmpty(e, 'autonomy');
    } else {
      e.autonomy = { ...(e.autonomy ?? {}), [outcome]: level };
    }
  });
}

export function setParameter(
  doc: BehaviorDocument,
  path: ContainerPath,
  state: string,
  parameter: string,
  value: Json | undefined,
): BehaviorDocument {
  return edit(doc, path, (v) => {
    const e = entryOf(v, state);
    if (value === undefined) {
      if (e.parameters) delete e.parameters[parameter];
      dropEmpty(e, 'parameters');
    } else {
      e.parameters = { ...(e.parameters ?? {}), [parameter]: clone(value) };
    }
  });
}

/** Remaps the state's key `key` to the container's key `to`; the identity (or "") removes the remapping. */
export function setRemapping(
  doc: BehaviorDocument,
  path: ContainerPath,
  state: string,
  key: string,
  to: string | undefined,
): BehaviorDocument {
  return edit(doc, path, (v) => {
    const e = entryOf(v, state);
    if (to === undefined || to === '' || to === key) {
      if (e.remapping) delete e.remapping[key];
      dropEmpty(e, 'remapping');
    } else {
      e.remapping = { ...(e.remapping ?? {}), [key]: to };
    }
  });
}

export function setRate(doc: BehaviorDocument, path: ContainerPath, state: string, rate: number | undefined): BehaviorDocument {
  return edit(doc, path, (v) => {
    const e = entryOf(v, state);
    if (rate === undefined) delete e.rate;
    else e.rate = rate;
  });
}

export function setEmbeddedBehavior(doc: BehaviorDocument, path: ContainerPath, state: string, behavior: string): BehaviorDocument {
  return edit(doc, path, (v) => {
    const e = entryOf(v, state);
    e.behavior = behavior;
    delete e.parameters;
  });
}

export function setInitial(doc: BehaviorDocument, path: ContainerPath, state: string | undefined): BehaviorDocument {
  return edit(doc, path, (v) => {
    if (v.kind === 'concurrency') throw new EditError('a concurrency container has no initial state: all its states start');
    if (state === undefined) delete v.body.initial;
    else {
      entryOf(v, state);
      v.body.initial = state;
    }
  });
}

// ---------------------------------------------------------------------------------------------
// Positions: node ids of the editor's canvas (graph.ts): "s:NAME", "o:OUTCOME", "n:INDEX".

export function setPositions(doc: BehaviorDocument, path: ContainerPath, positions: Record<string, Position>): BehaviorDocument {
  return edit(doc, path, (v) => {
    for (const [id, p] of Object.entries(positions)) {
      const pos: Position = [Math.round(p[0]), Math.round(p[1])];
      if (id.startsWith('s:')) {
        const e = mutableStates(v).find((s) => s.name === id.slice(2));
        if (e) e.position = pos;
      } else if (id.startsWith('o:')) {
        const name = id.slice(2);
        if (!v.outcomes.includes(name)) continue;
        v.body.layout = v.body.layout ?? {};
        v.body.layout.outcomes = { ...(v.body.layout.outcomes ?? {}), [name]: pos };
      } else if (id.startsWith('n:')) {
        const note = v.body.layout?.notes?.[Number(id.slice(2))];
        if (note) note.position = pos;
      }
    }
  });
}

// ---------------------------------------------------------------------------------------------
// Notes

export function addNote(doc: BehaviorDocument, path: ContainerPath, text: string, position: Position): BehaviorDocument {
  return edit(doc, path, (v) => {
    v.body.layout = v.body.layout ?? {};
    v.body.layout.notes = [...(v.body.layout.notes ?? []), { text, position: [Math.round(position[0]), Math.round(position[1])] }];
  });
}

export function setNote(doc: BehaviorDocument, path: ContainerPath, index: number, note: Partial<Note>): BehaviorDocument {
  return edit(doc, path, (v) => {
    const n = v.body.layout?.notes?.[index];
    if (!n) throw new EditError(`no note ${index}`);
    Object.assign(n, note);
  });
}

export function deleteNotes(doc: BehaviorDocument, path: ContainerPath, indices: number[]): BehaviorDocument {
  if (indices.length === 0) return doc;
  return edit(doc, path, (v) => {
    const layout = v.body.layout;
    if (!layout?.notes) return;
    const gone = new Set(indices);
    layout.notes = layout.notes.filter((_, i) => !gone.has(i));
    dropEmpty(layout, 'notes');
    if (layout && Object.keys(layout).length === 0) delete v.body.layout;
  });
}

// ---------------------------------------------------------------------------------------------
// Container interface: outcomes, keys, default userdata (the root's are the behavior's)

function setList(doc: BehaviorDocument, path: ContainerPath, field: 'outcomes' | 'input_keys' | 'output_keys', names: string[]) {
  for (const n of names) if (!isIdentifier(n)) throw new EditError(`'${n}' is no identifier`);
  if (field === 'outcomes' && names.includes(RESERVED_OUTCOME)) throw new EditError(`'${RESERVED_OUTCOME}' is reserved: every state has it`);
  if (new Set(names).size !== names.length) throw new EditError('a name is given twice');
  return edit(doc, path, (v, d) => {
    if (v.isRoot) {
      if (names.length || field === 'outcomes') d.interface[field] = [...names];
      else delete d.interface[field];
    } else {
      const body = v.body as StateEntry;
      if (names.length) body[field] = [...names];
      else delete body[field];
    }
  });
}

/** Sets a container's outcomes; `renamed` (old -> new) also moves the transitions, conditions and layout. */
export function setContainerOutcomes(
  doc: BehaviorDocument,
  path: ContainerPath,
  outcomes: string[],
  renamed: Record<string, string> = {},
): BehaviorDocument {
  let d = setList(doc, path, 'outcomes', outcomes);
  const v = container(d, path);
  if (v.states.some((s) => outcomes.includes(s.name))) throw new EditError('an outcome may not have the name of a state of the container');
  d = edit(d, path, (view) => {
    for (const s of mutableStates(view)) {
      for (const [o, t] of Object.entries(s.transitions ?? {})) {
        if (t in renamed) s.transitions![o] = renamed[t];
        else if (!outcomes.includes(t) && !view.states.some((x) => x.name === t)) delete s.transitions![o];
      }
      dropEmpty(s, 'transitions');
    }
    for (const c of view.body.conditions ?? []) if (c.outcome in renamed) c.outcome = renamed[c.outcome];
    const layout = view.body.layout;
    if (layout?.outcomes) {
      const moved: Record<string, Position> = {};
      for (const [o, p] of Object.entries(layout.outcomes)) {
        const name = renamed[o] ?? o;
        if (outcomes.includes(name)) moved[name] = p;
      }
      layout.outcomes = moved;
      dropEmpty(layout, 'outcomes');
      if (Object.keys(layout).length === 0) delete view.body.layout;
    }
  });
  // The parent's transitions from this container's outcomes follow a rename too.
  if (path.length > 0 && Object.keys(renamed).length) {
    const parent = path.slice(0, -1);
    const name = path[path.length - 1];
    d = edit(d, parent, (pv) => {
      const e = entryOf(pv, name);
      for (const field of ['transitions', 'autonomy'] as const) {
        const m = e[field] as Record<string, string> | undefined;
        if (!m) continue;
        const out: Record<string, string> = {};
        for (const [o, t] of Object.entries(m)) out[renamed[o] ?? o] = t;
        (e as unknown as Record<string, unknown>)[field] = out;
      }
      for (const c of pv.body.conditions ?? []) {
        const o = c.when[name];
        if (o !== undefined && o in renamed) c.when[name] = renamed[o];
      }
    });
  }
  return d;
}

export function setContainerKeys(
  doc: BehaviorDocument,
  path: ContainerPath,
  field: 'input_keys' | 'output_keys',
  keys: string[],
): BehaviorDocument {
  return setList(doc, path, field, keys);
}

export function setContainerUserdata(doc: BehaviorDocument, path: ContainerPath, userdata: Record<string, Json>): BehaviorDocument {
  for (const k of Object.keys(userdata)) if (!isIdentifier(k)) throw new EditError(`'${k}' is no identifier`);
  return edit(doc, path, (v, d) => {
    const value = clone(userdata);
    if (v.isRoot) {
      if (Object.keys(value).length) d.userdata = value;
      else delete d.userdata;
    } else {
      const body = v.body as StateEntry;
      if (Object.keys(value).length) body.userdata = value;
      else delete body.userdata;
    }
  });
}

// ---------------------------------------------------------------------------------------------
// Concurrency conditions

export function setConditions(doc: BehaviorDocument, path: ContainerPath, conditions: Condition[]): BehaviorDocument {
  return edit(doc, path, (v) => {
    if (v.kind !== 'concurrency') throw new EditError('only a concurrency container has conditions');
    v.body.conditions = clone(conditions);
  });
}

/** Dragging a child's outcome to a container outcome: a new condition "child finished with outcome". */
export function addCondition(
  doc: BehaviorDocument,
  path: ContainerPath,
  outcome: string,
  when: Record<string, string>,
): BehaviorDocument {
  const v = container(doc, path);
  const existing = v.body.conditions ?? [];
  const same = existing.some(
    (c) => c.outcome === outcome && JSON.stringify(Object.entries(c.when).sort()) === JSON.stringify(Object.entries(when).sort()),
  );
  if (same) return doc;
  return setConditions(doc, path, [...existing, { outcome, when }]);
}

export function moveCondition(doc: BehaviorDocument, path: ContainerPath, index: number, by: -1 | 1): BehaviorDocument {
  const list = [...(container(doc, path).body.conditions ?? [])];
  const j = index + by;
  if (j < 0 || j >= list.length) return doc;
  [list[index], list[j]] = [list[j], list[index]];
  return setConditions(doc, path, list);
}

// ---------------------------------------------------------------------------------------------
// Copy and paste

export interface Clipboard {
  states: StateEntry[];
  /** the container kind they came from: transitions survive only between state machines */
  from: ContainerKind;
}

export function copyStates(doc: BehaviorDocument, path: ContainerPath, names: string[]): Clipboard {
  const v = container(doc, path);
  const picked = new Set(names);
  return { states: clone(v.states.filter((s) => picked.has(s.name))), from: v.kind };
}

/** Pastes copies, renamed where a name is taken; transitions among the copies follow the new names,
 *  transitions to a container outcome that exists here stay, all others are dropped. */
export function pasteStates(
  doc: BehaviorDocument,
  path: ContainerPath,
  clip: Clipboard,
  offset: Position = [40, 40],
): { doc: BehaviorDocument; names: string[] } {
  const names: string[] = [];
  const out = edit(doc, path, (v) => {
    const states = mutableStates(v);
    const taken = new Set([...states.map((s) => s.name), ...v.outcomes]);
    const renamed: Record<string, string> = {};
    for (const s of clip.states) {
      const n = uniqueName(taken, s.name);
      taken.add(n);
      renamed[s.name] = n;
    }
    for (const original of clip.states) {
      const s = clone(original);
      s.name = renamed[original.name];
      if (v.kind === 'concurrency') delete s.transitions;
      else if (s.transitions) {
        for (const [o, t] of Object.entries(s.transitions)) {
          if (t in renamed) s.transitions[o] = renamed[t];
          else if (!v.outcomes.includes(t)) delete s.transitions[o];
        }
        dropEmpty(s, 'transitions');
      }
      if (s.position) s.position = [s.position[0] + offset[0], s.position[1] + offset[1]];
      states.push(s);
      names.push(s.name);
    }
    if (v.kind !== 'concurrency' && !v.body.initial && names.length) v.body.initial = names[0];
  });
  return { doc: out, names };
}

// ---------------------------------------------------------------------------------------------
// The behavior as a whole (the dashboard)

export type Meta = Pick<BehaviorDocument, 'name' | 'description' | 'author' | 'date' | 'tags'>;

export function setMeta(doc: BehaviorDocument, meta: Partial<Meta>): BehaviorDocument {
  const d = clone(doc);
  for (const [k, value] of Object.entries(meta) as [keyof Meta, unknown][]) {
    if (value === undefined || (k !== 'name' && k !== 'description' && k !== 'author' && (value === '' || (Array.isArray(value) && value.length === 0)))) {
      if (k === 'date' || k === 'tags') delete d[k];
      else (d as unknown as Record<string, unknown>)[k] = value ?? '';
    } else {
      (d as unknown as Record<string, unknown>)[k] = clone(value);
    }
  }
  return d;
}

export function setBehaviorParameters(doc: BehaviorDocument, parameters: BehaviorParameter[]): BehaviorDocument {
  const d = clone(doc);
  if (parameters.length) d.parameters = clone(parameters);
  else delete d.parameters;
  return d;
}

/** Renames a behavior parameter and every reference to it in the document. */
export function renameBehaviorParameter(doc: BehaviorDocument, from: string, to: string): BehaviorDocument {
  if (from === to) return doc;
  if (!isIdentifier(to)) throw new EditError(`'${to}' is no identifier`);
  const d = clone(doc);
  const ps = d.parameters ?? [];
  if (ps.some((p) => p.name === to)) throw new EditError(`a parameter '${to}' exists already`);
  const p = ps.find((x) => x.name === from);
  if (!p) throw new EditError(`no parameter '${from}'`);
  p.name = to;
  const walk = (states: StateEntry[] | undefined) => {
    for (const s of states ?? []) {
      for (const [k, value] of Object.entries(s.parameters ?? {})) {
        if (value && typeof value === 'object' && !Array.isArray(value) && (value as Record<string, Json>).$param === from) {
          s.parameters![k] = { $param: to };
        }
      }
      walk(s.states);
    }
  };
  walk(d.root.states);
  return d;
}

/** Every state of the document, depth first, with its path. */
export function allStates(doc: BehaviorDocument): { path: string; container: ContainerPath; entry: StateEntry }[] {
  const out: { path: string; container: ContainerPath; entry: StateEntry }[] = [];
  const walk = (states: StateEntry[] | undefined, c: ContainerPath) => {
    for (const s of states ?? []) {
      out.push({ path: pathOf(c, s.name), container: c, entry: s });
      if (s.container) walk(s.states, [...c, s.name]);
    }
  };
  walk(doc.root.states, []);
  return out;
}

/** A behavior with nothing in it yet: what "New" opens. */
export function newDocument(name = 'New Behavior', author = ''): BehaviorDocument {
  return {
    format: 1,
    name,
    description: '',
    author,
    date: new Date().toISOString().slice(0, 10),
    interface: { outcomes: ['finished', 'failed'] },
    root: { container: 'state_machine', states: [] },
  };
}

/** "Patrol Checkpoint" -> "patrol_checkpoint.yaml": the library file a new behavior is saved to. */
export function fileNameFor(name: string): string {
  return (snakeCase(name) || 'behavior') + '.yaml';
}
