// One container of a behavior on a React Flow canvas. In edit mode: drag states, drag an outcome's
// handle onto a state or a container outcome to connect it (onto a container outcome inside a
// concurrency container: a new condition), drag the initial marker to choose the initial state,
// drop states from the library, delete with the Delete key, double-click a container to open it.
// In run mode the same graph shows the active states, requests and locks, and a click on an
// outcome of an active state confirms or forces it.
//
// Elements without a position are laid out automatically (model/layout.ts) for display only; the
// layout button writes positions into the document (one undoable step). Nodes and edges that did
// not change are handed to React Flow unchanged, and a large container draws only what is in view.

import { useCallback, useEffect, useMemo, useRef, useState } from 'react';
import {
  Background,
  Controls,
  MarkerType,
  MiniMap,
  ReactFlow,
  applyNodeChanges,
  useReactFlow,
  type Connection,
  type Edge,
  type Node,
  type NodeChange,
  type NodeHandle,
} from '@xyflow/react';
import { buildGraph, estimatedGeometry, INITIAL_ID, type CanvasNode } from '../../model/graph';
import { layoutGraph, stagedLayout, type LayoutResult } from '../../model/layout';
import { container, hasContainer, type ContainerPath } from '../../model/document';
import type { Resolver } from '../../model/interface';
import type { BehaviorDocument, Diagnostic, Position } from '../../model/types';
import { CanvasContext, nodeTypes, type CanvasContextValue, type StateOverlay } from './nodes';

// Props of <ReactFlow> must keep their identity between renders: it copies changed ones into its
// store, and a new array each render would never settle.
const DELETE_KEYS = ['Delete', 'Backspace'];
const MULTI_SELECT_KEYS = ['Shift', 'Meta', 'Control'];

// Above this many nodes all of a container is specks when fitted (a chain of 80 states is 12 000
// units tall), and drawing only what is in view opens 100 states in two thirds of the time
// (bench/render.mjs)
const LARGE_CANVAS = 80;
/** how much of a large container shows when it opens (flow units from its top) */
const TOP_OF_LARGE = 700;

const LEVEL_COLOR: Record<string, string> = { off: '#7b8594', low: '#2e7d32', high: '#e08a00', full: '#c62828' };

export interface CanvasProps {
  document: BehaviorDocument;
  path: ContainerPath;
  resolver: Resolver;
  diagnostics?: Diagnostic[];
  selection: string[];
  mode: 'edit' | 'run';
  overlay?: Record<string, StateOverlay>;
  lockedPaths?: string[];
  fitRequest?: number;
  /** the fit asked for shows all of a large container (else its top, readable) */
  fitAll?: boolean;
  focusNode?: string;
  /** a node to bring into view (without zooming) when it is outside: a state just added */
  reveal?: { id: string; stamp: number };
  onSelect?: (ids: string[]) => void;
  onConnect?: (c: { source: string; sourceHandle: string | null; target: string }) => void;
  onMove?: (positions: Record<string, Position>) => void;
  /** nodes and edges removed together (the Delete key): one edit */
  onDelete?: (nodeIds: string[], edgeIds: string[]) => void;
  onReconnect?: (edgeId: string, c: { source: string; sourceHandle: string | null; target: string }) => void;
  onOpen?: (name: string) => void;
  onDrop?: (payload: string, position: Position) => void;
  /** a library state dropped onto an outcome's port: it takes the outcome over */
  onDropOnOutcome?: (payload: string, state: string, outcome: string, position: Position) => void;
  onPort?: (path: string, outcome: string) => void;
  onNoteText?: (index: number, text: string) => void;
  /** tells the parent how to run an automatic layout of what is shown (with measured sizes) */
  layoutRef?: React.MutableRefObject<(() => Promise<Record<string, Position>>) | undefined>;
  /** reported once the graph is drawn (again once elkjs's layout replaced the quick one): for the benchmark */
  onRendered?: (info: { nodes: number; layoutMs: number; refined: boolean }) => void;
}

export function Canvas(props: CanvasProps) {
  const { document: doc, resolver, diagnostics, selection, mode } = props;
  const key = props.path.join('/');
  // by content: a parent may pass an equal path that is new with each of its renders
  const path = useMemo(() => props.path, [key]); // eslint-disable-line react-hooks/exhaustive-deps
  const flow = useReactFlow();
  // The handlers of the parent change identity with each of its renders; ReactFlow gets stable ones.
  const handlers = useRef(props);
  handlers.current = props;
  const graph = useMemo(() => buildGraph(doc, path, resolver, diagnostics), [doc, path, resolver, diagnostics]);
  // a large container draws only what is in view, without the minimap
  const large = graph.nodes.length > LARGE_CANVAS;
  // where the document places the container's states and outcomes, by node id
  const explicit = useMemo(() => explicitPositions(doc, path), [doc, path]);
  // positions computed for elements the document does not place (display only); `refined` once
  // they are elkjs's (a container opened first shows the quick layout, model/layout.ts)
  const [auto, setAuto] = useState<{ key: string; positions: Record<string, Position>; refined: boolean } | undefined>();
  const layoutMs = useRef(0);
  // Only states without a position call for a layout; a container outcome without one simply goes
  // below the states. It runs when a container opens, and again when a state has neither kind of
  // position (one renamed); the states stay where they are drawn meanwhile.
  const statesMissing = useMemo(() => graph.nodes.some((n) => n.type === 'state' && !explicit.has(n.id)), [graph, explicit]);
  // the positions computed are the document's and the container's: another behavior opened, with
  // states of the same names, is laid out itself
  const laidOutKey = `${doc.name}\n${key}`;
  const current = auto?.key === laidOutKey ? auto.positions : undefined;
  const unplaced = useMemo(
    () => statesMissing && graph.nodes.some((n) => n.type === 'state' && !explicit.has(n.id) && !current?.[n.id]),
    [statesMissing, graph, explicit, current],
  );
  const needsLayout = statesMissing && (!current || unplaced);
  const refined = !statesMissing || (!!current && auto!.refined);
  const laying = useRef<unknown>(undefined);
  // the layout last started: one still to come for an earlier one is dropped
  const stage = useRef<object>(undefined);

  useEffect(() => {
    if (!needsLayout || laying.current === graph) return;
    laying.current = graph;
    const mine = {};
    stage.current = mine;
    const t0 = performance.now();
    const adopt = (r: LayoutResult, done: boolean) => {
      if (stage.current !== mine) return;
      layoutMs.current = performance.now() - t0;
      setAuto({ key: laidOutKey, positions: r.positions, refined: done });
    };
    if (!current) {
      // A container opened: drawn at once, with elkjs's layout when that is known (or the container
      // is large), else with the quick one until elkjs's comes. Edits, selections and the checker's
      // results meanwhile do not stop it; a rename, which starts a layout of its own, does.
      const staged = stagedLayout(graph.nodes, graph.edges);
      adopt(staged.now, !staged.refined);
      void staged.refined?.then((r) => adopt(r, true));
    } else void layoutGraph(graph.nodes, graph.edges).then((r) => adopt(r, true));
  }, [needsLayout, laidOutKey, graph]); // eslint-disable-line react-hooks/exhaustive-deps -- `current` is read as the layout starts

  const bottomRow = useMemo(() => {
    let maxY = 0;
    let minX = Infinity;
    for (const n of graph.nodes) {
      if (n.type !== 'state') continue;
      const p = explicit.get(n.id) ?? current?.[n.id] ?? [n.position.x, n.position.y];
      maxY = Math.max(maxY, p[1]);
      minX = Math.min(minX, p[0]);
    }
    const row: Record<string, { x: number; y: number }> = {};
    graph.nodes.filter((n) => n.type === 'outcome').forEach((n, i) => (row[n.id] = { x: (Number.isFinite(minX) ? minX : 40) + i * 170, y: maxY + 150 }));
    return row;
  }, [graph, explicit, current]);

  const placed = useCallback(
    (n: CanvasNode): { x: number; y: number } => {
      const a = statesMissing || n.type !== 'outcome' ? current?.[n.id] : undefined;
      const p = n.type === 'state' || n.type === 'outcome' ? explicit.get(n.id) : n.type === 'note' ? [n.position.x, n.position.y] : undefined;
      if (p) return { x: p[0], y: p[1] };
      if (a) return { x: a[0], y: a[1] };
      if (n.type === 'outcome') return bottomRow[n.id] ?? n.position;
      return n.position;
    },
    [current, explicit, statesMissing, bottomRow],
  );

  const [nodes, setNodes] = useState<Node[]>([]);
  // by content: a parent may pass an equal array that is new with each of its renders
  const selectionKey = selection.join('\n');
  useEffect(() => {
    // Nothing is drawn before the container's first layout is there: hundreds of states drawn in a
    // heap, measured, then moved, would cost more than the layout.
    if (needsLayout && !current) {
      setNodes([]);
      return;
    }
    const sel = new Set(selectionKey ? selectionKey.split('\n') : []);
    const initialTarget = graph.edges.find((e) => e.source === INITIAL_ID)?.target;
    setNodes((previous) => {
      const before = new Map(previous.map((n) => [n.id, n]));
      return graph.nodes.map((n) => {
        let position = placed(n);
        if (n.type === 'initial') {
          // the marker sits above the initial state, wherever that is
          const tn = initialTarget ? graph.nodes.find((m) => m.id === initialTarget) : undefined;
          if (tn) {
            const p = placed(tn);
            position = { x: p.x + 12, y: p.y - 56 };
          }
        }
        const next = {
          id: n.id,
          type: n.type,
          position,
          data: n.data,
          selected: sel.has(n.id),
          draggable: mode === 'edit' && n.type !== 'initial',
          deletable: mode === 'edit' && n.type !== 'initial' && n.type !== 'outcome',
          connectable: mode === 'edit',
        } as Node;
        const old = before.get(n.id);
        if (old || !large) return reuse(old, next);
        // Not drawn yet: React Flow draws it only once it is in view, and until then takes the
        // estimate (half a pixel off: measured sizes are whole, so the first measurement always
        // replaces it, handles and all).
        const g = estimatedGeometry(n);
        return { ...next, measured: { width: g.width + 0.5, height: g.height + 0.5 }, handles: g.handles as NodeHandle[] };
      });
    });
  }, [graph, placed, selectionKey, mode, needsLayout, current, large]);

  // edges kept between edits when unchanged, as the nodes are
  const drawnEdges = useRef(new Map<string, Edge>());
  const edges: Edge[] = useMemo(() => {
    const before = drawnEdges.current;
    const next = graph.edges.map((e): Edge => {
      const color = e.data.kind === 'initial' ? '#1d2330' : e.data.autonomy ? LEVEL_COLOR[e.data.autonomy] : '#5d6778';
      const sourcePath = e.source.startsWith('s:') ? pathJoin(path, e.source.slice(2)) : '';
      const runOverlay = props.overlay?.[sourcePath];
      const requested = runOverlay?.request === e.data.outcome && e.data.kind === 'transition';
      const edge = {
        id: e.id,
        source: e.source,
        sourceHandle: e.sourceHandle ?? null,
        target: e.target,
        targetHandle: e.targetHandle ?? null,
        data: e.data,
        type: 'default',
        animated: requested,
        deletable: mode === 'edit',
        reconnectable: mode === 'edit' && e.data.kind !== 'condition',
        label: e.data.kind === 'condition' ? `#${(e.data.condition ?? 0) + 1}` : undefined,
        style: { stroke: requested ? '#e08a00' : color, strokeWidth: requested ? 4 : e.data.autonomy ? 2.5 : 1.6, strokeDasharray: e.data.kind === 'condition' ? '6 4' : undefined },
        markerEnd: { type: MarkerType.ArrowClosed, color: requested ? '#e08a00' : color },
      } satisfies Edge;
      const old = before.get(edge.id);
      return old && sameData(old, edge) ? old : edge;
    });
    drawnEdges.current = new Map(next.map((e) => [e.id, e]));
    return next;
  }, [graph, mode, props.overlay, path]);

  // Fit the view when asked, when another container opens, and once the first layout is there. A
  // large container shows its top, readable, rather than all of it in specks, unless all is asked for.
  const fitted = useRef('');
  useEffect(() => {
    // fitted again once elkjs's layout replaces the quick one
    const stamp = `${key}#${props.fitRequest ?? 0}#${needsLayout ? 'wait' : refined ? 'refined' : 'quick'}`;
    if (needsLayout || fitted.current === stamp || nodes.length === 0) return;
    fitted.current = stamp;
    const focus = props.focusNode ? 's:' + props.focusNode : undefined;
    requestAnimationFrame(() => {
      if (focus && nodes.some((n) => n.id === focus)) void flow.fitView({ nodes: [{ id: focus }], maxZoom: 1.2, duration: 200 });
      else if (large && !props.fitAll) {
        const top = Math.min(...nodes.map((n) => n.position.y));
        void flow.fitView({ nodes: nodes.filter((n) => n.position.y < top + TOP_OF_LARGE), padding: 0.15, maxZoom: 1.2 });
      } else void flow.fitView({ padding: 0.15, maxZoom: 1.2 });
      props.onRendered?.({ nodes: nodes.length, layoutMs: layoutMs.current, refined });
    });
  }, [key, props.fitRequest, props.fitAll, needsLayout, refined, nodes, flow, props.focusNode, props.onRendered, large]);

  // Bring a node into view when it is outside (a state just added below the others)
  const revealed = useRef(0);
  useEffect(() => {
    const r = props.reveal;
    if (!r || revealed.current === r.stamp) return;
    const n = flow.getNode(r.id);
    if (!n) return;
    revealed.current = r.stamp;
    const canvas = document.querySelector(`[data-testid="${mode === 'edit' ? 'editor-canvas' : 'runtime-canvas'}"]`);
    const box = canvas?.getBoundingClientRect();
    if (!box) return;
    const w = n.measured?.width ?? 180;
    const h = n.measured?.height ?? 80;
    const tl = flow.flowToScreenPosition({ x: n.position.x, y: n.position.y });
    const br = flow.flowToScreenPosition({ x: n.position.x + w, y: n.position.y + h });
    const inside = tl.x >= box.left && tl.y >= box.top && br.x <= box.right && br.y <= box.bottom;
    // under the minimap it cannot be clicked: that counts as out of view too
    const mini = canvas!.querySelector('.react-flow__minimap')?.getBoundingClientRect();
    const covered = !!mini && tl.x < mini.right && br.x > mini.left && tl.y < mini.bottom && br.y > mini.top;
    if (!inside || covered) void flow.setCenter(n.position.x + w / 2, n.position.y + h / 2, { zoom: flow.getZoom(), duration: 150 });
  }, [props.reveal, nodes, flow, mode]);

  // Runtime: follow the focus when it changes
  useEffect(() => {
    if (mode !== 'run' || !props.focusNode) return;
    const id = 's:' + props.focusNode;
    if (!nodes.some((n) => n.id === id)) return;
    void flow.fitView({ nodes: [{ id }], maxZoom: 1.1, minZoom: 0.4, duration: 250, padding: 1.2 });
  }, [mode, props.focusNode, nodes.length > 0, flow]); // eslint-disable-line react-hooks/exhaustive-deps

  if (props.layoutRef) {
    props.layoutRef.current = async () => {
      const sizes: Record<string, { width: number; height: number }> = {};
      for (const n of flow.getNodes()) if (n.measured?.width && n.measured?.height) sizes[n.id] = { width: n.measured.width, height: n.measured.height };
      const r = await layoutGraph(graph.nodes, graph.edges, { sizes });
      return r.positions;
    };
  }

  // Selection: React Flow reports a user's clicks as 'select' changes; a selection the parent sets
  // (a new state, a diagnostic clicked) comes back in through the nodes' `selected` flags. Only the
  // former is reported up, so the two never chase each other.
  const onNodesChange = useCallback((changes: NodeChange[]) => {
    setNodes((ns) => {
      let next = applyNodeChanges(changes, ns);
      // measured now: React Flow keeps the handles it found, not the estimated ones
      const measured = new Set(changes.flatMap((c) => (c.type === 'dimensions' ? [c.id] : [])));
      if (measured.size) next = next.map((n) => (n.handles && measured.has(n.id) ? { ...n, handles: undefined } : n));
      if (changes.some((c) => c.type === 'select')) {
        const ids = next.filter((n) => n.selected && n.id !== INITIAL_ID).map((n) => n.id);
        queueMicrotask(() => handlers.current.onSelect?.(ids));
      }
      return next;
    });
  }, []);

  const onDragStop = useCallback(
    (_: unknown, __: Node, dragged: Node[]) => {
      const positions: Record<string, Position> = {};
      for (const n of dragged) if (n.id !== INITIAL_ID) positions[n.id] = [n.position.x, n.position.y];
      handlers.current.onMove?.(positions);
    },
    [],
  );

  const isValidConnection = useCallback(
    (c: Connection | Edge) => {
      if (c.source === c.target && c.source === INITIAL_ID) return false;
      if (c.target === INITIAL_ID || c.target.startsWith('n:')) return false;
      if (c.source === INITIAL_ID) return c.target.startsWith('s:');
      return c.target.startsWith('s:') || c.target.startsWith('o:');
    },
    [],
  );

  const onConnect = useCallback((c: Connection) => handlers.current.onConnect?.({ source: c.source, sourceHandle: c.sourceHandle ?? null, target: c.target }), []);
  const onReconnect = useCallback(
    (old: Edge, c: Connection) => handlers.current.onReconnect?.(old.id, { source: c.source, sourceHandle: c.sourceHandle ?? null, target: c.target }),
    [],
  );
  const onDelete = useCallback(({ nodes: ns, edges: es }: { nodes: Node[]; edges: Edge[] }) => handlers.current.onDelete?.(ns.map((n) => n.id), es.map((e) => e.id)), []);
  const onNodeDoubleClick = useCallback((_: unknown, n: Node) => {
    if (n.type === 'state' && (n.data as { kind: string }).kind === 'container') handlers.current.onOpen?.((n.data as { name: string }).name);
  }, []);

  const context: CanvasContextValue = useMemo(
    () => ({ mode, overlay: props.overlay ?? {}, onPort: props.onPort, onNoteText: props.onNoteText, lockedPaths: props.lockedPaths }),
    [mode, props.overlay, props.onPort, props.onNoteText, props.lockedPaths],
  );

  return (
    <CanvasContext.Provider value={context}>
      <div
        style={{ width: '100%', height: '100%' }}
        data-testid={mode === 'edit' ? 'editor-canvas' : 'runtime-canvas'}
        data-container={'/' + path.join('/')}
        data-laid-out={needsLayout ? 'no' : refined ? 'yes' : 'quick'}
        onDragOver={(e) => {
          if (mode === 'edit' && e.dataTransfer.types.includes('application/x-tandem-state')) e.preventDefault();
        }}
        onDrop={(e) => {
          const payload = e.dataTransfer.getData('application/x-tandem-state');
          if (!payload || mode !== 'edit') return;
          e.preventDefault();
          const p = flow.screenToFlowPosition({ x: e.clientX, y: e.clientY });
          const port = (e.target as HTMLElement).closest?.('[data-port-outcome]') as HTMLElement | null;
          if (port && props.onDropOnOutcome) props.onDropOnOutcome(payload, port.dataset.portState!, port.dataset.portOutcome!, [p.x - 80, p.y + 60]);
          else props.onDrop?.(payload, [p.x, p.y]);
        }}
      >
        <ReactFlow
          nodes={nodes}
          edges={edges}
          nodeTypes={nodeTypes}
          onNodesChange={onNodesChange}
          onNodeDragStop={onDragStop}
          onConnect={onConnect}
          onReconnect={onReconnect}
          onDelete={onDelete}
          onNodeDoubleClick={onNodeDoubleClick}
          isValidConnection={isValidConnection}
          nodesDraggable={mode === 'edit'}
          nodesConnectable={mode === 'edit'}
          edgesReconnectable={mode === 'edit'}
          deleteKeyCode={mode === 'edit' ? DELETE_KEYS : null}
          multiSelectionKeyCode={MULTI_SELECT_KEYS}
          connectionRadius={30}
          minZoom={0.05}
          maxZoom={2.5}
          onlyRenderVisibleElements={large}
        >
          <Background gap={20} />
          <Controls showInteractive={false} />
          {!large && <MiniMap pannable zoomable />}
        </ReactFlow>
      </div>
    </CanvasContext.Provider>
  );
}

function pathJoin(path: ContainerPath, name: string) {
  return '/' + [...path, name].join('/');
}

/** The positions the document gives the container's states ("s:NAME") and outcomes ("o:NAME"). */
function explicitPositions(doc: BehaviorDocument, path: ContainerPath): Map<string, Position> {
  const positions = new Map<string, Position>();
  if (!hasContainer(doc, path)) return positions;
  const { states, body } = container(doc, path);
  for (const s of states) if (s.position) positions.set('s:' + s.name, s.position);
  for (const [o, p] of Object.entries(body.layout?.outcomes ?? {})) positions.set('o:' + o, p);
  return positions;
}

/**
 * The node drawn before when nothing about it changed, else the new one with the old one's data
 * when that is equal and with its measured size: React Flow then neither draws nor measures again
 * the hundreds of nodes an edit or a click does not touch.
 */
function reuse(old: Node | undefined, next: Node): Node {
  if (!old || old.type !== next.type) return next;
  const data = old.data === next.data || sameData(old.data, next.data) ? old.data : next.data;
  if (
    data === old.data &&
    old.position.x === next.position.x &&
    old.position.y === next.position.y &&
    !!old.selected === !!next.selected &&
    old.draggable === next.draggable &&
    old.deletable === next.deletable &&
    old.connectable === next.connectable
  )
    return old;
  return data === old.data ? { ...next, data, measured: old.measured } : next;
}

/** Equal plain data (what buildGraph makes: strings, numbers, booleans, arrays, objects). */
function sameData(a: unknown, b: unknown): boolean {
  if (a === b) return true;
  if (typeof a !== 'object' || typeof b !== 'object' || a === null || b === null || Array.isArray(a) !== Array.isArray(b)) return false;
  const ka = Object.keys(a);
  const kb = Object.keys(b);
  if (ka.length !== kb.length) return false;
  return ka.every((k) => sameData((a as Record<string, unknown>)[k], (b as Record<string, unknown>)[k]));
}
