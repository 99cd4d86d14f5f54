// The site view's model: the simulated world's telemetry (topics "sim/site" and "sim/robot",
// docs/sim.md, docs/protocol.md) read defensively, and the picture it makes: walkways (blocked
// ones apart), checkpoints with their status and reading, the robot with its planned path, its arm
// and flippers. Coordinates are the site's metres with y up; the picture's are SVG units with y
// down. Unknown fields are ignored (the sim may add some); entries that make no sense are dropped
// rather than drawn wrongly.

export const SITE_TOPIC = 'sim/site';
export const ROBOT_TOPIC = 'sim/robot';

export type CheckpointStatus = 'pending' | 'measured' | 'skipped' | 'failed';
export type Device = 'gauge' | 'lever';

export interface SiteNode {
  id: string;
  x: number;
  y: number;
}

export interface Walkway {
  id: string;
  from: string;
  to: string;
  length: number;
  blocked: boolean;
}

export interface Checkpoint {
  id: string;
  node: string;
  device: Device | string;
  height?: number;
  status: CheckpointStatus | string;
  reading: number | null;
  unit?: string;
  machine?: string;
  shutDown?: boolean;
}

export interface Site {
  name: string;
  time?: number;
  nodes: SiteNode[];
  walkways: Walkway[];
  checkpoints: Checkpoint[];
}

export interface Robot {
  time?: number;
  x: number;
  y: number;
  at: string | null;
  path: string[];
  goal?: string | null;
  arm?: { height: number; max?: number; damaged: boolean; limit?: number | null };
  flippers?: boolean;
}

type Obj = Record<string, unknown>;
const isObj = (v: unknown): v is Obj => typeof v === 'object' && v !== null && !Array.isArray(v);
const num = (v: unknown): number | undefined => (typeof v === 'number' && Number.isFinite(v) ? v : undefined);
const str = (v: unknown): string | undefined => (typeof v === 'string' ? v : undefined);

/** "sim/site" data, or undefined when it is not a site at all. */
export function parseSite(data: unknown): Site | undefined {
  if (!isObj(data) || !Array.isArray(data.nodes)) return undefined;
  const nodes: SiteNode[] = [];
  for (const n of data.nodes) {
    if (!isObj(n)) continue;
    const id = str(n.id);
    const x = num(n.x);
    const y = num(n.y);
    if (id !== undefined && x !== undefined && y !== undefined) nodes.push({ id, x, y });
  }
  const known = new Set(nodes.map((n) => n.id));
  const walkways: Walkway[] = [];
  for (const w of Array.isArray(data.walkways) ? data.walkways : []) {
    if (!isObj(w)) continue;
    const id = str(w.id);
    const from = str(w.from);
    const to = str(w.to);
    if (id === undefined || from === undefined || to === undefined || !known.has(from) || !known.has(to)) continue;
    walkways.push({ id, from, to, length: num(w.length) ?? 0, blocked: w.blocked === true });
  }
  const checkpoints: Checkpoint[] = [];
  for (const c of Array.isArray(data.checkpoints) ? data.checkpoints : []) {
    if (!isObj(c)) continue;
    const id = str(c.id);
    const node = str(c.node);
    if (id === undefined || node === undefined || !known.has(node)) continue;
    checkpoints.push({
      id,
      node,
      device: str(c.device) ?? 'gauge',
      height: num(c.height),
      status: str(c.status) ?? 'pending',
      reading: num(c.reading) ?? null,
      unit: str(c.unit),
      machine: str(c.machine),
      shutDown: typeof c.shut_down === 'boolean' ? c.shut_down : undefined,
    });
  }
  return { name: str(data.name) ?? 'site', time: num(data.time), nodes, walkways, checkpoints };
}

/** "sim/robot" data, or undefined without a position. */
export function parseRobot(data: unknown): Robot | undefined {
  if (!isObj(data)) return undefined;
  const x = num(data.x);
  const y = num(data.y);
  if (x === undefined || y === undefined) return undefined;
  const arm = isObj(data.arm) && num(data.arm.height) !== undefined
    ? { height: num(data.arm.height)!, max: num(data.arm.max), damaged: data.arm.damaged === true, limit: num(data.arm.limit) ?? null }
    : undefined;
  return {
    time: num(data.time),
    x,
    y,
    at: str(data.at) ?? null,
    path: Array.isArray(data.path) ? data.path.filter((p): p is string => typeof p === 'string') : [],
    goal: str(data.goal) ?? null,
    arm,
    flippers: typeof data.flippers === 'boolean' ? data.flippers : undefined,
  };
}

/** The latest value of each topic, as the station forwards them. */
export type Telemetry = Record<string, unknown>;

/** A telemetry message into the latest values (the same object when it is none). */
export function applyTelemetry(t: Telemetry, m: { type: string; [k: string]: unknown }): Telemetry {
  if (m.type !== 'telemetry' || typeof m.topic !== 'string') return t;
  return { ...t, [m.topic]: m.data };
}

/** A checkpoint's label: "CP 3", as the paper names them. */
export function checkpointLabel(id: string): string {
  const m = /^cp(\d+)$/i.exec(id);
  return m ? `CP ${m[1]}` : id;
}

/** What a checkpoint shows under its label: the reading when there is one, else its status. */
export function checkpointText(c: Checkpoint): string {
  if (c.reading !== null) return `${formatNumber(c.reading)}${c.unit ? ' ' + c.unit : ''}${c.shutDown ? ' · shut down' : ''}`;
  return String(c.status);
}

export function formatNumber(v: number): string {
  return Number.isInteger(v) ? String(v) : v.toFixed(Math.abs(v) < 10 ? 2 : 1).replace(/0+$/, '').replace(/\.$/, '');
}

export interface Picture {
  /** the SVG viewBox: x, y, width, height */
  viewBox: [number, number, number, number];
  /** metres -> picture units */
  scale: number;
  walkways: { id: string; x1: number; y1: number; x2: number; y2: number; blocked: boolean; onPath: boolean }[];
  nodes: { id: string; x: number; y: number; checkpoint?: Checkpoint }[];
  robot?: { x: number; y: number; heading: number };
  /** the planned path from the robot on: picture points */
  path: [number, number][];
}

/**
 * The picture of a site (and the robot on it): y flipped, a margin around everything, the
 * walkways of the robot's planned path marked.
 */
export function picture(site: Site, robot?: Robot, margin = 4): Picture {
  const scale = 10; // 1 m = 10 units: labels and strokes keep readable sizes whatever the site's extent
  const byId = new Map(site.nodes.map((n) => [n.id, n]));
  const xs = site.nodes.map((n) => n.x);
  const ys = site.nodes.map((n) => n.y);
  if (robot) {
    xs.push(robot.x);
    ys.push(robot.y);
  }
  const minX = xs.length ? Math.min(...xs) : 0;
  const maxX = xs.length ? Math.max(...xs) : 1;
  const minY = ys.length ? Math.min(...ys) : 0;
  const maxY = ys.length ? Math.max(...ys) : 1;
  const px = (x: number) => x * scale;
  const py = (y: number) => 0 - y * scale; // never -0
  const m = margin * scale;
  const viewBox: [number, number, number, number] = [px(minX) - m, py(maxY) - m, (maxX - minX) * scale + 2 * m, (maxY - minY) * scale + 2 * m];

  // the planned path: from the robot through the nodes still ahead of it
  const ahead = robot ? robot.path.filter((id) => byId.has(id)) : [];
  const path: [number, number][] = robot && ahead.length ? [[px(robot.x), py(robot.y)], ...ahead.map((id) => [px(byId.get(id)!.x), py(byId.get(id)!.y)] as [number, number])] : [];
  const legs = new Set<string>();
  const route = robot ? [...(robot.at ? [robot.at] : []), ...ahead] : [];
  for (let i = 0; i + 1 < route.length; i++) legs.add([route[i], route[i + 1]].sort().join('|'));

  const walkways = site.walkways.map((w) => {
    const a = byId.get(w.from)!;
    const b = byId.get(w.to)!;
    return { id: w.id, x1: px(a.x), y1: py(a.y), x2: px(b.x), y2: py(b.y), blocked: w.blocked, onPath: legs.has([w.from, w.to].sort().join('|')) };
  });
  const checkpointAt = new Map(site.checkpoints.map((c) => [c.node, c]));
  const nodes = site.nodes.map((n) => ({ id: n.id, x: px(n.x), y: py(n.y), checkpoint: checkpointAt.get(n.id) }));
  let out: Picture['robot'];
  if (robot) {
    const next = path[1];
    const heading = next ? (Math.atan2(next[1] - py(robot.y), next[0] - px(robot.x)) * 180) / Math.PI : 0;
    out = { x: px(robot.x), y: py(robot.y), heading };
  }
  return { viewBox, scale, walkways, nodes, robot: out, path };
}
