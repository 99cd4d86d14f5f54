// What the end-to-end tests run against: a real robot executive (`tandem onboard`) and a real
// operator station (`tandem ocs`) serving the built UI, each started here on free ports in a
// directory of its own, and Debian's Chromium driven by playwright-core. Nothing is simulated
// but the robot's clock-free generic states themselves.

import { spawn, type ChildProcess } from 'node:child_process';
import { existsSync, mkdirSync, mkdtempSync, readFileSync, rmSync, writeFileSync, chmodSync } from 'node:fs';
import { tmpdir } from 'node:os';
import { dirname, join, resolve } from 'node:path';
import { fileURLToPath } from 'node:url';
import { chromium, type Browser, type BrowserContext, type Page } from 'playwright-core';

const here = dirname(fileURLToPath(import.meta.url));
export const uiDir = resolve(here, '..');
export const repoDir = resolve(uiDir, '..');
/** Screenshots: scripts/ui.sh sets build/ui-artifacts/. */
export const artifacts = resolve(process.env.TANDEM_UI_ARTIFACTS ?? join(repoDir, 'build/ui-artifacts'));

export const TOKENS = {
  supervisor: 'e2e-supervisor-3f9a0c2e6b7d41e8',
  operator: 'e2e-operator-b8e1d4c7a2f5093e6',
  observer: 'e2e-observer-0c7d2e9f4a1b8c3d',
} as const;
export type RoleName = keyof typeof TOKENS;

export function tandemBinary(): string {
  const bin = process.env.TANDEM_BIN ?? join(repoDir, 'build/bin/tandem');
  if (!existsSync(bin)) throw new Error(`no ${bin}: build the C++ tree first (scripts/build.sh release), or set TANDEM_BIN`);
  return bin;
}

async function waitFor<T>(what: string, f: () => T | undefined | Promise<T | undefined>, ms = 20_000): Promise<T> {
  const until = Date.now() + ms;
  for (;;) {
    const v = await f();
    if (v !== undefined && v !== null && (v as unknown) !== false) return v;
    if (Date.now() > until) throw new Error(`timed out waiting for ${what}`);
    await new Promise((r) => setTimeout(r, 100));
  }
}

export class Stack {
  dir = mkdtempSync(join(tmpdir(), 'tandem-ui-e2e-'));
  library = join(this.dir, 'library');
  robotLibrary = join(this.dir, 'robot');
  onboard?: ChildProcess;
  ocs?: ChildProcess;
  port = 0;
  robotPort = 0;
  logs: string[] = [];

  get url() {
    return `http://127.0.0.1:${this.port}/`;
  }

  async start(): Promise<this> {
    const bin = tandemBinary();
    mkdirSync(this.library);
    mkdirSync(this.robotLibrary);
    const robotTokens = join(this.dir, 'robot-tokens');
    writeFileSync(robotTokens, 'e2e-station-on-robot-7d41e8a5c0f2 supervisor station\n');
    chmodSync(robotTokens, 0o600);
    const stationToken = join(this.dir, 'station-token');
    writeFileSync(stationToken, 'e2e-station-on-robot-7d41e8a5c0f2\n');
    chmodSync(stationToken, 0o600);
    const clientTokens = join(this.dir, 'tokens');
    writeFileSync(clientTokens, Object.entries(TOKENS).map(([role, t]) => `${t} ${role} e2e ${role}`).join('\n') + '\n');
    chmodSync(clientTokens, 0o600);
    const onboardPort = join(this.dir, 'onboard.port');
    this.onboard = this.spawn('onboard', bin, ['onboard', '--port', '0', '--port-file', onboardPort, '--robot', 'e2e-robot', '--library', this.robotLibrary, '--tokens', robotTokens]);
    this.robotPort = Number(await waitFor('the onboard port', () => (existsSync(onboardPort) ? readFileSync(onboardPort, 'utf8').trim() || undefined : undefined)));
    const ocsPort = join(this.dir, 'ocs.port');
    const dist = join(uiDir, 'dist');
    if (!existsSync(join(dist, 'index.html'))) throw new Error('no ui/dist: run `npm run build` first');
    this.ocs = this.spawn('ocs', bin, [
      'ocs', '--connect', `ws://127.0.0.1:${this.robotPort}/`, '--token-file', stationToken, '--port', '0', '--port-file', ocsPort,
      '--tokens', clientTokens, '--library', this.library, '--ui', dist, '--name', 'e2e-station',
    ]);
    this.port = Number(await waitFor('the station port', () => (existsSync(ocsPort) ? readFileSync(ocsPort, 'utf8').trim() || undefined : undefined)));
    await waitFor('the station connected to the robot', async () => (await this.status())?.robot?.connected);
    return this;
  }

  private spawn(name: string, bin: string, args: string[]) {
    const child = spawn(bin, args, { cwd: this.dir, stdio: ['ignore', 'pipe', 'pipe'] });
    const keep = (b: Buffer) => {
      for (const line of b.toString().split('\n')) if (line) this.logs.push(`[${name}] ${line}`);
    };
    child.stdout!.on('data', keep);
    child.stderr!.on('data', keep);
    return child;
  }

  async api(method: string, path: string, role: RoleName = 'supervisor', body?: unknown) {
    const r = await fetch(`http://127.0.0.1:${this.port}${path}`, {
      method,
      headers: { Authorization: `Bearer ${TOKENS[role]}`, 'Content-Type': 'application/json' },
      body: body === undefined ? undefined : JSON.stringify(body),
    });
    const text = await r.text();
    let json: Record<string, unknown> = {};
    try {
      json = JSON.parse(text);
    } catch {
      json = { text };
    }
    return { status: r.status, body: json as Record<string, any> }; // eslint-disable-line @typescript-eslint/no-explicit-any
  }

  async status() {
    try {
      return (await this.api('GET', '/api/status')).body;
    } catch {
      return undefined;
    }
  }

  writeLibraryFile(file: string, text: string) {
    writeFileSync(join(this.library, file), text);
  }

  readLibraryFile(file: string): string {
    return readFileSync(join(this.library, file), 'utf8');
  }

  async stop() {
    for (const child of [this.ocs, this.onboard]) {
      if (!child || child.exitCode !== null) continue;
      child.kill('SIGTERM');
      await Promise.race([new Promise((r) => child.once('exit', r)), new Promise((r) => setTimeout(r, 5000))]);
      if (child.exitCode === null) child.kill('SIGKILL');
    }
    if (!process.env.KEEP_E2E_DIR) rmSync(this.dir, { recursive: true, force: true });
  }
}

/**
 * The paper's demo as a person starts it: `tandem demo` (the onboard on the simulated site with
 * the Fig. 5 timeline, the station serving the built UI), on a free port, at `timeScale` simulated
 * seconds per real second. The address and the token are read from what it prints.
 */
export class Demo {
  child?: ChildProcess;
  url = '';
  token = '';
  logs: string[] = [];

  async start(timeScale: number): Promise<this> {
    const bin = tandemBinary();
    const dist = join(uiDir, 'dist');
    if (!existsSync(join(dist, 'index.html'))) throw new Error('no ui/dist: run `npm run build` first');
    const plugins = join(dirname(dirname(bin)), 'plugins');
    const args = [...(existsSync(plugins) ? ['--plugin-path', plugins] : []), 'demo', '--ui', dist, '--port', '0', '--time-scale', String(timeScale)];
    this.child = spawn(bin, args, { cwd: repoDir, stdio: ['ignore', 'pipe', 'pipe'] });
    let out = '';
    const keep = (b: Buffer) => {
      out += b.toString();
      for (const line of b.toString().split('\n')) if (line) this.logs.push(`[demo] ${line}`);
    };
    this.child.stdout!.on('data', keep);
    this.child.stderr!.on('data', keep);
    await waitFor('the demo to print its address', () => {
      if (this.child!.exitCode !== null) throw new Error(`tandem demo exited (${this.child!.exitCode}):\n${out}`);
      const url = /open\s+(http:\/\/\S+)/.exec(out)?.[1];
      const token = /token\s+(\S+)/.exec(out)?.[1];
      if (url && token) {
        this.url = url;
        this.token = token;
        return true;
      }
      return undefined;
    }, 30_000);
    return this;
  }

  async stop() {
    const child = this.child;
    if (!child || child.exitCode !== null) return;
    child.kill('SIGTERM');
    await Promise.race([new Promise((r) => child.once('exit', r)), new Promise((r) => setTimeout(r, 8000))]);
    if (child.exitCode === null) child.kill('SIGKILL');
  }
}

/** Debian's Chromium, headless, with the flags this machine needs (no background networking). */
export async function launchBrowser(): Promise<Browser> {
  return chromium.launch({
    executablePath: process.env.CHROMIUM ?? '/usr/bin/chromium',
    headless: true,
    args: ['--headless', '--no-sandbox', '--disable-gpu', '--disable-quic', '--no-first-run', '--disable-background-networking', '--disable-component-update', '--disable-sync'],
  });
}

export interface Client {
  context: BrowserContext;
  page: Page;
  errors: string[];
}

/** A fresh browser profile logged in with a role's token (or a station's address and a token of its own). */
export async function client(browser: Browser, stack: Stack | { url: string; token: string }, role: RoleName = 'supervisor'): Promise<Client> {
  const context = await browser.newContext({ viewport: { width: 1600, height: 950 } });
  const page = await context.newPage();
  // Every message the station sends this page, as it arrives (to count events the screen does not
  // show one by one, such as a repeated state's 'entered').
  await page.addInitScript(() => {
    const received: unknown[] = [];
    (window as unknown as { received: unknown[] }).received = received;
    const Native = window.WebSocket;
    window.WebSocket = class extends Native {
      constructor(url: string | URL, protocols?: string | string[]) {
        super(url, protocols);
        this.addEventListener('message', (e) => {
          if (typeof e.data === 'string') received.push(JSON.parse(e.data));
        });
      }
    };
  });
  const errors: string[] = [];
  page.on('pageerror', (e) => errors.push(e.message));
  page.on('console', (m) => {
    if (m.type() === 'error' && !m.text().includes('Failed to load resource')) errors.push(m.text());
  });
  await page.goto(stack.url);
  await page.getByTestId('login-token').fill('token' in stack ? stack.token : TOKENS[role]);
  await page.getByTestId('login-button').click();
  await page.getByTestId('role').filter({ hasText: 'token' in stack ? /./ : role }).waitFor();
  return { context, page, errors };
}

export async function screenshot(page: Page, name: string) {
  mkdirSync(artifacts, { recursive: true });
  await page.screenshot({ path: join(artifacts, `${name}.png`) });
}

/** Drags a connection from an outcome's handle to a target node's handle (a real mouse drag). */
export async function connect(page: Page, fromState: string, outcome: string, to: string) {
  const source = page.locator(`[data-testid="port-${fromState}-${outcome}"] .react-flow__handle`);
  const target = page.locator(`[data-testid="${to}"] .react-flow__handle.target`).first();
  // both ends well inside the canvas: near its edge the canvas pans while one drags
  await page.getByTestId('fit').click();
  // a node renamed or added a moment ago is drawn again and measured before its handles connect
  await source.waitFor({ state: 'visible' });
  await target.waitFor({ state: 'visible' });
  await page.waitForTimeout(250);
  const a = (await source.boundingBox())!;
  const b = (await target.boundingBox())!;
  await page.mouse.move(a.x + a.width / 2, a.y + a.height / 2);
  await page.mouse.down();
  await page.mouse.move((a.x + b.x) / 2, (a.y + b.y) / 2 + 20, { steps: 8 });
  await page.mouse.move(b.x + b.width / 2, b.y + b.height / 2, { steps: 8 });
  await page.mouse.up();
}

/** The messages of a type (and path) the page has received so far. */
export async function received(page: Page, type: string, path?: string): Promise<Record<string, unknown>[]> {
  return page.evaluate(
    ([t, p]) => ((window as unknown as { received: Record<string, unknown>[] }).received ?? []).filter((m) => m.type === t && (p === null || m.path === p)),
    [type, path ?? null] as const,
  );
}

export { waitFor };
