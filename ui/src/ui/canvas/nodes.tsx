// The canvas's node components: a state with its outcome ports (each a handle to drag a transition
// from, with its required autonomy), a container outcome, the initial marker, a note.

import { createContext, memo, useContext, useState } from 'react';
import { Handle, Position, type Node, type NodeProps } from '@xyflow/react';
import type { NoteNodeData, OutcomeNodeData, StateNodeData } from '../../model/graph';

export interface StateOverlay {
  active?: boolean;
  activeInside?: boolean;
  next?: boolean;
  locked?: boolean;
  request?: string;
  held?: string;
}

export interface CanvasContextValue {
  mode: 'edit' | 'run';
  overlay: Record<string, StateOverlay>;
  /** run mode: an outcome port was clicked (confirm the request, or force it) */
  onPort?: (path: string, outcome: string) => void;
  onNoteText?: (index: number, text: string) => void;
  lockedPaths?: string[];
}

export const CanvasContext = createContext<CanvasContextValue>({ mode: 'edit', overlay: {} });

type StateNode = Node<StateNodeData, 'state'>;
type OutcomeNode = Node<OutcomeNodeData, 'outcome'>;
type NoteNode = Node<NoteNodeData, 'note'>;

export const StateNodeView = memo(function StateNodeView({ data, selected }: NodeProps<StateNode>) {
  const ctx = useContext(CanvasContext);
  const o = ctx.overlay[data.path] ?? {};
  const cls = [
    'state-node',
    'kind-' + data.kind,
    data.known ? '' : 'unknown',
    selected ? 'selected' : '',
    o.active ? (o.activeInside ? 'active-container active' : 'active') : '',
    o.next && !o.active ? 'next' : '',
    o.locked ? 'locked' : '',
    o.request ? 'requesting' : '',
  ]
    .filter(Boolean)
    .join(' ');
  const run = ctx.mode === 'run';
  return (
    <div className={cls} data-testid={`state-${data.name}`} data-path={data.path} data-active={o.active ? 'true' : undefined}>
      <Handle type="target" position={Position.Top} id="in" isConnectable={!run} />
      <div className="title">
        <span>
          {data.isInitial && <span title="initial state">▸ </span>}
          {data.name}
        </span>
        <span className="badges">
          {(o.locked || ctx.lockedPaths?.includes(data.path)) && <span className="marker lock" title="locked: it may not leave">locked</span>}
          {data.errors > 0 && (
            <span className="marker error" data-testid={`marker-error-${data.name}`} title={data.firstProblem}>
              {data.errors}
            </span>
          )}
          {data.warnings > 0 && (
            <span className="marker warning" title={data.firstProblem}>
              {data.warnings}
            </span>
          )}
        </span>
      </div>
      <div className="type">
        {data.kind === 'behavior' ? '▣ ' : data.kind === 'container' ? '▣ ' : ''}
        {data.type}
        {!data.known && ' (unknown)'}
      </div>
      <div className="ports">
        {data.outcomes.map((p) => {
          const pcls = [
            'port',
            'lvl-' + (p.autonomy ?? 'none'),
            p.unconnected && !run ? 'unconnected' : '',
            run && o.active ? 'clickable' : '',
            o.request === p.name ? 'requested' : '',
            o.held === p.name ? 'held' : '',
          ]
            .filter(Boolean)
            .join(' ');
          return (
            <div
              key={p.name}
              className={pcls}
              data-testid={`port-${data.name}-${p.name}`}
              data-port-state={data.name}
              data-port-outcome={p.name}
              title={`${p.name}${p.autonomy ? ` — needs autonomy above ${p.autonomy}` : ' — taken alone'}${p.target ? ` → ${p.target}` : ''}`}
              onClick={run && o.active && ctx.onPort ? () => ctx.onPort!(data.path, p.name) : undefined}
            >
              <span className="lvl" />
              {p.name}
              <Handle type="source" position={Position.Bottom} id={p.name} isConnectable={!run} />
            </div>
          );
        })}
      </div>
    </div>
  );
});

const FAILURE = /fail|error|abort/i;

export const OutcomeNodeView = memo(function OutcomeNodeView({ data }: NodeProps<OutcomeNode>) {
  const ctx = useContext(CanvasContext);
  return (
    <div className={`outcome-node ${FAILURE.test(data.name) ? 'failure' : ''}`} data-testid={`outcome-${data.name}`}>
      <Handle type="target" position={Position.Top} id="in" isConnectable={ctx.mode === 'edit'} />
      {data.name}
    </div>
  );
});

export const InitialNodeView = memo(function InitialNodeView() {
  const ctx = useContext(CanvasContext);
  return (
    <div className="initial-node" data-testid="initial-marker" title="Drag from here to the state that starts">
      <Handle type="source" position={Position.Bottom} isConnectable={ctx.mode === 'edit'} />
    </div>
  );
});

export const NoteNodeView = memo(function NoteNodeView({ data }: NodeProps<NoteNode>) {
  const ctx = useContext(CanvasContext);
  const [editing, setEditing] = useState(false);
  const [text, setText] = useState(data.text);
  if (editing && ctx.mode === 'edit') {
    return (
      <div className="note-node nodrag" data-testid={`note-${data.index}`}>
        <textarea
          autoFocus
          value={text}
          onChange={(e) => setText(e.target.value)}
          onBlur={() => {
            setEditing(false);
            if (text !== data.text) ctx.onNoteText?.(data.index, text);
          }}
        />
      </div>
    );
  }
  return (
    <div
      className="note-node"
      data-testid={`note-${data.index}`}
      style={data.size ? { width: data.size[0], minHeight: data.size[1] } : undefined}
      onDoubleClick={() => {
        setText(data.text);
        setEditing(true);
      }}
      title="Double-click to edit"
    >
      {data.text || <i>(empty note)</i>}
    </div>
  );
});

export const nodeTypes = { state: StateNodeView, outcome: OutcomeNodeView, initial: InitialNodeView, note: NoteNodeView };
