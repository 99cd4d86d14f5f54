// The behavior dashboard: overview (name, description, author, date, tags), behavior parameters with
// typed editors, the interface (outcomes, input and output keys) and the default userdata.

import { useState } from 'react';
import * as d from '../model/document';
import { defaultFor } from '../model/params';
import { PARAMETER_TYPES, type BehaviorParameter, type ParameterType } from '../model/types';
import type { Session } from '../app/session';
import { useStore } from '../app/store';
import { CommitInput, NamesInput, UserdataEditor, ValueEditor, splitNames } from './fields';

export function Dashboard({ session }: { session: Session }) {
  const e = useStore(session.editor);
  const doc = e.history.present;
  const params = doc.parameters ?? [];
  const setParams = (next: BehaviorParameter[]) => session.edit((x) => d.setBehaviorParameters(x, next));
  const change = (i: number, patch: Partial<BehaviorParameter>) => {
    const next = params.map((p, j) => {
      if (j !== i) return p;
      const q: BehaviorParameter = { ...p, ...patch };
      for (const k of Object.keys(patch) as (keyof BehaviorParameter)[]) if (patch[k] === undefined) delete q[k];
      return q;
    });
    setParams(next);
  };
  const [newName, setNewName] = useState('');
  const fileDiagnostics = e.diagnostics.filter((x) => !x.path || x.path === '');
  return (
    <div className="dashboard" data-testid="dashboard">
      <div className="card">
        <h2>Overview</h2>
        <div className="grid">
          <label>Name</label>
          <CommitInput testId="behavior-name" value={doc.name} onCommit={(t) => session.edit((x) => d.setMeta(x, { name: t }))} />
          <label>Description</label>
          <CommitInput testId="behavior-description" multiline value={doc.description} onCommit={(t) => session.edit((x) => d.setMeta(x, { description: t }))} />
          <label>Author</label>
          <CommitInput testId="behavior-author" value={doc.author} onCommit={(t) => session.edit((x) => d.setMeta(x, { author: t }))} />
          <label>Date</label>
          <CommitInput testId="behavior-date" value={doc.date ?? ''} placeholder="2026-01-15" onCommit={(t) => session.edit((x) => d.setMeta(x, { date: t }))} />
          <label>Tags</label>
          <CommitInput testId="behavior-tags" value={(doc.tags ?? []).join(', ')} placeholder="patrol, measurement" onCommit={(t) => session.edit((x) => d.setMeta(x, { tags: splitNames(t) }))} />
          <label>File</label>
          <span className="mono">{e.file ?? '(not saved yet)'}</span>
        </div>
        {fileDiagnostics.length > 0 && (
          <div style={{ marginTop: 8 }}>
            {fileDiagnostics.map((x, i) => (
              <div key={i} className={x.severity === 'error' ? 'err' : 'hint'}>
                {x.severity}: {x.message}
              </div>
            ))}
          </div>
        )}
      </div>

      <div className="card">
        <h2>Interface</h2>
        <p className="hint">What the behavior looks like as a state: its outcomes and the userdata keys it reads and writes.</p>
        <h3>Outcomes</h3>
        {doc.interface.outcomes.map((o, i) => (
          <div key={o} style={{ display: 'flex', gap: 4, marginBottom: 4 }}>
            <CommitInput
              testId={`interface-outcome-${o}`}
              value={o}
              validate={(t) => (d.isIdentifier(t) ? undefined : 'an identifier')}
              onCommit={(t) => session.edit((x) => d.setContainerOutcomes(x, [], doc.interface.outcomes.map((q, j) => (j === i ? t : q)), { [o]: t }))}
            />
            <button title="Remove" onClick={() => session.edit((x) => d.setContainerOutcomes(x, [], doc.interface.outcomes.filter((q) => q !== o)))}>
              ✕
            </button>
          </div>
        ))}
        <AddName testId="add-interface-outcome" placeholder="new outcome" onAdd={(n) => session.edit((x) => d.setContainerOutcomes(x, [], [...doc.interface.outcomes, n]))} />
        <h3>Input keys</h3>
        <NamesInput testId="interface-input-keys" value={doc.interface.input_keys ?? []} placeholder="start_pose, target" onCommit={(names) => session.edit((x) => d.setContainerKeys(x, [], 'input_keys', names))} />
        <h3>Output keys</h3>
        <NamesInput testId="interface-output-keys" value={doc.interface.output_keys ?? []} placeholder="reading" onCommit={(names) => session.edit((x) => d.setContainerKeys(x, [], 'output_keys', names))} />
      </div>

      <div className="card" style={{ gridColumn: '1 / -1' }}>
        <h2>Behavior parameters</h2>
        <p className="hint">Set when the behavior starts; states use them through a reference ($name) instead of a literal.</p>
        <table className="ptable" data-testid="parameters">
          <thead>
            <tr>
              <th>name</th>
              <th>type</th>
              <th>label</th>
              <th>hint</th>
              <th>default</th>
              <th>min</th>
              <th>max</th>
              <th>options (enum)</th>
              <th />
            </tr>
          </thead>
          <tbody>
            {params.map((p, i) => (
              <tr key={p.name} data-testid={`parameter-${p.name}`}>
                <td>
                  <CommitInput value={p.name} validate={(t) => (d.isIdentifier(t) ? undefined : 'an identifier')} onCommit={(t) => session.edit((x) => d.renameBehaviorParameter(x, p.name, t))} />
                </td>
                <td>
                  <select
                    value={p.type}
                    data-testid={`parameter-${p.name}-type`}
                    onChange={(ev) => {
                      const type = ev.target.value as ParameterType;
                      const numeric = type === 'number' || type === 'integer';
                      change(i, {
                        type,
                        default: defaultFor(type, p.options),
                        min: numeric ? p.min : undefined,
                        max: numeric ? p.max : undefined,
                        options: type === 'enum' ? p.options ?? ['a', 'b'] : undefined,
                      });
                    }}
                  >
                    {PARAMETER_TYPES.map((t) => (
                      <option key={t}>{t}</option>
                    ))}
                  </select>
                </td>
                <td>
                  <CommitInput value={p.label ?? ''} onCommit={(t) => change(i, { label: t || undefined })} />
                </td>
                <td>
                  <CommitInput value={p.hint ?? ''} onCommit={(t) => change(i, { hint: t || undefined })} />
                </td>
                <td style={{ minWidth: 150 }}>
                  <ValueEditor testId={`parameter-${p.name}-default`} spec={p} value={p.default} placeholder="(no default: required)" onChange={(v) => change(i, { default: v })} />
                </td>
                <td style={{ width: 70 }}>
                  {(p.type === 'number' || p.type === 'integer') && (
                    <CommitInput testId={`parameter-${p.name}-min`} value={p.min === undefined ? '' : String(p.min)} validate={(t) => (t === '' || Number.isFinite(Number(t)) ? undefined : 'a number')} onCommit={(t) => change(i, { min: t === '' ? undefined : Number(t) })} />
                  )}
                </td>
                <td style={{ width: 70 }}>
                  {(p.type === 'number' || p.type === 'integer') && (
                    <CommitInput testId={`parameter-${p.name}-max`} value={p.max === undefined ? '' : String(p.max)} validate={(t) => (t === '' || Number.isFinite(Number(t)) ? undefined : 'a number')} onCommit={(t) => change(i, { max: t === '' ? undefined : Number(t) })} />
                  )}
                </td>
                <td>{p.type === 'enum' && <CommitInput testId={`parameter-${p.name}-options`} value={(p.options ?? []).join(', ')} onCommit={(t) => change(i, { options: splitNames(t) })} />}</td>
                <td>
                  <button title="Remove" onClick={() => setParams(params.filter((_, j) => j !== i))}>
                    ✕
                  </button>
                </td>
              </tr>
            ))}
          </tbody>
        </table>
        <div style={{ display: 'flex', gap: 4, marginTop: 6 }}>
          <input placeholder="new parameter name" value={newName} onChange={(ev) => setNewName(ev.target.value)} data-testid="new-parameter-name" />
          <button
            data-testid="add-parameter"
            disabled={!d.isIdentifier(newName) || params.some((p) => p.name === newName)}
            onClick={() => {
              setParams([...params, { name: newName, type: 'number', default: 0 }]);
              setNewName('');
            }}
          >
            Add parameter
          </button>
        </div>
      </div>

      <div className="card">
        <h2>Default userdata</h2>
        <p className="hint">Values of the root's userdata keys when the behavior starts (inputs given at the start override them). JSON values.</p>
        <UserdataEditor testId="userdata" value={doc.userdata ?? {}} onCommit={(u) => session.edit((x) => d.setContainerUserdata(x, [], u))} />
      </div>
    </div>
  );
}

function AddName({ onAdd, placeholder, testId }: { onAdd: (name: string) => boolean | void; placeholder: string; testId: string }) {
  const [name, setName] = useState('');
  return (
    <div style={{ display: 'flex', gap: 4 }}>
      <input placeholder={placeholder} value={name} onChange={(ev) => setName(ev.target.value)} data-testid={testId} />
      <button
        disabled={!d.isIdentifier(name)}
        onClick={() => {
          if (onAdd(name) !== false) setName('');
        }}
      >
        Add
      </button>
    </div>
  );
}
