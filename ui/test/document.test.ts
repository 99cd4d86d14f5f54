import { describe, expect, it } from 'vitest';
import {
  addCondition,
  addNote,
  addState,
  allStates,
  container,
  copyStates,
  deepestContainer,
  deleteNotes,
  deleteStates,
  EditError,
  fileNameFor,
  moveCondition,
  newDocument,
  pasteStates,
  renameBehaviorParameter,
  renameState,
  setAutonomy,
  setContainerOutcomes,
  setContainerUserdata,
  setInitial,
  setMeta,
  setParameter,
  setPositions,
  setRemapping,
  setTransition,
  stateAt,
  takeOverOutcome,
  uniqueName,
} from '../src/model/document';
import type { BehaviorDocument } from '../src/model/types';
import { patrol } from './fixtures';

describe('addressing', () => {
  it('finds containers and states by path', () => {
    const d = patrol();
    expect(container(d, []).outcomes).toEqual(['done', 'failed']);
    expect(container(d, ['measure']).kind).toBe('concurrency');
    expect(stateAt(d, '/measure/check')?.entry.implementation).toBe('CheckCondition');
    expect(stateAt(d, '/nothing')).toBeUndefined();
    expect(deepestContainer(d, '/decide/ask')).toEqual(['decide']);
    expect(deepestContainer(d, '/wait')).toEqual([]);
    expect(allStates(d).map((s) => s.path)).toEqual(['/greet', '/wait', '/measure', '/measure/read', '/measure/check', '/decide', '/decide/ask']);
  });
  it('never changes the document it is given', () => {
    const d = patrol();
    const before = JSON.stringify(d);
    addState(d, [], { kind: 'implementation', implementation: 'Wait' });
    renameState(d, [], 'wait', 'pause');
    deleteStates(d, [], ['greet']);
    expect(JSON.stringify(d)).toBe(before);
  });
});

describe('states', () => {
  it('adds states with unique names and makes the first one initial', () => {
    let d = newDocument('Test');
    let r = addState(d, [], { kind: 'implementation', implementation: 'Wait' }, [10.4, 20.6]);
    d = r.doc;
    expect(r.name).toBe('wait');
    expect(d.root.initial).toBe('wait');
    expect(d.root.states[0].position).toEqual([10, 21]);
    r = addState(d, [], { kind: 'implementation', implementation: 'Wait' });
    expect(r.name).toBe('wait_2');
    expect(r.doc.root.initial).toBe('wait');
    r = addState(r.doc, [], { kind: 'container', container: 'concurrency' });
    expect(r.doc.root.states[2]).toMatchObject({ name: 'concurrent', container: 'concurrency', outcomes: ['finished'], states: [], conditions: [] });
    r = addState(r.doc, [], { kind: 'implementation', implementation: 'OperatorDecision' });
    expect(r.name).toBe('operator_decision');
    expect(() => addState(r.doc, [], { kind: 'implementation', implementation: 'Log' }, undefined, 'wait')).toThrow(EditError);
  });
  it('unique names count on from a numbered name', () => {
    expect(uniqueName(['a', 'a_2'], 'a')).toBe('a_3');
    expect(uniqueName(['s_9'], 's_9')).toBe('s_10');
    expect(uniqueName([], '3d scan')).toBe('s_3d_scan');
  });
  it('renames a state and everything that names it', () => {
    let d = renameState(patrol(), [], 'greet', 'hello');
    expect(d.root.initial).toBe('hello');
    d = renameState(d, [], 'wait', 'pause');
    expect(d.root.states[0].transitions).toEqual({ done: 'pause' });
    d = renameState(d, ['measure'], 'check', 'arm_ok');
    expect(d.root.states[2].states![1].conditions).toBeUndefined();
    expect(container(d, ['measure']).body.conditions).toEqual([
      { outcome: 'measured', when: { read: 'done', arm_ok: 'true' } },
      { outcome: 'failed', when: { arm_ok: 'false' } },
    ]);
    expect(() => renameState(d, [], 'pause', 'measure')).toThrow(/exists already/);
    expect(() => renameState(d, [], 'pause', '2x')).toThrow(/identifier/);
    expect(() => renameState(d, [], 'pause', 'done')).toThrow(/outcome/);
  });
  it('deletes states, their incoming transitions and their conditions', () => {
    let d = deleteStates(patrol(), [], ['wait', 'greet']);
    expect(d.root.states.map((s) => s.name)).toEqual(['measure', 'decide']);
    expect(d.root.initial).toBe('measure');
    d = deleteStates(patrol(), ['measure'], ['check']);
    expect(container(d, ['measure']).body.conditions).toEqual([{ outcome: 'measured', when: { read: 'done' } }]);
    d = deleteStates(patrol(), [], ['measure']);
    expect(d.root.states[1].transitions).toBeUndefined();
  });
  it('connects outcomes, to siblings and to container outcomes', () => {
    let d = setTransition(patrol(), [], 'greet', 'done', 'failed');
    expect(d.root.states[0].transitions).toEqual({ done: 'failed' });
    d = setTransition(d, [], 'greet', 'done', undefined);
    expect(d.root.states[0].transitions).toBeUndefined();
    expect(() => setTransition(d, [], 'greet', 'done', 'nowhere')).toThrow(/neither/);
    expect(() => setTransition(d, ['measure'], 'read', 'done', 'check')).toThrow(/concurrency/);
  });
  it('sets autonomy, parameters, references and remapping per outcome and key', () => {
    let d = setAutonomy(patrol(), [], 'greet', 'done', 'full');
    expect(d.root.states[0].autonomy).toEqual({ done: 'full' });
    d = setAutonomy(d, [], 'greet', 'done', undefined);
    expect(d.root.states[0].autonomy).toBeUndefined();
    d = setParameter(d, [], 'wait', 'seconds', 3);
    expect(d.root.states[1].parameters).toEqual({ seconds: 3 });
    d = setParameter(d, [], 'wait', 'seconds', { $param: 'pause' });
    expect(d.root.states[1].parameters).toEqual({ seconds: { $param: 'pause' } });
    d = setParameter(d, [], 'wait', 'seconds', undefined);
    expect(d.root.states[1].parameters).toBeUndefined();
    d = setRemapping(d, ['measure'], 'check', 'input_value', 'input_value');
    expect(container(d, ['measure']).states[1].remapping).toBeUndefined();
    d = setRemapping(d, ['measure'], 'check', 'input_value', 'pose');
    expect(container(d, ['measure']).states[1].remapping).toEqual({ input_value: 'pose' });
  });
  it('sets the initial state, but not in a concurrency container', () => {
    expect(setInitial(patrol(), [], 'wait').root.initial).toBe('wait');
    expect(() => setInitial(patrol(), [], 'nobody')).toThrow();
    expect(() => setInitial(patrol(), ['measure'], 'read')).toThrow(/concurrency/);
  });
});

describe('containers', () => {
  it('renames an outcome everywhere: transitions inside, the parent, conditions, layout', () => {
    const d = setContainerOutcomes(patrol(), ['decide'], ['accepted', 'redo'], { ok: 'accepted' });
    expect(container(d, ['decide']).states[0].transitions).toEqual({ ok: 'accepted', redo: 'redo' });
    expect(d.root.states[3].transitions).toEqual({ accepted: 'done', redo: 'failed' });
    const r = setContainerOutcomes(patrol(), [], ['success', 'failed'], { done: 'success' });
    expect(r.interface.outcomes).toEqual(['success', 'failed']);
    expect(r.root.layout?.outcomes).toEqual({ success: [900, 40], failed: [900, 200] });
    expect(r.root.states[3].transitions).toEqual({ ok: 'success', redo: 'failed' });
  });
  it('removing an outcome drops the transitions to it', () => {
    const d = setContainerOutcomes(patrol(), [], ['done']);
    expect(d.root.states[3].transitions).toEqual({ ok: 'done' });
    expect(() => setContainerOutcomes(patrol(), [], ['done', 'preempted'])).toThrow(/reserved/);
    expect(() => setContainerOutcomes(patrol(), [], ['done', 'done'])).toThrow(/twice/);
    expect(() => setContainerOutcomes(patrol(), [], ['greet'])).toThrow(/name of a state/);
  });
  it('adds and orders concurrency conditions, once each', () => {
    let d = addCondition(patrol(), ['measure'], 'failed', { read: 'done' });
    expect(container(d, ['measure']).body.conditions).toHaveLength(3);
    expect(addCondition(d, ['measure'], 'failed', { read: 'done' })).toBe(d);
    d = moveCondition(d, ['measure'], 2, -1);
    expect(container(d, ['measure']).body.conditions![1]).toEqual({ outcome: 'failed', when: { read: 'done' } });
    expect(moveCondition(d, ['measure'], 0, -1)).toBe(d);
  });
  it('sets default userdata of the root and of nested containers', () => {
    let d = setContainerUserdata(patrol(), [], { start_pose: null, tries: 2 });
    expect(d.userdata).toEqual({ start_pose: null, tries: 2 });
    d = setContainerUserdata(d, ['measure'], { samples: 3 });
    expect(container(d, ['measure']).userdata).toEqual({ samples: 3 });
    d = setContainerUserdata(d, [], {});
    expect(d.userdata).toBeUndefined();
  });
});

describe('canvas elements', () => {
  it('keeps positions of states, outcomes and notes', () => {
    let d = setPositions(patrol(), [], { 's:greet': [1.2, 2.7], 'o:done': [5, 6], 'n:0': [7, 8], 's:missing': [0, 0] });
    expect(d.root.states[0].position).toEqual([1, 3]);
    expect(d.root.layout?.outcomes?.done).toEqual([5, 6]);
    expect(d.root.layout?.notes?.[0].position).toEqual([7, 8]);
    d = addNote(d, ['measure'], 'inside', [0, 0]);
    expect(container(d, ['measure']).body.layout?.notes).toEqual([{ text: 'inside', position: [0, 0] }]);
    d = deleteNotes(d, ['measure'], [0]);
    expect(container(d, ['measure']).body.layout).toBeUndefined();
  });
  it('copies and pastes states with new names, keeping transitions among the copies', () => {
    const d = patrol();
    const clip = copyStates(d, [], ['greet', 'wait']);
    const r = pasteStates(d, [], clip);
    expect(r.names).toEqual(['greet_2', 'wait_2']);
    const pasted = r.doc.root.states.slice(-2);
    expect(pasted[0].transitions).toEqual({ done: 'wait_2' });
    expect(pasted[1].transitions).toBeUndefined(); // 'measure' was not copied
    expect(pasted[0].position).toEqual([80, 80]);
    // into a concurrency container: no transitions at all
    const inside = pasteStates(d, ['measure'], clip);
    expect(container(inside.doc, ['measure']).states.slice(-2).every((s) => !s.transitions)).toBe(true);
    // into a new, empty machine: the first pasted becomes initial
    const fresh = pasteStates(newDocument('X'), [], clip);
    expect(fresh.doc.root.initial).toBe('greet');
  });
});

describe('the behavior', () => {
  it('renames a behavior parameter and its references', () => {
    const d = renameBehaviorParameter(patrol(), 'pause', 'delay');
    expect(d.parameters?.map((p) => p.name)).toEqual(['greeting', 'delay']);
    expect(d.root.states[1].parameters).toEqual({ seconds: { $param: 'delay' } });
    expect(() => renameBehaviorParameter(d, 'delay', 'greeting')).toThrow(/exists/);
  });
  it('sets the overview and drops empty optional fields', () => {
    const d = setMeta(patrol(), { description: 'new', tags: [], date: '' });
    expect(d.description).toBe('new');
    expect('tags' in d).toBe(false);
    expect('date' in d).toBe(false);
    expect(setMeta(d, { tags: ['a'] }).tags).toEqual(['a']);
  });
  it('names files after behaviors', () => {
    expect(fileNameFor('Patrol Checkpoint')).toBe('patrol_checkpoint.yaml');
    expect(fileNameFor('InspectSite v2')).toBe('inspect_site_v2.yaml');
    expect(fileNameFor('!!!')).toBe('behavior.yaml');
  });
});

// One checkpoint of the site patrol (docs/sim.md): go, lift, read, report, inside a state machine
// whose outcomes are done and failed.
function checkpoint(): BehaviorDocument {
  return {
    format: 1,
    name: 'Patrol',
    description: '',
    author: '',
    interface: { outcomes: ['done', 'failed'] },
    root: {
      container: 'state_machine',
      initial: 'cp3',
      states: [
        {
          name: 'cp3',
          container: 'state_machine',
          outcomes: ['done', 'failed'],
          transitions: { done: 'done', failed: 'failed' },
          initial: 'go',
          states: [
            { name: 'go', implementation: 'NavigateToCheckpoint', parameters: { checkpoint: 'cp3' }, transitions: { reached: 'lift', blocked: 'go', unreachable: 'failed' }, autonomy: { reached: 'off', blocked: 'low', unreachable: 'high' } },
            { name: 'lift', implementation: 'PositionArm', parameters: { height: 1.6 }, transitions: { done: 'read', failed: 'failed' }, autonomy: { done: 'high', failed: 'high' } },
            { name: 'read', implementation: 'MeasureGauge', parameters: { checkpoint: 'cp3' }, transitions: { done: 'done', failed: 'failed' } },
          ],
        },
      ],
    },
  };
}

describe('a new state taking over an outcome', () => {
  it('instead of failing the container: it leads on through the container outcome of its own name, with the shared parameters', () => {
    const { doc, name } = takeOverOutcome(checkpoint(), ['cp3'], 'go', 'unreachable', { kind: 'implementation', implementation: 'SkipCheckpoint' }, ['done'], ['checkpoint', 'reason']);
    expect(name).toBe('skip_checkpoint');
    const v = container(doc, ['cp3']);
    expect(v.states.find((s) => s.name === 'go')).toMatchObject({ transitions: { reached: 'lift', blocked: 'go', unreachable: 'skip_checkpoint' }, autonomy: { reached: 'off', blocked: 'low' } });
    expect(v.states.find((s) => s.name === 'go')!.autonomy).not.toHaveProperty('unreachable');
    expect(v.states.find((s) => s.name === name)).toMatchObject({ implementation: 'SkipCheckpoint', parameters: { checkpoint: 'cp3' }, transitions: { done: 'done' } });
    expect(v.body.initial).toBe('go');
  });

  it('between two states: it goes where the outcome went', () => {
    const { doc, name } = takeOverOutcome(checkpoint(), ['cp3'], 'lift', 'done', { kind: 'implementation', implementation: 'SetFlippers' }, ['done'], ['deployed'], [200, 300]);
    const v = container(doc, ['cp3']);
    expect(v.states.find((s) => s.name === 'lift')).toMatchObject({ transitions: { done: name, failed: 'failed' }, autonomy: { failed: 'high' } });
    expect(v.states.find((s) => s.name === name)).toEqual({ name: 'set_flippers', implementation: 'SetFlippers', transitions: { done: 'read' }, position: [200, 300] });
  });

  it('an outcome that led nowhere leaves the new state unconnected; a container outcome it lacks leads to the old target', () => {
    let d = setTransition(checkpoint(), ['cp3'], 'read', 'failed', undefined);
    const a = takeOverOutcome(d, ['cp3'], 'read', 'failed', { kind: 'implementation', implementation: 'Log' }, ['done'], ['text']);
    expect(container(a.doc, ['cp3']).states.find((s) => s.name === 'log')).toEqual({ name: 'log', implementation: 'Log' });
    d = checkpoint();
    const b = takeOverOutcome(d, ['cp3'], 'go', 'unreachable', { kind: 'implementation', implementation: 'Decision' }, ['left', 'right'], []);
    expect(container(b.doc, ['cp3']).states.find((s) => s.name === 'decision')!.transitions).toEqual({ left: 'failed', right: 'failed' });
  });

  it('is refused inside a concurrency container and for a state that is not there', () => {
    const d = addState(checkpoint(), [], { kind: 'container', container: 'concurrency' }).doc;
    const c = addState(d, ['concurrent'], { kind: 'implementation', implementation: 'Wait' }).doc;
    expect(() => takeOverOutcome(c, ['concurrent'], 'wait', 'done', { kind: 'implementation', implementation: 'Log' }, ['done'], [])).toThrow(EditError);
    expect(() => takeOverOutcome(checkpoint(), ['cp3'], 'nope', 'done', { kind: 'implementation', implementation: 'Log' }, ['done'], [])).toThrow(/no state 'nope'/);
  });
});
