import { describe, expect, it } from 'vitest';
import { canRedo, canUndo, HISTORY_LIMIT, push, redo, startHistory, undo } from '../src/model/history';

describe('history', () => {
  it('undoes and redoes, and a new edit drops the redo', () => {
    let h = startHistory('a');
    h = push(h, 'b');
    h = push(h, 'c');
    expect(canRedo(h)).toBe(false);
    h = undo(h);
    expect(h.present).toBe('b');
    h = undo(h);
    expect(h.present).toBe('a');
    expect(canUndo(h)).toBe(false);
    expect(undo(h)).toBe(h);
    h = redo(h);
    expect(h.present).toBe('b');
    h = push(h, 'x');
    expect(canRedo(h)).toBe(false);
    expect(h.past).toEqual(['a', 'b']);
  });
  it('merges steps of one group made close together', () => {
    let h = startHistory('');
    h = push(h, 'h', 'typing', 1000);
    h = push(h, 'he', 'typing', 1500);
    h = push(h, 'hel', 'typing', 1900);
    expect(h.past).toEqual(['']);
    h = push(h, 'hell', 'typing', 5000);
    expect(h.past).toEqual(['', 'hel']);
    h = push(h, 'hello', 'other', 5100);
    expect(h.past).toEqual(['', 'hel', 'hell']);
  });
  it('ignores a push of the same version, and keeps at most the limit', () => {
    let h = startHistory(0);
    expect(push(h, 0)).toBe(h);
    for (let i = 1; i <= HISTORY_LIMIT + 50; i++) h = push(h, i);
    expect(h.past).toHaveLength(HISTORY_LIMIT);
    expect(h.present).toBe(HISTORY_LIMIT + 50);
  });
});
