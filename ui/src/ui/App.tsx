// The page: the login, the top bar (screens, file, link health, role, autonomy), the screen, the
// dialogs and the toasts.

import { useEffect, useState } from 'react';
import type { Session } from '../app/session';
import { useStore } from '../app/store';
import { AUTONOMY_LEVELS } from '../model/types';
import { Dashboard } from './Dashboard';
import { Editor } from './editor/Editor';
import { Runtime } from './runtime/Runtime';
import { ErrorBoundary } from './ErrorBoundary';
import { ConflictDialog, OpenDialog, SaveAsDialog, SwitchDialog } from './dialogs';

export function App({ session }: { session: Session }) {
  const s = useStore(session.state);
  if (!s.token) return <Login session={session} />;
  return <Main session={session} />;
}

function Login({ session }: { session: Session }) {
  const [token, setToken] = useState('');
  const [remember, setRemember] = useState(false);
  return (
    <div className="login">
      <div className="card">
        <h2>Tandem operator station</h2>
        <p className="hint">Your token from the station's tokens file decides your role: observer, operator or supervisor.</p>
        <input type="password" placeholder="token" value={token} onChange={(e) => setToken(e.target.value)} data-testid="login-token" autoFocus onKeyDown={(e) => e.key === 'Enter' && token && session.login(token.trim(), remember)} />
        <label>
          <input type="checkbox" checked={remember} onChange={(e) => setRemember(e.target.checked)} /> remember on this computer
        </label>
        <button className="primary" disabled={!token} onClick={() => session.login(token.trim(), remember)} data-testid="login-button">
          Connect
        </button>
      </div>
    </div>
  );
}

function useNow(ms: number) {
  const [now, setNow] = useState(Date.now());
  useEffect(() => {
    const t = setInterval(() => setNow(Date.now()), ms);
    return () => clearInterval(t);
  }, [ms]);
  return now;
}

function Health({ session }: { session: Session }) {
  const s = useStore(session.state);
  const rt = useStore(session.runtime);
  const now = useNow(500);
  const link = s.link;
  const stationOk = link.state === 'open';
  const robotOk = rt.robotConnected ?? s.station?.robot.connected ?? false;
  const age = rt.lastHeartbeat ? Math.max(0, now - rt.lastHeartbeat) / 1000 : undefined;
  const ageClass = age === undefined ? 'bad' : age < 2.5 ? 'ok' : age < 6 ? 'warn' : 'bad';
  return (
    <div className="health" data-testid="health">
      <span className={`pill ${stationOk ? 'ok' : 'bad'}`} data-testid="station-link" data-state={link.state} title={link.state === 'closed' ? link.reason : link.state === 'refused' ? link.reason : ''}>
        <span className="dot" />
        station {link.state === 'open' ? 'connected' : link.state}
      </span>
      <span className={`pill ${robotOk ? 'ok' : 'bad'}`} data-testid="robot-link" data-state={robotOk ? 'connected' : 'disconnected'} title={s.station?.robot.last_event}>
        <span className="dot" />
        robot {s.station?.robot.name || ''} {robotOk ? 'connected' : s.station?.robot.configured === false ? 'not configured' : 'disconnected'}
      </span>
      <span className={`pill ${ageClass}`} data-testid="heartbeat" title="Time since the robot's last heartbeat (one a second)">
        <span className="dot" />
        heartbeat {age === undefined ? '–' : `${age.toFixed(1)} s`}
      </span>
      <span className={`role ${s.role ?? 'observer'}`} data-testid="role" title="What this client may do">
        {s.role ?? '…'}
      </span>
    </div>
  );
}

function AutonomySwitch({ session }: { session: Session }) {
  const rt = useStore(session.runtime);
  useStore(session.state);
  const can = session.can('operator') && rt.behavior !== 0;
  return (
    <div className="autonomy" data-testid="autonomy" data-level={rt.autonomy} title="The robot takes an outcome alone only when its required level is below this one">
      <span className="label">autonomy</span>
      {AUTONOMY_LEVELS.map((l) => (
        <button key={l} className={`${l} ${rt.autonomy === l ? 'current' : ''}`} disabled={!can && rt.autonomy !== l} onClick={() => can && void session.setAutonomy(l)} data-testid={`autonomy-${l}`}>
          {l}
        </button>
      ))}
    </div>
  );
}

function Main({ session }: { session: Session }) {
  const s = useStore(session.state);
  const e = useStore(session.editor);
  const rt = useStore(session.runtime);
  const [dialog, setDialog] = useState<'open' | 'saveas' | undefined>();
  const dirty = session.dirty;
  const supervisor = session.can('supervisor');
  const save = async () => {
    if (!e.file || e.mode === 'runtime') setDialog('saveas');
    else await session.save();
  };
  useEffect(() => {
    const onKey = (ev: KeyboardEvent) => {
      if ((ev.ctrlKey || ev.metaKey) && ev.key.toLowerCase() === 's') {
        ev.preventDefault();
        if (supervisor) void save();
      }
    };
    window.addEventListener('keydown', onKey);
    return () => window.removeEventListener('keydown', onKey);
  });
  useEffect(() => {
    const warn = (ev: BeforeUnloadEvent) => {
      if (session.dirty) ev.preventDefault();
    };
    window.addEventListener('beforeunload', warn);
    return () => window.removeEventListener('beforeunload', warn);
  }, [session]);
  const requests = Object.keys(rt.requests).length;
  return (
    <div className="app">
      <div className="topbar">
        <span className="brand">TANDEM</span>
        <div className="tabs">
          {(['dashboard', 'editor', 'runtime'] as const).map((v) => (
            <button key={v} className={s.view === v ? 'current' : ''} onClick={() => session.setView(v)} data-testid={`tab-${v}`}>
              {v === 'dashboard' ? 'Dashboard' : v === 'editor' ? 'Editor' : 'Runtime'}
              {v === 'runtime' && requests > 0 && <span className="marker error" style={{ marginLeft: 6 }}>{requests}</span>}
            </button>
          ))}
        </div>
        <span className="file" data-testid="doc-title">
          {e.mode === 'runtime' ? '✎ running: ' : ''}
          {e.history.present.name || 'untitled'} {e.file ? <span className="mono">({e.file})</span> : null}
          {dirty && <span className="dirty"> ● unsaved</span>}
        </span>
        <button className="tool" onClick={() => session.newBehavior()} data-testid="new">
          New
        </button>
        <button className="tool" onClick={() => setDialog('open')} data-testid="open">
          Open
        </button>
        <button className="tool" disabled={!supervisor} onClick={() => void save()} data-testid="save" title={supervisor ? 'Save (Ctrl+S)' : 'Saving needs the supervisor role'}>
          Save
        </button>
        <button className="tool" disabled={!supervisor} onClick={() => setDialog('saveas')} data-testid="saveas">
          Save as
        </button>
        <span className="spacer" />
        <AutonomySwitch session={session} />
        <Health session={session} />
        <button className="tool" onClick={() => session.logout()} title="Forget the token">
          Log out
        </button>
      </div>
      <div className="main">
        <ErrorBoundary name={s.view} key={s.view}>
          {s.view === 'dashboard' && <Dashboard session={session} />}
          {s.view === 'editor' && <Editor session={session} />}
          {s.view === 'runtime' && <Runtime session={session} />}
        </ErrorBoundary>
      </div>
      {dialog === 'open' && <OpenDialog session={session} onClose={() => setDialog(undefined)} />}
      {dialog === 'saveas' && <SaveAsDialog session={session} onClose={() => setDialog(undefined)} />}
      <ConflictDialog session={session} />
      <SwitchDialog session={session} />
      <div className="toasts" data-testid="toasts">
        {s.toasts.map((t) => (
          <div key={t.id} className={`toast ${t.kind}`} onClick={() => session.dismiss(t.id)} data-testid="toast" data-kind={t.kind}>
            {t.text}
          </div>
        ))}
      </div>
    </div>
  );
}
