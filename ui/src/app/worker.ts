// elkjs in a web worker: a layout of hundreds of states never blocks the page.

import ELK from 'elkjs/lib/elk-api.js';
import workerUrl from 'elkjs/lib/elk-worker.min.js?url';
import { setLayoutEngine } from '../model/layout';

/** Resolves once the worker has run its first layout. */
export function installLayoutWorker(): Promise<unknown> {
  if (typeof Worker === 'undefined') return Promise.resolve();
  const elk = new ELK({ workerFactory: () => new Worker(workerUrl) });
  setLayoutEngine(elk);
  // A first layout at start-up, of two states: elkjs's code is compiled on its first run, which
  // then does not hold up the first behavior opened (bench/render.mjs --warm).
  const state = (id: string) => ({
    id,
    width: 150,
    height: 78,
    ports: [
      { id: `${id}::done`, layoutOptions: { 'elk.port.side': 'SOUTH' } },
      { id: `${id}::in`, layoutOptions: { 'elk.port.side': 'NORTH' } },
    ],
    layoutOptions: { 'elk.portConstraints': 'FIXED_ORDER' },
  });
  return elk.layout({
    id: 'warm-up',
    layoutOptions: { 'elk.algorithm': 'layered', 'elk.direction': 'DOWN', 'elk.layered.considerModelOrder.strategy': 'NODES_AND_EDGES' },
    children: [state('a'), state('b')],
    edges: [{ id: 'e', sources: ['a::done'], targets: ['b::in'] }],
  });
}
