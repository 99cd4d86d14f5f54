import { describe, expect, it } from 'vitest';
import ELK from 'elkjs/lib/elk.bundled.js';
import type { ElkNode } from 'elkjs/lib/elk-api';
import { buildGraph, INITIAL_ID, outcomeSize, stateSize, type CanvasNode } from '../src/model/graph';
import { layoutGraph, setLayoutEngine, stagedLayout, type LayoutResult } from '../src/model/layout';
import { renameState } from '../src/model/document';
import { generateDocument } from '../src/model/generate';
import type { BehaviorDocument } from '../src/model/types';
import { patrol, resolver } from './fixtures';

/** The pairs of nodes (states, outcomes, the initial marker) whose boxes overlap. */
function overlapping(nodes: CanvasNode[], r: LayoutResult): string[] {
  const boxes = nodes.flatMap((n) => {
    const size =
      n.type === 'state' ? stateSize(n.data.name, n.data.type, n.data.outcomes.map((o) => o.name)) : n.type === 'outcome' ? outcomeSize(n.data.name) : n.type === 'initial' ? { width: 24, height: 24 } : undefined;
    return size ? [{ id: n.id, x: r.positions[n.id][0], y: r.positions[n.id][1], ...size }] : [];
  });
  const out: string[] = [];
  for (let i = 0; i < boxes.length; i++)
    for (let j = i + 1; j < boxes.length; j++) {
      const [a, b] = [boxes[i], boxes[j]];
      if (a.x < b.x + b.width && b.x < a.x + a.width && a.y < b.y + b.height && b.y < a.y + a.height) out.push(`${a.id} ${b.id}`);
    }
  return out;
}

/** Counts the layouts elkjs is asked for. */
function countingEngine() {
  const elk = new ELK();
  const asked: string[] = [];
  setLayoutEngine({
    layout: (graph: ElkNode) => {
      asked.push(graph.children!.map((c) => c.id).join(' '));
      return elk.layout(graph);
    },
  });
  return asked;
}

describe('layouts by their input', () => {
  it('lay a container out once however often it is drawn, and again once it changed', async () => {
    const asked = countingEngine();
    const d = patrol();
    const g = buildGraph(d, [], resolver(d));
    const first = await layoutGraph(g.nodes, g.edges);
    // the same container again (the runtime's canvas, or back from a nested one), with new objects
    const again = buildGraph(structuredClone(d), [], resolver(d));
    expect(await layoutGraph(again.nodes, again.edges)).toEqual(first);
    expect(asked).toHaveLength(1);
    const renamed = renameState(d, [], 'wait', 'pause');
    const h = buildGraph(renamed, [], resolver(renamed));
    const r = await layoutGraph(h.nodes, h.edges);
    expect(asked).toHaveLength(2);
    expect(asked[1]).toContain('s:pause');
    expect(r.positions['s:pause']).toBeDefined();
  }, 60_000);
});

describe('elkjs\'s layout of small behaviors', () => {
  const cases: [string, BehaviorDocument, string[]][] = [
    ['Patrol', patrol(), []],
    ['its concurrency', patrol(), ['measure']],
    ['30 states', generateDocument(30), []],
    ['100 states', generateDocument(100), []],
  ];
  for (const [name, d, path] of cases)
    it(`puts no two nodes of ${name} on each other, each state below the one before it`, async () => {
      const g = buildGraph(d, path, resolver(d));
      const r = await layoutGraph(g.nodes, g.edges);
      for (const n of g.nodes) expect(r.positions[n.id], n.id).toBeDefined();
      expect(overlapping(g.nodes, r)).toEqual([]);
      if (d.root.states.length >= 30) {
        // a chain with a loop back every tenth state: the loops do not pull states up
        for (let i = 1; i < d.root.states.length; i++) expect(r.positions[`s:s${i}`][1], `s${i}`).toBeGreaterThan(r.positions[`s:s${i - 1}`][1]);
        expect(r.positions[INITIAL_ID][1]).toBeLessThan(r.positions['s:s0'][1]);
      }
    }, 60_000);
});

describe('a container opened', () => {
  it('is drawn at once with the quick layout, then with elkjs\'s, which is drawn at once when opened again', async () => {
    const asked = countingEngine();
    const d = generateDocument(25);
    const g = buildGraph(d, [], resolver(d));
    const first = stagedLayout(g.nodes, g.edges);
    expect(first.refined).toBeDefined();
    for (const n of g.nodes) expect(first.now.positions[n.id], n.id).toBeDefined();
    expect(overlapping(g.nodes, first.now)).toEqual([]);
    // opened again before elkjs answered: the same layout is waited for, not a second one
    const meanwhile = stagedLayout(g.nodes, g.edges);
    expect(meanwhile.refined).toBeDefined();
    const refined = await first.refined!;
    expect(await meanwhile.refined!).toEqual(refined);
    expect(asked).toHaveLength(1);
    expect(refined).not.toEqual(first.now);
    // opened again (new objects, the same content): elkjs's layout at once, elkjs not asked again
    const again = buildGraph(structuredClone(d), [], resolver(d));
    const second = stagedLayout(again.nodes, again.edges);
    expect(second.refined).toBeUndefined();
    expect(second.now).toEqual(refined);
    expect(asked).toHaveLength(1);
  }, 60_000);
  it('of more states than elkjs lays out gets the quick layout alone', () => {
    const asked = countingEngine();
    const d = generateDocument(200);
    const g = buildGraph(d, [], resolver(d));
    const staged = stagedLayout(g.nodes, g.edges);
    expect(staged.refined).toBeUndefined();
    expect(Object.keys(staged.now.positions)).toHaveLength(g.nodes.length);
    expect(asked).toHaveLength(0);
  });
});
