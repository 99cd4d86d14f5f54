// The editor's canvas on a generated behavior of ?states=N states (bench/render.mjs loads it),
// through the editor's own path: the canvas gets a document without positions, lays it out
// (the quick layout at once, then elkjs's from its web worker up to 120 states) and draws it. Times
// the layout, the first render until React Flow has drawn and measured every node it shows, the
// time until elkjs's layout is drawn in its place (`refinedMs`, from the start; the first drawing
// when that is elkjs's already or the container is large), and one edit (a rename) until the
// renamed state is drawn and measured. The results go to window.benchResult.

import { StrictMode, useCallback, useEffect, useMemo, useRef, useState } from 'react';
import { createRoot } from 'react-dom/client';
import { ReactFlowProvider, useNodesInitialized, useReactFlow } from '@xyflow/react';
import '@xyflow/react/dist/style.css';
import './ui/styles.css';
import { Canvas } from './ui/canvas/Canvas';
import { generateDocument } from './model/generate';
import { renameState } from './model/document';
import type { Resolver } from './model/interface';
import type { BehaviorDocument, StateLibrary } from './model/types';
import library from '../test/fixtures/states.json';
import { installLayoutWorker } from './app/worker';

const query = new URLSearchParams(location.search);
const states = Number(query.get('states') ?? 500);
// ?warm=1: the behavior opens once the layout worker has started up, as in the editor opened a
// while after the page
const started = installLayoutWorker();
const resolver: Resolver = { library: library as StateLibrary, behaviors: new Map(), parameters: [] };
const result: Record<string, number> = { states };
const ROOT: string[] = [];
const publish = () => ((window as unknown as { benchResult?: Record<string, number> }).benchResult = result);

const frame = () => new Promise((r) => requestAnimationFrame(() => setTimeout(r, 0)));

function Bench() {
  const [doc, setDoc] = useState<BehaviorDocument>(() => generateDocument(states));
  const phase = useRef<'render' | 'refine' | 'edit' | 'done'>('render');
  const t0 = useMemo(() => performance.now(), []);
  const t = useRef(0);
  const [rendered, setRendered] = useState(false);
  const [refined, setRefined] = useState(false);
  const initialized = useNodesInitialized();
  const flow = useReactFlow();
  const selection = useMemo(() => [], []);
  const onRendered = useCallback((info: { nodes: number; layoutMs: number; refined: boolean }) => {
    if (phase.current === 'render' && !rendered) {
      result.layoutMs = info.layoutMs;
      setRendered(true);
    }
    if (info.refined && phase.current !== 'edit' && phase.current !== 'done') setRefined(true);
  }, [rendered]);

  useEffect(() => {
    if (!rendered || !initialized) return;
    void (async () => {
      await frame();
      if (phase.current === 'render') {
        result.renderMs = performance.now() - t0 - result.layoutMs;
        result.nodes = document.querySelectorAll('.react-flow__node').length;
        phase.current = 'refine';
      }
      if (phase.current === 'refine' && refined) {
        result.refinedMs = performance.now() - t0;
        phase.current = 'edit';
        t.current = performance.now();
        setDoc((d) => renameState(d, [], 's0', 'start'));
      }
    })();
  }, [rendered, refined, initialized, t0]);

  useEffect(() => {
    if (phase.current !== 'edit' || doc.root.states[0].name !== 'start') return;
    void (async () => {
      // drawn and measured (React Flow then knows its handles), in view or not
      while (!flow.getInternalNode('s:start')?.internals.handleBounds) await frame();
      await frame();
      result.editMs = performance.now() - t.current;
      phase.current = 'done';
      publish();
    })();
  }, [doc, flow]);

  return <Canvas document={doc} path={ROOT} resolver={resolver} selection={selection} mode="edit" fitRequest={1} onRendered={onRendered} />;
}

if (query.get('warm')) await started;
createRoot(document.getElementById('root')!).render(
  <StrictMode>
    <ReactFlowProvider>
      <div style={{ width: 1400, height: 900 }}>
        <Bench />
      </div>
    </ReactFlowProvider>
  </StrictMode>,
);
