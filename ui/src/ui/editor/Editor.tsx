// The state machine editor: the state library (left), the open container on the canvas with its
// breadcrumb and tools (middle), the inspector (right) and the live diagnostics (bottom).

import { useCallback, useEffect, useMemo, useRef } from 'react';
import { ReactFlowProvider, useReactFlow } from '@xyflow/react';
import * as d from '../../model/document';
import { INITIAL_ID } from '../../model/graph';
import type { BehaviorDocument, Position, StateEntry } from '../../model/types';
import type { Session } from '../../app/session';
import { useStore } from '../../app/store';
import { Canvas } from '../canvas/Canvas';
import { Inspector } from './Inspector';
import { LibraryPanel } from './LibraryPanel';
import { canRedo, canUndo } from '../../model/history';
import { interfaceOf, parametersOf } from '../../model/interface';

/** The first place at or to the right of `p` where a new state covers no other. */
function freeSpot(taken: Position[], p: Position): Position {
  let [x, y] = p;
  for (let i = 0; i < 50 && taken.some(([a, b]) => Math.abs(a - x) < 190 && Math.abs(b - y) < 100); i++) x += 200;
  return [x, y];
}

export function Editor({ session }: { session: Session }) {
  return (
    <ReactFlowProvider>
      <EditorBody session={session} />
    </ReactFlowProvider>
  );
}

const NONE: string[] = [];

function typing(target: EventTarget | null) {
  const el = target as HTMLElement | null;
  return !!el && (el.tagName === 'INPUT' || el.tagName === 'TEXTAREA' || el.tagName === 'SELECT' || el.isContentEditable);
}

function EditorBody({ session }: { session: Session }) {
  const e = useStore(session.editor);
  const s = useStore(session.state);
  const rt = useStore(session.runtime);
  const flow = useReactFlow();
  const doc = e.history.present;
  const path = e.path;
  const resolver = useMemo(() => session.resolver(doc), [session, doc, s.states, s.behaviors]); // eslint-disable-line react-hooks/exhaustive-deps
  const layoutRef = useRef<(() => Promise<Record<string, Position>>) | undefined>(undefined);
  const runtimeEdit = e.mode === 'runtime';
  const lockedPaths = runtimeEdit ? rt.locked : NONE;
  const view = d.hasContainer(doc, path) ? d.container(doc, path) : undefined;

  const addAt = useCallback(
    (what: d.NewState, position?: Position) => {
      const current = session.editor.get();
      const selectedState = current.selection.length === 1 && current.selection[0].startsWith('s:') ? current.selection[0].slice(2) : undefined;
      const before = view?.states.find((st) => st.name === selectedState);
      let pos = position;
      if (!pos) {
        // Below the selected state (the next step of a chain), else in the middle of the view;
        // moved right until it covers nothing.
        // Where the canvas draws them: a state without a position in the document (the running
        // version's) is drawn where the automatic layout put it.
        const box = document.querySelector('[data-testid="editor-canvas"]')?.getBoundingClientRect();
        const center = box ? flow.screenToFlowPosition({ x: box.left + box.width / 2, y: box.top + box.height / 3 }) : { x: 100, y: 100 };
        const drawn = flow.getNodes().filter((n) => n.type === 'state' || n.type === 'outcome');
        const at = before && (before.position ?? drawn.find((n) => n.id === 's:' + before.name)?.position);
        const where = (q: Position | { x: number; y: number }): Position => (Array.isArray(q) ? q : [q.x, q.y]);
        pos = at ? [where(at)[0], where(at)[1] + 140] : [Math.round(center.x - 80), Math.round(center.y)];
        pos = freeSpot(drawn.map((n) => [n.position.x, n.position.y]), pos);
      }
      let name = '';
      let connected = '';
      const ok = session.edit((x) => {
        const r = d.addState(x, path, what, pos);
        name = r.name;
        let y = r.doc;
        // The selected state's first unconnected outcome now leads to the new state: a chain of
        // states is built with one click per state (Undo takes it back).
        if (before && view && view.kind !== 'concurrency') {
          const first = interfaceOf(before, session.resolver(y)).outcomes.find((o) => !before.transitions?.[o]);
          if (first) {
            y = d.setTransition(y, path, before.name, first, name);
            connected = `${before.name}.${first} → ${name}`;
          }
        }
        return y;
      });
      if (ok) {
        session.select(['s:' + name]);
        session.revealNode('s:' + name);
        if (connected) session.toast('info', `connected ${connected}`);
      }
    },
    [flow, path, session, view],
  );

  // A library state dropped onto an outcome's port takes that outcome over (document.takeOverOutcome).
  const takeOver = useCallback(
    (what: d.NewState, from: string, outcome: string, position: Position) => {
      const probe: StateEntry =
        what.kind === 'implementation' ? { name: 'new', implementation: what.implementation } : what.kind === 'behavior' ? { name: 'new', behavior: what.behavior } : { name: 'new', container: what.container, outcomes: ['finished'] };
      const r = session.resolver();
      const outcomes = interfaceOf(probe, r).outcomes;
      const parameters = parametersOf(probe, r).map((p) => p.name);
      const taken = freeSpot(flow.getNodes().filter((n) => n.type === 'state' || n.type === 'outcome').map((n) => [n.position.x, n.position.y]), position);
      let name = '';
      if (
        session.edit((x) => {
          const t = d.takeOverOutcome(x, path, from, outcome, what, outcomes, parameters, taken);
          name = t.name;
          return t.doc;
        })
      ) {
        session.select(['s:' + name]);
        session.revealNode('s:' + name);
        session.toast('info', `${name} takes over ${from}.${outcome}`);
      }
    },
    [flow, path, session],
  );

  const copy = useCallback(() => {
    const names = session.editor.get().selection.filter((id) => id.startsWith('s:')).map((id) => id.slice(2));
    if (!names.length) return false;
    session.editor.update({ clipboard: d.copyStates(session.document, path, names) });
    session.toast('info', `copied ${names.length} state${names.length === 1 ? '' : 's'}`);
    return true;
  }, [path, session]);

  const paste = useCallback(() => {
    const clip = session.editor.get().clipboard;
    if (!clip) return;
    let names: string[] = [];
    if (session.edit((x) => {
      const r = d.pasteStates(x, path, clip);
      names = r.names;
      return r.doc;
    })) session.select(names.map((n) => 's:' + n));
  }, [path, session]);

  const removeSelected = useCallback(
    (nodeIds: string[], edgeIds: string[] = []) => {
      const locked = new Set(lockedPaths);
      const states = nodeIds.filter((id) => id.startsWith('s:')).map((id) => id.slice(2)).filter((n) => !locked.has(d.pathOf(path, n)));
      const notes = nodeIds.filter((id) => id.startsWith('n:')).map((id) => Number(id.slice(2)));
      if (states.length < nodeIds.filter((id) => id.startsWith('s:')).length) session.toast('warning', 'a locked state stays: the running behavior needs it');
      session.edit((x) => {
        let y = x;
        for (const id of edgeIds) y = removeEdge(y, path, id);
        y = d.deleteStates(y, path, states);
        return d.deleteNotes(y, path, notes);
      });
      session.select([]);
    },
    [lockedPaths, path, session],
  );

  const autoLayout = useCallback(async () => {
    if (!layoutRef.current) return;
    const positions = await layoutRef.current();
    delete positions[INITIAL_ID];
    session.edit((x) => d.setPositions(x, path, positions));
    session.fitView();
  }, [path, session]);

  useEffect(() => {
    const onKey = (ev: KeyboardEvent) => {
      if (session.state.get().view !== 'editor' || typing(ev.target) || document.querySelector('.overlay')) return;
      const mod = ev.ctrlKey || ev.metaKey;
      const k = ev.key.toLowerCase();
      if (mod && k === 'z' && !ev.shiftKey) session.undo();
      else if (mod && (k === 'y' || (k === 'z' && ev.shiftKey))) session.redo();
      else if (mod && k === 'c') copy();
      else if (mod && k === 'x') {
        if (copy()) removeSelected(session.editor.get().selection);
      } else if (mod && k === 'v') paste();
      else if (mod && k === 'a') {
        session.select((d.hasContainer(session.document, path) ? d.container(session.document, path).states : []).map((st) => 's:' + st.name));
      } else if (!mod && k === 'f') session.fitView();
      else return;
      ev.preventDefault();
    };
    window.addEventListener('keydown', onKey);
    return () => window.removeEventListener('keydown', onKey);
  }, [copy, paste, removeSelected, path, session]);

  const onConnect = useCallback(
    (c: { source: string; sourceHandle: string | null; target: string }) => {
      if (!view) return;
      if (c.source === INITIAL_ID) {
        session.edit((x) => d.setInitial(x, path, c.target.slice(2)));
        return;
      }
      if (!c.sourceHandle || !c.source.startsWith('s:')) return;
      const state = c.source.slice(2);
      const target = c.target.slice(2);
      if (view.kind === 'concurrency') {
        if (!c.target.startsWith('o:')) {
          session.toast('warning', 'in a concurrency container an outcome leads to a container outcome (a condition)');
          return;
        }
        session.edit((x) => d.addCondition(x, path, target, { [state]: c.sourceHandle! }));
        return;
      }
      session.edit((x) => d.setTransition(x, path, state, c.sourceHandle!, target));
    },
    [path, session, view],
  );

  const onReconnect = useCallback(
    (edgeId: string, c: { source: string; sourceHandle: string | null; target: string }) => {
      session.edit((x) => {
        const y = removeEdge(x, path, edgeId);
        if (c.source === INITIAL_ID) return d.setInitial(y, path, c.target.slice(2));
        if (!c.sourceHandle) return y;
        return d.setTransition(y, path, c.source.slice(2), c.sourceHandle, c.target.slice(2));
      });
    },
    [path, session],
  );

  const crumbs = [{ name: doc.name || 'behavior', path: [] as string[] }, ...path.map((n, i) => ({ name: n, path: path.slice(0, i + 1) }))];
  const errors = e.diagnostics.filter((x) => x.severity === 'error');
  const warnings = e.diagnostics.filter((x) => x.severity === 'warning');
  const canEdit = !!s.token;

  return (
    <div className="editor" data-testid="editor" style={{ gridTemplateRows: runtimeEdit ? 'auto auto 1fr auto' : 'auto 1fr auto' }}>
      <LibraryPanel session={session} onAdd={(w) => addAt(w)} disabled={!canEdit || !view} />
      {runtimeEdit ? (
        <div className="banner" data-testid="runtime-edit-banner" style={{ gridColumn: 2, gridRow: 1 }}>
          <b>Runtime modification</b> of the running behavior '{e.runtimeBase?.document.name}'
          {rt.locked.length ? <span> — locked: <code>{rt.locked.join(', ')}</code></span> : <span className="err"> — nothing is locked</span>}
          <span style={{ flex: 1 }} />
          <button className="primary" data-testid="switch-button" disabled={!session.can('supervisor')} onClick={() => void session.prepareSwitch()}>
            Switch to this version…
          </button>
          <button onClick={() => session.leaveRuntimeEdit()}>Back to runtime</button>
        </div>
      ) : null}
      <div className="toolbar" style={{ gridRow: runtimeEdit ? 2 : 1 }}>
        <div className="breadcrumb" data-testid="breadcrumb">
          {crumbs.map((c, i) => (
            <span key={i}>
              {i > 0 && <span> › </span>}
              <button className={i === crumbs.length - 1 ? 'current' : ''} onClick={() => session.openContainer(c.path)} data-testid={`crumb-${i}`}>
                {c.name}
              </button>
            </span>
          ))}
          {view && <span className="hint">&nbsp;({view.kind.replace('_', ' ')})</span>}
        </div>
        <span className="sep" />
        <button onClick={() => session.undo()} disabled={!canUndo(e.history)} title="Undo (Ctrl+Z)" data-testid="undo">
          ↶
        </button>
        <button onClick={() => session.redo()} disabled={!canRedo(e.history)} title="Redo (Ctrl+Shift+Z)" data-testid="redo">
          ↷
        </button>
        <span className="sep" />
        <button onClick={() => copy()} disabled={!e.selection.some((x) => x.startsWith('s:'))} title="Copy (Ctrl+C)" data-testid="copy">
          Copy
        </button>
        <button onClick={() => paste()} disabled={!e.clipboard} title="Paste (Ctrl+V)" data-testid="paste">
          Paste
        </button>
        <button onClick={() => removeSelected(e.selection)} disabled={!e.selection.length} title="Delete (Del)" data-testid="delete">
          Delete
        </button>
        <span className="sep" />
        <button onClick={() => void autoLayout()} title="Lay this container out automatically" data-testid="auto-layout">
          ⊞ Layout
        </button>
        <button
          onClick={() => {
            const box = document.querySelector('[data-testid="editor-canvas"]')?.getBoundingClientRect();
            const p = box ? flow.screenToFlowPosition({ x: box.left + 40, y: box.top + 40 }) : { x: 0, y: 0 };
            session.edit((x) => d.addNote(x, path, 'Note', [p.x, p.y]));
          }}
          data-testid="add-note"
        >
          + Note
        </button>
        <button onClick={() => session.fitView()} title="Zoom to fit (F)" data-testid="fit">
          ⤢ Fit
        </button>
      </div>
      <div className="canvas" style={{ gridRow: runtimeEdit ? 3 : 2 }}>
        {view ? (
          <Canvas
            document={doc}
            path={path}
            resolver={resolver}
            diagnostics={e.diagnostics}
            selection={e.selection}
            mode="edit"
            lockedPaths={lockedPaths}
            fitRequest={e.fitRequest}
            fitAll={e.fitAll}
            focusNode={e.focusNode}
            reveal={e.reveal}
            layoutRef={layoutRef}
            onSelect={(ids) => session.select(ids)}
            onConnect={onConnect}
            onReconnect={onReconnect}
            onMove={(positions) => session.edit((x) => d.setPositions(x, path, positions))}
            onDelete={removeSelected}
            onOpen={(name) => session.openContainer([...path, name])}
            onDrop={(payload, pos) => addAt(JSON.parse(payload) as d.NewState, pos)}
            onDropOnOutcome={(payload, state, outcome, pos) => takeOver(JSON.parse(payload) as d.NewState, state, outcome, pos)}
            onNoteText={(index, text) => session.edit((x) => d.setNote(x, path, index, { text }))}
          />
        ) : (
          <div className="empty">This container is gone.</div>
        )}
      </div>
      <div className="diagnostics" data-testid="diagnostics" style={{ gridRow: runtimeEdit ? 4 : 3 }}>
        <div className="diaghead">
          {e.checkError ? (
            <span className="bad">checker unavailable: {e.checkError}</span>
          ) : e.checked && !e.checking && e.diagnostics.length === 0 ? (
            <span className="ok" data-testid="check-ok">✔ The checker finds no problem.</span>
          ) : (
            <span>
              <span className={errors.length ? 'bad' : ''} data-testid="error-count">{errors.length} error{errors.length === 1 ? '' : 's'}</span>, {warnings.length} warning{warnings.length === 1 ? '' : 's'}
            </span>
          )}
          {e.checking && <span>checking…</span>}
        </div>
        {e.diagnostics.map((x, i) => (
          <div key={i} className="diag" onClick={() => session.reveal(x.path)} data-testid="diagnostic" data-path={x.path} data-code={x.code}>
            <span className={`sev ${x.severity}`}>{x.severity === 'error' ? '✖' : x.severity === 'warning' ? '▲' : 'ℹ'}</span>
            <span>
              <span className="where">{x.path || 'behavior'}</span> {x.message} <span className="where">[{x.code}]</span>
            </span>
          </div>
        ))}
      </div>
      <Inspector session={session} readOnlyPaths={lockedPaths} />
    </div>
  );
}

/** Removes what an edge of the canvas stands for: a transition, the initial marker, a condition's pair. */
export function removeEdge(x: BehaviorDocument, path: d.ContainerPath, id: string) {
  if (id === 'initial') return d.setInitial(x, path, undefined);
  if (id.startsWith('t:')) {
    const [, state, outcome] = id.split(':');
    return d.setTransition(x, path, state, outcome, undefined);
  }
  if (id.startsWith('c:')) {
    const [, index, child] = id.split(':');
    const conditions = (d.container(x, path).body.conditions ?? [])
      .map((c, i) => {
        if (i !== Number(index)) return c;
        const when = { ...c.when };
        delete when[child];
        return { ...c, when };
      })
      .filter((c) => Object.keys(c.when).length > 0);
    return d.setConditions(x, path, conditions);
  }
  return x;
}
