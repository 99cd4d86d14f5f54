import { describe, expect, it } from 'vitest';
import { answerOf, fieldsFor } from '../src/model/input';
import { defaultFor, describeValue, formatField, parseField } from '../src/model/params';

describe('input prompts', () => {
  it('have fields by type', () => {
    expect(fieldsFor({ type: 'number' }).map((f) => f.name)).toEqual(['value']);
    expect(fieldsFor({ type: 'point3d' }).map((f) => f.name)).toEqual(['x', 'y', 'z']);
    expect(fieldsFor({ type: 'pose' }).map((f) => [f.name, f.initial])).toEqual([
      ['px', ''], ['py', ''], ['pz', ''], ['qx', '0'], ['qy', '0'], ['qz', '0'], ['qw', '1'],
    ]);
    expect(fieldsFor({ type: 'selection', options: ['a', 'b'] })[0].initial).toBe('a');
  });
  it('build the answers the Input state accepts', () => {
    expect(answerOf({ type: 'number', min: 0, max: 5 }, { value: ' 3.5 ' })).toEqual({ value: 3.5 });
    expect(answerOf({ type: 'number', min: 0, max: 5 }, { value: '7' }).error).toBe('at most 5');
    expect(answerOf({ type: 'number' }, { value: 'x' }).error).toMatch(/no number/);
    expect(answerOf({ type: 'text' }, { value: 'hi' })).toEqual({ value: 'hi' });
    expect(answerOf({ type: 'point2d' }, { x: '1', y: '-2' })).toEqual({ value: { x: 1, y: -2 } });
    expect(answerOf({ type: 'point3d' }, { x: '1', y: '2' }).error).toMatch(/z is missing/);
    expect(answerOf({ type: 'pose' }, { px: '1', py: '2', pz: '3', qx: '0', qy: '0', qz: '0', qw: '1' })).toEqual({
      value: { position: { x: 1, y: 2, z: 3 }, orientation: { x: 0, y: 0, z: 0, w: 1 } },
    });
    expect(answerOf({ type: 'pose' }, { px: '1', py: '2', pz: '3', qx: '0', qy: '0', qz: '0', qw: '0' }).error).toMatch(/no rotation/);
    expect(answerOf({ type: 'selection', options: ['left', 'right'] }, { value: 'right' })).toEqual({ value: 'right' });
    expect(answerOf({ type: 'selection', options: ['left'] }, { value: 'up' }).error).toMatch(/one of left/);
  });
});

describe('parameter fields', () => {
  it('read typed values', () => {
    expect(parseField('number', '2.5')).toEqual({ value: 2.5 });
    expect(parseField('number', '')).toEqual({});
    expect(parseField('integer', '2.5').error).toMatch(/whole/);
    expect(parseField('number', '11', { max: 10 }).error).toBe('at most 10');
    expect(parseField('bool', 'true')).toEqual({ value: true });
    expect(parseField('enum', 'b', { options: ['a'] }).error).toMatch(/one of a/);
    expect(parseField('text', '')).toEqual({ value: '' });
    expect(parseField('yaml', '[1, 2]')).toEqual({ value: [1, 2] });
    expect(parseField('yaml', 'ok, stop')).toEqual({ value: 'ok, stop' });
    expect(parseField('any', '{"x": 1}')).toEqual({ value: { x: 1 } });
  });
  it('show values, and read back what they show', () => {
    for (const [type, value] of [['yaml', '12'], ['yaml', [1, 'a']], ['yaml', 'plain'], ['number', 3], ['text', 'x y'], ['yaml', null]] as const) {
      expect(parseField(type, formatField(type, value as never)).value).toEqual(value);
    }
    expect(describeValue({ $param: 'speed' })).toBe('$speed');
    expect(describeValue(undefined)).toBe('(default)');
    expect(defaultFor('enum', ['x'])).toBe('x');
  });
});
