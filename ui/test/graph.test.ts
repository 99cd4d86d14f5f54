import { describe, expect, it } from 'vitest';
import { buildGraph, estimatedGeometry, INITIAL_ID, stateSize } from '../src/model/graph';
import { compatibleParameters, interfaceOf, namesOf, parametersOf } from '../src/model/interface';
import { layoutGraph, QUICK_LAYOUT_STATES } from '../src/model/layout';
import { generateDocument } from '../src/model/generate';
import { library, patrol, resolver } from './fixtures';

describe('interfaces', () => {
  it('come from the state library, or from the parameters that name them', () => {
    const d = patrol();
    const r = resolver(d);
    expect(interfaceOf(d.root.states[1], r)).toMatchObject({ outcomes: ['done'], known: true });
    expect(interfaceOf({ name: 'x', implementation: 'OperatorDecision', parameters: { outcomes: 'go, stop, wait' } }, r).outcomes).toEqual(['go', 'stop', 'wait']);
    expect(interfaceOf({ name: 'x', implementation: 'Decision', parameters: { outcomes: ['a', 'b'] } }, r).outcomes).toEqual(['a', 'b']);
    expect(interfaceOf({ name: 'x', implementation: 'FlexibleCalculation', parameters: { input_keys: ['p', 'q'] } }, r).inputKeys).toEqual(['p', 'q']);
    expect(interfaceOf({ name: 'x', implementation: 'Nope', transitions: { done: 'y' } }, r)).toMatchObject({ known: false, outcomes: ['done'] });
    expect(interfaceOf(d.root.states[2], r).outcomes).toEqual(['measured', 'failed']);
  });
  it('of a parameter reference, from the behavior parameter\'s default', () => {
    const d = patrol();
    d.parameters!.push({ name: 'choices', type: 'yaml', default: ['left', 'right'] });
    expect(interfaceOf({ name: 'x', implementation: 'OperatorDecision', parameters: { outcomes: { $param: 'choices' } } }, resolver(d)).outcomes).toEqual(['left', 'right']);
  });
  it('of an embedded behavior, from its document', () => {
    const inner = patrol();
    inner.name = 'Inner';
    const r = resolver(undefined, [inner]);
    const i = interfaceOf({ name: 'x', behavior: 'Inner' }, r);
    expect(i).toMatchObject({ outcomes: ['done', 'failed'], inputKeys: ['start_pose'], known: true });
    expect(parametersOf({ name: 'x', behavior: 'Inner' }, r).map((p) => [p.name, p.type, p.required])).toEqual([
      ['greeting', 'text', false],
      ['pause', 'number', false],
    ]);
  });
  it('lists the behavior parameters a state parameter can reference', () => {
    const d = patrol();
    const seconds = library.states.find((s) => s.name === 'Wait')!.parameters[0];
    expect(compatibleParameters(seconds, d.parameters!).map((p) => p.name)).toEqual(['pause']);
    const text = library.states.find((s) => s.name === 'Log')!.parameters[0];
    expect(compatibleParameters(text, d.parameters!).map((p) => p.name)).toEqual(['greeting']);
  });
  it('reads name lists', () => {
    expect(namesOf(' a, b ,,c')).toEqual(['a', 'b', 'c']);
    expect(namesOf(['a', 3 as unknown as string])).toEqual(['a']);
    expect(namesOf(3)).toBeUndefined();
  });
});

describe('graphs', () => {
  it('have a node per state and container outcome, an edge per transition, the initial marker and notes', () => {
    const d = patrol();
    const g = buildGraph(d, [], resolver(d));
    expect(g.nodes.map((n) => n.id).sort()).toEqual(['__initial', 'n:0', 'o:done', 'o:failed', 's:decide', 's:greet', 's:measure', 's:wait'].sort());
    expect(g.edges.map((e) => e.id).sort()).toEqual(
      ['initial', 't:decide:ok', 't:decide:redo', 't:greet:done', 't:measure:failed', 't:measure:measured', 't:wait:done'].sort(),
    );
    const wait = g.edges.find((e) => e.id === 't:wait:done')!;
    expect(wait).toMatchObject({ source: 's:wait', sourceHandle: 'done', target: 's:measure', data: { autonomy: 'high' } });
    expect(g.edges.find((e) => e.id === 'initial')).toMatchObject({ source: INITIAL_ID, target: 's:greet' });
    expect(g.missingPositions).toBe(false);
  });
  it('of a concurrency container draw its conditions', () => {
    const d = patrol();
    const g = buildGraph(d, ['measure'], resolver(d));
    expect(g.edges.map((e) => [e.source, e.sourceHandle, e.target, e.data.condition])).toEqual([
      ['s:read', 'done', 'o:measured', 0],
      ['s:check', 'true', 'o:measured', 0],
      ['s:check', 'false', 'o:failed', 1],
    ]);
    expect(g.nodes.some((n) => n.id === INITIAL_ID)).toBe(false);
    expect(g.missingPositions).toBe(true);
  });
  it('mark states with the diagnostics of their paths, nested ones on their container', () => {
    const d = patrol();
    const g = buildGraph(d, [], resolver(d), [
      { severity: 'error', code: 'x', message: 'bad', path: '/measure/check' },
      { severity: 'warning', code: 'y', message: 'hmm', path: '/greet' },
      { severity: 'error', code: 'z', message: 'whole', path: '' },
    ]);
    const data = (id: string) => g.nodes.find((n) => n.id === id)!.data as { errors: number; warnings: number };
    expect(data('s:measure')).toMatchObject({ errors: 1, warnings: 0 });
    expect(data('s:greet')).toMatchObject({ errors: 0, warnings: 1 });
    expect(data('s:wait')).toMatchObject({ errors: 0, warnings: 0 });
  });
  it('show outcomes a transition names that the interface lacks', () => {
    const d = patrol();
    d.root.states[0].transitions = { done: 'wait', oops: 'done' };
    const g = buildGraph(d, [], resolver(d));
    const greet = g.nodes.find((n) => n.id === 's:greet')!;
    expect((greet.data as { outcomes: { name: string }[] }).outcomes.map((o) => o.name)).toEqual(['done', 'oops']);
  });
});

describe('layout', () => {
  it('places every node, the initial state above its successors', async () => {
    const d = generateDocument(30);
    const g = buildGraph(d, [], resolver(d));
    const r = await layoutGraph(g.nodes, g.edges);
    for (const n of g.nodes) expect(r.positions[n.id]).toBeDefined();
    expect(r.positions['s:s0'][1]).toBeLessThan(r.positions['s:s5'][1]);
    expect(r.positions['o:finished'][1]).toBeGreaterThan(r.positions['s:s29'][1]);
    expect(r.positions[INITIAL_ID][1]).toBeLessThan(r.positions['s:s0'][1]);
  }, 60_000);
  it('keeps nodes apart', async () => {
    const d = patrol();
    const g = buildGraph(d, [], resolver(d));
    const r = await layoutGraph(g.nodes, g.edges);
    const boxes = Object.entries(r.positions).filter(([id]) => id.startsWith('s:')).map(([, p]) => p);
    for (let i = 0; i < boxes.length; i++)
      for (let j = i + 1; j < boxes.length; j++) {
        const [a, b] = [boxes[i], boxes[j]];
        expect(Math.abs(a[0] - b[0]) >= 150 || Math.abs(a[1] - b[1]) >= 78).toBe(true);
      }
    // the note goes to the right of everything
    expect(r.positions['n:0'][0]).toBeGreaterThan(r.width);
  });
  it('puts container outcomes nothing leads to below the states, not beside them', async () => {
    const d = generateDocument(4);
    d.interface.outcomes = [...d.interface.outcomes, 'aborted'];
    const g = buildGraph(d, [], resolver(d));
    const r = await layoutGraph(g.nodes, g.edges);
    const lowest = Math.max(...g.nodes.filter((n) => n.type === 'state').map((n) => r.positions[n.id][1]));
    expect(r.positions['o:aborted'][1]).toBeGreaterThan(lowest);
  });
  it('lays out 500 states quickly: layers down the chain, the outcome below, no two states on each other', async () => {
    const d = generateDocument(500);
    const g = buildGraph(d, [], resolver(d));
    const r = await layoutGraph(g.nodes, g.edges);
    expect(Object.keys(r.positions)).toHaveLength(g.nodes.length);
    const y = (name: string) => r.positions['s:' + name][1];
    // s9's 'false' leads back to s6: a loop, which does not pull s6 down
    for (let i = 1; i < 500; i++) expect(y(`s${i}`)).toBeGreaterThan(y(`s${i - 1}`));
    expect(r.positions[INITIAL_ID][1]).toBeLessThan(y('s0'));
    expect(r.positions['o:finished'][1]).toBeGreaterThan(y('s499'));
    const boxes = g.nodes.filter((n) => n.type === 'state').map((n) => ({ p: r.positions[n.id], ...stateSize(n.data.name, n.data.type, n.data.outcomes.map((o) => o.name)) }));
    boxes.sort((a, b) => a.p[1] - b.p[1]);
    for (let i = 0; i < boxes.length; i++)
      for (let j = i + 1; j < boxes.length && boxes[j].p[1] < boxes[i].p[1] + boxes[i].height; j++)
        expect(boxes[j].p[0] >= boxes[i].p[0] + boxes[i].width || boxes[i].p[0] >= boxes[j].p[0] + boxes[j].width).toBe(true);
  }, 120_000);
  it('puts a branch of a large container side by side, in the order of the outcomes', async () => {
    const d = generateDocument(QUICK_LAYOUT_STATES + 10);
    const s9 = d.root.states[9];
    s9.transitions = { true: 's10', false: 'other' };
    d.root.states.push({ name: 'other', implementation: 'Log', transitions: { done: 's11' } });
    const g = buildGraph(d, [], resolver(d));
    const r = await layoutGraph(g.nodes, g.edges);
    const [t, f] = [r.positions['s:s10'], r.positions['s:other']];
    expect(t[1]).toBe(f[1]);
    expect(t[0]).toBeLessThan(f[0]);
    expect(r.positions['s:s11'][1]).toBeGreaterThan(t[1]);
  });
});

describe('estimated geometry', () => {
  it('puts the target handle on top and an outcome\'s under its port, in the order of the outcomes', () => {
    const d = generateDocument(10);
    const g = buildGraph(d, [], resolver(d));
    const check = g.nodes.find((n) => n.id === 's:s9')!;
    const e = estimatedGeometry(check);
    expect(e.handles.map((h) => [h.id, h.type, h.position])).toEqual([
      ['in', 'target', 'top'],
      ['true', 'source', 'bottom'],
      ['false', 'source', 'bottom'],
    ]);
    const [, t, f] = e.handles;
    expect(t.x).toBeLessThan(f.x);
    expect(t.x).toBeGreaterThan(0);
    expect(f.x + f.width).toBeLessThan(e.width);
    expect(t.y + t.height / 2).toBeCloseTo(e.height, -1);
    expect(estimatedGeometry(g.nodes.find((n) => n.type === 'initial')!).handles).toHaveLength(1);
  });
});
