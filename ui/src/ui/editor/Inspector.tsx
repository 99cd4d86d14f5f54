// The properties of what is selected on the canvas: a state (name, where each outcome leads and the
// autonomy it requires, typed parameters with behavior-parameter references, key remapping, rate),
// a nested container (its outcomes, keys, default userdata, initial state, concurrency conditions),
// or a note; with nothing selected, the open container itself.

import { useState } from 'react';
import * as d from '../../model/document';
import { compatibleParameters, interfaceOf, parametersOf } from '../../model/interface';
import { AUTONOMY_LEVELS, type AutonomyLevel, type Condition, type StateEntry } from '../../model/types';
import type { Session } from '../../app/session';
import { useStore } from '../../app/store';
import { CommitInput, UserdataEditor, ValueEditor } from '../fields';

export function Inspector({ session, readOnlyPaths }: { session: Session; readOnlyPaths: string[] }) {
  const e = useStore(session.editor);
  useStore(session.state);
  const doc = e.history.present;
  const path = e.path;
  if (!d.hasContainer(doc, path)) return <div className="panel right inspector" />;
  const view = d.container(doc, path);
  const stateIds = e.selection.filter((id) => id.startsWith('s:'));
  const notes = e.selection.filter((id) => id.startsWith('n:'));
  let body;
  if (e.selection.length === 1 && stateIds.length === 1) {
    const entry = view.states.find((s) => s.name === stateIds[0].slice(2));
    body = entry ? <StateInspector session={session} entry={entry} locked={readOnlyPaths.includes(d.pathOf(path, entry.name))} /> : null;
  } else if (e.selection.length === 1 && notes.length === 1) {
    const index = Number(notes[0].slice(2));
    const note = view.body.layout?.notes?.[index];
    body = note ? (
      <div>
        <h2>Note</h2>
        <CommitInput multiline value={note.text} testId="note-text" onCommit={(t) => session.edit((x) => d.setNote(x, path, index, { text: t }))} />
        <div className="buttons" style={{ marginTop: 8 }}>
          <button onClick={() => session.edit((x) => d.deleteNotes(x, path, [index]))}>Delete note</button>
        </div>
      </div>
    ) : null;
  } else if (e.selection.length > 1) {
    body = (
      <div>
        <h2>{e.selection.length} selected</h2>
        <p className="hint">Ctrl+C copies the states, Delete removes them, drag moves them together.</p>
        <button
          onClick={() => {
            session.edit((x) => d.deleteNotes(d.deleteStates(x, path, stateIds.map((s) => s.slice(2))), path, notes.map((n) => Number(n.slice(2)))));
            session.select([]);
          }}
        >
          Delete all
        </button>
      </div>
    );
  } else {
    body = <ContainerInspector session={session} path={path} />;
  }
  return (
    <div className="panel right inspector" data-testid="inspector">
      {body}
    </div>
  );
}

function keysOfContainer(session: Session, path: d.ContainerPath): string[] {
  const doc = session.document;
  const v = d.container(doc, path);
  const out = new Set<string>([...v.inputKeys, ...v.outputKeys, ...Object.keys(v.userdata)]);
  const r = session.resolver();
  for (const s of v.states) {
    const i = interfaceOf(s, r);
    for (const k of [...i.inputKeys, ...i.outputKeys]) out.add(s.remapping?.[k] ?? k);
  }
  return [...out].sort();
}

function StateInspector({ session, entry, locked }: { session: Session; entry: StateEntry; locked: boolean }) {
  const e = useStore(session.editor);
  const doc = e.history.present;
  const path = e.path;
  const v = d.container(doc, path);
  const r = session.resolver();
  const iface = interfaceOf(entry, r);
  const params = parametersOf(entry, r);
  const concurrency = v.kind === 'concurrency';
  const targets = [...v.states.map((s) => s.name), ...v.outcomes];
  const keys = keysOfContainer(session, path);
  const edit = (f: (x: typeof doc) => typeof doc, group?: string) => session.edit(f, group);
  const name = entry.name;
  const extraParams = Object.keys(entry.parameters ?? {}).filter((p) => !params.some((s) => s.name === p));
  const behaviors = session.state.get().library.filter((b) => b.ok && b.name && b.name !== doc.name);
  return (
    <div>
      <h2>
        State <code>{d.pathOf(path, name)}</code>
      </h2>
      {locked && <div className="verdict wait">Locked on the robot: its name and implementation must stay for the switch.</div>}
      <div className="field">
        <label>Name</label>
        <CommitInput
          testId="state-name"
          value={name}
          disabled={locked}
          validate={(t) => (d.isIdentifier(t) ? undefined : 'letters, digits and _, not starting with a digit')}
          onCommit={(t) => {
            if (!edit((x) => d.renameState(x, path, name, t))) return false;
            session.select(['s:' + t]);
          }}
        />
      </div>
      <div className="field">
        {entry.container && (
          <>
            <label>Container</label>
            <div>
              {entry.container.replace('_', ' ')}{' '}
              <button data-testid="open-container" onClick={() => session.openContainer([...path, name])}>
                Open ▸
              </button>
            </div>
          </>
        )}
        {entry.implementation !== undefined && (
          <>
            <label>Implementation</label>
            <div>
              <b>{entry.implementation}</b> {!iface.known && <span className="err">not in the state library</span>}
            </div>
            {iface.implementation && <div className="hint">{iface.implementation.description}</div>}
          </>
        )}
        {entry.behavior !== undefined && (
          <>
            <label>Embedded behavior</label>
            <select data-testid="embedded-behavior" value={entry.behavior} disabled={locked} onChange={(ev) => edit((x) => d.setEmbeddedBehavior(x, path, name, ev.target.value))}>
              {!behaviors.some((b) => b.name === entry.behavior) && <option value={entry.behavior}>{entry.behavior} (not in the library)</option>}
              {behaviors.map((b) => (
                <option key={b.file} value={b.name}>
                  {b.name}
                </option>
              ))}
            </select>
          </>
        )}
      </div>
      {!concurrency && v.body.initial !== name && (
        <button data-testid="make-initial" onClick={() => edit((x) => d.setInitial(x, path, name))}>
          Make initial state
        </button>
      )}
      {!concurrency && v.body.initial === name && <div className="hint">▸ The initial state of this container.</div>}

      <h3>Outcomes</h3>
      <div className="row hint">
        <span>outcome</span>
        <span>{concurrency ? 'used by conditions' : 'leads to'}</span>
        <span>autonomy</span>
      </div>
      {iface.outcomes.map((o) => (
        <div className="row" key={o}>
          <code>{o}</code>
          {concurrency ? (
            <span className="hint">{(v.body.conditions ?? []).filter((c) => c.when[name] === o).map((c) => c.outcome).join(', ') || 'none'}</span>
          ) : (
            <select data-testid={`target-${o}`} value={entry.transitions?.[o] ?? ''} onChange={(ev) => edit((x) => d.setTransition(x, path, name, o, ev.target.value || undefined))} className={entry.transitions?.[o] ? '' : 'invalid'}>
              <option value="">(unconnected)</option>
              <optgroup label="states">
                {targets
                  .filter((t) => v.states.some((s) => s.name === t))
                  .map((t) => (
                    <option key={'s' + t} value={t}>
                      {t}
                      {t === name ? ' (itself)' : ''}
                    </option>
                  ))}
              </optgroup>
              <optgroup label="container outcomes">
                {v.outcomes.map((t) => (
                  <option key={'o' + t} value={t}>
                    ■ {t}
                  </option>
                ))}
              </optgroup>
            </select>
          )}
          <select data-testid={`autonomy-${o}`} value={entry.autonomy?.[o] ?? ''} onChange={(ev) => edit((x) => d.setAutonomy(x, path, name, o, (ev.target.value || undefined) as AutonomyLevel | undefined))} title="The autonomy level above which the robot takes this outcome alone">
            <option value="">none</option>
            {AUTONOMY_LEVELS.map((l) => (
              <option key={l} value={l}>
                {l}
              </option>
            ))}
          </select>
        </div>
      ))}
      {iface.outcomes.length === 0 && <div className="hint">No outcomes known.</div>}

      {params.length + extraParams.length > 0 && <h3>Parameters</h3>}
      {params.map((p) => {
        const value = entry.parameters?.[p.name];
        return (
          <div key={p.name} className={`param ${p.required ? 'required' : ''}`}>
            <div className="head">
              <b>{p.name}</b>
              <span className="hint">
                {p.type}
                {p.required ? ', required' : ''}
              </span>
            </div>
            <ValueEditor
              testId={`param-${p.name}`}
              spec={p}
              value={value}
              references={compatibleParameters(p, doc.parameters ?? [])}
              placeholder={p.required ? 'required' : `default: ${JSON.stringify(p.default)}`}
              onChange={(val) => edit((x) => d.setParameter(x, path, name, p.name, val))}
            />
            {p.doc && <div className="hint">{p.doc}</div>}
          </div>
        );
      })}
      {extraParams.map((p) => (
        <div key={p} className="param">
          <div className="head">
            <b>{p}</b>
            <span className="err">not a parameter of this state</span>
            <button onClick={() => edit((x) => d.setParameter(x, path, name, p, undefined))}>Remove</button>
          </div>
        </div>
      ))}

      {(iface.inputKeys.length > 0 || iface.outputKeys.length > 0) && <h3>Userdata keys</h3>}
      <datalist id="container-keys">
        {keys.map((k) => (
          <option key={k} value={k} />
        ))}
      </datalist>
      {[...iface.inputKeys.map((k) => ['reads', k] as const), ...iface.outputKeys.map((k) => ['writes', k] as const)].map(([how, k]) => (
        <div className="row2" key={how + k}>
          <span>
            <span className="hint">{how}</span> <code>{k}</code> →
          </span>
          <CommitInput testId={`remap-${k}`} list="container-keys" value={entry.remapping?.[k] ?? k} validate={(t) => (t === '' || d.isIdentifier(t) ? undefined : 'an identifier')} onCommit={(t) => edit((x) => d.setRemapping(x, path, name, k, t))} />
        </div>
      ))}

      {entry.implementation !== undefined && (
        <div className="field" style={{ marginTop: 10 }}>
          <label>Tick rate (Hz; 10 when empty)</label>
          <CommitInput
            value={entry.rate === undefined ? '' : String(entry.rate)}
            validate={(t) => (t === '' || (Number(t) > 0 && Number.isFinite(Number(t))) ? undefined : 'a positive number')}
            onCommit={(t) => edit((x) => d.setRate(x, path, name, t === '' ? undefined : Number(t)))}
          />
        </div>
      )}

      {entry.container && <ContainerInterface session={session} path={[...path, name]} />}

      <div className="buttons" style={{ marginTop: 14, display: 'flex', gap: 6 }}>
        <button
          data-testid="delete-state"
          disabled={locked}
          onClick={() => {
            edit((x) => d.deleteStates(x, path, [name]));
            session.select([]);
          }}
        >
          Delete state
        </button>
      </div>
    </div>
  );
}

/** Outcomes (each renamed in place), keys and default userdata of a container. */
function ContainerInterface({ session, path }: { session: Session; path: d.ContainerPath }) {
  const e = useStore(session.editor);
  const v = d.container(e.history.present, path);
  const [added, setAdded] = useState('');
  return (
    <div>
      <h3>Container outcomes</h3>
      {v.outcomes.map((o, i) => (
        <div key={o} style={{ display: 'flex', gap: 4, marginBottom: 4 }}>
          <CommitInput
            testId={`container-outcome-${o}`}
            value={o}
            validate={(t) => (d.isIdentifier(t) ? undefined : 'an identifier')}
            onCommit={(t) => session.edit((x) => d.setContainerOutcomes(x, path, v.outcomes.map((q, j) => (j === i ? t : q)), { [o]: t }))}
          />
          <button title="Remove this outcome" onClick={() => session.edit((x) => d.setContainerOutcomes(x, path, v.outcomes.filter((q) => q !== o)))}>
            ✕
          </button>
        </div>
      ))}
      <div style={{ display: 'flex', gap: 4 }}>
        <input placeholder="new outcome" value={added} onChange={(ev) => setAdded(ev.target.value)} data-testid="new-container-outcome" />
        <button
          disabled={!d.isIdentifier(added)}
          onClick={() => {
            if (session.edit((x) => d.setContainerOutcomes(x, path, [...v.outcomes, added]))) setAdded('');
          }}
        >
          Add
        </button>
      </div>
      {!v.isRoot && (
        <>
          <h3>Keys</h3>
          <div className="row2">
            <label>input keys</label>
            <CommitInput value={v.inputKeys.join(', ')} onCommit={(t) => session.edit((x) => d.setContainerKeys(x, path, 'input_keys', splitList(t)))} />
          </div>
          <div className="row2">
            <label>output keys</label>
            <CommitInput value={v.outputKeys.join(', ')} onCommit={(t) => session.edit((x) => d.setContainerKeys(x, path, 'output_keys', splitList(t)))} />
          </div>
          <h3>Default userdata</h3>
          <UserdataEditor value={v.userdata} onCommit={(u) => session.edit((x) => d.setContainerUserdata(x, path, u))} />
        </>
      )}
    </div>
  );
}

function splitList(t: string) {
  return t
    .split(',')
    .map((s) => s.trim())
    .filter(Boolean);
}

/** Nothing selected: the open container: its initial state and, for concurrency, its conditions. */
function ContainerInspector({ session, path }: { session: Session; path: d.ContainerPath }) {
  const e = useStore(session.editor);
  const doc = e.history.present;
  const v = d.container(doc, path);
  return (
    <div>
      <h2>
        {v.isRoot ? 'Behavior root' : 'Container'} <code>{d.pathOf(path)}</code>
      </h2>
      <div className="hint">{v.kind.replace('_', ' ')}, {v.states.length} state{v.states.length === 1 ? '' : 's'}. Select a state to edit it.</div>
      {v.kind !== 'concurrency' && (
        <div className="field" style={{ marginTop: 8 }}>
          <label>Initial state</label>
          <select data-testid="initial-state" value={v.body.initial ?? ''} onChange={(ev) => session.edit((x) => d.setInitial(x, path, ev.target.value || undefined))}>
            <option value="">(none)</option>
            {v.states.map((s) => (
              <option key={s.name} value={s.name}>
                {s.name}
              </option>
            ))}
          </select>
        </div>
      )}
      {v.kind === 'concurrency' && <ConditionsEditor session={session} path={path} />}
      {v.isRoot ? <p className="hint">The behavior's outcomes, keys and default userdata are on the Dashboard.</p> : <ContainerInterface session={session} path={path} />}
    </div>
  );
}

export function ConditionsEditor({ session, path }: { session: Session; path: d.ContainerPath }) {
  const e = useStore(session.editor);
  const doc = e.history.present;
  const v = d.container(doc, path);
  const r = session.resolver();
  const conditions = v.body.conditions ?? [];
  const set = (next: Condition[]) => session.edit((x) => d.setConditions(x, path, next));
  const outcomesOf = (child: string) => {
    const s = v.states.find((x) => x.name === child);
    return s ? interfaceOf(s, r).outcomes : [];
  };
  return (
    <div data-testid="conditions">
      <h3>Conditions (the first that holds wins)</h3>
      {conditions.map((c, i) => (
        <div className="cond" key={i}>
          <div style={{ display: 'flex', gap: 4, alignItems: 'center' }}>
            <b>#{i + 1}</b> outcome
            <select value={c.outcome} onChange={(ev) => set(conditions.map((x, j) => (j === i ? { ...x, outcome: ev.target.value } : x)))}>
              {!v.outcomes.includes(c.outcome) && <option value={c.outcome}>{c.outcome} (unknown)</option>}
              {v.outcomes.map((o) => (
                <option key={o}>{o}</option>
              ))}
            </select>
            <span style={{ flex: 1 }} />
            <button title="Earlier" disabled={i === 0} onClick={() => session.edit((x) => d.moveCondition(x, path, i, -1))}>
              ↑
            </button>
            <button title="Later" disabled={i === conditions.length - 1} onClick={() => session.edit((x) => d.moveCondition(x, path, i, 1))}>
              ↓
            </button>
            <button title="Remove" onClick={() => set(conditions.filter((_, j) => j !== i))}>
              ✕
            </button>
          </div>
          <div className="hint">when all of:</div>
          {Object.entries(c.when).map(([child, outcome]) => (
            <div key={child} style={{ display: 'flex', gap: 4, marginTop: 2 }}>
              <code>{child}</code> finished with
              <select
                value={outcome}
                onChange={(ev) => set(conditions.map((x, j) => (j === i ? { ...x, when: { ...x.when, [child]: ev.target.value } } : x)))}
              >
                {outcomesOf(child).map((o) => (
                  <option key={o}>{o}</option>
                ))}
                {!outcomesOf(child).includes(outcome) && <option>{outcome}</option>}
              </select>
              <button
                onClick={() => {
                  const when = { ...c.when };
                  delete when[child];
                  set(conditions.map((x, j) => (j === i ? { ...x, when } : x)));
                }}
              >
                ✕
              </button>
            </div>
          ))}
          <select
            value=""
            onChange={(ev) => {
              const child = ev.target.value;
              if (!child) return;
              set(conditions.map((x, j) => (j === i ? { ...x, when: { ...x.when, [child]: outcomesOf(child)[0] ?? '' } } : x)));
            }}
          >
            <option value="">+ a child…</option>
            {v.states
              .filter((s) => !(s.name in c.when))
              .map((s) => (
                <option key={s.name} value={s.name}>
                  {s.name}
                </option>
              ))}
          </select>
        </div>
      ))}
      <button
        data-testid="add-condition"
        disabled={!v.outcomes.length || !v.states.length}
        onClick={() => {
          const first = v.states[0];
          set([...conditions, { outcome: v.outcomes[0], when: first ? { [first.name]: outcomesOf(first.name)[0] ?? '' } : {} }]);
        }}
      >
        + Condition
      </button>
      <p className="hint">Or drag a child's outcome onto a container outcome on the canvas.</p>
    </div>
  );
}
