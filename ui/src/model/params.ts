// Parameter values between typed form fields and JSON values.

import type { Json, ParameterSpec } from './types';
import { isParamRef } from './types';

export interface Parsed {
  value?: Json;
  error?: string;
}

/** Reads what a form field holds as a value of the parameter's type. "" means "no value" (the default). */
export function parseField(type: string, text: string, spec?: Pick<ParameterSpec, 'min' | 'max' | 'options'>): Parsed {
  const t = text.trim();
  switch (type) {
    case 'number':
    case 'integer': {
      if (t === '') return {};
      const n = Number(t);
      if (!Number.isFinite(n)) return { error: `'${text}' is no number` };
      if (type === 'integer' && !Number.isInteger(n)) return { error: `'${text}' is no whole number` };
      if (spec?.min !== undefined && n < spec.min) return { error: `at least ${spec.min}` };
      if (spec?.max !== undefined && n > spec.max) return { error: `at most ${spec.max}` };
      return { value: n };
    }
    case 'bool':
      if (t === '') return {};
      if (t === 'true') return { value: true };
      if (t === 'false') return { value: false };
      return { error: 'true or false' };
    case 'enum':
      if (t === '') return {};
      if (spec?.options && !spec.options.includes(t)) return { error: `one of ${spec.options.join(', ')}` };
      return { value: t };
    case 'text':
      return { value: text };
    default:
      // yaml, any: JSON (which is YAML), or else the text itself
      if (t === '') return {};
      try {
        return { value: JSON.parse(t) as Json };
      } catch {
        return { value: text };
      }
  }
}

/** What a form field shows for a value. */
export function formatField(type: string, value: Json | undefined): string {
  if (value === undefined) return '';
  if (value === null) return type === 'text' || type === 'enum' ? '' : 'null';
  if (type === 'text' || type === 'enum') return typeof value === 'string' ? value : JSON.stringify(value);
  if (type === 'number' || type === 'integer' || type === 'bool') return String(value);
  if (typeof value === 'string') {
    // a text that would read back as something else is shown as JSON text
    try {
      JSON.parse(value);
      return JSON.stringify(value);
    } catch {
      return value;
    }
  }
  return JSON.stringify(value);
}

/** A short rendering of a value for the canvas and the diff. */
export function describeValue(value: Json | undefined): string {
  if (value === undefined) return '(default)';
  if (isParamRef(value)) return `$${value.$param}`;
  const s = typeof value === 'string' ? JSON.stringify(value) : JSON.stringify(value);
  return s.length > 60 ? s.slice(0, 57) + '...' : s;
}

/** The default value a new behavior parameter of a type gets. */
export function defaultFor(type: string, options?: string[]): Json {
  switch (type) {
    case 'number':
    case 'integer':
      return 0;
    case 'bool':
      return false;
    case 'enum':
      return options?.[0] ?? '';
    case 'yaml':
      return null;
    default:
      return '';
  }
}
