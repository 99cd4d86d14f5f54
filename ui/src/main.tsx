import { StrictMode } from 'react';
import { createRoot } from 'react-dom/client';
import '@xyflow/react/dist/style.css';
import './ui/styles.css';
import { Session } from './app/session';
import { App } from './ui/App';
import { installLayoutWorker } from './app/worker';

void installLayoutWorker();
const session = new Session();
session.restoreLogin();
// For the end-to-end tests and the benchmark: the page's session, to look at (never to fake).
(window as unknown as { tandem: Session }).tandem = session;

createRoot(document.getElementById('root')!).render(
  <StrictMode>
    <App session={session} />
  </StrictMode>,
);
