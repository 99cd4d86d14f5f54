import { readFileSync } from 'node:fs';
import { dirname, join } from 'node:path';
import { fileURLToPath } from 'node:url';
import { describe, expect, it } from 'vitest';
import { applyTelemetry, checkpointLabel, checkpointText, parseRobot, parseSite, picture, ROBOT_TOPIC, SITE_TOPIC } from '../src/model/site';

const here = dirname(fileURLToPath(import.meta.url));
// The simulated site of docs/sim.md during Fig. 5 b-c: both walkways to CP 3 collapsed, CP 1 and 2
// measured, CP 3 skipped, the robot on its way to CP 4 (the sim's own output, with its extra fields).
const siteData = JSON.parse(readFileSync(join(here, 'fixtures/sim-site.json'), 'utf8'));
const robotData = JSON.parse(readFileSync(join(here, 'fixtures/sim-robot.json'), 'utf8'));

describe('site telemetry', () => {
  it('reads the site: nodes, walkways with blocked ones, checkpoints with status and reading', () => {
    const site = parseSite(siteData)!;
    expect(site.name).toBe('earthquake site');
    expect(site.time).toBe(61.5);
    expect(site.nodes).toHaveLength(11);
    expect(site.walkways.filter((w) => w.blocked).map((w) => w.id)).toEqual(['w7', 'w9']);
    expect(site.checkpoints.map((c) => [c.id, c.status, c.reading])).toEqual([
      ['cp1', 'measured', 4.2],
      ['cp2', 'measured', 12],
      ['cp3', 'skipped', null],
      ['cp4', 'pending', null],
    ]);
    expect(site.checkpoints[0]).toMatchObject({ device: 'gauge', height: 0.8, unit: 'bar', machine: 'pump 1', shutDown: false });
  });

  it('reads the robot: position, node, path, arm and flippers', () => {
    const robot = parseRobot(robotData)!;
    expect(robot).toMatchObject({ x: 16, y: 22, at: null, path: ['cp4'], goal: 'cp4', flippers: false });
    expect(robot.arm).toEqual({ height: 0.4, max: 1.8, damaged: false, limit: null });
  });

  it('ignores fields it does not know, and drops entries that make no sense', () => {
    const site = parseSite({
      name: 'odd',
      weather: 'rain',
      nodes: [{ id: 'a', x: 0, y: 0, colour: 'red' }, { id: 'b', x: 5, y: 0 }, { id: 'c', x: 'far', y: 0 }, null],
      walkways: [
        { id: 'w1', from: 'a', to: 'b', length: 5, blocked: true, wobbly: 1 },
        { id: 'w2', from: 'a', to: 'nowhere' },
        { id: 'w3', from: 'a', to: 'c' },
      ],
      checkpoints: [{ id: 'cp1', node: 'b' }, { id: 'cp2', node: 'c', status: 'measured' }],
    })!;
    expect(site.nodes.map((n) => n.id)).toEqual(['a', 'b']);
    expect(site.walkways).toEqual([{ id: 'w1', from: 'a', to: 'b', length: 5, blocked: true }]);
    expect(site.checkpoints).toEqual([{ id: 'cp1', node: 'b', device: 'gauge', status: 'pending', reading: null, height: undefined, unit: undefined, machine: undefined, shutDown: undefined }]);
    expect(parseSite({ name: 'no nodes' })).toBeUndefined();
    expect(parseSite('site')).toBeUndefined();
    expect(parseRobot({ x: 1 })).toBeUndefined();
    expect(parseRobot({ x: 1, y: 2, arm: { height: 'high' }, path: ['a', 3] })).toMatchObject({ x: 1, y: 2, at: null, path: ['a'], arm: undefined, flippers: undefined });
  });

  it('keeps the latest value of each topic', () => {
    let t = applyTelemetry({}, { type: 'telemetry', topic: SITE_TOPIC, data: siteData });
    t = applyTelemetry(t, { type: 'telemetry', topic: ROBOT_TOPIC, data: { x: 1, y: 2 } });
    t = applyTelemetry(t, { type: 'telemetry', topic: ROBOT_TOPIC, data: robotData });
    expect(Object.keys(t).sort()).toEqual([ROBOT_TOPIC, SITE_TOPIC]);
    expect(t[ROBOT_TOPIC]).toBe(robotData);
    const same = applyTelemetry(t, { type: 'heartbeat', behavior: 1 });
    expect(same).toBe(t);
  });

  it('names checkpoints as the paper does and shows their reading with its unit', () => {
    const site = parseSite(siteData)!;
    expect(checkpointLabel('cp3')).toBe('CP 3');
    expect(checkpointLabel('gate')).toBe('gate');
    expect(checkpointText(site.checkpoints[0])).toBe('4.2 bar');
    expect(checkpointText(site.checkpoints[1])).toBe('12 deg');
    expect(checkpointText(site.checkpoints[2])).toBe('skipped');
    expect(checkpointText({ ...site.checkpoints[0], reading: 7.3456, shutDown: true })).toBe('7.35 bar · shut down');
  });
});

describe('the site picture', () => {
  const site = parseSite(siteData)!;
  const robot = parseRobot(robotData)!;

  it('turns the site frame (y up) into the picture (y down), with a margin around everything', () => {
    const p = picture(site, robot);
    const start = p.nodes.find((n) => n.id === 'start')!;
    const cp3 = p.nodes.find((n) => n.id === 'cp3')!;
    expect([start.x, start.y]).toEqual([0, 0]);
    expect([cp3.x, cp3.y]).toEqual([440, -220]); // north-east of the start: right and up
    const [x, y, w, h] = p.viewBox;
    for (const n of p.nodes) {
      expect(n.x).toBeGreaterThan(x);
      expect(n.x).toBeLessThan(x + w);
      expect(n.y).toBeGreaterThan(y);
      expect(n.y).toBeLessThan(y + h);
    }
    expect(w).toBe(440 + 80);
    expect(h).toBe(220 + 80);
  });

  it('marks blocked walkways and the walkways of the planned path', () => {
    const p = picture(site, { ...robot, x: 22, y: 22, at: 'e', path: ['cp4'] });
    expect(p.walkways.filter((w) => w.blocked).map((w) => w.id)).toEqual(['w7', 'w9']);
    expect(p.walkways.filter((w) => w.onPath).map((w) => w.id)).toEqual(['w11']);
    const w7 = p.walkways.find((w) => w.id === 'w7')!;
    expect([w7.x1, w7.y1, w7.x2, w7.y2]).toEqual([340, -140, 440, -220]);
  });

  it('draws the robot where it is, heading along its path, and the path from it', () => {
    const p = picture(site, robot);
    expect(p.robot).toEqual({ x: 160, y: -220, heading: 180 }); // driving west to CP 4
    expect(p.path).toEqual([
      [160, -220],
      [100, -220],
    ]);
    const still = picture(site, { ...robot, path: [] });
    expect(still.path).toEqual([]);
    expect(still.robot!.heading).toBe(0);
  });

  it('puts each checkpoint on its node', () => {
    const p = picture(site);
    expect(p.nodes.filter((n) => n.checkpoint).map((n) => [n.id, n.checkpoint!.status])).toEqual([
      ['cp1', 'measured'],
      ['cp2', 'measured'],
      ['cp3', 'skipped'],
      ['cp4', 'pending'],
    ]);
    expect(p.robot).toBeUndefined();
  });
});
