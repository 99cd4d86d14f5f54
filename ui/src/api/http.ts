// The station's HTTP API (tandem ocs, docs/ocs.md): every route takes "Authorization: Bearer TOKEN";
// the token's role decides what it may do. Answers are returned, never thrown: a 409 (conflict,
// refused) or 422 (invalid) carries what the editor needs to tell the operator.

import type { BehaviorDocument, Diagnostic, Json, StateLibrary } from '../model/types';
import type { StructureNode } from '../model/runtime';

export interface Answer<T> {
  ok: boolean;
  status: number;
  body: T & { error?: string; diagnostics?: Diagnostic[] };
  /** a network failure: the station could not be reached at all */
  unreachable?: boolean;
}

export interface LibraryEntry {
  file: string;
  version: string;
  ok: boolean;
  name?: string;
  hash?: string;
  description?: string;
  tags?: string[];
  diagnostics?: Diagnostic[];
}

export interface LibraryFile {
  file: string;
  version: string;
  text: string;
  ok: boolean;
  name?: string;
  hash?: string;
  document?: BehaviorDocument;
  diagnostics: Diagnostic[];
}

export interface WriteAnswer {
  file: string;
  status?: string;
  version?: string;
  hash?: string;
  current?: { exists: boolean; version: string; text: string };
  sent?: { version: string; saved_as: string };
}

export interface CheckAnswer {
  ok: boolean;
  errors: number;
  warnings: number;
  diagnostics: Diagnostic[];
  name?: string;
  hash?: string;
}

export interface FeedbackAnswer {
  command?: number;
  accepted?: boolean;
  reason?: string;
  behavior?: number;
  hash?: string;
  sent?: string;
  operations?: number;
  patch?: Json[];
  reply?: Record<string, Json>;
}

export interface StationStatus {
  station: string;
  protocol: number;
  robot: { configured: boolean; url?: string; connected: boolean; name: string; session: number; role: string; last_event: string; refused?: string; restarts?: number };
  clients: { session: number; user: string; role: string; client: string; encoding: string; peer: string }[];
  mirror: { attached: boolean; running: boolean; behavior: number; name: string; in_sync: boolean; resyncs: number; structure_known: boolean };
  library: { directory: string };
}

export interface StructureAnswer {
  behavior: number;
  hash: string;
  name: string;
  running: boolean;
  document: BehaviorDocument;
  nodes: StructureNode[];
  missing: string[];
}

export class StationApi {
  constructor(
    public token: string,
    public base = '',
  ) {}

  async request<T>(method: string, path: string, body?: unknown): Promise<Answer<T>> {
    const headers: Record<string, string> = { Authorization: `Bearer ${this.token}`, Accept: 'application/json' };
    if (body !== undefined) headers['Content-Type'] = 'application/json';
    let response: Response;
    try {
      response = await fetch(this.base + path, { method, headers, body: body === undefined ? undefined : JSON.stringify(body), cache: 'no-store' });
    } catch (e) {
      return { ok: false, status: 0, unreachable: true, body: { error: `the station cannot be reached: ${(e as Error).message}` } as T & { error: string } };
    }
    let parsed: unknown = {};
    const text = await response.text();
    try {
      parsed = text ? JSON.parse(text) : {};
    } catch {
      parsed = { error: text };
    }
    return { ok: response.ok, status: response.status, body: parsed as T & { error?: string } };
  }

  status() {
    return this.request<StationStatus>('GET', '/api/status');
  }
  mirror() {
    return this.request<Record<string, Json>>('GET', '/api/mirror');
  }
  /** topic -> the latest value the robot published */
  telemetry() {
    return this.request<Record<string, Json>>('GET', '/api/telemetry');
  }
  structure() {
    return this.request<StructureAnswer>('GET', '/api/structure');
  }
  states() {
    return this.request<StateLibrary>('GET', '/api/states');
  }
  library() {
    return this.request<{ directory: string; files: LibraryEntry[] }>('GET', '/api/library');
  }
  read(file: string) {
    return this.request<LibraryFile>('GET', `/api/library/${encodeURIComponent(file)}`);
  }
  /** base: the version read; undefined creates a new file (refused when one exists). */
  write(file: string, document: BehaviorDocument, base: string | undefined) {
    return this.request<WriteAnswer>('PUT', `/api/library/${encodeURIComponent(file)}`, { document, base: base ?? null });
  }
  writeText(file: string, text: string, base: string | undefined) {
    return this.request<WriteAnswer>('PUT', `/api/library/${encodeURIComponent(file)}`, { text, base: base ?? null });
  }
  check(document: BehaviorDocument) {
    return this.request<CheckAnswer>('POST', '/api/check', { document });
  }
  start(file: string, parameters: Record<string, Json>, autonomy: string | undefined) {
    return this.request<FeedbackAnswer>('POST', '/api/start', { file, parameters, autonomy: autonomy ?? null });
  }
  switchTo(document: BehaviorDocument) {
    return this.request<FeedbackAnswer>('POST', '/api/switch', { document });
  }
  command(command: Record<string, Json>) {
    return this.request<FeedbackAnswer>('POST', '/api/command', command);
  }
}
