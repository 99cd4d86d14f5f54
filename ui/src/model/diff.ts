// A readable difference between two versions of a behavior (B -> B'), in the words of the editor:
// states added and removed, and for each state that both have, what changed (transitions, autonomy,
// parameters, remapping, ...). Moves on the canvas are counted, not listed: they change nothing the
// robot does.

import type { BehaviorDocument, ContainerBody, Json, StateEntry } from './types';
import { allStates } from './document';
import { describeValue } from './params';

export interface Change {
  kind: 'added' | 'removed' | 'changed';
  /** the state's path; "" for the behavior as a whole */
  path: string;
  text: string;
}

export interface DocumentDiff {
  changes: Change[];
  /** states (and notes, outcome markers) that only moved */
  moved: number;
}

const same = (a: unknown, b: unknown) => JSON.stringify(a) === JSON.stringify(b);

function describe(entry: StateEntry): string {
  if (entry.container) return entry.container.replace('_', ' ');
  if (entry.behavior !== undefined) return `behavior '${entry.behavior}'`;
  return entry.implementation ?? '?';
}

function mapChanges(
  out: Change[],
  path: string,
  what: string,
  a: Record<string, Json> | Record<string, string> | undefined,
  b: Record<string, Json> | Record<string, string> | undefined,
  none: string,
) {
  const keys = new Set([...Object.keys(a ?? {}), ...Object.keys(b ?? {})]);
  for (const k of [...keys].sort()) {
    const x = a?.[k];
    const y = b?.[k];
    if (same(x, y)) continue;
    const show = (v: Json | undefined) => (v === undefined ? none : typeof v === 'string' && what !== 'parameter' ? v : describeValue(v));
    out.push({ kind: 'changed', path, text: `${what} '${k}': ${show(x)} → ${show(y)}` });
  }
}

function listChange(out: Change[], path: string, what: string, a: string[] | undefined, b: string[] | undefined) {
  if (same(a ?? [], b ?? [])) return;
  out.push({ kind: 'changed', path, text: `${what}: [${(a ?? []).join(', ')}] → [${(b ?? []).join(', ')}]` });
}

function containerChanges(out: Change[], path: string, a: ContainerBody | StateEntry, b: ContainerBody | StateEntry) {
  if ((a.initial ?? '') !== (b.initial ?? '')) out.push({ kind: 'changed', path, text: `initial state: ${a.initial ?? '(none)'} → ${b.initial ?? '(none)'}` });
  if (!same(a.conditions ?? [], b.conditions ?? [])) {
    const show = (c: ContainerBody['conditions']) =>
      (c ?? []).map((x) => `${x.outcome} when ${Object.entries(x.when).map(([k, o]) => `${k}=${o}`).join(' & ')}`).join('; ') || '(none)';
    out.push({ kind: 'changed', path, text: `conditions: ${show(a.conditions)} → ${show(b.conditions)}` });
  }
  const notes = (x: ContainerBody | StateEntry) => (x.layout?.notes ?? []).map((n) => n.text);
  if (!same(notes(a), notes(b))) out.push({ kind: 'changed', path, text: 'notes changed' });
}

export function diffDocuments(before: BehaviorDocument, after: BehaviorDocument): DocumentDiff {
  const changes: Change[] = [];
  let moved = 0;
  // The behavior as a whole
  for (const k of ['name', 'description', 'author', 'date'] as const) {
    if ((before[k] ?? '') !== (after[k] ?? '')) changes.push({ kind: 'changed', path: '', text: `${k}: ${JSON.stringify(before[k] ?? '')} → ${JSON.stringify(after[k] ?? '')}` });
  }
  listChange(changes, '', 'tags', before.tags, after.tags);
  const params = (d: BehaviorDocument) => Object.fromEntries((d.parameters ?? []).map((p) => [p.name, p as unknown as Json]));
  const pa = params(before);
  const pb = params(after);
  for (const name of new Set([...Object.keys(pa), ...Object.keys(pb)])) {
    if (!(name in pa)) changes.push({ kind: 'added', path: '', text: `behavior parameter '${name}'` });
    else if (!(name in pb)) changes.push({ kind: 'removed', path: '', text: `behavior parameter '${name}'` });
    else if (!same(pa[name], pb[name])) changes.push({ kind: 'changed', path: '', text: `behavior parameter '${name}' changed` });
  }
  listChange(changes, '', 'outcomes', before.interface.outcomes, after.interface.outcomes);
  listChange(changes, '', 'input keys', before.interface.input_keys, after.interface.input_keys);
  listChange(changes, '', 'output keys', before.interface.output_keys, after.interface.output_keys);
  mapChanges(changes, '', 'default userdata', before.userdata, after.userdata, '(none)');
  if (before.root.container !== after.root.container) changes.push({ kind: 'changed', path: '/', text: `root: ${before.root.container} → ${after.root.container}` });
  containerChanges(changes, '/', before.root, after.root);
  if (!same(before.root.layout?.outcomes, after.root.layout?.outcomes)) moved++;

  // States
  const a = new Map(allStates(before).map((s) => [s.path, s.entry]));
  const b = new Map(allStates(after).map((s) => [s.path, s.entry]));
  for (const [path, entry] of a) {
    if (!b.has(path)) changes.push({ kind: 'removed', path, text: `state ${path} (${describe(entry)})` });
  }
  for (const [path, y] of b) {
    const x = a.get(path);
    if (!x) {
      const to = Object.entries(y.transitions ?? {}).map(([o, t]) => `${o} → ${t}`);
      changes.push({ kind: 'added', path, text: `state ${path} (${describe(y)})${to.length ? ': ' + to.join(', ') : ''}` });
      continue;
    }
    if (describe(x) !== describe(y)) changes.push({ kind: 'changed', path, text: `${describe(x)} → ${describe(y)}` });
    mapChanges(changes, path, 'transition', x.transitions, y.transitions, '(unconnected)');
    mapChanges(changes, path, 'autonomy', x.autonomy, y.autonomy, 'none');
    mapChanges(changes, path, 'parameter', x.parameters, y.parameters, '(default)');
    mapChanges(changes, path, 'remapping', x.remapping, y.remapping, '(none)');
    if ((x.rate ?? null) !== (y.rate ?? null)) changes.push({ kind: 'changed', path, text: `rate: ${x.rate ?? 'default'} → ${y.rate ?? 'default'}` });
    if (x.container || y.container) {
      listChange(changes, path, 'outcomes', x.outcomes, y.outcomes);
      listChange(changes, path, 'input keys', x.input_keys, y.input_keys);
      listChange(changes, path, 'output keys', x.output_keys, y.output_keys);
      mapChanges(changes, path, 'default userdata', x.userdata, y.userdata, '(none)');
      containerChanges(changes, path, x, y);
      if (!same(x.layout?.outcomes, y.layout?.outcomes)) moved++;
    }
    if (!same(x.position, y.position)) moved++;
  }
  // The order of a list: removed first, then added, then changed, each in document order.
  const rank = { removed: 0, added: 1, changed: 2 } as const;
  changes.sort((p, q) => rank[p.kind] - rank[q.kind]);
  return { changes, moved };
}

export function formatDiff(d: DocumentDiff): string[] {
  const sign = { added: '+', removed: '−', changed: '~' } as const;
  const lines = d.changes.map((c) => `${sign[c.kind]} ${c.path && c.kind === 'changed' ? c.path + ': ' : ''}${c.text}`);
  if (d.moved) lines.push(`  (${d.moved} element${d.moved === 1 ? '' : 's'} moved on the canvas)`);
  return lines;
}
