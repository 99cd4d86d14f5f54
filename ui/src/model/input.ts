// Operator input prompts (the Input state, tandem/states/input.hpp): the form fields of each
// request type, and the answer the robot accepts built from what the operator typed.

import type { Json } from './types';
import type { InputRequest } from './runtime';

export interface InputField {
  name: string;
  label: string;
  initial: string;
}

const xyz = ['x', 'y', 'z'];

export function fieldsFor(request: InputRequest): InputField[] {
  switch (request.type) {
    case 'number':
      return [{ name: 'value', label: 'Number', initial: '' }];
    case 'point2d':
      return ['x', 'y'].map((k) => ({ name: k, label: k, initial: '' }));
    case 'point3d':
      return xyz.map((k) => ({ name: k, label: k, initial: '' }));
    case 'pose':
      return [
        ...xyz.map((k) => ({ name: 'p' + k, label: 'position ' + k, initial: '' })),
        ...['x', 'y', 'z', 'w'].map((k) => ({ name: 'q' + k, label: 'orientation ' + k, initial: k === 'w' ? '1' : '0' })),
      ];
    case 'selection':
      return [{ name: 'value', label: 'Choice', initial: request.options?.[0] ?? '' }];
    default:
      return [{ name: 'value', label: 'Text', initial: '' }];
  }
}

export interface Answer {
  value?: Json;
  error?: string;
}

function num(values: Record<string, string>, k: string, label: string): number | string {
  const t = (values[k] ?? '').trim();
  if (t === '') return `${label} is missing`;
  const n = Number(t);
  return Number.isFinite(n) ? n : `${label}: '${t}' is no number`;
}

export function answerOf(request: InputRequest, values: Record<string, string>): Answer {
  const collect = (keys: string[], labels: string[]): Record<string, number> | string => {
    const out: Record<string, number> = {};
    for (let i = 0; i < keys.length; i++) {
      const v = num(values, keys[i], labels[i]);
      if (typeof v === 'string') return v;
      out[labels[i].split(' ').pop()!] = v;
    }
    return out;
  };
  switch (request.type) {
    case 'number': {
      const v = num(values, 'value', 'the number');
      if (typeof v === 'string') return { error: v };
      if (request.min !== undefined && request.min !== null && v < request.min) return { error: `at least ${request.min}` };
      if (request.max !== undefined && request.max !== null && v > request.max) return { error: `at most ${request.max}` };
      return { value: v };
    }
    case 'point2d':
    case 'point3d': {
      const keys = request.type === 'point2d' ? ['x', 'y'] : xyz;
      const p = collect(keys, keys);
      return typeof p === 'string' ? { error: p } : { value: p };
    }
    case 'pose': {
      const position = collect(['px', 'py', 'pz'], ['position x', 'position y', 'position z']);
      if (typeof position === 'string') return { error: position };
      const orientation = collect(['qx', 'qy', 'qz', 'qw'], ['orientation x', 'orientation y', 'orientation z', 'orientation w']);
      if (typeof orientation === 'string') return { error: orientation };
      if (Object.values(orientation).every((v) => v === 0)) return { error: 'the orientation is no rotation: all four are 0' };
      return { value: { position, orientation } };
    }
    case 'selection': {
      const v = values.value ?? '';
      if (!(request.options ?? []).includes(v)) return { error: `choose one of ${(request.options ?? []).join(', ')}` };
      return { value: v };
    }
    default:
      return { value: values.value ?? '' };
  }
}
