// Automatic layout of one container with elkjs (the layered algorithm, top to bottom): states in
// layers along their transitions, each outcome a port on the bottom edge of its state so that
// edges leave in the order the outcomes are drawn; container outcomes at the bottom. Containers of
// more than QUICK_LAYOUT_STATES states get the same drawing from quicklayout.ts, in milliseconds
// where elkjs takes seconds (bench/render.mjs). A container opened for the first time is drawn
// with the quick layout at once and with elkjs's when the worker has it (stagedLayout): elkjs's
// worker takes a second to start, and its first layouts run before its code is compiled.

import type { ElkExtendedEdge, ElkNode, ElkPort } from 'elkjs/lib/elk-api';
import type { CanvasEdge, CanvasNode } from './graph';
import { INITIAL_ID, outcomeSize, stateSize } from './graph';
import type { Position } from './types';
import { quickLayout } from './quicklayout';

type Engine = { layout(graph: ElkNode): Promise<ElkNode> };
let elk: Engine | undefined;

/** The browser runs elkjs in a web worker (layout never blocks the editor); node, in-process. */
export function setLayoutEngine(engine: Engine) {
  elk = engine;
}

async function engine(): Promise<Engine> {
  if (!elk) {
    const { default: ELK } = await import('elkjs/lib/elk.bundled.js');
    elk = new ELK();
  }
  return elk;
}

// Layouts by their input: the editor and runtime control draw the same containers, and a container
// is laid out again each time it is opened.
// Each kept with elkjs's answer once it is there (`done`), which stagedLayout then draws at once.
interface Kept {
  promise: Promise<ElkNode>;
  done?: ElkNode;
}
const layouts = new Map<string, Kept>();
const LAYOUTS_KEPT = 16;

function cached(graph: ElkNode): Kept {
  const key = JSON.stringify(graph);
  let kept = layouts.get(key);
  if (kept) {
    layouts.delete(key); // most recently used last
  } else {
    const k: Kept = { promise: engine().then((e) => e.layout(graph)) };
    k.promise.then(
      (out) => (k.done = out),
      () => layouts.delete(key),
    );
    if (layouts.size >= LAYOUTS_KEPT) layouts.delete(layouts.keys().next().value!);
    kept = k;
  }
  layouts.set(key, kept);
  return kept;
}

export interface LayoutResult {
  /** node id -> top-left position */
  positions: Record<string, Position>;
  width: number;
  height: number;
}

export interface LayoutOptions {
  /** measured sizes by node id, when the canvas has them */
  sizes?: Record<string, { width: number; height: number }>;
  spacing?: number;
}

/** Containers with more states than this get the quick layout: elkjs takes seconds for them. */
export const QUICK_LAYOUT_STATES = 120;

/** elkjs's input for a container, the notes (placed beside it afterwards) and how many states it has. */
function elkGraph(nodes: CanvasNode[], edges: CanvasEdge[], options: LayoutOptions, spacing: number) {
  const children: ElkNode[] = [];
  const notes: CanvasNode[] = [];
  let states = 0;
  for (const n of nodes) {
    if (n.type === 'note') {
      notes.push(n);
      continue;
    }
    const measured = options.sizes?.[n.id];
    if (n.type === 'state') {
      states++;
      const size = measured ?? stateSize(n.data.name, n.data.type, n.data.outcomes.map((o) => o.name));
      const ports: ElkPort[] = n.data.outcomes.map((o, i) => ({
        id: `${n.id}::${o.name}`,
        width: 6,
        height: 6,
        layoutOptions: { 'elk.port.side': 'SOUTH', 'elk.port.index': String(n.data.outcomes.length - 1 - i) },
      }));
      ports.push({ id: `${n.id}::in`, width: 6, height: 6, layoutOptions: { 'elk.port.side': 'NORTH' } });
      children.push({ id: n.id, width: size.width, height: size.height, ports, layoutOptions: { 'elk.portConstraints': 'FIXED_ORDER' } });
    } else if (n.type === 'outcome') {
      const size = measured ?? outcomeSize(n.data.name);
      children.push({ id: n.id, width: size.width, height: size.height, layoutOptions: { 'elk.layered.layering.layerConstraint': 'LAST' } });
    } else {
      children.push({ id: n.id, width: 24, height: 24, layoutOptions: { 'elk.layered.layering.layerConstraint': 'FIRST' } });
    }
  }
  const ids = new Set(children.map((c) => c.id));
  const elkEdges: ElkExtendedEdge[] = [];
  for (const e of edges) {
    if (!ids.has(e.source) || !ids.has(e.target)) continue;
    const source = e.source !== INITIAL_ID && e.sourceHandle ? `${e.source}::${e.sourceHandle}` : e.source;
    const target = e.target.startsWith('s:') ? `${e.target}::in` : e.target;
    elkEdges.push({ id: e.id, sources: [source], targets: [target] });
  }
  const graph: ElkNode = {
    id: 'root',
    layoutOptions: {
      'elk.algorithm': 'layered',
      'elk.direction': 'DOWN',
      // the canvas draws its own edges: ELK's routes are not used and the cheapest routing does
      'elk.edgeRouting': 'POLYLINE',
      'elk.spacing.nodeNode': String(spacing),
      'elk.layered.spacing.nodeNodeBetweenLayers': String(spacing + 10),
      'elk.spacing.edgeNode': '20',
      'elk.layered.nodePlacement.strategy': 'BRANDES_KOEPF',
      // Crossings are minimised starting from the model order (NODES_AND_EDGES): the randomised
      // trials of a higher thoroughness cost half of the time and drew the generated behaviors of
      // 30 and 100 states no better (without crossings either way)
      'elk.layered.thoroughness': '1',
      'elk.layered.considerModelOrder.strategy': 'NODES_AND_EDGES',
      // Loops are the transitions that lead back along a search from the initial marker, as in
      // the quick layout: the greedy default turned some of a chain's transitions upwards instead
      'elk.layered.cycleBreaking.strategy': 'DEPTH_FIRST',
      'elk.separateConnectedComponents': 'true',
    },
    children,
    edges: elkEdges,
  };
  return { graph, notes, states, elkEdges };
}

export async function layoutGraph(nodes: CanvasNode[], edges: CanvasEdge[], options: LayoutOptions = {}): Promise<LayoutResult> {
  const spacing = options.spacing ?? 50;
  const input = elkGraph(nodes, edges, options, spacing);
  const out = input.states > QUICK_LAYOUT_STATES ? quickLayout(input.graph, spacing) : await cached(input.graph).promise;
  return place(out, input, spacing);
}

/** The layout to draw now, and elkjs's still to come when `now` is not elkjs's. */
export interface StagedLayout {
  now: LayoutResult;
  refined?: Promise<LayoutResult>;
}

/**
 * For a container opened: elkjs's layout when it is known (laid out before), else the quick layout
 * now and elkjs's once the worker has it; the quick layout alone above QUICK_LAYOUT_STATES.
 */
export function stagedLayout(nodes: CanvasNode[], edges: CanvasEdge[], options: LayoutOptions = {}): StagedLayout {
  const spacing = options.spacing ?? 50;
  const input = elkGraph(nodes, edges, options, spacing);
  const quick = () => place(quickLayout(input.graph, spacing), input, spacing);
  if (input.states > QUICK_LAYOUT_STATES) return { now: quick() };
  const kept = cached(input.graph);
  if (kept.done) return { now: place(kept.done, input, spacing) };
  return { now: quick(), refined: kept.promise.then((out) => place(out, input, spacing)) };
}

/** Positions from a layout's output: container outcomes nothing leads to and notes placed after. */
function place(out: ElkNode, { notes, elkEdges }: ReturnType<typeof elkGraph>, spacing: number): LayoutResult {
  const positions: Record<string, Position> = {};
  let width = 0;
  let height = 0;
  for (const c of out.children ?? []) {
    const x = Math.round((c.x ?? 0) + 40);
    const y = Math.round((c.y ?? 0) + 40);
    positions[c.id] = [x, y];
    width = Math.max(width, x + (c.width ?? 0));
    height = Math.max(height, y + (c.height ?? 0));
  }
  // A container outcome nothing leads to is a component of its own, which ELK puts beside the
  // others, at the top: it goes on the bottom row, after the outcomes that are reached.
  const reached = new Set(elkEdges.map((e) => e.targets[0]));
  const outcomes = (out.children ?? []).filter((c) => c.id.startsWith('o:'));
  const lonely = outcomes.filter((c) => !reached.has(c.id));
  if (lonely.length) {
    const placed = outcomes.filter((c) => reached.has(c.id));
    const others = (out.children ?? []).filter((c) => !c.id.startsWith('o:'));
    const y = placed.length ? Math.max(...placed.map((c) => positions[c.id][1])) : Math.max(40, ...others.map((c) => positions[c.id][1] + (c.height ?? 0) + spacing + 10));
    let x = placed.length ? Math.max(...placed.map((c) => positions[c.id][0] + (c.width ?? 0) + spacing)) : Math.min(...others.map((c) => positions[c.id][0]), 40);
    for (const c of lonely) {
      positions[c.id] = [Math.round(x), Math.round(y)];
      x += (c.width ?? 0) + spacing;
    }
    width = Math.max(width, x);
    height = Math.max(height, y + Math.max(...lonely.map((c) => c.height ?? 0)));
  }
  // Notes go to the right of everything, one under the other, in their order.
  let ny = 40;
  for (const n of notes) {
    positions[n.id] = [width + 60, ny];
    ny += (n.type === 'note' && n.data.size ? n.data.size[1] : 80) + 20;
  }
  return { positions, width, height };
}
