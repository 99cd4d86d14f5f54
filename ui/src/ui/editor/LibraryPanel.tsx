// The state library: search by name, description, outcome or key; each state's documentation,
// parameters, outcomes and keys. Click "Add" (or drag onto the canvas) to add one; containers and
// embedded behaviors (the behavior library) below.

import { useMemo, useState } from 'react';
import type { NewState } from '../../model/document';
import type { StateImplementation } from '../../model/types';
import type { Session } from '../../app/session';
import { useStore } from '../../app/store';

function matches(s: StateImplementation, q: string) {
  if (!q) return true;
  const hay = [s.name, s.description, ...s.outcomes, ...s.input_keys.map((k) => k.name), ...s.output_keys.map((k) => k.name), ...s.parameters.map((p) => p.name)]
    .join(' ')
    .toLowerCase();
  return q
    .toLowerCase()
    .split(/\s+/)
    .every((w) => hay.includes(w));
}

export function LibraryPanel({ session, onAdd, disabled }: { session: Session; onAdd: (what: NewState) => void; disabled?: boolean }) {
  const s = useStore(session.state);
  const [query, setQuery] = useState('');
  const [open, setOpen] = useState<string | undefined>();
  const states = useMemo(() => (s.states?.states ?? []).filter((x) => matches(x, query)), [s.states, query]);
  const behaviors = s.library.filter((e) => e.ok && e.name && e.name !== session.document.name && (!query || e.name.toLowerCase().includes(query.toLowerCase())));
  const drag = (what: NewState) => (e: React.DragEvent) => {
    e.dataTransfer.setData('application/x-tandem-state', JSON.stringify(what));
    e.dataTransfer.effectAllowed = 'copy';
  };
  return (
    <div className="panel library" data-testid="state-library">
      <h2>State library</h2>
      <input className="search" placeholder="Search states, outcomes, keys…" value={query} onChange={(e) => setQuery(e.target.value)} data-testid="library-search" />
      <div className="containers">
        <button disabled={disabled} draggable onDragStart={drag({ kind: 'container', container: 'state_machine' })} onClick={() => onAdd({ kind: 'container', container: 'state_machine' })} data-testid="add-state-machine">
          + State machine
        </button>
        <button disabled={disabled} draggable onDragStart={drag({ kind: 'container', container: 'concurrency' })} onClick={() => onAdd({ kind: 'container', container: 'concurrency' })} data-testid="add-concurrency">
          + Concurrency
        </button>
        <button disabled={disabled} draggable onDragStart={drag({ kind: 'container', container: 'priority' })} onClick={() => onAdd({ kind: 'container', container: 'priority' })} data-testid="add-priority">
          + Priority
        </button>
      </div>
      {!s.states && <div className="empty">Loading the state library from the station…</div>}
      {states.map((impl) => (
        <div
          key={impl.name}
          className={`item ${open === impl.name ? 'open' : ''}`}
          draggable={!disabled}
          onDragStart={drag({ kind: 'implementation', implementation: impl.name })}
          data-testid={`library-${impl.name}`}
        >
          <div className="name">
            <span style={{ cursor: 'pointer' }} onClick={() => setOpen(open === impl.name ? undefined : impl.name)} title="Show the documentation">
              {open === impl.name ? '▾' : '▸'} {impl.name}
            </span>
            <button disabled={disabled} onClick={() => onAdd({ kind: 'implementation', implementation: impl.name })} data-testid={`add-${impl.name}`} title={`Add a ${impl.name} state to the open container`}>
              Add
            </button>
          </div>
          <div className="doc">{open === impl.name ? impl.description : impl.description.slice(0, 90) + (impl.description.length > 90 ? '…' : '')}</div>
          {open === impl.name && (
            <table>
              <tbody>
                <tr>
                  <td><b>outcomes</b></td>
                  <td>{impl.outcomes.join(', ')}{impl.parameter_dependent ? ' (depend on parameters)' : ''}</td>
                </tr>
                {impl.input_keys.length > 0 && (
                  <tr>
                    <td><b>reads</b></td>
                    <td>{impl.input_keys.map((k) => <div key={k.name}><code>{k.name}</code> {k.doc}</div>)}</td>
                  </tr>
                )}
                {impl.output_keys.length > 0 && (
                  <tr>
                    <td><b>writes</b></td>
                    <td>{impl.output_keys.map((k) => <div key={k.name}><code>{k.name}</code> {k.doc}</div>)}</td>
                  </tr>
                )}
                {impl.parameters.map((p) => (
                  <tr key={p.name}>
                    <td><code>{p.name}</code></td>
                    <td>
                      {p.type}
                      {p.required ? ', required' : `, default ${JSON.stringify(p.default)}`}
                      {p.options ? ` (${p.options.join(', ')})` : ''}
                      {p.min !== undefined || p.max !== undefined ? ` [${p.min ?? ''}…${p.max ?? ''}]` : ''}
                      <div>{p.doc}</div>
                    </td>
                  </tr>
                ))}
                <tr>
                  <td><b>from</b></td>
                  <td>{impl.origin}</td>
                </tr>
              </tbody>
            </table>
          )}
        </div>
      ))}
      <h3>Embedded behaviors</h3>
      {behaviors.length === 0 && <div className="hint">No other behavior in the library{query ? ' matches' : ''}.</div>}
      {behaviors.map((b) => (
        <div key={b.file} className="item" draggable={!disabled} onDragStart={drag({ kind: 'behavior', behavior: b.name! })} data-testid={`library-behavior-${b.file}`}>
          <div className="name">
            <span>▣ {b.name}</span>
            <button disabled={disabled} onClick={() => onAdd({ kind: 'behavior', behavior: b.name! })}>
              Add
            </button>
          </div>
          {b.description && <div className="doc">{b.description}</div>}
        </div>
      ))}
    </div>
  );
}
