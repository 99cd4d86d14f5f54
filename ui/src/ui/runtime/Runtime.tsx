// Runtime control: start a behavior with parameters and an initial autonomy level, or follow the one
// that runs; the running graph with the active states highlighted, outcome requests that stand out
// and are confirmed with one click, forced outcomes (a second look for dangerous ones), pause,
// resume, repeat, preempt, lock and unlock at any level of the active path, runtime modification,
// the log, userdata on demand and operator input prompts.

import { useCallback, useEffect, useMemo, useState } from 'react';
import { ReactFlowProvider } from '@xyflow/react';
import * as d from '../../model/document';
import { interfaceOf } from '../../model/interface';
import { activeLeaves, ancestorsOf, deepest, isDangerous, parentOf, type InputRequest } from '../../model/runtime';
import { AUTONOMY_LEVELS, type AutonomyLevel, type BehaviorDocument, type Json, type Severity } from '../../model/types';
import { answerOf, fieldsFor } from '../../model/input';
import type { Session } from '../../app/session';
import { useStore } from '../../app/store';
import { Canvas } from '../canvas/Canvas';
import type { StateOverlay } from '../canvas/nodes';
import { ValueEditor } from '../fields';
import { ConfirmDialog } from '../dialogs';
import { SiteView } from './SiteView';
import { SITE_TOPIC } from '../../model/site';

export function Runtime({ session }: { session: Session }) {
  return (
    <ReactFlowProvider>
      <RuntimeBody session={session} />
    </ReactFlowProvider>
  );
}

interface Pending {
  title: string;
  text: string;
  action: string;
  run: () => void;
}

function RuntimeBody({ session }: { session: Session }) {
  const rt = useStore(session.runtime);
  const s = useStore(session.state);
  const site = useStore(session.telemetry)[SITE_TOPIC] !== undefined;
  const lastSwitch = useStore(session.lastSwitch);
  const running = rt.behavior !== 0;
  const doc = session.structureDocument && rt.structureBehavior === rt.behavior ? session.structureDocument : undefined;
  const operator = session.can('operator');
  const supervisor = session.can('supervisor');
  const [confirming, setConfirming] = useState<Pending | undefined>();
  const [follow, setFollow] = useState(true);
  const [viewPath, setViewPath] = useState<string[]>([]);
  const [selected, setSelected] = useState<string | undefined>();
  const leaves = activeLeaves(rt.active).filter((p) => p !== '/');
  const leaf = rt.focus && rt.active.includes(rt.focus) ? rt.focus : deepest(leaves);
  const shownPath = useMemo(() => {
    if (!doc) return [];
    if (follow && leaf) return d.deepestContainer(doc, leaf);
    return d.hasContainer(doc, viewPath) ? viewPath : [];
  }, [doc, follow, leaf, viewPath]);

  const overlay = useMemo(() => {
    const o: Record<string, StateOverlay> = {};
    const get = (p: string) => (o[p] ??= {});
    for (const p of rt.active) {
      get(p).active = true;
      if (rt.active.some((q) => q !== p && parentOf(q) === p)) get(p).activeInside = true;
    }
    for (const p of rt.locked) get(p).locked = true;
    for (const [p, r] of Object.entries(rt.requests)) get(p).request = r.outcome;
    for (const [p, h] of Object.entries(rt.held)) get(p).held = h;
    return o;
  }, [rt.active, rt.locked, rt.requests, rt.held]);

  const resolver = useMemo(() => (doc ? session.resolver(doc) : undefined), [doc, session, s.states, s.behaviors]); // eslint-disable-line react-hooks/exhaustive-deps

  /** What an outcome of a state leads to and requires, from the running document. */
  const outcomeInfo = useCallback(
    (path: string, outcome: string) => {
      const found = doc ? d.stateAt(doc, path) : undefined;
      return { required: found?.entry.autonomy?.[outcome] as AutonomyLevel | undefined, target: found?.entry.transitions?.[outcome] };
    },
    [doc],
  );

  const force = useCallback(
    (path: string, outcome: string) => {
      const { required, target } = outcomeInfo(path, outcome);
      const go = () => void session.force(path, outcome);
      if (isDangerous(outcome, required, target)) {
        setConfirming({
          title: `Force '${outcome}' of ${path}?`,
          text: `${required === 'full' ? `This outcome needs full autonomy: the robot never takes it alone. ` : ''}${target ? `It leads to '${target}'.` : ''} The robot takes it at once.`,
          action: `Force ${outcome}`,
          run: go,
        });
      } else go();
    },
    [outcomeInfo, session],
  );

  const onPort = useCallback(
    (path: string, outcome: string) => {
      if (!operator) return;
      if (rt.requests[path]?.outcome === outcome) void session.confirm(path, outcome);
      else force(path, outcome);
    },
    [force, operator, rt.requests, session],
  );

  // Enter confirms the one pending request: the most common answer takes one key.
  const requests = Object.entries(rt.requests);
  useEffect(() => {
    const onKey = (ev: KeyboardEvent) => {
      if (session.state.get().view !== 'runtime' || document.querySelector('.overlay')) return;
      const t = ev.target as HTMLElement;
      if (t && (t.tagName === 'INPUT' || t.tagName === 'TEXTAREA' || t.tagName === 'SELECT' || t.tagName === 'BUTTON')) return;
      if (ev.key === 'Enter' && requests.length === 1 && operator) {
        ev.preventDefault();
        void session.confirm(requests[0][0], requests[0][1].outcome);
      }
    };
    window.addEventListener('keydown', onKey);
    return () => window.removeEventListener('keydown', onKey);
  }, [requests, operator, session]);

  const target = selected && rt.active.includes(selected) ? selected : leaf;
  const selection = useMemo(() => (selected ? ['s:' + selected.slice(selected.lastIndexOf('/') + 1)] : []), [selected]);
  const status = rt.status;

  return (
    <div className="runtime" data-testid="runtime">
      <div className="actions">
        <div className="status-line" data-testid="run-status">
          {running ? (
            <>
              <b>{rt.name || 'behavior'}</b> {rt.paused ? <b style={{ color: 'var(--request)' }}>paused</b> : 'running'} · behavior {rt.behavior}
            </>
          ) : status && (status.status === 'finished' || status.status === 'failed' || status.status === 'error') ? (
            <>
              <b>{status.name || 'behavior'}</b> {status.status}
              {status.detail ? `: ${status.detail}` : ''}
            </>
          ) : (
            <>nothing runs</>
          )}
        </div>
        <span className="sep" />
        {running && (
          <div className="activepath" data-testid="active-path" title="The active path: lock any level of it">
            {(leaf ? ancestorsOf(leaf) : []).map((p) => {
              const locked = rt.locked.includes(p);
              return (
                <span key={p} className={`level ${locked ? 'locked' : ''}`}>
                  {p === '/' ? '/' : p.slice(p.lastIndexOf('/') + 1)}
                  <button
                    disabled={!supervisor}
                    data-testid={`${locked ? 'unlock' : 'lock'}-${p}`}
                    title={locked ? `Unlock ${p}` : `Lock ${p}: it keeps running but may not leave`}
                    onClick={() => void (locked ? session.unlock(p) : session.lock(p))}
                  >
                    {locked ? 'unlock' : 'lock'}
                  </button>
                </span>
              );
            })}
          </div>
        )}
        <span style={{ flex: 1 }} />
        {running && (
          <>
            {rt.paused ? (
              <button className="big" disabled={!operator} onClick={() => void session.resume()} data-testid="resume">
                ▶ Resume
              </button>
            ) : (
              <button className="big" disabled={!operator} onClick={() => void session.pause()} data-testid="pause">
                ‖ Pause
              </button>
            )}
            <button disabled={!operator || !target} onClick={() => target && void session.repeat(target)} data-testid="repeat" title="The active state exits and enters again">
              ↻ Repeat
            </button>
            <button
              className="danger"
              disabled={!operator}
              data-testid="preempt"
              onClick={() =>
                setConfirming({ title: 'Preempt the behavior?', text: "Every active state ends with 'preempted' and the behavior stops, even while locked.", action: 'Preempt', run: () => void session.preempt() })
              }
            >
              ■ Preempt
            </button>
            <button
              disabled={!supervisor}
              data-testid="edit-running"
              title={rt.locked.length ? 'Edit the running behavior, then switch to the new version' : 'Locks the active state, then edit the running behavior and switch to the new version (the lock is released after the switch)'}
              onClick={() => void session.editRunning()}
            >
              ✎ Modify running behavior
            </button>
          </>
        )}
        <button onClick={() => void session.attach()} title="Attach again: the station sends what runs now" data-testid="attach">
          Attach
        </button>
      </div>

      <div className="requests">
        {lastSwitch && (
          <div className={`switch-bar ${lastSwitch.ok ? 'ok' : 'bad'}`} data-testid="switch-result">
            <span>{lastSwitch.text}</span>
            <span style={{ flex: 1 }} />
            <button onClick={() => session.lastSwitch.set(undefined)} title="Dismiss">
              ✕
            </button>
          </div>
        )}
        {requests.map(([path, r]) => (
          <div className="request-bar" key={path} data-testid="request">
            <span>
              ▲ <b>{path}</b> wants to take <b>{r.outcome}</b>
              {outcomeInfo(path, r.outcome).target ? <> → <b>{outcomeInfo(path, r.outcome).target}</b></> : null}
              <span className="hint"> (it requires autonomy '{r.required}', which the current '{rt.autonomy}' does not exceed)</span>
            </span>
            <span style={{ flex: 1 }} />
            <button className="primary big" disabled={!operator} onClick={() => void session.confirm(path, r.outcome)} data-testid={`confirm-${path}`}>
              ✔ Confirm {r.outcome}
            </button>
            <button disabled={!supervisor} onClick={() => void session.editRunning(path)} data-testid={`modify-${path}`} title={`Lock ${path} where it is and change the running behavior instead`}>
              ✎ Modify instead
            </button>
          </div>
        ))}
        {Object.entries(rt.held).map(([path, o]) => (
          <div className="held-bar" key={path} data-testid="held">
            <span className="marker lock">locked</span> <b>{path}</b> finished with <b>{o}</b>; the lock holds it there.
            <span style={{ flex: 1 }} />
            <button disabled={!supervisor} onClick={() => void session.unlock(path)}>
              Unlock and go on
            </button>
          </div>
        ))}
      </div>

      <div className={`graph ${site ? 'with-site' : ''}`}>
        <div className="behavior-pane">
          {!running && <StartPanel session={session} />}
          {running && doc && resolver && (
            <>
              <div style={{ position: 'absolute', top: 6, left: 8, zIndex: 5, display: 'flex', gap: 6, alignItems: 'center', background: 'rgba(255,255,255,0.9)', padding: '2px 6px', borderRadius: 6 }}>
                <div className="breadcrumb">
                  {[{ n: rt.name || '/', p: [] as string[] }, ...shownPath.map((n, i) => ({ n, p: shownPath.slice(0, i + 1) }))].map((c, i) => (
                    <span key={i}>
                      {i > 0 && ' › '}
                      <button
                        onClick={() => {
                          setFollow(false);
                          setViewPath(c.p);
                        }}
                      >
                        {c.n}
                      </button>
                    </span>
                  ))}
                </div>
                <label>
                  <input type="checkbox" checked={follow} onChange={(e) => setFollow(e.target.checked)} data-testid="follow" /> follow the active state
                </label>
              </div>
              <Canvas
                document={doc}
                path={shownPath}
                resolver={resolver}
                selection={selection}
                mode="run"
                overlay={overlay}
                focusNode={follow && leaf ? leaf.slice(leaf.lastIndexOf('/') + 1) : undefined}
                onSelect={(ids) => {
                  const id = ids.find((x) => x.startsWith('s:'));
                  setSelected(id ? d.pathOf(shownPath, id.slice(2)) : undefined);
                }}
                onOpen={(name) => {
                  setFollow(false);
                  setViewPath([...shownPath, name]);
                }}
                onPort={onPort}
              />
            </>
          )}
          {running && !doc && <div className="empty">Waiting for the structure of the running behavior from the station…</div>}
        </div>
        {site && <SiteView session={session} />}
      </div>

      <div className="side">
        {running && (
          <section data-testid="force-panel">
            <h3 style={{ marginTop: 0 }}>Active state{leaves.length > 1 ? 's' : ''}</h3>
            {leaves.map((p) => (
              <ForceRow key={p} session={session} path={p} doc={doc} onForce={force} requested={rt.requests[p]?.outcome} held={rt.held[p]} enabled={operator} />
            ))}
            {leaves.length === 0 && <div className="hint">none yet</div>}
          </section>
        )}
        {Object.entries(rt.inputs).map(([path, request]) => (
          <InputPrompt key={path + JSON.stringify(request)} session={session} path={path} request={request} enabled={operator} />
        ))}
        {running && target && <UserdataPanel session={session} path={target} doc={doc} />}
        <LogPanel session={session} />
      </div>
      {confirming && (
        <ConfirmDialog
          title={confirming.title}
          text={confirming.text}
          action={confirming.action}
          danger
          onCancel={() => setConfirming(undefined)}
          onConfirm={() => {
            confirming.run();
            setConfirming(undefined);
          }}
        />
      )}
    </div>
  );
}

function ForceRow(props: { session: Session; path: string; doc?: BehaviorDocument; onForce: (p: string, o: string) => void; requested?: string; held?: string; enabled: boolean }) {
  const { session, path, doc } = props;
  const found = doc ? d.stateAt(doc, path) : undefined;
  const rt = session.runtime.get();
  const outcomes = found ? interfaceOf(found.entry, session.resolver(doc)).outcomes : rt.nodes[path]?.outcomes ?? [];
  return (
    <div style={{ marginBottom: 8 }} data-testid={`active-${path}`}>
      <div>
        <code>{path}</code> <span className="hint">{found?.entry.implementation ?? found?.entry.behavior ?? found?.entry.container ?? ''}</span>
      </div>
      <div className="forces">
        <span className="hint">force:</span>
        {outcomes.map((o) => {
          const danger = isDangerous(o, found?.entry.autonomy?.[o] as AutonomyLevel | undefined, found?.entry.transitions?.[o]);
          return (
            <button key={o} disabled={!props.enabled} className={danger ? 'dangerous' : ''} data-testid={`force-${path}-${o}`} title={danger ? 'asks for confirmation' : 'taken at once'} onClick={() => props.onForce(path, o)}>
              {o}
              {props.requested === o ? ' (requested)' : ''}
              {props.held === o ? ' (held)' : ''}
            </button>
          );
        })}
      </div>
    </div>
  );
}

function StartPanel({ session }: { session: Session }) {
  const s = useStore(session.state);
  const e = useStore(session.editor);
  const startable = s.library.filter((x) => x.ok);
  const [file, setFile] = useState<string>('');
  const chosen = file || e.file || startable[0]?.file || '';
  const entry = startable.find((x) => x.file === chosen);
  const doc = entry?.name ? s.behaviors.get(entry.name) : undefined;
  const [values, setValues] = useState<Record<string, Json>>({});
  const [autonomy, setAutonomy] = useState<AutonomyLevel>('low');
  const [busy, setBusy] = useState(false);
  useEffect(() => setValues({}), [chosen]);
  // what others saved meanwhile can be started too
  useEffect(() => void session.refreshLibrary(), [session]);
  const supervisor = session.can('supervisor');
  return (
    <div className="start" data-testid="start-panel">
      <h2>Start a behavior</h2>
      {!supervisor && <p className="hint">Starting needs the supervisor role; this client is {s.role ?? 'not connected'}.</p>}
      <div className="grid">
        <label>Behavior</label>
        <select value={chosen} onChange={(ev) => setFile(ev.target.value)} data-testid="start-behavior">
          {startable.map((x) => (
            <option key={x.file} value={x.file}>
              {x.name} ({x.file})
            </option>
          ))}
        </select>
        {(doc?.parameters ?? []).map((p) => (
          <Row key={p.name} label={p.label || p.name} hint={p.hint}>
            <ValueEditor testId={`start-param-${p.name}`} spec={p} value={values[p.name]} placeholder={p.default === undefined ? 'required' : `default: ${JSON.stringify(p.default)}`} onChange={(v) => setValues((x) => {
              const next = { ...x };
              if (v === undefined) delete next[p.name];
              else next[p.name] = v;
              return next;
            })} />
          </Row>
        ))}
        <label>Initial autonomy</label>
        <select value={autonomy} onChange={(ev) => setAutonomy(ev.target.value as AutonomyLevel)} data-testid="start-autonomy">
          {AUTONOMY_LEVELS.map((l) => (
            <option key={l}>{l}</option>
          ))}
        </select>
        <span />
        <button
          className="primary big"
          disabled={!supervisor || !chosen || busy}
          data-testid="start"
          onClick={async () => {
            setBusy(true);
            await session.start(chosen, values, autonomy);
            setBusy(false);
          }}
        >
          ▶ Start
        </button>
      </div>
      {!startable.length && <p className="hint">The behavior library is empty: save a behavior in the editor first.</p>}
    </div>
  );
}

function Row(props: { label: string; hint?: string; children: React.ReactNode }) {
  return (
    <>
      <label title={props.hint}>{props.label}</label>
      <div>{props.children}</div>
    </>
  );
}

function InputPrompt({ session, path, request, enabled }: { session: Session; path: string; request: InputRequest; enabled: boolean }) {
  const fields = fieldsFor(request);
  const [values, setValues] = useState<Record<string, string>>(() => Object.fromEntries(fields.map((f) => [f.name, f.initial])));
  const [error, setError] = useState<string | undefined>();
  const submit = () => {
    const a = answerOf(request, values);
    if (a.error) return setError(a.error);
    setError(undefined);
    void session.answerInput(path, a.value ?? null);
  };
  return (
    <section>
      <div className="prompt" data-testid="input-prompt" data-type={request.type}>
        <b>Input for {path}</b> <span className="hint">({request.type}{request.attempt && request.attempt > 1 ? `, attempt ${request.attempt}` : ''})</span>
        {request.prompt && <div>{request.prompt}</div>}
        {request.error && <div className="err">The robot refused the last answer: {request.error}</div>}
        <div className="fields">
          {fields.map((f) => (
            <label key={f.name}>
              {f.label}
              {request.type === 'selection' ? (
                <select value={values[f.name]} onChange={(ev) => setValues({ ...values, [f.name]: ev.target.value })} data-testid={`input-${f.name}`}>
                  {(request.options ?? []).map((o) => (
                    <option key={o}>{o}</option>
                  ))}
                </select>
              ) : (
                <input
                  value={values[f.name]}
                  data-testid={`input-${f.name}`}
                  inputMode={request.type === 'text' ? 'text' : 'decimal'}
                  onChange={(ev) => setValues({ ...values, [f.name]: ev.target.value })}
                  onKeyDown={(ev) => ev.key === 'Enter' && submit()}
                />
              )}
            </label>
          ))}
        </div>
        {error && <div className="err">{error}</div>}
        <div style={{ display: 'flex', gap: 6 }}>
          <button className="primary" disabled={!enabled} onClick={submit} data-testid="input-send">
            Send
          </button>
          <button disabled={!enabled} onClick={() => void session.answerInput(path, null)} title="A null answer: the state finishes with 'aborted'">
            Cancel input
          </button>
        </div>
        {request.format && <div className="hint">format: {request.format}</div>}
      </div>
    </section>
  );
}

function UserdataPanel({ session, path, doc }: { session: Session; path: string; doc?: BehaviorDocument }) {
  const s = useStore(session.state);
  const found = doc ? d.stateAt(doc, path) : undefined;
  const own = found ? interfaceOf(found.entry, session.resolver(doc)) : undefined;
  const keys = own ? [...new Set([...own.inputKeys, ...own.outputKeys])] : [];
  const parent = parentOf(path) ?? '/';
  const parentKeys = useMemo(() => {
    if (!doc) return [];
    const c = parent === '/' ? [] : d.splitPath(parent);
    if (!d.hasContainer(doc, c)) return [];
    const v = d.container(doc, c);
    const r = session.resolver(doc);
    const set = new Set<string>([...Object.keys(v.userdata), ...v.inputKeys, ...v.outputKeys]);
    for (const st of v.states) {
      const i = interfaceOf(st, r);
      for (const k of [...i.inputKeys, ...i.outputKeys]) set.add(st.remapping?.[k] ?? k);
    }
    return [...set].sort();
  }, [doc, parent, session]);
  const rows: [string, string][] = [...keys.map((k) => [path, k] as [string, string]), ...parentKeys.map((k) => [parent, k] as [string, string])];
  return (
    <section data-testid="userdata-panel">
      <h3 style={{ marginTop: 0 }}>
        Userdata of <code>{path}</code>
      </h3>
      {rows.length === 0 && <div className="hint">This state reads and writes no keys.</div>}
      <div className="kv">
        {rows.map(([p, k]) => {
          const v = s.userdata[`${p}|${k}`];
          return (
            <UserdataRow key={p + k} label={p === path ? k : `${p === '/' ? '' : p}/${k}`} onRead={() => void session.readUserdata(p, k)} testId={`userdata-${k}`}>
              {v ? v.error ? <span className="err">{v.error}</span> : v.found ? <pre>{JSON.stringify(v.value)}</pre> : <i>no value</i> : <span className="hint">–</span>}
            </UserdataRow>
          );
        })}
      </div>
      {rows.length > 1 && (
        <button style={{ marginTop: 6 }} onClick={() => rows.forEach(([p, k]) => void session.readUserdata(p, k))} data-testid="userdata-read-all">
          Read all
        </button>
      )}
    </section>
  );
}

function UserdataRow(props: { label: string; onRead: () => void; testId: string; children: React.ReactNode }) {
  return (
    <>
      <code>{props.label}</code>
      <div data-testid={props.testId + '-value'}>{props.children}</div>
      <button onClick={props.onRead} data-testid={props.testId}>
        Read
      </button>
    </>
  );
}

const SEVERITIES: Severity[] = ['debug', 'info', 'warning', 'error'];

function LogPanel({ session }: { session: Session }) {
  const rt = useStore(session.runtime);
  const [min, setMin] = useState<Severity>('info');
  const shown = rt.log.filter((l) => SEVERITIES.indexOf(l.severity) >= SEVERITIES.indexOf(min));
  const counts = { warning: rt.log.filter((l) => l.severity === 'warning').length, error: rt.log.filter((l) => l.severity === 'error').length };
  return (
    <section className="log" data-testid="log">
      <div className="loghead">
        <b>Log</b>
        <select value={min} onChange={(e) => setMin(e.target.value as Severity)} data-testid="log-level">
          {SEVERITIES.map((x) => (
            <option key={x} value={x}>
              {x} and above
            </option>
          ))}
        </select>
        <span className="hint">
          {counts.error} errors, {counts.warning} warnings
        </span>
      </div>
      {[...shown].reverse().map((l) => (
        <div key={l.seq} className={`logline ${l.severity}`} data-testid="logline">
          <span className="hint">{new Date(l.time).toLocaleTimeString()}</span>
          <span className="sev">{l.severity}</span>
          <span>
            {l.path && <span className="path">{l.path} </span>}
            {l.origin !== 'robot' && <span className="hint">[{l.origin}] </span>}
            {l.text}
          </span>
        </div>
      ))}
    </section>
  );
}
