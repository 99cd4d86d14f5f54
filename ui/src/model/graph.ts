// One container of a behavior as a graph for the canvas (React Flow's node and edge shapes, but
// plain data): a node per state, per container outcome, the initial marker and the notes; an edge
// per transition (state machine, priority) or per (child, outcome) pair of a condition
// (concurrency). Node ids: "s:NAME" (a state), "o:OUTCOME" (a container outcome), "n:INDEX" (a
// note), "__initial" (the marker whose edge points at the initial state).

import type { AutonomyLevel, BehaviorDocument, Diagnostic, Position, StateEntry } from './types';
import { kindOf } from './types';
import { container, pathOf, splitPath, type ContainerPath } from './document';
import { interfaceOf, type Resolver } from './interface';

export const INITIAL_ID = '__initial';

export interface OutcomePort {
  name: string;
  autonomy?: AutonomyLevel;
  /** where it leads: a sibling, a container outcome; undefined when unconnected */
  target?: string;
  /** leads nowhere: no transition (state machine) or no condition waits for it (concurrency) */
  unconnected: boolean;
}

export interface StateNodeData {
  [key: string]: unknown;
  name: string;
  path: string;
  kind: 'implementation' | 'container' | 'behavior';
  /** what it is: the implementation, "state machine", "concurrency", "priority", or the embedded behavior */
  type: string;
  known: boolean;
  isInitial: boolean;
  outcomes: OutcomePort[];
  errors: number;
  warnings: number;
  /** the first diagnostic's message, for the marker's tooltip */
  firstProblem?: string;
  parameters: [string, unknown][];
}

export interface OutcomeNodeData {
  [key: string]: unknown;
  name: string;
}

export interface NoteNodeData {
  [key: string]: unknown;
  index: number;
  text: string;
  size?: Position;
}

export type CanvasNode =
  | { id: string; type: 'state'; position: { x: number; y: number }; data: StateNodeData; width?: number; height?: number }
  | { id: string; type: 'outcome'; position: { x: number; y: number }; data: OutcomeNodeData }
  | { id: string; type: 'initial'; position: { x: number; y: number }; data: Record<string, unknown> }
  | { id: string; type: 'note'; position: { x: number; y: number }; data: NoteNodeData };

export interface EdgeData {
  [key: string]: unknown;
  kind: 'transition' | 'initial' | 'condition';
  outcome?: string;
  autonomy?: AutonomyLevel;
  condition?: number;
}

export interface CanvasEdge {
  id: string;
  source: string;
  sourceHandle?: string;
  target: string;
  targetHandle?: string;
  data: EdgeData;
}

export interface ContainerGraph {
  nodes: CanvasNode[];
  edges: CanvasEdge[];
  /** some element had no position: the editor lays the container out */
  missingPositions: boolean;
}

const CONTAINER_LABEL: Record<string, string> = {
  state_machine: 'state machine',
  concurrency: 'concurrency',
  priority: 'priority',
};

/** Estimated node sizes (the layout runs before the browser has measured anything). */
export function stateSize(name: string, type: string, outcomes: string[]): { width: number; height: number } {
  const title = Math.max(name.length * 8.5, type.length * 7) + 36;
  const ports = outcomes.reduce((w, o) => w + o.length * 7 + 30, 12);
  return { width: Math.round(Math.max(150, title, ports)), height: 78 };
}

export function outcomeSize(name: string): { width: number; height: number } {
  return { width: Math.round(Math.max(90, name.length * 8 + 36)), height: 36 };
}

/** A handle as React Flow takes it for a node it has not measured: its box, relative to the node. */
export interface HandleEstimate {
  id: string | null;
  type: 'source' | 'target';
  position: 'top' | 'bottom';
  x: number;
  y: number;
  width: number;
  height: number;
}

/**
 * A node's size and handles before the browser has drawn it (as the node components draw them: the
 * target handle in the middle of the top edge, an outcome's on the bottom edge under its port): a
 * large canvas draws only the nodes in view and needs the others' for the edges that leave the view.
 */
export function estimatedGeometry(n: CanvasNode): { width: number; height: number; handles: HandleEstimate[] } {
  const target = (width: number): HandleEstimate => ({ id: 'in', type: 'target', position: 'top', x: width / 2 - 3, y: -3, width: 6, height: 6 });
  if (n.type === 'state') {
    const names = n.data.outcomes.map((o) => o.name);
    const size = stateSize(n.data.name, n.data.type, names);
    const ports = names.map((o) => o.length * 7 + 26);
    let x = (size.width - ports.reduce((w, p) => w + p + 4, -4)) / 2;
    const handles = [target(size.width)];
    ports.forEach((w, i) => {
      handles.push({ id: names[i], type: 'source', position: 'bottom', x: x + w / 2 - 5, y: size.height - 9, width: 10, height: 10 });
      x += w + 4;
    });
    return { ...size, handles };
  }
  if (n.type === 'outcome') {
    const size = outcomeSize(n.data.name);
    return { ...size, handles: [target(size.width)] };
  }
  if (n.type === 'initial') return { width: 24, height: 24, handles: [{ id: null, type: 'source', position: 'bottom', x: 9, y: 21, width: 6, height: 6 }] };
  return { width: n.data.size?.[0] ?? 160, height: n.data.size?.[1] ?? 60, handles: [] };
}

export function buildGraph(
  doc: BehaviorDocument,
  path: ContainerPath,
  resolver: Resolver,
  diagnostics: Diagnostic[] = [],
): ContainerGraph {
  const v = container(doc, path);
  const nodes: CanvasNode[] = [];
  const edges: CanvasEdge[] = [];
  let missing = false;
  const names = new Set(v.states.map((s) => s.name));
  const byPath = new Map<string, Diagnostic[]>();
  for (const d of diagnostics) {
    if (!d.path) continue;
    // a diagnostic deeper inside a nested container marks the container's node too
    const parts = splitPath(d.path);
    const child = parts[path.length];
    if (child === undefined || !names.has(child) || path.some((name, i) => parts[i] !== name)) continue;
    const p = pathOf(path, child);
    const list = byPath.get(p) ?? [];
    list.push(d);
    byPath.set(p, list);
  }
  const concurrency = v.kind === 'concurrency';
  v.states.forEach((s: StateEntry, i) => {
    const iface = interfaceOf(s, resolver);
    const kind = kindOf(s);
    const type = kind === 'container' ? CONTAINER_LABEL[s.container!] : kind === 'behavior' ? s.behavior! : s.implementation ?? '?';
    const waitedFor = (o: string) => (v.body.conditions ?? []).some((c) => c.when[s.name] === o);
    const port = (o: string): OutcomePort => {
      const target = s.transitions?.[o];
      return { name: o, autonomy: s.autonomy?.[o], target, unconnected: concurrency ? !waitedFor(o) : !target };
    };
    const outcomes: OutcomePort[] = iface.outcomes.map(port);
    // outcomes named in transitions that the interface lacks stay visible (the checker flags them)
    for (const o of Object.keys(s.transitions ?? {})) if (!iface.outcomes.includes(o)) outcomes.push(port(o));
    const p = pathOf(path, s.name);
    const problems = byPath.get(p) ?? [];
    const position = s.position ?? defaultPosition(i);
    if (!s.position) missing = true;
    nodes.push({
      id: 's:' + s.name,
      type: 'state',
      position: { x: position[0], y: position[1] },
      data: {
        name: s.name,
        path: p,
        kind,
        type,
        known: iface.known,
        isInitial: !concurrency && v.body.initial === s.name,
        outcomes,
        errors: problems.filter((d) => d.severity === 'error').length,
        warnings: problems.filter((d) => d.severity === 'warning').length,
        firstProblem: problems[0]?.message,
        parameters: Object.entries(s.parameters ?? {}),
      },
    });
    if (!concurrency) {
      for (const o of outcomes) {
        if (!o.target) continue;
        const sibling = names.has(o.target);
        const targetId = sibling ? 's:' + o.target : v.outcomes.includes(o.target) ? 'o:' + o.target : undefined;
        if (!targetId) continue;
        edges.push({
          id: `t:${s.name}:${o.name}`,
          source: 's:' + s.name,
          sourceHandle: o.name,
          target: targetId,
          targetHandle: 'in',
          data: { kind: 'transition', outcome: o.name, autonomy: o.autonomy },
        });
      }
    }
  });
  const layoutOutcomes = v.body.layout?.outcomes ?? {};
  v.outcomes.forEach((o, i) => {
    const p = layoutOutcomes[o];
    if (!p) missing = true;
    const pos = p ?? [40 + i * 160, 120 + Math.ceil(Math.max(1, v.states.length) / 4) * 140];
    nodes.push({ id: 'o:' + o, type: 'outcome', position: { x: pos[0], y: pos[1] }, data: { name: o } });
  });
  if (concurrency) {
    (v.body.conditions ?? []).forEach((c, ci) => {
      for (const [child, outcome] of Object.entries(c.when)) {
        if (!names.has(child) || !v.outcomes.includes(c.outcome)) continue;
        edges.push({
          id: `c:${ci}:${child}`,
          source: 's:' + child,
          sourceHandle: outcome,
          target: 'o:' + c.outcome,
          targetHandle: 'in',
          data: { kind: 'condition', outcome, condition: ci },
        });
      }
    });
  } else if (v.body.initial && names.has(v.body.initial)) {
    const init = nodes.find((n) => n.id === 's:' + v.body.initial)!;
    nodes.push({ id: INITIAL_ID, type: 'initial', position: { x: init.position.x + 10, y: init.position.y - 60 }, data: {} });
    edges.push({ id: 'initial', source: INITIAL_ID, target: init.id, targetHandle: 'in', data: { kind: 'initial' } });
  } else {
    nodes.push({ id: INITIAL_ID, type: 'initial', position: { x: 0, y: -60 }, data: {} });
  }
  (v.body.layout?.notes ?? []).forEach((n, index) => {
    nodes.push({ id: 'n:' + index, type: 'note', position: { x: n.position[0], y: n.position[1] }, data: { index, text: n.text, size: n.size } });
  });
  return { nodes, edges, missingPositions: missing };
}

function defaultPosition(i: number): Position {
  return [40 + (i % 4) * 220, 40 + Math.floor(i / 4) * 140];
}
