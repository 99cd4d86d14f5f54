// Synthetic behaviors for the benchmark and the tests: `n` states in one state machine, a chain
// of Wait and Log states with a branch every tenth state (a CheckCondition whose 'false' goes back
// a few states), and no positions, so that the editor has to lay all of it out.

import type { BehaviorDocument, StateEntry } from './types';

export function generateDocument(n: number): BehaviorDocument {
  const states: StateEntry[] = [];
  for (let i = 0; i < n; i++) {
    const name = `s${i}`;
    const next = i + 1 < n ? `s${i + 1}` : 'finished';
    if (i % 10 === 9) {
      states.push({
        name,
        implementation: 'CheckCondition',
        parameters: { predicate: 'x ~= nil' },
        remapping: { input_value: 'counter' },
        transitions: { true: next, false: `s${Math.max(0, i - 3)}` },
        autonomy: { false: 'high' },
      });
    } else if (i % 2 === 0) {
      states.push({ name, implementation: 'Wait', parameters: { seconds: 0.1 }, transitions: { done: next } });
    } else {
      states.push({ name, implementation: 'Log', parameters: { text: `step ${i}` }, transitions: { done: next } });
    }
  }
  return {
    format: 1,
    name: `Generated ${n}`,
    description: `${n} states in a chain, for the benchmark`,
    author: 'generate.ts',
    interface: { outcomes: ['finished'] },
    userdata: { counter: 0 },
    root: { container: 'state_machine', initial: 's0', states },
  };
}
