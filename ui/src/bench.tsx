// The editor's canvas on a generated behavior of ?states=N states (bench/render.mjs loads it):
// times the automatic layout (elkjs in its web worker), the first render until React Flow has
// drawn and measured every node, and one edit of the document until it is drawn again.
// The results go to window.benchResult.

import { StrictMode, useEffect, useMemo, useRef, useState } from 'react';
import { createRoot } from 'react-dom/client';
import { ReactFlowProvider, useNodesInitialized } from '@xyflow/react';
import '@xyflow/react/dist/style.css';
import './ui/styles.css';
import { Canvas } from './ui/canvas/Canvas';
import { generateDocument } from './model/generate';
import { buildGraph } from './model/graph';
import { layoutGraph } from './model/layout';
import { renameState, setPositions } from './model/document';
import type { Resolver } from './model/interface';
import type { BehaviorDocument, StateLibrary } from './model/types';
import library from '../test/fixtures/states.json';
import { installLayoutWorker } from './app/worker';

installLayoutWorker();
const states = Number(new URLSearchParams(location.search).get('states') ?? 500);
const resolver: Resolver = { library: library as StateLibrary, behaviors: new Map(), parameters: [] };
const result: Record<string, number> = { states };
(window as unknown as { benchResult?: Record<string, number> }).benchResult = undefined;

const frame = () => new Promise((r) => requestAnimationFrame(() => setTimeout(r, 0)));

function Bench() {
  const [doc, setDoc] = useState<BehaviorDocument | undefined>();
  const phase = useRef<'layout' | 'render' | 'edit' | 'done'>('layout');
  const t = useRef(0);
  const initialized = useNodesInitialized();
  const selection = useMemo(() => [], []);

  useEffect(() => {
    void (async () => {
      const generated = generateDocument(states);
      const t0 = performance.now();
      const g = buildGraph(generated, [], resolver);
      const laid = await layoutGraph(g.nodes, g.edges);
      result.layoutMs = performance.now() - t0;
      phase.current = 'render';
      t.current = performance.now();
      setDoc(setPositions(generated, [], laid.positions));
    })();
  }, []);

  useEffect(() => {
    if (!doc || !initialized) return;
    void (async () => {
      await frame();
      if (phase.current === 'render') {
        result.renderMs = performance.now() - t.current;
        result.nodes = document.querySelectorAll('.react-flow__node').length;
        phase.current = 'edit';
        t.current = performance.now();
        setDoc((d) => renameState(d!, [], 's0', 'start'));
      } else if (phase.current === 'edit') {
        result.editMs = performance.now() - t.current;
        phase.current = 'done';
        (window as unknown as { benchResult?: Record<string, number> }).benchResult = result;
      }
    })();
  }, [doc, initialized]);

  if (!doc) return <div>laying out {states} states…</div>;
  return <Canvas document={doc} path={[]} resolver={resolver} selection={selection} mode="edit" fitRequest={1} />;
}

createRoot(document.getElementById('root')!).render(
  <StrictMode>
    <ReactFlowProvider>
      <div style={{ width: 1400, height: 900 }}>
        <Bench />
      </div>
    </ReactFlowProvider>
  </StrictMode>,
);
