import { describe, expect, it } from 'vitest';
import { addState, renameState, setAutonomy, setParameter, setPositions, setTransition, deleteStates, setMeta, setConditions } from '../src/model/document';
import { diffDocuments, formatDiff } from '../src/model/diff';
import { patrol } from './fixtures';

describe('diff', () => {
  it('is empty for the same document', () => {
    expect(diffDocuments(patrol(), patrol())).toEqual({ changes: [], moved: 0 });
  });
  it('says which state was added after which, in words', () => {
    const b = patrol();
    let c = addState(b, [], { kind: 'implementation', implementation: 'Log' }, [0, 0], 'report').doc;
    c = setTransition(c, [], 'report', 'done', 'done');
    c = setTransition(c, [], 'wait', 'done', 'report');
    expect(formatDiff(diffDocuments(b, c))).toEqual([
      '+ state /report (Log): done → done',
      "~ /wait: transition 'done': measure → report",
    ]);
  });
  it('lists removed states, renamed ones as removed and added, and changed fields', () => {
    const b = patrol();
    let c = deleteStates(b, ['measure'], ['read']);
    c = renameState(c, [], 'greet', 'hello');
    c = setAutonomy(c, [], 'wait', 'done', 'low');
    c = setParameter(c, [], 'wait', 'seconds', 2);
    c = setMeta(c, { description: 'changed' });
    const lines = formatDiff(diffDocuments(b, c));
    expect(lines).toContain('− state /measure/read (Wait)');
    expect(lines).toContain('− state /greet (Log)');
    expect(lines).toContain('+ state /hello (Log): done → wait');
    expect(lines).toContain("~ /wait: autonomy 'done': high → low");
    expect(lines).toContain("~ /wait: parameter 'seconds': $pause → 2");
    expect(lines).toContain('~ description: "Drives to a checkpoint and measures it." → "changed"');
    expect(lines).toContain('~ /: initial state: greet → hello');
    expect(lines.some((l) => l.startsWith('~ /measure: conditions:'))).toBe(true);
    // removed, then added, then changed
    expect(lines.findIndex((l) => l.startsWith('−'))).toBeLessThan(lines.findIndex((l) => l.startsWith('+')));
  });
  it('counts moves without listing them', () => {
    const c = setPositions(patrol(), [], { 's:greet': [1, 1], 's:wait': [2, 2], 'o:done': [3, 3] });
    const d = diffDocuments(patrol(), c);
    expect(d.changes).toEqual([]);
    expect(d.moved).toBe(3);
    expect(formatDiff(d)).toEqual(['  (3 elements moved on the canvas)']);
  });
  it('shows conditions readably', () => {
    const c = setConditions(patrol(), ['measure'], [{ outcome: 'failed', when: { read: 'done' } }]);
    expect(formatDiff(diffDocuments(patrol(), c))).toEqual([
      '~ /measure: conditions: measured when read=done & check=true; failed when check=false → failed when read=done',
    ]);
  });
});
