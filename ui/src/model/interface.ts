// What a state instantiation looks like from outside: its outcomes, input and output keys, and the
// parameters it takes. For a state of an implementation that is its declaration (the state library);
// for one whose interface depends on its parameters (Decision, OperatorDecision, FlexibleCalculation,
// ...), the lists its `outcomes` / `input_keys` parameters name; for a nested container its own
// declaration; for an embedded behavior that behavior's interface.

import type { BehaviorDocument, BehaviorParameter, Json, ParameterSpec, StateEntry, StateImplementation, StateLibrary } from './types';
import { isParamRef } from './types';

export interface StateInterface {
  outcomes: string[];
  inputKeys: string[];
  outputKeys: string[];
  /** false when the implementation or the embedded behavior is unknown here */
  known: boolean;
  implementation?: StateImplementation;
  embedded?: BehaviorDocument;
}

export interface Resolver {
  library: StateLibrary | undefined;
  /** embedded behaviors by name */
  behaviors: Map<string, BehaviorDocument>;
  /** the behavior parameters of the document the state belongs to (for !param references) */
  parameters: BehaviorParameter[];
}

export function implementationOf(library: StateLibrary | undefined, name: string | undefined): StateImplementation | undefined {
  if (!library || !name) return undefined;
  return library.states.find((s) => s.name === name);
}

/** A list parameter: a JSON list of names, or one text of names separated by commas. */
export function namesOf(value: Json | undefined): string[] | undefined {
  if (Array.isArray(value)) return value.filter((v): v is string => typeof v === 'string');
  if (typeof value === 'string') {
    return value
      .split(',')
      .map((s) => s.trim())
      .filter((s) => s.length > 0);
  }
  return undefined;
}

function parameterValue(entry: StateEntry, name: string, r: Resolver): Json | undefined {
  const v = entry.parameters?.[name];
  if (isParamRef(v)) return r.parameters.find((p) => p.name === v.$param)?.default;
  return v;
}

export function interfaceOf(entry: StateEntry, r: Resolver): StateInterface {
  if (entry.container) {
    return {
      outcomes: entry.outcomes ?? [],
      inputKeys: entry.input_keys ?? [],
      outputKeys: entry.output_keys ?? [],
      known: true,
    };
  }
  if (entry.behavior !== undefined) {
    const embedded = r.behaviors.get(entry.behavior);
    if (!embedded) return { outcomes: Object.keys(entry.transitions ?? {}), inputKeys: [], outputKeys: [], known: false };
    return {
      outcomes: embedded.interface.outcomes ?? [],
      inputKeys: embedded.interface.input_keys ?? [],
      outputKeys: embedded.interface.output_keys ?? [],
      known: true,
      embedded,
    };
  }
  const impl = implementationOf(r.library, entry.implementation);
  if (!impl) return { outcomes: Object.keys(entry.transitions ?? {}), inputKeys: [], outputKeys: [], known: false };
  let outcomes = impl.outcomes;
  let inputKeys = impl.input_keys.map((k) => k.name);
  if (impl.parameter_dependent) {
    if (impl.parameters.some((p) => p.name === 'outcomes')) {
      const named = namesOf(parameterValue(entry, 'outcomes', r));
      if (named) outcomes = named;
    }
    if (impl.parameters.some((p) => p.name === 'input_keys')) {
      const named = namesOf(parameterValue(entry, 'input_keys', r));
      if (named) inputKeys = named;
    }
  }
  return { outcomes, inputKeys, outputKeys: impl.output_keys.map((k) => k.name), known: true, implementation: impl };
}

/** The parameters a state takes, as the forms show them. */
export function parametersOf(entry: StateEntry, r: Resolver): ParameterSpec[] {
  if (entry.container) return [];
  if (entry.behavior !== undefined) {
    const embedded = r.behaviors.get(entry.behavior);
    return (embedded?.parameters ?? []).map(specOfBehaviorParameter);
  }
  return implementationOf(r.library, entry.implementation)?.parameters ?? [];
}

export function specOfBehaviorParameter(p: BehaviorParameter): ParameterSpec {
  const spec: ParameterSpec = { name: p.name, type: p.type, required: p.default === undefined, doc: p.hint || p.label };
  if (p.default !== undefined) spec.default = p.default;
  if (p.min !== undefined) spec.min = p.min;
  if (p.max !== undefined) spec.max = p.max;
  if (p.options) spec.options = p.options;
  return spec;
}

/** The behavior parameters a state parameter may reference: those whose type can fit it. */
export function compatibleParameters(spec: ParameterSpec, parameters: BehaviorParameter[]): BehaviorParameter[] {
  return parameters.filter((p) => typesFit(p, spec));
}

function typesFit(p: BehaviorParameter, spec: ParameterSpec): boolean {
  switch (spec.type) {
    case 'any':
    case 'yaml':
      return true;
    case 'number':
      return p.type === 'number' || p.type === 'integer';
    case 'integer':
      return p.type === 'integer';
    case 'bool':
      return p.type === 'bool';
    case 'text':
      return p.type === 'text' || p.type === 'enum';
    case 'enum':
      return p.type === 'enum' ? (p.options ?? []).every((o) => (spec.options ?? []).includes(o)) : p.type === 'text';
    default:
      return p.type === spec.type;
  }
}
