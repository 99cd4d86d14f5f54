// Form fields shared by the dashboard, the inspector and the runtime: inputs that commit on Enter
// or when they lose focus (so that one edit is one step of the history), typed value editors with
// behavior-parameter references, and name-list editors.

import { useEffect, useState, type ReactNode } from 'react';
import type { BehaviorParameter, Json, ParameterSpec } from '../model/types';
import { isParamRef } from '../model/types';
import { formatField, parseField } from '../model/params';

export function CommitInput(props: {
  value: string;
  onCommit: (value: string) => boolean | void;
  testId?: string;
  placeholder?: string;
  disabled?: boolean;
  validate?: (value: string) => string | undefined;
  multiline?: boolean;
  type?: string;
  list?: string;
  title?: string;
}) {
  const [text, setText] = useState(props.value);
  const [error, setError] = useState<string | undefined>();
  useEffect(() => {
    setText(props.value);
    setError(undefined);
  }, [props.value]);
  const commit = () => {
    if (text === props.value) return;
    const problem = props.validate?.(text);
    if (problem) {
      setError(problem);
      return;
    }
    if (props.onCommit(text) === false) setText(props.value);
    setError(undefined);
  };
  const common = {
    value: text,
    'data-testid': props.testId,
    placeholder: props.placeholder,
    disabled: props.disabled,
    title: error ?? props.title,
    className: error ? 'invalid' : undefined,
    onBlur: commit,
  };
  return (
    <>
      {props.multiline ? (
        <textarea {...common} rows={3} onChange={(e) => setText(e.target.value)} onKeyDown={(e) => e.key === 'Enter' && (e.ctrlKey || e.metaKey) && commit()} />
      ) : (
        <input
          {...common}
          type={props.type ?? 'text'}
          list={props.list}
          onChange={(e) => setText(e.target.value)}
          onKeyDown={(e) => {
            if (e.key === 'Enter') commit();
            if (e.key === 'Escape') setText(props.value);
          }}
        />
      )}
      {error && <span className="err">{error}</span>}
    </>
  );
}

/** A value of a typed parameter: a select for enums and bools, a number field with limits, text,
 *  or JSON for yaml/any; with a reference to a behavior parameter instead of a literal. */
export function ValueEditor(props: {
  spec: Pick<ParameterSpec, 'type' | 'min' | 'max' | 'options'>;
  value: Json | undefined;
  onChange: (value: Json | undefined) => void;
  references?: BehaviorParameter[];
  testId?: string;
  disabled?: boolean;
  placeholder?: string;
}) {
  const { spec, value } = props;
  const ref = isParamRef(value) ? value.$param : undefined;
  const refSelect =
    props.references && (props.references.length > 0 || ref) ? (
      <select
        data-testid={props.testId ? props.testId + '-ref' : undefined}
        value={ref ?? ''}
        disabled={props.disabled}
        title="Use the value of a behavior parameter"
        onChange={(e) => props.onChange(e.target.value ? { $param: e.target.value } : undefined)}
      >
        <option value="">value</option>
        {props.references.map((p) => (
          <option key={p.name} value={p.name}>
            ${p.name}
          </option>
        ))}
        {ref && !props.references.some((p) => p.name === ref) && <option value={ref}>${ref} (unknown)</option>}
      </select>
    ) : null;
  let editor: ReactNode;
  if (ref) {
    editor = <span className="mono">= behavior parameter {ref}</span>;
  } else if (spec.type === 'enum' && spec.options?.length) {
    editor = (
      <select data-testid={props.testId} disabled={props.disabled} value={typeof value === 'string' ? value : ''} onChange={(e) => props.onChange(e.target.value === '' ? undefined : e.target.value)}>
        <option value="">{props.placeholder ?? '(default)'}</option>
        {spec.options.map((o) => (
          <option key={o} value={o}>
            {o}
          </option>
        ))}
      </select>
    );
  } else if (spec.type === 'bool') {
    editor = (
      <select data-testid={props.testId} disabled={props.disabled} value={value === true ? 'true' : value === false ? 'false' : ''} onChange={(e) => props.onChange(e.target.value === '' ? undefined : e.target.value === 'true')}>
        <option value="">{props.placeholder ?? '(default)'}</option>
        <option value="true">true</option>
        <option value="false">false</option>
      </select>
    );
  } else {
    const numeric = spec.type === 'number' || spec.type === 'integer';
    editor = (
      <CommitInput
        testId={props.testId}
        disabled={props.disabled}
        value={formatField(spec.type, value)}
        placeholder={props.placeholder ?? (numeric ? [spec.min, spec.max].some((x) => x !== undefined) ? `${spec.min ?? '−∞'} … ${spec.max ?? '∞'}` : 'number' : spec.type === 'text' ? '' : 'JSON value')}
        multiline={spec.type === 'yaml' || spec.type === 'any'}
        validate={(t) => parseField(spec.type, t, spec).error}
        onCommit={(t) => props.onChange(parseField(spec.type, t, spec).value)}
      />
    );
  }
  return (
    <div style={{ display: 'flex', gap: 4, alignItems: 'flex-start' }}>
      <div style={{ flex: 1, display: 'flex', flexDirection: 'column' }}>{editor}</div>
      {refSelect}
    </div>
  );
}

/** Names as one comma-separated field: "done, failed". */
export function NamesInput(props: { value: string[]; onCommit: (names: string[]) => boolean | void; testId?: string; placeholder?: string; disabled?: boolean }) {
  return (
    <CommitInput
      testId={props.testId}
      disabled={props.disabled}
      placeholder={props.placeholder}
      value={props.value.join(', ')}
      validate={(t) => {
        const bad = splitNames(t).find((n) => !/^[A-Za-z_][A-Za-z0-9_]*$/.test(n));
        return bad ? `'${bad}' is no identifier` : undefined;
      }}
      onCommit={(t) => props.onCommit(splitNames(t))}
    />
  );
}

export function splitNames(text: string): string[] {
  return text
    .split(',')
    .map((s) => s.trim())
    .filter((s) => s.length > 0);
}

/** Key -> JSON value rows (default userdata). */
export function UserdataEditor(props: { value: Record<string, Json>; onCommit: (value: Record<string, Json>) => void; testId?: string; disabled?: boolean }) {
  const [key, setKey] = useState('');
  const entries = Object.entries(props.value);
  return (
    <div data-testid={props.testId}>
      <table className="ptable">
        <tbody>
          {entries.map(([k, v]) => (
            <tr key={k}>
              <td className="mono">{k}</td>
              <td>
                <CommitInput
                  testId={props.testId ? `${props.testId}-${k}` : undefined}
                  disabled={props.disabled}
                  value={formatField('yaml', v)}
                  validate={(t) => parseField('yaml', t).error}
                  onCommit={(t) => props.onCommit({ ...props.value, [k]: parseField('yaml', t).value ?? null })}
                />
              </td>
              <td>
                <button
                  disabled={props.disabled}
                  title="Remove this key"
                  onClick={() => {
                    const next = { ...props.value };
                    delete next[k];
                    props.onCommit(next);
                  }}
                >
                  ✕
                </button>
              </td>
            </tr>
          ))}
        </tbody>
      </table>
      <div style={{ display: 'flex', gap: 4, marginTop: 4 }}>
        <input placeholder="new key" value={key} disabled={props.disabled} onChange={(e) => setKey(e.target.value)} data-testid={props.testId ? props.testId + '-key' : undefined} />
        <button
          disabled={props.disabled || !/^[A-Za-z_][A-Za-z0-9_]*$/.test(key) || key in props.value}
          onClick={() => {
            props.onCommit({ ...props.value, [key]: null });
            setKey('');
          }}
        >
          Add key
        </button>
      </div>
    </div>
  );
}
