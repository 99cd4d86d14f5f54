// Dialogs: a confirmation, open from the library, save as, a save conflict (reload or overwrite;
// neither version is lost) and the switch B -> B' (the checker's verdict and the diff first).

import { useEffect, useState, type ReactNode } from 'react';
import { fileNameFor } from '../model/document';
import { formatDiff, type DocumentDiff } from '../model/diff';
import type { Session } from '../app/session';
import { useStore } from '../app/store';

export function Dialog(props: { title: string; children: ReactNode; onClose: () => void; testId?: string }) {
  useEffect(() => {
    const onKey = (e: KeyboardEvent) => e.key === 'Escape' && props.onClose();
    window.addEventListener('keydown', onKey);
    return () => window.removeEventListener('keydown', onKey);
  }, [props]);
  return (
    <div className="overlay" onMouseDown={(e) => e.target === e.currentTarget && props.onClose()}>
      <div className="dialog" role="dialog" aria-label={props.title} data-testid={props.testId}>
        <h2>{props.title}</h2>
        {props.children}
      </div>
    </div>
  );
}

export function ConfirmDialog(props: { title: string; text: string; action: string; danger?: boolean; onConfirm: () => void; onCancel: () => void }) {
  return (
    <Dialog title={props.title} onClose={props.onCancel} testId="confirm-dialog">
      <p>{props.text}</p>
      <div className="buttons">
        <button onClick={props.onCancel} data-testid="confirm-cancel">
          Cancel
        </button>
        <button className={props.danger ? 'danger' : 'primary'} onClick={props.onConfirm} autoFocus data-testid="confirm-ok">
          {props.action}
        </button>
      </div>
    </Dialog>
  );
}

export function OpenDialog({ session, onClose }: { session: Session; onClose: () => void }) {
  const s = useStore(session.state);
  useEffect(() => void session.refreshLibrary(), [session]);
  return (
    <Dialog title="Open a behavior" onClose={onClose} testId="open-dialog">
      <div className="filelist">
        {s.library.length === 0 && <div className="empty">The library ({s.station?.library.directory}) has no behaviors yet.</div>}
        {s.library.map((f) => (
          <div
            key={f.file}
            className="file"
            data-testid={`open-${f.file}`}
            onClick={async () => {
              if (await session.open(f.file)) onClose();
            }}
          >
            <div>
              <b>{f.name ?? f.file}</b> <span className="mono hint">{f.file}</span>
              {f.description && <div className="hint">{f.description}</div>}
              {!f.ok && <div className="err">does not read: {f.diagnostics?.[0]?.message}</div>}
            </div>
            <div className="hint">{(f.tags ?? []).join(', ')}</div>
          </div>
        ))}
      </div>
      <div className="buttons">
        <button onClick={onClose}>Close</button>
      </div>
    </Dialog>
  );
}

export function SaveAsDialog({ session, onClose }: { session: Session; onClose: () => void }) {
  const e = useStore(session.editor);
  const [file, setFile] = useState(e.file ?? fileNameFor(e.history.present.name));
  const valid = /^[A-Za-z0-9_][A-Za-z0-9._-]*(\.ya?ml)?$/.test(file);
  return (
    <Dialog title="Save as" onClose={onClose} testId="saveas-dialog">
      <p className="hint">A file of the station's behavior library (letters, digits, '.', '_', '-'; .yaml).</p>
      <input
        value={file}
        onChange={(ev) => setFile(ev.target.value)}
        style={{ width: '100%' }}
        data-testid="saveas-file"
        autoFocus
        onKeyDown={async (ev) => {
          if (ev.key === 'Enter' && valid && (await session.saveAs(file))) onClose();
        }}
      />
      <div className="buttons">
        <button onClick={onClose}>Cancel</button>
        <button
          className="primary"
          disabled={!valid}
          data-testid="saveas-ok"
          onClick={async () => {
            if (await session.saveAs(file)) onClose();
            else if (session.editor.get().conflict) onClose();
          }}
        >
          Save
        </button>
      </div>
    </Dialog>
  );
}

function DiffList({ diff, testId }: { diff: DocumentDiff; testId?: string }) {
  const lines = formatDiff(diff);
  return (
    <div className="difflist" data-testid={testId}>
      {lines.length === 0 && <div>(no difference)</div>}
      {lines.map((l, i) => (
        <div key={i} className={l.startsWith('+') ? 'added' : l.startsWith('−') ? 'removed' : 'changed'}>
          {l}
        </div>
      ))}
    </div>
  );
}

export function ConflictDialog({ session }: { session: Session }) {
  const e = useStore(session.editor);
  const c = e.conflict;
  const [busy, setBusy] = useState(false);
  if (!c) return null;
  return (
    <Dialog title={c.creating && c.theirs?.exists ? `${c.file} exists already` : `${c.file} changed on disk`} onClose={() => session.cancelConflict()} testId="conflict-dialog">
      <p>{c.message}</p>
      {c.savedAs && (
        <p>
          Your version is safe: the station kept it as <code>{c.savedAs}</code>.
        </p>
      )}
      {c.diff && (
        <>
          <h3>From the version on disk to yours</h3>
          <DiffList diff={c.diff} testId="conflict-diff" />
        </>
      )}
      <div className="buttons">
        <button onClick={() => session.cancelConflict()} data-testid="conflict-cancel">
          Cancel (keep editing)
        </button>
        {!c.creating && c.theirs?.document && (
          <button onClick={() => session.resolveReload()} data-testid="conflict-reload" title="Open the version on disk; Undo brings yours back">
            Reload theirs
          </button>
        )}
        <button
          className="danger"
          disabled={busy}
          data-testid="conflict-overwrite"
          title="Their version is kept beside the file first"
          onClick={async () => {
            setBusy(true);
            await session.resolveOverwrite();
            setBusy(false);
          }}
        >
          Overwrite with mine
        </button>
      </div>
    </Dialog>
  );
}

export function SwitchDialog({ session }: { session: Session }) {
  const e = useStore(session.editor);
  const rt = useStore(session.runtime);
  const p = e.switchPreview;
  if (!p) return null;
  const errors = p.check?.diagnostics.filter((x) => x.severity === 'error') ?? [];
  const warnings = p.check?.diagnostics.filter((x) => x.severity === 'warning') ?? [];
  const blocked = !p.check || !p.check.ok || p.lockProblems.length > 0 || p.diff.changes.length === 0;
  return (
    <Dialog title={`Switch '${p.base.name}' to the new version`} onClose={() => p.phase !== 'sending' && session.closeSwitch()} testId="switch-dialog">
      {p.phase === 'failed' ? (
        <div className="verdict bad" data-testid="switch-result">
          {p.result}
        </div>
      ) : !p.check && !p.checkError ? (
        <div className="verdict wait">The checker is looking at the new version…</div>
      ) : p.checkError ? (
        <div className="verdict bad">The checker could not run: {p.checkError}</div>
      ) : p.check!.ok ? (
        <div className="verdict ok" data-testid="switch-verdict">
          ✔ The checker accepts the new version{warnings.length ? ` (${warnings.length} warning${warnings.length === 1 ? '' : 's'})` : ''}.
        </div>
      ) : (
        <div className="verdict bad" data-testid="switch-verdict">
          ✖ The checker finds {errors.length} error{errors.length === 1 ? '' : 's'}: the robot would refuse it.
          {errors.slice(0, 5).map((x, i) => (
            <div key={i} style={{ fontWeight: 400 }}>
              {x.path}: {x.message}
            </div>
          ))}
        </div>
      )}
      {p.lockProblems.map((x) => (
        <div key={x} className="verdict bad">
          {x}
        </div>
      ))}
      <div className="hint">Locked now: {rt.locked.length ? rt.locked.join(', ') : 'nothing'}</div>
      <h3>What changes (B → B')</h3>
      <DiffList diff={p.diff} testId="switch-diff" />
      <div className="buttons">
        <button disabled={p.phase === 'sending'} onClick={() => session.closeSwitch()} data-testid="switch-close">
          {p.phase === 'failed' ? 'Close' : 'Cancel'}
        </button>
        <button className="primary" disabled={blocked || p.phase !== 'review' || !session.can('supervisor')} onClick={() => void session.sendSwitch()} data-testid="switch-send" autoFocus>
          {p.phase === 'sending' ? 'Switching…' : 'Switch now'}
        </button>
      </div>
    </Dialog>
  );
}
