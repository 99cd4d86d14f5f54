// The operator protocol over the station's WebSocket (docs/protocol.md): hello with the token,
// welcome with this client's role, then JSON messages both ways. Every command gets exactly one
// feedback; commands wait here until it comes, are sent again after a reconnect, and are answered
// once however many copies the station answers (it deduplicates by command id).

export type Json = null | boolean | number | string | Json[] | { [key: string]: Json };
export type Message = { type: string; [field: string]: unknown };
export type Role = 'observer' | 'operator' | 'supervisor';

export interface Feedback {
  command: number;
  accepted: boolean;
  reason: string;
  /** the reply that came before the feedback (snapshot, structure, userdata) */
  reply?: Message;
}

export type LinkState =
  | { state: 'connecting'; attempt: number }
  | { state: 'open'; role: Role; robot: string; session: number }
  | { state: 'closed'; reason: string; retryInMs: number }
  | { state: 'refused'; code: string; reason: string };

export interface LinkCallbacks {
  onMessage(m: Message): void;
  onState(s: LinkState): void;
}

/** Refusals that trying again cannot fix (docs/protocol.md, section 4). */
const PERMANENT = new Set(['malformed', 'not_hello', 'version', 'token']);

interface Waiting {
  message: Message;
  resolve(f: Feedback): void;
  reply?: Message;
  sentAt: number;
  copies: number;
}

export class LinkClient {
  private ws?: WebSocket;
  private waiting = new Map<number, Waiting>();
  private counter = 0;
  private readonly high = Math.floor(Math.random() * 2 ** 21);
  private attempt = 0;
  private stopped = false;
  private timer?: ReturnType<typeof setTimeout>;
  private retransmit?: ReturnType<typeof setInterval>;
  role: Role | undefined;

  constructor(
    private readonly url: string,
    private readonly token: string,
    private readonly callbacks: LinkCallbacks,
    private readonly clientName = 'tandem-ui',
  ) {}

  /** Command ids: 21 random bits above a 32-bit counter, unique per robot, never 0, below 2^53. */
  nextId(): number {
    this.counter = (this.counter + 1) % 2 ** 32 || 1;
    return this.high * 2 ** 32 + this.counter;
  }

  connect() {
    this.stopped = false;
    this.open();
    this.retransmit ??= setInterval(() => this.resendLate(), 1000);
  }

  stop() {
    this.stopped = true;
    if (this.timer) clearTimeout(this.timer);
    if (this.retransmit) clearInterval(this.retransmit);
    this.retransmit = undefined;
    this.ws?.close();
    for (const [id, w] of this.waiting) w.resolve({ command: id, accepted: false, reason: 'this client disconnected' });
    this.waiting.clear();
  }

  get connected(): boolean {
    return this.ws?.readyState === WebSocket.OPEN && this.role !== undefined;
  }

  /** Sends a command; resolves with its feedback. */
  send(command: Message): Promise<Feedback> {
    const id = this.nextId();
    const message = { ...command, id };
    return new Promise((resolve) => {
      this.waiting.set(id, { message, resolve, sentAt: Date.now(), copies: 0 });
      if (this.connected) this.ws!.send(JSON.stringify(message));
    });
  }

  /** A message sent as is (for tests of what the station refuses). */
  sendRaw(message: Message) {
    if (this.connected) this.ws!.send(JSON.stringify(message));
  }

  private open() {
    this.role = undefined;
    this.callbacks.onState({ state: 'connecting', attempt: this.attempt });
    let ws: WebSocket;
    try {
      ws = new WebSocket(this.url);
    } catch (e) {
      this.scheduleReconnect(String(e));
      return;
    }
    this.ws = ws;
    let refused = false;
    ws.onopen = () => ws.send(JSON.stringify({ type: 'hello', version: 2, token: this.token, client: this.clientName, encoding: 'json' }));
    ws.onmessage = (event) => {
      if (typeof event.data !== 'string') return;
      let m: Message;
      try {
        m = JSON.parse(event.data) as Message;
      } catch {
        return;
      }
      if (m.type === 'welcome') {
        this.attempt = 0;
        this.role = m.role as Role;
        this.callbacks.onState({ state: 'open', role: this.role, robot: String(m.robot ?? ''), session: Number(m.session ?? 0) });
        // commands still waiting go again: the station answers a copy it has seen with its feedback
        for (const w of this.waiting.values()) {
          ws.send(JSON.stringify(w.message));
          w.sentAt = Date.now();
        }
        return;
      }
      if (m.type === 'refusal') {
        refused = true;
        const code = String(m.code ?? '');
        this.callbacks.onState({ state: 'refused', code, reason: String(m.reason ?? '') });
        if (PERMANENT.has(code)) this.stopped = true;
        return;
      }
      if (m.type === 'feedback') {
        const id = Number(m.command);
        const w = this.waiting.get(id);
        if (w) {
          this.waiting.delete(id);
          w.resolve({ command: id, accepted: Boolean(m.accepted), reason: String(m.reason ?? ''), reply: w.reply });
        }
        this.callbacks.onMessage(m);
        return;
      }
      if (typeof m.command === 'number' && this.waiting.has(m.command) && ['snapshot', 'structure', 'userdata'].includes(m.type)) {
        this.waiting.get(m.command)!.reply = m;
      }
      this.callbacks.onMessage(m);
    };
    ws.onclose = (event) => {
      if (this.ws !== ws) return;
      this.role = undefined;
      if (refused && this.stopped) return;
      this.scheduleReconnect(event.reason || `connection closed (${event.code})`);
    };
    ws.onerror = () => {
      /* onclose follows */
    };
  }

  private scheduleReconnect(reason: string) {
    if (this.stopped) return;
    this.attempt++;
    const delay = Math.min(5000, 250 * 2 ** Math.min(this.attempt, 5));
    this.callbacks.onState({ state: 'closed', reason, retryInMs: delay });
    this.timer = setTimeout(() => this.open(), delay);
  }

  /** A command whose feedback is late goes again after 2 s, the wait doubling with each copy (up to 16 s). */
  private resendLate() {
    if (!this.connected) return;
    const now = Date.now();
    for (const w of this.waiting.values()) {
      const wait = 2000 * 2 ** Math.min(w.copies, 3);
      if (now - w.sentAt >= wait) {
        this.ws!.send(JSON.stringify(w.message));
        w.sentAt = now;
        w.copies++;
      }
    }
  }
}

/** ws://host:port/ of the page's own station. */
export function stationSocketUrl(location: Location): string {
  const scheme = location.protocol === 'https:' ? 'wss:' : 'ws:';
  return `${scheme}//${location.host}/`;
}
