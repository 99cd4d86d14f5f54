// The quick layout of a large container: the same layered drawing as elkjs's (top to bottom,
// the initial marker first, container outcomes last, a state's successors below it in the order
// of its outcomes), in one linear pass per step instead of elkjs's optimisations, which take
// seconds for hundreds of states. It reads and returns the graph elkjs would get (layout.ts).
//
// Steps: a depth-first search from the initial marker along the outcomes in order turns the
// transitions that lead back (loops) around; each state goes one layer below the lowest of its
// predecessors (longest path); states in a layer are sorted by where their predecessors are
// (barycentres, one sweep down); each state is centred under its predecessors, and
// pushed right of its left neighbour.

import type { ElkNode } from 'elkjs/lib/elk-api';

interface Item {
  id: string;
  width: number;
  height: number;
  constraint?: 'FIRST' | 'LAST';
  /** edges that do not lead back: [target index, position of the source's port in 0..1] */
  out: [number, number][];
  /** the same edges at their target: [source index, place among the source's edges in 0..1] */
  in: [number, number][];
  layer: number;
  order: number;
  x: number;
}

export function quickLayout(graph: ElkNode, spacing: number): ElkNode {
  const children = graph.children ?? [];
  const items: Item[] = children.map((c) => ({
    id: c.id,
    width: c.width ?? 0,
    height: c.height ?? 0,
    constraint: c.layoutOptions?.['elk.layered.layering.layerConstraint'] as Item['constraint'],
    out: [],
    in: [],
    layer: 0,
    order: 0,
    x: 0,
  }));
  const index = new Map(children.map((c, i) => [c.id, i]));
  // a port "node::outcome" by its place among the node's outcomes (the first one leftmost)
  const port = new Map<string, [number, number]>();
  children.forEach((c, i) => {
    const outs = (c.ports ?? []).filter((p) => !p.id.endsWith('::in'));
    outs.forEach((p, k) => port.set(p.id, [i, (k + 0.5) / outs.length]));
    for (const p of c.ports ?? []) if (p.id.endsWith('::in')) port.set(p.id, [i, 0.5]);
  });
  const end = (id: string): [number, number] | undefined => port.get(id) ?? (index.has(id) ? [index.get(id)!, 0.5] : undefined);
  const succ: [number, number][][] = items.map(() => []);
  for (const e of graph.edges ?? []) {
    const s = end(e.sources[0]);
    const t = end(e.targets[0]);
    if (s && t && s[0] !== t[0]) succ[s[0]].push([t[0], s[1]]);
  }
  for (const list of succ) list.sort((a, b) => a[1] - b[1]);

  // Depth-first search, iteratively (a chain of 500 states is 500 deep): an edge to a state still
  // on the path is a loop and is left out of the layering; the finishing order reversed is a
  // topological order of the rest.
  const state = new Uint8Array(items.length); // 0 unseen, 1 on the path, 2 done
  const finished: number[] = [];
  const discovered: number[] = [];
  const roots = [...items.keys()].sort((a, b) => rank(items[a]) - rank(items[b]));
  for (const r of roots) {
    if (state[r]) continue;
    const stack: [number, number][] = [[r, 0]];
    state[r] = 1;
    discovered.push(r);
    while (stack.length) {
      const top = stack[stack.length - 1];
      const [v, k] = top;
      if (k < succ[v].length) {
        top[1]++;
        const [w, at] = succ[v][k];
        if (state[w] === 1) continue;
        items[v].out.push([w, at]);
        if (!state[w]) {
          state[w] = 1;
          discovered.push(w);
          stack.push([w, 0]);
        }
      } else {
        state[v] = 2;
        finished.push(v);
        stack.pop();
      }
    }
  }
  const topological = finished.reverse();
  // the edges left, by where they leave among the source's (one alone leaves from the middle)
  items.forEach((it, v) => it.out.forEach(([w], k) => items[w].in.push([v, (k + 0.5) / it.out.length])));

  // Layers: longest path from the top; the initial marker alone above, the outcomes alone below.
  const hasFirst = items.some((it) => it.constraint === 'FIRST');
  let deepest = 0;
  for (const v of topological) {
    const it = items[v];
    if (it.constraint === 'LAST') continue;
    if (it.constraint !== 'FIRST') it.layer = Math.max(hasFirst ? 1 : 0, ...it.in.map(([u]) => items[u].layer + 1));
    deepest = Math.max(deepest, it.layer);
  }
  for (const it of items) if (it.constraint === 'LAST') it.layer = deepest + 1;
  const layers: number[][] = Array.from({ length: deepest + 2 }, () => []);
  // first seen first: the search's order of discovery follows the outcomes from left to right
  for (const v of discovered) layers[items[v].layer].push(v);
  const renumber = (layer: number[]) => layer.forEach((v, i) => (items[v].order = i));
  layers.forEach(renumber);

  // Order within layers by the barycentre of the predecessors' ports, layer by layer downwards.
  for (const layer of layers.slice(1)) {
    const key = new Map<number, number>();
    for (const v of layer) {
      const ins = items[v].in;
      key.set(v, ins.length ? ins.reduce((sum, [u, at]) => sum + items[u].order + at, 0) / ins.length : items[v].order);
    }
    layer.sort((a, b) => key.get(a)! - key.get(b)! || items[a].order - items[b].order);
    renumber(layer);
  }

  // Coordinates: rows of the layers' heights; each node centred under its predecessors' ports.
  const out: ElkNode[] = [];
  let y = 0;
  for (const layer of layers) {
    if (!layer.length) continue;
    let right = -Infinity;
    for (const v of layer) {
      const it = items[v];
      const wanted = it.in.length ? it.in.reduce((sum, [u, at]) => sum + items[u].x + items[u].width * at, 0) / it.in.length - it.width / 2 : right + spacing;
      it.x = Math.max(Number.isFinite(wanted) ? wanted : 0, right + spacing);
      right = it.x + it.width;
    }
    const height = Math.max(...layer.map((v) => items[v].height));
    for (const v of layer) out.push({ id: items[v].id, x: items[v].x, y, width: items[v].width, height: items[v].height });
    y += height + spacing + 10;
  }
  const left = Math.min(...out.map((c) => c.x!));
  for (const c of out) c.x! -= left;
  return { ...graph, children: out, edges: [] };
}

/** Where a search starts: the initial marker, then the states in their order, the outcomes last. */
function rank(it: Item) {
  return it.constraint === 'FIRST' ? -1 : it.constraint === 'LAST' ? 1 : 0;
}
