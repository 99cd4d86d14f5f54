import { describe, expect, it } from 'vitest';
import { activeLeaves, ancestorsOf, apply, checksumOf, initialRuntime, isDangerous, parentOf, setStructure, stateIdOf, type Message, type RuntimeState } from '../src/model/runtime';

function run(messages: Message[], start: RuntimeState = initialRuntime()) {
  let s = start;
  const effects = [];
  for (const m of messages) {
    const r = apply(s, m, 1000);
    s = r.state;
    effects.push(r.effects);
  }
  return { s, effects };
}

describe('state ids and the heartbeat checksum', () => {
  it('match the C++ definitions', () => {
    // tandem::state_id_of: FNV-1a 32; the offset basis for the empty path
    expect(stateIdOf('')).toBe(2166136261);
    // values printed by tandem::state_id_of and the mix of src/link/message.cpp
    expect(stateIdOf('/')).toBe(705468254);
    expect(stateIdOf('/patrol/checkpoint_2/move')).toBe(1073919726);
    expect(stateIdOf('/a/b')).toBe(4288740364);
    expect(checksumOf([])).toBe(0);
    const ids = ['/', '/a', '/a/b'].map(stateIdOf);
    expect(checksumOf(ids)).toBe(2924340835);
    expect(checksumOf(ids)).toBe(checksumOf([...ids].reverse()));
    expect(checksumOf(ids)).not.toBe(checksumOf(ids.slice(1)));
  });
  it('paths have parents and ancestors', () => {
    expect(parentOf('/')).toBeUndefined();
    expect(parentOf('/a')).toBe('/');
    expect(parentOf('/a/b')).toBe('/a');
    expect(ancestorsOf('/a/b')).toEqual(['/', '/a', '/a/b']);
    expect(activeLeaves(['/', '/a', '/a/b', '/c'])).toEqual(['/a/b', '/c']);
  });
});

describe('following the robot', () => {
  it('a start, entered states and transitions', () => {
    const { s, effects } = run([
      { type: 'status', status: 'started', behavior: 7, name: 'Demo' },
      { type: 'entered', path: '/greet' },
      { type: 'transition', path: '/greet', outcome_name: 'done', target: '/wait' },
    ]);
    expect(effects[0].structure).toBe(true);
    expect(s.behavior).toBe(7);
    expect(s.active.sort()).toEqual(['/', '/wait']);
    expect(s.focus).toBe('/wait');
    const t = run([{ type: 'entered', path: '/wait' }], s).s;
    expect(t.active.sort()).toEqual(['/', '/wait']);
  });
  it('entering a state of a state machine deactivates its siblings, not in a concurrency container', () => {
    let s = setStructure(initialRuntime(), 1, [
      { id: 1, path: '/', kind: 'state_machine', outcomes: [] },
      { id: 2, path: '/both', kind: 'concurrency', outcomes: ['done'] },
    ]);
    s = run([
      { type: 'snapshot', behavior: 1, active_paths: ['/', '/a'], locked_paths: [] },
      { type: 'entered', path: '/both' },
      { type: 'entered', path: '/both/x' },
      { type: 'entered', path: '/both/y' },
    ], s).s;
    expect(s.active.sort()).toEqual(['/', '/both', '/both/x', '/both/y']);
  });
  it('requests, held outcomes, locks and inputs, and what a transition clears', () => {
    const { s } = run([
      { type: 'snapshot', behavior: 3, name: 'X', autonomy: 'low', active_paths: ['/', '/m', '/m/a'], locked_paths: [] },
      { type: 'request', path: '/m/a', outcome_name: 'done', required: 'high' },
      { type: 'locked', path: '/m' },
      { type: 'input_request', path: '/m/a', request: { type: 'number', prompt: 'How far?' } },
      { type: 'autonomy_changed', level: 'high' },
      { type: 'paused' },
    ]);
    expect(s.requests['/m/a']).toMatchObject({ outcome: 'done', required: 'high' });
    expect(s.locked).toEqual(['/m']);
    expect(s.inputs['/m/a'].prompt).toBe('How far?');
    expect(s.autonomy).toBe('high');
    expect(s.paused).toBe(true);
    const t = run([
      { type: 'held', path: '/m', outcome_name: 'finished' },
      { type: 'transition', path: '/m/a', outcome_name: 'done', container_outcome: 'finished' },
      { type: 'resumed' },
    ], s).s;
    expect(t.requests).toEqual({});
    expect(t.inputs).toEqual({});
    expect(t.held).toEqual({ '/m': 'finished' });
    expect(t.active.sort()).toEqual(['/', '/m']);
    expect(t.paused).toBe(false);
    const u = run([{ type: 'unlocked', path: '/m' }], t).s;
    expect(u.locked).toEqual([]);
    expect(u.held).toEqual({});
  });
  it('a withdrawn request goes away', () => {
    const { s } = run([
      { type: 'request', path: '/a', outcome_name: 'done', required: 'full' },
      { type: 'withdrawn', path: '/a' },
    ]);
    expect(s.requests).toEqual({});
  });
  it('finished and failed end the picture; the log keeps what happened', () => {
    const { s } = run([
      { type: 'status', status: 'started', behavior: 7, name: 'Demo' },
      { type: 'log', severity: 'warning', path: '/a', text: 'battery low' },
      { type: 'status', status: 'failed', behavior: 7, name: 'Demo', detail: '/a: boom' },
    ]);
    expect(s.behavior).toBe(0);
    expect(s.active).toEqual([]);
    expect(s.log.map((l) => [l.severity, l.text])).toEqual([
      ['info', "started 'Demo'"],
      ['warning', 'battery low'],
      ['error', "failed 'Demo': /a: boom"],
    ]);
  });
  it('asks for a sync when two heartbeats in a row disagree, and for the structure after a switch', () => {
    const active = ['/', '/a'];
    const good = checksumOf(active.map(stateIdOf));
    const base = run([{ type: 'snapshot', behavior: 5, active_paths: active, locked_paths: [] }]).s;
    let r = run([{ type: 'heartbeat', behavior: 5, checksum: good, autonomy: 'low' }], base);
    expect(r.s.mismatches).toBe(0);
    expect(r.s.lastHeartbeat).toBe(1000);
    r = run([
      { type: 'heartbeat', behavior: 5, checksum: 1, autonomy: 'low' },
      { type: 'heartbeat', behavior: 5, checksum: 1, autonomy: 'low' },
    ], base);
    expect(r.effects.map((e) => Boolean(e.sync))).toEqual([false, true]);
    const sw = run([{ type: 'status', status: 'switched', behavior: 6 }], base);
    expect(sw.effects[0]).toEqual({ sync: true, structure: true });
    expect(sw.s.behavior).toBe(6);
  });
  it('knows the station\'s link events', () => {
    const { s } = run([{ type: 'log', origin: 'station', event: 'link_down', severity: 'warning', text: 'lost' }]);
    expect(s.robotConnected).toBe(false);
  });
});

describe('dangerous outcomes', () => {
  it('are those that need full autonomy or lead to a failure', () => {
    expect(isDangerous('done', 'full', 'next')).toBe(true);
    expect(isDangerous('failed', undefined, 'failed')).toBe(true);
    expect(isDangerous('done', 'high', 'failed')).toBe(true);
    expect(isDangerous('aborted', undefined, undefined)).toBe(true);
    expect(isDangerous('done', 'high', 'next')).toBe(false);
  });
});
