// elkjs in a web worker: a layout of hundreds of states never blocks the page.

import ELK from 'elkjs/lib/elk-api.js';
import workerUrl from 'elkjs/lib/elk-worker.min.js?url';
import { setLayoutEngine } from '../model/layout';

export function installLayoutWorker() {
  if (typeof Worker === 'undefined') return;
  setLayoutEngine(new ELK({ workerFactory: () => new Worker(workerUrl) }));
}
