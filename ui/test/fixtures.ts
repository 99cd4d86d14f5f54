import { readFileSync } from 'node:fs';
import { dirname, join } from 'node:path';
import { fileURLToPath } from 'node:url';
import type { BehaviorDocument, StateLibrary } from '../src/model/types';
import type { Resolver } from '../src/model/interface';

const here = dirname(fileURLToPath(import.meta.url));

/** `tandem states --json`, as the station serves it at /api/states. */
export const library: StateLibrary = JSON.parse(readFileSync(join(here, 'fixtures/states.json'), 'utf8'));

export function resolver(doc?: BehaviorDocument, behaviors: BehaviorDocument[] = []): Resolver {
  return { library, behaviors: new Map(behaviors.map((b) => [b.name, b])), parameters: doc?.parameters ?? [] };
}

/** A small behavior with every kind of container (the shape of docs/behavior-format.md's example). */
export function patrol(): BehaviorDocument {
  return {
    format: 1,
    name: 'Patrol Checkpoint',
    description: 'Drives to a checkpoint and measures it.',
    author: 'Tandem team',
    parameters: [
      { name: 'greeting', type: 'text', default: 'Starting.' },
      { name: 'pause', type: 'number', default: 0.5, min: 0, max: 10 },
    ],
    interface: { outcomes: ['done', 'failed'], input_keys: ['start_pose'] },
    userdata: { start_pose: { x: 0, y: 0 } },
    root: {
      container: 'state_machine',
      initial: 'greet',
      layout: { outcomes: { done: [900, 40], failed: [900, 200] }, notes: [{ text: 'a note', position: [40, 320] }] },
      states: [
        { name: 'greet', implementation: 'Log', parameters: { text: { $param: 'greeting' } }, transitions: { done: 'wait' }, position: [40, 40] },
        { name: 'wait', implementation: 'Wait', parameters: { seconds: { $param: 'pause' } }, transitions: { done: 'measure' }, autonomy: { done: 'high' }, position: [200, 40] },
        {
          name: 'measure',
          container: 'concurrency',
          outcomes: ['measured', 'failed'],
          transitions: { measured: 'decide', failed: 'failed' },
          position: [400, 40],
          conditions: [
            { outcome: 'measured', when: { read: 'done', check: 'true' } },
            { outcome: 'failed', when: { check: 'false' } },
          ],
          states: [
            { name: 'read', implementation: 'Wait' },
            { name: 'check', implementation: 'CheckCondition', parameters: { predicate: 'x.x >= 0' }, remapping: { input_value: 'start_pose' } },
          ],
        },
        {
          name: 'decide',
          container: 'priority',
          outcomes: ['ok', 'redo'],
          transitions: { ok: 'done', redo: 'failed' },
          initial: 'ask',
          position: [600, 40],
          states: [
            { name: 'ask', implementation: 'OperatorDecision', parameters: { outcomes: ['ok', 'redo'] }, transitions: { ok: 'ok', redo: 'redo' }, autonomy: { redo: 'full' } },
          ],
        },
      ],
    },
  };
}
