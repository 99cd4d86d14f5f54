// Everything this browser tab knows and does: the login, the station (HTTP) and the operator link
// (WebSocket), the state library and the behavior library, the document being edited with its
// history and live diagnostics, and the running behavior. Components read the stores and call
// the methods; nothing here depends on React.

import { StationApi, type LibraryEntry, type StationStatus, type CheckAnswer } from '../api/http';
import { LinkClient, stationSocketUrl, type Feedback, type LinkState, type Message, type Role } from '../api/link';
import * as doc from '../model/document';
import { diffDocuments, type DocumentDiff } from '../model/diff';
import { canRedo, canUndo, push, redo, startHistory, undo, type History } from '../model/history';
import type { Resolver } from '../model/interface';
import { activeLeaves, apply, deepest, initialRuntime, logLine, setStructure, type RuntimeState } from '../model/runtime';
import { applyTelemetry, type Telemetry } from '../model/site';
import type { AutonomyLevel, BehaviorDocument, Diagnostic, Json, StateLibrary } from '../model/types';
import { Store } from './store';

export type View = 'dashboard' | 'editor' | 'runtime';

export interface Toast {
  id: number;
  kind: 'info' | 'success' | 'warning' | 'error';
  text: string;
}

export interface Conflict {
  file: string;
  mine: BehaviorDocument;
  theirs?: { version: string; text: string; document?: BehaviorDocument; exists: boolean };
  savedAs?: string;
  diff?: DocumentDiff;
  message: string;
  /** a save as onto an existing file: there is nothing to reload */
  creating: boolean;
}

export interface SwitchPreview {
  base: BehaviorDocument;
  next: BehaviorDocument;
  check?: CheckAnswer;
  checkError?: string;
  diff: DocumentDiff;
  /** locked states of B that B' lacks or changed the implementation of */
  lockProblems: string[];
  phase: 'review' | 'sending' | 'failed';
  result?: string;
}

export interface EditorState {
  history: History<BehaviorDocument>;
  file?: string;
  version?: string;
  saved?: string; // JSON of the version last opened or saved
  path: doc.ContainerPath;
  selection: string[]; // node ids of the open container
  diagnostics: Diagnostic[];
  checked?: CheckAnswer;
  checking: boolean;
  checkError?: string;
  mode: 'library' | 'runtime';
  /** runtime modification: the running version B this edit started from */
  runtimeBase?: { behavior: number; document: BehaviorDocument };
  /** the state the runtime modification locked itself: unlocked after the switch */
  autoLocked?: string;
  conflict?: Conflict;
  switchPreview?: SwitchPreview;
  clipboard?: doc.Clipboard;
  /** bumps when the canvas should fit the view */
  fitRequest: number;
  /** the last fit was asked for (Fit): all of a large container, not only its top */
  fitAll?: boolean;
  /** a state to put in view and select after navigation */
  focusNode?: string;
  /** a node to scroll into view (a state just added) */
  reveal?: { id: string; stamp: number };
}

export interface SessionState {
  token?: string;
  view: View;
  role?: Role;
  link: LinkState;
  station?: StationStatus;
  stationReachable: boolean;
  states?: StateLibrary;
  library: LibraryEntry[];
  behaviors: Map<string, BehaviorDocument>;
  toasts: Toast[];
  userdata: Record<string, { found: boolean; value?: Json; at: number; error?: string }>;
}

const TOKEN_KEY = 'tandem.token';

export function roleAtLeast(role: Role | undefined, needed: Role): boolean {
  const rank = { observer: 0, operator: 1, supervisor: 2 } as const;
  return role !== undefined && rank[role] >= rank[needed];
}

export class Session {
  readonly state = new Store<SessionState>({
    view: 'editor',
    link: { state: 'connecting', attempt: 0 },
    stationReachable: false,
    library: [],
    behaviors: new Map(),
    toasts: [],
    userdata: {},
  });
  readonly editor = new Store<EditorState>(this.freshEditor(doc.newDocument()));
  readonly runtime = new Store<RuntimeState>(initialRuntime());
  /** The outcome of the last switch, shown above the running behavior. */
  readonly lastSwitch = new Store<{ ok: boolean; text: string; at: number } | undefined>(undefined);
  /** The latest value of each telemetry topic the robot publishes (the simulated site's, ...). */
  readonly telemetry = new Store<Telemetry>({});
  api?: StationApi;
  link?: LinkClient;
  private toastId = 0;
  private checkTimer?: ReturnType<typeof setTimeout>;
  private checkSeq = 0;
  private statusTimer?: ReturnType<typeof setInterval>;
  private fetchingStructure = false;

  constructor(private readonly base = '') {
    this.editor.subscribe(() => this.scheduleCheck());
  }

  // ------------------------------------------------------------------------------------------
  // Login

  restoreLogin(): boolean {
    const token = sessionStorage.getItem(TOKEN_KEY) ?? localStorage.getItem(TOKEN_KEY);
    if (token) this.login(token, false);
    return Boolean(token);
  }

  login(token: string, remember: boolean) {
    this.logout(false);
    sessionStorage.setItem(TOKEN_KEY, token);
    if (remember) localStorage.setItem(TOKEN_KEY, token);
    this.api = new StationApi(token, this.base);
    this.state.update({ token });
    this.link = new LinkClient(stationSocketUrl(window.location), token, {
      onMessage: (m) => this.onMessage(m),
      onState: (s) => this.onLinkState(s),
    });
    this.link.connect();
    void this.loadStates();
    void this.refreshLibrary();
    void this.loadTelemetry();
    void this.pollStatus();
    this.statusTimer = setInterval(() => void this.pollStatus(), 2000);
  }

  logout(forget = true) {
    this.link?.stop();
    this.link = undefined;
    if (this.statusTimer) clearInterval(this.statusTimer);
    if (forget) {
      sessionStorage.removeItem(TOKEN_KEY);
      localStorage.removeItem(TOKEN_KEY);
      this.state.update({ token: undefined, role: undefined });
    }
  }

  setView(view: View) {
    this.state.update({ view });
  }

  toast(kind: Toast['kind'], text: string, ms = kind === 'error' ? 8000 : 4000) {
    const id = ++this.toastId;
    this.state.set((s) => ({ ...s, toasts: [...s.toasts.slice(-4), { id, kind, text }] }));
    setTimeout(() => this.dismiss(id), ms);
    if (kind === 'error' || kind === 'warning') this.runtime.set((r) => logLine(r, kind === 'error' ? 'error' : 'warning', text, 'ui'));
  }

  dismiss(id: number) {
    this.state.set((s) => ({ ...s, toasts: s.toasts.filter((t) => t.id !== id) }));
  }

  get role(): Role | undefined {
    return this.state.get().role;
  }

  can(needed: Role): boolean {
    return roleAtLeast(this.role, needed);
  }

  // ------------------------------------------------------------------------------------------
  // The station

  private async pollStatus() {
    if (!this.api) return;
    const r = await this.api.status();
    if (r.ok) {
      this.state.update({ station: r.body, stationReachable: true });
      this.runtime.set((s) => (s.robotConnected === r.body.robot.connected ? s : { ...s, robotConnected: r.body.robot.connected }));
    } else {
      this.state.update({ stationReachable: false });
      if (r.status === 401) this.toast('error', 'the station refuses this token: log in again');
    }
  }

  private onLinkState(s: LinkState) {
    this.state.update({ link: s, role: s.state === 'open' ? s.role : this.state.get().role });
    if (s.state === 'open') {
      void this.attach();
    } else if (s.state === 'refused') {
      this.toast('error', `the station refused this client: ${s.reason}`);
    }
  }

  async attach() {
    if (!this.link) return;
    const f = await this.link.send({ type: 'attach' });
    if (!f.accepted) this.toast('warning', `attach: ${f.reason}`);
  }

  private onMessage(m: Message) {
    if (m.type === 'feedback') return;
    if (m.type === 'userdata') {
      const key = `${m.path}|${m.key}`;
      this.state.set((s) => ({ ...s, userdata: { ...s.userdata, [key]: { found: Boolean(m.found), value: m.value as Json, at: Date.now() } } }));
      return;
    }
    if (m.type === 'structure') return;
    if (m.type === 'telemetry') {
      this.telemetry.set((t) => applyTelemetry(t, m));
      return;
    }
    const { state, effects } = apply(this.runtime.get(), m);
    this.runtime.set(state);
    if (effects.sync && this.link) void this.link.send({ type: 'sync' });
    if (effects.structure) void this.fetchStructure();
    if (m.type === 'status' && (m.status === 'started' || m.status === 'switched')) this.state.update({ userdata: {} });
  }

  async fetchStructure() {
    if (!this.api || this.fetchingStructure) return;
    this.fetchingStructure = true;
    try {
      for (let attempt = 0; attempt < 10; attempt++) {
        const r = await this.api.structure();
        const wanted = this.runtime.get().behavior;
        if (r.ok && (wanted === 0 || r.body.behavior === wanted)) {
          this.runtime.set((s) => ({ ...setStructure(s, r.body.behavior, r.body.nodes), hash: s.hash || r.body.hash }));
          this.structureDocument = r.body.document;
          this.runtime.set((s) => ({ ...s }));
          return;
        }
        await new Promise((res) => setTimeout(res, 300));
      }
    } finally {
      this.fetchingStructure = false;
    }
  }

  /** The document of the running version, as the station knows it. */
  structureDocument?: BehaviorDocument;

  /** The station's latest telemetry; a topic the WebSocket brought meanwhile is newer and stays. */
  async loadTelemetry() {
    if (!this.api) return;
    const r = await this.api.telemetry();
    if (r.ok) this.telemetry.set((t) => ({ ...r.body, ...t }));
  }

  async loadStates() {
    if (!this.api) return;
    const r = await this.api.states();
    if (r.ok) this.state.update({ states: r.body });
  }

  async refreshLibrary() {
    if (!this.api) return;
    const r = await this.api.library();
    if (r.ok) {
      this.state.update({ library: r.body.files });
      await this.loadEmbedded();
    }
  }

  /** Embedded behaviors: every behavior of the library, read once each (for interfaces and parameters). */
  async loadEmbedded(names?: string[]) {
    if (!this.api) return;
    const cache = this.state.get().behaviors;
    const wanted = this.state
      .get()
      .library.filter((e) => e.ok && e.name && !cache.has(e.name) && (!names || names.includes(e.name)));
    if (!wanted.length) return;
    const read = await Promise.all(wanted.map((e) => this.api!.read(e.file)));
    const next = new Map(cache);
    for (const r of read) if (r.ok && r.body.document) next.set(r.body.document.name, r.body.document);
    this.state.update({ behaviors: next });
  }

  resolver(d: BehaviorDocument = this.document): Resolver {
    const s = this.state.get();
    return { library: s.states, behaviors: s.behaviors, parameters: d.parameters ?? [] };
  }

  // ------------------------------------------------------------------------------------------
  // The editor

  private freshEditor(d: BehaviorDocument, extra: Partial<EditorState> = {}): EditorState {
    return {
      history: startHistory(d),
      path: [],
      selection: [],
      diagnostics: [],
      checking: false,
      mode: 'library',
      // a document opened in the editor already shown gets its view fitted too
      fitRequest: (this.editor?.get().fitRequest ?? 0) + 1,
      saved: JSON.stringify(d),
      ...extra,
    };
  }

  get document(): BehaviorDocument {
    return this.editor.get().history.present;
  }

  get dirty(): boolean {
    const e = this.editor.get();
    return e.saved !== JSON.stringify(e.history.present);
  }

  /** Applies an edit to the document; a refused edit says why and changes nothing. */
  edit(change: (d: BehaviorDocument) => BehaviorDocument, group?: string): boolean {
    try {
      const next = change(this.document);
      this.editor.set((e) => ({ ...e, history: push(e.history, next, group) }));
      return true;
    } catch (err) {
      if (err instanceof doc.EditError) {
        this.toast('warning', err.message);
        return false;
      }
      throw err;
    }
  }

  undo() {
    const e = this.editor.get();
    if (!canUndo(e.history)) return;
    this.editor.set({ ...e, history: undo(e.history), ...this.keepPath(undo(e.history).present) });
  }

  redo() {
    const e = this.editor.get();
    if (!canRedo(e.history)) return;
    this.editor.set({ ...e, history: redo(e.history), ...this.keepPath(redo(e.history).present) });
  }

  /** After undo/redo the open container may be gone: go up to the deepest that exists. */
  private keepPath(d: BehaviorDocument): Partial<EditorState> {
    let path = this.editor.get().path;
    while (path.length && !doc.hasContainer(d, path)) path = path.slice(0, -1);
    return { path };
  }

  revealNode(id: string) {
    this.editor.set((e) => ({ ...e, reveal: { id, stamp: (e.reveal?.stamp ?? 0) + 1 } }));
  }

  select(ids: string[]) {
    const e = this.editor.get();
    if (JSON.stringify(e.selection) === JSON.stringify(ids)) return;
    this.editor.set({ ...e, selection: ids });
  }

  openContainer(path: doc.ContainerPath, focus?: string) {
    if (!doc.hasContainer(this.document, path)) return;
    this.editor.set((e) => ({ ...e, path, selection: focus ? ['s:' + focus] : [], fitRequest: e.fitRequest + 1, fitAll: false, focusNode: focus }));
  }

  fitView() {
    this.editor.set((e) => ({ ...e, fitRequest: e.fitRequest + 1, fitAll: true }));
  }

  /** Clicking a diagnostic: open the container of the state it names and select the state. */
  reveal(path: string) {
    const d = this.document;
    if (!path || path === '/') {
      this.openContainer([]);
      if (!path) this.setView('dashboard');
      return;
    }
    const c = doc.deepestContainer(d, path);
    const parts = doc.splitPath(path);
    const name = parts[c.length];
    this.setView('editor');
    this.openContainer(c, name);
  }

  private scheduleCheck() {
    const e = this.editor.get();
    if (e.history.present === this.lastChecked) return;
    this.lastChecked = e.history.present;
    if (this.checkTimer) clearTimeout(this.checkTimer);
    this.checkTimer = setTimeout(() => void this.check(), 250);
  }
  private lastChecked?: BehaviorDocument;

  async check(): Promise<CheckAnswer | undefined> {
    if (!this.api) return undefined;
    const seq = ++this.checkSeq;
    const d = this.document;
    this.editor.update({ checking: true });
    const r = await this.api.check(d);
    if (seq !== this.checkSeq) return r.ok ? r.body : undefined;
    if (r.ok) {
      this.editor.update({ checking: false, diagnostics: r.body.diagnostics, checked: r.body, checkError: undefined });
      return r.body;
    }
    this.editor.update({ checking: false, checkError: r.body.error ?? `check failed (${r.status})` });
    return undefined;
  }

  private confirmDiscard(): boolean {
    return !this.dirty || window.confirm('This behavior has unsaved changes. Discard them?');
  }

  newBehavior() {
    if (!this.confirmDiscard()) return;
    this.editor.set(this.freshEditor(doc.newDocument('New Behavior', this.state.get().station?.clients?.length ? '' : '')));
    this.setView('dashboard');
  }

  async open(file: string): Promise<boolean> {
    if (!this.api) return false;
    if (!this.confirmDiscard()) return false;
    const r = await this.api.read(file);
    if (!r.ok) {
      this.toast('error', `cannot open ${file}: ${r.body.error ?? r.status}`);
      return false;
    }
    if (!r.body.document) {
      const first = r.body.diagnostics[0];
      this.toast('error', `${file} does not read: ${first ? first.message : 'unknown error'}`);
      return false;
    }
    this.editor.set(this.freshEditor(r.body.document, { file, version: r.body.version }));
    const used = doc.allStates(r.body.document).filter((s) => s.entry.behavior).map((s) => s.entry.behavior!);
    if (used.length) void this.loadEmbedded(used);
    this.toast('info', `opened ${file}`);
    return true;
  }

  async save(): Promise<boolean> {
    const e = this.editor.get();
    if (!e.file) return false; // the UI asks for a name (save as)
    return this.write(e.file, e.version, false);
  }

  async saveAs(file: string): Promise<boolean> {
    if (!file.endsWith('.yaml') && !file.endsWith('.yml')) file += '.yaml';
    return this.write(file, undefined, true);
  }

  private async write(file: string, base: string | undefined, creating: boolean): Promise<boolean> {
    if (!this.api) return false;
    const mine = this.document;
    const r = await this.api.write(file, mine, base);
    if (r.ok) {
      this.editor.set((e) => ({ ...e, file, version: r.body.version, saved: JSON.stringify(mine), mode: e.mode === 'runtime' ? e.mode : 'library', conflict: undefined }));
      this.toast('success', `saved ${file}`);
      void this.refreshLibrary();
      return true;
    }
    if (r.status === 409) {
      const current = r.body.current;
      let theirsDoc: BehaviorDocument | undefined;
      if (current?.exists) {
        const read = await this.api.read(file);
        if (read.ok && read.body.version === current.version) theirsDoc = read.body.document;
      }
      this.editor.update({
        conflict: {
          file,
          mine,
          theirs: current ? { version: current.version, text: current.text, exists: current.exists, document: theirsDoc } : undefined,
          savedAs: r.body.sent?.saved_as,
          diff: theirsDoc ? diffDocuments(theirsDoc, mine) : undefined,
          message: r.body.error ?? 'the file changed on disk',
          creating,
        },
      });
      return false;
    }
    const first = r.body.diagnostics?.[0];
    this.toast('error', `not saved: ${r.body.error ?? r.status}${first ? ` (${first.message})` : ''}`);
    return false;
  }

  /** Reload: their version into the editor; mine stays on disk beside the file and in the undo history. */
  resolveReload() {
    const c = this.editor.get().conflict;
    if (!c?.theirs?.document) return;
    const theirs = c.theirs.document;
    this.editor.set((e) => ({
      ...e,
      history: push(e.history, theirs),
      file: c.file,
      version: c.theirs!.version,
      saved: JSON.stringify(theirs),
      conflict: undefined,
      ...this.keepPath(theirs),
    }));
    this.toast('info', `reloaded ${c.file}${c.savedAs ? `; your version is kept as ${c.savedAs} (and Undo brings it back)` : ''}`);
  }

  /** Overwrite: their version is first kept beside the file (as the station keeps every refused
   *  write), then mine replaces it. */
  async resolveOverwrite(): Promise<boolean> {
    const c = this.editor.get().conflict;
    if (!c || !this.api) return false;
    let kept = '';
    if (c.theirs?.exists) {
      // A write against a version that is not on disk is refused and kept beside the file as
      // FILE.conflict-VERSION (docs/ocs.md): that is where their text goes before it is replaced.
      const keep = await this.api.writeText(c.file, c.theirs.text, 'keep-' + c.theirs.version);
      kept = keep.status === 409 ? keep.body.sent?.saved_as ?? '' : '';
      if (!kept) {
        this.toast('error', `could not keep their version beside ${c.file}: nothing was overwritten`);
        return false;
      }
    }
    this.editor.update({ conflict: undefined });
    const ok = await this.write(c.file, c.theirs?.exists ? c.theirs.version : undefined, c.creating);
    if (ok && kept) this.toast('info', `their version of ${c.file} is kept as ${kept}`);
    return ok;
  }

  cancelConflict() {
    this.editor.update({ conflict: undefined });
  }

  // ------------------------------------------------------------------------------------------
  // Runtime control

  private async command(message: Message, what: string): Promise<Feedback | undefined> {
    if (!this.link) return undefined;
    const f = await this.link.send(message);
    if (!f.accepted) this.toast('error', `${what}: ${f.reason}`);
    return f;
  }

  async start(file: string, parameters: Record<string, Json>, autonomy: AutonomyLevel | undefined): Promise<boolean> {
    if (!this.api) return false;
    const r = await this.api.start(file, parameters, autonomy);
    if (r.ok && r.body.accepted) {
      this.toast('success', `started ${file}`);
      return true;
    }
    const first = r.body.diagnostics?.[0];
    this.toast('error', `start refused: ${r.body.reason || r.body.error || r.status}${first ? ` (${first.path}: ${first.message})` : ''}`);
    return false;
  }

  confirm(path: string, outcome: string) {
    return this.command({ type: 'confirm', path, outcome }, `confirm ${outcome}`);
  }
  force(path: string, outcome: string) {
    return this.command({ type: 'force', path, outcome }, `force ${outcome}`);
  }
  setAutonomy(level: AutonomyLevel) {
    return this.command({ type: 'autonomy', level }, `autonomy ${level}`);
  }
  pause() {
    return this.command({ type: 'pause' }, 'pause');
  }
  resume() {
    return this.command({ type: 'resume' }, 'resume');
  }
  repeat(path: string) {
    return this.command({ type: 'repeat', path }, 'repeat');
  }
  preempt() {
    return this.command({ type: 'preempt' }, 'preempt');
  }
  lock(path: string) {
    return this.command({ type: 'lock', path }, `lock ${path}`);
  }
  unlock(path: string) {
    return this.command({ type: 'unlock', path }, `unlock ${path}`);
  }
  answerInput(path: string, value: Json) {
    return this.command({ type: 'input', path, value }, 'input');
  }

  async readUserdata(path: string, key: string) {
    if (!this.link) return;
    const f = await this.link.send({ type: 'get_userdata', path, key });
    const id = `${path}|${key}`;
    if (f.reply && f.reply.type === 'userdata') {
      const r = f.reply;
      this.state.set((s) => ({ ...s, userdata: { ...s.userdata, [id]: { found: Boolean(r.found), value: r.value as Json, at: Date.now() } } }));
    } else if (!f.accepted) {
      this.state.set((s) => ({ ...s, userdata: { ...s.userdata, [id]: { found: false, at: Date.now(), error: f.reason } } }));
    }
  }

  /** Runtime modification: the running version into the editor, to be changed and switched to. */
  /** `lock`: the state to lock when nothing is locked yet (else the active state). */
  async editRunning(lock?: string): Promise<boolean> {
    if (!this.confirmDiscard()) return false;
    await this.fetchStructure();
    const d = this.structureDocument;
    const rt = this.runtime.get();
    if (!d || rt.behavior === 0) {
      this.toast('error', 'the station does not know the running version yet');
      return false;
    }
    // Nothing locked yet: the active state is locked first (a switch needs a lock), and unlocked
    // again once the switch happened: lock, switch, unlock, as one action of the operator's.
    let autoLocked: string | undefined;
    if (!rt.locked.length) {
      const leaf = lock ?? (rt.focus && rt.active.includes(rt.focus) && rt.focus !== '/' ? rt.focus : deepest(activeLeaves(rt.active).filter((p) => p !== '/')));
      if (!leaf) {
        this.toast('error', 'no active state to lock');
        return false;
      }
      const f = await this.lock(leaf);
      if (!f?.accepted) return false;
      autoLocked = leaf;
    }
    const locked = this.runtime.get().locked.length ? this.runtime.get().locked : autoLocked ? [autoLocked] : [];
    const entry = this.state.get().library.find((e) => e.name === d.name);
    const lockedLeaf = locked[locked.length - 1];
    const path = lockedLeaf ? doc.deepestContainer(d, lockedLeaf) : [];
    this.editor.set(
      this.freshEditor(d, {
        mode: 'runtime',
        runtimeBase: { behavior: rt.behavior, document: d },
        autoLocked,
        file: entry?.file,
        version: undefined,
        path,
        selection: lockedLeaf ? ['s:' + doc.splitPath(lockedLeaf)[path.length]] : [],
      }),
    );
    this.setView('editor');
    return true;
  }

  leaveRuntimeEdit() {
    // left without switching: what the modification locked itself is unlocked again
    const unlock = this.editor.get().autoLocked;
    this.editor.update({ mode: 'library', runtimeBase: undefined, switchPreview: undefined, autoLocked: undefined });
    this.setView('runtime');
    if (unlock) void this.unlock(unlock);
  }

  /** The switch button: the checker's verdict and the diff B -> B', before anything is sent. */
  async prepareSwitch() {
    const e = this.editor.get();
    const base = e.runtimeBase?.document ?? this.structureDocument;
    if (!base) return;
    const next = this.document;
    const locked = this.runtime.get().locked;
    const lockProblems: string[] = [];
    for (const p of locked) {
      const a = doc.stateAt(base, p)?.entry;
      const b = doc.stateAt(next, p)?.entry;
      if (p === '/') continue;
      if (!b) lockProblems.push(`the locked state ${p} is not in the new version`);
      else if (a && (a.implementation !== b.implementation || a.behavior !== b.behavior || a.container !== b.container)) {
        lockProblems.push(`the locked state ${p} has another implementation in the new version`);
      }
    }
    if (!locked.length) lockProblems.push('nothing is locked: lock the running state before switching');
    const preview: SwitchPreview = { base, next, diff: diffDocuments(base, next), lockProblems, phase: 'review' };
    this.editor.update({ switchPreview: preview });
    const r = this.api ? await this.api.check(next) : undefined;
    this.editor.set((s) =>
      s.switchPreview && s.switchPreview.next === next
        ? { ...s, switchPreview: { ...s.switchPreview, check: r?.ok ? r.body : undefined, checkError: r && !r.ok ? r.body.error : undefined } }
        : s,
    );
  }

  async sendSwitch(): Promise<boolean> {
    const p = this.editor.get().switchPreview;
    if (!p || !this.api) return false;
    this.editor.update({ switchPreview: { ...p, phase: 'sending' } });
    const r = await this.api.switchTo(p.next);
    const ok = r.ok && Boolean(r.body.accepted);
    const result = ok
      ? `switched: the robot runs the new version (behavior ${r.body.behavior}, ${r.body.operations} patch operation${r.body.operations === 1 ? '' : 's'})`
      : `not switched: ${r.body.reason || r.body.error || 'status ' + r.status}${r.body.diagnostics?.length ? ' — ' + r.body.diagnostics.map((d) => `${d.path}: ${d.message}`).join('; ') : ''}`;
    this.runtime.set((s) => logLine(s, ok ? 'info' : 'error', result, 'ui'));
    if (!ok) {
      this.editor.update({ switchPreview: { ...p, phase: 'failed', result } });
      return false;
    }
    // Switched: back to the running behavior, the result above it. The document in the editor is
    // what runs now: nothing of it is lost when it is replaced.
    const unlock = this.editor.get().autoLocked;
    this.editor.set((e) => ({ ...e, runtimeBase: { behavior: Number(r.body.behavior ?? 0), document: p.next }, saved: JSON.stringify(p.next), switchPreview: undefined, autoLocked: undefined }));
    this.lastSwitch.set({ ok: true, text: result + (unlock ? `; ${unlock} unlocked` : ''), at: Date.now() });
    this.leaveRuntimeEdit();
    void this.fetchStructure();
    if (unlock) await this.unlock(unlock);
    return true;
  }

  closeSwitch() {
    this.editor.update({ switchPreview: undefined });
  }
}
