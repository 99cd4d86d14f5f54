import { describe, expect, it } from 'vitest';
import ELK from 'elkjs/lib/elk.bundled.js';
import type { ElkNode } from 'elkjs/lib/elk-api';
import { buildGraph } from '../src/model/graph';
import { layoutGraph, setLayoutEngine } from '../src/model/layout';
import { renameState } from '../src/model/document';
import { patrol, resolver } from './fixtures';

describe('layouts by their input', () => {
  it('lay a container out once however often it is drawn, and again once it changed', async () => {
    const elk = new ELK();
    const asked: string[] = [];
    setLayoutEngine({
      layout: (graph: ElkNode) => {
        asked.push(graph.children!.map((c) => c.id).join(' '));
        return elk.layout(graph);
      },
    });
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
